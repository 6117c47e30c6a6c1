//! Reading: visual-only elements tolerated, places and error locations right.

use urdf_load::{Places, UrdfError, read};

mod support {
    pub mod robot_data;
}
use support::robot_data as data;

const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

#[test]
fn visual_only_elements_are_not_read() {
    // An empty texture (urdf-rs alone: "missing field `filename`"), a nameless material,
    // a visual without geometry, Gazebo and transmission blocks.
    let text = format!(
        r#"<?xml version="1.0"?>
<robot name="r">
  <material name="grey"><texture/></material>
  <material><color rgba="1 1 1 1"/></material>
  <link name="a">{INERTIAL}
    <visual><material name="x"><texture/></material></visual>
    <collision><geometry><box size="1 1 1"/></geometry></collision>
  </link>
  <gazebo reference="a"><mu1>1</mu1></gazebo>
  <transmission name="t"><type>x</type></transmission>
</robot>"#
    );
    let before = urdf_rs::read_from_string(&text).unwrap_err().to_string();
    assert!(before.contains("filename"), "urdf-rs alone refuses it: {before}");
    let p = read(&text).expect("visual-only faults are ignored");
    assert_eq!(p.robot.links.len(), 1);
    assert!(p.robot.links[0].visual.is_empty() && p.robot.materials.is_empty());
    assert_eq!(p.robot.links[0].collision.len(), 1, "collisions are kept");
    assert_eq!(p.robot.links[0].inertial.mass.value, 1.0);
}

#[test]
fn syntax_errors_give_line_and_column() {
    let text = "<robot name=\"r\">\n  <link name=\"a\">\n  </lnk>\n</robot>";
    match read(text).unwrap_err() {
        UrdfError::Syntax { line, column, message } => {
            // xml-rs stops at the end of the bad closing tag.
            assert_eq!(line, 3, "{message}");
            assert!(column > 1, "{column}");
        }
        e => panic!("{e}"),
    }
    for text in ["", "not xml", "<robot name=\"x\"><link name=\"a\">"] {
        let e = read(text).unwrap_err();
        assert!(matches!(e, UrdfError::Syntax { .. }), "{text:?}: {e}");
        assert!(!e.to_string().contains('\n'));
    }
}

#[test]
fn a_refused_element_is_named_with_its_line() {
    // A collision mesh without a filename: urdf-rs says only "missing field `filename`".
    let text = format!(
        "<robot name=\"r\">\n<link name=\"a\">{INERTIAL}</link>\n<link name=\"b\">\n  \
         <collision><geometry><mesh/></geometry></collision>\n</link>\n</robot>"
    );
    let e = read(&text).unwrap_err();
    let UrdfError::Invalid { place: Some(p), message } = &e else { panic!("{e}") };
    assert_eq!((p.line, p.column), (3, 1), "{e}");
    assert_eq!(p.element, "<link name=\"b\">");
    assert!(message.contains("filename"), "{e}");
    assert!(e.to_string().starts_with("line 3, column 1, <link name=\"b\">: invalid URDF"), "{e}");
    // The second of two same-named joints, when only it is bad.
    let j = |t: &str| {
        format!("<joint name=\"j\" type=\"{t}\"><parent link=\"a\"/><child link=\"a\"/></joint>")
    };
    let text = format!("<robot name=\"r\">\n{}\n{}\n</robot>", j("fixed"), j("wobbly"));
    let e = read(&text).unwrap_err();
    let UrdfError::Invalid { place: Some(p), .. } = &e else { panic!("{e}") };
    assert_eq!(p.line, 3, "{e}");
}

#[test]
fn places_point_at_the_elements() {
    // Lines counted by hand; columns in characters (the é and the tab count one each).
    let text = "<?xml version=\"1.0\"?>\n<robot name=\"é\">\n\t<link name=\"a\">\n    <inertial>\n      <inertia/>\n    </inertial>\n  </link>\n  <!-- <joint name=\"j\"> -->\n  <joint name=\"j\"><mimic joint=\"x\"/></joint>\n</robot>\n";
    let p = Places::index(text);
    let link = p.element("link", "a").unwrap();
    assert_eq!((link.line, link.column), (3, 2));
    let i = p.inside("link", "a", "inertial/inertia", 0).unwrap();
    assert_eq!((i.line, i.column, i.element.as_str()), (5, 7, "<inertia> in <link name=\"a\">"));
    let j = p.element("joint", "j").unwrap();
    assert_eq!((j.line, j.column), (9, 3), "the commented-out joint is not it");
    let m = p.inside("joint", "j", "mimic", 0).unwrap();
    assert_eq!((m.line, m.column), (9, 19));
    // No such child: the enclosing element.
    assert_eq!(p.inside("joint", "j", "axis", 0).unwrap().line, 9);
    assert!(p.element("joint", "nope").is_none());
    assert_eq!(p.robot().unwrap().line, 2);
}

