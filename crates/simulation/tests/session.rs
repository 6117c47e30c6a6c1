//! One session as one record (`simulation::session`): the soak's figures agree with the soak's
//! own report of the same seed, the record is deterministic, bad input is an error.

use controller::Config;
use simulation::SimulationSettings;
use simulation::session::{SessionWorld, run_session_record};
use simulation::soak::run_session;

#[test]
fn a_rapier_record_agrees_with_the_soaks_report() {
    let config = Config::builtin().unwrap();
    let settings = SimulationSettings::for_config(&config).unwrap();
    let (seed, duration) = (3, 10.0);
    let soak = run_session(config.clone(), settings.clone(), seed, duration, true).unwrap();
    let r =
        run_session_record(config, settings, seed, duration, SessionWorld::Rapier, true).unwrap();
    assert_eq!(r.world, "rapier");
    assert_eq!(r.steps, soak.steps);
    assert_eq!(r.recoveries, soak.recoveries);
    assert_eq!(r.pushes, soak.pushes);
    assert_eq!(r.failures, soak.failures);
    assert_eq!(r.fall_time_s, soak.fall_time_s);
    assert_eq!(r.fall_reason, soak.fall);
    assert_eq!(r.simulated_s, soak.duration_s);
    assert_eq!(r.min_cop_margin_m, Some(soak.min_cop_margin_m));
    assert_eq!(r.max_tilt_rad, soak.max_tilt_rad);
    // The record reads the observed base, the soak the world's measurement (the same pose
    // through another conversion): equal to well below a micrometre.
    assert!((r.distance_m - soak.distance_m).abs() < 1e-6, "{} {}", r.distance_m, soak.distance_m);
    assert!((0.0..=1.0).contains(&r.head_held_fraction), "{r:?}");
    assert!(r.steps > 0 && r.head_follow_ratio <= 1.0 && r.head_tracking_error_m >= 0.0, "{r:?}");
}

#[test]
fn a_kinematic_record_is_deterministic_and_consistent() {
    let config = Config::builtin().unwrap();
    let settings = SimulationSettings::default();
    let run = || {
        run_session_record(config.clone(), settings.clone(), 2, 20.0, SessionWorld::Kinematic, true)
            .unwrap()
    };
    let (a, b) = (run(), run());
    assert_eq!(a, b);
    assert_eq!((a.world, a.pushes, a.min_cop_margin_m), ("kinematic", 0, None));
    assert_eq!(a.ticks, 4000);
    // Step figures exist exactly when steps were made.
    assert_eq!(a.steps > 0, a.mean_step_length_m.is_finite());
    assert_eq!(a.steps > 0, a.mean_step_duration_s.is_finite());
    if a.steps > 0 {
        // A step lasts at least its single support (0.8 s) plus a double support (0.1 s).
        assert!(a.mean_step_duration_s >= 0.9, "{a:?}");
    }
}

#[test]
fn bad_session_input_is_an_error() {
    let config = Config::builtin().unwrap();
    for d in [0.0, -1.0, f64::NAN, 4000.0] {
        let r = run_session_record(
            config.clone(),
            SimulationSettings::default(),
            1,
            d,
            SessionWorld::Kinematic,
            false,
        );
        assert!(r.is_err(), "duration {d}");
    }
    assert!(SessionWorld::from_name("mujoco").is_err());
    assert_eq!(SessionWorld::from_name("rapier").unwrap(), SessionWorld::Rapier);
}
