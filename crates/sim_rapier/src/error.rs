//! Errors of building and driving the world.

use std::path::PathBuf;

/// Everything that can go wrong while building or stepping a [`crate::World`].
///
/// A call that returns an error leaves the world as it was.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The URDF file could not be read.
    #[error("cannot read {path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// The URDF is not valid XML, or describes something this world cannot build.
    #[error("bad URDF: {0}")]
    Urdf(String),
    /// A joint name that the robot does not have.
    #[error("unknown joint '{0}'")]
    UnknownJoint(String),
    /// A link name that the robot does not have.
    #[error("unknown link '{0}'")]
    UnknownLink(String),
    /// A prop name that the scene does not have.
    #[error("unknown prop '{0}'")]
    UnknownProp(String),
    /// A command whose length is not the number of joints.
    #[error("command has {got} joint positions, the robot has {expected} joints")]
    CommandLength {
        /// The number of joints ([`crate::World::joint_names`]).
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A NaN or infinite value where a number is needed.
    #[error("non-finite value in {0}")]
    NonFinite(String),
    /// Settings out of their valid range.
    #[error("bad settings: {0}")]
    Settings(String),
    /// A scene that cannot be built (duplicate names, bad sizes).
    #[error("bad scene: {0}")]
    Scene(String),
}
