"""WholeBodyIk (the paper's stack): priorities hold, targets are reached, determinism, errors.
Feet, CoM and head are measured independently with RobotModel's kinematics."""

import numpy as np
import pytest

import headsteer as hs
from conftest import rotation, rotvec_of


def pose_error(a, b):
    return np.linalg.norm(a[:3, 3] - b[:3, 3]), np.linalg.norm(rotvec_of(a[:3, :3] @ b[:3, :3].T))


def within_limits(model, q):
    lim = model.joint_limits
    return np.all(q >= lim["lower"] - 1e-9) and np.all(q <= lim["upper"] + 1e-9)


def test_reachable_head_target_with_feet_and_com_held(model, half_sitting):
    q0, b0 = half_sitting
    ik = hs.WholeBodyIk(model)
    assert np.allclose(ik.head_target, model.frame_pose("HEAD_LINK1", q0, b0))
    target = ik.head_target
    target[:3, 3] += [0.04, 0.02, -0.03]
    target[:3, :3] = rotation([0, 0.1, 0.2]) @ target[:3, :3]
    ik.set_head_target(target)
    q, b = ik.tick(q0, b0, ticks=400)
    for sole in ["l_sole", "r_sole"]:
        lin, ang = pose_error(model.frame_pose(sole, q, b), model.frame_pose(sole, q0, b0))
        assert lin < 1e-6 and ang < 1e-6
    mid = (model.frame_pose("l_sole", q0, b0)[:2, 3] + model.frame_pose("r_sole", q0, b0)[:2, 3]) / 2
    assert np.abs(model.com(q, b)[:2] - mid).max() < 1e-6
    lin, ang = pose_error(model.frame_pose("HEAD_LINK1", q, b), target)
    assert lin < 1e-3 and ang < 1e-3
    assert within_limits(model, q)
    reports = ik.reports
    assert [r["level"] for r in reports] == ["feet", "com", "head", "posture"]
    assert reports[0]["rank"] == 12 and reports[1]["rank"] == 2
    assert set(reports[0]) == {"level", "residual", "rank", "constrained", "qp_iterations"}


def test_many_ticks_equal_single_ticks_and_inputs_stay(model, half_sitting):
    q0, b0 = half_sitting
    q0c, b0c = q0.copy(), b0.copy()
    a, b = hs.WholeBodyIk(model), hs.WholeBodyIk(model)
    for ik in (a, b):
        t = ik.head_target
        t[0, 3] += 0.05
        ik.set_head_target(t)
    qa, ba = a.tick(q0, b0, ticks=60)
    qb, bb = q0, b0
    for _ in range(60):
        qb, bb = b.tick(qb, bb)
    # The same inputs give bit-identical outputs; between calls (q, base) pass through a 4x4
    # matrix, whose rotation round trip differs from the quaternion in the last bits only.
    assert np.abs(qa - qb).max() < 1e-12 and np.abs(ba - bb).max() < 1e-12
    c = hs.WholeBodyIk(model)
    c.set_head_target(b.head_target)
    qc, bc = c.tick(q0, b0, ticks=60)
    assert np.array_equal(qa, qc) and np.array_equal(ba, bc)
    assert np.abs(a.velocity - b.velocity).max() < 1e-9 and a.velocity.shape == (36,)
    assert np.array_equal(a.velocity, c.velocity)
    assert np.array_equal(q0, q0c) and np.array_equal(b0, b0c)


def test_lower_the_body_and_shift_the_com(model, half_sitting):
    q0, b0 = half_sitting
    ik = hs.WholeBodyIk(model)
    ik.set_com_height(0.76)
    ik.set_com_xy(0.01, 0.03)
    q, b = ik.tick(q0, b0, ticks=300)
    assert np.allclose(model.com(q, b), [0.01, 0.03, 0.76], atol=1e-5)
    assert pose_error(model.frame_pose("l_sole", q, b), model.frame_pose("l_sole", q0, b0))[0] < 1e-6
    ik.set_com_height(None)  # released: the height task no longer holds the CoM
    assert ik.tick(q, b)[0].shape == (30,)


def test_sole_waist_and_posture_targets(model, half_sitting):
    q0, b0 = half_sitting
    ik = hs.WholeBodyIk(model)
    sole = model.frame_pose("l_sole", q0, b0)
    sole[:3, 3] += [0.02, 0.01, 0.03]
    ik.set_sole_target(True, sole)
    ik.set_waist_yaw(0.1)
    posture = q0.copy()
    posture[model.joint_names.index("LARM_JOINT0")] = 0.5
    ik.set_posture(posture)
    q, b = ik.tick(q0, b0, ticks=600)
    assert pose_error(model.frame_pose("l_sole", q, b), sole)[0] < 1e-6
    assert pose_error(model.frame_pose("r_sole", q, b), model.frame_pose("r_sole", q0, b0))[0] < 1e-6
    # Lowest level: yaw and arm only move towards their references.
    waist = model.frame_pose("BODY", q, b)
    assert 0.0 < np.arctan2(waist[1, 0], waist[0, 0]) <= 0.1 + 1e-9
    assert q[model.joint_names.index("LARM_JOINT0")] > q0[model.joint_names.index("LARM_JOINT0")] + 0.1


