//! The crate's error type. Every variant names where the problem is: the
//! file, the entry (body or muscle) and the field.

use thiserror::Error;

/// Errors of reading, converting or building a musculoskeletal model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnatomyError {
    /// The file is unreadable, or a value in it (skeleton or muscle entry) is
    /// invalid: the error names the file, the entry and the field.
    #[error(transparent)]
    Model(#[from] skeleton::ModelError),
    /// The muscle part is invalid (the error names file, unit and attribute).
    #[error(transparent)]
    Muscle(#[from] muscle_sim::MuscleError),
}

impl AnatomyError {
    pub(crate) fn invalid(file: &str, entry: impl Into<String>, field: impl Into<String>, message: impl Into<String>) -> Self {
        AnatomyError::Model(skeleton::ModelError::Invalid { file: file.to_string(), entry: entry.into(), field: field.into(), message: message.into() })
    }

    pub(crate) fn file(file: &str, message: impl Into<String>) -> Self {
        AnatomyError::Model(skeleton::ModelError::File { file: file.to_string(), message: message.into() })
    }
}
