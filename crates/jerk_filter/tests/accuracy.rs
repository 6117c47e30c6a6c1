//! Accuracy against independent references: the closed-form quintic, a fine RK4 solution of the
//! continuous ODE, the analytic lag and the eigenvalues of the paper's matrix.

use jerk_filter::{
    Discretization, FilterError, FilterSettings, Horizon, MinJerkFilter, PAPER_STABILITY_LIMIT,
    min_jerk_position,
};
use nalgebra::Matrix3;

const BOTH: [Discretization; 2] = [Discretization::Paper, Discretization::Exact];

/// Largest |x − quintic| over a receding move x0 → xf of `ticks` ticks, relative to |xf − x0|.
/// Output k is compared with the quintic at t = (k + 1)Δt, the time it belongs to.
fn receding_error(disc: Discretization, dt: f64, ticks: usize, x0: f64, xf: f64) -> f64 {
    let duration = ticks as f64 * dt;
    let settings = FilterSettings::builder()
        .axes(1)
        .dt(dt)
        .duration(duration)
        .horizon(Horizon::Receding)
        .discretization(disc)
        .build()
        .unwrap();
    let mut filter = MinJerkFilter::new(settings).unwrap();
    filter.reset(&[x0]).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..ticks {
        let x = filter.step(&[xf]).unwrap()[0];
        let tau = (k + 1) as f64 * dt / duration;
        worst = worst.max((x - min_jerk_position(x0, xf, tau)).abs() / (xf - x0).abs());
    }
    // The move ends on its last tick, exactly at rest on the target.
    assert_eq!(filter.state()[0], [xf, 0.0, 0.0], "{disc:?}: move must end at rest on target");
    worst
}

#[test]
fn receding_paper_form_follows_the_quintic_to_first_order() {
    // Unit move in 0.5 s at 5 ms (Δt/T = 0.01). The paper's form is first order: its error is
    // about 1.05·Δt/T (measured 1.0499e-2 here, 5.205e-3 at Δt/2), so bound just above it.
    let e1 = receding_error(Discretization::Paper, 0.005, 100, 0.0, 1.0);
    let e2 = receding_error(Discretization::Paper, 0.0025, 200, 0.0, 1.0);
    assert!(e1 < 1.06e-2, "error {e1:e}");
    assert!(e2 < 5.3e-3, "error {e2:e}");
    let order = (e1 / e2).log2();
    assert!((order - 1.0).abs() < 0.05, "observed order {order}");
    // Same relative error for any start and end (the filter is linear and shift-invariant).
    let e3 = receding_error(Discretization::Paper, 0.005, 100, 0.3, -1.2);
    assert!((e3 - e1).abs() < 1e-12, "{e3:e} vs {e1:e}");
}

#[test]
fn receding_exact_form_follows_the_quintic_to_second_order() {
    // Mid-tick D makes the exact form second order: error about 0.51·(Δt/T)² (measured 5.078e-5
    // at Δt/T = 0.01, 1.270e-5 at 0.005), bound just above it.
    let e1 = receding_error(Discretization::Exact, 0.005, 100, 0.0, 1.0);
    let e2 = receding_error(Discretization::Exact, 0.0025, 200, 0.0, 1.0);
    assert!(e1 < 5.2e-5, "error {e1:e}");
    assert!(e2 < 1.3e-5, "error {e2:e}");
    let order = (e1 / e2).log2();
    assert!((order - 2.0).abs() < 0.05, "observed order {order}");
    let e3 = receding_error(Discretization::Exact, 0.005, 100, 0.3, -1.2);
    assert!((e3 - e1).abs() < 1e-12, "{e3:e} vs {e1:e}");
}

#[test]
fn receding_paper_form_stays_sane_for_moves_of_a_few_ticks() {
    // Over the last ticks of a move Δt/D exceeds 11/54; iterating the printed matrix there would
    // overshoot (to 2.2 for a 3-tick move), so those ticks take the exact step. Measured worst
    // overshoot over 2..=40 ticks: 1.14 % (8 ticks); the bound leaves a little room.
    for ticks in 2..=40 {
        let dt = 0.005;
        let settings = FilterSettings::builder()
            .axes(1)
            .duration(ticks as f64 * dt)
            .horizon(Horizon::Receding)
            .discretization(Discretization::Paper)
            .build()
            .unwrap();
        let mut filter = MinJerkFilter::new(settings).unwrap();
        for k in 0..ticks {
            let x = filter.step(&[1.0]).unwrap()[0];
            assert!((-1e-12..=1.015).contains(&x), "{ticks}-tick move, tick {k}: x = {x}");
        }
        assert_eq!(filter.state()[0], [1.0, 0.0, 0.0]);
    }
}

