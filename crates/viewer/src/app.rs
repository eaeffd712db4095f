//! The window: simulation controls, presets and the conditions panel on the
//! left, live plots on the right, the 3D view in the middle. The UI thread
//! only polls the simulation thread's events and sends commands; it never
//! waits for it. [`ViewerApp::draw`] is the whole UI on an `egui::Ui`, so it
//! runs the same in the window and in tests.

use crate::camera::Camera;
use crate::conditions_panel::ConditionsEditor;
use crate::error::ViewerError;
use crate::export;
use crate::gait_cycle::GaitCycles;
use crate::meshes::MeshData;
use crate::offscreen::Offscreen;
use crate::plots;
use crate::runner::{Command, Event, SPEED_RANGE, SimThread};
use crate::scene::{Scene, ViewOptions};
use crate::simulation::{Drive, Simulation};
use crate::snapshot::Snapshot;
use crate::viewport::ViewportCallback;
use crate::watch::{ConditionsWatch, WATCH_INTERVAL_S};
use anatomy::{Anatomy, Side};
use csn_runtime::presets::{PRESETS, preset};
use csn_runtime::{Actuation, Conditions};
use eframe::egui;
use gait_analysis::norms::Norms;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender};

/// Outcome of writing a window screenshot.
type ScreenshotResult = Result<(), ViewerError>;
use std::time::Instant;

/// How the 3D view reaches the screen.
pub enum ViewBackend {
    /// eframe runs on wgpu: a paint callback renders into egui's pass.
    Wgpu,
    /// eframe runs on glow (OpenGL): the view is rendered offscreen with a
    /// wgpu device of its own and shown as a texture.
    Offscreen {
        /// The offscreen renderer.
        renderer: Box<Offscreen>,
        /// The texture holding the last frame.
        texture: Option<egui::TextureHandle>,
    },
    /// No renderer (no adapter, or a UI test): the view says why.
    Unavailable(String),
}

/// Frame-time and latency statistics of the window.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    /// Recent frame intervals, s.
    pub frame_times: VecDeque<f64>,
    last_frame: Option<Instant>,
    /// Slider change → conditions in effect in the simulation, s.
    pub latencies: Vec<f64>,
    /// Slider change → the UI frame that learns the change took effect, s.
    pub shown_latencies: Vec<f64>,
    /// Time the simulation spent applying each change (rescale and retarget included), s.
    pub apply_times: Vec<f64>,
    /// The simulation thread's CPU time in each change, s (where the platform measures it).
    pub apply_cpu_times: Vec<f64>,
}

impl Stats {
    /// Frames per second over the recent frames.
    pub fn fps(&self) -> f64 {
        let n = self.frame_times.len();
        if n == 0 {
            0.0
        } else {
            n as f64 / self.frame_times.iter().sum::<f64>()
        }
    }

    fn frame(&mut self) {
        let now = Instant::now();
        if let Some(t) = self.last_frame {
            self.frame_times
                .push_back(now.duration_since(t).as_secs_f64());
            if self.frame_times.len() > 120 {
                self.frame_times.pop_front();
            }
        }
        self.last_frame = Some(now);
    }
}

/// The viewer application.
pub struct ViewerApp {
    sim: SimThread,
    /// The unscaled model (presets select its muscles by anatomical name).
    anatomy: Anatomy,
    screenshots: (Sender<ScreenshotResult>, Receiver<ScreenshotResult>),
    /// The conditions panel (its conditions are what was last sent).
    pub editor: ConditionsEditor,
    version: u64,
    sent: VecDeque<(u64, Instant)>,
    /// The latest snapshot from the simulation.
    pub latest: Option<Snapshot>,
    cycles: GaitCycles,
    /// The normative reference (`assets/gait_norms.json`) of the plots and the report.
    norms: Norms,
    /// The 3D camera.
    pub camera: Camera,
    /// The 3D view's toggles.
    pub options: ViewOptions,
    backend: ViewBackend,
    playing: bool,
    speed: f64,
    drive: Drive,
    actuation: Actuation,
    /// The coordinator asked for in muscle mode (the status line says the one in use).
    prefer_network: bool,
    preset: String,
    policy_path: String,
    policy_loaded: bool,
    conditions_path: String,
    /// The conditions file followed for changes, and when it was last looked at.
    watch: Option<(ConditionsWatch, Instant)>,
    export_dir: String,
    notice: String,
    error: String,
    /// Window statistics.
    pub stats: Stats,
    muscle_of_unit: Vec<(String, bool)>,
    view_size: [u32; 2],
}

