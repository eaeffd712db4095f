//! Motion-capture walks as reference cycles: a BVH clip or an OpenSim
//! inverse-kinematics result retargeted onto a model, one gait cycle cut
//! between two consecutive left-foot strikes, made periodic (and left/right
//! symmetric on request), and checked. [`load_captured_cycle`] reads a file
//! by its extension: `.bvh` or `.mot`.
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
//! ## OpenSim coordinates (`.mot`, [`captured_cycle_from_coordinates`])
//! An inverse-kinematics result of OpenSim ([`crate::storage`] reads the
//! file: a `time` column and the coordinates, `inDegrees=yes` or `=no`
//! required) of the common full-body models, Rajagopal et al. 2016 (and its
//! 2015 release and the Rajagopal–Lai–Uhlrich 2023 model), gait2392 and
//! gait2354 (and Hamner et al. 2010, which shares gait2392's), is mapped
//! onto the model by coordinate name ([`crate::opensim`]). OpenSim's frame
//! has x forward, y up, z to the right; an axis `(x, y, z)` of OpenSim's is
//! `(−z, y, x)` of ours, and each model's zero pose is taken for the other's
//! (legs straight down, arms hanging, feet forward), so the offsets between
//! the two models' segment frames (the OpenSim pelvis frame against the
//! plane of the iliac spines, say) carry over into the angles. Each joint's
//! rotation is its coordinates' rotations composed body-fixed in the order
//! listed, as OpenSim's joints compose them, about these axes of ours for
//! the right side (the left side's mirror: the y and z components of every
//! axis turn over, so equal values are mirror-image motions, as in the
//! OpenSim models); the oblique axes are those of the models' files at the
//! zero pose (all five share them).
//!
//! | OpenSim coordinates | model joint | axes (ours, right side) |
//! |---|---|---|
//! | `pelvis_tilt`, `pelvis_list`, `pelvis_rotation` | root rotation (`Pelvis`) | −x, +z, +y |
//! | `pelvis_tx`, `pelvis_ty`, `pelvis_tz` | root position, m | along +z, +y, −x |
//! | `hip_flexion_{r,l}`, `hip_adduction_{r,l}`, `hip_rotation_{r,l}` | `Femur{R,L}` | −x, +z, +y |
//! | `knee_angle_{r,l}` | `Tibia{R,L}` (hinge) | +x (Rajagopal), −x (gait2392) |
//! | `ankle_angle_{r,l}`, `subtalar_angle_{r,l}` | `Talus{R,L}` | (−0.979, −0.174, −0.105), (0.121, 0.605, 0.787) |
//! | `mtp_angle_{r,l}` | `FootThumb{R,L}` and `FootPinky{R,L}` (hinges, each the whole angle) | +x (Rajagopal), −x (gait2392), 35.5° oblique in the files |
//! | `lumbar_extension`, `lumbar_bending`, `lumbar_rotation` | `Spine` and `Torso`, half the rotation each | −x, +z, +y |
//! | `arm_flex_{r,l}`, `arm_add_{r,l}`, `arm_rot_{r,l}` | `Arm{R,L}` (`Shoulder{R,L}` stays at zero) | −x, +z, +y |
//! | `elbow_flex_{r,l}` | `ForeArm{R,L}` (hinge) | (−0.974, 0.022, 0.226) |
//! | `pro_sup_{r,l}`, `wrist_flex_{r,l}`, `wrist_dev_{r,l}` | `Hand{R,L}` (forearm rotation lumped into the wrist) | (−0.002, 0.998, 0.056), −x, +z |
//!
//! A hinge of ours takes the whole angle of its coordinate, with the sign of
//! the cosine between the two axes (within 45°). The pelvis rows make
//! anterior tilt *negative* `pelvis_tilt`; the hips', ankles' and arms' rows
//! make flexion, adduction, internal rotation, dorsiflexion and inversion
//! positive on both sides, our clinical senses. Our hand's zero pose is the
//! neutral forearm (palm facing the thigh), which is `pro_sup` = 90° in
//! Rajagopal's model (0°: palm forward), so the hand turns by the rotation
//! from that pose. A coordinate the file lacks takes its value at our zero
//! pose (0; `pro_sup` 90°); the pelvis's six, both hips', knees' and
//! ankles' are required, and a file without one is refused, naming the
//! column ([`CaptureError::MissingColumns`]). Columns of joints the model
//! lacks (`knee_angle_r_beta` of Rajagopal's patella, any coordinate
//! not in the table) are ignored; [`CapturedCycle::describe`] lists them, the joints
//! left at the zero pose, the convention and why. Our ball ankle's rotation
//! about the shank (the generated cycle's 7° toe-out) has no coordinate in
//! these models, whose two ankle axes carry two of its three rotations.
//!
//! **Convention.** The two families' knees and toes turn in opposite senses
//! (gait2392's `knee_angle` is negative in flexion, Rajagopal's positive;
//! gait2392's `mtp_angle` is positive in toe extension, Rajagopal's in
//! flexion; the other coordinates agree). It is
//! [`CaptureOptions::opensim_convention`] when given (`gaitnet simulate
//! --mot-convention`); else the model named in the file's header (`Rajagopal`,
//! or `gait2392`, `gait2354`, `3DGaitModel2392`, `Hamner`: OpenSim's
//! inverse-kinematics tool writes none); else the knees' sign over the clip:
//! a walk flexes both knees past 20° in one sense and less than 10° in the
//! other ([`crate::opensim::KNEE_FLEXION_SEEN_DEG`]). A header that names
//! one family while the knees flex in the other's sense, or knees that say
//! neither, are an error asking for the option.
//!
//! **Time.** Frames are the rows, their time step the `time` column's: steps
//! within 1 % of the median step ([`crate::opensim::UNIFORM_SAMPLING_TOLERANCE`])
//! are taken as uniform, else the rows are linearly resampled at the median
//! step (dropped frames) and the note says so; time that does not increase
//! is an error.
//!
//! **Scale.** The file's lengths are metres, so the length scale is 1: the
//! root's horizontal path is then fitted to the grounded feet as a BVH
//! clip's (below), which gives the model's own stride for the subject's
//! joint angles, and the vertical path keeps the subject's excursions, the
//! feet put on the ground by step 5.
//!
//! From here on a `.mot` file's configurations are cut, checked and
//! symmetrised exactly as a BVH clip's ("clip frames" are its rows).
//!
//! ## Scale (BVH)
//! The root path is scaled by the model's leg length over the clip's (thigh
//! plus shank: the knee and ankle offsets of the clip, the tibia and talus
//! joint placements of the model, each the mean of both sides), which also
//! converts the clip's length unit.
//!
//! ## The cycle
//! A foot is *on the ground* in a frame when one of its contact corners is
//! within `contact_height` of the foot's ground level (the 40th percentile of
//! its lowest corner's height over the clip: a walking foot is down ≈ 60 % of
//! the time, and the rigid-toed model's push-off dips below its stance height
//! are left out) and moves horizontally slower than `contact_speed`; runs
//! shorter than `min_contact_frames` are ignored. A *strike* is the first
//! frame of a run (with the 2 cm default band, a frame or three before the
//! heel touches at 120 Hz) that follows at least `min_contact_frames` frames
//! off the ground (a shorter gap, as a toe rising slowly after a frame above
//! the speed limit, is not a swing). The cycle runs from a left strike to the next
//! one with a right strike at 30–70 % of it. A treadmill walk (its feet near
//! the ground, within `contact_height` of their ground level, moving by the
//! median of their horizontal velocities faster than `contact_speed`, while
//! its root travels less than a quarter of that speed; OpenSim's own example
//! walks are such) first has the belt's motion, the opposite of that
//! velocity, added to its root path, and the note says so. Before the cycles are cut, the
//! root's horizontal path is made to keep the grounded feet from slipping
//! (segment proportions that differ from the subject's make a rotation
//! retarget slide its feet): from frame to frame the root moves opposite to
//! the motion of each grounded foot's lowest corner relative to the root
//! (rolling contact), averaged over the grounded feet. Of all cycles the one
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
//! 5. lowered or raised so that the mean of the two feet's ground levels is
//!    at height 0 (a clip whose feet stand at different heights keeps half
//!    the difference on each side; push-off dips may go below the ground).
//!
//! A clip of exactly one cycle whose last frame runs on into its first (as
//! GaitNet's `walk.bvh`) is repeated once, moved on so that the foot on the
//! ground at the join stays put, before the strikes are searched; strike
//! frames past its end count into the repetition.
//!
//! A cycle whose touching corners (within 5 mm of their foot's ground
//! level, slow, the foot on the ground) slide more than `max_slide` during a
//! stance is refused.
//! Errors name the file and what is wrong.

