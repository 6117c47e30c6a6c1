#!/usr/bin/env python3
"""Time per 5 ms control period of the standing hrp2c: MuJoCo against the Rapier world.

MuJoCo (PyPI `mujoco`) loads the same URDF (`models/hrp2c/hrp2c.urdf`) through
`MjSpec.from_file` with static bodies fused and visuals dropped, a free joint on the waist
`BODY`, a ground plane, and one position actuator per joint with the gains of the robot
config's `[simulation]` section (kp = k, kv = d, force range = the URDF effort). It steps at
1 ms with the implicitfast integrator, 5 steps a period, standing in half-sitting. The Rapier
figure comes from `cargo run --release -p sim_rapier --example period_cost` (the world with
the same config's settings). Both run pinned to the same core, alternating, and each round
prints the median time per period; the last lines give the medians over the rounds and
their ratio.

    .venv/bin/python benches/mujoco_reference.py [--periods N] [--rounds R] [--cpu C]
    .venv/bin/python benches/mujoco_reference.py --mujoco-only   # no cargo
"""

import argparse
import os
import statistics
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "models" / "hrp2c" / "hrp2c.urdf"
CONFIG = ROOT / "models" / "hrp2c" / "hrp2c.toml"
PERIOD = 0.005
STEP = 0.001


def gains_for(name, sim):
    for rule in sim.get("gains", []):
        if name.startswith(rule["prefix"]):
            return rule["k"], rule["d"]
    d = sim.get("default_gains", {"k": 1000.0, "d": 30.0})
    return d["k"], d["d"]


def build_model(mujoco):
    """The hrp2c in MuJoCo, and the joint names of its actuators (qpos order)."""
    cfg = tomllib.loads(CONFIG.read_text(encoding="utf-8"))
    sim = cfg.get("simulation", {})
    spec = mujoco.MjSpec.from_file(str(URDF))
    spec.compiler.fusestatic = True
    spec.compiler.discardvisual = True
    spec.option.timestep = STEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.body("BODY").add_freejoint()
    friction = sim.get("friction", 0.9)
    # Robot geoms touch the ground only (no self-collision, as in the Rapier world).
    for g in spec.geoms:
        g.contype, g.conaffinity = 2, 1
        g.friction = [friction, 0.005, 0.0001]
    spec.worldbody.add_geom(
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[50, 50, 0.1],
        contype=1,
        conaffinity=2,
        friction=[friction, 0.005, 0.0001],
    )
    names = []
    for j in spec.joints:
        if j.type != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        k, d = gains_for(j.name, sim)
        act = spec.add_actuator()
        act.name = j.name
        act.target = j.name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.set_to_position(kp=k, kv=d)
        names.append(j.name)
    model = spec.compile()
    # Effort limits from the URDF (the importer keeps them as joint actuator force ranges
    # only when asked; set them on the actuators directly).
    efforts = urdf_efforts()
    for i, n in enumerate(names):
        e = efforts.get(n, 0.0)
        if e > 0:
            model.actuator_forcelimited[i] = 1
            model.actuator_forcerange[i] = [-e, e]
    return model, names, cfg


def urdf_efforts():
    import xml.etree.ElementTree as ET

    out = {}
    for j in ET.parse(URDF).getroot().iter("joint"):
        lim = j.find("limit")
        if lim is not None and "effort" in lim.attrib:
            out[j.attrib["name"]] = float(lim.attrib["effort"])
    return out


def standing_data(mujoco, model, names, cfg):
    data = mujoco.MjData(model)
    hs = {k: np.radians(v) for k, v in cfg.get("half_sitting", {}).items()}
    q = np.zeros(len(names))
    for i, n in enumerate(names):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)
        q[i] = hs.get(n, 0.0)
        data.qpos[model.jnt_qposadr[jid]] = q[i]
    data.qpos[0:7] = [0, 0, 0, 1, 0, 0, 0]
    mujoco.mj_kinematics(model, data)
    # Put the lowest robot geom point (the soles, feet flat) on the plane z = 0.
    lowest = min(
        data.geom_xpos[g][2] - abs(data.geom_xmat[g].reshape(3, 3) @ model.geom_size[g])[2]
        for g in range(model.ngeom)
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
    )
    data.qpos[2] = -lowest
    data.ctrl[:] = q
    mujoco.mj_forward(model, data)
    return data


def mujoco_ms_per_period(mujoco, periods):
    model, names, cfg = build_model(mujoco)
    data = standing_data(mujoco, model, names, cfg)
    base0 = data.qpos[0:3].copy()
    steps = round(PERIOD / STEP)
    for _ in range(200):
        for _ in range(steps):
            mujoco.mj_step(model, data)
    times = []
    for _ in range(periods):
        t = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(model, data)
        times.append(time.perf_counter() - t)
    z = data.xmat[model.body("BODY").id].reshape(3, 3)[:, 2]
    tilt = np.degrees(np.arccos(np.clip(z[2], -1, 1)))
    drift = np.linalg.norm(data.qpos[0:3] - base0) * 1e3
    return statistics.median(times) * 1e3, drift, tilt, model.nv


def rapier_ms_per_period(periods, target_dir):
    env = dict(os.environ)
    if target_dir:
        env["CARGO_TARGET_DIR"] = target_dir
    cmd = ["cargo", "run", "--quiet", "--release", "--locked", "-p", "sim_rapier",
           "--example", "period_cost", "--", str(periods)]
    out = subprocess.run(cmd, cwd=ROOT, env=env, check=True, capture_output=True, text=True)
    for line in out.stdout.splitlines():
        parts = line.split()
        if parts and parts[0] == "rapier_ms_per_period":
            return float(parts[1])
    raise RuntimeError(f"no figure in the example's output: {out.stdout!r} {out.stderr!r}")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--periods", type=int, default=2000, help="timed periods a round")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cpu", type=int, default=None, help="pin to this core (default: the first allowed)")
    ap.add_argument("--mujoco-only", action="store_true")
    args = ap.parse_args(argv)
    try:
        import mujoco
    except ImportError:
        print("mujoco is not installed: pip install -r requirements-dev.txt", file=sys.stderr)
        return 1
    if args.periods < 1 or args.rounds < 1:
        print("--periods and --rounds must be >= 1", file=sys.stderr)
        return 2
    cpu = args.cpu if args.cpu is not None else min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    target_dir = os.environ.get("CARGO_TARGET_DIR")
    if not args.mujoco_only:
        rapier_ms_per_period(1, target_dir)  # build outside the timed rounds
    print(f"MuJoCo {mujoco.__version__}, hrp2c standing, 5 ms periods, core {cpu}")
    mj, rp = [], []
    for r in range(args.rounds):
        ms, drift, tilt, nv = mujoco_ms_per_period(mujoco, args.periods)
        mj.append(ms)
        line = f"round {r + 1}: MuJoCo {ms:.4f} ms/period ({nv} dofs; drift {drift:.2f} mm, tilt {tilt:.2f} deg)"
        if not args.mujoco_only:
            rp.append(rapier_ms_per_period(args.periods, target_dir))
            line += f"   Rapier {rp[-1]:.4f} ms/period"
        print(line, flush=True)
    m = statistics.median(mj)
    print(f"MuJoCo: {m:.4f} ms per 5 ms period, {PERIOD * 1e3 / m:.1f}x real time")
    if rp:
        r = statistics.median(rp)
        print(f"Rapier: {r:.4f} ms per 5 ms period, {PERIOD * 1e3 / r:.1f}x real time")
        print(f"Rapier / MuJoCo: {r / m:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
