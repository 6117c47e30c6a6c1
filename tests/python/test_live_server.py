"""The live servers of `headsteer live`, from outside, as the cockpit page and Foxglove see them
(the contract: web/README.md, docs/live.md).

- the Foxglove WebSocket server (foxglove_client.py, written from the protocol): channels at
  their rates in sim time, the time broadcast, page input with the run's token steering the
  head, the watchdog stopping it, clients without the token refused and counted, several
  viewers at once;
- the page's HTTP server: the page and /cockpit.json with the right Host, 403 otherwise;
- timing with 0 and 3 viewers (printed, not asserted: `pytest -s` shows it; live_timing.py
  prints the Markdown table of docs/live.md).

Every run gets free ports and a prefix of its own (headsteer_live.LiveRun).
"""

from __future__ import annotations

import asyncio
import http.client
import json
import math
import secrets
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from foxglove_client import FoxgloveClient  # noqa: E402
from headsteer_live import LiveRun  # noqa: E402
import live_timing  # noqa: E402

STATE_HZ = 200.0  # /controller/state: every 5 ms tick
TF_HZ = 50.0  # /tf and the time broadcast
RATE_TOLERANCE = 0.10  # relative, on counts over a window of sim time
INPUT_HZ = 100.0  # the page's publish rate
# The watchdog (100 ms), then the minimum-jerk filter brings the zero command to the head: its
# horizon D = 5/6 s, the head at rest about 1.2 s after the input stopped (measured;
# docs/live.md), with margin. (The 250 ms stop of the filter is the stepper's, before a step.)
STOP_WITHIN_S = 1.5
STILL_M = 0.001  # "the head does not move": within 1 mm
INPUT = "/cockpit/input"
STATE = "/controller/state"


def run_async(coro):
    return asyncio.run(coro)


def head_x(state: dict) -> float:
    return state["head"]["position"]["x"]


def command(token, axes, with_token=True):
    """The page's input message for a sequence number (with `token`, or none at all)."""
    def make(seq):
        m = {"sequence": seq, "axes": list(axes), "buttons": 0}
        if with_token:
            m["token"] = token
        return m
    return make


FORWARD = [1.0, 0, 0, 0, 0, 0]


# --- channels, rates, time ---------------------------------------------------------------

def test_tf_and_state_arrive_at_their_rates_and_time_advances():
    async def body(run):
        async with FoxgloveClient.connect(run.ws_url) as fx:
            info = fx.server_info
            assert {"clientPublish", "time"} <= set(info["capabilities"]), info
            # The advertisement follows serverInfo: wait for it (a timeout fails the test).
            wanted = {"/tf", STATE, "/live/health", "/scene"}
            await fx.wait_for(lambda: wanted <= set(fx.channels), 10, f"advertisement of {wanted}")
            await fx.subscribe("/tf", STATE)
            await fx.wait_for(lambda: fx.of(STATE) and fx.of("/tf"), 10, "first messages")
            await asyncio.sleep(0.5)
            n0, t0 = len(fx.messages), len(fx.times)
            await asyncio.sleep(3.0)
            return fx.messages[n0:], fx.times[t0:]

    with LiveRun(duration=8) as run:
        msgs, times = run_async(body(run))
        run.report()
    states = [m for m in msgs if m.topic == STATE]
    tfs = [m for m in msgs if m.topic == "/tf"]

    # /controller/state: one per tick, stamped with its sim time.
    span = states[-1].data["time"] - states[0].data["time"]
    assert span > 2.0, span
    rate = (len(states) - 1) / span
    assert abs(rate - STATE_HZ) <= RATE_TOLERANCE * STATE_HZ, (rate, len(states), span)
    ticks = [m.data["tick"] for m in states]
    assert ticks == sorted(ticks) and len(set(ticks)) == len(ticks), "ticks out of order"
    for m in states:
        assert abs(m.log_time - m.data["time"] * 1e9) < 1e3, (m.log_time, m.data["time"])

    # /tf: 50 Hz of sim time; every link a frame with parent "world", and the head camera.
    tf_span = (tfs[-1].log_time - tfs[0].log_time) / 1e9
    tf_rate = (len(tfs) - 1) / tf_span
    assert abs(tf_rate - TF_HZ) <= RATE_TOLERANCE * TF_HZ, (tf_rate, len(tfs), tf_span)
    frames = {t["child_frame_id"]: t for t in tfs[-1].data["transforms"]}
    assert {"BODY", "HEAD_LINK1", "head_camera"} <= set(frames), sorted(frames)
    assert all(t["parent_frame_id"] == "world" for t in frames.values())

    # The time broadcast: increasing, over the same sim time span, at the same rate.
    stamps = [ns for _, ns in times]
    assert all(b > a for a, b in zip(stamps, stamps[1:])), "time went backwards"
    t_span = (stamps[-1] - stamps[0]) / 1e9
    assert abs(t_span - span) < 0.2, (t_span, span)
    assert abs((len(stamps) - 1) / t_span - TF_HZ) <= RATE_TOLERANCE * TF_HZ, len(stamps)
    # Live: sim time runs at wall-clock speed.
    wall = times[-1][0] - times[0][0]
    assert abs(t_span / wall - 1.0) < 0.15, (t_span, wall)