impl ViewerApp {
    /// The app around a running simulation of `anatomy` started with `conditions`.
    /// Fails when the shipped gait norms cannot be read (the message names the file).
    pub fn new(
        anatomy: &Anatomy,
        conditions: Conditions,
        sim: Simulation,
        backend: ViewBackend,
        preset: &str,
    ) -> Result<ViewerApp, ViewerError> {
        let drive = sim.drive();
        let prefer_network = sim.network_coordinator();
        let norms = Norms::shipped()?;
        Ok(ViewerApp {
            sim: SimThread::spawn(sim),
            anatomy: anatomy.clone(),
            screenshots: std::sync::mpsc::channel(),
            editor: ConditionsEditor::new(anatomy, conditions),
            version: 0,
            sent: VecDeque::new(),
            latest: None,
            cycles: GaitCycles::new(&norms)?,
            norms,
            camera: Camera::default(),
            options: ViewOptions::default(),
            backend,
            playing: true,
            speed: 1.0,
            drive,
            actuation: Actuation::Muscles,
            prefer_network,
            preset: preset.to_string(),
            policy_path: String::new(),
            policy_loaded: false,
            conditions_path: "conditions.json".into(),
            watch: None,
            export_dir: "runs/viewer".into(),
            notice: String::new(),
            error: String::new(),
            stats: Stats::default(),
            muscle_of_unit: anatomy
                .units
                .iter()
                .map(|u| (u.muscle.clone(), u.side == Side::Left))
                .collect(),
            view_size: [0, 0],
        })
    }

    /// Sends the editor's conditions to the simulation (a new version).
    pub fn send_conditions(&mut self) {
        self.version += 1;
        self.sent.push_back((self.version, Instant::now()));
        self.sim.send(Command::SetConditions(
            self.editor.conditions.clone(),
            self.version,
        ));
    }

    /// Follows `path`: each change that reads as valid conditions is applied;
    /// one that does not is shown as an error and the conditions stay.
    pub fn watch_conditions(&mut self, path: &Path) {
        self.conditions_path = path.display().to_string();
        self.watch = Some((ConditionsWatch::new(path), Instant::now()));
    }

    /// Looks at the watched conditions file, at most every [`WATCH_INTERVAL_S`].
    fn poll_watch(&mut self) {
        let Some((watch, last)) = &mut self.watch else {
            return;
        };
        if last.elapsed().as_secs_f64() < WATCH_INTERVAL_S {
            return;
        }
        *last = Instant::now();
        match watch.poll(self.editor.unit_names()) {
            None => {}
            Some(Ok(c)) => {
                self.notice = format!("applied {}", watch.path().display());
                self.editor.conditions = c;
                self.send_conditions();
            }
            Some(Err(e)) => self.error = format!("{e} (the conditions in use are kept)"),
        }
    }

    /// Size of the 3D view in the last frame, physical pixels.
    pub fn view_pixels(&self) -> [u32; 2] {
        self.view_size
    }

    /// Version of the conditions last sent.
    pub fn conditions_version(&self) -> u64 {
        self.version
    }

