//! The whole analysis of a trajectory ([`analyse`]) and the report folder
//! ([`write_report`]): `report.json`, CSV tables, PNG figures
//! ([`crate::plots`]), the exports ([`crate::export`], [`crate::opensim`])
//! and an `index.html` that shows them.

use crate::Side;
use crate::angles::{Angles, ClinicalRig, Variable};
use crate::cycles::{Cycle, INDEX_POINTS, PLOT_POINTS, mean_sd, normalise, segment_cycles};
use crate::error::AnalysisError;
use crate::events::{EventKind, EventOptions, GaitEvent, detect_events};
use crate::feet::foot_contacts;
use crate::gps::{Profile, profile};
use crate::kinetics::{SERIES, grf_percent_bw, inverse_dynamics};
use crate::muscles::{
    agreement, cost_of_transport, flags_of_windows, group_mean, group_units, on_flags, windows,
};
use crate::norms::{Band, Norms, ScalarNorm};
use crate::signatures::{FootStrike, Phases, Signature, signatures};
use crate::spatiotemporal::{FootKinematics, Spatiotemporal, spatiotemporal};
use crate::trajectory::{ContactTrack, Trajectory};
use serde::Serialize;
use skeleton::{Data, Model, forward_kinematics_positions};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// A cycle-normalised curve of one side: mean and SD over the side's cycles, on the 101-point grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Curve {
    /// Series name, e.g. `knee_flexion`, `grf_vertical`, `soleus`.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Side.
    pub side: Side,
    /// Mean over cycles.
    pub mean: Vec<f64>,
    /// SD over cycles.
    pub sd: Vec<f64>,
    /// Number of cycles.
    pub cycles: usize,
}

/// Simulated activation timing of one EMG-normed muscle and side.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EmgComparison {
    /// Muscle (group) as in the norms.
    pub muscle: String,
    /// Side.
    pub side: Side,
    /// Simulated on windows, percent of the cycle.
    pub simulated_on: Vec<[f64; 2]>,
    /// Normative EMG on windows.
    pub emg_on: Vec<[f64; 2]>,
    /// Percent of the cycle where simulated on/off matches the EMG.
    pub agreement: f64,
}

/// How a kinetic curve of one side compares with its normative band.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NormScore {
    /// Series name, e.g. `grf_vertical`.
    pub name: String,
    /// Side.
    pub side: Side,
    /// Pearson correlation of the mean curve with the normative mean over the cycle.
    pub correlation: f64,
    /// RMS over the cycle of (mean − normative mean), in units of the band's RMS SD.
    pub rms_in_sd: f64,
}

impl NormScore {
    /// The score of `curve` against `band` (same grid).
    fn of(curve: &Curve, band: &Band) -> NormScore {
        let n = curve.mean.len() as f64;
        let avg = |x: &[f64]| x.iter().sum::<f64>() / n;
        let (ma, mb) = (avg(&curve.mean), avg(&band.mean));
        let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
        for (a, b) in curve.mean.iter().zip(&band.mean) {
            sab += (a - ma) * (b - mb);
            saa += (a - ma) * (a - ma);
            sbb += (b - mb) * (b - mb);
        }
        let rms = |x: &mut dyn Iterator<Item = f64>| (x.map(|v| v * v).sum::<f64>() / n).sqrt();
        let deviation = rms(&mut curve.mean.iter().zip(&band.mean).map(|(a, b)| a - b));
        NormScore {
            name: curve.name.clone(),
            side: curve.side,
            correlation: sab / (saa * sbb).sqrt(),
            rms_in_sd: deviation / rms(&mut band.sd.iter().copied()),
        }
    }
}

