"""Parameter sweeps: many seeded random-steering sessions over a design of robot-config
overrides, run as Ray tasks, recorded in Parquet, and reported as heat maps.

A *design* is a list of cells (one value per swept parameter) × seeds × robots; a *session*
is one ``headsteer.run_session`` call (the soak's random user, and its shoves in the Rapier
world) and gives one flat record. Sessions run as Ray tasks (``ray.init()`` locally, or an
existing cluster by address); records are written as they come back, so an interrupted sweep
restarted with the same design runs only what is missing.

Command line::

    python -m headsteer.sweep run --param safe_radius=0.03:0.12:4 --param beta=0,0.05,0.1 \\
        --seeds 20 --duration 30 --out results.parquet [--workers 2 | --address HOST:PORT]
    python -m headsteer.sweep report results.parquet --out DIR

Parameters are stepping keys by their TOML name (``safe_radius``, ``alpha_x``, ``alpha_y``,
``beta_x``, ``beta_y``, ``yaw_limit_deg``, ...), ``beta`` for βx = βy together, or any key
of an overridable section as ``section.key`` (``controller.max_linear_speed``,
``simulation.friction``). Values are checked by the Rust parsers before any task starts.

Storage: the output ``results.parquet`` is written at the end (sorted by robot, cell, seed);
while a sweep runs, each batch of finished records is a closed Parquet file in
``results.parquet.parts/``. A restart reads both, skips every session whose ``key`` is
there (``key`` = a hash of robot, world, duration, shoves and parameter values, plus the
seed), and the final write merges everything and removes the parts.

Test-only fault injection: with ``HEADSTEER_SWEEP_FAULT_DIR`` set in the driver's
environment, a session whose ``<dir>/<cell_id>-<seed>`` file exists takes (deletes) that
file and then fails once: ``raise`` in the file raises ``TransientSessionError`` (retried by
Ray as an application error), ``exit`` kills the worker process (retried as a system failure).
"""

from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from . import _headsteer

#: The paper's values (Sreenivasa et al. 2009, Sec. V), for the report.
PAPER = {"safe_radius": 0.07, "alpha_x": 0.15, "alpha_y": 0.20, "beta": 0.05,
         "beta_x": 0.05, "beta_y": 0.05, "yaw_limit_deg": 40.0}

#: Sections an override may touch (as in ``Controller(overrides=...)``).
SECTIONS = ("stepping", "controller", "ik_limits", "simulation")

#: Environment variable of the test-only fault injection (see the module docs).
FAULT_ENV = "HEADSTEER_SWEEP_FAULT_DIR"

#: The robot built into the module.
BUILTIN_ROBOT = "hrp2c"

#: Record fields from ``run_session`` and their Arrow types (the Parquet schema).
_RECORD_TYPES = {
    "simulated_s": "float64", "ticks": "int64", "fell": "bool", "fall_time_s": "float64",
    "fall_reason": "string", "steps": "int64", "recoveries": "int64",
    "step_rejections": "int64", "no_safe_steps": "int64", "refused_commands": "int64",
    "failures": "int64", "pushes": "int64", "head_held_fraction": "float64",
    "head_follow_ratio": "float64", "head_tracking_error_m": "float64",
    "head_tracking_error_max_m": "float64", "min_cop_margin_m": "float64",
    "min_zmp_margin_m": "float64", "max_tilt_rad": "float64", "mean_step_length_m": "float64",
    "mean_step_duration_s": "float64", "distance_m": "float64", "turned_rad": "float64",
}

#: Columns every record has before the parameters (``param.<name>``) and the results.
_KEY_TYPES = {
    "key": "string", "cell_id": "string", "cell": "int64", "robot": "string",
    "world": "string", "seed": "int64", "duration_s": "float64", "pushes_on": "bool",
    "overrides": "string",
}

#: Wall time of the session, s: the one field that differs between runs of the same design.
WALL_TIME = "wall_time_s"


class TransientSessionError(RuntimeError):
    """A session failed in a way worth retrying (the test-only fault injection raises it)."""


# --- Parameters and designs ---------------------------------------------------------------