use crate::bvh::{Bvh, BvhMapping};
use crate::opensim::{Convention, configurations_from_coordinates};
use crate::reference_gait::{ReferenceCycle, interpolate};
use crate::storage::Storage;
use glam::{DQuat, DVec3};
use skeleton::{
    Data, JointKind, JointVector, Model, difference, forward_kinematics_positions,
    integrate_in_place,
};
use thiserror::Error;

/// Errors of making a reference cycle from a capture; each names the file.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CaptureError {
    /// The clip lacks joints the model needs.
    #[error(
        "{file}: no BVH joint for {missing} (joints of the clip: {joints}; the accepted names are listed in motion::capture)"
    )]
    MissingJoints {
        /// The clip.
        file: String,
        /// The model bodies without a joint, with the names tried.
        missing: String,
        /// The clip's joint names.
        joints: String,
    },
    /// An OpenSim coordinates file lacks coordinates the model needs.
    #[error(
        "{file}: no column {missing} (the required OpenSim coordinates are listed in motion::capture; the file's columns: {columns})"
    )]
    MissingColumns {
        /// The file.
        file: String,
        /// The required coordinates it lacks.
        missing: String,
        /// Its column labels after `time`.
        columns: String,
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
    #[error(
        "{file}: the {foot} foot slides {slide_mm:.1} mm during a stance of the best cycle (frames {from}–{to}); the limit is {limit_mm:.1} mm"
    )]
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

