"""Python call overhead of the headsteer module, against the Rust benches.

    python crates/py_headsteer/bench/overhead.py

Each figure is the median over 15 repeats of the mean time per call (timeit). The rows
"run, 1 tick" and "tick, ticks=100, per tick" separate the fixed cost of a call from the work.
Compare with `cargo bench --bench jerk_filter` (run1000/constant/exact, step6/constant/exact) and
`cargo bench --bench kinematics` (FK of all frames + CoM + 4 Jacobians). A measurement, not a
test: nothing here asserts a time.
"""

import statistics
import timeit

import numpy as np

import headsteer as hs


def per_call(stmt, number):
    times = timeit.repeat(stmt, number=number, repeat=15)
    return statistics.median(times) / number


def main():
    model = hs.RobotModel.builtin()
    q, base = model.half_sitting()
    filt = hs.MinJerkFilter(5 / 6)
    k = np.arange(1000)[:, None] * 0.005
    commands = np.sin(3.0 * k + np.arange(6))  # the Rust bench's smooth_command
    target = commands[0].copy()
    pc = hs.PreviewController()
    zmp = np.r_[np.zeros(200), np.full(800, 0.1)]
    ik = hs.WholeBodyIk(model)
    t = ik.head_target
    t[0, 3] += 0.02
    ik.set_head_target(t)
    q1, b1 = ik.tick(q, base, ticks=400)  # converged: every timed tick does the same work

    rows = [
        ("RobotModel.frame_pose (one frame, FK of the whole tree)", lambda: model.frame_pose("HEAD_LINK1", q, base), 20000),
        ("RobotModel.com", lambda: model.com(q, base), 20000),
        ("RobotModel.frame_jacobian", lambda: model.frame_jacobian("HEAD_LINK1", q, base), 20000),
        ("RobotModel.com_jacobian", lambda: model.com_jacobian(q, base), 20000),
        ("MinJerkFilter.step (6 axes)", lambda: filt.step(target), 50000),
        ("MinJerkFilter.run, 1000 ticks x 6 axes", lambda: filt.run(commands), 2000),
        ("MinJerkFilter.run, 1 tick (the fixed cost of a call)", lambda: filt.run(commands[:1]), 50000),
        ("PreviewController.track, 1000 samples, N = 320", lambda: pc.track(zmp), 50),
        ("WholeBodyIk.tick, 1 tick", lambda: ik.tick(q1, b1), 2000),
        ("WholeBodyIk.tick, ticks=100, per tick", lambda: ik.tick(q1, b1, ticks=100), 20),
    ]
    print(f"{'call':58} {'median':>12}")
    for name, stmt, number in rows:
        t = per_call(stmt, number)
        if "per tick" in name:
            t /= 100
        print(f"{name:58} {t * 1e6:9.2f} µs")


if __name__ == "__main__":
    main()
