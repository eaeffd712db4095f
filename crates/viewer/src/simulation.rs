//! The simulation the viewer shows: the GaitNet environment on the shipped
//! model, driven by a loaded CSN policy, by the zero-action controller (the
//! reference tracked by stable PD and the coordination QP, no policy), or
//! replaying the reference gait kinematically. One call of
//! [`Simulation::advance`] is one 30 Hz control step; [`Simulation::snapshot`]
//! turns the state into what the UI draws. Deterministic: the same
//! conditions and commands give the same snapshots bit for bit.

use crate::error::ViewerError;
use crate::snapshot::{BodyPose, ContactForce, JointTorque, MusclePath, Rewards, Snapshot, Sole};
use anatomy::{Anatomy, BODY_PARAMETERS};
use csn_runtime::manifest::shipped_policy;
use csn_runtime::{
    Actuation, Conditions, Controller, Coordination, Coordinator, Domain, Env, EnvConfig,
    MuscleNetworks, PhaseClock, StepOutcome,
};
use gait_analysis::angles::ClinicalRig;
use gait_analysis::norms::Norms;
use gait_analysis::playback::{PlaybackOptions, foot_points, low_corners};
use gait_analysis::report::{analyse, write_report};
use gait_analysis::{Side, Trajectory};
use glam::{DVec3, Vec3};
use motion::reference_gait::ReferenceCycle;
use skeleton::{Data, Model};
use std::path::{Path, PathBuf};

/// What drives the body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drive {
    /// Physics: the loaded policy, or the zero-action controller without one.
    Simulate,
    /// Kinematic playback of the reference gait (no physics, zero activations).
    Playback,
}

/// The segments the readouts need.
struct Rig {
    /// Clinical angles and the legs' bodies.
    clinical: ClinicalRig,
    /// For each body: 0 = left foot, 1 = right foot, 2 = neither.
    foot_of: Vec<usize>,
    /// Contact corners of each foot (for the playback contact rule).
    foot_points: [Vec<usize>; 2],
}

impl Rig {
    fn new(model: &Model) -> Result<Rig, ViewerError> {
        let clinical = ClinicalRig::new(model)?;
        let foot_of = (0..model.nbodies())
            .map(|b| {
                let mut c = Some(b);
                while let Some(i) = c {
                    if let Some(side) = Side::BOTH.iter().find(|&&s| clinical.foot(s) == i) {
                        return side.index();
                    }
                    c = model.bodies[i].parent;
                }
                2
            })
            .collect();
        let foot_points = foot_points(model, &clinical);
        Ok(Rig {
            clinical,
            foot_of,
            foot_points,
        })
    }
}

/// Display placement of every body at FK `data`, scaled by `scales`.
fn poses(data: &Data, scales: &[f32]) -> Vec<BodyPose> {
    data.pose
        .iter()
        .zip(scales)
        .map(|(x, &scale)| BodyPose {
            rot: x.rot.as_mat3(),
            pos: x.pos.as_vec3(),
            scale,
        })
        .collect()
}

/// The environment with the viewer's controller and its readouts.
pub struct Simulation {
    env: Env,
    anatomy: Anatomy,
    conditions: Conditions,
    conditions_version: u64,
    policy: Option<Controller>,
    drive: Drive,
    actuation: Actuation,
    rig: Rig,
    data: Data,
    ghost_data: Data,
    scales: Vec<f32>,
    /// Insole slabs in their bodies' link frames.
    soles: Vec<(usize, skeleton::model::BoxShape)>,
    mass: f64,
    height: f64,
    /// Simulated time of this run (not reset by falls), s.
    time: f64,
    /// Playback phase, cycles since the run started.
    playback_phase: f64,
    last_rewards: Rewards,
    message: String,
    falls: usize,
    /// The run so far (the latest [`MAX_FRAMES`] control steps) in `gait_analysis`'s form.
    recording: Trajectory,
    /// A captured reference cycle in place of the generated one.
    reference: Option<ReferenceCycle>,
    /// Coordinate with the policy's muscle networks where its manifest lists them (else the exact QP).
    prefer_network: bool,
    /// The running environment coordinates with muscle networks.
    network_coordinator: bool,
}

/// Most control steps kept in the recording (the latest ones): 10 minutes at 30 Hz.
pub const MAX_FRAMES: usize = 18_000;

