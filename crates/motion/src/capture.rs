//! Motion-capture walks as reference cycles: a BVH clip retargeted onto a
//! model, one gait cycle cut between two consecutive left-foot strikes, made
//! periodic (and left/right symmetric on request), and checked.
//!
//! ## Joint mapping by name ([`capture_mapping`])
//! A BVH joint's name, after dropping a namespace up to its last `:`
//! (Mixamo's `mixamorig:`) and a `Character1_` prefix (MotionBuilder's, as in
//! GaitNet's `walk.bvh`), is compared case-insensitively with the names
//! below (`{S}` is `Left` / `Right`, `{s}` the model's `L` / `R` suffix);
//! the model's own body names (clips [`crate::bvh::configurations_to_bvh`]
//! writes) also match themselves.
//!
//! | model body | BVH joint names |
//! |---|---|
//! | `Pelvis` | `Hips`, `Pelvis`, `Root` |
//! | `Femur{s}` | `{S}UpLeg`, `{S}Thigh`, `{S}Hip`, `{S}Femur` |
//! | `Tibia{s}` | `{S}Leg`, `{S}Shin`, `{S}Knee`, `{S}LowLeg`, `{S}Tibia` |
//! | `Talus{s}` | `{S}Foot`, `{S}Ankle`, `{S}Talus` |
//! | `FootThumb{s}`, `FootPinky{s}` | `{S}ToeBase`, `{S}Toe`, `{S}Toes` |
//! | `Spine` | `Spine`, `Abdomen`, `LowerBack` |
//! | `Torso` | `Spine1`, `Chest`, `Spine2` |
//! | `Neck` | `Neck` |
//! | `Head` | `Head` |
//! | `Shoulder{s}` | `{S}Shoulder`, `{S}Collar`, `{S}Clavicle` |
//! | `Arm{s}` | `{S}Arm`, `{S}UpArm`, `{S}Humerus` |
//! | `ForeArm{s}` | `{S}ForeArm`, `{S}LowArm`, `{S}Radius` |
//! | `Hand{s}` | `{S}Hand`, `{S}Wrist` |
//!
//! The pelvis and both legs (femur, tibia, talus) are required; bodies
//! without a match stay at their zero pose. Joint rotations are carried over
//! as [`crate::bvh::bvh_to_configurations`] does, so the clip's rest pose
//! must be the model's zero pose (legs straight down, y up).
//!
//! ## Scale
//! The root path is scaled by the model's leg length over the clip's (thigh
//! plus shank: the knee and ankle offsets of the clip, the tibia and talus
//! joint placements of the model, each the mean of both sides), which also
//! converts the clip's length unit.
//!
//! ## The cycle
//! A foot is *on the ground* in a frame when one of its contact corners is
//! within `contact_height` of the clip's ground level (the lowest corner of
//! the whole clip) and moves horizontally slower than `contact_speed`; runs
//! shorter than `min_contact_frames` are ignored. A *strike* is the first
//! frame of a run (with the 2 cm default band, a frame or three before the
//! heel touches at 120 Hz). The cycle runs from a left strike to the next
//! one with a right strike at 30–70 % of it; of all such cycles the one
//! with the least stance slide is taken. It is
//! then
//! 1. turned about y so that its root travels along +z, its root moved to
//!    z = 0 at the strike and to a zero mean lateral position;
//! 2. made periodic: the joint coordinates' end-to-start difference (and the
//!    root's lateral and vertical drift and heading change) is removed
//!    linearly over the cycle;
//! 3. resampled to an even number of frames, at the clip's frame rate or the
//!    nearest even count to it;
//! 4. with `symmetrise`, replaced by the mean of itself and its mirror image
//!    half a cycle later, so that frame k + N/2 is frame k mirrored and moved
//!    half a stride forward (the half-cycle symmetry of the generated cycle);
//! 5. lowered or raised so that its lowest corner touches the ground.
//!
//! A cycle whose touching corners slide more than `max_slide` during a
//! stance (the slide measure of the generated cycle's tests) is refused.
//! Errors name the file and what is wrong.

