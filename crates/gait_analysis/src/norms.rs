//! The normative reference: mean ± SD curves of the kinematic variables,
//! spatiotemporal norms and EMG on/off windows, from the shipped
//! `assets/gait_norms.json` (sources cited in the file) or any file of the
//! same format:
//!
//! ```json
//! { "format": "gaitnet-gait-norms", "version": 1, "description": "…", "sources": { "key": "citation" },
//!   "kinematics": { "knee_flexion": { "sources": ["key"], "knots": [[percent, mean_deg, sd_deg], …] } },
//!   "spatiotemporal": { "speed": { "mean": 1.37, "sd": 0.14, "unit": "m/s", "source": "key" } },
//!   "emg": [ { "muscle": "soleus", "model_muscles": ["soleus"], "on": [[7, 52]], "phases": "…", "source": "key" } ],
//!   "kinetics": { "grf_vertical": { "unit": "% BW", "source": "key", "convention": "…",
//!                                   "knots": [[percent, mean, sd], …] } } }
//! ```
//! Kinematic curves are periodic cubic splines through the knots (percent
//! strictly increasing in [0, 100)), the SD likewise; the nine GPS variables
//! are required. Kinetic curves (optional; the series of
//! [`KINETIC_SERIES`], in its units) are interpolated linearly between their
//! knots, periodically, as a ground force that is zero through swing would
//! ring under a spline; their SD may be 0 (swing).

use crate::angles::Variable;
use crate::error::AnalysisError;
use motion::reference_gait::PeriodicSpline;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Identifier in the `format` field.
pub const FORMAT: &str = "gaitnet-gait-norms";

/// Path of the shipped file, `assets/gait_norms.json` in the source checkout.
pub fn shipped_norms_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/gait_norms.json")
}

/// The shipped norms' text, built into the binaries from `assets/gait_norms.json`.
pub const SHIPPED_NORMS_JSON: &str = include_str!("../../../assets/gait_norms.json");

/// One normative curve in the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveEntry {
    /// Keys into `sources`.
    pub sources: Vec<String>,
    /// `[percent of cycle, mean, sd]`, degrees.
    pub knots: Vec<[f64; 3]>,
}

/// One spatiotemporal norm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScalarNorm {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (see the file's description for how it was set).
    pub sd: f64,
    /// Unit.
    pub unit: String,
    /// Source key, with a note.
    pub source: String,
}

/// EMG on windows of one muscle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmgNorm {
    /// Muscle (group) name.
    pub muscle: String,
    /// Anatomical muscle names of the model that make it up (see [`crate::muscles`]).
    pub model_muscles: Vec<String>,
    /// On windows `[from, to]`, percent of the cycle.
    pub on: Vec<[f64; 2]>,
    /// The gait phases the windows stand for.
    pub phases: String,
    /// Source key.
    pub source: String,
}

/// One normative kinetic curve in the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KineticEntry {
    /// Unit, as the report gives the series (`% BW`, `N·m/kg`, `W/kg`).
    pub unit: String,
    /// Key into `sources`.
    pub source: String,
    /// Sign convention and how the source's numbers were brought to it.
    pub convention: String,
    /// `[percent of cycle, mean, sd]`.
    pub knots: Vec<[f64; 3]>,
}

/// The normative window of a gait event, percent of the cycle after initial contact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventNorm {
    /// Earliest healthy timing, % of the cycle.
    pub from: f64,
    /// Latest healthy timing, % of the cycle.
    pub to: f64,
    /// Source key, with a note.
    pub source: String,
}

/// The gait events a norms file may time ([`NormsFile::events`]).
pub const EVENT_NORMS: [&str; 1] = ["forefoot_contact"];

/// The kinetic series of the report with their units: ground force per foot,
/// joint moments and powers per side.
pub const KINETIC_SERIES: [(&str, &str); 10] = [
    ("grf_anterior", "% BW"),
    ("grf_vertical", "% BW"),
    ("grf_medial", "% BW"),
    ("hip_extensor_moment", "N·m/kg"),
    ("hip_abductor_moment", "N·m/kg"),
    ("knee_extensor_moment", "N·m/kg"),
    ("ankle_plantarflexor_moment", "N·m/kg"),
    ("hip_power", "W/kg"),
    ("knee_power", "W/kg"),
    ("ankle_power", "W/kg"),
];

