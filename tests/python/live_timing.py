#!/usr/bin/env python3
"""Late ticks and the worst tick of `headsteer live` with 0 and with N viewers.

Each run is `headsteer live --world rapier --duration 10` (free ports, its own prefix); the
viewers are Foxglove WebSocket clients (foxglove_client.py) that subscribe, from the start of
the run, to every channel the cockpit page subscribes to (web/main.js), and keep the payloads
undecoded (the clients' own cost on the shared cores stays small). The figures are the exit
report's: `late_ticks` (ticks that woke more than `late_threshold_ms` late), `worst_lateness_ms`,
`missed_deadlines`, `worst_tick_ms` (the longest tick's work).

    HEADSTEER_BIN=/tmp/hs-bin/headsteer .venv/bin/python tests/python/live_timing.py [--viewers 0 3]

prints a Markdown table (for docs/live.md). tests/python/test_live_server.py runs the same
measurement (and prints it with `pytest -s`).
"""

from __future__ import annotations

import argparse
import asyncio
import os
import platform
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from foxglove_client import FoxgloveClient  # noqa: E402
from headsteer_live import LiveRun  # noqa: E402

# What the cockpit page subscribes to (web/main.js), as far as a live run advertises it.
PAGE_TOPICS = ["/tf", "/scene", "/controller/state", "/controller/footsteps", "/input/raw",
               "/live/health", "/view/status", "/log"]


async def _viewers(run: LiveRun, n: int) -> int:
    """n viewers subscribed to the page's topics until the run ends; messages received."""
    async def one():
        async with FoxgloveClient.connect(run.ws_url, decode=False) as fx:
            await fx.wait_for(lambda: "/tf" in fx.channels, 10, "advertisements")
            await fx.subscribe(*[t for t in PAGE_TOPICS if t in fx.channels])
            while fx.closed is None and run.proc.poll() is None:
                await asyncio.sleep(0.1)
            return len(fx.messages)
    return sum(await asyncio.gather(*(one() for _ in range(n))))


def measure(viewers: int, seconds: float = 10.0, world: str = "rapier") -> dict:
    """The exit report of one live run with `viewers` viewers, plus `received` (messages the
    viewers got)."""
    with LiveRun("--world", world, duration=seconds) as run:
        received = asyncio.run(_viewers(run, viewers)) if viewers else 0
        report = dict(run.report(timeout=seconds + 60))
    report["received"] = received
    return report


HEADER = ("| viewers | ticks | late ticks (> 1 ms) | worst lateness, ms | missed deadlines "
          "| worst tick, ms |\n|---:|---:|---:|---:|---:|---:|")


def row(viewers: int, r: dict) -> str:
    return (f"| {viewers} | {r['ticks']} | {r['late_ticks']} | {r['worst_lateness_ms']:.2f} "
            f"| {r['missed_deadlines']} | {r['worst_tick_ms']:.2f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--viewers", type=int, nargs="+", default=[0, 3])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--world", default="rapier", choices=["rapier", "kinematic"])
    a = ap.parse_args()
    rows = [row(v, measure(v, a.seconds, a.world)) for v in a.viewers]
    print(f"`headsteer live --world {a.world} --duration {a.seconds:g}`, "
          f"{os.cpu_count()} cores ({platform.machine()}), viewers subscribed to the page's "
          f"channels:\n")
    print(HEADER)
    print("\n".join(rows))


if __name__ == "__main__":
    main()
