//! Gains derived from the robot (`sim_rapier::DerivedGains`): the loads against closed forms
//! on a pendulum, and hrp2c standing and holding a foot up with no hand-tuned gain.

mod common;

use std::collections::BTreeMap;

use common::{HOLD, LIFT, SETTLE, SHIFT, shift_and_lift, tilt, world};
use nalgebra::Isometry3;
use sim_rapier::{DerivedGains, Foot, Gains, Scene, SimSettings, Urdf, World};

const G: f64 = 9.81;

/// hrp2c's settings with every gain derived: its config's `[simulation]` without the gains.
fn derived_hrp2c() -> SimSettings {
    SimSettings {
        gain_rules: Vec::new(),
        derived_gains: Some(DerivedGains::default()),
        ..Default::default()
    }
}

/// A base box (mass `mb`, CoM at the origin) and, on a pitch joint at the origin, an arm
/// whose point-like mass `ma` sits `l` m along x (inertia `ia` about its CoM on every axis).
fn pendulum(mb: f64, ma: f64, l: f64, ia: f64) -> String {
    format!(
        r#"<robot name="pendulum">
  <link name="base"><inertial><mass value="{mb}"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm"><inertial><origin xyz="{l} 0 0"/><mass value="{ma}"/><inertia ixx="{ia}" iyy="{ia}" izz="{ia}" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="pitch" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1000" velocity="1"/></joint>
  <joint name="tip_fixed" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="{l} 0 0"/></joint>
</robot>"#
    )
}

fn pendulum_gains(settings: SimSettings, urdf: &str) -> Gains {
    let base = Isometry3::translation(0.0, 0.0, 2.0);
    let w = World::new(Urdf::Text(urdf), settings, &BTreeMap::new(), &base, &Scene::empty())
        .expect("pendulum world");
    w.joint_gains()[0]
}

#[test]
fn a_pendulums_gains_follow_from_its_inertia_and_gravity_torque() {
    let rule = DerivedGains::default();
    let (mb, ma, l, ia) = (20.0, 3.0, 0.4, 0.01);
    let urdf = pendulum(mb, ma, l, ia);
    // The arm's subtree: I = ia + ma l², τ = ma g l (the arm horizontal).
    let free = SimSettings::builder()
        .clear_gains()
        .feet("base", "tip")
        .derived_gains(rule)
        .build()
        .unwrap();
    let got = pendulum_gains(free.clone(), &urdf);
    // The tip is on the arm: the joint can be a support one, carrying the base instead
    // (I = 0.1 about the base's CoM on the axis, no lever): the larger of the two is taken.
    let expected = rule.gains((ia + ma * l * l).max(0.1), ma * G * l);
    assert!((got.stiffness / expected.stiffness - 1.0).abs() < 1e-6, "{got:?} vs {expected:?}");
    assert!((got.damping / expected.damping - 1.0).abs() < 1e-6, "{got:?} vs {expected:?}");
    // A heavy arm: the gravity term sets the stiffness, k = τ / sag.
    let heavy = pendulum(mb, 30.0, l, ia);
    let got = pendulum_gains(free, &heavy);
    let tau = 30.0 * G * l;
    assert!(
        tau / rule.max_sag
            > (ia + 30.0 * l * l) * (2.0 * std::f64::consts::PI * rule.frequency).powi(2)
    );
    assert!((got.stiffness - tau / rule.max_sag).abs() < 1e-6 * got.stiffness, "{got:?}");
    // A rule that names the joint wins.
    let ruled = SimSettings::builder()
        .clear_gains()
        .gains("pitch", 7.0, 1.0)
        .feet("base", "tip")
        .derived_gains(rule)
        .build()
        .unwrap();
    assert_eq!(pendulum_gains(ruled, &urdf), Gains::new(7.0, 1.0));
}

