//! The controller in the loop with the Rapier world: the paper's three scenarios judged from
//! what the world measures (no fall, the measured CoP inside the support polygon of the feet
//! on the ground at every tick, the kinematic world's pass marks, the object seen by the head
//! camera), the stabilizer against open loop, joints sent by name, determinism, bad input.

use headsteer::sim_rapier::{Scene, SimError, look_at};
use headsteer::{
    Command, Config, FnObserver, ImageSettings, Scenario, Simulation, SimulationError,
    SimulationSettings, StabilizerSettings, Summary, Tick, Trajectory,
};
use nalgebra::Point3;

/// The CoP stays at least this far inside the support polygon at every tick (m): 1 cm of a
/// 14 cm wide sole; a CoP on the edge means the foot is tipping.
const COP_MARGIN: f64 = 0.01;

fn run(name: &str) -> (Summary, Simulation) {
    let scenario = Scenario::builtin(name).unwrap();
    let mut sim = Simulation::for_scenario(Config::builtin().unwrap(), name).unwrap();
    let summary = sim.runner_mut().run_scenario(&scenario, &mut []).unwrap();
    println!("{summary:#?}");
    (summary, sim)
}

/// Checks every scenario must pass in the Rapier world.
fn common(s: &Summary) {
    assert_eq!(s.world, "rapier");
    assert!(!s.fell, "fell at {:?} s", s.fall_time_s);
    let margin = s.min_cop_margin_m.expect("a measured CoP margin");
    assert!(
        margin >= COP_MARGIN,
        "measured CoP {margin} m inside the support polygon at {:?} s",
        s.min_cop_margin_time_s
    );
    // The plan itself is as good as in the kinematic world.
    assert!(s.min_zmp_margin_m > 0.02, "planned ZMP margin {}", s.min_zmp_margin_m);
    assert_eq!(s.joint_limit_violations, 0);
    assert_eq!(s.feet_collisions, 0);
    assert_eq!(s.failures, 0);
    assert_eq!(s.refused_commands, 0);
    // Feet on the ground hold: at most 5 mm of slip between two ticks.
    assert!(s.max_support_slip_m < 5e-3, "a supporting foot slid {} m", s.max_support_slip_m);
    // The run judged itself by the same marks (controller::marks), a foot always down.
    assert!(s.passed, "{:#?}", s.pass_marks);
    assert_eq!(s.no_contact_ticks, 0);
    assert!(s.pass_marks.iter().any(|m| m.name == "cop_margin_m"));
}

#[test]
fn turn_on_spot() {
    let (s, _) = run("turn-on-spot");
    common(&s);
    let turned = s.turned_rad.to_degrees();
    assert!((turned - 360.0).abs() <= 10.0, "turned {turned}° (measured base)");
    assert!(s.steps <= 11, "{} steps (HRP-2 needed 11)", s.steps);
    assert!(s.base_displacement_m < 0.25, "on the spot: moved {} m", s.base_displacement_m);
    assert_eq!(s.object_visible, None, "no object in this scene");
}

/// Whether any pixel of an RGB8 image has the target's colour.
fn target_in(rgb: &[u8]) -> bool {
    rgb.chunks_exact(3).any(|p| headsteer::sim_rapier::camera::is_target_colour([p[0], p[1], p[2]]))
}

