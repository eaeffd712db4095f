//! # anatomy — the project's full-body musculoskeletal model at run time
//!
//! What the environment, the viewer and the trainer need of a model; the
//! generator of the shipped model, its fitness check and the MASS-XML
//! importer are `anatomy_builder`'s.
//!
//! - [`format`]: the model file (versioned JSON: skeleton bodies and
//!   musculotendon units with link-frame waypoints, parameters in SI units,
//!   sources and function annotations).
//! - [`model`]: loading a file into a skeleton and a muscle model
//!   ([`Anatomy`]), with errors that name the file, entry and field.
//! - [`functions`]: the vocabulary of function annotations and their signs.
//! - [`analysis`]: moment arms, maximal isometric and passive joint torques,
//!   segment masses: what the validation tests and `gaitnet model` report.
//! - [`scaling`]: body parameters C_body and the scaling of a model by them.
//! - [`footwear`]: insoles under the feet (leg-length compensation).
//! - [`retarget`]: musculature retargeting of a scaled model ([`Retargeter`]).
//! - [`conditions`]: the condition vector (C_anatomy, C_gait): names, ranges, defaults.
//! - [`osim`]: the model as an OpenSim 4.x model file (`.osim`).
//!
//! Conventions are the skeleton crate's (SI units, y up, z forward, x to the
//! subject's left).

pub mod analysis;
pub mod conditions;
pub mod error;
pub mod footwear;
pub mod format;
pub mod functions;
pub mod model;
pub mod osim;
pub mod retarget;
pub mod scaling;

pub use conditions::{ConditionEntry, Range, anatomy_conditions, gait_conditions};
pub use error::AnatomyError;
pub use footwear::Footwear;
pub use format::{GroundContactEntry, ModelFile, MuscleEntry, Side};
pub use functions::Function;
pub use model::{Anatomy, SHIPPED_MODEL_JSON, UnitInfo, shipped_model_path};
pub use retarget::Retargeter;
pub use scaling::{BODY_PARAMETERS, BodyParameter, BodyParameters};
