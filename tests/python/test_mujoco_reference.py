"""The MuJoCo reference of benches/mujoco_reference.py is the same robot as the Rapier world:
the hrp2c URDF with a free base (36 dofs), 58 kg, one position actuator per joint with the
config's gains and the URDF's effort limits, 1 ms implicitfast steps, and it stands in
half-sitting carrying its weight. No timing is asserted (the script prints it)."""

import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benches"))
import mujoco_reference as ref  # noqa: E402


@pytest.fixture(scope="module")
def built():
    return ref.build_model(mujoco)


def test_the_model_is_the_urdf_with_the_config_gains(built):
    model, names, cfg = built
    assert model.nv == 36 and model.nu == 30 and len(names) == 30
    assert model.opt.timestep == pytest.approx(0.001)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert sum(model.body_mass) == pytest.approx(58.0, abs=1e-9)
    sim = cfg["simulation"]
    efforts = ref.urdf_efforts()
    for i, n in enumerate(names):
        k, d = ref.gains_for(n, sim)
        # Position actuator: force = kp·ctrl − kp·q − kv·q̇.
        assert model.actuator_gainprm[i][0] == pytest.approx(k)
        assert model.actuator_biasprm[i][1] == pytest.approx(-k)
        assert model.actuator_biasprm[i][2] == pytest.approx(-d)
        assert model.actuator_forcerange[i][1] == pytest.approx(efforts[n])
    assert ref.gains_for("RLEG_JOINT3", sim) == (20000.0, 300.0)
    assert ref.gains_for("LARM_JOINT6", sim) == (300.0, 5.0)


def test_it_stands_in_half_sitting_on_its_weight(built):
    model, names, cfg = built
    data = ref.standing_data(mujoco, model, names, cfg)
    knee = model.joint("RLEG_JOINT3").qposadr[0]
    assert data.qpos[knee] == pytest.approx(np.radians(50.0))
    # Waist height from the soles: the hrp2c's 0.6487 m in half-sitting (models/README.md).
    assert data.qpos[2] == pytest.approx(0.6487, abs=1e-3)
    base0 = data.qpos[0:3].copy()
    mg = sum(model.body_mass) * 9.81
    normal = []
    for k in range(2000):
        mujoco.mj_step(model, data)
        if k >= 1000:
            f = np.zeros(6)
            total = 0.0
            for c in range(data.ncon):
                mujoco.mj_contactForce(model, data, c, f)
                total += f[0]
            normal.append(total)
    z = data.xmat[model.body("BODY").id].reshape(3, 3)[:, 2]
    assert np.linalg.norm(data.qpos[0:3] - base0) < 5e-3
    assert np.degrees(np.arccos(z[2])) < 1.0
    assert np.mean(normal) == pytest.approx(mg, rel=0.02)
