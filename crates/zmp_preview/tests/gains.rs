//! Preview gains: Riccati residual, an independent scipy solution, published shape, closed
//! forms, closed-loop tracking of a ZMP step, bad settings.

use std::collections::BTreeMap;

use nalgebra::{Matrix4, Vector3, Vector4};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use zmp_preview::{CartTable, PreviewError, PreviewGains, PreviewSettings};

/// One case of `tests/reference/preview_gains_scipy.csv`.
#[derive(Default)]
struct Case {
    values: BTreeMap<(String, usize), f64>,
}

impl Case {
    fn get(&self, quantity: &str, index: usize) -> f64 {
        self.values[&(quantity.to_string(), index)]
    }
    fn all(&self, quantity: &str) -> Vec<f64> {
        self.values.iter().filter(|((q, _), _)| q == quantity).map(|(_, v)| *v).collect()
    }
}

/// Parses the committed scipy reference: `case,quantity,index,value` lines, `#` comments.
fn scipy_reference() -> BTreeMap<String, Case> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference/preview_gains_scipy.csv");
    let text = std::fs::read_to_string(path).expect("reference file is committed");
    let mut cases: BTreeMap<String, Case> = BTreeMap::new();
    for line in text.lines().filter(|l| !l.is_empty() && !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 4, "bad line {line}");
        let value: f64 = f[3].parse().expect("number");
        let index: usize = f[2].parse().expect("index");
        cases.entry(f[0].to_string()).or_default().values.insert((f[1].to_string(), index), value);
    }
    cases
}

fn settings_of(case: &Case) -> PreviewSettings {
    PreviewSettings::builder()
        .com_height(case.get("com_height", 0))
        .dt(case.get("dt", 0))
        .preview_steps(case.get("preview_steps", 0) as usize)
        .q(case.get("q", 0))
        .r(case.get("r", 0))
        .gravity(case.get("gravity", 0))
        .build()
        .unwrap()
}

/// Largest relative difference between the Rust and scipy gains. Measured (worst of the two
/// cases): Gi 1.1e-11, Gx 5.3e-12, Gp 5.7e-12 (relative to max |Gp|), P 1.2e-12 (relative to
/// its largest entry).
const SCIPY_TOLERANCE: f64 = 1e-9;

#[test]
fn gains_match_scipy_solve_discrete_are() {
    let cases = scipy_reference();
    assert!(cases.len() >= 2, "expected at least two reference cases");
    assert!(cases.contains_key("hrp2_default"));
    for (name, case) in &cases {
        let settings = settings_of(case);
        if name == "hrp2_default" {
            assert_eq!(
                settings,
                PreviewSettings::default(),
                "reference case drifted from defaults"
            );
        }
        let g = PreviewGains::compute(&settings).unwrap();
        let rel = |a: f64, b: f64, scale: f64| (a - b).abs() / scale;
        assert!(rel(g.gi, case.get("gi", 0), g.gi.abs()) < SCIPY_TOLERANCE, "{name} gi {}", g.gi);
        for i in 0..3 {
            let r = case.get("gx", i);
            assert!(
                rel(g.gx[i], r, r.abs()) < SCIPY_TOLERANCE,
                "{name} gx[{i}] {} vs {r}",
                g.gx[i]
            );
        }
        let gp_ref = case.all("gp");
        assert_eq!(gp_ref.len(), g.gp.len(), "{name}: preview length");
        let gp_scale = gp_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (j, (a, b)) in g.gp.iter().zip(&gp_ref).enumerate() {
            assert!(rel(*a, *b, gp_scale) < SCIPY_TOLERANCE, "{name} gp({}) {a} vs {b}", j + 1);
        }
        let p_ref = Matrix4::from_row_slice(&case.all_p());
        assert!((g.p - p_ref).amax() / p_ref.amax() < SCIPY_TOLERANCE, "{name} P {}", g.p);
    }
}

impl Case {
    /// P row-major, ordered by index.
    fn all_p(&self) -> Vec<f64> {
        (0..16).map(|i| self.get("p", i)).collect()
    }
}

/// The doubling algorithm reaches the DARE to a relative residual of 2.5e-14 for the defaults.
#[test]
fn riccati_residual_is_tight() {
    let g = PreviewGains::compute(&PreviewSettings::default()).unwrap();
    assert!(g.residual() < 1e-12, "residual {:e}", g.residual());
    assert!(g.riccati_iterations < 30, "{} iterations", g.riccati_iterations);
    // P is symmetric positive definite.
    assert!((g.p - g.p.transpose()).amax() == 0.0);
    assert!(g.p.cholesky().is_some());
    // A perturbed P has a clearly larger residual: the residual measures something.
    let mut bad = g.clone();
    bad.p[(0, 0)] *= 1.0 + 1e-6;
    assert!(bad.residual() > 1e3 * g.residual());
}

