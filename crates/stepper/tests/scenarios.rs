//! Whole sequences in a kinematic world: turning 360° on the spot, walking 1.5 m forward,
//! determinism; every plan is walked by `zmp_preview`.

mod common;

use std::f64::consts::PI;

use common::{World, walk_with_preview};
use nalgebra::Vector2;
use stepper::plan::body_heading;
use stepper::{Foot, Phase, PlanKind, StepperEvent, StepperParams};

fn plan_kinds(world: &World) -> Vec<PlanKind> {
    world
        .outputs
        .iter()
        .flat_map(|o| o.events.iter())
        .filter_map(|e| match e {
            StepperEvent::PlanEmitted { kind, .. } => Some(*kind),
            _ => None,
        })
        .collect()
}

/// Turns the user's yaw to `turn` (rad) at 30°/s and runs until the stepper is idle again.
fn turn_on_spot(turn: f64) -> World {
    let mut world = World::new(StepperParams::default());
    let limit = (120.0 / common::DT) as usize;
    for _ in 0..limit {
        world.step(Vector2::zeros(), turn);
        let settled = (world.head_yaw - turn).abs() < 1e-9;
        if settled && world.idle() && world.time() > 2.0 {
            break;
        }
    }
    assert!(world.idle(), "turn did not finish");
    world
}

#[test]
fn turning_360_degrees_takes_10_steps() {
    for turn in [2.0 * PI, -2.0 * PI] {
        let world = turn_on_spot(turn);
        let steps = &world.executed;
        // The pass mark is HRP-2's 11 steps; the stepper takes 9 turning steps of 40° and one
        // closing step.
        assert_eq!(steps.len(), 10, "{turn}: {} steps", steps.len());
        assert!(plan_kinds(&world).iter().all(|k| *k == PlanKind::Rotation));
        let first = if turn > 0.0 { Foot::Left } else { Foot::Right };
        assert_eq!(steps[0].foot, first, "turning-side foot first");
        for (i, s) in steps.iter().enumerate() {
            let expected = if i % 2 == 0 { first } else { first.other() };
            assert_eq!(s.foot, expected, "feet alternate");
        }
        // Each of the first nine steps turns its foot 40° beyond the other; the last closes.
        for (i, step) in steps.iter().take(9).enumerate() {
            let yaw = turn.signum() * 40f64.to_radians() * (i + 1) as f64;
            assert!((step.yaw - yaw).abs() < 1e-9, "step {i}: {}", step.yaw);
        }
        let feet = world.feet;
        assert!((feet.left.yaw - turn).abs() < 1e-9 && (feet.right.yaw - turn).abs() < 1e-9);
        assert!((body_heading(&feet) - turn).abs() < 10f64.to_radians());
        // On the spot: the support centre ends 2.5 cm (half of 0.24 − 0.19) from the start.
        let moved = (feet.center() - world.start.center()).norm();
        assert!((moved - 0.025).abs() < 1e-9, "moved {moved}");
        let apart = (feet.left.position - feet.right.position).norm();
        assert!((apart - 0.24).abs() < 1e-12);
        // The preview walker accepts the whole sequence as one plan.
        walk_with_preview(&world.start, steps);
    }
}

#[test]
fn walking_forward_1_5_m() {
    let mut world = World::new(StepperParams::default());
    let speed = Vector2::new(0.1, 0.0);
    let limit = (200.0 / common::DT) as usize;
    for _ in 0..limit {
        world.step(speed, 0.0);
        if world.feet.center().x >= 1.5 && world.idle() {
            break;
        }
    }
    let feet = world.feet;
    assert!(feet.center().x >= 1.5, "reached {}", feet.center().x);
    let steps = &world.executed;
    assert!(plan_kinds(&world).iter().all(|k| *k == PlanKind::Translation));
    // First the right foot (level feet, no step yet), then the foot behind: alternating.
    assert_eq!(steps[0].foot, Foot::Right);
    for pair in steps.windows(2) {
        assert_ne!(pair[0].foot, pair[1].foot);
    }
    // Stride: αx + βx·Δx_head past the support foot, with Δx_head just above the safe radius.
    let mut prev = world.start;
    for s in steps {
        let support = prev.get(s.foot.other());
        let dx = s.position.x - support.position.x;
        assert!(dx > 0.15 + 0.05 * 0.07 - 1e-12 && dx < 0.15 + 0.05 * 0.08, "dx {dx}");
        let dy = s.position.y - support.position.y;
        let side = if s.foot == Foot::Left { 1.0 } else { -1.0 };
        assert!((dy - side * 0.2).abs() < 1e-3, "dy {dy}");
        assert_eq!(s.yaw, 0.0);
        prev = common::apply(&prev, std::slice::from_ref(s));
    }
    // 0.077 m for the first step, ≈ 0.154 m for each further one: 11 steps reach 1.5 m.
    assert_eq!(steps.len(), 11);
    walk_with_preview(&world.start, steps);
}

