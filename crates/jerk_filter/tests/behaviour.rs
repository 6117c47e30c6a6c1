//! The stop, input checking, settings and properties over random inputs.

use jerk_filter::{
    Discretization, FilterError, FilterSettings, Horizon, MinJerkFilter, min_jerk_position,
};
use proptest::prelude::*;

const MODES: [(Discretization, Horizon); 4] = [
    (Discretization::Paper, Horizon::Constant),
    (Discretization::Exact, Horizon::Constant),
    (Discretization::Paper, Horizon::Receding),
    (Discretization::Exact, Horizon::Receding),
];

fn filter(disc: Discretization, horizon: Horizon, axes: usize) -> MinJerkFilter {
    MinJerkFilter::new(FilterSettings { discretization: disc, horizon, axes, ..Default::default() })
        .unwrap()
}

#[test]
fn stop_from_full_speed_is_a_monotone_quintic_reaching_zero_at_stop_time() {
    // Default stop_time 0.25 s = 50 ticks. From rest at full speed the stop is the quintic
    // 1 → 0 in 0.25 s (Δt/T = 0.02): within 2.2e-2 (paper, measured 2.14e-2) or 2.1e-4 (exact,
    // measured 2.03e-4) of it, as in the accuracy tests.
    for (disc, horizon) in MODES {
        let mut f = filter(disc, horizon, 6);
        f.reset(&[1.0; 6]).unwrap();
        f.stop();
        let bound = if disc == Discretization::Paper { 2.2e-2 } else { 2.1e-4 };
        let mut previous = 1.0;
        for k in 1..=50 {
            assert!(!f.is_stopped(), "{disc:?}/{horizon:?}: stopped early at tick {k}");
            let x = f.step(&[1.0; 6]).unwrap()[0];
            assert!(
                x <= previous && x >= 0.0,
                "{disc:?}/{horizon:?}: tick {k}: {x} after {previous}"
            );
            let quintic = min_jerk_position(1.0, 0.0, k as f64 / 50.0);
            assert!((x - quintic).abs() < bound, "{disc:?}/{horizon:?}: tick {k}");
            previous = x;
        }
        assert!(f.is_stopped());
        assert!(f.state().iter().all(|q| *q == [0.0; 3]), "{:?}", f.state());
        // Holds zero while targets are zero...
        for _ in 0..10 {
            assert!(f.step(&[0.0; 6]).unwrap().iter().all(|&x| x == 0.0));
        }
        assert!(f.is_stopped());
        // ...and a non-zero target releases it (the paper's form moves x from the third tick).
        for _ in 0..3 {
            f.step(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).unwrap();
        }
        assert!(f.position()[2] > 0.0 && !f.is_stopped());
    }
}

#[test]
fn stop_time_rounds_up_to_the_next_tick_and_stop_is_idempotent() {
    for (disc, horizon) in MODES {
        let settings = FilterSettings::builder()
            .discretization(disc)
            .horizon(horizon)
            .stop_time(0.2512)
            .build()
            .unwrap();
        let mut f = MinJerkFilter::new(settings).unwrap();
        f.reset(&[-1.0; 6]).unwrap();
        for k in 1..=51 {
            f.stop(); // every tick, as a controller might: must not restart the countdown
            let x = f.step(&[1.0; 6]).unwrap()[0];
            assert_eq!(x == 0.0, k == 51, "{disc:?}/{horizon:?}: tick {k}: {x}");
        }
        assert!(f.is_stopped());
    }
}

#[test]
fn stop_at_rest_at_zero_is_immediate_and_reset_cancels_a_stop() {
    let mut f = filter(Discretization::Exact, Horizon::Constant, 2);
    f.stop();
    assert!(f.is_stopped());
    f.reset(&[0.5, 0.5]).unwrap();
    assert!(!f.is_stopped());
    f.stop();
    f.step(&[0.5, 0.5]).unwrap();
    f.reset(&[0.5, 0.5]).unwrap();
    assert_eq!(f.step(&[0.5, 0.5]).unwrap(), &[0.5, 0.5]);
}

