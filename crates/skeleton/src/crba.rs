//! The joint-space mass matrix by the composite-rigid-body algorithm
//! (Featherstone 2008, §6.2) and its sparse `Lᵀ D L` factorisation (§6.5),
//! which exploits the branch-induced sparsity of kinematic trees.

use crate::data::Data;
use crate::kinematics::motion_subspace;
use crate::model::Model;

/// Computes the mass matrix `M(q)` into `data.mass_matrix` (row-major, nv × nv) and returns it.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a [f64] {
    let nv = model.nv;
    for i in 0..model.nbodies() {
        data.x_parent[i] = model.joint_transform(i, q);
        data.ia[i] = data.body_inertia[i];
    }
    for i in (1..model.nbodies()).rev() {
        if let Some(p) = model.bodies[i].parent {
            let ic = data.ia[i].to_parent(&data.x_parent[i]);
            data.ia[p] += ic;
        }
    }
    let m = &mut data.mass_matrix;
    for (i, b) in model.bodies.iter().enumerate() {
        let (s, n) = motion_subspace(&b.joint);
        for k in 0..n {
            let col = b.idx_v + k;
            let mut f = data.ia[i].mul_motion(&s[k]);
            for (k2, s2) in s.iter().enumerate().take(n) {
                m[(b.idx_v + k2) * nv + col] = s2.dot(&f);
            }
            let mut j = i;
            while let Some(p) = model.bodies[j].parent {
                f = data.x_parent[j].force_to_parent(&f);
                j = p;
                let bj = &model.bodies[j];
                let (sj, nj) = motion_subspace(&bj.joint);
                for (k2, s2) in sj.iter().enumerate().take(nj) {
                    let row = bj.idx_v + k2;
                    let val = s2.dot(&f);
                    m[row * nv + col] = val;
                    m[col * nv + row] = val;
                }
            }
        }
    }
    &data.mass_matrix
}

/// Factorises `M + diag(extra)` (with `M` from the last [`crba`] call) as
/// `Lᵀ D L`, touching only the non-zeros that the tree structure allows.
/// `extra` may be empty. Fails with the DoF index if a pivot is not positive.
pub fn factorize_mass_matrix(model: &Model, data: &mut Data, extra: &[f64]) -> Result<(), usize> {
    let nv = model.nv;
    let h = &mut data.ldl;
    h.copy_from_slice(&data.mass_matrix);
    for (k, e) in extra.iter().enumerate() {
        h[k * nv + k] += e;
    }
    let lambda = &model.dof_parent;
    for k in (0..nv).rev() {
        let hkk = h[k * nv + k];
        if !(hkk > 0.0) {
            return Err(k);
        }
        let mut i = lambda[k];
        while i != usize::MAX {
            let a = h[k * nv + i] / hkk;
            let mut j = i;
            while j != usize::MAX {
                h[i * nv + j] -= h[k * nv + j] * a;
                j = lambda[j];
            }
            h[k * nv + i] = a;
            i = lambda[i];
        }
    }
    Ok(())
}

/// Solves `(M + diag(extra)) x = b` in place with the factor of the last
/// [`factorize_mass_matrix`] call.
pub fn solve_mass_matrix(model: &Model, data: &Data, b: &mut [f64]) {
    let nv = model.nv;
    let h = &data.ldl;
    let lambda = &model.dof_parent;
    // Lᵀ y = b (descendants first).
    for k in (0..nv).rev() {
        let mut i = lambda[k];
        while i != usize::MAX {
            b[i] -= h[k * nv + i] * b[k];
            i = lambda[i];
        }
    }
    for k in 0..nv {
        b[k] /= h[k * nv + k];
    }
    // L x = z (ancestors first).
    for k in 0..nv {
        let mut i = lambda[k];
        while i != usize::MAX {
            b[k] -= h[k * nv + i] * b[i];
            i = lambda[i];
        }
    }
}
