"""Nothing leaks across repeated calls (Python heap via tracemalloc, native heap via RSS), and the
long calls release the GIL."""

import gc
import os
import tracemalloc

import numpy as np
import pytest

import headsteer as hs
from conftest import runs_alongside


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def workload(model, half_sitting):
    """One round of every kind of call, the refused ones included."""
    q, base = half_sitting
    filt = hs.MinJerkFilter(0.5)
    pc = hs.PreviewController(preview_steps=40)
    ik = hs.WholeBodyIk(model)
    targets = np.full((50, 6), 0.2)
    zmp = np.r_[np.zeros(30), np.full(30, 0.05)]

    def once():
        model.frame_pose("HEAD_LINK1", q, base)
        model.frame_jacobian("l_sole", q, base)
        model.com_jacobian(q, base)
        model.com(list(q))
        filt.step(targets[0])
        filt.run(targets)
        _ = filt.state
        pc.track(zmp)
        _ = pc.gains
        ik.tick(q, base)
        _ = ik.reports
        for bad in (lambda: model.com(q[:3]), lambda: model.frame_pose("nope", q), lambda: filt.step([np.nan] * 6)):
            try:
                bad()
            except (ValueError, hs.HeadsteerError):
                pass

    return once


def test_no_growth_of_the_native_heap(model, half_sitting):
    once = workload(model, half_sitting)
    for _ in range(300):
        once()
    gc.collect()
    before = rss_bytes()
    for _ in range(3000):
        once()
    gc.collect()
    growth = rss_bytes() - before
    # One leaked Jacobian per round alone would be 3000 * 1.7 kB = 5 MB.
    assert growth < 2_000_000, f"RSS grew by {growth} bytes"


def test_no_growth_of_the_python_heap(model, half_sitting):
    once = workload(model, half_sitting)
    for _ in range(100):
        once()
    gc.collect()
    tracemalloc.start()
    try:
        for _ in range(50):
            once()
        gc.collect()
        start, _ = tracemalloc.get_traced_memory()
        for _ in range(1000):
            once()
        gc.collect()
        end, _ = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    # numpy reports its array buffers to tracemalloc: a leaked output would show here.
    assert end - start < 100_000, f"traced Python memory grew by {end - start} bytes"


def long_calls(model, half_sitting):
    """Calls that compute for tens of milliseconds with the GIL released: a window far longer
    than it takes the waiting thread to be scheduled, even on a loaded machine."""
    q, base = half_sitting
    receding = hs.MinJerkFilter(0.5, horizon="receding")
    k = np.arange(100_000)[:, None] + 7 * np.arange(6)
    jumping = np.where((k // 60) % 2 == 0, 1.0, -1.0)  # each axis at another time-to-go
    long_preview = hs.PreviewController(preview_steps=20_000)
    zmp = np.r_[np.zeros(1000), np.full(4000, 0.1)]
    steps = [("right" if i % 2 == 0 else "left", 0.1 * (i + 1), -0.095 if i % 2 == 0 else 0.095, 0.0) for i in range(10)]
    ik = hs.WholeBodyIk(model)
    return {
        "MinJerkFilter.run": lambda: receding.run(jumping),
        "PreviewController.track": lambda: long_preview.track(zmp),
        "PreviewController.generate_walk": lambda: long_preview.generate_walk(steps),
        "WholeBodyIk.tick": lambda: ik.tick(q, base, ticks=1500),
    }


@pytest.mark.parametrize("name", ["MinJerkFilter.run", "PreviewController.track", "PreviewController.generate_walk", "WholeBodyIk.tick"])
def test_long_calls_release_the_gil(model, half_sitting, no_forced_switches, name):
    call = long_calls(model, half_sitting)[name]
    # A call that keeps the GIL fails every attempt; three attempts absorb a descheduled thread.
    assert any(runs_alongside(call) for _ in range(3)), f"{name} held the GIL for the whole call"
