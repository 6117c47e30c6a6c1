//! Errors of model loading, configuration and kinematics.

use std::path::PathBuf;

pub use urdf_load::Place;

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
    /// A joint axis of (near) zero length.
    #[error("joint '{0}' has a zero or non-finite axis")]
    ZeroAxis(String),
    /// NaN or infinity somewhere in the description.
    #[error("non-finite number in {0}")]
    NonFinite(String),
    /// A mass or inertia that is not a number the model can use (non-finite, negative
    /// mass). Inertias that are numbers but not physical are not errors
    /// ([`crate::Model::inertia_issues`]).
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
    /// An error at a place in a file: the line, column and element (URDF) or key (TOML).
    #[error("{place}: {error}")]
    At {
        /// Where.
        place: Place,
        /// What is wrong there.
        error: Box<ModelError>,
    },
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

impl ModelError {
    /// The error itself, without the file and place it was found at.
    pub fn inner(&self) -> &ModelError {
        match self {
            ModelError::At { error, .. } | ModelError::InFile { error, .. } => error.inner(),
            e => e,
        }
    }

    /// This error, said to be at `place` (when known; an error placed already keeps its own).
    pub fn at(self, place: Option<Place>) -> ModelError {
        match (self, place) {
            (e @ (ModelError::At { .. } | ModelError::InFile { .. }), _) | (e, None) => e,
            (e, Some(place)) => ModelError::At { place, error: Box::new(e) },
        }
    }
}

impl From<urdf_load::UrdfError> for ModelError {
    fn from(e: urdf_load::UrdfError) -> ModelError {
        match e {
            urdf_load::UrdfError::Syntax { .. } => ModelError::Urdf(e.to_string()),
            urdf_load::UrdfError::Invalid { place, message } => ModelError::Urdf(message).at(place),
        }
    }
}

/// Where the key at `path` (e.g. `["frames", "left_sole"]`) is written in TOML `text`: its
/// line, column and dotted name; `None` when the text does not parse or has no such key.
pub fn toml_place(text: &str, path: &[&str]) -> Option<Place> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut table = doc.get_ref();
    let mut span = None;
    for (k, key) in path.iter().enumerate() {
        let (name, value) = table.get_key_value(*key)?;
        span = Some(name.span());
        if k + 1 < path.len() {
            match value.get_ref() {
                DeValue::Table(t) => table = t,
                _ => return None,
            }
        }
    }
    let (line, column) = line_column(text, span?.start);
    Some(Place { line, column, element: path.join(".") })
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
