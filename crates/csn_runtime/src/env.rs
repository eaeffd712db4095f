//! The GaitNet environment: one 30 Hz control step of the 480 Hz simulation,
//! read top-down in [`Env::step`].
//!
//! Per control step: the action's phase increment advances the phase clock;
//! the PD target is the reference pose at the new phase displaced by the
//! action; then for each of the 16 simulation steps: kinematics and contact
//! (`skeleton::prepare_step`); every `coordination_every` steps, stable PD
//! gives τ_des and the coordinator the activations (muscle mode: the exact
//! QP, or the muscle networks of [`crate::muscle_net`]); the muscles'
//! forces (or, in torque mode, the stable-PD torques) drive the skeleton
//! (`skeleton::finish_step`). The reward and the next state follow. The
//! muscle state computed for the state vector (s_joint) is the one the first
//! simulation step of the next control step starts from; a coordination step
//! updates the muscle geometry first and the forces once its activations are
//! solved.
//!
//! The stages, one file each: `env/actuation.rs` (what drives the skeleton
//! in a 480 Hz step: coordinator and muscle forces, or clipped stable-PD
//! torques), `env/tracking.rs` (head, footholds, COM speed, falls: the
//! reward's inputs and the termination) and `env/observation.rs` (the state,
//! mirrored for φ ≥ 0.5). The reward's formula is [`crate::reward`].

mod actuation;
mod ground_force;
mod observation;
mod tracking;

use crate::conditions::{ConditionError, Conditions, Domain};
use crate::config::{Actuation, Coordinator, EnvConfig, PdTargetVelocity};
use crate::coordination_log::{CoordinationLog, CoordinationSample};
use crate::initial_pose::PoseProblem;
use crate::mirroring::Mirror;
use crate::muscle_net::MuscleNetworks;
use crate::phase::PhaseClock;
use crate::reward::RewardTerms;
use crate::state::StateLayout;
use crate::target::displace;
use actuation::Actuator;
use glam::DVec3;
use ground_force::MeanGroundForce;
use motion::reference_gait::{GaitParams, ReferenceCycle, reference_cycle};
use muscle_sim::{MuscleData, MuscleModel};
use observation::{Observer, Scene};
use skeleton::{Data, Model, StepConfig, forward_kinematics};
use thiserror::Error;
use tracking::GaitTracker;

/// How far from a whole number of simulation steps a frame period may be
/// (in steps) and still count as whole: rates given in decimal, e.g. 120 Hz of
/// 480 Hz, divide exactly up to rounding.
const FRAME_RATE_TOLERANCE: f64 = 1e-9;

/// Why an episode ended early.
#[derive(Clone, Debug, PartialEq)]
pub enum Termination {
    /// The centre of mass fell below [`EnvConfig::fall_height_ratio`] × its height at the episode's start.
    Fall {
        /// COM height, m.
        com_height: f64,
        /// The threshold it fell below, m.
        threshold: f64,
    },
    /// The trunk (the line from the root body's COM to the head's) tilted
    /// more than [`EnvConfig::max_trunk_tilt`] from vertical.
    Tilt {
        /// Tilt from vertical, rad.
        angle: f64,
    },
    /// The simulation became unstable (the message names body and DoF).
    Instability(String),
}

impl Termination {
    /// The termination's name without its figures: `fall`, `tilt` or `instability`.
    pub fn kind(&self) -> &'static str {
        match self {
            Termination::Fall { .. } => "fall",
            Termination::Tilt { .. } => "tilt",
            Termination::Instability(_) => "instability",
        }
    }
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Termination::Fall {
                com_height,
                threshold,
            } => write!(f, "fall (COM at {com_height:.3} m, below {threshold:.3} m)"),
            Termination::Tilt { angle } => {
                write!(f, "tilt (trunk {:.0}° from vertical)", angle.to_degrees())
            }
            Termination::Instability(m) => write!(f, "instability: {m}"),
        }
    }
}

