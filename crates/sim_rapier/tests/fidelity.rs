//! The fast world against the plain one: the hrp2c with its arms split off as their own
//! multibodies, joint limits in the solver only near them, 1.67 ms sub-steps, has the same
//! mass and inertia, moves like a 1 ms single-multibody reference run, and leaving far limits
//! out of the solver changes nothing at all.

mod common;

use common::{blend, half_sitting, shift_and_lift, urdf_path, world};
use nalgebra::{Matrix3, Vector3};
use sim_rapier::{Measurement, Scene, SimSettings, Urdf, World};

/// The reference: the whole robot one multibody, every limit in the solver, 1 ms sub-steps,
/// a converged constraint solve (8 iterations a sub-step).
fn reference() -> SimSettings {
    SimSettings::builder()
        .split_joints(&[])
        .limit_margin(f64::INFINITY)
        .solver_iterations(5)
        .pgs_iterations(8)
        .build()
        .unwrap()
}

#[test]
fn the_split_robot_has_the_same_mass_and_inertia() {
    let w = world(SimSettings::default(), &Scene::empty());
    assert_eq!(w.multibody_dofs(), vec![22, 12, 12], "base, legs, chest, head; two arms");
    let one = world(SimSettings::builder().split_joints(&[]).build().unwrap(), &Scene::empty());
    assert_eq!(one.multibody_dofs(), vec![36]);
    // Against wbik's own loader and kinematics: mass, centre of mass, and the inertia about
    // it (every body's inertia moved to the CoM by the parallel-axis theorem).
    let robot = wbik::builtin::hrp2c().unwrap();
    let model = &robot.model;
    let (base, q) = robot.config.half_sitting(model).unwrap();
    let mut data = wbik::Data::new(model);
    model.forward_kinematics(&mut data, &base, &q).unwrap();
    let com = data.com();
    let mut inertia = Matrix3::zeros();
    for (b, body) in model.bodies().iter().enumerate() {
        let pose = data.body_pose(b);
        let r = pose.rotation.to_rotation_matrix();
        let d = pose * nalgebra::Point3::from(body.com) - nalgebra::Point3::from(com);
        let d: Vector3<f64> = d;
        inertia += r * body.inertia * r.transpose()
            + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * body.mass;
    }
    for w in [&w, &one] {
        assert!((w.total_mass() - model.total_mass()).abs() < 1e-4);
        assert!((w.com() - com).norm() < 1e-5, "{:?} vs {com:?}", w.com());
        let err = (w.inertia_about_com() - inertia).abs().max();
        assert!(
            err < 1e-4 * inertia.abs().max(),
            "inertia off by {err}: {}",
            w.inertia_about_com()
        );
    }
}

/// 5 s of a bit of everything: the weight shift onto the left foot and the right foot lifted,
/// with the head, chest and arms swinging (shoulders through 1.2 rad, the split joints).
fn motion(w: &World, q0: &[f64], t: f64) -> Vec<f64> {
    let mut c = shift_and_lift(w, q0, t, 0.1, 0.04);
    let j = |n: &str| w.joint_index(n).unwrap();
    let s = (std::f64::consts::TAU * t / 2.5).sin() * blend(t / 0.2);
    c[j("HEAD_JOINT0")] += 0.4 * s;
    c[j("HEAD_JOINT1")] += 0.2 * s;
    c[j("CHEST_JOINT0")] += 0.2 * s;
    c[j("RARM_JOINT0")] -= 0.6 * s;
    c[j("LARM_JOINT0")] += 0.6 * s;
    c[j("RARM_JOINT3")] -= 0.5 * s.abs();
    c[j("LARM_JOINT3")] -= 0.5 * s.abs();
    c[j("LARM_JOINT2")] += 0.4 * s;
    c[j("RARM_JOINT6")] += 0.3 * s;
    c
}

fn run_motion(settings: &SimSettings) -> Vec<Measurement> {
    let mut w = world(settings.clone(), &Scene::empty());
    let q0 = w.measurement().q.clone();
    let p = settings.control_period();
    (0..(5.0 / p).round() as usize)
        .map(|k| {
            let c = motion(&w, &q0, k as f64 * p);
            w.step(&c).unwrap().clone()
        })
        .collect()
}

/// Largest joint error (rad, and the joint), base position (m) and orientation (rad) error.
fn deviation(a: &[Measurement], b: &[Measurement]) -> (f64, usize, f64, f64) {
    let (mut dq, mut joint, mut dp, mut dr) = (0.0f64, 0, 0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        for (j, (qa, qb)) in x.q.iter().zip(&y.q).enumerate() {
            if (qa - qb).abs() > dq {
                dq = (qa - qb).abs();
                joint = j;
            }
        }
        dp = dp.max((x.base_pose.translation.vector - y.base_pose.translation.vector).norm());
        dr = dr.max(x.base_pose.rotation.angle_to(&y.base_pose.rotation));
    }
    (dq, joint, dp, dr)
}

