//! Files the viewer writes: conditions in the command line's format
//! (`csn_runtime::Conditions::from_json` reads them back), screenshots as
//! PNG, each written atomically (`gait_analysis::output`). The run itself is exported by `Simulation::export` through
//! `gait_analysis` (BVH, animated glTF, report folder).

use crate::error::ViewerError;
use csn_runtime::Conditions;
use std::path::Path;

/// Writes `c` to `path` in the command line's format.
pub fn save_conditions(
    c: &Conditions,
    unit_names: &[String],
    path: &Path,
) -> Result<(), ViewerError> {
    let text = serde_json::to_string_pretty(&c.to_json(unit_names)).map_err(ViewerError::Encode)?;
    Ok(gait_analysis::output::write_atomically(
        path,
        (text + "\n").as_bytes(),
    )?)
}

/// Reads conditions from `path` (errors name the file and entry).
pub fn load_conditions(path: &Path, unit_names: &[String]) -> Result<Conditions, ViewerError> {
    let text = std::fs::read_to_string(path).map_err(|source| ViewerError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(Conditions::from_json(
        &text,
        &path.display().to_string(),
        unit_names,
    )?)
}

/// Writes an RGBA image as PNG.
pub fn save_png(image: &image::RgbaImage, path: &Path) -> Result<(), ViewerError> {
    let mut png = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut png, image::ImageFormat::Png)
        .map_err(|source| ViewerError::Png {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(gait_analysis::output::write_atomically(
        path,
        png.get_ref(),
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditions_round_trip_through_the_cli_format() {
        let a = anatomy::Anatomy::shipped().unwrap();
        let names: Vec<String> = a.muscles.unit_names();
        let mut c = Conditions::healthy(names.len());
        c.stride = 1.1;
        c.body.set("body.shank_l", 0.92).unwrap();
        c.weakness[3] = 0.3;
        c.contracture[7] = 0.8;
        c.footwear.insole[1] = 0.02;
        let dir = std::env::temp_dir().join(format!("viewer-conditions-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.json");
        save_conditions(&c, &names, &path).unwrap();
        assert_eq!(load_conditions(&path, &names).unwrap(), c);
        std::fs::write(&path, r#"{"weakness": {"nope": 0.5}}"#).unwrap();
        let e = load_conditions(&path, &names).unwrap_err().to_string();
        assert!(e.contains("c.json") && e.contains("weakness.nope"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