/// Settings of [`captured_cycle`] and [`captured_cycle_from_coordinates`].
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
    /// The sign convention of an OpenSim coordinates file; `None`: found from the file (module docs).
    pub opensim_convention: Option<Convention>,
}

impl Default for CaptureOptions {
    fn default() -> Self {
        CaptureOptions {
            symmetrise: false,
            max_slide: 0.03,
            contact_height: 0.02,
            contact_speed: 0.5,
            min_contact_frames: 3,
            opensim_convention: None,
        }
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
    /// What the file's reader decided (an OpenSim file's convention, ignored coordinates, resampling).
    pub notes: Vec<String>,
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
                table.push((
                    format!("{body}{s}"),
                    names.iter().map(|n| format!("{side}{n}")).collect(),
                ));
            }
        }
    }
    table
}

/// A joint name without its namespace and `Character1_` prefix, lower case.
fn bare_name(name: &str) -> String {
    let name = name.rsplit(':').next().unwrap_or(name);
    name.strip_prefix("Character1_")
        .unwrap_or(name)
        .to_lowercase()
}

/// The bodies of `model` that must be driven: the pelvis and both legs.
const REQUIRED: [&str; 7] = [
    "Pelvis", "FemurL", "TibiaL", "TalusL", "FemurR", "TibiaR", "TalusR",
];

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
        let found = std::iter::once(&own)
            .chain(accepted.iter())
            .find_map(|n| names.iter().position(|j| *j == n.to_lowercase()));
        match found {
            Some(j) => joints.push((body, bvh.joints()[j].name.clone())),
            None if REQUIRED.contains(&body.as_str()) => {
                missing.push(format!("{body} ({})", accepted.join(", ")))
            }
            None => {}
        }
    }
    if !missing.is_empty() {
        let joints = bvh
            .joints()
            .iter()
            .map(|j| j.name.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        return Err(CaptureError::MissingJoints {
            file: bvh.source().to_string(),
            missing: missing.join("; "),
            joints,
        });
    }
    Ok(BvhMapping {
        joints,
        length_scale: 1.0,
        align_rest: true,
    })
}

/// Metres of `model` per length unit of `bvh`: the model's leg length over
/// the clip's (module docs), for a `mapping` from [`capture_mapping`].
pub fn leg_length_scale(
    model: &Model,
    bvh: &Bvh,
    mapping: &BvhMapping,
) -> Result<f64, CaptureError> {
    let joint_of = |body: &str| {
        mapping
            .joints
            .iter()
            .find(|(b, _)| b == body)
            .and_then(|(_, j)| bvh.joint_index(j))
    };
    let (mut clip, mut ours) = (0.0, 0.0);
    for s in ["L", "R"] {
        for body in [format!("Tibia{s}"), format!("Talus{s}")] {
            let j = joint_of(&body)
                .ok_or_else(|| invalid(bvh, format!("no joint mapped to {body}")))?;
            clip += bvh.joints()[j].offset.length();
            ours += model.bodies[model.body_index(&body).expect("mapped bodies exist")]
                .placement
                .pos
                .length();
        }
    }
    if !(clip.is_finite() && clip > 0.0) {
        return Err(invalid(
            bvh,
            format!(
                "the legs' joint offsets have zero length ({clip}): the clip's leg length is unknown"
            ),
        ));
    }
    Ok(ours / clip)
}

