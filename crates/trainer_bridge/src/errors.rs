//! Errors of the bridge and how they become Python exceptions.
//!
//! - An invalid argument (wrong shape, non-finite entry, non-unit quaternion,
//!   bad option) is an [`ArgError`] and raises `ValueError` naming the argument.
//! - A failed simulation step (non-finite joint force, exploded state) is a
//!   [`skeleton::SimError`] and raises `gaitnet.SimulationError`, a subclass of
//!   `RuntimeError`, with the simulator's message.

use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use skeleton::SimError;
use std::fmt;

pyo3::create_exception!(
    gaitnet,
    SimulationError,
    PyRuntimeError,
    "A simulation step failed (non-finite joint force, or the state became non-finite or exploded). \
     Subclass of RuntimeError; the message names the DoF and body concerned. The state is left as it was before the step."
);

/// An invalid argument: which one, and what is wrong with it.
#[derive(Clone, Debug, PartialEq)]
pub struct ArgError {
    /// The Python argument name (`q`, `v`, `tau`, `fext`, ...).
    pub arg: String,
    /// What is wrong, with the offending value.
    pub message: String,
}

impl ArgError {
    /// Builds the error for argument `arg`.
    pub fn new(arg: &str, message: impl Into<String>) -> Self {
        ArgError { arg: arg.to_string(), message: message.into() }
    }
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "argument '{}': {}", self.arg, self.message)
    }
}

impl std::error::Error for ArgError {}

impl From<ArgError> for PyErr {
    fn from(e: ArgError) -> PyErr {
        PyValueError::new_err(e.to_string())
    }
}

/// The failure of a step: a bad argument or a simulation error.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    /// An argument was invalid (raised as `ValueError`).
    Arg(ArgError),
    /// The simulator refused or failed the step (raised as `SimulationError`).
    Sim(SimError),
}

impl From<ArgError> for StepError {
    fn from(e: ArgError) -> Self {
        StepError::Arg(e)
    }
}

impl From<SimError> for StepError {
    fn from(e: SimError) -> Self {
        StepError::Sim(e)
    }
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::Arg(e) => e.fmt(f),
            StepError::Sim(e) => e.fmt(f),
        }
    }
}

impl From<StepError> for PyErr {
    fn from(e: StepError) -> PyErr {
        match e {
            StepError::Arg(a) => a.into(),
            StepError::Sim(s) => SimulationError::new_err(s.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arg_error_names_the_argument() {
        let e = ArgError::new("tau", "has length 3, expected nv = 56");
        assert_eq!(e.to_string(), "argument 'tau': has length 3, expected nv = 56");
    }
}
