//! Config frames given as a link plus an offset (`left_sole = { link = .., xyz, rpy }`): the
//! frame lands where the URDF's own fixed link of the same placement is, errors name the key.

use wbik::{Data, Model, Robot, RobotConfig};

const URDF: &str = include_str!("../../../models/hrp2c/hrp2c.urdf");
const TOML: &str = include_str!("../../../models/hrp2c/hrp2c.toml");

/// hrp2c's config with `[frames]` lines replaced.
fn with_frames(lines: &[(&str, &str)]) -> String {
    TOML.lines()
        .map(|l| {
            lines
                .iter()
                .find(|(key, _)| l.starts_with(&format!("{key} =")))
                .map_or(l.to_string(), |(key, v)| format!("{key} = {v}"))
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn robot(text: &str) -> Result<Robot, wbik::ModelError> {
    Robot::from_parts(URDF, RobotConfig::from_toml_str(text, None)?)
}

#[test]
fn offset_frames_sit_where_the_urdfs_fixed_links_are() {
    // The URDF hangs l_sole 0.105 m below LLEG_LINK5 and head_camera at (0.11, 0, 0.1) on
    // HEAD_LINK1; the same placements written in the config give the same frames.
    let text = with_frames(&[
        ("left_sole", r#"{ link = "LLEG_LINK5", xyz = [0.0, 0.0, -0.105] }"#),
        (
            "head_camera",
            r#"{ link = "HEAD_LINK1", name = "cam", xyz = [0.11, 0.0, 0.1], rpy = [0.0, 0.0, 0.0] }"#,
        ),
        (
            "right_sole",
            r#"{ link = "RLEG_LINK5", xyz = [0.0, 0.0, -0.105], rpy = [0.0, 0.0, 0.3] }"#,
        ),
    ]);
    let r = robot(&text).unwrap();
    assert_eq!(r.config.frames.left_sole, "left_sole");
    assert_eq!(r.config.frames.right_sole, "right_sole");
    assert_eq!(r.config.frames.head, "HEAD_LINK1");
    let (link, _) = r.config.frame_on_link("left_sole");
    assert_eq!(link, "LLEG_LINK5");
    let urdf_model = Model::from_urdf_str(URDF).unwrap();
    assert_eq!(r.model.frames().len(), urdf_model.frames().len() + 3);
    let (base, q) = r.config.half_sitting(&r.model).unwrap();
    let mut data = Data::new(&r.model);
    r.model.forward_kinematics(&mut data, &base, &q).unwrap();
    let pose = |name: &str| data.frame_pose(r.model.frame_id(name).unwrap());
    assert_eq!(r.config.frames.head_camera, "cam");
    for (added, link) in [("left_sole", "l_sole"), ("cam", "head_camera")] {
        let (a, b) = (pose(added), pose(link));
        assert!((a.translation.vector - b.translation.vector).norm() < 1e-12, "{added}");
        assert!(a.rotation.angle_to(&b.rotation) < 1e-12, "{added}");
    }
    // rpy is the URDF's: yaw 0.3 rad about the sole's z.
    let (a, b) = (pose("right_sole"), pose("r_sole"));
    assert!((a.translation.vector - b.translation.vector).norm() < 1e-12);
    assert!((b.rotation.inverse() * a.rotation).angle() - 0.3 < 1e-12);
    // A Jacobian of an added frame is that of its body's point (same support).
    assert_eq!(
        r.model.support(r.model.frame_id("left_sole").unwrap()),
        r.model.support(r.model.frame_id("l_sole").unwrap())
    );
}

#[test]
fn bad_offset_frames_name_the_key_and_line() {
    let line_of = |text: &str, key: &str| {
        text.lines().position(|l| l.starts_with(&format!("{key} ="))).unwrap() + 1
    };
    let cases = [
        ("left_sole", r#"{ link = "NO_LINK" }"#, "'NO_LINK' is not a link"),
        ("left_sole", r#"{ link = "LLEG_LINK5", xyz = [0.0, nan, 0.0] }"#, "finite"),
        ("head", r#"{ link = "HEAD_LINK1", xzy = [0.0, 0.0, 0.0] }"#, "link name or a table"),
        ("head", "3", "link name or a table"),
    ];
    for (key, value, needle) in cases {
        let text = with_frames(&[(key, value)]);
        let e = robot(&text).unwrap_err().to_string();
        assert!(e.contains(needle), "{key} = {value}: {e}");
        assert!(e.contains(&format!("line {}", line_of(&text, key))), "{key} = {value}: {e}");
    }
    // A key that a URDF link already has as its name.
    let text = with_frames(&[("head_camera", r#"{ link = "HEAD_LINK1" }"#)]);
    let e = robot(&text).unwrap_err().to_string();
    assert!(e.contains("already has a link 'head_camera'"), "{e}");
}
