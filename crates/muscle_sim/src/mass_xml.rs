//! Importer for muscle files in the MASS / Generative GaitNet XML format.
//!
//! ```xml
//! <Muscle>
//!   <Unit name="L_Soleus" f0="..." lm="..." lt="..." pen_angle="..." lmax="..." type1_fraction="...">
//!     <Waypoint body="TibiaL" p="x y z"/>
//!     ...
//!   </Unit>
//! </Muscle>
//! ```
//!
//! `f0` is the maximal isometric force (N); `lm` and `lt` are the optimal fibre
//! and tendon slack lengths as fractions of the zero-pose path length;
//! `pen_angle` is the pennation angle in radians (optional, default 0; the
//! GaitNet law ignores it); `type1_fraction` the slow-twitch fraction
//! (optional, default 0.5); `lmax` (the original's optional length-limit
//! constraint, off in every shipped configuration) is checked to be a number
//! and otherwise ignored. Waypoint positions are world coordinates at the
//! skeleton's zero pose, origin first. Errors name the file, the line, the
//! element and the attribute.

use crate::error::MuscleError;
use crate::model::{MuscleModel, MuscleOptions, MuscleSpec, WaypointSpec};
use glam::DVec3;
use skeleton::Model;
use std::path::Path;

/// Loads a MASS muscle file and builds its model against `skeleton`.
pub fn load_mass_muscles(
    path: &Path,
    skeleton: &Model,
    options: MuscleOptions,
) -> Result<MuscleModel, MuscleError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| MuscleError::File {
        file: file.clone(),
        message: format!("cannot read: {e}"),
    })?;
    let specs = parse_mass_muscles(&text, &file)?;
    MuscleModel::new(skeleton, &specs, options, &file)
}

/// Parses MASS muscle XML text into unit descriptions; `file` names it in errors.
/// Value checks that need the skeleton (body names) happen in [`MuscleModel::new`].
pub fn parse_mass_muscles(text: &str, file: &str) -> Result<Vec<MuscleSpec>, MuscleError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| MuscleError::File {
        file: file.to_string(),
        message: format!("XML error: {e}"),
    })?;
    // 1-based line of a node (text_pos_at rescans the text on every call).
    let newlines: Vec<usize> = text.match_indices('\n').map(|(i, _)| i).collect();
    let line = |n: roxmltree::Node| (newlines.partition_point(|&p| p < n.range().start) + 1) as u32;
    let err = |n: roxmltree::Node, element: &str, attribute: &str, message: String| {
        MuscleError::Invalid {
            file: file.to_string(),
            line: Some(line(n)),
            element: element.to_string(),
            attribute: attribute.to_string(),
            message,
        }
    };
    let root = doc.root_element();
    if !root.has_tag_name("Muscle") {
        return Err(err(
            root,
            &format!("<{}>", root.tag_name().name()),
            "",
            "the root element must be <Muscle>".into(),
        ));
    }
    let number = |n: roxmltree::Node, element: &str, attr: &str| -> Result<f64, MuscleError> {
        let t = n
            .attribute(attr)
            .ok_or_else(|| err(n, element, attr, "missing attribute".into()))?;
        let v: f64 = t
            .trim()
            .parse()
            .map_err(|_| err(n, element, attr, format!("'{t}' is not a number")))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(err(n, element, attr, format!("non-finite value '{t}'")))
        }
    };
    let optional =
        |n: roxmltree::Node, element: &str, attr: &str, default: f64| -> Result<f64, MuscleError> {
            if n.attribute(attr).is_some() {
                number(n, element, attr)
            } else {
                Ok(default)
            }
        };
    let mut specs = Vec::new();
    for (ui, unit) in root.children().filter(|n| n.is_element()).enumerate() {
        if !unit.has_tag_name("Unit") {
            return Err(err(
                unit,
                &format!("<{}>", unit.tag_name().name()),
                "",
                "unexpected element (expected <Unit>)".into(),
            ));
        }
        let name = unit.attribute("name").ok_or_else(|| {
            err(
                unit,
                &format!("Unit #{}", ui + 1),
                "name",
                "missing attribute".into(),
            )
        })?;
        let element = format!("Unit '{name}'");
        let f_max = number(unit, &element, "f0")?;
        let lm = number(unit, &element, "lm")?;
        let lt = number(unit, &element, "lt")?;
        let pennation = optional(unit, &element, "pen_angle", 0.0)?;
        let type1_fraction = optional(unit, &element, "type1_fraction", 0.5)?;
        optional(unit, &element, "lmax", 0.0)?;
        let mut waypoints = Vec::new();
        for (k, w) in unit.children().filter(|n| n.is_element()).enumerate() {
            let we = format!("{element} / Waypoint #{}", k + 1);
            if !w.has_tag_name("Waypoint") {
                return Err(err(
                    w,
                    &format!("{element} / <{}>", w.tag_name().name()),
                    "",
                    "unexpected element (expected <Waypoint>)".into(),
                ));
            }
            let body = w
                .attribute("body")
                .ok_or_else(|| err(w, &we, "body", "missing attribute".into()))?;
            let p = w
                .attribute("p")
                .ok_or_else(|| err(w, &we, "p", "missing attribute".into()))?;
            let vals: Result<Vec<f64>, _> = p.split_whitespace().map(str::parse::<f64>).collect();
            let vals =
                vals.map_err(|_| err(w, &we, "p", format!("'{p}' is not a list of numbers")))?;
            if vals.len() != 3 || vals.iter().any(|v| !v.is_finite()) {
                return Err(err(
                    w,
                    &we,
                    "p",
                    format!("expected 3 finite numbers, got '{p}'"),
                ));
            }
            waypoints.push(WaypointSpec {
                body: body.to_string(),
                position: DVec3::from_slice(&vals),
                line: Some(line(w)),
            });
        }
        specs.push(MuscleSpec {
            name: name.to_string(),
            f_max,
            lm,
            lt,
            pennation,
            type1_fraction,
            waypoints,
            wrap: None,
            line: Some(line(unit)),
        });
    }
    Ok(specs)
}
