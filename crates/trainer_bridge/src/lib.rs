//! # trainer_bridge — the `gaitnet` Python module
//!
//! Python bindings (pyo3 + numpy, built with maturin) to the [`skeleton`]
//! dynamics crate and the [`muscle_sim`] muscle layer, for training and for
//! cross-checking against other libraries. Module layout:
//!
//! - [`model`]: the `gaitnet.Model` class (loading, properties, stateless
//!   dynamics: `fk`, `fk_velocity`, `aba`, `rnea`, `crba`, `stable_pd`,
//!   `center_of_mass`, `step`, `mirror`);
//! - [`simulator`]: the `gaitnet.Simulator` class (state stepped in place);
//! - [`muscles`]: the `gaitnet.Muscles` class (MASS muscle files, forces,
//!   coordination data J^c/F^p/s_joint, the coordination QP, energy);
//! - [`musculoskeletal`]: `gaitnet.load_musculoskeletal()`, the project's
//!   model files (default: the shipped model) as a `Model` and its `Muscles`;
//! - [`vec_env`]: the `gaitnet.VecEnv` class, a batch of GaitNet environments
//!   stepped in parallel with the GIL released (engine: [`batch`], its
//!   configuration: [`batch_config`]);
//! - [`onnx_policy`]: the `gaitnet.OnnxPolicy` class, an ONNX policy run by
//!   the Rust runtime (to check exports against the trainer);
//! - [`onnx_muscle`]: the `gaitnet.OnnxMuscleNetwork` class, an exported
//!   muscle network run by the Rust network coordinator;
//! - [`description`]: `Model.description()`, the per-body dicts;
//! - [`engine`]: the validated operations, independent of Python;
//! - [`muscle_engine`]: the validated muscle operations, independent of Python;
//! - [`args`]: argument shape and finiteness checks;
//! - [`convert`]: numpy ⇄ Rust array conversions;
//! - [`errors`]: error types and their Python exceptions.
//!
//! Conventions are the skeleton crate's (y up, +z forward, x left; free-root
//! `q` = world position + quaternion (x, y, z, w), `v` = body-frame linear
//! then angular velocity; spatial vectors `[angular; linear]`).

pub mod args;
pub mod batch;
pub mod batch_config;
pub mod convert;
pub mod description;
pub mod engine;
pub mod errors;
pub mod model;
pub mod muscle_engine;
pub mod muscles;
pub mod musculoskeletal;
pub mod onnx_muscle;
pub mod onnx_policy;
pub mod simulator;
pub mod vec_env;

use pyo3::prelude::*;

/// Articulated rigid-body dynamics of the Generative GaitNet simulator
/// (Rust ``skeleton`` crate) with numpy arrays.
///
/// Classes: ``Model`` (immutable model and stateless dynamics), ``Simulator``
/// (stateful stepping), ``Muscles`` (musculotendon units of a ``Model``:
/// forces, coordination data and the coordination QP); ``load_musculoskeletal()``
/// returns the shipped model as ``(Model, Muscles)``; ``VecEnv`` (parallel
/// GaitNet environments for training), ``OnnxPolicy`` (an exported policy
/// run by the Rust runtime), ``OnnxMuscleNetwork`` (an exported muscle
/// network run by the Rust network coordinator). Exceptions: ``SimulationError`` (a ``RuntimeError``).
/// SI units; y up, +z forward, x to the subject's left; see ``Model`` for the
/// ``q``/``v`` layouts and frames.
#[pymodule]
fn gaitnet(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::PyModel>()?;
    m.add_class::<simulator::Simulator>()?;
    m.add_class::<muscles::PyMuscles>()?;
    m.add_class::<vec_env::PyVecEnv>()?;
    m.add_class::<onnx_policy::PyOnnxPolicy>()?;
    m.add_class::<onnx_muscle::PyOnnxMuscleNetwork>()?;
    m.add_function(wrap_pyfunction!(musculoskeletal::load_musculoskeletal, m)?)?;
    m.add(
        "SimulationError",
        m.py().get_type::<errors::SimulationError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DEFAULT_TIME_STEP", 1.0 / 480.0)?;
    // The CPU's int8 kernels as csn_runtime::int8_weights sees them: `vnni`,
    // `saturating_pairs` (x86-64 without VNNI: full-range int8 weights refused) or `other`.
    m.add(
        "INT8_KERNELS",
        csn_runtime::int8_weights::Int8Kernels::detect().name(),
    )?;
    Ok(())
}