#[test]
fn find_hidden_object() {
    // With the head camera image on: the run is the same (rendering changes nothing), and
    // every image (10 Hz) is compared with `object_visible` at its tick.
    let name = "find-hidden-object";
    let scenario = Scenario::builtin(name).unwrap();
    let config = Config::builtin().unwrap();
    let settings = SimulationSettings::for_config(&config)
        .unwrap()
        .into_builder()
        .image(ImageSettings::default())
        .build()
        .unwrap();
    let mut sim = Simulation::new(config, settings, &Scene::hidden_object()).unwrap();
    let start = sim.observation().camera.clone().expect("an image at the start");
    assert_eq!(start.time, 0.0);
    assert!(!target_in(&start.rgb), "the object's colour is in the first image");
    assert_eq!(sim.observation().visible, Some(false));
    let mut seen: Vec<(f64, bool, bool)> = Vec::new();
    let mut compare = FnObserver(|t: &Tick<'_>| {
        let o = t.observation.unwrap();
        if let Some(c) = o.camera.as_ref().filter(|c| c.time == o.time) {
            seen.push((o.time, target_in(&c.rgb), o.visible.unwrap()));
        }
    });
    let s = sim.runner_mut().run_scenario(&scenario, &mut [&mut compare]).unwrap();
    println!("{s:#?}");
    let last = sim.observation().camera.clone().unwrap();
    assert!(target_in(&last.rgb), "the object's colour is not in the last image");
    assert_eq!(sim.observation().visible, Some(true));
    let n = seen.len();
    assert!(n as f64 >= s.duration_s * 10.0 - 1.0, "{n} images in {} s", s.duration_s);
    let disagree: Vec<_> = seen.iter().filter(|(_, img, vis)| img != vis).collect();
    println!("image and object_visible disagree at {} of {n} images: {disagree:?}", disagree.len());
    assert!(disagree.len() * 50 <= n, "disagree at {} of {n} images", disagree.len());
    let first_in_image = seen.iter().find(|(_, img, _)| *img).unwrap().0;
    let first_visible = s.object_first_seen_s.unwrap();
    assert!(
        (first_in_image - first_visible).abs() <= 0.5,
        "{first_in_image} s vs {first_visible} s"
    );
    if let Ok(dir) = std::env::var("HEADSTEER_CAMERA_FIGURES") {
        let dir = std::path::Path::new(&dir);
        std::fs::create_dir_all(dir).unwrap();
        for (img, stem) in [(&start, "head_camera_start"), (&last, "head_camera_after_turn")] {
            let path = dir.join(format!("{stem}.png"));
            headsteer::plot::write_rgb_png(&path, img.width, img.height, &img.rgb, 4).unwrap();
        }
    }
    common(&s);
    assert!(s.base_displacement_m >= 1.5, "walked {} m (measured base)", s.base_displacement_m);
    let turned = s.turned_rad.to_degrees();
    assert!((turned - 180.0).abs() <= 20.0, "turned {turned}° (measured base)");
    // Hidden at the start, seen once the robot has turned around to look back.
    assert_eq!(s.object_visible_at_start, Some(false));
    assert_eq!(s.object_visible, Some(true));
    let seen = s.object_first_seen_s.unwrap();
    let turn_starts = 66.0; // the script's yaw begins at 66 s, after the walk
    assert!(seen > turn_starts, "first seen at {seen} s, before the turn");

    // The screen is what hides it from the start: a camera at the start head camera's
    // position looking straight at the object does not see it, but sees it without the screen.
    let config = Config::builtin().unwrap();
    let settings = SimulationSettings::for_config(&config).unwrap();
    let fresh = Simulation::new(config.clone(), settings.clone(), &Scene::hidden_object()).unwrap();
    let world = fresh.world();
    let eye = Point3::from(world.link_pose("head_camera").unwrap().translation.vector);
    let object = Point3::from(world.scene().prop("object").unwrap().pose.translation.vector);
    let cam = &settings.camera;
    let straight = look_at(eye, object);
    assert!(!world.is_visible(&straight, cam.h_fov, cam.v_fov, cam.range, "object").unwrap());
    let object_only = Scene::builder()
        .prop(
            "object",
            headsteer::sim_rapier::PropKind::Target,
            world.scene().prop("object").unwrap().half_extents,
            world.scene().prop("object").unwrap().pose,
        )
        .build()
        .unwrap();
    let open = Simulation::new(config, settings.clone(), &object_only).unwrap();
    assert!(open.world().is_visible(&straight, cam.h_fov, cam.v_fov, cam.range, "object").unwrap());
    // ...and the robot never walked into the screen or the stand.
    assert!(sim.measurement().fall.is_none());
}

#[test]
fn look_under_table() {
    let (s, sim) = run("look-under-table");
    common(&s);
    assert!(s.com_height_drop_m >= 0.12, "CoM dropped {} m (measured)", s.com_height_drop_m);
    assert_eq!(s.object_visible_at_start, Some(false));
    assert_eq!(s.object_visible, Some(true));
    // Seen once the head is down: the script starts lowering at 1 s; at the end the robot is
    // still crouched, its camera well below the start's, and sees it.
    assert!(s.object_first_seen_s.unwrap() > 1.0);
    let start = Simulation::new(
        Config::builtin().unwrap(),
        SimulationSettings::for_config(&Config::builtin().unwrap()).unwrap(),
        &Scene::under_table(),
    )
    .unwrap();
    let z0 = start.world().link_pose("head_camera").unwrap().translation.z;
    let z1 = sim.world().link_pose("head_camera").unwrap().translation.z;
    assert!(z1 < z0 - 0.1, "head camera at {z1} m, started at {z0} m");
    assert_eq!(sim.observation().visible, Some(true));
}

