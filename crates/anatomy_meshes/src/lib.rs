//! # anatomy_meshes — bone meshes for display
//!
//! What a model looks like, apart from how it moves: the simulation (the
//! environment, the trainer) never links it.
//!
//! - [`meshes`]: procedural bone meshes, one per body in its link frame, from
//!   the model's geometry.
//! - [`glb`]: their glTF binary, still (the shipped `assets/bones.glb`) or
//!   with node animation (a simulated motion).
//!
//! Conventions are the skeleton crate's (SI units, y up, z forward, x to the
//! subject's left). Errors are `anatomy::AnatomyError`, naming the file,
//! the body and the field.

pub mod glb;
pub mod meshes;

pub use glb::{SHIPPED_MESHES_GLB, shipped_meshes_path, to_glb, write_glb};
pub use meshes::{BoneMesh, bone_meshes};
