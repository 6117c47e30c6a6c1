//! Reads a URDF the way Pinocchio reads it, for the crates that build models from it (`wbik`,
//! `sim_rapier`).
//!
//! - [`read`]: the URDF's kinematic and inertial content (links, joints, inertials,
//!   collisions) through urdf-rs, with the visual-only parts (`<visual>`, `<material>`,
//!   `<texture>`, Gazebo and transmission blocks) removed first, so a robot is never refused
//!   for its looks; XML syntax errors with their line and column, other errors with the
//!   element they are in.
//! - [`Places`]: where each link and joint (and the elements inside) starts in the file, so
//!   a semantic error can name its line.
//! - [`lock_mimic_joints`]: `<mimic>` on a fixed joint is dropped (it means nothing); a movable
//!   mimic joint is locked at its reference position (see the function).
//! - [`inertia`]: the physical-validity check of a rotational inertia (positive semi-definite,
//!   triangle inequality of the principal moments), every bad link at once, and the repair
//!   rule (the nearest valid inertia with the same principal axes).
//! - [`mesh`]: collision meshes: `package://`, `file://` and relative URIs resolved against
//!   search folders and `ROS_PACKAGE_PATH`, STL, OBJ and COLLADA files read and scaled.
//!
//! Units are SI (kg, m, kg·m², rad).

mod error;
pub mod inertia;
pub mod mesh;
mod mimic;
mod places;
mod read;

pub use error::UrdfError;
pub use inertia::{InertiaFault, InertiaIssue, inertia_issues};
pub use mesh::{Mesh, MeshError, MeshSearch};
pub use mimic::{LockedMimic, lock_mimic_joints};
pub use places::{Place, Places};
pub use read::{Parsed, read};
/// The parsed URDF types (re-exported, so users need no urdf-rs of their own).
pub use urdf_rs;