fn invalid(bvh: &Bvh, message: String) -> CaptureError {
    CaptureError::Invalid {
        file: bvh.source().to_string(),
        message,
    }
}

/// The strikes among a foot's contact `runs`: the first frame of each run
/// that begins at least `min_gap` frames after the previous one ended (a
/// shorter gap is a flicker at take-off, not a swing) and after frame 0.
fn strikes_of(runs: &[(usize, usize)], min_gap: usize) -> Vec<usize> {
    let mut previous_end: Option<usize> = None;
    let mut strikes = vec![];
    for &(start, end) in runs {
        if start > 0 && previous_end.is_none_or(|e| start - e > min_gap) {
            strikes.push(start);
        }
        previous_end = Some(end);
    }
    strikes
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
            data.contact
                .points
                .iter()
                .map(|p| data.pose[p.body].point_to_parent(p.local))
                .collect()
        })
        .collect()
}

/// Horizontal speed of corner `c` in frame `f` of `tracks` (frames `dt` s
/// apart), m/s: the central difference, one-sided at the ends.
fn horizontal_speed(tracks: &[Vec<DVec3>], f: usize, c: usize, dt: f64) -> f64 {
    let (a, b) = (f.saturating_sub(1), (f + 1).min(tracks.len() - 1));
    let d = tracks[b][c] - tracks[a][c];
    DVec3::new(d.x, 0.0, d.z).length() / (dt * (b - a).max(1) as f64)
}

/// A corner closer than this to its foot's ground level touches, for the slide measure, m
/// (the touch band of the generated cycle's tests).
const SLIDE_TOUCH: f64 = 0.005;

/// For the `corners` of a foot (indices into a track of frames `dt` s
/// apart), the largest horizontal slide of a corner while it touches: within
/// [`SLIDE_TOUCH`] of `ground`, slower than `opts.contact_speed`, in a frame
/// where the foot is on the ground (`on`).
fn stance_slide(
    tracks: &[Vec<DVec3>],
    on: &[bool],
    corners: &[usize],
    ground: f64,
    dt: f64,
    opts: &CaptureOptions,
) -> f64 {
    let mut slide = 0.0f64;
    for &c in corners {
        let mut start: Option<DVec3> = None;
        for (f, (frame, &on)) in tracks.iter().zip(on).enumerate() {
            let p = frame[c];
            if on
                && p.y - ground <= SLIDE_TOUCH
                && horizontal_speed(tracks, f, c, dt) < opts.contact_speed
            {
                let s = *start.get_or_insert(p);
                slide = slide.max(DVec3::new(p.x - s.x, 0.0, p.z - s.z).length());
            } else {
                start = None;
            }
        }
    }
    slide
}

/// Contact corners of each foot of `model` (the talus and the bodies below it).
fn foot_corners(model: &Model) -> Result<[Vec<usize>; 2], String> {
    let data = Data::new(model);
    let corners = ["TalusL", "TalusR"].map(|name| {
        model.body_index(name).map_or(vec![], |foot| {
            let below = |b: usize| {
                std::iter::successors(Some(b), |&x| model.bodies[x].parent).any(|a| a == foot)
            };
            (0..data.contact.points.len())
                .filter(|&c| below(data.contact.points[c].body))
                .collect()
        })
    });
    if corners.iter().any(Vec::is_empty) {
        return Err(format!(
            "model {} has no contact boxes on a foot",
            model.source
        ));
    }
    Ok(corners)
}