/// Kajita et al. 2003 (Fig. of the preview gain for z_c = 0.814 m, Δt = 5 ms, Q = 1,
/// R = 1e-6): Gp is negative (a future ZMP ahead pulls the CoM forward), largest in the first
/// tenths of a second and decayed to practically zero by 1.6 s, which is why N = 320 suffices.
#[test]
fn preview_gain_has_the_published_shape() {
    let g = PreviewGains::compute(&PreviewSettings::default()).unwrap();
    assert!((g.gp[0] + g.gi).abs() < 1e-12 * g.gi, "Gp(1) = −Gi by construction");
    assert!(g.gi > 0.0 && g.gx.iter().all(|&v| v > 0.0));
    assert!(g.gp.iter().all(|&v| v < 0.0), "all preview gains negative");
    let (peak_j, peak) =
        g.gp.iter()
            .enumerate()
            .fold((0, 0.0f64), |(bj, b), (j, &v)| if v.abs() > b { (j, v.abs()) } else { (bj, b) });
    assert!(peak_j < 20, "peak at {} s", peak_j as f64 * 0.005);
    // Monotone decay after the peak, below 1 % of the peak at 1.6 s (measured 0.43 %).
    assert!(g.gp[peak_j..].windows(2).all(|w| w[1].abs() <= w[0].abs()));
    assert!(g.gp[319].abs() < 0.01 * peak, "Gp(320) = {}", g.gp[319]);
    assert!(g.gp[199].abs() < 0.05 * peak, "Gp(200) = {}", g.gp[199]);
}

/// Standing still on a constant reference must need no jerk once the integral is zero, so the
/// full preview sum equals −Gx[0]: Gx[0] + Σ_{j≥1} Gp(j) = 0 (measured 1e-11 relative with a
/// 20 s horizon).
#[test]
fn preview_gains_sum_to_minus_position_gain() {
    let g = PreviewGains::compute(&PreviewSettings { preview_steps: 4000, ..Default::default() })
        .unwrap();
    let sum: f64 = g.gp.iter().sum();
    assert!(((g.gx[0] + sum) / g.gx[0]).abs() < 1e-9, "Gx0 {} ΣGp {sum}", g.gx[0]);
    // Truncated at 1.6 s the sum is short by a fraction of a percent only.
    let short: f64 = g.gp[..320].iter().sum();
    assert!(((g.gx[0] + short) / g.gx[0]).abs() < 0.01);
}

fn augmented(s: &PreviewSettings) -> (Matrix4<f64>, Vector4<f64>) {
    let m = s.cart_table();
    let (a, b, c) = (m.a(), m.b(), m.c());
    let mut at = Matrix4::zeros();
    at[(0, 0)] = 1.0;
    at.fixed_view_mut::<1, 3>(0, 1).copy_from(&(c * a));
    at.fixed_view_mut::<3, 3>(1, 1).copy_from(&a);
    (at, Vector4::new((c * b)[0], b[0], b[1], b[2]))
}

fn closed_loop_radius(g: &PreviewGains) -> f64 {
    let (at, bt) = augmented(g.settings());
    let k = nalgebra::RowVector4::new(g.gi, g.gx[0], g.gx[1], g.gx[2]);
    let acl = at - bt * k;
    acl.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, f64::max)
}

#[test]
fn closed_loop_is_stable() {
    let g = PreviewGains::compute(&PreviewSettings::default()).unwrap();
    let rho = closed_loop_radius(&g);
    assert!(rho < 0.999 && rho > 0.5, "spectral radius {rho}");
}

