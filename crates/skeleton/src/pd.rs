//! Stable proportional-derivative control (Tan, Liu & Turk 2011, "Stable
//! Proportional-Derivative Controllers", IEEE CG&A 31(4)).
//!
//! The PD force is evaluated at the *next* time step's predicted state:
//!
//! ```text
//! τ = −Kp (q ⊕ h q̇ ⊖ q̂) − Kd q̇ − h Kd q̈,
//! q̈ = (M + h Kd)⁻¹ (−C + τ_p + τ_d + τ_other)
//! ```
//!
//! with `⊖` the manifold difference (rotation vectors for ball joints), a zero
//! target velocity (as the paper and the original use it) and the root's
//! six entries set to zero (it is unactuated). `(M + h Kd)⁻¹` is applied
//! exactly, by the articulated-body algorithm with `h Kd` as armature, which
//! costs one ABA instead of a mass matrix and its factorisation.

use crate::aba::aba_with_armature;
use crate::configuration::{difference, integrate};
use crate::data::Data;
use crate::model::Model;
use crate::spatial::Force;

/// Stable-PD joint torques toward the target configuration `q_target` for a
/// step of `h` seconds. `tau_other` are the other joint forces that will act
/// during the step (e.g. `data.tau_passive` of the last step, or empty for none) and `fext` the external
/// forces (e.g. the last step's contact forces). Gains come from
/// `model.dofs.kp`/`kv`. Returns a vector of length nv with zero root entries.
pub fn stable_pd(model: &Model, data: &mut Data, q: &[f64], v: &[f64], q_target: &[f64], h: f64, tau_other: &[f64], fext: Option<&[Force]>) -> Vec<f64> {
    let nv = model.nv;
    let mut q_pred = vec![0.0; model.nq];
    integrate(model, q, v, h, &mut q_pred);
    let mut err = vec![0.0; nv];
    difference(model, q_target, &q_pred, &mut err);
    let (kp, kv) = (&model.dofs.kp, &model.dofs.kv);
    let mut tau: Vec<f64> = (0..nv).map(|k| -kp[k] * err[k] - kv[k] * v[k]).collect();
    let mut arm = std::mem::take(&mut data.armature);
    for k in 0..nv {
        // The step treats joint damping implicitly too (see `crate::step`).
        arm[k] = h * (kv[k] + model.dofs.damping[k]);
        data.scratch_nv[k] = tau[k] + tau_other.get(k).copied().unwrap_or(0.0);
    }
    let rhs = std::mem::take(&mut data.scratch_nv);
    let qdd = aba_with_armature(model, data, q, v, &rhs, fext, &arm);
    for k in 0..nv {
        tau[k] -= h * kv[k] * qdd[k];
    }
    data.scratch_nv = rhs;
    data.armature = arm;
    for t in tau.iter_mut().take(model.bodies[0].joint.nv()) {
        *t = 0.0;
    }
    tau
}
