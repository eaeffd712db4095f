//! OpenSim coordinates (an inverse-kinematics result, `.mot`) as
//! configurations of a model: the coordinates of the common full-body
//! OpenSim models mapped by name onto the model's joints. The table of names
//! and axes, the sign conventions and what is left out are in the
//! [`crate::capture`] docs; this module holds the table
//! ([`coordinate_axes`]) and applies it ([`configurations_from_coordinates`]).
//!
//! Frames: OpenSim's ground and its bodies at the zero pose have x forward,
//! y up, z to the subject's right; ours have z forward, y up, x to the
//! subject's left. A vector or axis `(x, y, z)` of OpenSim's is `(−z, y, x)`
//! of ours ([`from_opensim`], a proper rotation, so rotation axes map like
//! vectors), and each model's zero pose is taken for the other's (legs
//! straight down, arms hanging, toes forward).

use crate::capture::CaptureError;
use crate::storage::Storage;
use glam::{DMat3, DQuat, DVec3};
use skeleton::{Data, JointKind, Model, forward_kinematics_positions};

/// The two sign conventions of the common OpenSim models' coordinates:
/// their knee and toe coordinates turn in opposite senses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Rajagopal et al. 2016 (and its 2015 release, and the
    /// Rajagopal–Lai–Uhlrich 2023 model): `knee_angle` positive in flexion,
    /// `mtp_angle` positive in toe flexion.
    Rajagopal,
    /// gait2392 and gait2354 (Delp et al. 1990; also Hamner et al. 2010's
    /// full-body model): `knee_angle` negative in flexion, `mtp_angle`
    /// positive in toe extension.
    Gait2392,
}

impl Convention {
    /// Both conventions.
    pub const ALL: [Convention; 2] = [Convention::Rajagopal, Convention::Gait2392];

    /// Its name on the command line: `rajagopal`, `gait2392`.
    pub fn name(self) -> &'static str {
        match self {
            Convention::Rajagopal => "rajagopal",
            Convention::Gait2392 => "gait2392",
        }
    }

    /// The convention named `name` ([`Convention::name`]; `gait2354` is gait2392's).
    pub fn from_name(name: &str) -> Option<Convention> {
        match name.to_ascii_lowercase().as_str() {
            "rajagopal" => Some(Convention::Rajagopal),
            "gait2392" | "gait2354" => Some(Convention::Gait2392),
            _ => None,
        }
    }

    /// The sign of its knee and toe coordinates relative to Rajagopal's.
    fn flexion_sign(self) -> f64 {
        match self {
            Convention::Rajagopal => 1.0,
            Convention::Gait2392 => -1.0,
        }
    }
}

/// An OpenSim vector or axis in our frame (module docs).
pub fn from_opensim(v: DVec3) -> DVec3 {
    DVec3::new(-v.z, v.y, v.x)
}

/// One coordinate of a joint's rotation sequence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turn {
    /// The coordinate's name without its side suffix (`hip_flexion`).
    pub name: &'static str,
    /// Its right-side axis in OpenSim's frame at the zero pose, in the convention of Rajagopal's model.
    pub axis: [f64; 3],
    /// The coordinate's value at our zero pose, degrees (taken where the file lacks it).
    pub zero_deg: f64,
    /// The axis turns over in the gait2392 convention (knee, toes).
    pub flips: bool,
}

/// A joint of ours and the OpenSim coordinates that turn it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointAxes {
    /// Our bodies, without the side suffix for a sided joint.
    pub bodies: &'static [&'static str],
    /// One joint per side (`_r`/`_l` coordinates, `R`/`L` bodies).
    pub sided: bool,
    /// The rotation is shared evenly along a chain of bodies (the lumbar
    /// joint over `Spine` and `Torso`); else each body turns by all of it.
    pub split: bool,
    /// The rotations, composed body-fixed in this order, as OpenSim's joints
    /// do (the ankle's and the subtalar joint's turn our one `Talus`).
    pub turns: &'static [Turn],
    /// The coordinates of its first `required` turns are required.
    pub required: usize,
}

const fn turn(name: &'static str, axis: [f64; 3]) -> Turn {
    Turn {
        name,
        axis,
        zero_deg: 0.0,
        flips: false,
    }
}

