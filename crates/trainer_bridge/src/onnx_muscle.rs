//! The Python class `gaitnet.OnnxMuscleNetwork`: an exported muscle
//! regression network run by the Rust network coordinator
//! (`csn_runtime::muscle_net`: the same input packing and sigmoid), so
//! exports can be checked against the framework that trained them.

use csn_runtime::muscle_net::{self, MuscleNetworks, pack_input};
use csn_runtime::onnx::OnnxNetwork;
use numpy::{AllowTypeChange, PyArray2, PyArrayLike2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Mutex;

/// ``OnnxMuscleNetwork(path, n_packed, n_actuated, n_units)``: loads
/// ``path`` through the runtime, checking the muscle-network contract
/// (input ``coordination`` [batch, n_packed + 2 n_actuated], output
/// ``pre_activation`` [batch, n_units], float32); ``ValueError`` names the
/// file and the mismatch.
#[pyclass(module = "gaitnet", name = "OnnxMuscleNetwork")]
pub struct PyOnnxMuscleNetwork {
    nets: Mutex<MuscleNetworks>,
    dims: [usize; 3],
}

#[pymethods]
impl PyOnnxMuscleNetwork {
    #[new]
    fn new(
        path: PathBuf,
        n_packed: usize,
        n_actuated: usize,
        n_units: usize,
    ) -> PyResult<PyOnnxMuscleNetwork> {
        let net = OnnxNetwork::load_named(
            &path,
            muscle_net::INPUT_NAME,
            muscle_net::OUTPUT_NAME,
            n_packed + 2 * n_actuated,
            n_units,
            1,
        )
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let nets = MuscleNetworks::new(vec![Box::new(net)])
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyOnnxMuscleNetwork {
            nets: Mutex::new(nets),
            dims: [n_packed, n_actuated, n_units],
        })
    }

    /// Activations for each row of ``jc_packed`` (rows, n_packed),
    /// ``passive`` and ``tau_des`` (rows, n_actuated), N·m, packed and
    /// evaluated one row at a time as the environment does; returns (rows, n_units) float64.
    fn activations<'py>(
        &mut self,
        py: Python<'py>,
        jc_packed: PyArrayLike2<'py, f64, AllowTypeChange>,
        passive: PyArrayLike2<'py, f64, AllowTypeChange>,
        tau_des: PyArrayLike2<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let [n_packed, n_act, n_units] = self.dims;
        let (jc, fp, tau) = (jc_packed.as_array(), passive.as_array(), tau_des.as_array());
        for (name, a, cols) in [
            ("jc_packed", &jc, n_packed),
            ("passive", &fp, n_act),
            ("tau_des", &tau, n_act),
        ] {
            if a.ncols() != cols || a.nrows() != jc.nrows() {
                return Err(PyValueError::new_err(format!(
                    "argument '{name}': has shape ({}, {}), expected ({}, {cols})",
                    a.nrows(),
                    a.ncols(),
                    jc.nrows()
                )));
            }
        }
        let rows = jc.nrows();
        let mut x = Vec::new();
        let mut out = vec![0.0; rows * n_units];
        let nets = self.nets.get_mut().unwrap_or_else(|p| p.into_inner());
        for (r, a) in out.chunks_mut(n_units).enumerate() {
            pack_input(
                &jc.row(r).to_vec(),
                &fp.row(r).to_vec(),
                &tau.row(r).to_vec(),
                &mut x,
            );
            nets.evaluate_packed(&x, a)
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
        }
        numpy::PyArray1::from_vec(py, out).reshape([rows, n_units])
    }
}
