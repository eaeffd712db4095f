//! Conversions between Python objects and the bridge's arrays.
//!
//! Inputs: anything `numpy.asarray(x, dtype=float64)` accepts (arrays of any
//! float or integer dtype, lists, tuples) becomes an [`Arg`]; the shape is
//! checked later by the operation that uses it. Outputs are fresh,
//! C-contiguous `float64` numpy arrays owned by the caller.

use crate::args::Arg;
use numpy::ndarray::IxDyn;
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArray3, PyArrayLike, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Reads argument `name` as a float64 array.
pub fn arg(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Arg> {
    let arr: PyArrayLike<'_, f64, IxDyn, AllowTypeChange> = obj.extract().map_err(|e: PyErr| {
        PyValueError::new_err(format!(
            "argument '{name}': cannot be read as a float64 array: {e}"
        ))
    })?;
    let view = arr.as_array();
    Ok(Arg {
        name,
        shape: view.shape().to_vec(),
        data: view.iter().copied().collect(),
    })
}

/// Reads an optional argument (`None` stays `None`).
pub fn opt_arg(obj: Option<&Bound<'_, PyAny>>, name: &'static str) -> PyResult<Option<Arg>> {
    match obj {
        Some(o) if !o.is_none() => Ok(Some(arg(o, name)?)),
        _ => Ok(None),
    }
}

/// A 1-D array.
pub fn array1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// A 2-D array of shape (rows, cols) from row-major data.
pub fn array2<'py>(
    py: Python<'py>,
    v: Vec<f64>,
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_vec(py, v).reshape([rows, cols])
}

/// A 3-D array of shape (a, b, c) from row-major data.
pub fn array3<'py>(
    py: Python<'py>,
    v: Vec<f64>,
    a: usize,
    b: usize,
    c: usize,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    PyArray1::from_vec(py, v).reshape([a, b, c])
}