/// The environment settings of the viewer: the library defaults in the given
/// actuation mode, without a horizon (the run goes on until the user resets),
/// starting from the reference pose and velocity as training does; with a
/// captured `reference` cycle (`motion::capture`) instead of the generated one.
pub fn env_config(actuation: Actuation, reference: Option<&ReferenceCycle>) -> EnvConfig {
    let cfg = EnvConfig {
        actuation,
        horizon: f64::INFINITY,
        pose_optimization: None,
        ..EnvConfig::default()
    };
    match reference {
        Some(cycle) => cfg.with_captured_reference(cycle.clone()),
        None => cfg,
    }
}

/// The environment of `anatomy` in `actuation` mode, coordinated in muscle
/// mode by `muscle_networks` where given (the network coordinator), else by the exact QP.
fn build_env(
    anatomy: &Anatomy,
    actuation: Actuation,
    reference: Option<&ReferenceCycle>,
    muscle_networks: Option<MuscleNetworks>,
) -> Result<Env, ViewerError> {
    let mut cfg = env_config(actuation, reference);
    if muscle_networks.is_some() {
        cfg.coordinator = Coordinator::Network;
    }
    let mut env = Env::with_anatomy(anatomy.clone(), cfg, Domain::body_and_gait())?;
    if let Some(nets) = muscle_networks {
        env.set_muscle_networks(nets)?;
    }
    Ok(env)
}

impl Simulation {
    /// A simulation of `anatomy` with `conditions`, started at phase 0 in
    /// kinematic playback (no policy is loaded yet; [`Simulation::load_policy`]
    /// switches to physics).
    pub fn new(
        anatomy: Anatomy,
        conditions: Conditions,
        actuation: Actuation,
    ) -> Result<Simulation, ViewerError> {
        let env = build_env(&anatomy, actuation, None, None)?;
        let rig = Rig::new(&anatomy.skeleton)?;
        let data = Data::new(&anatomy.skeleton);
        let ghost_data = Data::new(&anatomy.skeleton);
        let mut sim = Simulation {
            env,
            anatomy,
            conditions,
            conditions_version: 0,
            policy: None,
            drive: Drive::Playback,
            actuation,
            rig,
            data,
            ghost_data,
            scales: vec![],
            soles: vec![],
            mass: 0.0,
            height: 0.0,
            time: 0.0,
            playback_phase: 0.0,
            last_rewards: Rewards::default(),
            message: String::new(),
            falls: 0,
            recording: Trajectory::default(),
            reference: None,
            prefer_network: true,
            network_coordinator: false,
        };
        sim.restart()?;
        sim.recording = sim.new_recording();
        Ok(sim)
    }

    /// Starts the episode again with the current conditions (time back to 0).
    pub fn reset(&mut self) -> Result<(), ViewerError> {
        self.time = 0.0;
        self.playback_phase = 0.0;
        self.falls = 0;
        self.message.clear();
        self.restart()?;
        self.recording = self.new_recording();
        Ok(())
    }

    /// A new episode at phase 0 with the current conditions, the run's time kept.
    fn restart(&mut self) -> Result<(), ViewerError> {
        self.env.reset(self.conditions.clone(), 0.0)?;
        self.last_rewards = Rewards::default();
        self.model_changed()
    }

    /// Refreshes what depends on the model's proportions and footwear.
    fn model_changed(&mut self) -> Result<(), ViewerError> {
        let model = self.env.model();
        self.soles = anatomy::footwear::insole_slabs(model, &self.conditions.footwear)?;
        self.data = Data::new(model);
        self.ghost_data = Data::new(model);
        self.mass = model.total_mass();
        self.height = anatomy::model::body_extent(model);
        let mut scales = vec![1.0f32; model.nbodies()];
        for (p, &r) in BODY_PARAMETERS.iter().zip(&self.conditions.body.values) {
            for b in p.bodies.iter().filter_map(|n| model.body_index(n)) {
                scales[b] = r as f32;
            }
        }
        self.scales = scales;
        Ok(())
    }

    /// The musculoskeletal model (unscaled, healthy).
    pub fn anatomy(&self) -> &Anatomy {
        &self.anatomy
    }

    /// The conditions in effect.
    pub fn conditions(&self) -> &Conditions {
        &self.conditions
    }

    /// Simulated time of this run, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The environment (for exports and tests).
    pub fn env(&self) -> &Env {
        &self.env
    }

