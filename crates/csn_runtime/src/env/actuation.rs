//! The actuation stage of one 480 Hz simulation step: what drives the
//! skeleton toward the PD target.
//!
//! Muscle mode: every `coordination_every` steps stable PD gives τ_des and
//! the coordinator the activations (the exact QP, or the muscle networks of
//! [`crate::muscle_net`]; under the networks a recorded problem is also
//! solved by the QP, its label); between coordinations the activations are
//! held. The muscles act through their forces on the bodies. Torque mode:
//! the stable-PD torques, clipped to what the muscles could produce when the
//! model has muscles.

use super::{QpEffort, StepFailure};
use crate::config::{Actuation, Coordinator, EnvConfig, TorqueCapacity};
use crate::coordination_log::CoordinationLog;
use crate::muscle_net::MuscleNetworks;
use muscle_sim::{MuscleData, MuscleError, MuscleModel, SolverOptions};
use skeleton::{Data, Model};

/// The muscles, their state and their coordinator.
pub(super) struct Actuator {
    /// The muscle model (scaled, with the current conditions); `None` without muscles.
    pub muscles: Option<MuscleModel>,
    /// Its state.
    pub muscle_data: Option<MuscleData>,
    /// The workspace of [`crate::capacity::capacity_distance`] (made at its
    /// first use for the current muscle model).
    pub capacity_scratch: Option<MuscleData>,
    /// Activations, one per unit.
    pub activations: Vec<f64>,
    /// Joint capacity s_joint of the control step's start state (torque mode: the clip of every sub-step).
    torque_capacity: Vec<[f64; 3]>,
    /// Recorded coordination problems (the muscle network's training tuples).
    pub coordination_log: Option<CoordinationLog>,
    /// The network coordinator's muscle networks.
    pub networks: Option<MuscleNetworks>,
    /// The joint torques of the last [`Actuator::drive`] (nv; muscle mode: zero).
    pub tau: Vec<f64>,
    /// The exact-QP solves' work since the environment last cleared it.
    pub qp: QpEffort,
}

/// Brings the muscle state to the skeleton state `sk` (kinematics current),
/// unless it is `current` already (computed at this state and not
/// invalidated since): with the forces of `activations`, or
/// without forces (geometry only) when the activations are solved next.
fn update_muscles(
    m: &MuscleModel,
    md: &mut MuscleData,
    sk: &Data,
    activations: Option<&[f64]>,
    current: bool,
) -> Result<(), MuscleError> {
    match (current, activations) {
        (true, _) => Ok(()),
        (false, Some(a)) => muscle_sim::update_from_kinematics(m, md, sk, a).map(|_| ()),
        (false, None) => muscle_sim::update_geometry(m, md, sk),
    }
}

/// The coordination data of the muscle state, computed unless `current` already.
fn coordination<'a>(
    m: &'a MuscleModel,
    md: &'a mut MuscleData,
    current: bool,
) -> Result<muscle_sim::Coordination<'a>, MuscleError> {
    if current {
        muscle_sim::Coordination::of(m, md)
    } else {
        muscle_sim::coordination_data(m, md)
    }
}

impl Actuator {
    /// The actuator of `muscles` (none: torque mode without a capacity clip), all activations zero.
    pub fn new(muscles: Option<MuscleModel>) -> Actuator {
        Actuator {
            muscle_data: muscles.as_ref().map(MuscleData::new),
            capacity_scratch: None,
            activations: vec![0.0; muscles.as_ref().map_or(0, |m| m.len())],
            muscles,
            torque_capacity: Vec::new(),
            coordination_log: None,
            networks: None,
            tau: Vec::new(),
            qp: QpEffort::default(),
        }
    }

    /// Updates the muscle state (forces for the current activations,
    /// coordination data for s_joint) at the kinematics of `data`; the
    /// next simulation step starts from it unless it is invalidated
    /// ([`MuscleData::invalidate`]) first.
    pub fn refresh(&mut self, data: &Data) -> Result<(), MuscleError> {
        if let (Some(m), Some(md)) = (&self.muscles, &mut self.muscle_data) {
            muscle_sim::update_from_kinematics(m, md, data, &self.activations)?;
            muscle_sim::coordination_data(m, md)?;
        }
        Ok(())
    }

