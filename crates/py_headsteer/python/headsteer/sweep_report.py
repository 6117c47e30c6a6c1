"""The report of a sweep (``python -m headsteer.sweep report``): per cell, the fall rate and
the head's responsiveness over its seeds; per pair of swept parameters, heat maps of both
(averaged over the other parameters); the Pareto front between them; a Markdown summary
naming the best settings and where the paper's values stand.

Responsiveness is ``1 − head_held_fraction``: the share of the time the mouse is deflected in
which the head target follows it (not held by the stepper for a stop, straightening, a step or
a recovery, nor on its leash). The follow ratio (the share of the commanded translation made
while it follows) and the stability margins are reported beside it; since falls are rare, a
second front trades responsiveness against the mean of the sessions' smallest measured CoP
margin. Plots with matplotlib's Agg backend.
"""

from __future__ import annotations

import itertools
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from .sweep import PAPER, WALL_TIME, design_of, load


def _wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k/n."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def _nanmean(v: list[float | None]) -> float:
    a = np.array([math.nan if x is None else x for x in v], dtype=float)
    return float(np.nanmean(a)) if np.isfinite(a).any() else math.nan


def _nanmin(v: list[float | None]) -> float:
    a = np.array([math.nan if x is None else x for x in v], dtype=float)
    return float(np.nanmin(a)) if np.isfinite(a).any() else math.nan


def cells(rows: list[dict[str, Any]]) -> tuple[list[str], list[dict[str, Any]]]:
    """The swept parameters and one summary per (robot, cell)."""
    params: list[str] = []
    for r in rows:
        params += [k[6:] for k in r if k.startswith("param.") and k[6:] not in params]
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((r["robot"], r["cell_id"]), []).append(r)
    out = []
    for (robot, cid), rs in groups.items():
        n = len(rs)
        falls = sum(1 for r in rs if r["fell"])
        lo, hi = _wilson(falls, n)
        out.append({
            "robot": robot, "cell_id": cid, "cell": rs[0]["cell"], "sessions": n,
            "params": {p: rs[0].get(f"param.{p}") for p in params},
            "falls": falls, "fall_rate": falls / n, "fall_rate_ci": (lo, hi),
            "responsiveness": 1.0 - _nanmean([r["head_held_fraction"] for r in rs]),
            "follow": _nanmean([r["head_follow_ratio"] for r in rs]),
            "held": _nanmean([r["head_held_fraction"] for r in rs]),
            "cop_margin_mean_m": _nanmean([r["min_cop_margin_m"] for r in rs]),
            "tracking_error_m": _nanmean([r["head_tracking_error_m"] for r in rs]),
            "steps_per_min": _nanmean([r["steps"] / r["simulated_s"] * 60 for r in rs]),
            "recoveries": sum(r["recoveries"] for r in rs),
            "min_cop_margin_m": _nanmin([r["min_cop_margin_m"] for r in rs]),
            "min_zmp_margin_m": _nanmin([r["min_zmp_margin_m"] for r in rs]),
            "max_tilt_deg": math.degrees(max(r["max_tilt_rad"] for r in rs)),
            "step_length_m": _nanmean([r["mean_step_length_m"] for r in rs]),
            "step_duration_s": _nanmean([r["mean_step_duration_s"] for r in rs]),
            "simulated_s": sum(r["simulated_s"] for r in rs),
            "wall_s": sum(r[WALL_TIME] for r in rs),
        })
    out.sort(key=lambda c: (c["robot"], c["cell"]))
    return params, out


def pareto(cs: list[dict[str, Any]], low: str = "fall_rate",
           high: str = "responsiveness") -> list[dict[str, Any]]:
    """Cells no other cell beats on both counts (lower `low`, higher `high`; by default
    fall rate and responsiveness)."""
    front = []
    for c in cs:
        dominated = any(
            (o[low] <= c[low] and o[high] >= c[high]) and (o[low] < c[low] or o[high] > c[high])
            for o in cs
        )
        if not dominated:
            front.append(c)
    return sorted(front, key=lambda c: (c[low], -c[high]))