use crate::bvh::{Bvh, BvhMapping};
use crate::reference_gait::{ReferenceCycle, interpolate};
use glam::{DQuat, DVec3};
use skeleton::{Data, JointKind, JointVector, Model, difference, forward_kinematics_positions, integrate_in_place};
use thiserror::Error;

/// Errors of making a reference cycle from a capture; each names the file.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CaptureError {
    /// The clip lacks joints the model needs.
    #[error("{file}: no BVH joint for {missing} (joints of the clip: {joints}; the accepted names are listed in motion::capture)")]
    MissingJoints {
        /// The clip.
        file: String,
        /// The model bodies without a joint, with the names tried.
        missing: String,
        /// The clip's joint names.
        joints: String,
    },
    /// No complete cycle between two left-foot strikes.
    #[error("{file}: no gait cycle found: {why}")]
    NoCycle {
        /// The clip.
        file: String,
        /// What was found instead.
        why: String,
    },
    /// The stance foot slides more than allowed.
    #[error("{file}: the {foot} foot slides {slide_mm:.1} mm during a stance of the best cycle (frames {from}–{to}); the limit is {limit_mm:.1} mm")]
    Sliding {
        /// The clip.
        file: String,
        /// `left` or `right`.
        foot: &'static str,
        /// Largest slide, mm.
        slide_mm: f64,
        /// The limit, mm.
        limit_mm: f64,
        /// First and last clip frame of the cycle.
        from: usize,
        /// Last clip frame.
        to: usize,
    },
    /// Anything else about the clip or the model.
    #[error("{file}: {message}")]
    Invalid {
        /// The clip.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// Settings of [`captured_cycle`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaptureOptions {
    /// Make the cycle left/right symmetric (see the module docs).
    pub symmetrise: bool,
    /// Largest stance slide accepted, m.
    pub max_slide: f64,
    /// A foot within this height of the clip's ground level can be on the ground, m.
    pub contact_height: f64,
    /// A foot moving faster than this horizontally is in the air, m/s.
    pub contact_speed: f64,
    /// Shorter contact runs are ignored, frames.
    pub min_contact_frames: usize,
}

impl Default for CaptureOptions {
    fn default() -> Self {
        CaptureOptions { symmetrise: false, max_slide: 0.03, contact_height: 0.02, contact_speed: 0.5, min_contact_frames: 3 }
    }
}

/// A captured reference cycle and what was found on the way.
#[derive(Clone, Debug, PartialEq)]
pub struct CapturedCycle {
    /// The cycle on the model (frame 0: the left strike).
    pub cycle: ReferenceCycle,
    /// Clip frames of the two left strikes that bound it.
    pub strikes: (usize, usize),
    /// Phase of the right strike, cycles after the left (before symmetrising).
    pub right_strike: f64,
    /// Stance of the left and right foot, from its strike to its toe-off, fraction of the cycle (before symmetrising).
    pub stance: [f64; 2],
    /// Largest stance slide of each foot over the cycle (left, right), m.
    pub slide: [f64; 2],
    /// Metres of model per clip length unit.
    pub length_scale: f64,
}

