//! `headsteer robot init`: configs guessed from unmodified URDFs. On hrp2c the guess is checked
//! against the hand-made config (HRP-2's data, models/hrp2c); on TALOS against its published
//! half-sitting (its SRDF, ../shared/STACK.md); on every robot: the guess loads, its soles are
//! flat on the ground with the CoM over their centre, and the stepping fits the robot.

#[path = "../crates/urdf_load/tests/support/robot_data.rs"]
mod robot_data;

use headsteer::robot_init::{guess, load_guessed};
use headsteer::wbik::{Data, Robot};
use headsteer::{Config, wbik};

/// The robot of the config guessed for the URDF file at `path`.
fn guessed(path: &std::path::Path) -> Robot {
    load_guessed(path, &[]).unwrap().0.robot
}

/// Sole poses and CoM in the guessed half-sitting.
fn stance(r: &Robot) -> ([wbik::Pose; 2], nalgebra::Vector3<f64>) {
    let (base, q) = r.config.half_sitting(&r.model).unwrap();
    let mut d = Data::new(&r.model);
    r.model.forward_kinematics(&mut d, &base, &q).unwrap();
    let (l, rr) = r.config.sole_ids(&r.model).unwrap();
    ([*d.frame_pose(l), *d.frame_pose(rr)], d.com())
}

fn check_standing(r: &Robot, what: &str) {
    let (soles, com) = stance(r);
    for s in &soles {
        assert!(s.translation.z.abs() < 1e-6, "{what}: sole at z {}", s.translation.z);
        assert!(s.rotation.angle() < 1e-6, "{what}: sole tilted {} rad", s.rotation.angle());
    }
    let mid = (soles[0].translation.vector + soles[1].translation.vector) / 2.0;
    assert!((com - mid).xy().norm() < 1e-3, "{what}: CoM {:?} off the feet {:?}", com, mid);
    // The whole config is accepted as any config is (stepping checked against the legs).
    Config::from_robot(r.clone()).unwrap_or_else(|e| panic!("{what}: {e}"));
}

#[test]
fn hrp2c_guess_matches_the_hand_made_config() {
    let hand = headsteer::wbik::builtin::hrp2c().unwrap();
    let g = guessed(&hand.config.urdf);
    check_standing(&g, "hrp2c");
    assert_eq!(g.config.feet, hand.config.feet);
    assert_eq!(g.config.frames.base, hand.config.frames.base);
    assert_eq!(g.config.frames.chest, hand.config.frames.chest);
    // Soles where the URDF's own sole links are, in half-sitting of either config.
    let (gs, _) = stance(&g);
    let (hs, _) = stance(&hand);
    for k in 0..2 {
        let d = (gs[k].translation.vector - hs[k].translation.vector).norm();
        assert!(d < 1e-9, "sole {k}: {d} m from the hand-made one");
    }
    // The knees and their limit; the half-sitting legs within 0.5° of HRP-2's.
    assert_eq!(g.config.ik_limits_deg, hand.config.ik_limits_deg);
    for (joint, deg) in &hand.config.half_sitting_deg {
        if joint.contains("LEG") {
            let got = g.config.half_sitting_deg[joint];
            assert!((got - deg).abs() < 0.5, "{joint}: {got}° vs {deg}°");
        }
    }
    // The camera: the hand-made head_camera link (0.11, 0, 0.1) on HEAD_LINK1.
    let (link, at) = g.config.frame_on_link(&g.config.frames.head_camera);
    assert_eq!(link, "HEAD_LINK1");
    assert!((at.translation.vector - nalgebra::Vector3::new(0.11, 0.0, 0.1)).norm() < 1e-3);
    // The paper's stepping values, unscaled on the paper's robot.
    let toml = guess(&hand.urdf, "hrp2c.urdf", None).unwrap().toml;
    let guessed = headsteer::stepper::StepperParams::from_toml_str(&toml).unwrap();
    let paper = headsteer::stepper::StepperParams::from_toml_str(&hand.config.source).unwrap();
    for (a, b) in [
        (guessed.safe_radius, paper.safe_radius),
        (guessed.alpha_x, paper.alpha_x),
        (guessed.alpha_y, paper.alpha_y),
        (guessed.max_reach, paper.max_reach),
        (guessed.recovery_feet_distance, paper.recovery_feet_distance),
        // The knee model, measured: the thigh box 0.11 m wide + 2 × 5 mm, and the knee ahead
        // of the sole as the default's 0.30 m shin leaning 24° (0.122 m).
        (guessed.knee_radius, paper.knee_radius),
    ] {
        assert!((a - b).abs() < 1e-3, "{a} vs {b}");
    }
    assert!((guessed.knee_forward - 0.30 * 24f64.to_radians().sin()).abs() < 3e-3);
}

