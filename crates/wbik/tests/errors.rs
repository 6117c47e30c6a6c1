//! Bad input gives a clear error naming the problem, never a panic.

use wbik::{Data, InertiaFault, Model, ModelError, Pose, RobotConfig};

const LINK: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{LINK}</link>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><origin xyz="0 0 0.1" rpy="0 0 0"/><parent link="{parent}"/><child link="{child}"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/>{extra}</joint>"#
    )
}

fn robot(body: &str) -> String {
    format!(r#"<?xml version="1.0"?><robot name="t">{body}</robot>"#)
}

/// The error, without its place (the places are checked in `urdf_errors_name_...`).
fn err(text: &str) -> ModelError {
    Model::from_urdf_str(text).expect_err("must be refused").inner().clone()
}

/// The whole error, place included.
fn err_at(text: &str) -> ModelError {
    Model::from_urdf_str(text).expect_err("must be refused")
}

#[test]
fn missing_file() {
    let e = Model::from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(matches!(e, ModelError::Io { .. }), "{e}");
    assert!(e.to_string().contains("/nonexistent/robot.urdf"));
}

#[test]
fn xml_errors() {
    for text in
        ["", "not xml at all", "<robot name=\"x\"><link name=\"a\">", "<robot><link/></robot>"]
    {
        let e = err(text);
        assert!(matches!(e, ModelError::Urdf(_) | ModelError::Empty), "{text:?}: {e}");
        assert!(!e.to_string().contains('\n'), "one-line message");
    }
}

#[test]
fn joint_with_missing_links() {
    let e = err(&robot(&format!("{}{}", link("a"), joint("j", "revolute", "a", "ghost", ""))));
    assert_eq!(
        e,
        ModelError::MissingLink { joint: "j".into(), role: "child", link: "ghost".into() }
    );
    let e = err(&robot(&format!("{}{}", link("a"), joint("j", "revolute", "nobody", "a", ""))));
    assert!(e.to_string().contains("parent link 'nobody'"), "{e}");
}

#[test]
fn cycles_and_roots() {
    // Two roots.
    let e = err(&robot(&format!("{}{}", link("a"), link("b"))));
    assert!(matches!(e, ModelError::Roots(_)) && e.to_string().contains("a, b"), "{e}");
    // A cycle b -> c -> b next to a lone root a.
    let e = err(&robot(&format!(
        "{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        joint("j1", "revolute", "b", "c", ""),
        joint("j2", "revolute", "c", "b", "")
    )));
    assert!(matches!(e, ModelError::Cycle(_)), "{e}");
    // Every link has a parent: no root at all.
    let e = err(&robot(&format!(
        "{}{}{}{}",
        link("a"),
        link("b"),
        joint("j1", "revolute", "a", "b", ""),
        joint("j2", "revolute", "b", "a", "")
    )));
    assert!(matches!(e, ModelError::Roots(_)), "{e}");
    // A link with two parents.
    let e = err(&robot(&format!(
        "{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        joint("j1", "revolute", "a", "c", ""),
        joint("j2", "revolute", "b", "c", "")
    )));
    assert_eq!(e, ModelError::MultipleParents("c".into()));
}

#[test]
fn zero_axis_and_unsupported_joints() {
    let zero = robot(&format!(
        r#"{}{}<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
        link("a"),
        link("b")
    ));
    assert_eq!(err(&zero), ModelError::ZeroAxis("j".into()));
    for kind in ["floating", "planar"] {
        let e =
            err(&robot(&format!("{}{}{}", link("a"), link("b"), joint("j", kind, "a", "b", ""))));
        assert!(matches!(e, ModelError::UnsupportedJoint { .. }), "{e}");
        assert!(e.to_string().contains(kind));
    }
    // A mimic of no joint is an error at its `<mimic>` element (the text's first line).
    let mimic = joint("m", "revolute", "a", "c", r#"<mimic joint="ghost" multiplier="1"/>"#);
    let text = robot(&format!("{}{}{}{}", link("a"), link("b"), link("c"), mimic));
    let e = err_at(&text);
    let ModelError::At { place, error } = &e else { panic!("{e}") };
    assert_eq!((place.line, place.element.as_str()), (1, "<mimic> in <joint name=\"m\">"));
    assert!(error.to_string().contains("mimics joint 'ghost', which does not exist"), "{e}");
}

#[test]
fn mimic_joints_are_locked_and_ignored_on_fixed_joints() {
    let follower = joint("m", "revolute", "a", "c", r#"<mimic joint="j" multiplier="2"/>"#);
    let fixed = joint("f", "fixed", "a", "d", r#"<mimic joint="nobody"/>"#);
    let text = robot(&format!(
        "{}{}{}{}{}{follower}{fixed}",
        link("a"),
        link("b"),
        link("c"),
        link("d"),
        joint("j", "revolute", "a", "b", "")
    ));
    let model = Model::from_urdf_str(&text).unwrap();
    assert_eq!(model.joint_names().collect::<Vec<_>>(), ["j"], "only the leader is in q");
    let locked = model.locked_mimic_joints();
    assert_eq!(locked.len(), 1);
    assert_eq!((locked[0].joint.as_str(), locked[0].leader.as_str()), ("m", "j"));
    // The follower's link is a frame on the base body, where the joint's origin puts it.
    let c = &model.frames()[model.frame_id("c").unwrap().0];
    assert_eq!(c.body, 0);
    assert_eq!(c.placement.translation.vector, nalgebra::Vector3::new(0.0, 0.0, 0.1));
}

#[test]
fn bad_mass_and_inertia() {
    let mk = |mass: &str, ixx: &str| {
        robot(&format!(
            "<link name=\"a\">\n<inertial><mass value=\"{mass}\"/><inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>"
        ))
    };
    assert!(err(&mk("-1", "0.01")).to_string().contains("negative mass"));
    assert!(err(&mk("NaN", "0.01")).to_string().contains("non-finite mass"));
    let e = err_at(&mk("1", "inf"));
    assert!(e.to_string().contains("non-finite inertia"), "{e}");
    assert!(e.to_string().starts_with("line 2, column 1, <inertial> in <link name=\"a\">"), "{e}");
    assert_eq!(
        err_at(&mk("0", "0.01")).to_string(),
        "line 1, column 22, <robot>: the robot's total mass is zero"
    );
    // Numbers that are not a physical inertia load (as in Pinocchio: the kinematics do not
    // use them) and are listed, every one.
    for (ixx, fault) in [("-0.5", InertiaFault::NotPositive), ("0.5", InertiaFault::Triangle)] {
        let model = Model::from_urdf_str(&mk("1", ixx)).unwrap();
        let issues = model.inertia_issues();
        assert_eq!(issues.len(), 1);
        assert_eq!((issues[0].link.as_str(), issues[0].fault), ("a", fault));
        assert_eq!(issues[0].place.as_ref().unwrap().line, 2);
        assert_eq!(model.bodies()[0].inertia[(0, 0)], ixx.parse::<f64>().unwrap(), "as written");
    }
    assert!(Model::from_urdf_str(&mk("1", "0.01")).unwrap().inertia_issues().is_empty());
}

#[test]
fn urdf_errors_name_file_line_and_element() {
    let text = robot(&format!(
        "{}\n{}\n{}",
        link("a"),
        link("b"),
        joint("j", "revolute", "a", "ghost", "")
    ));
    let e = err_at(&text);
    assert_eq!(
        e.to_string(),
        "line 3, column 86, <child> in <joint name=\"j\">: joint 'j' names child link 'ghost', \
         which does not exist"
    );
    let dir = std::env::temp_dir().join(format!("wbik-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.urdf");
    std::fs::write(&path, &text).unwrap();
    let e = Model::from_urdf_file(&path).unwrap_err();
    assert!(matches!(&e, ModelError::InFile { .. }), "{e}");
    assert_eq!(e.to_string(), format!("{}: {}", path.display(), err_at(&text)));
    // urdf-rs's own refusals are placed too: a collision mesh without a file name.
    let text = robot(&format!(
        "{}\n<link name=\"m\"><collision><geometry><mesh/></geometry></collision></link>",
        link("a")
    ));
    let e = err_at(&text);
    assert!(
        e.to_string().starts_with("line 2, column 1, <link name=\"m\">: invalid URDF: "),
        "{e}"
    );
    // A zero axis points at its `<axis>`.
    let text = robot(&format!(
        "{}{}\n<joint name=\"z\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\n<axis xyz=\"0 0 0\"/></joint>",
        link("a"),
        link("b")
    ));
    assert_eq!(
        err_at(&text).to_string(),
        "line 3, column 1, <axis> in <joint name=\"z\">: joint 'z' has a zero or non-finite axis"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn nan_in_origins_and_limits() {
    let text = robot(&format!(
        r#"{}{}<joint name="j" type="revolute"><origin xyz="0 NaN 0"/><parent link="a"/><child link="b"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
        link("a"),
        link("b")
    ));
    assert!(matches!(err(&text), ModelError::NonFinite(s) if s.contains("joint 'j'")));
    let text = robot(&format!(
        r#"{}{}<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint>"#,
        link("a"),
        link("b")
    ));
    assert!(matches!(err(&text), ModelError::InvalidLimits { .. }));
}

#[test]
fn unknown_names_and_bad_vectors() {
    let text =
        robot(&format!("{}{}{}", link("a"), link("b"), joint("j", "revolute", "a", "b", "")));
    let model = Model::from_urdf_str(&text).unwrap();
    assert_eq!(model.frame_id("nope"), Err(ModelError::UnknownFrame("nope".into())));
    assert_eq!(model.joint_index("nope"), Err(ModelError::UnknownJoint("nope".into())));
    let mut data = Data::new(&model);
    let e = model.forward_kinematics(&mut data, &Pose::identity(), &[0.0, 1.0]).unwrap_err();
    assert_eq!(e, ModelError::Dimension { what: "q", expected: 1, got: 2 });
    assert!(model.forward_kinematics(&mut data, &Pose::identity(), &[f64::NAN]).is_err());
    let mut jac = nalgebra::Matrix6xX::zeros(7);
    // Jacobians before any successful evaluation are refused.
    let fresh = Data::new(&model);
    assert!(model.frame_jacobian(&fresh, model.frame_id("b").unwrap(), &mut jac).is_err());
    let mut small = nalgebra::Matrix6xX::zeros(3);
    model.forward_kinematics(&mut data, &Pose::identity(), &[0.0]).unwrap();
    assert!(matches!(
        model.frame_jacobian(&data, model.frame_id("b").unwrap(), &mut small),
        Err(ModelError::Dimension { .. })
    ));
}

#[test]
fn malformed_configs() {
    let good = r#"
name = "t"
urdf = "t.urdf"
[frames]
base = "a"
waist = "a"
chest = "a"
head = "b"
head_camera = "b"
left_sole = "a"
right_sole = "a"
[half_sitting]
j = 10.0
[feet]
length = 0.2
width = 0.1
"#;
    let text =
        robot(&format!("{}{}{}", link("a"), link("b"), joint("j", "revolute", "a", "b", "")));
    let model = Model::from_urdf_str(&text).unwrap();
    let cfg = RobotConfig::from_toml_str(good, None).unwrap();
    cfg.validate(&model).unwrap();
    assert!((cfg.half_sitting_q(&model).unwrap()[0] - 10f64.to_radians()).abs() < 1e-15);
    assert!(cfg.ik_limits(&model).unwrap().is_empty());
    // `[ik_limits]`: degrees in, radians out; a side not given keeps the URDF's.
    let narrowed = format!("{good}[ik_limits]\nj = {{ lower = 5.0 }}\n");
    let cfg = RobotConfig::from_toml_str(&narrowed, None).unwrap();
    cfg.validate(&model).unwrap();
    assert_eq!(cfg.ik_limits(&model).unwrap(), vec![(0, 5f64.to_radians(), 1.0)]);
    // The URDF limit (1 rad) written in degrees, rounded up: within 1 nrad, taken as the limit.
    let edge = format!("{good}[ik_limits]\nj = {{ lower = 5.0, upper = 57.2957795131 }}\n");
    let cfg = RobotConfig::from_toml_str(&edge, None).unwrap();
    assert_eq!(cfg.ik_limits(&model).unwrap(), vec![(0, 5f64.to_radians(), 1.0)]);
    // Each case: the text, what the message says, and the text of the line it must name
    // (`None`: the TOML parser's own error, which names its line inside the message).
    let cases = [
        (good.replace("j = 10.0", "j = 90.0"), "outside the joint limits", Some("j = 90.0")),
        (good.replace("j = 10.0", "k = 1.0"), "unknown joint 'k'", Some("k = 1.0")),
        (good.replace("head = \"b\"", "head = \"zz\""), "frame 'zz'", Some("head = \"zz\"")),
        (good.replace("base = \"a\"", "base = \"b\""), "not the URDF root", Some("base = \"b\"")),
        (good.replace("length = 0.2", "length = -0.2"), "positive", Some("[feet]")),
        (good.replace("[feet]", "[feets]"), "feet", None),
        (good.replace("width = 0.1", "width = 0.1\nheight = 3"), "height", None),
        (good.replace("j = 10.0", "j = nan"), "finite", Some("j = nan")),
        ("name = ".to_string(), "", None),
        (
            format!("{good}[ik_limits]\nj = {{ lower = 20.0 }}\n"),
            "half-sitting",
            Some("j = { lower = 20.0 }"),
        ),
        (
            format!("{good}[ik_limits]\nj = {{ lower = -80.0 }}\n"),
            "URDF limits",
            Some("j = { lower = -80.0 }"),
        ),
        (
            format!("{good}[ik_limits]\nk = {{ lower = 0.0 }}\n"),
            "unknown joint 'k'",
            Some("k = { lower = 0.0 }"),
        ),
        (
            format!("{good}[ik_limits]\nj = {{ lower = 5.0, upper = 2.0 }}\n"),
            "lower < upper",
            Some("j = { lower = 5.0, upper = 2.0 }"),
        ),
        (
            format!("{good}[ik_limits]\nj = {{ lower = nan }}\n"),
            "finite",
            Some("j = { lower = nan }"),
        ),
        (format!("{good}[ik_limits]\nj = {{ low = 5.0 }}\n"), "low", None),
    ];
    for (text, needle, line) in cases {
        let r = RobotConfig::from_toml_str(&text, None).and_then(|c| c.validate(&model));
        let e = r.expect_err(needle);
        assert!(e.to_string().contains(needle), "'{e}' should mention '{needle}'");
        match (line, &e) {
            (Some(written), ModelError::At { place, error }) => {
                assert!(matches!(**error, ModelError::Config(_)), "{e}");
                let expected = text.lines().position(|l| l == written).unwrap() + 1;
                assert_eq!(place.line, expected, "{e}");
                // A key's first character (inside the brackets of a table header).
                assert_eq!(place.column, 1 + usize::from(written.starts_with('[')), "{e}");
            }
            (None, ModelError::Config(_)) => {}
            _ => panic!("{e}: expected the place of {line:?}"),
        }
    }
}
