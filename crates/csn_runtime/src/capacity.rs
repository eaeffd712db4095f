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

/// The units `parent`'s domain varies and `child`'s does not, in `parent`'s order.
pub fn extra_units(parent: &Domain, child: &Domain) -> Vec<usize> {
    parent
        .muscles
        .iter()
        .copied()
        .filter(|u| !child.muscles.contains(u))
        .collect()
}

/// For a `parent` that varies muscle units, the first of `children` (indices
/// into `domains`) whose domain varies every one of them: the parent's
/// distance to it, and so its confidence, is 0 in every state (Algorithm 1
/// takes the nearest child), so such a parent could never act. `None` for a
/// parent varying no units (a cascade on a model without muscles).
pub fn covering_child(parent: &Domain, children: &[usize], domains: &[Domain]) -> Option<usize> {
    if parent.muscles.is_empty() {
        return None;
    }
    children
        .iter()
        .copied()
        .find(|&c| extra_units(parent, &domains[c]).is_empty())
}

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
    let extra = extra_units(parent, child);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn over(muscles: &[usize]) -> Domain {
        Domain {
            muscles: muscles.to_vec(),
            ..Domain::gait_only()
        }
    }

    #[test]
    fn a_parent_inside_a_childs_domain_is_covered() {
        let domains = [over(&[]), over(&[1, 2, 3]), over(&[4])];
        // Units 1 and 2 lie inside child 1's domain: never confident.
        assert_eq!(covering_child(&over(&[2, 1]), &[0, 1], &domains), Some(1));
        // One unit beyond every child: confident where that unit is impaired.
        assert_eq!(covering_child(&over(&[1, 4]), &[1, 2], &domains), None);
        assert_eq!(covering_child(&over(&[1]), &[0, 2], &domains), None);
        // A network varying no units (a model without muscles) is left alone.
        assert_eq!(covering_child(&over(&[]), &[0], &domains), None);
        assert_eq!(extra_units(&over(&[3, 4, 1]), &domains[1]), vec![4]);
    }
}