const fn flipping(name: &'static str, axis: [f64; 3]) -> Turn {
    Turn {
        name,
        axis,
        zero_deg: 0.0,
        flips: true,
    }
}

/// The root's rotations (`pelvis_tilt`, `pelvis_list`, `pelvis_rotation`, about ground's z, x, y).
const PELVIS: [Turn; 3] = [
    turn("pelvis_tilt", [0.0, 0.0, 1.0]),
    turn("pelvis_list", [1.0, 0.0, 0.0]),
    turn("pelvis_rotation", [0.0, 1.0, 0.0]),
];

/// The root's translations, along ground's x, y, z (m).
pub const PELVIS_TRANSLATIONS: [&str; 3] = ["pelvis_tx", "pelvis_ty", "pelvis_tz"];

/// The table of the module docs: every joint but the root, the axes those
/// of the OpenSim model files at the zero pose (gait2392, gait2354,
/// Rajagopal 2016, Rajagopal–Lai–Uhlrich 2023 and Hamner 2010 share them,
/// but for the knee's and toes' senses, [`Convention`]).
pub fn coordinate_axes() -> &'static [JointAxes] {
    const TABLE: &[JointAxes] = &[
        JointAxes {
            bodies: &["Femur"],
            sided: true,
            split: false,
            turns: &[
                turn("hip_flexion", [0.0, 0.0, 1.0]),
                turn("hip_adduction", [1.0, 0.0, 0.0]),
                turn("hip_rotation", [0.0, 1.0, 0.0]),
            ],
            required: 3,
        },
        JointAxes {
            bodies: &["Tibia"],
            sided: true,
            split: false,
            turns: &[flipping("knee_angle", [0.0, 0.0, -1.0])],
            required: 1,
        },
        JointAxes {
            bodies: &["Talus"],
            sided: true,
            split: false,
            turns: &[
                turn("ankle_angle", [-0.10501355, -0.17402245, 0.97912632]),
                turn("subtalar_angle", [0.78717961, 0.60474746, -0.12094949]),
            ],
            required: 1,
        },
        JointAxes {
            bodies: &["FootThumb", "FootPinky"],
            sided: true,
            split: false,
            turns: &[flipping("mtp_angle", [0.5809544, 0.0, -0.81393611])],
            required: 0,
        },
        JointAxes {
            bodies: &["Spine", "Torso"],
            sided: false,
            split: true,
            turns: &[
                turn("lumbar_extension", [0.0, 0.0, 1.0]),
                turn("lumbar_bending", [1.0, 0.0, 0.0]),
                turn("lumbar_rotation", [0.0, 1.0, 0.0]),
            ],
            required: 0,
        },
        JointAxes {
            bodies: &["Arm"],
            sided: true,
            split: false,
            turns: &[
                turn("arm_flex", [0.0, 0.0, 1.0]),
                turn("arm_add", [1.0, 0.0, 0.0]),
                turn("arm_rot", [0.0, 1.0, 0.0]),
            ],
            required: 0,
        },
        JointAxes {
            bodies: &["ForeArm"],
            sided: true,
            split: false,
            turns: &[turn("elbow_flex", [0.226, 0.022, 0.974])],
            required: 0,
        },
        JointAxes {
            bodies: &["Hand"],
            sided: true,
            split: false,
            turns: &[
                // Our hand's zero pose is the neutral forearm (palm medial): pro_sup 90°.
                Turn {
                    name: "pro_sup",
                    axis: [0.056, 0.998, 0.002],
                    zero_deg: 90.0,
                    flips: false,
                },
                turn("wrist_flex", [0.0, 0.0, 1.0]),
                turn("wrist_dev", [1.0, 0.0, 0.0]),
            ],
            required: 0,
        },
    ];
    TABLE
}

/// Per side: our bodies' suffix, the coordinates' suffix, and −1 where the axes mirror (the left).
const SIDES: [(&str, &str, f64); 2] = [("R", "_r", 1.0), ("L", "_l", -1.0)];

/// The axis of `t` for a side (`mirror` −1: the left, mirrored through the
/// sagittal plane: y and z of ours turn over) in a convention, ours, unit.
fn axis_of(t: &Turn, mirror: f64, convention: Convention) -> DVec3 {
    let a = from_opensim(DVec3::from_array(t.axis)).normalize();
    let a = DVec3::new(a.x, mirror * a.y, mirror * a.z);
    if t.flips {
        a * convention.flexion_sign()
    } else {
        a
    }
}

