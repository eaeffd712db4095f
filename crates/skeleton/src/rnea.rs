//! Inverse dynamics by the recursive Newton–Euler algorithm (Featherstone 2008, §5.3).

use crate::data::Data;
use crate::kinematics::{joint_force, joint_velocity};
use crate::model::Model;
use crate::spatial::{Force, Motion};
use glam::DVec3;

/// Inverse dynamics: the joint forces `τ` (written to and returned from
/// `data.tau`) that produce accelerations `a` at (q, v) under gravity, given
/// optional external spatial forces `fext` per body (link frame).
/// `rnea(q, v, 0)` is the bias vector `C(q, v)` (Coriolis, centrifugal, gravity).
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: Option<&[Force]>,
) -> &'a [f64] {
    let a_world = Motion::new(DVec3::ZERO, -model.gravity);
    for (i, b) in model.bodies.iter().enumerate() {
        let x = model.joint_transform(i, q);
        data.x_parent[i] = x;
        let vj = joint_velocity(&b.joint, &v[b.idx_v..]);
        let aj = joint_velocity(&b.joint, &a[b.idx_v..]);
        let (vp, ap) = match b.parent {
            Some(p) => (
                x.motion_to_child(&data.vel[p]),
                x.motion_to_child(&data.c[p]),
            ),
            None => (Motion::ZERO, x.motion_to_child(&a_world)),
        };
        let vel = vp + vj;
        // `data.c` holds the body accelerations (offset by gravity) here.
        let acc = ap + aj + vel.cross_motion(&vj);
        data.vel[i] = vel;
        data.c[i] = acc;
        let inertia = &data.body_inertia[i];
        let mut f = inertia.mul_motion(&acc) + vel.cross_force(&inertia.mul_motion(&vel));
        if let Some(fe) = fext {
            f -= fe[i];
        }
        data.forces[i] = f;
    }
    for i in (0..model.nbodies()).rev() {
        let b = &model.bodies[i];
        let f = data.forces[i];
        joint_force(&b.joint, &f, &mut data.tau[b.idx_v..]);
        if let Some(p) = b.parent {
            let fp = data.x_parent[i].force_to_parent(&f);
            data.forces[p] += fp;
        }
    }
    &data.tau
}
