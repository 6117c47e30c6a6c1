//! Walking patterns: tracking, support polygon, swing feet, batch versus streaming, bad input.

use std::sync::{Arc, OnceLock};

use nalgebra::{Rotation2, Vector2, Vector3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use zmp_preview::{
    ComState, Feet, Foot, FootPose, Footstep, GaitSettings, Pattern, PatternSample, PreviewError,
    PreviewGains, PreviewSettings, PreviewWalker, StepFault, SupportPhase, generate,
    generate_with_gains, support_polygon,
};

const DT: f64 = 0.005;
const HALF_SEPARATION: f64 = 0.095;

fn gains() -> Arc<PreviewGains> {
    static GAINS: OnceLock<Arc<PreviewGains>> = OnceLock::new();
    GAINS
        .get_or_init(|| Arc::new(PreviewGains::compute(&PreviewSettings::default()).unwrap()))
        .clone()
}

fn stance() -> Feet {
    Feet::side_by_side(Vector2::zeros(), 0.0, 2.0 * HALF_SEPARATION)
}

fn at_rest() -> ComState {
    ComState::at_rest(Vector2::zeros())
}

/// `n` alternating steps of `stride` (m) straight ahead, right foot first, then feet together.
fn straight_plan(n: usize, stride: f64) -> Vec<Footstep> {
    let mut steps: Vec<Footstep> = (0..n)
        .map(|i| {
            let x = stride * (i + 1) as f64;
            if i.is_multiple_of(2) {
                Footstep::new(Foot::Right, x, -HALF_SEPARATION, 0.0)
            } else {
                Footstep::new(Foot::Left, x, HALF_SEPARATION, 0.0)
            }
        })
        .collect();
    let last = stride * n as f64;
    let closing = if n.is_multiple_of(2) { Foot::Right } else { Foot::Left };
    let y = if closing == Foot::Left { HALF_SEPARATION } else { -HALF_SEPARATION };
    steps.push(Footstep::new(closing, last, y, 0.0));
    steps
}

/// Turning on the spot by `per_step` (rad) of heading per pair of steps, leading with the
/// inner foot, `pairs` times.
fn turn_plan(pairs: usize, per_step: f64) -> Vec<Footstep> {
    let (lead, follow) =
        if per_step > 0.0 { (Foot::Left, Foot::Right) } else { (Foot::Right, Foot::Left) };
    let place = |foot: Foot, heading: f64| {
        let side = if foot == Foot::Left { 1.0 } else { -1.0 };
        let p = Rotation2::new(heading) * Vector2::new(0.0, side * HALF_SEPARATION);
        Footstep::new(foot, p.x, p.y, heading)
    };
    let mut steps = Vec::new();
    for i in 1..=pairs {
        let heading = per_step * i as f64;
        steps.push(place(lead, heading));
        steps.push(place(follow, heading));
    }
    steps
}

struct Stats {
    max_error: f64,
    max_error_single: f64,
    min_margin: f64,
}

fn stats(p: &Pattern, gait: &GaitSettings) -> Stats {
    let mut s = Stats { max_error: 0.0, max_error_single: 0.0, min_margin: f64::INFINITY };
    for smp in &p.samples {
        let e = (smp.zmp - smp.zmp_ref).norm();
        s.max_error = s.max_error.max(e);
        if smp.phase != SupportPhase::DoubleSupport {
            s.max_error_single = s.max_error_single.max(e);
        }
        s.min_margin = s.min_margin.min(margin(smp, gait));
    }
    s
}

fn margin(smp: &PatternSample, gait: &GaitSettings) -> f64 {
    support_polygon(&smp.left_foot, &smp.right_foot, smp.phase, gait.sole_length, gait.sole_width)
        .signed_distance(smp.zmp)
}

fn assert_settled_between_feet(p: &Pattern, gait: &GaitSettings) {
    assert!(p.settled);
    let last = p.samples.last().unwrap();
    let center = (last.left_foot.position.xy() + last.right_foot.position.xy()) / 2.0;
    assert_eq!(last.zmp_ref, center);
    assert!((last.com.position - center).amax() <= gait.settle_position_tolerance);
    assert!(last.com.velocity.amax() <= gait.settle_velocity_tolerance);
}

/// Eight 0.2 m steps. Measured: largest ZMP error 0.0543 m (at the start, in double support,
/// where the ZMP swings out to set the CoM moving), 0.0035 m in single support; the ZMP stays
/// at least 0.0665 m inside the support polygon (the sole half-width is 0.07 m).
#[test]
fn straight_walk_tracks_the_reference_inside_the_support_polygon() {
    let gait = GaitSettings::default();
    let p =
        generate_with_gains(&gains(), &gait, at_rest(), stance(), &straight_plan(8, 0.2)).unwrap();
    let s = stats(&p, &gait);
    assert!(s.max_error < 0.06, "{}", s.max_error);
    assert!(s.max_error_single < 0.005, "{}", s.max_error_single);
    assert!(s.min_margin > 0.06, "{}", s.min_margin);
    assert_settled_between_feet(&p, &gait);
    let last = p.samples.last().unwrap();
    assert!((last.com.position - Vector2::new(1.6, 0.0)).norm() < 1e-3);
    assert_eq!(last.step_index, 9);
}

/// Turning on the spot, 0.35 rad per step pair, 9 pairs (≈ 180°) each way. Measured: ZMP at
/// least 0.0665 m inside the support polygon, error 0.0035 m in single support.
#[test]
fn turning_on_the_spot_stays_inside_the_support_polygon() {
    let gait = GaitSettings::default();
    for per_step in [0.35, -0.35] {
        let plan = turn_plan(9, per_step);
        let p = generate_with_gains(&gains(), &gait, at_rest(), stance(), &plan).unwrap();
        let s = stats(&p, &gait);
        assert!(s.min_margin > 0.06, "{}", s.min_margin);
        assert!(s.max_error_single < 0.005, "{}", s.max_error_single);
        assert_settled_between_feet(&p, &gait);
        let last = p.samples.last().unwrap();
        assert!((last.left_foot.yaw - 9.0 * per_step).abs() < 1e-12);
        assert!(last.com.position.norm() < 1e-3);
    }
}

/// Side steps to the left (left foot leads, right follows), 0.1 m each. Measured margin
/// 0.0666 m.
#[test]
fn side_steps_stay_inside_the_support_polygon() {
    let gait = GaitSettings::default();
    let mut plan = Vec::new();
    for i in 1..=4 {
        let y = 0.1 * i as f64;
        plan.push(Footstep::new(Foot::Left, 0.0, y + HALF_SEPARATION, 0.0));
        plan.push(Footstep::new(Foot::Right, 0.0, y - HALF_SEPARATION, 0.0));
    }
    let p = generate_with_gains(&gains(), &gait, at_rest(), stance(), &plan).unwrap();
    let s = stats(&p, &gait);
    assert!(s.min_margin > 0.06, "{}", s.min_margin);
    assert_settled_between_feet(&p, &gait);
    assert!((p.samples.last().unwrap().com.position - Vector2::new(0.0, 0.4)).norm() < 1e-3);
}

/// The same foot twice in a row is allowed: the support stays on the other foot.
#[test]
fn same_foot_twice_keeps_the_support() {
    let gait = GaitSettings::default();
    let plan = [
        Footstep::new(Foot::Right, 0.1, -HALF_SEPARATION, 0.0),
        Footstep::new(Foot::Right, 0.2, -HALF_SEPARATION, 0.0),
    ];
    let p = generate_with_gains(&gains(), &gait, at_rest(), stance(), &plan).unwrap();
    let single: Vec<_> =
        p.samples.iter().filter(|s| s.phase != SupportPhase::DoubleSupport).collect();
    assert_eq!(single.len(), 2 * 160);
    assert!(single.iter().all(|s| s.phase == SupportPhase::SingleSupport { support: Foot::Left }));
    assert!(single.iter().all(|s| s.zmp_ref == Vector2::new(0.0, HALF_SEPARATION)));
    assert!(stats(&p, &gait).min_margin > 0.05);
    assert_settled_between_feet(&p, &gait);
}

/// The reference starts at the initial ZMP, never jumps, and sits on the support sole centre
/// throughout each single support.
#[test]
fn reference_is_continuous_and_on_the_support_sole() {
    let gait = GaitSettings::default();
    let com = ComState::at_rest(Vector2::new(0.02, -0.01));
    let p = generate_with_gains(&gains(), &gait, com, stance(), &straight_plan(4, 0.15)).unwrap();
    assert_eq!(p.samples[0].zmp_ref, com.position);
    assert_eq!(p.samples[0].zmp, com.position);
    // Largest reference change per sample: 0.1 s blends of ≈ 0.2 m (min-jerk peak 1.875×).
    let max_jump =
        p.samples.windows(2).map(|w| (w[1].zmp_ref - w[0].zmp_ref).norm()).fold(0.0, f64::max);
    assert!(max_jump < 1.875 * 0.25 / 20.0, "{max_jump}");
    for s in &p.samples {
        if let SupportPhase::SingleSupport { support } = s.phase {
            let foot = if support == Foot::Left { s.left_foot } else { s.right_foot };
            assert_eq!(s.zmp_ref, foot.position.xy());
        }
    }
    // Phase durations: 0.8 s initial double support, 0.8 s single, 0.1 s double.
    let first_single =
        p.samples.iter().position(|s| s.phase != SupportPhase::DoubleSupport).unwrap();
    assert_eq!(first_single, 160);
    let second_double = first_single
        + p.samples[first_single..]
            .iter()
            .position(|s| s.phase == SupportPhase::DoubleSupport)
            .unwrap();
    assert_eq!(second_double, 320);
    let second_single = second_double
        + p.samples[second_double..]
            .iter()
            .position(|s| s.phase != SupportPhase::DoubleSupport)
            .unwrap();
    assert_eq!(second_single, 340);
}

/// Swing-foot boundary conditions by finite differences on the 5 ms samples. The timing law has
/// zero velocity and acceleration at the ends but a non-zero jerk, so one-sample differences
/// show what one sample of jerk gives: measured 1.7e-4 of the peak speed and 1.6 % of the peak
/// acceleration (the analytic values are checked in the next test).
#[test]
fn swing_foot_lifts_off_and_touches_down_with_zero_velocity_and_acceleration() {
    let gait = GaitSettings::default();
    let mut plan = straight_plan(3, 0.25);
    plan[1].yaw = 0.3; // a turning step too
    let p = generate_with_gains(&gains(), &gait, at_rest(), stance(), &plan).unwrap();
    let foot_of =
        |s: &PatternSample, f: Foot| if f == Foot::Left { s.left_foot } else { s.right_foot };
    let mut swings = 0;
    for (i, w) in p.samples.windows(2).enumerate() {
        let (SupportPhase::DoubleSupport, SupportPhase::SingleSupport { support }) =
            (w[0].phase, w[1].phase)
        else {
            continue;
        };
        swings += 1;
        let swing = support.other();
        let lift = i + 1;
        let touch = lift + 160;
        assert_eq!(p.samples[touch].phase, SupportPhase::DoubleSupport);
        let pos = |k: usize| {
            let f = foot_of(&p.samples[k], swing);
            Vector3::new(f.position.x, f.position.y, f.position.z)
        };
        let yaw = |k: usize| foot_of(&p.samples[k], swing).yaw;
        let vel = |k: usize| (pos(k + 1) - pos(k - 1)) / (2.0 * DT);
        let acc = |k: usize| (pos(k + 1) - pos(k) * 2.0 + pos(k - 1)) / (DT * DT);
        let peak_vel = (lift..touch).map(|k| vel(k).norm()).fold(0.0, f64::max);
        let peak_acc = (lift..touch).map(|k| acc(k).norm()).fold(0.0, f64::max);
        for k in [lift, touch] {
            assert!(vel(k).norm() < 1e-3 * peak_vel, "velocity at {k}: {}", vel(k));
            assert!(acc(k).norm() < 0.02 * peak_acc, "acceleration at {k}: {}", acc(k));
            assert!((yaw(k + 1) - yaw(k - 1)).abs() / (2.0 * DT) < 1e-3);
        }
        // The foot rests before lift-off and after touch-down, and is lifted in between.
        assert_eq!(pos(lift - 1), pos(lift));
        assert_eq!(pos(touch), pos(touch + 1));
        let apex = (lift..touch).map(|k| pos(k).z).fold(0.0, f64::max);
        assert!((apex - gait.step_height).abs() < 1e-4, "apex {apex}");
        assert!((lift + 1..touch).all(|k| pos(k).z > 0.0));
    }
    assert_eq!(swings, 4);
}

#[test]
fn swing_trajectory_derivatives_analytically() {
    let from = FootPose::new(0.0, -0.1, 0.0);
    let to = FootPose { position: Vector3::new(0.3, -0.05, 0.02), yaw: 0.4 };
    let swing = zmp_preview::SwingTrajectory { from, to, height: 0.05, duration: 0.8 };
    for t in [0.0, 0.8] {
        assert!(swing.velocity(t).linear.norm() < 1e-15 && swing.velocity(t).yaw.abs() < 1e-15);
        assert!(
            swing.acceleration(t).linear.norm() < 1e-12 && swing.acceleration(t).yaw.abs() < 1e-12
        );
    }
    assert_eq!(swing.pose(0.0), from);
    assert_eq!(swing.pose(0.8), to);
    let mid = swing.pose(0.4);
    assert!((mid.position.z - (0.01 + 0.05)).abs() < 1e-15);
    let h = 1e-6;
    for i in 1..16 {
        let t = 0.05 * i as f64;
        let fd = (swing.pose(t + h).position - swing.pose(t - h).position) / (2.0 * h);
        assert!((fd - swing.velocity(t).linear).norm() < 1e-7);
        let fd2 = (swing.velocity(t + h).linear - swing.velocity(t - h).linear) / (2.0 * h);
        assert!((fd2 - swing.acceleration(t).linear).norm() < 1e-6);
        let fdy = (swing.pose(t + h).yaw - swing.pose(t - h).yaw) / (2.0 * h);
        assert!((fdy - swing.velocity(t).yaw).abs() < 1e-7);
    }
}

fn stream(
    walker: &mut PreviewWalker,
    mut before_tick: impl FnMut(&mut PreviewWalker),
) -> Vec<PatternSample> {
    let mut out = Vec::new();
    loop {
        before_tick(walker);
        out.push(walker.tick());
        if walker.is_done() {
            return out;
        }
        assert!(out.len() < 100_000, "never done");
    }
}

#[test]
fn streaming_equals_batch() {
    let gait = GaitSettings::default();
    let plan = straight_plan(6, 0.2);
    let batch = generate_with_gains(&gains(), &gait, at_rest(), stance(), &plan).unwrap();
    // Everything pushed before the first tick.
    let mut w = PreviewWalker::new(gains(), &gait, at_rest(), stance()).unwrap();
    for s in &plan {
        w.push_footstep(*s).unwrap();
    }
    assert_eq!(w.remaining_steps(), plan.len());
    assert_eq!(stream(&mut w, |_| {}), batch.samples);
    // Pushed while walking, three steps ahead (≥ 1.8 s > the 1.6 s preview).
    let mut w = PreviewWalker::new(gains(), &gait, at_rest(), stance()).unwrap();
    let mut next = 0;
    let streamed = stream(&mut w, |w| {
        while next < plan.len() && w.remaining_steps() < 3 {
            w.push_footstep(plan[next]).unwrap();
            next += 1;
        }
    });
    assert_eq!(next, plan.len());
    assert_eq!(streamed, batch.samples);
    // And `generate` computes the same gains.
    assert_eq!(
        generate(&PreviewSettings::default(), &gait, at_rest(), stance(), &plan).unwrap(),
        batch
    );
}

/// Steps pushed late (only once the previous one is over) or after the walker is done: the
/// step waits out the preview window, the pattern stays balanced (measured margin 0.0666 m) and
/// the walker finishes.
#[test]
fn late_pushes_start_after_the_preview_window() {
    let gait = GaitSettings::default();
    let plan = straight_plan(3, 0.2);
    let mut w = PreviewWalker::new(gains(), &gait, at_rest(), stance()).unwrap();
    let mut next = 0;
    let mut pushed_at = Vec::new();
    let samples = stream(&mut w, |w| {
        if next < plan.len() && w.remaining_steps() == 0 {
            pushed_at.push((w.time() / DT).round() as usize);
            w.push_footstep(plan[next]).unwrap();
            next += 1;
        }
    });
    assert_eq!(next, plan.len());
    let starts: Vec<usize> = samples
        .windows(2)
        .enumerate()
        .filter(|(_, w)| {
            w[0].phase == SupportPhase::DoubleSupport && w[1].phase != SupportPhase::DoubleSupport
        })
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(starts.len(), plan.len());
    for (push, start) in pushed_at.iter().zip(&starts) {
        // A step is pushed once the previous one has touched down; its swing starts no earlier
        // than the preview window plus the initial double support later.
        if *push > 0 {
            assert!(*start >= push + 320 + 160, "pushed at {push}, swing at {start}");
        }
    }
    let p = Pattern { dt: DT, samples, settled: true };
    let s = stats(&p, &gait);
    assert!(s.min_margin > 0.06, "{}", s.min_margin);
    assert_settled_between_feet(&p, &gait);
}

#[test]
fn restarting_after_done() {
    let gait = GaitSettings::default();
    let mut w = PreviewWalker::new(gains(), &gait, at_rest(), stance()).unwrap();
    w.push_footstep(Footstep::new(Foot::Right, 0.2, -HALF_SEPARATION, 0.0)).unwrap();
    let first = stream(&mut w, |_| {});
    assert!(w.is_done() && w.remaining_steps() == 0);
    for _ in 0..100 {
        w.tick();
    }
    assert!(w.is_done());
    w.push_footstep(Footstep::new(Foot::Left, 0.2, HALF_SEPARATION, 0.0)).unwrap();
    assert!(!w.is_done());
    assert_eq!((w.remaining_steps(), w.steps_planned()), (1, 2));
    let second = stream(&mut w, |_| {});
    let all = Pattern { dt: DT, samples: [first, second].concat(), settled: true };
    let s = stats(&all, &gait);
    assert!(s.min_margin > 0.05, "{}", s.min_margin);
    let last = all.samples.last().unwrap();
    assert!((last.com.position - Vector2::new(0.2, 0.0)).norm() < 1e-3);
    assert_eq!(last.step_index, 2);
}

/// A plan shifted by (3, −2) m gives the shifted pattern.
#[test]
fn pattern_does_not_depend_on_the_world_origin() {
    let gait = GaitSettings::default();
    let plan = straight_plan(4, 0.2);
    let shift = Vector2::new(3.0, -2.0);
    let shift3 = Vector3::new(shift.x, shift.y, 0.0);
    let moved_plan: Vec<Footstep> =
        plan.iter().map(|s| Footstep { position: s.position + shift3, ..*s }).collect();
    let mut feet = stance();
    feet.left.position += shift3;
    feet.right.position += shift3;
    let a = generate_with_gains(&gains(), &gait, at_rest(), stance(), &plan).unwrap();
    let b =
        generate_with_gains(&gains(), &gait, ComState::at_rest(shift), feet, &moved_plan).unwrap();
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert!((x.com.position + shift - y.com.position).norm() < 1e-12);
        assert!((x.zmp + shift - y.zmp).norm() < 1e-12);
        assert_eq!(x.phase, y.phase);
    }
}