fn assert_rejected(f: &mut MinJerkFilter, bad: &[f64], expected: FilterError) {
    let before = f.clone();
    assert_eq!(f.step(bad).unwrap_err(), expected);
    assert_eq!(f.reset(bad).unwrap_err(), expected);
    assert_eq!(f.state(), before.state());
    assert_eq!(f.position(), before.position());
    assert_eq!(f.is_stopped(), before.is_stopped());
    // Hidden state too: the rejected call must not change what comes next.
    let mut twin = before;
    for _ in 0..60 {
        assert_eq!(f.step(&[0.3, -0.7, 0.0]).unwrap(), twin.step(&[0.3, -0.7, 0.0]).unwrap());
    }
}

#[test]
fn bad_input_is_rejected_and_leaves_the_state_unchanged() {
    for (disc, horizon) in MODES {
        for stopping in [false, true] {
            let mut f = filter(disc, horizon, 3);
            for _ in 0..20 {
                f.step(&[1.0, -0.5, 0.2]).unwrap();
            }
            if stopping {
                f.stop();
                f.step(&[0.0; 3]).unwrap();
            }
            for (axis, value) in [(0, f64::NAN), (1, f64::INFINITY), (2, f64::NEG_INFINITY)] {
                let mut bad = [0.1, 0.2, 0.3];
                bad[axis] = value;
                let expected = FilterError::NonFinite { axis, value };
                if value.is_nan() {
                    // NaN != NaN, so compare the variant by hand.
                    let before = f.clone();
                    assert!(matches!(f.step(&bad), Err(FilterError::NonFinite { axis: 0, .. })));
                    assert!(matches!(f.reset(&bad), Err(FilterError::NonFinite { axis: 0, .. })));
                    assert_eq!(f.state(), before.state());
                } else {
                    assert_rejected(&mut f, &bad, expected);
                }
            }
            for len in [0, 2, 4, 6] {
                let bad = vec![0.0; len];
                assert_rejected(&mut f, &bad, FilterError::WrongLength { expected: 3, got: len });
            }
        }
    }
}

#[test]
fn defaults_are_as_documented() {
    let s = FilterSettings::default();
    assert_eq!(s.dt, 0.005);
    assert_eq!(s.duration, 5.0 / 6.0);
    assert_eq!(s.axes, 6);
    assert_eq!(s.discretization, Discretization::Exact);
    assert_eq!(s.horizon, Horizon::Constant);
    assert_eq!(s.stop_time, 0.25);
    let built = FilterSettings::builder()
        .dt(0.01)
        .duration(0.8)
        .axes(3)
        .discretization(Discretization::Paper)
        .horizon(Horizon::Receding)
        .stop_time(0.3)
        .build()
        .unwrap();
    let f = MinJerkFilter::new(built).unwrap();
    assert_eq!(*f.settings(), built);
    assert_eq!((built.dt, built.duration, built.axes, built.stop_time), (0.01, 0.8, 3, 0.3));
    assert_eq!(f.state(), &[[0.0; 3]; 3]);
}

#[test]
fn invalid_settings_are_refused() {
    let d = FilterSettings::default();
    for bad in [0.0, -0.005, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            MinJerkFilter::new(FilterSettings { dt: bad, ..d }),
            Err(FilterError::InvalidTimeStep(_))
        ));
        assert!(matches!(
            MinJerkFilter::new(FilterSettings { duration: bad, ..d }),
            Err(FilterError::InvalidDuration(_))
        ));
        assert!(matches!(
            MinJerkFilter::new(FilterSettings { stop_time: bad, ..d }),
            Err(FilterError::InvalidStopTime(_))
        ));
    }
    assert_eq!(
        MinJerkFilter::new(FilterSettings { axes: 0, ..d }).unwrap_err(),
        FilterError::NoAxes
    );
    assert!(matches!(
        MinJerkFilter::new(FilterSettings { duration: 0.004, ..d }),
        Err(FilterError::ShorterThanTick { name: "duration", .. })
    ));
    assert!(matches!(
        MinJerkFilter::new(FilterSettings { stop_time: 0.001, ..d }),
        Err(FilterError::ShorterThanTick { name: "stop_time", .. })
    ));
    let message = MinJerkFilter::new(FilterSettings {
        discretization: Discretization::Paper,
        duration: 0.02,
        ..d
    })
    .unwrap_err()
    .to_string();
    assert!(message.contains("unstable"), "{message}");
}

