//! The trajectory of a run: per-frame time, configuration, ground contact per
//! contact body, muscle activations and forces, metabolic power; and its
//! files in a run folder, the ones `gaitnet simulate` writes:
//!
//! | file | columns |
//! | --- | --- |
//! | `trajectory.csv` | `time` (s), `phase` (cycles, in [0, 1)), `cycle` (completed cycles), then `q` by coordinate ([`q_names`]: `Pelvis.x`, `FemurL.qw`, `TibiaL.angle`, …; m and unit quaternions `(x, y, z, w)`, rad) |
//! | `contacts.csv` | `time`, then per contact body `B.fx,B.fy,B.fz` (world ground force on the body, N) and `B.cop_x,B.cop_z` (centre of pressure on the ground `y = 0`, world, m) |
//! | `activations.csv` | `time`, then one column per muscle unit (activation in [0, 1]) |
//! | `muscle_forces.csv` | `time`, then one column per muscle unit (musculotendon force, N) |
//! | `metabolic.csv` | `time`, `power` (whole-body muscle metabolic power, W) |
//! | `model.json` | the skeleton the run used (the project's model format), so that a run folder is self-contained |
//!
//! All CSVs have one header line and one row per frame, in the same frame
//! order; the muscle and metabolic files are optional.

use crate::error::AnalysisError;
use glam::DVec3;
use skeleton::{JointKind, Model, ModelFile};
use std::fmt::Write as _;
use std::path::Path;

/// Ground contact of one contact body over the frames.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactTrack {
    /// The body's name.
    pub body: String,
    /// World ground force on the body per frame, N.
    pub force: Vec<DVec3>,
    /// Centre of pressure per frame, world, on the ground (y = 0), m; meaningless where the force is zero.
    pub cop: Vec<DVec3>,
}

/// Muscle data over the frames.
#[derive(Clone, Debug, PartialEq)]
pub struct MuscleTracks {
    /// Muscle unit (MTU line) names, e.g. `L_soleus_1`.
    pub names: Vec<String>,
    /// Activation per frame and unit, in [0, 1].
    pub activation: Vec<Vec<f64>>,
    /// Musculotendon force per frame and unit, N, when recorded.
    pub force: Option<Vec<Vec<f64>>>,
}

/// A recorded motion (simulated or played back).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Trajectory {
    /// Frame times, s, increasing.
    pub time: Vec<f64>,
    /// Reference phase per frame, cycles in [0, 1).
    pub phase: Vec<f64>,
    /// Completed reference cycles per frame.
    pub cycle: Vec<i64>,
    /// Configuration per frame (layout of the model's `q`).
    pub q: Vec<Vec<f64>>,
    /// Ground contact per contact body.
    pub contacts: Vec<ContactTrack>,
    /// Muscle activations and forces, when the run had muscles.
    pub muscles: Option<MuscleTracks>,
    /// Whole-body muscle metabolic power per frame, W, when computed.
    pub metabolic_power: Option<Vec<f64>>,
}

/// Column names of the configuration vector, e.g. `FemurR.qx`, `TibiaR.angle`, `Pelvis.z`.
pub fn q_names(model: &Model) -> Vec<String> {
    let mut out = Vec::with_capacity(model.nq);
    for b in &model.bodies {
        let parts: &[&str] = match b.joint {
            JointKind::Free => &["x", "y", "z", "qx", "qy", "qz", "qw"],
            JointKind::Ball => &["qx", "qy", "qz", "qw"],
            JointKind::Revolute { .. } => &["angle"],
            JointKind::Fixed => &[],
        };
        out.extend(parts.iter().map(|p| format!("{}.{p}", b.name)));
    }
    out
}

impl Trajectory {
    /// Appends one frame: time, s, the phase clock's φ and completed cycles, and the configuration.
    pub fn push_frame(&mut self, time: f64, phase: f64, cycle: i64, q: &[f64]) {
        self.time.push(time);
        self.phase.push(phase);
        self.cycle.push(cycle);
        self.q.push(q.to_vec());
    }

    /// Appends each contact track's (force, centre of pressure) of the frame, tracks in order.
    pub fn push_contacts(&mut self, contacts: impl IntoIterator<Item = (DVec3, DVec3)>) {
        for (track, (force, cop)) in self.contacts.iter_mut().zip(contacts) {
            track.force.push(force);
            track.cop.push(cop);
        }
    }

