//! Environment settings. Defaults follow the original's shipped metadata
//! (480 Hz simulation, 30 Hz control, coordination every 2 simulation
//! steps, action scale 0.04 rad) where the paper is silent.

use crate::initial_pose::PoseOptimization;
use crate::reward::RewardConfig;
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
    /// Phase increment per unit of action, cycles per control step.
    pub phase_scale: f64,
    /// Reference cadence at ratio 1, steps/min.
    pub reference_cadence: f64,
    /// Reference stride at ratio 1, m per cycle.
    pub reference_stride: f64,
    /// Episode horizon, s (reaching it is a truncation, not a termination).
    pub horizon: f64,
    /// The episode terminates when the centre of mass falls below this height, m (original: 0.6 m).
    pub fall_height: f64,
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
            phase_scale: 0.01,
            reference_cadence: 110.0,
            reference_stride: 1.35,
            horizon: 10.0,
            fall_height: 0.6,
            mirror: true,
            pose_optimization: Some(PoseOptimization::default()),
            reward: RewardConfig::default(),
            step: StepConfig::default(),
        }
    }
}

impl EnvConfig {
    /// Simulation steps per control step.
    pub fn substeps(&self) -> Result<usize, String> {
        let n = self.sim_hz / self.control_hz;
        if !(n.is_finite() && n >= 1.0 && (n - n.round()).abs() < 1e-9) {
            return Err(format!("sim_hz / control_hz = {n} is not a whole number ≥ 1"));
        }
        if self.coordination_every == 0 {
            return Err("coordination_every must be ≥ 1".into());
        }
        Ok(n.round() as usize)
    }
}