#[test]
fn receding_moves_restart_on_target_change_and_hold_at_the_end() {
    let s =
        FilterSettings { axes: 1, duration: 0.1, horizon: Horizon::Receding, ..Default::default() };
    let mut f = MinJerkFilter::new(s).unwrap();
    // Same target as the position: no movement.
    assert_eq!(f.step(&[0.0]).unwrap(), &[0.0]);
    for _ in 0..10 {
        f.step(&[1.0]).unwrap();
    }
    // Change mid-way: a new 20-tick move from the moving state, ending exactly on −1.
    for k in 1..=20 {
        let x = f.step(&[-1.0]).unwrap()[0];
        assert_eq!(x == -1.0, k == 20, "tick {k}: {x}");
    }
    for _ in 0..5 {
        assert_eq!(f.step(&[-1.0]).unwrap(), &[-1.0]);
    }
    assert_eq!(f.state()[0], [-1.0, 0.0, 0.0]);
}

/// Peak gain from |input| ≤ 1 to |output| of a linear filter: the l1 norm of its impulse
/// response, i.e. the total variation of its step response (here over 20 D).
fn peak_gain(disc: Discretization) -> f64 {
    let mut f = filter(disc, Horizon::Constant, 1);
    let mut previous = 0.0;
    let mut total = 0.0;
    for _ in 0..3400 {
        let x = f.step(&[1.0]).unwrap()[0];
        total += (x - previous).abs();
        previous = x;
    }
    total
}

#[test]
fn peak_gain_is_the_step_overshoot_of_the_model() {
    // The step response overshoots once and settles: TV = 1 + 2·overshoot + small ripples
    // (1.0361 exact, 1.0305 paper at D = 5/6 s). Checks that bounded input gives bounded output.
    for disc in [Discretization::Paper, Discretization::Exact] {
        let g = peak_gain(disc);
        assert!(g > 1.0 && g < 1.04, "{disc:?}: {g}");
    }
}

fn disc_strategy() -> impl Strategy<Value = Discretization> {
    prop_oneof![Just(Discretization::Paper), Just(Discretization::Exact)]
}

fn horizon_strategy() -> impl Strategy<Value = Horizon> {
    prop_oneof![Just(Horizon::Constant), Just(Horizon::Receding)]
}

/// Piecewise-constant commands in [−1, 1]: (value, ticks held).
fn command_strategy() -> impl Strategy<Value = Vec<(f64, usize)>> {
    prop::collection::vec((-1.0..=1.0f64, 1..80usize), 1..30)
}

