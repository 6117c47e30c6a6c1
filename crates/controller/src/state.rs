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
    /// IK or stepper failures so far (each left the configuration unchanged).
    pub failures: u64,
    /// What happened during this tick, in order.
    pub events: Vec<Event>,
}