#[test]
fn remaining_steps_and_step_index() {
    let gait = GaitSettings::default();
    let plan = straight_plan(2, 0.2);
    let mut w = PreviewWalker::new(gains(), &gait, at_rest(), stance()).unwrap();
    assert!(!w.is_done() || w.remaining_steps() == 0);
    for s in &plan {
        w.push_footstep(*s).unwrap();
    }
    assert_eq!(*w.planned_feet(), {
        let mut f = stance();
        f.right.position = plan[2].position;
        f.left.position = plan[1].position;
        f
    });
    let samples = stream(&mut w, |_| {});
    let mut seen = Vec::new();
    for s in &samples {
        if seen.last() != Some(&s.step_index) {
            seen.push(s.step_index);
        }
    }
    assert_eq!(seen, vec![0, 1, 2, 3]);
}

fn fault_of(err: PreviewError) -> StepFault {
    match err {
        PreviewError::InvalidFootstep { fault, .. } => fault,
        other => panic!("expected InvalidFootstep, got {other:?}"),
    }
}

#[test]
fn bad_footsteps_are_rejected_with_the_reason() {
    let gait = GaitSettings::default();
    let w = PreviewWalker::new(gains(), &gait, at_rest(), stance()).unwrap();
    let push = |s: Footstep| w.clone().push_footstep(s).unwrap_err();
    let y = -HALF_SEPARATION;
    assert_eq!(fault_of(push(Footstep::new(Foot::Right, f64::NAN, y, 0.0))), StepFault::NonFinite);
    assert_eq!(
        fault_of(push(Footstep::new(Foot::Right, 0.0, y, f64::INFINITY))),
        StepFault::NonFinite
    );
    assert!(matches!(
        fault_of(push(Footstep::new(Foot::Right, 0.5, y, 0.0))),
        StepFault::TooLong { .. }
    ));
    assert!(matches!(
        fault_of(push(Footstep::new(Foot::Right, 0.1, y, 1.0))),
        StepFault::YawTooLarge { .. }
    ));
    let high = Footstep {
        position: Vector3::new(0.1, y, 0.2),
        ..Footstep::new(Foot::Right, 0.0, 0.0, 0.0)
    };
    assert!(matches!(fault_of(push(high)), StepFault::RiseTooLarge { .. }));
    // Right foot landing left of the left foot: legs crossed.
    assert!(matches!(
        fault_of(push(Footstep::new(Foot::Right, 0.0, 0.25, 0.0))),
        StepFault::Crossing { .. }
    ));
    // Landing on the left sole.
    assert!(matches!(
        fault_of(push(Footstep::new(Foot::Right, 0.05, 0.05, 0.0))),
        StepFault::SoleOverlap { gap, .. } if gap == 0.0
    ));
    // Landing clear, but turned so the heel hits the left sole.
    assert!(matches!(
        fault_of(push(Footstep::new(Foot::Right, 0.0, -0.02, 0.6))),
        StepFault::SoleOverlap { .. } | StepFault::Crossing { .. }
    ));
    // The index counts every pushed step.
    let mut w2 = w.clone();
    w2.push_footstep(Footstep::new(Foot::Right, 0.1, y, 0.0)).unwrap();
    match w2.push_footstep(Footstep::new(Foot::Left, 0.9, 0.1, 0.0)) {
        Err(PreviewError::InvalidFootstep { index: 1, foot: Foot::Left, .. }) => {}
        other => panic!("{other:?}"),
    }
}

