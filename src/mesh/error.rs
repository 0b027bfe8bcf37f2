//! The one error type of the glTF importer.

use std::fmt;
use std::path::PathBuf;

/// Why a glTF file could not be imported, with the file and the place in it that is at fault.
///
/// The message reads `"{file}: {place}: {kind}"`, e.g.
/// `"Fox.glb: accessor 3 (POSITION of mesh 'fox1' primitive 0): needs 20736 bytes ..."`, so a
/// user can find the culprit without a debugger.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {place}{sep}{kind}", sep = if place.is_empty() { "" } else { ": " })]
pub struct ImportError {
    /// The file (or the label given to [`crate::mesh::import_gltf_slice`]) being imported.
    pub file: String,
    /// Where in the file: "accessor 3 (POSITION of mesh 'Cube' primitive 0)", "buffer 1", ...
    /// Empty when the fault is the file as a whole.
    pub place: String,
    /// What is wrong.
    #[source]
    pub kind: ImportErrorKind,
}

/// The kinds of import failure, so callers can tell a missing file from a broken one.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ImportErrorKind {
    /// A file (the model or one of its external buffers) could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file that could not be read.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The binary container (GLB header or chunks) is broken or truncated.
    #[error("broken GLB container: {0}")]
    Container(String),
    /// The JSON is not well-formed glTF JSON.
    #[error("malformed glTF JSON: {0}")]
    Json(String),
    /// The JSON parsed, but glTF validation failed (bad indices, missing required fields).
    #[error("invalid glTF: {0}")]
    Validation(String),
    /// A buffer URI was refused: it points outside the model's folder or uses a scheme.
    #[error("refused URI {uri:?}: {reason}")]
    UnsafeUri {
        /// The URI as written in the file (cut to a sane length).
        uri: String,
        /// Why it was refused.
        reason: &'static str,
    },
    /// Data lies outside its buffer, buffer view or accessor.
    #[error("out of bounds: {0}")]
    OutOfBounds(String),
    /// The file is well-formed but its content breaks a glTF rule we rely on.
    #[error("{0}")]
    Invalid(String),
    /// ufbx refused the FBX file.
    #[error("not a readable FBX file: {0}")]
    Fbx(String),
    /// The file uses a glTF feature this importer does not support.
    #[error("unsupported: {0}")]
    Unsupported(String),
}

/// Builds [`ImportError`]s for one file; cheap to copy around the importer.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ErrorContext<'a> {
    file: &'a str,
}

impl<'a> ErrorContext<'a> {
    pub(crate) fn new(file: &'a str) -> Self {
        Self { file }
    }

    /// An error at `place`.
    pub(crate) fn at(&self, place: impl fmt::Display, kind: ImportErrorKind) -> ImportError {
        ImportError {
            file: self.file.to_owned(),
            place: place.to_string(),
            kind,
        }
    }

    /// An error about the file as a whole.
    pub(crate) fn whole(&self, kind: ImportErrorKind) -> ImportError {
        self.at("", kind)
    }
}
