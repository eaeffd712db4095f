//! `viewer --headless`: simulates a number of seconds without a window and
//! writes the 3D view of the final state as PNG, rendered offscreen.

use crate::camera::Camera;
use crate::error::ViewerError;
use crate::offscreen::Offscreen;
use crate::scene::{Scene, ViewOptions};
use crate::simulation::Simulation;
use crate::snapshot::Snapshot;

/// Runs `sim` for `seconds` (whole control steps, as fast as it computes)
/// and returns the final snapshot.
pub fn simulate(sim: &mut Simulation, seconds: f64) -> Result<Snapshot, ViewerError> {
    if !(seconds.is_finite() && seconds >= 0.0) {
        return Err(ViewerError::Seconds(seconds));
    }
    let steps = (seconds / sim.dt()).round() as usize;
    let t = std::time::Instant::now();
    for _ in 0..steps {
        sim.advance()?;
    }
    let compute = t.elapsed().as_secs_f64();
    let factor = if compute > 0.0 {
        sim.time() / compute
    } else {
        0.0
    };
    Ok(sim.snapshot(factor, factor))
}

/// Renders `snapshot` at `width` × `height` from the default camera following the body.
pub fn render(
    renderer: &mut Offscreen,
    snapshot: &Snapshot,
    options: &ViewOptions,
    width: u32,
    height: u32,
) -> Result<image::RgbaImage, ViewerError> {
    let mut camera = Camera::default();
    camera.track(snapshot.com);
    let scene = Scene::build(snapshot, options, camera.target);
    renderer.render(&scene, &camera, width, height)
}
