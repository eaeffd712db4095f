//! The project's own model file format (JSON, versioned).
//!
//! ```json
//! { "format": "gaitnet-model", "version": 1, "gravity": [0, -9.81, 0],
//!   "bodies": [ { "name": "Pelvis", "parent": null, "joint": { "type": "free", ... }, ... } ] }
//! ```
//!
//! Each body entry is a [`BodySpec`]: rotations are row-major 3×3 matrices,
//! lengths in metres, masses in kg, inertias in kg·m² about the centre of
//! mass in the link frame, limits in rad (ball joints: rotation-vector
//! components), gains in N·m/rad and N·m·s/rad. Unknown fields are errors.

use crate::model::{BodySpec, Model, ModelError};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Identifier in the `format` field.
pub const FORMAT: &str = "gaitnet-model";
/// The version this code reads and writes.
pub const VERSION: u32 = 1;

/// The top-level object of a model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Format version, [`VERSION`].
    pub version: u32,
    /// Gravity in world coordinates, m/s².
    pub gravity: [f64; 3],
    /// Bodies, parents first.
    pub bodies: Vec<BodySpec>,
}

impl ModelFile {
    /// The file form of `model`.
    pub fn from_model(model: &Model) -> ModelFile {
        ModelFile {
            format: FORMAT.to_string(),
            version: VERSION,
            gravity: model.gravity.to_array(),
            bodies: model.to_specs(),
        }
    }

    /// Parses file text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<ModelFile, ModelError> {
        let mf: ModelFile = serde_json::from_str(text).map_err(|e| ModelError::File {
            file: file.to_string(),
            message: format!("invalid model file: {e}"),
        })?;
        if mf.format != FORMAT {
            return Err(ModelError::invalid(
                file,
                "model",
                "format",
                format!("expected \"{FORMAT}\", got \"{}\"", mf.format),
            ));
        }
        if mf.version != VERSION {
            return Err(ModelError::invalid(
                file,
                "model",
                "version",
                format!(
                    "unsupported version {} (this build reads {VERSION})",
                    mf.version
                ),
            ));
        }
        Ok(mf)
    }

    /// Builds the model.
    pub fn to_model(&self, file: &str) -> Result<Model, ModelError> {
        Model::from_specs(&self.bodies, DVec3::from_array(self.gravity), file)
    }

    /// Serialises to pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("model files serialise")
    }
}

/// Loads a model from a file: the project's JSON format (`.json`) or a
/// MASS-XML skeleton (`.xml`).
pub fn load_model(path: &Path) -> Result<Model, ModelError> {
    let file = path.display().to_string();
    let is_xml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"));
    if is_xml {
        return crate::mass_xml::load_mass_skeleton(path, &Default::default());
    }
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::File {
        file: file.clone(),
        message: format!("cannot read: {e}"),
    })?;
    ModelFile::parse(&text, &file)?.to_model(&file)
}