fn settings(stabilizer: StabilizerSettings) -> SimulationSettings {
    SimulationSettings::for_config(&Config::builtin().unwrap())
        .unwrap()
        .into_builder()
        .stabilizer(stabilizer)
        .build()
        .unwrap()
}

/// The first 11 s of turn-on-spot (two turning steps), with or without the stabilizer.
fn two_turning_steps(stabilizer: StabilizerSettings) -> Trajectory {
    let config = Config::builtin().unwrap();
    let commands = Scenario::builtin("turn-on-spot").unwrap().commands(0.005);
    let mut sim = Simulation::new(config, settings(stabilizer), &Scene::empty()).unwrap();
    let t = sim.run(&commands[..2200]).unwrap();
    assert!(t.steps[t.ticks - 1] >= 2, "two steps in 11 s");
    t
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

#[test]
fn the_stabilizer_keeps_the_cop_off_the_sole_edges() {
    // Open loop, a landing foot that meets the floor early takes the weight at once and rolls
    // the robot onto the edge of the other sole; the stabilizer lets it land flat.
    let open = two_turning_steps(StabilizerSettings::open_loop());
    let closed = two_turning_steps(StabilizerSettings::default());
    let (m_open, m_closed) = (min(&open.cop_margin), min(&closed.cop_margin));
    println!("CoP margin: open loop {m_open:.4} m, stabilized {m_closed:.4} m");
    assert!(m_open < 0.005, "open loop the CoP reaches a sole edge (margin {m_open})");
    assert!(m_closed >= COP_MARGIN, "stabilized margin {m_closed}");
    let edge = |t: &Trajectory| t.cop_margin.iter().filter(|m| **m < 0.005).count();
    println!(
        "ticks with the CoP within 5 mm of an edge: open {}, stabilized {}",
        edge(&open),
        edge(&closed)
    );
    assert_eq!(edge(&closed), 0);
    // Open loop the joints get exactly the controller's configuration.
    let sim_open = {
        let mut sim = Simulation::new(
            Config::builtin().unwrap(),
            settings(StabilizerSettings::open_loop()),
            &Scene::empty(),
        )
        .unwrap();
        sim.tick(&Command::new([0.0, 0.0, 0.0, 0.0, 0.0, 0.3])).unwrap();
        sim
    };
    let planned = &sim_open.state().q;
    for (k, &w) in sim_open.joint_map().iter().enumerate() {
        assert_eq!(sim_open.command()[w], planned[k]);
    }
    // Stabilized, the offsets are small (mrad) and on the legs only.
    let (tilt, height) = {
        let mut sim = Simulation::new(
            Config::builtin().unwrap(),
            settings(StabilizerSettings::default()),
            &Scene::empty(),
        )
        .unwrap();
        for _ in 0..200 {
            sim.tick(&Command::ZERO).unwrap();
        }
        let names: Vec<String> =
            sim.controller().config().robot.model.joint_names().map(str::to_string).collect();
        for (k, dq) in sim.joint_offsets().iter().enumerate() {
            if !names[k].contains("LEG") {
                assert_eq!(*dq, 0.0, "{} offset", names[k]);
            }
            assert!(dq.abs() < 0.01, "{} offset {dq}", names[k]);
        }
        sim.sole_offsets()
    };
    assert!(tilt.iter().all(|t| t.norm() < 0.01) && height.abs() < 2e-3, "{tilt:?} {height}");
}

fn bits(t: &Trajectory) -> Vec<u64> {
    let cols = [
        &t.time,
        &t.q_command,
        &t.q,
        &t.base_position,
        &t.base_orientation,
        &t.com,
        &t.cop,
        &t.cop_feet,
        &t.force,
        &t.cop_margin,
    ];
    cols.iter().flat_map(|c| c.iter().map(|v| v.to_bits())).collect()
}

#[test]
fn same_inputs_give_bit_identical_trajectories() {
    let run = || {
        let config = Config::builtin().unwrap();
        let commands = Scenario::builtin("find-hidden-object").unwrap().commands(0.005);
        let mut sim = Simulation::new(
            config.clone(),
            SimulationSettings::for_config(&config).unwrap(),
            &Scene::hidden_object(),
        )
        .unwrap();
        // 7 s: standing, the first forward steps.
        sim.run(&commands[..1400]).unwrap()
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(run);
        let b = s.spawn(run);
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(a.steps[a.ticks - 1] >= 1, "the run includes a step");
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.contact, b.contact);
    assert_eq!(a.phase, b.phase);
}

/// The hrp2c URDF with its `<joint>` elements in reverse order: the "real robot" lists its
/// joints in another order than the controller's model.
fn reversed_joints(urdf: &str) -> String {
    let mut joints = Vec::new();
    let mut rest = String::new();
    let mut s = urdf;
    while let Some(start) = s.find("<joint ") {
        rest.push_str(&s[..start]);
        let end = s[start..].find("</joint>").unwrap() + start + "</joint>".len();
        joints.push(&s[start..end]);
        s = &s[end..];
    }
    let close = rest.len();
    rest.push_str(s);
    let (head, tail) = rest.split_at(close);
    let mut out = head.to_string();
    for j in joints.iter().rev() {
        out.push_str(j);
        out.push('\n');
    }
    out.push_str(tail);
    out
}

#[test]
fn joints_go_to_the_world_by_name() {
    let config = Config::builtin().unwrap();
    let urdf = reversed_joints(&config.robot.urdf);
    let settings = SimulationSettings::for_config(&config).unwrap();
    let mut same = Simulation::new(config.clone(), settings.clone(), &Scene::empty()).unwrap();
    let mut other =
        Simulation::with_world_urdf(config.clone(), settings.clone(), &Scene::empty(), Some(&urdf))
            .unwrap();
    let n = other.joint_map().len();
    assert_ne!(other.joint_map(), same.joint_map(), "the world's order differs");
    assert!(other.joint_map().iter().enumerate().any(|(k, &w)| k != w));
    let mut sorted = other.joint_map().to_vec();
    sorted.sort_unstable();
    assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "a permutation");
    // Look around and lower the head for 2 s: the same motion, joint by joint.
    for k in 0..400 {
        let t = k as f64 * 0.005;
        let c = Command::new([0.0, 0.0, -0.5, 0.0, 0.4 * t.sin(), 0.6 * (0.7 * t).sin()]);
        same.tick(&c).unwrap();
        other.tick(&c).unwrap();
    }
    let (a, b) = (same.measured_q(), other.measured_q());
    let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    // Not bit-identical: the multibody's link order changes the contact solver's summation
    // order (2.3 mrad after 2 s here); a joint sent to the wrong name differs by tenths.
    assert!(worst < 1e-2, "measured joints differ by {worst} rad");
    let moved = a.iter().zip(&same.state().q).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(moved < 0.05, "measured follows the plan within {moved} rad");
    let head = config.robot.model.joint_index("HEAD_JOINT1").unwrap();
    assert!(
        (a[head]
            - Config::builtin().unwrap().robot.config.half_sitting_q(&config.robot.model).unwrap()
                [head])
            .abs()
            > 0.01,
        "the head moved"
    );

    // A world without one of the controller's joints is refused at construction.
    let renamed = config.robot.urdf.replace("\"HEAD_JOINT1\"", "\"NECK_PITCH\"");
    let err =
        Simulation::with_world_urdf(config, settings, &Scene::empty(), Some(&renamed)).unwrap_err();
    assert_eq!(err, SimulationError::World(SimError::UnknownJoint("HEAD_JOINT1".into())));
}

