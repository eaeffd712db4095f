//! A batch of GaitNet environments stepped in parallel, independent of
//! Python: the engine of `gaitnet.VecEnv`.
//!
//! Each environment owns its random stream (derived from the reset seed and
//! its index), so results do not depend on the number of threads or their
//! scheduling. **Auto-reset** (Gymnasium's "same-step" mode): when an
//! episode ends in a step, the state it ended in is written to that row of
//! `final_obs` and the environment is reset at once with new conditions
//! sampled from the domain and a start phase uniform in [0, 1); the row of
//! `obs` then holds the first state of the new episode.
//!
//! With a cascade, the frozen networks of a CSN manifest run inside every
//! environment (ONNX Runtime, one intra-op thread) and the trained network's
//! action joins theirs as one more node of the cascade (Algorithm 1, Eq. 13).

use crate::batch_config::{BatchConfig, BatchConfigError};
use csn_runtime::csn::{Confidence, Network, NetworkError, Node};
use csn_runtime::{
    Csn, Domain, Env, EnvError, MuscleDraw, MuscleNetworks, RewardTerms, Sampling, Termination,
};
use muscle_sim::MuscleModel;
use rayon::prelude::*;
use skeleton::SplitMix64;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// The trained network's node in a cascade: returns the action the trainer supplied.
struct Supplied {
    n_in: usize,
    action: Arc<Mutex<Vec<f64>>>,
}

impl Network for Supplied {
    fn input_dim(&self) -> usize {
        self.n_in
    }

    fn output_dim(&self) -> usize {
        self.action.lock().map_or(0, |a| a.len())
    }

    fn forward(&mut self, _input: &[f64]) -> Result<Vec<f64>, NetworkError> {
        self.action
            .lock()
            .map(|a| a.clone())
            .map_err(|_| NetworkError::Poisoned("supplied action"))
    }
}

/// The cascade of one environment: frozen nodes, then the trained node last.
struct Cascade {
    csn: Csn,
    domains: Vec<Domain>,
    supplied: Arc<Mutex<Vec<f64>>>,
    /// The frozen nodes' muscle networks, when the manifest lists them and
    /// coordination problems are recorded: what the trained node's muscle
    /// network adds to ([`RecordedProblem::frozen_logits`]).
    frozen_muscles: Option<MuscleNetworks>,
}

/// A recorded coordination problem with what a muscle network trained on it
/// composes with: in a cascade the trained node's network adds `alpha` times
/// its pre-sigmoid output to `frozen_logits` (paper §5, logit sums).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedProblem {
    /// The problem and the exact QP's solution.
    pub sample: csn_runtime::CoordinationSample,
    /// Confidence α of the trained node in the problem's control step (1 without a cascade).
    pub alpha: f64,
    /// `Σ α_n z_n` of the frozen nodes' muscle networks on the problem, one
    /// per unit (empty without a cascade or when its networks list none).
    pub frozen_logits: Vec<f64>,
}

/// One environment and its bookkeeping.
struct Slot {
    env: Env,
    rng: SplitMix64,
    cascade: Option<Cascade>,
    /// Problems recorded under a cascade, stamped with their control step's confidences.
    recorded: Vec<RecordedProblem>,
    episode_return: f64,
    episode_length: u64,
}

/// What one environment reports for a step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepInfo {
    /// The reward, term by term.
    pub reward: RewardTerms,
    /// Why the episode failed, if it did in this step.
    pub termination: Option<Termination>,
    /// True when the horizon was reached in this step.
    pub truncated: bool,
    /// Return and length (control steps) of the episode that ended in this step.
    pub episode: Option<(f64, u64)>,
    /// Confidence α of the trained node (cascade only).
    pub alpha: Option<f64>,
    /// Exact-QP solves of the step that did not reach their tolerance.
    pub unconverged_solves: usize,
}

