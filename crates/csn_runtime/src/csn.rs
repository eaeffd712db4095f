//! The cascaded subsumption network (paper §5): a DAG of policies, each with
//! its parameter domain, composed into one action.
//!
//! - **Confidence** (Algorithm 1): for a network with children, `Δc_i` are the
//!   muscle conditions it covers beyond child `i`; `d_i = ‖W^{1/2} Δs_joint‖`
//!   is the size of the change in joint force capacity those conditions cause
//!   (capacity with the network's conditions minus capacity with `Δc_i` reset
//!   to healthy), taken on the state's scaled `s_joint` entries (× 0.008 per
//!   N·m, [`crate::state::CAPACITY_SCALE`]) with uniform DoF weights. Decision:
//!   as the original, the Euclidean norm of the *scaled* state difference
//!   (the paper's `‖Δsᵀ W Δs‖` would square it, and raw N·m would dwarf the
//!   thresholds): the threshold range below was set on that scale, so a
//!   change of about 30 N·m at one DoF reaches the middle of it. The
//!   original's 0.4 down-weighting of three index ranges hits body positions
//!   through an indexing bug and is not reproduced. The network's confidence is `α = sigmoid(k (d − β))` with `d`
//!   the smallest `d_i` — the distance to the *nearest* child, as the
//!   original computes it (the pseudo-code's comparison reads as a maximum,
//!   which contradicts its variable name `d_min`) — and `β` the threshold
//!   the network outputs, mapped as the original: `β = clip(0.25 + 0.05 u, 0.05, 1)`,
//!   `k = 200`. Decision: the sigmoid is shifted and rescaled to vanish at
//!   `d = 0` ([`Confidence::alpha`]), so that a network none of whose
//!   conditions is present (a healthy body) adds exactly nothing and the
//!   cascade moves as its base (§6.2); the paper's `sigmoid(−kβ)` there
//!   (up to 4.5e-5) is enough to set a 10 s walk apart from the base's. The
//!   base network (no children) always has `α = 1`.
//! - **Actions** (Eq. 13, any number of levels): phase increments add,
//!   `Δφ = Σ α_n Δφ_n`; joint displacements are summed in the tangent space,
//!   `ΔM = Σ α_n ΔM_n`, and applied once to the reference pose, so siblings
//!   commute (Eq. 13 chains `⊕`, which differs only at second order).
//! - **Muscle networks**: pre-sigmoid outputs weighted by the same `α` and
//!   summed, then one sigmoid (§5).

use thiserror::Error;

/// A network evaluated on a state vector (ONNX, or anything else).
pub trait Network: Send {
    /// Input dimension.
    fn input_dim(&self) -> usize;
    /// Output dimension.
    fn output_dim(&self) -> usize;
    /// Evaluates the network on one input.
    fn forward(&mut self, input: &[f64]) -> Result<Vec<f64>, NetworkError>;
}

/// Why a network could not be evaluated on an input.
#[derive(Debug, Error)]
pub enum NetworkError {
    /// The input, or the output the network gave, has the wrong number of entries.
    #[error("{network}: {what} has {got} entries, expected {expected}")]
    Shape {
        /// The network (its model file).
        network: String,
        /// `input` or `output`.
        what: &'static str,
        /// Entries it has.
        got: usize,
        /// Entries the network's dimensions call for.
        expected: usize,
    },
    /// ONNX Runtime failed.
    #[error("{network}: {what}: {source}")]
    Runtime {
        /// The network (its model file).
        network: String,
        /// What failed: making the input tensor, the run, reading the output.
        what: &'static str,
        /// ONNX Runtime's error.
        #[source]
        source: ort::Error,
    },
    /// A lock around the network's state was poisoned (a thread panicked holding it).
    #[error("{0} lock poisoned")]
    Poisoned(&'static str),
}

/// Errors of the cascade.
#[derive(Debug, Error)]
pub enum CsnError {
    /// The DAG or a network's shape is inconsistent.
    #[error("CSN node '{node}': {message}")]
    Structure {
        /// Node name.
        node: String,
        /// What is wrong.
        message: String,
    },
    /// A network failed to evaluate.
    #[error("CSN node '{node}': evaluation failed: {source}")]
    Evaluation {
        /// Node name.
        node: String,
        /// The network's error.
        #[source]
        source: NetworkError,
    },
    /// A network gave the wrong number of values, or a non-finite one.
    #[error(
        "CSN node '{node}': evaluation failed: returned {got} values (non-finite or wrong count)"
    )]
    Output {
        /// Node name.
        node: String,
        /// Values it returned.
        got: usize,
    },
    /// The worker threads of [`Csn::set_threads`] could not be started.
    #[error("CSN: cannot start {threads} network threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// The system's message.
        message: String,
    },
}

