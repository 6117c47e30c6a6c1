//! The crate's error type.

use thiserror::Error;

use crate::footsteps::Foot;

/// Everything that can go wrong in `zmp_preview`. Bad input is reported, never a panic, and a
/// rejected call leaves the object it was called on unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PreviewError {
    /// A setting is out of its valid range (non-finite, non-positive, ...).
    #[error("invalid setting `{name}` = {value}: {reason}")]
    InvalidSetting {
        /// Name of the setting, as the field is named.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// The doubling iteration for the Riccati equation did not converge.
    #[error(
        "Riccati equation did not converge in {iterations} iterations (relative change {change:e})"
    )]
    RiccatiNotConverged {
        /// Iterations done.
        iterations: usize,
        /// Relative change of the last iteration (Frobenius norm).
        change: f64,
    },
    /// The Riccati iteration met a singular matrix or produced a non-finite number.
    #[error("Riccati equation could not be solved: {reason}")]
    RiccatiFailed {
        /// What went wrong.
        reason: &'static str,
    },
    /// An input that must be finite holds a NaN or an infinity.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// The two initial feet overlap (their sole rectangles intersect or are closer than the gap).
    #[error("initial feet overlap: sole gap {gap:.4} m is below the minimum {min_gap:.4} m")]
    InitialFeetOverlap {
        /// Distance between the soles, 0 when they intersect (m).
        gap: f64,
        /// Minimum allowed gap (m).
        min_gap: f64,
    },
    /// A footstep is rejected; `index` counts every step pushed so far, from 0.
    #[error("footstep {index} ({foot:?} foot) rejected: {fault}")]
    InvalidFootstep {
        /// Index of the step in the plan (0 = first step ever pushed).
        index: usize,
        /// The stepping foot.
        foot: Foot,
        /// Why it was rejected.
        fault: StepFault,
    },
    /// More points than a [`ConvexPolygon`](crate::ConvexPolygon) can hold.
    #[error("convex hull input has {count} points, at most {max} are supported")]
    TooManyPoints {
        /// Points given.
        count: usize,
        /// Capacity.
        max: usize,
    },
}

/// Why a footstep was rejected (see [`GaitSettings`](crate::GaitSettings) for the limits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepFault {
    /// Position or yaw is NaN or infinite.
    NonFinite,
    /// Horizontal distance from the support foot is above `max_step_length`.
    TooLong {
        /// Distance between the sole origins in the ground plane (m).
        distance: f64,
        /// The limit (m).
        max: f64,
    },
    /// Yaw relative to the support foot is above `max_relative_yaw`.
    YawTooLarge {
        /// Relative yaw, wrapped to (−π, π] (rad).
        relative_yaw: f64,
        /// The limit (rad).
        max: f64,
    },
    /// Height difference to the support foot is above `max_step_rise`.
    RiseTooLarge {
        /// Height difference (m).
        rise: f64,
        /// The limit (m).
        max: f64,
    },
    /// The foot would land on the wrong side of the support foot (legs crossed): a left foot must
    /// land left of the right foot (positive y in the right sole's frame), and vice versa.
    Crossing {
        /// Lateral offset in the support sole's frame (m).
        lateral: f64,
    },
    /// The swing sole would intersect (or come closer than `min_sole_gap` to) the support sole.
    SoleOverlap {
        /// Fraction of the swing (0 lift-off, 1 touch-down) at which the overlap was found.
        at_fraction: f64,
        /// Gap between the soles there, 0 when they intersect (m).
        gap: f64,
    },
}

impl std::fmt::Display for StepFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            StepFault::NonFinite => write!(f, "non-finite position or yaw"),
            StepFault::TooLong { distance, max } => {
                write!(f, "{distance:.3} m from the support foot, more than {max:.3} m")
            }
            StepFault::YawTooLarge { relative_yaw, max } => {
                write!(f, "yaw {relative_yaw:.3} rad relative to the support foot, limit {max:.3}")
            }
            StepFault::RiseTooLarge { rise, max } => {
                write!(f, "height change {rise:.3} m, more than {max:.3} m")
            }
            StepFault::Crossing { lateral } => {
                write!(f, "lands on the wrong side of the support foot (lateral {lateral:.3} m)")
            }
            StepFault::SoleOverlap { at_fraction, gap } => write!(
                f,
                "soles overlap at {:.0}% of the swing (gap {gap:.4} m)",
                at_fraction * 100.0
            ),
        }
    }
}
