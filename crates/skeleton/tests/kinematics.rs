//! Jacobians, centre-of-mass velocity and momentum agree with forward kinematics.

mod common;
use common::*;
use glam::DVec3;
use skeleton::*;

fn mat_vec(j: &[f64], rows: usize, v: &[f64]) -> Vec<f64> {
    let n = v.len();
    (0..rows)
        .map(|r| (0..n).map(|c| j[r * n + c] * v[c]).sum())
        .collect()
}

#[test]
fn jacobians_map_joint_velocities_to_body_and_point_velocities() {
    let model = builtin::humanoid();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(8);
    for _ in 0..20 {
        let q = random_configuration(&model, &mut rng, 1.2);
        let v = random_vector(&mut rng, model.nv, 2.0);
        forward_kinematics(&model, &mut data, &q, &v);
        for body in [0, 5, 12, model.nbodies() - 1] {
            let jb = body_jacobian(&model, &data, body);
            let vb = mat_vec(&jb, 6, &v);
            let m = data.vel[body];
            let expect = [m.w.x, m.w.y, m.w.z, m.v.x, m.v.y, m.v.z];
            assert!(rel_err(&vb, &expect) < 1e-12, "body Jacobian of {body}");
            let local = DVec3::new(0.05, -0.1, 0.02);
            let jp = point_jacobian(&model, &data, body, local);
            let vp = mat_vec(&jp, 3, &v);
            let x = data.pose[body];
            let world = x.rot * (m.v + m.w.cross(local));
            assert!(
                rel_err(&vp, &world.to_array()) < 1e-12,
                "point Jacobian of {body}"
            );
        }
        // COM velocity by finite differences of the COM along v.
        let h = 1e-6;
        let mut qp = vec![0.0; model.nq];
        let mut qm = vec![0.0; model.nq];
        integrate(&model, &q, &v, h, &mut qp);
        integrate(&model, &q, &v, -h, &mut qm);
        forward_kinematics_positions(&model, &mut data, &qp);
        let cp = center_of_mass(&model, &data);
        forward_kinematics_positions(&model, &mut data, &qm);
        let cm = center_of_mass(&model, &data);
        forward_kinematics(&model, &mut data, &q, &v);
        let fd = (cp - cm) / (2.0 * h);
        assert!((fd - center_of_mass_velocity(&model, &data)).length() < 1e-6);
    }
}

#[test]
fn kinetic_energy_is_half_vt_m_v() {
    let model = builtin::humanoid();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(12);
    let q = random_configuration(&model, &mut rng, 1.0);
    let v = random_vector(&mut rng, model.nv, 2.0);
    let m = crba(&model, &mut data, &q).to_vec();
    let mv = mat_vec(&m, model.nv, &v);
    let ke: f64 = 0.5 * v.iter().zip(&mv).map(|(a, b)| a * b).sum::<f64>();
    forward_kinematics(&model, &mut data, &q, &v);
    assert!((kinetic_energy(&model, &data) - ke).abs() < 1e-10 * ke);
}
