//! Stable proportional-derivative control (Tan, Liu & Turk 2011, "Stable
//! Proportional-Derivative Controllers", IEEE CG&A 31(4)).
//!
//! The PD force is evaluated at the *next* time step's predicted state:
//!
//! ```text
//! τ = −Kp (q ⊕ h q̇ ⊖ q̂) − Kd q̇ − h Kd q̈,
//! q̈ = (M + h Kd + A)⁻¹ (−C + τ_p + τ_d + τ_other + Jᵀ f_ext)
//! ```
//!
//! with `⊖` the manifold difference (rotation vectors for ball joints), a zero
//! target velocity (as the paper and the original use it; with a target
//! velocity `v̂`, [`stable_pd_prepared_tracking`], the damping acts on
//! `q̇ − v̂` instead) and the root's six entries set to zero (it is unactuated). `A` and `f_ext` are what the step
//! itself will use: the implicit armature of damping and limits, and the
//! contact forces with their implicit stiffness ([`stable_pd_prepared`]), so
//! the prediction `q̈` matches the step. `(M + h Kd + A)⁻¹` is applied exactly
//! by the articulated-body algorithm with `h Kd + A` as armature: one ABA
//! instead of a mass matrix and its factorisation.

use crate::aba::{Armature, aba_from_kinematics};
use crate::configuration::{difference, integrate};
use crate::data::Data;
use crate::kinematics::forward_kinematics;
use crate::model::Model;
use crate::spatial::Force;

/// Stable-PD joint torques toward `q_target` for a step of `h` seconds from
/// (q, v), with `tau_other` (length nv, or empty) other joint forces and
/// `fext` external forces held constant over the step, joint damping treated
/// implicitly. Gains come from `model.dofs.kp`/`kv`. Returns a vector of
/// length nv with zero root entries.
#[allow(clippy::too_many_arguments)]
pub fn stable_pd(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    q_target: &[f64],
    h: f64,
    tau_other: &[f64],
    fext: Option<&[Force]>,
) -> Vec<f64> {
    forward_kinematics(model, data, q, v);
    for k in 0..model.nv {
        data.armature[k] = h * model.dofs.damping[k];
        data.tau_passive[k] = tau_other.get(k).copied().unwrap_or(0.0);
    }
    match fext {
        Some(f) => data.fext.copy_from_slice(f),
        None => data.fext.iter_mut().for_each(|f| *f = Force::ZERO),
    }
    let mut tau = vec![0.0; model.nv];
    spd_torques(model, data, q, v, q_target, None, h, false, &mut tau);
    tau
}

/// Stable-PD torques for the step that [`crate::prepare_step`] has just set up
/// in `data` (kinematics, external and contact forces, passive forces and
/// their implicit armature), toward `q_target`.
pub fn stable_pd_prepared(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    q_target: &[f64],
    h: f64,
) -> Vec<f64> {
    stable_pd_prepared_tracking(model, data, q, v, q_target, None, h)
}

/// [`stable_pd_prepared`] with the damping toward the target velocity
/// `v_target` (layout of `v`; `None`: zero) instead of toward rest.
pub fn stable_pd_prepared_tracking(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    q_target: &[f64],
    v_target: Option<&[f64]>,
    h: f64,
) -> Vec<f64> {
    let mut tau = vec![0.0; model.nv];
    stable_pd_prepared_tracking_into(model, data, q, v, q_target, v_target, h, &mut tau);
    tau
}

/// [`stable_pd_prepared_tracking`] into `tau` (length nv), without allocating.
#[allow(clippy::too_many_arguments)]
pub fn stable_pd_prepared_tracking_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    q_target: &[f64],
    v_target: Option<&[f64]>,
    h: f64,
    tau: &mut [f64],
) {
    spd_torques(model, data, q, v, q_target, v_target, h, true, tau);
}

/// Needs `data.x_parent`, `data.vel`, `data.fext`, `data.tau_passive` and
/// `data.armature` set for the step. Writes the torques into `tau` (length nv).
#[allow(clippy::too_many_arguments)]
fn spd_torques(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    q_target: &[f64],
    v_target: Option<&[f64]>,
    h: f64,
    with_contact: bool,
    tau: &mut [f64],
) {
    assert_eq!(
        tau.len(),
        model.nv,
        "stable PD: tau has length {}, the model nv {}",
        tau.len(),
        model.nv
    );
    let mut s = std::mem::take(&mut data.pd);
    integrate(model, q, v, h, &mut s.q_pred);
    difference(model, q_target, &s.q_pred, &mut s.err);
    let (kp, kv) = (&model.dofs.kp, &model.dofs.kv);
    let target_v = |k: usize| v_target.map_or(0.0, |t| t[k]);
    for k in 0..model.nv {
        tau[k] = -kp[k] * s.err[k] - kv[k] * (v[k] - target_v(k));
        s.arm[k] = data.armature[k] + h * kv[k];
        s.rhs[k] = tau[k] + data.tau_passive[k];
    }
    let fext = std::mem::take(&mut data.fext);
    let added = with_contact.then(|| std::mem::take(&mut data.contact.added_inertia));
    aba_from_kinematics(
        model,
        data,
        v,
        &s.rhs,
        Some(&fext),
        Armature {
            diagonal: Some(&s.arm),
            joint_blocks: None,
        },
        added.as_deref(),
    );
    data.fext = fext;
    if let Some(a) = added {
        data.contact.added_inertia = a;
    }
    data.pd = s;
    for k in 0..model.nv {
        tau[k] -= h * kv[k] * data.ddq[k];
    }
    for t in tau.iter_mut().take(model.bodies[0].joint.nv()) {
        *t = 0.0;
    }
}
