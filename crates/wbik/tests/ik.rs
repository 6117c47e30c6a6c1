//! The strict hierarchy on the built-in humanoid: higher levels never degrade, limits hold,
//! the two solution paths agree.

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use wbik::ik::{IkError, IkSettings, Method, PaperStack, StackSettings};
use wbik::{Data, Pose, Robot, builtin};

struct Setup {
    robot: Robot,
    base: Pose,
    q: Vec<f64>,
    stack: PaperStack,
}

fn setup(method: Method) -> Setup {
    setup_with(IkSettings::builder().method(method).build().unwrap(), &StackSettings::default())
}

fn setup_with(settings: IkSettings, gains: &StackSettings) -> Setup {
    let robot = builtin::hrp2c().unwrap();
    let (base, q) = robot.config.half_sitting(&robot.model).unwrap();
    let stack = PaperStack::new(&robot, &base, &q, settings, gains).unwrap();
    Setup { robot, base, q, stack }
}

fn pose_error(a: &Pose, b: &Pose) -> (f64, f64) {
    ((a.translation.vector - b.translation.vector).norm(), a.rotation.angle_to(&b.rotation))
}

struct Probe {
    data: Data,
    l: wbik::FrameId,
    r: wbik::FrameId,
    head: wbik::FrameId,
}

impl Probe {
    fn new(robot: &Robot) -> Probe {
        let (l, r) = robot.config.sole_ids(&robot.model).unwrap();
        let head = robot.model.frame_id(&robot.config.frames.head).unwrap();
        Probe { data: Data::new(&robot.model), l, r, head }
    }
    fn eval(&mut self, robot: &Robot, base: &Pose, q: &[f64]) -> (Pose, Pose, Pose, Vector3<f64>) {
        robot.model.forward_kinematics(&mut self.data, base, q).unwrap();
        (
            *self.data.frame_pose(self.l),
            *self.data.frame_pose(self.r),
            *self.data.frame_pose(self.head),
            self.data.com(),
        )
    }
}

fn within_limits(robot: &Robot, q: &[f64]) -> bool {
    robot.model.joints().iter().zip(q).all(|(j, v)| *v >= j.limits.lower && *v <= j.limits.upper)
}

#[test]
fn unreachable_head_target_never_moves_feet_or_com() {
    let Setup { robot, mut base, mut q, mut stack } = setup(Method::NullSpace);
    let mut probe = Probe::new(&robot);
    let (l0, r0, h0, _) = probe.eval(&robot, &base, &q);
    let c0 = (l0.translation.vector + r0.translation.vector) / 2.0;
    // Settle the CoM onto its target first (it starts 0.7 mm off the sole midpoint).
    for _ in 0..200 {
        stack.tick(&mut base, &mut q).unwrap();
    }
    // Head target 1 m forward and 0.3 m down: far out of reach with the CoM pinned.
    let target = Pose::from_parts(
        Translation3::from(h0.translation.vector + Vector3::new(1.0, 0.0, -0.3)),
        h0.rotation,
    );
    stack.set_head_target(target);
    let (mut worst_foot, mut worst_rot, mut worst_com) = (0.0f64, 0.0f64, 0.0f64);
    let mut closest = f64::MAX;
    for _ in 0..10_000 {
        stack.tick(&mut base, &mut q).unwrap();
        let (l, r, h, c) = probe.eval(&robot, &base, &q);
        for (a, b) in [(l, l0), (r, r0)] {
            let (dp, dr) = pose_error(&a, &b);
            worst_foot = worst_foot.max(dp);
            worst_rot = worst_rot.max(dr);
        }
        worst_com = worst_com.max(((c - c0).xy()).norm());
        closest = closest.min((h.translation.vector - target.translation.vector).norm());
        assert!(within_limits(&robot, &q));
    }
    println!(
        "feet {worst_foot:e} m {worst_rot:e} rad, CoM {worst_com:e} m, head gap {closest:.3} m"
    );
    assert!(worst_foot < 1e-6 && worst_rot < 1e-6, "feet moved {worst_foot} m, {worst_rot} rad");
    assert!(worst_com < 1e-6, "CoM moved {worst_com} m");
    // The head got as close as it could: well short of the 1.04 m away target, but much closer.
    assert!(closest < 0.8 && closest > 0.3, "head gap {closest}");
}

