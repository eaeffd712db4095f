//! `gaitnet.load_musculoskeletal`: the project's musculoskeletal model files
//! (skeleton and muscles together), by default the shipped model.

use crate::engine::Engine;
use crate::model::PyModel;
use crate::muscle_engine::MuscleEngine;
use crate::muscles::PyMuscles;
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// Loads a musculoskeletal model file (the project's JSON format, e.g.
/// ``assets/model.json``; ``gaitnet convert`` brings MASS-XML files) and
/// returns ``(Model, Muscles)``. Without ``path``: the shipped model (23
/// bodies, 316 musculotendon units, 72.9 kg, 1.687 m). Raises
/// ``FileNotFoundError`` for a missing file and ``ValueError`` naming the
/// file, entry and field for an invalid one.
#[pyfunction]
#[pyo3(signature = (path = None))]
pub fn load_musculoskeletal(
    py: Python<'_>,
    path: Option<PathBuf>,
) -> PyResult<(PyModel, PyMuscles)> {
    let anatomy = match path {
        Some(path) if !path.exists() => {
            return Err(PyFileNotFoundError::new_err(format!(
                "model file not found: {}",
                path.display()
            )));
        }
        Some(path) => py.detach(|| anatomy::Anatomy::load(&path)),
        None => py.detach(anatomy::Anatomy::shipped),
    }
    .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let skeleton = Arc::new(Engine::new(anatomy.skeleton));
    let muscles = MuscleEngine::new(anatomy.muscles, skeleton.clone());
    Ok((
        PyModel { engine: skeleton },
        PyMuscles::from_engine(muscles),
    ))
}
