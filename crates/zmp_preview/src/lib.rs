//! ZMP preview control on the cart-table model (Kajita et al., "Biped walking pattern
//! generation by using preview control of zero-moment point", ICRA 2003), for the stepping of
//! headsteer (Sreenivasa et al., IROS 2009). Pure math: no robot model, no I/O.
//!
//! # Model
//! Each horizontal axis is a cart on a table of height z_c ([`cart_table`]): state
//! `x = [c, ċ, c̈]` (CoM position, velocity, acceleration), input the CoM jerk `u`, discretised
//! exactly over Δt, output the zero-moment point `p = c − (z_c/g) c̈`. x and y are independent
//! and share one model and one set of gains.
//!
//! # Gains
//! [`PreviewGains::compute`] solves the discrete algebraic Riccati equation of the cart-table
//! system augmented with the integrated ZMP error (Katayama et al. 1985) by a
//! structure-preserving doubling algorithm, and gives the law
//! `u(k) = −Gi Σ_{i≤k} (p(i) − p_ref(i)) − Gx x(k) − Σ_{j=1..N} Gp(j) p_ref(k+j)`
//! ([`gains`] has the formulas). Defaults ([`PreviewSettings`]) are HRP-2's: z_c = 0.814 m,
//! Δt = 5 ms, N = 320 (1.6 s), Q = 1, R = 10⁻⁶, g = 9.81 m/s².
//!
//! # Reference
//! A footstep plan ([`Footstep`], [`GaitSettings`]) becomes a ZMP reference and foot
//! trajectories: the reference starts at the initial ZMP, moves smoothly
//! (minimum-jerk) in each double support onto the coming support sole's centre, stays there
//! through the single support while the other foot swings ([`SwingTrajectory`]: minimum-jerk in
//! x, y, z and yaw plus a height bump, zero velocity and acceleration at lift-off and
//! touch-down), and finally moves to the centre between the feet. [`support_polygon`] gives the
//! convex hull of the soles on the ground for any sample.
//!
//! # Running it
//! [`PreviewWalker`] streams the pattern one sample per [`tick`](PreviewWalker::tick) without
//! allocating, and takes new steps while walking; [`generate`] computes a whole [`Pattern`] for
//! a plan known in advance. Both give bit-identical samples for the same plan.
//!
//! # Units and frames
//! SI units: m, s, rad. World frame right-handed, z up, x forward; yaw about world z. A foot
//! pose is its sole frame: origin at the sole centre on the ground.
//!
//! ```
//! use std::sync::Arc;
//! use nalgebra::Vector2;
//! use zmp_preview::*;
//!
//! let gains = Arc::new(PreviewGains::compute(&PreviewSettings::default())?);
//! let feet = Feet::side_by_side(Vector2::zeros(), 0.0, 0.19); // half-sitting stance
//! let com = ComState::at_rest(Vector2::zeros());
//! let mut walker = PreviewWalker::new(gains, &GaitSettings::default(), com, feet)?;
//! walker.push_footstep(Footstep::new(Foot::Right, 0.15, -0.095, 0.0))?;
//! walker.push_footstep(Footstep::new(Foot::Left, 0.15, 0.095, 0.0))?;
//! while !walker.is_done() {
//!     let s = walker.tick(); // every 5 ms: s.com, s.zmp, s.left_foot, s.phase, ...
//!     assert!(s.zmp.x > -0.05 && s.zmp.x < 0.2);
//! }
//! # Ok::<(), zmp_preview::PreviewError>(())
//! ```

pub mod cart_table;
mod error;
mod footsteps;
pub mod gains;
mod polygon;
mod reference;
mod riccati;
mod walker;

pub use cart_table::CartTable;
pub use error::{PreviewError, StepFault};
pub use footsteps::{
    Feet, Foot, FootPose, FootRate, Footstep, GaitSettings, GaitSettingsBuilder,
    MAX_PHASE_DURATION, SupportPhase, SwingTrajectory, wrap_angle,
};
pub use gains::{MAX_PREVIEW_STEPS, PreviewGains, PreviewSettings, PreviewSettingsBuilder};
pub use polygon::{ConvexPolygon, MAX_VERTICES, support_polygon};
pub use walker::{
    ComState, Pattern, PatternSample, PreviewWalker, SETTLE_TIMEOUT, TrackSample, generate,
    generate_with_gains, track,
};
