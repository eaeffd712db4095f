//! OpenSim storage files: `.mot` (kinematics, angles in degrees) and
//! `.sto` (activations, ground reaction forces), tab-separated with the
//! OpenSim header (`name`, `version=1`, `nRows`, `nColumns`, `inDegrees`,
//! `endheader`). The format's reader and writer are `motion::storage`'s
//! ([`read_storage`], [`Storage`], re-exported here).
//!
//! - [`kinematics_mot`]: the model's generalised coordinates, one column
//!   per velocity DoF ([`Model::dof_name`]): root translation (m), root and
//!   ball-joint rotation vectors (exponential map, the model's limit
//!   convention) and revolute angles, in degrees. [`configurations_from_mot`] inverts it.
//!   The model exported by `gaitnet model export --osim` (`anatomy::osim`)
//!   names its revolute coordinates as these columns; its root and ball-joint
//!   coordinates are Euler angles (`<body>_rx`, ...), not these rotation vectors.
//! - [`coordinates_mot`]: the same configurations in the exported model's
//!   coordinates (root translation in m, Euler angles and revolute angles in degrees).
//! - [`activations_sto`]: one column per muscle unit.
//! - [`grf_sto`]: per foot (`l_`, `r_` prefixes) `ground_force_v{x,y,z}`
//!   (N), `ground_force_p{x,y,z}` (COP, m) and `ground_torque_{x,y,z}`
//!   (N·m, the free moment that makes the force at the COP the foot's
//!   contact loads exactly, [`FootContact::torque`]), OpenSim's
//!   external-loads column names; world frame y up, as OpenSim's ground.

use crate::Side;
use crate::error::AnalysisError;
use crate::feet::FootContact;
use crate::trajectory::MuscleTracks;
use glam::{DQuat, DVec3};
use motion::storage::write_storage;
pub use motion::storage::{Storage, StorageError, read_storage};
use skeleton::{JointKind, Model};
use std::fmt::Write as _;

/// The `.mot` text of configurations `q` at `time` (see the module docs).
pub fn kinematics_mot(model: &Model, time: &[f64], q: &[Vec<f64>]) -> String {
    let mut columns = vec!["time".to_string()];
    columns.extend((0..model.nv).map(|i| model.dof_name(i)));
    let rows: Vec<Vec<f64>> = time
        .iter()
        .zip(q)
        .map(|(t, q)| {
            let mut r = vec![*t];
            for b in &model.bodies {
                let k = b.idx_q;
                let rv = |s: &[f64]| {
                    skeleton::model::quat_log(DQuat::from_slice(s))
                        .to_array()
                        .map(f64::to_degrees)
                };
                match b.joint {
                    JointKind::Free => {
                        r.extend_from_slice(&q[k..k + 3]);
                        r.extend(rv(&q[k + 3..k + 7]));
                    }
                    JointKind::Ball => r.extend(rv(&q[k..k + 4])),
                    JointKind::Revolute { .. } => r.push(q[k].to_degrees()),
                    JointKind::Fixed => {}
                }
            }
            r
        })
        .collect();
    write_storage("kinematics", true, &columns, &rows)
}

/// The `.mot` text of configurations `q` at `time` in the coordinates of
/// the exported model (`anatomy::osim::coordinate_values`): rotations in
/// degrees, each column unwrapped to stay continuous across frames (whole
/// turns added where a principal angle jumps by more than 180°), translations in m.
pub fn coordinates_mot(model: &Model, time: &[f64], q: &[Vec<f64>]) -> String {
    let coordinates = anatomy::osim::export_coordinates(model);
    let columns: Vec<String> = std::iter::once("time".to_string())
        .chain(coordinates.iter().map(|c| c.name.clone()))
        .collect();
    let mut previous: Option<Vec<f64>> = None;
    let rows: Vec<Vec<f64>> = time
        .iter()
        .zip(q)
        .map(|(t, q)| {
            let mut values = anatomy::osim::coordinate_values(model, q);
            for (i, _) in coordinates.iter().enumerate().filter(|(_, c)| c.rotation) {
                values[i] = values[i].to_degrees();
                if let Some(p) = &previous {
                    values[i] -= 360.0 * ((values[i] - p[i]) / 360.0).round();
                }
            }
            previous = Some(values.clone());
            std::iter::once(*t).chain(values).collect()
        })
        .collect();
    write_storage("coordinates", true, &columns, &rows)
}