def _margin_front(cs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The front of responsiveness against the mean smallest CoP margin (both higher)."""
    flipped = [dict(c, neg_margin=-c["cop_margin_mean_m"]) for c in cs
               if not math.isnan(c["cop_margin_mean_m"])]
    front = pareto(flipped, "neg_margin")
    keys = {c["cell_id"] for c in front}
    return sorted((c for c in cs if c["cell_id"] in keys), key=lambda c: c["responsiveness"])


def _paper_value(p: str) -> float | None:
    return PAPER.get(p)


def _paper_cell(params: list[str], cs: list[dict[str, Any]]) -> tuple[dict[str, Any] | None,
                                                                   bool]:
    """The cell at the paper's values, or the nearest (in units of each parameter's range),
    and whether it is exact."""
    known = [p for p in params if _paper_value(p) is not None]
    if not known or not cs:
        return None, False
    spans = {}
    for p in known:
        vs = [c["params"][p] for c in cs]
        spans[p] = (max(vs) - min(vs)) or 1.0

    def dist(c: dict[str, Any]) -> float:
        return math.sqrt(sum(((c["params"][p] - PAPER[p]) / spans[p]) ** 2 for p in known))

    best = min(cs, key=dist)
    return best, dist(best) < 1e-9


def _fmt(v: float, digits: int = 3) -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"


def _style() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # Plain, paper-like figures: serif text, thin lines, no chart junk.
    plt.rcParams.update({"font.family": "serif", "font.size": 9, "axes.linewidth": 0.6,
                         "axes.spines.top": False, "axes.spines.right": False,
                         "savefig.dpi": 150, "figure.dpi": 100})


def robot_label(robot: str) -> str:
    """A robot's short name for titles and file names: a built-in name as it is, a URDF or
    TOML path by its file stem (``.../talos_reduced.urdf`` → ``talos_reduced``)."""
    return Path(robot).stem if robot.endswith((".urdf", ".toml")) else robot


def _heatmaps(robot: str, params: list[str], cs: list[dict[str, Any]], out: Path) -> list[str]:
    import matplotlib.pyplot as plt

    files = []
    for a, b in itertools.combinations(params, 2):
        xs = sorted({c["params"][a] for c in cs})
        ys = sorted({c["params"][b] for c in cs})
        if len(xs) * len(ys) > 400:
            # A Latin hypercube has no grid: bin it.
            xs = list(np.linspace(min(xs), max(xs), 8))
            ys = list(np.linspace(min(ys), max(ys), 8))
        fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.0), constrained_layout=True)
        for ax, (what, label, cmap, vmin, vmax) in zip(axes, [
            ("fall_rate", "fall rate", "Reds", 0.0, None),
            ("responsiveness", "responsiveness", "Blues", None, None),
            ("cop_margin_mean_m", "mean min CoP margin, mm", "Greens", None, None),
        ]):
            unit = 1e3 if what == "cop_margin_mean_m" else 1.0
            grid = np.full((len(ys), len(xs)), np.nan)
            for j, y in enumerate(ys):
                for i, x in enumerate(xs):
                    sel = [c for c in cs if _near(c["params"][a], x, xs)
                           and _near(c["params"][b], y, ys)]
                    if sel:
                        # Weighted by sessions: the mean over the other parameters' cells.
                        w = sum(c["sessions"] for c in sel)
                        grid[j, i] = unit * sum(c[what] * c["sessions"] for c in sel) / w
            finite = grid[np.isfinite(grid)]
            if what == "fall_rate":
                # All zero is an answer, not an empty scale.
                vmax = max(0.1, float(finite.max()) if finite.size else 0.1)
            im = ax.imshow(grid, origin="lower", cmap=cmap, aspect="auto", vmin=vmin,
                           vmax=vmax)
            lo, hi = im.get_clim()
            for j in range(len(ys)):
                for i in range(len(xs)):
                    v = grid[j, i]
                    if np.isfinite(v):
                        dark = hi > lo and (v - lo) / (hi - lo) > 0.6
                        text = f"{v:.1f}" if unit != 1.0 else f"{v:.3f}"
                        ax.text(i, j, text, ha="center", va="center", fontsize=7,
                                color="w" if dark else "k")
            ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
            ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
            ax.set_xlabel(a)
            ax.set_ylabel(b)
            pa, pb = _paper_value(a), _paper_value(b)
            if pa is not None and pb is not None:
                # The paper's values: a frame around their place.
                ax.plot(np.interp(pa, xs, range(len(xs))), np.interp(pb, ys, range(len(ys))),
                        marker="s", markersize=30, markerfacecolor="none",
                        markeredgecolor="k", markeredgewidth=1.2, linestyle="none")
            ax.set_title(f"{label} (frame: paper)", fontsize=9)
            fig.colorbar(im, ax=ax, shrink=0.85)
        fig.suptitle(robot, fontsize=10)
        name = f"{robot}_heat_{a}_{b}.png".replace("/", "_")
        fig.savefig(out / name)
        plt.close(fig)
        files.append(name)
    return files


def _near(v: float, x: float, axis: list[float]) -> bool:
    """`v` falls in the bin of `x` on `axis` (exact for a grid)."""
    if len(axis) < 2:
        return True
    step = min(abs(q - p) for p, q in zip(axis, axis[1:])) / 2
    return abs(v - x) <= step + 1e-12


def _pareto_plot(robot: str, cs: list[dict[str, Any]], paper: dict[str, Any] | None,
                 out: Path) -> str:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(8.4, 3.2), constrained_layout=True)
    for ax, (y, ylabel, low) in zip(axes, [
        ("fall_rate", "fall rate", True),
        ("cop_margin_mean_m", "mean min CoP margin, m", False),
    ]):
        front = pareto(cs, "fall_rate") if low else _margin_front(cs)
        ax.scatter([c["responsiveness"] for c in cs], [c[y] for c in cs], s=12, color="0.6",
                   label="cells")
        ax.plot([c["responsiveness"] for c in front], [c[y] for c in front], "o-",
                color="C3", markersize=4, linewidth=1, label="Pareto front")
        if paper is not None:
            ax.plot(paper["responsiveness"], paper[y], "*", color="k", markersize=10,
                    label="paper's values")
        ax.set_xlabel("responsiveness (share of the time the head follows)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{robot}: {ylabel} vs responsiveness")
        ax.legend(fontsize=7, frameon=False)
    name = f"{robot}_pareto.png".replace("/", "_")
    fig.savefig(out / name)
    plt.close(fig)
    return name


def report(results: str | os.PathLike, out: str | os.PathLike) -> str:
    """Writes the figures and ``summary.md`` of a sweep file into ``out``; returns the
    summary's path."""
    rows = load(results)
    if not rows:
        raise ValueError(f"{results}: no records")
    _style()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    params, cs = cells(rows)
    design = design_of(results) or {}
    lines = [f"# Sweep report: {Path(results).name}", ""]
    sims = sum(r["simulated_s"] for r in rows)
    wall = sum(r[WALL_TIME] for r in rows)
    lines += [
        f"{len(rows)} sessions in {len(cs)} cells; swept: {', '.join(params) or 'nothing'}; "
        f"world {rows[0]['world']}, sessions of {rows[0]['duration_s']:g} s"
        f"{' with shoves' if rows[0]['pushes_on'] else ''}; "
        f"{sims / 60:.0f} simulated minutes, {wall / 60:.1f} worker-minutes "
        f"({sims / wall if wall else math.nan:.1f}× real time a worker).",
        "",
        "Fall rate: sessions that fell / sessions (95 % Wilson interval). Responsiveness: "
        "the share of the ticks with the mouse deflected in which the head target follows it "
        "(1 − held: not held by the stepper for a stop, straightening, step or recovery, nor "
        "on its leash). Follow: the share of the commanded head translation made while it "
        "follows. Mean min CoP margin: the mean over the cell's sessions of each session's "
        "smallest measured CoP margin inside the support polygon; min CoP margin: the "
        "smallest of all.",
        "",
    ]
    if design.get("seeds"):
        lines += [f"Seeds per cell: {len(design['seeds'])}.", ""]
    header = ["| " + " | ".join(params) + " | sessions | fall rate | 95 % CI | responsive "
              "| follow | steps/min | mean min CoP margin m | min CoP margin m "
              "| min ZMP margin m | max tilt ° |", "|" + "---|" * (len(params) + 10)]
    for robot in sorted({c["robot"] for c in cs}):
        rc = [c for c in cs if c["robot"] == robot]
        front = pareto(rc)
        paper, exact = _paper_cell(params, rc)
        label = robot_label(robot)
        heat = _heatmaps(label, params, rc, out)
        par = _pareto_plot(label, rc, paper, out)
        margin_front = _margin_front(rc)
        lines += [f"## {label}", ""] + ([f"`{robot}`", ""] if label != robot else [])
        best = min(rc, key=lambda c: (c["fall_rate"], -c["responsiveness"]))
        falls = sum(c["falls"] for c in rc)
        lines += [f"{sum(c['sessions'] for c in rc)} sessions, {falls} falls "
                  f"({falls / sum(c['sessions'] for c in rc):.1%}).", ""]
        lines += [f"**Best setting** (fewest falls, then most responsive): "
                  f"{_setting(best['params'])}: fall rate {best['fall_rate']:.2f} "
                  f"[{best['fall_rate_ci'][0]:.2f}, {best['fall_rate_ci'][1]:.2f}], "
                  f"responsiveness {best['responsiveness']:.3f}, mean min CoP margin "
                  f"{_fmt(best['cop_margin_mean_m'])} m.", ""]
        if paper is not None:
            where = "at" if exact else "nearest to"
            # Ranks with ties shared: 1 + the cells strictly better.
            rf = 1 + sum(c["fall_rate"] < paper["fall_rate"] for c in rc)
            rr = 1 + sum(c["responsiveness"] > paper["responsiveness"] for c in rc)
            rm = 1 + sum(c["cop_margin_mean_m"] > paper["cop_margin_mean_m"] for c in rc)
            on_front = "on" if paper in front else "off"
            lines += [f"**The paper's values** ({_setting({p: PAPER[p] for p in params if p in PAPER})}; "
                      f"the cell {where} them: {_setting(paper['params'])}): fall rate "
                      f"{paper['fall_rate']:.2f} [{paper['fall_rate_ci'][0]:.2f}, "
                      f"{paper['fall_rate_ci'][1]:.2f}] (rank {rf} of {len(rc)}), responsiveness "
                      f"{paper['responsiveness']:.3f} (rank {rr} of {len(rc)}), mean min CoP "
                      f"margin {_fmt(paper['cop_margin_mean_m'])} m (rank {rm} of {len(rc)}); "
                      f"{on_front} the falls/responsiveness front, "
                      f"{'on' if paper in margin_front else 'off'} the margin/responsiveness "
                      "front.", ""]
        lines += ["**Pareto front** (fall rate vs responsiveness):", ""] + header
        for c in front:
            lines.append(_row(params, c))
        lines += ["", "**Pareto front** (mean min CoP margin vs responsiveness):", ""] + header
        for c in margin_front:
            lines.append(_row(params, c))
        lines += ["", "**Marginal means** (each parameter value, over all other cells):", ""]
        for p in params:
            vals = sorted({c["params"][p] for c in rc})
            cols = []
            for v in vals:
                sel = [c for c in rc if c["params"][p] == v]
                n = sum(c["sessions"] for c in sel)
                fr = sum(c["falls"] for c in sel) / n
                resp = sum(c["responsiveness"] * c["sessions"] for c in sel) / n
                marg = sum(c["cop_margin_mean_m"] * c["sessions"] for c in sel) / n
                cols.append(f"{v:g}: falls {fr:.3f}, responsive {resp:.3f}, "
                            f"CoP margin {marg:.4f} m")
            if len(vals) <= 12:
                lines.append(f"- `{p}`: " + "; ".join(cols))
        lines += ["", "**All cells:**", ""] + header
        for c in sorted(rc, key=lambda c: (c["fall_rate"], -c["responsiveness"])):
            lines.append(_row(params, c))
        lines += ["", f"![Pareto front]({par})", ""]
        lines += [f"![{h}]({h})" for h in heat] + [""]
    path = out / "summary.md"
    path.write_text("\n".join(lines))
    return str(path)


def _setting(p: dict[str, float]) -> str:
    return ", ".join(f"{k} = {v:g}" for k, v in p.items())


def _row(params: list[str], c: dict[str, Any]) -> str:
    lo, hi = c["fall_rate_ci"]
    return ("| " + " | ".join(f"{c['params'][p]:g}" for p in params)
            + f" | {c['sessions']} | {c['fall_rate']:.2f} | [{lo:.2f}, {hi:.2f}] | "
            f"{_fmt(c['responsiveness'])} | {_fmt(c['follow'])} | {_fmt(c['steps_per_min'], 1)} "
            f"| {_fmt(c['cop_margin_mean_m'], 4)} | {_fmt(c['min_cop_margin_m'])} | "
            f"{_fmt(c['min_zmp_margin_m'])} | {_fmt(c['max_tilt_deg'], 1)} |")
