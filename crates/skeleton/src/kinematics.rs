//! Forward kinematics, centre of mass, momentum, energy and Jacobians.

use crate::data::Data;
use crate::model::{JointKind, Model};
use crate::spatial::{Force, Motion};
use glam::DVec3;

/// The velocity across body `i`'s joint, `S q̇`, in its link frame.
#[inline]
pub(crate) fn joint_velocity(kind: &JointKind, v: &[f64]) -> Motion {
    match *kind {
        JointKind::Free => Motion::new(DVec3::new(v[3], v[4], v[5]), DVec3::new(v[0], v[1], v[2])),
        JointKind::Ball => Motion::new(DVec3::new(v[0], v[1], v[2]), DVec3::ZERO),
        JointKind::Revolute { axis } => Motion::new(axis * v[0], DVec3::ZERO),
        JointKind::Fixed => Motion::ZERO,
    }
}

/// Projection `Sᵀ f` of a link-frame spatial force onto the joint's DoFs, written to `out`.
#[inline]
pub(crate) fn joint_force(kind: &JointKind, f: &Force, out: &mut [f64]) {
    match *kind {
        JointKind::Free => {
            out[..3].copy_from_slice(&f.f.to_array());
            out[3..6].copy_from_slice(&f.n.to_array());
        }
        JointKind::Ball => out[..3].copy_from_slice(&f.n.to_array()),
        JointKind::Revolute { axis } => out[0] = axis.dot(f.n),
        JointKind::Fixed => {}
    }
}

/// The columns of the joint's motion subspace `S` (link frame), one per DoF.
pub(crate) fn motion_subspace(kind: &JointKind) -> ([Motion; 6], usize) {
    let mut s = [Motion::ZERO; 6];
    let e = [DVec3::X, DVec3::Y, DVec3::Z];
    match *kind {
        JointKind::Free => {
            for k in 0..3 {
                s[k] = Motion::new(DVec3::ZERO, e[k]);
                s[k + 3] = Motion::new(e[k], DVec3::ZERO);
            }
        }
        JointKind::Ball => {
            for k in 0..3 {
                s[k] = Motion::new(e[k], DVec3::ZERO);
            }
        }
        JointKind::Revolute { axis } => s[0] = Motion::new(axis, DVec3::ZERO),
        JointKind::Fixed => {}
    }
    (s, kind.nv())
}

/// Computes link poses (`data.x_parent`, `data.pose`) for configuration `q`.
pub fn forward_kinematics_positions(model: &Model, data: &mut Data, q: &[f64]) {
    for (i, b) in model.bodies.iter().enumerate() {
        let x = model.joint_transform(i, q);
        data.x_parent[i] = x;
        data.pose[i] = match b.parent {
            Some(p) => data.pose[p].compose(&x),
            None => x,
        };
    }
}

/// Computes link poses and body-frame spatial velocities (`data.vel`) for (q, v).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    for (i, b) in model.bodies.iter().enumerate() {
        let x = model.joint_transform(i, q);
        data.x_parent[i] = x;
        let vj = joint_velocity(&b.joint, &v[b.idx_v..]);
        match b.parent {
            Some(p) => {
                data.pose[i] = data.pose[p].compose(&x);
                data.vel[i] = x.motion_to_child(&data.vel[p]) + vj;
            }
            None => {
                data.pose[i] = x;
                data.vel[i] = vj;
            }
        }
    }
}

/// Like [`forward_kinematics`], and also the body-frame spatial accelerations
/// (`data.acc`, without gravity) for joint accelerations `a`.
pub fn forward_kinematics_acceleration(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) {
    forward_kinematics(model, data, q, v);
    for (i, b) in model.bodies.iter().enumerate() {
        let vj = joint_velocity(&b.joint, &v[b.idx_v..]);
        let aj = joint_velocity(&b.joint, &a[b.idx_v..]);
        let bias = data.vel[i].cross_motion(&vj);
        data.acc[i] = match b.parent {
            Some(p) => data.x_parent[i].motion_to_child(&data.acc[p]) + aj + bias,
            None => aj + bias,
        };
    }
}

/// Centre of mass of the whole model in world coordinates, m (needs poses).
pub fn center_of_mass(model: &Model, data: &Data) -> DVec3 {
    let mut s = DVec3::ZERO;
    for (b, x) in model.bodies.iter().zip(&data.pose) {
        s += x.point_to_parent(b.inertia.com) * b.inertia.mass;
    }
    s / model.total_mass()
}

/// World position of body `b`'s centre of mass, m (needs poses).
pub fn body_center_of_mass(model: &Model, data: &Data, b: usize) -> DVec3 {
    data.pose[b].point_to_parent(model.bodies[b].inertia.com)
}

