//! PNG figures of an [`Analysis`] in the clinical layout, drawn with
//! `plotters` (bitmap backend): left side red, right side green, the
//! normative mean ± 1 SD as a grey band, vertical toe-off lines per side.
//!
//! - `kinematics.png`: rows pelvis, hip, knee, ankle, foot, trunk; columns
//!   sagittal, frontal, transverse.
//! - `kinetics.png`: GRF (% BW: anterior, vertical, medial), moments
//!   (N·m/kg: hip and knee extensor, ankle plantarflexor), powers (W/kg),
//!   the hip abductor moment; norm bands where the norms file has them.
//! - `muscles.png`: activation of the EMG-normed muscles with the EMG on
//!   windows as grey bars along the bottom.
//! - `gps.png`: the Movement Analysis Profile (GVS bars per side) and the GPS.
//!
//! Text is rendered by `ab_glyph` from a TrueType file (plotters' `ttf`
//! feature would need fontconfig and FreeType at build time): `$GAITNET_FONT`
//! if set, else DejaVu Sans from Debian's `fonts-dejavu-core` (installed by
//! `scripts/setup.sh`). The same font file gives the same pixels.

use crate::Side;
use crate::angles::Variable;
use crate::cycles::PLOT_POINTS;
use crate::error::AnalysisError;
use crate::norms::Norms;
use crate::report::{Analysis, Curve};
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Default font file (Debian `fonts-dejavu-core`).
pub const DEFAULT_FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

const LEFT: RGBColor = RGBColor(200, 30, 30);
const RIGHT: RGBColor = RGBColor(20, 150, 40);
const BAND: RGBColor = RGBColor(190, 190, 190);

/// Registers the font once; the error names the file and how to get it.
fn font() -> Result<(), AnalysisError> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        let path = std::env::var_os("GAITNET_FONT").map_or_else(|| PathBuf::from(DEFAULT_FONT), PathBuf::from);
        let bytes = std::fs::read(&path)
            .map_err(|e| format!("{}: cannot read the figure font ({e}); install fonts-dejavu-core or set GAITNET_FONT to a .ttf file", path.display()))?;
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).map_err(|_| format!("{}: not a TrueType/OpenType font", path.display()))
    })
    .clone()
    .map_err(AnalysisError::Input)
}

fn side_color(s: Side) -> RGBColor {
    if s == Side::Left { LEFT } else { RIGHT }
}

/// A panel: title, unit, curves per side, optional band, toe-off percents per side.
struct Panel<'a> {
    title: String,
    curves: Vec<&'a Curve>,
    band: Option<(Vec<f64>, Vec<f64>)>,
    toe_off: Vec<(Side, f64)>,
    /// EMG on windows (percent) drawn as bars along the bottom.
    emg: Vec<[f64; 2]>,
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    p: &Panel,
) -> Result<(), String> {
    let grid: Vec<f64> = (0..PLOT_POINTS)
        .map(|k| 100.0 * k as f64 / (PLOT_POINTS - 1) as f64)
        .collect();
    let mut values: Vec<f64> = p
        .curves
        .iter()
        .flat_map(|c| c.mean.iter().copied())
        .collect();
    if let Some((m, s)) = &p.band {
        values.extend(m.iter().zip(s).flat_map(|(m, s)| [m - s, m + s]));
    }
    let (mut lo, mut hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-3);
    let (lo, hi) = (lo - pad, hi + pad);
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 15))
        .margin(6)
        .x_label_area_size(22)
        .y_label_area_size(40)
        .build_cartesian_2d(0f64..100f64, lo..hi)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_labels(6)
        .y_labels(5)
        .label_style(("sans-serif", 11))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|x| e(&x))?;
    if let Some((m, s)) = &p.band {
        let mut pts: Vec<(f64, f64)> = grid
            .iter()
            .zip(m.iter().zip(s))
            .map(|(x, (m, s))| (*x, m + s))
            .collect();
        pts.extend(
            grid.iter()
                .zip(m.iter().zip(s))
                .rev()
                .map(|(x, (m, s))| (*x, m - s)),
        );
        chart
            .draw_series(std::iter::once(Polygon::new(pts, BAND.mix(0.6).filled())))
            .map_err(|x| e(&x))?;
    }
    let bar = (hi - lo) * 0.04;
    for w in &p.emg {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(w[0], lo), (w[1], lo + bar)],
                BAND.filled(),
            )))
            .map_err(|x| e(&x))?;
    }
    for (s, t) in &p.toe_off {
        chart
            .draw_series(LineSeries::new(
                [(*t, lo), (*t, hi)],
                side_color(*s).mix(0.7).stroke_width(1),
            ))
            .map_err(|x| e(&x))?;
    }
    for c in &p.curves {
        chart
            .draw_series(LineSeries::new(
                grid.iter().copied().zip(c.mean.iter().copied()),
                side_color(c.side).stroke_width(2),
            ))
            .map_err(|x| e(&x))?;
    }
    Ok(())
}

