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
    /// A condition or body parameter is outside its range (the error names it).
    #[error("parameter `{name}` = {value} is outside [{lo}, {hi}]")]
    Parameter {
        /// Stable name, e.g. `body.thigh_l`.
        name: String,
        /// The rejected value.
        value: f64,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// No condition or body parameter has this name.
    #[error("unknown parameter `{0}`")]
    UnknownParameter(String),
    /// The reference gait cycle (the retargeting poses) could not be generated.
    #[error(transparent)]
    Gait(#[from] motion::reference_gait::GaitError),
    /// A function annotation is not of the form `"joint: action"` or
    /// `"joint: action [lo, hi]"`.
    #[error("'{text}': {problem}")]
    Annotation {
        /// The annotation.
        text: String,
        /// What is wrong with its form.
        problem: &'static str,
    },
    /// A function annotation names a joint the vocabulary lacks.
    #[error("unknown joint '{0}' (known: {known})", known = crate::functions::known_joints())]
    UnknownJoint(String),
    /// A function annotation names an action its joint lacks.
    #[error("unknown action '{action}' of the {} (known: {})", joint.name, crate::functions::known_actions(joint))]
    UnknownAction {
        /// The joint named.
        joint: &'static crate::functions::Joint,
        /// The action named.
        action: String,
    },
    /// The skeleton has no body of this name.
    #[error("the skeleton has no body '{0}'")]
    NoBody(String),
}

impl AnatomyError {
    /// An invalid value in a model: the file, the entry (body or muscle) and the field named.
    pub fn invalid(
        file: &str,
        entry: impl Into<String>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        AnatomyError::Model(skeleton::ModelError::Invalid {
            file: file.to_string(),
            entry: entry.into(),
            field: field.into(),
            message: message.into(),
        })
    }

    /// A file that cannot be read or written, or a problem with it as a whole.
    pub fn file(file: &str, message: impl Into<String>) -> Self {
        AnatomyError::Model(skeleton::ModelError::File {
            file: file.to_string(),
            message: message.into(),
        })
    }
}