#[test]
fn hrp2c_stands_20_s_with_derived_gains() {
    let settings = derived_hrp2c();
    let mut w = world(settings.clone(), &Scene::empty());
    // Every joint got gains from the rule, none from the hand-tuned table.
    let tuned = world(SimSettings::default(), &Scene::empty());
    assert_ne!(w.joint_gains(), tuned.joint_gains());
    let command = w.command().to_vec();
    let base0 = w.measurement().base_pose.translation.vector;
    let mg = w.total_mass() * G;
    let (mut drift, mut max_tilt, mut cop_err) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..(20.0 / settings.control_period()).round() as usize {
        let m = w.step(&command).unwrap().clone();
        assert!(m.fall.is_none(), "fell: {:?}", m.fall);
        max_tilt = max_tilt.max(tilt(&m));
        drift = drift.max((m.base_pose.translation.vector - base0).norm());
        if m.time > 2.0 {
            assert!((m.total_normal_force - mg).abs() < 0.01 * mg);
            cop_err = cop_err.max((m.cop.unwrap() - w.com()).xy().norm());
        }
    }
    eprintln!(
        "derived gains, 20 s: drift {:.2} mm, tilt {:.3} deg, CoP-CoM {:.2} mm",
        drift * 1e3,
        max_tilt.to_degrees(),
        cop_err * 1e3
    );
    assert!(drift < 3e-3, "base moved {drift} m");
    assert!(max_tilt < 0.5f64.to_radians(), "tilted {max_tilt} rad");
    assert!(cop_err < 3e-3, "CoP {cop_err} m from the CoM's projection");
}

#[test]
fn hrp2c_holds_a_foot_up_with_derived_gains() {
    let settings = derived_hrp2c();
    let mut w = world(settings.clone(), &Scene::empty());
    let q0 = w.measurement().q.clone();
    let dt = settings.control_period();
    let (mut airborne, mut longest, mut max_tilt, mut max_lift) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..((SHIFT + SETTLE + LIFT + HOLD) / dt).round() as usize {
        let t = k as f64 * dt;
        let command = shift_and_lift(&w, &q0, t, 0.10, 0.04);
        let m = w.step(&command).unwrap().clone();
        assert!(m.fall.is_none(), "fell at {t:.3} s: {:?}", m.fall);
        max_tilt = max_tilt.max(tilt(&m));
        if m.feet[Foot::Right].in_contact {
            airborne = 0.0;
        } else {
            airborne += dt;
            longest = longest.max(airborne);
            max_lift = max_lift.max(w.link_pose("r_sole").unwrap().translation.z);
        }
    }
    eprintln!(
        "derived gains, single support: {longest:.3} s, {:.1} mm up, tilt {:.2} deg",
        max_lift * 1e3,
        max_tilt.to_degrees()
    );
    assert!(longest >= 0.5 + LIFT / 2.0, "right foot up only {longest} s");
    assert!(max_lift > 0.75 * 0.04, "right sole only {max_lift} m up");
    assert!(max_tilt < 2f64.to_radians(), "base tilted {max_tilt} rad");
}

#[test]
fn a_robot_config_without_a_simulation_section_derives_everything() {
    let s = SimSettings::from_robot_toml("name = 'x'", ["lf", "rf"]).unwrap();
    assert!(s.gain_rules.is_empty() && s.split_joints.is_empty());
    assert_eq!(s.feet, ["lf".to_string(), "rf".to_string()]);
    assert_eq!(s.derived_gains, Some(DerivedGains::default()));
    // The built-in robot's config gives every key: both readings agree.
    let hrp2c = wbik::builtin::hrp2c().unwrap().config.source;
    assert_eq!(
        SimSettings::from_robot_toml(&hrp2c, ["l_sole", "r_sole"]).unwrap(),
        SimSettings::from_toml_str(&hrp2c).unwrap()
    );
    let t = "[simulation]\nderived_gains = { frequency = 4.0, max_sag_deg = 0.5 }\n";
    let d = SimSettings::from_robot_toml(t, ["a", "b"]).unwrap().derived_gains.unwrap();
    assert_eq!((d.frequency, d.max_sag), (4.0, 0.5f64.to_radians()));
    let both = "[simulation]\ndefault_gains = { k = 1.0, d = 1.0 }\nderived_gains = {}\n";
    assert!(SimSettings::from_robot_toml(both, ["a", "b"]).is_err());
    let bad = "[simulation]\nderived_gains = { frequency = -1.0 }\n";
    assert!(SimSettings::from_robot_toml(bad, ["a", "b"]).is_err());
    let typo = "[simulation]\nderived_gains = { frequncy = 4.0 }\n";
    assert!(SimSettings::from_robot_toml(typo, ["a", "b"]).is_err());
}
