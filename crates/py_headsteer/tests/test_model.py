"""RobotModel: loading, kinematics against closed forms and finite differences, conventions,
array handling and errors."""

import numpy as np
import pytest

import headsteer as hs
from conftest import HRP2C_TOML, HRP2C_URDF, random_configuration, rotation, rotvec_of

HRP2_JOINTS = (
    [f"RLEG_JOINT{i}" for i in range(6)]
    + [f"LLEG_JOINT{i}" for i in range(6)]
    + ["CHEST_JOINT0", "CHEST_JOINT1", "HEAD_JOINT0", "HEAD_JOINT1"]
    + [f"RARM_JOINT{i}" for i in range(7)]
    + [f"LARM_JOINT{i}" for i in range(7)]
)


def test_builtin_matches_the_published_figures(model, half_sitting):
    # The figures of the README table (checked on the Rust side by crates/wbik/tests/builtin.rs).
    q, base = half_sitting
    assert model.nq == 30 and model.nv == 36
    assert model.joint_names == HRP2_JOINTS
    assert abs(model.total_mass - 58.00) < 0.005
    assert abs(model.com(q, base)[2] - 0.8164) < 5e-5
    assert abs(base[2, 3] - 0.6487) < 5e-5
    left = model.frame_pose("l_sole", q, base)
    right = model.frame_pose("r_sole", q, base)
    assert abs(left[1, 3] - right[1, 3] - 0.190) < 5e-4
    # half_sitting(): soles on the ground, their midpoint at the origin, the base not rotated.
    assert abs(left[2, 3]) < 1e-12 and abs(right[2, 3]) < 1e-12
    assert np.allclose((left[:3, 3] + right[:3, 3]) / 2, 0, atol=1e-12)
    assert np.array_equal(base[:3, :3], np.eye(3))
    # Degrees in the config, radians out: RLEG_JOINT3 = 50°.
    assert q[HRP2_JOINTS.index("RLEG_JOINT3")] == pytest.approx(np.radians(50.0), abs=1e-15)


def test_properties(model):
    assert model.name == "hrp2c"
    assert len(model.frame_names) == 38 and "head_camera" in model.frame_names
    assert model.has_config
    assert model.config_frames["head"] == "HEAD_LINK1"
    lim = model.joint_limits
    assert all(lim[k].shape == (30,) for k in ("lower", "upper", "velocity", "effort"))
    assert np.all(lim["lower"] < lim["upper"])
    assert "nq=30" in repr(model)


def test_from_urdf_with_config_equals_builtin(model, half_sitting):
    loaded = hs.RobotModel.from_urdf(HRP2C_URDF, config=HRP2C_TOML)
    q, base = loaded.half_sitting()
    assert np.array_equal(q, half_sitting[0]) and np.array_equal(base, half_sitting[1])
    assert np.array_equal(loaded.com(q, base), model.com(q, base))
    loaded_str = hs.RobotModel.from_urdf(str(HRP2C_URDF), str(HRP2C_TOML))
    assert loaded_str.joint_names == model.joint_names


def test_from_urdf_without_config_has_kinematics_only(model, half_sitting):
    bare = hs.RobotModel.from_urdf(HRP2C_URDF)
    q, base = half_sitting
    assert not bare.has_config and bare.config_frames is None
    assert np.array_equal(bare.frame_pose("HEAD_LINK1", q, base), model.frame_pose("HEAD_LINK1", q, base))
    with pytest.raises(hs.ConfigError, match="config"):
        bare.half_sitting()
    with pytest.raises(hs.ConfigError):
        hs.WholeBodyIk(bare)


TWO_LINK = """<?xml version="1.0"?>
<robot name="arm">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="upper"><inertial><origin xyz="0.2 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.15 0 0"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.4 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="tool" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="0.3 0 0"/></joint>
</robot>
"""


