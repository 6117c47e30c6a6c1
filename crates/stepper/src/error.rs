//! The crate's error type and the reasons a candidate step is rejected.

use thiserror::Error;

/// Everything that can go wrong in `stepper`. Bad input is reported, never a panic, and a
/// rejected call leaves the [`Stepper`](crate::Stepper) unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StepperError {
    /// A parameter is out of its valid range.
    #[error("invalid stepper parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter, as the field is named.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// The robot config could not be read (TOML syntax, missing `[stepping]` table, unknown
    /// key, wrong type).
    #[error("robot config: {0}")]
    Config(String),
    /// The parameters do not fit the preview walker's footstep limits.
    #[error("stepper parameters do not fit the gait settings: {0}")]
    IncompatibleGait(&'static str),
    /// An input that must be finite holds a NaN or an infinity.
    #[error("non-finite value in stepper input `{field}`")]
    NonFinite {
        /// Which input field.
        field: &'static str,
    },
    /// The input time is earlier than the previous call's.
    #[error("stepper input time {time} s is earlier than the previous {previous} s")]
    TimeWentBack {
        /// The rejected time (s).
        time: f64,
        /// Time of the previous accepted call (s).
        previous: f64,
    },
}

/// Why a candidate step was rejected by [`check_step`](crate::check::check_step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rejection {
    /// A position or yaw of the step or the feet is NaN or infinite.
    NonFinite,
    /// The landing sole centre is farther than `max_reach` from the support sole centre.
    TooFar {
        /// Horizontal distance (m).
        distance: f64,
        /// The limit (m).
        max: f64,
    },
    /// The landing yaw differs from the support foot's by more than `max_step_yaw`.
    YawTooLarge {
        /// Yaw relative to the support foot, wrapped to [−π, π] (rad).
        relative_yaw: f64,
        /// The limit (rad).
        max: f64,
    },
    /// The foot would land on the other foot's side (legs crossed).
    Crossing {
        /// Lateral offset of the landing in the support sole's frame (m); a left foot needs it
        /// positive, a right foot negative.
        lateral: f64,
    },
    /// The soles (with the margin) would touch, at touch-down or along the swing.
    SoleCollision {
        /// Swing fraction (1 = touch-down) where it was found.
        at_fraction: f64,
        /// Gap between the soles there (m), 0 when they intersect.
        gap: f64,
    },
    /// The knee points would come closer than two knee radii.
    KneeCollision {
        /// Swing fraction (1 = touch-down) where it was found.
        at_fraction: f64,
        /// Distance between the knee points (m).
        distance: f64,
    },
}

impl std::fmt::Display for Rejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Rejection::NonFinite => write!(f, "non-finite position or yaw"),
            Rejection::TooFar { distance, max } => {
                write!(f, "{distance:.3} m from the support foot, more than {max:.3} m")
            }
            Rejection::YawTooLarge { relative_yaw, max } => {
                write!(f, "yaw {relative_yaw:.3} rad from the support foot, limit {max:.3}")
            }
            Rejection::Crossing { lateral } => {
                write!(f, "legs would cross (lateral {lateral:.3} m)")
            }
            Rejection::SoleCollision { at_fraction, gap } => {
                write!(f, "soles {gap:.4} m apart at {:.0}% of the swing", at_fraction * 100.0)
            }
            Rejection::KneeCollision { at_fraction, distance } => {
                write!(f, "knees {distance:.4} m apart at {:.0}% of the swing", at_fraction * 100.0)
            }
        }
    }
}
