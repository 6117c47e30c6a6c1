//! The one error type of URDF reading.

use crate::places::Place;

/// A URDF that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UrdfError {
    /// The text is not well-formed XML.
    #[error("line {line}, column {column}: {message}")]
    Syntax {
        /// Line of the error, from 1.
        line: usize,
        /// Column (characters), from 1.
        column: usize,
        /// What the XML parser said.
        message: String,
    },
    /// Well-formed XML that is not a valid URDF: the element it is in, where known.
    #[error("{}{message}", place.as_ref().map(|p| format!("{p}: ")).unwrap_or_default())]
    Invalid {
        /// The element at fault.
        place: Option<Place>,
        /// What is wrong, one line.
        message: String,
    },
}

/// `text` on one line (parsers' messages sometimes span several).
pub(crate) fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}
