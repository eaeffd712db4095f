//! Motion, not dynamics: the reference gait cycles a policy acts around
//! (paper Eq. 5) and motion files.
//!
//! - [`reference_gait`]: the procedural, left/right-symmetric walking cycle
//!   of the shipped humanoid, built so that its implied ground force has the
//!   human shape, scaled by the stride and cadence conditions.
//! - [`bvh`]: BVH (Biovision Hierarchy) clips: reader, writer, and the
//!   mapping between a clip and a sequence of `skeleton` configurations.
//! - [`capture`]: a motion-capture walk (BVH, or an OpenSim
//!   inverse-kinematics `.mot`) as a reference cycle: joint mapping by
//!   name, scale by leg length, one cycle cut between two left strikes, made
//!   periodic (and symmetric on request) and checked.
//! - [`storage`]: OpenSim storage files (`.mot`, `.sto`): reader and writer.
//! - [`opensim`]: the coordinates of the common OpenSim models as model
//!   configurations (the name table is in [`capture`]'s docs).
//!
//! Frames and units are `skeleton`'s (SI, right-handed, y up, walking along
//! +z; see its crate docs); BVH files are read and written in their own
//! units (centimetres, degrees) with the conversion stated by the mapping.

pub mod bvh;
pub mod capture;
pub mod opensim;
pub mod reference_gait;
pub mod storage;
