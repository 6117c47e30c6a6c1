//! What the controller reports after each tick: the [`State`] and its typed [`Event`]s.

use nalgebra::{Vector2, Vector3};
use stepper::{Phase, PlanKind, Rejection, Trigger};
use wbik::Pose;
use zmp_preview::{ConvexPolygon, Feet, Foot, Footstep, SupportPhase};

use crate::command::CommandError;
use crate::error::ControllerError;

/// Something that happened during one tick. A tick has none on most ticks (no allocation
/// then); the logger, the CLI and Python read them instead of comparing states.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// The stepping phase changed (the first event of its tick when it happens).
    PhaseChanged {
        /// The phase before the tick.
        from: Phase,
        /// The phase after it.
        to: Phase,
    },
    /// A step trigger fired (safe circle, lean or yaw): the head is being stopped.
    StepTriggered(Trigger),
    /// The head stop is over; `timed_out` when the filter never reported the stop.
    HeadStopped {
        /// True when `stop_timeout` passed first.
        timed_out: bool,
    },
    /// Chest and waist are straight: the step is planned now.
    Straightened,
    /// A candidate step failed its checks (it is retried shorter, or the robot recovers).
    StepRejected {
        /// The stepping foot.
        foot: Foot,
        /// The candidate's scale (1 = the wanted step).
        scale: f64,
        /// Why it failed.
        reason: Rejection,
    },
    /// No safe step exists in the wanted direction: the robot recovers to half-sitting.
    NoSafeStep,
    /// A footstep plan went to the preview walker.
    StepPlanned {
        /// Translation, rotation or recovery.
        kind: PlanKind,
        /// The scale of its first step (1 = the wanted step).
        scale: f64,
        /// The planned footsteps, in order.
        footsteps: Vec<Footstep>,
    },
    /// A swing foot touched down.
    Touchdown {
        /// Steps executed so far, this one included (1 = the first step of the run).
        step: usize,
        /// The footstep.
        footstep: Footstep,
    },
    /// The walker finished a plan.
    PlanCompleted {
        /// Its kind.
        kind: PlanKind,
    },
    /// Not even a recovery plan could be made: the robot stands where it is.
    RecoveryImpossible {
        /// The last rejection.
        reason: Rejection,
    },
    /// The command was refused and treated as no input.
    CommandRefused(CommandError),
    /// The tick failed; the configuration was kept as it was.
    Failed(ControllerError),
    /// The IK did not do what a step asked (counted in [`State::failures`]): the stepper
    /// recovers to half-sitting once the plan under way is walked
    /// ([`stepper::Trigger::Failure`]).
    StepFailed(StepFailure),
}

/// How a step failed in the controller's own kinematics (the tolerances are the pass marks',
/// [`crate::marks`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepFailure {
    /// At touchdown the swing sole is more than `LANDING_ERROR_M` (2 cm) from its footstep,
    /// or turned more than `LANDING_YAW_ERROR_RAD` (0.1 rad) from it; the controller stands
    /// on where the sole is, not where it was planned.
    LandingMissed {
        /// The swing foot.
        foot: Foot,
        /// Horizontal distance between the sole and its footstep, m.
        distance_m: f64,
        /// Sole yaw minus footstep yaw, wrapped, rad.
        yaw_error_rad: f64,
    },
    /// A supporting sole left its target by more than `SUPPORT_SLIP_M` (5 mm).
    SupportSlipped {
        /// The supporting foot.
        foot: Foot,
        /// Distance between the sole and its target, m.
        distance_m: f64,
    },
    /// The ZMP of the planned motion left the support polygon.
    ZmpOutside {
        /// Signed distance of the ZMP from the polygon's edge, m (negative: outside).
        margin_m: f64,
    },
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepFailure::LandingMissed { foot, distance_m, yaw_error_rad } => write!(
                f,
                "{} foot landed {distance_m:.3} m and {:.1} deg off its footstep",
                foot.name(),
                yaw_error_rad.to_degrees()
            ),
            StepFailure::SupportSlipped { foot, distance_m } => {
                write!(f, "supporting {} foot slid {distance_m:.3} m off its place", foot.name())
            }
            StepFailure::ZmpOutside { margin_m } => {
                write!(f, "planned ZMP {:.3} m outside the support polygon", -margin_m)
            }
        }
    }
}

