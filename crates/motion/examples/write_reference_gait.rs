//! Writes `assets/reference_gait.bvh`: the reference gait cycle of the
//! built-in humanoid with default parameters, lengths in cm, angles in degrees.
//!
//! `cargo run -p motion --release --example write_reference_gait [-- OUTPUT.bvh]`

use motion::reference_gait::{GaitParams, reference_cycle};
use skeleton::builtin::humanoid;
use std::path::PathBuf;

/// Decimals of the written numbers (1e-6 cm and 1e-6°).
const DECIMALS: usize = 6;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/reference_gait.bvh")
        });
    let model = humanoid();
    let cycle = reference_cycle(&model, &GaitParams::default())?;
    cycle.to_bvh(&model)?.save(&out, DECIMALS)?;
    println!(
        "wrote {} ({} frames of {:.6} s, stride {:.3} m, speed {:.3} m/s)",
        out.display(),
        cycle.frames.len(),
        cycle.frame_time,
        cycle.stride,
        cycle.speed()
    );
    Ok(())
}