    /// Appends the frame's activations and musculotendon forces, N (the
    /// forces where the trajectory records them); nothing without muscle tracks.
    pub fn push_muscles(&mut self, activations: &[f64], forces: &[f64]) {
        if let Some(m) = &mut self.muscles {
            m.activation.push(activations.to_vec());
            if let Some(f) = &mut m.force {
                f.push(forces.to_vec());
            }
        }
    }

    /// An empty trajectory with one (empty) contact track per named body.
    pub fn new(
        contact_bodies: &[String],
        muscle_names: Option<Vec<String>>,
        with_forces: bool,
        with_metabolic: bool,
    ) -> Trajectory {
        Trajectory {
            contacts: contact_bodies
                .iter()
                .map(|b| ContactTrack {
                    body: b.clone(),
                    force: vec![],
                    cop: vec![],
                })
                .collect(),
            muscles: muscle_names.map(|names| MuscleTracks {
                names,
                activation: vec![],
                force: with_forces.then(Vec::new),
            }),
            metabolic_power: with_metabolic.then(Vec::new),
            ..Default::default()
        }
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True when there are no frames.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Drops the oldest `k` frames (at most all of them) from every series.
    pub fn drop_oldest(&mut self, k: usize) {
        let k = k.min(self.len());
        self.time.drain(..k);
        self.phase.drain(..k);
        self.cycle.drain(..k);
        self.q.drain(..k);
        for c in &mut self.contacts {
            c.force.drain(..k);
            c.cop.drain(..k);
        }
        if let Some(m) = &mut self.muscles {
            m.activation.drain(..k);
            if let Some(f) = &mut m.force {
                f.drain(..k);
            }
        }
        if let Some(p) = &mut self.metabolic_power {
            p.drain(..k);
        }
    }

    /// Total simulated duration, s (last minus first frame time).
    pub fn duration(&self) -> f64 {
        match (self.time.first(), self.time.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Checks that every series has one entry per frame, times increase and
    /// configurations have the model's size; `source` names the data in errors.
    pub fn validate(&self, model: &Model, source: &str) -> Result<(), AnalysisError> {
        let n = self.time.len();
        let bad = |what: &str, got: usize| {
            AnalysisError::file(source, format!("{what} has {got} frames, time has {n}"))
        };
        for (what, got) in [
            ("phase", self.phase.len()),
            ("cycle", self.cycle.len()),
            ("q", self.q.len()),
        ] {
            if got != n {
                return Err(bad(what, got));
            }
        }
        if let Some(k) = self
            .time
            .windows(2)
            .position(|w| w[1].is_nan() || w[1] <= w[0])
        {
            return Err(AnalysisError::file(
                source,
                format!(
                    "time does not increase at frame {}: {} then {}",
                    k + 1,
                    self.time[k],
                    self.time[k + 1]
                ),
            ));
        }
        if let Some((k, q)) = self.q.iter().enumerate().find(|(_, q)| q.len() != model.nq) {
            return Err(AnalysisError::file(
                source,
                format!(
                    "frame {k}: q has {} entries, model {} has nq = {}",
                    q.len(),
                    model.source,
                    model.nq
                ),
            ));
        }
        for c in &self.contacts {
            if model.body_index(&c.body).is_none() {
                return Err(AnalysisError::file(
                    source,
                    format!("contact body '{}' is not in model {}", c.body, model.source),
                ));
            }
            if c.force.len() != n || c.cop.len() != n {
                return Err(bad(
                    &format!("contact {}", c.body),
                    c.force.len().min(c.cop.len()),
                ));
            }
        }
        if let Some(m) = &self.muscles {
            if m.activation.len() != n {
                return Err(bad("activations", m.activation.len()));
            }
            if let Some(f) = &m.force
                && f.len() != n
            {
                return Err(bad("muscle forces", f.len()));
            }
        }
        if let Some(p) = &self.metabolic_power
            && p.len() != n
        {
            return Err(bad("metabolic power", p.len()));
        }
        Ok(())
    }

    /// Writes the run-folder files (see the module docs) into `dir` (created), with `model` as `model.json`.
    pub fn write(&self, model: &Model, dir: &Path) -> Result<(), AnalysisError> {
        self.validate(model, &dir.display().to_string())?;
        std::fs::create_dir_all(dir)
            .map_err(|e| AnalysisError::file(dir.display(), format!("cannot create: {e}")))?;
        let write = |name: &str, text: String| {
            crate::output::write_atomically(&dir.join(name), text.as_bytes())
        };
        let n = self.len();
        let mut traj = format!("time,phase,cycle,{}\n", q_names(model).join(","));
        for k in 0..n {
            row(
                &mut traj,
                [self.time[k], self.phase[k], self.cycle[k] as f64]
                    .into_iter()
                    .chain(self.q[k].iter().copied()),
            );
        }
        write("trajectory.csv", traj)?;
        let mut contacts = String::from("time");
        for c in &self.contacts {
            let b = &c.body;
            let _ = write!(contacts, ",{b}.fx,{b}.fy,{b}.fz,{b}.cop_x,{b}.cop_z");
        }
        contacts.push('\n');
        for k in 0..n {
            row(
                &mut contacts,
                std::iter::once(self.time[k]).chain(self.contacts.iter().flat_map(|c| {
                    [
                        c.force[k].x,
                        c.force[k].y,
                        c.force[k].z,
                        c.cop[k].x,
                        c.cop[k].z,
                    ]
                })),
            );
        }
        write("contacts.csv", contacts)?;
        if let Some(m) = &self.muscles {
            let table = |rows: &[Vec<f64>]| {
                let mut s = format!("time,{}\n", m.names.join(","));
                for (t, r) in self.time.iter().zip(rows) {
                    row(&mut s, std::iter::once(*t).chain(r.iter().copied()));
                }
                s
            };
            write("activations.csv", table(&m.activation))?;
            if let Some(f) = &m.force {
                write("muscle_forces.csv", table(f))?;
            }
        }
        if let Some(p) = &self.metabolic_power {
            let mut s = String::from("time,power\n");
            for (t, w) in self.time.iter().zip(p) {
                row(&mut s, [*t, *w]);
            }
            write("metabolic.csv", s)?;
        }
        write("model.json", ModelFile::from_model(model).to_json())
    }

    /// Reads a run folder written by [`Trajectory::write`] (or `gaitnet
    /// simulate`): the model from `model.json`, then the CSVs.
    pub fn read(dir: &Path) -> Result<(Trajectory, Model), AnalysisError> {
        let model_path = dir.join("model.json");
        let model = skeleton::load_model(&model_path)
            .map_err(|e| AnalysisError::file(model_path.display(), e.to_string()))?;
        let traj_table = Table::read(&dir.join("trajectory.csv"))?;
        let names = q_names(&model);
        let expected: Vec<&str> = ["time", "phase", "cycle"]
            .into_iter()
            .chain(names.iter().map(String::as_str))
            .collect();
        if traj_table.header != expected {
            let k = traj_table
                .header
                .iter()
                .zip(&expected)
                .position(|(a, b)| a != b)
                .unwrap_or(traj_table.header.len().min(expected.len()));
            return Err(AnalysisError::file(
                &traj_table.file,
                format!(
                    "column {k} is '{}', model.json expects '{}'",
                    traj_table.header.get(k).map_or("<none>", |s| s),
                    expected.get(k).unwrap_or(&"<none>")
                ),
            ));
        }
        let mut t = Trajectory {
            time: traj_table.column(0),
            phase: traj_table.column(1),
            cycle: traj_table.rows.iter().map(|r| r[2] as i64).collect(),
            q: traj_table.rows.iter().map(|r| r[3..].to_vec()).collect(),
            ..Default::default()
        };
        let contacts = Table::read(&dir.join("contacts.csv"))?;
        contacts.check_time(&t.time)?;
        for (i, chunk) in contacts.header[1..].chunks(5).enumerate() {
            let body = chunk[0].strip_suffix(".fx").ok_or_else(|| {
                AnalysisError::file(
                    &contacts.file,
                    format!("column {} is '{}', expected B.fx", 1 + 5 * i, chunk[0]),
                )
            })?;
            let want = ["fx", "fy", "fz", "cop_x", "cop_z"].map(|s| format!("{body}.{s}"));
            if chunk != want {
                return Err(AnalysisError::file(
                    &contacts.file,
                    format!("columns {:?} should be {:?}", chunk, want),
                ));
            }
            let c = 1 + 5 * i;
            t.contacts.push(ContactTrack {
                body: body.to_string(),
                force: contacts
                    .rows
                    .iter()
                    .map(|r| DVec3::new(r[c], r[c + 1], r[c + 2]))
                    .collect(),
                cop: contacts
                    .rows
                    .iter()
                    .map(|r| DVec3::new(r[c + 3], 0.0, r[c + 4]))
                    .collect(),
            });
        }
        let acts = dir.join("activations.csv");
        if acts.exists() {
            let a = Table::read(&acts)?;
            a.check_time(&t.time)?;
            let names = a.header[1..].to_vec();
            let forces_path = dir.join("muscle_forces.csv");
            let force = if forces_path.exists() {
                let f = Table::read(&forces_path)?;
                f.check_time(&t.time)?;
                if f.header != a.header {
                    return Err(AnalysisError::file(
                        &f.file,
                        "the muscle columns differ from activations.csv",
                    ));
                }
                Some(f.rows.iter().map(|r| r[1..].to_vec()).collect())
            } else {
                None
            };
            t.muscles = Some(MuscleTracks {
                names,
                activation: a.rows.iter().map(|r| r[1..].to_vec()).collect(),
                force,
            });
        }
        let met = dir.join("metabolic.csv");
        if met.exists() {
            let m = Table::read(&met)?;
            m.check_time(&t.time)?;
            if m.header != ["time", "power"] {
                return Err(AnalysisError::file(
                    &m.file,
                    format!("header {:?} should be [\"time\", \"power\"]", m.header),
                ));
            }
            t.metabolic_power = Some(m.column(1));
        }
        t.validate(&model, &dir.display().to_string())?;
        Ok((t, model))
    }
}

/// Appends one CSV row.
fn row(s: &mut String, values: impl IntoIterator<Item = f64>) {
    for (i, v) in values.into_iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "{v}");
    }
    s.push('\n');
}

/// A numeric CSV table with a header line.
pub(crate) struct Table {
    pub file: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path`; every cell must be a finite number and every row as long as the header.
    pub fn read(path: &Path) -> Result<Table, AnalysisError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| AnalysisError::file(&file, format!("cannot read: {e}")))?;
        Table::parse(&text, &file)
    }

    /// Parses CSV text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Table, AnalysisError> {
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| AnalysisError::file(file, "empty file (no header)"))?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != header.len() {
                return Err(AnalysisError::file(
                    file,
                    format!(
                        "line {}: {} cells, the header has {}",
                        i + 2,
                        cells.len(),
                        header.len()
                    ),
                ));
            }
            let mut r = Vec::with_capacity(cells.len());
            for (c, cell) in cells.iter().enumerate() {
                match cell.trim().parse::<f64>() {
                    Ok(v) if v.is_finite() => r.push(v),
                    _ => {
                        return Err(AnalysisError::file(
                            file,
                            format!(
                                "line {}, column '{}': '{cell}' is not a finite number",
                                i + 2,
                                header[c]
                            ),
                        ));
                    }
                }
            }
            rows.push(r);
        }
        Ok(Table {
            file: file.to_string(),
            header,
            rows,
        })
    }

    /// Column `c` as a vector.
    pub fn column(&self, c: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[c]).collect()
    }

    /// Checks that the first column is `time` and equals `time`.
    fn check_time(&self, time: &[f64]) -> Result<(), AnalysisError> {
        if self.header.first().map(String::as_str) != Some("time") {
            return Err(AnalysisError::file(
                &self.file,
                "the first column must be 'time'",
            ));
        }
        if self.rows.len() != time.len() {
            return Err(AnalysisError::file(
                &self.file,
                format!(
                    "{} rows, trajectory.csv has {}",
                    self.rows.len(),
                    time.len()
                ),
            ));
        }
        if let Some(k) = self.rows.iter().zip(time).position(|(r, t)| r[0] != *t) {
            return Err(AnalysisError::file(
                &self.file,
                format!(
                    "row {k}: time {} differs from trajectory.csv's {}",
                    self.rows[k][0], time[k]
                ),
            ));
        }
        Ok(())
    }
}