/// Both ends clear of the support sole, but the swing sweeps across its corner.
#[test]
fn overlap_during_the_swing_is_rejected() {
    let gait = GaitSettings::default();
    let feet =
        Feet { left: FootPose::new(-0.25, 0.04, 0.0), right: FootPose::new(0.0, -0.095, 0.0) };
    let mut w = PreviewWalker::new(gains(), &gait, at_rest(), feet).unwrap();
    match fault_of(w.push_footstep(Footstep::new(Foot::Left, 0.25, 0.04, 0.0)).unwrap_err()) {
        // The soles' y ranges overlap by 5 mm; the x ranges meet at about 19 % of the swing.
        StepFault::SoleOverlap { at_fraction, gap } => {
            assert!(at_fraction > 0.1 && at_fraction < 0.9, "{at_fraction}");
            assert_eq!(gap, 0.0);
        }
        other => panic!("{other:?}"),
    }
    // With a 1 cm gap required, a step landing 5 mm from the support sole is rejected too.
    let strict = GaitSettings { min_sole_gap: 0.01, ..Default::default() };
    let mut w = PreviewWalker::new(gains(), &strict, at_rest(), stance()).unwrap();
    let near = Footstep::new(Foot::Left, 0.0, -0.095 + 0.14 + 0.005, 0.0);
    assert!(matches!(fault_of(w.push_footstep(near).unwrap_err()), StepFault::SoleOverlap { .. }));
    assert!(w.push_footstep(Footstep::new(Foot::Left, 0.0, -0.095 + 0.14 + 0.02, 0.0)).is_ok());
}

