//! Errors of the IK.

use crate::error::ModelError;

/// Errors of the IK.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// A model-level error (bad configuration vector, unknown frame).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Invalid settings.
    #[error("invalid IK settings: {0}")]
    Settings(String),
    /// A task that does not fit the model.
    #[error("invalid task: {0}")]
    Task(String),
    /// A non-finite target, gain or weight.
    #[error("non-finite number in task {0}")]
    NonFinite(usize),
    /// The QP solver failed; the configuration was left unchanged.
    #[error("QP solver failed at level {level}: {reason}")]
    Solver {
        /// Level index.
        level: usize,
        /// Clarabel's status or error.
        reason: String,
    },
}