/// Why a batch step failed.
#[derive(Clone, Debug, PartialEq)]
pub enum BatchStepError {
    /// Malformed actions or output rows, or an environment refused its input.
    Input(String),
    /// An environment's policy or simulation step failed
    /// ([`EnvError::Policy`], [`EnvError::Simulation`]); the message names the environment.
    Simulation(String),
}

impl From<String> for BatchStepError {
    fn from(message: String) -> Self {
        BatchStepError::Input(message)
    }
}

impl std::fmt::Display for BatchStepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BatchStepError::Input(m) | BatchStepError::Simulation(m) => f.write_str(m),
        }
    }
}

/// The rows one environment writes.
pub struct Row<'a> {
    /// Observation after the step (after the auto-reset when the episode ended).
    pub obs: &'a mut [f32],
    /// The state the episode ended in (left untouched when it goes on).
    pub final_obs: &'a mut [f32],
    /// Total reward.
    pub reward: &'a mut f32,
    /// Ended by failure.
    pub terminated: &'a mut bool,
    /// Ended by the horizon.
    pub truncated: &'a mut bool,
}

/// A batch of environments.
pub struct EnvBatch {
    slots: Vec<Slot>,
    pool: rayon::ThreadPool,
    domain: Domain,
    sampling: Sampling,
    obs_dim: usize,
    action_dim: usize,
    n_actuated: usize,
    /// (unit, actuated DoF) of each packed J^c entry.
    pattern: Vec<(usize, usize)>,
    unit_names: Vec<String>,
    started: bool,
    /// Built with a network coordinator (config `muscle_network`).
    network_coordinator: bool,
    /// The frozen networks' manifest when the batch trains a cascade child (config `cascade`).
    cascade_manifest: Option<std::path::PathBuf>,
}