def overrides_for(params: dict[str, float]) -> dict[str, dict[str, Any]]:
    """The config overrides of one cell: ``{"safe_radius": 0.05, "beta": 0.1}`` →
    ``{"stepping": {"safe_radius": 0.05, "beta_x": 0.1, "beta_y": 0.1}}``."""
    out: dict[str, dict[str, Any]] = {}
    for name, value in params.items():
        if not isinstance(name, str) or not name:
            raise ValueError(f"parameter name {name!r} is not a non-empty string")
        if name == "beta":
            keys = [("stepping", "beta_x"), ("stepping", "beta_y")]
        elif "." in name:
            section, _, key = name.partition(".")
            if section not in SECTIONS or not key:
                raise ValueError(
                    f"parameter {name!r}: the section must be one of {', '.join(SECTIONS)}"
                )
            keys = [(section, key)]
        else:
            keys = [("stepping", name)]
        for section, key in keys:
            table = out.setdefault(section, {})
            # ik_limits.JOINT.lower: nested one level further.
            parts = key.split(".")
            for p in parts[:-1]:
                table = table.setdefault(p, {})
            table[parts[-1]] = value
    return out


def _number(text: str, name: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"parameter {name}: {text!r} is not a number") from None
    return v


def parse_param(spec: str) -> tuple[str, list[float] | tuple[float, float]]:
    """``name=v1,v2,...`` (values), ``name=lo:hi:n`` (n values from lo to hi) or
    ``name=lo:hi`` (a range, for a Latin hypercube)."""
    name, sep, values = spec.partition("=")
    name = name.strip()
    if not sep or not name or not values.strip():
        raise ValueError(f"parameter {spec!r}: expected NAME=v1,v2,... or NAME=lo:hi[:n]")
    if ":" in values:
        parts = values.split(":")
        if len(parts) == 2:
            return name, (_number(parts[0], name), _number(parts[1], name))
        if len(parts) == 3:
            lo, hi = _number(parts[0], name), _number(parts[1], name)
            n = int(_number(parts[2], name))
            if n < 1:
                raise ValueError(f"parameter {name}: a grid needs at least one value")
            return name, [round(float(v), 12) for v in np.linspace(lo, hi, n)]
        raise ValueError(f"parameter {spec!r}: expected lo:hi or lo:hi:n")
    return name, [_number(v, name) for v in values.split(",")]


@dataclass
class Design:
    """What a sweep runs: ``cells`` (one dict of parameter values each) × ``seeds`` ×
    ``robots``, ``duration`` s sessions in ``world``, with or without shoves."""

    cells: list[dict[str, float]]
    seeds: list[int]
    robots: list[str] = field(default_factory=lambda: [BUILTIN_ROBOT])
    duration: float = 30.0
    world: str = "rapier"
    pushes: bool = True

    @staticmethod
    def grid(params: dict[str, Sequence[float]], seeds: int | Iterable[int] = 20,
             **kw: Any) -> "Design":
        """Every combination of ``params`` values (first parameter slowest)."""
        names = list(params)
        cells = [dict(zip(names, map(float, vs)))
                 for vs in itertools.product(*(params[n] for n in names))]
        return Design(cells=cells, seeds=_seeds(seeds), **kw)

    @staticmethod
    def latin_hypercube(ranges: dict[str, tuple[float, float]], n: int, seed: int = 0,
                        seeds: int | Iterable[int] = 20, **kw: Any) -> "Design":
        """``n`` cells of a Latin hypercube over ``ranges`` (each range cut in ``n`` strata,
        one cell per stratum of each parameter, uniform within it), from numpy's generator
        seeded by ``seed``."""
        if n < 1:
            raise ValueError("a Latin hypercube needs at least one cell")
        rng = np.random.default_rng(seed)
        names = list(ranges)
        cols = []
        for name in names:
            lo, hi = ranges[name]
            strata = (rng.permutation(n) + rng.uniform(size=n)) / n
            cols.append(lo + (hi - lo) * strata)
        cells = [{name: round(float(cols[j][i]), 12) for j, name in enumerate(names)}
                 for i in range(n)]
        return Design(cells=cells, seeds=_seeds(seeds), **kw)

    @property
    def params(self) -> list[str]:
        """The swept parameters' names, in order of first appearance."""
        names: list[str] = []
        for c in self.cells:
            names += [k for k in c if k not in names]
        return names

    def to_json(self) -> str:
        return json.dumps({"cells": self.cells, "seeds": self.seeds, "robots": self.robots,
                           "duration": self.duration, "world": self.world,
                           "pushes": self.pushes}, sort_keys=True)

    def tasks(self) -> list[dict[str, Any]]:
        """One dict per session, in design order (robot, cell, seed)."""
        out = []
        for robot in self.robots:
            for i, cell in enumerate(self.cells):
                cid = cell_id(robot, self.world, self.duration, self.pushes, cell)
                for seed in self.seeds:
                    out.append({"key": f"{cid}-{seed}", "cell_id": cid, "cell": i,
                                "robot": robot, "world": self.world, "seed": seed,
                                "duration": self.duration, "pushes": self.pushes,
                                "params": cell})
        return out


