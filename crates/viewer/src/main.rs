//! `viewer`: the real-time musculoskeletal gait viewer.
//!
//! ```sh
//! viewer                                   # the window (wgpu), healthy conditions
//! viewer --preset crouch --renderer glow   # OpenGL window, 3D view rendered offscreen
//! viewer --headless --preset crouch --seconds 3 --screenshot out.png
//! viewer --seconds 20 --measure            # scripted run: prints FPS, real-time factor, latencies
//! viewer --reference walk.bvh --symmetrise # a motion-capture walk as the reference
//! viewer --conditions c.json --watch       # apply c.json again whenever it changes
//! ```

use clap::{Parser, ValueEnum};
use csn_runtime::Actuation;
use std::path::PathBuf;
use viewer::app::{ViewBackend, ViewerApp, shipped_bone_meshes};
use viewer::error::ViewerError;
use viewer::offscreen::Offscreen;
use viewer::scene::ViewOptions;
use viewer::script::{Script, ScriptedApp};
use viewer::simulation::Simulation;
use viewer::viewport::WgpuViewport;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum RendererKind {
    /// eframe on wgpu; the 3D view is a paint callback.
    Wgpu,
    /// eframe on OpenGL (glow); the 3D view is rendered offscreen with wgpu.
    Glow,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum CoordinatorKind {
    /// The policy's muscle regression networks where its manifest lists them.
    Network,
    /// The exact coordination QP.
    Qp,
}

#[derive(Parser, Debug)]
#[command(
    name = "viewer",
    about = "Real-time musculoskeletal gait viewer (GaitNet-rs)"
)]
struct Args {
    /// Musculoskeletal model file (the project's JSON, e.g. from `gaitnet convert`); default: the shipped model.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Start with a pathology preset (paper §6.1).
    #[arg(long, conflicts_with = "conditions")]
    preset: Option<String>,
    /// Start with conditions from a file (the format of `gaitnet simulate --conditions`).
    #[arg(long)]
    conditions: Option<PathBuf>,
    /// With --conditions: apply the file again whenever it changes (a bad change is shown and ignored).
    #[arg(long, requires = "conditions")]
    watch: bool,
    /// A CSN manifest of ONNX policies; default: the shipped muscle-mode GaitNet policy
    /// (assets/policies/gaitnet) where it exists and the model is the shipped one, else the
    /// zero-action controller.
    #[arg(long)]
    policy: Option<PathBuf>,
    /// Window renderer.
    #[arg(long, value_enum, default_value = "wgpu")]
    renderer: RendererKind,
    /// No window: simulate --seconds and write the 3D view to --screenshot.
    #[arg(long, requires = "screenshot")]
    headless: bool,
    /// Simulated seconds (headless) or wall seconds before the screenshot or report (window).
    #[arg(long)]
    seconds: Option<f64>,
    /// PNG to write: the 3D view (headless) or the whole window (after --seconds).
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Window run: change a body parameter twice a second and print measurements as JSON at the end.
    #[arg(long, requires = "seconds")]
    measure: bool,
    /// Image or window width, pixels.
    #[arg(long, default_value_t = 1280)]
    width: u32,
    /// Image or window height, pixels.
    #[arg(long, default_value_t = 720)]
    height: u32,
    /// Muscle coordinator: `network` (the policy's muscle regression
    /// networks, where its manifest lists them; else the QP) or `qp` (the exact coordination QP).
    #[arg(long, value_enum, default_value = "network")]
    coordinator: CoordinatorKind,
    /// A motion-capture walk (`.bvh`) or an OpenSim inverse-kinematics result
    /// (`.mot`) as the reference motion (see `gaitnet simulate --reference`).
    #[arg(long)]
    reference: Option<PathBuf>,
    /// With --reference: make the captured cycle left/right symmetric.
    #[arg(long, requires = "reference")]
    symmetrise: bool,
}

