//! The crate's error type. Every variant says where the problem is: the file,
//! line, element and attribute for bad muscle descriptions, the muscle and
//! value for bad conditions, the argument for wrongly sized inputs.

use thiserror::Error;

/// Errors of building, loading, configuring or evaluating muscles.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MuscleError {
    /// The file could not be read or is not well-formed XML.
    #[error("{file}: {message}")]
    File {
        /// File name.
        file: String,
        /// What went wrong.
        message: String,
    },
    /// A value in a muscle description is missing or invalid.
    #[error("{}: {element}: attribute `{attribute}`: {message}", location(.file, *.line))]
    Invalid {
        /// File the description came from (`<memory>` for specs built in code).
        file: String,
        /// 1-based line in the file, when known.
        line: Option<u32>,
        /// The element concerned, e.g. `Unit 'L_Soleus' / Waypoint #2`.
        element: String,
        /// The attribute (or spec field) concerned.
        attribute: String,
        /// What is wrong, with the offending value.
        message: String,
    },
    /// A condition (weakness or contracture) is outside its admissible range.
    #[error("muscle '{muscle}': {parameter} {value} is outside {range}")]
    Condition {
        /// Muscle name.
        muscle: String,
        /// `weakness` or `contracture`.
        parameter: &'static str,
        /// The rejected value.
        value: f64,
        /// The admissible range, as text.
        range: &'static str,
    },
    /// An input has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    Shape {
        /// Which argument.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The expected length.
        expected: usize,
    },
    /// An input value is NaN, infinite or outside its range.
    #[error("{what}[{index}] = {value} is invalid: {reason}")]
    Value {
        /// Which argument.
        what: &'static str,
        /// Index of the entry.
        index: usize,
        /// The value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A call was made out of order or with inconsistent options.
    #[error("{0}")]
    Usage(String),
}

fn location(file: &str, line: Option<u32>) -> String {
    match line {
        Some(l) => format!("{file}:{l}"),
        None => file.to_string(),
    }
}
