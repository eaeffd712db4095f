//! Coordination data at the current state (paper Eq. 4):
//! `τ = Σ_m j_m (f^c_m a_m + f^p_m) = J^c A + F^p`.
//!
//! - `j_m = −∂L_m/∂q` (m, or m/rad): the generalised force per newton of
//!   tension, obtained by walking the joints the unit spans: for spanned joint
//!   body k with world origin `o_k` and rotation `R_k`, the unit's wrench on
//!   the bodies beyond the joint (sum of their per-unit-tension wrenches, about
//!   the world origin, `(n, f)`) gives the moment about the joint
//!   `n_k = n − o_k × f`, projected on the joint's motion axes (ball: `R_kᵀ n_k`,
//!   revolute: `(R_k axis) · n_k`). Only the related DoFs are visited; the
//!   other entries, the root's included, are zero because muscle forces are
//!   internal.
//! - `J^c[:, m] = j_m · f^c_m` with `f^c_m` the tendon force per unit
//!   activation at the current length and velocity (N·m per unit activation),
//!   stored sparse over the unit's related DoFs.
//! - `F^p = Σ_m j_m f^p_m` (nv, N·m).
//! - `s_joint = (F^c_min, F^c_max, F^p)` per actuated DoF, with F^c_min and
//!   F^c_max the row sums of the negative and of the positive entries of J^c,
//!   as in the original code (§2.4): the least and the most contractile torque
//!   the muscles around the DoF produce when each is either off or fully on.

use crate::data::{MuscleData, Stage};
use crate::error::MuscleError;
use crate::model::{MuscleModel, MuscleUnit};
use skeleton::{Force, JointKind};

/// Computes J^c, F^p and s_joint from the geometry and forces of the last
/// [`crate::update()`]. Allocation-free.
pub fn coordination_data<'a>(
    model: &'a MuscleModel,
    data: &'a mut MuscleData,
) -> Result<Coordination<'a>, MuscleError> {
    if !data.stage.has_fibres() {
        return Err(MuscleError::Usage(
            "coordination_data needs the muscle state: call update first".into(),
        ));
    }
    data.passive.iter_mut().for_each(|x| *x = 0.0);
    for (mi, unit) in model.units.iter().enumerate() {
        unit_moment_arms(model, data, unit);
        let fiber = &data.fiber[mi];
        for s in unit.slots.clone() {
            let r = data.moment_arm[s];
            data.jc[s] = r * fiber.active_force;
            data.passive[model.slot_dofs[s]] += r * fiber.passive_force;
        }
    }
    let root = model.root_nv;
    for (k, sj) in data.s_joint.iter_mut().enumerate() {
        *sj = [0.0, 0.0, data.passive[root + k]];
    }
    for (s, &dof) in model.slot_dofs.iter().enumerate() {
        let v = data.jc[s];
        let e = &mut data.s_joint[dof - root];
        if v < 0.0 {
            e[0] += v;
        } else {
            e[1] += v;
        }
    }
    data.stage = Stage::Coordinated;
    Ok(Coordination { model, data })
}

/// Writes the moment arms `j_m = −∂L/∂q` of `unit` (m, or m/rad) on the
/// joints it spans into its slots of `data.moment_arm`, from the
/// per-unit-tension wrenches of the last update (see the module docs).
pub(crate) fn unit_moment_arms(model: &MuscleModel, data: &mut MuscleData, unit: &MuscleUnit) {
    let bodies = &model.skeleton.bodies;
    let wrenches = &data.unit_wrench[unit.touched.clone()];
    for j in &model.joints[unit.joints.clone()] {
        let mut w = Force::ZERO;
        let mut mask = j.mask;
        while mask != 0 {
            let t = mask.trailing_zeros() as usize;
            w += wrenches[t];
            mask &= mask - 1;
        }
        let x = &data.pose[j.body];
        let n = w.n - x.pos.cross(w.f);
        let s = j.slot;
        match bodies[j.body].joint {
            JointKind::Revolute { axis } => data.moment_arm[s] = (x.rot * axis).dot(n),
            JointKind::Ball => {
                let local = x.rot.transpose() * n;
                data.moment_arm[s..s + 3].copy_from_slice(&local.to_array());
            }
            // Spanned joints always have DoFs and the free joint is the root, never spanned.
            JointKind::Free | JointKind::Fixed => {}
        }
    }
}