def test_solve_and_clarabel_path_agree(model, half_sitting):
    q0, b0 = half_sitting
    velocities = []
    for method in ["null_space", "clarabel"]:
        ik = hs.WholeBodyIk(model, method=method)
        t = ik.head_target
        t[:3, 3] += [0.01, 0.0, -0.01]
        ik.set_head_target(t)
        v = ik.solve(q0, b0)
        assert np.array_equal(v, ik.velocity)
        velocities.append(v)
    assert np.abs(velocities[0] - velocities[1]).max() < 1e-4


def test_explicit_start_configuration(model, half_sitting):
    q0, b0 = half_sitting
    moved = b0.copy()
    moved[:2, 3] += [0.3, -0.2]
    ik = hs.WholeBodyIk(model, q0, moved)
    q, b = ik.tick(q0, moved, ticks=50)
    for sole in ["l_sole", "r_sole"]:  # feet held where they were given
        assert pose_error(model.frame_pose(sole, q, b), model.frame_pose(sole, q0, moved))[0] < 1e-6
    assert np.abs(b[:2, 3] - moved[:2, 3]).max() < 0.01
    assert ik.dt == 0.005 and "posture" in repr(ik)
    assert hs.WholeBodyIk(model, dt=0.01, arm_weight=1.0).dt == 0.01


def test_ik_errors(model, half_sitting):
    q0, b0 = half_sitting
    ik = hs.WholeBodyIk(model)
    with pytest.raises(ValueError, match=r"q must have shape \(30,\)"):
        ik.tick(q0[:10], b0)
    with pytest.raises(TypeError, match="float64"):
        ik.tick(q0.astype(np.float32), b0)
    with pytest.raises(ValueError, match="rigid transform"):
        ik.set_head_target(np.ones((4, 4)))
    with pytest.raises(ValueError, match="NaN"):
        ik.set_sole_target(False, np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="finite"):
        ik.set_com_xy(np.nan, 0.0)
    with pytest.raises(ValueError, match="finite"):
        ik.set_com_height(np.inf)
    with pytest.raises(ValueError, match="finite"):
        ik.set_waist_yaw(np.nan)
    with pytest.raises(ValueError, match=r"\(30,\)"):
        ik.set_posture(np.zeros(29))
    with pytest.raises(ValueError, match="not finite"):
        ik.set_posture(np.full(30, np.nan))
    bad = q0.copy()
    bad[0] = np.nan
    with pytest.raises(hs.ModelError, match="non-finite"):
        ik.tick(bad, b0)
    # After refused inputs the IK still works from where it was.
    q, _ = ik.tick(q0, b0)
    assert np.all(np.isfinite(q))
    with pytest.raises(hs.ConfigError, match="invalid IK settings"):
        hs.WholeBodyIk(model, dt=-0.005)
    with pytest.raises(hs.ConfigError):
        hs.WholeBodyIk(model, limit_gain=2.0)
    with pytest.raises(hs.ConfigError, match="head_gain must be finite"):
        hs.WholeBodyIk(model, head_gain=-1.0)
    with pytest.raises(hs.ConfigError, match="arm_weight"):
        hs.WholeBodyIk(model, arm_weight=np.nan)
    with pytest.raises(ValueError, match='"null_space" or "clarabel"'):
        hs.WholeBodyIk(model, method="pinv")
    assert issubclass(hs.SolverError, hs.HeadsteerError)
    assert hs.WholeBodyIK is hs.WholeBodyIk


def test_position_limits_keep_the_knees_bent(model, half_sitting):
    # hrp2c's [ik_limits] keep both knees at 15° or more; elsewhere the URDF's limits hold.
    q0, b0 = half_sitting
    ik = hs.WholeBodyIk(model)
    urdf = model.joint_limits
    lim = ik.position_limits
    knees = [model.joint_names.index(k) for k in ("RLEG_JOINT3", "LLEG_JOINT3")]
    others = np.ones(model.nq, dtype=bool)
    others[knees] = False
    assert np.allclose(lim["lower"][knees], np.radians(15.0), atol=1e-12)
    assert np.array_equal(lim["upper"], urdf["upper"])
    assert np.array_equal(lim["lower"][others], urdf["lower"][others])
    # A CoM target out of reach above straightens the legs as far as the IK allows.
    ik.set_com_height(model.com(q0, b0)[2] + 0.2)
    q, b = ik.tick(q0, b0, ticks=1500)
    assert np.all(q[knees] >= np.radians(15.0) - 1e-9)
    assert np.all(q[knees] < np.radians(15.0) + 1e-3)
    # A tighter bound on one knee, set from Python, stops that knee there.
    ik.set_position_limits("RLEG_JOINT3", np.radians(30.0), urdf["upper"][knees[0]])
    q, b = ik.tick(q, b, ticks=1500)
    assert abs(q[knees[0]] - np.radians(30.0)) < 1e-3
    assert q[knees[1]] < np.radians(15.0) + 1e-3
    with pytest.raises(hs.ModelError, match="NO_SUCH_JOINT"):
        ik.set_position_limits("NO_SUCH_JOINT", 0.0, 1.0)
    with pytest.raises(ValueError, match="leaves the model"):
        ik.set_position_limits("RLEG_JOINT3", -1.0, 1.0)
    with pytest.raises(ValueError, match="not an interval"):
        ik.set_position_limits("RLEG_JOINT3", 1.0, 0.5)
    assert abs(ik.position_limits["lower"][knees[0]] - np.radians(30.0)) < 1e-12
