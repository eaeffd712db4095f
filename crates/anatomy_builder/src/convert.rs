//! Conversion of a MASS / Generative GaitNet model (skeleton XML + muscle
//! XML) into the project's model file, so that users of the original's files
//! can bring them.
//!
//! The skeleton goes through `skeleton::mass_xml`, the muscles through
//! `muscle_sim::parse_mass_muscles`. MASS waypoints are world positions at
//! the zero pose; they become link-frame points by forward kinematics at
//! `model.neutral()`. MASS lengths are fractions of the zero-pose path length
//! L0; they become metres (`l_opt = lm · L0`, `l_s = lt · L0`). MASS files
//! carry no function annotations, so `functions` is empty; the blend radius
//! is the MASS rule's 0.08 m, so the converted model simulates like the original.

use anatomy::AnatomyError;
use anatomy::format::{FORMAT, ModelFile, MuscleEntry, Side, VERSION, WaypointEntry};
use muscle_sim::model::DEFAULT_BLEND_RADIUS;
use skeleton::Data;
use std::path::Path;

/// Converts the MASS skeleton file `skeleton_xml` and muscle file `muscle_xml`.
pub fn convert_mass(skeleton_xml: &Path, muscle_xml: &Path) -> Result<ModelFile, AnatomyError> {
    let skel = skeleton::mass_xml::load_mass_skeleton(skeleton_xml, &Default::default())?;
    let file = muscle_xml.display().to_string();
    let text = std::fs::read_to_string(muscle_xml)
        .map_err(|e| AnatomyError::file(&file, format!("cannot read: {e}")))?;
    let specs = muscle_sim::parse_mass_muscles(&text, &file)?;
    let mut data = Data::new(&skel);
    skeleton::forward_kinematics_positions(&skel, &mut data, &skel.neutral());
    let mut muscles = Vec::with_capacity(specs.len());
    for s in &specs {
        let element = format!("Unit '{}'", s.name);
        let mut waypoints = Vec::with_capacity(s.waypoints.len());
        for (k, w) in s.waypoints.iter().enumerate() {
            let b = skel.body_index(&w.body).ok_or_else(|| {
                AnatomyError::invalid(
                    &file,
                    format!("{element} / Waypoint #{}", k + 1),
                    "body",
                    format!("unknown body '{}'", w.body),
                )
            })?;
            waypoints.push(WaypointEntry {
                body: w.body.clone(),
                point: data.pose[b].point_to_child(w.position).to_array(),
            });
        }
        let rest_length: f64 = s
            .waypoints
            .windows(2)
            .map(|p| (p[1].position - p[0].position).length())
            .sum();
        let side = Side::of_name(&s.name);
        let muscle = skeleton::mirror::split_side_prefix(&s.name)
            .map_or(s.name.as_str(), |(_, rest)| rest)
            .replace('_', " ");
        muscles.push(MuscleEntry {
            name: s.name.clone(),
            side,
            muscle,
            f_max_n: s.f_max,
            optimal_fibre_length_m: s.lm * rest_length,
            tendon_slack_length_m: s.lt * rest_length,
            pennation_rad: s.pennation,
            type1_fraction: s.type1_fraction,
            source: format!(
                "converted from {}",
                muscle_xml
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| file.clone())
            ),
            functions: vec![],
            waypoints,
            wrap: None,
        });
    }
    Ok(ModelFile {
        format: FORMAT.to_string(),
        version: VERSION,
        description: format!(
            "converted from MASS XML: skeleton {}, muscles {}",
            skeleton_xml.display(),
            muscle_xml.display()
        ),
        gravity: skel.gravity.to_array(),
        via_point_blend_radius: DEFAULT_BLEND_RADIUS,
        force_length_curves: None,
        physiological_law: None,
        ground_contact: None,
        bodies: skel.to_specs(),
        muscles,
    })
}
