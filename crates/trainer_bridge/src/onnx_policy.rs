//! The Python class `gaitnet.OnnxPolicy`: an ONNX policy run by the Rust
//! runtime (`csn_runtime::onnx`), so exported networks can be checked
//! against the framework that trained them.

use csn_runtime::csn::Network;
use csn_runtime::onnx::OnnxNetwork;
use numpy::{AllowTypeChange, PyArray2, PyArrayLike2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Mutex;

/// ``OnnxPolicy(path, n_in, n_out)``: loads ``path`` through the runtime,
/// checking the contract (input ``obs`` [batch, n_in], output ``action``
/// [batch, n_out], float32); ``ValueError`` names the file and the mismatch.
#[pyclass(module = "gaitnet", name = "OnnxPolicy")]
pub struct PyOnnxPolicy {
    net: Mutex<OnnxNetwork>,
    n_in: usize,
    n_out: usize,
}

#[pymethods]
impl PyOnnxPolicy {
    #[new]
    fn new(path: PathBuf, n_in: usize, n_out: usize) -> PyResult<PyOnnxPolicy> {
        let net = OnnxNetwork::load(&path, n_in, n_out, 1)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyOnnxPolicy {
            net: Mutex::new(net),
            n_in,
            n_out,
        })
    }

    /// Evaluates the network on each row of ``obs`` (rows, n_in), one row at
    /// a time as the runtime does in a cascade; returns (rows, n_out) float64.
    fn forward<'py>(
        &mut self,
        py: Python<'py>,
        obs: PyArrayLike2<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = obs.as_array();
        if x.ncols() != self.n_in {
            return Err(PyValueError::new_err(format!(
                "argument 'obs': has {} columns, expected n_in = {}",
                x.ncols(),
                self.n_in
            )));
        }
        let rows: Vec<Vec<f64>> = x.rows().into_iter().map(|r| r.to_vec()).collect();
        let net = self.net.get_mut().unwrap_or_else(|p| p.into_inner());
        let out: Vec<f64> = py
            .detach(|| {
                rows.iter()
                    .map(|r| net.forward(r))
                    .collect::<Result<Vec<_>, _>>()
            })
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .concat();
        numpy::PyArray1::from_vec(py, out).reshape([rows.len(), self.n_out])
    }
}
