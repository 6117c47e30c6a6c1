//! The phase machine: one [`Stepper::update`] a control tick.

use nalgebra::Vector2;
use zmp_preview::{Feet, Foot, Footstep, wrap_angle};

use crate::check::Strictness;
use crate::error::{Rejection, StepperError};
use crate::params::StepperParams;
use crate::plan::{
    body_heading, fit_step, recovery_plan, recovery_stance, rotation_step, translation_step,
};

/// Durations are compared with this slack (s), so that a 0.25 s wait at 5 ms ticks ends on
/// the 50th tick despite rounding.
const TIME_EPS: f64 = 1e-9;

/// Feet whose yaws differ by at most this are parallel (rad, 1°): a rotation ends without a
/// further step below it, whatever small errors the measured feet carry.
pub const PARALLEL_TOLERANCE: f64 = 0.017_453_292_519_943_295;

/// What the stepper is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// The user steers; the triggers are watched.
    Steering,
    /// A trigger fired: the head is being stopped through the filter.
    Stopping,
    /// Chest and waist return to vertical and aligned.
    Straightening,
    /// A translation or rotation plan is being walked.
    Stepping,
    /// The user is overruled: the robot steps back to half-sitting facing the head.
    Recovering,
}

impl Phase {
    /// Every phase, in the order of their codes ([`Phase::code`]).
    pub const ALL: [Phase; 5] = [
        Phase::Steering,
        Phase::Stopping,
        Phase::Straightening,
        Phase::Stepping,
        Phase::Recovering,
    ];

    /// The phase's name in logs, reports and Python: `steering`, `stopping`, `straightening`,
    /// `stepping`, `recovering`.
    pub const fn name(self) -> &'static str {
        match self {
            Phase::Steering => "steering",
            Phase::Stopping => "stopping",
            Phase::Straightening => "straightening",
            Phase::Stepping => "stepping",
            Phase::Recovering => "recovering",
        }
    }

    /// The phase called `name` ([`Phase::name`]).
    pub fn from_name(name: &str) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The phase's wire code: its index in [`Phase::ALL`] (0 steering … 4 recovering).
    pub const fn code(self) -> u32 {
        match self {
            Phase::Steering => 0,
            Phase::Stopping => 1,
            Phase::Straightening => 2,
            Phase::Stepping => 3,
            Phase::Recovering => 4,
        }
    }
}

/// One tick's input. World frame, SI units, angles in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepperInput {
    /// Time (s), non-decreasing from call to call.
    pub time: f64,
    /// Head position projected on the ground (m).
    pub head_ground: Vector2<f64>,
    /// Head yaw (rad).
    pub head_yaw: f64,
    /// Waist yaw (rad).
    pub waist_yaw: f64,
    /// Lean of the waist: the angle of its z axis from the vertical (rad, ≥ 0).
    pub waist_tilt: f64,
    /// Direction of the user's translational command or of the head's velocity on the ground
    /// (any length; zero when the head is not driven). The safe circle triggers only while
    /// the head moves outwards, so a head left outside the circle by a step (behind the new
    /// support centre) does not trigger until it leaves the circle again.
    pub head_motion: Vector2<f64>,
    /// Current sole poses.
    pub feet: Feet,
    /// The preview walker has finished the last plan (and the CoM settled).
    pub walking_done: bool,
    /// The filter reports that the head has stopped.
    pub head_stopped: bool,
}

/// What fired a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Trigger {
    /// The head's ground projection reached the safe circle.
    SafeCircle {
        /// Distance of the head projection from the support centre (m), ≥ `safe_radius`.
        distance: f64,
        /// Unit direction of `head_motion` at the trigger (world).
        direction: Vector2<f64>,
    },
    /// The waist leaned more than `lean_limit` while the head was driven.
    Lean {
        /// Waist lean from the vertical (rad), > `lean_limit`.
        tilt: f64,
        /// Unit direction of `head_motion` at the trigger (world).
        direction: Vector2<f64>,
    },
    /// The head yaw relative to the waist exceeded `yaw_limit`.
    Yaw {
        /// Head yaw minus waist yaw, wrapped (rad).
        relative_yaw: f64,
    },
    /// A step failed (the controller found a landing off its target, a support foot sliding
    /// or its planned ZMP outside the support polygon) and asked for a recovery
    /// ([`Stepper::request_recovery`]): the head is stopped and a recovery plan walked.
    Failure,
}

