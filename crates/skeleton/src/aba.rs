//! Forward dynamics by the articulated-body algorithm (Featherstone 2008, §7.3).

use crate::data::Data;
use crate::kinematics::joint_velocity;
use crate::model::{JointKind, Model};
use crate::spatial::{Force, Motion, SpatialMatrix, outer};
use glam::{DMat3, DVec3};

/// Forward dynamics: the joint accelerations `q̈` (written to and returned
/// from `data.ddq`) for configuration `q`, velocity `v`, joint forces `tau`
/// (length nv; the root's entries are a body-frame force and moment) and
/// optional external spatial forces `fext` on each body (link frame, about the
/// link origin). Gravity is `model.gravity`.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<&[Force]>,
) -> &'a [f64] {
    link_velocities(model, data, q, v);
    aba_from_kinematics(model, data, v, tau, fext, Armature::NONE, None);
    &data.ddq
}

/// `aba` with a joint-space diagonal `armature` (length nv) added to the mass
/// matrix: solves `(M + diag(armature)) q̈ = τ − C(q, v) + Jᵀ f_ext`. Used for
/// stable PD and implicit damping.
pub fn aba_with_armature<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<&[Force]>,
    armature: &[f64],
) -> &'a [f64] {
    link_velocities(model, data, q, v);
    let armature = Armature {
        diagonal: Some(armature),
        joint_blocks: None,
    };
    aba_from_kinematics(model, data, v, tau, fext, armature, None);
    &data.ddq
}

/// Joint transforms and body velocities only (no world poses).
fn link_velocities(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    for (i, b) in model.bodies.iter().enumerate() {
        let x = model.joint_transform(i, q);
        data.x_parent[i] = x;
        let vj = joint_velocity(&b.joint, &v[b.idx_v..]);
        data.vel[i] = match b.parent {
            Some(p) => x.motion_to_child(&data.vel[p]) + vj,
            None => vj,
        };
    }
}

/// What a step's implicit terms add to the joint-space mass matrix.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Armature<'a> {
    /// Per DoF (length nv), added to the diagonal.
    pub diagonal: Option<&'a [f64]>,
    /// Per body, a symmetric block for the DoFs of its parent joint (ball:
    /// 3×3; revolute: `x_axis.x`), times a factor.
    pub joint_blocks: Option<(&'a [DMat3], f64)>,
}

impl Armature<'_> {
    /// Nothing added.
    pub const NONE: Armature<'static> = Armature {
        diagonal: None,
        joint_blocks: None,
    };
}