/// The file's top level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormsFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Version, 1.
    pub version: u32,
    /// How the data were authored.
    pub description: String,
    /// Citations by key.
    pub sources: BTreeMap<String, String>,
    /// Curves by variable name ([`Variable::name`]).
    pub kinematics: BTreeMap<String, CurveEntry>,
    /// Spatiotemporal norms by parameter name ([`crate::spatiotemporal::PARAMETERS`]).
    pub spatiotemporal: BTreeMap<String, ScalarNorm>,
    /// EMG timing.
    pub emg: Vec<EmgNorm>,
    /// Kinetic curves by series name ([`KINETIC_SERIES`]; absent: none).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub kinetics: BTreeMap<String, KineticEntry>,
    /// Event timing windows by event name ([`EVENT_NORMS`]; absent: none).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub events: BTreeMap<String, EventNorm>,
}

/// A normative mean ± SD on a cycle grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Band {
    /// Mean, per grid point.
    pub mean: Vec<f64>,
    /// Standard deviation, per grid point.
    pub sd: Vec<f64>,
}

/// The loaded normative reference.
#[derive(Clone, Debug)]
pub struct Norms {
    /// The file's content.
    pub file: NormsFile,
    curves: BTreeMap<Variable, (PeriodicSpline, PeriodicSpline)>,
}

/// Periodic linear interpolation of knots `[percent, mean, sd]` at `percent` in [0, 100].
fn interpolate(knots: &[[f64; 3]], percent: f64) -> (f64, f64) {
    let n = knots.len();
    let next = knots.iter().position(|k| k[0] > percent).unwrap_or(n);
    let (a, b) = match next {
        0 => (knots[n - 1], knots[0]),
        k if k == n => (knots[n - 1], knots[0]),
        k => (knots[k - 1], knots[k]),
    };
    // The span from a to b, wrapping through 100 % when b comes first.
    let span = (b[0] - a[0]).rem_euclid(100.0);
    let t = if span > 0.0 {
        (percent - a[0]).rem_euclid(100.0) / span
    } else {
        0.0
    };
    (a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]))
}

impl Norms {
    /// The shipped reference ([`SHIPPED_NORMS_JSON`], built in).
    pub fn shipped() -> Result<Norms, AnalysisError> {
        Norms::parse(
            SHIPPED_NORMS_JSON,
            &shipped_norms_path().display().to_string(),
        )
    }