def _seeds(seeds: int | Iterable[int]) -> list[int]:
    s = list(range(1, seeds + 1)) if isinstance(seeds, int) else [int(x) for x in seeds]
    if not s or any(x < 0 for x in s) or len(set(s)) != len(s):
        raise ValueError("seeds must be distinct non-negative integers, at least one")
    return s


def cell_id(robot: str, world: str, duration: float, pushes: bool,
            params: dict[str, float]) -> str:
    """A stable key of a cell: the same on every machine and run (floats by ``repr``)."""
    text = json.dumps([robot, world, repr(float(duration)), bool(pushes),
                       sorted((k, repr(float(v))) for k, v in params.items())])
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def robot_files(robot: str) -> tuple[str | None, str | None]:
    """``(model, config)`` of a robot name: the built-in ``hrp2c``, a robot TOML path (its
    ``urdf`` entry names the URDF), or a URDF path (the config ``headsteer robot init``
    guesses)."""
    if robot == BUILTIN_ROBOT:
        return None, None
    if not Path(robot).is_file():
        raise ValueError(
            f"robot {robot!r} is neither {BUILTIN_ROBOT!r} nor a config or URDF file")
    if Path(robot).suffix.lower() == ".urdf":
        return str(Path(robot).resolve()), None
    return None, str(Path(robot).resolve())


def validate(design: Design) -> None:
    """Checks every cell of every robot as the sessions will load it (``check_config``):
    raises ``ValueError`` or ``headsteer.ConfigError`` naming the bad parameter."""
    if not design.cells:
        raise ValueError("the design has no cells")
    if not (design.duration > 0 and design.duration <= 3600):
        raise ValueError(f"duration {design.duration} s must be in (0, 3600]")
    if design.world not in ("rapier", "kinematic"):
        raise ValueError(f"unknown world {design.world!r} (expected 'rapier' or 'kinematic')")
    _seeds(design.seeds)
    for robot in design.robots:
        model, config = robot_files(robot)
        for cell in design.cells:
            for name, v in cell.items():
                if not (isinstance(v, (int, float)) and math.isfinite(v)):
                    raise ValueError(f"parameter {name} = {v!r} is not a finite number")
            try:
                _headsteer.check_config(model=model, config=config,
                                        overrides=overrides_for(cell))
            except _headsteer.ConfigError as e:
                raise _headsteer.ConfigError(f"robot {robot}, cell {cell}: {e}") from None


# --- One session --------------------------------------------------------------------------


def _fault(task: dict[str, Any]) -> None:
    """The test-only fault injection (module docs): fail once if a marker file says so."""
    folder = task.get("fault_dir")
    if not folder:
        return
    marker = Path(folder) / task["key"]
    taken = marker.with_suffix(".taken")
    try:
        # The rename is atomic: one attempt takes the marker, the retry finds none.
        marker.rename(taken)
    except FileNotFoundError:
        return
    mode = taken.read_text().strip()
    if mode == "exit":
        os._exit(17)
    raise TransientSessionError(f"injected fault in session {task['key']}")


