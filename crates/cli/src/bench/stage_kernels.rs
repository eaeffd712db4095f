//! The stages of the muscle-mode 480 Hz step, each timed on the
//! environment's model (keys `*_env`) and on the shipped model's rigid-tendon
//! variant (`*_rigid`) in the same run:
//! path geometry (anchors, lengths, velocities, wrenches), the force law
//! (the elastic tendons' balances), J^c + F^p + s_joint, and the coordination
//! QP warm-started along a trajectory (with its face solves and
//! factorisations per solve); and the skeleton's part, one stable-PD step
//! standing (the same skeleton for both variants).

use super::Kernel;
use super::muscle_kernels::{MuscleStage, Stage, Trajectory};
use super::skeleton_kernels::Standing;
use crate::error::CliError;
use skeleton::{Data, Model, StepConfig, finish_step, prepare_step};
use std::rc::Rc;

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
    fn run(&mut self, _i: usize) -> Result<(), CliError> {
        self.q.copy_from_slice(&self.standing.q);
        self.v.copy_from_slice(&self.standing.v);
        prepare_step(self.model, &mut self.sd, &self.q, &self.v, None, &self.cfg)
            .map_err(CliError::at("prepare"))?;
        skeleton::stable_pd_prepared_tracking_into(
            self.model,
            &mut self.sd,
            &self.q,
            &self.v,
            &self.standing.q,
            None,
            self.cfg.h,
            &mut self.tau,
        );
        finish_step(
            self.model,
            &mut self.sd,
            &mut self.q,
            &mut self.v,
            &self.tau,
            None,
            &self.cfg,
        )
        .map_err(CliError::at("PD step"))?;
        Ok(())
    }
}

/// The stage kernels of each `(label, model)` variant, then the PD step on the first's skeleton.
pub fn kernels<'a>(
    variants: &'a [(&'static str, anatomy::Anatomy)],
    seed: u64,
) -> Result<Vec<Box<dyn Kernel + 'a>>, CliError> {
    let mut out: Vec<Box<dyn Kernel + 'a>> = Vec::new();
    for (label, anatomy) in variants {
        let (model, muscles) = (&anatomy.skeleton, &anatomy.muscles);
        let traj = Rc::new(Trajectory::new(model, muscles, seed)?);
        let stages = [
            (
                Stage::Paths,
                "paths",
                "path geometry, lengths, velocities, wrenches",
            ),
            (
                Stage::Fibres,
                "fibres",
                "force law (fibre states, tendon balances)",
            ),
            (Stage::Jacobian, "jacobian", "J^c + F^p + s_joint"),
            (
                Stage::SolveWarm,
                "coordination",
                "coordination QP, warm along a trajectory",
            ),
        ];
        for (stage, key, name) in stages {
            out.push(Box::new(MuscleStage::new(
                stage,
                format!("{key}_{label}"),
                format!("{label}: {name}"),
                model,
                muscles,
                traj.clone(),
            )));
        }
    }
    let Some((_, first)) = variants.first() else {
        return Ok(out);
    };
    let model = &first.skeleton;
    let cfg = StepConfig::default();
    let standing = Standing::settle(model, &cfg)?;
    let (q, v, tau) = (standing.q.clone(), standing.v.clone(), vec![0.0; model.nv]);
    out.push(Box::new(PdStep {
        model,
        sd: Data::new(model),
        standing,
        q,
        v,
        tau,
        cfg,
    }));
    Ok(out)
}
