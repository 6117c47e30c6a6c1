#!/usr/bin/env python3
"""Steer a running ``headsteer live`` from Python over iceoryx2 shared memory.

Needs the ``iceoryx2`` package from PyPI at exactly the version headsteer is built with::

    pip install iceoryx2==0.10.0

Run with no arguments (``headsteer live`` running in another terminal), it publishes a scripted
steering motion on ``headsteer/input`` at 100 Hz: half a second of nothing, three seconds of
pushing forward, three seconds of turning left, then nothing. Options: ``--prefix`` (the
services' prefix), ``--rate`` (Hz), ``--forward`` and ``--turn`` (seconds), ``--watch``
(print the robot's state from ``headsteer/state`` while publishing).

The payloads mirror ``src/live/payload.rs`` byte for byte (``docs/live.md`` lists the
layouts); iceoryx2 matches publisher and subscriber by the type name ``type_name()`` returns,
the size and the alignment.
"""

from __future__ import annotations

import argparse
import ctypes
import sys
import time
from collections.abc import Iterator

import iceoryx2 as iox2

MAX_JOINTS = 64


class InputSample(ctypes.Structure):
    """``headsteer::InputSample``: 72 bytes, alignment 8."""

    _fields_ = [
        ("x", ctypes.c_double),
        ("y", ctypes.c_double),
        ("z", ctypes.c_double),
        ("roll", ctypes.c_double),
        ("pitch", ctypes.c_double),
        ("yaw", ctypes.c_double),
        ("sequence", ctypes.c_uint64),
        ("timestamp_ns", ctypes.c_uint64),
        ("buttons", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
    ]

    @staticmethod
    def type_name() -> str:
        return "headsteer::InputSample"


class PoseSample(ctypes.Structure):
    """Position (m) and quaternion (x, y, z, w): 56 bytes."""

    _fields_ = [("position", ctypes.c_double * 3), ("orientation", ctypes.c_double * 4)]


class HealthCounters(ctypes.Structure):
    """Input and timing counters: 80 bytes."""

    _fields_ = [
        ("accepted", ctypes.c_uint64),
        ("refused_non_finite", ctypes.c_uint64),
        ("refused_out_of_range", ctypes.c_uint64),
        ("refused_sequence", ctypes.c_uint64),
        ("refused_timestamp", ctypes.c_uint64),
        ("watchdog_trips", ctypes.c_uint64),
        ("late_ticks", ctypes.c_uint64),
        ("worst_lateness_ns", ctypes.c_uint64),
        ("missed_deadlines", ctypes.c_uint64),
        ("last_sequence", ctypes.c_uint64),
    ]


class StateSample(ctypes.Structure):
    """``headsteer::StateSample``: 896 bytes, alignment 8."""

    _fields_ = [
        ("time", ctypes.c_double),
        ("tick", ctypes.c_uint64),
        ("steps", ctypes.c_uint64),
        ("phase", ctypes.c_uint32),
        ("health", ctypes.c_uint32),
        ("head", PoseSample),
        ("base", PoseSample),
        ("com", ctypes.c_double * 3),
        ("zmp", ctypes.c_double * 2),
        ("cop", ctypes.c_double * 2),
        ("n_joints", ctypes.c_uint32),
        ("failures", ctypes.c_uint32),
        ("command", ctypes.c_double * 6),
        ("filtered", ctypes.c_double * 6),
        ("counters", HealthCounters),
        ("q", ctypes.c_double * MAX_JOINTS),
    ]

    @staticmethod
    def type_name() -> str:
        return "headsteer::StateSample"


# Health flags of StateSample.health.
INPUT_FRESH = 1 << 0
WATCHDOG = 1 << 1
REFUSED = 1 << 2
LATE = 1 << 3
CONTROLLER_FAILURE = 1 << 4
FELL = 1 << 5
COP_MEASURED = 1 << 6
PHASES = ["steering", "stopping", "straightening", "stepping", "recovering"]

# The services' quality of service: the same on every side (src/live/ipc.rs), so whoever
# comes first creates the service and the others can open it.
INPUT_QOS = {"max_publishers": 4, "max_subscribers": 8, "subscriber_buffer": 4, "history": 0}
STATE_QOS = {"max_publishers": 2, "max_subscribers": 8, "subscriber_buffer": 4, "history": 1}


def open_service(node: iox2.Node, name: str, payload: type, qos: dict) -> object:
    """Opens (or creates) the publish-subscribe service ``name``."""
    return (
        node.service_builder(iox2.ServiceName.new(name))
        .publish_subscribe(payload)
        .max_publishers(qos["max_publishers"])
        .max_subscribers(qos["max_subscribers"])
        .subscriber_max_buffer_size(qos["subscriber_buffer"])
        .history_size(qos["history"])
        .enable_safe_overflow(True)
        .open_or_create()
    )


def script(forward_s: float, turn_s: float) -> list[tuple[float, list[float]]]:
    """The steering motion: (seconds, [x, y, z, roll, pitch, yaw]) segments."""
    return [
        (0.5, [0.0] * 6),
        (forward_s, [0.8, 0.0, 0.0, 0.0, 0.0, 0.0]),
        (turn_s, [0.0, 0.0, 0.0, 0.0, 0.0, 0.8]),
        (0.5, [0.0] * 6),
    ]


def samples(segments: list[tuple[float, list[float]]], rate: float) -> Iterator[list[float]]:
    """The axes to send, one list per period."""
    for seconds, axes in segments:
        for _ in range(round(seconds * rate)):
            yield axes


def yaw_of(q: ctypes.Array) -> float:
    import math

    x, y, z, w = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--prefix", default="headsteer", help="service prefix (default headsteer)")
    parser.add_argument("--rate", type=float, default=100.0, help="publish rate, Hz (default 100)")
    parser.add_argument("--forward", type=float, default=3.0, help="seconds of forward push")
    parser.add_argument("--turn", type=float, default=3.0, help="seconds of turning left")
    parser.add_argument("--watch", action="store_true", help="print the robot's state")
    args = parser.parse_args(argv)
    if not 20.0 <= args.rate <= 1000.0:
        parser.error("--rate must be within 20 to 1000 Hz (the watchdog wants a sample every 100 ms)")

    iox2.set_log_level_from_env_or(iox2.LogLevel.Fatal)
    node = iox2.NodeBuilder.new().create(iox2.ServiceType.Ipc)
    publisher = open_service(node, f"{args.prefix}/input", InputSample, INPUT_QOS).publisher_builder().create()
    state = None
    if args.watch:
        state = open_service(node, f"{args.prefix}/state", StateSample, STATE_QOS).subscriber_builder().create()

    period = 1.0 / args.rate
    sequence = 0
    start = time.monotonic()
    print(f"live_publisher: {args.prefix}/input at {args.rate:g} Hz: "
          f"{args.forward:g} s forward, {args.turn:g} s turn", file=sys.stderr)
    try:
        for k, axes in enumerate(samples(script(args.forward, args.turn), args.rate)):
            sequence += 1
            sample = InputSample(*axes, sequence, time.monotonic_ns(), 0, 0)
            publisher.send_copy(sample)
            if state is not None and k % round(args.rate / 2) == 0:
                latest = None
                while (s := state.receive()) is not None:
                    # Copy out and hand the sample back at once (a subscriber may borrow few).
                    latest = StateSample.from_buffer_copy(s.payload().contents)
                    s.delete()
                if latest is not None:
                    head = latest.head.position
                    print(f"t {latest.time:6.2f} s  {PHASES[latest.phase]:<13} steps {latest.steps:3d}  "
                          f"head ({head[0]:+.3f}, {head[1]:+.3f}) m, yaw {yaw_of(latest.head.orientation):+.3f}")
            # Absolute deadlines: no drift over the run.
            delay = start + (k + 1) * period - time.monotonic()
            if delay > 0:
                node.wait(iox2.Duration.from_secs_f64(delay))
    except (KeyboardInterrupt, iox2.NodeWaitFailure):
        print("live_publisher: interrupted", file=sys.stderr)
    finally:
        # A last zero: the head stops now rather than after the controller's watchdog time.
        sequence += 1
        publisher.send_copy(InputSample(0, 0, 0, 0, 0, 0, sequence, time.monotonic_ns(), 0, 0))
    print(f"live_publisher: {sequence} samples sent", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
