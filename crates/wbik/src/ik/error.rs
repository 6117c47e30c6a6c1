//! Errors of the IK. A call that returns one changed nothing: a refused setter leaves the task
//! as it was, a failed tick leaves the configuration as it was.

use crate::error::ModelError;

/// Errors of the IK.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// A model-level error (bad configuration vector, unknown frame).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Invalid settings (the message names the field).
    #[error("invalid IK settings: {0}")]
    Settings(String),
    /// A task, gain, weight or limit that does not fit the model or the task.
    #[error("invalid task: {0}")]
    Task(String),
    /// A level damping that is negative or not finite.
    #[error("level damping {0} must be finite and >= 0")]
    Damping(f64),
    /// A level handle this IK did not hand out.
    #[error("no level {level}: the IK has {count}")]
    UnknownLevel {
        /// The level index asked for.
        level: usize,
        /// How many levels the IK has.
        count: usize,
    },
    /// A task handle this IK did not hand out.
    #[error("no task {task}: the IK has {count}")]
    UnknownTask {
        /// The task index asked for.
        task: usize,
        /// How many tasks the IK has.
        count: usize,
    },
    /// A setter that does not apply to the task's kind (e.g. a pose target for a CoM task).
    #[error("{setter} does not apply to a {kind} task")]
    WrongKind {
        /// What was set, e.g. "a pose target".
        setter: &'static str,
        /// The task's kind, e.g. "CoM".
        kind: &'static str,
    },
    /// A vector of the wrong length for the task (weights, feed-forward, posture target).
    #[error("{what} has {got} entries, the task {expected}")]
    Size {
        /// Which argument.
        what: &'static str,
        /// The task's length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// A non-finite target, gain or weight, found by the tick (task index).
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
