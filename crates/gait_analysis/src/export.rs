//! Motion exports of a trajectory into a report folder: BVH
//! (`motion.bvh`, via `motion::bvh`, centimetres), glTF binary with one
//! animated node per body and its bone mesh (`motion.glb`, via
//! `anatomy_meshes::glb`), OpenSim `kinematics.mot`, `grf.sto` and
//! `activations.sto` ([`crate::opensim`]), the per-frame clinical angles
//! as CSV (`angles.csv`: `time`, then `<variable>_<side>` in degrees),
//! virtual markers and force platforms as C3D (`motion.c3d`, [`crate::markers`]), and
//! the OpenSim-ready set in `opensim/` ([`crate::opensim_set`]).

use crate::Side;
use crate::angles::{ClinicalRig, Variable};
use crate::error::AnalysisError;
use crate::feet::foot_contacts;
use crate::opensim::{activations_sto, grf_sto, kinematics_mot};
use crate::opensim_set::write_opensim_set;
use crate::trajectory::Trajectory;
use anatomy_meshes::glb::NodeAnimation;
use motion::bvh::{CENTIMETRE, configurations_to_bvh};
use skeleton::{Data, Model, forward_kinematics_positions};
use std::fmt::Write as _;
use std::path::Path;

/// The glTF binary of `trajectory`: bone meshes of `model` moved through its frames.
pub fn glb_bytes(model: &Model, trajectory: &Trajectory) -> Result<Vec<u8>, AnalysisError> {
    let meshes = anatomy_meshes::meshes::bone_meshes(model, &model.source)
        .map_err(|e| AnalysisError::Input(e.to_string()))?;
    let mut data = Data::new(model);
    let poses = trajectory
        .q
        .iter()
        .map(|q| {
            forward_kinematics_positions(model, &mut data, q);
            data.pose.clone()
        })
        .collect();
    anatomy_meshes::glb::to_glb_animated(
        &meshes,
        &NodeAnimation {
            times: trajectory.time.clone(),
            poses,
        },
    )
    .map_err(|e| AnalysisError::Input(e.to_string()))
}

/// The per-frame clinical angles as CSV.
pub fn angles_csv(model: &Model, trajectory: &Trajectory) -> Result<String, AnalysisError> {
    let rig = ClinicalRig::new(model)?;
    let mut data = Data::new(model);
    let mut s = String::from("time");
    for side in Side::BOTH {
        for v in Variable::ALL {
            let _ = write!(s, ",{}_{}", v.name(), side.name());
        }
    }
    s.push('\n');
    for (t, q) in trajectory.time.iter().zip(&trajectory.q) {
        let a = rig.angles_at(model, &mut data, q);
        let _ = write!(s, "{t}");
        for x in a.iter().flatten() {
            let _ = write!(s, ",{x}");
        }
        s.push('\n');
    }
    Ok(s)
}

/// Writes every export into `dir`; returns the file names.
pub fn write_exports(
    model: &Model,
    trajectory: &Trajectory,
    dir: &Path,
) -> Result<Vec<String>, AnalysisError> {
    let write = |name: &str, bytes: &[u8]| crate::output::write_atomically(&dir.join(name), bytes);
    let h = crate::kinetics::frame_step(&trajectory.time)?;
    let bvh = configurations_to_bvh(model, &trajectory.q, h, CENTIMETRE)
        .map_err(|e| AnalysisError::Input(e.to_string()))?;
    write("motion.bvh", bvh.to_text(5).as_bytes())?;
    write("motion.glb", &glb_bytes(model, trajectory)?)?;
    write(
        "kinematics.mot",
        kinematics_mot(model, &trajectory.time, &trajectory.q).as_bytes(),
    )?;
    let rig = ClinicalRig::new(model)?;
    let feet = foot_contacts(model, &rig, trajectory)?;
    write("grf.sto", grf_sto(&trajectory.time, &feet).as_bytes())?;
    write("angles.csv", angles_csv(model, trajectory)?.as_bytes())?;
    let c3d = crate::markers::c3d_of(model, trajectory, &feet)?.to_bytes()?;
    write("motion.c3d", &c3d)?;
    let mut names: Vec<String> = [
        "motion.bvh",
        "motion.glb",
        "kinematics.mot",
        "grf.sto",
        "angles.csv",
        "motion.c3d",
    ]
    .map(String::from)
    .to_vec();
    if let Some(m) = &trajectory.muscles {
        write(
            "activations.sto",
            activations_sto(&trajectory.time, m).as_bytes(),
        )?;
        names.push("activations.sto".into());
    }
    names.extend(write_opensim_set(model, &rig, trajectory, &feet, dir)?);
    Ok(names)
}