/// Everything the report shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// Where the trajectory came from.
    pub source: String,
    /// Frames analysed.
    pub frames: usize,
    /// Duration, s.
    pub duration: f64,
    /// Body mass, kg.
    pub body_mass: f64,
    /// Gait events.
    pub events: Vec<GaitEvent>,
    /// Complete cycles.
    pub cycles: Vec<Cycle>,
    /// Mean toe-off per side, percent of the cycle.
    pub toe_off_percent: BTreeMap<String, f64>,
    /// Spatiotemporal table.
    pub spatiotemporal: Spatiotemporal,
    /// Spatiotemporal norms, by parameter.
    pub spatiotemporal_norms: BTreeMap<String, ScalarNorm>,
    /// Kinematic curves, degrees.
    pub kinematics: Vec<Curve>,
    /// GRF (% BW), joint moments (N·m/kg) and powers (W/kg).
    pub kinetics: Vec<Curve>,
    /// The kinetic curves with a normative band, scored against it.
    pub kinetics_scores: Vec<NormScore>,
    /// Activation per anatomical muscle (0–1).
    pub muscles: Vec<Curve>,
    /// Activation timing against EMG.
    pub emg: Vec<EmgComparison>,
    /// Clinical signatures beside their norms.
    pub signatures: Vec<Signature>,
    /// Which part of each foot meets the ground first.
    pub foot_strike: Vec<FootStrike>,
    /// Gait Profile Score.
    pub gps: Profile,
    /// Metabolic cost of transport, J/(kg·m), when metabolic power was recorded.
    pub cost_of_transport: Option<f64>,
    /// RMS over frames of the root residual force, % body weight (inverse-dynamics consistency).
    pub residual_force_rms: f64,
}

/// Per-frame foot kinematics: heels and foot progression.
struct Feet<'a> {
    time: &'a [f64],
    heel: [Vec<[f64; 3]>; 2],
    progression: [Vec<f64>; 2],
}

impl Feet<'_> {
    fn interp(&self, t: f64) -> (usize, f64) {
        let k = self
            .time
            .partition_point(|&x| x <= t)
            .clamp(1, self.time.len() - 1)
            - 1;
        (
            k,
            ((t - self.time[k]) / (self.time[k + 1] - self.time[k])).clamp(0.0, 1.0),
        )
    }
}

impl FootKinematics for Feet<'_> {
    fn heel(&self, side: Side, t: f64) -> [f64; 3] {
        let (k, s) = self.interp(t);
        let a = &self.heel[side.index()];
        std::array::from_fn(|i| a[k][i] + s * (a[k + 1][i] - a[k][i]))
    }

    fn mean_foot_progression(&self, side: Side, t0: f64, t1: f64) -> f64 {
        let p = &self.progression[side.index()];
        let inside: Vec<f64> = self
            .time
            .iter()
            .zip(p)
            .filter(|(t, _)| (t0..=t1).contains(*t))
            .map(|(_, v)| *v)
            .collect();
        if inside.is_empty() {
            p[self.interp(t0).0]
        } else {
            inside.iter().sum::<f64>() / inside.len() as f64
        }
    }
}

/// The contact tracks of `side`'s toe bodies: those below its talus, the talus itself left out.
fn toe_tracks<'a>(
    model: &Model,
    rig: &ClinicalRig,
    trajectory: &'a Trajectory,
    side: Side,
) -> Vec<&'a ContactTrack> {
    let talus = rig.foot(side);
    trajectory
        .contacts
        .iter()
        .filter(|c| {
            model
                .body_index(&c.body)
                .is_some_and(|b| b != talus && model.descends_from(b, talus))
        })
        .collect()
}

/// The forefoot's first load in `cycle`: the first frame from its initial
/// contact to its toe-off at which a toe body (`toes`) pushes on the ground,
/// % of the cycle after initial contact; `None` without toe bodies or such a frame.
fn forefoot_contact(trajectory: &Trajectory, toes: &[&ContactTrack], cycle: &Cycle) -> Option<f64> {
    let time = &trajectory.time;
    let k = (0..time.len())
        .skip_while(|&k| time[k] < cycle.start)
        .take_while(|&k| time[k] <= cycle.toe_off)
        .find(|&k| toes.iter().any(|c| c.force[k].y > 0.0))?;
    Some(100.0 * (time[k] - cycle.start) / (cycle.end - cycle.start))
}

