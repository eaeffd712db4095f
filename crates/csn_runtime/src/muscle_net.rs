//! The network coordinator (paper §4.3, §5): muscle regression networks
//! standing in for the exact coordination QP.
//!
//! **Input** — the coordination problem packed as the training tuples of
//! [`crate::CoordinationSample`] are: `x = (vec(J^c), F^p, τ_des)`, i.e.
//! the packed non-zero pattern of J^c in unit order
//! (`MuscleModel::total_related_dofs` entries, N·m per unit activation), then
//! F^p and τ_des on the actuated DoFs (N·m each), so
//! `n_in = total_related_dofs + 2 · n_actuated` ([`input_dim`]).
//!
//! **ONNX contract, version 1** (as the policies', [`crate::onnx`], with
//! its own tensor names): one `float32` input named `coordination`
//! `[batch, n_in]`, one `float32` output named `pre_activation`
//! `[batch, n_units]`: the activations *before* the sigmoid, so several
//! networks compose; any input normalisation is inside the graph.
//!
//! **Composition** — a cascade's networks are weighted by the confidences α
//! of its last decision and summed before one sigmoid
//! ([`crate::csn::compose_activations`]). Until a decision sets α
//! ([`MuscleNetworks::set_alpha`]) the base network acts alone (α = 1, 0, …).

use crate::csn::{Network, NetworkError, compose_logits, sigmoid};
use crate::onnx::{OnnxError, OnnxNetwork};
use muscle_sim::{Coordination, MuscleModel};
use std::path::Path;

/// Name of the muscle network's input tensor.
pub const INPUT_NAME: &str = "coordination";
/// Name of the muscle network's output tensor.
pub const OUTPUT_NAME: &str = "pre_activation";

/// Length of the packed coordination input for `muscles`: `total_related_dofs + 2 · n_actuated`.
pub fn input_dim(muscles: &MuscleModel) -> usize {
    muscles.total_related_dofs() + 2 * muscles.skeleton().n_actuated()
}

/// Packs `(vec(J^c), F^p, τ_des)` into `out` (cleared first): `passive` and
/// `tau_des` on the actuated DoFs only, N·m.
pub fn pack_input(jc_packed: &[f64], passive: &[f64], tau_des: &[f64], out: &mut Vec<f64>) {
    out.clear();
    out.extend_from_slice(jc_packed);
    out.extend_from_slice(passive);
    out.extend_from_slice(tau_des);
}

/// Loads one muscle network from `path`, checking the contract for `muscles`
/// (input dims, output one entry per unit); errors name the file, the
/// expected and the actual dims.
pub fn load(path: &Path, muscles: &MuscleModel, threads: usize) -> Result<OnnxNetwork, OnnxError> {
    OnnxNetwork::load_named(
        path,
        INPUT_NAME,
        OUTPUT_NAME,
        input_dim(muscles),
        muscles.len(),
        threads,
    )
}

