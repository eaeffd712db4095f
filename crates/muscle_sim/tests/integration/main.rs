//! Integration tests of muscle_sim on the built-in humanoid with hand-placed
//! test muscles and on the GaitNet model. The GaitNet tests need the shared
//! reference folder beside the checkout (`../shared/anchors/gaitnet`): they are
//! `#[ignore]`d, so a clone without it lists them as ignored, and
//! `scripts/test.sh` runs them when the folder is present.

// Index loops over DoFs and units read more plainly than iterator chains here.
#![allow(clippy::needless_range_loop)]

mod common;
mod conditions;
mod damping;
mod energy;
mod forces;
mod jacobian;
mod mass_xml;
mod solver;
mod unchanged;
mod wrap;
