//! Bad input to the IK is refused with an error naming it, and changes nothing: task setters of
//! the wrong kind or size, unknown handles, bad level damping, every settings field out of
//! range; and the paper stack's own API (feet, swing, head position, posture length).

use std::sync::Arc;

use nalgebra::{Unit, UnitQuaternion, Vector3};
use wbik::ik::{
    ComAxes, IkError, IkSettings, Method, PaperStack, QpSettings, StackSettings,
    StackSettingsBuilder, Task, TaskId, TaskKind, WholeBodyIk,
};
use wbik::{Foot, FrameId, Model, Pose, builtin};

fn arm() -> Arc<Model> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf/three_link.urdf");
    Arc::new(Model::from_urdf_file(path).unwrap())
}

/// An IK on the three-link arm with one task of each kind in one level.
struct Arm {
    ik: WholeBodyIk,
    pose: TaskId,
    com: TaskId,
    gaze: TaskId,
    posture: TaskId,
}

fn arm_ik() -> Arm {
    let model = arm();
    let tip = model.frame_id("tip").unwrap();
    let mut ik = WholeBodyIk::new(model.clone(), IkSettings::default()).unwrap();
    let level = ik.add_level(1e-2).unwrap();
    let pose = ik.add_task(level, Task::frame_pose(tip, Pose::identity())).unwrap();
    let com = ik.add_task(level, Task::com(ComAxes::Xy, Vector3::zeros())).unwrap();
    let gaze = ik.add_task(level, Task::gaze(tip, Vector3::x_axis(), Vector3::z_axis())).unwrap();
    let posture = ik.add_task(level, Task::posture(vec![0.0; model.nq()])).unwrap();
    Arm { ik, pose, com, gaze, posture }
}

fn snapshot(ik: &WholeBodyIk, ids: &[TaskId]) -> Vec<Task> {
    ids.iter().map(|&id| ik.task(id).unwrap().clone()).collect()
}

#[test]
fn setters_of_the_wrong_kind_are_refused_and_change_nothing() {
    let Arm { mut ik, pose, com, gaze, posture } = arm_ik();
    let ids = [pose, com, gaze, posture];
    let before = snapshot(&ik, &ids);
    let dir = Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0));
    let wrong = |e: IkError, setter: &str, kind: &str| match e {
        IkError::WrongKind { setter: s, kind: k } => {
            assert_eq!((s, k), (setter, kind), "{e}");
        }
        other => panic!("expected WrongKind, got {other:?}"),
    };
    wrong(ik.set_pose_target(com, Pose::identity()).unwrap_err(), "a pose target", "CoM");
    wrong(ik.set_pose_target(gaze, Pose::identity()).unwrap_err(), "a pose target", "gaze");
    wrong(ik.set_pose_target(posture, Pose::identity()).unwrap_err(), "a pose target", "posture");
    wrong(ik.set_com_target(pose, Vector3::x()).unwrap_err(), "a CoM target", "frame pose");
    wrong(ik.set_gaze_direction(com, dir).unwrap_err(), "a gaze direction", "CoM");
    wrong(ik.set_posture_target(gaze, &[0.0; 3]).unwrap_err(), "a posture target", "gaze");
    let e = ik.set_com_target(posture, Vector3::x()).unwrap_err();
    assert_eq!(e.to_string(), "a CoM target does not apply to a posture task");
    assert_eq!(snapshot(&ik, &ids), before, "a refused setter changed a task");
    // The right kinds are accepted and take effect.
    let target = Pose::translation(0.1, 0.2, 0.3);
    ik.set_pose_target(pose, target).unwrap();
    ik.set_com_target(com, Vector3::new(0.5, 0.0, 0.0)).unwrap();
    ik.set_gaze_direction(gaze, dir).unwrap();
    ik.set_posture_target(posture, &[0.1, 0.2, 0.3]).unwrap();
    assert!(
        matches!(ik.task(pose).unwrap().kind, TaskKind::FramePose { target: t, .. } if t == target)
    );
    assert!(matches!(ik.task(com).unwrap().kind, TaskKind::Com { target, .. } if target.x == 0.5));
    assert!(
        matches!(ik.task(gaze).unwrap().kind, TaskKind::Gaze { direction, .. } if direction == dir)
    );
    assert!(
        matches!(&ik.task(posture).unwrap().kind, TaskKind::Posture { target } if target == &[0.1, 0.2, 0.3])
    );
}