    /// Takes the simulation's events (never waits).
    pub fn poll(&mut self) {
        for e in self.sim.poll() {
            match e {
                Event::Snapshot(s) => {
                    if self.latest.as_ref().is_some_and(|l| s.time < l.time) {
                        self.cycles.clear();
                    }
                    self.cycles.push(&s);
                    self.camera.track(s.com);
                    self.latest = Some(*s);
                }
                Event::Applied {
                    version,
                    seconds,
                    cpu_seconds,
                    at,
                } => {
                    while let Some(&(v, t)) = self.sent.front() {
                        if v > version {
                            break;
                        }
                        self.sent.pop_front();
                        if v == version {
                            self.stats
                                .latencies
                                .push(at.duration_since(t).as_secs_f64());
                            self.stats.shown_latencies.push(t.elapsed().as_secs_f64());
                            self.stats.apply_times.push(seconds);
                            self.stats.apply_cpu_times.extend(cpu_seconds);
                        }
                    }
                }
                Event::Error(e) => self.error = e,
            }
        }
        self.poll_watch();
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Simulation");
        ui.horizontal(|ui| {
            if ui
                .button(if self.playing { "pause" } else { "play" })
                .clicked()
            {
                self.playing = !self.playing;
                self.sim.send(Command::Play(self.playing));
            }
            if ui
                .add_enabled(!self.playing, egui::Button::new("step"))
                .clicked()
            {
                self.sim.send(Command::Step);
            }
            if ui.button("reset").clicked() {
                self.sim.send(Command::Reset);
                self.cycles.clear();
            }
        });
        if ui
            .add(
                egui::Slider::new(&mut self.speed, SPEED_RANGE.0..=SPEED_RANGE.1)
                    .logarithmic(true)
                    .text("speed ×"),
            )
            .changed()
        {
            self.sim.send(Command::Speed(self.speed));
        }
        ui.horizontal(|ui| {
            let before = self.drive;
            ui.radio_value(&mut self.drive, Drive::Simulate, "simulate");
            ui.radio_value(&mut self.drive, Drive::Playback, "reference playback");
            if self.drive != before {
                self.sim.send(Command::Drive(self.drive));
            }
        });
        ui.horizontal(|ui| {
            let before = self.actuation;
            ui.label("actuation");
            ui.radio_value(&mut self.actuation, Actuation::Muscles, "muscles");
            ui.radio_value(
                &mut self.actuation,
                Actuation::Torques,
                "torques (capacity-clipped PD)",
            );
            if self.actuation != before {
                self.sim.send(Command::Actuation(self.actuation));
            }
        });
        ui.add_enabled_ui(self.actuation == Actuation::Muscles, |ui| {
            ui.horizontal(|ui| {
                let before = self.prefer_network;
                ui.label("coordinator");
                ui.radio_value(&mut self.prefer_network, true, "muscle network")
                    .on_hover_text("the policy's muscle regression networks, where its manifest lists them; else the exact QP");
                ui.radio_value(&mut self.prefer_network, false, "exact QP");
                if self.prefer_network != before {
                    self.sim.send(Command::NetworkCoordinator(self.prefer_network));
                }
            });
        });
        ui.horizontal(|ui| {
            ui.label("policy (CSN manifest)");
            ui.text_edit_singleline(&mut self.policy_path);
        });
        ui.horizontal(|ui| {
            if ui.button("load policy").clicked() {
                self.sim
                    .send(Command::LoadPolicy(PathBuf::from(&self.policy_path)));
                self.policy_loaded = true;
                self.drive = Drive::Simulate;
            }
            if ui
                .add_enabled(self.policy_loaded, egui::Button::new("unload"))
                .clicked()
            {
                self.sim.send(Command::UnloadPolicy);
                self.policy_loaded = false;
            }
        });
        if let Some(s) = &self.latest {
            ui.colored_label(
                if s.controller.starts_with("no policy") {
                    egui::Color32::from_rgb(200, 120, 0)
                } else {
                    ui.visuals().text_color()
                },
                &s.controller,
            );
            ui.label(format!(
                "t = {:.2} s   phase {:.2}   real-time factor {:.2} (compute capacity {:.1}× real time)",
                s.time, s.phase, s.real_time_factor, s.compute_factor
            ));
            ui.label(format!(
                "mass {:.1} kg   height {:.3} m   {:.0} FPS",
                s.mass,
                s.height,
                self.stats.fps()
            ));
            let r = s.rewards;
            ui.label(format!(
                "reward {:.3} = head {:.3} · stride {:.3} · speed {:.3} · energy {:.3}",
                r.total, r.head, r.stride, r.velocity, r.energy
            ));
            if let (Some(l), Some(a)) = (self.stats.latencies.last(), self.stats.apply_times.last())
            {
                ui.label(format!(
                    "last change: {:.1} ms to take effect ({:.1} ms applying)",
                    l * 1e3,
                    a * 1e3
                ));
            }
            if !s.message.is_empty() {
                ui.label(&s.message);
            }
        }
        if !self.error.is_empty() {
            ui.colored_label(egui::Color32::RED, &self.error);
        }
    }

