//! The controller's error type: every crate's errors, plus its own.

use crate::command::CommandError;

/// Errors of building or running a [`crate::Controller`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerError {
    /// Robot model or config.
    #[error(transparent)]
    Model(#[from] wbik::ModelError),
    /// Whole-body IK.
    #[error(transparent)]
    Ik(#[from] wbik::ik::IkError),
    /// Input filter.
    #[error(transparent)]
    Filter(#[from] jerk_filter::FilterError),
    /// Preview control.
    #[error(transparent)]
    Preview(#[from] zmp_preview::PreviewError),
    /// Stepping rules.
    #[error(transparent)]
    Stepper(#[from] stepper::StepperError),
    /// The controller's own config section.
    #[error("config: {0}")]
    Config(String),
    /// A command that is not a valid 6D mouse reading.
    #[error("command refused: {0}")]
    Command(#[from] CommandError),
    /// A scenario or script problem.
    #[error("scenario: {0}")]
    Scenario(String),
    /// Settings of the loop (stabilizer, observers) out of range.
    #[error("settings: {0}")]
    Settings(String),
    /// An error in the robot config file (its `[stepping]` or `[controller]` section): the
    /// file, then the error.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The config file.
        path: std::path::PathBuf,
        /// What is wrong in it.
        error: Box<ControllerError>,
    },
}
