//! Scripted window runs: run the app for a while, optionally changing a body
//! parameter twice a second (left thigh 1 ↔ 0.95: a rescale and retarget
//! each time), then print measurements as JSON (frame rate, the
//! simulation's real-time factor while rendering, slider → model latency,
//! rescale time), optionally save a window screenshot, and close.

use crate::app::{ViewerApp, request_screenshot};
use crate::error::ViewerError;
use eframe::egui;
use serde_json::json;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, channel};
use std::time::Instant;

/// Frames before this many seconds are not counted (start-up, first uploads).
const WARM_UP: f64 = 2.0;

/// What a scripted run does.
#[derive(Clone, Debug)]
pub struct Script {
    /// Seconds to run.
    pub seconds: f64,
    /// Window screenshot at the end.
    pub screenshot: Option<PathBuf>,
    /// Toggle the left thigh ratio twice a second.
    pub change_body: bool,
    /// Renderer in words (for the printed report).
    pub renderer: String,
}

/// The app under a script.
pub struct ScriptedApp {
    app: ViewerApp,
    script: Script,
    start: Instant,
    next_change: f64,
    frames: usize,
    real_time: Vec<f64>,
    shot: Option<Receiver<Result<(), ViewerError>>>,
    finished: bool,
}

fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        0.0
    } else {
        x.iter().sum::<f64>() / x.len() as f64
    }
}

fn max(x: &[f64]) -> f64 {
    x.iter().copied().fold(0.0, f64::max)
}

impl ScriptedApp {
    /// Wraps `app` with `script`.
    pub fn new(app: ViewerApp, script: Script) -> ScriptedApp {
        ScriptedApp {
            app,
            script,
            start: Instant::now(),
            next_change: WARM_UP,
            frames: 0,
            real_time: vec![],
            shot: None,
            finished: false,
        }
    }

    fn report(&self, elapsed: f64) -> serde_json::Value {
        let s = &self.app.stats;
        json!({
            "renderer": self.script.renderer,
            "view_pixels": self.app.view_pixels(),
            "seconds_measured": elapsed - WARM_UP,
            "fps": self.frames as f64 / (elapsed - WARM_UP),
            "real_time_factor_mean": mean(&self.real_time),
            "real_time_factor_min": self.real_time.iter().copied().fold(f64::INFINITY, f64::min),
            "compute_factor": self.app.latest.as_ref().map_or(0.0, |l| l.compute_factor),
            "changes": s.latencies.len(),
            "change_latency_ms_mean": 1e3 * mean(&s.latencies),
            "change_latency_ms_max": 1e3 * max(&s.latencies),
            "change_shown_ms_mean": 1e3 * mean(&s.shown_latencies),
            "change_shown_ms_max": 1e3 * max(&s.shown_latencies),
            "rescale_ms_mean": 1e3 * mean(&s.apply_times),
            "rescale_ms_max": 1e3 * max(&s.apply_times),
            "rescale_cpu_ms_mean": 1e3 * mean(&s.apply_cpu_times),
            "rescale_cpu_ms_max": 1e3 * max(&s.apply_cpu_times),
            "frame_ms_mean": 1e3 * (elapsed - WARM_UP) / self.frames.max(1) as f64,
        })
    }
}

impl eframe::App for ScriptedApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.app.draw(ui);
        let elapsed = self.start.elapsed().as_secs_f64();
        if elapsed < WARM_UP || self.finished {
            return;
        }
        self.frames += 1;
        if let Some(l) = &self.app.latest {
            self.real_time.push(l.real_time_factor);
        }
        if self.script.change_body && elapsed >= self.next_change && elapsed < self.script.seconds {
            let b = &mut self.app.editor.conditions.body;
            let now = b.get("body.thigh_l").unwrap_or(1.0);
            if b.set("body.thigh_l", if now == 1.0 { 0.95 } else { 1.0 })
                .is_ok()
            {
                self.app.send_conditions();
            }
            self.next_change += 0.5;
        }
        if elapsed < self.script.seconds {
            return;
        }
        match (&self.script.screenshot, &self.shot) {
            (Some(path), None) => {
                let (tx, rx) = channel();
                request_screenshot(ui.ctx(), path.clone(), Some(tx));
                self.shot = Some(rx);
                return;
            }
            (Some(path), Some(rx)) => match rx.try_recv() {
                Ok(Ok(())) => eprintln!("viewer: wrote {}", path.display()),
                Ok(Err(e)) => eprintln!("viewer: screenshot failed: {e}"),
                Err(_) => return,
            },
            _ => {}
        }
        self.finished = true;
        println!(
            "{}",
            serde_json::to_string_pretty(&self.report(elapsed)).unwrap_or_default()
        );
        ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
    }
}