#[test]
fn walk_then_turn_around() {
    // Forward 0.6 m, then the head turns 180°: translation steps, then a rotation.
    let mut world = World::new(StepperParams::default());
    let limit = (200.0 / common::DT) as usize;
    let mut turning = false;
    for _ in 0..limit {
        if world.feet.center().x >= 0.6 && world.idle() {
            turning = true;
        }
        let (v, yaw) = if turning { (Vector2::zeros(), PI) } else { (Vector2::new(0.1, 0.0), 0.0) };
        world.step(v, yaw);
        if turning && world.idle() && (world.head_yaw - PI).abs() < 1e-9 && world.time() > 1.0 {
            break;
        }
    }
    let heading = body_heading(&world.feet);
    assert!((heading - PI).abs() < 10f64.to_radians(), "heading {heading}");
    let kinds = plan_kinds(&world);
    let first_rotation = kinds.iter().position(|k| *k == PlanKind::Rotation).unwrap();
    assert!(kinds[..first_rotation].iter().all(|k| *k == PlanKind::Translation));
    assert!(kinds[first_rotation..].iter().all(|k| *k == PlanKind::Rotation));
    walk_with_preview(&world.start, &world.executed);
}

/// A scripted run: forward, sideways, backwards, turning, all phases.
fn scripted_run() -> World {
    let mut world = World::new(StepperParams::default());
    for k in 0..(90.0 / common::DT) as usize {
        let t = k as f64 * common::DT;
        let (v, yaw) = match t {
            t if t < 15.0 => (Vector2::new(0.1, 0.02), 0.2),
            t if t < 30.0 => (Vector2::new(0.0, 0.1), 0.0),
            t if t < 45.0 => (Vector2::new(-0.08, 0.0), -0.1),
            _ => (Vector2::zeros(), 1.5),
        };
        world.step(v, yaw);
    }
    world
}

#[test]
fn same_inputs_give_bit_identical_outputs() {
    let (a, b) = (scripted_run(), scripted_run());
    assert!(a.executed.len() >= 6, "only {} steps", a.executed.len());
    assert_eq!(a.outputs.len(), b.outputs.len());
    for (x, y) in a.outputs.iter().zip(&b.outputs) {
        // Debug prints every f64 exactly (shortest round-trip form).
        assert_eq!(format!("{x:?}"), format!("{y:?}"));
    }
    let phases: Vec<Phase> = a.outputs.iter().map(|o| o.phase).collect();
    for p in [Phase::Steering, Phase::Stopping, Phase::Straightening, Phase::Stepping] {
        assert!(phases.contains(&p), "{p:?} never reached");
    }
    walk_with_preview(&a.start, &a.executed);
}

/// Turns the user's yaw to `turn` with the head `range` from the waist at most and turning at
/// `rate` (rad, rad/s); returns the world once idle.
fn turn_with(turn: f64, range: f64, rate: f64) -> World {
    let mut world = World::new(StepperParams::default());
    world.head_range = range;
    world.yaw_rate = rate;
    for _ in 0..(300.0 / common::DT) as usize {
        world.step(Vector2::zeros(), turn);
        if (world.head_yaw - turn).abs() < 1e-9 && world.idle() && world.time() > 2.0 {
            break;
        }
    }
    assert!(world.idle());
    world
}

#[test]
fn full_turn_step_count_does_not_depend_on_head_speed_or_range() {
    // The head leads the waist by at most 45° (hrp2c's head yaw alone) to 90° (with the chest),
    // turning at 10 to 60°/s.
    for range in [45.0f64, 60.0, 90.0] {
        for rate in [10.0f64, 20.0, 60.0] {
            let world = turn_with(2.0 * PI, range.to_radians(), rate.to_radians());
            let n = world.executed.len();
            assert_eq!(n, 10, "range {range}° rate {rate}°/s: {n} steps");
            walk_with_preview(&world.start, &world.executed);
        }
    }
}

#[test]
fn partial_turns_end_facing_the_head_with_parallel_feet() {
    for degrees in [50.0f64, 90.0, 135.0, 180.0, -100.0, 270.0] {
        let turn = degrees.to_radians();
        let world = turn_with(turn, 90f64.to_radians(), 30f64.to_radians());
        let feet = world.feet;
        assert!((feet.left.yaw - feet.right.yaw).abs() < 1e-12, "{degrees}: not parallel");
        let error = (body_heading(&feet) - turn).abs();
        assert!(error <= 10f64.to_radians() + 1e-9, "{degrees}: {:.1}° off", error.to_degrees());
        // At most one step per 40° plus the closing step.
        let bound = (degrees.abs() / 40.0).ceil() as usize + 1;
        assert!(world.executed.len() <= bound, "{degrees}: {} steps", world.executed.len());
        walk_with_preview(&world.start, &world.executed);
    }
}
