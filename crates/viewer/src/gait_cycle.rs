//! Live gait-cycle curves with `gait_analysis`: gait events detected on
//! each snapshot's vertical foot forces ([`EventDetector`]), strides cut
//! from initial contact to the next ipsilateral one ([`CycleTracker`]), the
//! clinical angles of the last complete stride of each side resampled over
//! 0–100 % ([`normalise`]), with the vertical ground force of each foot,
//! and the normative mean ± SD of `assets/gait_norms.json`
//! ([`Norms::band`], [`Norms::kinetic_band`]) on the same grid.

use crate::error::ViewerError;
use crate::snapshot::Snapshot;
use gait_analysis::Side;
use gait_analysis::angles::Variable;
use gait_analysis::cycles::{CycleTracker, PLOT_POINTS, normalise};
use gait_analysis::events::{EventDetector, EventKind, EventOptions};
use gait_analysis::norms::{Band, Norms};

/// A series plotted over the cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Series {
    /// A clinical angle, degrees (conventions of `gait_analysis::angles`).
    Angle(Variable),
    /// The foot's vertical ground force, % body weight.
    VerticalGrf,
}

impl Series {
    /// Plot title with the unit.
    pub fn title(self) -> String {
        match self {
            Series::Angle(v) => format!("{} (°)", v.label()),
            Series::VerticalGrf => "Vertical ground force (% BW)".into(),
        }
    }
}

/// The series plotted over the cycle.
pub const SERIES: [Series; 5] = [
    Series::Angle(Variable::HipFlexion),
    Series::Angle(Variable::KneeFlexion),
    Series::Angle(Variable::AnkleDorsiflexion),
    Series::Angle(Variable::PelvisTilt),
    Series::VerticalGrf,
];

/// Longest history kept while no stride completes (standing, falling), s.
const MAX_HISTORY: f64 = 10.0;

/// Strides of both sides as they complete, and the normative bands.
#[derive(Clone, Debug)]
pub struct GaitCycles {
    detector: EventDetector,
    tracker: CycleTracker,
    /// Sample times, s.
    times: Vec<f64>,
    /// Per side, per entry of [`SERIES`]: the samples.
    values: [[Vec<f64>; SERIES.len()]; 2],
    /// Latest initial contact per side, s.
    last_contact: [Option<f64>; 2],
    /// Per side: the last complete stride, [`PLOT_POINTS`] samples per variable.
    last: [Option<[Vec<f64>; SERIES.len()]>; 2],
    /// Completed strides per side.
    pub completed: [usize; 2],
    bands: Vec<Band>,
}

impl GaitCycles {
    /// Empty, with the normative bands of `norms` (errors name a curve the file lacks).
    pub fn new(norms: &Norms) -> Result<GaitCycles, ViewerError> {
        let bands = SERIES
            .iter()
            .map(|&series| {
                let (band, name) = match series {
                    Series::Angle(v) => (norms.band(v, PLOT_POINTS), v.name()),
                    Series::VerticalGrf => (
                        norms.kinetic_band("grf_vertical", PLOT_POINTS),
                        "grf_vertical",
                    ),
                };
                band.ok_or(ViewerError::NoNormCurve(name))
            })
            .collect::<Result<_, _>>()?;
        Ok(GaitCycles::with_bands(bands))
    }

    /// Files a snapshot (times must increase; see [`GaitCycles::clear`]).
    pub fn push(&mut self, s: &Snapshot) {
        self.times.push(s.time);
        let weight = s.mass * skeleton::model::STANDARD_GRAVITY;
        for side in Side::BOTH {
            let i = side.index();
            for (k, series) in SERIES.iter().enumerate() {
                self.values[i][k].push(match series {
                    Series::Angle(v) => s.angles[i][v.index()],
                    Series::VerticalGrf => 100.0 * s.vertical_force[i] / weight,
                });
            }
        }
        for event in self.detector.push(s.time, s.vertical_force) {
            if event.kind == EventKind::InitialContact {
                self.last_contact[event.side.index()] = Some(event.time);
            }
            if let Some(cycle) = self.tracker.push(event) {
                let side = cycle.side.index();
                let curves: Result<Vec<Vec<f64>>, _> = self.values[side]
                    .iter()
                    .map(|v| normalise(&self.times, v, cycle.start, cycle.end, PLOT_POINTS))
                    .collect();
                // A stride that started before the kept history (after trimming) cannot be resampled and is skipped.
                if let Ok(c) = curves
                    && let Ok(c) = <[Vec<f64>; SERIES.len()]>::try_from(c)
                {
                    self.last[side] = Some(c);
                    self.completed[side] += 1;
                }
            }
        }
        self.trim(s.time);
    }

    /// Drops samples no open stride needs: before the older of the two
    /// latest initial contacts (keeping one sample before it), and beyond [`MAX_HISTORY`].
    fn trim(&mut self, now: f64) {
        let open = match self.last_contact {
            [Some(a), Some(b)] => a.min(b),
            _ => f64::NEG_INFINITY,
        };
        let from = open.max(now - MAX_HISTORY);
        let k = self.times.partition_point(|&t| t < from).saturating_sub(1);
        if k > 0 {
            self.times.drain(..k);
            for v in self.values.iter_mut().flatten() {
                v.drain(..k);
            }
        }
    }

