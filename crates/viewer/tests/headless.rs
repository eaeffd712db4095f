//! The headless renderer: the 3D view of the standing model is a real
//! picture (the body where the camera looks, the sky above, the ground
//! below) and the muscles' colour follows their activation. Skips, saying
//! why, when the machine has no wgpu adapter (install lavapipe:
//! `apt-get install mesa-vulkan-drivers libvulkan1`).

use viewer::app::shipped_bone_meshes;
use viewer::offscreen::Offscreen;
use viewer::scene::{SKY, ViewOptions};
use viewer::simulation::Simulation;

const W: u32 = 320;
const H: u32 = 240;

fn is_sky(p: &image::Rgba<u8>) -> bool {
    (0..3).all(|k| (f32::from(p[k]) - 255.0 * SKY[k]).abs() <= 2.0)
}

#[test]
fn the_view_shows_the_body_and_muscle_colour_follows_activation() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let bones = shipped_bone_meshes(&a).unwrap();
    // scripts/setup.sh installs the software Vulkan driver (lavapipe) this needs on a machine without a GPU.
    let mut renderer = Offscreen::new(&bones, false)
        .unwrap_or_else(|e| panic!("no offscreen renderer (run scripts/setup.sh): {e}"));
    let mut sim = Simulation::new(
        a.clone(),
        csn_runtime::Conditions::healthy(a.units.len()),
        csn_runtime::Actuation::Muscles,
    )
    .unwrap();
    let snapshot = viewer::headless::simulate(&mut sim, 0.0).unwrap();
    let options = ViewOptions {
        contacts: false,
        markers: false,
        ..ViewOptions::default()
    };
    let img = viewer::headless::render(&mut renderer, &snapshot, &options, W, H).unwrap();
    assert_eq!(img.dimensions(), (W, H));
    // Sky fills the top rows, the ground the bottom rows.
    assert!((0..W).all(|x| is_sky(img.get_pixel(x, 0))));
    assert!((0..W).all(|x| !is_sky(img.get_pixel(x, H - 1))));
    // The body: the pixels that differ from the same view without bones and muscles.
    let empty = viewer::headless::render(
        &mut renderer,
        &snapshot,
        &ViewOptions {
            bones: false,
            muscles: false,
            ..options
        },
        W,
        H,
    )
    .unwrap();
    let bone: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .zip(empty.pixels())
        .filter(|((_, _, p), q)| p != q)
        .map(|((x, y, _), _)| (x, y))
        .collect();
    assert!(bone.len() > 800, "{} bone pixels", bone.len());
    let (x0, x1) = (
        bone.iter().map(|p| p.0).min().unwrap(),
        bone.iter().map(|p| p.0).max().unwrap(),
    );
    let (y0, y1) = (
        bone.iter().map(|p| p.1).min().unwrap(),
        bone.iter().map(|p| p.1).max().unwrap(),
    );
    assert!(x0 > W / 4 && x1 < 3 * W / 4, "body spans x {x0}..{x1}");
    assert!(
        y0 < H / 2 && y1 > H / 2 && y1 - y0 > H / 3,
        "body spans y {y0}..{y1}"
    );
    // Muscle colour: all activations 0 vs all 1; only muscle pixels change, and they turn red.
    let mut relaxed = snapshot.clone();
    relaxed.muscles.iter_mut().for_each(|m| m.activation = 0.0);
    let mut active = snapshot.clone();
    active.muscles.iter_mut().for_each(|m| m.activation = 1.0);
    let r0 = viewer::headless::render(&mut renderer, &relaxed, &options, W, H).unwrap();
    let r1 = viewer::headless::render(&mut renderer, &active, &options, W, H).unwrap();
    let changed: Vec<(&image::Rgba<u8>, &image::Rgba<u8>)> = r0
        .pixels()
        .zip(r1.pixels())
        .filter(|(p, q)| p != q)
        .collect();
    assert!(
        changed.len() > 300,
        "{} pixels changed with activation",
        changed.len()
    );
    let redness = |p: &image::Rgba<u8>| f64::from(p[0]) - f64::from(p[1]);
    let (m0, m1) = changed.iter().fold((0.0, 0.0), |(a, b), (p, q)| {
        (a + redness(p), b + redness(q))
    });
    let n = changed.len() as f64;
    assert!(
        m1 / n > m0 / n + 60.0,
        "mean red − green {:.0} → {:.0}",
        m0 / n,
        m1 / n
    );
}
