//! Bad input is refused with an error, never a panic, and leaves the world as it was.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::{half_sitting, urdf_path, world};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sim_rapier::{PropKind, Scene, SimError, SimSettings, Urdf, World};

/// A small valid robot: a base and two feet on revolute joints.
fn tiny(joint_extra: &str, link_extra: &str) -> String {
    format!(
        r#"<robot name="tiny">
  <link name="base"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
  <link name="lf"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0 0 -0.05"/><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision></link>
  <link name="rf"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  {link_extra}
  <joint name="lj" type="revolute"><parent link="base"/><child link="lf"/><origin xyz="0 0.1 -0.2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="50" velocity="1"/></joint>
  <joint name="rj" type="continuous"><parent link="base"/><child link="rf"/><origin xyz="0 -0.1 -0.2"/>
    <axis xyz="0 1 0"/></joint>
  {joint_extra}
</robot>"#
    )
}

fn tiny_settings() -> SimSettings {
    SimSettings::builder().feet("lf", "rf").build().unwrap()
}

fn build(urdf: &str) -> Result<World, SimError> {
    let base = Isometry3::translation(0.0, 0.0, 0.4);
    World::new(Urdf::Text(urdf), tiny_settings(), &BTreeMap::new(), &base, &Scene::empty())
}

#[test]
fn the_tiny_robot_builds_and_steps() {
    let mut w = build(&tiny("", "")).unwrap();
    assert_eq!(w.joint_names(), ["lj", "rj"]);
    assert!((w.total_mass() - 4.0).abs() < 1e-6);
    for _ in 0..10 {
        w.step(&[0.0, 0.0]).unwrap();
    }
}

#[test]
fn the_tiny_robot_splits_at_a_revolute_joint_only() {
    let base = Isometry3::translation(0.0, 0.0, 0.4);
    let make = |split: &[&str]| {
        let s = SimSettings::builder().feet("lf", "rf").split_joints(split).build().unwrap();
        World::new(Urdf::Text(&tiny("", "")), s, &BTreeMap::new(), &base, &Scene::empty())
    };
    // Split at the left foot's joint: the foot is a lone body hung from the base's multibody.
    let mut w = make(&["lj"]).unwrap();
    assert_eq!(w.multibody_dofs(), vec![7]);
    for _ in 0..10 {
        w.step(&[0.3, 0.0]).unwrap();
    }
    assert!(w.measurement().q[0] > 0.0 && w.measurement().q.iter().all(|v| v.is_finite()));
    // A prismatic joint cannot be split.
    let slide = r#"<joint name="s" type="prismatic"><parent link="base"/><child link="x"/>
        <axis xyz="0 0 1"/><limit lower="-0.1" upper="0.1" effort="10" velocity="1"/></joint>"#;
    let x = r#"<link name="x"><inertial><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>"#;
    let s = SimSettings::builder().feet("lf", "rf").split_joints(&["s"]).build().unwrap();
    let r = World::new(Urdf::Text(&tiny(slide, x)), s, &BTreeMap::new(), &base, &Scene::empty());
    assert!(matches!(r, Err(SimError::Settings(_))), "{r:?}");
}

