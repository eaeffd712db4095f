//! Recording of the coordination problems met in muscle mode: the training
//! tuples of the muscle regression network (paper §4.3), which learns the
//! exact QP's activations from `(vec(J^c), F^p, τ_des)`.
//!
//! Under the exact QP the recorded states are the QP's own; under the network
//! coordinator the environment solves the exact QP only for the problems the
//! log keeps, as labels, while the network's activations drive the body: the
//! states a network leads to, labelled by the QP (DAgger, Ross et al. 2011).

use muscle_sim::Coordination;

/// One coordination problem and its exact solution.
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinationSample {
    /// vec(J^c): the non-zero pattern of every column packed in unit order
    /// (`MuscleModel::total_related_dofs` entries), N·m per unit activation.
    pub jc_packed: Vec<f64>,
    /// F^p on the actuated DoFs, N·m.
    pub passive: Vec<f64>,
    /// The desired torque τ_des (stable PD) on the actuated DoFs, N·m.
    pub tau_des: Vec<f64>,
    /// The exact QP's activations, one per unit, in [0, 1].
    pub activations: Vec<f64>,
}

/// Keeps every `every`-th coordination problem offered to it.
#[derive(Clone, Debug)]
pub(crate) struct CoordinationLog {
    every: usize,
    seen: usize,
    samples: Vec<CoordinationSample>,
}

impl CoordinationLog {
    /// A log keeping one problem in `every` (≥ 1).
    pub fn new(every: usize) -> CoordinationLog {
        CoordinationLog {
            every: every.max(1),
            seen: 0,
            samples: vec![],
        }
    }

    /// Counts one coordination problem; true when it is one to keep (then
    /// [`CoordinationLog::push`] it with its exact solution).
    pub fn keeps_next(&mut self) -> bool {
        self.seen += 1;
        (self.seen - 1).is_multiple_of(self.every)
    }

    /// Keeps the problem `c` (coordination data at the solved state), its
    /// desired torque (length nv) and exact solution; `root` is the number of root DoFs.
    pub fn push(&mut self, c: Coordination<'_>, tau_des: &[f64], activations: &[f64], root: usize) {
        self.samples.push(CoordinationSample {
            jc_packed: c.packed().to_vec(),
            passive: c.passive()[root..].to_vec(),
            tau_des: tau_des[root..].to_vec(),
            activations: activations.to_vec(),
        });
    }

    /// The samples kept since the last call.
    pub fn take(&mut self) -> Vec<CoordinationSample> {
        std::mem::take(&mut self.samples)
    }
}