/// One policy of the cascade.
pub struct Node {
    /// Name (unique).
    pub name: String,
    /// Indices of its child nodes (the networks it subsumes); empty for the base.
    pub children: Vec<usize>,
    /// The policy: outputs ΔM (actuated DoFs), Δφ and, for nodes with children, β.
    pub policy: Box<dyn Network>,
}

/// Confidence parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Confidence {
    /// Sigmoid slope k.
    pub slope: f64,
    /// β = clip(offset + scale · u, lo, hi) for the network's raw output u.
    pub beta_offset: f64,
    /// See `beta_offset`.
    pub beta_scale: f64,
    /// Lower clip of β.
    pub beta_min: f64,
    /// Upper clip of β.
    pub beta_max: f64,
}

impl Confidence {
    /// The confidence at distance `d` from the nearest child under threshold
    /// `beta`: `(σ(k (d − β)) − σ(−k β)) / (1 − σ(−k β))`, 0 at `d = 0`,
    /// rising to 1 past `β`; it differs from the paper's `σ(k (d − β))` by
    /// less than `σ(−k β)`.
    pub fn alpha(&self, d: f64, beta: f64) -> f64 {
        let floor = sigmoid(-self.slope * beta);
        ((sigmoid(self.slope * (d - beta)) - floor) / (1.0 - floor)).max(0.0)
    }
}

impl Default for Confidence {
    fn default() -> Self {
        Confidence {
            slope: 200.0,
            beta_offset: 0.25,
            beta_scale: 0.05,
            beta_min: 0.05,
            beta_max: 1.0,
        }
    }
}

/// The composed decision of a cascade.
#[derive(Clone, Debug, PartialEq)]
pub struct Decision {
    /// Summed joint displacement (actuated DoFs, action units), weighted by confidence.
    pub joint: Vec<f64>,
    /// Summed phase increment (action units).
    pub phase: f64,
    /// Confidence of every node (1 for the base).
    pub alpha: Vec<f64>,
}

/// A cascade of networks in topological order (children before parents; node 0 the base).
pub struct Csn {
    nodes: Vec<Node>,
    n_joint: usize,
    confidence: Confidence,
    /// Worker threads the networks of a decision are spread over (none: the caller's thread).
    pool: Option<rayon::ThreadPool>,
}

pub(crate) fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

impl Csn {
    /// Builds the cascade; `n_joint` is the number of actuated DoFs.
    pub fn new(nodes: Vec<Node>, n_joint: usize, confidence: Confidence) -> Result<Csn, CsnError> {
        if nodes.is_empty() {
            return Err(CsnError::Structure {
                node: "(none)".into(),
                message: "a cascade needs at least a base network".into(),
            });
        }
        for (i, n) in nodes.iter().enumerate() {
            let err = |m: String| CsnError::Structure {
                node: n.name.clone(),
                message: m,
            };
            if (i == 0) != n.children.is_empty() {
                return Err(err("the first node must be the base (no children) and the only one without children".into()));
            }
            if let Some(c) = n.children.iter().find(|&&c| c >= i) {
                return Err(err(format!(
                    "child index {c} does not come before the node (nodes must be in topological order)"
                )));
            }
            let expected = n_joint + 1 + usize::from(i > 0);
            if n.policy.output_dim() != expected {
                return Err(err(format!(
                    "policy outputs {} values, expected {expected} (ΔM {n_joint}, Δφ 1{})",
                    n.policy.output_dim(),
                    if i > 0 { ", β 1" } else { "" }
                )));
            }
            if nodes[..i].iter().any(|m| m.name == n.name) {
                return Err(err("duplicate node name".into()));
            }
        }
        Ok(Csn {
            nodes,
            n_joint,
            confidence,
            pool: None,
        })
    }