#[test]
fn bad_urdfs_are_refused() {
    let mimic = r#"<joint name="m" type="revolute"><parent link="base"/><child link="x"/>
        <mimic joint="ghost"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#;
    let x = r#"<link name="x"/>"#;
    let cases: Vec<(&str, String)> = vec![
        ("not xml", "this is not a robot".into()),
        ("no links", r#"<robot name="r"></robot>"#.into()),
        ("mimic of no joint", tiny(mimic, x)),
        (
            "floating",
            tiny(
                r#"<joint name="f" type="floating"><parent link="base"/><child link="x"/></joint>"#,
                x,
            ),
        ),
        ("two roots", tiny("", x)),
        (
            "unknown parent",
            tiny(
                r#"<joint name="f" type="fixed"><parent link="nope"/><child link="x"/></joint>"#,
                x,
            ),
        ),
        (
            "two parents",
            tiny(
                r#"<joint name="f" type="fixed"><parent link="lf"/><child link="rf"/></joint>"#,
                "",
            ),
        ),
        ("duplicate link", tiny("", r#"<link name="lf"/>"#)),
        (
            "cycle",
            tiny(
                r#"<joint name="a" type="fixed"><parent link="x"/><child link="y"/></joint>
            <joint name="b" type="fixed"><parent link="y"/><child link="x"/></joint>"#,
                r#"<link name="x"/><link name="y"/>"#,
            ),
        ),
        (
            "zero axis",
            tiny(
                r#"<joint name="f" type="revolute"><parent link="base"/><child link="x"/><axis xyz="0 0 0"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
                x,
            ),
        ),
        (
            "inverted limits",
            tiny(
                r#"<joint name="f" type="prismatic"><parent link="base"/><child link="x"/><axis xyz="1 0 0"/>
            <limit lower="1" upper="-1" effort="1" velocity="1"/></joint>"#,
                x,
            ),
        ),
        (
            "negative mass",
            tiny(
                r#"<joint name="f" type="fixed"><parent link="base"/><child link="x"/></joint>"#,
                r#"<link name="x"><inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#,
            ),
        ),
        (
            "missing mesh",
            tiny(
                r#"<joint name="f" type="fixed"><parent link="base"/><child link="x"/></joint>"#,
                r#"<link name="x"><collision><geometry><mesh filename="x.stl"/></geometry></collision></link>"#,
            ),
        ),
        (
            "bad box",
            tiny(
                r#"<joint name="f" type="fixed"><parent link="base"/><child link="x"/></joint>"#,
                r#"<link name="x"><collision><geometry><box size="0 1 1"/></geometry></collision></link>"#,
            ),
        ),
    ];
    for (what, text) in cases {
        match build(&text) {
            Err(SimError::Urdf(msg)) => eprintln!("{what}: {msg}"),
            other => panic!("{what}: expected a URDF error, got {other:?}"),
        }
    }
    // Positive controls: a fixed child with no inertia (merged, massless), a massive fixed
    // child (merged: its mass counts), a massless link on a moving joint (given a tiny mass).
    build(&tiny(
        r#"<joint name="f" type="fixed"><parent link="base"/><child link="x"/></joint>"#,
        x,
    ))
    .unwrap();
    let heavy = r#"<link name="x"><inertial><origin xyz="0.1 0 0"/><mass value="3"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#;
    let w = build(&tiny(r#"<joint name="f" type="fixed"><parent link="base"/><child link="x"/><origin xyz="0 0 0.1"/></joint>"#, heavy)).unwrap();
    assert!((w.total_mass() - 7.0).abs() < 1e-5);
    // Base 2 kg at (0, 0, 0.4), feet 1 kg each 0.2 m below, x 3 kg at (0.1, 0, 0.5).
    let expected = Vector3::new(0.3, 0.0, 2.0 * 0.4 + 2.0 * 0.2 + 3.0 * 0.5) / 7.0;
    assert!((w.com() - expected).norm() < 1e-5, "{:?} vs {expected:?}", w.com());
    let mut w = build(&tiny(
        r#"<joint name="f" type="revolute"><parent link="base"/><child link="x"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
        x,
    ))
    .unwrap();
    for _ in 0..20 {
        let m = w.step(&[0.0, 0.0, 0.5]).unwrap();
        assert!(m.q.iter().all(|v| v.is_finite()));
    }
    let missing = Path::new("/nonexistent/robot.urdf");
    let r = World::new(
        Urdf::File(missing),
        tiny_settings(),
        &BTreeMap::new(),
        &Isometry3::identity(),
        &Scene::empty(),
    );
    assert!(matches!(r, Err(SimError::Io { .. })), "{r:?}");
}

#[test]
fn bad_construction_inputs_are_refused() {
    let (q, base) = half_sitting();
    let path = urdf_path();
    let make = |s: SimSettings, q: &BTreeMap<String, f64>, base: &Isometry3<f64>, scene: &Scene| {
        World::new(Urdf::File(&path), s, q, base, scene)
    };
    let mut bad_q = q.clone();
    bad_q.insert("NO_SUCH_JOINT".into(), 0.1);
    assert_eq!(
        make(SimSettings::default(), &bad_q, &base, &Scene::empty()).unwrap_err(),
        SimError::UnknownJoint("NO_SUCH_JOINT".into())
    );
    let mut nan_q = q.clone();
    nan_q.insert("RLEG_JOINT3".into(), f64::NAN);
    assert!(matches!(
        make(SimSettings::default(), &nan_q, &base, &Scene::empty()),
        Err(SimError::NonFinite(_))
    ));
    let nan_base =
        Isometry3::from_parts(Translation3::new(0.0, f64::NAN, 0.6), UnitQuaternion::identity());
    assert!(matches!(
        make(SimSettings::default(), &q, &nan_base, &Scene::empty()),
        Err(SimError::NonFinite(_))
    ));
    let feet = SimSettings::builder().feet("LLEG_LINK5", "NO_FOOT").build().unwrap();
    assert_eq!(
        make(feet, &q, &base, &Scene::empty()).unwrap_err(),
        SimError::UnknownLink("NO_FOOT".into())
    );
    // Same rigid body: the sole frame is fixed to the foot link.
    let same = SimSettings::builder().feet("LLEG_LINK5", "l_sole").build().unwrap();
    assert!(matches!(make(same, &q, &base, &Scene::empty()), Err(SimError::Settings(_))));
    // Settings with pub fields set directly are checked too.
    let s = SimSettings { dt: -1.0, ..SimSettings::default() };
    assert!(matches!(make(s, &q, &base, &Scene::empty()), Err(SimError::Settings(_))));
    // A scene built by hand is checked at construction.
    let scene = Scene::builder().prop(
        "a",
        PropKind::Obstacle,
        Vector3::new(1.0, 1.0, 1.0),
        Isometry3::identity(),
    );
    let dup = scene.clone().prop(
        "a",
        PropKind::Target,
        Vector3::new(1.0, 1.0, 1.0),
        Isometry3::identity(),
    );
    assert!(matches!(dup.build(), Err(SimError::Scene(_))));
    let flat = Scene::builder().prop(
        "a",
        PropKind::Obstacle,
        Vector3::new(1.0, 0.0, 1.0),
        Isometry3::identity(),
    );
    assert!(matches!(flat.build(), Err(SimError::Scene(_))));
}

#[test]
fn bad_settings_are_refused() {
    let b = SimSettings::builder;
    let bad = [
        b().dt(0.0).build(),
        b().dt(f64::NAN).build(),
        b().substeps(0).build(),
        b().solver_iterations(0).build(),
        b().friction(-0.1).build(),
        b().friction(f64::INFINITY).build(),
        b().contact_softness(0.0, 1.0).build(),
        b().gains("RLEG", -1.0, 0.0).build(),
        b().default_gains(f64::NAN, 0.0).build(),
        b().fall_tilt(0.0).build(),
        b().fall_base_height(f64::NAN).build(),
        b().feet("A", "A").build(),
        b().contact_force_threshold(-1.0).build(),
        b().pgs_iterations(0).build(),
        b().limit_margin(-0.1).build(),
        b().limit_margin(f64::NAN).build(),
    ];
    for (i, r) in bad.iter().enumerate() {
        assert!(matches!(r, Err(SimError::Settings(_))), "case {i}: {r:?}");
    }
}

#[test]
fn bad_commands_change_nothing() {
    let mut w = world(SimSettings::default(), &Scene::hidden_object());
    let good = w.command().to_vec();
    w.step(&good).unwrap();
    let before = w.measurement().clone();
    let n = good.len();
    assert_eq!(
        w.step(&good[..n - 1]).unwrap_err(),
        SimError::CommandLength { expected: n, got: n - 1 }
    );
    assert!(matches!(
        w.step(&[good.clone(), vec![0.0]].concat()),
        Err(SimError::CommandLength { .. })
    ));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut c = good.clone();
        c[7] = bad;
        c[3] += 0.3; // a valid change too: it must not be applied either
        assert!(matches!(w.step(&c), Err(SimError::NonFinite(_))));
    }
    assert_eq!(w.measurement(), &before);
    assert_eq!(w.command(), good.as_slice());
    assert_eq!(w.time(), before.time);
    let mut names = BTreeMap::new();
    names.insert("NOPE".to_string(), 0.0);
    assert_eq!(w.command_from_names(&names).unwrap_err(), SimError::UnknownJoint("NOPE".into()));
    assert!(w.set_joint_gains("NOPE", 1.0, 1.0).is_err());
    assert!(w.set_joint_gains("RLEG_JOINT3", -1.0, 1.0).is_err());
    assert!(w.set_joint_gains("RLEG_JOINT3", 1.0, f64::NAN).is_err());
    assert!(w.set_base_force(&Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
    let cam = w.link_pose("head_camera").unwrap();
    assert_eq!(
        w.is_visible(&cam, 1.0, 1.0, 5.0, "nothing").unwrap_err(),
        SimError::UnknownProp("nothing".into())
    );
    assert!(w.is_visible(&cam, f64::NAN, 1.0, 5.0, "object").is_err());
    assert!(w.link_pose("nope").is_err());
    assert!(w.joint_index("nope").is_err());
    // After all that, the world steps exactly like one that never saw a bad input.
    let mut fresh = world(SimSettings::default(), &Scene::hidden_object());
    fresh.step(&good).unwrap();
    for _ in 0..50 {
        assert_eq!(w.step(&good).unwrap(), fresh.step(&good).unwrap());
    }
}

#[test]
fn commands_by_name() {
    let mut w = world(SimSettings::default(), &Scene::empty());
    let mut target = BTreeMap::new();
    target.insert("HEAD_JOINT0".to_string(), 0.3);
    let c = w.command_from_names(&target).unwrap();
    let i = w.joint_index("HEAD_JOINT0").unwrap();
    assert_eq!(c[i], 0.3);
    for _ in 0..200 {
        w.step(&c).unwrap();
    }
    // The head yaw follows its command (PD with 1000 N m/rad: within a few mrad).
    assert!((w.measurement().q[i] - 0.3).abs() < 5e-3, "{}", w.measurement().q[i]);
    assert!(w.measurement().fall.is_none());
}

#[test]
fn wild_but_finite_commands_do_not_break_the_world() {
    // Far outside every joint limit: the limits and effort bounds hold, the robot falls over,
    // nothing panics and the state stays finite.
    let mut w = world(SimSettings::default(), &Scene::empty());
    let wild: Vec<f64> =
        (0..w.joint_names().len()).map(|i| if i % 2 == 0 { 1e3 } else { -1e3 }).collect();
    for _ in 0..400 {
        let m = w.step(&wild).unwrap();
        assert!(m.q.iter().chain(&m.qdot).chain(&m.tau).all(|v| v.is_finite()));
        assert!(m.base_pose.translation.vector.iter().all(|v| v.is_finite()));
    }
    // The joint limits hold (to the solver's accuracy, with the fallen robot's links
    // pressed on the ground).
    let robot = wbik::builtin::hrp2c().unwrap();
    let mut worst = 0.0f64;
    for (name, j) in robot.model.joint_names().zip(robot.model.joints()) {
        let q = w.measurement().q[w.joint_index(name).unwrap()];
        worst = worst.max(j.limits.lower - q).max(q - j.limits.upper);
    }
    eprintln!(
        "wild commands: worst limit violation {worst:.4} rad, fall {:?}",
        w.measurement().fall
    );
    assert!(worst < 0.15, "a joint {worst} rad beyond its limit");
    assert!(w.measurement().fall.is_some());
}
