//! Phase-based mirroring (paper §4.4, Abdolhosseini et al. 2019): the policy
//! sees only the first half cycle. For φ ≥ 0.5 the state is that of the
//! mirrored body (reflected about the sagittal plane `x = 0`, left and right
//! swapped) half a cycle earlier, and the joint part of its action is
//! reflected back before it is applied. Asymmetric conditions stay correct
//! because the conditions are swapped with their twins too.

use skeleton::{JointVector, Model};

/// Why the mirror maps cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MirroringError {
    /// The skeleton cannot be mirrored.
    #[error(transparent)]
    Model(#[from] skeleton::MirrorError),
    /// The mirror of an actuated DoF's basis vector has no actuated entry.
    #[error("mirror lost a DoF")]
    LostDof,
    /// A muscle unit's twin is not among the units.
    #[error("muscle unit '{unit}' has no twin '{twin}'")]
    NoTwin {
        /// The unit.
        unit: String,
        /// The name its twin would have.
        twin: String,
    },
}

/// What the environment needs to reflect states and actions.
#[derive(Clone, Debug)]
pub struct Mirror {
    /// Twin of each muscle unit (itself when unpaired).
    pub unit_twin: Vec<usize>,
    /// Sign of each actuated DoF under reflection (from the mirror of a vector of ones).
    dof_sign: Vec<f64>,
    /// Twin of each actuated DoF.
    dof_twin: Vec<usize>,
}

impl Mirror {
    /// Builds the maps; fails when the model is not left/right symmetric.
    pub fn new(model: &Model, unit_names: &[String]) -> Result<Mirror, MirroringError> {
        model.mirror_available()?;
        let root = model.bodies[0].joint.nv();
        let n = model.n_actuated();
        // Mirror unit basis vectors to find each DoF's twin and sign.
        let mut dof_twin = vec![0; n];
        let mut dof_sign = vec![0.0; n];
        for k in 0..n {
            let mut e = vec![0.0; model.nv];
            e[root + k] = 1.0;
            let m = model.mirror(&e, JointVector::Tangent)?;
            let (j, s) = m
                .iter()
                .enumerate()
                .skip(root)
                .find(|(_, x)| x.abs() > 0.5)
                .map(|(j, x)| (j - root, x.signum()))
                .ok_or(MirroringError::LostDof)?;
            dof_twin[j] = k;
            dof_sign[j] = s;
        }
        let unit_twin =
            unit_names
                .iter()
                .enumerate()
                .map(|(i, n)| match skeleton::mirror::twin_name(n) {
                    Some(t) => unit_names.iter().position(|x| *x == t).ok_or_else(|| {
                        MirroringError::NoTwin {
                            unit: n.clone(),
                            twin: t.clone(),
                        }
                    }),
                    None => Ok(i),
                })
                .collect::<Result<_, _>>()?;
        Ok(Mirror {
            unit_twin,
            dof_sign,
            dof_twin,
        })
    }

    /// Twin of each actuated DoF: the reflection of `x` is `dof_sign[j] · x[dof_twin[j]]`.
    pub fn dof_twin(&self) -> &[usize] {
        &self.dof_twin
    }

    /// Sign of each actuated DoF under reflection (see [`Mirror::dof_twin`]).
    pub fn dof_sign(&self) -> &[f64] {
        &self.dof_sign
    }

    /// Reflects a vector over the actuated DoFs (displacements, torques).
    pub fn actuated(&self, x: &[f64]) -> Vec<f64> {
        (0..x.len())
            .map(|j| self.dof_sign[j] * x[self.dof_twin[j]])
            .collect()
    }

    /// Reflects joint force capacities `(F_min, F_max, F_p)` per actuated DoF:
    /// where the reflection flips a DoF's sign, minimum and maximum swap.
    pub fn capacity(&self, s: &[[f64; 3]]) -> Vec<[f64; 3]> {
        (0..s.len())
            .map(|j| {
                let [lo, hi, p] = s[self.dof_twin[j]];
                if self.dof_sign[j] > 0.0 {
                    [lo, hi, p]
                } else {
                    [-hi, -lo, -p]
                }
            })
            .collect()
    }

    /// Swaps per-unit values with their twins.
    pub fn units(&self, x: &[f64]) -> Vec<f64> {
        self.unit_twin.iter().map(|&t| x[t]).collect()
    }
}