/// The ABA passes 2 and 3, given `data.x_parent` and `data.vel` for (q, v).
/// `armature` is added to the mass matrix, `added_inertia` (per body, link
/// frame) to the rigid-body inertias: the implicit contact stiffness. Afterwards `data.c[i]` holds
/// body `i`'s spatial acceleration offset by gravity (`a − X·(0, g)`).
pub(crate) fn aba_from_kinematics(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    tau: &[f64],
    fext: Option<&[Force]>,
    armature: Armature,
    added_inertia: Option<&[SpatialMatrix]>,
) {
    let arm = |k: usize| armature.diagonal.map_or(0.0, |a| a[k]);
    let block = |i: usize| {
        armature
            .joint_blocks
            .map_or(DMat3::ZERO, |(blocks, factor)| blocks[i] * factor)
    };
    // Pass 1 (rest): bias accelerations, rigid-body inertias and bias forces.
    for (i, b) in model.bodies.iter().enumerate() {
        let vel = data.vel[i];
        let vj = joint_velocity(&b.joint, &v[b.idx_v..]);
        data.c[i] = vel.cross_motion(&vj);
        let inertia = &data.body_inertia[i];
        data.ia[i] = match added_inertia {
            Some(extra) => *inertia + extra[i],
            None => *inertia,
        };
        let mut pa = vel.cross_force(&inertia.mul_motion(&vel));
        if let Some(f) = fext {
            pa -= f[i];
        }
        data.pa[i] = pa;
    }
    // Pass 2: articulated inertias, leaves to root.
    for i in (0..model.nbodies()).rev() {
        let b = &model.bodies[i];
        let k = b.idx_v;
        let ia = data.ia[i];
        let pa = data.pa[i];
        let (ia_a, pa_a) = match b.joint {
            JointKind::Free => continue,
            JointKind::Fixed => (ia, pa + ia.mul_motion(&data.c[i])),
            JointKind::Revolute { axis } => {
                let u = ia.mul_motion(&Motion::new(axis, DVec3::ZERO));
                let dinv = 1.0 / (axis.dot(u.n) + arm(k) + block(i).x_axis.x);
                let uu = tau[k] - axis.dot(pa.n);
                let aj = &mut data.aba_joint[i];
                aj.un.x_axis = u.n;
                aj.uf.x_axis = u.f;
                aj.dinv.x_axis.x = dinv;
                aj.u.x = uu;
                if b.parent.is_none() {
                    continue;
                }
                let ia_a = SpatialMatrix {
                    a: ia.a - outer(u.n, u.n) * dinv,
                    b: ia.b - outer(u.n, u.f) * dinv,
                    c: ia.c - outer(u.f, u.f) * dinv,
                };
                let pa_a = pa + ia_a.mul_motion(&data.c[i]) + u * (uu * dinv);
                (ia_a, pa_a)
            }
            JointKind::Ball => {
                let d = ia.a
                    + DMat3::from_diagonal(DVec3::new(arm(k), arm(k + 1), arm(k + 2)))
                    + block(i);
                let dinv = d.inverse();
                let uu = DVec3::new(tau[k], tau[k + 1], tau[k + 2]) - pa.n;
                let uf = ia.b.transpose();
                let aj = &mut data.aba_joint[i];
                aj.un = ia.a;
                aj.uf = uf;
                aj.dinv = dinv;
                aj.u = uu;
                if b.parent.is_none() {
                    continue;
                }
                let a_dinv = ia.a * dinv;
                let ia_a = SpatialMatrix {
                    a: ia.a - a_dinv * ia.a,
                    b: ia.b - a_dinv * ia.b,
                    c: ia.c - ia.b.transpose() * dinv * ia.b,
                };
                let x = dinv * uu;
                let pa_a = pa + ia_a.mul_motion(&data.c[i]) + Force::new(ia.a * x, uf * x);
                (ia_a, pa_a)
            }
        };
        if let Some(p) = b.parent {
            let x = data.x_parent[i];
            let contribution = ia_a.to_parent(&x);
            data.ia[p] += contribution;
            data.pa[p] += x.force_to_parent(&pa_a);
        }
    }
    // Pass 3: accelerations, root to leaves. Gravity enters as a fictitious
    // upward acceleration of the world.
    let a_world = Motion::new(DVec3::ZERO, -model.gravity);
    for (i, b) in model.bodies.iter().enumerate() {
        let x = data.x_parent[i];
        let a_parent = match b.parent {
            Some(p) => data.c[p],
            None => a_world,
        };
        let a = x.motion_to_child(&a_parent) + data.c[i];
        let k = b.idx_v;
        // The bias term is no longer needed: `data.c[i]` now stores the body's
        // acceleration (offset by gravity) for its children.
        data.c[i] = match b.joint {
            JointKind::Fixed => a,
            JointKind::Revolute { axis } => {
                let aj = &data.aba_joint[i];
                let qdd =
                    aj.dinv.x_axis.x * (aj.u.x - aj.un.x_axis.dot(a.w) - aj.uf.x_axis.dot(a.v));
                data.ddq[k] = qdd;
                a + Motion::new(axis * qdd, DVec3::ZERO)
            }
            JointKind::Ball => {
                let aj = &data.aba_joint[i];
                let qdd = aj.dinv * (aj.u - aj.un * a.w - aj.uf.transpose() * a.v);
                data.ddq[k..k + 3].copy_from_slice(&qdd.to_array());
                a + Motion::new(qdd, DVec3::ZERO)
            }
            JointKind::Free => {
                let ia = &data.ia[i];
                let rhs = Force::new(
                    DVec3::new(tau[k + 3], tau[k + 4], tau[k + 5]),
                    DVec3::new(tau[k], tau[k + 1], tau[k + 2]),
                ) - data.pa[i]
                    - ia.mul_motion(&a);
                let arm6 = [
                    arm(k),
                    arm(k + 1),
                    arm(k + 2),
                    arm(k + 3),
                    arm(k + 4),
                    arm(k + 5),
                ];
                let qdd = solve_free_joint(ia, arm6, rhs);
                data.ddq[k..k + 6].copy_from_slice(&qdd);
                a + Motion::new(
                    DVec3::new(qdd[3], qdd[4], qdd[5]),
                    DVec3::new(qdd[0], qdd[1], qdd[2]),
                )
            }
        };
    }
}

/// Solves `(Sᵀ I S + diag(arm)) x = Sᵀ rhs` for a free joint, whose velocity
/// order is (linear, angular): a 6×6 dense Cholesky solve.
fn solve_free_joint(ia: &SpatialMatrix, arm: [f64; 6], rhs: Force) -> [f64; 6] {
    let mut m = [[0.0f64; 6]; 6];
    let (a, b, c) = (
        ia.a.to_cols_array_2d(),
        ia.b.to_cols_array_2d(),
        ia.c.to_cols_array_2d(),
    );
    for r in 0..3 {
        for col in 0..3 {
            // [[C, Bᵀ], [B, A]] in (linear, angular) order; glam arrays are column-major.
            m[r][col] = c[col][r];
            m[r][col + 3] = b[r][col];
            m[r + 3][col] = b[col][r];
            m[r + 3][col + 3] = a[col][r];
        }
    }
    for (k, &d) in arm.iter().enumerate() {
        m[k][k] += d;
    }
    let mut x = [rhs.f.x, rhs.f.y, rhs.f.z, rhs.n.x, rhs.n.y, rhs.n.z];
    cholesky_solve6(&mut m, &mut x);
    x
}

/// In-place Cholesky factorisation and solve of a symmetric positive definite 6×6 system.
fn cholesky_solve6(m: &mut [[f64; 6]; 6], x: &mut [f64; 6]) {
    for j in 0..6 {
        let d = m[j][..j].iter().fold(m[j][j], |d, x| d - x * x).sqrt();
        m[j][j] = d;
        for i in j + 1..6 {
            let s = m[i][..j]
                .iter()
                .zip(&m[j][..j])
                .fold(m[i][j], |s, (a, b)| s - a * b);
            m[i][j] = s / d;
        }
    }
    for i in 0..6 {
        let mut s = x[i];
        for k in 0..i {
            s -= m[i][k] * x[k];
        }
        x[i] = s / m[i][i];
    }
    for i in (0..6).rev() {
        let mut s = x[i];
        for k in i + 1..6 {
            s -= m[k][i] * x[k];
        }
        x[i] = s / m[i][i];
    }
}
