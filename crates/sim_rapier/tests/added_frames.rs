//! Frames added to a link (`World::add_frame`): where the URDF's own fixed link of the same
//! placement is, usable for the camera, refused when the name is taken or the link unknown.

mod common;

use common::world;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use sim_rapier::{CameraSettings, Image, Scene, SimError, SimSettings};

#[test]
fn an_added_frame_moves_with_its_link() {
    let mut w = world(SimSettings::default(), &Scene::under_table());
    // hrp2c.urdf: head_camera is (0.11, 0, 0.1) on HEAD_LINK1.
    w.add_frame("cam", "HEAD_LINK1", Isometry3::translation(0.11, 0.0, 0.1)).unwrap();
    let yawed = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, -0.105),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4),
    );
    w.add_frame("sole_yawed", "LLEG_LINK5", yawed).unwrap();
    let command = w.command().to_vec();
    for _ in 0..100 {
        w.step(&command).unwrap();
    }
    let (a, b) = (w.link_pose("cam").unwrap(), w.link_pose("head_camera").unwrap());
    assert!((a.translation.vector - b.translation.vector).norm() < 1e-9);
    assert!(a.rotation.angle_to(&b.rotation) < 1e-9);
    let (a, b) = (w.link_pose("sole_yawed").unwrap(), w.link_pose("l_sole").unwrap());
    assert!((a.translation.vector - b.translation.vector).norm() < 1e-9);
    assert!(((b.rotation.inverse() * a.rotation).angle() - 0.4).abs() < 1e-6);
    // The camera renders from the added frame exactly as from the URDF's link.
    let settings = CameraSettings::builder().size(32, 24).build().unwrap();
    let (mut i1, mut i2) = (Image::new(), Image::new());
    w.render_link("cam", &settings, &mut i1).unwrap();
    w.render_link("head_camera", &settings, &mut i2).unwrap();
    assert_eq!(i1, i2);
    assert!(w.camera_snapshot("cam").is_ok());
    // Taken names and unknown links are refused.
    let e = w.add_frame("head_camera", "HEAD_LINK1", Isometry3::identity()).unwrap_err();
    assert!(matches!(e, SimError::Settings(_)), "{e:?}");
    let e = w.add_frame("x", "NO_LINK", Isometry3::identity()).unwrap_err();
    assert!(matches!(e, SimError::UnknownLink(_)), "{e:?}");
}