#[test]
fn setters_of_the_wrong_size_or_value_are_refused_and_change_nothing() {
    let Arm { mut ik, pose, com, gaze, posture } = arm_ik();
    let ids = [pose, com, gaze, posture];
    let before = snapshot(&ik, &ids);
    let size = |e: IkError| match e {
        IkError::Size { what, expected, got } => (what, expected, got),
        other => panic!("expected Size, got {other:?}"),
    };
    assert_eq!(
        size(ik.set_posture_target(posture, &[0.0; 2]).unwrap_err()),
        ("posture target", 3, 2)
    );
    assert_eq!(size(ik.set_weights(pose, &[1.0; 5]).unwrap_err()), ("weights", 6, 5));
    assert_eq!(size(ik.set_weights(com, &[1.0; 3]).unwrap_err()), ("weights", 2, 3));
    assert_eq!(size(ik.set_feedforward(com, &[0.0; 6]).unwrap_err()), ("feedforward", 2, 6));
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            ik.set_weights(pose, &[1.0, 1.0, bad, 1.0, 1.0, 1.0]),
            Err(IkError::Task(_))
        ));
        assert!(matches!(ik.set_row_weight(pose, 2, bad), Err(IkError::Task(_))));
        assert!(matches!(ik.set_gain(pose, bad), Err(IkError::Task(_))));
    }
    assert!(matches!(ik.set_row_weight(pose, 6, 1.0), Err(IkError::Task(_))));
    assert_eq!(snapshot(&ik, &ids), before, "a refused setter changed a task");
    // The right sizes are accepted.
    ik.set_weights(pose, &[0.0, 0.0, 0.0, 1.0, 2.0, 3.0]).unwrap();
    ik.set_row_weight(pose, 0, 4.0).unwrap();
    ik.set_feedforward(com, &[0.1, -0.1]).unwrap();
    ik.set_gain(com, 0.0).unwrap();
    assert_eq!(ik.task(pose).unwrap().weights, [4.0, 0.0, 0.0, 1.0, 2.0, 3.0]);
    assert_eq!(ik.task(com).unwrap().feedforward, [0.1, -0.1]);
    assert_eq!(ik.task(com).unwrap().gain, 0.0);
}

#[test]
fn handles_of_another_ik_are_refused() {
    let big = arm_ik();
    let model = arm();
    let mut small = WholeBodyIk::new(model.clone(), IkSettings::default()).unwrap();
    let level = small.add_level(0.0).unwrap();
    let only = small.add_task(level, Task::posture(vec![0.0; 3])).unwrap();
    assert_eq!(only.index(), 0);
    let e = small.set_pose_target(big.posture, Pose::identity()).unwrap_err();
    assert_eq!(e, IkError::UnknownTask { task: 3, count: 1 });
    assert!(matches!(small.task(big.gaze), Err(IkError::UnknownTask { task: 2, count: 1 })));
    // A level handle from an IK with more levels.
    let mut other = WholeBodyIk::new(model, IkSettings::default()).unwrap();
    other.add_level(0.0).unwrap();
    let second = other.add_level(0.0).unwrap();
    let e = small.add_task(second, Task::posture(vec![0.0; 3])).unwrap_err();
    assert_eq!(e, IkError::UnknownLevel { level: 1, count: 1 });
    assert_eq!(small.task_count(), 1);
}

