//! The crate's error type. Every variant names where the problem is: the
//! file, the entry (body or muscle) and the field.

use thiserror::Error;

/// Errors of reading, converting or building a musculoskeletal model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnatomyError {
    /// The file could not be read or is not valid JSON of the schema.
    #[error("{file}: {message}")]
    File {
        /// File name (`<memory>` for text not read from a file).
        file: String,
        /// What went wrong (for JSON errors: line, column and the field serde names).
        message: String,
    },
    /// A value in the file is invalid.
    #[error("{file}: {entry}: field `{field}`: {message}")]
    Invalid {
        /// File name.
        file: String,
        /// The entry concerned, e.g. `muscle 'R_soleus_1'` or `model`.
        entry: String,
        /// The field concerned, e.g. `waypoints[1].body`.
        field: String,
        /// What is wrong, with the offending value.
        message: String,
    },
    /// The skeleton part is invalid (the error names file, body and field).
    #[error(transparent)]
    Skeleton(#[from] skeleton::ModelError),
    /// The muscle part is invalid (the error names file, unit and attribute).
    #[error(transparent)]
    Muscle(#[from] muscle_sim::MuscleError),
}

impl AnatomyError {
    pub(crate) fn invalid(file: &str, entry: impl Into<String>, field: impl Into<String>, message: impl Into<String>) -> Self {
        AnatomyError::Invalid { file: file.to_string(), entry: entry.into(), field: field.into(), message: message.into() }
    }
}
