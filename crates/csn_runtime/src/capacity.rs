//! The capacity distance between two domains at a state (Algorithm 1's
//! input to a child's confidence): how far the joint capacity s_joint of the
//! body's muscles, with their conditions, lies from the capacity the same
//! muscles would have if the units a parent's domain varies but the child's
//! does not were healthy ([`crate::csn::capacity_distance`] of the two).
//!
//! A pure function of the muscle model, the skeleton's kinematics and the
//! conditions: it works in a scratch [`MuscleData`] and leaves the
//! simulation's muscle state alone.

use crate::conditions::Domain;
use muscle_sim::{MuscleData, MuscleError, MuscleModel};
use skeleton::Data;

/// The capacity distance between `parent` and `child` for the muscles of
/// `model` under `weakness` and `contracture` (one per unit) at the
/// kinematics of `sk` (poses and velocities current), computed in `scratch`
/// (a workspace made for `model`). 0 when the parent's domain varies no unit
/// the child's does not.
pub fn capacity_distance(
    model: &MuscleModel,
    (weakness, contracture): (&[f64], &[f64]),
    sk: &Data,
    (parent, child): (&Domain, &Domain),
    scratch: &mut MuscleData,
) -> Result<f64, MuscleError> {
    let extra: Vec<usize> = parent
        .muscles
        .iter()
        .copied()
        .filter(|u| !child.muscles.contains(u))
        .collect();
    if extra.is_empty() {
        return Ok(0.0);
    }
    let zero = vec![0.0; model.len()];
    scratch.set_conditions(model, weakness, contracture)?;
    muscle_sim::update_from_kinematics(model, scratch, sk, &zero)?;
    let full = muscle_sim::coordination_data(model, scratch)?
        .s_joint()
        .to_vec();
    let (mut healthy_w, mut healthy_c) = (weakness.to_vec(), contracture.to_vec());
    for &u in &extra {
        (healthy_w[u], healthy_c[u]) = (1.0, 1.0);
    }
    scratch.set_conditions(model, &healthy_w, &healthy_c)?;
    muscle_sim::update_fibres(model, scratch)?;
    let without = muscle_sim::coordination_data(model, scratch)?.s_joint();
    Ok(crate::csn::capacity_distance(
        &full,
        without,
        &vec![1.0; full.len()],
        crate::state::CAPACITY_SCALE,
    ))
}
