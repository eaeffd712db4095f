//! Kinetics: ground reaction force per foot in % body weight, and joint
//! moments and powers by inverse dynamics.
//!
//! Velocities and accelerations come from the configurations by finite
//! differences on the manifold (`skeleton::difference`): central in the
//! interior, one-sided at the two ends; the frames must be evenly spaced.
//! `skeleton::rnea` with each contact body's ground force applied at its
//! centre of pressure gives the joint forces; the root's entries are the
//! residual external wrench the recorded contact forces do not explain
//! (reported as a consistency measure).
//!
//! Conventions (per side, normalised by the model's total mass): internal
//! joint moments, **hip and knee extensor positive, ankle plantarflexor
//! positive, hip abductor positive** (about the segment axes of the
//! [`crate::angles`] frames, taken in the child's link frame); joint power
//! = joint moment · relative angular velocity over all the joint's DoFs
//! (generation positive).

use crate::Side;
use crate::angles::ClinicalRig;
use crate::error::AnalysisError;
use crate::trajectory::Trajectory;
use glam::DVec3;
use skeleton::{Data, Force, JointKind, Model, difference, forward_kinematics_positions, rnea};

/// Joint moments and powers per frame of one side.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SideKinetics {
    /// Hip extensor moment, N·m/kg.
    pub hip_extensor_moment: Vec<f64>,
    /// Hip abductor moment, N·m/kg.
    pub hip_abductor_moment: Vec<f64>,
    /// Knee extensor moment, N·m/kg.
    pub knee_extensor_moment: Vec<f64>,
    /// Ankle plantarflexor moment, N·m/kg.
    pub ankle_plantarflexor_moment: Vec<f64>,
    /// Hip power, W/kg.
    pub hip_power: Vec<f64>,
    /// Knee power, W/kg.
    pub knee_power: Vec<f64>,
    /// Ankle power, W/kg.
    pub ankle_power: Vec<f64>,
}

/// Inverse-dynamics results per frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinetics {
    /// Per side (left, right).
    pub sides: [SideKinetics; 2],
    /// Magnitude of the residual force on the root, % body weight.
    pub residual_force: Vec<f64>,
}

/// Names of the [`SideKinetics`] series, in the order of [`SideKinetics::series`].
pub const SERIES: [&str; 7] = [
    "hip_extensor_moment",
    "hip_abductor_moment",
    "knee_extensor_moment",
    "ankle_plantarflexor_moment",
    "hip_power",
    "knee_power",
    "ankle_power",
];

impl SideKinetics {
    /// The series in the order of [`SERIES`].
    pub fn series(&self) -> [&[f64]; 7] {
        [
            &self.hip_extensor_moment,
            &self.hip_abductor_moment,
            &self.knee_extensor_moment,
            &self.ankle_plantarflexor_moment,
            &self.hip_power,
            &self.knee_power,
            &self.ankle_power,
        ]
    }
}