#[test]
fn reachable_head_target_converges_with_feet_and_com_unchanged() {
    let Setup { robot, mut base, mut q, mut stack } = setup(Method::NullSpace);
    let mut probe = Probe::new(&robot);
    let (l0, r0, h0, _) = probe.eval(&robot, &base, &q);
    let c0 = (l0.translation.vector + r0.translation.vector) / 2.0;
    let target = Pose::from_parts(
        Translation3::from(h0.translation.vector + Vector3::new(0.03, 0.02, -0.05)),
        UnitQuaternion::from_euler_angles(0.0, 0.2, 0.3) * h0.rotation,
    );
    stack.set_head_target(target);
    for _ in 0..400 {
        stack.tick(&mut base, &mut q).unwrap();
    }
    let (l, r, h, c) = probe.eval(&robot, &base, &q);
    let (dp, dr) = pose_error(&h, &target);
    assert!(dp < 1e-4 && dr < 1e-4, "head off by {dp} m, {dr} rad");
    for (a, b) in [(l, l0), (r, r0)] {
        let (dp, dr) = pose_error(&a, &b);
        assert!(dp < 1e-9 && dr < 1e-9);
    }
    assert!((c - c0).xy().norm() < 1e-9);
}

#[test]
fn joint_limits_hold_when_targets_pull_against_them() {
    let Setup { robot, mut base, mut q, mut stack } = setup(Method::NullSpace);
    let mut probe = Probe::new(&robot);
    let (_, _, h0, _) = probe.eval(&robot, &base, &q);
    // Posture asks for every joint 2 rad beyond its upper limit; head yaw target 80° (limit 45°).
    let beyond: Vec<f64> = robot.model.joints().iter().map(|j| j.limits.upper + 2.0).collect();
    stack.set_posture(&beyond).unwrap();
    stack.set_head_target(Pose::from_parts(
        Translation3::from(h0.translation.vector),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 80f64.to_radians()) * h0.rotation,
    ));
    let mut hit = 0;
    for _ in 0..2000 {
        stack.tick(&mut base, &mut q).unwrap();
        assert!(within_limits(&robot, &q), "a joint left its limits");
        hit += stack.ik().reports().iter().filter(|r| r.constrained).count();
        for (j, v) in robot.model.joints().iter().zip(stack.ik().velocity()[6..].iter()) {
            assert!(v.abs() <= j.limits.velocity * (1.0 + 1e-9), "{} too fast", j.name);
        }
    }
    assert!(hit > 0, "the bounds were active");
    let head_yaw = q[robot.model.joint_index("HEAD_JOINT0").unwrap()];
    assert!((head_yaw - 45f64.to_radians()).abs() < 1e-3, "head yaw went to its limit {head_yaw}");
}