#[test]
fn bad_level_damping_is_refused() {
    let mut ik = WholeBodyIk::new(arm(), IkSettings::default()).unwrap();
    for bad in [-1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match ik.add_level(bad) {
            Err(IkError::Damping(d)) => assert!(d.is_nan() || d == bad),
            other => panic!("damping {bad}: {other:?}"),
        }
    }
    assert_eq!(ik.level_count(), 0, "a refused level was added");
    assert_eq!(ik.add_level(0.0).unwrap().index(), 0);
    assert_eq!(ik.add_level(0.5).unwrap().index(), 1);
    assert_eq!(ik.level_count(), 2);
    assert!(ik.add_level(-0.5).unwrap_err().to_string().contains("-0.5"));
}

#[test]
fn add_task_checks_the_task_against_the_model() {
    let model = arm();
    let tip = model.frame_id("tip").unwrap();
    let mut ik = WholeBodyIk::new(model.clone(), IkSettings::default()).unwrap();
    let level = ik.add_level(1e-2).unwrap();
    let pose = || Task::frame_pose(tip, Pose::identity());
    let mut bad_ff = pose();
    bad_ff.feedforward = vec![0.0; 2];
    let cases = [
        (pose().with_weights(&[1.0; 3]), "weights"),
        (bad_ff, "feedforward"),
        (pose().with_gain(-1.0), "gain"),
        (pose().with_gain(f64::NAN), "gain"),
        (pose().with_weights(&[1.0, 1.0, -1.0, 1.0, 1.0, 1.0]), "weight"),
        (Task::frame_pose(FrameId(model.frames().len()), Pose::identity()), "frame"),
        (Task::posture(vec![0.0; 2]), "posture"),
    ];
    for (task, what) in cases {
        let e = ik.add_task(level, task).unwrap_err();
        assert!(e.to_string().contains(what), "{what}: {e}");
    }
    assert_eq!(ik.task_count(), 0, "a refused task was added");
    ik.add_task(level, pose()).unwrap();
}

#[test]
fn every_ik_settings_field_is_validated() {
    assert_eq!(IkSettings::builder().build().unwrap(), IkSettings::default());
    let b = IkSettings::builder;
    let q = QpSettings::builder;
    let cases: Vec<(Result<IkSettings, IkError>, &str)> = vec![
        (b().dt(0.0).build(), "dt"),
        (b().dt(-0.005).build(), "dt"),
        (b().dt(f64::NAN).build(), "dt"),
        (b().dt(f64::INFINITY).build(), "dt"),
        (b().limit_gain(0.0).build(), "limit_gain"),
        (b().limit_gain(1.5).build(), "limit_gain"),
        (b().limit_gain(f64::NAN).build(), "limit_gain"),
        (b().velocity_scale(0.0).build(), "velocity_scale"),
        (b().velocity_scale(1.01).build(), "velocity_scale"),
        (b().velocity_scale(f64::NAN).build(), "velocity_scale"),
        (b().rank_tolerance(0.0).build(), "rank_tolerance"),
        (b().rank_tolerance(0.01).build(), "rank_tolerance"),
        (b().rank_tolerance(f64::NAN).build(), "rank_tolerance"),
        (b().qp(QpSettings { tol_gap: 0.0, ..QpSettings::default() }).build(), "qp.tol_gap"),
        (b().qp(QpSettings { tol_feas: f64::NAN, ..QpSettings::default() }).build(), "qp.tol_feas"),
        (b().qp(QpSettings { max_iter: 0, ..QpSettings::default() }).build(), "qp.max_iter"),
    ];
    for (r, field) in cases {
        match r {
            Err(IkError::Settings(msg)) => assert!(msg.starts_with(field), "{field}: {msg}"),
            other => panic!("{field}: {other:?}"),
        }
    }
    for (r, field) in [
        (q().tol_gap(-1.0).build(), "qp.tol_gap"),
        (q().tol_gap(f64::INFINITY).build(), "qp.tol_gap"),
        (q().tol_feas(0.0).build(), "qp.tol_feas"),
        (q().max_iter(0).build(), "qp.max_iter"),
    ] {
        let e = r.unwrap_err();
        assert!(e.to_string().starts_with(&format!("invalid IK settings: {field}")), "{e}");
    }
    assert_eq!(q().build().unwrap(), QpSettings::default());
    // The edges of the ranges and the unconstrained fields are accepted as given.
    let edge = b()
        .limit_gain(1.0)
        .velocity_scale(1.0)
        .rank_tolerance(1e-3)
        .method(Method::Clarabel)
        .bound_rounds(0)
        .correction_levels(7)
        .qp(q().tol_gap(1e-8).tol_feas(1e-7).max_iter(1).build().unwrap())
        .dt(0.01)
        .build()
        .unwrap();
    assert_eq!(
        (edge.limit_gain, edge.velocity_scale, edge.rank_tolerance, edge.dt),
        (1.0, 1.0, 1e-3, 0.01)
    );
    assert_eq!((edge.method, edge.bound_rounds, edge.correction_levels), (Method::Clarabel, 0, 7));
    assert_eq!((edge.qp.tol_gap, edge.qp.tol_feas, edge.qp.max_iter), (1e-8, 1e-7, 1));
    // Settings written as a struct are checked by the IK itself.
    let bad = IkSettings { velocity_scale: 2.0, ..IkSettings::default() };
    let e = WholeBodyIk::new(arm(), bad).unwrap_err();
    assert!(e.to_string().contains("velocity_scale = 2"), "{e}");
}

