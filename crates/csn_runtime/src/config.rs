//! Environment settings. Defaults follow the original's shipped metadata
//! (480 Hz simulation, 30 Hz control, coordination every 2 simulation
//! steps, action scale 0.04 rad) where the paper is silent.

use crate::initial_pose::PoseOptimization;
use crate::reward::RewardConfig;
use motion::reference_gait::{Balance, ReferenceCycle};
use skeleton::StepConfig;

/// How the joints are actuated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Actuation {
    /// Muscles driven by the exact coordination QP (paper §4.3); no joint torques.
    Muscles,
    /// Stable-PD torques applied directly at every simulation step (curricula,
    /// debugging), clipped per DoF to the muscles' capacity `[F_min + F_p,
    /// F_max + F_p]` when the environment has muscles.
    Torques,
}

/// Who solves the muscle coordination problem in muscle mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Coordinator {
    /// The exact coordination QP (paper Eq. 10, `muscle_sim::solve`).
    #[default]
    ExactQp,
    /// The muscle regression networks (paper §4.3, §5) installed with
    /// `Env::set_muscle_networks` ([`crate::muscle_net`]).
    Network,
}

impl Coordinator {
    /// Its short name in run summaries: `qp` or `network`.
    pub fn name(self) -> &'static str {
        match self {
            Coordinator::ExactQp => "qp",
            Coordinator::Network => "network",
        }
    }
}

/// When torque mode takes the muscles' joint capacity that clips its torques.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TorqueCapacity {
    /// Once per control step, at its start state (the capacity the state
    /// vector reports): one muscle update per control step instead of 16.
    /// Over a control step (1/30 s) the capacity moves by a few per cent of
    /// its range (crates/csn_runtime/tests/env.rs measures it).
    #[default]
    EveryControlStep,
    /// At every simulation step (exact, 16× the muscle work).
    EverySimulationStep,
}

/// The velocity stable PD damps toward (the paper leaves it open). The
/// default is the reference's: with zero action in torque mode the shipped
/// model then stays up 1.01 s on average over ten start phases instead of
/// 0.84 s (`cargo run --release -p csn_runtime --example zero_action_falls`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PdTargetVelocity {
    /// Zero, as the original implementation does.
    Zero,
    /// The reference motion's velocity at the current phase
    /// (`ReferenceCycle::velocity_at`), so a joint that follows the reference is not braked.
    Reference,
}

/// Settings of [`crate::Env`].
#[derive(Clone, Debug, PartialEq)]
pub struct EnvConfig {
    /// Simulation rate, Hz.
    pub sim_hz: f64,
    /// Control (policy) rate, Hz; `sim_hz / control_hz` must be a whole number.
    pub control_hz: f64,
    /// Coordination QP every this many simulation steps (activations held in between).
    pub coordination_every: usize,
    /// Actuation mode.
    pub actuation: Actuation,
    /// The coordinator of muscle mode (ignored in torque mode).
    pub coordinator: Coordinator,
    /// Joint displacement per unit of action, rad.
    pub action_scale: f64,
    /// Phase increment per unit of action, cycles per control step. The
    /// original: 0.001 s of phase time per unit, ≈ 0.0009 cycles at 110
    /// steps/min; 0.01 (11× that) made the phase action dominate exploration.
    pub phase_scale: f64,
    /// Reference cadence at ratio 1, steps/min.
    pub reference_cadence: f64,
    /// Reference stride at ratio 1, m per cycle.
    pub reference_stride: f64,
    /// How the reference cycle's root path is made
    /// (`motion::reference_gait::GaitParams::balance`): `Some`, the balanced
    /// cycle (default); `None`, the planted-root construction.
    pub reference_balance: Option<Balance>,
    /// A captured reference cycle on the reference body (`motion::capture`)
    /// instead of the generated one; set with [`EnvConfig::with_captured_reference`],
    /// which also makes its stride and cadence the ratio-1 values. The stride
    /// and cadence conditions scale it (`ReferenceCycle::scaled`).
    pub reference_capture: Option<ReferenceCycle>,
    /// The target velocity of the stable-PD controller.
    pub pd_target_velocity: PdTargetVelocity,
    /// Episode horizon, s (reaching it is a truncation, not a termination).
    pub horizon: f64,
    /// The episode terminates when the centre of mass falls below this
    /// fraction of its height at the episode's start (the original: below
    /// 0.6 m absolute, which ends a crouch gait before it starts).
    pub fall_height_ratio: f64,
    /// The episode terminates when the trunk (root-to-head line) tilts more than this from vertical, rad.
    pub max_trunk_tilt: f64,
    /// When torque mode takes the joint capacity that clips its torques.
    pub torque_capacity: TorqueCapacity,
    /// Initial-pose optimisation at reset (paper Eq. 11); `None` starts from the reference pose.
    pub pose_optimization: Option<PoseOptimization>,
    /// Phase-based mirroring: the policy sees only φ ∈ [0, 0.5) (see [`crate::mirroring`]).
    pub mirror: bool,
    /// Reward weights and widths.
    pub reward: RewardConfig,
    /// Simulation step settings (`h` is overwritten with `1 / sim_hz`).
    pub step: StepConfig,
}

impl Default for EnvConfig {
    fn default() -> Self {
        EnvConfig {
            sim_hz: 480.0,
            control_hz: 30.0,
            coordination_every: 2,
            actuation: Actuation::Muscles,
            coordinator: Coordinator::ExactQp,
            action_scale: 0.04,
            phase_scale: 0.001,
            reference_cadence: 110.0,
            reference_stride: 1.35,
            reference_balance: Some(Balance::default()),
            reference_capture: None,
            pd_target_velocity: PdTargetVelocity::Reference,
            horizon: 10.0,
            fall_height_ratio: 0.8,
            max_trunk_tilt: 1.0,
            torque_capacity: TorqueCapacity::EveryControlStep,
            mirror: true,
            pose_optimization: Some(PoseOptimization::default()),
            reward: RewardConfig::default(),
            step: StepConfig::default(),
        }
    }
}

impl EnvConfig {
    /// This config with `cycle` (on the reference body) as the reference
    /// motion: its stride and cadence become `reference_stride` and `reference_cadence`.
    pub fn with_captured_reference(mut self, cycle: ReferenceCycle) -> EnvConfig {
        self.reference_stride = cycle.stride;
        self.reference_cadence = cycle.cadence();
        self.reference_capture = Some(cycle);
        self
    }

    /// Simulation steps per control step.
    pub fn substeps(&self) -> Result<usize, SubstepsError> {
        let n = self.sim_hz / self.control_hz;
        if !(n.is_finite() && n >= 1.0 && (n - n.round()).abs() < 1e-9) {
            return Err(SubstepsError::Ratio(n));
        }
        if self.coordination_every == 0 {
            return Err(SubstepsError::CoordinationEvery);
        }
        Ok(n.round() as usize)
    }
}

/// Why [`EnvConfig::substeps`] has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SubstepsError {
    /// `sim_hz / control_hz` (the value) is not a whole number ≥ 1.
    #[error("sim_hz / control_hz = {0} is not a whole number ≥ 1")]
    Ratio(f64),
    /// `coordination_every` is 0.
    #[error("coordination_every must be ≥ 1")]
    CoordinationEvery,
}
