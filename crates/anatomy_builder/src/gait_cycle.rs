//! The normative gait cycle as skeleton poses: the mean joint-angle curves
//! of `assets/gait_norms.json` (hip flexion, adduction and internal
//! rotation, knee flexion, ankle dorsiflexion; Kadaba et al. 1990, Winter
//! 2009, Perry & Burnfield 2010, as cited in the file) put on the legs of a
//! model with the humanoid joint structure (`FemurR`/`L` and `TalusR`/`L`
//! ball joints, `TibiaR`/`L` knee hinges). The left leg runs half a cycle
//! behind the right; everything else stays at the neutral pose.
//!
//! Angle mapping (the clinical convention of `motion::reference_gait`, in
//! the world-aligned joint frames, y up, +z forward, x to the left): hip
//! `Rx(−flexion) · Rz(±adduction) · Ry(±internal rotation)` (+ on the right,
//! − on the left), knee flexion as the hinge angle, ankle `Rx(−dorsiflexion)`.
//! The pelvis angles are left out: they move the pelvis, not the hip joint.
//!
//! The file's EMG on-windows ([`GaitCycle::active`]) say when a muscle is
//! active in the cycle (Perry & Burnfield 2010); a unit belongs to an EMG
//! entry when its name (without side prefix) starts with one of the entry's
//! `model_muscles`. Muscles the file has no entry for take a synergist's
//! windows where the timing is the same ([`SYNERGISTS`]); others have none.

use crate::BuilderError;
use glam::DQuat;
use motion::reference_gait::PeriodicSpline;
use skeleton::{JointKind, Model};

/// The normative reference, embedded so that every build checks against the same curves.
const NORMS: &str = include_str!("../../../assets/gait_norms.json");

/// The curves used, in the order of [`LegAngles`].
const CURVES: [&str; 5] = [
    "hip_flexion",
    "hip_adduction",
    "hip_rotation",
    "knee_flexion",
    "ankle_dorsiflexion",
];

/// Units without an EMG entry of their own that are active with a named
/// one, (unit-name prefix, prefix of the synergist): plantaris with the
/// gastrocnemius it lies beside and shares the Achilles insertion with; the
/// deep plantarflexors (tibialis posterior, flexor digitorum longus, flexor
/// hallucis longus) with soleus, in mid and terminal stance (Perry &
/// Burnfield 2010, Gait Analysis, 2nd ed., ch. 5, the ankle in stance).
pub const SYNERGISTS: &[(&str, &str)] = &[
    ("plantaris", "gastrocnemius_medial"),
    ("tibialis_posterior", "soleus"),
    ("flexor_digitorum_longus", "soleus"),
    ("flexor_hallucis_longus", "soleus"),
];

/// Samples per cycle of [`GaitCycle::poses`].
pub const SAMPLES: usize = 100;

/// Joint angles of one leg at one instant, rad (clinical signs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegAngles {
    /// Hip flexion (+) / extension (−).
    pub hip_flexion: f64,
    /// Hip adduction (+) / abduction (−).
    pub hip_adduction: f64,
    /// Hip internal (+) / external (−) rotation.
    pub hip_rotation: f64,
    /// Knee flexion (+).
    pub knee_flexion: f64,
    /// Ankle dorsiflexion (+) / plantarflexion (−).
    pub ankle_dorsiflexion: f64,
}

/// The mean curves of the normative gait cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitCycle {
    curves: Vec<PeriodicSpline>,
    /// (unit-name prefix, on-windows in cycles).
    emg: Vec<(String, Vec<(f64, f64)>)>,
}

impl GaitCycle {
    /// The cycle of the shipped `assets/gait_norms.json`.
    pub fn normative() -> GaitCycle {
        GaitCycle::parse(NORMS).expect("the shipped gait norms are valid")
    }