/// The foot's length at the neutral pose, m: from its heel to the foremost
/// contact corner of the foot and its toes along the walking direction.
fn foot_length(model: &Model, rig: &ClinicalRig, side: Side) -> f64 {
    let mut data = Data::new(model);
    forward_kinematics_positions(model, &mut data, &model.neutral());
    let talus = rig.foot(side);
    let front = data
        .contact
        .points
        .iter()
        .filter(|p| model.descends_from(p.body, talus))
        .map(|p| data.pose[p.body].point_to_parent(p.local).z)
        .fold(f64::NEG_INFINITY, f64::max);
    let heel = data.pose[talus].point_to_parent(heel_point(model, talus)).z;
    front - heel
}

/// The heel of foot body `talus`, in its link frame: the mean of its
/// rearmost (smallest world z at the neutral pose) contact corners; the link origin without corners.
fn heel_point(model: &Model, talus: usize) -> glam::DVec3 {
    let mut data = Data::new(model);
    forward_kinematics_positions(model, &mut data, &model.neutral());
    let corners: Vec<glam::DVec3> = data
        .contact
        .points
        .iter()
        .filter(|p| p.body == talus)
        .map(|p| p.local)
        .collect();
    let rot = data.pose[talus].rot;
    let back = corners
        .iter()
        .map(|c| (rot * *c).z)
        .fold(f64::INFINITY, f64::min);
    let rear: Vec<&glam::DVec3> = corners
        .iter()
        .filter(|c| (rot * **c).z <= back + 1e-6)
        .collect();
    if rear.is_empty() {
        glam::DVec3::ZERO
    } else {
        rear.iter().fold(glam::DVec3::ZERO, |a, c| a + **c) / rear.len() as f64
    }
}

/// Leg length, m: height of the hip joint centres above the lowest contact point at the neutral pose.
fn leg_length(model: &Model, rig: &ClinicalRig) -> f64 {
    let mut data = Data::new(model);
    forward_kinematics_positions(model, &mut data, &model.neutral());
    let sole = data
        .contact
        .points
        .iter()
        .map(|p| data.pose[p.body].point_to_parent(p.local).y)
        .fold(f64::INFINITY, f64::min);
    let hip = Side::BOTH
        .iter()
        .map(|&s| data.pose[rig.leg(s)[0]].pos.y)
        .sum::<f64>()
        / 2.0;
    hip - sole
}

/// Mean and SD over the cycles of `side` of per-frame `series`, on `points` points.
fn cycle_curve(
    time: &[f64],
    series: &[f64],
    cycles: &[&Cycle],
    points: usize,
) -> Result<(Vec<f64>, Vec<f64>), AnalysisError> {
    let curves: Vec<Vec<f64>> = cycles
        .iter()
        .map(|c| normalise(time, series, c.start, c.end, points))
        .collect::<Result<_, _>>()?;
    Ok(mean_sd(&curves))
}

