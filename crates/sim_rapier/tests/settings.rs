//! Settings: defaults, the `[simulation]` section of a robot config, the builder.

use sim_rapier::{Gains, SimError, SimSettings};

const HRP2C_TOML: &str = include_str!("../../../models/hrp2c/hrp2c.toml");

#[test]
fn hrp2c_config_gives_the_defaults() {
    // The defaults are hrp2c's: the config's [simulation] section must not drift from them.
    let s = SimSettings::from_toml_str(HRP2C_TOML).unwrap();
    assert_eq!(s, SimSettings::default());
    assert_eq!(s.gains_for("RLEG_JOINT3"), Gains::new(20000.0, 300.0));
    assert_eq!(s.gains_for("HEAD_JOINT1"), Gains::new(1000.0, 30.0));
    assert_eq!(s.gains_for("LARM_JOINT6"), Gains::new(300.0, 5.0));
    assert_eq!(s.gains_for("OTHER"), Gains::new(1000.0, 30.0));
    assert!((s.control_period() - 0.005).abs() < 1e-12);
}

#[test]
fn a_section_overrides_and_is_checked() {
    let s = SimSettings::from_toml_str(
        "name = 'x'\n[simulation]\ndt = 0.001\nsubsteps = 5\nsolver_iterations = 1\nfall_tilt_deg = 30.0\n\
         gains = [{ prefix = 'A', k = 1.0, d = 2.0 }]\n",
    )
    .unwrap();
    assert_eq!((s.dt, s.substeps, s.solver_iterations), (0.001, 5, 1));
    assert!((s.fall_tilt - 30f64.to_radians()).abs() < 1e-12);
    assert_eq!(s.gains_for("A1"), Gains::new(1.0, 2.0));
    assert_eq!(s.gains_for("RLEG_JOINT0"), s.default_gains, "gains replace the default rules");
    assert_eq!(SimSettings::from_toml_str("name = 'no section'").unwrap(), SimSettings::default());
    assert!(SimSettings::default().flat_soles);
    assert!(!SimSettings::from_toml_str("[simulation]\nflat_soles = false\n").unwrap().flat_soles);
    for bad in [
        "[simulation]\nunknown_key = 1\n",
        "[simulation]\ndt = 'fast'\n",
        "[simulation]\ndt = -0.001\n",
        "[simulation]\ngains = [{ prefix = 'A', k = -1.0, d = 0.0 }]\n",
        "[simulation]\nflat_soles = 'yes'\n",
        "not toml = = =",
    ] {
        assert!(matches!(SimSettings::from_toml_str(bad), Err(SimError::Settings(_))), "{bad}");
    }
}

#[test]
fn builder_replaces_rules_by_prefix() {
    let s = SimSettings::builder().gains("RLEG", 5.0, 6.0).gains("NEW", 7.0, 8.0).build().unwrap();
    assert_eq!(s.gains_for("RLEG_JOINT0"), Gains::new(5.0, 6.0));
    assert_eq!(s.gains_for("NEW_JOINT"), Gains::new(7.0, 8.0));
    assert_eq!(s.gain_rules.len(), SimSettings::default().gain_rules.len() + 1);
}

#[test]
fn a_sole_must_have_a_size_and_a_finite_pose() {
    let sole = |length: f64, x: f64| sim_rapier::Sole {
        link: "foot".into(),
        pose: nalgebra::Isometry3::translation(x, 0.0, 0.0),
        length,
        width: 0.1,
    };
    assert!(SimSettings::builder().soles([sole(0.2, 0.0), sole(0.2, 0.0)]).build().is_ok());
    for (length, x) in [(0.0, 0.0), (-0.2, 0.0), (f64::NAN, 0.0), (0.2, f64::INFINITY)] {
        let r = SimSettings::builder().soles([sole(0.2, 0.0), sole(length, x)]).build();
        assert!(
            matches!(r, Err(SimError::Settings(ref m)) if m.contains("sole on 'foot'")),
            "{r:?}"
        );
    }
}
