"""MinJerkFilter against closed forms: the quintic (receding), the zero-order-hold
discretisation computed with scipy (constant, exact), the paper's printed matrices, the lag."""

import numpy as np
import pytest
from scipy.linalg import expm

import headsteer as hs

DT = 0.005


def quintic(x0, xf, tau):
    tau = np.clip(tau, 0, 1)
    return x0 + (xf - x0) * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)


def feedback_matrix(d):
    return np.array([[0, 1, 0], [0, 0, 1], [-60 / d**3, -36 / d**2, -9 / d]])


@pytest.mark.parametrize("discretization, tolerance", [("exact", 1e-4), ("paper", 2e-2)])
def test_receding_move_follows_the_quintic(discretization, tolerance):
    f = hs.MinJerkFilter(0.5, discretization=discretization, horizon="receding", axes=2)
    out = f.run(np.tile([1.0, -0.4], (150, 1)))
    t = DT * np.arange(1, 151)  # the k-th call returns the value at (k + 1) dt
    expected = np.stack([quintic(0, 1.0, t / 0.5), quintic(0, -0.4, t / 0.5)], axis=1)
    err = np.abs(out - expected).max()
    assert err < tolerance
    if discretization == "exact":
        assert err > 1e-7  # a real comparison, not the same formula
    # The move ends exactly on its last tick (100 ticks) and holds.
    assert np.array_equal(out[99:], np.tile([1.0, -0.4], (51, 1)))
    assert np.array_equal(f.state, [[1.0, 0, 0], [-0.4, 0, 0]])


def test_constant_exact_is_the_zero_order_hold_of_the_continuous_model():
    d = 5 / 6
    phi = expm(DT * feedback_matrix(d))
    gamma = (np.eye(3) - phi)[:, 0]
    rng = np.random.default_rng(1)
    u = np.clip(np.cumsum(rng.normal(0, 0.1, (400, 6)), axis=0), -1, 1)
    f = hs.MinJerkFilter(d)
    out = f.run(u)
    x = np.zeros((3, 6))
    ref = np.empty_like(u)
    for k in range(len(u)):
        x = phi @ x + np.outer(gamma, u[k])
        ref[k] = x[0]
    assert np.abs(out - ref).max() < 1e-12
    assert np.abs(f.state - x.T).max() < 1e-12


def test_constant_paper_is_the_printed_recursion():
    d = 0.4
    a = np.array(
        [
            [1, DT, DT**2],
            [0, 1, DT],
            [-60 * DT / d**3, -36 * DT / d**2, 1 - 9 * DT / d],
        ]
    )
    b = np.array([0, 0, 60 * DT / d**3])
    u = np.sin(np.linspace(0, 6, 300))[:, None]
    f = hs.MinJerkFilter(d, axes=1, discretization="paper")
    out = f.run(u)
    x = np.zeros(3)
    for k in range(len(u)):
        x = a @ x + b * u[k, 0]
        assert abs(out[k, 0] - x[0]) < 1e-12


@pytest.mark.parametrize("discretization", ["exact", "paper"])
def test_ramp_lag_is_the_documented_one(discretization):
    f = hs.MinJerkFilter(5 / 6, axes=1, discretization=discretization)
    k = np.arange(3000)
    out = f.run((0.1 * k * DT)[:, None])[:, 0]
    lag = (0.1 * k[-1] * DT - out[-1]) / 0.1
    expected = 0.6 * 5 / 6 - (DT / 2 if discretization == "exact" else DT)
    assert f.lag == pytest.approx(expected, abs=1e-15)
    assert lag == pytest.approx(expected, abs=1e-8)


def test_run_is_step_by_step_bit_for_bit():
    rng = np.random.default_rng(4)
    u = rng.uniform(-1, 1, (200, 6))
    a = hs.MinJerkFilter(0.6, horizon="receding")
    b = hs.MinJerkFilter(0.6, horizon="receding")
    stepped = np.array([a.step(row) for row in u])
    assert np.array_equal(b.run(u), stepped)
    assert np.array_equal(a.state, b.state) and np.array_equal(a.position, stepped[-1])
    c = hs.MinJerkFilter(0.6, horizon="receding")
    assert np.array_equal(np.vstack([c.run(u[:77]), c.run(np.asfortranarray(u[77:]))]), stepped)


def test_stop_reaches_zero_in_stop_time_and_reset():
    f = hs.MinJerkFilter(5 / 6)
    f.run(np.ones((300, 6)))
    assert f.position[0] > 0.5 and not f.is_stopped
    f.stop()
    out = f.run(np.ones((50, 6)))  # targets are ignored while stopping
    assert np.all(out[:49] != 0) and np.array_equal(out[49], np.zeros(6))  # 50 ticks = 0.25 s
    assert f.is_stopped and np.array_equal(f.state, np.zeros((6, 3)))
    assert np.array_equal(f.run(np.zeros((10, 6))), np.zeros((10, 6)))
    assert f.step(np.ones(6))[0] > 0  # a non-zero target resumes filtering
    f.reset(np.arange(6.0))
    assert not f.is_stopped
    assert np.array_equal(f.state, np.c_[np.arange(6.0), np.zeros((6, 2))])


def test_settings_are_reported():
    f = hs.MinJerkFilter(0.7, dt=0.01, axes=3, discretization="paper", horizon="receding", stop_time=0.3)
    assert (f.duration, f.dt, f.axes, f.discretization, f.horizon, f.stop_time) == (
        0.7, 0.01, 3, "paper", "receding", 0.3,
    )
    assert f.state.shape == (3, 3) and f.step([0.0, 1.0, 2.0]).shape == (3,)
    assert "receding" in repr(f)


def test_invalid_settings_raise_filter_error():
    assert issubclass(hs.FilterError, hs.HeadsteerError)
    for kwargs in [
        dict(duration=-1.0),
        dict(duration=0.5, dt=0.0),
        dict(duration=0.5, axes=0),
        dict(duration=0.5, stop_time=float("nan")),
        dict(duration=0.002),
        dict(duration=0.02, discretization="paper"),  # dt/D >= 11/54: unstable
    ]:
        with pytest.raises(hs.FilterError):
            hs.MinJerkFilter(**kwargs)
    with pytest.raises(ValueError, match='"paper" or "exact"'):
        hs.MinJerkFilter(0.5, discretization="euler")
    with pytest.raises(ValueError, match='"constant" or "receding"'):
        hs.MinJerkFilter(0.5, horizon="fixed")


def test_bad_inputs_leave_the_filter_unchanged():
    f = hs.MinJerkFilter(0.5)
    f.run(np.full((20, 6), 0.3))
    state = f.state
    with pytest.raises(ValueError, match=r"target must have shape \(6,\), got \(5,\)"):
        f.step(np.zeros(5))
    with pytest.raises(TypeError, match="float64"):
        f.step(np.zeros(6, dtype=np.float32))
    with pytest.raises(hs.FilterError, match="axis 2 is not finite"):
        f.step([0, 0, np.inf, 0, 0, 0])
    bad = np.full((10, 6), 0.5)
    bad[7, 1] = np.nan
    with pytest.raises(hs.FilterError, match="row 7"):
        f.run(bad)
    with pytest.raises(ValueError, match=r"\(T, 6\)"):
        f.run(np.zeros((10, 5)))
    with pytest.raises(ValueError, match=r"\(T, 6\)"):
        f.run(np.zeros(6))
    with pytest.raises(ValueError, match=r"\(T, 6\)"):
        f.run(np.zeros((0, 6)))
    with pytest.raises(hs.FilterError):
        f.reset([np.nan] * 6)
    assert np.array_equal(f.state, state)
