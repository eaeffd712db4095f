//! The live plots (egui_plot): gait-cycle curves left vs right against the
//! normative band, activation bars of the main
//! leg muscles, and sagittal joint torque capacity vs the muscles' torque.

use crate::gait_cycle::{GaitCycles, SERIES, percent};
use crate::snapshot::Snapshot;
use eframe::egui::{self, Color32};
use egui_plot::{Bar, BarChart, FilledArea, Legend, Line, Plot, PlotPoints};
use gait_analysis::Side;

const LEFT: Color32 = Color32::from_rgb(220, 60, 50);
const RIGHT: Color32 = Color32::from_rgb(40, 110, 220);
const BAND: Color32 = Color32::from_rgba_premultiplied(60, 60, 60, 40);

/// Muscles whose activation bars are shown (anatomical names of the shipped model).
pub const MAIN_MUSCLES: [&str; 10] = [
    "gluteus maximus",
    "gluteus medius",
    "iliacus",
    "rectus femoris",
    "vastus lateralis",
    "semimembranosus",
    "biceps femoris long head",
    "tibialis anterior",
    "gastrocnemius medial head",
    "soleus",
];

/// One gait-cycle plot of `SERIES[k]`: the last complete stride of each
/// side against the normative mean ± 1 SD.
pub fn cycle_plot(ui: &mut egui::Ui, cycles: &GaitCycles, k: usize, height: f32) {
    let title = SERIES[k].title();
    ui.label(&title);
    Plot::new(&title)
        .height(height)
        .legend(Legend::default())
        .allow_scroll(false)
        .include_x(0.0)
        .include_x(100.0)
        .show(ui, |p| {
            let band = cycles.band(k);
            let xs: Vec<f64> = (0..band.mean.len()).map(percent).collect();
            let lo: Vec<f64> = band.mean.iter().zip(&band.sd).map(|(m, s)| m - s).collect();
            let hi: Vec<f64> = band.mean.iter().zip(&band.sd).map(|(m, s)| m + s).collect();
            p.add(FilledArea::new("normative mean ± SD", &xs, &lo, &hi).fill_color(BAND));
            p.line(Line::new("left", PlotPoints::from(cycles.curve(k, Side::Left))).color(LEFT));
            p.line(Line::new("right", PlotPoints::from(cycles.curve(k, Side::Right))).color(RIGHT));
        });
}

/// Every gait-cycle plot.
pub fn cycle_plots(ui: &mut egui::Ui, cycles: &GaitCycles) {
    ui.label(format!(
        "% gait cycle, initial contact to initial contact (strides from the foot forces: left {}, right {}); grey: normative mean ± SD",
        cycles.completed[0], cycles.completed[1]
    ));
    for k in 0..SERIES.len() {
        cycle_plot(ui, cycles, k, 110.0);
    }
}

/// Mean activation of the units of each of [`MAIN_MUSCLES`], left and right.
pub fn main_activations(
    s: &Snapshot,
    muscle_of_unit: &[(String, bool)],
) -> Vec<(&'static str, f64, f64)> {
    MAIN_MUSCLES
        .iter()
        .map(|&m| {
            let mean = |left: bool| {
                let a: Vec<f64> = muscle_of_unit
                    .iter()
                    .zip(&s.muscles)
                    .filter(|((name, l), _)| name == m && *l == left)
                    .map(|(_, u)| f64::from(u.activation))
                    .collect();
                if a.is_empty() {
                    0.0
                } else {
                    a.iter().sum::<f64>() / a.len() as f64
                }
            };
            (m, mean(true), mean(false))
        })
        .collect()
}

/// Activation bars (left and right side by side) of the main muscles;
/// `muscle_of_unit` is each unit's anatomical name and whether it is on the left.
pub fn activation_bars(ui: &mut egui::Ui, s: &Snapshot, muscle_of_unit: &[(String, bool)]) {
    let rows = main_activations(s, muscle_of_unit);
    let bars = |left: bool| -> Vec<Bar> {
        rows.iter()
            .enumerate()
            .map(|(i, (m, l, r))| {
                Bar::new(
                    i as f64 + if left { -0.2 } else { 0.2 },
                    if left { *l } else { *r },
                )
                .width(0.38)
                .name(*m)
            })
            .collect()
    };
    ui.label(
        "activation of the main leg muscles (0–1; bars left to right: ".to_string()
            + &MAIN_MUSCLES.join(", ")
            + ")",
    );
    Plot::new("activations")
        .height(150.0)
        .legend(Legend::default())
        .include_y(0.0)
        .include_y(1.0)
        .allow_scroll(false)
        .show(ui, |p| {
            p.bar_chart(BarChart::new("left", bars(true)).color(LEFT));
            p.bar_chart(BarChart::new("right", bars(false)).color(RIGHT));
        });
}

/// Torque capacity (range bars) and the muscles' torque (line) per sagittal joint.
pub fn torque_plot(ui: &mut egui::Ui, s: &Snapshot) {
    ui.label("sagittal torque about +x, N·m: capacity [F_min + F_p, F_max + F_p] (bars) vs muscle torque J^c a + F_p (dots)");
    let names: Vec<&str> = s.torques.iter().map(|t| t.name).collect();
    ui.label(names.join(" · "));
    Plot::new("torques")
        .height(150.0)
        .legend(Legend::default())
        .allow_scroll(false)
        .show(ui, |p| {
            let capacity: Vec<Bar> = s
                .torques
                .iter()
                .enumerate()
                .map(|(i, t)| {
                    Bar::new(i as f64, t.max - t.min)
                        .base_offset(t.min)
                        .width(0.5)
                        .name(t.name)
                })
                .collect();
            p.bar_chart(
                BarChart::new("capacity", capacity).color(Color32::from_rgb(150, 150, 150)),
            );
            let actual: Vec<[f64; 2]> = s
                .torques
                .iter()
                .enumerate()
                .map(|(i, t)| [i as f64, t.actual])
                .collect();
            p.add(
                egui_plot::Points::new("muscle torque", PlotPoints::from(actual))
                    .radius(4.0)
                    .color(LEFT),
            );
        });
}