@pytest.fixture
def arm(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(TWO_LINK)
    return hs.RobotModel.from_urdf(path)


def test_planar_arm_against_its_closed_form(arm):
    assert arm.joint_names == ["shoulder", "elbow"] and arm.total_mass == pytest.approx(4.5)
    for q1, q2 in [(0.0, 0.0), (0.3, -1.1), (2.0, 0.7)]:
        q = np.array([q1, q2])
        tip = arm.frame_pose("tip", q)
        x = 0.4 * np.cos(q1) + 0.3 * np.cos(q1 + q2)
        y = 0.4 * np.sin(q1) + 0.3 * np.sin(q1 + q2)
        assert np.allclose(tip[:3, 3], [x, y, 0], atol=1e-14)
        assert np.allclose(tip[:3, :3], rotation([0, 0, q1 + q2]), atol=1e-14)
        c_upper = 0.2 * np.array([np.cos(q1), np.sin(q1)])
        c_fore = 0.4 * np.array([np.cos(q1), np.sin(q1)]) + 0.15 * np.array([np.cos(q1 + q2), np.sin(q1 + q2)])
        com = (2 * c_upper + 1.5 * c_fore) / 4.5
        assert np.allclose(arm.com(q)[:2], com, atol=1e-14)
        # Planar Jacobian of the tip, closed form.
        jac = arm.frame_jacobian("tip", q)
        j_closed = np.array([[-y, -0.3 * np.sin(q1 + q2)], [x, 0.3 * np.cos(q1 + q2)]])
        assert np.allclose(jac[:2, 6:], j_closed, atol=1e-14)
        assert np.allclose(jac[5, 6:], [1, 1]) and np.allclose(jac[2:5, 6:], 0)


def finite_difference_jacobian(model, frame, q, base, h=1e-6):
    """Central differences of frame_pose: joint columns, base translation, base rotation applied
    on the left about the base origin (world axes)."""
    nq = model.nq
    cols = []

    def twist(plus, minus):
        lin = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
        ang = rotvec_of(plus[:3, :3] @ minus[:3, :3].T) / (2 * h)
        return np.r_[lin, ang]

    for k in range(3):
        bp, bm = base.copy(), base.copy()
        bp[k, 3] += h
        bm[k, 3] -= h
        cols.append(twist(model.frame_pose(frame, q, bp), model.frame_pose(frame, q, bm)))
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        bp, bm = base.copy(), base.copy()
        bp[:3, :3] = rotation(e) @ base[:3, :3]
        bm[:3, :3] = rotation(-e) @ base[:3, :3]
        cols.append(twist(model.frame_pose(frame, q, bp), model.frame_pose(frame, q, bm)))
    for j in range(nq):
        qp, qm = q.copy(), q.copy()
        qp[j] += h
        qm[j] -= h
        cols.append(twist(model.frame_pose(frame, qp, base), model.frame_pose(frame, qm, base)))
    return np.array(cols).T


@pytest.mark.parametrize("frame", ["l_sole", "HEAD_LINK1", "head_camera", "r_gripper", "BODY"])
def test_frame_jacobian_against_finite_differences(model, frame):
    rng = np.random.default_rng(sum(map(ord, frame)))
    for _ in range(3):
        q, base = random_configuration(model, rng)
        jac = model.frame_jacobian(frame, q, base)
        assert jac.shape == (6, 36)
        fd = finite_difference_jacobian(model, frame, q, base)
        assert np.abs(jac - fd).max() < 1e-7, np.abs(jac - fd).max()


def test_com_jacobian_against_finite_differences(model):
    rng = np.random.default_rng(7)
    h = 1e-6
    for _ in range(3):
        q, base = random_configuration(model, rng)
        jac = model.com_jacobian(q, base)
        assert jac.shape == (3, 36)
        fd = np.zeros((3, 36))
        for k in range(3):
            bp, bm = base.copy(), base.copy()
            bp[k, 3] += h
            bm[k, 3] -= h
            fd[:, k] = (model.com(q, bp) - model.com(q, bm)) / (2 * h)
            e = np.zeros(3)
            e[k] = h
            bp, bm = base.copy(), base.copy()
            bp[:3, :3] = rotation(e) @ base[:3, :3]
            bm[:3, :3] = rotation(-e) @ base[:3, :3]
            fd[:, 3 + k] = (model.com(q, bp) - model.com(q, bm)) / (2 * h)
        for j in range(model.nq):
            qp, qm = q.copy(), q.copy()
            qp[j] += h
            qm[j] -= h
            fd[:, 6 + j] = (model.com(qp, base) - model.com(qm, base)) / (2 * h)
        assert np.abs(jac - fd).max() < 1e-8


def test_base_pose_moves_everything_rigidly(model):
    rng = np.random.default_rng(3)
    q, base = random_configuration(model, rng)
    for frame in ["HEAD_LINK1", "l_sole"]:
        assert np.allclose(model.frame_pose(frame, q, base), base @ model.frame_pose(frame, q), atol=1e-13)
        assert np.allclose(model.frame_pose(frame, q, None), model.frame_pose(frame, q, np.eye(4)))
    assert np.allclose(model.com(q, base), base[:3, :3] @ model.com(q) + base[:3, 3], atol=1e-13)


def test_integrate_moves_base_on_se3(model, half_sitting):
    q, base = half_sitting
    v = np.zeros(36)
    v[6:] = np.linspace(-1, 1, 30)
    v[:3] = [0.1, -0.2, 0.3]
    v[3:6] = [0.0, 0.0, 0.5]
    q1, b1 = model.integrate(q, base, v, 0.01)
    assert np.allclose(q1, q + 0.01 * v[6:], atol=1e-15)
    assert np.allclose(b1[:3, 3], base[:3, 3] + 0.01 * v[:3], atol=1e-15)
    assert np.allclose(b1[:3, :3], rotation(0.01 * v[3:6]) @ base[:3, :3], atol=1e-15)
    assert np.array_equal(q, half_sitting[0])  # inputs untouched


def test_any_memory_order_and_lists_are_accepted(model):
    rng = np.random.default_rng(11)
    q, base = random_configuration(model, rng)
    ref = model.frame_jacobian("HEAD_LINK1", q, base)
    strided = np.zeros(60)
    strided[::2] = q
    assert np.array_equal(model.frame_jacobian("HEAD_LINK1", strided[::2], np.asfortranarray(base)), ref)
    assert np.array_equal(model.frame_jacobian("HEAD_LINK1", list(q), base.tolist()), ref)
    assert np.array_equal(model.frame_jacobian("HEAD_LINK1", q, base.T.copy().T), ref)


def test_outputs_are_fresh_float64_arrays(model, half_sitting):
    q, base = half_sitting
    a = model.frame_pose("HEAD_LINK1", q, base)
    assert a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable
    a[:] = 0
    assert model.frame_pose("HEAD_LINK1", q, base)[3, 3] == 1.0


def test_bad_arrays_are_refused_with_clear_messages(model, half_sitting):
    q, base = half_sitting
    with pytest.raises(ValueError, match=r"q must have shape \(30,\), got \(29,\)"):
        model.com(q[:-1])
    with pytest.raises(ValueError, match=r"\(30,\)"):
        model.com(q.reshape(5, 6))
    with pytest.raises(TypeError, match="float64.*int64"):
        model.com(np.zeros(30, dtype=np.int64))
    with pytest.raises(TypeError, match="float64.*float32"):
        model.com(q.astype(np.float32))
    with pytest.raises(TypeError, match="float64"):
        model.com("q")
    with pytest.raises(ValueError, match=r"base must have shape \(4, 4\)"):
        model.com(q, np.eye(3))
    skewed = base.copy()
    skewed[0, 1] = 0.3
    with pytest.raises(ValueError, match="rigid transform"):
        model.com(q, skewed)
    mirrored = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="rigid transform"):
        model.com(q, mirrored)
    bad_last_row = base.copy()
    bad_last_row[3, 0] = 1.0
    with pytest.raises(ValueError, match="rigid transform"):
        model.com(q, bad_last_row)
    nan_base = base.copy()
    nan_base[0, 3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        model.com(q, nan_base)
    with pytest.raises(ValueError):
        model.com([1.0, "a"] * 15)


def test_model_errors(model, half_sitting, tmp_path):
    q, _ = half_sitting
    assert issubclass(hs.ModelError, hs.HeadsteerError) and issubclass(hs.ConfigError, hs.HeadsteerError)
    with pytest.raises(hs.ModelError, match="unknown frame 'nope'"):
        model.frame_pose("nope", q)
    with pytest.raises(hs.ModelError, match="unknown frame"):
        model.frame_jacobian("nope", q)
    bad = q.copy()
    bad[3] = np.nan
    with pytest.raises(hs.ModelError, match="non-finite"):
        model.com(bad)
    with pytest.raises(hs.ModelError, match="cannot read"):
        hs.RobotModel.from_urdf(tmp_path / "missing.urdf")
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>")
    with pytest.raises(hs.ModelError, match="URDF"):
        hs.RobotModel.from_urdf(broken)
    with pytest.raises(hs.ConfigError, match="cannot read"):
        hs.RobotModel.from_urdf(HRP2C_URDF, config=tmp_path / "missing.toml")
    arm = tmp_path / "arm.urdf"
    arm.write_text(TWO_LINK)
    with pytest.raises(hs.ConfigError, match="frame"):
        hs.RobotModel.from_urdf(arm, config=HRP2C_TOML)
    bad_toml = tmp_path / "bad.toml"
    bad_toml.write_text(HRP2C_TOML.read_text().replace("RLEG_JOINT3 = 50.0", "RLEG_JOINT3 = 500.0"))
    with pytest.raises(hs.ConfigError, match="limits"):
        hs.RobotModel.from_urdf(HRP2C_URDF, config=bad_toml)