#[test]
fn talos_guess_stands_as_its_srdf_half_sitting() {
    let (path, _) = robot_data::urdf(robot_data::TALOS);
    let g = guessed(&path);
    check_standing(&g, "TALOS");
    // TALOS's SRDF half-sitting: hip pitch −23.57°, knee 49.24°, ankle pitch −25.67°.
    for (joint, deg) in [("3", -23.57), ("4", 49.24), ("5", -25.67)] {
        for side in ["left", "right"] {
            let name = format!("leg_{side}_{joint}_joint");
            let got = g.config.half_sitting_deg[&name];
            assert!((got - deg).abs() < 1.5, "{name}: {got}° vs the SRDF's {deg}°");
        }
    }
}

#[test]
fn g1_guess_stands() {
    let (path, _) = robot_data::urdf(robot_data::G1);
    let g = guessed(&path);
    check_standing(&g, "G1");
    // G1 has no sole links: the soles are offsets on the ankle roll links, and the head (no
    // neck joint) is on the torso's body.
    assert!(g.config.added_frames.contains_key("left_sole"));
    let (link, _) = g.config.frame_on_link(&g.config.frames.left_sole);
    assert_eq!(link, "left_ankle_roll_link");
}

#[test]
fn romeo_guess_stands() {
    let (path, _) = robot_data::urdf(robot_data::ROMEO);
    let g = guessed(&path);
    check_standing(&g, "Romeo");
}

#[test]
fn a_urdf_without_legs_is_refused_in_words() {
    let arm = r#"<robot name="arm"><link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link><link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let e = guess(arm, "arm.urdf", None).unwrap_err().to_string();
    assert!(e.starts_with("no humanoid found"), "{e}");
    assert!(guess("<robot", "x.urdf", None).is_err());
}

#[test]
fn scenes_are_sized_for_the_robot() {
    use headsteer::sim::scene_scale;
    use headsteer::sim_rapier::{Scene, SceneScale};
    let hrp2c = headsteer::wbik::builtin::hrp2c().unwrap();
    assert_eq!(scene_scale(&hrp2c).unwrap(), SceneScale::ONE);
    assert_eq!(
        headsteer::sim::scenario_scene("look-under-table", &hrp2c).unwrap(),
        Scene::under_table()
    );
    let (path, _) = robot_data::urdf(robot_data::TALOS);
    let talos = guessed(&path);
    let k = scene_scale(&talos).unwrap();
    // TALOS is taller and wider-armed than hrp2c: the table's underside rises with its
    // camera, the screen moves out beyond its arms.
    let scene = headsteer::sim::scenario_scene("find-hidden-object", &talos).unwrap();
    let screen = scene.prop("screen").unwrap();
    let inner = screen.pose.translation.y - screen.half_extents.y;
    let (base, q) = talos.config.half_sitting(&talos.model).unwrap();
    let mut d = Data::new(&talos.model);
    talos.model.forward_kinematics(&mut d, &base, &q).unwrap();
    let widest = d.frame_poses().iter().map(|p| p.translation.y.abs()).fold(0.0, f64::max);
    assert!(inner > widest + 0.1, "screen's inner face {inner} m, arms reach {widest} m");
    assert!(k.height > 1.0 && k.lateral >= 1.0, "{k:?}");
    let table = headsteer::sim::scenario_scene("look-under-table", &talos).unwrap();
    let t = table.prop("table").unwrap();
    let underside = t.pose.translation.z - t.half_extents.z;
    let cam = talos.model.frame_id(&talos.config.frames.head_camera).unwrap();
    let cam_z = d.frame_pose(cam).translation.z;
    // hrp2c: camera 1.40 m, underside 1.10 m; the same ratio on TALOS.
    assert!(underside < cam_z - 0.2 && underside > 0.7 * cam_z, "{underside} vs camera {cam_z}");
}
