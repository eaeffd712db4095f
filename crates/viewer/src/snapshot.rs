//! What the simulation thread publishes after every control step: world
//! geometry for the renderer and the readouts for the panels and plots. All
//! positions are world coordinates in metres (y up, walking along +z).

use glam::{Mat3, Vec3};

/// World placement of one body's link frame, and the uniform scale of its
/// segment (the body parameter that scales it, 1 when unscaled).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyPose {
    /// Orientation of the link frame in the world.
    pub rot: Mat3,
    /// Position of the link origin (the joint centre), m.
    pub pos: Vec3,
    /// Segment scale of the body parameters (meshes are authored at 1).
    pub scale: f32,
}

/// An insole slab as drawn (`anatomy::footwear::insole_slabs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sole {
    /// Orientation of the slab's axes in the world.
    pub rot: Mat3,
    /// World centre, m.
    pub centre: Vec3,
    /// Full extents along its axes, m.
    pub size: Vec3,
}

/// One musculotendon unit as drawn: its path and what colours it.
#[derive(Clone, Debug, PartialEq)]
pub struct MusclePath {
    /// World path points, origin to insertion, m.
    pub points: Vec<Vec3>,
    /// Activation in [0, 1].
    pub activation: f32,
    /// Passive tendon force over the unit's f_max (≥ 0).
    pub passive: f32,
}

/// The ground force on one contact body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    /// Centre of pressure, m.
    pub cop: Vec3,
    /// Total ground force, N.
    pub force: Vec3,
}

/// One sagittal joint's muscle torque capacity and the torque the muscles produce, N·m (about the left axis +x).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointTorque {
    /// Joint label (e.g. "hip L").
    pub name: &'static str,
    /// Least torque at full activation of the negative-moment muscles plus passive (F^c_min + F^p).
    pub min: f64,
    /// Greatest torque (F^c_max + F^p).
    pub max: f64,
    /// Torque of the current activations, J^c a + F^p: the demand the coordination met.
    pub actual: f64,
}

/// Per-term reward of the last control step (paper Eq. 6–9).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rewards {
    /// Head stability term.
    pub head: f64,
    /// Foot placement term.
    pub stride: f64,
    /// Speed term.
    pub velocity: f64,
    /// Energy term.
    pub energy: f64,
    /// Product of the terms.
    pub total: f64,
}

/// The state of the simulation after one control step.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Simulated time since the app started this run, s.
    pub time: f64,
    /// Gait phase φ ∈ [0, 1) (0 = left initial contact).
    pub phase: f64,
    /// Completed gait cycles.
    pub cycle: i64,
    /// Bodies in model order.
    pub bodies: Vec<BodyPose>,
    /// Reference pose at the current phase, placed at the body's root (the ghost).
    pub ghost: Vec<BodyPose>,
    /// Muscle units in model order.
    pub muscles: Vec<MusclePath>,
    /// Insoles under the feet (none barefoot).
    pub soles: Vec<Sole>,
    /// Ground forces of the contact bodies in touch (means over the control step).
    pub contacts: Vec<ContactForce>,
    /// Whole-body centre of mass, m.
    pub com: Vec3,
    /// Target of the next foot placement, m.
    pub foothold: Vec3,
    /// Left and right clinical joint angles, degrees (`gait_analysis::angles`, indexed by `Variable::index`).
    pub angles: [gait_analysis::angles::Angles; 2],
    /// Vertical ground force under the left and right foot, N, the gait
    /// events are detected on: simulated contact forces (means over the control step), or in reference
    /// playback the body weight shared by the feet in contact.
    pub vertical_force: [f64; 2],
    /// Sagittal torque capacity and production of hip, knee and ankle, left then right.
    pub torques: Vec<JointTorque>,
    /// Reward terms of the last step (zero in playback).
    pub rewards: Rewards,
    /// Body mass, kg.
    pub mass: f64,
    /// Standing height at the neutral pose, m.
    pub height: f64,
    /// Simulated seconds per wall-clock second over the last second.
    pub real_time_factor: f64,
    /// Simulated seconds per second of simulation compute (capacity at 100 % of one core).
    pub compute_factor: f64,
    /// Version of the conditions this state was simulated with (see `Command::SetConditions`).
    pub conditions_version: u64,
    /// What drives the body (e.g. "zero-action controller: no policy loaded").
    pub controller: String,
    /// Last notable event (fall and reset, errors), empty if none.
    pub message: String,
}
