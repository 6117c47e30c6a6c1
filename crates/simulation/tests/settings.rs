//! The simulation's settings: builders that validate every field, defaults as documented.

use controller::StabilizerSettings;
use simulation::soak::SoakSettings;
use simulation::{Camera, SimulationError, SimulationSettings};

#[test]
fn simulation_settings_build_and_refuse_bad_fields() {
    let s = SimulationSettings::builder().build().unwrap();
    assert_eq!(s, SimulationSettings::default());
    assert_eq!(s.camera.h_fov, 60f64.to_radians());
    let bad_camera = Camera { v_fov: 0.0, ..Camera::default() };
    let bad_stabilizer = StabilizerSettings { ankle_damping: -1.0, ..Default::default() };
    let results = [
        SimulationSettings::builder().camera(bad_camera).build(),
        SimulationSettings::builder().stabilizer(bad_stabilizer).build(),
    ];
    for r in results {
        assert!(matches!(r, Err(SimulationError::Settings(_))), "{r:?}");
    }
    let bad_world = sim_rapier::SimSettings { dt: -1.0, ..Default::default() };
    let r = SimulationSettings::builder().world(bad_world).build();
    assert!(matches!(r, Err(SimulationError::World(_))), "{r:?}");
    let t = SimulationSettings::builder().target("screen").build().unwrap();
    assert_eq!(t.target.as_deref(), Some("screen"));
}

#[test]
fn soak_settings_build_and_refuse_bad_fields() {
    let s = SoakSettings::builder().sessions(3).duration(4.0).threads(1).build().unwrap();
    assert_eq!((s.sessions, s.duration, s.threads, s.first_seed), (3, 4.0, 1, 1));
    for bad in [
        SoakSettings::builder().threads(0).build(),
        SoakSettings::builder().duration(0.0).build(),
        SoakSettings::builder().duration(f64::NAN).build(),
        SoakSettings::builder().duration(3601.0).build(),
    ] {
        assert!(matches!(bad, Err(SimulationError::Settings(_))), "{bad:?}");
    }
}