/// The largest fraction by which a time step may differ from the median step
/// before the rows are resampled onto a uniform grid.
pub const UNIFORM_SAMPLING_TOLERANCE: f64 = 0.01;

/// A knee that flexes past this (degrees, in one sign) over the clip, and
/// never past [`KNEE_OPPOSITE_LIMIT_DEG`] in the other, tells the convention.
pub const KNEE_FLEXION_SEEN_DEG: f64 = 20.0;
/// See [`KNEE_FLEXION_SEEN_DEG`], degrees.
pub const KNEE_OPPOSITE_LIMIT_DEG: f64 = 10.0;

/// A revolute joint of ours takes a coordinate whose axis is within this
/// cosine of its own (the toes' 35.5° oblique mtp axis passes), sign kept.
const HINGE_AXIS_COS_MIN: f64 = 0.7;

/// Configurations read from OpenSim coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateFrames {
    /// One configuration per (resampled) row.
    pub frames: Vec<Vec<f64>>,
    /// Time between frames, s.
    pub frame_time: f64,
    /// The convention the file was read in.
    pub convention: Convention,
    /// What was decided on the way: the convention and why, ignored and absent coordinates, resampling.
    pub notes: Vec<String>,
}

/// How a joint of ours is driven.
enum Drive {
    /// A ball joint: `Q = N⁻¹·R·N` with the body's neutral world orientation `N`; `fraction` of `R` (a split chain).
    Ball {
        q: usize,
        neutral: DMat3,
        fraction: f64,
    },
    /// A revolute joint: `sign` × (value − zero) of the one turn `turn`.
    Hinge { q: usize, turn: usize, sign: f64 },
}

/// A joint's turns with their columns (`None`: absent, the zero pose's value is taken) and the drives of its bodies.
struct Joint {
    turns: Vec<(DVec3, Option<usize>, f64)>,
    drives: Vec<Drive>,
}

fn invalid(file: &str, message: String) -> CaptureError {
    CaptureError::Invalid {
        file: file.to_string(),
        message,
    }
}

/// The convention of `s` (see the capture module docs): `given`, else the
/// header's model name, else the knees' sign; with the reason.
fn convention_of(
    s: &Storage,
    file: &str,
    knees: [usize; 2],
    to_deg: f64,
    given: Option<Convention>,
) -> Result<(Convention, String), CaptureError> {
    if let Some(c) = given {
        return Ok((c, "as given".into()));
    }
    let text = std::iter::once(&s.name)
        .chain(&s.header)
        .map(|l| l.to_ascii_lowercase())
        .collect::<Vec<_>>()
        .join("\n");
    let named = match (
        text.contains("rajagopal"),
        [
            "gait2392",
            "gait2354",
            "gaitmodel2392",
            "gaitmodel2354",
            "hamner",
        ]
        .iter()
        .any(|n| text.contains(n)),
    ) {
        (true, false) => Some(Convention::Rajagopal),
        (false, true) => Some(Convention::Gait2392),
        _ => None,
    };
    let ranges = knees.map(|k| {
        s.rows
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
                (lo.min(r[k] * to_deg), hi.max(r[k] * to_deg))
            })
    });
    let verdict = |(lo, hi): (f64, f64)| {
        if hi >= KNEE_FLEXION_SEEN_DEG && lo > -KNEE_OPPOSITE_LIMIT_DEG {
            Some(Convention::Rajagopal)
        } else if lo <= -KNEE_FLEXION_SEEN_DEG && hi < KNEE_OPPOSITE_LIMIT_DEG {
            Some(Convention::Gait2392)
        } else {
            None
        }
    };
    let by_knee = match ranges.map(verdict) {
        [Some(a), Some(b)] if a == b => Some(a),
        _ => None,
    };
    let spans = format!(
        "knee_angle_r spans {:.1}° to {:.1}°, knee_angle_l {:.1}° to {:.1}°",
        ranges[0].0, ranges[0].1, ranges[1].0, ranges[1].1
    );
    match (named, by_knee) {
        (Some(n), Some(k)) if n != k => Err(invalid(
            file,
            format!(
                "the header names a {} model, but the knees flex in the {} sense ({spans}); give the convention (--mot-convention)",
                n.name(),
                k.name()
            ),
        )),
        (Some(n), _) => Ok((n, "from the header's model name".into())),
        (None, Some(k)) => Ok((k, format!("from the knees' sign: {spans}"))),
        (None, None) => Err(invalid(
            file,
            format!(
                "cannot tell whether knee flexion is positive (Rajagopal et al. 2016) or negative (gait2392/gait2354): {spans} (a walk flexes each knee past {KNEE_FLEXION_SEEN_DEG}° in one sense and less than {KNEE_OPPOSITE_LIMIT_DEG}° in the other); give the convention (--mot-convention rajagopal or gait2392)"
            ),
        )),
    }
}

