//! Validated array arguments, independent of Python.
//!
//! An [`Arg`] is a named, row-major `f64` array with its shape, as received
//! from Python (see [`crate::convert`]). Its methods check the shape and the
//! finiteness of the entries and return [`ArgError`]s naming the argument.

use crate::errors::ArgError;

/// A named input array: row-major data and its shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    /// The Python argument name, for messages.
    pub name: &'static str,
    /// Row-major entries.
    pub data: Vec<f64>,
    /// Shape (empty for a scalar).
    pub shape: Vec<usize>,
}

/// Formats a shape like numpy: `(3,)`, `(23, 6)`.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        s => format!(
            "({})",
            s.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

impl Arg {
    /// A one-dimensional argument.
    pub fn vector(name: &'static str, data: Vec<f64>) -> Arg {
        let shape = vec![data.len()];
        Arg { name, data, shape }
    }

    /// An error about this argument.
    pub fn error(&self, message: impl Into<String>) -> ArgError {
        ArgError::new(self.name, message)
    }

    /// Checks the shape exactly; `what` explains the expected sizes (e.g. `"nv"`).
    pub fn expect_shape(&self, shape: &[usize], what: &str) -> Result<&[f64], ArgError> {
        if self.shape != shape {
            return Err(self.error(format!(
                "has shape {}, expected {} ({what})",
                shape_str(&self.shape),
                shape_str(shape)
            )));
        }
        Ok(&self.data)
    }

    /// Checks that every entry is finite; `label(i)` names entry `i` (flat index) in the message.
    pub fn expect_finite(&self, label: impl Fn(usize) -> String) -> Result<(), ArgError> {
        match self.data.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(self.error(format!(
                "{} is {} (entries must be finite)",
                label(i),
                self.data[i]
            ))),
            None => Ok(()),
        }
    }

    /// A finite vector of length `n`.
    pub fn finite_vector(&self, n: usize, what: &str) -> Result<&[f64], ArgError> {
        self.expect_shape(&[n], what)?;
        self.expect_finite(|i| format!("entry {i}"))?;
        Ok(&self.data)
    }

    /// The multi-index of flat entry `i`, e.g. `[3, 5]`.
    pub fn index_str(&self, i: usize) -> String {
        let mut idx = vec![0; self.shape.len()];
        let mut r = i;
        for (k, d) in self.shape.iter().enumerate().rev() {
            if *d > 0 {
                idx[k] = r % d;
                r /= d;
            }
        }
        format!(
            "[{}]",
            idx.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// Checks a scalar argument is finite and strictly positive.
pub fn positive(name: &str, x: f64) -> Result<f64, ArgError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(ArgError::new(
            name,
            format!("must be finite and > 0, got {x}"),
        ))
    }
}

/// Checks a scalar argument is finite and non-negative.
pub fn non_negative(name: &str, x: f64) -> Result<f64, ArgError> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(ArgError::new(
            name,
            format!("must be finite and >= 0, got {x}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_and_finiteness_messages() {
        let a = Arg::vector("v", vec![0.0, f64::NAN, 1.0]);
        assert_eq!(
            a.finite_vector(4, "nv").unwrap_err().to_string(),
            "argument 'v': has shape (3,), expected (4,) (nv)"
        );
        assert_eq!(
            a.finite_vector(3, "nv").unwrap_err().to_string(),
            "argument 'v': entry 1 is NaN (entries must be finite)"
        );
        let m = Arg {
            name: "fext",
            data: vec![0.0; 6],
            shape: vec![2, 3],
        };
        assert_eq!(m.index_str(4), "[1, 1]");
        assert!(
            Arg::vector("q", vec![1.0, 2.0])
                .finite_vector(2, "nq")
                .is_ok()
        );
    }

    #[test]
    fn scalars() {
        assert!(positive("h", 0.0).is_err());
        assert!(positive("h", f64::NAN).is_err());
        assert_eq!(positive("h", 0.5), Ok(0.5));
        assert!(non_negative("max_angle", -1.0).is_err());
        assert_eq!(non_negative("max_angle", 0.0), Ok(0.0));
    }
}
