//! Policies in ONNX, run by ONNX Runtime through `ort` (library loaded at run time).
//!
//! **Contract, version 1**: one `float32` input named `obs` of shape
//! `[batch, n_in]` (batch dynamic or 1), one `float32` output named `action`
//! of shape `[batch, n_out]`; any observation normalisation is inside the
//! graph. [`OnnxNetwork::load`] checks names, element types and dims and
//! names the file and the expected and actual values on a mismatch.
//! Muscle networks follow the same rules with their own tensor names
//! ([`crate::muscle_net`], loaded by [`OnnxNetwork::load_named`]).
//!
//! **Int8 networks** (`python_train/gaitnet_train/quantize.py`, export with
//! `--quantize int8`: ONNX Runtime's dynamic quantisation, int8 weights,
//! float32 normalisation, input and output) follow the same contract and load
//! unchanged, except that a file whose int8 weights leave the 7-bit range is
//! refused on x86-64 CPUs without VNNI, whose kernels would saturate
//! ([`crate::int8_weights`]); the session's default graph optimisation (ONNX Runtime's "all";
//! "extended" or above is needed) fuses each quantised layer into one
//! `DynamicQuantizeMatMul` kernel. Activations are quantised per call from
//! the call's own range, so a row's output depends on its batch; this runtime
//! evaluates one row at a time. On 300 random normalised states the int8
//! action of a 3 × 512 policy differs from the float32 one by at most 1.5 %
//! (RMS 0.34 %) of each action dimension's range (random weights,
//! tests/python/test_quantize.py; the trained torque-mode π⁰ of
//! `python_train/runs`: 1.4 %, RMS 0.27 %), and this runtime's int8 output
//! equals onnxruntime's in Python to 1e-5.
//!
//! The runtime library is the one of the PyPI wheel `onnxruntime`
//! (`onnxruntime/capi/libonnxruntime.so.<version>`, there is no unversioned
//! name): taken from `ORT_DYLIB_PATH`, else searched in the project's `.venv`.

use crate::csn::{Network, NetworkError};
use crate::int8_weights::{self, Int8Kernels};
use ort::session::Session;
use ort::value::{TensorRef, ValueType};
use std::path::Path;
use std::sync::{Mutex, OnceLock};
use thiserror::Error;

/// Version of the input/output contract this runtime checks.
pub const CONTRACT_VERSION: u32 = 1;
/// Name of the input tensor.
pub const INPUT_NAME: &str = "obs";
/// Name of the output tensor.
pub const OUTPUT_NAME: &str = "action";

/// Errors loading or running an ONNX network.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum OnnxError {
    /// The ONNX Runtime library is missing or failed to load.
    #[error("ONNX Runtime: {0}")]
    Runtime(String),
    /// The file is unreadable or not a valid model.
    #[error("{file}: {message}")]
    File {
        /// Model file.
        file: String,
        /// What went wrong.
        message: String,
    },
    /// The model does not follow the contract.
    #[error("{file}: {what}: expected {expected}, got {actual}")]
    Contract {
        /// Model file.
        file: String,
        /// Which part of the contract.
        what: String,
        /// What the contract requires.
        expected: String,
        /// What the file has.
        actual: String,
    },
}

fn environment() -> Result<&'static ort::environment::Environment, OnnxError> {
    static ENV: OnceLock<Result<ort::environment::Environment, OnnxError>> = OnceLock::new();
    ENV.get_or_init(|| {
        let lib =
            crate::data::onnx_runtime_library().map_err(|e| OnnxError::Runtime(e.to_string()))?;
        ort::init_from(&lib)
            .map_err(|e| OnnxError::Runtime(format!("{}: {e}", lib.display())))?
            .with_name("gaitnet")
            .build()
            .map_err(|e| OnnxError::Runtime(e.to_string()))
    })
    .as_ref()
    .map_err(Clone::clone)
}

/// True when the ONNX Runtime library can be found and loaded.
pub fn runtime_available() -> Result<(), OnnxError> {
    environment().map(|_| ())
}

/// An ONNX network following the contract, evaluated one input at a time.
pub struct OnnxNetwork {
    session: Mutex<Session>,
    file: String,
    input: &'static str,
    output: &'static str,
    n_in: usize,
    n_out: usize,
}

fn tensor_dims(file: &str, what: &str, t: &ValueType) -> Result<Vec<i64>, OnnxError> {
    match t {
        ValueType::Tensor { ty, shape, .. } => {
            if *ty != ort::value::TensorElementType::Float32 {
                return Err(OnnxError::Contract {
                    file: file.into(),
                    what: format!("{what} element type"),
                    expected: "float32".into(),
                    actual: format!("{ty:?}"),
                });
            }
            Ok(shape.to_vec())
        }
        other => Err(OnnxError::Contract {
            file: file.into(),
            what: what.into(),
            expected: "a tensor".into(),
            actual: format!("{other:?}"),
        }),
    }
}