# --- steering with the token, the watchdog -----------------------------------------------

def test_page_input_moves_the_head_and_the_watchdog_stops_it():
    """x = 1 at 100 Hz with the token for a short push (the head stays inside the safe circle,
    so no step moves it afterwards), then silence: the head stops within STOP_WITHIN_S."""
    push_s = 0.3

    async def body(run):
        async with FoxgloveClient.connect(run.ws_url) as fx:
            await fx.subscribe(STATE, "/live/health")
            await fx.wait_for(lambda: fx.latest(STATE), 10, "state")
            await asyncio.sleep(0.3)
            x0 = head_x(fx.latest(STATE))
            ch = await fx.advertise(INPUT, "headsteer.CockpitInput")
            await asyncio.sleep(0.1)
            i_push = len(fx.messages)
            sent = await fx.publish_for(ch, push_s, command(run.token, FORWARD), INPUT_HZ)
            t_stop = fx.latest(STATE)["time"]  # sim time of the last message sent
            i_stop = len(fx.messages)
            await fx.wait_for(lambda: fx.latest(STATE)["time"] > t_stop + STOP_WITHIN_S + 1.0,
                              10, "states after the stop")
            return x0, sent, t_stop, fx.messages[i_push:i_stop], fx.messages[i_stop:]

    with LiveRun("--world", "rapier", duration=8) as run:
        x0, sent, t_stop, during, after = run_async(body(run))
        report = run.report()

    states = [m.data for m in during + after if m.topic == STATE]
    health_during = [m.data for m in during if m.topic == "/live/health"]
    health_after = [m.data for m in after if m.topic == "/live/health"]
    assert any(h["input_fresh"] and h["source"] == "page" for h in health_during), health_during
    reach = max(head_x(s) for s in states) - x0
    assert reach > 0.005, f"the head did not go forward: {reach:.4f} m"
    assert all(s["steps"] == 0 for s in states), "a step started: push shorter"
    settled = [s for s in states if t_stop + STOP_WITHIN_S <= s["time"] <= t_stop + STOP_WITHIN_S + 1]
    xs = [head_x(s) for s in settled]
    assert len(xs) > 150, len(xs)
    trail = [(round(s["time"], 3), round(head_x(s), 4), s["phase"]) for s in settled[::20]]
    assert health_after and not health_after[-1]["input_fresh"], health_after[-1:]
    assert health_after[-1]["source"] == "none"
    assert report["fell"] is False
    assert report["watchdog_trips"] >= 1
    assert report["page_inputs_accepted"] >= 0.9 * sent, (report, sent)
    assert report["inputs_refused"] == 0 and report["messages_refused"] == 0, report
    assert max(xs) - min(xs) < STILL_M, (
        f"head still moving {STOP_WITHIN_S} s after the input stopped at t={t_stop:.3f}: "
        f"x {min(xs):.4f}..{max(xs):.4f} m over the next second (time, x, phase): {trail}")


def test_holding_forward_makes_the_robot_step():
    async def body(run):
        async with FoxgloveClient.connect(run.ws_url) as fx:
            await fx.subscribe(STATE)
            await fx.wait_for(lambda: fx.latest(STATE), 10, "state")
            ch = await fx.advertise(INPUT, "headsteer.CockpitInput")
            seq = 1
            for _ in range(15):  # up to 15 s
                seq += await fx.publish_for(ch, 1.0, command(run.token, FORWARD), INPUT_HZ, seq)
                if fx.latest(STATE)["steps"] > 0:
                    break
            return fx.latest(STATE)

    with LiveRun("--world", "rapier", duration=25) as run:
        last = run_async(body(run))
        run.stop()
        report = run.report()
    assert last["steps"] > 0, last["steps"]
    assert report["steps"] > 0 and report["fell"] is False, report


# --- who may steer -----------------------------------------------------------------------