/// The kind of an emitted plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanKind {
    /// One step in the direction of the head's motion.
    Translation,
    /// One step of a turn on the spot.
    Rotation,
    /// Steps back to the half-sitting stance facing the head.
    Recovery,
}

/// Something that happened during a tick, for the logs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepperEvent {
    /// A trigger fired; the head is being stopped.
    Triggered(Trigger),
    /// The head stop is over; `timed_out` when `stop_timeout` passed without `head_stopped`.
    HeadStopped {
        /// True when the filter never reported the stop.
        timed_out: bool,
    },
    /// Chest and waist are straight.
    Straightened,
    /// A candidate step was rejected.
    StepRejected {
        /// The foot.
        foot: Foot,
        /// Its scale (1 = the wanted step).
        scale: f64,
        /// Why.
        reason: Rejection,
    },
    /// A plan was emitted in [`StepperOutput::plan`].
    PlanEmitted {
        /// Its kind.
        kind: PlanKind,
        /// Number of steps.
        steps: usize,
        /// Scale of the (first) step, 1 for the wanted step.
        scale: f64,
    },
    /// No safe step exists in the wanted direction: recovery follows.
    NoSafeStep,
    /// Not even a recovery plan could be made; the robot stands still and the stepper is back
    /// to steering.
    RecoveryImpossible {
        /// The last rejection.
        reason: Rejection,
    },
    /// The walker finished the plan.
    PlanCompleted {
        /// Its kind.
        kind: PlanKind,
    },
}

/// One tick's output.
#[derive(Debug, Clone, PartialEq)]
pub struct StepperOutput {
    /// The phase after this tick.
    pub phase: Phase,
    /// The user's position input is locked out (every phase but `Steering`); head yaw and
    /// pitch still follow the user.
    pub lock_position_input: bool,
    /// Ask the filter to bring the head to a stop (a zero-velocity target): during `Stopping`.
    pub stop_head: bool,
    /// Progress (0..1, minimum-jerk in time) of bringing chest and waist back to vertical and
    /// aligned: 0 while steering and stopping, rising over `straighten_time`, 1 while stepping
    /// and recovering.
    pub straighten: f64,
    /// While recovering, the yaw (rad, world) chest and waist must turn to: where the head
    /// looks. `None` otherwise.
    pub face_yaw: Option<f64>,
    /// A new plan for the preview walker, emitted on one tick only.
    pub plan: Option<Vec<Footstep>>,
    /// Centre of the safe circle (m, world): the midpoint of the two sole centres of the
    /// input feet; while stepping or recovering, of the feet after the plan.
    pub support_centre: Vector2<f64>,
    /// What happened this tick (empty on most ticks; no allocation then).
    pub events: Vec<StepperEvent>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Translation,
    Rotation,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Steering,
    Stopping {
        since: f64,
        trigger: Trigger,
    },
    Straightening {
        since: f64,
        trigger: Trigger,
    },
    /// `walked_at`: when the walker finished a rotation step, while the next one waits.
    Stepping {
        mode: Mode,
        busy_seen: bool,
        after: Feet,
        walked_at: Option<f64>,
    },
    Recovering {
        busy_seen: bool,
        after: Feet,
        face_yaw: f64,
    },
}

/// The stepper: decides when and where to step from the head alone (Sreenivasa et al. 2009,
/// Sec. V). See the crate docs for the rules. Deterministic: the output depends only on the
/// parameters and the sequence of inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Stepper {
    params: StepperParams,
    state: State,
    last_time: Option<f64>,
    last_step: Option<Foot>,
    /// Head yaw of the previous tick and the yaw rate measured then (rad, rad/s).
    last_head_yaw: Option<f64>,
    head_yaw_rate: f64,
    /// A recovery asked for by [`Stepper::request_recovery`], not yet started.
    recovery_requested: bool,
}