#[test]
fn every_stack_settings_field_is_validated() {
    assert_eq!(StackSettings::builder().build().unwrap(), StackSettings::default());
    let b = StackSettings::builder;
    type Set = fn(StackSettingsBuilder, f64) -> StackSettingsBuilder;
    let fields: [(&str, Set); 10] = [
        ("feet_gain", |b, v| b.feet_gain(v)),
        ("com_gain", |b, v| b.com_gain(v)),
        ("head_gain", |b, v| b.head_gain(v)),
        ("posture_gain", |b, v| b.posture_gain(v)),
        ("hard_damping", |b, v| b.hard_damping(v)),
        ("head_damping", |b, v| b.head_damping(v)),
        ("posture_damping", |b, v| b.posture_damping(v)),
        ("waist_weight", |b, v| b.waist_weight(v)),
        ("arm_weight", |b, v| b.arm_weight(v)),
        ("torso_posture_weight", |b, v| b.torso_posture_weight(v)),
    ];
    for (name, set) in fields {
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let e = set(b(), bad).build().unwrap_err();
            assert!(e.to_string().contains(&format!("{name} must be finite")), "{name}: {e}");
        }
        // Zero: allowed except for a velocity weight.
        let zero = set(b(), 0.0).build();
        assert_eq!(zero.is_err(), name == "arm_weight", "{name} = 0: {zero:?}");
        assert!(set(b(), 2.5).build().is_ok(), "{name} = 2.5");
    }
    // A stack refuses settings written as a struct, before building anything.
    let robot = builtin::hrp2c().unwrap();
    let (base, q) = robot.config.half_sitting(&robot.model).unwrap();
    let gains = StackSettings { head_damping: -0.02, ..StackSettings::default() };
    let e = PaperStack::new(&robot, &base, &q, IkSettings::default(), &gains).unwrap_err();
    assert!(e.to_string().contains("head_damping"), "{e}");
}

