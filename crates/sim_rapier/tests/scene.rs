//! Props and the visibility query: view frustum and line of sight by Rapier ray casts.

mod common;

use common::world;
use nalgebra::{Isometry3, Point3, Vector3};
use sim_rapier::{PropKind, Scene, SimSettings, look_at};

const H_FOV: f64 = 60.0 * std::f64::consts::PI / 180.0;
const V_FOV: f64 = 45.0 * std::f64::consts::PI / 180.0;

#[test]
fn the_screen_hides_the_object_until_the_robot_walks_around_it() {
    let w = world(SimSettings::default(), &Scene::hidden_object());
    let object = w.scene().prop("object").unwrap().pose.translation.vector.into();
    let head = w.link_pose("head_camera").unwrap();
    let eye = Point3::from(head.translation.vector);
    assert!(!w.is_visible(&look_at(eye, object), H_FOV, V_FOV, 10.0, "object").unwrap());
    // Walked around the screen, at the same height: in sight.
    let around = Point3::new(2.0, 1.0, eye.z);
    assert!(w.is_visible(&look_at(around, object), H_FOV, V_FOV, 10.0, "object").unwrap());
    // ...but not when looking away, nor beyond the range.
    let away = look_at(around, Point3::new(2.0, 3.0, eye.z));
    assert!(!w.is_visible(&away, H_FOV, V_FOV, 10.0, "object").unwrap());
    assert!(!w.is_visible(&look_at(around, object), H_FOV, V_FOV, 0.5, "object").unwrap());
    // The screen is what blocks: without it, the object is in sight from the start, seen
    // from the real head camera (on the face of the head box: the robot is no obstacle).
    let no_screen = Scene::builder()
        .prop(
            "object",
            PropKind::Target,
            Vector3::new(0.1, 0.1, 0.1),
            Isometry3::translation(2.25, 0.0, 0.1),
        )
        .build()
        .unwrap();
    let w2 = world(SimSettings::default(), &no_screen);
    let wide = 100f64.to_radians();
    assert!(w2.is_visible(&head, wide, wide, 10.0, "object").unwrap());
    assert!(!w.is_visible(&head, wide, wide, 10.0, "object").unwrap());
    // In the preset, a camera at the start looking straight at the object sees only the
    // screen; without the screen it sees the object.
    let only_object = Scene::builder()
        .prop(
            "object",
            PropKind::Target,
            Vector3::new(0.1, 0.1, 0.1),
            w.scene().prop("object").unwrap().pose,
        )
        .build()
        .unwrap();
    let w3 = world(SimSettings::default(), &only_object);
    assert!(w3.is_visible(&look_at(eye, object), H_FOV, V_FOV, 10.0, "object").unwrap());
}

#[test]
fn the_object_under_the_table_needs_the_head_lowered() {
    let w = world(SimSettings::default(), &Scene::under_table());
    let object: Point3<f64> = w.scene().prop("object").unwrap().pose.translation.vector.into();
    let head = w.link_pose("head_camera").unwrap();
    let seen_from = |z: f64| {
        let eye = Point3::new(head.translation.x, 0.0, z);
        w.is_visible(&look_at(eye, object), H_FOV, V_FOV, 5.0, "object").unwrap()
    };
    assert!(head.translation.z > 1.35, "half-sitting head camera at {}", head.translation.z);
    assert!(!seen_from(head.translation.z), "seen from half-sitting");
    assert!(!seen_from(1.35));
    // Under the near edge: lowering the head by 0.15 m is enough.
    assert!(seen_from(head.translation.z - 0.15));
    assert!(seen_from(1.10));
}

#[test]
fn props_are_solid_and_presets_valid() {
    for scene in [Scene::hidden_object(), Scene::under_table(), Scene::empty()] {
        scene.validate().unwrap();
        let w = world(SimSettings::default(), &scene);
        assert_eq!(w.scene().props().len(), scene.props().len());
    }
    assert_eq!(Scene::under_table().prop("table").unwrap().kind, PropKind::Table);
    assert_eq!(Scene::hidden_object().prop("screen").unwrap().kind, PropKind::Screen);
    // The screen is taller than the robot: no looking over it.
    let s = Scene::hidden_object();
    let screen = s.prop("screen").unwrap();
    assert!(screen.pose.translation.z + screen.half_extents.z > 1.6);
}

#[test]
fn a_table_top_stops_the_robot_standing_up_into_it() {
    // A low slab 5 cm above the head: the props collide with the robot like the ground does.
    let w0 = world(SimSettings::default(), &Scene::empty());
    let top = w0.link_pose("HEAD_LINK1").unwrap().translation.z + 0.215;
    let slab = Scene::builder()
        .prop(
            "slab",
            PropKind::Obstacle,
            Vector3::new(0.3, 0.3, 0.02),
            Isometry3::translation(0.0, 0.0, top + 0.07),
        )
        .build()
        .unwrap();
    let mut w = world(SimSettings::default(), &slab);
    // Straighten the knees over 1 s (hip and ankle pitch keep the torso and feet level):
    // the head would rise about 5.6 cm, into the slab 5 cm above it.
    let rise = |w: &mut sim_rapier::World| {
        let q0 = w.command().to_vec();
        let names = [
            "RLEG_JOINT2",
            "RLEG_JOINT3",
            "RLEG_JOINT4",
            "LLEG_JOINT2",
            "LLEG_JOINT3",
            "LLEG_JOINT4",
        ];
        let idx: Vec<usize> = names.iter().map(|n| w.joint_index(n).unwrap()).collect();
        for k in 0..300 {
            let s = common::blend(k as f64 / 200.0);
            let mut c = q0.clone();
            for &i in &idx {
                c[i] = q0[i] * (1.0 - s);
            }
            w.step(&c).unwrap();
        }
        w.link_pose("HEAD_LINK1").unwrap().translation.z + 0.215
    };
    let head_top = rise(&mut w);
    assert!(
        head_top < top + 0.05 + 2e-3,
        "head went through the slab: {head_top} vs {}",
        top + 0.05
    );
    // Without the slab the same motion gets higher.
    let free_top = rise(&mut world(SimSettings::default(), &Scene::empty()));
    assert!(free_top > top + 0.054, "free rise to {free_top}, start {top}");
}