/// Continuous model q' = Fq + G u by RK4 with `sub` sub-steps per tick, u held over each tick.
/// Returns x at the end of every tick.
fn rk4_constant(d: f64, dt: f64, sub: usize, targets: &[f64]) -> Vec<f64> {
    let f = |q: [f64; 3], u: f64| {
        [q[1], q[2], 60.0 / d.powi(3) * (u - q[0]) - 36.0 / d.powi(2) * q[1] - 9.0 / d * q[2]]
    };
    let add =
        |q: [f64; 3], k: [f64; 3], s: f64| [q[0] + s * k[0], q[1] + s * k[1], q[2] + s * k[2]];
    let h = dt / sub as f64;
    let mut q = [0.0; 3];
    let mut out = Vec::with_capacity(targets.len());
    for &u in targets {
        for _ in 0..sub {
            let k1 = f(q, u);
            let k2 = f(add(q, k1, h / 2.0), u);
            let k3 = f(add(q, k2, h / 2.0), u);
            let k4 = f(add(q, k3, h), u);
            for i in 0..3 {
                q[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        out.push(q[0]);
    }
    out
}

/// A rate command a user might give over 3 s: full-speed steps, a reversal and a sampled sine.
fn command(dt: f64) -> Vec<f64> {
    (0..(3.0 / dt).round() as usize)
        .map(|k| {
            let t = k as f64 * dt;
            match t {
                t if t < 0.5 => 1.0,
                t if t < 1.0 => -1.0,
                t if t < 1.3 => 0.0,
                t => (7.0 * t).sin(),
            }
        })
        .collect()
}

fn constant_error(disc: Discretization, dt: f64) -> f64 {
    let settings = FilterSettings { axes: 1, dt, discretization: disc, ..Default::default() };
    let mut filter = MinJerkFilter::new(settings).unwrap();
    let targets = command(dt);
    let reference = rk4_constant(settings.duration, dt, 50, &targets);
    targets
        .iter()
        .zip(&reference)
        .map(|(&u, &r)| (filter.step(&[u]).unwrap()[0] - r).abs())
        .fold(0.0, f64::max)
}

#[test]
fn constant_exact_form_samples_the_continuous_model() {
    // RK4 at Δt/50 is accurate to ~1e-14 here; the hold discretisation is exact, so only rounding
    // and the RK4 error remain (measured 5.0e-15).
    let e = constant_error(Discretization::Exact, 0.005);
    assert!(e < 1e-13, "error {e:e}");
}

#[test]
fn constant_paper_form_is_first_order_close_to_the_continuous_model() {
    // First-order error: measured 1.6925e-2 at 5 ms and 8.40e-3 at 2.5 ms for this full-scale
    // command (most of it is the paper form's extra half tick of lag on the steep flanks).
    let e1 = constant_error(Discretization::Paper, 0.005);
    let e2 = constant_error(Discretization::Paper, 0.0025);
    assert!(e1 < 1.7e-2, "error {e1:e}");
    let order = (e1 / e2).log2();
    assert!((order - 1.0).abs() < 0.05, "observed order {order}");
}

/// Steady delay of the ramp response, s: after settling, y_k = c(kΔt − L).
fn measured_lag(settings: FilterSettings) -> f64 {
    let mut filter = MinJerkFilter::new(FilterSettings { axes: 1, ..settings }).unwrap();
    let ticks = (20.0 * settings.duration / settings.dt) as usize;
    let slope = 0.8;
    let mut lag = f64::NAN;
    for k in 0..ticks {
        let t = k as f64 * settings.dt;
        lag = t - filter.step(&[slope * t]).unwrap()[0] / slope;
    }
    lag
}

#[test]
fn default_lag_matches_the_paper_and_the_analytic_value() {
    for disc in BOTH {
        let settings = FilterSettings { discretization: disc, ..Default::default() };
        let lag = measured_lag(settings);
        // Analytic: 0.6·D − Δt (paper; exact formula), 0.6·D − Δt/2 + ε (exact form;
        // ε ≈ −Δt⁴/(12D³) = −9e-11 s).
        let analytic = 0.6 * 5.0 / 6.0 - if disc == Discretization::Exact { 0.0025 } else { 0.005 };
        assert!((lag - analytic).abs() < 1e-9, "{disc:?}: lag {lag} vs {analytic}");
        assert!((settings.lag() - analytic).abs() < 1e-15);
        // The paper: about 500 ms. Within one 5 ms tick.
        assert!((lag - 0.5).abs() <= 0.005, "{disc:?}: lag {lag}");
    }
    // The law holds for other D. ε of the exact form comes from the hold's aliasing; measured
    // −5.19e-8, −1.93e-9, −1.56e-11 s at D = 0.1, 0.3, 1.5 s, i.e. −Δt⁴/(12D³) to 0.3 %.
    let dt: f64 = 0.005;
    for d in [0.1, 0.3, 1.5] {
        let exact = measured_lag(FilterSettings { duration: d, ..Default::default() });
        let bound = dt.powi(4) / (10.0 * d.powi(3));
        assert!((exact - (0.6 * d - dt / 2.0)).abs() < bound, "D = {d}: lag {exact}");
        let s = FilterSettings {
            duration: d,
            discretization: Discretization::Paper,
            ..Default::default()
        };
        let paper = measured_lag(s);
        assert!((paper - (0.6 * d - dt)).abs() < 1e-9, "D = {d}: lag {paper}");
    }
}

/// The paper's A for Δt/D = r in the scaled state [x, vD, aD²] (same eigenvalues).
fn paper_matrix(r: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, r, r * r, 0.0, 1.0, r, -60.0 * r, -36.0 * r, 1.0 - 9.0 * r)
}

fn spectral_radius(m: Matrix3<f64>) -> f64 {
    m.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, f64::max)
}

#[test]
fn paper_form_is_stable_exactly_below_eleven_over_fifty_four() {
    let limit = PAPER_STABILITY_LIMIT;
    assert_eq!(limit, 11.0 / 54.0);
    for i in 1..1000 {
        let r = limit * i as f64 / 1000.0;
        assert!(spectral_radius(paper_matrix(r)) < 1.0, "r = {r}");
    }
    assert!((spectral_radius(paper_matrix(limit)) - 1.0).abs() < 1e-9);
    for r in [limit * (1.0 + 1e-6), 0.21, 0.25, 0.5, 1.0] {
        assert!(spectral_radius(paper_matrix(r)) > 1.0, "r = {r}");
    }
}

#[test]
fn unstable_paper_settings_are_refused_and_stable_ones_converge() {
    let dt = 0.005;
    let base =
        FilterSettings { axes: 1, discretization: Discretization::Paper, ..Default::default() };
    let at_limit = FilterSettings { duration: dt / PAPER_STABILITY_LIMIT, ..base };
    assert!(matches!(MinJerkFilter::new(at_limit), Err(FilterError::UnstablePaperForm { .. })));
    assert!(matches!(
        MinJerkFilter::new(FilterSettings { duration: 0.02, ..base }),
        Err(FilterError::UnstablePaperForm { .. })
    ));
    // The exact form and the receding paper form accept the same D.
    assert!(
        MinJerkFilter::new(FilterSettings { discretization: Discretization::Exact, ..at_limit })
            .is_ok()
    );
    assert!(MinJerkFilter::new(FilterSettings { horizon: Horizon::Receding, ..at_limit }).is_ok());
    // Just inside the limit the iteration is slow to settle but it does converge.
    let mut filter = MinJerkFilter::new(FilterSettings {
        duration: dt / (0.999 * PAPER_STABILITY_LIMIT),
        ..base
    })
    .unwrap();
    for _ in 0..40_000 {
        filter.step(&[1.0]).unwrap();
    }
    assert!((filter.position()[0] - 1.0).abs() < 1e-9, "{:?}", filter.state());
}

#[test]
fn paper_form_uses_the_printed_dt_squared() {
    // From rest at x = 1 with target 0: tick 1 gives a = −60Δt/D³; tick 2 gives x = 1 + Δt²·a
    // (the printed Δt², not Δt²/2) and v = Δt·a.
    let (dt, d) = (0.005, 0.5);
    let mut filter = MinJerkFilter::new(FilterSettings {
        axes: 1,
        duration: d,
        discretization: Discretization::Paper,
        ..Default::default()
    })
    .unwrap();
    filter.reset(&[1.0]).unwrap();
    filter.step(&[0.0]).unwrap();
    let a1 = -60.0 * dt / d.powi(3);
    assert_eq!(filter.state()[0], [1.0, 0.0, a1]);
    filter.step(&[0.0]).unwrap();
    let [x, v, a] = filter.state()[0];
    assert!((x - (1.0 + dt * dt * a1)).abs() < 1e-15);
    assert!((v - dt * a1).abs() < 1e-15);
    assert!((a - (-60.0 * dt / d.powi(3) + (1.0 - 9.0 * dt / d) * a1)).abs() < 1e-12);
}

#[test]
fn closed_form_quintic_has_its_boundary_values() {
    assert_eq!(min_jerk_position(0.2, 1.4, 0.0), 0.2);
    assert!((min_jerk_position(0.2, 1.4, 1.0) - 1.4).abs() < 1e-15);
    assert!((min_jerk_position(0.0, 1.0, 0.5) - 0.5).abs() < 1e-15);
    // 10τ³ − 15τ⁴ + 6τ⁵ at τ = 0.25: 0.15625 − 0.05859375 + 0.005859375.
    assert!((min_jerk_position(0.0, 2.0, 0.25) - 2.0 * 0.103515625).abs() < 1e-15);
    assert_eq!(min_jerk_position(0.0, 1.0, 1.5), 1.0);
    assert_eq!(min_jerk_position(0.0, 1.0, -0.5), 0.0);
}
