//! Robot model, whole-body kinematics and strict-priority inverse kinematics.
//!
//! - [`Model`]: the static robot loaded from URDF (a tree of bodies on a floating base), read
//!   as Pinocchio reads it (`urdf_load`): visual-only elements ignored, movable mimic joints
//!   locked at their reference, non-physical inertias listed rather than refused (the
//!   kinematics use only masses and centres of mass), errors with file, line and element;
//! - [`Data`]: per-evaluation scratch, so kinematics does not allocate;
//! - [`RobotConfig`]: the frames, half-sitting posture and feet a controller needs;
//! - [`builtin`]: the project's HRP-2-class humanoid.
//!
//! Units are SI (m, kg, s, rad); world z is up, x forward.

mod config;
mod error;
mod kinematics;
mod model;

pub mod builtin;
pub mod ik;

pub use config::{FeetConfig, FrameNames, FrameOffset, IkLimitDeg, Robot, RobotConfig};
pub use error::{ModelError, Place, line_column, toml_message, toml_place};
pub use kinematics::Data;
pub use model::{Body, Frame, FrameId, Joint, JointKind, JointLimits, Model, Pose};
/// The inertia check and repair rule (from `urdf_load`).
pub use urdf_load::inertia;
/// What loading reports about a URDF (from `urdf_load`): non-physical inertias, locked
/// mimic joints.
pub use urdf_load::{InertiaFault, InertiaIssue, LockedMimic};
/// Left or right foot: the workspace's one foot type (from `zmp_preview`).
pub use zmp_preview::Foot;
