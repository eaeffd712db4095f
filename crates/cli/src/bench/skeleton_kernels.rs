//! Kernels of the skeleton crate: kinematics, dynamics, stable PD, the step.

use super::{INPUTS, Kernel};
use crate::error::CliError;
use skeleton::*;
use std::hint::black_box;
use std::rc::Rc;

/// Random states shared by the dynamics kernels.
struct States {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
}

impl States {
    fn new(model: &Model, seed: u64) -> States {
        let mut rng = SplitMix64::new(seed);
        let q = (0..INPUTS)
            .map(|_| random_configuration(model, &mut rng, 1.0))
            .collect();
        let v = (0..INPUTS)
            .map(|_| random_vector(&mut rng, model.nv, 2.0))
            .collect();
        let tau = (0..INPUTS)
            .map(|_| random_vector(&mut rng, model.nv, 20.0))
            .collect();
        States { q, v, tau }
    }
}

/// The model settled on both feet under stable PD toward its neutral pose,
/// with the stable-PD torques of that state.
pub struct Standing {
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub tau: Vec<f64>,
}

impl Standing {
    pub fn settle(model: &Model, cfg: &StepConfig) -> Result<Standing, CliError> {
        let mut data = Data::new(model);
        let mut q = model.neutral();
        forward_kinematics_positions(model, &mut data, &q);
        let lowest = data
            .contact
            .lowest_height(&data.pose)
            .ok_or(CliError::NoContactBoxes)?;
        q[1] -= lowest;
        let target = q.clone();
        let mut v = vec![0.0; model.nv];
        let mut tau = vec![0.0; model.nv];
        for _ in 0..240 {
            prepare_step(model, &mut data, &q, &v, None, cfg)?;
            tau = stable_pd_prepared(model, &mut data, &q, &v, &target, cfg.h);
            finish_step(model, &mut data, &mut q, &mut v, &tau, None, cfg)
                .map_err(CliError::at("settling the standing pose"))?;
        }
        Ok(Standing { q, v, tau })
    }
}

struct Dyn<'a, F: FnMut(&Model, &mut Data, &States, usize)> {
    key: &'static str,
    name: &'static str,
    model: &'a Model,
    data: Data,
    states: Rc<States>,
    f: F,
}

impl<F: FnMut(&Model, &mut Data, &States, usize)> Kernel for Dyn<'_, F> {
    fn key(&self) -> &str {
        self.key
    }
    fn name(&self) -> &str {
        self.name
    }
    fn run(&mut self, i: usize) -> Result<(), CliError> {
        (self.f)(self.model, &mut self.data, &self.states, i);
        Ok(())
    }
}

/// The 480 Hz step standing on both feet; each call restarts from the standing state.
struct StandingStep<'a> {
    model: &'a Model,
    data: Data,
    standing: Standing,
    q: Vec<f64>,
    v: Vec<f64>,
    cfg: StepConfig,
}

impl Kernel for StandingStep<'_> {
    fn key(&self) -> &str {
        "step"
    }
    fn name(&self) -> &str {
        "480 Hz step standing (contact + ABA + integration)"
    }
    fn run(&mut self, _i: usize) -> Result<(), CliError> {
        self.q.copy_from_slice(&self.standing.q);
        self.v.copy_from_slice(&self.standing.v);
        step(
            self.model,
            &mut self.data,
            &mut self.q,
            &mut self.v,
            &self.standing.tau,
            None,
            &self.cfg,
        )
        .map_err(CliError::at("standing step"))?;
        Ok(())
    }
}

pub fn kernels(model: &Model, seed: u64) -> Result<Vec<Box<dyn Kernel + '_>>, CliError> {
    let states = Rc::new(States::new(model, seed));
    let cfg = StepConfig::default();
    let standing = Standing::settle(model, &cfg)?;
    let q_target = standing.q.clone();
    let h = cfg.h;
    let data = || Data::new(model);
    let mut out: Vec<Box<dyn Kernel>> = vec![
        Box::new(Dyn {
            key: "fk",
            name: "forward kinematics (poses + velocities)",
            model,
            data: data(),
            states: states.clone(),
            f: |m, d, s, i| forward_kinematics(m, d, &s.q[i], &s.v[i]),
        }),
        Box::new(Dyn {
            key: "aba",
            name: "aba (forward dynamics)",
            model,
            data: data(),
            states: states.clone(),
            f: |m, d, s, i| {
                black_box(aba(m, d, &s.q[i], &s.v[i], &s.tau[i], None));
            },
        }),
        Box::new(Dyn {
            key: "rnea",
            name: "rnea (inverse dynamics)",
            model,
            data: data(),
            states: states.clone(),
            f: |m, d, s, i| {
                black_box(rnea(m, d, &s.q[i], &s.v[i], &s.tau[i], None));
            },
        }),
        Box::new(Dyn {
            key: "crba",
            name: "crba (mass matrix)",
            model,
            data: data(),
            states: states.clone(),
            f: |m, d, s, i| {
                black_box(crba(m, d, &s.q[i]));
            },
        }),
        Box::new(Dyn {
            key: "spd",
            name: "stable PD (incl. its (M + h Kd) solve)",
            model,
            data: data(),
            states: states.clone(),
            f: move |m, d, s, i| {
                black_box(stable_pd(m, d, &s.q[i], &s.v[i], &q_target, h, &[], None));
            },
        }),
    ];
    let (q, v) = (standing.q.clone(), standing.v.clone());
    out.push(Box::new(StandingStep {
        model,
        data: data(),
        standing,
        q,
        v,
        cfg,
    }));
    Ok(out)
}
