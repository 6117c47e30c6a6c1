//! `<mimic>`: dropped on fixed joints, movable followers locked at their reference.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use urdf_load::{LockedMimic, UrdfError, lock_mimic_joints, read};

fn robot(joints: &str) -> String {
    let link = |n: &str| format!(r#"<link name="{n}"/>"#);
    format!(
        "<robot name=\"r\">\n{}{}{}{}\n{joints}\n</robot>",
        link("a"),
        link("b"),
        link("c"),
        link("d")
    )
}

fn joint(name: &str, kind: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.1"/><parent link="a"/><child link="{child}"/><axis xyz="0 0 2"/><limit lower="-1" upper="0.5" effort="1" velocity="1"/>{extra}</joint>"#
    )
}

#[test]
fn fixed_joints_lose_their_mimic_and_followers_are_locked() {
    let text = robot(
        &[
            joint("lead", "revolute", "b", ""),
            joint("f_fixed", "fixed", "c", r#"<mimic joint="nobody" multiplier="NaN"/>"#),
            joint(
                "f_rev",
                "revolute",
                "d",
                r#"<mimic joint="lead" multiplier="-2" offset="0.25"/>"#,
            ),
        ]
        .join("\n"),
    );
    let mut p = read(&text).unwrap();
    let before = p.robot.joints[2].origin.clone();
    let locked = lock_mimic_joints(&mut p.robot, Some(&p.places)).unwrap();
    assert_eq!(
        locked,
        vec![LockedMimic {
            joint: "f_rev".into(),
            leader: "lead".into(),
            position: 0.25,
            clamped: false
        }]
    );
    assert!(p.robot.joints.iter().all(|j| j.mimic.is_none()));
    assert_eq!(p.robot.joints[0].joint_type, urdf_rs::JointType::Revolute, "the leader moves");
    assert_eq!(p.robot.joints[1].joint_type, urdf_rs::JointType::Fixed);
    assert_eq!(p.robot.joints[2].joint_type, urdf_rs::JointType::Fixed);
    // The locked origin is the old origin moved 0.25 rad about the (normalised) axis z.
    let iso = |o: &urdf_rs::Pose| {
        Isometry3::from_parts(
            Vector3::from(o.xyz.0).into(),
            UnitQuaternion::from_euler_angles(o.rpy.0[0], o.rpy.0[1], o.rpy.0[2]),
        )
    };
    let expected = iso(&before) * Isometry3::rotation(Vector3::z() * 0.25);
    let got = iso(&p.robot.joints[2].origin);
    assert!((got.to_homogeneous() - expected.to_homogeneous()).abs().max() < 1e-14);
}

#[test]
fn offsets_outside_the_limits_are_clamped_and_prismatic_followers_slide() {
    let text = robot(
        &[
            joint("lead", "revolute", "b", ""),
            joint("f", "revolute", "c", r#"<mimic joint="lead" offset="2"/>"#),
            joint("s", "prismatic", "d", r#"<mimic joint="lead" offset="0.1"/>"#),
        ]
        .join("\n"),
    );
    let mut p = read(&text).unwrap();
    let before = p.robot.joints[2].origin.clone();
    let locked = lock_mimic_joints(&mut p.robot, None).unwrap();
    assert_eq!((locked[0].position, locked[0].clamped), (0.5, true));
    assert_eq!((locked[1].position, locked[1].clamped), (0.1, false));
    // A slide of 0.1 m along z of the joint frame: the origin moves by R·(0, 0, 0.1).
    let r = UnitQuaternion::from_euler_angles(before.rpy.0[0], before.rpy.0[1], before.rpy.0[2]);
    let moved = Vector3::from(before.xyz.0) + r * Vector3::new(0.0, 0.0, 0.1);
    let got = Vector3::from(p.robot.joints[2].origin.xyz.0);
    assert!((got - moved).norm() < 1e-15);
    assert_eq!(p.robot.joints[2].origin.rpy.0, before.rpy.0, "a slide does not turn");
}

#[test]
fn a_zero_offset_leaves_the_origin_bit_exact() {
    let text = robot(
        &[
            joint("lead", "revolute", "b", ""),
            joint("f", "continuous", "c", r#"<mimic joint="lead"/>"#),
        ]
        .join("\n"),
    );
    let mut p = read(&text).unwrap();
    let before = p.robot.joints[1].origin.clone();
    lock_mimic_joints(&mut p.robot, None).unwrap();
    assert_eq!(p.robot.joints[1].origin.xyz.0, before.xyz.0);
    assert_eq!(p.robot.joints[1].origin.rpy.0, before.rpy.0);
}

#[test]
fn bad_mimics_are_errors_with_their_line() {
    let cases = [
        (r#"<mimic joint="ghost"/>"#, "mimics joint 'ghost', which does not exist"),
        (r#"<mimic joint="lead" offset="NaN"/>"#, "non-finite mimic"),
        (r#"<mimic joint="lead" multiplier="inf"/>"#, "non-finite mimic"),
    ];
    for (mimic, says) in cases {
        let text = robot(
            &[joint("lead", "revolute", "b", ""), joint("f", "revolute", "c", mimic)].join("\n"),
        );
        let mut p = read(&text).unwrap();
        let e = lock_mimic_joints(&mut p.robot, Some(&p.places)).unwrap_err();
        let UrdfError::Invalid { place: Some(at), message } = &e else { panic!("{e}") };
        assert!(message.contains(says), "{e}");
        assert_eq!(at.line, 4, "{e}");
        assert_eq!(at.element, "<mimic> in <joint name=\"f\">");
    }
}

#[test]
fn romeo_fingers_are_locked_and_talos_gripper_mimics_dropped() {
    #[path = "support/robot_data.rs"]
    mod data;
    let (_, text) = data::urdf(data::ROMEO);
    let mut p = read(&text).unwrap();
    let locked = lock_mimic_joints(&mut p.robot, Some(&p.places)).unwrap();
    // 22 movable `<mimic>` (xml.etree count; 22 more are commented out in the file).
    assert_eq!(locked.len(), 22);
    assert!(locked.iter().all(|l| l.position == 0.0 && !l.clamped));
    assert!(locked.iter().all(|l| l.leader == "LHand" || l.leader == "RHand"), "{locked:?}");
    let movable = p.robot.joints.iter().filter(|j| j.joint_type != urdf_rs::JointType::Fixed);
    assert_eq!(movable.count(), 55 - 22);

    let (_, text) = data::urdf(data::TALOS);
    let mut p = read(&text).unwrap();
    assert_eq!(p.robot.joints.iter().filter(|j| j.mimic.is_some()).count(), 12);
    assert!(
        lock_mimic_joints(&mut p.robot, None).unwrap().is_empty(),
        "all 12 are on fixed joints"
    );
    assert!(p.robot.joints.iter().all(|j| j.mimic.is_none()));
}