impl Event {
    /// A short snake_case name of the event's kind (`"step_planned"`, `"touchdown"`, ...), as
    /// the Python binding and `headsteer run --events` print it.
    pub const fn name(&self) -> &'static str {
        match self {
            Event::PhaseChanged { .. } => "phase_changed",
            Event::StepTriggered(_) => "step_triggered",
            Event::HeadStopped { .. } => "head_stopped",
            Event::Straightened => "straightened",
            Event::StepRejected { .. } => "step_rejected",
            Event::NoSafeStep => "no_safe_step",
            Event::StepPlanned { .. } => "step_planned",
            Event::Touchdown { .. } => "touchdown",
            Event::PlanCompleted { .. } => "plan_completed",
            Event::RecoveryImpossible { .. } => "recovery_impossible",
            Event::CommandRefused(_) => "command_refused",
            Event::Failed(_) => "failed",
            Event::StepFailed(_) => "step_failed",
        }
    }
}

fn plan_kind_name(kind: PlanKind) -> &'static str {
    match kind {
        PlanKind::Translation => "translation",
        PlanKind::Rotation => "rotation",
        PlanKind::Recovery => "recovery",
    }
}

/// One line for a person: what happened, with its numbers (SI, angles in degrees).
impl std::fmt::Display for Event {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Event::PhaseChanged { from, to } => write!(f, "phase {} -> {}", from.name(), to.name()),
            Event::StepTriggered(Trigger::SafeCircle { distance, .. }) => {
                write!(f, "step triggered: head projection {distance:.3} m from the centre")
            }
            Event::StepTriggered(Trigger::Lean { tilt, .. }) => {
                write!(f, "step triggered: waist lean {:.1} deg", tilt.to_degrees())
            }
            Event::StepTriggered(Trigger::Failure) => {
                write!(f, "step triggered: a failed step, recovering to half-sitting")
            }
            Event::StepTriggered(Trigger::Yaw { relative_yaw }) => {
                write!(
                    f,
                    "step triggered: head yaw {:.1} deg from the waist",
                    relative_yaw.to_degrees()
                )
            }
            Event::HeadStopped { timed_out: false } => write!(f, "head stopped"),
            Event::HeadStopped { timed_out: true } => write!(f, "head stop timed out"),
            Event::Straightened => write!(f, "chest and waist straight"),
            Event::StepRejected { foot, scale, reason } => {
                write!(f, "{} step at scale {scale:.2} rejected: {reason}", foot.name())
            }
            Event::NoSafeStep => write!(f, "no safe step: recovering to half-sitting"),
            Event::StepPlanned { kind, scale, footsteps } => {
                let n = footsteps.len();
                let steps = if n == 1 { "step" } else { "steps" };
                write!(f, "{} plan: {n} {steps}, scale {scale:.2}", plan_kind_name(*kind))
            }
            Event::Touchdown { step, footstep } => write!(
                f,
                "step {step}: {} foot down at ({:.3}, {:.3}) m, yaw {:.1} deg",
                footstep.foot.name(),
                footstep.position.x,
                footstep.position.y,
                footstep.yaw.to_degrees()
            ),
            Event::PlanCompleted { kind } => write!(f, "{} plan completed", plan_kind_name(*kind)),
            Event::RecoveryImpossible { reason } => {
                write!(f, "no recovery plan ({reason}): standing where it is")
            }
            Event::CommandRefused(why) => write!(f, "command refused: {why}"),
            Event::Failed(e) => write!(f, "tick failed, configuration kept: {e}"),
            Event::StepFailed(why) => write!(f, "step failed: {why}"),
        }
    }
}

/// What the controller reports after each tick. Poses and points are in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Time since start (s).
    pub time: f64,
    /// Ticks run (0 before the first).
    pub tick: u64,
    /// Stepping phase after this tick.
    pub phase: Phase,
    /// Joint positions (rad), model order.
    pub q: Vec<f64>,
    /// Base (waist) pose.
    pub base: Pose,
    /// Head frame pose.
    pub head: Pose,
    /// Head target pose (what the IK is asked to reach).
    pub head_target: Pose,
    /// Centre of mass (m).
    pub com: Vector3<f64>,
    /// ZMP of the cart-table model, from the CoM motion: `p = c − (z_c/g) c̈` (m).
    pub zmp: Vector2<f64>,
    /// Current support: double or single on one foot.
    pub support: SupportPhase,
    /// Support polygon (convex hull of the supporting soles).
    pub support_polygon: ConvexPolygon,
    /// Current sole poses.
    pub feet: Feet,
    /// Steps executed so far.
    pub steps: usize,
    /// The raw command of this tick (after refusal: zeros).
    pub input: [f64; 6],
    /// The filtered command.
    pub filtered: [f64; 6],
    /// Whether this tick's command was refused (non-finite or out of range).
    pub refused: bool,
    /// Commands refused so far.
    pub refused_total: u64,
    /// Failures so far: ticks whose IK or stepper failed (each left the configuration
    /// unchanged) and steps that failed ([`Event::StepFailed`]).
    pub failures: u64,
    /// What happened during this tick, in order.
    pub events: Vec<Event>,
}