/// Draws `panels` (rows × cols, `None` left blank) into `path`.
fn grid_figure(
    path: &Path,
    rows: usize,
    cols: usize,
    panels: &[Option<Panel>],
) -> Result<(), AnalysisError> {
    let fail = |m: String| AnalysisError::file(path.display(), m);
    let root = BitMapBackend::new(path, (cols as u32 * 330, rows as u32 * 220)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| fail(x.to_string()))?;
    for (area, p) in root.split_evenly((rows, cols)).iter().zip(panels) {
        if let Some(p) = p {
            draw_panel(area, p).map_err(fail)?;
        }
    }
    root.present().map_err(|x| fail(x.to_string()))
}

fn toe_offs(a: &Analysis) -> Vec<(Side, f64)> {
    Side::BOTH
        .iter()
        .filter_map(|&s| a.toe_off_percent.get(s.name()).map(|&t| (s, t)))
        .collect()
}

fn curves<'a>(a: &'a Analysis, name: &str) -> Vec<&'a Curve> {
    Side::BOTH
        .iter()
        .filter_map(|&s| a.curve(name, s))
        .collect()
}

/// Writes the figures into `dir`; returns their file names.
pub fn write_figures(
    a: &Analysis,
    norms: &Norms,
    dir: &Path,
) -> Result<Vec<String>, AnalysisError> {
    font()?;
    use Variable::*;
    let layout = [
        [
            Some(PelvisTilt),
            Some(PelvisObliquity),
            Some(PelvisRotation),
        ],
        [Some(HipFlexion), Some(HipAdduction), Some(HipRotation)],
        [Some(KneeFlexion), Some(KneeAdduction), Some(KneeRotation)],
        [
            Some(AnkleDorsiflexion),
            Some(AnkleInversion),
            Some(AnkleRotation),
        ],
        [None, Some(TrunkLateralLean), Some(FootProgression)],
        [Some(TrunkTilt), Some(TrunkObliquity), Some(TrunkRotation)],
    ];
    let panels: Vec<Option<Panel>> = layout
        .iter()
        .flatten()
        .map(|v| {
            v.map(|v| {
                let band = norms.band(v, PLOT_POINTS).map(|b| (b.mean, b.sd));
                Panel {
                    title: format!("{} [deg]", v.label()),
                    curves: curves(a, v.name()),
                    band,
                    toe_off: toe_offs(a),
                    emg: vec![],
                }
            })
        })
        .collect();
    let mut names = vec!["kinematics.png".to_string()];
    grid_figure(&dir.join(&names[0]), 6, 3, &panels)?;

    let kinetic = [
        ("grf_anterior", "GRF anterior (+) [% BW]"),
        ("grf_vertical", "GRF vertical [% BW]"),
        ("grf_medial", "GRF medial (+) [% BW]"),
        ("hip_extensor_moment", "Hip moment, ext + [N·m/kg]"),
        ("knee_extensor_moment", "Knee moment, ext + [N·m/kg]"),
        ("ankle_plantarflexor_moment", "Ankle moment, PF + [N·m/kg]"),
        ("hip_power", "Hip power [W/kg]"),
        ("knee_power", "Knee power [W/kg]"),
        ("ankle_power", "Ankle power [W/kg]"),
        ("hip_abductor_moment", "Hip moment, abd + [N·m/kg]"),
    ];
    let panels: Vec<Option<Panel>> = kinetic
        .iter()
        .map(|(n, t)| {
            Some(Panel {
                title: t.to_string(),
                curves: curves(a, n),
                band: norms.kinetic_band(n, PLOT_POINTS).map(|b| (b.mean, b.sd)),
                toe_off: toe_offs(a),
                emg: vec![],
            })
        })
        .chain([None, None])
        .collect();
    names.push("kinetics.png".into());
    grid_figure(&dir.join(&names[1]), 4, 3, &panels)?;

    if !a.emg.is_empty() {
        let mut panels = Vec::new();
        for e in &norms.file.emg {
            let comps: Vec<_> = a.emg.iter().filter(|c| c.muscle == e.muscle).collect();
            if comps.is_empty() {
                continue;
            }
            // The activation of the muscles the norm groups, per side, from the muscle curves (mean of the group's muscles).
            let sides: Vec<Curve> = Side::BOTH
                .iter()
                .filter_map(|&s| {
                    let parts: Vec<&Curve> = a
                        .muscles
                        .iter()
                        .filter(|c| c.side == s && e.model_muscles.contains(&c.name))
                        .collect();
                    (!parts.is_empty()).then(|| Curve {
                        name: e.muscle.clone(),
                        unit: "1".into(),
                        side: s,
                        mean: (0..PLOT_POINTS)
                            .map(|k| {
                                parts.iter().map(|c| c.mean[k]).sum::<f64>() / parts.len() as f64
                            })
                            .collect(),
                        sd: vec![0.0; PLOT_POINTS],
                        cycles: parts[0].cycles,
                    })
                })
                .collect();
            let agreement = comps
                .iter()
                .map(|c| format!("{} {:.0}%", &c.side.name()[..1].to_uppercase(), c.agreement))
                .collect::<Vec<_>>()
                .join(", ");
            panels.push((
                format!("{} activation (EMG match {agreement})", e.muscle),
                sides,
                e.on.clone(),
            ));
        }
        let owned: Vec<Option<Panel>> = panels
            .iter()
            .map(|(t, cs, on)| {
                Some(Panel {
                    title: t.clone(),
                    curves: cs.iter().collect(),
                    band: None,
                    toe_off: toe_offs(a),
                    emg: on.clone(),
                })
            })
            .collect();
        names.push("muscles.png".into());
        grid_figure(
            &dir.join(names.last().unwrap_or(&String::new())),
            owned.len().div_ceil(2),
            2,
            &owned,
        )?;
    }

    names.push("gps.png".into());
    map_figure(a, &dir.join("gps.png"))?;
    Ok(names)
}