/// Why a batch cannot be built, reset or given a muscle network.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// `n` was 0.
    #[error("VecEnv: the number of environments must be at least 1")]
    NoEnvironments,
    /// The model could not be loaded.
    #[error("{0}")]
    Model(String),
    /// The configuration does not fit the model.
    #[error(transparent)]
    Config(#[from] BatchConfigError),
    /// The thread pool could not be built.
    #[error("VecEnv: thread pool: {0}")]
    ThreadPool(String),
    /// One environment failed.
    #[error("environment {index}: {message}")]
    Environment {
        /// Index of the environment.
        index: usize,
        /// What failed.
        message: String,
    },
    /// A buffer has the wrong length.
    #[error("{what} has {got} entries, expected {expected}")]
    Length {
        /// The buffer (`obs`, `actions`).
        what: String,
        /// Its length.
        got: usize,
        /// The length it needs.
        expected: usize,
    },
    /// The model is not left/right symmetric.
    #[error(transparent)]
    Mirror(#[from] csn_runtime::mirroring::MirroringError),
    /// The cascade's manifest could not be loaded.
    #[error(transparent)]
    Manifest(#[from] csn_runtime::manifest::ManifestError),
    /// The cascade with the trained node is invalid.
    #[error("{0}")]
    Cascade(String),
    /// The muscle network could not be loaded.
    #[error("{0}")]
    MuscleNetwork(String),
    /// [`EnvBatch::set_muscle_network`] on a batch built without one.
    #[error("{}: this batch coordinates with the exact QP; build it with config `muscle_network` to use a network", path.display())]
    ExactQp {
        /// The network given.
        path: std::path::PathBuf,
    },
}

impl From<BatchError> for BatchStepError {
    fn from(e: BatchError) -> Self {
        BatchStepError::Input(e.to_string())
    }
}

fn env_err(i: usize, e: impl std::fmt::Display) -> BatchError {
    BatchError::Environment {
        index: i,
        message: e.to_string(),
    }
}

/// The network coordinator for `muscles` with the trained node's ONNX muscle
/// network at `path`: that network alone, or, training a cascade child, after
/// the muscle networks of the frozen manifest `cascade`, one per node, so
/// that [`Env::step_csn`] composes them all with its decision's confidences
/// (paper §5, logit sums).
fn coordinator_networks(
    path: &Path,
    cascade: Option<&Path>,
    muscles: &MuscleModel,
) -> Result<MuscleNetworks, BatchError> {
    let muscle_err = |e: &dyn std::fmt::Display| BatchError::MuscleNetwork(e.to_string());
    let trained =
        Box::new(csn_runtime::muscle_net::load(path, muscles, 1).map_err(|e| muscle_err(&e))?);
    match cascade {
        None => MuscleNetworks::new(vec![trained]).map_err(|e| muscle_err(&e)),
        Some(manifest) => {
            let mut nets = csn_runtime::manifest::load_muscle_networks(manifest, muscles, 1)?;
            nets.push(trained).map_err(|e| muscle_err(&e))?;
            Ok(nets)
        }
    }
}

/// `Σ α_n z_n` of the frozen muscle networks `nets` (confidences `alpha`) on a recorded problem.
fn frozen_logits(
    nets: &mut MuscleNetworks,
    alpha: &[f64],
    s: &csn_runtime::CoordinationSample,
) -> Result<Vec<f64>, csn_runtime::muscle_net::MuscleNetError> {
    nets.set_alpha(alpha)?;
    let mut x = Vec::with_capacity(nets.input_dim());
    csn_runtime::muscle_net::pack_input(&s.jc_packed, &s.passive, &s.tau_des, &mut x);
    let mut out = vec![0.0; nets.output_dim()];
    nets.logits_packed(&x, &mut out)?;
    Ok(out)
}

fn write_row(dst: &mut [f32], src: &[f64]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = *s as f32;
    }
}

/// The domain's units `units` grouped for one draw each: the muscles of one of
/// `functional` (anatomical names) together, every other anatomical muscle
/// alone; each group's units on the left and on the right. A functional group
/// naming a muscle none of `units` belongs to is an error (`domain.groups`).
fn muscle_groups(
    anatomy: &anatomy::Anatomy,
    units: &[usize],
    functional: &[Vec<String>],
) -> Result<Vec<[Vec<usize>; 2]>, BatchConfigError> {
    for (i, group) in functional.iter().enumerate() {
        if let Some(m) = group
            .iter()
            .find(|m| !units.iter().any(|&u| anatomy.units[u].muscle == **m))
        {
            return Err(BatchConfigError::Field {
                field: format!("domain.groups[{i}]"),
                message: format!("'{m}' names no muscle among the domain's units"),
            });
        }
    }
    let mut groups: Vec<(&str, [Vec<usize>; 2])> = Vec::new();
    for &m in units {
        let info = &anatomy.units[m];
        let side = usize::from(info.side != anatomy::Side::Left);
        let key = functional
            .iter()
            .find(|g| g.contains(&info.muscle))
            .map_or(info.muscle.as_str(), |g| g[0].as_str());
        let k = match groups.iter().position(|(name, _)| *name == key) {
            Some(k) => k,
            None => {
                groups.push((key, [vec![], vec![]]));
                groups.len() - 1
            }
        };
        groups[k].1[side].push(m);
    }
    Ok(groups.into_iter().map(|(_, g)| g).collect())
}

impl EnvBatch {
    /// Builds `n` environments for `config` (model loaded once, each
    /// environment its own copy). Call [`EnvBatch::reset`] before stepping.
    pub fn new(n: usize, config: &BatchConfig) -> Result<EnvBatch, BatchError> {
        if n == 0 {
            return Err(BatchError::NoEnvironments);
        }
        let anatomy = match &config.model {
            Some(path) => anatomy::Anatomy::load(path),
            None => anatomy::Anatomy::shipped(),
        }
        .map_err(|e| BatchError::Model(e.to_string()))?;
        let unit_names: Vec<String> = anatomy.muscles.unit_names();
        let mut domain = config.domain.clone();
        domain.muscles = config
            .domain_muscles
            .iter()
            .map(|m| {
                unit_names
                    .iter()
                    .position(|u| u == m)
                    .ok_or_else(|| BatchConfigError::Field {
                        field: "domain.muscles".into(),
                        message: format!("{}: no muscle unit named '{m}'", anatomy.skeleton.source),
                    })
            })
            .collect::<Result<_, _>>()?;
        if let Some(draw) = &config.per_muscle {
            domain.muscle_draw = MuscleDraw::PerMuscle {
                groups: muscle_groups(&anatomy, &domain.muscles, &draw.groups)?,
                unilateral: draw.unilateral,
                affected: draw.affected,
                impairment: draw.impairment,
            };
        }
        let sampling = config.sampling.resolve(&unit_names)?;
        let muscles = &anatomy.muscles;
        let root = muscles.root_dofs();
        let pattern = (0..muscles.len())
            .flat_map(|m| muscles.related_dofs(m).iter().map(move |d| (m, d - root)))
            .collect();
        let mut env_config = config.env.clone();
        if let Some(r) = &config.reference {
            let captured =
                motion::capture::load_captured_cycle(&anatomy.skeleton, &r.bvh, &r.options)
                    .map_err(|e| BatchConfigError::Field {
                        field: "reference".into(),
                        message: e.to_string(),
                    })?;
            env_config = env_config.with_captured_reference(captured.cycle);
        }
        let threads = if config.threads == 0 {
            std::thread::available_parallelism().map_or(1, |t| t.get())
        } else {
            config.threads
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| BatchError::ThreadPool(e.to_string()))?;
        let n_actuated = anatomy.skeleton.n_actuated();
        let cascade_manifest = config.cascade.as_ref().map(|c| c.manifest.as_path());
        let slots: Vec<Slot> = pool.install(|| {
            (0..n)
                .into_par_iter()
                .map(|i| {
                    let mut env =
                        Env::with_anatomy(anatomy.clone(), env_config.clone(), domain.clone())
                            .map_err(|e| env_err(i, e))?;
                    if let Some(path) = &config.muscle_network {
                        let nets = coordinator_networks(path, cascade_manifest, &anatomy.muscles)
                            .map_err(|e| BatchConfigError::Field {
                            field: "muscle_network".into(),
                            message: e.to_string(),
                        })?;
                        env.set_muscle_networks(nets).map_err(|e| env_err(i, e))?;
                    }
                    let cascade = match &config.cascade {
                        None => None,
                        Some(c) => Some(
                            Self::cascade(
                                &env,
                                c,
                                &domain,
                                &anatomy.muscles,
                                config.record_coordination > 0,
                            )
                            .map_err(|e| env_err(i, e))?,
                        ),
                    };
                    Ok(Slot {
                        env,
                        rng: SplitMix64::new(0),
                        cascade,
                        recorded: Vec::new(),
                        episode_return: 0.0,
                        episode_length: 0,
                    })
                })
                .collect::<Result<_, BatchError>>()
        })?;
        let mut slots = slots;
        if config.record_coordination > 0 {
            slots
                .iter_mut()
                .for_each(|s| s.env.record_coordination(Some(config.record_coordination)));
        }
        let obs_dim = slots[0].env.layout().dim();
        let action_dim = n_actuated + 1 + usize::from(config.cascade.is_some());
        let network_coordinator = config.muscle_network.is_some();
        let cascade_manifest = cascade_manifest.map(Path::to_path_buf);
        Ok(EnvBatch {
            slots,
            pool,
            domain,
            sampling,
            obs_dim,
            action_dim,
            n_actuated,
            pattern,
            unit_names,
            started: false,
            network_coordinator,
            cascade_manifest,
        })
    }

    /// The frozen networks of the manifest plus the trained node subsuming
    /// `children`; with `recording`, the frozen muscle networks the manifest lists.
    fn cascade(
        env: &Env,
        c: &crate::batch_config::CascadeConfig,
        domain: &Domain,
        muscles: &MuscleModel,
        recording: bool,
    ) -> Result<Cascade, BatchError> {
        let coordination = if recording {
            csn_runtime::Coordination::NetworkWhereListed
        } else {
            csn_runtime::Coordination::ExactQp
        };
        let controller = csn_runtime::Controller::load(
            &c.manifest,
            env.model(),
            Some(muscles),
            coordination,
            1,
        )?;
        let loaded = controller.cascade;
        let frozen: Vec<String> = loaded.csn.nodes().iter().map(|n| n.name.clone()).collect();
        let children = c
            .children
            .iter()
            .map(|name| {
                frozen
                    .iter()
                    .position(|f| f == name)
                    .ok_or_else(|| BatchConfigError::Field {
                        field: "cascade.children".into(),
                        message: format!(
                            "'{name}' is not a network of {} (it has {})",
                            c.manifest.display(),
                            frozen.join(", ")
                        ),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(ch) = csn_runtime::capacity::covering_child(domain, &children, &loaded.domains)
        {
            return Err(BatchConfigError::Field {
                field: "cascade.children".into(),
                message: format!(
                    "the trained network {}",
                    csn_runtime::manifest::never_confident(&frozen[ch])
                ),
            }
            .into());
        }
        let n_act = env.model().n_actuated();
        let supplied = Arc::new(Mutex::new(vec![0.0; n_act + 2]));
        let mut nodes = loaded.csn.into_nodes();
        nodes.push(Node {
            name: "trained".into(),
            children,
            policy: Box::new(Supplied {
                n_in: env.layout().dim(),
                action: supplied.clone(),
            }),
        });
        let csn = Csn::new(nodes, n_act, Confidence::default())
            .map_err(|e| BatchError::Cascade(e.to_string()))?;
        let mut domains = loaded.domains;
        domains.push(domain.clone());
        Ok(Cascade {
            csn,
            domains,
            supplied,
            frozen_muscles: controller.muscle_networks,
        })
    }

    /// Number of environments.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// True for an empty batch (never: construction needs n ≥ 1).
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Observation (state) dimension.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Dimension of the trained network's action: ΔM (actuated DoFs), Δφ, and β in a cascade.
    pub fn action_dim(&self) -> usize {
        self.action_dim
    }

    /// Number of actuated DoFs.
    pub fn n_actuated(&self) -> usize {
        self.n_actuated
    }

    /// Muscle unit names of the model.
    pub fn unit_names(&self) -> &[String] {
        &self.unit_names
    }

    /// The environments' left/right reflection maps (the model's structure,
    /// the same for every body of the domain); an error when the model is not
    /// left/right symmetric.
    pub fn mirror(&self) -> Result<csn_runtime::mirroring::Mirror, BatchError> {
        Ok(csn_runtime::mirroring::Mirror::new(
            self.slots[0].env.model(),
            &self.unit_names,
        )?)
    }

    /// (unit, actuated DoF) of each entry of a packed J^c.
    pub fn coordination_pattern(&self) -> &[(usize, usize)] {
        &self.pattern
    }

    /// The state layout (shared by all environments).
    pub fn layout(&self) -> &csn_runtime::StateLayout {
        self.slots[0].env.layout()
    }

    /// The environments' parameter domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// Conditions drawn from the domain as training draws them, seeded by
    /// `seed` alone, in the conditions-file format (entries that differ from healthy).
    pub fn sample_conditions(&self, seed: u64) -> serde_json::Value {
        let c = self.domain.sample(
            self.unit_names.len(),
            &mut SplitMix64::new(seed),
            &self.sampling,
        );
        c.to_json(&self.unit_names)
    }

    /// Resets every environment: environment i's random stream is the i-th
    /// draw of `SplitMix64(seed)`; conditions from the domain, start phase uniform. `obs` is n × obs_dim.
    pub fn reset(&mut self, seed: u64, obs: &mut [f32]) -> Result<(), BatchError> {
        self.check_len("obs", obs.len(), self.slots.len() * self.obs_dim)?;
        let mut master = SplitMix64::new(seed);
        for s in &mut self.slots {
            s.rng = SplitMix64::new(master.next_u64());
        }
        let (domain, sampling, d) = (&self.domain, &self.sampling, self.obs_dim);
        self.pool.install(|| {
            self.slots
                .par_iter_mut()
                .zip(obs.par_chunks_mut(d))
                .enumerate()
                .try_for_each(|(i, (s, row))| {
                    let state = s.begin(domain, sampling).map_err(|e| env_err(i, e))?;
                    write_row(row, &state);
                    Ok::<(), BatchError>(())
                })
        })?;
        self.started = true;
        Ok(())
    }

    fn check_len(&self, what: &str, got: usize, expected: usize) -> Result<(), BatchError> {
        if got == expected {
            Ok(())
        } else {
            Err(BatchError::Length {
                what: what.to_string(),
                got,
                expected,
            })
        }
    }

    /// Steps every environment with its row of `actions` (n × action_dim)
    /// in parallel, writing `rows` (one per environment) and auto-resetting
    /// ended episodes.
    pub fn step(
        &mut self,
        actions: &[f32],
        rows: Vec<Row<'_>>,
    ) -> Result<Vec<StepInfo>, BatchStepError> {
        if !self.started {
            return Err("VecEnv.step before reset: call reset(seed) first"
                .to_string()
                .into());
        }
        let (n, a) = (self.slots.len(), self.action_dim);
        self.check_len("actions", actions.len(), n * a)?;
        if rows.len() != n {
            return Err(format!("{} output rows for {n} environments", rows.len()).into());
        }
        if let Some(k) = actions.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "actions[{}, {}] is {} (actions must be finite)",
                k / a,
                k % a,
                actions[k]
            )
            .into());
        }
        let (domain, sampling) = (&self.domain, &self.sampling);
        self.pool.install(|| {
            self.slots
                .par_iter_mut()
                .zip(rows)
                .zip(actions.par_chunks(a))
                .enumerate()
                .map(|(i, ((s, row), act))| {
                    s.step(act, row, domain, sampling).map_err(|e| match e {
                        EnvError::Policy(_) | EnvError::Simulation { .. } => {
                            BatchStepError::Simulation(env_err(i, e).to_string())
                        }
                        other => BatchStepError::Input(env_err(i, other).to_string()),
                    })
                })
                .collect()
        })
    }

    /// Installs the ONNX muscle network at `path` as every environment's
    /// network coordinator (after the frozen networks' in a cascade),
    /// episodes going on (a muscle network trained alongside the policy); the
    /// batch must have been built with one (config `muscle_network`).
    pub fn set_muscle_network(&mut self, path: &Path) -> Result<(), BatchError> {
        if !self.network_coordinator {
            return Err(BatchError::ExactQp {
                path: path.to_path_buf(),
            });
        }
        for (i, slot) in self.slots.iter_mut().enumerate() {
            let muscles = slot
                .env
                .muscles()
                .ok_or_else(|| env_err(i, "a muscle network needs a muscle model"))?;
            let nets = coordinator_networks(path, self.cascade_manifest.as_deref(), muscles)?;
            slot.env
                .set_muscle_networks(nets)
                .map_err(|e| env_err(i, e))?;
        }
        Ok(())
    }

    /// The coordination problems recorded since the last call, environment by environment.
    pub fn take_coordination_samples(&mut self) -> Vec<RecordedProblem> {
        self.slots
            .iter_mut()
            .flat_map(|s| {
                let mut out = std::mem::take(&mut s.recorded);
                out.extend(s.env.take_coordination_samples().into_iter().map(|sample| {
                    RecordedProblem {
                        sample,
                        alpha: 1.0,
                        frozen_logits: Vec::new(),
                    }
                }));
                out
            })
            .collect()
    }
}

impl Slot {
    /// Starts a new episode with conditions from the domain and a random start phase.
    fn begin(&mut self, domain: &Domain, sampling: &Sampling) -> Result<Vec<f64>, EnvError> {
        let conditions = domain.sample(self.env.muscle_names().len(), &mut self.rng, sampling);
        let phase = self.rng.uniform(0.0, 1.0);
        self.episode_return = 0.0;
        self.episode_length = 0;
        self.env.reset(conditions, phase)
    }

    fn step(
        &mut self,
        action: &[f32],
        row: Row<'_>,
        domain: &Domain,
        sampling: &Sampling,
    ) -> Result<StepInfo, EnvError> {
        let action: Vec<f64> = action.iter().map(|&x| f64::from(x)).collect();
        let (out, alpha) = match &mut self.cascade {
            Some(c) => {
                *c.supplied
                    .lock()
                    .map_err(|_| EnvError::Input("supplied action lock poisoned".into()))? = action;
                let (out, decision) = self.env.step_csn(&mut c.csn, &c.domains)?;
                let alpha = decision.alpha.last().copied();
                let frozen = &decision.alpha[..decision.alpha.len() - 1];
                for sample in self.env.take_coordination_samples() {
                    let frozen_logits = match &mut c.frozen_muscles {
                        Some(nets) => frozen_logits(nets, frozen, &sample).map_err(|e| {
                            EnvError::Simulation {
                                time: self.env.time(),
                                source: csn_runtime::StepError::MuscleNetwork(e),
                            }
                        })?,
                        None => Vec::new(),
                    };
                    self.recorded.push(RecordedProblem {
                        sample,
                        alpha: alpha.unwrap_or(1.0),
                        frozen_logits,
                    });
                }
                (out, alpha)
            }
            None => (self.env.step(&action)?, None),
        };
        self.episode_return += out.reward.total;
        self.episode_length += 1;
        *row.reward = out.reward.total as f32;
        *row.terminated = out.terminated.is_some();
        *row.truncated = out.truncated;
        let done = out.terminated.is_some() || out.truncated;
        let episode = done.then_some((self.episode_return, self.episode_length));
        if done {
            write_row(row.final_obs, &out.state);
            let first = self.begin(domain, sampling)?;
            write_row(row.obs, &first);
        } else {
            write_row(row.obs, &out.state);
        }
        Ok(StepInfo {
            reward: out.reward,
            termination: out.terminated,
            truncated: out.truncated,
            episode,
            alpha,
            unconverged_solves: out.unconverged_solves,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_functional_group_shares_one_draw_and_other_muscles_draw_alone() {
        let anatomy = anatomy::Anatomy::shipped().unwrap();
        let of = |muscles: &[&str]| -> Vec<usize> {
            (0..anatomy.units.len())
                .filter(|&u| muscles.contains(&anatomy.units[u].muscle.as_str()))
                .collect()
        };
        let triceps = [
            "soleus",
            "gastrocnemius medial head",
            "gastrocnemius lateral head",
        ];
        let units = of(&[&triceps[..], &["tibialis anterior"]].concat());
        let functional = vec![triceps.iter().map(|m| m.to_string()).collect::<Vec<_>>()];
        let groups = muscle_groups(&anatomy, &units, &functional).unwrap();
        assert_eq!(groups.len(), 2, "the triceps surae and tibialis anterior");
        let triceps_units = of(&triceps);
        let [left, right] = &groups[0];
        assert_eq!(left.len() + right.len(), triceps_units.len());
        assert!(
            left.iter()
                .all(|&u| anatomy.units[u].side == anatomy::Side::Left)
        );
        assert!(
            right
                .iter()
                .all(|&u| anatomy.units[u].side == anatomy::Side::Right)
        );
        let alone = muscle_groups(&anatomy, &units, &[]).unwrap();
        assert_eq!(alone.len(), 4, "each anatomical muscle alone");
        let e = muscle_groups(&anatomy, &of(&["soleus"]), &functional).unwrap_err();
        assert!(
            e.to_string().contains("domain.groups[0]") && e.to_string().contains("gastrocnemius"),
            "{e}"
        );
    }
}
