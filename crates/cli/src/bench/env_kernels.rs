//! Kernels of the environment: one 30 Hz control step (16 simulation steps)
//! with a zero action. Calls continue the episode (so the coordination QP is
//! warm-started as in use); every 8 control steps, or when the untrained
//! controller falls, the episode is reset outside the timed region.

use super::Kernel;
use csn_runtime::{Actuation, Conditions, Domain, Env, EnvConfig};
use std::hint::black_box;

struct ControlStep {
    key: &'static str,
    name: &'static str,
    env: Env,
    conditions: Conditions,
    action: Vec<f64>,
    steps_since_reset: usize,
    ended: bool,
}

impl Kernel for ControlStep {
    fn key(&self) -> &'static str {
        self.key
    }
    fn name(&self) -> &'static str {
        self.name
    }
    fn has_prepare(&self) -> bool {
        true
    }
    fn calls_divisor(&self) -> usize {
        20
    }
    fn prepare(&mut self, _i: usize) -> Result<(), String> {
        if self.ended || self.steps_since_reset >= 8 {
            self.env.reset(self.conditions.clone(), 0.1).map_err(|e| format!("reset: {e}"))?;
            // The first step after a reset solves the QP cold: keep it untimed.
            self.env.step(&self.action).map_err(|e| format!("control step: {e}"))?;
            self.steps_since_reset = 1;
            self.ended = false;
        }
        Ok(())
    }
    fn run(&mut self, _i: usize) -> Result<(), String> {
        let out = black_box(self.env.step(&self.action).map_err(|e| format!("control step: {e}"))?);
        self.steps_since_reset += 1;
        self.ended = out.terminated.is_some() || out.truncated;
        Ok(())
    }
}

/// The torque-mode control step on `model`, and the muscle-mode one when `muscles` are given.
pub fn kernels(model: &skeleton::Model, muscles: Option<&muscle_sim::MuscleModel>) -> Result<Vec<Box<dyn Kernel>>, String> {
    let mut out: Vec<Box<dyn Kernel>> = Vec::new();
    let mut add = |key, name, actuation, muscles: Option<muscle_sim::MuscleModel>| -> Result<(), String> {
        let n = muscles.as_ref().map_or(0, |m| m.len());
        let cfg = EnvConfig { actuation, pose_optimization: None, ..Default::default() };
        let mut env = Env::new(model.clone(), muscles, cfg, Domain::gait_only()).map_err(|e| e.to_string())?;
        env.reset(Conditions::healthy(n), 0.1).map_err(|e| e.to_string())?;
        let action = vec![0.0; env.action_dim()];
        out.push(Box::new(ControlStep { key, name, env, conditions: Conditions::healthy(n), action, steps_since_reset: usize::MAX, ended: true }));
        Ok(())
    };
    add("env_step_torque", "env control step, torque mode (16 × stable PD + step)", Actuation::Torques, None)?;
    if let Some(m) = muscles {
        add("env_step_muscle", "env control step, muscle mode (16 steps, 8 QPs)", Actuation::Muscles, Some(m.clone()))?;
    }
    Ok(out)
}

/// One decision of a cascade loaded from a manifest: every network evaluated
/// on its state (ONNX Runtime, batch 1, one thread) and the actions composed.
struct CsnDecision {
    csn: csn_runtime::Csn,
    states: Vec<Vec<f64>>,
}

impl Kernel for CsnDecision {
    fn key(&self) -> &'static str {
        "csn_decision"
    }
    fn name(&self) -> &'static str {
        "CSN decision (all networks, batch 1, ONNX Runtime)"
    }
    fn calls_divisor(&self) -> usize {
        20
    }
    fn run(&mut self, _i: usize) -> Result<(), String> {
        black_box(self.csn.decide(&self.states, |_, _| 0.0).map_err(|e| format!("CSN decision: {e}"))?);
        Ok(())
    }
}

/// The CSN decision kernel for the manifest at `path`, with states of an environment on `model`.
pub fn csn_kernel(path: &std::path::Path, model: &skeleton::Model, onnx_threads: usize, network_threads: usize) -> Result<Box<dyn Kernel>, String> {
    let mut loaded = csn_runtime::manifest::load_csn(path, model, &[], onnx_threads)?;
    loaded.csn.set_threads(network_threads).map_err(|e| e.to_string())?;
    let cfg = EnvConfig { actuation: Actuation::Torques, pose_optimization: None, ..Default::default() };
    let mut env = Env::new(model.clone(), None, cfg, Domain::gait_only()).map_err(|e| e.to_string())?;
    env.reset(Conditions::healthy(0), 0.1).map_err(|e| e.to_string())?;
    let states = loaded.domains.iter().map(|d| env.state_for(d)).collect();
    Ok(Box::new(CsnDecision { csn: loaded.csn, states }))
}