/// The Movement Analysis Profile: GVS bars per variable and side, then the GPS per side and overall.
fn map_figure(a: &Analysis, path: &Path) -> Result<(), AnalysisError> {
    let fail = |m: String| AnalysisError::file(path.display(), m);
    let root = BitMapBackend::new(path, (900, 360)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| fail(x.to_string()))?;
    let mut labels: Vec<String> = Variable::GPS
        .iter()
        .map(|v| v.name().replace('_', " "))
        .collect();
    labels.push("GPS".into());
    let top = a
        .gps
        .sides
        .iter()
        .flat_map(|s| s.gvs.iter().map(|g| g.1).chain([s.gps]))
        .fold(1.6f64, f64::max)
        * 1.15;
    let n = labels.len();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "Movement Analysis Profile — GPS {:.2}° overall",
                a.gps.overall
            ),
            ("sans-serif", 17),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(45)
        .build_cartesian_2d(0f64..n as f64, 0f64..top)
        .map_err(|x| fail(x.to_string()))?;
    chart
        .configure_mesh()
        .x_labels(n * 2)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (x - i as f64 - 0.5).abs() < 0.26 {
                labels.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc("GVS [deg]")
        .label_style(("sans-serif", 10))
        .disable_x_mesh()
        .draw()
        .map_err(|x| fail(x.to_string()))?;
    for s in &a.gps.sides {
        let off = if s.side == Side::Left { 0.1 } else { 0.5 };
        let values = s.gvs.iter().map(|g| g.1).chain([s.gps]);
        chart
            .draw_series(values.enumerate().map(|(i, v)| {
                Rectangle::new(
                    [(i as f64 + off, 0.0), (i as f64 + off + 0.4, v)],
                    side_color(s.side).filled(),
                )
            }))
            .map_err(|x| fail(x.to_string()))?;
    }
    root.present().map_err(|x| fail(x.to_string()))
}
