//! The OpenSim-ready set of a report, in its `opensim/` folder: what a gait
//! lab opens in OpenSim 4.x to rerun the analysis with its own tools.
//!
//! - `model.osim` (`anatomy::osim`): the shipped model, muscles included,
//!   when the run simulated its skeleton unchanged; otherwise the run's
//!   skeleton alone (the run folder's `model.json` has no muscles; `gaitnet
//!   model export --osim` writes a model file's). Muscle parameters are the
//!   model file's: the run's weakness or contracture conditions are not applied.
//! - `coordinates.mot` ([`crate::opensim::coordinates_mot`]): every frame in
//!   the model's coordinates, unfiltered.
//! - `grf.sto` ([`crate::opensim::grf_sto`]) and `external_loads.xml`: per
//!   foot an `ExternalForce` on its talus, force and centre of pressure in
//!   ground (the toes' share acts on the talus: the same load for every joint above).
//! - `setup_id.xml`: OpenSim's `InverseDynamicsTool` over the whole run,
//!   muscles excluded, coordinates unfiltered; it writes `id/inverse_dynamics.sto`.

use crate::Side;
use crate::angles::ClinicalRig;
use crate::error::AnalysisError;
use crate::feet::FootContact;
use crate::opensim::{coordinates_mot, grf_sto};
use crate::trajectory::Trajectory;
use anatomy::Anatomy;
use skeleton::Model;
use std::path::Path;

/// The set's folder inside the report folder.
pub const FOLDER: &str = "opensim";

/// Writes the set into `report/opensim`; returns the file paths relative to `report`.
pub fn write_opensim_set(
    model: &Model,
    rig: &ClinicalRig,
    trajectory: &Trajectory,
    feet: &[FootContact; 2],
    report: &Path,
) -> Result<Vec<String>, AnalysisError> {
    let dir = report.join(FOLDER);
    std::fs::create_dir_all(&dir)
        .map_err(|e| AnalysisError::file(dir.display(), format!("cannot create: {e}")))?;
    let (t0, t1) = match (trajectory.time.first(), trajectory.time.last()) {
        (Some(&t0), Some(&t1)) => (t0, t1),
        _ => return Err(AnalysisError::Input("the trajectory has no frames".into())),
    };
    let talus = Side::BOTH.map(|s| model.bodies[rig.foot(s)].name.as_str());
    let files = [
        ("model.osim", osim_text(model)?),
        (
            "coordinates.mot",
            coordinates_mot(model, &trajectory.time, &trajectory.q),
        ),
        ("grf.sto", grf_sto(&trajectory.time, feet)),
        ("external_loads.xml", external_loads_xml(talus)),
        ("setup_id.xml", setup_id_xml(t0, t1)),
    ];
    files
        .iter()
        .map(|(name, text)| {
            crate::output::write_atomically(&dir.join(name), text.as_bytes())?;
            Ok(format!("{FOLDER}/{name}"))
        })
        .collect()
}

/// The `.osim` text for the run's skeleton `model` (see the module docs).
fn osim_text(model: &Model) -> Result<String, AnalysisError> {
    let shipped = Anatomy::shipped().map_err(|e| AnalysisError::Input(e.to_string()))?;
    Ok(if same_skeleton(&shipped.skeleton, model) {
        anatomy::osim::osim_model(&shipped)
    } else {
        anatomy::osim::osim_skeleton(model, &format!("the skeleton of {}", model.source))
    })
}

/// Whether `a` and `b` are the same skeleton: bodies, joints, placements
/// and inertias equal to 1e-9 (m, kg, kg·m²; a run's model can differ from
/// its file in the last bits, through scaling by 1).
fn same_skeleton(a: &Model, b: &Model) -> bool {
    const TOL: f64 = 1e-9;
    a.gravity.abs_diff_eq(b.gravity, TOL)
        && a.bodies.len() == b.bodies.len()
        && a.bodies.iter().zip(&b.bodies).all(|(x, y)| {
            x.name == y.name
                && x.parent == y.parent
                && x.joint == y.joint
                && x.placement.pos.abs_diff_eq(y.placement.pos, TOL)
                && x.placement.rot.abs_diff_eq(y.placement.rot, TOL)
                && (x.inertia.mass - y.inertia.mass).abs() <= TOL
                && x.inertia.com.abs_diff_eq(y.inertia.com, TOL)
                && x.inertia
                    .inertia_com
                    .abs_diff_eq(y.inertia.inertia_com, TOL)
        })
}

/// OpenSim's `ExternalLoads` of the two feet, from `grf.sto`; `talus` names
/// the bodies (left, right) the forces are applied to.
fn external_loads_xml(talus: [&str; 2]) -> String {
    let mut forces = String::new();
    for s in Side::BOTH {
        let p = &s.name()[..1];
        forces.push_str(&format!(
            r#"			<ExternalForce name="{side}_foot">
				<applied_to_body>{body}</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>{p}_ground_force_v</force_identifier>
				<point_identifier>{p}_ground_force_p</point_identifier>
				<torque_identifier>{p}_ground_torque_</torque_identifier>
				<data_source_name>ground_reaction_forces</data_source_name>
			</ExternalForce>
"#,
            side = s.name(),
            body = talus[s.index()],
        ));
    }
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
	<ExternalLoads name="ground_reaction_forces">
		<objects>
{forces}		</objects>
		<datafile>grf.sto</datafile>
	</ExternalLoads>
</OpenSimDocument>
"#
    )
}

/// OpenSim's `InverseDynamicsTool` setup over [t0, t1] s.
fn setup_id_xml(t0: f64, t1: f64) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
	<InverseDynamicsTool name="gaitnet">
		<results_directory>id</results_directory>
		<model_file>model.osim</model_file>
		<time_range>{t0} {t1}</time_range>
		<forces_to_exclude>Muscles</forces_to_exclude>
		<external_loads_file>external_loads.xml</external_loads_file>
		<coordinates_file>coordinates.mot</coordinates_file>
		<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
		<output_gen_force_file>inverse_dynamics.sto</output_gen_force_file>
	</InverseDynamicsTool>
</OpenSimDocument>
"#
    )
}