    /// Evaluates the networks of a decision on `threads` worker threads kept
    /// for the cascade's lifetime (1, the default: on the caller's thread).
    pub fn set_threads(&mut self, threads: usize) -> Result<(), CsnError> {
        self.pool = match threads {
            0 | 1 => None,
            n => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| CsnError::Threads {
                        threads: n,
                        message: e.to_string(),
                    })?,
            ),
        };
        Ok(())
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when there are no nodes (never, after construction).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The nodes.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The nodes, taken out (to build a larger cascade on them).
    pub fn into_nodes(self) -> Vec<Node> {
        self.nodes
    }

    /// Evaluates every node on its own state (`states[i]` for node `i`) and
    /// composes the action. `distance(i, child)` returns `d` of Algorithm 1
    /// for node `i` against its child `child`.
    pub fn decide(
        &mut self,
        states: &[Vec<f64>],
        mut distance: impl FnMut(usize, usize) -> f64,
    ) -> Result<Decision, CsnError> {
        if states.len() != self.nodes.len() {
            return Err(CsnError::Structure {
                node: "(cascade)".into(),
                message: format!("{} states for {} nodes", states.len(), self.nodes.len()),
            });
        }
        let mut joint = vec![0.0; self.n_joint];
        let mut phase = 0.0;
        let mut alpha = vec![1.0; self.nodes.len()];
        let c = self.confidence;
        for (node, state) in self.nodes.iter().zip(states) {
            if node.policy.input_dim() != state.len() {
                return Err(CsnError::Structure {
                    node: node.name.clone(),
                    message: format!(
                        "state has {} entries, the policy takes {}",
                        state.len(),
                        node.policy.input_dim()
                    ),
                });
            }
        }
        // The networks are independent: evaluate them on up to `threads` threads.
        let outputs = evaluate_all(&mut self.nodes, states, self.pool.as_ref());
        for (i, (node, out)) in self.nodes.iter().zip(outputs).enumerate() {
            let out = out.map_err(|source| CsnError::Evaluation {
                node: node.name.clone(),
                source,
            })?;
            if out.len() != node.policy.output_dim() || out.iter().any(|x| !x.is_finite()) {
                return Err(CsnError::Output {
                    node: node.name.clone(),
                    got: out.len(),
                });
            }
            if i > 0 {
                let beta = (c.beta_offset + c.beta_scale * out[self.n_joint + 1])
                    .clamp(c.beta_min, c.beta_max);
                let d = node
                    .children
                    .iter()
                    .map(|&ch| distance(i, ch))
                    .fold(f64::INFINITY, f64::min);
                alpha[i] = c.alpha(d, beta);
            }
            for (j, o) in joint.iter_mut().zip(&out[..self.n_joint]) {
                *j += alpha[i] * o;
            }
            phase += alpha[i] * out[self.n_joint];
        }
        Ok(Decision {
            joint,
            phase,
            alpha,
        })
    }
}

/// Evaluates every node on its state, on the threads of `pool` when there is one.
fn evaluate_all(
    nodes: &mut [Node],
    states: &[Vec<f64>],
    pool: Option<&rayon::ThreadPool>,
) -> Vec<Result<Vec<f64>, NetworkError>> {
    use rayon::prelude::*;
    match pool {
        None => nodes
            .iter_mut()
            .zip(states)
            .map(|(n, s)| n.policy.forward(s))
            .collect(),
        Some(pool) => pool.install(|| {
            nodes
                .par_iter_mut()
                .zip(states)
                .with_max_len(1)
                .map(|(n, s)| n.policy.forward(s))
                .collect()
        }),
    }
}

/// Composes muscle-network outputs: `sigmoid(Σ α_n z_n)` of the pre-sigmoid outputs `z_n`.
pub fn compose_activations(pre_sigmoid: &[Vec<f64>], alpha: &[f64]) -> Vec<f64> {
    compose_logits(pre_sigmoid, alpha)
        .into_iter()
        .map(sigmoid)
        .collect()
}