/// The model bodies and the BVH names that drive them (see the module docs).
fn name_table() -> Vec<(String, Vec<String>)> {
    let mut table: Vec<(String, Vec<String>)> = [
        ("Pelvis", &["Hips", "Pelvis", "Root"][..]),
        ("Spine", &["Spine", "Abdomen", "LowerBack"]),
        ("Torso", &["Spine1", "Chest", "Spine2"]),
        ("Neck", &["Neck"]),
        ("Head", &["Head"]),
    ]
    .iter()
    .map(|(b, n)| (b.to_string(), n.iter().map(|s| s.to_string()).collect()))
    .collect();
    let limbs: [(&[&str], &[&str]); 8] = [
        (&["Femur"], &["UpLeg", "Thigh", "Hip", "Femur"]),
        (&["Tibia"], &["Leg", "Shin", "Knee", "LowLeg", "Tibia"]),
        (&["Talus"], &["Foot", "Ankle", "Talus"]),
        (&["FootThumb", "FootPinky"], &["ToeBase", "Toe", "Toes"]),
        (&["Shoulder"], &["Shoulder", "Collar", "Clavicle"]),
        (&["Arm"], &["Arm", "UpArm", "Humerus"]),
        (&["ForeArm"], &["ForeArm", "LowArm", "Radius"]),
        (&["Hand"], &["Hand", "Wrist"]),
    ];
    for (s, side) in [("L", "Left"), ("R", "Right")] {
        for (bodies, names) in &limbs {
            for body in *bodies {
                table.push((format!("{body}{s}"), names.iter().map(|n| format!("{side}{n}")).collect()));
            }
        }
    }
    table
}

/// A joint name without its namespace and `Character1_` prefix, lower case.
fn bare_name(name: &str) -> String {
    let name = name.rsplit(':').next().unwrap_or(name);
    name.strip_prefix("Character1_").unwrap_or(name).to_lowercase()
}

/// The bodies of `model` that must be driven: the pelvis and both legs.
const REQUIRED: [&str; 7] = ["Pelvis", "FemurL", "TibiaL", "TalusL", "FemurR", "TibiaR", "TalusR"];

/// The joint mapping of `bvh` onto `model` by name (module docs), with
/// `length_scale` 1 (see [`leg_length_scale`]).
pub fn capture_mapping(model: &Model, bvh: &Bvh) -> Result<BvhMapping, CaptureError> {
    let names: Vec<String> = bvh.joints().iter().map(|j| bare_name(&j.name)).collect();
    let mut joints = vec![];
    let mut missing = vec![];
    for (body, accepted) in name_table() {
        if model.body_index(&body).is_none() {
            continue;
        }
        let own = body.to_lowercase();
        let found = std::iter::once(&own).chain(accepted.iter()).find_map(|n| names.iter().position(|j| *j == n.to_lowercase()));
        match found {
            Some(j) => joints.push((body, bvh.joints()[j].name.clone())),
            None if REQUIRED.contains(&body.as_str()) => missing.push(format!("{body} ({})", accepted.join(", "))),
            None => {}
        }
    }
    if !missing.is_empty() {
        let joints = bvh.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(", ");
        return Err(CaptureError::MissingJoints { file: bvh.source().to_string(), missing: missing.join("; "), joints });
    }
    Ok(BvhMapping { joints, length_scale: 1.0 })
}

/// Metres of `model` per length unit of `bvh`: the model's leg length over
/// the clip's (module docs), for a `mapping` from [`capture_mapping`].
pub fn leg_length_scale(model: &Model, bvh: &Bvh, mapping: &BvhMapping) -> Result<f64, CaptureError> {
    let joint_of = |body: &str| mapping.joints.iter().find(|(b, _)| b == body).and_then(|(_, j)| bvh.joint_index(j));
    let (mut clip, mut ours) = (0.0, 0.0);
    for s in ["L", "R"] {
        for body in [format!("Tibia{s}"), format!("Talus{s}")] {
            let j = joint_of(&body).ok_or_else(|| invalid(bvh, format!("no joint mapped to {body}")))?;
            clip += bvh.joints()[j].offset.length();
            ours += model.bodies[model.body_index(&body).expect("mapped bodies exist")].placement.pos.length();
        }
    }
    if !(clip.is_finite() && clip > 0.0) {
        return Err(invalid(bvh, format!("the legs' joint offsets have zero length ({clip}): the clip's leg length is unknown")));
    }
    Ok(ours / clip)
}

fn invalid(bvh: &Bvh, message: String) -> CaptureError {
    CaptureError::Invalid { file: bvh.source().to_string(), message }
}

