//! Every rule of the stepper, one test each: triggers, timing, input lock, foot choice,
//! displacement, yaw, collision and knee checks, fallback, rotation, recovery, bad input.

mod common;

use common::{DT, apply, input, rot, stance, walk_with_preview};
use nalgebra::Vector2;
use stepper::check::{Strictness, check_stance, check_step, knee_point};
use stepper::plan::{
    Direction, choose_foot, displacement, fit_step, recovery_plan, rotation_step, translation_step,
};
use stepper::{
    Feet, Foot, FootPose, Footstep, Phase, PlanKind, Rejection, Stepper, StepperError,
    StepperEvent, StepperInput, StepperParams, Trigger,
};

fn stepper() -> Stepper {
    Stepper::new(StepperParams::default()).unwrap()
}

fn deg(d: f64) -> f64 {
    d.to_radians()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// Runs `input` at ticks `from..` until a plan is emitted (at most 10 s); returns the tick.
fn run_to_plan(s: &mut Stepper, mut inp: StepperInput, from: u64) -> (u64, Vec<Footstep>) {
    for k in from..from + 2000 {
        inp.time = k as f64 * DT;
        if let Some(plan) = s.update(&inp).unwrap().plan {
            return (k, plan);
        }
    }
    panic!("no plan");
}

fn events(out: &stepper::StepperOutput) -> &[StepperEvent] {
    &out.events
}

// ---------------------------------------------------------------- when to step

#[test]
fn safe_circle_triggers_exactly_at_the_safe_radius_when_moving_out() {
    let feet = stance(); // support centre at the origin
    for (head, motion, fires) in [
        (Vector2::new(0.07 - 1e-9, 0.0), Vector2::new(1.0, 0.0), false),
        (Vector2::new(0.07, 0.0), Vector2::new(1.0, 0.0), true),
        (Vector2::new(0.0, -0.07), Vector2::new(0.0, -0.3), true),
        (Vector2::new(-0.09, 0.0), Vector2::new(-0.2, 0.1), true),
        // Outside but moving inwards (left behind by a step) or not moving: no trigger.
        (Vector2::new(-0.08, 0.0), Vector2::new(1.0, 0.0), false),
        (Vector2::new(0.08, 0.0), Vector2::zeros(), false),
        // Tangential motion.
        (Vector2::new(0.0, 0.08), Vector2::new(1.0, 0.0), false),
    ] {
        let mut s = stepper();
        let mut inp = input(0.0, feet);
        inp.head_ground = head;
        inp.head_motion = motion;
        let out = s.update(&inp).unwrap();
        assert_eq!(out.phase == Phase::Stopping, fires, "{head:?} {motion:?}");
        if fires {
            let Some(StepperEvent::Triggered(Trigger::SafeCircle { distance, direction })) =
                events(&out).first().copied()
            else {
                panic!("no trigger event");
            };
            assert!(close(distance, head.norm(), 1e-15));
            assert!(close((direction - motion.normalize()).norm(), 0.0, 1e-15));
        }
    }
}

#[test]
fn safe_circle_is_centred_on_the_midpoint_of_the_soles() {
    // Staggered, rotated feet: the centre is the midpoint of the two sole centres.
    let feet = Feet { left: FootPose::new(0.3, 0.2, 0.4), right: FootPose::new(0.1, -0.1, 0.2) };
    let centre = Vector2::new(0.2, 0.05);
    let dir = Vector2::new(0.6, 0.8);
    for (r, fires) in [(0.0699, false), (0.0701, true)] {
        let mut s = stepper();
        let mut inp = input(0.0, feet);
        inp.head_ground = centre + dir * r;
        inp.head_motion = dir;
        inp.head_yaw = 0.3;
        inp.waist_yaw = 0.3;
        assert_eq!(s.update(&inp).unwrap().phase == Phase::Stopping, fires, "{r}");
    }
}

#[test]
fn yaw_trigger_above_40_degrees_relative_to_the_waist() {
    let feet = stance();
    for (head, waist, fires) in [
        (deg(40.0), 0.0, false),
        (deg(40.0) + 1e-9, 0.0, true),
        (-deg(40.0) - 1e-9, 0.0, true),
        (deg(100.0), deg(61.0), false),
        (deg(100.0), deg(59.0), true),
        // Wrapped: 350° is −10° from the waist.
        (deg(350.0), 0.0, false),
        (deg(200.0), deg(-150.0), false),
    ] {
        let mut s = stepper();
        let mut inp = input(0.0, feet);
        inp.head_yaw = head;
        inp.waist_yaw = waist;
        let out = s.update(&inp).unwrap();
        assert_eq!(out.phase == Phase::Stopping, fires, "head {head} waist {waist}");
        if fires {
            let expected = stepper_wrap(head - waist);
            assert!(matches!(
                events(&out)[0],
                StepperEvent::Triggered(Trigger::Yaw { relative_yaw }) if relative_yaw == expected
            ));
        }
    }
}

#[test]
fn lean_trigger_above_15_degrees_while_the_head_is_driven_and_steps_towards_it() {
    let feet = stance();
    for (tilt, motion, fires) in [
        (deg(15.0), Vector2::new(0.0, -1.0), false),
        (deg(15.0) + 1e-9, Vector2::new(0.0, -1.0), true),
        (deg(30.0), Vector2::new(0.5, 0.5), true),
        // Not driven: no step (the controller holds the head target instead).
        (deg(30.0), Vector2::zeros(), false),
    ] {
        let mut s = stepper();
        let mut inp = input(0.0, feet);
        inp.waist_tilt = tilt;
        inp.head_motion = motion;
        let out = s.update(&inp).unwrap();
        assert_eq!(out.phase == Phase::Stopping, fires, "tilt {tilt} motion {motion:?}");
        if fires {
            let Some(StepperEvent::Triggered(Trigger::Lean { tilt: t, direction })) =
                events(&out).first().copied()
            else {
                panic!("no lean trigger: {:?}", events(&out));
            };
            assert_eq!(t, tilt);
            assert!(close((direction - motion.normalize()).norm(), 0.0, 1e-15));
        }
    }
    // The step goes the way the head was pushed: sideways to the right, the right foot.
    let mut s = stepper();
    let mut inp = input(0.0, feet);
    inp.waist_tilt = deg(20.0);
    inp.head_motion = Vector2::new(0.0, -1.0);
    s.update(&inp).unwrap();
    inp.head_motion = Vector2::zeros();
    inp.waist_tilt = 0.0;
    inp.head_stopped = true;
    let (_, plan) = run_to_plan(&mut s, inp, 1);
    assert_eq!(plan.len(), 1);
    assert_eq!(plan[0].foot, Foot::Right);
    assert!(plan[0].position.y < feet.right.position.y - 0.05, "{:?}", plan[0]);
    // A lean limit of π/2 or more is refused.
    assert!(Stepper::new(StepperParams::default().lean_limit(deg(90.0))).is_err());
}

fn stepper_wrap(a: f64) -> f64 {
    zmp_preview::wrap_angle(a)
}

#[test]
fn safe_circle_takes_precedence_over_yaw() {
    let mut s = stepper();
    let mut inp = input(0.0, stance());
    inp.head_ground = Vector2::new(0.08, 0.0);
    inp.head_motion = Vector2::new(1.0, 0.0);
    inp.head_yaw = deg(45.0);
    let out = s.update(&inp).unwrap();
    assert!(matches!(events(&out)[0], StepperEvent::Triggered(Trigger::SafeCircle { .. })));
}

#[test]
fn stop_then_straighten_then_step_timing_and_input_lock() {
    let mut s = stepper();
    let mut inp = input(0.0, stance());
    inp.head_ground = Vector2::new(0.07, 0.0);
    inp.head_motion = Vector2::new(1.0, 0.0);
    let mut last_straighten = 0.0;
    let mut plans = 0;
    for k in 0..=260u64 {
        inp.time = k as f64 * DT;
        let out = s.update(&inp).unwrap();
        let expected = match k {
            0..=49 => Phase::Stopping,        // 0.25 s stop
            50..=249 => Phase::Straightening, // 1 s straightening
            _ => Phase::Stepping,
        };
        assert_eq!(out.phase, expected, "tick {k}");
        assert!(out.lock_position_input, "tick {k}");
        assert_eq!(out.stop_head, out.phase == Phase::Stopping);
        assert!(out.straighten >= last_straighten && out.straighten <= 1.0);
        last_straighten = out.straighten;
        match k {
            0..=50 => assert_eq!(out.straighten, 0.0),
            // Minimum-jerk progress: 10τ³ − 15τ⁴ + 6τ⁵ at τ = 0.25 and 0.5.
            100 => assert!(close(out.straighten, 0.103_515_625, 1e-9), "{}", out.straighten),
            150 => assert!(close(out.straighten, 0.5, 1e-9)),
            250.. => assert_eq!(out.straighten, 1.0),
            _ => {}
        }
        assert_eq!(out.face_yaw, None);
        if out.plan.is_some() {
            assert_eq!(k, 250, "plan after 0.25 + 1.0 s");
            plans += 1;
        }
    }
    assert_eq!(plans, 1, "the plan is emitted once");
}

#[test]
fn stopping_waits_for_the_filter_or_times_out() {
    let trigger = |s: &mut Stepper| {
        let mut inp = input(0.0, stance());
        inp.head_ground = Vector2::new(0.07, 0.0);
        inp.head_motion = Vector2::new(1.0, 0.0);
        s.update(&inp).unwrap();
        inp
    };
    // The filter reports the stop at 0.4 s: straightening starts then.
    let mut s = stepper();
    let mut inp = trigger(&mut s);
    for k in 1..=80u64 {
        inp.time = k as f64 * DT;
        inp.head_stopped = k >= 80;
        let out = s.update(&inp).unwrap();
        assert_eq!(out.phase == Phase::Straightening, k == 80, "tick {k}");
        if k == 80 {
            assert_eq!(events(&out), &[StepperEvent::HeadStopped { timed_out: false }]);
        }
    }
    // Never reported: after `stop_timeout` (1 s) anyway.
    let mut s = stepper();
    let mut inp = trigger(&mut s);
    inp.head_stopped = false;
    for k in 1..=200u64 {
        inp.time = k as f64 * DT;
        let out = s.update(&inp).unwrap();
        assert_eq!(out.phase == Phase::Straightening, k == 200, "tick {k}");
        if k == 200 {
            assert_eq!(events(&out), &[StepperEvent::HeadStopped { timed_out: true }]);
        }
    }
}

#[test]
fn a_plan_completes_on_walking_done_after_it_was_busy() {
    let mut s = stepper();
    let feet = stance();
    let mut inp = input(0.0, feet);
    inp.head_ground = Vector2::new(0.07, 0.0);
    inp.head_motion = Vector2::new(1.0, 0.0);
    s.update(&inp).unwrap();
    let (k, plan) = run_to_plan(&mut s, inp, 1);
    let after = apply(&feet, &plan);
    // A stale `walking_done` from the previous plan does not complete the new one.
    for j in 1..=5 {
        inp.time = (k + j) as f64 * DT;
        let out = s.update(&inp).unwrap();
        assert_eq!(out.phase, Phase::Stepping);
        assert!(out.lock_position_input);
        assert_eq!(out.support_centre, after.center(), "the centre after the plan");
    }
    inp.walking_done = false;
    for j in 6..=400 {
        inp.time = (k + j) as f64 * DT;
        assert_eq!(s.update(&inp).unwrap().phase, Phase::Stepping);
    }
    inp.walking_done = true;
    inp.feet = after;
    inp.time = (k + 401) as f64 * DT;
    let out = s.update(&inp).unwrap();
    assert_eq!(out.phase, Phase::Steering);
    assert!(!out.lock_position_input && !out.stop_head);
    assert_eq!(out.straighten, 0.0);
    assert_eq!(events(&out), &[StepperEvent::PlanCompleted { kind: PlanKind::Translation }]);
    assert_eq!(out.support_centre, after.center());
    // The head is now behind the new centre, inside the circle: steering goes on.
    inp.time += DT;
    assert_eq!(s.update(&inp).unwrap().phase, Phase::Steering);
}

// ---------------------------------------------------------------- where to step

fn dir(forward: i8, left: i8) -> Direction {
    Direction { forward, left }
}

#[test]
fn motion_sectors() {
    for (angle, expected) in [
        (0.0, dir(1, 0)),
        (22.0, dir(1, 0)),
        (23.0, dir(1, 1)),
        (67.0, dir(1, 1)),
        (68.0, dir(0, 1)),
        (100.0, dir(0, 1)),
        (150.0, dir(-1, 1)),
        (160.0, dir(-1, 0)),
        (180.0, dir(-1, 0)),
        (-90.0, dir(0, -1)),
        (-135.0, dir(-1, -1)),
    ] {
        let v = rot(deg(angle), Vector2::new(0.3, 0.0));
        assert_eq!(Direction::classify(v), Some(expected), "{angle}°");
    }
    assert_eq!(Direction::classify(Vector2::zeros()), None);
    assert_eq!(Direction::classify(Vector2::new(f64::NAN, 1.0)), None);
}

#[test]
fn foot_choice_per_direction_with_the_exceptions() {
    let p = StepperParams::default();
    let level = stance();
    let mut left_ahead = level;
    left_ahead.left.position.x = 0.15;
    let mut right_ahead = level;
    right_ahead.right.position.x = 0.15;
    let mut left_out = level; // after a side step to the left: 0.32 m apart
    left_out.left.position.y = 0.225;
    let (l, r) = (Foot::Left, Foot::Right);
    for (name, feet, d, last, expected) in [
        // Level feet: the foot on the side of the motion (the paper's rule).
        ("level, left", level, dir(0, 1), None, l),
        ("level, right", level, dir(0, -1), Some(Foot::Right), r),
        ("level, forward-left", level, dir(1, 1), None, l),
        ("level, backward-right", level, dir(-1, -1), None, r),
        // Level feet, forward or backward: alternate, the right foot first.
        ("level, forward", level, dir(1, 0), None, r),
        ("level, forward after right", level, dir(1, 0), Some(Foot::Right), l),
        ("level, backward after left", level, dir(-1, 0), Some(Foot::Left), r),
        // One foot already forward: the foot behind steps.
        ("left ahead, forward", left_ahead, dir(1, 0), Some(Foot::Right), r),
        ("right ahead, forward", right_ahead, dir(1, 0), Some(Foot::Left), l),
        ("left ahead, backward", left_ahead, dir(-1, 0), Some(Foot::Left), l),
        ("right ahead, backward", right_ahead, dir(-1, 0), None, r),
        ("left ahead, left", left_ahead, dir(0, 1), None, l),
        // Already out to the side: the other foot closes the stance.
        ("left out, left", left_out, dir(0, 1), Some(Foot::Left), r),
        ("left out, right", left_out, dir(0, -1), None, l),
    ] {
        assert_eq!(choose_foot(&p, &feet, 0.0, d, last), expected, "{name}");
    }
}

#[test]
fn displacement_formula_numbers() {
    let p = StepperParams::default();
    let feet = stance(); // left (0, 0.095), right (0, −0.095)
    let cases = [
        // (motion, head offset, last step, foot, landing x, landing y)
        ((1.0, 0.0), (0.07, 0.0), None, Foot::Right, 0.15 + 0.05 * 0.07, 0.095 - 0.20),
        ((-1.0, 0.0), (-0.07, 0.0), None, Foot::Right, -0.15 - 0.05 * 0.07, 0.095 - 0.20),
        ((1.0, 0.0), (0.07, 0.0), Some(Foot::Right), Foot::Left, 0.1535, -0.095 + 0.20),
        ((0.0, 1.0), (0.0, 0.07), None, Foot::Left, 0.0, -0.095 + 0.20 + 0.12 + 0.0035),
        ((0.0, -1.0), (0.0, -0.07), None, Foot::Right, 0.0, 0.095 - 0.20 - 0.12 - 0.0035),
        ((1.0, 1.0), (0.05, 0.05), None, Foot::Left, 0.15 + 0.0025, -0.095 + 0.3225),
        ((0.0, 1.0), (0.02, 0.07), None, Foot::Left, 0.001, -0.095 + 0.3235),
    ];
    for (motion, offset, last, foot, x, y) in cases {
        let m = Vector2::new(motion.0, motion.1);
        let o = Vector2::new(offset.0, offset.1);
        let s = translation_step(&p, &feet, m, o, 0.0, last).unwrap();
        assert_eq!(s.foot, foot, "{motion:?}");
        assert!(close(s.position.x, x, 1e-12), "{motion:?}: x {} vs {x}", s.position.x);
        assert!(close(s.position.y, y, 1e-12), "{motion:?}: y {} vs {y}", s.position.y);
        assert_eq!(s.yaw, 0.0);
    }
    // Closing step from an open stance: back to αy from the support foot, plus βy·Δy.
    let mut open = feet;
    open.left.position.y = 0.225;
    let s = translation_step(&p, &open, Vector2::new(0.0, 1.0), Vector2::new(0.0, 0.07), 0.0, None)
        .unwrap();
    assert_eq!(s.foot, Foot::Right);
    assert!(close(s.position.y, 0.225 - 0.20 + 0.0035, 1e-12));
    // With Δ_head in metres the β terms are a few millimetres.
    let d = displacement(&p, Foot::Left, dir(1, 0), Vector2::new(0.07, 0.07));
    assert!(close(d.x - 0.15, 0.0035, 1e-15) && close(d.y - 0.20, 0.0035, 1e-15));
    // In a rotated heading frame the same numbers, rotated.
    let yaw = 0.5;
    let turned = Feet::side_by_side(Vector2::new(1.0, 2.0), yaw, 0.19);
    let s = translation_step(
        &p,
        &turned,
        rot(yaw, Vector2::new(1.0, 0.0)),
        rot(yaw, Vector2::new(0.07, 0.0)),
        yaw,
        None,
    )
    .unwrap();
    let expected = turned.left.position.xy() + rot(yaw, Vector2::new(0.1535, -0.20));
    assert!((s.position.xy() - expected).norm() < 1e-12);
    assert!(close(s.yaw, yaw, 1e-15));
}

#[test]
fn foot_yaw_follows_the_head_within_the_step_yaw_limit() {
    let p = StepperParams::default();
    let feet = stance();
    let offset = Vector2::new(0.06, 0.03);
    for (head, landing, heading) in [
        (deg(25.0), deg(25.0), deg(12.5)),
        (deg(-30.0), deg(-30.0), deg(-15.0)),
        (deg(60.0), deg(40.0), deg(20.0)),
    ] {
        let motion = rot(heading, Vector2::new(1.0, 0.0)); // forward in the heading frame
        let s = translation_step(&p, &feet, motion, offset, head, None).unwrap();
        assert!(close(s.yaw, landing, 1e-12), "{head}: yaw {}", s.yaw);
        // Δ in the heading frame, computed by hand.
        let (c, sn) = (heading.cos(), heading.sin());
        let dh = Vector2::new(c * offset.x + sn * offset.y, -sn * offset.x + c * offset.y);
        let support = feet.get(s.foot.other()).position.xy();
        let side = if s.foot == Foot::Left { 1.0 } else { -1.0 };
        let d = Vector2::new(0.15 + 0.05 * dh.x, side * 0.20 + 0.05 * dh.y);
        let expected = support + Vector2::new(c * d.x - sn * d.y, sn * d.x + c * d.y);
        assert!((s.position.xy() - expected).norm() < 1e-12, "{head}");
    }
}

#[test]
fn sole_collision_is_rejected_at_touch_down_and_along_the_swing() {
    let p = StepperParams::default();
    let feet = stance(); // left sole spans y ∈ [0.025, 0.165]
    // Landing 5 mm from the left sole: below the 1 cm margin.
    let near = Footstep::new(Foot::Right, 0.0, -0.05, 0.0);
    match check_step(&p, &feet, &near, Strictness::Safe) {
        Err(Rejection::SoleCollision { gap, .. }) => assert!(gap < 0.01),
        other => panic!("{other:?}"),
    }
    let apart = Footstep::new(Foot::Right, 0.0, -0.06, 0.0); // 1.5 cm
    assert_eq!(check_step(&p, &feet, &apart, Strictness::Safe), Ok(()));
    // Landing on the other sole.
    let on = Footstep::new(Foot::Right, 0.05, 0.0, 0.0);
    assert!(matches!(
        check_step(&p, &feet, &on, Strictness::Safe),
        Err(Rejection::SoleCollision { .. })
    ));
    // Fine at lift-off and touch-down, but the swing passes through the support sole.
    let behind = Feet { left: feet.left, right: FootPose::new(-0.25, 0.0, 0.0) };
    let through = Footstep::new(Foot::Right, 0.25, -0.01, 0.0);
    match check_step(&p, &behind, &through, Strictness::Safe) {
        Err(Rejection::SoleCollision { at_fraction, gap }) => {
            assert!(at_fraction < 1.0 && gap < 0.01)
        }
        other => panic!("{other:?}"),
    }
    // The preview walker agrees (a second, independent implementation of the swing).
    let walker = zmp_preview::generate(
        &zmp_preview::PreviewSettings::default(),
        &zmp_preview::GaitSettings::default(),
        zmp_preview::ComState::at_rest(behind.center()),
        behind,
        &[through],
    );
    assert!(matches!(
        walker,
        Err(zmp_preview::PreviewError::InvalidFootstep {
            fault: zmp_preview::StepFault::SoleOverlap { .. },
            ..
        })
    ));
    // Crossed legs and reach.
    let crossed = Footstep::new(Foot::Right, 0.0, 0.3, 0.0);
    assert!(matches!(
        check_step(&p, &feet, &crossed, Strictness::Safe),
        Err(Rejection::Crossing { .. })
    ));
    let far = Footstep::new(Foot::Right, 0.35, -0.2, 0.0);
    assert!(matches!(check_step(&p, &feet, &far, Strictness::Safe), Err(Rejection::TooFar { .. })));
    let twisted = Footstep::new(Foot::Right, 0.0, -0.105, deg(41.0));
    assert!(matches!(
        check_step(&p, &feet, &twisted, Strictness::Safe),
        Err(Rejection::YawTooLarge { .. })
    ));
}

#[test]
fn knee_collision_is_rejected() {
    // Second step of a turn: the right foot turns 40° past the left one, toes in. The soles
    // keep 1.5 cm; the knee points are 0.143 m apart.
    let default = StepperParams::default();
    let turn = Feet::side_by_side(Vector2::zeros(), 0.0, 0.24);
    let first = rotation_step(&default, &turn, Foot::Left, deg(40.0));
    let feet = apply(&turn, &[first]);
    let step = rotation_step(&default, &feet, Foot::Right, deg(80.0));
    let landed = apply(&feet, &[step]);
    let by_hand =
        |f: &FootPose| f.position.xy() + Vector2::new(0.12 * f.yaw.cos(), 0.12 * f.yaw.sin());
    let knees = (by_hand(&landed.left) - by_hand(&landed.right)).norm();
    assert!(close(knees, 0.1434, 1e-4), "{knees}");
    assert!(close((knee_point(&default, &landed.left) - by_hand(&landed.left)).norm(), 0.0, 1e-15));
    assert_eq!(check_step(&default, &feet, &step, Strictness::Safe), Ok(()));
    // Fatter knees (radius 7.5 cm, 0.15 m between knee points): rejected, on the knees.
    let fat = StepperParams::default().knee_radius(0.075);
    match check_step(&fat, &feet, &step, Strictness::Safe) {
        Err(Rejection::KneeCollision { distance, .. }) => assert!(distance < 0.15),
        other => panic!("{other:?}"),
    }
    assert!(matches!(check_stance(&fat, &landed), Err(Rejection::KneeCollision { .. })));
}

#[test]
fn with_default_knees_the_sole_margin_binds_first_within_40_degrees() {
    // A grid of stances: support foot at yaws −30..30°, the other foot around it within ±40°
    // of it. Wherever the soles keep their margin, the knees are clear too (the knee points
    // sit at the toes, and 40° of toe-in is not enough to bring them together).
    let p = StepperParams::default();
    let mut knee_only = 0;
    let mut tested = 0;
    for ys in -3..=3 {
        let support = FootPose::new(0.0, 0.0, deg(10.0 * ys as f64));
        for ix in -15..=15 {
            for iy in 3..=20 {
                for iyaw in -8..=8 {
                    let local = Vector2::new(0.02 * ix as f64, -0.02 * iy as f64);
                    let p2 = rot(support.yaw, local);
                    let right = FootPose::new(p2.x, p2.y, support.yaw + deg(5.0 * iyaw as f64));
                    let feet = Feet { left: support, right };
                    if let Err(Rejection::KneeCollision { .. }) = check_stance(&p, &feet) {
                        knee_only += 1;
                    }
                    tested += 1;
                }
            }
        }
    }
    assert!(tested > 60_000);
    assert_eq!(knee_only, 0);
}

#[test]
fn a_rejected_step_falls_back_to_a_smaller_one() {
    // Reach-limited: a side step to 0.3235 m from the support foot with `max_reach` 0.26 m.
    let p = StepperParams::default().max_reach(0.26);
    let mut s = Stepper::new(p).unwrap();
    let feet = stance();
    let mut inp = input(0.0, feet);
    inp.head_ground = Vector2::new(0.0, 0.07);
    inp.head_motion = Vector2::new(0.0, 1.0);
    s.update(&inp).unwrap();
    let mut found = None;
    for k in 1..=300u64 {
        inp.time = k as f64 * DT;
        let out = s.update(&inp).unwrap();
        if let Some(plan) = out.plan {
            found = Some((plan, out.events));
        }
    }
    let (plan, evs) = found.unwrap();
    let rejected: Vec<(f64, Rejection)> = evs
        .iter()
        .filter_map(|e| match e {
            StepperEvent::StepRejected { scale, reason, .. } => Some((*scale, *reason)),
            _ => None,
        })
        .collect();
    assert_eq!(rejected.len(), 2);
    assert!(rejected.iter().all(|(_, r)| matches!(r, Rejection::TooFar { .. })));
    assert_eq!((rejected[0].0, rejected[1].0), (1.0, 0.75));
    assert!(evs.contains(&StepperEvent::PlanEmitted {
        kind: PlanKind::Translation,
        steps: 1,
        scale: 0.5
    }));
    let wanted_y = -0.095 + 0.3235;
    assert!(close(plan[0].position.y, 0.095 + 0.5 * (wanted_y - 0.095), 1e-12));
    walk_with_preview(&feet, &plan);

    // Collision-limited: turning 40° with the feet only 0.20 m apart.
    let p = StepperParams::default().turn_width(0.20);
    let feet = Feet::side_by_side(Vector2::zeros(), 0.0, 0.20);
    let wanted = rotation_step(&p, &feet, Foot::Left, deg(40.0));
    let fit = fit_step(&p, &feet, &wanted, Strictness::Safe);
    assert!(matches!(fit.rejected[0], (1.0, Rejection::SoleCollision { .. })));
    let (step, scale) = fit.accepted.unwrap();
    assert!((0.25..1.0).contains(&scale));
    assert_eq!(check_step(&p, &feet, &step, Strictness::Safe), Ok(()));
    walk_with_preview(&feet, &[step]);
}

// ---------------------------------------------------------------- rotation

#[test]
fn rotation_step_turning_side_first_up_to_40_degrees() {
    for (head, foot) in [(deg(43.0), Foot::Left), (deg(-70.0), Foot::Right)] {
        let mut s = stepper();
        let feet = stance();
        let mut inp = input(0.0, feet);
        inp.head_yaw = head;
        s.update(&inp).unwrap();
        let (_, plan) = run_to_plan(&mut s, inp, 1);
        assert_eq!(plan.len(), 1);
        let step = plan[0];
        assert_eq!(step.foot, foot);
        let sign = head.signum();
        assert!(close(step.yaw, sign * deg(40.0), 1e-12));
        // The foot lands on the turning circle: support + (R(0) + R(±40°))(0, ±0.12).
        let side = if foot == Foot::Left { 1.0 } else { -1.0 };
        let support = feet.get(foot.other()).position.xy();
        let a = sign * deg(40.0);
        let expected = support
            + Vector2::new(0.0, side * 0.12)
            + Vector2::new(-a.sin() * side * 0.12, a.cos() * side * 0.12);
        assert!((step.position.xy() - expected).norm() < 1e-12);
        walk_with_preview(&feet, &plan);
    }
}

#[test]
fn rotation_goes_on_without_stopping_and_ends_with_parallel_feet() {
    let mut s = stepper();
    let mut feet = stance();
    let mut inp = input(0.0, feet);
    inp.head_yaw = deg(45.0);
    s.update(&inp).unwrap();
    let (mut k, mut plan) = run_to_plan(&mut s, inp, 1);
    let mut all = plan.clone();
    // The head has jumped to 101° and stays there: the next plan comes on the very tick the
    // previous one completes (no stop, no straightening), until the feet are parallel.
    inp.head_yaw = deg(101.0);
    for _ in 0..10 {
        feet = apply(&feet, &plan);
        inp.walking_done = false;
        k += 1;
        inp.time = k as f64 * DT;
        assert_eq!(s.update(&inp).unwrap().phase, Phase::Stepping);
        inp.walking_done = true;
        inp.feet = feet;
        k += 1;
        inp.time = k as f64 * DT;
        let out = s.update(&inp).unwrap();
        match out.plan {
            Some(p) => {
                assert_eq!(out.phase, Phase::Stepping);
                plan = p;
                all.extend_from_slice(&plan);
            }
            None => {
                assert_eq!(out.phase, Phase::Steering);
                break;
            }
        }
    }
    assert_eq!(s.phase(), Phase::Steering);
    let yaws: Vec<f64> = all.iter().map(|s| s.yaw.to_degrees()).collect();
    // 40, 80, then 101 (following the head), then the closing step at 101.
    let expected = [40.0, 80.0, 101.0, 101.0];
    assert_eq!(yaws.len(), expected.len(), "{yaws:?}");
    for (y, e) in yaws.iter().zip(expected) {
        assert!(close(*y, e, 1e-9), "{yaws:?}");
    }
    assert!(close(feet.left.yaw, feet.right.yaw, 1e-12));
    walk_with_preview(&stance(), &all);
}

// ---------------------------------------------------------------- recovery

#[test]
fn no_safe_step_recovers_to_half_sitting_facing_the_head() {
    // Feet only 5 mm apart: every step would start inside the 1 cm margin.
    let feet =
        Feet { left: FootPose::new(0.0, 0.0725, 0.0), right: FootPose::new(0.0, -0.0725, 0.0) };
    let mut s = stepper();
    let mut inp = input(0.0, feet);
    inp.head_ground = Vector2::new(0.07, 0.0);
    inp.head_motion = Vector2::new(1.0, 0.0);
    inp.head_yaw = 0.3;
    s.update(&inp).unwrap();
    let mut got = None;
    for k in 1..=300u64 {
        inp.time = k as f64 * DT;
        let out = s.update(&inp).unwrap();
        if out.plan.is_some() {
            got = Some(out);
            break;
        }
    }
    let out = got.unwrap();
    assert_eq!(out.phase, Phase::Recovering);
    assert!(out.lock_position_input && !out.stop_head);
    assert_eq!(out.face_yaw, Some(0.3), "chest and waist turn to the head");
    assert!(out.events.contains(&StepperEvent::NoSafeStep));
    let rejected =
        out.events.iter().filter(|e| matches!(e, StepperEvent::StepRejected { .. })).count();
    assert_eq!(rejected, 4, "scales 1, 0.75, 0.5, 0.25");
    let plan = out.plan.unwrap();
    let end = apply(&feet, &plan);
    assert_recovery_stance(&end, Vector2::new(0.07, 0.0), 0.3);
    assert_eq!(out.support_centre, end.center());
    walk_with_preview(&feet, &plan);
    // Completes like any plan.
    let k = (inp.time / DT).round() as u64;
    inp.walking_done = false;
    inp.time = (k + 1) as f64 * DT;
    assert_eq!(s.update(&inp).unwrap().phase, Phase::Recovering);
    inp.walking_done = true;
    inp.feet = end;
    inp.time = (k + 2) as f64 * DT;
    let done = s.update(&inp).unwrap();
    assert_eq!(done.phase, Phase::Steering);
    assert_eq!(done.events, vec![StepperEvent::PlanCompleted { kind: PlanKind::Recovery }]);
}

fn assert_recovery_stance(feet: &Feet, centre: Vector2<f64>, yaw: f64) {
    let apart = feet.left.position.xy() - feet.right.position.xy();
    assert!(close(apart.norm(), 0.20, 1e-12), "{}", apart.norm());
    assert!(close(feet.left.yaw, feet.right.yaw, 1e-12), "parallel");
    assert!(close(stepper_wrap(feet.left.yaw - yaw), 0.0, 1e-12), "facing the head");
    // Side by side: the left foot is straight to the left of the right one.
    let across = rot(yaw, Vector2::new(0.0, 0.20));
    assert!((apart - across).norm() < 1e-12);
    assert!((feet.center() - centre).norm() < 1e-12, "under the head");
    assert_eq!(check_stance(&StepperParams::default(), feet), Ok(()));
}

#[test]
fn recovery_plan_geometry() {
    let p = StepperParams::default();
    let tight =
        Feet { left: FootPose::new(0.0, 0.0725, 0.0), right: FootPose::new(0.0, -0.0725, 0.0) };
    let staggered =
        Feet { left: FootPose::new(0.15, 0.1, 0.3), right: FootPose::new(0.0, -0.1, 0.0) };
    for (name, feet, head, yaw, max_steps) in [
        ("half-sitting, small turn", stance(), Vector2::new(0.07, 0.0), 0.3, 2),
        ("half-sitting, right", stance(), Vector2::new(0.0, -0.08), -0.6, 2),
        ("half-sitting, 86°", stance(), Vector2::new(0.05, 0.05), 1.5, 4),
        ("half-sitting, 143°", stance(), Vector2::new(-0.07, 0.0), 2.5, 5),
        ("tight stance", tight, Vector2::new(0.07, 0.0), -0.2, 2),
        ("staggered", staggered, Vector2::new(0.15, 0.05), 0.1, 3),
    ] {
        let plan = recovery_plan(&p, &feet, head, yaw).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(plan.len() <= max_steps, "{name}: {} steps", plan.len());
        assert_recovery_stance(&apply(&feet, &plan), head, yaw);
        walk_with_preview(&feet, &plan);
    }
    // Already there: nothing to do.
    let there = Feet::side_by_side(Vector2::new(0.1, 0.2), 0.4, 0.20);
    assert_eq!(recovery_plan(&p, &there, Vector2::new(0.1, 0.2), 0.4), Ok(vec![]));
}

// ---------------------------------------------------------------- bad input

#[test]
fn non_finite_input_is_an_error_and_changes_nothing() {
    type Corrupt = fn(&mut StepperInput);
    let bad: [(&str, Corrupt); 10] = [
        ("time", |i| i.time = f64::NAN),
        ("head_ground", |i| i.head_ground.x = f64::NAN),
        ("head_ground", |i| i.head_ground.y = f64::INFINITY),
        ("head_yaw", |i| i.head_yaw = f64::NAN),
        ("waist_yaw", |i| i.waist_yaw = f64::NEG_INFINITY),
        ("head_motion", |i| i.head_motion.y = f64::NAN),
        ("feet.left", |i| i.feet.left.position.x = f64::NAN),
        ("feet.left", |i| i.feet.left.yaw = f64::NAN),
        ("feet.right", |i| i.feet.right.position.z = f64::NAN),
        ("feet.right", |i| i.feet.right.yaw = f64::INFINITY),
    ];
    let mut inp = input(0.0, stance());
    inp.head_ground = Vector2::new(0.07, 0.0);
    inp.head_motion = Vector2::new(1.0, 0.0);
    let script = |k: u64| {
        let mut i = inp;
        i.time = k as f64 * DT;
        i
    };
    let reference: Vec<_> = {
        let mut s = stepper();
        (0..300).map(|k| s.update(&script(k)).unwrap()).collect()
    };
    let mut s = stepper();
    let mut outputs = Vec::new();
    for k in 0..300u64 {
        if k % 25 == 7 {
            // In every phase: stopping, straightening, stepping.
            for (field, corrupt) in &bad {
                let before = s.clone();
                let mut i = script(k);
                corrupt(&mut i);
                assert_eq!(s.update(&i), Err(StepperError::NonFinite { field }));
                assert_eq!(s, before, "{field}: state changed");
            }
            let before = s.clone();
            let mut back = script(k);
            back.time = (k as f64 - 2.0) * DT;
            assert!(matches!(s.update(&back), Err(StepperError::TimeWentBack { .. })));
            assert_eq!(s, before);
        }
        outputs.push(s.update(&script(k)).unwrap());
    }
    assert_eq!(outputs, reference, "bad inputs left no trace");
}

// ---------------------------------------------------------------- recovery after a failure

#[test]
fn a_failure_while_steering_stops_straightens_and_recovers() {
    // A stance off the recovery one (feet 0.24 m apart, the head turned): a recovery walks.
    let feet = Feet { left: FootPose::new(0.0, 0.12, 0.0), right: FootPose::new(0.0, -0.12, 0.0) };
    let mut s = stepper();
    let mut inp = input(0.0, feet);
    inp.head_yaw = 0.2;
    inp.waist_yaw = 0.2;
    assert_eq!(s.update(&inp).unwrap().phase, Phase::Steering, "no trigger of its own");
    s.request_recovery();
    assert!(s.recovery_requested());
    inp.time = DT;
    let out = s.update(&inp).unwrap();
    assert_eq!(out.phase, Phase::Stopping);
    assert_eq!(out.events, vec![StepperEvent::Triggered(Trigger::Failure)]);
    assert!(!s.recovery_requested(), "taken");
    inp.head_stopped = true;
    let (k, plan) = run_to_plan(&mut s, inp, 2);
    // The usual stop (0.25 s) and straightening (1 s) first.
    let p = StepperParams::default();
    assert!(k as f64 * DT + 1e-9 >= DT + p.stop_time + p.straighten_time, "{k}");
    assert_eq!(s.phase(), Phase::Recovering);
    assert_recovery_stance(&apply(&feet, &plan), inp.head_ground, 0.2);
    walk_with_preview(&feet, &plan);
}

#[test]
fn a_failure_during_a_step_recovers_after_it_not_instead_of_it() {
    let feet = stance();
    let mut s = stepper();
    let mut inp = input(0.0, feet);
    inp.head_ground = Vector2::new(0.07, 0.0);
    inp.head_motion = Vector2::new(1.0, 0.0);
    inp.head_stopped = true;
    let (k, plan) = run_to_plan(&mut s, inp, 0);
    assert_eq!(s.phase(), Phase::Stepping);
    let after = apply(&feet, &plan);
    // The step is under way when its landing is found off target.
    inp.walking_done = false;
    inp.time = (k + 1) as f64 * DT;
    s.update(&inp).unwrap();
    s.request_recovery();
    inp.time = (k + 2) as f64 * DT;
    let out = s.update(&inp).unwrap();
    assert_eq!(out.phase, Phase::Stepping, "the step is finished, not cut");
    assert!(out.plan.is_none() && s.recovery_requested());
    inp.walking_done = true;
    inp.feet = after;
    inp.head_ground = after.center();
    inp.time = (k + 3) as f64 * DT;
    let out = s.update(&inp).unwrap();
    assert_eq!(
        out.events,
        vec![
            StepperEvent::PlanCompleted { kind: PlanKind::Translation },
            StepperEvent::Triggered(Trigger::Failure)
        ]
    );
    assert_eq!(out.phase, Phase::Stopping);
    let (_, recovery) = run_to_plan(&mut s, inp, k + 4);
    assert_eq!(s.phase(), Phase::Recovering);
    assert_recovery_stance(&apply(&after, &recovery), after.center(), 0.0);
}

#[test]
fn a_failure_replaces_a_pending_trigger_and_is_not_recovered_again() {
    // A yaw trigger is pending (stopping) when the failure comes: the plan is a recovery,
    // without the no-safe-step event (every step would have been safe).
    let feet = stance();
    let mut s = stepper();
    let mut inp = input(0.0, feet);
    inp.head_yaw = deg(45.0);
    inp.head_stopped = true;
    assert_eq!(s.update(&inp).unwrap().phase, Phase::Stopping);
    s.request_recovery();
    let mut all = Vec::new();
    let mut plan = None;
    for k in 1..2000u64 {
        inp.time = k as f64 * DT;
        let out = s.update(&inp).unwrap();
        all.extend(out.events);
        if let Some(p) = out.plan {
            plan = Some(p);
            break;
        }
    }
    let plan = plan.expect("a plan");
    assert_eq!(s.phase(), Phase::Recovering);
    assert!(!all.contains(&StepperEvent::NoSafeStep), "{all:?}");
    assert_recovery_stance(&apply(&feet, &plan), inp.head_ground, deg(45.0));
    // While recovering, a further failure asks for nothing.
    s.request_recovery();
    assert!(!s.recovery_requested());
}