/// A foot's ground level: the 40th percentile over the frames of its lowest
/// corner's height (a walking foot is on the ground ≈ 60 % of the time; the
/// dips of push-off below the stance height are left out).
fn foot_ground(tracks: &[Vec<DVec3>], corners: &[usize]) -> f64 {
    let mut lowest: Vec<f64> = tracks
        .iter()
        .map(|f| {
            corners
                .iter()
                .map(|&c| f[c].y)
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    lowest.sort_by(f64::total_cmp);
    lowest[(0.4 * (lowest.len() - 1) as f64).round() as usize]
}

/// Where each foot is on the ground in `frames` (module docs).
struct Contacts {
    tracks: Vec<Vec<DVec3>>,
    ground: [f64; 2],
    on: [Vec<bool>; 2],
    runs: [Vec<(usize, usize)>; 2],
}

fn contacts(
    model: &Model,
    frames: &[Vec<f64>],
    corners: &[Vec<usize>; 2],
    dt: f64,
    opts: &CaptureOptions,
) -> Contacts {
    let tracks = corner_tracks(model, frames);
    let ground = [0, 1].map(|side| foot_ground(&tracks, &corners[side]));
    let on = [0, 1].map(|side| {
        (0..frames.len())
            .map(|f| {
                corners[side].iter().any(|&c| {
                    tracks[f][c].y - ground[side] < opts.contact_height
                        && horizontal_speed(&tracks, f, c, dt) < opts.contact_speed
                })
            })
            .collect::<Vec<bool>>()
    });
    let runs = [0, 1].map(|side| contact_runs(&on[side], opts.min_contact_frames));
    Contacts {
        tracks,
        ground,
        on,
        runs,
    }
}

/// The largest RMS joint-angle difference between the last and the first
/// frame of a clip taken for one whole cycle, rad (GaitNet's walk.bvh: 0.047;
/// 0.9 of a generated cycle: 0.095).
const CYCLIC_JOINT_RMS: f64 = 0.07;

/// A clip of one whole cycle whose last frame runs on into its first (as
/// GaitNet's `walk.bvh`, 132 frames of one cycle), repeated once, moved on so
/// that the foot on the ground at the join (the ankle that moves least over
/// the first and last two frames) stays where it is; `None` when its ends do
/// not join (joint angles [`CYCLIC_JOINT_RMS`] apart or more).
fn repeated_if_cyclic(model: &Model, frames: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let (first, last) = (&frames[0], &frames[frames.len() - 1]);
    let mut gap = vec![0.0; model.nv];
    difference(model, last, first, &mut gap);
    let joints = &gap[model.bodies[0].joint.nv()..];
    let rms = (joints.iter().map(|g| g * g).sum::<f64>() / joints.len().max(1) as f64).sqrt();
    if rms > CYCLIC_JOINT_RMS {
        return None;
    }
    // The planted foot: the talus whose origin moves least over the first and last two frames.
    let n = frames.len();
    let mut data = Data::new(model);
    let mut talus = |f: usize, name: &str| {
        forward_kinematics_positions(model, &mut data, &frames[f]);
        data.pose[model.body_index(name).expect("mapped bodies exist")].pos
    };
    let names = ["TalusL", "TalusR"];
    let motion = names.map(|t| {
        let (a, b, c, d) = (talus(0, t), talus(1, t), talus(n - 2, t), talus(n - 1, t));
        DVec3::new(b.x - a.x, 0.0, b.z - a.z).length()
            + DVec3::new(d.x - c.x, 0.0, d.z - c.z).length()
    });
    let planted = names[if motion[0] <= motion[1] { 0 } else { 1 }];
    let (end, start) = (talus(n - 1, planted), talus(0, planted));
    let shift = end - start;
    let repeat = frames.iter().map(|q| {
        let mut q = q.clone();
        q[0] += shift.x;
        q[2] += shift.z;
        q
    });
    Some(frames.iter().cloned().chain(repeat).collect())
}

/// Moves the root horizontally so that the feet on the ground do not slip:
/// from each frame to the next, the root moves by the opposite of the
/// horizontal motion (relative to the root) of each grounded foot's lowest
/// corner in the first of the two frames, averaged over the feet on the
/// ground (rolling contact: the lowest corner changes as the foot rolls);
/// with no foot on the ground the clip's own root motion is kept.
fn lock_stance_feet(frames: &mut [Vec<f64>], c: &Contacts, corners: &[Vec<usize>; 2]) {
    let root = |q: &[f64]| DVec3::new(q[0], 0.0, q[2]);
    let original: Vec<DVec3> = frames.iter().map(|q| root(q)).collect();
    let mut position = original[0];
    for f in 0..frames.len() - 1 {
        let steps: Vec<DVec3> = (0..2)
            .filter(|&side| c.on[side][f] && c.on[side][f + 1])
            .map(|side| {
                let lowest = *corners[side]
                    .iter()
                    .min_by(|&&a, &&b| c.tracks[f][a].y.total_cmp(&c.tracks[f][b].y))
                    .expect("corners");
                // The corner's motion relative to the root, horizontal.
                let rel = |g: usize| c.tracks[g][lowest] - original[g];
                let d = rel(f) - rel(f + 1);
                DVec3::new(d.x, 0.0, d.z)
            })
            .collect();
        let step = if steps.is_empty() {
            original[f + 1] - original[f]
        } else {
            steps.iter().sum::<DVec3>() / steps.len() as f64
        };
        frames[f][0] = position.x;
        frames[f][2] = position.z;
        position += step;
    }
    let last = frames.len() - 1;
    frames[last][0] = position.x;
    frames[last][2] = position.z;
}

/// A walk is taken for a treadmill walk when its root travels slower than
/// this fraction of the speed at which its feet near the ground move.
const TREADMILL_TRAVEL_FRACTION: f64 = 0.25;

/// A treadmill walk made an overground one (module docs): where the feet
/// near the ground (a corner within `contact_height` of its foot's ground
/// level) move, by the median of their horizontal velocities, faster than
/// `contact_speed` while the root travels less than
/// [`TREADMILL_TRAVEL_FRACTION`] of that, the root moves on by the opposite
/// of that velocity; with a note saying so.
fn off_the_treadmill(
    model: &Model,
    frames: &mut [Vec<f64>],
    corners: &[Vec<usize>; 2],
    dt: f64,
    opts: &CaptureOptions,
) -> Option<String> {
    let tracks = corner_tracks(model, frames);
    let (mut vx, mut vz) = (vec![], vec![]);
    for side in corners {
        let ground = foot_ground(&tracks, side);
        for f in 0..tracks.len() {
            for &c in side {
                if tracks[f][c].y - ground < opts.contact_height {
                    let (a, b) = (f.saturating_sub(1), (f + 1).min(tracks.len() - 1));
                    let v = (tracks[b][c] - tracks[a][c]) / (dt * (b - a).max(1) as f64);
                    vx.push(v.x);
                    vz.push(v.z);
                }
            }
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    };
    let belt = DVec3::new(median(&mut vx)?, 0.0, median(&mut vz)?);
    let n = frames.len() - 1;
    let travel = DVec3::new(
        frames[n][0] - frames[0][0],
        0.0,
        frames[n][2] - frames[0][2],
    );
    let travel_speed = travel.length() / (n as f64 * dt);
    if belt.length() <= opts.contact_speed
        || travel_speed >= TREADMILL_TRAVEL_FRACTION * belt.length()
    {
        return None;
    }
    for (k, q) in frames.iter_mut().enumerate() {
        q[0] -= belt.x * k as f64 * dt;
        q[2] -= belt.z * k as f64 * dt;
    }
    Some(format!(
        "a treadmill walk (the root travels {travel_speed:.2} m/s, the feet on the ground {:.2} m/s): the belt's motion added to the root path",
        belt.length()
    ))
}

/// The reference cycle of a motion-capture walk `bvh` on `model` (module docs).
pub fn captured_cycle(
    model: &Model,
    bvh: &Bvh,
    opts: &CaptureOptions,
) -> Result<CapturedCycle, CaptureError> {
    let mut mapping = capture_mapping(model, bvh)?;
    let scale = leg_length_scale(model, bvh, &mapping)?;
    mapping.length_scale = scale;
    let frames = crate::bvh::bvh_to_configurations(model, bvh, &mapping)
        .map_err(|e| invalid(bvh, e.to_string()))?;
    let clip = Clip {
        file: bvh.source(),
        frames,
        dt: bvh.frame_time(),
        length_scale: scale,
        notes: vec![],
    };
    cycle_of_clip(model, clip, opts)
}

/// The reference cycle of an OpenSim inverse-kinematics result `s` (read
/// from `file`) on `model` (module docs): its coordinates mapped onto the
/// model's joints ([`crate::opensim`]), then cut as a BVH clip's frames are.
pub fn captured_cycle_from_coordinates(
    model: &Model,
    s: &Storage,
    file: &str,
    opts: &CaptureOptions,
) -> Result<CapturedCycle, CaptureError> {
    let read = configurations_from_coordinates(model, s, file, opts.opensim_convention)?;
    let clip = Clip {
        file,
        frames: read.frames,
        dt: read.frame_time,
        length_scale: 1.0,
        notes: read.notes,
    };
    cycle_of_clip(model, clip, opts)
}

/// Configurations of a motion, `dt` apart, for the cycle search.
struct Clip<'a> {
    /// The file, for errors.
    file: &'a str,
    frames: Vec<Vec<f64>>,
    dt: f64,
    /// Metres of model per clip length unit (reported).
    length_scale: f64,
    /// What the reader decided (reported).
    notes: Vec<String>,
}

/// The cycle of `clip`: strikes, stance locking, the least sliding cycle,
/// checks, and [`periodic_cycle`] (module docs).
fn cycle_of_clip(
    model: &Model,
    clip: Clip,
    opts: &CaptureOptions,
) -> Result<CapturedCycle, CaptureError> {
    let Clip {
        file,
        mut frames,
        dt,
        length_scale: scale,
        mut notes,
    } = clip;
    let invalid = |message: String| CaptureError::Invalid {
        file: file.to_string(),
        message,
    };
    let file = file.to_string();
    if frames.len() < 4 {
        return Err(CaptureError::NoCycle {
            file,
            why: format!("the clip has {} frames", frames.len()),
        });
    }
    let corners = foot_corners(model).map_err(invalid)?;
    notes.extend(off_the_treadmill(model, &mut frames, &corners, dt, opts));
    let mut found = contacts(model, &frames, &corners, dt, opts);
    let left_strikes = |c: &Contacts| strikes_of(&c.runs[0], opts.min_contact_frames).len();
    if left_strikes(&found) < 2
        && let Some(repeated) = repeated_if_cyclic(model, &frames)
    {
        frames = repeated;
        found = contacts(model, &frames, &corners, dt, opts);
    }
    lock_stance_feet(&mut frames, &found, &corners);
    let Contacts {
        tracks,
        ground,
        on,
        runs,
    } = contacts(model, &frames, &corners, dt, opts);
    let strikes = strikes_of(&runs[0], opts.min_contact_frames);
    let right_strikes = strikes_of(&runs[1], opts.min_contact_frames);
    if strikes.len() < 2 {
        return Err(CaptureError::NoCycle {
            file,
            why: format!(
                "{} left-foot strike(s) and {} right over {} frames ({:.2} s); a cycle needs two left strikes",
                strikes.len(),
                right_strikes.len(),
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
        let Some(&right) = right_strikes.iter().find(|&&r| {
            (r as f64 - a as f64) / (b - a) as f64 > 0.3
                && (r as f64 - a as f64) / ((b - a) as f64) < 0.7
        }) else {
            continue;
        };
        let slide = [0, 1].map(|side| {
            stance_slide(
                &tracks[a..=b],
                &on[side][a..=b],
                &corners[side],
                ground[side],
                dt,
                opts,
            )
        });
        candidates.push((a, b, right, slide));
    }
    let Some(&(a, b, right, slide)) = candidates
        .iter()
        .min_by(|x, y| x.3[0].max(x.3[1]).total_cmp(&y.3[0].max(y.3[1])))
    else {
        return Err(CaptureError::NoCycle {
            file,
            why: format!(
                "no right-foot strike at 30–70 % of a cycle between the left strikes at frames {strikes:?}"
            ),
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
    let stance = [(0, a), (1, right)].map(|(side, strike)| {
        runs[side]
            .iter()
            .find(|r| r.0 == strike)
            .map_or(f64::NAN, |r| (r.1 + 1 - strike) as f64 / n_clip as f64)
    });
    let cycle =
        periodic_cycle(model, &frames[a..=b], dt, opts.symmetrise, &corners).map_err(invalid)?;
    Ok(CapturedCycle {
        cycle,
        strikes: (a, b),
        right_strike: phase_of(right),
        stance,
        slide,
        length_scale: scale,
        notes,
    })
}

/// The periodic cycle of `clip` (its first and last frames one cycle apart),
/// steps 1–5 of the module docs.
fn periodic_cycle(
    model: &Model,
    clip: &[Vec<f64>],
    dt: f64,
    symmetrise: bool,
    corners: &[Vec<usize>; 2],
) -> Result<ReferenceCycle, String> {
    if model.bodies[0].joint != JointKind::Free {
        return Err(format!(
            "model {}: the root joint is not free",
            model.source
        ));
    }
    let n_clip = clip.len() - 1;
    // 1. Heading: the root's travel along +z.
    let travel = DVec3::new(
        clip[n_clip][0] - clip[0][0],
        0.0,
        clip[n_clip][2] - clip[0][2],
    );
    if travel.length() < 1e-3 {
        return Err(format!(
            "the root travels {:.1} mm over the cycle: not a walk",
            travel.length() * 1e3
        ));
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
    let turn = DQuat::from_xyzw(end[3], end[4], end[5], end[6])
        * DQuat::from_xyzw(frames[0][3], frames[0][4], frames[0][5], frames[0][6]).inverse();
    let (dx, dy) = (end[0] - frames[0][0], end[1] - frames[0][1]);
    for (k, q) in frames.iter_mut().enumerate() {
        let t = k as f64 / n_clip as f64;
        let mut joints = gap.clone();
        joints[..6].iter_mut().for_each(|x| *x = 0.0);
        joints.iter_mut().for_each(|x| *x *= -t);
        integrate_in_place(model, q, &joints, 1.0);
        q[0] -= t * dx;
        q[1] -= t * dy;
        let r = (DQuat::IDENTITY.slerp(turn, t).inverse()
            * DQuat::from_xyzw(q[3], q[4], q[5], q[6]))
        .normalize();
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
    let mut cycle = ReferenceCycle {
        frames: resampled,
        frame_time: period / n as f64,
        stride,
        hip_excursion_scale: 1.0,
    };
    // 4. Symmetric.
    if symmetrise {
        model
            .mirror_available()
            .map_err(|e| format!("--symmetrise needs a left/right symmetric model: {e}"))?;
        let half = n / 2;
        let mirrored = |k: usize| -> Result<Vec<f64>, String> {
            let mut q = model
                .mirror(&cycle.frame((k + half) as i64), JointVector::Configuration)
                .map_err(|e| e.to_string())?;
            q[2] -= stride / 2.0;
            Ok(q)
        };
        let first: Vec<Vec<f64>> = (0..half)
            .map(|k| Ok(interpolate(model, &cycle.frames[k], &mirrored(k)?, 0.5)))
            .collect::<Result<_, String>>()?;
        let second: Vec<Vec<f64>> = first
            .iter()
            .map(|q| {
                let mut m = model
                    .mirror(q, JointVector::Configuration)
                    .map_err(|e| e.to_string())?;
                m[2] += stride / 2.0;
                Ok(m)
            })
            .collect::<Result<_, String>>()?;
        cycle.frames = first.into_iter().chain(second).collect();
    }
    // 5. On the ground: the mean of the feet's ground levels at height 0.
    let tracks = corner_tracks(model, &cycle.frames);
    let floor = (foot_ground(&tracks, &corners[0]) + foot_ground(&tracks, &corners[1])) / 2.0;
    cycle.frames.iter_mut().for_each(|q| q[1] -= floor);
    Ok(cycle)
}

/// The reference cycle of the walk in the file at `path`, read by its
/// extension: BVH (`.bvh`, [`captured_cycle`]) or OpenSim coordinates
/// (`.mot`, [`captured_cycle_from_coordinates`]).
pub fn load_captured_cycle(
    model: &Model,
    path: &std::path::Path,
    opts: &CaptureOptions,
) -> Result<CapturedCycle, CaptureError> {
    let file = path.display().to_string();
    let unreadable = |message: String| CaptureError::Invalid {
        file: file.clone(),
        message,
    };
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match extension.as_deref() {
        Some("bvh") => {
            let bvh = Bvh::load(path).map_err(|e| unreadable(e.to_string()))?;
            captured_cycle(model, &bvh, opts)
        }
        Some("mot") => {
            let s = crate::storage::load_storage(path).map_err(|e| unreadable(e.message))?;
            captured_cycle_from_coordinates(model, &s, &file, opts)
        }
        other => Err(unreadable(format!(
            "{}: a reference walk is a BVH clip (.bvh) or OpenSim coordinates (.mot)",
            other.map_or("no file extension".to_string(), |e| format!(
                "unknown file extension .{e}"
            ))
        ))),
    }
}

impl CapturedCycle {
    /// One line on what was cut: frames, cadence, stride, speed, stance, slide.
    pub fn describe(&self) -> String {
        let c = &self.cycle;
        let mut line = format!(
            "cycle between the left strikes at clip frames {} and {}: {:.1} steps/min, stride {:.3} m, {:.2} m/s, right strike at {:.1} %, stance left {:.1} % right {:.1} %, stance slide left {:.1} mm right {:.1} mm",
            self.strikes.0,
            self.strikes.1,
            c.cadence(),
            c.stride,
            c.speed(),
            100.0 * self.right_strike,
            100.0 * self.stance[0],
            100.0 * self.stance[1],
            1e3 * self.slide[0],
            1e3 * self.slide[1]
        );
        for note in &self.notes {
            line.push_str("; ");
            line.push_str(note);
        }
        line
    }
}
