//! # anatomy_builder — making and checking musculoskeletal models
//!
//! Apart from the model's run time (`anatomy`), which the simulation links:
//!
//! - [`generator`]: the shipped model, generated from readable landmark
//!   tables (one module per region) on the built-in skeleton
//!   (`cargo run --release -p anatomy_builder --example write_model` writes `assets/model.json`).
//! - [`convert`]: the MASS-XML importer (skeleton + muscles) to the file format.
//! - [`gait_cycle`]: the normative gait cycle (`assets/gait_norms.json`) as skeleton poses.
//! - [`physiology`]: the fitness-to-walk figures of a model (peak torques against
//!   Anderson et al. 2007, fibre lengths over the gait cycle, passive torques).
//!
//! Conventions are the skeleton crate's (SI units, y up, z forward, x to the
//! subject's left).

pub mod convert;
pub mod error;
pub mod gait_cycle;
pub mod generator;
pub mod moment_arm_reference;
pub mod physiology;

pub use error::BuilderError;