/// Runs of frames in which a foot is on the ground (`on`), `(first, last)`
/// inclusive, those shorter than `min_frames` left out.
fn contact_runs(on: &[bool], min_frames: usize) -> Vec<(usize, usize)> {
    let mut runs = vec![];
    let mut start = None;
    for (i, &c) in on.iter().chain(std::iter::once(&false)).enumerate() {
        match (c, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                if i - s >= min_frames {
                    runs.push((s, i - 1));
                }
                start = None;
            }
            _ => {}
        }
    }
    runs
}

/// World positions of every contact corner of `model` at each configuration.
fn corner_tracks(model: &Model, frames: &[Vec<f64>]) -> Vec<Vec<DVec3>> {
    let mut data = Data::new(model);
    frames
        .iter()
        .map(|q| {
            forward_kinematics_positions(model, &mut data, q);
            data.contact.points.iter().map(|p| data.pose[p.body].point_to_parent(p.local)).collect()
        })
        .collect()
}

/// For the `corners` of a foot (indices into a track), the largest
/// horizontal slide of a corner while it stays within `touch` of `ground` in
/// frames where the foot is on the ground (`on`).
fn stance_slide(tracks: &[Vec<DVec3>], on: &[bool], corners: &[usize], ground: f64, touch: f64) -> f64 {
    let mut slide = 0.0f64;
    for &c in corners {
        let mut start: Option<DVec3> = None;
        for (frame, &on) in tracks.iter().zip(on) {
            let p = frame[c];
            if on && p.y - ground <= touch {
                let s = *start.get_or_insert(p);
                slide = slide.max(DVec3::new(p.x - s.x, 0.0, p.z - s.z).length());
            } else {
                start = None;
            }
        }
    }
    slide
}

