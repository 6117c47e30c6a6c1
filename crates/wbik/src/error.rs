//! Errors of model loading, configuration and kinematics.

use std::path::PathBuf;

/// Everything that can go wrong while building or querying a [`crate::Model`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The URDF (or config) file could not be read.
    #[error("cannot read {path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// The URDF text is not valid URDF XML.
    #[error("invalid URDF: {0}")]
    Urdf(String),
    /// The URDF has no link at all.
    #[error("URDF has no links")]
    Empty,
    /// Two links or two joints share a name.
    #[error("duplicate {kind} name '{name}'")]
    DuplicateName {
        /// "link" or "joint".
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint refers to a link that does not exist.
    #[error("joint '{joint}' names {role} link '{link}', which does not exist")]
    MissingLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link name.
        link: String,
    },
    /// A link is the child of two joints.
    #[error("link '{0}' is the child of more than one joint")]
    MultipleParents(String),
    /// The tree has zero or several roots.
    #[error("the kinematic tree must have exactly one root link (the floating base), found {0}")]
    Roots(String),
    /// Some links cannot be reached from the root: they form a cycle.
    #[error("the joints form a cycle through link '{0}'")]
    Cycle(String),
    /// A joint type this library does not model.
    #[error(
        "joint '{joint}' has unsupported type {kind} (supported: revolute, continuous, prismatic, fixed)"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// Mimic joints are refused rather than silently treated as independent.
    #[error("joint '{0}' is a mimic joint; mimic joints are not supported")]
    Mimic(String),
    /// A joint axis of (near) zero length.
    #[error("joint '{0}' has a zero or non-finite axis")]
    ZeroAxis(String),
    /// NaN or infinity somewhere in the description.
    #[error("non-finite number in {0}")]
    NonFinite(String),
    /// A mass or inertia that is not physical.
    #[error("link '{link}': {reason}")]
    InvalidInertial {
        /// The link.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// Joint limits that make no sense (lower > upper, negative velocity or effort).
    #[error("joint '{joint}': {reason}")]
    InvalidLimits {
        /// The joint.
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// The whole robot has zero mass.
    #[error("the robot's total mass is zero")]
    ZeroMass,
    /// A frame name that is not in the model.
    #[error("unknown frame '{0}'")]
    UnknownFrame(String),
    /// A joint name that is not in the model.
    #[error("unknown joint '{0}'")]
    UnknownJoint(String),
    /// An input vector of the wrong size.
    #[error("{what} has length {got}, expected {expected}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// An invalid robot config.
    #[error("config: {0}")]
    Config(String),
    /// An error in a file (a URDF or a robot config): the file, then the error, which names
    /// the line and column where the parser knows them.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        error: Box<ModelError>,
    },
}

impl ModelError {
    /// This error, said to be in the file `path` (an I/O error names its file already).
    pub fn in_file(self, path: &std::path::Path) -> ModelError {
        match self {
            e @ (ModelError::Io { .. } | ModelError::InFile { .. }) => e,
            e => ModelError::InFile { path: path.to_path_buf(), error: Box::new(e) },
        }
    }
}

/// Line and column (from 1) of byte `offset` in `text`; columns count characters.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// A TOML error on one line: `line L, column C: message` where the parser knows the place.
pub fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    match e.span() {
        Some(span) => {
            let (line, column) = line_column(text, span.start);
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}
