//! Integration tests of muscle_sim on the built-in humanoid with hand-placed
//! test muscles and, when the reference data is present, on the GaitNet model.
//! Parts that need /work/shared/anchors/gaitnet print why they are skipped.

// Index loops over DoFs and units read more plainly than iterator chains here.
#![allow(clippy::needless_range_loop)]

mod common;
mod conditions;
mod energy;
mod forces;
mod jacobian;
mod mass_xml;
mod solver;
