//! Passive joint forces: viscous damping and joint-limit penalties.
//!
//! Both are integrated implicitly (linearised backward Euler): a spring–damper
//! `τ = −k e − d ė` adds `h d + h² k` to the joint-space armature of the step's
//! ABA solve and evaluates the spring at the predicted error `e + h ė`. This
//! keeps the stiff limit springs and the damping of light segments (toes,
//! hands) stable at 480 Hz whatever their inertia.
//!
//! Limits: for revolute DoFs the angle, for ball joints each component of the
//! joint rotation's rotation vector (exponential-map coordinates, as the
//! original's limits are written), is kept in `[lower, upper]` by a one-sided
//! spring of stiffness `stiffness` and damper `damping` acting beyond the
//! limit only. Ball-joint penalties act along the local angular-velocity
//! axes, which coincide with the rotation-vector axes to first order.

use crate::configuration::ball_rotation_vector;
use crate::model::{JointKind, Model};

/// Joint-limit penalty parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitParams {
    /// Spring stiffness beyond a limit, N·m/rad.
    pub stiffness: f64,
    /// Damping beyond a limit, N·m·s/rad.
    pub damping: f64,
}

impl Default for LimitParams {
    fn default() -> Self {
        LimitParams {
            stiffness: 1000.0,
            damping: 10.0,
        }
    }
}

/// Computes the passive joint forces (damping and limits) at (q, v) for a step
/// of `h` seconds into `tau` and their implicit armature into `armature` (both length nv).
pub fn passive_forces(
    model: &Model,
    q: &[f64],
    v: &[f64],
    h: f64,
    limits: Option<&LimitParams>,
    tau: &mut [f64],
    armature: &mut [f64],
) {
    let d = &model.dofs;
    for k in 0..model.nv {
        tau[k] = -d.damping[k] * v[k];
        armature[k] = h * d.damping[k];
    }
    let Some(lim) = limits else { return };
    for b in &model.bodies {
        let (iq, iv) = (b.idx_q, b.idx_v);
        let mut apply = |k: usize, x: f64| {
            let e = if x > d.upper[k] {
                x - d.upper[k]
            } else if x < d.lower[k] {
                x - d.lower[k]
            } else {
                return;
            };
            tau[k] -= lim.stiffness * (e + h * v[k]) + lim.damping * v[k];
            armature[k] += h * lim.damping + h * h * lim.stiffness;
        };
        match b.joint {
            JointKind::Revolute { .. } => apply(iv, q[iq]),
            JointKind::Ball => {
                let r = ball_rotation_vector(&q[iq..iq + 4]);
                apply(iv, r.x);
                apply(iv + 1, r.y);
                apply(iv + 2, r.z);
            }
            JointKind::Free | JointKind::Fixed => {}
        }
    }
}
