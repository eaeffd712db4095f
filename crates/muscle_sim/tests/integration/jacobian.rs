//! J^c against central finite differences of the path length (virtual work:
//! the generalised force per newton of tension is −∂L/∂q).

use super::common::*;
use muscle_sim::{Coordination, MuscleData, MuscleModel, MuscleOptions, ViaPointForces};
use skeleton::{Model, SplitMix64};

/// −∂L/∂q for all units by central differences along each DoF (q ⊕ ±ε e_k).
fn fd_moment_arms(skel: &Model, muscles: &MuscleModel, q: &[f64], eps: f64) -> Vec<Vec<f64>> {
    let nv = skel.nv;
    let mut out = vec![vec![0.0; nv]; muscles.len()];
    let mut qp = vec![0.0; skel.nq];
    let mut qm = vec![0.0; skel.nq];
    for k in 0..nv {
        let mut e = vec![0.0; nv];
        e[k] = 1.0;
        skeleton::integrate(skel, q, &e, eps, &mut qp);
        skeleton::integrate(skel, q, &e, -eps, &mut qm);
        let (lp, lm) = (
            lengths_at(skel, muscles, &qp),
            lengths_at(skel, muscles, &qm),
        );
        for m in 0..muscles.len() {
            out[m][k] = -(lp[m] - lm[m]) / (2.0 * eps);
        }
    }
    out
}