/// Configurations back from a [`kinematics_mot`] storage of `model`.
pub fn configurations_from_mot(
    model: &Model,
    s: &Storage,
    file: &str,
) -> Result<Vec<Vec<f64>>, AnalysisError> {
    let expected: Vec<String> = std::iter::once("time".to_string())
        .chain((0..model.nv).map(|i| model.dof_name(i)))
        .collect();
    if s.columns != expected || s.in_degrees != Some(true) {
        return Err(AnalysisError::file(
            file,
            format!(
                "columns (and inDegrees=yes) must be the model's DoFs: {}",
                expected.join(", ")
            ),
        ));
    }
    Ok(s.rows
        .iter()
        .map(|r| {
            let mut q = model.neutral();
            for b in &model.bodies {
                let (k, v) = (b.idx_q, 1 + b.idx_v);
                let quat = |c: &[f64]| {
                    skeleton::model::quat_exp(
                        DVec3::new(c[0], c[1], c[2]) * std::f64::consts::PI / 180.0,
                    )
                    .to_array()
                };
                match b.joint {
                    JointKind::Free => {
                        q[k..k + 3].copy_from_slice(&r[v..v + 3]);
                        q[k + 3..k + 7].copy_from_slice(&quat(&r[v + 3..v + 6]));
                    }
                    JointKind::Ball => q[k..k + 4].copy_from_slice(&quat(&r[v..v + 3])),
                    JointKind::Revolute { .. } => q[k] = r[v].to_radians(),
                    JointKind::Fixed => {}
                }
            }
            q
        })
        .collect())
}

/// The `.sto` text of muscle activations.
pub fn activations_sto(time: &[f64], m: &MuscleTracks) -> String {
    let columns: Vec<String> = std::iter::once("time".to_string())
        .chain(m.names.iter().cloned())
        .collect();
    let rows: Vec<Vec<f64>> = time
        .iter()
        .zip(&m.activation)
        .map(|(t, a)| std::iter::once(*t).chain(a.iter().copied()).collect())
        .collect();
    write_storage("activations", false, &columns, &rows)
}

/// The `.sto` text of both feet's ground reaction forces.
pub fn grf_sto(time: &[f64], feet: &[FootContact; 2]) -> String {
    let mut columns = vec!["time".to_string()];
    for s in Side::BOTH {
        let p = &s.name()[..1];
        for q in [
            "ground_force_vx",
            "ground_force_vy",
            "ground_force_vz",
            "ground_force_px",
            "ground_force_py",
            "ground_force_pz",
            "ground_torque_x",
            "ground_torque_y",
            "ground_torque_z",
        ] {
            let mut c = String::new();
            let _ = write!(c, "{p}_{q}");
            columns.push(c);
        }
    }
    let rows: Vec<Vec<f64>> = (0..time.len())
        .map(|k| {
            let mut r = vec![time[k]];
            for f in feet {
                r.extend(f.force[k].to_array());
                r.extend(f.cop[k].to_array());
                r.extend(f.torque[k].to_array());
            }
            r
        })
        .collect();
    write_storage("ground_reaction_forces", false, &columns, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinematics_round_trip_through_a_mot_file() {
        let model = anatomy::Anatomy::shipped().unwrap().skeleton;
        let cycle = motion::reference_gait::reference_cycle(&model, &Default::default()).unwrap();
        let time: Vec<f64> = (0..cycle.frames.len())
            .map(|k| k as f64 * cycle.frame_time)
            .collect();
        let text = kinematics_mot(&model, &time, &cycle.frames);
        let s = read_storage(&text, "k.mot").unwrap();
        assert_eq!(s.columns.len(), 1 + model.nv);
        assert_eq!(s.columns[0], "time");
        assert_eq!(s.rows.len(), cycle.frames.len());
        assert_eq!(s.in_degrees, Some(true));
        let back = configurations_from_mot(&model, &s, "k.mot").unwrap();
        for (a, b) in back.iter().zip(&cycle.frames) {
            let mut d = vec![0.0; model.nv];
            skeleton::difference(&model, a, b, &mut d);
            assert!(d.iter().all(|x| x.abs() < 1e-9), "{d:?}");
        }
        let broken = text.replacen("nRows=", "nRows=1", 1);
        assert!(
            read_storage(&broken, "k.mot")
                .unwrap_err()
                .to_string()
                .contains("nRows")
        );
    }
}