/// Analyses `trajectory` of `model` against `norms`; `source` labels it.
pub fn analyse(
    model: &Model,
    trajectory: &Trajectory,
    norms: &Norms,
    source: &str,
) -> Result<Analysis, AnalysisError> {
    trajectory.validate(model, source)?;
    let rig = ClinicalRig::new(model)?;
    let time = &trajectory.time;
    let feet = foot_contacts(model, &rig, trajectory)?;
    let vertical = [
        feet[0].force.iter().map(|f| f.y).collect(),
        feet[1].force.iter().map(|f| f.y).collect(),
    ];
    let events = detect_events(time, &vertical, EventOptions::default());
    let cycles = segment_cycles(&events);
    let side_cycles = |s: Side| -> Vec<&Cycle> { cycles.iter().filter(|c| c.side == s).collect() };
    if Side::BOTH.iter().all(|&s| side_cycles(s).is_empty()) {
        return Err(AnalysisError::Input(format!(
            "{source}: no complete gait cycle in {:.2} s ({} events)",
            trajectory.duration(),
            events.len()
        )));
    }
    // Per-frame kinematics.
    let mut data = Data::new(model);
    let mut angles: Vec<[Angles; 2]> = Vec::with_capacity(trajectory.len());
    let heels = Side::BOTH.map(|s| heel_point(model, rig.foot(s)));
    let mut heel = [vec![], vec![]];
    let mut foot_axis = [vec![], vec![]];
    for q in &trajectory.q {
        angles.push(rig.angles_at(model, &mut data, q));
        for s in Side::BOTH {
            heel[s.index()].push(
                data.pose[rig.foot(s)]
                    .point_to_parent(heels[s.index()])
                    .to_array(),
            );
            foot_axis[s.index()].push(rig.foot_axis(&data, s));
        }
    }
    let per_side = |v: Variable, s: Side| -> Vec<f64> {
        angles.iter().map(|a| a[s.index()][v.index()]).collect()
    };
    let progression = Side::BOTH.map(|s| per_side(Variable::FootProgression, s));
    let foot_kin = Feet {
        time,
        heel,
        progression,
    };
    let table = spatiotemporal(
        &cycles,
        &foot_kin,
        model.gravity.length(),
        leg_length(model, &rig),
    )?;

    let mut kinematics = Vec::new();
    let mut gps_cycles: [Vec<[Vec<f64>; 9]>; 2] = [vec![], vec![]];
    let mut toe_off_percent = BTreeMap::new();
    let mut phases = [None; 2];
    for s in Side::BOTH {
        let cs = side_cycles(s);
        if cs.is_empty() {
            continue;
        }
        let mean_percent = |t: fn(&Cycle) -> f64| {
            cs.iter().map(|c| c.percent(t(c))).sum::<f64>() / cs.len() as f64
        };
        let side_phases = Phases {
            toe_off: mean_percent(|c| c.toe_off),
            single_stance: (
                mean_percent(|c| c.opposite_toe_off),
                mean_percent(|c| c.opposite_contact),
            ),
        };
        toe_off_percent.insert(s.name().to_string(), side_phases.toe_off);
        phases[s.index()] = Some(side_phases);
        for v in Variable::ALL {
            let (mean, sd) = cycle_curve(time, &per_side(v, s), &cs, PLOT_POINTS)?;
            kinematics.push(Curve {
                name: v.name().to_string(),
                unit: "deg".into(),
                side: s,
                mean,
                sd,
                cycles: cs.len(),
            });
        }
        let gps_series: Vec<Vec<f64>> = Variable::GPS.iter().map(|&v| per_side(v, s)).collect();
        for c in &cs {
            let curves: Vec<Vec<f64>> = gps_series
                .iter()
                .map(|x| normalise(time, x, c.start, c.end, INDEX_POINTS))
                .collect::<Result<_, _>>()?;
            gps_cycles[s.index()].push(
                curves
                    .try_into()
                    .map_err(|_| AnalysisError::Input("GPS curves".into()))?,
            );
        }
    }
    let gps = profile(&gps_cycles, norms)?;
    let signatures = signatures(&kinematics, phases, norms);
    let foot_strike = Side::BOTH
        .into_iter()
        .filter_map(|s| {
            let length = foot_length(model, &rig, s);
            let fractions: Vec<f64> = events
                .iter()
                .filter(|e| e.side == s && e.kind == EventKind::InitialContact)
                .filter_map(|e| {
                    let k = (0..time.len())
                        .find(|&k| time[k] >= e.time && feet[s.index()].force[k].y > 0.0)?;
                    let heel = glam::DVec3::from_array(foot_kin.heel[s.index()][k]);
                    let forward = (feet[s.index()].cop[k] - heel).dot(foot_axis[s.index()][k]);
                    Some(forward / length)
                })
                .collect();
            let toes = toe_tracks(model, &rig, trajectory, s);
            let forefoot: Vec<f64> = side_cycles(s)
                .iter()
                .filter_map(|c| forefoot_contact(trajectory, &toes, c))
                .collect();
            let norm = norms.event("forefoot_contact").map(|e| (e.from, e.to));
            FootStrike::of(s, &fractions, &forefoot, norm)
        })
        .collect();

    let kin = inverse_dynamics(model, &rig, trajectory)?;
    let mut kinetics = Vec::new();
    for s in Side::BOTH {
        let cs = side_cycles(s);
        if cs.is_empty() {
            continue;
        }
        let grf = grf_percent_bw(model, s, &feet[s.index()].force);
        for (i, name) in ["grf_anterior", "grf_vertical", "grf_medial"]
            .iter()
            .enumerate()
        {
            let series: Vec<f64> = grf.iter().map(|g| g[i]).collect();
            let (mean, sd) = cycle_curve(time, &series, &cs, PLOT_POINTS)?;
            kinetics.push(Curve {
                name: name.to_string(),
                unit: "% BW".into(),
                side: s,
                mean,
                sd,
                cycles: cs.len(),
            });
        }
        for (name, series) in SERIES.iter().zip(kin.sides[s.index()].series()) {
            let (mean, sd) = cycle_curve(time, series, &cs, PLOT_POINTS)?;
            let unit = if name.ends_with("power") {
                "W/kg"
            } else {
                "N·m/kg"
            };
            kinetics.push(Curve {
                name: name.to_string(),
                unit: unit.into(),
                side: s,
                mean,
                sd,
                cycles: cs.len(),
            });
        }
    }

    let kinetics_scores = kinetics
        .iter()
        .filter_map(|c| {
            norms
                .kinetic_band(&c.name, PLOT_POINTS)
                .map(|b| NormScore::of(c, &b))
        })
        .collect();

    let (mut muscles, mut emg) = (Vec::new(), Vec::new());
    if let Some(m) = &trajectory.muscles {
        let groups = group_units(&m.names);
        for g in &groups {
            let cs = side_cycles(g.side);
            if cs.is_empty() {
                continue;
            }
            let (mean, sd) =
                cycle_curve(time, &group_mean(&m.activation, &g.units), &cs, PLOT_POINTS)?;
            muscles.push(Curve {
                name: g.muscle.clone(),
                unit: "1".into(),
                side: g.side,
                mean,
                sd,
                cycles: cs.len(),
            });
        }
        for e in &norms.file.emg {
            for s in Side::BOTH {
                let cs = side_cycles(s);
                let units: Vec<usize> = groups
                    .iter()
                    .filter(|g| g.side == s && e.model_muscles.contains(&g.muscle))
                    .flat_map(|g| g.units.iter().copied())
                    .collect();
                if cs.is_empty() || units.is_empty() {
                    continue;
                }
                let (mean, _) =
                    cycle_curve(time, &group_mean(&m.activation, &units), &cs, PLOT_POINTS)?;
                let sim = on_flags(&mean);
                let reference = flags_of_windows(&e.on, PLOT_POINTS);
                emg.push(EmgComparison {
                    muscle: e.muscle.clone(),
                    side: s,
                    simulated_on: windows(&sim),
                    emg_on: e.on.clone(),
                    agreement: agreement(&sim, &reference),
                });
            }
        }
    }
    let cost = trajectory.metabolic_power.as_ref().and_then(|p| {
        let (first, last) = (
            cycles.iter().map(|c| c.start).fold(f64::INFINITY, f64::min),
            cycles
                .iter()
                .map(|c| c.end)
                .fold(f64::NEG_INFINITY, f64::max),
        );
        let idx: Vec<usize> = (0..time.len())
            .filter(|&k| (first..=last).contains(&time[k]))
            .collect();
        let (a, b) = (*idx.first()?, *idx.last()?);
        cost_of_transport(
            &time[a..=b],
            &p[a..=b],
            model.total_mass(),
            trajectory.q[b][2] - trajectory.q[a][2],
        )
    });
    let residual_force_rms = (kin.residual_force.iter().map(|r| r * r).sum::<f64>()
        / kin.residual_force.len() as f64)
        .sqrt();
    Ok(Analysis {
        source: source.to_string(),
        frames: trajectory.len(),
        duration: trajectory.duration(),
        body_mass: model.total_mass(),
        events,
        cycles,
        toe_off_percent,
        spatiotemporal: table,
        spatiotemporal_norms: norms.file.spatiotemporal.clone(),
        kinematics,
        kinetics,
        kinetics_scores,
        muscles,
        emg,
        signatures,
        foot_strike,
        gps,
        cost_of_transport: cost,
        residual_force_rms,
    })
}

