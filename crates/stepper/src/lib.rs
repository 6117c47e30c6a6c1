//! When and where a head-steered humanoid steps: Sreenivasa, Souères, Laumond, Berthoz,
//! "Steering a humanoid robot by its head", IROS 2009 ([S09]), Section V.
//!
//! Plain logic over geometry: a phase machine, its decisions and footstep plans for the
//! preview walker of [`zmp_preview`], whose geometry types ([`Feet`], [`Footstep`],
//! [`ConvexPolygon`](zmp_preview::ConvexPolygon), ...) it uses. No solver, no robot model, no
//! clock: the same parameters and inputs give bit-identical outputs.
//!
//! # Units and frames
//! SI units (m, s), angles in radians; world frame right-handed, z up, x forward, yaw about
//! world z. A foot pose is its sole frame (origin at the sole centre on the ground). The
//! *heading frame* of a step is the ground frame rotated by the step's heading (below): x
//! forward, y left.
//!
//! # The phase machine
//! [`Stepper::update`] is called once per control tick (5 ms) with a [`StepperInput`].
//!
//! ```text
//!  Steering ──trigger──▶ Stopping ──head stopped, ≥ stop_time──▶ Straightening
//!     ▲                 (stop_head)   (or stop_timeout)          (straighten 0 → 1)
//!     │                                                               │ straighten_time
//!     │                          ┌──── a safe step exists ◀───────────┤
//!     │                          ▼                                    │ none
//!     ├──walking done──── Stepping ──rotation: next step──┐           ▼
//!     │                          ▲________________________┘      Recovering
//!     └──walking done──────────────────────────────────────────── (face_yaw)
//! ```
//!
//! - **Steering**: the user drives the head. Triggers, checked in this order:
//!   1. *safe circle*: the head's ground projection is at least `safe_radius` (0.07 m) from
//!      the support centre (the midpoint of the two sole centres, double support) and moving
//!      outwards (`head_motion · (head − centre) > 0`). After a forward step the support
//!      centre has moved about 0.15 m and the head, locked where it stopped, is left ~8 cm
//!      *behind* it: outside the circle but moving in, so no step back is taken;
//!   2. *lean* (ours, not the paper's): the waist leans more than `lean_limit` (15°) from
//!      the vertical while the head is driven: the IK is leaning the whole body to follow a
//!      head near its reach. A translation step in the direction of `head_motion`, as for
//!      the safe circle;
//!   3. *yaw*: |head yaw − waist yaw| (wrapped) is more than `yaw_limit` (40°).
//! - **Stopping**: `stop_head` asks the filter for a zero-velocity target. It ends when the
//!   filter reports `head_stopped` and at least `stop_time` (0.25 s) has passed, or after
//!   `stop_timeout` (1 s) in any case.
//! - **Straightening**: `straighten` rises from 0 to 1 (minimum-jerk in time) over
//!   `straighten_time` (1 s): the controller brings chest and waist back to vertical and
//!   aligned. At its end the step is planned (below) and emitted in
//!   [`StepperOutput::plan`], once. A plan is one step, except for recovery.
//! - **Stepping**: the walker executes the plan; `straighten` stays 1. When `walking_done`
//!   arrives (having been false since the plan), a translation returns to Steering; a
//!   rotation goes on with its next step directly (no new stop or straightening) until it
//!   ends, then returns to Steering.
//! - **Recovering**: no safe step exists in the wanted direction, or a step failed; the user
//!   is overruled, a recovery plan is walked and [`StepperOutput::face_yaw`] tells the
//!   controller to turn chest and waist to where the head looks. Back to Steering when the
//!   walker is done.
//!
//! A failed step (the controller's landing off its target, a sliding support foot, a
//! planned ZMP outside the polygon) asks for a recovery with [`Stepper::request_recovery`]:
//! the trigger [`Trigger::Failure`] then fires at once while steering, replaces a pending
//! trigger while stopping or straightening, and fires after the plan under way otherwise; it
//! goes through Stopping and Straightening to the recovery plan like the others.
//!
//! `lock_position_input` is true in every phase but Steering: the user's position input is
//! locked out, head yaw and pitch still follow the user.
//!
//! # Where to step: translation (safe-circle trigger)
//! With `c` the support centre, `Δ_head` the head's ground projection minus `c` at planning
//! time, and `m` the direction of `head_motion` (the user's command or the head's velocity)
//! recorded at the trigger:
//! - **Heading**: `ψ = ψ_body + clamp(wrap(ψ_head − ψ_body), ±max_step_yaw) / 2`, where
//!   `ψ_body` is the mean of the two foot yaws: the heading the body takes with the step.
//!   Motion, offsets and displacements below are in this heading frame ([`plan::step_heading`]).
//! - **Direction**: `m` falls in one of eight 45° sectors, `s_x, s_y ∈ {−1, 0, +1}` (forward /
//!   backward, left / right; [`plan::Direction`]).
//! - **Foot** ([`plan::choose_foot`]): the lead of the left foot along the motion relative to
//!   the nominal stance (feet level, αy apart) is `e = u · (p_L − p_R − (0, αy))`, `u` the
//!   sector's unit vector. The foot behind steps: `e < −level_tolerance` → left, `e >
//!   level_tolerance` → right. These are the paper's exceptions: when one foot is already
//!   forward (or out to the side of a sideways motion), the other steps, so forward walking
//!   alternates feet, each passing the other. With level feet the foot on the side of the
//!   motion steps (left motion → left foot, the paper's rule); for a purely forward or
//!   backward motion from level feet, the foot that did not step last, the right foot first.
//! - **Displacement** ([`plan::displacement`]), relative to the support foot, heading frame, m:
//!
//!   `Δx = s_x·αx + βx·Δx_head`, `Δy = σ·αy + o·σ·side_step + βy·Δy_head`
//!
//!   with `σ` = +1 for the left foot, −1 for the right (the sign of αy is the stepping foot's
//!   side, so legs never cross), the sign of αx the sign of the forward motion, `o` = 1 for an
//!   outward side step (the foot on the side of a sideways motion, `s_y = σ`) else 0, and the
//!   β terms signed by the head's offset itself. αx = 0.15 m, αy = 0.20 m, βx = βy = 0.05.
//!   Δ_head is in metres: at the safe circle |Δ_head| ≈ 0.07 m, so the β terms are ≈ 3.5 mm.
//!   `side_step` (0.12 m) is ours: with αy alone a side step from a 0.19 m stance would move
//!   the foot 1 cm. Landing `p = p_support + R(ψ)·(Δx, Δy)`.
//! - **Yaw** ([`plan::follow_yaw`]): the landing foot takes the head's yaw, clamped to
//!   ±`max_step_yaw` (40°) from the support foot's yaw.
//!
//! # Where to step: rotation (yaw trigger)
//! Each rotation step turns the stepping foot towards a target yaw by up to `max_step_yaw`
//! (40°) beyond the support foot (the foot that landed last), and lands it on a circle about
//! a fixed pivot, `turn_width/2` (0.12 m) from it ([`plan::rotation_step`]), so the robot
//! turns on the spot. The foot on the turning side steps first (left for a head turned left),
//! then the feet alternate. After each step, with `λ` the head yaw minus the landed foot's
//! yaw and `β` the head yaw minus the body heading (mean foot yaw):
//! 1. the head still turning (|yaw rate| > `turn_rate_settled`, 2°/s) and |β| > `yaw_limit`:
//!    a full 40° step in the direction of β, even when the head, held back by its joint
//!    range, leads the landed foot by less than 40° (so 40° a step needs the head only 40°
//!    past the waist);
//! 2. else, |λ| ≤ `rotation_done_yaw` (10°): a last step parallel to the landed foot, or the
//!    end of the turn if the feet are parallel (within 1°);
//! 3. else a step following the head (up to 40°).
//!
//! Until rule 1 applies or |λ| reaches 40°, the stepper waits, while the head still turns, for
//! up to `turn_wait` (3 s), so a slowly turning head still gets full steps. Each step advances
//! the body heading by up to 40°: turning 360° takes **10 steps** (9 turning, 1 closing;
//! HRP-2 needed 11), in the tests for head yaw rates of 10–60°/s and a head that can lead the
//! waist by 45–90°. The tests' partial turns (−100° to 270°) take at most ⌈Θ/40°⌉ + 1 steps
//! and end within 10° of the head with parallel feet, `turn_width` apart.
//!
//! # Checks and fallback
//! Every candidate is checked ([`check::check_step`]) for reach (`max_reach` 0.38 m from the
//! support sole centre), yaw (±`max_step_yaw` from the support foot), crossed legs, sole
//! collision (the `sole_length × sole_width` rectangles at least `sole_margin` 0.01 m apart)
//! and knee collision (knee points `knee_forward` 0.12 m ahead of each sole centre at least
//! `2·knee_radius` = 0.12 m apart), at touch-down and at 16 points along the swing. A
//! rejected step is scaled down (the foot goes 0.75, 0.5, 0.25 of the way, down to
//! `min_step_scale`); if none passes, the stepper recovers. A stance that is already tighter
//! than the margins (e.g. soles 5 mm apart) therefore has no safe step and recovers. With the
//! default knee model and at most 40° between the feet, the sole margin is always the tighter
//! constraint (a test searches a grid of stances); the knee check matters for larger knees
//! or more yaw.
//!
//! # Recovery
//! Target stance ([`plan::recovery_stance`]): feet `recovery_feet_distance` (0.20 m) apart,
//! parallel, facing the head yaw, centred under the head's ground projection (half-sitting).
//! The feet step alternately towards it ([`plan::recovery_plan`]), turning up to 40° a step
//! on the turning circle, with relaxed swing checks (the soles must only not touch on the
//! way; the landing keeps the margins), and `face_yaw` asks the controller to turn chest and
//! waist to the head yaw. If even that fails, the robot stands still (event
//! `RecoveryImpossible`) and the stepper is back to Steering.
//!
//! Every plan passes `zmp_preview`'s footstep validation for the default
//! [`GaitSettings`](zmp_preview::GaitSettings) ([`StepperParams::check_gait`] checks the
//! limits).
//!
//! ```
//! use nalgebra::Vector2;
//! use stepper::{Phase, Stepper, StepperInput, StepperParams};
//! use zmp_preview::Feet;
//!
//! let params = StepperParams::from_toml_str(
//!     "[stepping]\nsafe_radius = 0.07\nalpha_x = 0.15\nalpha_y = 0.20\n",
//! )?;
//! let mut stepper = Stepper::new(params)?;
//! let feet = Feet::side_by_side(Vector2::zeros(), 0.0, 0.19);
//! let mut input = StepperInput {
//!     time: 0.0,
//!     head_ground: Vector2::new(0.07, 0.0), // at the safe circle
//!     head_yaw: 0.0,
//!     waist_yaw: 0.0,
//!     waist_tilt: 0.0,
//!     head_motion: Vector2::new(1.0, 0.0), // pushing forward
//!     feet,
//!     walking_done: true,
//!     head_stopped: false,
//! };
//! let out = stepper.update(&input)?;
//! assert_eq!(out.phase, Phase::Stopping);
//! assert!(out.stop_head && out.lock_position_input);
//! input.head_stopped = true;
//! let mut plan = None;
//! for k in 1..=300 {
//!     input.time = k as f64 * 0.005;
//!     if let Some(p) = stepper.update(&input)?.plan {
//!         plan = Some((input.time, p));
//!         break;
//!     }
//! }
//! let (t, steps) = plan.unwrap();
//! assert!((t - 1.25).abs() < 1e-9); // 0.25 s stop + 1 s straightening
//! assert_eq!(steps.len(), 1);
//! assert!((steps[0].position.x - (0.15 + 0.05 * 0.07)).abs() < 1e-12);
//! # Ok::<(), stepper::StepperError>(())
//! ```
//!
//! [S09]: https://doi.org/10.1109/IROS.2009.5354378

pub mod check;
mod error;
mod params;
pub mod plan;
mod stepper;

pub use error::{Rejection, StepperError};
pub use params::StepperParams;
pub use stepper::{
    PARALLEL_TOLERANCE, Phase, PlanKind, Stepper, StepperEvent, StepperInput, StepperOutput,
    Trigger,
};
pub use zmp_preview::{Feet, Foot, FootPose, Footstep};