#[test]
fn null_space_and_clarabel_paths_agree() {
    // The reference solves every level as one Clarabel QP over all 36 variables with the
    // higher levels as equality constraints; the fast path works in null spaces. Where the
    // reference certifies its optimum (active set confirmed by an exact KKT solve), the two
    // must agree to rounding; elsewhere to Clarabel's tolerance.
    let mut a = setup(Method::NullSpace);
    let mut probe = Probe::new(&a.robot);
    let (_, _, h0, _) = probe.eval(&a.robot, &a.base, &a.q);
    let (mut worst_exact, mut worst_any) = (0.0f64, 0.0f64);
    let (mut exact_ticks, mut constrained) = (0, 0);
    let ticks = 300;
    for k in 0..ticks {
        let t = k as f64 * 0.005;
        // A moving head target that drives many joints into their limits.
        let target = Pose::from_parts(
            Translation3::from(
                h0.translation.vector + Vector3::new(0.15 * (t * 2.0).sin(), 0.2 * t, -0.1 * t),
            ),
            UnitQuaternion::from_euler_angles(0.0, 0.3 * t, 0.9 * t) * h0.rotation,
        );
        a.stack.set_head_target(target);
        a.stack.set_method(Method::Clarabel);
        a.stack.solve(&a.base, &a.q).unwrap();
        let v_ref = a.stack.ik().velocity().to_vec();
        let certified = a.stack.ik().reports().iter().all(|r| r.exact);
        a.stack.set_method(Method::NullSpace);
        a.stack.solve(&a.base, &a.q).unwrap();
        constrained += a.stack.ik().reports().iter().filter(|r| r.constrained).count();
        let v = a.stack.ik().velocity();
        let scale = v_ref.iter().map(|x| x.abs()).fold(1.0, f64::max);
        let err = v.iter().zip(&v_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale;
        worst_any = worst_any.max(err);
        if certified {
            exact_ticks += 1;
            worst_exact = worst_exact.max(err);
        }
        a.stack.tick(&mut a.base, &mut a.q).unwrap();
    }
    println!(
        "certified ticks {exact_ticks}/{ticks}: worst {worst_exact:e}; all ticks: worst \
         {worst_any:e}; {constrained} constrained levels"
    );
    assert!(constrained > 100, "the comparison covered active bounds");
    assert!(exact_ticks > ticks * 3 / 4, "the reference certified most ticks");
    // Measured 4.9e-7 (relative to the largest velocity): both answers are verified KKT
    // points, to a 1e-9 feasibility tolerance in the whitened coordinates of the bounded
    // levels, amplified by the conditioning of the weighted posture level (arm weights 100,
    // damping 1e-3). The brute-force test checks exactness to 1e-8 (`ik_reference.rs`).
    assert!(worst_exact < 2e-6, "paths differ by {worst_exact} where the reference is exact");
    assert!(worst_any < 1e-3, "paths differ by {worst_any}");
}

#[test]
fn non_finite_targets_are_refused_and_state_kept() {
    let Setup { robot: _, mut base, mut q, mut stack } = setup(Method::NullSpace);
    let (b0, q0) = (base, q.clone());
    let mut bad = Pose::identity();
    bad.translation.x = f64::NAN;
    stack.set_head_target(bad);
    let e = stack.tick(&mut base, &mut q).unwrap_err();
    assert!(matches!(e, IkError::NonFinite(_)), "{e}");
    assert_eq!(base, b0);
    assert_eq!(q, q0);
    // A NaN configuration is refused too.
    let mut qn = q.clone();
    qn[3] = f64::NAN;
    assert!(stack.tick(&mut base, &mut qn).is_err());
    assert!(qn[3].is_nan() && base == b0);
}

/// The paper's observation (Sec. V): with the CoM pinned over the centre of the support
/// polygon, pushing the head further in one direction reaches a limit where it can no longer
/// follow. This measures that reach on the built-in model in eight directions; the safe
/// circle (0.07 m) must lie inside it so a step is triggered before the head gets stuck.
#[test]
fn head_reach_with_com_pinned_bounds_the_safe_circle() {
    let mut reach = Vec::new();
    for k in 0..8 {
        let Setup { robot, mut base, mut q, mut stack } = setup(Method::NullSpace);
        let mut probe = Probe::new(&robot);
        let (l0, r0, h0, _) = probe.eval(&robot, &base, &q);
        let centre = (l0.translation.vector + r0.translation.vector) / 2.0;
        let dir = f64::from(k) * std::f64::consts::FRAC_PI_4;
        let push = Vector3::new(dir.cos(), dir.sin(), 0.0) * 0.6;
        stack.set_head_target(Pose::from_parts(
            Translation3::from(h0.translation.vector + push),
            h0.rotation,
        ));
        for _ in 0..1500 {
            stack.tick(&mut base, &mut q).unwrap();
        }
        let (_, _, h, c) = probe.eval(&robot, &base, &q);
        let offset = (h.translation.vector - centre).xy();
        // The component along the push direction.
        let along = offset.dot(&push.xy().normalize());
        assert!((c - centre).xy().norm() < 1e-6, "CoM stayed over the support centre");
        reach.push((dir.to_degrees(), along));
    }
    for (deg, r) in &reach {
        println!("head reach at {deg:5.1}°: {r:.3} m");
    }
    for (deg, r) in &reach {
        assert!(*r > 0.07, "reach {r} m at {deg}° is inside the 0.07 m safe circle");
        assert!(*r < 0.45, "reach {r} m at {deg}° is implausibly far with the CoM pinned");
    }
}

#[test]
fn ik_limits_keep_the_knees_bent_when_the_com_is_pulled_up() {
    // A CoM target 0.2 m above half-sitting is out of reach: the legs straighten as far as
    // the IK lets them. hrp2c's `[ik_limits]` keep the knees at 15° or more; without them the
    // knees go almost straight (below 3°), the singular leg.
    let knees = ["RLEG_JOINT3", "LLEG_JOINT3"];
    let straighten = |robot: &Robot| -> Vec<f64> {
        let (mut base, mut q) = robot.config.half_sitting(&robot.model).unwrap();
        let mut stack =
            PaperStack::new(robot, &base, &q, IkSettings::default(), &StackSettings::default())
                .unwrap();
        let mut probe = Probe::new(robot);
        let (_, _, _, com0) = probe.eval(robot, &base, &q);
        stack.set_com_height(Some(com0.z + 0.2));
        let ids: Vec<usize> = knees.iter().map(|k| robot.model.joint_index(k).unwrap()).collect();
        let mut lowest = vec![f64::INFINITY; 2];
        for _ in 0..2000 {
            stack.tick(&mut base, &mut q).unwrap();
            for (l, &j) in lowest.iter_mut().zip(&ids) {
                *l = l.min(q[j]);
            }
        }
        lowest
    };
    let robot = builtin::hrp2c().unwrap();
    let bound = 15f64.to_radians();
    for (k, lowest) in knees.iter().zip(straighten(&robot)) {
        assert!(lowest >= bound - 1e-9, "{k} went to {lowest} rad, below the IK limit {bound}");
        assert!(lowest < bound + 1e-3, "{k} stopped at {lowest} rad, short of the IK limit");
    }
    let mut free = robot.clone();
    free.config.ik_limits_deg.clear();
    for (k, lowest) in knees.iter().zip(straighten(&free)) {
        assert!(lowest < 0.05, "without [ik_limits] {k} only reached {lowest} rad");
    }
}

#[test]
fn position_limits_must_narrow_the_model_limits() {
    let Setup { robot, mut stack, .. } = setup(Method::NullSpace);
    let j = robot.model.joint_index("RLEG_JOINT3").unwrap();
    let l = robot.model.joints()[j].limits;
    for (lo, hi) in
        [(l.lower - 0.1, l.upper), (l.lower, l.upper + 0.1), (1.0, 0.5), (f64::NAN, 1.0)]
    {
        assert!(matches!(stack.set_position_limits(j, lo, hi), Err(IkError::Task(_))));
    }
    assert!(stack.set_position_limits(robot.model.nq(), 0.0, 1.0).is_err());
    let before = stack.ik().position_limits().to_vec();
    stack.set_position_limits(j, 0.5, 1.0).unwrap();
    assert_eq!(stack.ik().position_limits()[j], (0.5, 1.0));
    for (k, (a, b)) in before.iter().zip(stack.ik().position_limits()).enumerate() {
        assert!(k == j || a == b, "joint {k} changed");
    }
}
