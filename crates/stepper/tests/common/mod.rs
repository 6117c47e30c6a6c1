//! Shared test helpers: inputs, a kinematic world that walks the stepper's plans, and the
//! preview walker's validation of a plan.
#![allow(dead_code)]

use std::sync::OnceLock;

use nalgebra::{Rotation2, Vector2};
use stepper::plan::body_heading;
use stepper::{Stepper, StepperInput, StepperOutput, StepperParams};
use zmp_preview::{
    ComState, Feet, FootPose, Footstep, GaitSettings, Pattern, PreviewGains, PreviewSettings,
    generate_with_gains, wrap_angle,
};

/// Control period (s).
pub const DT: f64 = 0.005;
/// hrp2c's half-sitting stance width (m).
pub const HALF_SITTING: f64 = 0.19;

/// hrp2c's half-sitting stance at the origin, facing +x.
pub fn stance() -> Feet {
    Feet::side_by_side(Vector2::zeros(), 0.0, HALF_SITTING)
}

/// An input at rest: head over the support centre, looking along the feet.
pub fn input(time: f64, feet: Feet) -> StepperInput {
    StepperInput {
        time,
        head_ground: feet.center(),
        head_yaw: body_heading(&feet),
        waist_yaw: body_heading(&feet),
        waist_tilt: 0.0,
        head_motion: Vector2::zeros(),
        feet,
        walking_done: true,
        head_stopped: true,
    }
}

/// The feet after `steps`, taken one after the other from `feet`.
pub fn apply(feet: &Feet, steps: &[Footstep]) -> Feet {
    let mut f = *feet;
    for s in steps {
        let pose = f.get_mut(s.foot);
        *pose = FootPose { position: s.position, yaw: pose.yaw + wrap_angle(s.yaw - pose.yaw) };
    }
    f
}

fn gains() -> &'static PreviewGains {
    static GAINS: OnceLock<PreviewGains> = OnceLock::new();
    GAINS.get_or_init(|| PreviewGains::compute(&PreviewSettings::default()).unwrap())
}

/// The preview walker's verdict on `steps` from `feet` with the default gait: every footstep
/// passes its validation and the CoM settles. Panics with the walker's error otherwise.
pub fn walk_with_preview(feet: &Feet, steps: &[Footstep]) -> Pattern {
    let com = ComState::at_rest(feet.center());
    let pattern = generate_with_gains(gains(), &GaitSettings::default(), com, *feet, steps)
        .unwrap_or_else(|e| panic!("preview walker rejected the plan: {e}"));
    assert!(pattern.settled, "CoM did not settle");
    pattern
}

/// Duration of a plan of `n` steps in the preview walker, default gait, from rest (s).
pub fn plan_duration(n: usize) -> f64 {
    let g = GaitSettings::default();
    g.initial_double_support
        + n as f64 * g.single_support
        + (n.saturating_sub(1)) as f64 * g.double_support
        + g.final_double_support
}

/// A kinematic world around the stepper: the head translates with the user's velocity unless
/// the stepper locks it (and stops at once, reporting `head_stopped`), turns towards the
/// user's yaw at a bounded rate and at most `head_range` from the waist; the waist faces the
/// body heading; a plan takes [`plan_duration`] and then the feet are where it put them.
pub struct World {
    /// The stepper under test.
    pub stepper: Stepper,
    /// Current feet.
    pub feet: Feet,
    /// Feet at the start.
    pub start: Feet,
    /// Time of the next tick (s).
    pub tick: u64,
    /// Head ground projection (m).
    pub head: Vector2<f64>,
    /// Head yaw (rad).
    pub head_yaw: f64,
    /// Largest head yaw relative to the waist (rad): chest and head yaw joints together.
    pub head_range: f64,
    /// Largest head yaw rate (rad/s).
    pub yaw_rate: f64,
    /// Start and end time of the plan being walked, its steps, and the body heading before.
    walking: Option<(f64, f64, Vec<Footstep>, f64)>,
    /// Every step emitted, in order.
    pub executed: Vec<Footstep>,
    /// Every output, in order.
    pub outputs: Vec<StepperOutput>,
    locked: bool,
}

impl World {
    /// A world with `params`, the half-sitting stance at the origin and the head over it.
    pub fn new(params: StepperParams) -> Self {
        let feet = stance();
        Self {
            stepper: Stepper::new(params).unwrap(),
            feet,
            start: feet,
            tick: 0,
            head: feet.center(),
            head_yaw: 0.0,
            head_range: 90f64.to_radians(),
            yaw_rate: 30f64.to_radians(),
            walking: None,
            executed: Vec::new(),
            outputs: Vec::new(),
            locked: false,
        }
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.tick as f64 * DT
    }

    /// One tick with the user's ground velocity (m/s, world) and yaw target (rad, world).
    pub fn step(&mut self, velocity: Vector2<f64>, yaw_target: f64) -> &StepperOutput {
        let t = self.time();
        if let Some((_, end, steps, _)) = &self.walking
            && t + 1e-9 >= *end
        {
            self.feet = apply(&self.feet, steps);
            self.walking = None;
        }
        // The waist turns with the feet during a plan, linearly from the heading before to
        // the heading after (as the whole-body IK would, roughly).
        let waist = match &self.walking {
            Some((start, end, steps, before)) => {
                let after = body_heading(&apply(&self.feet, steps));
                before + (after - before) * ((t - start) / (end - start))
            }
            None => body_heading(&self.feet),
        };
        let moving = !self.locked && velocity.norm() > 0.0;
        if moving {
            self.head += velocity * DT;
        }
        let wanted = (yaw_target - self.head_yaw).clamp(-self.yaw_rate * DT, self.yaw_rate * DT);
        let relative =
            wrap_angle(self.head_yaw + wanted - waist).clamp(-self.head_range, self.head_range);
        self.head_yaw = waist + relative;
        let input = StepperInput {
            time: t,
            head_ground: self.head,
            head_yaw: self.head_yaw,
            waist_yaw: waist,
            waist_tilt: 0.0,
            head_motion: if self.locked { Vector2::zeros() } else { velocity },
            feet: self.feet,
            walking_done: self.walking.is_none(),
            head_stopped: !moving,
        };
        let out = self.stepper.update(&input).unwrap();
        self.locked = out.lock_position_input;
        if let Some(plan) = &out.plan {
            assert!(self.walking.is_none(), "plan emitted while walking");
            self.executed.extend_from_slice(plan);
            let before = body_heading(&self.feet);
            self.walking = Some((t, t + plan_duration(plan.len()), plan.clone(), before));
        }
        self.tick += 1;
        self.outputs.push(out);
        self.outputs.last().unwrap()
    }

    /// True when nothing is being walked and the stepper steers.
    pub fn idle(&self) -> bool {
        self.walking.is_none() && self.stepper.phase() == stepper::Phase::Steering
    }
}

/// `v` rotated by `yaw`.
pub fn rot(yaw: f64, v: Vector2<f64>) -> Vector2<f64> {
    Rotation2::new(yaw) * v
}