    /// Loads a norms file.
    pub fn load(path: &Path) -> Result<Norms, AnalysisError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| AnalysisError::file(path.display(), format!("cannot read: {e}")))?;
        Norms::parse(&text, &path.display().to_string())
    }

    /// Parses and checks norms text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Norms, AnalysisError> {
        let f: NormsFile = serde_json::from_str(text)
            .map_err(|e| AnalysisError::file(file, format!("invalid norms file: {e}")))?;
        if f.format != FORMAT || f.version != 1 {
            return Err(AnalysisError::file(
                file,
                format!(
                    "format/version: expected \"{FORMAT}\" 1, got \"{}\" {}",
                    f.format, f.version
                ),
            ));
        }
        let mut curves = BTreeMap::new();
        for (name, c) in &f.kinematics {
            let v = Variable::from_name(name).ok_or_else(|| {
                AnalysisError::file(file, format!("kinematics.{name}: unknown variable"))
            })?;
            if let Some(s) = c.sources.iter().find(|s| !f.sources.contains_key(*s)) {
                return Err(AnalysisError::file(
                    file,
                    format!("kinematics.{name}.sources: '{s}' is not in sources"),
                ));
            }
            if c.knots.is_empty() {
                return Err(AnalysisError::file(
                    file,
                    format!("kinematics.{name}.knots: empty"),
                ));
            }
            for (i, k) in c.knots.iter().enumerate() {
                let ordered = i == 0 || k[0] > c.knots[i - 1][0];
                if !(0.0..100.0).contains(&k[0])
                    || !ordered
                    || !k.iter().all(|x| x.is_finite())
                    || k[2] <= 0.0
                {
                    return Err(AnalysisError::file(
                        file,
                        format!(
                            "kinematics.{name}.knots[{i}] = {k:?}: percent must increase within [0, 100), values be finite, sd positive"
                        ),
                    ));
                }
            }
            let mean: Vec<(f64, f64)> = c.knots.iter().map(|k| (k[0], k[1])).collect();
            let sd: Vec<(f64, f64)> = c.knots.iter().map(|k| (k[0], k[2])).collect();
            curves.insert(v, (PeriodicSpline::new(&mean), PeriodicSpline::new(&sd)));
        }
        if let Some(v) = Variable::GPS.iter().find(|v| !curves.contains_key(v)) {
            return Err(AnalysisError::file(
                file,
                format!("kinematics: the GPS variable '{}' is missing", v.name()),
            ));
        }
        for (name, s) in &f.spatiotemporal {
            if !crate::spatiotemporal::PARAMETERS
                .iter()
                .any(|p| p.0 == name)
                || !s.mean.is_finite()
                || !s.sd.is_finite()
                || s.sd <= 0.0
            {
                return Err(AnalysisError::file(
                    file,
                    format!(
                        "spatiotemporal.{name}: unknown parameter, or mean {} / sd {} not finite and positive",
                        s.mean, s.sd
                    ),
                ));
            }
        }
        for (i, e) in f.emg.iter().enumerate() {
            if let Some(w) =
                e.on.iter()
                    .find(|w| !(0.0 <= w[0] && w[0] < w[1] && w[1] <= 100.0))
            {
                return Err(AnalysisError::file(
                    file,
                    format!(
                        "emg[{i}] ({}): window {w:?} must satisfy 0 <= from < to <= 100",
                        e.muscle
                    ),
                ));
            }
            if e.model_muscles.is_empty() {
                return Err(AnalysisError::file(
                    file,
                    format!("emg[{i}] ({}): model_muscles is empty", e.muscle),
                ));
            }
        }
        for (name, k) in &f.kinetics {
            let field = |what: &str| format!("kinetics.{name}.{what}");
            let Some((_, unit)) = KINETIC_SERIES.iter().find(|(n, _)| n == name) else {
                return Err(AnalysisError::file(
                    file,
                    format!("kinetics.{name}: unknown series"),
                ));
            };
            if k.unit != *unit {
                return Err(AnalysisError::file(
                    file,
                    format!("{}: expected \"{unit}\", got \"{}\"", field("unit"), k.unit),
                ));
            }
            if !f.sources.contains_key(&k.source) {
                return Err(AnalysisError::file(
                    file,
                    format!("{}: '{}' is not in sources", field("source"), k.source),
                ));
            }
            if k.knots.is_empty() {
                return Err(AnalysisError::file(
                    file,
                    format!("{}: empty", field("knots")),
                ));
            }
            for (i, kn) in k.knots.iter().enumerate() {
                let ordered = i == 0 || kn[0] > k.knots[i - 1][0];
                if !(0.0..100.0).contains(&kn[0])
                    || !ordered
                    || !kn.iter().all(|x| x.is_finite())
                    || kn[2] < 0.0
                {
                    return Err(AnalysisError::file(
                        file,
                        format!(
                            "{}[{i}] = {kn:?}: percent must increase within [0, 100), values be finite, sd ≥ 0",
                            field("knots")
                        ),
                    ));
                }
            }
        }
        for (name, e) in &f.events {
            if !EVENT_NORMS.contains(&name.as_str()) {
                return Err(AnalysisError::file(
                    file,
                    format!("events.{name}: unknown event (known: {EVENT_NORMS:?})"),
                ));
            }
            if !(0.0 <= e.from && e.from < e.to && e.to <= 100.0) {
                return Err(AnalysisError::file(
                    file,
                    format!(
                        "events.{name}: from {} / to {} must satisfy 0 <= from < to <= 100",
                        e.from, e.to
                    ),
                ));
            }
        }
        Ok(Norms { file: f, curves })
    }

    /// Mean ± SD of the kinetic series `name` at `points` evenly spaced
    /// cycle percents from 0 to 100 inclusive (`None` without a curve for it).
    pub fn kinetic_band(&self, name: &str, points: usize) -> Option<Band> {
        let k = self.file.kinetics.get(name)?;
        let (mean, sd) = (0..points)
            .map(|i| interpolate(&k.knots, 100.0 * i as f64 / (points.max(2) - 1) as f64))
            .unzip();
        Some(Band { mean, sd })
    }

    /// The variables with a normative curve.
    pub fn variables(&self) -> impl Iterator<Item = Variable> + '_ {
        self.curves.keys().copied()
    }

    /// Mean ± SD of `variable` at `points` evenly spaced cycle percents
    /// from 0 to 100 inclusive (`None` without a curve for it).
    pub fn band(&self, variable: Variable, points: usize) -> Option<Band> {
        let (m, s) = self.curves.get(&variable)?;
        let at = |k: usize| k as f64 / (points.max(2) - 1) as f64;
        Some(Band {
            mean: (0..points).map(|k| m.eval(at(k))).collect(),
            sd: (0..points).map(|k| s.eval(at(k))).collect(),
        })
    }

    /// The spatiotemporal norm of parameter `name`.
    pub fn scalar(&self, name: &str) -> Option<&ScalarNorm> {
        self.file.spatiotemporal.get(name)
    }

    /// The timing window of event `name` ([`EVENT_NORMS`]).
    pub fn event(&self, name: &str) -> Option<&EventNorm> {
        self.file.events.get(name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_norms_load_and_pass_through_their_knots() {
        let n = Norms::shipped().unwrap();
        let knee = n.band(Variable::KneeFlexion, 101).unwrap();
        assert!((knee.mean[72] - 62.0).abs() < 1e-9, "{}", knee.mean[72]);
        assert!((knee.mean[0] - knee.mean[100]).abs() < 1e-9, "periodic");
        assert!(knee.sd.iter().all(|&s| s > 0.0));
        assert_eq!(n.scalar("cadence").unwrap().mean, 113.0);
        let flat = n.event("forefoot_contact").unwrap();
        assert_eq!((flat.from, flat.to), (7.0, 20.0));
        assert!(n.file.emg.len() >= 10);
    }

    #[test]
    fn kinetic_curves_interpolate_linearly_and_wrap_through_100() {
        let knots = [[10.0, 1.0, 0.1], [20.0, 3.0, 0.3], [90.0, 5.0, 0.0]];
        assert_eq!(interpolate(&knots, 15.0), (2.0, 0.2));
        assert_eq!(interpolate(&knots, 20.0), (3.0, 0.3));
        // From 90 % through 100 % to 10 %: 20 points of span.
        let (m, s) = interpolate(&knots, 0.0);
        assert!(
            (m - 3.0).abs() < 1e-12 && (s - 0.05).abs() < 1e-12,
            "{m} {s}"
        );
        let (m, _) = interpolate(&knots, 95.0);
        assert!((m - 4.0).abs() < 1e-12, "{m}");
        let n = Norms::shipped().unwrap();
        let v = n.kinetic_band("grf_vertical", 101).unwrap();
        assert_eq!(v.mean.len(), 101);
        assert!((v.mean[0] - v.mean[100]).abs() < 1e-12, "periodic");
    }

    #[test]
    fn bad_entries_name_the_field() {
        let text = std::fs::read_to_string(shipped_norms_path()).unwrap();
        let bad = text.replace("[72, 62.0, 5.5]", "[72, 62.0, -1]");
        let e = Norms::parse(&bad, "n.json").unwrap_err().to_string();
        assert!(
            e.contains("n.json") && e.contains("kinematics.knee_flexion.knots[7]"),
            "{e}"
        );
        let bad = text.replace(
            "\"ankle_power\": { \"unit\": \"W/kg\"",
            "\"ankle_power\": { \"unit\": \"W\"",
        );
        let e = Norms::parse(&bad, "n.json").unwrap_err().to_string();
        assert!(
            e.contains("kinetics.ankle_power.unit") && e.contains("\"W\""),
            "{e}"
        );
        let bad = text.replace("\"from\": 7.0", "\"from\": 25.0");
        let e = Norms::parse(&bad, "n.json").unwrap_err().to_string();
        assert!(
            e.contains("events.forefoot_contact") && e.contains("25"),
            "{e}"
        );
        let bad = text.replace("\"foot_progression\": {", "\"foot_progressio\": {");
        assert!(
            Norms::parse(&bad, "n.json")
                .unwrap_err()
                .to_string()
                .contains("foot_progressio")
        );
    }
}