#[test]
fn a_scripted_motion_follows_the_one_millisecond_single_multibody_reference() {
    let reference = run_motion(&reference());
    let fast = run_motion(&SimSettings::default());
    assert_eq!(reference.len(), fast.len());
    assert!(fast.iter().chain(&reference).all(|m| m.fall.is_none()));
    // The motion did what it says: the right foot left the ground, the shoulders swung.
    assert!(fast.iter().any(|m| !m.feet[sim_rapier::Foot::Right].in_contact));
    let names = world(SimSettings::default(), &Scene::empty()).joint_names().to_vec();
    let sh = names.iter().position(|n| n == "RARM_JOINT0").unwrap();
    let swing = fast.iter().map(|m| m.q[sh]).fold(f64::NEG_INFINITY, f64::max)
        - fast.iter().map(|m| m.q[sh]).fold(f64::INFINITY, f64::min);
    assert!(swing > 1.0, "shoulder swung {swing} rad");
    let (dq, j, dp, dr) = deviation(&reference, &fast);
    eprintln!(
        "5 s motion vs the 1 ms single-multibody reference: joints {:.4} rad ({}), base {:.3} mm, {:.3} deg",
        dq,
        names[j],
        dp * 1e3,
        dr.to_degrees()
    );
    // The world before issue 17 (one multibody, 1 ms sub-steps, one solver iteration) was
    // 6.0 mrad (CHEST_JOINT1), 1.7 mm and 0.35° from this reference.
    assert!(dq < 0.01, "joint {} off by {dq} rad", names[j]);
    assert!(dp < 3e-3, "base off by {dp} m");
    assert!(dr < 0.5f64.to_radians(), "base turned {dr} rad off");
}

/// A run that loads every joint: weight shift, foot lift, a push, contacts changing.
fn busy(settings: &SimSettings) -> Vec<Measurement> {
    let mut w = world(settings.clone(), &Scene::under_table());
    let q0 = w.measurement().q.clone();
    let p = settings.control_period();
    (0..(3.5 / p).round() as usize)
        .map(|k| {
            if k == 100 {
                w.set_base_force(&Vector3::new(15.0, 5.0, 0.0)).unwrap();
            }
            let c = motion(&w, &q0, k as f64 * p);
            w.step(&c).unwrap().clone()
        })
        .collect()
}

#[test]
fn limits_left_out_of_the_solver_far_from_them_change_nothing() {
    // Rapier gives an inactive limit zero impulse bounds: leaving it out is exact.
    let always = SimSettings::builder().limit_margin(f64::INFINITY).build().unwrap();
    let a = busy(&always);
    let b = busy(&SimSettings::default());
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(x == y, "measurements differ at step {i}");
    }
}

/// A joint's URDF limits, read by wbik.
fn urdf_limits(name: &str) -> (f64, f64) {
    let robot = wbik::builtin::hrp2c().unwrap();
    let i = robot.model.joint_index(name).unwrap();
    let l = &robot.model.joints()[i].limits;
    (l.lower, l.upper)
}

#[test]
fn joints_stop_at_their_limits() {
    // A command past a limit is held at the limit (the motor's target is clamped, the limit
    // constraint takes over near it)...
    let mut w = world(SimSettings::default(), &Scene::empty());
    let yaw = w.joint_index("HEAD_JOINT0").unwrap();
    let (_, upper) = urdf_limits("HEAD_JOINT0");
    let mut c = w.command().to_vec();
    c[yaw] = 3.0;
    for _ in 0..200 {
        w.step(&c).unwrap();
    }
    let q = w.measurement().q[yaw];
    assert!((q - upper).abs() < 0.01, "head yaw at {q}, limit {upper}");
    // ...and a limp head falls onto its pitch limit and rests there: only the limit
    // constraint holds it.
    let pitch = w.joint_index("HEAD_JOINT1").unwrap();
    let (lo, hi) = urdf_limits("HEAD_JOINT1");
    w.set_joint_gains("HEAD_JOINT1", 0.0, 0.0).unwrap();
    let mut worst = 0.0f64;
    for _ in 0..400 {
        let m = w.step(&c).unwrap();
        worst = worst.max(m.q[pitch] - hi).max(lo - m.q[pitch]);
    }
    let m = w.measurement();
    eprintln!("limp head: pitch {:.4} rad, worst beyond a limit {worst:.5} rad", m.q[pitch]);
    assert!(m.fall.is_none());
    assert!(worst < 0.01, "head pitch {worst} rad beyond its limit");
    let at_limit = (m.q[pitch] - hi).abs().min((m.q[pitch] - lo).abs());
    assert!(at_limit < 0.01, "the limp head rests at {} rad, not on a limit", m.q[pitch]);
}

#[test]
fn the_world_builds_from_the_file_with_the_config_settings() {
    // The hrp2c config's [simulation] section is the default (checked in settings.rs); the
    // world also builds from the URDF file with a split joint given twice or not present.
    let (q, base) = half_sitting();
    let s = SimSettings::builder()
        .split_joints(&["RARM_JOINT0", "RARM_JOINT0", "NO_SUCH_JOINT"])
        .build()
        .unwrap();
    let w = World::new(Urdf::File(&urdf_path()), s, &q, &base, &Scene::empty()).unwrap();
    assert_eq!(w.multibody_dofs(), vec![29, 12]);
}
