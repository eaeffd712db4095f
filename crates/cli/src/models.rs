//! Where the command finds models.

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
pub fn load_or_default(path: Option<&Path>) -> Result<(Model, String), String> {
    match path {
        Some(p) => Ok((
            load_model(p).map_err(|e| e.to_string())?,
            p.display().to_string(),
        )),
        None => match shared_gaitnet_skeleton() {
            Some(p) => Ok((
                load_model(&p).map_err(|e| e.to_string())?,
                p.display().to_string(),
            )),
            None => Ok((builtin::humanoid(), "built-in humanoid".to_string())),
        },
    }
}

/// Loads a musculoskeletal model for `gaitnet model`: a model file path, the
/// word `gaitnet` for the GaitNet MASS files of the shared reference folder
/// (converted in memory), or, when `None`, the shipped `assets/model.json`.
/// Returns the model and a label for reports.
pub fn load_anatomy(arg: Option<&str>) -> Result<(Anatomy, String), String> {
    match arg {
        None => Ok((
            Anatomy::shipped().map_err(|e| e.to_string())?,
            "shipped model".to_string(),
        )),
        Some("gaitnet") => {
            let (Some(s), Some(m)) = (shared_gaitnet_skeleton(), shared_gaitnet_muscles()) else {
                return Err("the GaitNet files (shared/anchors/gaitnet) are not present".into());
            };
            let file = anatomy_builder::convert::convert_mass(&s, &m).map_err(|e| e.to_string())?;
            Ok((
                Anatomy::from_file(file, &m.display().to_string()).map_err(|e| e.to_string())?,
                "GaitNet".to_string(),
            ))
        }
        Some(p) => Ok((
            Anatomy::load(Path::new(p)).map_err(|e| e.to_string())?,
            p.to_string(),
        )),
    }
}
