//! Where the command finds models.

use crate::error::CliError;
use anatomy::Anatomy;
use skeleton::{Model, builtin, load_model};
use std::path::{Path, PathBuf};

/// The GaitNet reference skeleton in the shared reference folder, searched
/// next to the working directory and next to the source checkout.
pub fn shared_gaitnet_skeleton() -> Option<PathBuf> {
    shared_gaitnet_file("skeleton_v11.xml")
}

/// The GaitNet reference muscles (304 units), searched like [`shared_gaitnet_skeleton`].
pub fn shared_gaitnet_muscles() -> Option<PathBuf> {
    shared_gaitnet_file("muscle_v6.xml")
}

fn shared_gaitnet_file(name: &str) -> Option<PathBuf> {
    let rel = Path::new("shared/anchors/gaitnet").join(name);
    let candidates = [
        PathBuf::from("..").join(&rel),
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../..")
            .join(&rel),
    ];
    candidates.into_iter().find(|p| p.exists())
}

/// Loads `path` (MASS XML or the project's JSON), or the default: the
/// GaitNet skeleton when the shared folder is present, else the built-in humanoid.
/// Returns the model and a label for reports.
pub fn load_or_default(path: Option<&Path>) -> Result<(Model, String), CliError> {
    match path {
        Some(p) => Ok((load_model(p)?, p.display().to_string())),
        None => match shared_gaitnet_skeleton() {
            Some(p) => Ok((load_model(&p)?, p.display().to_string())),
            None => Ok((builtin::humanoid(), "built-in humanoid".to_string())),
        },
    }
}

/// Loads a musculoskeletal model for `gaitnet model`: a model file path, the
/// word `gaitnet` for the GaitNet MASS files of the shared reference folder
/// (converted in memory), or, when `None`, the shipped `assets/model.json`.
/// Returns the model and a label for reports.
pub fn load_anatomy(arg: Option<&str>) -> Result<(Anatomy, String), CliError> {
    match arg {
        None => Ok((Anatomy::shipped()?, "shipped model".to_string())),
        Some("gaitnet") => {
            let (Some(s), Some(m)) = (shared_gaitnet_skeleton(), shared_gaitnet_muscles()) else {
                return Err(CliError::NoGaitnetFiles);
            };
            let file = anatomy_builder::convert::convert_mass(&s, &m)?;
            Ok((
                Anatomy::from_file(file, &m.display().to_string())?,
                "GaitNet".to_string(),
            ))
        }
        Some(p) => Ok((Anatomy::load(Path::new(p))?, p.to_string())),
    }
}
