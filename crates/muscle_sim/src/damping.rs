//! The muscles' force–velocity damping in joint space, for a step to take
//! implicitly.
//!
//! A unit's tension `F = a f^c(L, L̇) + f^p(L)` grows with its lengthening
//! velocity `L̇ = −j_mᵀ v` (`j_m` its moment arms, [`crate::coordination`]),
//! at the rate `d_m = a ∂f^c/∂L̇ ≥ 0` (N·s/m, [`crate::FiberState::active_damping`]),
//! so the muscles damp the joints with `D = Σ_m d_m j_m j_mᵀ` (N·m·s/rad).
//! Applied explicitly over a step of `h` seconds this damping is unstable
//! wherever `h D` exceeds twice the inertia it acts on: a light segment such
//! as the shoulder girdle, held by active muscles, then oscillates at the
//! step rate and explodes.
//!
//! The step takes instead, per joint, a block-diagonal bound of `D`
//! implicitly. For a unit spanning `p` joints, Cauchy–Schwarz gives
//! `(Σ_j j_{m,j}ᵀ x_j)² ≤ p Σ_j (j_{m,j}ᵀ x_j)²`, so
//! `D̂ = Σ_m p d_m blockdiag_j(j_{m,j} j_{m,j}ᵀ) ≥ D`. Solving
//! `(M + h D̂) Δv = h τ(v)` (the forces at the step's start, `D̂` as armature),
//! every mode of `M v̇ = −D v` decays without overshoot, `h xᵀD x / xᵀ(M + h D̂) x < 1`,
//! whatever `h` or the inertia, and the step stays first-order consistent
//! (`D̂` enters as `h D̂`). Rigid motions of the whole body are not damped:
//! muscle forces are internal and the root has no block.

use crate::coordination::unit_moment_arms;
use crate::data::{MuscleData, Stage};
use crate::model::MuscleModel;
use glam::{DMat3, DVec3};
use skeleton::JointKind;

/// Computes the bound `D̂` (see the module docs) into `data.joint_damping`
/// from the activations, fibre states and per-unit-tension wrenches of
/// `data` (the last step of [`crate::set_activations`]). Allocation-free.
pub(crate) fn update_joint_damping(model: &MuscleModel, data: &mut MuscleData) {
    data.joint_damping.iter_mut().for_each(|b| *b = DMat3::ZERO);
    let bodies = &model.skeleton.bodies;
    // A coordination step computed the moment arms of this geometry already.
    let moment_arms_current = data.stage == Stage::Coordinated;
    for (mi, unit) in model.units.iter().enumerate() {
        let d = data.activation[mi] * data.fiber[mi].active_damping;
        if d <= 0.0 {
            continue;
        }
        if !moment_arms_current {
            unit_moment_arms(model, data, unit);
        }
        let weight = unit.joints.len() as f64 * d;
        for j in &model.joints[unit.joints.clone()] {
            let r = &data.moment_arm[j.slot..];
            let block = &mut data.joint_damping[j.body];
            match bodies[j.body].joint {
                JointKind::Revolute { .. } => block.x_axis.x += weight * r[0] * r[0],
                JointKind::Ball => {
                    let r = DVec3::new(r[0], r[1], r[2]);
                    *block += DMat3::from_cols(r * r.x, r * r.y, r * r.z) * weight;
                }
                JointKind::Free | JointKind::Fixed => {}
            }
        }
    }
}