    /// Reads the mean curves from gait-norms JSON text (the format of `gait_analysis::norms`).
    pub fn parse(text: &str) -> Result<GaitCycle, BuilderError> {
        let v: serde_json::Value = serde_json::from_str(text).map_err(BuilderError::NormsJson)?;
        let curves = CURVES
            .iter()
            .map(|name| {
                let field = format!("kinematics.{name}.knots");
                let bad = |message: String| BuilderError::Norms {
                    field: field.clone(),
                    message,
                };
                let knots = v["kinematics"][name]["knots"]
                    .as_array()
                    .ok_or_else(|| bad("missing".into()))?;
                let knots = knots
                    .iter()
                    .map(|k| match (k[0].as_f64(), k[1].as_f64()) {
                        (Some(p), Some(mean)) if (0.0..100.0).contains(&p) && mean.is_finite() => {
                            Ok((p, mean.to_radians()))
                        }
                        _ => Err(bad(format!("bad knot {k}"))),
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                if knots.is_empty() || knots.windows(2).any(|w| w[1].0 <= w[0].0) {
                    return Err(bad("must be non-empty with increasing percents".into()));
                }
                Ok(PeriodicSpline::new(&knots))
            })
            .collect::<Result<Vec<_>, BuilderError>>()?;
        let mut emg = Vec::new();
        for (i, e) in v["emg"]
            .as_array()
            .map_or(&[][..], |a| a.as_slice())
            .iter()
            .enumerate()
        {
            let bad = || BuilderError::Norms {
                field: format!("emg[{i}]"),
                message: "needs model_muscles (strings) and on ([from, to] percents)".into(),
            };
            let windows = e["on"]
                .as_array()
                .ok_or_else(bad)?
                .iter()
                .map(|w| match (w[0].as_f64(), w[1].as_f64()) {
                    (Some(a), Some(b)) if 0.0 <= a && a < b && b <= 100.0 => {
                        Ok((a / 100.0, b / 100.0))
                    }
                    _ => Err(bad()),
                })
                .collect::<Result<Vec<_>, _>>()?;
            for m in e["model_muscles"].as_array().ok_or_else(bad)? {
                emg.push((m.as_str().ok_or_else(bad)?.to_string(), windows.clone()));
            }
        }
        Ok(GaitCycle { curves, emg })
    }

    /// Whether the unit `unit` (name without side prefix) is active at
    /// `phase` (cycles of its own leg's cycle) by the EMG windows; `None`
    /// when the file has no EMG entry for it.
    pub fn active(&self, unit: &str, phase: f64) -> Option<bool> {
        let t = phase.rem_euclid(1.0);
        let unit = SYNERGISTS
            .iter()
            .find(|(prefix, _)| unit.starts_with(prefix))
            .map_or(unit, |s| s.1);
        let windows = self
            .emg
            .iter()
            .find(|(prefix, _)| unit.starts_with(prefix.as_str()))?;
        Some(windows.1.iter().any(|&(a, b)| a <= t && t <= b))
    }

    /// The angles at `phase` (cycles from initial contact).
    pub fn angles(&self, phase: f64) -> LegAngles {
        let c = |i: usize| self.curves[i].eval(phase);
        LegAngles {
            hip_flexion: c(0),
            hip_adduction: c(1),
            hip_rotation: c(2),
            knee_flexion: c(3),
            ankle_dorsiflexion: c(4),
        }
    }

    /// The configuration at `phase` of the right leg's cycle (the left leg at
    /// `phase + ½`), the rest of `model` neutral.
    pub fn pose(&self, model: &Model, phase: f64) -> Result<Vec<f64>, BuilderError> {
        let mut q = model.neutral();
        for (suffix, s, offset) in [('R', 1.0, 0.0), ('L', -1.0, 0.5)] {
            let a = self.angles(phase + offset);
            let hip = DQuat::from_rotation_x(-a.hip_flexion)
                * DQuat::from_rotation_z(s * a.hip_adduction)
                * DQuat::from_rotation_y(s * a.hip_rotation);
            set_ball(model, &mut q, &format!("Femur{suffix}"), hip)?;
            set_hinge(model, &mut q, &format!("Tibia{suffix}"), a.knee_flexion)?;
            set_ball(
                model,
                &mut q,
                &format!("Talus{suffix}"),
                DQuat::from_rotation_x(-a.ankle_dorsiflexion),
            )?;
        }
        Ok(q)
    }

    /// [`SAMPLES`] poses evenly spaced over the cycle.
    pub fn poses(&self, model: &Model) -> Result<Vec<Vec<f64>>, BuilderError> {
        (0..SAMPLES)
            .map(|i| self.pose(model, i as f64 / SAMPLES as f64))
            .collect()
    }
}

fn joint_of<'m>(model: &'m Model, body: &str) -> Result<&'m skeleton::model::Body, BuilderError> {
    let b = model
        .body_index(body)
        .ok_or_else(|| BuilderError::GaitCycleBody(body.to_string()))?;
    Ok(&model.bodies[b])
}

fn set_ball(model: &Model, q: &mut [f64], body: &str, r: DQuat) -> Result<(), BuilderError> {
    let b = joint_of(model, body)?;
    if !matches!(b.joint, JointKind::Ball) {
        return Err(BuilderError::GaitCycleJoint {
            body: body.to_string(),
            joint: "ball",
        });
    }
    q[b.idx_q..b.idx_q + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
    Ok(())
}

fn set_hinge(model: &Model, q: &mut [f64], body: &str, angle: f64) -> Result<(), BuilderError> {
    let b = joint_of(model, body)?;
    if !matches!(b.joint, JointKind::Revolute { .. }) {
        return Err(BuilderError::GaitCycleJoint {
            body: body.to_string(),
            joint: "hinge",
        });
    }
    q[b.idx_q] = angle;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cycle_has_the_normative_extremes() {
        let g = GaitCycle::normative();
        let (mut knee, mut ankle_pf) = (0.0f64, 0.0f64);
        for i in 0..SAMPLES {
            let a = g.angles(i as f64 / SAMPLES as f64);
            knee = knee.max(a.knee_flexion.to_degrees());
            ankle_pf = ankle_pf.min(a.ankle_dorsiflexion.to_degrees());
        }
        // Swing knee flexion ≈ 62°, push-off plantarflexion ≈ 18° (the file's knots).
        assert!((60.0..66.0).contains(&knee), "knee {knee}");
        assert!((-21.0..-16.0).contains(&ankle_pf), "ankle {ankle_pf}");
        let model = skeleton::builtin::humanoid();
        let q = g.pose(&model, 0.72).unwrap();
        let knee_r = model.bodies[model.body_index("TibiaR").unwrap()].idx_q;
        assert!((q[knee_r].to_degrees() - 62.0).abs() < 2.0);
        assert!(GaitCycle::parse("{}").is_err());
        assert_eq!(g.active("soleus_2", 0.3), Some(true));
        assert_eq!(g.active("soleus_2", 0.8), Some(false));
        assert_eq!(g.active("gastrocnemius_medial_1", 0.2), Some(true));
        assert_eq!(g.active("popliteus", 0.2), None);
        assert_eq!(g.active("flexor_hallucis_longus", 0.8), Some(false));
    }
}