    /// Applies `conditions` to the running simulation at once (body changes
    /// rescale and retarget in place); `version` is echoed in the snapshots.
    pub fn set_conditions(
        &mut self,
        conditions: Conditions,
        version: u64,
    ) -> Result<(), ViewerError> {
        let shape_changed = conditions.body != self.conditions.body
            || conditions.footwear != self.conditions.footwear;
        self.env.set_conditions(conditions.clone())?;
        self.conditions = conditions;
        self.conditions_version = version;
        if shape_changed {
            self.model_changed()?;
        }
        Ok(())
    }

    /// What drives the body now.
    pub fn drive(&self) -> Drive {
        self.drive
    }

    /// Switches between physics and reference playback.
    pub fn set_drive(&mut self, drive: Drive) -> Result<(), ViewerError> {
        if drive != self.drive {
            self.drive = drive;
            self.playback_phase = self.env.clock().reference_phase().rem_euclid(1.0);
            if drive == Drive::Simulate {
                self.restart()?;
            }
            self.recording = self.new_recording();
        }
        Ok(())
    }

    /// Rebuilds the environment in another actuation mode (muscles, or
    /// capacity-clipped joint torques) and restarts. Without a policy of the
    /// user's (none, or the other mode's shipped one) it takes the new mode's
    /// shipped policy where it exists (unload it for the zero-action controller).
    pub fn set_actuation(&mut self, actuation: Actuation) -> Result<(), ViewerError> {
        if actuation != self.actuation {
            let shipped = shipped_policy(actuation);
            let users_policy = self
                .policy
                .as_ref()
                .is_some_and(|c| shipped_policy(self.actuation).is_none_or(|s| c.manifest != s));
            self.actuation = actuation;
            if let (false, Some(shipped)) = (users_policy, &shipped) {
                return self.load_policy(shipped);
            }
            if !users_policy {
                self.policy = None;
            }
            self.rebuild_env()?;
            self.restart()?;
            self.recording = self.new_recording();
        }
        Ok(())
    }

    /// Uses the captured `cycle` (on the reference body, `motion::capture`) as
    /// the reference motion, or the generated cycle again with `None`; restarts.
    pub fn set_reference(&mut self, cycle: Option<ReferenceCycle>) -> Result<(), ViewerError> {
        self.reference = cycle;
        self.rebuild_env()?;
        self.restart()?;
        self.recording = self.new_recording();
        Ok(())
    }

    /// Loads the shipped policy of the current actuation mode, if there is one (returns whether it did).
    pub fn load_shipped_policy(&mut self) -> Result<bool, ViewerError> {
        let Some(shipped) = shipped_policy(self.actuation) else {
            return Ok(false);
        };
        self.load_policy(&shipped)?;
        Ok(true)
    }

    /// Loads a CSN manifest (ONNX policies) and restarts with it.
    pub fn load_policy(&mut self, path: &Path) -> Result<(), ViewerError> {
        self.rebuild_env_for(Some(path.to_path_buf()))?;
        self.drive = Drive::Simulate;
        self.restart()?;
        self.recording = self.new_recording();
        Ok(())
    }

    /// Drops the policy: the zero-action controller (exact QP in muscle mode) drives the body.
    pub fn unload_policy(&mut self) -> Result<(), ViewerError> {
        self.rebuild_env_for(None)?;
        self.restart()
    }

    /// Chooses the muscle coordinator: the policy's muscle networks where its
    /// manifest lists them (`true`, the default) or the exact QP; restarts.
    pub fn set_network_coordinator(&mut self, prefer: bool) -> Result<(), ViewerError> {
        self.prefer_network = prefer;
        self.rebuild_env()?;
        self.restart()
    }

    /// True when the muscles are coordinated by the policy's muscle networks (else the exact QP).
    pub fn network_coordinator(&self) -> bool {
        self.network_coordinator
    }

    /// The controller of `path` for the current mode and coordinator choice.
    fn load_controller(&self, path: &Path) -> Result<Controller, ViewerError> {
        let coordination = match (self.actuation, self.prefer_network) {
            (Actuation::Muscles, true) => Coordination::NetworkWhereListed,
            _ => Coordination::ExactQp,
        };
        Ok(Controller::load(
            path,
            &self.anatomy.skeleton,
            Some(&self.anatomy.muscles),
            coordination,
            1,
        )?)
    }

    /// The environment for the current mode, reference and coordinator, with the policy in use.
    fn rebuild_env(&mut self) -> Result<(), ViewerError> {
        let manifest = self.policy.as_ref().map(|c| c.manifest.clone());
        self.rebuild_env_for(manifest)
    }