/// The summed pre-sigmoid outputs `Σ α_n z_n` of muscle networks, one per unit.
pub fn compose_logits(pre_sigmoid: &[Vec<f64>], alpha: &[f64]) -> Vec<f64> {
    let m = pre_sigmoid.first().map_or(0, Vec::len);
    (0..m)
        .map(|k| pre_sigmoid.iter().zip(alpha).map(|(z, a)| a * z[k]).sum())
        .collect()
}

/// `‖W^{1/2} s (a − b)‖` for capacities `a` and `b` (per actuated DoF, N·m),
/// DoF weights `w` and the state's capacity scale `s` (1/(N·m)).
pub fn capacity_distance(a: &[[f64; 3]], b: &[[f64; 3]], w: &[f64], scale: f64) -> f64 {
    a.iter()
        .zip(b)
        .zip(w)
        .map(|((x, y), w)| w * (0..3).map(|k| (scale * (x[k] - y[k])).powi(2)).sum::<f64>())
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capacity_distance_is_the_weighted_norm_of_the_scaled_change() {
        let a = [[10.0, 20.0, 5.0], [0.0, 0.0, 0.0]];
        let b = [[10.0, 14.0, 5.0], [-8.0, 0.0, 0.0]];
        // √(1 · (0.5·6)² + 4 · (0.5·8)²) = √(9 + 64)
        assert!((capacity_distance(&a, &b, &[1.0, 4.0], 0.5) - 73f64.sqrt()).abs() < 1e-12);
        assert_eq!(capacity_distance(&a, &a, &[1.0, 4.0], 0.5), 0.0);
    }

    /// A network with fixed outputs that checks its input length.
    struct Constant {
        input: usize,
        out: Vec<f64>,
    }

    impl Network for Constant {
        fn input_dim(&self) -> usize {
            self.input
        }
        fn output_dim(&self) -> usize {
            self.out.len()
        }
        fn forward(&mut self, input: &[f64]) -> Result<Vec<f64>, NetworkError> {
            assert_eq!(input.len(), self.input);
            Ok(self.out.clone())
        }
    }

    fn node(name: &str, children: Vec<usize>, out: Vec<f64>) -> Node {
        Node {
            name: name.into(),
            children,
            policy: Box::new(Constant { input: 4, out }),
        }
    }

    fn states(n: usize) -> Vec<Vec<f64>> {
        vec![vec![0.0; 4]; n]
    }

    #[test]
    fn base_alone_is_its_own_action() {
        let mut csn = Csn::new(
            vec![node("base", vec![], vec![0.1, -0.2, 0.3])],
            2,
            Confidence::default(),
        )
        .unwrap();
        let d = csn.decide(&states(1), |_, _| unreachable!()).unwrap();
        assert_eq!(
            (d.joint, d.phase, d.alpha),
            (vec![0.1, -0.2], 0.3, vec![1.0])
        );
    }

    #[test]
    fn children_with_zero_confidence_leave_the_base_action() {
        let nodes = vec![
            node("base", vec![], vec![0.1, -0.2, 0.3]),
            node("hip", vec![0], vec![5.0, 5.0, 5.0, 0.0]),
        ];
        let mut csn = Csn::new(nodes, 2, Confidence::default()).unwrap();
        // d = 0 (none of the network's conditions present): α = 0, the base's action exactly.
        let d = csn.decide(&states(2), |_, _| 0.0).unwrap();
        assert_eq!(d.alpha[1], 0.0);
        assert_eq!((d.joint[0], d.joint[1], d.phase), (0.1, -0.2, 0.3));
        // Just above 0 it is still far below the threshold.
        let d = csn.decide(&states(2), |_, _| 0.1).unwrap();
        assert!(d.alpha[1] > 0.0 && d.alpha[1] < 1e-12);
        // Far from its child the network is fully confident.
        let d = csn.decide(&states(2), |_, _| 1.0).unwrap();
        assert!((d.alpha[1] - 1.0).abs() < 1e-12);
        assert!((d.joint[0] - 5.1).abs() < 1e-9);
    }

    #[test]
    fn sibling_order_does_not_matter() {
        let mk = |a: Vec<f64>, b: Vec<f64>| {
            vec![
                node("base", vec![], vec![0.1, 0.2, 0.0]),
                node("s1", vec![0], a),
                node("s2", vec![0], b),
            ]
        };
        let dist = |i: usize, _| if i == 1 { 0.3 } else { 0.27 };
        let mut x = Csn::new(
            mk(vec![1.0, 0.0, 0.5, 0.0], vec![0.0, 2.0, -0.5, 1.0]),
            2,
            Confidence::default(),
        )
        .unwrap();
        let mut y = Csn::new(
            mk(vec![0.0, 2.0, -0.5, 1.0], vec![1.0, 0.0, 0.5, 0.0]),
            2,
            Confidence::default(),
        )
        .unwrap();
        let dx = x.decide(&states(3), dist).unwrap();
        let dy = y.decide(&states(3), |i, c| dist(3 - i, c)).unwrap();
        assert!(
            (dx.joint[0] - dy.joint[0]).abs() < 1e-15
                && (dx.joint[1] - dy.joint[1]).abs() < 1e-15
                && (dx.phase - dy.phase).abs() < 1e-15
        );
    }

    #[test]
    fn confidence_uses_the_nearest_child() {
        let nodes = vec![
            node("base", vec![], vec![0.0; 3]),
            node("a", vec![0], vec![0.0; 4]),
            node("b", vec![0], vec![0.0; 4]),
            node("top", vec![1, 2], vec![0.0; 4]),
        ];
        let mut csn = Csn::new(nodes, 2, Confidence::default()).unwrap();
        let d = csn
            .decide(&states(4), |i, c| {
                if i == 3 {
                    if c == 1 { 0.25 } else { 2.0 }
                } else {
                    1.0
                }
            })
            .unwrap();
        assert!(
            (d.alpha[3] - 0.5).abs() < 1e-12,
            "α = sigmoid(k (min d − β)) = sigmoid(0)"
        );
    }

    #[test]
    fn structure_errors_are_named() {
        let e = Csn::new(
            vec![node("base", vec![], vec![0.0; 2])],
            2,
            Confidence::default(),
        )
        .err()
        .unwrap()
        .to_string();
        assert!(
            e.contains("'base'") && e.contains("outputs 2") && e.contains("expected 3"),
            "{e}"
        );
        let e = Csn::new(
            vec![
                node("base", vec![], vec![0.0; 3]),
                node("x", vec![1], vec![0.0; 4]),
            ],
            2,
            Confidence::default(),
        )
        .err()
        .unwrap()
        .to_string();
        assert!(e.contains("'x'") && e.contains("topological"), "{e}");
        let mut csn = Csn::new(
            vec![node("base", vec![], vec![0.0; 3])],
            2,
            Confidence::default(),
        )
        .unwrap();
        let e = csn
            .decide(&[vec![0.0; 3]], |_, _| 0.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 entries") && e.contains("takes 4"), "{e}");
    }

    #[test]
    fn threaded_evaluation_gives_the_same_decision() {
        let mk = || {
            vec![
                node("base", vec![], vec![0.1, 0.2, 0.3]),
                node("a", vec![0], vec![1.0, 0.0, 0.5, 0.0]),
                node("b", vec![0], vec![0.0, 2.0, -0.5, 1.0]),
            ]
        };
        let mut one = Csn::new(mk(), 2, Confidence::default()).unwrap();
        let mut two = Csn::new(mk(), 2, Confidence::default()).unwrap();
        two.set_threads(2).unwrap();
        let d1 = one
            .decide(&states(3), |i, _| 0.2 + 0.05 * i as f64)
            .unwrap();
        let d2 = two
            .decide(&states(3), |i, _| 0.2 + 0.05 * i as f64)
            .unwrap();
        assert_eq!(d1, d2);
    }

    #[test]
    fn muscle_outputs_compose_before_the_sigmoid() {
        let a = compose_activations(&[vec![0.0, 2.0], vec![1.0, -2.0]], &[1.0, 0.5]);
        assert!((a[0] - sigmoid(0.5)).abs() < 1e-15 && (a[1] - sigmoid(1.0)).abs() < 1e-15);
    }
}