/// Errors of the environment's API (bad input or set-up).
#[derive(Debug, Error)]
pub enum EnvError {
    /// An argument has the wrong shape or a non-finite entry.
    #[error("{0}")]
    Input(String),
    /// An out-of-range condition.
    #[error(transparent)]
    Condition(#[from] ConditionError),
    /// The reference gait could not be generated.
    #[error("reference gait: {0}")]
    Reference(String),
    /// Configuration problem.
    #[error("configuration: {0}")]
    Config(String),
    /// `step` after the episode ended, or before `reset`.
    #[error("the episode has ended (or was never started): call reset")]
    NotRunning,
    /// The policy (a network of the cascade) failed or gave a non-finite
    /// action; no step was taken (the state is as it was).
    #[error("policy: {0}")]
    Policy(#[from] crate::CsnError),
    /// A simulation step failed for a reason other than the dynamics blowing
    /// up (which ends the episode with [`Termination::Instability`]): the
    /// coordination solve, a muscle network, the muscle model. The episode
    /// has ended.
    #[error("simulation step at t = {time:.4} s: {source}")]
    Simulation {
        /// Simulated time of the failed step, s.
        time: f64,
        /// What failed.
        #[source]
        source: StepError,
    },
}

/// What failed in a simulation step ([`EnvError::Simulation`]).
#[derive(Debug, Error)]
pub enum StepError {
    /// The skeleton refused the step (its inputs, not an instability).
    #[error(transparent)]
    Skeleton(skeleton::SimError),
    /// The muscle model: an update, the coordination data or the exact QP.
    #[error(transparent)]
    Muscle(muscle_sim::MuscleError),
    /// The network coordinator's muscle networks.
    #[error(transparent)]
    MuscleNetwork(crate::muscle_net::MuscleNetError),
}

/// Why a simulation step could not be completed.
enum StepFailure {
    /// The state became non-finite or exploded: a termination, not an error.
    Unstable(String),
    /// Anything else: an error ([`EnvError::Simulation`]).
    Error(StepError),
}

impl From<skeleton::SimError> for StepFailure {
    fn from(e: skeleton::SimError) -> Self {
        match e {
            skeleton::SimError::NonFinite { .. } | skeleton::SimError::Exploded { .. } => {
                StepFailure::Unstable(e.to_string())
            }
            other => StepFailure::Error(StepError::Skeleton(other)),
        }
    }
}

impl From<muscle_sim::MuscleError> for StepFailure {
    fn from(e: muscle_sim::MuscleError) -> Self {
        StepFailure::Error(StepError::Muscle(e))
    }
}

impl From<crate::muscle_net::MuscleNetError> for StepFailure {
    fn from(e: crate::muscle_net::MuscleNetError) -> Self {
        StepFailure::Error(StepError::MuscleNetwork(e))
    }
}

/// The result of one control step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepOutcome {
    /// The next state (layout: [`Env::layout`]).
    pub state: Vec<f64>,
    /// The reward, term by term.
    pub reward: RewardTerms,
    /// Set when the episode ended by failure.
    pub terminated: Option<Termination>,
    /// True when the horizon was reached (not a failure: bootstrap the value).
    pub truncated: bool,
    /// Exact-QP coordination solves of this control step that stopped at their
    /// iteration limit before reaching the KKT tolerance (their activations were used).
    pub unconverged_solves: usize,
    /// The work of this control step's exact-QP solves.
    pub qp: QpEffort,
}

/// The work of exact-QP coordination solves, summed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct QpEffort {
    /// Solves.
    pub solves: usize,
    /// Face solves ([`muscle_sim::SolveReport::iterations`]).
    pub face_solves: usize,
    /// Face factors computed afresh ([`muscle_sim::SolveReport::factorizations`]).
    pub factorizations: usize,
}

/// The environment. Owns the model, the muscles and all simulation state;
/// its stages are [`Actuator`] (the 480 Hz actuation), [`GaitTracker`]
/// (reward and termination measures) and [`Observer`] (the state).
pub struct Env {
    model: Model,
    config: EnvConfig,
    step_config: StepConfig,
    substeps: usize,
    domain: Domain,
    layout: StateLayout,
    data: Data,
    actuator: Actuator,
    /// The ground force of the last frame, averaged over its simulation steps.
    ground_force: MeanGroundForce,
    /// Simulation steps per recorded frame ([`Env::set_frame_rate`]; a divisor of `substeps`).
    frame_steps: usize,
    /// Time from the control step's start to the frame being observed, s (0 outside a step).
    frame_offset: f64,
    reference: Option<ReferenceCycle>,
    /// The last generated cycle on the base body, before the leg scale, and its (stride, cadence) ratios.
    base_reference: Option<((f64, f64), ReferenceCycle)>,
    conditions: Conditions,
    q: Vec<f64>,
    v: Vec<f64>,
    clock: PhaseClock,
    time: f64,
    running: bool,
    tracker: GaitTracker,
    observer: Observer,
    retargeter: Option<anatomy::Retargeter>,
}