/// The preview law implemented here from the public gains, on a ZMP step of 0.1 m at t = 3 s:
/// the CoM starts moving before the step (preview), the ZMP error stays small and the CoM
/// converges on the new ZMP.
#[test]
fn tracks_a_zmp_step() {
    let s = PreviewSettings::default();
    let g = PreviewGains::compute(&s).unwrap();
    let m: CartTable = s.cart_table();
    let step_at = 600usize;
    let p_ref = |k: usize| if k >= step_at { 0.1 } else { 0.0 };
    let mut x = Vector3::zeros();
    let mut sum_e = 0.0;
    let mut max_err_before = 0.0f64;
    let mut max_err_after_2s = 0.0f64;
    let mut max_err = 0.0f64;
    let mut moved_early = false;
    for k in 0..2000 {
        let e = m.zmp(&x) - p_ref(k);
        sum_e += e;
        max_err = max_err.max(e.abs());
        if k < step_at {
            max_err_before = max_err_before.max(e.abs());
            moved_early |= x[0] > 0.001;
        } else if k >= step_at + 400 {
            max_err_after_2s = max_err_after_2s.max(e.abs());
        }
        let preview: f64 = (1..=g.gp.len()).map(|j| g.gp[j - 1] * p_ref(k + j)).sum();
        let u = -g.gi * sum_e - (g.gx[0] * x[0] + g.gx[1] * x[1] + g.gx[2] * x[2]) - preview;
        x = m.step(&x, u);
    }
    assert!(moved_early, "the CoM must move before the step is reached");
    // The cart-table ZMP is continuous, so it cannot follow the jump; it leads it (first
    // backwards, to accelerate the CoM). Measured: 0.0381 m before the step, 0.0381 m overall,
    // 3.1e-9 m from 2 s after the step on; final CoM error 1.4e-12 m.
    assert!(max_err_before < 0.045, "{max_err_before}");
    assert!(max_err < 0.045, "{max_err}");
    assert!(max_err_after_2s < 1e-6, "{max_err_after_2s}");
    assert!((x[0] - 0.1).abs() < 1e-6 && x[1].abs() < 1e-6, "{x}");
}

#[test]
fn bad_settings_are_rejected() {
    let d = PreviewSettings::default();
    let cases: Vec<(PreviewSettings, &str)> = vec![
        (PreviewSettings { com_height: 0.0, ..d }, "com_height"),
        (PreviewSettings { com_height: -0.8, ..d }, "com_height"),
        (PreviewSettings { com_height: f64::NAN, ..d }, "com_height"),
        (PreviewSettings { dt: 0.0, ..d }, "dt"),
        (PreviewSettings { dt: f64::INFINITY, ..d }, "dt"),
        (PreviewSettings { preview_steps: 0, ..d }, "preview_steps"),
        (
            PreviewSettings { preview_steps: zmp_preview::MAX_PREVIEW_STEPS + 1, ..d },
            "preview_steps",
        ),
        (PreviewSettings { r: 0.0, ..d }, "r"),
        (PreviewSettings { r: -1e-6, ..d }, "r"),
        (PreviewSettings { q: -1.0, ..d }, "q"),
        (PreviewSettings { q: 0.0, ..d }, "q"),
        (PreviewSettings { gravity: 0.0, ..d }, "gravity"),
        (PreviewSettings { gravity: f64::NAN, ..d }, "gravity"),
        (PreviewSettings { riccati_tolerance: 0.0, ..d }, "riccati_tolerance"),
        (PreviewSettings { riccati_max_iterations: 0, ..d }, "riccati_max_iterations"),
    ];
    for (s, field) in cases {
        match s.into_builder().build() {
            Err(PreviewError::InvalidSetting { name, .. }) => assert_eq!(name, field),
            other => panic!("builder, {field}: expected InvalidSetting, got {other:?}"),
        }
        match PreviewGains::compute(&s) {
            Err(PreviewError::InvalidSetting { name, .. }) => assert_eq!(name, field),
            other => panic!("{field}: expected InvalidSetting, got {other:?}"),
        }
    }
}

#[test]
fn riccati_not_converging_is_an_error() {
    let s = PreviewSettings { riccati_max_iterations: 3, ..Default::default() };
    match PreviewGains::compute(&s) {
        Err(PreviewError::RiccatiNotConverged { iterations: 3, change }) => {
            assert!(change > s.riccati_tolerance);
            let msg = PreviewGains::compute(&s).unwrap_err().to_string();
            assert!(msg.contains("did not converge"), "{msg}");
        }
        other => panic!("expected RiccatiNotConverged, got {other:?}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(20030914),
        ..ProptestConfig::default()
    })]

    /// Across heights, periods and weights the solution satisfies its equation, the loop is
    /// stable and Gp(1) = −Gi.
    #[test]
    fn gains_are_sound_over_the_parameter_range(
        zc in 0.3f64..1.2,
        dt in 0.002f64..0.02,
        log_r in -8.0f64..-3.0,
        q in 0.1f64..10.0,
    ) {
        let s = PreviewSettings::builder()
            .com_height(zc).dt(dt).r(10f64.powf(log_r)).q(q).preview_steps(50).build().unwrap();
        let g = PreviewGains::compute(&s).unwrap();
        prop_assert!(g.residual() < 1e-10, "residual {:e}", g.residual());
        prop_assert!(closed_loop_radius(&g) < 1.0);
        prop_assert!((g.gp[0] + g.gi).abs() < 1e-12 * g.gi.abs());
    }
}
