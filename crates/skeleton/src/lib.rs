//! # skeleton — articulated rigid-body dynamics for musculoskeletal simulation
//!
//! A hand-written Featherstone toolkit in `f64`: forward kinematics, the
//! articulated-body algorithm ([`aba`]), recursive Newton–Euler ([`rnea`]),
//! the composite-rigid-body algorithm ([`crba`]) with a sparse tree
//! factorisation, Jacobians, momentum and energy, stable PD control
//! ([`stable_pd`]), penalty ground contact, joint-limit penalties, mirroring,
//! and a semi-implicit Euler [`step`]. The split of an immutable [`Model`]
//! from a mutable [`Data`] workspace follows Pinocchio.
//!
//! ## Conventions (stated once, used everywhere)
//! - SI units: m, kg, s, rad, N, N·m.
//! - World frame: right-handed, **y up**, walking along **+z**, so **x points
//!   to the subject's left**; right-side bodies sit at negative x. Gravity is
//!   `model.gravity`, by default (0, −9.81, 0).
//! - Each body has a **link frame**: its joint frame moved by the joint. Mass
//!   properties, contact boxes and external forces of a body are in its link frame.
//! - Spatial vectors are `[angular; linear]` ([`Motion`]: ω and the velocity
//!   of the point at the frame origin; [`Force`]: moment about the origin and force).
//! - Configuration `q` (length nq): free root = world position (3) +
//!   quaternion `(x, y, z, w)` (4); ball = quaternion (4); revolute = angle (1).
//! - Velocity `v` (length nv): free root = **linear velocity of the root
//!   origin in the root's link frame** (3) followed by its angular velocity in
//!   the same frame (3); ball = angular velocity of the child relative to the
//!   parent in the child frame (3); revolute = angle rate (1). Joint forces
//!   `tau` and accelerations use the same layout (the root's entries are a
//!   body-frame force, then moment). These match Pinocchio's conventions.
//! - Ball-joint limits bound the components of the joint rotation's rotation
//!   vector (exponential map), as in the MASS/GaitNet files.

pub mod aba;
pub mod builtin;
pub mod configuration;
pub mod contact;
pub mod crba;
pub mod data;
pub mod kinematics;
pub mod mass_xml;
pub mod mirror;
pub mod model;
pub mod model_file;
pub mod passive;
pub mod pd;
pub mod rnea;
pub mod spatial;
pub mod step;

pub use aba::{aba, aba_with_armature};
pub use configuration::{
    SplitMix64, difference, integrate, integrate_in_place, random_configuration, random_vector,
};
pub use contact::{BodyContact, ContactParams, Ground};
pub use crba::{crba, factorize_mass_matrix, solve_mass_matrix};
pub use data::Data;
pub use kinematics::{
    angular_momentum_about_com, body_center_of_mass, body_center_of_mass_velocity, body_jacobian,
    center_of_mass, center_of_mass_acceleration, center_of_mass_velocity, forward_kinematics,
    forward_kinematics_acceleration, forward_kinematics_positions, kinetic_energy, momentum,
    point_jacobian, potential_energy,
};
pub use mirror::{JointVector, MirrorError, Side};
pub use model::{Body, BodySpec, ConfigurationError, JointKind, Model, ModelError};
pub use model_file::{ModelFile, load_model};
pub use passive::LimitParams;
pub use pd::{
    stable_pd, stable_pd_prepared, stable_pd_prepared_tracking, stable_pd_prepared_tracking_into,
};
pub use rnea::rnea;
pub use spatial::{Force, Motion, RigidInertia, SpatialMatrix, Transform};
pub use step::{ActuatorLoad, SimError, StepConfig, check_state, finish_step, prepare_step, step};