#[test]
fn paper_stack_feet_swing_head_and_posture() {
    let robot = builtin::hrp2c().unwrap();
    let (mut base, mut q) = robot.config.half_sitting(&robot.model).unwrap();
    let mut stack =
        PaperStack::new(&robot, &base, &q, IkSettings::default(), &StackSettings::default())
            .unwrap();
    let ids = stack.tasks();
    let weights = |s: &PaperStack, id| s.ik().task(id).unwrap().weights.clone();
    let pose_of = |s: &PaperStack, id| match s.ik().task(id).unwrap().kind {
        TaskKind::FramePose { target, .. } => target,
        ref k => panic!("{k:?}"),
    };
    // One foot type: the sole tasks follow the frames the config names for each foot.
    let (l, r) = robot.config.sole_ids(&robot.model).unwrap();
    assert_eq!(robot.config.sole_id(&robot.model, Foot::Left).unwrap(), l);
    assert_eq!(robot.config.sole_id(&robot.model, Foot::Right).unwrap(), r);
    for (foot, frame) in [(Foot::Left, l), (Foot::Right, r)] {
        for id in [ids.sole(foot), ids.swing(foot)] {
            let TaskKind::FramePose { frame: f, .. } = stack.ik().task(id).unwrap().kind else {
                panic!("sole task is a pose task")
            };
            assert_eq!(f, frame);
        }
    }
    // A sole target moves both tasks of that foot only.
    let left0 = pose_of(&stack, ids.left_sole);
    let moved = Pose::translation(0.1, 0.2, 0.0) * pose_of(&stack, ids.right_sole);
    stack.set_sole_target(Foot::Right, moved);
    assert_eq!(pose_of(&stack, ids.right_sole), moved);
    assert_eq!(pose_of(&stack, ids.right_swing), moved);
    assert_eq!(pose_of(&stack, ids.left_sole), left0);
    assert_eq!(pose_of(&stack, ids.left_swing), left0);
    stack.set_sole_target(Foot::Right, pose_of(&stack, ids.left_swing));
    // Swing: `Some(Left)` moves the left sole from the top level to the CoM level.
    let on = vec![1.0; 6];
    let off = vec![0.0; 6];
    for (swing, l_fixed, r_fixed) in
        [(Some(Foot::Left), &off, &on), (Some(Foot::Right), &on, &off), (None, &on, &on)]
    {
        stack.set_swing(swing);
        let flip = |w: &Vec<f64>| if w == &on { off.clone() } else { on.clone() };
        assert_eq!(&weights(&stack, ids.left_sole), l_fixed, "{swing:?}");
        assert_eq!(&weights(&stack, ids.right_sole), r_fixed, "{swing:?}");
        assert_eq!(weights(&stack, ids.left_swing), flip(l_fixed), "{swing:?}");
        assert_eq!(weights(&stack, ids.right_swing), flip(r_fixed), "{swing:?}");
    }
    // Head position released and tracked again: rows 0..3 only.
    stack.set_head_position_tracked(false);
    assert_eq!(weights(&stack, ids.head), [0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
    stack.set_head_position_tracked(true);
    assert_eq!(weights(&stack, ids.head), on);
    let target = Pose::from_parts(
        pose_of(&stack, ids.head).translation,
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.2),
    );
    stack.set_head_target(target);
    assert_eq!(stack.head_target(), target);
    // CoM height and velocity.
    stack.set_com_height(Some(0.7));
    assert_eq!(weights(&stack, ids.com_z), [1.0]);
    stack.set_com_height(None);
    assert_eq!(weights(&stack, ids.com_z), [0.0]);
    stack.set_com_velocity(0.1, -0.2);
    assert_eq!(stack.ik().task(ids.com_xy).unwrap().feedforward, [0.1, -0.2]);
    // A posture of the wrong length is refused and the reference kept.
    let reference = stack.ik().task(ids.posture).unwrap().clone();
    let e = stack.set_posture(&q[1..]).unwrap_err();
    assert_eq!(e, IkError::Size { what: "posture target", expected: q.len(), got: q.len() - 1 });
    assert_eq!(stack.ik().task(ids.posture).unwrap(), &reference);
    stack.set_posture(&q).unwrap();
    // The stack still ticks, through its own API.
    let reports = stack.tick(&mut base, &mut q).unwrap();
    assert_eq!(reports.len(), 4);
    assert!(Arc::ptr_eq(stack.model(), stack.ik().model()));
}