def run_task(task: dict[str, Any]) -> dict[str, Any]:
    """Runs one session of ``Design.tasks()`` and returns its flat record."""
    _fault(task)
    model, config = robot_files(task["robot"])
    overrides = overrides_for(task["params"])
    start = time.perf_counter()
    r = _headsteer.run_session(task["seed"], task["duration"], world=task["world"],
                               pushes=task["pushes"], model=model, config=config,
                               overrides=overrides)
    wall = time.perf_counter() - start
    rec: dict[str, Any] = {
        "key": task["key"], "cell_id": task["cell_id"], "cell": task["cell"],
        "robot": task["robot"], "world": r["world"], "seed": task["seed"],
        "duration_s": r["duration_s"], "pushes_on": task["pushes"],
        "overrides": json.dumps(overrides, sort_keys=True),
    }
    for name, v in task["params"].items():
        rec[f"param.{name}"] = float(v)
    for name in _RECORD_TYPES:
        rec[name] = r[name]
    rec[WALL_TIME] = wall
    return rec


# --- Parquet ------------------------------------------------------------------------------


def _pyarrow():
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise ImportError(
            "headsteer.sweep needs pyarrow: pip install 'headsteer[sweep]'"
        ) from None
    return pa, pq


def _ray():
    try:
        import ray
    except ImportError:
        raise ImportError(
            "headsteer.sweep runs on Ray: pip install 'headsteer[sweep]' (ray==2.60.0)"
        ) from None
    return ray


def _schema(params: list[str]):
    pa, _ = _pyarrow()
    types = {"string": pa.string(), "int64": pa.int64(), "float64": pa.float64(),
             "bool": pa.bool_()}
    fields = [pa.field(k, types[t]) for k, t in _KEY_TYPES.items()]
    fields += [pa.field(f"param.{p}", pa.float64()) for p in params]
    fields += [pa.field(k, types[t]) for k, t in _RECORD_TYPES.items()]
    fields.append(pa.field(WALL_TIME, pa.float64()))
    return pa.schema(fields)


def _parts_dir(out: Path) -> Path:
    return out.with_name(out.name + ".parts")


def _read_records(out: Path) -> list[dict[str, Any]]:
    """Every record in the output file and its parts folder (a part that cannot be read,
    e.g. cut short by a crash mid-write, is skipped: its sessions run again)."""
    _, pq = _pyarrow()
    files = [out] if out.exists() else []
    parts = _parts_dir(out)
    if parts.is_dir():
        files += sorted(parts.glob("part-*.parquet"))
    rows: list[dict[str, Any]] = []
    for f in files:
        try:
            rows += pq.read_table(f).to_pylist()
        except Exception as e:  # noqa: BLE001 - a damaged part is re-run, not fatal
            print(f"headsteer.sweep: skipping unreadable {f}: {e}", file=sys.stderr)
    return rows


def _write(path: Path, rows: list[dict[str, Any]], params: list[str], meta: str) -> None:
    pa, pq = _pyarrow()
    schema = _schema(params).with_metadata({"headsteer.sweep.design": meta})
    cols = {f.name: [r.get(f.name) for r in rows] for f in schema}
    table = pa.Table.from_pydict(cols, schema=schema)
    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)


def _order(r: dict[str, Any]) -> tuple:
    return (r["robot"], r["cell"], r["cell_id"], r["seed"])


# --- Running a sweep ----------------------------------------------------------------------


