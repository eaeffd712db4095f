//! The joint-space mass matrix by the composite-rigid-body algorithm
//! (Featherstone 2008, §6.2) and its sparse `Lᵀ D L` factorisation (§6.5),
//! which exploits the branch-induced sparsity of kinematic trees.

use crate::data::Data;
use crate::kinematics::{joint_force, motion_subspace};
use crate::model::{JointKind, Model};
use crate::spatial::{Force, Motion, OriginInertia, Transform, skew};
use glam::{DMat3, DVec3};

/// Writes a 3-column block of M (row-major, nv × nv): its rows into rows
/// `r0..r0 + 3` at columns `c0..c0 + 3` and, when `mirror`, its columns into
/// the symmetric positions.
fn put_block(m: &mut [f64], nv: usize, r0: usize, c0: usize, block: &DMat3, mirror: bool) {
    for k in 0..3 {
        m[(r0 + k) * nv + c0..][..3].copy_from_slice(&block.row(k).to_array());
        if mirror {
            m[(c0 + k) * nv + r0..][..3].copy_from_slice(&block.col(k).to_array());
        }
    }
}

/// The three columns of a ball joint's DoFs, propagated to the root as one
/// 6×3 block `(n, f)` of force columns: cheaper than three single columns.
fn ball_columns(
    model: &Model,
    x_parent: &[Transform],
    m: &mut [f64],
    i: usize,
    ic: &OriginInertia,
) {
    let nv = model.nv;
    // Ic S for S = [I; 0]: moments I_o, forces −[h]×.
    let mut fn_ = ic.i_o;
    let mut ff = -skew(ic.h);
    let c0 = model.bodies[i].idx_v;
    put_block(m, nv, c0, c0, &fn_, false);
    let mut j = i;
    while let Some(p) = model.bodies[j].parent {
        let x = &x_parent[j];
        j = p;
        ff = x.rot * ff;
        let p = x.pos;
        fn_ = x.rot * fn_
            + DMat3::from_cols(p.cross(ff.x_axis), p.cross(ff.y_axis), p.cross(ff.z_axis));
        let bj = &model.bodies[j];
        let r0 = bj.idx_v;
        match bj.joint {
            JointKind::Ball => put_block(m, nv, r0, c0, &fn_, true),
            JointKind::Revolute { axis } => {
                let row = fn_.transpose() * axis;
                m[r0 * nv + c0..][..3].copy_from_slice(&row.to_array());
                for k in 0..3 {
                    m[(c0 + k) * nv + r0] = row[k];
                }
            }
            JointKind::Free => {
                put_block(m, nv, r0, c0, &ff, true);
                put_block(m, nv, r0 + 3, c0, &fn_, true);
            }
            JointKind::Fixed => {}
        }
    }
}

/// Computes the mass matrix `M(q)` into `data.mass_matrix` (row-major, nv × nv) and returns it.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a [f64] {
    let nv = model.nv;
    let nb = model.nbodies();
    for i in 0..nb {
        data.x_parent[i] = model.joint_transform(i, q);
    }
    // Composite inertias, leaves to root.
    let ic = &mut data.composite;
    ic.copy_from_slice(&data.body_origin_inertia);
    for i in (1..nb).rev() {
        if let Some(p) = model.bodies[i].parent {
            let c = ic[i].to_parent(&data.x_parent[i]);
            ic[p] += c;
        }
    }
    let m = &mut data.mass_matrix;
    let mut col_forces = [Force::ZERO; 6];
    let mut rows = [0.0f64; 6];
    for (i, b) in model.bodies.iter().enumerate() {
        let n = b.joint.nv();
        if n == 0 {
            continue;
        }
        if b.joint == JointKind::Ball {
            ball_columns(model, &data.x_parent, m, i, &ic[i]);
            continue;
        }
        for k in 0..n {
            col_forces[k] = ic[i].mul_motion(&match b.joint {
                JointKind::Revolute { axis } => Motion::new(axis, DVec3::ZERO),
                _ => motion_subspace(&b.joint).0[k],
            });
            joint_force(&b.joint, &col_forces[k], &mut rows);
            for (k2, r) in rows.iter().enumerate().take(n) {
                m[(b.idx_v + k2) * nv + b.idx_v + k] = *r;
            }
        }
        let mut j = i;
        while let Some(p) = model.bodies[j].parent {
            let x = &data.x_parent[j];
            j = p;
            let bj = &model.bodies[j];
            let nj = bj.joint.nv();
            for (k, force) in col_forces.iter_mut().enumerate().take(n) {
                *force = x.force_to_parent(force);
                if nj == 0 {
                    continue;
                }
                joint_force(&bj.joint, force, &mut rows);
                let col = b.idx_v + k;
                for (k2, r) in rows.iter().enumerate().take(nj) {
                    let row = bj.idx_v + k2;
                    m[row * nv + col] = *r;
                    m[col * nv + row] = *r;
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
        if hkk.is_nan() || hkk <= 0.0 {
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