    /// The load of the last [`Actuator::drive`] for `skeleton::finish_step`
    /// (muscle mode: the muscles' body forces and joint damping; otherwise none).
    pub fn load(&self, config: &EnvConfig) -> Option<skeleton::ActuatorLoad<'_>> {
        match (config.actuation, &self.muscle_data) {
            (Actuation::Muscles, Some(md)) => Some(md.actuator_load()),
            _ => None,
        }
    }

    /// Marks the muscle state as stale: the skeleton moved since it was computed.
    pub fn invalidate(&mut self) {
        if let Some(md) = &mut self.muscle_data {
            md.invalidate();
        }
    }

    /// The joint capacity s_joint of the last muscle update, per actuated DoF (zeros without muscles).
    pub fn joint_capacity(&self, n_actuated: usize) -> Vec<[f64; 3]> {
        match (&self.muscles, &self.muscle_data) {
            (Some(m), Some(md)) => muscle_sim::Coordination::of(m, md)
                .map(|c| c.s_joint().to_vec())
                .unwrap_or_else(|_| vec![[0.0; 3]; n_actuated]),
            _ => vec![[0.0; 3]; n_actuated],
        }
    }

    /// Sub-step `s` of a control step, between `skeleton::prepare_step` and
    /// `skeleton::finish_step` (kinematics and contact of `data` current):
    /// sets [`Actuator::tau`], the joint torques for `finish_step` (muscle
    /// mode: zero, the muscles acting by [`Actuator::load`]), and returns false
    /// when an exact-QP solve did not converge. `target` / `target_velocity`
    /// (`None`: zero) are the PD target, `h` the time step, s. Allocation-free
    /// once `tau` has the model's size (the network coordinator's inference aside).
    #[allow(clippy::too_many_arguments)]
    pub fn drive(
        &mut self,
        config: &EnvConfig,
        model: &Model,
        data: &mut Data,
        (q, v): (&[f64], &[f64]),
        target: &[f64],
        target_velocity: Option<&[f64]>,
        h: f64,
        s: usize,
    ) -> Result<bool, StepFailure> {
        let mut converged = true;
        // The muscle state of the step's start, when a refresh computed it (the first step of a control step).
        let current = self
            .muscle_data
            .as_ref()
            .is_some_and(MuscleData::is_current);
        self.tau.resize(model.nv, 0.0);
        let tau = &mut self.tau;
        match (config.actuation, &self.muscles, &mut self.muscle_data) {
            (Actuation::Muscles, Some(m), Some(md)) => {
                let coordinate = s.is_multiple_of(config.coordination_every);
                update_muscles(
                    m,
                    md,
                    data,
                    (!coordinate).then_some(&self.activations[..]),
                    current,
                )?;
                if coordinate {
                    // τ_des, in the torque buffer until the forces replace it.
                    skeleton::stable_pd_prepared_tracking_into(
                        model,
                        data,
                        q,
                        v,
                        target,
                        target_velocity,
                        h,
                        tau,
                    );
                    let tau_des = &tau[..];
                    let root = model.bodies[0].joint.nv();
                    let c = coordination(m, md, current)?;
                    let keep = self
                        .coordination_log
                        .as_mut()
                        .is_some_and(CoordinationLog::keeps_next);
                    let network = match (config.coordinator, &mut self.networks) {
                        (Coordinator::Network, Some(nets)) => {
                            nets.evaluate(c, tau_des, root, &mut self.activations)?;
                            true
                        }
                        _ => false,
                    };
                    // The exact QP: the coordinator, or the label of a kept problem under the network.
                    if !network || keep {
                        let report = muscle_sim::solve(m, md, tau_des, &SolverOptions::default())?;
                        self.qp.solves += 1;
                        self.qp.face_solves += report.iterations;
                        self.qp.factorizations += report.factorizations;
                        let solved = report.converged;
                        if let (true, Some(log)) = (keep, &mut self.coordination_log) {
                            log.push(
                                muscle_sim::Coordination::of(m, md)?,
                                tau_des,
                                md.coordination_solution(),
                                root,
                            );
                        }
                        if !network {
                            converged = solved;
                            self.activations.copy_from_slice(md.coordination_solution());
                        }
                    }
                    // The forces of the new activations, at the geometry of this state.
                    muscle_sim::set_activations(m, md, &self.activations)?;
                }
                tau.iter_mut().for_each(|t| *t = 0.0);
            }
            (_, Some(m), Some(md)) => {
                // Torque mode with muscles: stable PD clipped to what the muscles could produce,
                // their capacity taken at the control step's start (or at every sub-step).
                skeleton::stable_pd_prepared_tracking_into(
                    model,
                    data,
                    q,
                    v,
                    target,
                    target_velocity,
                    h,
                    tau,
                );
                if s == 0 || config.torque_capacity == TorqueCapacity::EverySimulationStep {
                    update_muscles(m, md, data, Some(&self.activations), current)?;
                    self.torque_capacity.clear();
                    self.torque_capacity
                        .extend_from_slice(coordination(m, md, current)?.s_joint());
                }
                let root = model.bodies[0].joint.nv();
                for (t, [lo, hi, p]) in tau[root..].iter_mut().zip(&self.torque_capacity) {
                    *t = t.clamp(lo + p, hi + p);
                }
            }
            _ => skeleton::stable_pd_prepared_tracking_into(
                model,
                data,
                q,
                v,
                target,
                target_velocity,
                h,
                tau,
            ),
        }
        Ok(converged)
    }
}
