"""The Python publisher example (examples/live_publisher.py, iceoryx2 0.10.0 from PyPI) steers
a running `headsteer live`: the robot's state, read back in Python from `<prefix>/state`, shows
the head pushed forward, then turned, and steps taken; the live log replays bit for bit.

Also checks that the ctypes payloads have the layout of src/live/payload.rs (the Rust side
tests the same numbers in tests/live_layout.rs).

The binary is `$HEADSTEER_BIN` if set, else `<target>/debug/headsteer` as `cargo test
--workspace --locked` builds it (`headsteer_live.headsteer_bin`, shared with the other live
tests).
"""

import ctypes
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import iceoryx2 as iox2

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import live_publisher as lp  # noqa: E402
from headsteer_live import headsteer_bin, unique_prefix  # noqa: E402


def test_payload_layout_matches_rust():
    assert iox2.__name__ == "iceoryx2"
    assert (ctypes.sizeof(lp.InputSample), ctypes.alignment(lp.InputSample)) == (72, 8)
    assert [getattr(lp.InputSample, f).offset for f, _ in lp.InputSample._fields_] == [
        0, 8, 16, 24, 32, 40, 48, 56, 64, 68,
    ]
    assert ctypes.sizeof(lp.PoseSample) == 56
    assert ctypes.sizeof(lp.HealthCounters) == 80
    assert (ctypes.sizeof(lp.StateSample), ctypes.alignment(lp.StateSample)) == (896, 8)
    assert [getattr(lp.StateSample, f).offset for f, _ in lp.StateSample._fields_] == [
        0, 8, 16, 24, 28, 32, 88, 144, 168, 184, 200, 204, 208, 256, 304, 384,
    ]
    assert lp.InputSample.type_name() == "headsteer::InputSample"
    assert lp.StateSample.type_name() == "headsteer::StateSample"


def yaw(s):
    return lp.yaw_of(s.head.orientation)


def test_the_example_steers_a_running_live(tmp_path):
    exe = headsteer_bin()
    prefix = unique_prefix()
    log = tmp_path / "live.mcap"
    live = subprocess.Popen(
        [exe, "live", "--prefix", prefix, "--duration", "10", "--json", "--no-foxglove", "--log", str(log)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        node = iox2.NodeBuilder.new().create(iox2.ServiceType.Ipc)
        sub = lp.open_service(node, f"{prefix}/state", lp.StateSample, lp.STATE_QOS).subscriber_builder().create()
        states = []

        def drain():
            while (s := sub.receive()) is not None:
                states.append(lp.StateSample.from_buffer_copy(s.payload().contents))
                s.delete()

        t0 = time.monotonic()
        while not states:
            assert time.monotonic() - t0 < 60, "no state from headsteer live"
            drain()
            time.sleep(0.005)
        first = states[0]
        assert first.health & lp.WATCHDOG, "no input yet"

        publisher = subprocess.Popen(
            [sys.executable, str(ROOT / "examples" / "live_publisher.py"), "--prefix", prefix],
            stderr=subprocess.PIPE,
            text=True,
        )
        while publisher.poll() is None:
            drain()
            time.sleep(0.002)
        assert publisher.returncode == 0, publisher.stderr.read()
        drain()
        out, err = live.communicate(timeout=60)
    finally:
        if live.poll() is None:
            live.kill()
    assert live.returncode == 0, err
    report = json.loads(out)

    pushed = [s for s in states if s.health & lp.INPUT_FRESH and s.command[0] == 0.8]
    turned = [s for s in states if s.health & lp.INPUT_FRESH and s.command[5] == 0.8]
    assert len(pushed) > 300 and len(turned) > 300, (len(pushed), len(turned))
    # Forward push: the head went forward (x is forward at the start) before any step.
    reach = max(s.head.position[0] for s in states if s.tick <= turned[0].tick) - first.head.position[0]
    assert reach > 0.03, reach
    # Turn: the head's yaw grew by more than 0.3 rad (0.8 x 0.5 rad/s for 3 s, less the lag).
    assert yaw(states[-1]) - yaw(turned[0]) > 0.3, (yaw(turned[0]), yaw(states[-1]))
    assert states[-1].steps >= 1
    assert all(math.isfinite(v) for s in states for v in s.q[: s.n_joints])
    assert report["steps"] >= 1
    assert report["inputs_accepted"] >= 600
    assert report["inputs_refused"] == 0
    assert report["controller_failures"] == 0
    replay = subprocess.run([exe, "replay", str(log)], capture_output=True, text=True)
    assert replay.returncode == 0 and "replay OK" in replay.stdout, replay.stderr