#[test]
fn a_rejected_push_leaves_the_walker_unchanged() {
    let gait = GaitSettings::default();
    let plan = straight_plan(4, 0.2);
    let mut w = PreviewWalker::new(gains(), &gait, at_rest(), stance()).unwrap();
    for s in &plan[..3] {
        w.push_footstep(*s).unwrap();
    }
    for _ in 0..250 {
        w.tick();
    }
    let mut twin = w.clone();
    let bad = [
        Footstep::new(Foot::Left, f64::NAN, 0.0, 0.0),
        Footstep::new(Foot::Left, 3.0, 0.0, 0.0),
        Footstep::new(Foot::Left, 0.6, -0.3, 0.0),
        Footstep::new(Foot::Right, 0.6, 0.1, 0.0),
    ];
    for s in bad {
        assert!(w.push_footstep(s).is_err());
    }
    assert_eq!(w.remaining_steps(), twin.remaining_steps());
    assert_eq!(w.planned_feet(), twin.planned_feet());
    for _ in 0..2000 {
        assert_eq!(w.tick(), twin.tick());
    }
}

#[test]
fn bad_walker_input_is_rejected() {
    let gait = GaitSettings::default();
    let nan_com = ComState { velocity: Vector2::new(f64::NAN, 0.0), ..at_rest() };
    assert!(matches!(
        PreviewWalker::new(gains(), &gait, nan_com, stance()),
        Err(PreviewError::NonFinite { .. })
    ));
    let overlapping = Feet::side_by_side(Vector2::zeros(), 0.0, 0.1);
    assert!(matches!(
        PreviewWalker::new(gains(), &gait, at_rest(), overlapping),
        Err(PreviewError::InitialFeetOverlap { .. })
    ));
    let mut nan_feet = stance();
    nan_feet.left.yaw = f64::NAN;
    assert!(matches!(
        PreviewWalker::new(gains(), &gait, at_rest(), nan_feet),
        Err(PreviewError::NonFinite { .. })
    ));
    let bad_gaits = [
        (GaitSettings { single_support: 0.0, ..gait }, "single_support"),
        (GaitSettings { double_support: -0.1, ..gait }, "double_support"),
        (GaitSettings { initial_double_support: f64::NAN, ..gait }, "initial_double_support"),
        (GaitSettings { final_double_support: 0.001, ..gait }, "final_double_support"),
        (GaitSettings { final_double_support: 61.0, ..gait }, "final_double_support"),
        (GaitSettings { step_height: -0.01, ..gait }, "step_height"),
        (GaitSettings { sole_length: 0.0, ..gait }, "sole_length"),
        (GaitSettings { sole_width: f64::INFINITY, ..gait }, "sole_width"),
        (GaitSettings { max_step_length: 0.0, ..gait }, "max_step_length"),
        (GaitSettings { max_relative_yaw: 4.0, ..gait }, "max_relative_yaw"),
        (GaitSettings { max_step_rise: -1.0, ..gait }, "max_step_rise"),
        (GaitSettings { min_sole_gap: f64::NAN, ..gait }, "min_sole_gap"),
        (GaitSettings { settle_position_tolerance: 0.0, ..gait }, "settle_position_tolerance"),
        (GaitSettings { settle_velocity_tolerance: -1.0, ..gait }, "settle_velocity_tolerance"),
    ];
    for (g, field) in bad_gaits {
        match PreviewWalker::new(gains(), &g, at_rest(), stance()) {
            Err(PreviewError::InvalidSetting { name, .. }) => assert_eq!(name, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    // A bad step in a batch plan is reported with its index.
    let mut plan = straight_plan(3, 0.2);
    plan[2].position.x = 5.0;
    assert!(matches!(
        generate_with_gains(&gains(), &gait, at_rest(), stance(), &plan),
        Err(PreviewError::InvalidFootstep { index: 2, .. })
    ));
}

#[test]
fn support_polygon_is_the_hull_of_the_soles_on_the_ground() {
    let left = FootPose::new(0.1, 0.1, 0.3);
    let right = FootPose::new(-0.05, -0.1, -0.2);
    let (l, w) = (0.23, 0.14);
    let ds = support_polygon(&left, &right, SupportPhase::DoubleSupport, l, w);
    assert!(ds.area() > 2.0 * l * w);
    for sole in [left.sole(l, w), right.sole(l, w)] {
        for v in sole.vertices() {
            assert!(ds.signed_distance(*v) > -1e-12);
        }
    }
    // Counter-clockwise, convex.
    let v = ds.vertices();
    for i in 0..v.len() {
        let (a, b, c) = (v[i], v[(i + 1) % v.len()], v[(i + 2) % v.len()]);
        assert!((b - a).perp(&(c - b)) > 0.0);
    }
    let ss =
        support_polygon(&left, &right, SupportPhase::SingleSupport { support: Foot::Right }, l, w);
    assert_eq!(ss, right.sole(l, w));
    assert!((ss.signed_distance(right.position.xy()) - w / 2.0).abs() < 1e-12);
    assert!(!ss.contains(left.position.xy(), 0.0));
    // Between the feet: inside in double support, outside either sole.
    let mid = (left.position.xy() + right.position.xy()) / 2.0;
    assert!(ds.contains(mid, 0.02) && !ss.contains(mid, 0.0));
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(20090911),
        ..ProptestConfig::default()
    })]

    /// Random valid walks (forward/backward, width, turning) stay balanced and settle.
    /// Measured over 24 walks: margin ≥ 0.0664 m, single-support error ≤ 0.0036 m.
    #[test]
    fn random_walks_stay_balanced(
        moves in prop::collection::vec((-0.1f64..0.25, 0.17f64..0.28, -0.3f64..0.3), 2..7)
    ) {
        let gait = GaitSettings::default();
        let mut heading: f64 = 0.0;
        let mut center = Vector2::zeros();
        let mut plan = Vec::new();
        let mut foot = Foot::Right;
        for (forward, width, turn) in moves {
            heading += turn / 2.0;
            center += Rotation2::new(heading) * Vector2::new(forward / 2.0, 0.0);
            let side = if foot == Foot::Left { 0.5 } else { -0.5 };
            let p = center + Rotation2::new(heading) * Vector2::new(0.0, side * width);
            plan.push(Footstep::new(foot, p.x, p.y, heading));
            foot = foot.other();
        }
        match generate_with_gains(&gains(), &gait, at_rest(), stance(), &plan) {
            Ok(p) => {
                prop_assert!(p.settled);
                let s = stats(&p, &gait);
                prop_assert!(s.min_margin > 0.055, "margin {}", s.min_margin);
                prop_assert!(s.max_error_single < 0.01, "error {}", s.max_error_single);
            }
            // Sharp turns with narrow stances can make soles collide: that must be the reason.
            Err(PreviewError::InvalidFootstep { fault, .. }) => {
                prop_assert!(matches!(fault, StepFault::SoleOverlap { .. } | StepFault::YawTooLarge { .. } | StepFault::TooLong { .. }), "{fault:?}");
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
    }

    /// Arbitrary pushes while walking never panic, and a rejected one changes nothing.
    #[test]
    fn arbitrary_pushes_never_corrupt_the_walker(
        pushes in prop::collection::vec((any::<bool>(), -1.0f64..1.0, -1.0f64..1.0, -4.0f64..4.0, 0usize..200), 1..8)
    ) {
        let gait = GaitSettings::default();
        let mut w = PreviewWalker::new(gains(), &gait, at_rest(), stance()).unwrap();
        for (left, x, y, yaw, ticks) in pushes {
            let foot = if left { Foot::Left } else { Foot::Right };
            let twin = w.clone();
            if w.push_footstep(Footstep::new(foot, x, y, yaw)).is_err() {
                let mut twin = twin;
                for _ in 0..5 {
                    prop_assert_eq!(w.tick(), twin.tick());
                }
            }
            for _ in 0..ticks {
                let s = w.tick();
                prop_assert!(s.com.position.iter().all(|v| v.is_finite()));
            }
        }
    }
}

/// `track` on the reference a walker followed reproduces the walker's CoM and ZMP exactly
/// (same law, start and arithmetic); and a bad reference is refused.
#[test]
fn track_reproduces_the_walker_on_its_own_reference() {
    use nalgebra::Vector2;
    use zmp_preview::{
        ComState, Feet, Foot, Footstep, GaitSettings, PreviewGains, PreviewSettings, generate,
        track,
    };
    let settings = PreviewSettings::default();
    let gains = PreviewGains::compute(&settings).unwrap();
    let feet = Feet::side_by_side(Vector2::zeros(), 0.0, 0.19);
    let steps = [
        Footstep::new(Foot::Right, 0.15, -0.095, 0.0),
        Footstep::new(Foot::Left, 0.30, 0.095, 0.0),
        Footstep::new(Foot::Right, 0.30, -0.095, 0.0),
    ];
    let com = ComState::at_rest(Vector2::new(0.01, 0.0));
    let pattern = generate(&settings, &GaitSettings::default(), com, feet, &steps).unwrap();
    let reference: Vec<Vector2<f64>> = pattern.samples.iter().map(|s| s.zmp_ref).collect();
    let tracked = track(&gains, com, &reference).unwrap();
    assert_eq!(tracked.len(), pattern.samples.len());
    for (t, s) in tracked.iter().zip(&pattern.samples) {
        assert_eq!(t.com, s.com, "at {} s", s.time);
        assert_eq!(t.zmp, s.zmp);
        assert_eq!(t.time, s.time);
    }
    assert!(track(&gains, com, &[]).is_err());
    assert!(track(&gains, com, &[Vector2::new(f64::NAN, 0.0)]).is_err());
}
