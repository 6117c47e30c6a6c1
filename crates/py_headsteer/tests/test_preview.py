"""PreviewController: gains against scipy's Riccati solver, tracking against a numpy loop with
those gains, footstep patterns, errors."""

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are

import headsteer as hs


def cart_table(dt, zc, g):
    a = np.array([[1, dt, dt**2 / 2], [0, 1, dt], [0, 0, 1]])
    b = np.array([dt**3 / 6, dt**2 / 2, dt])
    c = np.array([1, 0, -zc / g])
    return a, b, c


def scipy_gains(zc=0.814, dt=0.005, n=320, q=1.0, r=1e-6, g=9.81):
    """Katayama's preview gains from the DARE of the system augmented with the ZMP error."""
    a, b, c = cart_table(dt, zc, g)
    at = np.zeros((4, 4))
    at[0, 0] = 1
    at[0, 1:] = c @ a
    at[1:, 1:] = a
    bt = np.r_[c @ b, b][:, None]
    qt = np.diag([q, 0, 0, 0])
    p = solve_discrete_are(at, bt, qt, np.array([[r]]))
    s = r + (bt.T @ p @ bt).item()
    k = (bt.T @ p @ at).ravel() / s
    acl_t = (at - bt @ k[None, :]).T
    v = p[:, 0].copy()
    gp = np.empty(n)
    for j in range(n):
        gp[j] = -(bt[:, 0] @ v) / s
        v = acl_t @ v
    return dict(gi=k[0], gx=k[1:], gp=gp, p=p)


@pytest.mark.parametrize(
    "settings",
    [dict(), dict(com_height=0.7, dt=0.01, preview_steps=150, q=2.0, r=1e-5, gravity=9.8)],
)
def test_gains_agree_with_scipy_solve_discrete_are(settings):
    pc = hs.PreviewController(**settings)
    names = dict(com_height="zc", dt="dt", preview_steps="n", q="q", r="r", gravity="g")
    ref = scipy_gains(**{names[k]: v for k, v in settings.items()})
    got = pc.gains
    assert set(got) == {"gi", "gx", "gp", "p"}
    assert isinstance(got["gi"], float) and got["gx"].shape == (3,)
    assert got["gp"].shape == (settings.get("preview_steps", 320),)
    assert got["gi"] == pytest.approx(ref["gi"], rel=1e-8)
    assert np.allclose(got["gx"], ref["gx"], rtol=1e-8, atol=0)
    assert np.abs(got["gp"] - ref["gp"]).max() < 1e-8 * np.abs(ref["gp"]).max()
    assert np.allclose(got["p"], ref["p"], rtol=1e-8)
    assert got["gp"][0] == pytest.approx(-got["gi"], rel=1e-12)
    assert pc.riccati_residual < 1e-10


def test_settings_are_reported():
    pc = hs.PreviewController()
    assert (pc.com_height, pc.dt, pc.preview_steps, pc.q, pc.r, pc.gravity) == (0.814, 0.005, 320, 1.0, 1e-6, 9.81)
    assert "preview_steps=320" in repr(pc)


def numpy_track(ref, gains, dt=0.005, zc=0.814, g=9.81):
    a, b, c = cart_table(dt, zc, g)
    origin, x = ref[0], np.zeros(3)
    rel = np.r_[ref, np.full(len(gains["gp"]), ref[-1])] - origin
    # The integral starts as if the robot had stood still, at rest, knowing the reference:
    # u(-1) = 0 with x(-1) = x(0) = 0 gives S0 = -(sum_j Gp(j) p_ref(j - 1)) / Gi.
    n = len(gains["gp"])
    esum = -(gains["gp"] @ rel[0:n]) / gains["gi"]
    com, zmp = np.empty(len(ref)), np.empty(len(ref))
    for k in range(len(ref)):
        p = c @ x
        com[k], zmp[k] = origin + x[0], origin + p
        esum += p - rel[k]
        u = -gains["gi"] * esum - gains["gx"] @ x - gains["gp"] @ rel[k + 1 : k + 1 + len(gains["gp"])]
        x = a @ x + b * u
    return com, zmp


def stepping_reference():
    """ZMP reference of a few steps: 1.5 s between the feet, then 0.9 s on each foot."""
    dt = 0.005
    t = np.arange(0, 8.0, dt)
    ref = np.zeros((len(t), 2))
    feet = [(0.0, -0.095), (0.15, 0.095), (0.30, -0.095), (0.45, 0.095)]
    for i, (x, y) in enumerate(feet):
        on = (t >= 1.5 + 0.9 * i) & (t < 1.5 + 0.9 * (i + 1))
        ref[on] = [x, y]
    ref[t >= 1.5 + 0.9 * len(feet)] = [0.45, 0.0]
    return ref + [0.2, 0.1]  # anywhere in the world