impl OnnxNetwork {
    /// Loads `path` and checks it against the contract with `n_in` inputs and
    /// `n_out` outputs; `threads` intra-op threads (1 where many environments
    /// run in parallel, more for a single interactive simulation).
    pub fn load(
        path: &Path,
        n_in: usize,
        n_out: usize,
        threads: usize,
    ) -> Result<OnnxNetwork, OnnxError> {
        OnnxNetwork::load_named(path, INPUT_NAME, OUTPUT_NAME, n_in, n_out, threads)
    }

    /// As [`OnnxNetwork::load`], with the input tensor named `input` and the output `output`.
    pub fn load_named(
        path: &Path,
        input: &'static str,
        output: &'static str,
        n_in: usize,
        n_out: usize,
        threads: usize,
    ) -> Result<OnnxNetwork, OnnxError> {
        let file = path.display().to_string();
        let env = environment()?;
        let ferr = |e: ort::Error| OnnxError::File {
            file: file.clone(),
            message: e.to_string(),
        };
        let bytes = std::fs::read(path).map_err(|e| OnnxError::File {
            file: file.clone(),
            message: e.to_string(),
        })?;
        int8_weights::check(&bytes, Int8Kernels::detect()).map_err(|e| OnnxError::File {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let session = Session::builder(env)
            .map_err(ferr)?
            .with_intra_threads(threads.max(1))
            .map_err(|e| ferr(e.into()))?
            .commit_from_file(path)
            .map_err(ferr)?;
        let contract = |what: &str, expected: String, actual: String| OnnxError::Contract {
            file: file.clone(),
            what: what.into(),
            expected,
            actual,
        };
        let names = |outlets: &[ort::value::Outlet]| {
            outlets
                .iter()
                .map(|o| o.name().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        };
        if session.inputs().len() != 1 || session.inputs()[0].name() != input {
            return Err(contract(
                "inputs",
                format!("one input named `{input}`"),
                names(session.inputs()),
            ));
        }
        if session.outputs().len() != 1 || session.outputs()[0].name() != output {
            return Err(contract(
                "outputs",
                format!("one output named `{output}`"),
                names(session.outputs()),
            ));
        }
        for (what, outlet, n) in [
            (format!("input `{input}` dims"), &session.inputs()[0], n_in),
            (
                format!("output `{output}` dims"),
                &session.outputs()[0],
                n_out,
            ),
        ] {
            let dims = tensor_dims(&file, &what, outlet.dtype())?;
            let ok = dims.len() == 2 && (dims[0] == -1 || dims[0] == 1) && dims[1] == n as i64;
            if !ok {
                return Err(contract(
                    &what,
                    format!("[batch, {n}]"),
                    format!("{dims:?}"),
                ));
            }
        }
        Ok(OnnxNetwork {
            session: Mutex::new(session),
            file,
            input,
            output,
            n_in,
            n_out,
        })
    }

    /// The model file.
    pub fn file(&self) -> &str {
        &self.file
    }
}

impl Network for OnnxNetwork {
    fn input_dim(&self) -> usize {
        self.n_in
    }

    fn output_dim(&self) -> usize {
        self.n_out
    }

    fn forward(&mut self, input: &[f64]) -> Result<Vec<f64>, NetworkError> {
        let file = &self.file;
        let shape = |what, got, expected| NetworkError::Shape {
            network: file.clone(),
            what,
            got,
            expected,
        };
        let runtime = |what| {
            move |source| NetworkError::Runtime {
                network: file.clone(),
                what,
                source,
            }
        };
        if input.len() != self.n_in {
            return Err(shape("input", input.len(), self.n_in));
        }
        let x: Vec<f32> = input.iter().map(|v| *v as f32).collect();
        let session = self
            .session
            .get_mut()
            .map_err(|_| NetworkError::Poisoned("session"))?;
        let tensor = TensorRef::from_array_view(([1usize, self.n_in], x.as_slice()))
            .map_err(runtime("cannot make the input tensor"))?;
        let outputs = session
            .run(ort::inputs![self.input => tensor])
            .map_err(runtime("cannot run the network"))?;
        let (_, y) = outputs[self.output]
            .try_extract_tensor::<f32>()
            .map_err(runtime("cannot read the output tensor"))?;
        if y.len() != self.n_out {
            return Err(shape("output", y.len(), self.n_out));
        }
        Ok(y.iter().map(|v| *v as f64).collect())
    }
}