    fn presets(&mut self, ui: &mut egui::Ui) {
        ui.heading("Presets (paper §6.1)");
        let mut chosen = None;
        egui::ComboBox::from_label("preset")
            .selected_text(&self.preset)
            .show_ui(ui, |ui| {
                for name in PRESETS {
                    if ui.selectable_label(self.preset == name, name).clicked() {
                        chosen = Some(name);
                    }
                }
            });
        if let Some(name) = chosen {
            self.preset = name.to_string();
            match preset(name, &self.anatomy) {
                Ok(c) => {
                    self.editor.conditions = c;
                    self.send_conditions();
                    self.cycles.clear();
                }
                Err(e) => self.error = e.to_string(),
            }
        }
    }

    fn files(&mut self, ui: &mut egui::Ui) {
        ui.heading("Files");
        ui.horizontal(|ui| {
            ui.label("conditions");
            ui.text_edit_singleline(&mut self.conditions_path);
        });
        ui.horizontal(|ui| {
            if ui.button("save").clicked() {
                let p = PathBuf::from(&self.conditions_path);
                match export::save_conditions(&self.editor.conditions, self.editor.unit_names(), &p)
                {
                    Ok(()) => self.notice = format!("wrote {}", p.display()),
                    Err(e) => self.error = e.to_string(),
                }
            }
            let mut watching = self.watch.is_some();
            if ui
                .checkbox(&mut watching, "watch")
                .on_hover_text("apply the file whenever it changes")
                .changed()
            {
                match watching {
                    true => self.watch_conditions(&PathBuf::from(&self.conditions_path)),
                    false => self.watch = None,
                }
            }
            if ui.button("load").clicked() {
                match export::load_conditions(
                    &PathBuf::from(&self.conditions_path),
                    self.editor.unit_names(),
                ) {
                    Ok(c) => {
                        self.editor.conditions = c;
                        self.send_conditions();
                    }
                    Err(e) => self.error = e.to_string(),
                }
            }
        });
        ui.horizontal(|ui| {
            ui.label("export folder");
            ui.text_edit_singleline(&mut self.export_dir);
        });
        if ui.button("export run: report, BVH, glTF").clicked() {
            let dir = PathBuf::from(&self.export_dir);
            let result = std::fs::create_dir_all(&dir)
                .map_err(|source| ViewerError::CreateDir {
                    path: dir.clone(),
                    source,
                })
                .and_then(|()| {
                    self.sim
                        .send(Command::Export(dir.clone(), Box::new(self.norms.clone())));
                    export::save_conditions(
                        &self.editor.conditions,
                        self.editor.unit_names(),
                        &dir.join("conditions.json"),
                    )
                });
            match result {
                Ok(()) => {
                    self.notice = format!(
                        "exporting the run to {} (index.html, report.json, motion.bvh, motion.glb, conditions.json; errors show here)",
                        dir.display()
                    )
                }
                Err(e) => self.error = e.to_string(),
            }
        }
        if ui.button("screenshot (window PNG)").clicked() {
            let path = PathBuf::from(&self.export_dir).join("screenshot.png");
            request_screenshot(ui.ctx(), path.clone(), Some(self.screenshots.0.clone()));
            self.notice = format!("screenshot to {}", path.display());
        }
        if let Ok(result) = self.screenshots.1.try_recv()
            && let Err(e) = result
        {
            self.error = e.to_string();
        }
        if !self.notice.is_empty() {
            ui.label(&self.notice);
        }
    }