/// The reference cycle of a motion-capture walk `bvh` on `model` (module docs).
pub fn captured_cycle(model: &Model, bvh: &Bvh, opts: &CaptureOptions) -> Result<CapturedCycle, CaptureError> {
    let file = bvh.source().to_string();
    let mut mapping = capture_mapping(model, bvh)?;
    let scale = leg_length_scale(model, bvh, &mapping)?;
    mapping.length_scale = scale;
    let frames = crate::bvh::bvh_to_configurations(model, bvh, &mapping).map_err(|e| invalid(bvh, e.to_string()))?;
    let dt = bvh.frame_time();
    if frames.len() < 4 {
        return Err(CaptureError::NoCycle { file, why: format!("the clip has {} frames", frames.len()) });
    }
    // Feet on the ground, frame by frame.
    let tracks = corner_tracks(model, &frames);
    let data = Data::new(model);
    let feet = [model.body_index("TalusL"), model.body_index("TalusR")];
    let foot_corners: Vec<Vec<usize>> = feet
        .iter()
        .map(|foot| {
            let foot = foot.expect("mapped bodies exist");
            // The foot and the bodies below it (toes).
            let below = |b: usize| std::iter::successors(Some(b), |&x| model.bodies[x].parent).any(|a| a == foot);
            (0..data.contact.points.len()).filter(|&c| below(data.contact.points[c].body)).collect()
        })
        .collect();
    if foot_corners.iter().any(Vec::is_empty) {
        return Err(invalid(bvh, format!("model {} has no contact boxes on a foot", model.source)));
    }
    let ground = tracks.iter().flatten().map(|p| p.y).fold(f64::INFINITY, f64::min);
    let mut runs = [vec![], vec![]];
    let mut on = [vec![], vec![]];
    for (side, r) in runs.iter_mut().enumerate() {
        on[side] = (0..frames.len())
            .map(|f| {
                let (a, b) = (f.saturating_sub(1), (f + 1).min(frames.len() - 1));
                foot_corners[side].iter().any(|&c| {
                    let (pa, pb) = (tracks[a][c], tracks[b][c]);
                    let speed = DVec3::new(pb.x - pa.x, 0.0, pb.z - pa.z).length() / (dt * (b - a) as f64);
                    tracks[f][c].y - ground < opts.contact_height && speed < opts.contact_speed
                })
            })
            .collect();
        *r = contact_runs(&on[side], opts.min_contact_frames);
    }
    let strikes: Vec<usize> = runs[0].iter().map(|r| r.0).filter(|&s| s > 0).collect();
    if strikes.len() < 2 {
        return Err(CaptureError::NoCycle {
            file,
            why: format!(
                "{} left-foot strike(s) and {} right over {} frames ({:.2} s); a cycle needs two left strikes",
                strikes.len(),
                runs[1].iter().filter(|r| r.0 > 0).count(),
                frames.len(),
                frames.len() as f64 * dt
            ),
        });
    }
    // The candidate cycles, the least sliding first; each must hold a right strike.
    let mut candidates = vec![];
    for w in strikes.windows(2) {
        let (a, b) = (w[0], w[1]);
        // A walking cycle: the right strike between 30 and 70 % of it.
        let Some(right) = runs[1].iter().find(|r| (r.0 as f64 - a as f64) / (b - a) as f64 > 0.3 && (r.0 as f64 - a as f64) / ((b - a) as f64) < 0.7) else {
            continue;
        };
        let slide = [0, 1].map(|side| stance_slide(&tracks[a..=b], &on[side][a..=b], &foot_corners[side], ground, opts.contact_height));
        candidates.push((a, b, right.0, slide));
    }
    let Some(&(a, b, right, slide)) = candidates.iter().min_by(|x, y| x.3[0].max(x.3[1]).total_cmp(&y.3[0].max(y.3[1]))) else {
        return Err(CaptureError::NoCycle {
            file, why: format!("no right-foot strike at 30–70 % of a cycle between the left strikes at frames {strikes:?}")
        });
    };
    let worst = if slide[0] >= slide[1] { 0 } else { 1 };
    if slide[worst] > opts.max_slide {
        return Err(CaptureError::Sliding {
            file,
            foot: ["left", "right"][worst],
            slide_mm: slide[worst] * 1e3,
            limit_mm: opts.max_slide * 1e3,
            from: a,
            to: b,
        });
    }
    let n_clip = b - a;
    let phase_of = |f: usize| (f as f64 - a as f64) / n_clip as f64;
    // Each foot's stance: from its strike to the frame after its run ends.
    let stance =
        [(0, a), (1, right)].map(|(side, strike)| runs[side].iter().find(|r| r.0 == strike).map_or(f64::NAN, |r| (r.1 + 1 - strike) as f64 / n_clip as f64));
    let cycle = periodic_cycle(model, &frames[a..=b], dt, opts.symmetrise).map_err(|m| invalid(bvh, m))?;
    Ok(CapturedCycle { cycle, strikes: (a, b), right_strike: phase_of(right), stance, slide, length_scale: scale })
}