#[test]
fn places_agree_with_a_line_search_on_third_party_files() {
    // Every link's place is the line where `<link name="NAME"` is written (the files write
    // one element start per line and no commented-out duplicates of link names).
    for rel in [data::TALOS, data::G1, data::ROMEO, data::ROMEO_LAAS_SMALL] {
        let (_, text) = data::urdf(rel);
        let parsed = read(&text).unwrap_or_else(|e| panic!("{rel}: {e}"));
        let places = &parsed.places;
        for link in &parsed.robot.links {
            let needle = format!("<link name=\"{}\"", link.name);
            let lines: Vec<usize> = text
                .lines()
                .enumerate()
                .filter(|(_, l)| l.contains(&needle) && !l.trim_start().starts_with("<!--"))
                .map(|(i, _)| i + 1)
                .collect();
            let at = places.element("link", &link.name).unwrap();
            assert_eq!(lines, vec![at.line], "{rel}: link {}", link.name);
        }
    }
}

#[test]
fn third_party_humanoids_read() {
    for (rel, links, joints) in [
        (data::TALOS, 60, 59),
        (data::G1, 39, 38),
        (data::ROMEO, 82, 81),
        (data::ROMEO_LAAS_SMALL, 83, 82),
    ] {
        let (_, text) = data::urdf(rel);
        let parsed = read(&text).unwrap_or_else(|e| panic!("{rel}: {e}"));
        // Top-level counts from Python's xml.etree on the same files.
        assert_eq!(parsed.robot.links.len(), links, "{rel}");
        assert_eq!(parsed.robot.joints.len(), joints, "{rel}");
        let m: f64 = parsed.robot.links.iter().map(|l| l.inertial.mass.value).sum();
        let expected = data::xml_total_mass(&text);
        assert!((m - expected).abs() < 1e-9 * expected, "{rel}: {m} vs {expected}");
    }
    // The texture file is refused by urdf-rs alone.
    let (_, text) = data::urdf(data::ROMEO_LAAS_SMALL);
    assert!(urdf_rs::read_from_string(&text).is_err());
}

#[test]
fn namespaced_and_foreign_elements_do_not_get_in_the_way() {
    // xacro leftovers and elements of other namespaces, declared on the root or in place.
    let text = format!(
        r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="p" value="1"/>
  <link name="a">{INERTIAL}<xacro:foo/><n:bar xmlns:n="urn:n"><n:baz/></n:bar></link>
  <link name="b">{INERTIAL}</link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><n:x xmlns:n="urn:n"/></joint>
</robot>"#
    );
    let p = read(&text).expect("read");
    assert_eq!(p.robot.links.len(), 2);
    assert_eq!(p.robot.joints.len(), 1);
    // An unbound prefix is an XML error, not a panic.
    assert!(read("<robot name=\"r\"><q:link name=\"a\"/></robot>").is_err());
}

proptest::proptest! {
    /// Cut anywhere, a URDF is an error or a robot, never a panic.
    #[test]
    fn truncated_or_cut_urdfs_never_panic(a in 0usize..600, len in 0usize..80) {
        let text = format!(
            r#"<robot name="r"><material name="m"><texture/></material><link name="a">{INERTIAL}<visual><geometry><box size="1 1 1"/></geometry></visual></link><link name="b">{INERTIAL}<collision><geometry><mesh filename="x.stl"/></geometry></collision></link><joint name="j" type="revolute"><parent link="a"/><child link="b"/><mimic joint="k"/></joint></robot>"#
        );
        let chars: Vec<char> = text.chars().collect();
        let a = a.min(chars.len());
        let b = (a + len).min(chars.len());
        let cut: String = chars[..a].iter().chain(&chars[b..]).collect();
        if let Ok(mut p) = read(&cut) {
            proptest::prop_assert!(p.robot.links.len() <= 2 && p.robot.joints.len() <= 1);
            let _ = urdf_load::lock_mimic_joints(&mut p.robot, Some(&p.places));
            let _ = urdf_load::inertia_issues(&p.robot, Some(&p.places));
        }
    }
}