def test_clients_without_the_token_are_refused_and_counted():
    """No token, a wrong token, and a client with a foreign Origin (another web site in the
    same browser: it cannot read the token, so it sends none) push forward for 1.5 s each,
    all at once: the head does not move, each client is counted."""
    async def bad(run, origin=None, **kind):
        async with FoxgloveClient.connect(run.ws_url, origin=origin) as fx:
            ch = await fx.advertise(INPUT, "headsteer.CockpitInput")
            return await fx.publish_for(ch, 1.5, command(**kind, axes=FORWARD), INPUT_HZ)

    async def body(run):
        async with FoxgloveClient.connect(run.ws_url) as viewer:
            await viewer.subscribe(STATE, "/live/health")
            await viewer.wait_for(lambda: viewer.latest(STATE), 10, "state")
            await asyncio.sleep(0.3)
            x0 = head_x(viewer.latest(STATE))
            i0 = len(viewer.messages)
            sent = await asyncio.gather(
                bad(run, token=None, with_token=False),
                bad(run, token=secrets.token_hex(16)),
                bad(run, origin="http://evil.example", token=None, with_token=False),
            )
            await asyncio.sleep(0.8)
            return x0, sent, viewer.messages[i0:]

    with LiveRun(duration=6) as run:
        x0, sent, msgs = run_async(body(run))
        report = run.report()
        stderr = run.stderr_text()
    xs = [head_x(m.data) for m in msgs if m.topic == STATE]
    assert len(xs) > 300
    assert max(abs(x - x0) for x in xs) < STILL_M, (x0, min(xs), max(xs))
    health = [m.data for m in msgs if m.topic == "/live/health"]
    assert not any(h["input_fresh"] for h in health), "refused input counted as fresh"
    assert health[-1]["refused_clients"] >= 3, health[-1]
    assert report["clients_refused"] >= 3, report
    assert report["messages_refused"] >= 0.9 * sum(sent), (report, sent)
    assert report["inputs_accepted"] == 0 and report["page_inputs_accepted"] == 0, report
    assert stderr.count("refused client") >= 3, stderr


# --- the page's HTTP server --------------------------------------------------------------

def get(run, path, host=None, origin=None):
    """GET with an explicit Host (default: the server's own) and optional Origin."""
    c = http.client.HTTPConnection(run.host, timeout=10)
    c.putrequest("GET", path, skip_host=True)
    c.putheader("Host", host or run.host)
    if origin:
        c.putheader("Origin", origin)
    c.endheaders()
    r = c.getresponse()
    body = r.read()
    c.close()
    return r.status, r.getheader("Content-Type", ""), body


def test_page_server_serves_the_page_and_cockpit_json_to_its_own_host_only():
    with LiveRun("--world", "rapier", "--scene", "hidden-object", duration=20) as run:
        port = run.host.rsplit(":", 1)[1]
        status, ctype, page = get(run, "/")
        assert status == 200 and ctype.startswith("text/html"), (status, ctype)
        assert b"main.js" in page and b'id="status"' in page
        status, ctype, js = get(run, "/main.js")
        assert status == 200 and "javascript" in ctype, (status, ctype)
        assert get(run, "/", host=f"localhost:{port}")[0] == 200
        assert get(run, "/", origin=f"http://{run.host}")[0] == 200
        status, ctype, body = get(run, "/cockpit.json")
        assert status == 200 and ctype.startswith("application/json"), (status, ctype)
        cockpit = json.loads(body)
        # DNS rebinding (another name for 127.0.0.1) and other sites: refused.
        for path in ["/", "/cockpit.json", "/main.js"]:
            assert get(run, path, host="evil.example")[0] == 403, path
            assert get(run, path, host=f"evil.example:{port}")[0] == 403, path
            assert get(run, path, host="127.0.0.1:1")[0] == 403, path
            assert get(run, path, origin="http://evil.example")[0] == 403, path
            assert get(run, path, origin=f"http://{run.host}.evil.example")[0] == 403, path
        # The token is only in the printed URL.
        for body in (page, js, json.dumps(cockpit).encode()):
            assert run.token.encode() not in body
        run.stop()
        run.report()

    assert cockpit["mode"] == "live" and cockpit["world"] == "rapier", cockpit["mode"]
    assert cockpit["websocket"] == run.ws_url
    assert cockpit["input_topic"] == INPUT and cockpit["publish_hz"] == 100
    assert cockpit["watchdog_ms"] == 100
    cam = cockpit["camera"]
    assert cam["frame"] == "head_camera"
    assert math.isclose(cam["fov_x"], math.pi / 3, rel_tol=1e-3), cam
    assert math.isclose(cam["fov_y"], math.pi / 4, rel_tol=1e-3), cam
    assert 0 < cam["near"] < cam["far"]
    links = {link["name"]: link for link in cockpit["links"]}
    assert {"BODY", "HEAD_LINK1", "LLEG_LINK5", "RLEG_LINK5"} <= set(links), sorted(links)
    for link in cockpit["links"]:
        assert link["shapes"], link["name"]
        for shape in link["shapes"]:
            check_shape(shape)
    props = {p["name"]: p for p in cockpit["props"]}
    assert {"screen", "object", "stand"} <= set(props), props
    for p in props.values():
        check_shape(p)
    target = [round(c * 255) for c in props["object"]["rgba"][:3]]
    assert target == [230, 40, 200], target