impl Analysis {
    /// The curve `name` of `side`, searched in kinematics, kinetics and muscles.
    pub fn curve(&self, name: &str, side: Side) -> Option<&Curve> {
        self.kinematics
            .iter()
            .chain(&self.kinetics)
            .chain(&self.muscles)
            .find(|c| c.name == name && c.side == side)
    }
}

/// One CSV of curves: `percent`, then `<name>_<side>_mean,<name>_<side>_sd` per curve.
fn curves_csv(curves: &[Curve]) -> String {
    let mut s = String::from("percent");
    for c in curves {
        let _ = write!(s, ",{0}_{1}_mean,{0}_{1}_sd", c.name, c.side.name());
    }
    s.push('\n');
    for k in 0..PLOT_POINTS {
        let _ = write!(s, "{}", k);
        for c in curves {
            let _ = write!(s, ",{},{}", c.mean[k], c.sd[k]);
        }
        s.push('\n');
    }
    s
}

fn spatiotemporal_csv(a: &Analysis) -> String {
    let mut s = String::from(
        "parameter,unit,left_mean,left_sd,right_mean,right_sd,mean,sd,symmetry_index_percent,norm_mean,norm_sd\n",
    );
    let cell = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for r in &a.spatiotemporal.rows {
        let n = a.spatiotemporal_norms.get(&r.name);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.name,
            r.unit,
            cell(r.left.map(|x| x.mean)),
            cell(r.left.map(|x| x.sd)),
            cell(r.right.map(|x| x.mean)),
            cell(r.right.map(|x| x.sd)),
            cell(r.both.map(|x| x.mean)),
            cell(r.both.map(|x| x.sd)),
            cell(r.symmetry_index),
            cell(n.map(|n| n.mean)),
            cell(n.map(|n| n.sd)),
        );
    }
    s
}

