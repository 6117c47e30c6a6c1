//! The hrp2c standing in half-sitting: exact start, 20 s without drift or fall, ground forces
//! and centre of pressure against statics.

mod common;

use common::{tilt, world};
use nalgebra::Vector3;
use sim_rapier::{Foot, Scene, SimSettings};

const G: f64 = 9.81;

#[test]
fn starts_exactly_in_half_sitting_with_the_soles_on_the_ground() {
    let w = world(SimSettings::default(), &Scene::empty());
    let robot = wbik::builtin::hrp2c().unwrap();
    let model = &robot.model;
    let (base, q) = robot.config.half_sitting(model).unwrap();
    let m = w.measurement();
    // hrp2c lists parents before children: the world's joint order is wbik's q order.
    assert_eq!(w.joint_names(), model.joint_names().collect::<Vec<_>>());
    // Joint positions by name, read back from Rapier's multibody coordinates (f32).
    for (i, name) in model.joint_names().enumerate() {
        let k = w.joint_index(name).unwrap();
        assert!((m.q[k] - q[i]).abs() < 1e-6, "{name}: {} vs {}", m.q[k], q[i]);
    }
    assert!((m.base_pose.translation.vector - base.translation.vector).norm() < 1e-6);
    // Every frame where wbik's own forward kinematics puts it (an independent loader).
    let mut data = wbik::Data::new(model);
    model.forward_kinematics(&mut data, &base, &q).unwrap();
    for (f, frame) in model.frames().iter().enumerate() {
        let expected = data.frame_pose(wbik::FrameId(f));
        let got = w.link_pose(&frame.name).unwrap();
        let dp = (got.translation.vector - expected.translation.vector).norm();
        let dr = got.rotation.angle_to(&expected.rotation);
        assert!(dp < 2e-6 && dr < 2e-6, "{}: {dp} m, {dr} rad off", frame.name);
    }
    for sole in ["l_sole", "r_sole"] {
        assert!(w.link_pose(sole).unwrap().translation.z.abs() < 1e-6, "{sole} not on the ground");
    }
    // Mass and centre of mass from Rapier's bodies against wbik's model.
    assert!((w.total_mass() - model.total_mass()).abs() < 1e-4);
    assert!((w.com() - data.com()).norm() < 1e-5, "{:?} vs {:?}", w.com(), data.com());
}

#[test]
fn stands_for_20_s_with_statics_holding() {
    let settings = SimSettings::default();
    let mut w = world(settings.clone(), &Scene::empty());
    let command = w.command().to_vec();
    let base0 = w.measurement().base_pose.translation.vector;
    let mg = w.total_mass() * G;
    let n = (20.0 / settings.control_period()).round() as usize;
    let (mut sag, mut creep, mut max_tilt) = (0.0f64, 0.0f64, 0.0f64);
    let (mut force_err, mut cop_err) = (0.0f64, 0.0f64);
    let mut settled_base = None;
    let mut mean_force = 0.0;
    let mut settled = 0;
    let robot = wbik::builtin::hrp2c().unwrap();
    let (half_length, half_width) = (robot.config.feet.length / 2.0, robot.config.feet.width / 2.0);
    for k in 0..n {
        let m = w.step(&command).unwrap().clone();
        assert!(m.fall.is_none(), "fell: {:?}", m.fall);
        let base = m.base_pose.translation.vector;
        max_tilt = max_tilt.max(tilt(&m));
        // Statics hold once the start-up sway (the joints taking the load) has died out.
        if m.time < 2.0 {
            sag = sag.max((base - base0).norm());
            continue;
        }
        // After it the base stays put: any motion is creep (feet sliding, joints yielding).
        let at_2s = *settled_base.get_or_insert(base);
        creep = creep.max((base - at_2s).norm());
        settled += 1;
        mean_force += m.total_normal_force;
        force_err = force_err.max((m.total_normal_force - mg).abs() / mg);
        let com = w.com();
        let cop = m.cop.expect("standing robot has a centre of pressure");
        cop_err = cop_err.max((cop - com).xy().norm());
        // Both feet carry weight, each CoP inside its sole rectangle.
        for (side, sole) in [(Foot::Left, "l_sole"), (Foot::Right, "r_sole")] {
            let f = &m.feet[side];
            assert!(f.in_contact && f.force.z > 0.2 * mg, "k {k}: foot {side:?} unloaded");
            let local = w.link_pose(sole).unwrap().inverse_transform_point(&f.cop.unwrap().into());
            assert!(
                local.x.abs() < half_length && local.y.abs() < half_width && local.z.abs() < 1e-3
            );
        }
        // The two feet together: horizontal forces cancel (no external force).
        let total = m.feet[Foot::Left].force + m.feet[Foot::Right].force;
        assert!(total.xy().norm() < 0.01 * mg, "net horizontal ground force {total:?}");
    }
    mean_force /= settled as f64;
    eprintln!(
        "20 s standing: start-up sag {:.3} mm, creep after 2 s {:.4} mm, tilt {:.3} deg, normal force max error {:.3} % (mean {:.4} %), CoP-CoM max {:.3} mm",
        sag * 1e3,
        creep * 1e3,
        max_tilt.to_degrees(),
        force_err * 100.0,
        (mean_force - mg) / mg * 100.0,
        cop_err * 1e3
    );
    // Before issue 17: sag 0.71 mm, creep 0.24 mm (the base crept back 0.24 mm in 18 s).
    assert!(sag < 2e-3, "base sagged {sag} m at start-up");
    assert!(creep < 1e-4, "base crept {creep} m after settling");
    assert!(max_tilt < 0.5f64.to_radians(), "base tilted {max_tilt} rad");
    assert!(force_err < 0.005, "total normal force off m·g by {} %", force_err * 100.0);
    assert!(((mean_force - mg) / mg).abs() < 5e-4, "mean normal force {mean_force} vs m·g {mg}");
    assert!(cop_err < 2e-3, "CoP {cop_err} m from the CoM's ground projection");
}