def check_shape(s):
    kind = s["type"]
    if kind == "box":
        assert len(s["size"]) == 3 and all(v > 0 for v in s["size"]), s
    elif kind == "cylinder":
        assert s["radius"] > 0 and s["length"] > 0, s
    elif kind == "sphere":
        assert s["radius"] > 0, s
    elif kind == "mesh":
        assert len(s["positions"]) % 3 == 0 and len(s["indices"]) % 3 == 0, kind
        assert max(s["indices"]) < len(s["positions"]) // 3
    else:
        raise AssertionError(f"unknown shape type {kind}")
    assert len(s["xyz"]) == 3 and len(s["quat"]) == 4 and len(s["rgba"]) == 4, s
    assert math.isclose(sum(q * q for q in s["quat"]), 1.0, rel_tol=1e-6), s["quat"]
    assert all(0 <= c <= 1 for c in s["rgba"]), s["rgba"]


# --- viewers -----------------------------------------------------------------------------

def test_three_viewers_at_once_all_receive_tf():
    async def viewer(run):
        async with FoxgloveClient.connect(run.ws_url) as fx:
            await fx.subscribe("/tf", "/live/health")
            await fx.wait_for(lambda: fx.of("/tf"), 10, "/tf")
            await asyncio.sleep(2.5)
            return fx.of("/tf"), fx.of("/live/health")

    async def body(run):
        return await asyncio.gather(*(viewer(run) for _ in range(3)))

    with LiveRun(duration=6) as run:
        results = run_async(body(run))
        report = run.report()
    for tf, _ in results:
        span = (tf[-1].log_time - tf[0].log_time) / 1e9
        assert len(tf) >= (1 - RATE_TOLERANCE) * TF_HZ * span and span > 2.0, (len(tf), span)
    assert max(h.data["viewers"] for _, health in results for h in health) >= 3
    assert report["max_viewers"] >= 3, report


def test_the_head_camera_image_decodes_to_its_size_with_its_calibration():
    """Rapier world: foxglove.RawImage at about 10 Hz of sim time, rgb8 of width x height x 3
    bytes, in the optical frame, with a pinhole calibration whose K matches the config's
    60 x 45 degree fields of view (fx = (w/2) / tan(30 deg), fy = (h/2) / tan(22.5 deg))."""
    import base64

    async def body(run):
        async with FoxgloveClient.connect(run.ws_url) as fx:
            await fx.subscribe("/camera/head/image", "/camera/head/calibration")
            await fx.wait_for(lambda: len(fx.of("/camera/head/image")) >= 12, 20, "images")
            return fx.of("/camera/head/image"), fx.of("/camera/head/calibration")

    with LiveRun("--world", "rapier", "--scene", "hidden-object", duration=8) as run:
        images, calibrations = run_async(body(run))
        report = run.report()
    m = images[-1].data
    assert (m["width"], m["height"], m["encoding"], m["step"]) == (160, 120, "rgb8", 480)
    assert m["frame_id"] == "head_camera_optical"
    assert len(base64.b64decode(m["data"])) == 160 * 120 * 3
    k = calibrations[-1].data["K"]
    assert math.isclose(k[0], 80 / math.tan(math.radians(30)), rel_tol=1e-9)
    assert math.isclose(k[4], 60 / math.tan(math.radians(22.5)), rel_tol=1e-9)
    assert (k[2], k[5]) == (80, 60)
    # One image every 20 ticks of sim time (some may be skipped while the worker renders).
    gaps = {b.log_time - a.log_time for a, b in zip(images, images[1:])}
    assert min(gaps) == 100_000_000 and all(g % 100_000_000 == 0 for g in gaps), gaps
    assert report["camera_images"] >= len(images), report


# --- timing ------------------------------------------------------------------------------

@pytest.mark.parametrize("viewers", [0, 3])
def test_live_timing_with_viewers(viewers):
    """10 s in the Rapier world with 0 or 3 viewers subscribed to the page's channels.
    Late ticks and the worst tick are printed, not asserted (the machine is shared)."""
    r = live_timing.measure(viewers, seconds=10.0)
    print(f"\n{viewers} viewers: " + live_timing.row(viewers, r))
    assert r["stopped_by"] == "duration" and r["world"] == "rapier", r
    assert abs(r["ticks"] - 2000) <= 2, r["ticks"]
    assert r["fell"] is False
    assert r["max_viewers"] >= viewers, r
    assert r["received"] >= 0.5 * viewers * 10 * (STATE_HZ + TF_HZ), r["received"]