/// Rows on a uniform time grid.
struct UniformRows {
    rows: Vec<Vec<f64>>,
    /// The time step, s.
    step: f64,
    /// What resampling there was.
    note: Option<String>,
}

/// The rows of `s` on a uniform time grid: as they are when every step is
/// within [`UNIFORM_SAMPLING_TOLERANCE`] of the median step, else linearly
/// interpolated at the median step, with a note.
fn uniform_rows(s: &Storage, file: &str) -> Result<UniformRows, CaptureError> {
    let t: Vec<f64> = s.rows.iter().map(|r| r[0]).collect();
    if t.len() < 2 {
        return Err(CaptureError::NoCycle {
            file: file.to_string(),
            why: format!("the file has {} rows", t.len()),
        });
    }
    if let Some(i) = (1..t.len()).find(|&i| t[i] <= t[i - 1]) {
        return Err(invalid(
            file,
            format!(
                "time does not increase from data row {} ({} s) to row {i} ({} s)",
                i - 1,
                t[i - 1],
                t[i]
            ),
        ));
    }
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    let uniform = steps
        .iter()
        .all(|d| (d - median).abs() <= UNIFORM_SAMPLING_TOLERANCE * median);
    let span = t[t.len() - 1] - t[0];
    if uniform {
        return Ok(UniformRows {
            rows: s.rows.clone(),
            step: span / (t.len() - 1) as f64,
            note: None,
        });
    }
    let n = (span / median).floor() as usize + 1;
    let mut i = 0;
    let rows = (0..n)
        .map(|k| {
            let tk = t[0] + k as f64 * median;
            while i + 2 < t.len() && t[i + 1] <= tk {
                i += 1;
            }
            let w = ((tk - t[i]) / (t[i + 1] - t[i])).clamp(0.0, 1.0);
            let (a, b) = (&s.rows[i], &s.rows[i + 1]);
            a.iter().zip(b).map(|(x, y)| x + w * (y - x)).collect()
        })
        .collect();
    let note = format!(
        "time steps from {:.2} to {:.2} ms: resampled at the median step, {:.2} ms ({} rows to {n})",
        1e3 * steps[0],
        1e3 * steps[steps.len() - 1],
        1e3 * median,
        t.len()
    );
    Ok(UniformRows {
        rows,
        step: median,
        note: Some(note),
    })
}