/// Writes the report folder `dir` (created) for `analysis` of `trajectory` on `model`.
pub fn write_report(
    analysis: &Analysis,
    model: &Model,
    trajectory: &Trajectory,
    norms: &Norms,
    dir: &Path,
) -> Result<(), AnalysisError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| AnalysisError::file(dir.display(), format!("cannot create: {e}")))?;
    let write = |name: &str, bytes: &[u8]| crate::output::write_atomically(&dir.join(name), bytes);
    let json = serde_json::to_string_pretty(analysis)
        .map_err(|e| AnalysisError::file(dir.join("report.json").display(), e.to_string()))?;
    write("report.json", json.as_bytes())?;
    write(
        "spatiotemporal.csv",
        spatiotemporal_csv(analysis).as_bytes(),
    )?;
    write(
        "kinematics.csv",
        curves_csv(&analysis.kinematics).as_bytes(),
    )?;
    write("kinetics.csv", curves_csv(&analysis.kinetics).as_bytes())?;
    if !analysis.muscles.is_empty() {
        write("muscles.csv", curves_csv(&analysis.muscles).as_bytes())?;
    }
    let mut events = String::from("time,side,event\n");
    for e in &analysis.events {
        let _ = writeln!(
            events,
            "{},{},{}",
            e.time,
            e.side.name(),
            if e.kind == EventKind::InitialContact {
                "initial_contact"
            } else {
                "toe_off"
            }
        );
    }
    write("events.csv", events.as_bytes())?;
    let figures = crate::plots::write_figures(analysis, norms, dir)?;
    let exports = crate::export::write_exports(model, trajectory, dir)?;
    write(
        "index.html",
        index_html(analysis, &figures, &exports).as_bytes(),
    )
}