/// What the command can fail with: the viewer's errors, its own arguments,
/// or the window's (`eframe::Error` is not `Send`, so it stays out of
/// [`ViewerError`]).
#[derive(Debug, thiserror::Error)]
enum RunError {
    /// Loading, simulating, rendering or writing failed.
    #[error(transparent)]
    Viewer(#[from] ViewerError),
    /// `--preset` cannot be applied to the model.
    #[error(transparent)]
    Preset(#[from] csn_runtime::presets::PresetError),
    /// No gait cycle could be cut from the `--reference` capture.
    #[error(transparent)]
    Capture(#[from] motion::capture::CaptureError),
    /// `--headless` without `--screenshot`.
    #[error("--headless needs --screenshot")]
    HeadlessWithoutScreenshot,
    /// The window could not be opened.
    #[error("cannot open the window: {0}")]
    Window(#[source] eframe::Error),
}

fn main() {
    if let Err(e) = run(Args::parse()) {
        eprintln!("viewer: {e}");
        std::process::exit(1);
    }
}

fn run(args: Args) -> Result<(), RunError> {
    let anatomy = match &args.model {
        Some(path) => anatomy::Anatomy::load(path),
        None => anatomy::Anatomy::shipped(),
    }
    .map_err(ViewerError::from)?;
    let names: Vec<String> = anatomy.muscles.unit_names();
    let preset_name = args.preset.clone().unwrap_or_else(|| "healthy".into());
    let conditions = match &args.conditions {
        Some(p) => viewer::export::load_conditions(p, &names)?,
        None => csn_runtime::presets::preset(&preset_name, &anatomy)?,
    };
    let mut sim = Simulation::new(anatomy.clone(), conditions.clone(), Actuation::Muscles)?;
    if args.coordinator == CoordinatorKind::Qp {
        sim.set_network_coordinator(false)?;
    }
    if let Some(path) = &args.reference {
        let opts = motion::capture::CaptureOptions {
            symmetrise: args.symmetrise,
            ..Default::default()
        };
        let captured = motion::capture::load_captured_cycle(&anatomy.skeleton, path, &opts)?;
        eprintln!(
            "viewer: reference {}: {}",
            path.display(),
            captured.describe()
        );
        sim.set_reference(Some(captured.cycle))?;
    }
    match (&args.policy, &args.model) {
        (Some(p), _) => sim.load_policy(p)?,
        // The shipped muscle-mode GaitNet policy, where it exists, on the shipped model.
        (None, None) => {
            sim.load_shipped_policy()?;
        }
        // Another model: no policy unless one is given (as `gaitnet simulate`).
        (None, Some(_)) => {}
    }
    let bones = shipped_bone_meshes(&anatomy)?;
    if args.headless {
        let seconds = args.seconds.unwrap_or(3.0);
        let path = args
            .screenshot
            .as_ref()
            .ok_or(RunError::HeadlessWithoutScreenshot)?;
        let snapshot = viewer::headless::simulate(&mut sim, seconds)?;
        let mut renderer = Offscreen::new(&bones, false)?;
        let image = viewer::headless::render(
            &mut renderer,
            &snapshot,
            &ViewOptions::default(),
            args.width,
            args.height,
        )?;
        viewer::export::save_png(&image, path)?;
        eprintln!(
            "viewer: {} after {:.2} s simulated ({:.1}× real time), rendered with {}, wrote {}",
            snapshot.controller,
            snapshot.time,
            snapshot.compute_factor,
            renderer.adapter,
            path.display()
        );
        return Ok(());
    }
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_inner_size([args.width as f32, args.height as f32])
            .with_title("GaitNet-rs viewer"),
        renderer: match args.renderer {
            RendererKind::Wgpu => eframe::Renderer::Wgpu,
            RendererKind::Glow => eframe::Renderer::Glow,
        },
        multisampling: 0,
        depth_buffer: 0,
        ..Default::default()
    };
    let renderer_kind = args.renderer;
    let script = args.seconds.map(|seconds| Script {
        seconds,
        screenshot: args.screenshot.clone(),
        change_body: args.measure,
        renderer: format!("{renderer_kind:?}").to_lowercase(),
    });
    eframe::run_native(
        "GaitNet-rs viewer",
        options,
        Box::new(move |cc| {
            let backend = match renderer_kind {
                RendererKind::Wgpu => match &cc.wgpu_render_state {
                    Some(state) => {
                        WgpuViewport::install(state, &bones);
                        ViewBackend::Wgpu
                    }
                    None => ViewBackend::Unavailable(
                        "eframe started without a wgpu render state".into(),
                    ),
                },
                RendererKind::Glow => match Offscreen::new(&bones, true) {
                    Ok(r) => ViewBackend::Offscreen {
                        renderer: Box::new(r),
                        texture: None,
                    },
                    Err(e) => ViewBackend::Unavailable(e.to_string()),
                },
            };
            let mut app = ViewerApp::new(&anatomy, conditions, sim, backend, &preset_name)?;
            if let (true, Some(path)) = (args.watch, &args.conditions) {
                app.watch_conditions(path);
            }
            Ok(match script {
                Some(s) => Box::new(ScriptedApp::new(app, s)) as Box<dyn eframe::App>,
                None => Box::new(app),
            })
        }),
    )
    .map_err(RunError::Window)
}