/// The configurations of `model` that the OpenSim coordinates in `s` (read
/// from `file`) describe, in `convention` or the one found (capture module
/// docs); each row's time from its `time` column.
pub fn configurations_from_coordinates(
    model: &Model,
    s: &Storage,
    file: &str,
    convention: Option<Convention>,
) -> Result<CoordinateFrames, CaptureError> {
    if s.columns.first().map(|c| c.to_ascii_lowercase()) != Some("time".into()) {
        return Err(invalid(
            file,
            format!(
                "the first column is '{}', not time",
                s.columns.first().map_or("", |c| c.as_str())
            ),
        ));
    }
    let to_rad = match s.in_degrees {
        Some(true) => 1f64.to_radians(),
        Some(false) => 1.0,
        None => {
            return Err(invalid(
                file,
                "the header has no inDegrees line (inDegrees=yes for angles in degrees, =no for radians)"
                    .into(),
            ));
        }
    };
    if let Some((i, c)) = s.rows.iter().enumerate().find_map(|(i, r)| {
        r.iter()
            .position(|v| !v.is_finite())
            .map(|c| (i, s.columns[c].clone()))
    }) {
        return Err(invalid(
            file,
            format!("column {c}, data row {i}: not a finite number"),
        ));
    }
    let root = &model.bodies[0];
    if root.joint != JointKind::Free {
        return Err(invalid(
            file,
            format!("model {}: the root joint is not free", model.source),
        ));
    }
    // Required columns.
    let mut required: Vec<String> = PELVIS
        .iter()
        .map(|t| t.name.to_string())
        .chain(PELVIS_TRANSLATIONS.iter().map(|n| n.to_string()))
        .collect();
    for j in coordinate_axes() {
        let suffixes: &[&str] = if j.sided { &["_r", "_l"] } else { &[""] };
        for suffix in suffixes {
            required.extend(
                j.turns[..j.required]
                    .iter()
                    .map(|t| format!("{}{suffix}", t.name)),
            );
        }
    }
    let missing: Vec<&String> = required.iter().filter(|n| s.column(n).is_none()).collect();
    if !missing.is_empty() {
        return Err(CaptureError::MissingColumns {
            file: file.to_string(),
            missing: missing
                .iter()
                .map(|m| m.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            columns: s.columns[1..].join(", "),
        });
    }
    let col = |n: &str| s.column(n).expect("checked above");
    let knees = [col("knee_angle_r"), col("knee_angle_l")];
    let (convention, why) = convention_of(s, file, knees, to_rad.to_degrees(), convention)?;
    let UniformRows {
        rows,
        step: frame_time,
        note: resampled,
    } = uniform_rows(s, file)?;
    let mut notes = vec![format!(
        "OpenSim coordinates in the {} convention ({why})",
        convention.name()
    )];
    notes.extend(resampled);
    // The neutral world orientation of every body.
    let mut data = Data::new(model);
    forward_kinematics_positions(model, &mut data, &model.neutral());
    let neutral: Vec<DMat3> = data.pose.iter().map(|p| p.rot).collect();
    let mut used = vec![false; s.columns.len()];
    used[0] = true;
    let mut use_col = |n: &str| {
        let c = s.column(n);
        if let Some(c) = c {
            used[c] = true;
        }
        c
    };
    let pelvis_turns: Vec<(DVec3, Option<usize>, f64)> = PELVIS
        .iter()
        .map(|t| (axis_of(t, 1.0, convention), use_col(t.name), 0.0))
        .collect();
    let translations = PELVIS_TRANSLATIONS.map(|n| use_col(n).expect("checked above"));
    let mut joints = vec![];
    let mut undriven: Vec<String> = vec![];
    let mut unjointed: Vec<String> = vec![];
    for j in coordinate_axes() {
        let sides: Vec<(&str, &str, f64)> = if j.sided {
            SIDES.to_vec()
        } else {
            vec![("", "", 1.0)]
        };
        for (body_suffix, suffix, mirror) in sides {
            let names: Vec<String> = j
                .turns
                .iter()
                .map(|t| format!("{}{suffix}", t.name))
                .collect();
            let bodies: Vec<usize> = j
                .bodies
                .iter()
                .filter_map(|b| model.body_index(&format!("{b}{body_suffix}")))
                .filter(|&b| model.bodies[b].joint != JointKind::Fixed)
                .collect();
            if bodies.is_empty() {
                // Our model lacks the joint: its columns stay unused (listed as ignored).
                continue;
            }
            let columns: Vec<Option<usize>> = names.iter().map(|n| use_col(n)).collect();
            if columns.iter().all(Option::is_none) {
                undriven.push(
                    j.bodies
                        .iter()
                        .map(|b| format!("{b}{body_suffix}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                );
                continue;
            }
            let turns: Vec<(DVec3, Option<usize>, f64)> = j
                .turns
                .iter()
                .zip(&columns)
                .map(|(t, &c)| (axis_of(t, mirror, convention), c, t.zero_deg.to_radians()))
                .collect();
            let fraction = if j.split {
                1.0 / bodies.len() as f64
            } else {
                1.0
            };
            let mut drives = vec![];
            for &b in &bodies {
                let body = &model.bodies[b];
                match body.joint {
                    JointKind::Ball => drives.push(Drive::Ball {
                        q: body.idx_q,
                        neutral: neutral[b],
                        fraction,
                    }),
                    JointKind::Revolute { axis } => {
                        let hinge = neutral[b] * axis;
                        let best = turns
                            .iter()
                            .enumerate()
                            .filter(|(_, t)| t.1.is_some())
                            .max_by(|x, y| {
                                x.1.0.dot(hinge).abs().total_cmp(&y.1.0.dot(hinge).abs())
                            })
                            .expect("a turn has a column");
                        let cos = best.1.0.dot(hinge);
                        if cos.abs() < HINGE_AXIS_COS_MIN {
                            return Err(invalid(
                                file,
                                format!(
                                    "model {}: {} is a hinge about {hinge:?}, {:.0}° from the axis of {}",
                                    model.source,
                                    body.name,
                                    cos.abs().acos().to_degrees(),
                                    names[best.0]
                                ),
                            ));
                        }
                        for (k, t) in turns.iter().enumerate() {
                            if k != best.0 && t.1.is_some() {
                                unjointed.push(format!("{} ({} is a hinge)", names[k], body.name));
                            }
                        }
                        drives.push(Drive::Hinge {
                            q: body.idx_q,
                            turn: best.0,
                            sign: cos.signum(),
                        });
                    }
                    JointKind::Free | JointKind::Fixed => {
                        return Err(invalid(
                            file,
                            format!(
                                "model {}: {} has a {} joint",
                                model.source,
                                body.name,
                                body.joint.name()
                            ),
                        ));
                    }
                }
            }
            joints.push(Joint { turns, drives });
        }
    }
    let ignored: Vec<&str> = s
        .columns
        .iter()
        .zip(&used)
        .filter(|(_, u)| !**u)
        .map(|(c, _)| c.as_str())
        .collect();
    if !ignored.is_empty() {
        notes.push(format!(
            "ignored (no such joint in the model): {}",
            ignored.join(", ")
        ));
    }
    if !unjointed.is_empty() {
        notes.push(format!("ignored: {}", unjointed.join(", ")));
    }
    if !undriven.is_empty() {
        notes.push(format!(
            "not in the file, kept at the zero pose: {}",
            undriven.join("; ")
        ));
    }
    let rotation = |turns: &[(DVec3, Option<usize>, f64)], row: &[f64]| {
        let at = |value: &dyn Fn(Option<usize>, f64) -> f64| {
            turns.iter().fold(DQuat::IDENTITY, |r, &(axis, c, zero)| {
                r * DQuat::from_axis_angle(axis, value(c, zero))
            })
        };
        let zero = at(&|_, z| z);
        (at(&|c, z| c.map_or(z, |c| row[c] * to_rad)) * zero.inverse()).normalize()
    };
    let mut frames: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    for row in &rows {
        let mut q = model.neutral();
        let p = from_opensim(DVec3::from_array(translations.map(|c| row[c])));
        let r = rotation(&pelvis_turns, row) * DQuat::from_mat3(&neutral[0]);
        q[root.idx_q..root.idx_q + 3].copy_from_slice(&p.to_array());
        q[root.idx_q + 3..root.idx_q + 7].copy_from_slice(&r.normalize().to_array());
        for j in &joints {
            let r = rotation(&j.turns, row);
            for d in &j.drives {
                match *d {
                    Drive::Ball {
                        q: k,
                        neutral,
                        fraction,
                    } => {
                        let part = if fraction == 1.0 {
                            r
                        } else {
                            DQuat::from_scaled_axis(r.to_scaled_axis() * fraction)
                        };
                        let n = DQuat::from_mat3(&neutral);
                        q[k..k + 4]
                            .copy_from_slice(&(n.inverse() * part * n).normalize().to_array());
                    }
                    Drive::Hinge { q: k, turn, sign } => {
                        let (_, c, zero) = j.turns[turn];
                        q[k] += sign * (c.map_or(zero, |c| row[c] * to_rad) - zero);
                    }
                }
            }
        }
        // Quaternions stay in one hemisphere from frame to frame.
        if let Some(prev) = frames.last() {
            for b in &model.bodies {
                let k = match b.joint {
                    JointKind::Free => b.idx_q + 3,
                    JointKind::Ball => b.idx_q,
                    _ => continue,
                };
                let dot: f64 = (0..4).map(|i| q[k + i] * prev[k + i]).sum();
                if dot < 0.0 {
                    q[k..k + 4].iter_mut().for_each(|x| *x = -*x);
                }
            }
        }
        frames.push(q);
    }
    Ok(CoordinateFrames {
        frames,
        frame_time,
        convention,
        notes,
    })
}
