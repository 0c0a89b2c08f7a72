//! Load errors: always the file, then what is wrong with it.

use std::fmt;
use std::path::{Path, PathBuf};

/// A file that could not become a motion.
#[derive(Debug)]
pub struct LoadError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    pub kind: LoadErrorKind,
}

impl LoadError {
    /// An error about `path`.
    pub fn new(path: &Path, kind: LoadErrorKind) -> Self {
        Self {
            path: path.to_path_buf(),
            kind,
        }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.kind)
    }
}

impl std::error::Error for LoadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        // The kind's message already includes its cause's text; returning
        // the cause too would print it twice in an error chain (`{:#}`).
        match &self.kind {
            LoadErrorKind::Motion(e) => e.source(),
            _ => None,
        }
    }
}

/// What is wrong with a file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadErrorKind {
    /// The file cannot be read.
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
    /// The extension names no format humos reads.
    #[error("unknown file type {extension:?}; humos reads: {}", crate::SUPPORTED_EXTENSIONS.join(", "))]
    UnknownFormat {
        /// The extension (lowercase, may be empty).
        extension: String,
    },
    /// The file is not a valid archive or array of its format.
    #[error("not a valid {format} file: {detail}")]
    Malformed {
        /// The format expected.
        format: &'static str,
        /// What the parser said.
        detail: String,
    },
    /// A required field is absent.
    #[error("missing field {field:?} ({expected})")]
    MissingField {
        /// The field.
        field: String,
        /// What it should hold.
        expected: &'static str,
    },
    /// A field has the wrong type or shape.
    #[error("field {field:?}: {problem}")]
    BadField {
        /// The field.
        field: String,
        /// What is wrong and what was expected.
        problem: String,
    },
    /// The arrays do not form a valid motion.
    #[error(transparent)]
    Motion(#[from] humos_core::error::Error),
    /// Another file the motion needs (a body model, a segmentation) that
    /// cannot be used: what it is, the file, and why.
    #[error("{role} {}: {kind}", file.display())]
    OtherFile {
        /// What the file is for (`body model`, `segmentation`).
        role: &'static str,
        /// The file.
        file: PathBuf,
        /// What is wrong with it.
        kind: Box<LoadErrorKind>,
    },
    /// SMPL-family arrays that do not form a valid model or pose.
    #[error(transparent)]
    Smpl(#[from] humos_core::body::SmplError),
    /// No body model fits the motion (none given, none of its family or
    /// gender in the folder, or an explicit model of another family).
    #[error("{0}")]
    NoBodyModel(String),
    /// A scene mesh that cannot serve as ground (no triangles, a NaN
    /// vertex).
    #[error(transparent)]
    Scene(#[from] humos_core::ground::GroundError),
}

impl From<humos_core::motion::MotionError> for LoadErrorKind {
    fn from(e: humos_core::motion::MotionError) -> Self {
        Self::Motion(e.into())
    }
}

impl From<humos_core::segmentation::SegmentationError> for LoadErrorKind {
    fn from(e: humos_core::segmentation::SegmentationError) -> Self {
        Self::Motion(e.into())
    }
}