impl Env {
    /// Creates the environment for `model` with optional `muscles` (needed in
    /// muscle mode) and the network `domain` (whose varying muscles enter the state).
    pub fn new(
        model: Model,
        muscles: Option<MuscleModel>,
        config: EnvConfig,
        domain: Domain,
    ) -> Result<Env, EnvError> {
        let substeps = config
            .substeps()
            .map_err(|e| EnvError::Config(e.to_string()))?;
        if config.actuation == Actuation::Muscles && muscles.is_none() {
            return Err(EnvError::Config(
                "muscle actuation needs a muscle model".into(),
            ));
        }
        let n_units = muscles.as_ref().map_or(0, |m| m.len());
        if let Some(&m) = domain.muscles.iter().find(|&&m| m >= n_units) {
            return Err(EnvError::Config(format!(
                "domain names muscle unit {m}, the model has {n_units}"
            )));
        }
        let body = |name: &str| {
            model.body_index(name).ok_or_else(|| {
                EnvError::Config(format!("{}: no body named '{name}'", model.source))
            })
        };
        let head = body("Head")?;
        let feet = [body("TalusL")?, body("TalusR")?];
        let tracker = GaitTracker::new(&model, head, feet);
        let layout = StateLayout::new(model.nbodies(), model.n_actuated(), domain.muscles.len());
        let step_config = StepConfig {
            h: 1.0 / config.sim_hz,
            ..config.step
        };
        let unit_names: Vec<String> = muscles.as_ref().map_or(vec![], |m| m.unit_names());
        let mirror = if config.mirror {
            Some(
                Mirror::new(&model, &unit_names)
                    .map_err(|e| EnvError::Config(format!("phase-based mirroring: {e}")))?,
            )
        } else {
            None
        };
        Ok(Env {
            data: Data::new(&model),
            actuator: Actuator::new(muscles),
            ground_force: MeanGroundForce::default(),
            conditions: Conditions::healthy(n_units),
            q: model.neutral(),
            v: vec![0.0; model.nv],
            observer: Observer::new(&model, mirror),
            model,
            config,
            step_config,
            substeps,
            frame_steps: substeps,
            frame_offset: 0.0,
            domain,
            layout,
            reference: None,
            base_reference: None,
            clock: PhaseClock::new(0.0),
            time: 0.0,
            running: false,
            tracker,
            retargeter: None,
        })
    }

    /// Creates the environment for a musculoskeletal model whose body
    /// proportions the conditions may change: at reset the model is scaled
    /// and its muscles retargeted (`anatomy::Retargeter`, a few ms). The
    /// model file's ground-contact law, where it states one, replaces `config.step.contact`.
    pub fn with_anatomy(
        anatomy: anatomy::Anatomy,
        mut config: EnvConfig,
        domain: Domain,
    ) -> Result<Env, EnvError> {
        if let Some(contact) = anatomy.ground_contact {
            config.step.contact = contact;
        }
        let mut env = Env::new(
            anatomy.skeleton.clone(),
            Some(anatomy.muscles.clone()),
            config,
            domain,
        )?;
        env.retargeter =
            Some(anatomy::Retargeter::new(anatomy).map_err(|e| EnvError::Config(e.to_string()))?);
        Ok(env)
    }

    /// Rebuilds the model for the body proportions and footwear of `c` (no-op when unchanged).
    fn apply_body(&mut self, c: &Conditions) -> Result<(), EnvError> {
        if c.body == self.conditions.body && c.footwear == self.conditions.footwear {
            return Ok(());
        }
        let Some(r) = &self.retargeter else {
            return Err(EnvError::Input("body-proportion and footwear conditions need an environment made with Env::with_anatomy".into()));
        };
        let scaled = r
            .scale(&c.body, &c.footwear)
            .map_err(|e| EnvError::Input(e.to_string()))?;
        self.model = scaled.skeleton;
        self.actuator.muscles = Some(scaled.muscles);
        self.actuator.capacity_scratch = None;
        self.data = Data::new(&self.model);
        self.observer.set_model(&self.model);
        Ok(())
    }

    /// The state layout.
    pub fn layout(&self) -> &StateLayout {
        &self.layout
    }

    /// Action dimension: one displacement per actuated DoF, then the phase increment.
    pub fn action_dim(&self) -> usize {
        self.model.n_actuated() + 1
    }