    /// Forgets all strides (after a reset or a condition change that restarts).
    pub fn clear(&mut self) {
        *self = GaitCycles::with_bands(std::mem::take(&mut self.bands));
    }

    fn with_bands(bands: Vec<Band>) -> GaitCycles {
        GaitCycles {
            detector: EventDetector::new(EventOptions::default()),
            tracker: CycleTracker::new(),
            times: vec![],
            values: Default::default(),
            last_contact: [None; 2],
            last: [None, None],
            completed: [0; 2],
            bands,
        }
    }

    /// Points (percent, value) of `SERIES[k]` over the last complete stride of `side`; empty before one.
    pub fn curve(&self, k: usize, side: Side) -> Vec<[f64; 2]> {
        self.last[side.index()].as_ref().map_or_else(Vec::new, |c| {
            c[k].iter()
                .enumerate()
                .map(|(i, &y)| [percent(i), y])
                .collect()
        })
    }

    /// The normative band of `SERIES[k]` on the [`PLOT_POINTS`] grid.
    pub fn band(&self, k: usize) -> &Band {
        &self.bands[k]
    }
}

/// Percent of the cycle at grid point `i` of [`PLOT_POINTS`].
pub fn percent(i: usize) -> f64 {
    100.0 * i as f64 / (PLOT_POINTS - 1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::Simulation;

    /// Reference playback of the healthy model for `seconds`, every snapshot filed.
    fn playback(seconds: f64) -> (Simulation, GaitCycles) {
        let a = anatomy::Anatomy::shipped().unwrap();
        let c = csn_runtime::Conditions::healthy(a.units.len());
        let mut sim = Simulation::new(a, c, csn_runtime::Actuation::Muscles).unwrap();
        let mut cycles = GaitCycles::new(&Norms::shipped().unwrap()).unwrap();
        while sim.time() < seconds {
            sim.advance().unwrap();
            cycles.push(&sim.snapshot(1.0, 1.0));
        }
        (sim, cycles)
    }

    #[test]
    fn playback_strides_come_from_the_contact_events_and_follow_the_norms() {
        let (sim, cycles) = playback(4.0);
        let period = sim.env().reference().unwrap().period();
        // Strides complete once the first initial contact after the start has a successor.
        let expected = (4.0 / period).floor() as usize - 1;
        for side in 0..2 {
            assert!(
                cycles.completed[side] >= expected,
                "side {side}: {} strides in 4 s of a {period:.2} s cycle",
                cycles.completed[side]
            );
        }
        for side in Side::BOTH {
            let knee = cycles.curve(1, side);
            assert_eq!(knee.len(), PLOT_POINTS);
            assert_eq!((knee[0][0], knee[PLOT_POINTS - 1][0]), (0.0, 100.0));
            // Peak swing knee flexion of the reference gait lies in the second half of the stride, near the norm's peak.
            let band = cycles.band(1);
            let (i_peak, _) = knee
                .iter()
                .enumerate()
                .max_by(|a, b| a.1[1].total_cmp(&b.1[1]))
                .unwrap();
            let (i_norm, _) = band
                .mean
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap();
            assert!(
                i_peak.abs_diff(i_norm) <= 10,
                "{side:?}: knee peak at {i_peak} %, norm at {i_norm} %"
            );
            let rms = (knee
                .iter()
                .zip(&band.mean)
                .map(|(k, m)| (k[1] - m).powi(2))
                .sum::<f64>()
                / PLOT_POINTS as f64)
                .sqrt();
            assert!(rms < 10.0, "{side:?}: knee RMS {rms:.1}° from the norm");
        }
        // In reference playback the feet share the body weight: a foot alone in stance carries all of it.
        let grf = SERIES
            .iter()
            .position(|&s| s == Series::VerticalGrf)
            .unwrap();
        for side in Side::BOTH {
            let peak = cycles
                .curve(grf, side)
                .iter()
                .map(|p| p[1])
                .fold(0.0, f64::max);
            assert!(
                (99.0..=101.0).contains(&peak),
                "{side:?}: vertical GRF peak {peak:.1} % BW"
            );
        }
        let mut cleared = cycles.clone();
        cleared.clear();
        assert_eq!(cleared.completed, [0, 0]);
        assert!(cleared.curve(0, Side::Left).is_empty());
        assert_eq!(cleared.band(0), cycles.band(0));
    }

    #[test]
    fn the_run_exports_a_report_folder_with_bvh_and_gltf() {
        let (sim, _) = playback(3.0);
        let dir = std::env::temp_dir().join(format!("viewer-export-{}", std::process::id()));
        sim.export(&dir, &Norms::shipped().unwrap()).unwrap();
        for f in [
            "index.html",
            "report.json",
            "kinematics.csv",
            "events.csv",
            "motion.bvh",
            "motion.glb",
        ] {
            assert!(
                std::fs::metadata(dir.join(f)).is_ok_and(|m| m.len() > 0),
                "{f} missing"
            );
        }
        let glb = std::fs::read(dir.join("motion.glb")).unwrap();
        assert_eq!(&glb[..4], b"glTF");
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap())
                .unwrap();
        assert!(
            report["cycles"].as_array().is_some_and(|c| !c.is_empty()),
            "no cycles in the report"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
