//! Errors of the analysis: every message names the file (or input), the
//! field and the offending value.

use thiserror::Error;

/// An analysis or file error.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnalysisError {
    /// A file could not be read, written or parsed (`file` names it).
    #[error("{file}: {message}")]
    File {
        /// Path or label of the file.
        file: String,
        /// What went wrong, with the field and value where there is one.
        message: String,
    },
    /// The input data cannot be analysed (too short, no cycles, missing bodies).
    #[error("{0}")]
    Input(String),
}

impl AnalysisError {
    /// A [`AnalysisError::File`] for `file`.
    pub fn file(file: impl std::fmt::Display, message: impl Into<String>) -> AnalysisError {
        AnalysisError::File {
            file: file.to_string(),
            message: message.into(),
        }
    }
}

impl From<motion::storage::StorageError> for AnalysisError {
    fn from(e: motion::storage::StorageError) -> AnalysisError {
        AnalysisError::File {
            file: e.file,
            message: e.message,
        }
    }
}