/// World velocity of body `b`'s centre of mass, m/s (needs poses and velocities).
pub fn body_center_of_mass_velocity(model: &Model, data: &Data, b: usize) -> DVec3 {
    let (x, vel, c) = (&data.pose[b], &data.vel[b], model.bodies[b].inertia.com);
    x.rot * (vel.v + vel.w.cross(c))
}

/// Velocity of the centre of mass in world coordinates, m/s (needs poses and velocities).
pub fn center_of_mass_velocity(model: &Model, data: &Data) -> DVec3 {
    momentum(model, data).f / model.total_mass()
}

/// Acceleration of the centre of mass in world coordinates, m/s² (needs
/// [`forward_kinematics_acceleration`]).
pub fn center_of_mass_acceleration(model: &Model, data: &Data) -> DVec3 {
    let mut s = DVec3::ZERO;
    for (i, b) in model.bodies.iter().enumerate() {
        let (v, a, c) = (data.vel[i], data.acc[i], b.inertia.com);
        // Acceleration of the body's COM point, in the link frame.
        let ac = a.v + a.w.cross(c) + v.w.cross(v.v + v.w.cross(c));
        s += data.pose[i].rot * ac * b.inertia.mass;
    }
    s / model.total_mass()
}

/// Total spatial momentum in world coordinates about the world origin:
/// `f` is the linear momentum (kg·m/s), `n` the angular momentum (kg·m²/s).
pub fn momentum(model: &Model, data: &Data) -> Force {
    let mut h = Force::ZERO;
    for (i, b) in model.bodies.iter().enumerate() {
        h += data.pose[i].force_to_parent(&b.inertia.mul_motion(&data.vel[i]));
    }
    h
}

/// Angular momentum about the centre of mass (world axes), kg·m²/s.
pub fn angular_momentum_about_com(model: &Model, data: &Data) -> DVec3 {
    let h = momentum(model, data);
    h.n - center_of_mass(model, data).cross(h.f)
}

/// Kinetic energy, J (needs velocities).
pub fn kinetic_energy(model: &Model, data: &Data) -> f64 {
    model
        .bodies
        .iter()
        .zip(&data.vel)
        .map(|(b, v)| b.inertia.kinetic_energy(v))
        .sum()
}

/// Gravitational potential energy relative to the world origin, J (needs poses).
pub fn potential_energy(model: &Model, data: &Data) -> f64 {
    model
        .bodies
        .iter()
        .zip(&data.pose)
        .map(|(b, x)| -b.inertia.mass * model.gravity.dot(x.point_to_parent(b.inertia.com)))
        .sum()
}

/// Spatial motion of DoF `k`'s unit velocity in world coordinates (about the world origin).
fn dof_motion_world(model: &Model, data: &Data, k: usize) -> Motion {
    let j = model.dof_body[k];
    let b = &model.bodies[j];
    let (s, _) = motion_subspace(&b.joint);
    data.pose[j].motion_to_parent(&s[k - b.idx_v])
}

fn for_each_ancestor_dof(model: &Model, body: usize, mut f: impl FnMut(usize)) {
    let mut j = Some(body);
    while let Some(i) = j {
        let b = &model.bodies[i];
        for k in b.idx_v..b.idx_v + b.joint.nv() {
            f(k);
        }
        j = b.parent;
    }
}

/// Body Jacobian: `J v` is body `body`'s spatial velocity in its link frame.
/// Returned row-major, 6 × nv, rows (ωx, ωy, ωz, vx, vy, vz). Needs poses.
pub fn body_jacobian(model: &Model, data: &Data, body: usize) -> Vec<f64> {
    let nv = model.nv;
    let mut jac = vec![0.0; 6 * nv];
    for_each_ancestor_dof(model, body, |k| {
        let m = data.pose[body].motion_to_child(&dof_motion_world(model, data, k));
        for (r, val) in m.w.to_array().into_iter().chain(m.v.to_array()).enumerate() {
            jac[r * nv + k] = val;
        }
    });
    jac
}

/// Point Jacobian: `J v` is the world-frame velocity of the point fixed on
/// `body` at `local` (link coordinates). Row-major 3 × nv. Needs poses.
pub fn point_jacobian(model: &Model, data: &Data, body: usize, local: DVec3) -> Vec<f64> {
    let nv = model.nv;
    let p = data.pose[body].point_to_parent(local);
    let mut jac = vec![0.0; 3 * nv];
    for_each_ancestor_dof(model, body, |k| {
        let m = dof_motion_world(model, data, k);
        let vel = m.v + m.w.cross(p);
        for (r, val) in vel.to_array().into_iter().enumerate() {
            jac[r * nv + k] = val;
        }
    });
    jac
}