fn index_html(a: &Analysis, figures: &[String], exports: &[String]) -> String {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Gait report</title>\n<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}th{background:#eee}img{max-width:100%}</style></head><body>\n",
    );
    let _ = writeln!(
        h,
        "<h1>Gait report</h1>\n<p>{} — {} frames, {:.2} s, body mass {:.1} kg, {} cycles. Left red, right green; grey: normative mean ± 1 SD.</p>",
        html(&a.source),
        a.frames,
        a.duration,
        a.body_mass,
        a.cycles.len()
    );
    let _ = writeln!(
        h,
        "<h2>Gait Profile Score</h2><p>overall {:.2}°",
        a.gps.overall
    );
    for s in &a.gps.sides {
        let _ = write!(h, "; {} {:.2}°", s.side.name(), s.gps);
    }
    h.push_str("</p>\n<h2>Spatiotemporal parameters</h2>\n<table><tr><th>parameter</th><th>unit</th><th>left</th><th>right</th><th>mean ± SD</th><th>SI %</th><th>norm</th></tr>\n");
    let f = |x: Option<crate::spatiotemporal::Stat>| {
        x.map_or("–".to_string(), |s| format!("{:.3}", s.mean))
    };
    for r in &a.spatiotemporal.rows {
        let both = r.both.map_or("–".to_string(), |s| {
            format!("{:.3} ± {:.3}", s.mean, s.sd)
        });
        let norm = a
            .spatiotemporal_norms
            .get(&r.name)
            .map_or("–".to_string(), |n| format!("{} ± {}", n.mean, n.sd));
        let si = r
            .symmetry_index
            .map_or("–".to_string(), |x| format!("{x:.1}"));
        let _ = writeln!(
            h,
            "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{both}</td><td>{si}</td><td>{norm}</td></tr>",
            r.name,
            html(&r.unit),
            f(r.left),
            f(r.right)
        );
    }
    h.push_str("</table>\n");
    if !a.signatures.is_empty() {
        h.push_str("<h2>Clinical signatures</h2>\n<table><tr><th>signature</th><th>unit</th><th>side</th><th>simulated</th><th>norm</th></tr>\n");
        for g in &a.signatures {
            let norm = g.norm.map_or("–".to_string(), |(m, sd)| match sd {
                Some(sd) => format!("{m:.1} ± {sd:.1}"),
                None => format!("{m:.1}"),
            });
            let _ = writeln!(
                h,
                "<tr><th>{}</th><td>{}</td><td>{}</td><td>{:.1}</td><td>{norm}</td></tr>",
                g.name,
                html(g.unit),
                g.side.map_or("both", |s| s.name()),
                g.value
            );
        }
        h.push_str("</table>\n<p>First contact (initial contacts by the part of the foot under the centre of pressure; healthy: the heel):");
        for f in &a.foot_strike {
            let _ = write!(
                h,
                " {} heel {}, midfoot {}, forefoot {} (mean {:.2} of the foot's length);",
                f.side.name(),
                f.heel,
                f.midfoot,
                f.forefoot,
                f.mean_fraction
            );
        }
        h.push_str("</p>\n<p>Forefoot contact (the toes' first load, % of the cycle after initial contact):");
        for f in &a.foot_strike {
            let value = f
                .forefoot_contact
                .map_or("none".into(), |p| format!("{p:.1}"));
            let norm = f.forefoot_contact_norm.map_or(String::new(), |(a, b)| {
                format!(" (healthy foot flat {a:.0}–{b:.0})")
            });
            let _ = write!(h, " {} {value}{norm};", f.side.name());
        }
        h.push_str("</p>\n");
    }
    if !a.kinetics_scores.is_empty() {
        h.push_str("<h2>Kinetics against the norms</h2>\n<table><tr><th>series</th><th>side</th><th>correlation</th><th>RMS deviation, band SDs</th></tr>\n");
        for k in &a.kinetics_scores {
            let _ = writeln!(
                h,
                "<tr><th>{}</th><td>{}</td><td>{:.3}</td><td>{:.2}</td></tr>",
                k.name,
                k.side.name(),
                k.correlation,
                k.rms_in_sd
            );
        }
        h.push_str("</table>\n");
    }
    if let Some(c) = a.cost_of_transport {
        let _ = writeln!(h, "<p>Metabolic cost of transport: {c:.2} J/(kg·m).</p>");
    }
    let _ = writeln!(
        h,
        "<p>Inverse-dynamics root residual force: {:.1} % BW RMS.</p>",
        a.residual_force_rms
    );
    for fig in figures {
        let _ = writeln!(
            h,
            "<h2>{}</h2><img src=\"{fig}\" alt=\"{fig}\">",
            fig.trim_end_matches(".png").replace('_', " ")
        );
    }
    h.push_str("<h2>Files</h2><ul>");
    let tables = [
        "report.json",
        "spatiotemporal.csv",
        "kinematics.csv",
        "kinetics.csv",
        "muscles.csv",
        "events.csv",
    ];
    for f in tables
        .iter()
        .filter(|f| **f != "muscles.csv" || !a.muscles.is_empty())
        .map(|s| s.to_string())
        .chain(exports.iter().cloned())
    {
        let _ = write!(h, "<li><a href=\"{f}\">{f}</a></li>");
    }
    h.push_str("</ul></body></html>\n");
    h
}