/// A steady horizontal push on the base: friction at the feet balances it, and the centre of
/// pressure moves forward by F·h / (m·g) (moment balance, h the height where F acts).
#[test]
fn friction_and_cop_balance_a_steady_push() {
    let settings = SimSettings::default();
    let mut w = world(settings.clone(), &Scene::empty());
    let command = w.command().to_vec();
    let push = Vector3::new(30.0, -10.0, 0.0);
    w.set_base_force(&push).unwrap();
    let mg = w.total_mass() * G;
    let (mut f_sum, mut shift_sum, mut expected_sum, mut n) = (Vector3::zeros(), 0.0, 0.0, 0.0);
    for _ in 0..(4.0 / settings.control_period()) as usize {
        let m = w.step(&command).unwrap().clone();
        assert!(m.fall.is_none());
        if m.time < 2.0 {
            continue;
        }
        // Where the push acts: the base's centre of mass (the BODY link's, 0.16 m above the
        // waist origin in the URDF).
        let h = (m.base_pose * nalgebra::Point3::new(0.0, 0.0, 0.16)).z;
        let com = w.com();
        let cop = m.cop.unwrap();
        f_sum += m.feet[Foot::Left].force + m.feet[Foot::Right].force;
        shift_sum += cop.x - com.x;
        expected_sum += push.x * h / mg;
        n += 1.0;
    }
    let f = f_sum / n;
    assert!((f.x + push.x).abs() < 0.5 && (f.y + push.y).abs() < 0.5, "ground force {f:?}");
    assert!((f.z - mg).abs() < 1e-3 * mg);
    let (shift, expected) = (shift_sum / n, expected_sum / n);
    eprintln!("push: CoP − CoM {:.2} mm, F·h/(m·g) {:.2} mm", shift * 1e3, expected * 1e3);
    assert!((shift - expected).abs() < 0.05 * expected, "CoP shift {shift} vs {expected}");
}

/// The literal alternative, 1 ms physics steps (collision detection every millisecond),
/// passes the same standing checks (shorter run).
#[test]
fn one_millisecond_steps_stand_too() {
    let settings =
        SimSettings::builder().dt(0.001).substeps(5).solver_iterations(1).build().unwrap();
    let mut w = world(settings.clone(), &Scene::empty());
    let command = w.command().to_vec();
    let base0 = w.measurement().base_pose.translation.vector;
    let mg = w.total_mass() * G;
    for _ in 0..(5.0 / settings.control_period()).round() as usize {
        let m = w.step(&command).unwrap().clone();
        assert!(m.fall.is_none());
        assert!((m.base_pose.translation.vector - base0).norm() < 2e-3);
        assert!(tilt(&m) < 0.5f64.to_radians());
        if m.time > 2.0 {
            assert!((m.total_normal_force - mg).abs() < 0.01 * mg);
            assert!((m.cop.unwrap() - w.com()).xy().norm() < 5e-3);
        }
    }
}
