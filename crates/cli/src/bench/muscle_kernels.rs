//! Kernels of the muscle layer: update, coordination data, the coordination
//! QP (warm and cold), and the full 480 Hz step with muscles and contact.

use super::skeleton_kernels::Standing;
use super::{INPUTS, Kernel};
use crate::error::CliError;
use muscle_sim::{MuscleData, MuscleModel, SolverOptions};
use skeleton::*;
use std::hint::black_box;
use std::rc::Rc;

/// A 480 Hz trajectory of `INPUTS` states with activations and desired torques
/// (30 % beyond what a random activation pattern produces, so some bounds bind).
pub(super) struct Trajectory {
    pub q: Vec<Vec<f64>>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    pub tau_des: Vec<Vec<f64>>,
}

impl Trajectory {
    pub(super) fn new(
        model: &Model,
        muscles: &MuscleModel,
        seed: u64,
    ) -> Result<Trajectory, CliError> {
        let mut rng = SplitMix64::new(seed);
        let v = random_vector(&mut rng, model.nv, 0.5);
        let a: Vec<f64> = (0..muscles.len()).map(|_| rng.uniform(0.0, 0.3)).collect();
        let a_true: Vec<f64> = (0..muscles.len()).map(|_| rng.uniform(0.0, 1.0)).collect();
        let mut q = vec![random_configuration(model, &mut rng, 0.3)];
        for k in 1..INPUTS {
            let mut next = vec![0.0; model.nq];
            integrate(model, &q[k - 1], &v, 1.0 / 480.0, &mut next);
            q.push(next);
        }
        let (mut md, mut sd) = (MuscleData::new(muscles), Data::new(model));
        let mut tau_des = Vec::with_capacity(INPUTS);
        for qk in &q {
            muscle_sim::update(muscles, &mut md, &mut sd, qk, &v, &a)?;
            let c = muscle_sim::coordination_data(muscles, &mut md)?;
            let mut tau = vec![0.0; model.nv];
            c.torque(&a_true, &mut tau)?;
            tau_des.push(tau.iter().map(|t| 1.3 * t).collect());
        }
        Ok(Trajectory { q, v, a, tau_des })
    }
}

/// A stage of the muscle pipeline.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Stage {
    /// Paths and fibre states with the forces of fixed activations (`update_from_kinematics`).
    Update,
    /// Path geometry alone (`update_paths`).
    Paths,
    /// The force law alone (`update_fibres`).
    Fibres,
    Jacobian,
    SolveWarm,
    SolveCold,
}

/// One stage of the muscle pipeline on trajectory state `i`; the earlier stages run untimed in `prepare`.
pub(super) struct MuscleStage<'a> {
    stage: Stage,
    key: String,
    name: String,
    model: &'a Model,
    muscles: &'a MuscleModel,
    md: MuscleData,
    sd: Data,
    traj: Rc<Trajectory>,
    /// Timed solves, their face solves and their factorisations.
    solves: (usize, usize, usize),
}

impl<'a> MuscleStage<'a> {
    /// The `stage` kernel of `muscles` on `model` along `traj`, reported as `key` and `name`.
    pub(super) fn new(
        stage: Stage,
        key: String,
        name: String,
        model: &'a Model,
        muscles: &'a MuscleModel,
        traj: Rc<Trajectory>,
    ) -> MuscleStage<'a> {
        MuscleStage {
            stage,
            key,
            name,
            model,
            muscles,
            md: MuscleData::new(muscles),
            sd: Data::new(model),
            traj,
            solves: (0, 0, 0),
        }
    }
}