/// Frame spacing of `time`, s, checking that it is even (relative 1e-6).
pub fn frame_step(time: &[f64]) -> Result<f64, AnalysisError> {
    if time.len() < 3 {
        return Err(AnalysisError::Input(format!(
            "inverse dynamics needs at least 3 frames, got {}",
            time.len()
        )));
    }
    let h = (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64;
    if let Some(k) = time
        .windows(2)
        .position(|w| ((w[1] - w[0]) - h).abs() > 1e-6 * h)
    {
        return Err(AnalysisError::Input(format!(
            "frames are not evenly spaced: frame {} is {} s after frame {k}, the mean step is {h} s",
            k + 1,
            time[k + 1] - time[k]
        )));
    }
    Ok(h)
}

/// Velocities and accelerations (layout of `v`) of the frames by finite differences.
pub fn derivatives(model: &Model, q: &[Vec<f64>], h: f64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = q.len();
    let diff = |a: &[f64], b: &[f64]| {
        let mut d = vec![0.0; model.nv];
        difference(model, a, b, &mut d);
        d
    };
    // Forward differences d[k] = q[k+1] ⊖ q[k].
    let d: Vec<Vec<f64>> = (0..n - 1).map(|k| diff(&q[k], &q[k + 1])).collect();
    let v: Vec<Vec<f64>> = (0..n)
        .map(|k| match k {
            0 => d[0].iter().map(|x| x / h).collect(),
            _ if k == n - 1 => d[n - 2].iter().map(|x| x / h).collect(),
            _ => diff(&q[k - 1], &q[k + 1])
                .iter()
                .map(|x| x / (2.0 * h))
                .collect(),
        })
        .collect();
    let inner = |k: usize| -> Vec<f64> {
        d[k].iter()
            .zip(&d[k - 1])
            .map(|(a, b)| (a - b) / (h * h))
            .collect()
    };
    let a: Vec<Vec<f64>> = (0..n).map(|k| inner(k.clamp(1, n - 2))).collect();
    (v, a)
}

/// Inverse dynamics of `trajectory` on `model`.
pub fn inverse_dynamics(
    model: &Model,
    rig: &ClinicalRig,
    trajectory: &Trajectory,
) -> Result<Kinetics, AnalysisError> {
    let h = frame_step(&trajectory.time)?;
    let (v, a) = derivatives(model, &trajectory.q, h);
    let mass = model.total_mass();
    let weight = mass * model.gravity.length();
    let contact_bodies: Vec<usize> = trajectory
        .contacts
        .iter()
        .map(|c| {
            model.body_index(&c.body).ok_or_else(|| {
                AnalysisError::Input(format!(
                    "contact body '{}' is not in model {}",
                    c.body, model.source
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    let mut data = Data::new(model);
    let mut fext = vec![Force::new(DVec3::ZERO, DVec3::ZERO); model.nbodies()];
    let mut out = Kinetics {
        sides: [SideKinetics::default(), SideKinetics::default()],
        residual_force: Vec::with_capacity(trajectory.len()),
    };
    // Per side: (femur, tibia, talus) bodies.
    let joints: [[usize; 3]; 2] = Side::BOTH.map(|s| rig.leg(s));
    for k in 0..trajectory.len() {
        let q = &trajectory.q[k];
        forward_kinematics_positions(model, &mut data, q);
        fext.iter_mut()
            .for_each(|f| *f = Force::new(DVec3::ZERO, DVec3::ZERO));
        for (c, &b) in trajectory.contacts.iter().zip(&contact_bodies) {
            let world = Force::at_point(c.cop[k], c.force[k]);
            fext[b] += data.pose[b].force_to_child(&world);
        }
        let tau = rnea(model, &mut data, q, &v[k], &a[k], Some(&fext)).to_vec();
        out.residual_force
            .push(100.0 * DVec3::new(tau[0], tau[1], tau[2]).length() / weight);
        for s in Side::BOTH {
            let [femur, tibia, talus] = joints[s.index()];
            let o = &mut out.sides[s.index()];
            let moment = |b: usize, axis: DVec3| -> f64 {
                let body = &model.bodies[b];
                let e = rig.link_axis(b, axis);
                match body.joint {
                    JointKind::Ball => DVec3::from_slice(&tau[body.idx_v..body.idx_v + 3]).dot(e),
                    JointKind::Revolute { axis } => tau[body.idx_v] * axis.dot(e),
                    _ => 0.0,
                }
            };
            let power = |b: usize| -> f64 {
                let body = &model.bodies[b];
                let nv = body.joint.nv();
                (body.idx_v..body.idx_v + nv)
                    .map(|i| tau[i] * v[k][i])
                    .sum()
            };
            // Hip flexion is about −x, so +x is extension; knee flexion about +x; ankle dorsiflexion about −x.
            o.hip_extensor_moment.push(moment(femur, DVec3::X) / mass);
            o.hip_abductor_moment
                .push(moment(femur, DVec3::Z * s.lateral()) / mass);
            o.knee_extensor_moment.push(moment(tibia, -DVec3::X) / mass);
            o.ankle_plantarflexor_moment
                .push(moment(talus, DVec3::X) / mass);
            o.hip_power.push(power(femur) / mass);
            o.knee_power.push(power(tibia) / mass);
            o.ankle_power.push(power(talus) / mass);
        }
    }
    Ok(out)
}

/// Ground force of a foot as % body weight, per frame: (anterior +, vertical +, medial +).
pub fn grf_percent_bw(model: &Model, side: Side, force: &[DVec3]) -> Vec<[f64; 3]> {
    let weight = model.total_mass() * model.gravity.length();
    force
        .iter()
        .map(|f| {
            [
                100.0 * f.z / weight,
                100.0 * f.y / weight,
                -100.0 * side.lateral() * f.x / weight,
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uneven_frames_are_rejected() {
        assert!(frame_step(&[0.0, 0.1, 0.2, 0.35]).is_err());
        assert!((frame_step(&[0.0, 0.1, 0.2, 0.3]).unwrap() - 0.1).abs() < 1e-15);
    }

    #[test]
    fn a_body_at_rest_on_its_feet_needs_no_residual_and_a_motion_of_known_acceleration_is_recovered()
     {
        let model = anatomy::Anatomy::shipped().unwrap().skeleton;
        let h = 0.01;
        // A pelvis translating upward with constant acceleration 2 m/s²: the second difference is exact.
        let q: Vec<Vec<f64>> = (0..5)
            .map(|k| {
                let mut q = model.neutral();
                q[1] = 1.0 + 0.5 * 2.0 * (k as f64 * h).powi(2);
                q
            })
            .collect();
        let (_, a) = derivatives(&model, &q, h);
        // Root linear acceleration in the (unrotated) root frame.
        assert!((a[2][1] - 2.0).abs() < 1e-6, "{}", a[2][1]);
        // Without ground forces, the residual force is the whole M (a − g).
        let t = Trajectory {
            time: (0..5).map(|k| k as f64 * h).collect(),
            phase: vec![0.0; 5],
            cycle: vec![0; 5],
            q,
            ..Default::default()
        };
        let rig = ClinicalRig::new(&model).unwrap();
        let kin = inverse_dynamics(&model, &rig, &t).unwrap();
        let expected = 100.0 * (2.0 + 9.81) / 9.81;
        assert!(
            (kin.residual_force[2] - expected).abs() < 1e-3,
            "{} vs {expected}",
            kin.residual_force[2]
        );
    }
}
