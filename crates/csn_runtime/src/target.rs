//! The PD target `M̂ = M₀(φ + αΔφ) ⊕ αΔM` (paper Eq. 5 and 13).
//!
//! `⊕` is motion displacement (Lee 2008): a displacement `d` on a ball joint
//! is a rotation vector applied in the joint's child frame, `q ← q · exp(d)`
//! (quaternion composition, not a sum of exponential coordinates); on a
//! revolute joint it is added to the angle. The root is unactuated and keeps
//! the reference's value. Displacements are given over the actuated DoFs
//! (velocity layout without the root's entries).

use glam::{DQuat, DVec3};
use skeleton::model::quat_exp;
use skeleton::{JointKind, Model};

/// Applies `alpha · delta` (length `nv − root DoFs`) to the configuration `q` in place.
pub fn displace(model: &Model, q: &mut [f64], delta: &[f64], alpha: f64) {
    let root_nv = model.bodies[0].joint.nv();
    for b in &model.bodies[1..] {
        let (iq, iv) = (b.idx_q, b.idx_v - root_nv);
        match b.joint {
            JointKind::Ball => {
                let r = DQuat::from_xyzw(q[iq], q[iq + 1], q[iq + 2], q[iq + 3]);
                let d = quat_exp(DVec3::new(delta[iv], delta[iv + 1], delta[iv + 2]) * alpha);
                let out = (r * d).normalize();
                q[iq..iq + 4].copy_from_slice(&[out.x, out.y, out.z, out.w]);
            }
            JointKind::Revolute { .. } => q[iq] += alpha * delta[iv],
            JointKind::Free | JointKind::Fixed => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ball_displacement_is_quaternion_composition() {
        let model = skeleton::builtin::humanoid();
        let mut rng = skeleton::SplitMix64::new(3);
        let q0 = skeleton::random_configuration(&model, &mut rng, 1.0);
        let n = model.n_actuated();
        let d = skeleton::random_vector(&mut rng, n, 0.5);
        let mut q = q0.clone();
        displace(&model, &mut q, &d, 0.7);
        let femur = &model.bodies[model.body_index("FemurR").unwrap()];
        let (iq, iv) = (femur.idx_q, femur.idx_v - 6);
        let r0 = DQuat::from_xyzw(q0[iq], q0[iq + 1], q0[iq + 2], q0[iq + 3]);
        let axis = DVec3::new(d[iv], d[iv + 1], d[iv + 2]);
        let expect = r0 * DQuat::from_axis_angle(axis.normalize(), 0.7 * axis.length());
        let got = DQuat::from_xyzw(q[iq], q[iq + 1], q[iq + 2], q[iq + 3]);
        assert!(got.dot(expect).abs() > 1.0 - 1e-14);
        // Displacing twice by d is not the same as adding exponential coordinates, but equals composing.
        let knee = &model.bodies[model.body_index("TibiaR").unwrap()];
        assert!((q[knee.idx_q] - q0[knee.idx_q] - 0.7 * d[knee.idx_v - 6]).abs() < 1e-15);
        assert_eq!(&q[..7], &q0[..7], "root untouched");
    }
}
