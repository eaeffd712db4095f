//! The stages of the muscle-mode 480 Hz step, each timed on the
//! environment's model (keys `*_env`) and on the shipped model's rigid-tendon
//! variant (`*_rigid`) in the same run:
//! path geometry (anchors, lengths, velocities, wrenches), the force law
//! (the elastic tendons' balances), J^c + F^p + s_joint, and the coordination
//! QP warm-started along a trajectory (with its face solves and
//! factorisations per solve); and the skeleton's part, one stable-PD step
//! standing (the same skeleton for both variants).

use super::Kernel;
use super::muscle_kernels::Trajectory;
use super::skeleton_kernels::Standing;
use muscle_sim::{MuscleData, MuscleModel, SolverOptions};
use skeleton::{Data, Model, StepConfig, finish_step, forward_kinematics, prepare_step};
use std::hint::black_box;
use std::rc::Rc;

#[derive(Clone, Copy, PartialEq)]
enum Stage {
    Paths,
    Fibres,
    Jacobian,
    Coordination,
}

/// One stage on trajectory state `i` of one model variant; the earlier stages run untimed in `prepare`.
struct MuscleStage<'a> {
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
    fn prepare(&mut self, i: usize) -> Result<(), String> {
        let t = &self.traj;
        forward_kinematics(self.model, &mut self.sd, &t.q[i], &t.v);
        let err = |what: &str, e: muscle_sim::MuscleError| format!("{what}: {e}");
        muscle_sim::update_paths(self.muscles, &mut self.md, &self.sd).map_err(|e| err("muscle paths", e))?;
        if self.stage != Stage::Fibres {
            muscle_sim::update_fibres(self.muscles, &mut self.md).map_err(|e| err("fibre states", e))?;
        }
        if self.stage == Stage::Coordination {
            muscle_sim::coordination_data(self.muscles, &mut self.md).map_err(|e| err("coordination data", e))?;
        }
        Ok(())
    }
    fn run(&mut self, i: usize) -> Result<(), String> {
        let t = &self.traj;
        match self.stage {
            Stage::Paths => muscle_sim::update_paths(self.muscles, &mut self.md, &self.sd).map_err(|e| format!("muscle paths: {e}"))?,
            Stage::Fibres => muscle_sim::update_fibres(self.muscles, &mut self.md).map_err(|e| format!("fibre states: {e}"))?,
            Stage::Jacobian => {
                black_box(muscle_sim::coordination_data(self.muscles, &mut self.md).map_err(|e| format!("coordination data: {e}"))?);
            }
            Stage::Coordination => {
                let report =
                    muscle_sim::solve(self.muscles, &mut self.md, &t.tau_des[i], &SolverOptions::default()).map_err(|e| format!("coordination solve: {e}"))?;
                self.solves = (self.solves.0 + 1, self.solves.1 + report.iterations, self.solves.2 + report.factorizations);
            }
        }
        Ok(())
    }
    fn notes(&self) -> Vec<(String, f64)> {
        let (n, iterations, factorizations) = self.solves;
        if self.stage != Stage::Coordination || n == 0 {
            return Vec::new();
        }
        vec![
            (format!("{}_face_solves_per_solve", self.key), iterations as f64 / n as f64),
            (format!("{}_factorizations_per_solve", self.key), factorizations as f64 / n as f64),
        ]
    }
}

/// One 480 Hz step standing on both feet under stable-PD torques:
/// kinematics, contact, stable PD (one ABA), forward dynamics, integration.
struct PdStep<'a> {
    model: &'a Model,
    sd: Data,
    standing: Standing,
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    cfg: StepConfig,
}

impl Kernel for PdStep<'_> {
    fn key(&self) -> &str {
        "skeleton_pd_step"
    }
    fn name(&self) -> &str {
        "environment skeleton: 480 Hz step, stable PD standing"
    }
    fn run(&mut self, _i: usize) -> Result<(), String> {
        self.q.copy_from_slice(&self.standing.q);
        self.v.copy_from_slice(&self.standing.v);
        prepare_step(self.model, &mut self.sd, &self.q, &self.v, None, &self.cfg).map_err(|e| format!("prepare: {e}"))?;
        skeleton::stable_pd_prepared_tracking_into(self.model, &mut self.sd, &self.q, &self.v, &self.standing.q, None, self.cfg.h, &mut self.tau);
        finish_step(self.model, &mut self.sd, &mut self.q, &mut self.v, &self.tau, &self.cfg).map_err(|e| format!("PD step: {e}"))?;
        Ok(())
    }
}

/// The stage kernels of each `(label, model)` variant, then the PD step on the first's skeleton.
pub fn kernels<'a>(variants: &'a [(&'static str, anatomy::Anatomy)], seed: u64) -> Result<Vec<Box<dyn Kernel + 'a>>, String> {
    let mut out: Vec<Box<dyn Kernel + 'a>> = Vec::new();
    for (label, anatomy) in variants {
        let (model, muscles) = (&anatomy.skeleton, &anatomy.muscles);
        let traj = Rc::new(Trajectory::new(model, muscles, seed)?);
        let stages = [
            (Stage::Paths, "paths", "path geometry, lengths, velocities, wrenches"),
            (Stage::Fibres, "fibres", "force law (fibre states, tendon balances)"),
            (Stage::Jacobian, "jacobian", "J^c + F^p + s_joint"),
            (Stage::Coordination, "coordination", "coordination QP, warm along a trajectory"),
        ];
        for (stage, key, name) in stages {
            out.push(Box::new(MuscleStage {
                stage,
                key: format!("{key}_{label}"),
                name: format!("{label}: {name}"),
                model,
                muscles,
                md: MuscleData::new(muscles),
                sd: Data::new(model),
                traj: traj.clone(),
                solves: (0, 0, 0),
            }));
        }
    }
    let Some((_, first)) = variants.first() else { return Ok(out) };
    let model = &first.skeleton;
    let cfg = StepConfig::default();
    let standing = Standing::settle(model, &cfg)?;
    let (q, v, tau) = (standing.q.clone(), standing.v.clone(), vec![0.0; model.nv]);
    out.push(Box::new(PdStep { model, sd: Data::new(model), standing, q, v, tau, cfg }));
    Ok(out)
}