/// The periodic cycle of `clip` (its first and last frames one cycle apart),
/// steps 1–5 of the module docs.
fn periodic_cycle(model: &Model, clip: &[Vec<f64>], dt: f64, symmetrise: bool) -> Result<ReferenceCycle, String> {
    if model.bodies[0].joint != JointKind::Free {
        return Err(format!("model {}: the root joint is not free", model.source));
    }
    let n_clip = clip.len() - 1;
    // 1. Heading: the root's travel along +z.
    let travel = DVec3::new(clip[n_clip][0] - clip[0][0], 0.0, clip[n_clip][2] - clip[0][2]);
    if travel.length() < 1e-3 {
        return Err(format!("the root travels {:.1} mm over the cycle: not a walk", travel.length() * 1e3));
    }
    let heading = DQuat::from_rotation_y(f64::atan2(-travel.x, travel.z));
    let origin = DVec3::new(clip[0][0], 0.0, clip[0][2]);
    let mut frames: Vec<Vec<f64>> = clip
        .iter()
        .map(|q| {
            let mut q = q.clone();
            let p = heading * (DVec3::new(q[0], q[1], q[2]) - origin);
            let r = (heading * DQuat::from_xyzw(q[3], q[4], q[5], q[6])).normalize();
            q[..7].copy_from_slice(&[p.x, p.y, p.z, r.x, r.y, r.z, r.w]);
            q
        })
        .collect();
    let stride = frames[n_clip][2];
    // 2. Periodic: end-to-start differences removed linearly.
    let mut end = frames[n_clip].clone();
    end[2] -= stride;
    let mut gap = vec![0.0; model.nv];
    difference(model, &frames[0], &end, &mut gap);
    let turn = DQuat::from_xyzw(end[3], end[4], end[5], end[6]) * DQuat::from_xyzw(frames[0][3], frames[0][4], frames[0][5], frames[0][6]).inverse();
    let (dx, dy) = (end[0] - frames[0][0], end[1] - frames[0][1]);
    for (k, q) in frames.iter_mut().enumerate() {
        let t = k as f64 / n_clip as f64;
        let mut joints = gap.clone();
        joints[..6].iter_mut().for_each(|x| *x = 0.0);
        joints.iter_mut().for_each(|x| *x *= -t);
        integrate_in_place(model, q, &joints, 1.0);
        q[0] -= t * dx;
        q[1] -= t * dy;
        let r = (DQuat::IDENTITY.slerp(turn, t).inverse() * DQuat::from_xyzw(q[3], q[4], q[5], q[6])).normalize();
        q[3..7].copy_from_slice(&r.to_array());
    }
    frames.pop();
    let mean_x = frames.iter().map(|q| q[0]).sum::<f64>() / frames.len() as f64;
    frames.iter_mut().for_each(|q| q[0] -= mean_x);
    // 3. An even number of frames.
    let n = 2 * ((n_clip as f64 / 2.0).round() as usize).max(2);
    let period = n_clip as f64 * dt;
    let unrolled = |k: i64| {
        let mut q = frames[k.rem_euclid(n_clip as i64) as usize].clone();
        q[2] += stride * k.div_euclid(n_clip as i64) as f64;
        q
    };
    let resampled: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            let x = k as f64 * n_clip as f64 / n as f64;
            let i = x.floor();
            interpolate(model, &unrolled(i as i64), &unrolled(i as i64 + 1), x - i)
        })
        .collect();
    let mut cycle = ReferenceCycle { frames: resampled, frame_time: period / n as f64, stride, hip_excursion_scale: 1.0 };
    // 4. Symmetric.
    if symmetrise {
        model.mirror_available().map_err(|e| format!("--symmetrise needs a left/right symmetric model: {e}"))?;
        let half = n / 2;
        let mirrored = |k: usize| -> Result<Vec<f64>, String> {
            let mut q = model.mirror(&cycle.frame((k + half) as i64), JointVector::Configuration)?;
            q[2] -= stride / 2.0;
            Ok(q)
        };
        let first: Vec<Vec<f64>> = (0..half).map(|k| Ok(interpolate(model, &cycle.frames[k], &mirrored(k)?, 0.5))).collect::<Result<_, String>>()?;
        let second: Vec<Vec<f64>> = first
            .iter()
            .map(|q| {
                let mut m = model.mirror(q, JointVector::Configuration)?;
                m[2] += stride / 2.0;
                Ok(m)
            })
            .collect::<Result<_, String>>()?;
        cycle.frames = first.into_iter().chain(second).collect();
    }
    // 5. On the ground.
    let lowest = corner_tracks(model, &cycle.frames).iter().flatten().map(|p| p.y).fold(f64::INFINITY, f64::min);
    if !lowest.is_finite() {
        return Err(format!("model {} has no contact corners", model.source));
    }
    cycle.frames.iter_mut().for_each(|q| q[1] -= lowest);
    Ok(cycle)
}