fn html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn the_forefoot_contact_is_the_toes_first_load_after_initial_contact() {
        // 1 s cycle at 100 frames/s; the toes push from 0.12 s, leave at 0.5 s, push again at 1.05 s.
        let time: Vec<f64> = (0..120).map(|k| k as f64 / 100.0).collect();
        let force = time
            .iter()
            .map(|&t| {
                let on = (0.12..0.5).contains(&t) || t >= 1.05;
                DVec3::new(0.0, if on { 50.0 } else { 0.0 }, 0.0)
            })
            .collect();
        let toes = ContactTrack {
            body: "FootThumbR".into(),
            force,
            cop: vec![DVec3::ZERO; time.len()],
        };
        let trajectory = Trajectory {
            phase: vec![0.0; time.len()],
            cycle: vec![0; time.len()],
            q: vec![],
            contacts: vec![],
            muscles: None,
            metabolic_power: None,
            time,
        };
        let cycle = |start: f64, toe_off: f64| Cycle {
            side: Side::Right,
            start,
            opposite_toe_off: start + 0.1,
            opposite_contact: start + 0.5,
            toe_off,
            end: start + 1.0,
        };
        let p = forefoot_contact(&trajectory, &[&toes], &cycle(0.0, 0.6)).unwrap();
        assert!((p - 12.0).abs() < 1e-9, "{p}");
        // No toe load before this cycle's toe-off: none.
        assert_eq!(
            forefoot_contact(&trajectory, &[&toes], &cycle(0.55, 0.9)),
            None
        );
        assert_eq!(forefoot_contact(&trajectory, &[], &cycle(0.0, 0.6)), None);
    }
}
