//! Errors of the bridge and how they become Python exceptions.
//!
//! - An invalid argument (wrong shape, non-finite entry, non-unit quaternion,
//!   bad option) is an [`ArgError`] and raises `ValueError` naming the argument.
//! - A failed simulation step (non-finite joint force, exploded state) is a
//!   [`skeleton::SimError`] and raises `gaitnet.SimulationError`, a subclass of
//!   `RuntimeError`, with the simulator's message.
//! - A failed muscle computation (a non-finite tendon force of an overstretched
//!   path, a singular coordination system) is a [`muscle_sim::MuscleError`]
//!   wrapped in [`MuscleCallError::Muscle`] and raises `gaitnet.SimulationError`
//!   as well.

use muscle_sim::MuscleError;
use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use skeleton::SimError;
use std::fmt;

pyo3::create_exception!(
    gaitnet,
    SimulationError,
    PyRuntimeError,
    "A simulation step failed (non-finite joint force, or the state became non-finite or exploded), \
     or a muscle computation failed (non-finite tendon force of an overstretched path, singular coordination system). \
     Subclass of RuntimeError; the message names the DoF, body or muscle concerned. The state is left as it was before the step."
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
        ArgError {
            arg: arg.to_string(),
            message: message.into(),
        }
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

/// The failure of a muscle computation: a bad argument or a numerical failure.
#[derive(Clone, Debug, PartialEq)]
pub enum MuscleCallError {
    /// An argument was invalid (raised as `ValueError`).
    Arg(ArgError),
    /// The muscle computation failed (raised as `SimulationError`).
    Muscle(MuscleError),
}

impl From<ArgError> for MuscleCallError {
    fn from(e: ArgError) -> Self {
        MuscleCallError::Arg(e)
    }
}

impl From<MuscleError> for MuscleCallError {
    fn from(e: MuscleError) -> Self {
        MuscleCallError::Muscle(e)
    }
}

impl fmt::Display for MuscleCallError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MuscleCallError::Arg(e) => e.fmt(f),
            MuscleCallError::Muscle(e) => e.fmt(f),
        }
    }
}

impl From<MuscleCallError> for PyErr {
    fn from(e: MuscleCallError) -> PyErr {
        match e {
            MuscleCallError::Arg(a) => a.into(),
            MuscleCallError::Muscle(m) => SimulationError::new_err(m.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arg_error_names_the_argument() {
        let e = ArgError::new("tau", "has length 3, expected nv = 56");
        assert_eq!(
            e.to_string(),
            "argument 'tau': has length 3, expected nv = 56"
        );
    }
}