    /// The skeleton model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Current configuration and velocity.
    pub fn state_qv(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.v)
    }

    /// The current activations (muscle mode).
    pub fn activations(&self) -> &[f64] {
        &self.actuator.activations
    }

    /// Ground contact of the last simulation step, per contact body.
    pub fn contacts(&self) -> &[skeleton::BodyContact] {
        &self.data.contact.bodies
    }

    /// Ground contact of the last frame (the control step, unless
    /// [`Env::set_frame_rate`] asked for more), per contact body: force and
    /// centre of pressure averaged over its simulation steps (the impulse over
    /// the frame; the centre weighted by each step's normal force), what a
    /// force plate read at the frame rate records. Before the first step: empty.
    pub fn frame_contacts(&self) -> &[skeleton::BodyContact] {
        self.ground_force.contacts()
    }

    /// Sets the rate of the frames [`Env::step_observed`] reports, Hz: the
    /// control rate (the default), the simulation rate, or a rate between
    /// whose frames divide the control step into whole simulation steps.
    pub fn set_frame_rate(&mut self, hz: f64) -> Result<(), EnvError> {
        let steps = self.config.sim_hz / hz;
        let whole = steps.round();
        if !(hz.is_finite() && hz > 0.0)
            || (steps - whole).abs() > FRAME_RATE_TOLERANCE
            || whole < 1.0
            || !self.substeps.is_multiple_of(whole as usize)
        {
            return Err(EnvError::Input(format!(
                "frame rate {hz} Hz: it must divide the {} Hz simulation into whole steps, \
                 a whole number of frames per {} Hz control step",
                self.config.sim_hz, self.config.control_hz
            )));
        }
        self.frame_steps = whole as usize;
        Ok(())
    }

    /// The rate of the frames [`Env::step_observed`] reports, Hz.
    pub fn frame_rate(&self) -> f64 {
        self.config.sim_hz / self.frame_steps as f64
    }

    /// Names of the muscle units (empty without muscles).
    pub fn muscle_names(&self) -> Vec<String> {
        self.unit_names()
    }

    /// The phase clock.
    pub fn clock(&self) -> PhaseClock {
        self.clock
    }

    /// The reference cycle of the current episode.
    pub fn reference(&self) -> Option<&ReferenceCycle> {
        self.reference.as_ref()
    }

    /// Simulated time since the episode started, s (inside
    /// [`Env::step_observed`]'s callback: the frame's time).
    pub fn time(&self) -> f64 {
        self.time + self.frame_offset
    }

    fn unit_names(&self) -> Vec<String> {
        self.actuator
            .muscles
            .as_ref()
            .map_or(vec![], |m| m.unit_names())
    }

    /// Target walking speed, m/s.
    pub fn target_speed(&self) -> f64 {
        self.stride() * self.cadence() / (motion::reference_gait::STEPS_PER_STRIDE * 60.0)
    }

    /// Desired stride, m: the reference stride × the stride ratio × the leg-length scale.
    fn stride(&self) -> f64 {
        self.config.reference_stride * self.conditions.stride * self.leg_scale()
    }

    /// Mean of the four leg-segment ratios: longer legs take proportionally longer strides.
    fn leg_scale(&self) -> f64 {
        let b = &self.conditions.body;
        [
            "body.thigh_l",
            "body.thigh_r",
            "body.shank_l",
            "body.shank_r",
        ]
        .iter()
        .map(|n| b.get(n).unwrap_or(1.0))
        .sum::<f64>()
            / 4.0
    }

    fn cadence(&self) -> f64 {
        self.config.reference_cadence * self.conditions.cadence
    }

    /// Starts an episode with `conditions` at reference phase `phase` ∈ [0, 1):
    /// the reference pose and velocity there, placed on the ground.
    pub fn reset(&mut self, conditions: Conditions, phase: f64) -> Result<Vec<f64>, EnvError> {
        conditions.validate(&self.unit_names())?;
        if !(0.0..1.0).contains(&phase) {
            return Err(EnvError::Input(format!(
                "start phase {phase} is outside [0, 1)"
            )));
        }
        self.apply_body(&conditions)?;
        if let Some(m) = &self.actuator.muscles {
            let mut md = MuscleData::new(m);
            md.set_conditions(m, &conditions.weakness, &conditions.contracture)
                .map_err(|e| EnvError::Input(e.to_string()))?;
            self.actuator.muscle_data = Some(md);
        }
        self.conditions = conditions;
        let reference = self.make_reference()?;
        self.q = reference.pose_at(&self.model, phase);
        self.v = reference.velocity_at(&self.model, phase);
        self.reference = Some(reference);
        if let Some(opts) = self.config.pose_optimization {
            let stance = self.tracker.foot(phase < 0.5);
            let muscles = self
                .actuator
                .muscles
                .as_ref()
                .zip(self.actuator.muscle_data.as_mut());
            let (q, _, _) = PoseProblem::new(&self.model, muscles, stance, opts).solve(&self.q);
            self.q = q;
        }
        self.place_on_ground();
        self.data.contact.reset();
        self.clock = PhaseClock::new(phase);
        self.time = 0.0;
        self.actuator.activations.iter_mut().for_each(|a| *a = 0.0);
        forward_kinematics(&self.model, &mut self.data, &self.q, &self.v);
        let stride = self.stride();
        self.tracker.start(&self.model, &self.data, phase, stride);
        self.running = true;
        self.refresh_muscles()?;
        Ok(self.observe())
    }

    /// The reference cycle for the current conditions: generated on the
    /// reference body (the generator needs a symmetric model), or the
    /// configured captured cycle scaled by the stride and cadence ratios; its
    /// root path then scaled by the leg-length scale. The base body's cycle
    /// is kept, so a body change alone does not generate it again.
    fn make_reference(&mut self) -> Result<ReferenceCycle, EnvError> {
        let key = (self.conditions.stride, self.conditions.cadence);
        let mut reference = match (&self.base_reference, &self.config.reference_capture) {
            (Some((k, cycle)), _) if *k == key => cycle.clone(),
            (_, Some(captured)) => {
                let cycle = captured.scaled(self.conditions.stride, self.conditions.cadence);
                self.base_reference = Some((key, cycle.clone()));
                cycle
            }
            _ => {
                let params = GaitParams {
                    cadence: self.cadence(),
                    stride_length: self.config.reference_stride * self.conditions.stride,
                    balance: self.config.reference_balance,
                    ..Default::default()
                };
                let base = self
                    .retargeter
                    .as_ref()
                    .map_or(&self.model, |r| &r.base().skeleton);
                let cycle = reference_cycle(base, &params)
                    .map_err(|e| EnvError::Reference(e.to_string()))?;
                self.base_reference = Some((key, cycle.clone()));
                cycle
            }
        };
        let scale = self.leg_scale();
        for f in &mut reference.frames {
            f[0] *= scale;
            f[2] *= scale;
        }
        reference.stride *= scale;
        Ok(reference)
    }

    /// Height of the lowest contact point at the current configuration, m.
    fn lowest_contact_point(&mut self) -> f64 {
        skeleton::forward_kinematics_positions(&self.model, &mut self.data, &self.q);
        self.data
            .contact
            .points
            .iter()
            .map(|p| self.data.pose[p.body].point_to_parent(p.local).y)
            .fold(f64::INFINITY, f64::min)
    }

    /// Shifts the root vertically so the lowest contact point touches the ground.
    fn place_on_ground(&mut self) {
        let lowest = self.lowest_contact_point();
        if lowest.is_finite() {
            self.q[1] -= lowest;
        }
    }

    /// Changes the conditions of the running episode in place (interactive
    /// tools): configuration, velocity, phase and time are kept. A body change
    /// rescales and retargets the model and shifts the root vertically so the
    /// lowest contact point stays at its height; gait or body changes
    /// regenerate the reference cycle; muscle deficits take effect at once.
    pub fn set_conditions(&mut self, conditions: Conditions) -> Result<(), EnvError> {
        if !self.running {
            return Err(EnvError::NotRunning);
        }
        conditions.validate(&self.unit_names())?;
        let proportions_changed = conditions.body != self.conditions.body;
        let shape_changed = proportions_changed || conditions.footwear != self.conditions.footwear;
        let gait_changed = proportions_changed
            || conditions.stride != self.conditions.stride
            || conditions.cadence != self.conditions.cadence;
        if shape_changed {
            let before = self.lowest_contact_point();
            self.apply_body(&conditions)?;
            self.q[1] += before - self.lowest_contact_point();
        }
        if let Some(m) = &self.actuator.muscles {
            let md = match &mut self.actuator.muscle_data {
                Some(md) if !shape_changed => md,
                slot => slot.insert(MuscleData::new(m)),
            };
            md.set_conditions(m, &conditions.weakness, &conditions.contracture)
                .map_err(|e| EnvError::Input(e.to_string()))?;
        }
        self.conditions = conditions;
        if gait_changed {
            self.reference = Some(self.make_reference()?);
        }
        forward_kinematics(&self.model, &mut self.data, &self.q, &self.v);
        self.refresh_muscles()
    }

    /// The conditions in effect.
    pub fn conditions(&self) -> &Conditions {
        &self.conditions
    }

    /// The muscle model in effect (scaled, with the current conditions); `None` without muscles.
    pub fn muscles(&self) -> Option<&MuscleModel> {
        self.actuator.muscles.as_ref()
    }

    /// The muscle state of the last update (lengths, forces, fibre states,
    /// world anchor points); `None` without muscles.
    pub fn muscle_data(&self) -> Option<&MuscleData> {
        self.actuator.muscle_data.as_ref()
    }

    /// Updates the muscle state (forces for the current activations,
    /// coordination data for s_joint) at the current kinematics.
    fn refresh_muscles(&mut self) -> Result<(), EnvError> {
        self.actuator
            .refresh(&self.data)
            .map_err(|e| EnvError::Input(e.to_string()))
    }

    /// One control step with `action` (length [`Env::action_dim`]).
    pub fn step(&mut self, action: &[f64]) -> Result<StepOutcome, EnvError> {
        self.step_observed(action, &mut |_| {})
    }

    /// [`Env::step`], calling `on_frame` with the environment at the end of
    /// each frame of the step ([`Env::set_frame_rate`]): its time,
    /// configuration, activations, muscle state and the frame's mean ground
    /// contact. The last frame is observed after the step's end (the muscle
    /// state refreshed for the next state vector), when the step returns `Ok`;
    /// earlier ones right after their last simulation step.
    pub fn step_observed(
        &mut self,
        action: &[f64],
        on_frame: &mut dyn FnMut(&Env),
    ) -> Result<StepOutcome, EnvError> {
        if !self.running {
            return Err(EnvError::NotRunning);
        }
        let n_act = self.model.n_actuated();
        if action.len() != n_act + 1 {
            return Err(EnvError::Input(format!(
                "action has length {}, expected {}",
                action.len(),
                n_act + 1
            )));
        }
        if let Some(k) = action.iter().position(|a| !a.is_finite()) {
            return Err(EnvError::Input(format!("action[{k}] is {}", action[k])));
        }
        if self.config.actuation == Actuation::Muscles
            && self.config.coordinator == Coordinator::Network
            && self.actuator.networks.is_none()
        {
            return Err(EnvError::Config(
                "the network coordinator needs muscle networks: Env::set_muscle_networks".into(),
            ));
        }
        let dt = 1.0 / self.config.control_hz;
        let period = motion::reference_gait::stride_period(self.cadence());
        // 1. Phase and PD target.
        self.clock
            .advance(dt / period, action[n_act] * self.config.phase_scale);
        let reference = self.reference.as_ref().ok_or(EnvError::NotRunning)?;
        let mut target = reference.pose_at(&self.model, self.clock.reference_phase());
        let mut delta: Vec<f64> = action[..n_act]
            .iter()
            .map(|a| a * self.config.action_scale)
            .collect();
        if let Some(m) = self.observer.acting_mirror() {
            // The policy acted on the mirrored state: reflect its displacement back.
            delta = m.actuated(&delta);
        }
        displace(&self.model, &mut target, &delta, 1.0);
        let target_velocity = (self.config.pd_target_velocity == PdTargetVelocity::Reference)
            .then(|| reference.velocity_at(&self.model, self.clock.reference_phase()));
        // 2. The simulation steps.
        let mut activation_sq = 0.0;
        let mut failure = None;
        let mut unconverged_solves = 0;
        self.actuator.qp = QpEffort::default();
        self.ground_force.start(&self.data.contact.bodies);
        let ground_normal = self.step_config.ground.map_or(DVec3::Y, |g| g.normal);
        for s in 0..self.substeps {
            match self.simulation_step(&target, target_velocity.as_deref(), s) {
                Ok(converged) => {
                    unconverged_solves += usize::from(!converged);
                    self.ground_force
                        .add(&self.data.contact.bodies, ground_normal);
                    self.tracker
                        .add_ground_load(&self.data.contact.bodies, ground_normal);
                    let done = s + 1;
                    if done.is_multiple_of(self.frame_steps) && done < self.substeps {
                        self.ground_force.finish();
                        self.frame_offset = done as f64 / self.config.sim_hz;
                        on_frame(self);
                        self.frame_offset = 0.0;
                        self.ground_force.start(&self.data.contact.bodies);
                    }
                }
                Err(StepFailure::Unstable(e)) => {
                    failure = Some(Termination::Instability(e));
                    break;
                }
                Err(StepFailure::Error(source)) => {
                    self.running = false;
                    return Err(EnvError::Simulation {
                        time: self.time + s as f64 / self.config.sim_hz,
                        source,
                    });
                }
            }
            let a = &self.actuator.activations;
            activation_sq += a.iter().map(|a| a * a).sum::<f64>() / a.len().max(1) as f64;
        }
        self.ground_force.finish();
        self.time += dt;
        // 3. Reward and termination.
        forward_kinematics(&self.model, &mut self.data, &self.q, &self.v);
        let reward = self.reward(dt, activation_sq / self.substeps as f64);
        let terminated =
            failure.or_else(|| self.tracker.failure(&self.model, &self.data, &self.config));
        let truncated = terminated.is_none() && self.time >= self.config.horizon - 1e-9;
        self.running = terminated.is_none() && !truncated;
        if terminated.is_none() {
            self.refresh_muscles()?;
        }
        let state = self.observe();
        on_frame(self);
        Ok(StepOutcome {
            state,
            reward,
            terminated,
            truncated,
            unconverged_solves,
            qp: self.actuator.qp,
        })
    }

    /// One 480 Hz step toward the PD target (and target velocity, `None`:
    /// zero); `s` counts the control step's sub-steps. Returns false when an
    /// exact-QP solve of the step did not converge.
    fn simulation_step(
        &mut self,
        target: &[f64],
        target_velocity: Option<&[f64]>,
        s: usize,
    ) -> Result<bool, StepFailure> {
        let (model, cfg) = (&self.model, &self.step_config);
        skeleton::prepare_step(model, &mut self.data, &self.q, &self.v, None, cfg)?;
        let converged = self.actuator.drive(
            &self.config,
            model,
            &mut self.data,
            (&self.q, &self.v),
            target,
            target_velocity,
            cfg.h,
            s,
        )?;
        // The skeleton moves: the muscle state is the old state's from here.
        self.actuator.invalidate();
        skeleton::finish_step(
            model,
            &mut self.data,
            &mut self.q,
            &mut self.v,
            &self.actuator.tau,
            self.actuator.load(&self.config),
            cfg,
        )?;
        Ok(converged)
    }

    /// Reward terms at the end of a control step (needs kinematics of the new state).
    fn reward(&mut self, dt: f64, activation_sq: f64) -> RewardTerms {
        let gait = (self.cadence(), self.stride(), self.target_speed());
        let activation_sq = (self.config.actuation == Actuation::Muscles).then_some(activation_sq);
        let inputs = self.tracker.reward_inputs(
            &self.model,
            &self.data,
            self.clock.phi,
            dt,
            gait,
            activation_sq,
            self.model.total_mass() * self.model.gravity.length(),
        );
        self.config.reward.evaluate(&inputs)
    }

    /// The state vector the policy sees (with mirroring on: its mirror
    /// image half a cycle earlier for φ ≥ 0.5; [`observation`]).
    fn observe(&mut self) -> Vec<f64> {
        self.observe_as(None)
    }

    /// The state a network with `domain` sees now (its conditions block holds that domain's units).
    pub fn state_for(&mut self, domain: &Domain) -> Vec<f64> {
        self.observe_as(Some(domain))
    }

    /// The state of the environment's own network (`None`) or of one with `domain`.
    fn observe_as(&mut self, domain: Option<&Domain>) -> Vec<f64> {
        let capacity = self.actuator.joint_capacity(self.model.n_actuated());
        let gait = [self.stride(), self.cadence() / 60.0, self.target_speed()];
        let scene = Scene {
            model: &self.model,
            data: &self.data,
            qv: (&self.q, &self.v),
            capacity: &capacity,
            conditions: &self.conditions,
            phase: (self.clock.phi, self.clock.t_hat),
            foothold: self.tracker.next_foothold,
            gait,
        };
        match domain {
            None => self.observer.observe(&scene, &self.domain, &self.layout),
            Some(d) => {
                let layout = StateLayout::new(
                    self.model.nbodies(),
                    self.model.n_actuated(),
                    d.muscles.len(),
                );
                self.observer.observe(&scene, d, &layout)
            }
        }
    }

    /// Sets the simulation state directly (configuration, velocity, phase
    /// clock) and returns the state vector: for tests and interactive tools.
    pub fn set_state(
        &mut self,
        q: &[f64],
        v: &[f64],
        clock: PhaseClock,
    ) -> Result<Vec<f64>, EnvError> {
        if !self.running {
            return Err(EnvError::NotRunning);
        }
        self.model
            .check_configuration(q)
            .map_err(|e| EnvError::Input(e.to_string()))?;
        if v.len() != self.model.nv || v.iter().any(|x| !x.is_finite()) {
            return Err(EnvError::Input(format!(
                "velocity must have {} finite entries",
                self.model.nv
            )));
        }
        self.q.copy_from_slice(q);
        self.v.copy_from_slice(v);
        self.clock = clock;
        forward_kinematics(&self.model, &mut self.data, &self.q, &self.v);
        self.refresh_muscles()?;
        Ok(self.observe())
    }

    /// Algorithm 1's distance of a network with domain `parent` to its child
    /// with domain `child` (see [`crate::csn`]): the norm of the scaled
    /// `Δs_joint` (uniform DoF weights) between the
    /// joint capacity at the current state and the capacity with the parent's
    /// extra muscles (`parent \ child`) reset to healthy. Zero without muscles.
    pub fn capacity_distance(&mut self, parent: &Domain, child: &Domain) -> Result<f64, EnvError> {
        let Some(m) = &self.actuator.muscles else {
            return Ok(0.0);
        };
        let scratch = self
            .actuator
            .capacity_scratch
            .get_or_insert_with(|| MuscleData::new(m));
        crate::capacity::capacity_distance(
            m,
            (&self.conditions.weakness, &self.conditions.contracture),
            &self.data,
            (parent, child),
            scratch,
        )
        .map_err(|e| EnvError::Input(e.to_string()))
    }

    /// One control step driven by the cascade `csn`, whose node `i` has domain `domains[i]`:
    /// every node sees its own state, confidences by Algorithm 1, actions composed by Eq. 13.
    pub fn step_csn(
        &mut self,
        csn: &mut crate::Csn,
        domains: &[Domain],
    ) -> Result<(StepOutcome, crate::Decision), EnvError> {
        self.step_csn_observed(csn, domains, &mut |_| {})
    }

    /// [`Env::step_csn`], observing each frame as [`Env::step_observed`].
    pub fn step_csn_observed(
        &mut self,
        csn: &mut crate::Csn,
        domains: &[Domain],
        on_frame: &mut dyn FnMut(&Env),
    ) -> Result<(StepOutcome, crate::Decision), EnvError> {
        if domains.len() != csn.len() {
            return Err(EnvError::Input(format!(
                "{} domains for {} networks",
                domains.len(),
                csn.len()
            )));
        }
        let states: Vec<Vec<f64>> = domains.iter().map(|d| self.state_for(d)).collect();
        let mut failure = None;
        let decision = {
            let env = &mut *self;
            csn.decide(&states, |i, c| {
                match env.capacity_distance(&domains[i], &domains[c]) {
                    Ok(d) => d,
                    Err(e) => {
                        failure = Some(e);
                        0.0
                    }
                }
            })?
        };
        if let Some(e) = failure {
            return Err(e);
        }
        if let Some(nets) = &mut self.actuator.networks {
            nets.set_alpha(&decision.alpha)
                .map_err(|e| EnvError::Config(e.to_string()))?;
        }
        let mut action = decision.joint.clone();
        action.push(decision.phase);
        Ok((self.step_observed(&action, on_frame)?, decision))
    }

    /// Installs the muscle networks of the network coordinator
    /// ([`Coordinator::Network`]); their input and output dims must fit the
    /// muscle model ([`crate::muscle_net::input_dim`], one output per unit).
    /// [`Env::step_csn`] composes them with its decision's confidences.
    pub fn set_muscle_networks(&mut self, networks: MuscleNetworks) -> Result<(), EnvError> {
        let Some(m) = &self.actuator.muscles else {
            return Err(EnvError::Config(
                "muscle networks need a muscle model".into(),
            ));
        };
        let (n_in, n_out) = (crate::muscle_net::input_dim(m), m.len());
        if (networks.input_dim(), networks.output_dim()) != (n_in, n_out) {
            return Err(EnvError::Config(format!(
                "muscle networks take {} inputs and give {} activations, the model needs {n_in} and {n_out}",
                networks.input_dim(),
                networks.output_dim()
            )));
        }
        self.actuator.networks = Some(networks);
        Ok(())
    }

    /// Records every `every`-th coordination problem of the muscle-mode steps
    /// (`None` stops recording and drops what was kept): the muscle regression
    /// network's training tuples, collected with [`Env::take_coordination_samples`].
    /// Under the network coordinator each kept problem is also solved by the
    /// exact QP, its label; the network's activations still drive the body.
    pub fn record_coordination(&mut self, every: Option<usize>) {
        self.actuator.coordination_log = every.map(CoordinationLog::new);
    }

    /// The coordination problems recorded since the last call (empty when not recording).
    pub fn take_coordination_samples(&mut self) -> Vec<CoordinationSample> {
        self.actuator
            .coordination_log
            .as_mut()
            .map_or(vec![], CoordinationLog::take)
    }

    /// The desired foothold of the next step (world), m.
    pub fn next_foothold(&self) -> DVec3 {
        self.tracker.next_foothold
    }
}