class _Progress:
    """One stderr line: sessions done of total, falls so far, elapsed and estimated time
    left. Rewritten in place on a terminal, a new line every 10 s otherwise."""

    def __init__(self, total: int, done: int, falls: int, enabled: bool) -> None:
        self.total, self.done, self.falls, self.start = total, done, falls, time.monotonic()
        self.first = done
        self.enabled = enabled
        self.tty = sys.stderr.isatty()
        self.last = 0.0

    def update(self, fell: bool) -> None:
        self.done += 1
        self.falls += int(fell)
        self.show()

    def show(self, final: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if not (self.tty or final or now - self.last >= 10.0):
            return
        self.last = now
        elapsed = now - self.start
        ran = self.done - self.first
        left = self.total - self.done
        eta = f"{elapsed / ran * left:.0f} s" if ran else "?"
        line = (f"[sweep] {self.done}/{self.total} sessions, {self.falls} falls, "
                f"{elapsed:.0f} s elapsed, ETA {eta}")
        end = "\n" if (final or not self.tty) else ""
        print(("\r" if self.tty else "") + line, end=end, file=sys.stderr, flush=True)


def run(design: Design, out: str | os.PathLike, *, workers: int | None = None,
        address: str | None = None, max_retries: int = 3, flush_every: int = 16,
        progress: bool = True) -> dict[str, Any]:
    """Runs the sessions of ``design`` that ``out`` (a Parquet file) does not hold yet as Ray
    tasks, and writes every record to ``out``. Ray: an already initialised one is used as
    it is; else ``ray.init(address=address)`` for a cluster, or a local one with
    ``num_cpus=workers`` (default: all cores). ``workers`` also caps the sessions in flight.
    Each session is retried ``max_retries`` times when its worker dies or it raises
    ``TransientSessionError``. Returns ``{"sessions", "ran", "skipped", "falls",
    "wall_time_s"}``. Everything is checked (``validate``) before anything runs."""
    validate(design)
    if workers is not None and workers < 1:
        raise ValueError("workers must be at least 1")
    out = Path(out)
    params = design.params
    meta = design.to_json()
    tasks = design.tasks()
    done_rows = {r["key"]: r for r in _read_records(out)}
    todo = [t for t in tasks if t["key"] not in done_rows]
    mine = {t["key"] for t in tasks}
    falls = sum(1 for k, r in done_rows.items() if k in mine and r["fell"])
    started = time.monotonic()
    bar = _Progress(len(tasks), len(tasks) - len(todo), falls, progress)
    fault_dir = os.environ.get(FAULT_ENV)
    if todo:
        ray = _ray()
        if not ray.is_initialized():
            if address:
                ray.init(address=address)
            else:
                ray.init(num_cpus=workers, include_dashboard=False)
        remote = ray.remote(num_cpus=1, max_retries=max_retries,
                            retry_exceptions=[TransientSessionError])(run_task)
        limit = workers or max(1, int(ray.available_resources().get("CPU", 1)))
        parts = _parts_dir(out)
        parts.mkdir(parents=True, exist_ok=True)
        n_parts = len(list(parts.glob("part-*.parquet")))
        batch: list[dict[str, Any]] = []
        queue = list(todo)
        pending: list[Any] = []

        def flush() -> None:
            nonlocal n_parts, batch
            if batch:
                n_parts += 1
                _write(parts / f"part-{n_parts:05d}.parquet", batch, params, meta)
                batch = []

        try:
            while queue or pending:
                while queue and len(pending) < limit:
                    t = dict(queue.pop(0), fault_dir=fault_dir)
                    pending.append(remote.remote(t))
                ready, pending = ray.wait(pending, num_returns=1)
                for ref in ready:
                    rec = ray.get(ref)
                    batch.append(rec)
                    done_rows[rec["key"]] = rec
                    bar.update(rec["fell"])
                if len(batch) >= flush_every:
                    flush()
        finally:
            # Interrupted (Ctrl-C) or a session failed for good: keep what finished.
            flush()
    bar.show(final=True)
    # Finalize: one file, every record once, in design order.
    rows = sorted(done_rows.values(), key=_order)
    all_params = sorted({k[len("param."):] for r in rows for k in r if k.startswith("param.")},
                        key=lambda p: (p not in params, params.index(p) if p in params else 0, p))
    _write(out, rows, all_params, meta)
    parts = _parts_dir(out)
    if parts.is_dir():
        for f in parts.iterdir():
            f.unlink()
        parts.rmdir()
    return {"sessions": len(tasks), "ran": len(todo), "skipped": len(tasks) - len(todo),
            "falls": sum(1 for t in tasks if done_rows[t["key"]]["fell"]),
            "wall_time_s": time.monotonic() - started}


def load(path: str | os.PathLike) -> list[dict[str, Any]]:
    """The records of a sweep's Parquet file, as dicts; of a sweep still running (or
    stopped), what its parts folder holds too, each session once, in design order."""
    _, pq = _pyarrow()
    path = Path(path)
    if not _parts_dir(path).is_dir():
        return pq.read_table(path).to_pylist()
    rows = {r["key"]: r for r in _read_records(path)}
    return sorted(rows.values(), key=_order)


def design_of(path: str | os.PathLike) -> dict[str, Any] | None:
    """The design a sweep file was written by (its Parquet metadata), or ``None``."""
    _, pq = _pyarrow()
    path = Path(path)
    if not path.exists():
        parts = sorted(_parts_dir(path).glob("part-*.parquet"))
        if not parts:
            return None
        path = parts[-1]
    meta = pq.read_schema(path).metadata or {}
    raw = meta.get(b"headsteer.sweep.design")
    return json.loads(raw) if raw else None


# --- Command line -------------------------------------------------------------------------


def _design_from_args(a: argparse.Namespace) -> Design:
    specs = [parse_param(s) for s in a.param or []]
    if not specs:
        raise ValueError("give at least one --param NAME=VALUES")
    names = [n for n, _ in specs]
    if len(set(names)) != len(names):
        raise ValueError("a parameter is given twice")
    common = dict(robots=a.robot or [BUILTIN_ROBOT], duration=a.duration, world=a.world,
                  pushes=not a.no_pushes)
    seeds = list(range(a.first_seed, a.first_seed + a.seeds))
    if a.lhs:
        ranges = {}
        for n, v in specs:
            if not isinstance(v, tuple):
                raise ValueError(f"--lhs needs ranges NAME=lo:hi, got values for {n}")
            ranges[n] = v
        return Design.latin_hypercube(ranges, a.lhs, seed=a.design_seed, seeds=seeds, **common)
    grid = {}
    for n, v in specs:
        if isinstance(v, tuple):
            raise ValueError(f"a grid needs values (NAME=v1,v2 or NAME=lo:hi:n) for {n}")
        grid[n] = v
    return Design.grid(grid, seeds=seeds, **common)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m headsteer.sweep", description=__doc__.split(
        "\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a sweep on Ray into a Parquet file")
    r.add_argument("--param", action="append", metavar="NAME=VALUES",
                   help="v1,v2,... or lo:hi:n (grid), lo:hi (with --lhs); repeatable")
    r.add_argument("--lhs", type=int, metavar="N", help="N Latin-hypercube cells, not a grid")
    r.add_argument("--design-seed", type=int, default=0, help="seed of the Latin hypercube")
    r.add_argument("--seeds", type=int, default=20, help="sessions per cell (default 20)")
    r.add_argument("--first-seed", type=int, default=1)
    r.add_argument("--duration", type=float, default=30.0, help="session length, s")
    r.add_argument("--robot", action="append", help=f"{BUILTIN_ROBOT}, a robot TOML or a "
                   "URDF (its guessed config); repeatable")
    r.add_argument("--world", default="rapier", choices=["rapier", "kinematic"])
    r.add_argument("--no-pushes", action="store_true", help="no shoves on the base")
    r.add_argument("--workers", type=int, help="local Ray CPUs and sessions in flight")
    r.add_argument("--address", help="an existing Ray cluster (ray.init(address=...))")
    r.add_argument("--out", required=True, help="the Parquet file")
    r.add_argument("--quiet", action="store_true", help="no progress line")
    rep = sub.add_parser("report", help="heat maps, Pareto front and a summary of a sweep")
    rep.add_argument("results", help="the Parquet file of a sweep")
    rep.add_argument("--out", required=True, help="folder for the figures and summary.md")
    a = p.parse_args(argv)
    try:
        if a.command == "run":
            if a.seeds < 1:
                raise ValueError("--seeds must be at least 1")
            stats = run(_design_from_args(a), a.out, workers=a.workers, address=a.address,
                        progress=not a.quiet)
            print(json.dumps(stats))
        else:
            from .sweep_report import report

            summary = report(a.results, a.out)
            print(summary)
    except (ValueError, ImportError, OSError, _headsteer.HeadsteerError) as e:
        print(f"headsteer.sweep: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    # Through the package's module, not __main__: Ray pickles `run_task` by reference then.
    from headsteer.sweep import main as _main

    sys.exit(_main())
