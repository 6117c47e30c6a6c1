//! What the world makes of URDFs the model loads as Pinocchio does: movable mimic joints
//! locked, non-physical inertias repaired by the documented rule, visual-only elements
//! ignored, errors placed.

use std::collections::BTreeMap;

use nalgebra::Isometry3;
use sim_rapier::{Scene, SimError, SimSettings, Urdf, World};

#[path = "../../urdf_load/tests/support/robot_data.rs"]
mod data;

/// A base and two feet; `extra` adds links and joints.
fn tiny(extra: &str) -> String {
    let inertial = |m: f64| {
        format!(
            r#"<inertial><mass value="{m}"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#
        )
    };
    format!(
        r#"<robot name="tiny">
  <material name="m"><texture/></material>
  <link name="base">{}<collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
    <visual><geometry><box size="1 1 1"/></geometry><material name="v"><texture/></material></visual></link>
  <link name="lf">{}<collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="rf">{}<collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="lj" type="revolute"><parent link="base"/><child link="lf"/><origin xyz="0 0.1 -0.2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="50" velocity="1"/></joint>
  <joint name="rj" type="revolute"><parent link="base"/><child link="rf"/><origin xyz="0 -0.1 -0.2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="50" velocity="1"/></joint>
{extra}
</robot>"#,
        inertial(2.0),
        inertial(1.0),
        inertial(1.0)
    )
}

fn build(urdf: &str) -> Result<World, SimError> {
    let settings = SimSettings::builder().feet("lf", "rf").build().unwrap();
    let base = Isometry3::translation(0.0, 0.0, 0.4);
    World::new(Urdf::Text(urdf), settings, &BTreeMap::new(), &base, &Scene::empty())
}

/// A link `x` fixed to the base with inertia diag(a, b, c).
fn with_x(a: f64, b: f64, c: f64) -> String {
    tiny(&format!(
        r#"<link name="x"><inertial><origin xyz="0.05 0 0"/><mass value="1"/><inertia ixx="{a}" ixy="0" ixz="0" iyy="{b}" iyz="0" izz="{c}"/></inertial></link>
  <joint name="fx" type="fixed"><parent link="base"/><child link="x"/></joint>"#
    ))
}

#[test]
fn a_movable_mimic_joint_is_locked_and_not_commanded() {
    let w = build(&tiny(
        r#"<link name="x"><inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="m" type="revolute"><parent link="lf"/><child link="x"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="lj" multiplier="2"/></joint>"#,
    ))
    .unwrap();
    assert_eq!(w.joint_names(), ["lj", "rj"], "the follower is not a joint of the world");
    assert_eq!(w.locked_mimic_joints().len(), 1);
    assert_eq!(w.locked_mimic_joints()[0].joint, "m");
    assert!((w.total_mass() - 4.5).abs() < 1e-6, "its link still weighs");
    // Fixed at offset 0: where the joint's origin puts it.
    let x = w.link_pose("x").unwrap().translation.vector;
    let lf = w.link_pose("lf").unwrap().translation.vector;
    assert!((x - lf - nalgebra::Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-6, "{x} vs {lf}");
}

#[test]
fn a_non_physical_inertia_is_replaced_by_the_nearest_valid_one() {
    // diag(1, 1, 5) breaks 5 ≤ 1 + 1 by 3; the nearest valid moments move along (1, 1, −1)
    // by 3/3: (2, 2, 4) (closed form). The world must equal one built with (2, 2, 4) written.
    let bad = build(&with_x(1.0, 1.0, 5.0)).unwrap();
    let written = build(&with_x(2.0, 2.0, 4.0)).unwrap();
    assert!(written.inertia_repairs().is_empty());
    let r = bad.inertia_repairs();
    assert_eq!(r.len(), 1);
    assert_eq!(r[0].link, "x");
    assert_eq!(r[0].moments, [1.0, 1.0, 5.0]);
    for (got, want) in r[0].repaired.iter().zip([2.0, 2.0, 4.0]) {
        assert!((got - want).abs() < 1e-12, "{:?}", r[0].repaired);
    }
    let (a, b) = (bad.inertia_about_com(), written.inertia_about_com());
    assert!((a - b).abs().max() < 1e-5, "{a} vs {b}");
}

#[test]
fn errors_name_the_line_and_the_file() {
    let ghost = tiny(
        r#"<link name="x"/><joint name="g" type="revolute"><parent link="base"/><child link="x"/><axis xyz="1 0 0"/><mimic joint="ghost"/></joint>"#,
    );
    let e = build(&ghost).unwrap_err();
    assert!(e.to_string().contains("line 11, column 106"), "{e}");
    assert!(
        e.to_string().contains("<mimic> in <joint name=\"g\">: joint 'g' mimics joint 'ghost'"),
        "{e}"
    );
    let dir = std::env::temp_dir().join(format!("sim-rapier-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ghost.urdf");
    std::fs::write(&path, &ghost).unwrap();
    let settings = SimSettings::builder().feet("lf", "rf").build().unwrap();
    let base = Isometry3::translation(0.0, 0.0, 0.4);
    let e = World::new(Urdf::File(&path), settings, &BTreeMap::new(), &base, &Scene::empty())
        .unwrap_err();
    assert!(e.to_string().contains(&format!("{}: line 11, column 106", path.display())), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `text` without its `<collision>` blocks (not what these tests are about).
fn without_collisions(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find("<collision") {
        out.push_str(&rest[..start]);
        let end = rest[start..].find("</collision>").expect("closed") + start;
        rest = &rest[end + "</collision>".len()..];
    }
    out.push_str(rest);
    out
}

#[test]
fn romeo_gets_its_five_inertias_repaired() {
    let (_, text) = data::urdf(data::ROMEO_LAAS_SMALL);
    let text = without_collisions(&text);
    let settings = SimSettings::builder().feet("l_sole", "r_sole").build().unwrap();
    let base = Isometry3::translation(0.0, 0.0, 1.0);
    let mut w = World::new(Urdf::Text(&text), settings, &BTreeMap::new(), &base, &Scene::empty())
        .expect("Romeo builds");
    let names: Vec<&str> = w.inertia_repairs().iter().map(|r| r.link.as_str()).collect();
    assert_eq!(
        names,
        ["LShoulderYaw_link", "LElbowYaw_link", "body", "LHipPitch_link", "RHipPitch_link"]
    );
    for r in w.inertia_repairs() {
        let [a, b, c] = r.repaired;
        assert!(a > 0.0 && a <= b && b <= c && c <= a + b * (1.0 + 1e-12), "{r}");
    }
    // Rapier's bodies against the XML's masses; moving bodies without mass get 1 g each.
    let xml = data::xml_total_mass(&text);
    assert!((w.total_mass() - xml).abs() < 5e-3, "{} vs {xml}", w.total_mass());
    assert_eq!(w.joint_names().len(), 33);
    let hold = w.command().to_vec();
    for _ in 0..40 {
        let m = w.step(&hold).unwrap();
        assert!(m.q.iter().chain(m.qdot.iter()).all(|v| v.is_finite()));
    }
}