/// Reference generalised force per unit tension with every anchor force on its
/// primary body, from the skeleton's dense point Jacobians: Σᵢ Jᵢᵀ dᵢ.
fn primary_body_reference(skel: &Model, muscles: &MuscleModel, q: &[f64], m: usize) -> Vec<f64> {
    let mut sd = skeleton::Data::new(skel);
    skeleton::forward_kinematics_positions(skel, &mut sd, q);
    let anchors = &muscles.anchors()[muscles.units()[m].anchors.clone()];
    let p: Vec<_> = anchors.iter().map(|a| a.world(&sd.pose)).collect();
    let nv = skel.nv;
    let mut out = vec![0.0; nv];
    for (i, a) in anchors.iter().enumerate() {
        let mut d = glam::DVec3::ZERO;
        if i + 1 < p.len() {
            d += (p[i + 1] - p[i]).normalize();
        }
        if i > 0 {
            d += (p[i - 1] - p[i]).normalize();
        }
        let local = sd.pose[a.body].point_to_child(p[i]);
        let j = skeleton::point_jacobian(skel, &sd, a.body, local);
        for k in 0..nv {
            out[k] += j[k] * d.x + j[nv + k] * d.y + j[2 * nv + k] * d.z;
        }
    }
    out
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Checks every unit at `poses` random configurations; returns the number of
/// units compared against finite differences and against the dense reference.
fn check_model(skel: &Model, muscles: &MuscleModel, poses: usize, seed: u64) -> (usize, usize) {
    let blended = muscles.options().via_point_forces == ViaPointForces::Blended;
    let mut rng = SplitMix64::new(seed);
    let mut md = MuscleData::new(muscles);
    let (mut n_fd, mut n_ref) = (0, 0);
    for _ in 0..poses {
        let q = skeleton::random_configuration(skel, &mut rng, 0.6);
        let v = skeleton::random_vector(&mut rng, skel.nv, 1.0);
        let a = activations(&mut rng, muscles.len(), 0.0, 1.0);
        coordinate(muscles, &mut md, &q, &v, &a);
        let fd = fd_moment_arms(skel, muscles, &q, 1e-6);
        let c = Coordination::of(muscles, &md).unwrap();
        for m in 0..muscles.len() {
            let r = full_moment_arms(muscles, &md, m);
            let unit = &muscles.units()[m];
            let has_blend = muscles.anchors()[unit.anchors.clone()]
                .iter()
                .any(|a| a.blend.is_some());
            if blended || !has_blend {
                let scale = max_abs(&fd[m]).max(max_abs(&r));
                for k in 0..skel.nv {
                    let err = (r[k] - fd[m][k]).abs();
                    assert!(
                        err <= 1e-6 * scale,
                        "unit {} DoF {}: moment arm {} vs finite difference {} (scale {scale})",
                        unit.name,
                        skel.dof_name(k),
                        r[k],
                        fd[m][k]
                    );
                }
                // DoFs outside the related set do not change the length.
                let related = muscles.related_dofs(m);
                for k in (0..skel.nv).filter(|k| !related.contains(k)) {
                    assert!(
                        fd[m][k].abs() < 1e-8,
                        "unit {} DoF {} not related but ∂L/∂q = {}",
                        unit.name,
                        skel.dof_name(k),
                        fd[m][k]
                    );
                }
                n_fd += 1;
            }
            if !blended {
                let reference = primary_body_reference(skel, muscles, &q, m);
                let scale = max_abs(&reference);
                for k in 0..skel.nv {
                    assert!(
                        (r[k] - reference[k]).abs() <= 1e-9 * scale,
                        "unit {} DoF {}: {} vs dense reference {}",
                        unit.name,
                        skel.dof_name(k),
                        r[k],
                        reference[k]
                    );
                }
                n_ref += 1;
            }
            // J^c = moment arm × tendon force per unit activation.
            let (dofs, jc) = c.column(m);
            let f = md.fiber_states()[m].active_force;
            for (i, &d) in dofs.iter().enumerate() {
                assert!((jc[i] - r[d] * f).abs() <= 1e-12 * (r[d] * f).abs().max(1e-300));
            }
        }
        // The lengthening velocity is the directional derivative of the length along v.
        let eps = 1e-6;
        let mut qp = vec![0.0; skel.nq];
        let mut qm = vec![0.0; skel.nq];
        skeleton::integrate(skel, &q, &v, eps, &mut qp);
        skeleton::integrate(skel, &q, &v, -eps, &mut qm);
        let (lp, lm) = (
            lengths_at(skel, muscles, &qp),
            lengths_at(skel, muscles, &qm),
        );
        let l0 = lengths_at(skel, muscles, &q);
        for m in 0..muscles.len() {
            let fd_vel = (lp[m] - lm[m]) / (2.0 * eps);
            let vel = md.velocities()[m];
            assert!(
                (vel - fd_vel).abs() <= 1e-6 * fd_vel.abs().max(1e-3),
                "unit {}: L̇ {vel} vs {fd_vel}",
                muscles.units()[m].name
            );
            assert!((md.lengths()[m] - l0[m]).abs() < 1e-13);
        }
    }
    (n_fd, n_ref)
}

#[test]
fn jc_matches_length_gradient_on_test_muscles() {
    for mode in [ViaPointForces::Blended, ViaPointForces::PrimaryBody] {
        let (skel, muscles) = humanoid(MuscleOptions {
            via_point_forces: mode,
            ..Default::default()
        });
        let blends = muscles
            .anchors()
            .iter()
            .filter(|a| a.blend.is_some())
            .count();
        assert_eq!(
            blends, 6,
            "three blended via points per side (knee, ankle, toe)"
        );
        let (n_fd, n_ref) = check_model(&skel, &muscles, 6, 11);
        match mode {
            ViaPointForces::Blended => assert_eq!(n_fd, 6 * muscles.len()),
            ViaPointForces::PrimaryBody => {
                assert_eq!(n_fd, 6 * (muscles.len() - 6));
                assert_eq!(n_ref, 6 * muscles.len());
            }
        }
    }
}

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn jc_matches_length_gradient_on_gaitnet() {
    for mode in [ViaPointForces::Blended, ViaPointForces::PrimaryBody] {
        let (skel, muscles) = gaitnet(MuscleOptions {
            via_point_forces: mode,
            ..Default::default()
        });
        let (n_fd, n_ref) = check_model(&skel, &muscles, 2, 5);
        eprintln!(
            "GaitNet {mode:?}: {n_fd} unit checks against finite differences, {n_ref} against the dense reference"
        );
        assert!(n_fd > 0);
    }
}
