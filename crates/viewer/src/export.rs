//! Files the viewer writes: conditions in the command line's format
//! (`csn_runtime::Conditions::from_json` reads them back), screenshots as
//! PNG. The run itself is exported by `Simulation::export` through
//! `gait_analysis` (BVH, animated glTF, report folder).

use anatomy::BODY_PARAMETERS;
use csn_runtime::Conditions;
use serde_json::{Map, Value, json};
use std::path::Path;

/// Conditions as JSON naming only what differs from healthy (the format of `gaitnet simulate --conditions`).
pub fn conditions_json(c: &Conditions, unit_names: &[String]) -> Value {
    let mut out = Map::new();
    let mut gait = Map::new();
    for (name, v) in [("stride", c.stride), ("cadence", c.cadence)] {
        if v != 1.0 {
            gait.insert(name.into(), json!(v));
        }
    }
    let body: Map<String, Value> = BODY_PARAMETERS.iter().zip(c.body.values).filter(|(_, v)| *v != 1.0).map(|(p, v)| (p.name.trim_start_matches("body.").to_string(), json!(v))).collect();
    let units = |values: &[f64]| -> Map<String, Value> { unit_names.iter().zip(values).filter(|(_, v)| **v != 1.0).map(|(n, v)| (n.clone(), json!(v))).collect() };
    for (key, section) in [("gait", gait), ("body", body), ("weakness", units(&c.weakness)), ("contracture", units(&c.contracture))] {
        if !section.is_empty() {
            out.insert(key.into(), Value::Object(section));
        }
    }
    Value::Object(out)
}

/// Writes `c` to `path` in the command line's format.
pub fn save_conditions(c: &Conditions, unit_names: &[String], path: &Path) -> Result<(), String> {
    let text = serde_json::to_string_pretty(&conditions_json(c, unit_names)).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("{}: cannot write: {e}", path.display()))
}

/// Reads conditions from `path` (errors name the file and entry).
pub fn load_conditions(path: &Path, unit_names: &[String]) -> Result<Conditions, String> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
    Conditions::from_json(&text, &file, unit_names).map_err(|e| e.to_string())
}

/// Writes an RGBA image as PNG.
pub fn save_png(image: &image::RgbaImage, path: &Path) -> Result<(), String> {
    image.save_with_format(path, image::ImageFormat::Png).map_err(|e| format!("{}: cannot write PNG: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditions_round_trip_through_the_cli_format() {
        let a = anatomy::Anatomy::shipped().unwrap();
        let names: Vec<String> = a.muscles.units().iter().map(|u| u.name.clone()).collect();
        let mut c = Conditions::healthy(names.len());
        c.stride = 1.1;
        c.body.set("body.shank_l", 0.92).unwrap();
        c.weakness[3] = 0.3;
        c.contracture[7] = 0.8;
        let v = conditions_json(&c, &names);
        assert_eq!(v["body"]["shank_l"], json!(0.92));
        assert!(v.get("gait").unwrap().get("cadence").is_none());
        let dir = std::env::temp_dir().join(format!("viewer-conditions-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.json");
        save_conditions(&c, &names, &path).unwrap();
        assert_eq!(load_conditions(&path, &names).unwrap(), c);
        std::fs::write(&path, r#"{"weakness": {"nope": 0.5}}"#).unwrap();
        let e = load_conditions(&path, &names).unwrap_err();
        assert!(e.contains("c.json") && e.contains("weakness.nope"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