#[test]
fn the_robot_starts_exactly_in_half_sitting_on_its_soles() {
    let config = Config::builtin().unwrap();
    let sim = Simulation::new(
        config.clone(),
        SimulationSettings::for_config(&config).unwrap(),
        &Scene::empty(),
    )
    .unwrap();
    let (base, q) = config.robot.config.half_sitting(&config.robot.model).unwrap();
    for (k, v) in sim.measured_q().iter().enumerate() {
        assert!((v - q[k]).abs() < 1e-6, "joint {k}: {v} vs {}", q[k]);
    }
    let m = sim.measurement();
    assert!((m.base_pose.translation.vector - base.translation.vector).norm() < 1e-6);
    for sole in ["l_sole", "r_sole"] {
        let z = sim.world().link_pose(sole).unwrap().translation.z;
        assert!(z.abs() < 2e-6, "{sole} at z = {z}");
    }
    assert!(sim.observation().cop_margin > 0.1, "CoP at the centre of the feet");
}

#[test]
fn bad_input_is_refused_and_the_robot_keeps_standing() {
    let config = Config::builtin().unwrap();
    let good = SimulationSettings::for_config(&config).unwrap();
    let mut bad_camera = good.clone();
    bad_camera.camera.h_fov = f64::NAN;
    assert!(matches!(
        Simulation::new(config.clone(), bad_camera, &Scene::empty()),
        Err(SimulationError::Settings(_))
    ));
    let mut bad_stabilizer = good.clone();
    bad_stabilizer.stabilizer.ankle_damping = 0.0;
    assert!(matches!(
        Simulation::new(config.clone(), bad_stabilizer, &Scene::empty()),
        Err(SimulationError::Settings(_))
    ));
    assert_eq!(
        Simulation::new(
            config.clone(),
            good.clone().into_builder().target("nothing").build().unwrap(),
            &Scene::empty()
        )
        .unwrap_err(),
        SimulationError::World(SimError::UnknownProp("nothing".into()))
    );
    assert!(headsteer::scene_by_name("moon", &config.robot).is_err());
    assert!(headsteer::sim::check_scene_name("moon").is_err());
    assert_eq!(
        headsteer::scene_by_name("under-table", &config.robot).unwrap(),
        Scene::under_table()
    );

    // Non-finite and out-of-range commands are refused by the controller (as no input): the
    // robot keeps standing, exactly like a robot that got no input at all.
    let mut sim = Simulation::new(config.clone(), good.clone(), &Scene::empty()).unwrap();
    let mut idle = Simulation::new(config, good, &Scene::empty()).unwrap();
    let bad = [
        Command::new([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]),
        Command::new([0.0, 0.0, 0.0, 0.0, 0.0, f64::INFINITY]),
        Command::new([0.0, 3.0, 0.0, 0.0, 0.0, 0.0]),
    ];
    for k in 0..300 {
        sim.tick(&bad[k % 3]).unwrap();
        idle.tick(&Command::ZERO).unwrap();
    }
    assert_eq!(sim.state().refused_total, 300);
    assert_eq!(sim.measurement(), idle.measurement());
    assert!(!sim.observation().fell() && sim.observation().cop_margin > 0.1);
}