fn expand(command: &[(f64, usize)]) -> Vec<f64> {
    command.iter().flat_map(|&(u, n)| std::iter::repeat_n(u, n)).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn bounded_input_gives_bounded_output(disc in disc_strategy(), command in command_strategy()) {
        let bound = peak_gain(disc) + 1e-12;
        let mut f = filter(disc, Horizon::Constant, 1);
        for u in expand(&command) {
            let x = f.step(&[u]).unwrap()[0];
            prop_assert!(x.abs() <= bound, "x = {} > {}", x, bound);
        }
    }

    #[test]
    fn constant_target_converges(
        disc in disc_strategy(),
        horizon in horizon_strategy(),
        command in command_strategy(),
        target in -1.0..=1.0f64,
    ) {
        let mut f = filter(disc, horizon, 1);
        for u in expand(&command) {
            f.step(&[u]).unwrap();
        }
        match horizon {
            // Slowest mode decays as exp(−2.68 t/D): 20 D gives ≪ 1e-9.
            Horizon::Constant => {
                for _ in 0..3400 {
                    f.step(&[target]).unwrap();
                }
                let [x, v, a] = f.state()[0];
                prop_assert!((x - target).abs() < 1e-9 && v.abs() < 1e-9 && a.abs() < 1e-9);
            }
            // A receding move ends exactly on the target after `duration` (167 ticks).
            Horizon::Receding => {
                for _ in 0..167 {
                    f.step(&[target]).unwrap();
                }
                prop_assert_eq!(f.state()[0], [target, 0.0, 0.0]);
            }
        }
    }

    #[test]
    fn axes_are_independent(
        disc in disc_strategy(),
        horizon in horizon_strategy(),
        first in command_strategy(),
        others in command_strategy(),
    ) {
        let first = expand(&first);
        let others = expand(&others);
        let mut alone = filter(disc, horizon, 1);
        let mut bank = filter(disc, horizon, 3);
        for (k, &u) in first.iter().enumerate() {
            let w = others[k % others.len()];
            let x = alone.step(&[u]).unwrap()[0];
            let xs = bank.step(&[u, w, -w]).unwrap();
            prop_assert_eq!(x.to_bits(), xs[0].to_bits());
            // Sign symmetry is exact in IEEE arithmetic.
            prop_assert_eq!(xs[1], -xs[2]);
        }
    }

    #[test]
    fn stop_reaches_exactly_zero_at_stop_time_from_any_state(
        disc in disc_strategy(),
        horizon in horizon_strategy(),
        command in command_strategy(),
    ) {
        let mut f = filter(disc, horizon, 1);
        for u in expand(&command) {
            f.step(&[u]).unwrap();
        }
        let at_rest_at_zero = f.state()[0] == [0.0; 3];
        f.stop();
        let mut peak: f64 = 0.0;
        for k in 1..=50 {
            let x = f.step(&[1.0]).unwrap()[0];
            peak = peak.max(x.abs());
            prop_assert_eq!(f.is_stopped(), k == 50 || at_rest_at_zero);
        }
        prop_assert_eq!(f.state()[0], [0.0; 3]);
        // As in `stop_from_a_moving_state_stays_bounded` (worst measured there 1.0162).
        prop_assert!(peak < 1.02, "peak {}", peak);
    }
}

#[test]
fn stop_from_a_moving_state_stays_bounded() {
    // The stop is the min-jerk path from the current state, so a fast-moving output first carries
    // on. Sweep the worst kind of command (full scale one way, then the other, then stop) over
    // both switching times. Measured on the full grid (every n1 < 400, n2 < 200; this test
    // uses a coarser one): |x| ≤ 1.0162 at any time (the filter's own step overshoot), rise
    // above |x| at the stop request ≤ 0.157 in constant mode and ≤ 0.2295 in receding mode
    // (stopped mid-move at full rate).
    for (disc, horizon) in MODES {
        let (mut peak, mut rise) = (0.0f64, 0.0f64);
        for n1 in (1..400).step_by(6) {
            for n2 in (1..200).step_by(4) {
                let mut f = filter(disc, horizon, 1);
                for _ in 0..n1 {
                    f.step(&[-1.0]).unwrap();
                }
                for _ in 0..n2 {
                    f.step(&[1.0]).unwrap();
                }
                let start = f.position()[0].abs();
                f.stop();
                for _ in 0..50 {
                    let x = f.step(&[0.0]).unwrap()[0].abs();
                    peak = peak.max(x);
                    rise = rise.max(x - start);
                }
                assert!(f.is_stopped());
            }
        }
        let rise_bound = if horizon == Horizon::Receding { 0.235 } else { 0.16 };
        assert!(peak < 1.02 && rise < rise_bound, "{disc:?}/{horizon:?}: {peak} {rise}");
    }
}
