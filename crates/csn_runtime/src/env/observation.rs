//! The state a policy sees (paper Eq. 3, layout [`crate::state`]): the
//! body's own for φ < 0.5; with mirroring on, for φ ≥ 0.5 the state of its
//! mirror image half a cycle earlier (kinematics reflected, joint
//! capacities, conditions, body ratios and the foothold reflected with their
//! twins), so one network serves both halves of the cycle.

use crate::conditions::{Conditions, Domain};
use crate::mirroring::Mirror;
use crate::state::{StateLayout, StateWriter};
use glam::DVec3;
use skeleton::{Data, Model, center_of_mass, center_of_mass_velocity, forward_kinematics};

/// What a state is made of, besides the network's domain and layout.
pub(super) struct Scene<'a> {
    /// The skeleton model.
    pub model: &'a Model,
    /// Its data, kinematics current.
    pub data: &'a Data,
    /// Configuration and velocity.
    pub qv: (&'a [f64], &'a [f64]),
    /// Joint capacity s_joint per actuated DoF.
    pub capacity: &'a [[f64; 3]],
    /// The conditions in effect.
    pub conditions: &'a Conditions,
    /// Phase φ and normalised local time t̂ of the phase clock.
    pub phase: (f64, f64),
    /// Desired foothold of the next step (world), m.
    pub foothold: DVec3,
    /// Desired stride (m), cadence (steps/s) and speed (m/s).
    pub gait: [f64; 3],
}

/// The non-kinematic parts of a state, possibly mirrored.
struct View<'a> {
    capacity: &'a [[f64; 3]],
    phi: f64,
    t_hat: f64,
    foothold: DVec3,
    weakness: &'a [f64],
    contracture: &'a [f64],
    body: [f64; 10],
}

/// Body ratios of the mirrored body: left and right parameters swapped.
fn mirrored_body(b: &anatomy::BodyParameters) -> [f64; 10] {
    let names = anatomy::scaling::BODY_PARAMETERS.map(|p| p.name);
    names.map(|n| {
        let twin = n
            .strip_suffix("_l")
            .map(|s| format!("{s}_r"))
            .or_else(|| n.strip_suffix("_r").map(|s| format!("{s}_l")))
            .unwrap_or_else(|| n.to_string());
        b.values[names.iter().position(|x| *x == twin).unwrap_or(0)]
    })
}

/// Assembles the state from the kinematics in `data` and the non-kinematic parts in `view`.
fn state_vector(
    model: &Model,
    data: &Data,
    view: &View,
    gait: [f64; 3],
    layout: &StateLayout,
) -> Vec<f64> {
    let com = center_of_mass(model, data);
    let com_vel = center_of_mass_velocity(model, data);
    let body_vel = |b: usize| skeleton::body_center_of_mass_velocity(model, data, b);
    let mut w = StateWriter::new(layout);
    w.block("com_velocity", com_vel.to_array());
    w.block("com_height", [com.y]);
    let coms: Vec<DVec3> = (0..model.nbodies())
        .map(|b| skeleton::body_center_of_mass(model, data, b))
        .collect();
    w.block(
        "body_positions",
        coms.iter().flat_map(|c| (*c - com).to_array()),
    );
    w.block(
        "body_orientations",
        data.pose.iter().flat_map(|x| {
            x.rot
                .x_axis
                .to_array()
                .into_iter()
                .chain(x.rot.y_axis.to_array())
        }),
    );
    w.block(
        "body_velocities",
        (0..model.nbodies()).flat_map(|b| (body_vel(b) - com_vel).to_array()),
    );
    w.block(
        "body_angular_velocities",
        data.pose
            .iter()
            .zip(&data.vel)
            .flat_map(|(x, v)| (x.rot * v.w).to_array()),
    );
    w.block("joint_capacity", view.capacity.iter().flat_map(|s| *s));
    let h = view.foothold - com;
    let [stride, cadence, speed] = gait;
    w.block(
        "gait",
        [view.phi, view.t_hat, stride, cadence, speed, h.x, h.y, h.z],
    );
    w.block("body", view.body.iter().copied());
    w.block(
        "conditions",
        view.weakness.iter().chain(view.contracture).copied(),
    );
    w.finish()
}

/// The observation stage: the mirror and the data of the mirrored body.
pub(super) struct Observer {
    mirror: Option<Mirror>,
    mirror_data: Data,
    /// The last state observed was the mirrored one.
    mirrored: bool,
}

impl Observer {
    /// An observer of `model`, mirroring with `mirror` when given.
    pub fn new(model: &Model, mirror: Option<Mirror>) -> Observer {
        Observer {
            mirror,
            mirror_data: Data::new(model),
            mirrored: false,
        }
    }

    /// Follows a rebuilt model (body proportions changed).
    pub fn set_model(&mut self, model: &Model) {
        self.mirror_data = Data::new(model);
    }

    /// The mirror when the last state observed was the mirrored one: the policy's action is reflected back by it.
    pub fn acting_mirror(&self) -> Option<&Mirror> {
        self.mirror.as_ref().filter(|_| self.mirrored)
    }

    /// The state a network with `domain` and `layout` sees in `scene`.
    pub fn observe(&mut self, scene: &Scene, domain: &Domain, layout: &StateLayout) -> Vec<f64> {
        let (phi, t_hat) = scene.phase;
        self.mirrored = self.mirror.is_some() && phi >= 0.5;
        let c = scene.conditions;
        let foothold = scene.foothold;
        match (&self.mirror, self.mirrored) {
            (Some(m), true) => {
                let q = scene
                    .model
                    .mirror(scene.qv.0, skeleton::JointVector::Configuration)
                    .expect("mirror checked at construction");
                let v = scene
                    .model
                    .mirror(scene.qv.1, skeleton::JointVector::Tangent)
                    .expect("mirror checked at construction");
                forward_kinematics(scene.model, &mut self.mirror_data, &q, &v);
                let w_all = m.units(&c.weakness);
                let c_all = m.units(&c.contracture);
                let weakness: Vec<f64> = domain.muscles.iter().map(|&u| w_all[u]).collect();
                let contracture: Vec<f64> = domain.muscles.iter().map(|&u| c_all[u]).collect();
                let f = DVec3::new(-foothold.x, foothold.y, foothold.z);
                let view = View {
                    capacity: &m.capacity(scene.capacity),
                    phi: phi - 0.5,
                    t_hat: (t_hat + 0.5).rem_euclid(1.0),
                    foothold: f,
                    weakness: &weakness,
                    contracture: &contracture,
                    body: mirrored_body(&c.body),
                };
                state_vector(scene.model, &self.mirror_data, &view, scene.gait, layout)
            }
            _ => {
                let weakness: Vec<f64> = domain.muscles.iter().map(|&m| c.weakness[m]).collect();
                let contracture: Vec<f64> =
                    domain.muscles.iter().map(|&m| c.contracture[m]).collect();
                let view = View {
                    capacity: scene.capacity,
                    phi,
                    t_hat,
                    foothold,
                    weakness: &weakness,
                    contracture: &contracture,
                    body: c.body.values,
                };
                state_vector(scene.model, scene.data, &view, scene.gait, layout)
            }
        }
    }
}