def test_track_agrees_with_a_numpy_loop_on_scipy_gains():
    pc = hs.PreviewController()
    ref = stepping_reference()
    out = pc.track(ref)
    assert out["com"].shape == ref.shape and out["zmp"].shape == ref.shape
    assert np.allclose(out["time"], 0.005 * np.arange(len(ref)))
    gains = scipy_gains()
    for axis in range(2):
        com, zmp = numpy_track(ref[:, axis], gains)
        assert np.abs(out["com"][:, axis] - com).max() < 1e-7
        assert np.abs(out["zmp"][:, axis] - zmp).max() < 1e-7
    # One axis at a time gives the same numbers (the axes are independent).
    single = pc.track(np.ascontiguousarray(ref[:, 1]))
    assert single["com"].shape == (len(ref),)
    assert np.array_equal(single["com"], out["com"][:, 1])


def test_tracking_behaves_like_preview_control():
    pc = hs.PreviewController()
    ref = stepping_reference()
    out = pc.track(ref)
    zmp_error = np.abs(out["zmp"] - ref)
    # The ZMP follows the steps within a few mm (the preview anticipates each change) ...
    inner = np.ones(len(ref), bool)
    for k in np.flatnonzero(np.any(np.diff(ref, axis=0) != 0, axis=1)):
        inner[max(k - 60, 0) : k + 60] = False
    assert zmp_error[inner].max() < 0.02
    # ... the CoM moves before the reference does, and settles on the final reference.
    first_change = np.flatnonzero(np.any(ref != ref[0], axis=1))[0]
    assert np.abs(out["com"][first_change] - ref[0]).max() > 1e-3
    assert np.abs(out["com"][-1] - ref[-1]).max() < 1e-3
    assert np.abs(out["com"][0] - ref[0]).max() == 0.0  # starts at rest above zmp_ref[0]


def test_generate_walk_pattern():
    pc = hs.PreviewController()
    steps = [("right", 0.15, -0.095, 0.0), ("left", 0.30, 0.095, 0.0), ("right", 0.30, -0.095, 0.0)]
    walk = pc.generate_walk(steps, gait={"single_support": 0.7})
    n = len(walk["time"])
    assert walk["settled"] and walk["dt"] == 0.005
    for key, cols in [("com", 2), ("com_velocity", 2), ("zmp", 2), ("zmp_ref", 2), ("left_foot", 4)]:
        assert walk[key].shape == (n, cols)
    assert walk["support"].shape == (n,) and set(np.unique(walk["support"])) == {0, 1, 2}
    assert walk["step_index"][-1] == 3
    assert np.allclose(walk["com"][-1], [0.30, 0.0], atol=1e-3)
    assert np.allclose(walk["right_foot"][-1], [0.30, -0.095, 0.0, 0.0], atol=1e-12)
    # In single support the ZMP stays on the support sole (0.23 x 0.14 m).
    for code, foot in [(1, "left_foot"), (2, "right_foot")]:
        on = walk["support"] == code
        d = np.abs(walk["zmp"][on] - walk[foot][on, :2])
        assert np.all(d[:, 0] < 0.115) and np.all(d[:, 1] < 0.07)
    # Swing: the stepping foot lifts off the ground by the step height.
    assert walk["right_foot"][:, 2].max() == pytest.approx(0.05, abs=1e-6)
    # The same plan again gives bit-identical samples.
    again = pc.generate_walk(steps, gait={"single_support": 0.7})
    assert np.array_equal(again["com"], walk["com"])


def test_preview_errors():
    assert issubclass(hs.PreviewError, hs.HeadsteerError)
    for kwargs in [dict(preview_steps=0), dict(r=0.0), dict(com_height=-0.8), dict(dt=float("nan"))]:
        with pytest.raises(hs.PreviewError, match="invalid setting"):
            hs.PreviewController(**kwargs)
    pc = hs.PreviewController(preview_steps=50)
    with pytest.raises(hs.PreviewError, match="non-finite"):
        pc.track(np.array([0.0, np.nan, 0.0]))
    with pytest.raises(ValueError, match=r"\(T,\) or \(T, 2\)"):
        pc.track(np.zeros((10, 3)))
    with pytest.raises(ValueError, match=r"T >= 1"):
        pc.track(np.zeros(0))
    with pytest.raises(TypeError, match="float64"):
        pc.track(np.zeros(10, dtype=np.int32))
    with pytest.raises(hs.PreviewError, match="footstep 0"):
        pc.generate_walk([("left", 1.0, 0.095, 0.0)])
    with pytest.raises(hs.PreviewError, match="wrong side"):
        pc.generate_walk([("left", 0.1, -0.3, 0.0)])
    with pytest.raises(ValueError, match='"left" or "right"'):
        pc.generate_walk([("middle", 0.1, 0.0, 0.0)])
    with pytest.raises(TypeError, match="tuple"):
        pc.generate_walk([("left", 0.1)])
    with pytest.raises(ValueError, match="unknown gait setting"):
        pc.generate_walk([], gait={"swing": 0.5})
    with pytest.raises(hs.PreviewError):
        pc.generate_walk([], gait={"single_support": -1.0})