/// A read-only view of the coordination data of the current state.
#[derive(Clone, Copy, Debug)]
pub struct Coordination<'a> {
    model: &'a MuscleModel,
    data: &'a MuscleData,
}

impl<'a> Coordination<'a> {
    /// The view of data whose coordination data is current (after [`coordination_data`]).
    pub fn of(
        model: &'a MuscleModel,
        data: &'a MuscleData,
    ) -> Result<Coordination<'a>, MuscleError> {
        if data.stage != Stage::Coordinated {
            return Err(MuscleError::Usage(
                "no coordination data for the current state: call coordination_data after update"
                    .into(),
            ));
        }
        Ok(Coordination { model, data })
    }

    /// Column m of J^c: the related DoF indices (into v) and the values, N·m per unit activation.
    pub fn column(&self, m: usize) -> (&'a [usize], &'a [f64]) {
        let r = self.model.units[m].slots.clone();
        (&self.model.slot_dofs[r.clone()], &self.data.jc[r])
    }

    /// The moment arms `−∂L_m/∂q` of unit m on its related DoFs, m (per rad).
    pub fn moment_arms(&self, m: usize) -> &'a [f64] {
        &self.data.moment_arm[self.model.units[m].slots.clone()]
    }

    /// vec(J^c): the non-zero pattern of every column packed in unit order
    /// (length [`MuscleModel::total_related_dofs`]), the regression input of the paper's §4.3.
    pub fn packed(&self) -> &'a [f64] {
        &self.data.jc
    }

    /// F^p, the passive generalised force (length nv, root entries zero), N·m.
    pub fn passive(&self) -> &'a [f64] {
        &self.data.passive
    }

    /// `(F^c_min, F^c_max, F^p)` per actuated DoF (entry k is DoF `root_dofs() + k`), N·m.
    pub fn s_joint(&self) -> &'a [[f64; 3]] {
        &self.data.s_joint
    }

    /// `τ = J^c a + F^p` for activations `a` (length M) into `out` (length nv).
    pub fn torque(&self, activations: &[f64], out: &mut [f64]) -> Result<(), MuscleError> {
        let m = self.model.units.len();
        if activations.len() != m {
            return Err(MuscleError::Shape {
                what: "activations",
                got: activations.len(),
                expected: m,
            });
        }
        if out.len() != self.data.passive.len() {
            return Err(MuscleError::Shape {
                what: "torque output",
                got: out.len(),
                expected: self.data.passive.len(),
            });
        }
        out.copy_from_slice(&self.data.passive);
        for (u, &a) in self.model.units.iter().zip(activations) {
            for s in u.slots.clone() {
                out[self.model.slot_dofs[s]] += self.data.jc[s] * a;
            }
        }
        Ok(())
    }

    /// The actuated rows of J^c as a dense row-major (nv − root) × M matrix into `out`.
    pub fn dense_actuated(&self, out: &mut [f64]) -> Result<(), MuscleError> {
        let m = self.model.units.len();
        let n = self.model.n_actuated();
        if out.len() != n * m {
            return Err(MuscleError::Shape {
                what: "dense J^c output",
                got: out.len(),
                expected: n * m,
            });
        }
        out.iter_mut().for_each(|x| *x = 0.0);
        for (mi, u) in self.model.units.iter().enumerate() {
            for s in u.slots.clone() {
                out[(self.model.slot_dofs[s] - self.model.root_nv) * m + mi] = self.data.jc[s];
            }
        }
        Ok(())
    }
}