impl Kernel for MuscleStage<'_> {
    fn key(&self) -> &str {
        &self.key
    }
    fn name(&self) -> &str {
        &self.name
    }
    fn has_prepare(&self) -> bool {
        true
    }
    fn calls_divisor(&self) -> usize {
        if self.stage == Stage::SolveCold {
            50
        } else {
            1
        }
    }
    fn prepare(&mut self, i: usize) -> Result<(), CliError> {
        let t = &self.traj;
        forward_kinematics(self.model, &mut self.sd, &t.q[i], &t.v);
        match self.stage {
            Stage::Update | Stage::Paths => {}
            Stage::Fibres => muscle_sim::update_paths(self.muscles, &mut self.md, &self.sd)
                .map_err(CliError::at("muscle paths"))?,
            Stage::Jacobian | Stage::SolveWarm | Stage::SolveCold => {
                muscle_sim::update_from_kinematics(self.muscles, &mut self.md, &self.sd, &t.a)
                    .map_err(CliError::at("muscle update"))?;
            }
        }
        if matches!(self.stage, Stage::SolveWarm | Stage::SolveCold) {
            muscle_sim::coordination_data(self.muscles, &mut self.md)
                .map_err(CliError::at("coordination data"))?;
        }
        if self.stage == Stage::SolveCold {
            self.md.reset_warm_start();
        }
        Ok(())
    }
    fn run(&mut self, i: usize) -> Result<(), CliError> {
        let t = &self.traj;
        match self.stage {
            Stage::Update => {
                black_box(
                    muscle_sim::update_from_kinematics(self.muscles, &mut self.md, &self.sd, &t.a)
                        .map_err(CliError::at("muscle update"))?,
                );
            }
            Stage::Paths => muscle_sim::update_paths(self.muscles, &mut self.md, &self.sd)
                .map_err(CliError::at("muscle paths"))?,
            Stage::Fibres => muscle_sim::update_fibres(self.muscles, &mut self.md)
                .map_err(CliError::at("fibre states"))?,
            Stage::Jacobian => {
                black_box(
                    muscle_sim::coordination_data(self.muscles, &mut self.md)
                        .map_err(CliError::at("coordination data"))?,
                );
            }
            Stage::SolveWarm | Stage::SolveCold => {
                let report = muscle_sim::solve(
                    self.muscles,
                    &mut self.md,
                    &t.tau_des[i],
                    &SolverOptions::default(),
                )
                .map_err(CliError::at("coordination solve"))?;
                self.solves = (
                    self.solves.0 + 1,
                    self.solves.1 + report.iterations,
                    self.solves.2 + report.factorizations,
                );
            }
        }
        Ok(())
    }
    fn notes(&self) -> Vec<(String, f64)> {
        let (n, iterations, factorizations) = self.solves;
        if n == 0 {
            return Vec::new();
        }
        vec![
            (
                format!("{}_face_solves_per_solve", self.key),
                iterations as f64 / n as f64,
            ),
            (
                format!("{}_factorizations_per_solve", self.key),
                factorizations as f64 / n as f64,
            ),
        ]
    }
}

/// The full 480 Hz step standing on both feet with every muscle at a fixed
/// activation: kinematics, contact, muscle forces, ABA, integration.
struct MuscleStep<'a> {
    model: &'a Model,
    muscles: &'a MuscleModel,
    md: MuscleData,
    sd: Data,
    standing: Standing,
    a: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    cfg: StepConfig,
}

impl Kernel for MuscleStep<'_> {
    fn key(&self) -> &str {
        "step_muscles"
    }
    fn name(&self) -> &str {
        "480 Hz step standing with all muscles (+ contact)"
    }
    fn run(&mut self, _i: usize) -> Result<(), CliError> {
        self.q.copy_from_slice(&self.standing.q);
        self.v.copy_from_slice(&self.standing.v);
        let zero = &self.standing.tau;
        prepare_step(self.model, &mut self.sd, &self.q, &self.v, None, &self.cfg)
            .map_err(CliError::at("prepare"))?;
        muscle_sim::update_from_kinematics(self.muscles, &mut self.md, &self.sd, &self.a)
            .map_err(CliError::at("muscle update"))?;
        finish_step(
            self.model,
            &mut self.sd,
            &mut self.q,
            &mut self.v,
            zero,
            Some(self.md.actuator_load()),
            &self.cfg,
        )
        .map_err(CliError::at("muscle step"))?;
        Ok(())
    }
}

pub fn kernels<'a>(
    model: &'a Model,
    muscles: &'a MuscleModel,
    seed: u64,
) -> Result<Vec<Box<dyn Kernel + 'a>>, CliError> {
    let traj = Rc::new(Trajectory::new(model, muscles, seed)?);
    let stage = |stage, key: &str, name: &str| -> Box<dyn Kernel + 'a> {
        Box::new(MuscleStage::new(
            stage,
            key.into(),
            name.into(),
            model,
            muscles,
            traj.clone(),
        ))
    };
    let mut out = vec![
        stage(
            Stage::Update,
            "muscle_update",
            "muscle update (lengths, velocities, forces, wrenches)",
        ),
        stage(Stage::Jacobian, "muscle_jacobian", "J^c + F^p + s_joint"),
        stage(
            Stage::SolveWarm,
            "coordination",
            "coordination QP, warm-started along a trajectory",
        ),
        stage(
            Stage::SolveCold,
            "coordination_cold",
            "coordination QP, cold start",
        ),
    ];
    let cfg = StepConfig::default();
    let mut standing = Standing::settle(model, &cfg)?;
    // Joint torques are zero in muscle mode: the muscles are the only actuators.
    standing.tau.iter_mut().for_each(|t| *t = 0.0);
    let mut rng = SplitMix64::new(seed ^ 0x5eed);
    let a = (0..muscles.len()).map(|_| rng.uniform(0.0, 0.1)).collect();
    let (q, v) = (standing.q.clone(), standing.v.clone());
    out.push(Box::new(MuscleStep {
        model,
        muscles,
        md: MuscleData::new(muscles),
        sd: Data::new(model),
        standing,
        a,
        q,
        v,
        cfg,
    }));
    Ok(out)
}