    /// The environment for the current mode, reference and coordinator, driven
    /// by the policy of `manifest` (loaded for them: an environment owns its
    /// muscle networks) or by none.
    fn rebuild_env_for(&mut self, manifest: Option<PathBuf>) -> Result<(), ViewerError> {
        self.policy = manifest.map(|p| self.load_controller(&p)).transpose()?;
        let nets = self.policy.as_mut().and_then(|c| c.muscle_networks.take());
        self.network_coordinator = nets.is_some();
        self.env = build_env(&self.anatomy, self.actuation, self.reference.as_ref(), nets)?;
        Ok(())
    }

    /// What drives the body, in words.
    pub fn controller(&self) -> String {
        match (self.drive, &self.policy) {
            (Drive::Playback, None) => {
                "no policy loaded: kinematic playback of the reference gait (no physics, zero activations; \"simulate\" runs the zero-action controller)"
                    .to_string()
            }
            (Drive::Playback, Some(_)) => "kinematic playback of the reference gait (no physics)".to_string(),
            (Drive::Simulate, Some(c)) if shipped_policy(self.actuation).is_some_and(|s| c.manifest == s) => {
                let path = c.manifest.display();
                match self.actuation {
                    Actuation::Muscles if self.network_coordinator => format!("the shipped GaitNet policy, muscle regression network ({path})"),
                    Actuation::Muscles => format!("the shipped GaitNet policy, exact coordination QP ({path})"),
                    Actuation::Torques => format!("the shipped torque-mode CSN policy ({path})"),
                }
            },
            (Drive::Simulate, Some(c)) if self.network_coordinator => format!("CSN policy {}, its muscle regression networks", c.manifest.display()),
            (Drive::Simulate, Some(c)) => format!("CSN policy {}", c.manifest.display()),
            (Drive::Simulate, None) => {
                "no policy loaded: zero-action controller (reference tracked by stable PD; falls within about a second, then restarts)".to_string()
            }
        }
    }

    /// Control-step duration, s.
    pub fn dt(&self) -> f64 {
        1.0 / env_config(self.actuation, None).control_hz
    }

    /// Advances one control step. A fall or instability restarts the episode
    /// with the same conditions and says so in the message.
    pub fn advance(&mut self) -> Result<(), ViewerError> {
        let dt = self.dt();
        self.time += dt;
        let result = match self.drive {
            Drive::Playback => self.playback(dt),
            Drive::Simulate => {
                let outcome: StepOutcome = match &mut self.policy {
                    Some(c) => self
                        .env
                        .step_csn(&mut c.cascade.csn, &c.cascade.domains)
                        .map(|(o, _)| o),
                    None => self.env.step(&vec![0.0; self.env.action_dim()]),
                }?;
                let r = outcome.reward;
                self.last_rewards = Rewards {
                    head: r.head,
                    stride: r.stride,
                    velocity: r.velocity,
                    energy: r.energy,
                    total: r.total,
                };
                if let Some(t) = outcome.terminated {
                    self.falls += 1;
                    self.message = format!(
                        "t = {:.2} s: episode ended ({t}); restarted (ended {} times)",
                        self.time, self.falls
                    );
                    self.restart()?;
                }
                Ok(())
            }
        };
        result?;
        self.record();
        Ok(())
    }

    /// An empty recording for the current drive: contact tracks of the
    /// environment's contact bodies when simulating, of the two feet (tali)
    /// in playback; activations and forces of the muscle units when the run has muscles.
    fn new_recording(&self) -> Trajectory {
        let model = self.env.model();
        let contacts: Vec<String> = match self.drive {
            Drive::Simulate => self
                .env
                .contacts()
                .iter()
                .map(|c| model.bodies[c.body].name.clone())
                .collect(),
            Drive::Playback => Side::BOTH
                .map(|s| model.bodies[self.rig.clinical.foot(s)].name.clone())
                .to_vec(),
        };
        let muscles = self.env.muscles().is_some();
        Trajectory::new(
            &contacts,
            muscles.then(|| self.env.muscle_names()),
            muscles,
            false,
        )
    }

