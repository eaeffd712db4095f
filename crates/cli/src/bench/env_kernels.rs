//! Kernels of the environment: one 30 Hz control step (16 simulation steps)
//! with a zero action. Calls continue the episode (so the coordination QP is
//! warm-started as in use); every 8 control steps, or when the untrained
//! controller falls, the episode is reset outside the timed region.

use super::Kernel;
use crate::error::CliError;
use csn_runtime::{Actuation, Conditions, Domain, Env, EnvConfig, QpEffort};
use std::hint::black_box;

struct ControlStep {
    key: &'static str,
    name: &'static str,
    env: Env,
    conditions: Conditions,
    action: Vec<f64>,
    steps_since_reset: usize,
    ended: bool,
    /// The exact-QP work of the timed steps.
    qp: QpEffort,
}

impl Kernel for ControlStep {
    fn key(&self) -> &str {
        self.key
    }
    fn name(&self) -> &str {
        self.name
    }
    fn has_prepare(&self) -> bool {
        true
    }
    fn calls_divisor(&self) -> usize {
        20
    }
    fn prepare(&mut self, _i: usize) -> Result<(), CliError> {
        if self.ended || self.steps_since_reset >= 8 {
            self.env
                .reset(self.conditions.clone(), 0.1)
                .map_err(CliError::at("reset"))?;
            // The first step after a reset solves the QP cold: keep it untimed.
            self.env
                .step(&self.action)
                .map_err(CliError::at("control step"))?;
            self.steps_since_reset = 1;
            self.ended = false;
        }
        Ok(())
    }
    fn run(&mut self, _i: usize) -> Result<(), CliError> {
        let out = black_box(
            self.env
                .step(&self.action)
                .map_err(CliError::at("control step"))?,
        );
        self.qp.solves += out.qp.solves;
        self.qp.face_solves += out.qp.face_solves;
        self.qp.factorizations += out.qp.factorizations;
        self.steps_since_reset += 1;
        self.ended = out.terminated.is_some() || out.truncated;
        Ok(())
    }
    fn notes(&self) -> Vec<(String, f64)> {
        let q = &self.qp;
        if q.solves == 0 {
            return Vec::new();
        }
        vec![
            (
                format!("{}_face_solves_per_qp", self.key),
                q.face_solves as f64 / q.solves as f64,
            ),
            (
                format!("{}_factorizations_per_qp", self.key),
                q.factorizations as f64 / q.solves as f64,
            ),
        ]
    }
}

/// The torque-mode and muscle-mode control steps on `anatomy`, and the
/// muscle-mode one on `rigid` (a rigid-tendon variant) when given.
pub fn kernels(
    anatomy: &anatomy::Anatomy,
    rigid: Option<&anatomy::Anatomy>,
) -> Result<Vec<Box<dyn Kernel>>, CliError> {
    let add = |key,
               name,
               actuation,
               a: &anatomy::Anatomy,
               muscles: Option<muscle_sim::MuscleModel>|
     -> Result<Box<dyn Kernel>, CliError> {
        let n = muscles.as_ref().map_or(0, |m| m.len());
        let mut cfg = EnvConfig {
            actuation,
            pose_optimization: None,
            ..Default::default()
        };
        // The model file's soles, as every run of the model has them (`Env::with_anatomy`).
        if let Some(contact) = a.ground_contact {
            cfg.step.contact = contact;
        }
        let mut env = Env::new(a.skeleton.clone(), muscles, cfg, Domain::gait_only())?;
        env.reset(Conditions::healthy(n), 0.1)?;
        let action = vec![0.0; env.action_dim()];
        Ok(Box::new(ControlStep {
            key,
            name,
            env,
            conditions: Conditions::healthy(n),
            action,
            steps_since_reset: usize::MAX,
            ended: true,
            qp: QpEffort::default(),
        }))
    };
    let mut out = vec![
        add(
            "env_step_torque",
            "env control step, torque mode (16 × stable PD + step)",
            Actuation::Torques,
            anatomy,
            None,
        )?,
        add(
            "env_step_muscle",
            "env control step, muscle mode (16 steps, 8 QPs)",
            Actuation::Muscles,
            anatomy,
            Some(anatomy.muscles.clone()),
        )?,
    ];
    if let Some(r) = rigid {
        out.push(add(
            "env_step_muscle_rigid",
            "the same, rigid-tendon variant",
            Actuation::Muscles,
            r,
            Some(r.muscles.clone()),
        )?);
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
    fn key(&self) -> &str {
        "csn_decision"
    }
    fn name(&self) -> &str {
        "CSN decision (all networks, batch 1, ONNX Runtime)"
    }
    fn calls_divisor(&self) -> usize {
        20
    }
    fn run(&mut self, _i: usize) -> Result<(), CliError> {
        black_box(
            self.csn
                .decide(&self.states, |_, _| 0.0)
                .map_err(CliError::at("CSN decision"))?,
        );
        Ok(())
    }
}

/// The CSN decision kernel for the manifest at `path`, with states of an environment on `model`.
pub fn csn_kernel(
    path: &std::path::Path,
    model: &skeleton::Model,
    onnx_threads: usize,
    network_threads: usize,
) -> Result<Box<dyn Kernel>, CliError> {
    let mut loaded = csn_runtime::manifest::load_csn(path, model, &[], onnx_threads)?;
    loaded.csn.set_threads(network_threads)?;
    let cfg = EnvConfig {
        actuation: Actuation::Torques,
        pose_optimization: None,
        ..Default::default()
    };
    let mut env = Env::new(model.clone(), None, cfg, Domain::gait_only())?;
    env.reset(Conditions::healthy(0), 0.1)?;
    let states = loaded.domains.iter().map(|d| env.state_for(d)).collect();
    Ok(Box::new(CsnDecision {
        csn: loaded.csn,
        states,
    }))
}