impl Stepper {
    /// A stepper in `Steering`, after validating `params`.
    pub fn new(params: StepperParams) -> Result<Self, StepperError> {
        params.validate()?;
        Ok(Self {
            params,
            state: State::Steering,
            last_time: None,
            last_step: None,
            last_head_yaw: None,
            head_yaw_rate: 0.0,
            recovery_requested: false,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &StepperParams {
        &self.params
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        match self.state {
            State::Steering => Phase::Steering,
            State::Stopping { .. } => Phase::Stopping,
            State::Straightening { .. } => Phase::Straightening,
            State::Stepping { .. } => Phase::Stepping,
            State::Recovering { .. } => Phase::Recovering,
        }
    }

    /// The foot of the last step emitted, if any.
    pub fn last_step(&self) -> Option<Foot> {
        self.last_step
    }

    /// Back to `Steering`, forgetting the time and the last step (e.g. after the controller
    /// restarted the walker).
    pub fn reset(&mut self) {
        self.state = State::Steering;
        self.last_time = None;
        self.last_step = None;
        self.last_head_yaw = None;
        self.head_yaw_rate = 0.0;
        self.recovery_requested = false;
    }

    /// Asks for a recovery to the half-sitting stance after a failed step ([`Trigger::Failure`]).
    /// Taken at the next [`update`](Stepper::update): at once while steering (the head is
    /// stopped, chest and waist straightened, then the recovery plan is walked), in place of
    /// the pending trigger while stopping or straightening, and after the plan being walked
    /// otherwise (a step under way is finished, not cut). Ignored while recovering: a
    /// recovery that fails is not recovered again.
    pub fn request_recovery(&mut self) {
        self.recovery_requested = self.phase() != Phase::Recovering;
    }

    /// Whether a recovery asked for by [`request_recovery`](Stepper::request_recovery) has
    /// not started yet.
    pub fn recovery_requested(&self) -> bool {
        self.recovery_requested
    }

    /// One control tick. Errors (non-finite input, time going back) leave the stepper
    /// unchanged.
    ///
    /// A plan completes on the first tick, after the one that emitted it, where
    /// `walking_done` is true having been false at least once since the emission (so a
    /// `walking_done` left over from the previous plan is not taken for the new one).
    pub fn update(&mut self, input: &StepperInput) -> Result<StepperOutput, StepperError> {
        validate(input, self.last_time)?;
        if let (Some(t0), Some(yaw0)) = (self.last_time, self.last_head_yaw)
            && input.time > t0
        {
            self.head_yaw_rate = wrap_angle(input.head_yaw - yaw0) / (input.time - t0);
        }
        self.last_time = Some(input.time);
        self.last_head_yaw = Some(input.head_yaw);
        let mut events = Vec::new();
        let mut plan = None;
        let t = input.time;
        let p = &self.params;
        match self.state {
            State::Steering => {
                let fired = if self.recovery_requested {
                    self.recovery_requested = false;
                    Some(Trigger::Failure)
                } else {
                    trigger(p, input)
                };
                if let Some(trigger) = fired {
                    events.push(StepperEvent::Triggered(trigger));
                    self.state = State::Stopping { since: t, trigger };
                }
            }
            State::Stopping { since, trigger } => {
                let trigger = take_request(&mut self.recovery_requested, trigger);
                self.state = State::Stopping { since, trigger };
                let elapsed = t - since;
                let stopped = input.head_stopped && elapsed + TIME_EPS >= p.stop_time;
                let timed_out = !stopped && elapsed + TIME_EPS >= p.stop_timeout;
                if stopped || timed_out {
                    events.push(StepperEvent::HeadStopped { timed_out });
                    self.state = State::Straightening { since: t, trigger };
                }
            }
            State::Straightening { since, trigger } => {
                let trigger = take_request(&mut self.recovery_requested, trigger);
                self.state = State::Straightening { since, trigger };
                if t - since + TIME_EPS >= p.straighten_time {
                    events.push(StepperEvent::Straightened);
                    let first = match trigger {
                        Trigger::Failure => None,
                        Trigger::SafeCircle { direction, .. } | Trigger::Lean { direction, .. } => {
                            self.first_translation(input, direction, &mut events)
                        }
                        Trigger::Yaw { relative_yaw } => {
                            let foot = if relative_yaw > 0.0 { Foot::Left } else { Foot::Right };
                            let wanted = rotation_step(p, &input.feet, foot, input.head_yaw);
                            fit(p, &input.feet, &wanted, &mut events)
                                .map(|(step, scale)| (Mode::Rotation, step, scale))
                        }
                    };
                    plan = Some(match first {
                        Some((mode, step, scale)) => {
                            self.start_steps(mode, &input.feet, step, scale, &mut events)
                        }
                        None => {
                            let no_safe_step = trigger != Trigger::Failure;
                            self.start_recovery(input, no_safe_step, &mut events)
                        }
                    });
                }
            }
            State::Stepping { mode, busy_seen, after, walked_at } => {
                if walked_at.is_some() && self.recovery_requested {
                    // Between two rotation steps: the turn ends here.
                    self.fail_over(t, &mut events);
                } else if walked_at.is_some() {
                    plan = self.continue_rotation(input, &mut events);
                } else if !input.walking_done {
                    self.state = State::Stepping { mode, busy_seen: true, after, walked_at };
                } else if busy_seen {
                    match mode {
                        Mode::Translation => {
                            events
                                .push(StepperEvent::PlanCompleted { kind: PlanKind::Translation });
                            self.state = State::Steering;
                            if self.recovery_requested {
                                self.fail_over(t, &mut events);
                            }
                        }
                        Mode::Rotation if self.recovery_requested => {
                            events.push(StepperEvent::PlanCompleted { kind: PlanKind::Rotation });
                            self.fail_over(t, &mut events);
                        }
                        Mode::Rotation => {
                            events.push(StepperEvent::PlanCompleted { kind: PlanKind::Rotation });
                            self.state =
                                State::Stepping { mode, busy_seen, after, walked_at: Some(t) };
                            plan = self.continue_rotation(input, &mut events);
                        }
                    }
                }
            }
            State::Recovering { busy_seen, after, face_yaw } => {
                self.recovery_requested = false;
                if !input.walking_done {
                    self.state = State::Recovering { busy_seen: true, after, face_yaw };
                } else if busy_seen {
                    events.push(StepperEvent::PlanCompleted { kind: PlanKind::Recovery });
                    self.state = State::Steering;
                }
            }
        }
        let plan = plan.filter(|steps: &Vec<Footstep>| !steps.is_empty());
        Ok(self.output(input, plan, events))
    }

    fn first_translation(
        &self,
        input: &StepperInput,
        direction: Vector2<f64>,
        events: &mut Vec<StepperEvent>,
    ) -> Option<(Mode, Footstep, f64)> {
        let p = &self.params;
        let offset = input.head_ground - input.feet.center();
        let wanted =
            translation_step(p, &input.feet, direction, offset, input.head_yaw, self.last_step)?;
        fit(p, &input.feet, &wanted, events).map(|(step, scale)| (Mode::Translation, step, scale))
    }

    /// Enters `Stepping` with a one-step plan.
    fn start_steps(
        &mut self,
        mode: Mode,
        feet: &Feet,
        step: Footstep,
        scale: f64,
        events: &mut Vec<StepperEvent>,
    ) -> Vec<Footstep> {
        let mut after = *feet;
        let pose = after.get_mut(step.foot);
        pose.position = step.position;
        pose.yaw = step.yaw;
        let kind = match mode {
            Mode::Translation => PlanKind::Translation,
            Mode::Rotation => PlanKind::Rotation,
        };
        events.push(StepperEvent::PlanEmitted { kind, steps: 1, scale });
        self.last_step = Some(step.foot);
        self.state = State::Stepping { mode, busy_seen: false, after, walked_at: None };
        vec![step]
    }

    /// After a plan, the recovery asked for: stop the head, straighten, then recover.
    fn fail_over(&mut self, t: f64, events: &mut Vec<StepperEvent>) {
        self.recovery_requested = false;
        events.push(StepperEvent::Triggered(Trigger::Failure));
        self.state = State::Stopping { since: t, trigger: Trigger::Failure };
    }

    /// Enters `Recovering` with a recovery plan, or falls back to `Steering` when none exists.
    /// `no_safe_step`: the reason is that no step passed its checks (reported as
    /// [`StepperEvent::NoSafeStep`]), not a failure.
    fn start_recovery(
        &mut self,
        input: &StepperInput,
        no_safe_step: bool,
        events: &mut Vec<StepperEvent>,
    ) -> Vec<Footstep> {
        let p = &self.params;
        if no_safe_step {
            events.push(StepperEvent::NoSafeStep);
        }
        match recovery_plan(p, &input.feet, input.head_ground, input.head_yaw) {
            Ok(steps) => {
                let after = recovery_stance(p, &input.feet, input.head_ground, input.head_yaw);
                events.push(StepperEvent::PlanEmitted {
                    kind: PlanKind::Recovery,
                    steps: steps.len(),
                    scale: 1.0,
                });
                if let Some(last) = steps.last() {
                    self.last_step = Some(last.foot);
                    self.state =
                        State::Recovering { busy_seen: false, after, face_yaw: after.left.yaw };
                } else {
                    // Already in the recovery stance: nothing to walk.
                    self.state = State::Steering;
                }
                steps
            }
            Err(reason) => {
                events.push(StepperEvent::RecoveryImpossible { reason });
                self.state = State::Steering;
                Vec::new()
            }
        }
    }

    /// Between two rotation steps (the walker is done): plans the next step, the final
    /// parallel one, or ends the turn (back to `Steering`); waits while a full step is not
    /// wanted yet and the head is still turning (crate docs, "rotation").
    fn continue_rotation(
        &mut self,
        input: &StepperInput,
        events: &mut Vec<StepperEvent>,
    ) -> Option<Vec<Footstep>> {
        let p = &self.params;
        let State::Stepping { walked_at: Some(walked_at), .. } = self.state else {
            return None;
        };
        let Some(landed) = self.last_step else {
            self.state = State::Steering;
            return None;
        };
        let next = landed.other();
        let feet = &input.feet;
        let landed_yaw = feet.get(landed).yaw;
        let lead = wrap_angle(input.head_yaw - landed_yaw);
        let beyond = wrap_angle(input.head_yaw - body_heading(feet));
        let settled = self.head_yaw_rate.abs() <= p.turn_rate_settled;
        // Still turning and still past the trigger relative to the body: a full step, even if
        // the head (held back by its joint range) leads the landed foot by less.
        let push_on = !settled && beyond.abs() > p.yaw_limit;
        let full_step = push_on || lead.abs() + 1e-12 >= p.max_step_yaw;
        let waited = input.time - walked_at + TIME_EPS >= p.turn_wait;
        if !(full_step || settled || waited) {
            return None;
        }
        let target_yaw = if push_on {
            landed_yaw + beyond.signum() * p.max_step_yaw
        } else if lead.abs() <= p.rotation_done_yaw {
            if wrap_angle(feet.get(next).yaw - landed_yaw).abs() <= PARALLEL_TOLERANCE {
                self.state = State::Steering;
                return None;
            }
            landed_yaw
        } else {
            input.head_yaw
        };
        let wanted = rotation_step(p, feet, next, target_yaw);
        Some(match fit(p, feet, &wanted, events) {
            Some((step, scale)) => self.start_steps(Mode::Rotation, feet, step, scale, events),
            None => self.start_recovery(input, true, events),
        })
    }

    fn output(
        &self,
        input: &StepperInput,
        plan: Option<Vec<Footstep>>,
        events: Vec<StepperEvent>,
    ) -> StepperOutput {
        let phase = self.phase();
        let (straighten, face_yaw, support_centre) = match self.state {
            State::Steering | State::Stopping { .. } => (0.0, None, input.feet.center()),
            State::Straightening { since, .. } => {
                let tau = ((input.time - since) / self.params.straighten_time).clamp(0.0, 1.0);
                (min_jerk(tau), None, input.feet.center())
            }
            State::Stepping { after, .. } => (1.0, None, after.center()),
            State::Recovering { after, face_yaw, .. } => (1.0, Some(face_yaw), after.center()),
        };
        StepperOutput {
            phase,
            lock_position_input: phase != Phase::Steering,
            stop_head: phase == Phase::Stopping,
            straighten,
            face_yaw,
            plan,
            support_centre,
            events,
        }
    }
}

/// A pending trigger, replaced by [`Trigger::Failure`] when a recovery was asked for.
fn take_request(requested: &mut bool, trigger: Trigger) -> Trigger {
    if std::mem::take(requested) { Trigger::Failure } else { trigger }
}

/// Fits a wanted step, logging the rejected scales.
fn fit(
    params: &StepperParams,
    feet: &Feet,
    wanted: &Footstep,
    events: &mut Vec<StepperEvent>,
) -> Option<(Footstep, f64)> {
    let fit = fit_step(params, feet, wanted, Strictness::Safe);
    events.extend(fit.rejected.iter().map(|&(scale, reason)| StepperEvent::StepRejected {
        foot: wanted.foot,
        scale,
        reason,
    }));
    fit.accepted
}

/// The trigger of this tick in `Steering`, if any: the safe circle first (distance ≥
/// `safe_radius` while the head moves outwards, `head_motion · offset > 0`), then the lean
/// (waist tilt > `lean_limit` while the head is driven), then the yaw (|head yaw − waist
/// yaw| > `yaw_limit`).
fn trigger(params: &StepperParams, input: &StepperInput) -> Option<Trigger> {
    let offset = input.head_ground - input.feet.center();
    let distance = offset.norm();
    let speed = input.head_motion.norm();
    if distance >= params.safe_radius && speed > 0.0 && input.head_motion.dot(&offset) > 0.0 {
        let direction = input.head_motion / speed;
        return Some(Trigger::SafeCircle { distance, direction });
    }
    if input.waist_tilt > params.lean_limit && speed > 0.0 {
        let direction = input.head_motion / speed;
        return Some(Trigger::Lean { tilt: input.waist_tilt, direction });
    }
    let relative_yaw = wrap_angle(input.head_yaw - input.waist_yaw);
    if relative_yaw.abs() > params.yaw_limit {
        return Some(Trigger::Yaw { relative_yaw });
    }
    None
}

fn validate(input: &StepperInput, last_time: Option<f64>) -> Result<(), StepperError> {
    let finite = |field: &'static str, values: &[f64]| {
        if values.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(StepperError::NonFinite { field })
        }
    };
    finite("time", &[input.time])?;
    finite("head_ground", input.head_ground.as_slice())?;
    finite("head_yaw", &[input.head_yaw])?;
    finite("waist_yaw", &[input.waist_yaw])?;
    finite("waist_tilt", &[input.waist_tilt])?;
    finite("head_motion", input.head_motion.as_slice())?;
    let (l, r) = (&input.feet.left, &input.feet.right);
    finite("feet.left", &[l.position.x, l.position.y, l.position.z, l.yaw])?;
    finite("feet.right", &[r.position.x, r.position.y, r.position.z, r.yaw])?;
    if let Some(previous) = last_time
        && input.time < previous
    {
        return Err(StepperError::TimeWentBack { time: input.time, previous });
    }
    Ok(())
}

/// Minimum-jerk timing law `10τ³ − 15τ⁴ + 6τ⁵` (Flash & Hogan 1985).
fn min_jerk(tau: f64) -> f64 {
    tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
}