#[test]
fn the_cli_runs_a_scenario_in_the_rapier_world() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_headsteer"))
        .args(["run", "--scenario", "look-under-table", "--world", "rapier", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["world"], "rapier");
    assert_eq!(v["fell"], false);
    assert_eq!(v["object_visible"], true);
    assert!(v["min_cop_margin_m"].as_f64().unwrap() >= COP_MARGIN);
    // The kinematic world measures no CoP and has no object.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_headsteer"))
        .args(["run", "--scenario", "look-under-table", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["world"], "kinematic");
    assert!(v["min_cop_margin_m"].is_null() && v["object_visible"].is_null());
    // A bad world name is a one-line error.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_headsteer"))
        .args(["run", "--scenario", "turn-on-spot", "--world", "mars"])
        .output()
        .unwrap();
    assert!(!out.status.success());
}

#[test]
fn a_scenario_with_the_stabilizer_off_is_the_open_loop_run() {
    // The settings reach the runner: open loop, the same scenario is a different run.
    let config = Config::builtin().unwrap();
    let scenario = Scenario::parse(
        "short",
        "0.0, 0, 0, 0, 0, 0, 0\n1.0, 0, 0, -0.5, 0, 0.3, 0\n2.0, 0, 0, 0, 0, 0, 0\n",
    )
    .unwrap();
    let run = |s: StabilizerSettings| {
        let mut sim = Simulation::new(config.clone(), settings(s), &Scene::empty()).unwrap();
        sim.runner_mut().run_scenario(&scenario, &mut []).unwrap();
        sim.measurement().clone()
    };
    let (a, b) = (run(StabilizerSettings::default()), run(StabilizerSettings::open_loop()));
    assert!(a.fall.is_none() && b.fall.is_none());
    assert_ne!(a.q, b.q);
}