/// Why the muscle networks cannot be built or evaluated.
#[derive(Debug, thiserror::Error)]
pub enum MuscleNetError {
    /// [`MuscleNetworks::new`] got no network.
    #[error("muscle networks: none given")]
    NoNetworks,
    /// A network's (input, output) dims differ from the base network's.
    #[error("muscle network {index}: dims {} → {}, the base network's are {} → {}", dims.0, dims.1, base.0, base.1)]
    Dims {
        /// Index of the network.
        index: usize,
        /// Its (input, output) dims.
        dims: (usize, usize),
        /// The base network's (input, output) dims.
        base: (usize, usize),
    },
    /// The number of confidences is not the number of networks.
    #[error("muscle networks: {got} confidences for {networks} networks")]
    Confidences {
        /// Confidences given.
        got: usize,
        /// Networks.
        networks: usize,
    },
    /// A confidence is not finite.
    #[error("muscle networks: confidence {index} is {value}")]
    Confidence {
        /// Index of the confidence.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The output buffer's length is not the number of units.
    #[error("muscle networks: {asked} activations asked for, the networks give {given}")]
    Activations {
        /// Activations asked for.
        asked: usize,
        /// Activations the networks give.
        given: usize,
    },
    /// A network's evaluation failed.
    #[error(transparent)]
    Network(#[from] NetworkError),
}

/// The muscle networks of a cascade, one per node in node order, and the
/// confidences they are composed with.
pub struct MuscleNetworks {
    networks: Vec<Box<dyn Network>>,
    alpha: Vec<f64>,
    input: Vec<f64>,
    pre: Vec<Vec<f64>>,
}

impl MuscleNetworks {
    /// The networks of nodes `0..n` (node 0 the base); all must share input
    /// and output dims.
    pub fn new(networks: Vec<Box<dyn Network>>) -> Result<MuscleNetworks, MuscleNetError> {
        let Some(first) = networks.first() else {
            return Err(MuscleNetError::NoNetworks);
        };
        let (n_in, n_out) = (first.input_dim(), first.output_dim());
        if let Some(i) = networks
            .iter()
            .position(|n| (n.input_dim(), n.output_dim()) != (n_in, n_out))
        {
            let n = &networks[i];
            return Err(MuscleNetError::Dims {
                index: i,
                dims: (n.input_dim(), n.output_dim()),
                base: (n_in, n_out),
            });
        }
        let mut alpha = vec![0.0; networks.len()];
        alpha[0] = 1.0;
        Ok(MuscleNetworks {
            pre: vec![vec![]; networks.len()],
            networks,
            alpha,
            input: Vec::with_capacity(n_in),
        })
    }

    /// Appends the network of the next node (confidence 0 until
    /// [`MuscleNetworks::set_alpha`]); it must share the others' dims.
    pub fn push(&mut self, network: Box<dyn Network>) -> Result<(), MuscleNetError> {
        let dims = (network.input_dim(), network.output_dim());
        let base = (self.input_dim(), self.output_dim());
        if dims != base {
            return Err(MuscleNetError::Dims {
                index: self.networks.len(),
                dims,
                base,
            });
        }
        self.networks.push(network);
        self.alpha.push(0.0);
        self.pre.push(vec![]);
        Ok(())
    }

    /// Number of networks.
    pub fn len(&self) -> usize {
        self.networks.len()
    }

    /// True when there are no networks (never, after construction).
    pub fn is_empty(&self) -> bool {
        self.networks.is_empty()
    }

    /// Packed input length.
    pub fn input_dim(&self) -> usize {
        self.networks[0].input_dim()
    }

    /// Number of activations (muscle units).
    pub fn output_dim(&self) -> usize {
        self.networks[0].output_dim()
    }

    /// Sets the confidences (one per network, the cascade's `Decision::alpha`).
    pub fn set_alpha(&mut self, alpha: &[f64]) -> Result<(), MuscleNetError> {
        if alpha.len() != self.networks.len() {
            return Err(MuscleNetError::Confidences {
                got: alpha.len(),
                networks: self.networks.len(),
            });
        }
        if let Some(k) = alpha.iter().position(|a| !a.is_finite()) {
            return Err(MuscleNetError::Confidence {
                index: k,
                value: alpha[k],
            });
        }
        self.alpha.copy_from_slice(alpha);
        Ok(())
    }

    /// The confidences in use.
    pub fn alpha(&self) -> &[f64] {
        &self.alpha
    }

    /// Activations in (0, 1) for the packed input `x` ([`pack_input`]) into `out` (one per unit).
    pub fn evaluate_packed(&mut self, x: &[f64], out: &mut [f64]) -> Result<(), MuscleNetError> {
        self.logits_packed(x, out)?;
        out.iter_mut().for_each(|z| *z = sigmoid(*z));
        Ok(())
    }

    /// The composed pre-sigmoid outputs `Σ α_n z_n` for the packed input `x`
    /// into `out` (one per unit): what a network trained on top of these adds to.
    pub fn logits_packed(&mut self, x: &[f64], out: &mut [f64]) -> Result<(), MuscleNetError> {
        if out.len() != self.output_dim() {
            return Err(MuscleNetError::Activations {
                asked: out.len(),
                given: self.output_dim(),
            });
        }
        for (i, (net, pre)) in self.networks.iter_mut().zip(&mut self.pre).enumerate() {
            // A network with no weight contributes nothing: skip its evaluation.
            *pre = if self.alpha[i] == 0.0 {
                vec![0.0; out.len()]
            } else {
                net.forward(x)?
            };
        }
        out.copy_from_slice(&compose_logits(&self.pre, &self.alpha));
        Ok(())
    }

    /// Activations for the coordination problem `c` with desired torque
    /// `tau_des` (length nv; its first `root` entries, the root's, are not
    /// part of the input) into `out`.
    pub fn evaluate(
        &mut self,
        c: Coordination<'_>,
        tau_des: &[f64],
        root: usize,
        out: &mut [f64],
    ) -> Result<(), MuscleNetError> {
        let mut x = std::mem::take(&mut self.input);
        pack_input(c.packed(), &c.passive()[root..], &tau_des[root..], &mut x);
        let result = self.evaluate_packed(&x, out);
        self.input = x;
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// out_k = Σ_j w_kj x_j + b_k with fixed weights.
    struct Linear {
        w: Vec<Vec<f64>>,
        b: Vec<f64>,
    }

    impl Network for Linear {
        fn input_dim(&self) -> usize {
            self.w[0].len()
        }
        fn output_dim(&self) -> usize {
            self.b.len()
        }
        fn forward(&mut self, x: &[f64]) -> Result<Vec<f64>, NetworkError> {
            Ok(self
                .w
                .iter()
                .zip(&self.b)
                .map(|(w, b)| b + w.iter().zip(x).map(|(w, x)| w * x).sum::<f64>())
                .collect())
        }
    }

    fn sigmoid(x: f64) -> f64 {
        1.0 / (1.0 + (-x).exp())
    }

    #[test]
    fn packing_is_jc_then_passive_then_tau() {
        let mut x = vec![9.0];
        pack_input(&[1.0, 2.0, 3.0], &[4.0], &[5.0], &mut x);
        assert_eq!(x, [1.0, 2.0, 3.0, 4.0, 5.0]);
    }

    #[test]
    fn networks_compose_with_the_confidences_before_one_sigmoid() {
        let base = Linear {
            w: vec![vec![1.0, 0.0], vec![0.0, 1.0]],
            b: vec![0.0, -1.0],
        };
        let child = Linear {
            w: vec![vec![0.0, 0.0], vec![0.0, 0.0]],
            b: vec![2.0, 4.0],
        };
        let mut nets = MuscleNetworks::new(vec![Box::new(base), Box::new(child)]).unwrap();
        let mut a = [0.0; 2];
        // Before a decision the base acts alone.
        nets.evaluate_packed(&[0.5, 3.0], &mut a).unwrap();
        assert!((a[0] - sigmoid(0.5)).abs() < 1e-15 && (a[1] - sigmoid(2.0)).abs() < 1e-15);
        nets.set_alpha(&[1.0, 0.25]).unwrap();
        nets.evaluate_packed(&[0.5, 3.0], &mut a).unwrap();
        assert!((a[0] - sigmoid(1.0)).abs() < 1e-15 && (a[1] - sigmoid(3.0)).abs() < 1e-15);
        assert!(
            nets.set_alpha(&[1.0])
                .unwrap_err()
                .to_string()
                .contains("1 confidences for 2 networks")
        );
        assert!(
            nets.evaluate_packed(&[0.5, 3.0], &mut [0.0; 3])
                .unwrap_err()
                .to_string()
                .contains("3 activations")
        );
    }

    #[test]
    fn networks_of_different_dims_are_refused() {
        let a = Linear {
            w: vec![vec![1.0, 0.0]],
            b: vec![0.0],
        };
        let b = Linear {
            w: vec![vec![1.0, 0.0, 0.0]],
            b: vec![0.0],
        };
        let e = MuscleNetworks::new(vec![Box::new(a), Box::new(b)])
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("muscle network 1") && e.contains("3 → 1") && e.contains("2 → 1"),
            "{e}"
        );
    }

    #[test]
    fn a_pushed_network_composes_as_the_next_node() {
        let linear = |b: f64, inputs: usize| Linear {
            w: vec![vec![1.0; inputs]],
            b: vec![b],
        };
        let mut nets = MuscleNetworks::new(vec![Box::new(linear(0.0, 2))]).unwrap();
        let e = nets.push(Box::new(linear(0.0, 3))).unwrap_err().to_string();
        assert!(e.contains("muscle network 1") && e.contains("3 → 1"), "{e}");
        nets.push(Box::new(linear(2.0, 2))).unwrap();
        assert_eq!((nets.len(), nets.alpha()), (2, &[1.0, 0.0][..]));
        nets.set_alpha(&[1.0, 0.5]).unwrap();
        let mut a = [0.0];
        nets.evaluate_packed(&[0.25, 0.25], &mut a).unwrap();
        assert!((a[0] - sigmoid(0.5 + 0.5 * 2.5)).abs() < 1e-15);
    }
}