    /// Appends the current state to the recording (dropping the oldest second beyond [`MAX_FRAMES`]).
    fn record(&mut self) {
        let per_second = self.dt().recip().round() as usize;
        let r = &mut self.recording;
        if r.len() >= MAX_FRAMES {
            r.drop_oldest(per_second.max(1));
        }
        let clock = self.env.clock();
        let (q, _) = self.env.state_qv();
        r.push_frame(self.time, clock.phi, clock.cycle, q);
        match self.drive {
            Drive::Simulate => {
                r.push_contacts(self.env.frame_contacts().iter().map(|c| (c.force, c.cop)))
            }
            Drive::Playback => {
                let model = self.env.model();
                skeleton::forward_kinematics_positions(model, &mut self.data, q);
                let force = self.playback_contact_force();
                let height = PlaybackOptions::default().contact_height;
                let contacts = Side::BOTH.map(|side| {
                    let low = low_corners(&self.data, &self.rig.foot_points[side.index()], height);
                    let cop = if low.is_empty() {
                        DVec3::ZERO
                    } else {
                        low.iter().sum::<DVec3>() / low.len() as f64
                    };
                    (
                        DVec3::new(0.0, force[side.index()], 0.0),
                        DVec3::new(cop.x, 0.0, cop.z),
                    )
                });
                self.recording.push_contacts(contacts);
            }
        }
        if let Some(md) = self.env.muscle_data() {
            self.recording
                .push_muscles(self.env.activations(), md.forces());
        }
    }

    /// Frames recorded so far.
    pub fn recorded_frames(&self) -> usize {
        self.recording.len()
    }

    /// Writes the run so far into `dir` (created) through `gait_analysis`:
    /// the motion exports (BVH, animated glTF, OpenSim files, angles CSV) and,
    /// when the run has complete gait cycles, the full report folder
    /// (`report.json`, CSVs, figures, `index.html`) against `norms`.
    pub fn export(&self, dir: &Path, norms: &Norms) -> Result<(), ViewerError> {
        if self.recording.len() < 2 {
            return Err(ViewerError::NothingRecorded);
        }
        let model = self.env.model();
        std::fs::create_dir_all(dir).map_err(|source| ViewerError::CreateDir {
            path: dir.to_path_buf(),
            source,
        })?;
        match analyse(model, &self.recording, norms, "viewer run") {
            Ok(analysis) => Ok(write_report(&analysis, model, &self.recording, norms, dir)?),
            Err(source) => {
                gait_analysis::export::write_exports(model, &self.recording, dir)?;
                Err(ViewerError::NoReport {
                    dir: dir.to_path_buf(),
                    source,
                })
            }
        }
    }

    /// One control step of kinematic playback: the reference pose at the
    /// advanced phase, lowered so its lowest contact point touches the ground.
    fn playback(&mut self, dt: f64) -> Result<(), ViewerError> {
        let reference = self.env.reference().ok_or(ViewerError::NoReference)?;
        self.playback_phase += dt / reference.period();
        let model = self.env.model();
        let mut q = reference.pose_at(model, self.playback_phase);
        let v = reference.velocity_at(model, self.playback_phase);
        skeleton::forward_kinematics_positions(model, &mut self.data, &q);
        if let Some(lowest) = self.data.contact.lowest_height(&self.data.pose) {
            q[1] -= lowest;
        }
        let clock = PhaseClock {
            cycle: self.playback_phase.floor() as i64,
            t_hat: self.playback_phase.rem_euclid(1.0),
            phi: self.playback_phase.rem_euclid(1.0),
        };
        self.env.set_state(&q, &v, clock)?;
        self.last_rewards = Rewards::default();
        Ok(())
    }

