//! The settings pattern: `builder()…build()` validates every field and names the bad one;
//! `Default` is the documented defaults; nothing is clamped.

use controller::{ControllerError, ControllerSettings, StabilizerSettings};

#[test]
fn the_defaults_build_and_are_the_documented_ones() {
    let c = ControllerSettings::builder().build().unwrap();
    assert_eq!(c, ControllerSettings::default());
    assert_eq!((c.dt, c.max_linear_speed, c.max_angular_speed), (0.005, 0.10, 0.5));
    assert_eq!(c.filter_duration, 5.0 / 6.0);
    let s = StabilizerSettings::builder().build().unwrap();
    assert_eq!(s, StabilizerSettings::default());
    assert_eq!((s.ankle_damping, s.force_gain, s.min_force), (300.0, 1e-4, 20.0));
}

#[test]
fn a_bad_field_is_an_error_naming_it_never_a_clamp() {
    let bad = [
        (ControllerSettings::builder().dt(0.0).build(), "controller.dt"),
        (ControllerSettings::builder().dt(f64::NAN).build(), "controller.dt"),
        (ControllerSettings::builder().filter_duration(-1.0).build(), "filter_duration"),
        (ControllerSettings::builder().leash(0.02, f64::INFINITY).build(), "leash_angular"),
        (ControllerSettings::builder().support_durations(0.8, 0.0).build(), "double_support"),
        (ControllerSettings::builder().step_height(-0.05).build(), "step_height"),
        (ControllerSettings::builder().max_linear_speed(3.0).build(), "2 m/s"),
    ];
    for (result, name) in bad {
        match result {
            Err(ControllerError::Config(m)) => assert!(m.contains(name), "{m} should name {name}"),
            other => panic!("{name}: expected a config error, got {other:?}"),
        }
    }
    let bad = [
        (StabilizerSettings::builder().ankle(0.0, 0.2, 0.15).build(), "ankle_damping"),
        (StabilizerSettings::builder().ankle(300.0, -1.0, 0.15).build(), "ankle_time_constant"),
        (StabilizerSettings::builder().ankle(300.0, 0.2, f64::NAN).build(), "ankle_limit"),
        (StabilizerSettings::builder().force_difference(-1e-4, 0.5, 0.03).build(), "force_gain"),
        (StabilizerSettings::builder().force_difference(1e-4, 0.0, 0.03).build(), "force_time"),
        (StabilizerSettings::builder().min_force(-1.0).build(), "min_force"),
    ];
    for (result, name) in bad {
        match result {
            Err(ControllerError::Settings(m)) => {
                assert!(m.contains(name), "{m} should name {name}")
            }
            other => panic!("{name}: expected a settings error, got {other:?}"),
        }
    }
    // Valid values pass through unchanged.
    let c = ControllerSettings::builder().dt(0.004).leash(0.01, 0.2).build().unwrap();
    assert_eq!((c.dt, c.leash_linear, c.leash_angular), (0.004, 0.01, 0.2));
}