    fn view_options(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let o = &mut self.options;
            ui.checkbox(&mut o.bones, "bones");
            ui.checkbox(&mut o.muscles, "muscles");
            ui.checkbox(&mut o.passive, "colour by passive force");
            ui.checkbox(&mut o.ghost, "reference ghost");
            ui.checkbox(&mut o.contacts, "contact forces");
            ui.checkbox(&mut o.markers, "COM and foothold");
            ui.checkbox(&mut self.camera.follow, "follow");
        });
    }

    /// The 3D view in `ui`'s remaining space.
    fn view(&mut self, ui: &mut egui::Ui) {
        let size = ui.available_size();
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        let ppp = ui.ctx().pixels_per_point();
        let px = [
            (rect.width() * ppp).round().max(1.0) as u32,
            (rect.height() * ppp).round().max(1.0) as u32,
        ];
        self.view_size = px;
        if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            self.camera.orbit(d.x, d.y);
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            let d = response.drag_delta();
            self.camera.follow = false;
            self.camera.pan(d.x * ppp, d.y * ppp, px[1] as f32);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom(scroll / 50.0);
            }
        }
        let Some(s) = &self.latest else {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "starting the simulation…",
                egui::FontId::proportional(18.0),
                ui.visuals().text_color(),
            );
            return;
        };
        let scene = Scene::build(s, &self.options, self.camera.target);
        match &mut self.backend {
            ViewBackend::Wgpu => {
                ui.painter()
                    .add(eframe::egui_wgpu::Callback::new_paint_callback(
                        rect,
                        ViewportCallback {
                            scene: Arc::new(scene),
                            camera: self.camera,
                            size: px,
                        },
                    ));
            }
            ViewBackend::Offscreen { renderer, texture } => {
                match renderer.render(&scene, &self.camera, px[0], px[1]) {
                    Ok(img) => {
                        let color = egui::ColorImage::from_rgba_unmultiplied(
                            [img.width() as usize, img.height() as usize],
                            img.as_raw(),
                        );
                        let tex = match texture {
                            Some(t) => {
                                t.set(color, egui::TextureOptions::LINEAR);
                                t.clone()
                            }
                            None => texture
                                .insert(ui.ctx().load_texture(
                                    "viewer scene",
                                    color,
                                    egui::TextureOptions::LINEAR,
                                ))
                                .clone(),
                        };
                        ui.painter().image(
                            tex.id(),
                            rect,
                            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                            egui::Color32::WHITE,
                        );
                    }
                    Err(e) => self.error = e.to_string(),
                }
            }
            ViewBackend::Unavailable(why) => {
                ui.painter().text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    format!("3D view unavailable: {why}"),
                    egui::FontId::proportional(16.0),
                    ui.visuals().text_color(),
                );
            }
        }
    }

    /// The whole UI for one frame.
    pub fn draw(&mut self, ui: &mut egui::Ui) {
        self.stats.frame();
        self.poll();
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(380.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    self.controls(ui);
                    ui.separator();
                    self.presets(ui);
                    ui.separator();
                    ui.heading("Conditions");
                    let mut changed = self.editor.body_ui(ui);
                    ui.separator();
                    ui.label(
                        "Muscles (weakness scales f_max; contracture scales l_opt and l_slack)",
                    );
                    changed |= self.editor.muscles_ui(ui);
                    if changed {
                        self.send_conditions();
                    }
                    ui.separator();
                    self.files(ui);
                });
            });
        egui::Panel::right("plots")
            .resizable(true)
            .default_size(360.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    plots::cycle_plots(ui, &self.cycles);
                    if let Some(s) = &self.latest {
                        plots::activation_bars(ui, s, &self.muscle_of_unit);
                        plots::torque_plot(ui, s);
                    }
                });
            });
        egui::CentralPanel::default().show(ui, |ui| {
            self.view_options(ui);
            self.view(ui);
        });
        ui.ctx().request_repaint();
    }
}

/// Asks the window for a screenshot, written as PNG to `path`; `done` is set once written.
pub fn request_screenshot(
    ctx: &egui::Context,
    path: PathBuf,
    done: Option<Sender<ScreenshotResult>>,
) {
    ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(
        egui::ScreenshotCallback::new(move |img| {
            let rgba: Vec<u8> = img.pixels.iter().flat_map(|c| c.to_array()).collect();
            let result = image::RgbaImage::from_raw(img.size[0] as u32, img.size[1] as u32, rgba)
                .ok_or(ViewerError::ImageSize("screenshot"))
                .and_then(|i| {
                    if let Some(dir) = path.parent() {
                        std::fs::create_dir_all(dir).map_err(|source| ViewerError::CreateDir {
                            path: dir.to_path_buf(),
                            source,
                        })?;
                    }
                    export::save_png(&i, &path)
                });
            if let Some(d) = done {
                let _ = d.send(result);
            }
        }),
    ));
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.draw(ui);
    }
}

/// Loads the bone meshes of the shipped model (`assets/bones.glb`).
pub fn shipped_bone_meshes(anatomy: &Anatomy) -> Result<Vec<MeshData>, ViewerError> {
    let names: Vec<String> = anatomy
        .skeleton
        .bodies
        .iter()
        .map(|b| b.name.clone())
        .collect();
    crate::meshes::parse_bone_meshes(
        anatomy_meshes::SHIPPED_MESHES_GLB,
        &anatomy_meshes::shipped_meshes_path().display().to_string(),
        &names,
    )
}