    /// The current state as the UI draws it; `real_time_factor` and
    /// `compute_factor` are the caller's pacing measurements.
    pub fn snapshot(&mut self, real_time_factor: f64, compute_factor: f64) -> Snapshot {
        let model = self.env.model();
        let (q, _) = self.env.state_qv();
        skeleton::forward_kinematics_positions(model, &mut self.data, q);
        let clock = self.env.clock();
        let ghost = match self.env.reference() {
            Some(r) => {
                let mut g = r.pose_at(model, clock.reference_phase());
                g[0] = q[0];
                g[2] = q[2];
                skeleton::forward_kinematics_positions(model, &mut self.ghost_data, &g);
                poses(&self.ghost_data, &self.scales)
            }
            None => vec![],
        };
        let muscles = match (self.env.muscles(), self.env.muscle_data()) {
            (Some(m), Some(md)) => {
                let points = md.anchor_points();
                let fibres = md.fiber_states();
                let a = self.env.activations();
                m.units()
                    .iter()
                    .enumerate()
                    .map(|(i, u)| MusclePath {
                        points: points[u.anchors.clone()]
                            .iter()
                            .map(|p| p.as_vec3())
                            .collect(),
                        activation: a[i] as f32,
                        passive: (fibres[i].passive_force / md.params()[i].f_max).max(0.0) as f32,
                    })
                    .collect()
            }
            _ => vec![],
        };
        let mut grf = [0.0; 2];
        let contacts = self
            .env
            .frame_contacts()
            .iter()
            .filter(|c| c.points > 0)
            .map(|c| {
                if let Some(g) = grf.get_mut(self.rig.foot_of[c.body]) {
                    *g += c.force.y;
                }
                ContactForce {
                    cop: c.cop.as_vec3(),
                    force: c.force.as_vec3(),
                }
            })
            .collect();
        let vertical_force = match self.drive {
            Drive::Simulate => grf,
            Drive::Playback => self.playback_contact_force(),
        };
        let foothold = self.env.next_foothold().as_vec3();
        Snapshot {
            time: self.time,
            phase: clock.phi,
            cycle: clock.cycle,
            bodies: poses(&self.data, &self.scales),
            ghost,
            muscles,
            soles: self
                .soles
                .iter()
                .map(|(b, slab)| {
                    let x = &self.data.pose[*b];
                    Sole {
                        rot: (x.rot * slab.pose.rot).as_mat3(),
                        centre: x.point_to_parent(slab.pose.pos).as_vec3(),
                        size: slab.size.as_vec3(),
                    }
                })
                .collect(),
            contacts,
            com: skeleton::center_of_mass(model, &self.data).as_vec3(),
            foothold: Vec3::new(foothold.x, 0.0, foothold.z),
            angles: self.rig.clinical.angles(&self.data),
            vertical_force,
            torques: self.torques(),
            rewards: self.last_rewards,
            mass: self.mass,
            height: self.height,
            real_time_factor,
            compute_factor,
            conditions_version: self.conditions_version,
            controller: self.controller(),
            message: self.message.clone(),
        }
    }

    /// Vertical force per foot in playback (poses in `self.data`): the
    /// contact rule of `gait_analysis::playback` (a foot touches while a
    /// contact corner is within its contact height of the ground), the body
    /// weight shared equally by the feet in contact, N.
    fn playback_contact_force(&self) -> [f64; 2] {
        let height = PlaybackOptions::default().contact_height;
        let contact = self
            .rig
            .foot_points
            .each_ref()
            .map(|p| !low_corners(&self.data, p, height).is_empty());
        let n = contact.iter().filter(|&&c| c).count().max(1) as f64;
        let weight = -self.mass * self.env.model().gravity.y;
        contact.map(|c| if c { weight / n } else { 0.0 })
    }

    /// Sagittal (about +x) capacity and production at hip, knee and ankle.
    fn torques(&self) -> Vec<JointTorque> {
        const NAMES: [[&str; 3]; 2] = [
            ["hip L", "knee L", "ankle L"],
            ["hip R", "knee R", "ankle R"],
        ];
        let (Some(m), Some(md)) = (self.env.muscles(), self.env.muscle_data()) else {
            return vec![];
        };
        let Ok(c) = muscle_sim::Coordination::of(m, md) else {
            return vec![];
        };
        let model = self.env.model();
        let mut tau = vec![0.0; model.nv];
        if c.torque(self.env.activations(), &mut tau).is_err() {
            return vec![];
        }
        let root = model.bodies[0].joint.nv();
        let s = c.s_joint();
        let mut out = vec![];
        for (leg, names) in Side::BOTH
            .map(|s| self.rig.clinical.leg(s))
            .iter()
            .zip(NAMES)
        {
            for (&b, name) in leg.iter().zip(names) {
                // The sagittal DoF is the first of the joint (ball: local x; revolute: its ±x axis).
                let dof = model.bodies[b].idx_v;
                let sign = match model.bodies[b].joint {
                    skeleton::JointKind::Revolute { axis } => axis.x.signum(),
                    _ => 1.0,
                };
                let [lo, hi, p] = s[dof - root];
                let (lo, hi) = if sign > 0.0 {
                    (lo + p, hi + p)
                } else {
                    (-(hi + p), -(lo + p))
                };
                out.push(JointTorque {
                    name,
                    min: lo,
                    max: hi,
                    actual: sign * tau[dof],
                });
            }
        }
        out
    }
}
