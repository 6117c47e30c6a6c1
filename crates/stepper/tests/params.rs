//! Parameters: defaults, the `[stepping]` table of a robot config, validation, gait fit.

use stepper::{Stepper, StepperError, StepperParams};
use zmp_preview::GaitSettings;

const HRP2C: &str = include_str!("../../../models/hrp2c/hrp2c.toml");

#[test]
fn hrp2c_config_gives_the_papers_values() {
    let p = StepperParams::from_toml_str(HRP2C).unwrap();
    assert_eq!(p.safe_radius, 0.07);
    assert_eq!((p.alpha_x, p.alpha_y, p.beta_x, p.beta_y), (0.15, 0.20, 0.05, 0.05));
    assert!((p.yaw_limit - 40.0 * std::f64::consts::PI / 180.0).abs() < 1e-15);
    assert_eq!(p.recovery_feet_distance, 0.20);
    // From `[feet]`.
    assert_eq!((p.sole_length, p.sole_width), (0.23, 0.14));
    // hrp2c's own reach (its swing leg straightens beyond 0.32 m at walking height); the
    // rest at its default, and the defaults are the config's values.
    assert_eq!(p.max_reach, 0.32);
    assert_eq!(p, StepperParams::default().max_reach(0.32));
    assert!(Stepper::new(p).is_ok());
}

#[test]
fn keys_override_defaults_with_degrees_converted() {
    let text = "
        name = \"other\"
        [feet]
        length = 0.25
        width = 0.15
        extra = 1            # [feet] belongs to wbik: not checked here
        [stepping]
        safe_radius = 0.08
        yaw_limit_deg = 30
        lean_limit_deg = 12
        max_step_yaw_deg = 35.0
        rotation_done_yaw_deg = 5.0
        turn_rate_settled_deg = 3.0
        turn_wait = 2.0
        stop_time = 0.3
        max_recovery_steps = 6
        knee_radius = 0.05
    ";
    let p = StepperParams::from_toml_str(text).unwrap();
    assert_eq!(p.safe_radius, 0.08);
    assert!((p.yaw_limit - 30f64.to_radians()).abs() < 1e-15);
    assert!((p.lean_limit - 12f64.to_radians()).abs() < 1e-15);
    assert!((p.max_step_yaw - 35f64.to_radians()).abs() < 1e-15);
    assert!((p.rotation_done_yaw - 5f64.to_radians()).abs() < 1e-15);
    assert!((p.turn_rate_settled - 3f64.to_radians()).abs() < 1e-15);
    assert_eq!((p.turn_wait, p.stop_time, p.max_recovery_steps), (2.0, 0.3, 6));
    assert_eq!((p.sole_length, p.sole_width, p.knee_radius), (0.25, 0.15, 0.05));
}

#[test]
fn bad_configs_are_errors() {
    let config = |e: Result<StepperParams, StepperError>| match e {
        Err(StepperError::Config(m)) => m,
        other => panic!("{other:?}"),
    };
    let m = config(StepperParams::from_toml_str("[stepping]\nsafe_radiuss = 0.07\n"));
    assert!(m.contains("safe_radiuss"), "{m}");
    let m = config(StepperParams::from_toml_str("name = \"x\"\n[feet]\nlength = 0.2\n"));
    assert!(m.contains("[stepping]"), "{m}");
    config(StepperParams::from_toml_str("[stepping]\nsafe_radius = \"wide\"\n"));
    config(StepperParams::from_toml_str("[stepping]\nmax_recovery_steps = -1\n"));
    config(StepperParams::from_toml_str("[stepping\n"));
    assert!(matches!(
        StepperParams::from_toml_str("[stepping]\nsafe_radius = -0.07\n"),
        Err(StepperError::InvalidParameter { name: "safe_radius", .. })
    ));
    assert!(matches!(
        StepperParams::from_toml_str("[stepping]\nalpha_x = nan\n"),
        Err(StepperError::InvalidParameter { name: "alpha_x", .. })
    ));
}

#[test]
fn validation_rules() {
    let d = StepperParams::default;
    let name = |p: StepperParams| match p.validate() {
        Err(StepperError::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(d().validate(), Ok(()));
    assert_eq!(name(d().stop_time(0.0)), "stop_time");
    assert_eq!(name(d().beta_x(-0.1)), "beta_x");
    assert_eq!(name(d().knee_forward(f64::INFINITY)), "knee_forward");
    assert_eq!(name(d().yaw_limit(4.0)), "yaw_limit");
    assert_eq!(name(d().rotation_done_yaw(1.0)), "rotation_done_yaw");
    assert_eq!(name(d().stop_timeout(0.1)), "stop_timeout");
    assert_eq!(name(d().min_step_scale(1.5)), "min_step_scale");
    assert_eq!(name(d().alpha_y(0.145)), "alpha_y");
    assert_eq!(name(d().recovery_feet_distance(0.15)), "recovery_feet_distance");
    assert_eq!(name(d().turn_width(0.12)), "turn_width");
    assert_eq!(name(d().max_reach(0.24)), "max_reach");
    assert_eq!(name(d().max_recovery_steps(1)), "max_recovery_steps");
    assert!(Stepper::new(d().safe_radius(f64::NAN)).is_err());
    // Zero is allowed where documented.
    assert_eq!(d().beta_x(0.0).beta_y(0.0).side_step(0.0).sole_margin(0.0).validate(), Ok(()));
}

#[test]
fn step_scales() {
    let d = StepperParams::default;
    assert_eq!(d().step_scales().collect::<Vec<_>>(), vec![1.0, 0.75, 0.5, 0.25]);
    assert_eq!(d().min_step_scale(0.5).step_scales().collect::<Vec<_>>(), vec![1.0, 0.75, 0.5]);
    assert_eq!(d().min_step_scale(1.0).step_scales().collect::<Vec<_>>(), vec![1.0]);
}

#[test]
fn defaults_fit_the_default_gait() {
    let p = StepperParams::default();
    assert_eq!(p.check_gait(&GaitSettings::default()), Ok(()));
    let short = GaitSettings { max_step_length: 0.3, ..Default::default() };
    assert!(matches!(p.check_gait(&short), Err(StepperError::IncompatibleGait(_))));
    let stiff = GaitSettings { max_relative_yaw: 0.5, ..Default::default() };
    assert!(p.check_gait(&stiff).is_err());
    let big = GaitSettings { sole_length: 0.25, ..Default::default() };
    assert!(p.check_gait(&big).is_err());
    let gap = GaitSettings { min_sole_gap: 0.02, ..Default::default() };
    assert!(p.check_gait(&gap).is_err());
}
