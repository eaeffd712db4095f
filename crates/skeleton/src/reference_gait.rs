//! A procedural reference gait: one left/right-symmetric walking cycle for a
//! model with the humanoid joint structure of [`crate::builtin`].
//!
//! ## Construction
//! 1. **Joint angles** follow normative curves of healthy adult walking
//!    ([`GaitCurves`]: knots, in percent of the gait cycle and degrees, of
//!    periodic C² cubic splines). The cycle starts at the left initial
//!    contact; the right side runs the same curves half a cycle later, so the
//!    frame at phase φ + ½ is the mirror image ([`Model::mirror`]) of the
//!    frame at φ. Arms swing opposite to the legs.
//! 2. **Stride.** The hip flexion–extension excursion is scaled about its mean
//!    (secant iteration) until the planted-foot kinematics below advance the
//!    root by exactly the requested stride per cycle, so the average speed is
//!    stride × cadence / 120 without the feet sliding.
//! 3. **Root trajectory.** The root height puts the lowest contact-box corner
//!    of either foot on the ground (`y = 0`). Horizontally, between
//!    consecutive frames the root moves so that the stance foot's pivot (a
//!    soft minimum, by height, of its contact corners: heel, flat foot, then
//!    forefoot and toes) keeps its ground position. The stance foot is the
//!    one whose corners are lower; within [`BLEND_HEIGHT`] of each other
//!    (double support) the two feet's pivots are blended smoothly. The
//!    lateral sway is centred so that the cycle is symmetric.
//!
//! ## Angle conventions
//! Clinical angles (Kadaba et al. 1990; joint coordinate systems after Grood
//! & Suntay 1983 and Wu et al. 2002) map onto the model's world-aligned joint
//! frames (y up, +z forward, x to the left) as: pelvis
//! `Ry(−rotation) · Rz(obliquity) · Rx(anterior tilt)` (rotation–obliquity–tilt
//! order, Baker 2001), rotation and obliquity taken on the left, the
//! ipsilateral side of the cycle's start; hip `Rx(−flexion) · Rz(∓adduction)
//! · Ry(pelvis rotation)` (− on the left), the long-axis rotation undoing the
//! pelvis rotation so that the stance foot does not twist on the ground; knee
//! flexion about +x; ankle dorsiflexion, toe extension, shoulder flexion and
//! elbow flexion about −x. Spine and Torso each undo half of the pelvis
//! rotation, so the thorax stays level and faces forward; neck, head,
//! shoulder girdles and hands stay at zero.
//!
//! ## Shipped asset
//! `assets/reference_gait.bvh` (built-in humanoid, default parameters, cm and
//! degrees, our body names) is written by
//! `cargo run -p skeleton --release --example write_reference_gait`;
//! a test checks that it matches what this module produces.

use crate::bvh::{Bvh, BvhError, CENTIMETRE, configurations_to_bvh};
use crate::configuration::{ball_rotation_vector, difference};
use crate::data::Data;
use crate::kinematics::forward_kinematics_positions;
use crate::model::{JointKind, Model, quat_exp, quat_log};
use glam::{DMat3, DQuat, DVec3};
use thiserror::Error;

/// Height difference (m) between the two feet's lowest corners over which the
/// stance role passes from one foot to the other.
pub const BLEND_HEIGHT: f64 = 0.01;

/// Softness (m) of the minimum that picks a foot's pivot among its contact corners.
const PIVOT_SOFTNESS: f64 = 0.002;

/// Walking parameters of the reference cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitParams {
    /// Steps per minute (two steps per cycle). Perry & Burnfield (2010): ≈ 113 in healthy adults.
    pub cadence: f64,
    /// Forward root displacement per cycle (two steps), m. Perry & Burnfield (2010): ≈ 1.41 m.
    /// With the default curves the built-in humanoid's feet stay planted
    /// (slide < 1 cm) for strides of about 1.15 to 1.7 m; shorter strides
    /// shrink the hip excursion so much that the trailing toe slides in double support.
    pub stride_length: f64,
    /// Nominal frame rate, Hz; the frame time is adjusted so that an even
    /// number of frames spans the cycle exactly.
    pub frame_rate: f64,
    /// Joint-angle curves (default: healthy adult walking).
    pub curves: GaitCurves,
}

impl Default for GaitParams {
    fn default() -> Self {
        GaitParams { cadence: 110.0, stride_length: 1.35, frame_rate: 120.0, curves: GaitCurves::default() }
    }
}

/// Errors of the reference-gait generator.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GaitError {
    /// A parameter or curve is out of range.
    #[error("gait parameter `{field}`: {message}")]
    Parameter {
        /// Parameter name.
        field: &'static str,
        /// What is wrong, with the value.
        message: String,
    },
    /// The model lacks the humanoid structure the generator drives.
    #[error("{model}: {message}")]
    Model {
        /// Model source.
        model: String,
        /// What is missing or different (names the body).
        message: String,
    },
    /// No hip excursion yields the requested stride.
    #[error("stride {requested} m is out of reach: {message}")]
    Stride {
        /// Requested stride, m.
        requested: f64,
        /// How the search ended.
        message: String,
    },
    /// A generated frame leaves a joint's limits.
    #[error("{model}: frame {frame}: DoF {dof} = {value:.4} rad is outside its limits [{lower}, {upper}]")]
    JointLimit {
        /// Model source.
        model: String,
        /// Frame index.
        frame: usize,
        /// DoF name (see [`Model::dof_name`]).
        dof: String,
        /// Value, rad.
        value: f64,
        /// Lower limit, rad.
        lower: f64,
        /// Upper limit, rad.
        upper: f64,
    },
}

/// One gait cycle as configurations of the model it was generated for.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceCycle {
    /// Configurations at phases k / N, k = 0 … N − 1 (N even); frame 0 is the left initial contact.
    pub frames: Vec<Vec<f64>>,
    /// Time between frames, s.
    pub frame_time: f64,
    /// Root displacement along +z per cycle, m (the frame after the last is
    /// frame 0 moved forward by this).
    pub stride: f64,
    /// Factor applied to the normative hip flexion–extension excursion to reach the stride.
    pub hip_excursion_scale: f64,
}

/// A periodic C² cubic spline through knots `(phase in cycles, value)`.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicSpline {
    /// Knot phases in [0, 1), increasing.
    x: Vec<f64>,
    /// Knot values.
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl PeriodicSpline {
    /// Spline through `(percent of cycle, value)` knots, percent increasing in [0, 100)
    /// (at least one knot; callers check the order).
    pub fn new(knots: &[(f64, f64)]) -> PeriodicSpline {
        let x: Vec<f64> = knots.iter().map(|k| k.0 / 100.0).collect();
        let y: Vec<f64> = knots.iter().map(|k| k.1).collect();
        let n = x.len();
        let h = |i: usize| if i + 1 < n { x[i + 1] - x[i] } else { x[0] + 1.0 - x[n - 1] };
        let slope = |i: usize| (y[(i + 1) % n] - y[i]) / h(i);
        // Cyclic tridiagonal system h₋ M₋ + 2(h₋ + h) M + h M₊ = 6 (slope − slope₋),
        // strictly diagonally dominant, solved by Gaussian elimination without pivoting.
        let mut a = vec![vec![0.0; n + 1]; n];
        for (i, row) in a.iter_mut().enumerate() {
            let prev = (i + n - 1) % n;
            row[prev] += h(prev);
            row[i] += 2.0 * (h(prev) + h(i));
            row[(i + 1) % n] += h(i);
            row[n] = 6.0 * (slope(i) - slope(prev));
        }
        for c in 0..n {
            let (done, rest) = a.split_at_mut(c + 1);
            let pivot = &done[c];
            for row in rest {
                let f = row[c] / pivot[c];
                row[c..].iter_mut().zip(&pivot[c..]).for_each(|(x, p)| *x -= f * p);
            }
        }
        let mut m = vec![0.0; n];
        for r in (0..n).rev() {
            let s: f64 = (r + 1..n).map(|k| a[r][k] * m[k]).sum();
            m[r] = (a[r][n] - s) / a[r][r];
        }
        PeriodicSpline { x, y, m }
    }

    /// Value at `phase` (cycles, any real).
    pub fn eval(&self, phase: f64) -> f64 {
        let n = self.x.len();
        let t = phase.rem_euclid(1.0);
        // Interval [x_i, x_{i+1}) containing t, wrapping past the last knot.
        let i = match self.x.iter().rposition(|&xi| xi <= t) {
            Some(i) => i,
            None => n - 1,
        };
        let (x0, j) = (self.x[i], (i + 1) % n);
        let x1 = if j == 0 { self.x[0] + 1.0 } else { self.x[j] };
        let t = if t < x0 { t + 1.0 } else { t };
        let h = x1 - x0;
        let (a, b) = (x1 - t, t - x0);
        (self.m[i] * a * a * a + self.m[j] * b * b * b) / (6.0 * h) + (self.y[i] / h - self.m[i] * h / 6.0) * a + (self.y[j] / h - self.m[j] * h / 6.0) * b
    }
}

/// Joint-angle curves of one gait cycle, each a list of knots (percent of
/// the ipsilateral gait cycle from its initial contact, degrees) of a
/// periodic C² cubic spline; percents strictly increase within [0, 100).
/// The pelvis curves that are the same for both halves of the cycle up to
/// sign list only the first half (percents in [0, 50)).
#[derive(Clone, Debug, PartialEq)]
pub struct GaitCurves {
    /// Hip flexion (+) / extension (−) of the femur relative to the pelvis.
    pub hip_flexion: Vec<(f64, f64)>,
    /// Hip adduction (+) / abduction (−).
    pub hip_adduction: Vec<(f64, f64)>,
    /// Knee flexion (+).
    pub knee_flexion: Vec<(f64, f64)>,
    /// Ankle dorsiflexion (+) / plantarflexion (−).
    pub ankle_dorsiflexion: Vec<(f64, f64)>,
    /// Pelvic obliquity, ipsilateral side up (+), first half; the second half is its negative.
    pub pelvic_obliquity: Vec<(f64, f64)>,
    /// Pelvis rotation, ipsilateral side forward (+), first half; the second half is its negative.
    pub pelvis_rotation: Vec<(f64, f64)>,
    /// Anterior pelvic tilt (+), first half; the second half repeats it.
    pub pelvic_tilt: Vec<(f64, f64)>,
    /// Toe (metatarsophalangeal) extension (+, toes up).
    pub toe_extension: Vec<(f64, f64)>,
    /// Shoulder flexion (+, arm forward) / extension (−).
    pub shoulder_flexion: Vec<(f64, f64)>,
    /// Elbow flexion (+).
    pub elbow_flexion: Vec<(f64, f64)>,
}

impl Default for GaitCurves {
    /// Curves of healthy adult walking authored for this project after the
    /// shapes and peak values of Winter (2009, "Biomechanics and Motor
    /// Control of Human Movement", 4th ed., ch. 3 and appendix), Kadaba et
    /// al. (1990, J. Orthop. Res. 8:383) and Perry & Burnfield (2010, "Gait
    /// Analysis: Normal and Pathological Function", 2nd ed.): hip ≈ +30° at
    /// initial contact, ≈ −10° near 50 %, ≈ +35° in late swing; knee ≈ 4° at
    /// contact, ≈ 18° loading-response peak, ≈ 40° at toe-off, ≈ 62° swing
    /// peak; ankle ≈ 0° at contact, ≈ −5° in loading response, ≈ +9° in
    /// stance, ≈ −18° just after toe-off, slightly dorsiflexed in swing; toe
    /// extension up to ≈ 30° over the forefoot rocker in pre-swing (Perry &
    /// Burnfield); hip adduction ≈ +8° in loading response, ≈ −6° in initial
    /// swing; pelvic obliquity and rotation ≈ ±4.5°, anterior tilt ≈ 9° with ≈
    /// 4° excursion at twice the stride frequency; arm swing opposite to the
    /// ipsilateral leg, most extended at ipsilateral contact (Murray, Sepic &
    /// Barnard 1967, Phys. Ther. 47:272). The sagittal and frontal knot values
    /// were then adjusted, by at most 6°, so that the built-in humanoid's
    /// stance foot rolls without sliding, its pelvis speed stays within ±15 %
    /// of the mean and sways ≈ ±3 cm toward the stance foot, and its swing
    /// foot clears the ground by more than 1 cm.
    fn default() -> Self {
        GaitCurves {
            hip_flexion: vec![(0.0, 27.5), (10.0, 24.0), (20.0, 18.0), (30.0, 8.0), (40.0, 0.0), (52.0, -7.5), (62.0, -2.5), (75.0, 24.5), (88.0, 36.0)],
            hip_adduction: vec![(0.0, 1.5), (18.0, 8.0), (30.0, 7.5), (40.0, 4.0), (50.0, 1.5), (58.0, -2.5), (68.0, -6.0), (88.0, 0.0)],
            knee_flexion: vec![(0.0, 4.0), (14.0, 20.0), (40.0, 9.5), (50.0, 19.5), (60.0, 41.0), (72.0, 62.0), (80.0, 53.0), (88.0, 29.0), (96.0, 2.5)],
            ankle_dorsiflexion: vec![(0.0, -1.5), (6.0, -4.5), (20.0, 2.5), (30.0, 7.5), (42.0, 4.5), (52.0, 4.5), (57.0, -4.0), (62.0, -17.5), (72.0, -5.0), (80.0, 5.5), (90.0, 2.5)],
            toe_extension: vec![(0.0, 0.0), (30.0, 1.0), (45.0, 13.0), (57.0, 29.5), (65.0, 20.0), (80.0, 5.0), (92.0, 0.5)],
            pelvic_obliquity: vec![(0.0, 0.0), (17.0, 4.5), (35.0, 1.5)],
            pelvis_rotation: vec![(0.0, 4.5), (25.0, 0.0)],
            pelvic_tilt: vec![(0.0, 8.0), (20.0, 7.0), (35.0, 11.0), (45.0, 10.0)],
            shoulder_flexion: vec![(0.0, -18.0), (25.0, -6.0), (50.0, 6.0), (75.0, -6.0)],
            elbow_flexion: vec![(0.0, 12.0), (25.0, 20.0), (50.0, 28.0), (75.0, 20.0)],
        }
    }
}

/// How a curve's knots cover the cycle.
#[derive(Clone, Copy, PartialEq)]
enum Span {
    /// Knots over the whole cycle.
    Full,
    /// First half; the second half is the negative.
    HalfNegated,
    /// First half; the second half repeats it.
    HalfRepeated,
}

/// A curve's knots over the whole cycle after checking them.
fn full_knots(name: &'static str, knots: &[(f64, f64)], span: Span) -> Result<Vec<(f64, f64)>, GaitError> {
    let bad = |message: String| GaitError::Parameter { field: name, message };
    let end = if span == Span::Full { 100.0 } else { 50.0 };
    let needed = if span == Span::Full { 3 } else { 2 };
    if knots.len() < needed {
        return Err(bad(format!("needs at least {needed} knots, got {}", knots.len())));
    }
    for (i, &(p, v)) in knots.iter().enumerate() {
        if !(p.is_finite() && v.is_finite() && (0.0..end).contains(&p)) {
            return Err(bad(format!("knot {i} ({p}, {v}): percent must be in [0, {end}) and the value finite")));
        }
        if i > 0 && p <= knots[i - 1].0 {
            return Err(bad(format!("knot {i}: percent {p} does not increase")));
        }
    }
    let second = knots.iter().map(|&(p, v)| (p + 50.0, if span == Span::HalfNegated { -v } else { v }));
    Ok(if span == Span::Full { knots.to_vec() } else { knots.iter().copied().chain(second).collect() })
}

/// The curves as splines (degrees over the ipsilateral cycle).
struct Curves {
    hip_flexion: PeriodicSpline,
    hip_adduction: PeriodicSpline,
    knee_flexion: PeriodicSpline,
    ankle_dorsiflexion: PeriodicSpline,
    toe_extension: PeriodicSpline,
    pelvic_obliquity: PeriodicSpline,
    pelvis_rotation: PeriodicSpline,
    pelvic_tilt: PeriodicSpline,
    shoulder_flexion: PeriodicSpline,
    elbow_flexion: PeriodicSpline,
    /// Mean hip flexion over the cycle, degrees (the centre of the excursion scaling).
    hip_mean: f64,
}

impl Curves {
    fn new(c: &GaitCurves) -> Result<Curves, GaitError> {
        let spline = |name, knots: &[(f64, f64)], span| full_knots(name, knots, span).map(|k| PeriodicSpline::new(&k));
        let hip_flexion = spline("curves.hip_flexion", &c.hip_flexion, Span::Full)?;
        let samples = 1000;
        let hip_mean = (0..samples).map(|k| hip_flexion.eval(k as f64 / samples as f64)).sum::<f64>() / samples as f64;
        Ok(Curves {
            hip_flexion,
            hip_adduction: spline("curves.hip_adduction", &c.hip_adduction, Span::Full)?,
            knee_flexion: spline("curves.knee_flexion", &c.knee_flexion, Span::Full)?,
            ankle_dorsiflexion: spline("curves.ankle_dorsiflexion", &c.ankle_dorsiflexion, Span::Full)?,
            toe_extension: spline("curves.toe_extension", &c.toe_extension, Span::Full)?,
            pelvic_obliquity: spline("curves.pelvic_obliquity", &c.pelvic_obliquity, Span::HalfNegated)?,
            pelvis_rotation: spline("curves.pelvis_rotation", &c.pelvis_rotation, Span::HalfNegated)?,
            pelvic_tilt: spline("curves.pelvic_tilt", &c.pelvic_tilt, Span::HalfRepeated)?,
            shoulder_flexion: spline("curves.shoulder_flexion", &c.shoulder_flexion, Span::Full)?,
            elbow_flexion: spline("curves.elbow_flexion", &c.elbow_flexion, Span::Full)?,
            hip_mean,
        })
    }
}

/// Body indices of one side.
struct Limb {
    femur: usize,
    tibia: usize,
    talus: usize,
    arm: usize,
    forearm: usize,
    /// The toe segments (revolute about ±x at the metatarsophalangeal joint).
    toes: [usize; 2],
    /// +1 on the left (x > 0), −1 on the right.
    lateral: f64,
}

/// The bodies the generator drives, checked against the humanoid structure.
struct Rig {
    /// Left, then right.
    limbs: [Limb; 2],
    spine: usize,
    torso: usize,
    /// Per foot (left, right): indices into `Data::contact.points` of the contact
    /// corners of the talus and its descendants.
    foot_points: [Vec<usize>; 2],
}

impl Rig {
    fn new(model: &Model) -> Result<Rig, GaitError> {
        let fail = |message: String| GaitError::Model { model: model.source.clone(), message };
        let body = |name: &str, kind: &str| -> Result<usize, GaitError> {
            let i = model.body_index(name).ok_or_else(|| fail(format!("the reference gait needs a body '{name}'")))?;
            let b = &model.bodies[i];
            if b.joint.name() != kind {
                return Err(fail(format!("body '{name}' has a {} joint, the reference gait needs {kind}", b.joint.name())));
            }
            if let JointKind::Revolute { axis } = b.joint
                && (axis.x.abs() - 1.0).abs() > 1e-9
            {
                return Err(fail(format!("body '{name}': revolute axis {axis} is not along ±x")));
            }
            Ok(i)
        };
        if body("Pelvis", "free")? != 0 {
            return Err(fail("the root must be 'Pelvis'".into()));
        }
        if let Some(b) = model.bodies.iter().find(|b| (b.placement.rot - DMat3::IDENTITY).abs().to_cols_array().iter().any(|v| *v > 1e-9)) {
            return Err(fail(format!("joint frame of body '{}' is not world-aligned at the zero pose", b.name)));
        }
        let limb = |s: &str, lateral: f64| -> Result<Limb, GaitError> {
            Ok(Limb {
                femur: body(&format!("Femur{s}"), "ball")?,
                tibia: body(&format!("Tibia{s}"), "revolute")?,
                talus: body(&format!("Talus{s}"), "ball")?,
                arm: body(&format!("Arm{s}"), "ball")?,
                forearm: body(&format!("ForeArm{s}"), "revolute")?,
                toes: [body(&format!("FootPinky{s}"), "revolute")?, body(&format!("FootThumb{s}"), "revolute")?],
                lateral,
            })
        };
        let limbs = [limb("L", 1.0)?, limb("R", -1.0)?];
        let descends_from = |mut b: usize, ancestor: usize| loop {
            if b == ancestor {
                return true;
            }
            match model.bodies[b].parent {
                Some(p) => b = p,
                None => return false,
            }
        };
        let points = Data::new(model).contact.points;
        let foot = |talus: usize| -> Vec<usize> { points.iter().enumerate().filter(|(_, p)| descends_from(p.body, talus)).map(|(i, _)| i).collect() };
        let foot_points = [foot(limbs[0].talus), foot(limbs[1].talus)];
        if let Some(side) = foot_points.iter().position(Vec::is_empty) {
            return Err(fail(format!("foot '{}' has no contact boxes", model.bodies[limbs[side].talus].name)));
        }
        Ok(Rig { limbs, spine: body("Spine", "ball")?, torso: body("Torso", "ball")?, foot_points })
    }
}

fn set_quat(q: &mut [f64], r: DQuat) {
    q[..4].copy_from_slice(&r.to_array());
}

fn rx(deg: f64) -> DQuat {
    DQuat::from_rotation_x(deg.to_radians())
}

/// The configuration at `phase` (cycles from the left initial contact) with
/// the root at the world origin and the hip excursion scaled by `hip_scale`.
fn joint_configuration(model: &Model, rig: &Rig, curves: &Curves, phase: f64, hip_scale: f64) -> Vec<f64> {
    let mut q = model.neutral();
    let rotation = curves.pelvis_rotation.eval(phase).to_radians();
    let pelvis = DQuat::from_rotation_y(-rotation)
        * DQuat::from_rotation_z(curves.pelvic_obliquity.eval(phase).to_radians())
        * rx(curves.pelvic_tilt.eval(phase));
    q[..3].fill(0.0);
    set_quat(&mut q[3..], pelvis);
    let half_undo = quat_exp(quat_log(pelvis) * -0.5);
    set_quat(&mut q[model.bodies[rig.spine].idx_q..], half_undo);
    set_quat(&mut q[model.bodies[rig.torso].idx_q..], half_undo);
    for (limb, offset) in rig.limbs.iter().zip([0.0, 0.5]) {
        let p = phase + offset;
        let flexion = curves.hip_mean + hip_scale * (curves.hip_flexion.eval(p) - curves.hip_mean);
        let adduction = curves.hip_adduction.eval(p);
        // The femur's long-axis rotation undoes the pelvis rotation, so that
        // the stance foot does not twist on the ground.
        let hip = rx(-flexion) * DQuat::from_rotation_z(-limb.lateral * adduction.to_radians()) * DQuat::from_rotation_y(rotation);
        set_quat(&mut q[model.bodies[limb.femur].idx_q..], hip);
        set_quat(&mut q[model.bodies[limb.talus].idx_q..], rx(-curves.ankle_dorsiflexion.eval(p)));
        set_quat(&mut q[model.bodies[limb.arm].idx_q..], rx(-curves.shoulder_flexion.eval(p)));
        set_revolute(model, &mut q, limb.tibia, curves.knee_flexion.eval(p));
        set_revolute(model, &mut q, limb.forearm, -curves.elbow_flexion.eval(p));
        for toe in limb.toes {
            set_revolute(model, &mut q, toe, -curves.toe_extension.eval(p));
        }
    }
    q
}

/// Sets revolute body `b` to the rotation of `deg` degrees about world +x (its axis is ±x).
fn set_revolute(model: &Model, q: &mut [f64], b: usize, deg: f64) {
    if let JointKind::Revolute { axis } = model.bodies[b].joint {
        q[model.bodies[b].idx_q] = deg.to_radians() * axis.x.signum();
    }
}

/// World positions, relative to the root origin, of each foot's contact corners.
fn foot_corners(model: &Model, rig: &Rig, data: &mut Data, q: &[f64]) -> [Vec<DVec3>; 2] {
    forward_kinematics_positions(model, data, q);
    let points = &data.contact.points;
    let poses = &data.pose;
    let corners = |idx: &[usize]| idx.iter().map(|&i| poses[points[i].body].point_to_parent(points[i].local)).collect();
    [corners(&rig.foot_points[0]), corners(&rig.foot_points[1])]
}

fn lowest(points: &[DVec3]) -> f64 {
    points.iter().map(|p| p.y).fold(f64::INFINITY, f64::min)
}

/// Weight of the left foot as the stance foot, from the heights of both feet's lowest corners.
fn left_stance_weight(feet: &[Vec<DVec3>; 2]) -> f64 {
    let s = ((lowest(&feet[1]) - lowest(&feet[0])) / BLEND_HEIGHT * 0.5 + 0.5).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// Displacement, from one frame to the next, of a foot's pivot: the
/// soft-minimum-by-height average of its corners.
fn pivot_displacement(before: &[DVec3], after: &[DVec3]) -> DVec3 {
    let mid: Vec<f64> = before.iter().zip(after).map(|(a, b)| 0.5 * (a.y + b.y)).collect();
    let floor = mid.iter().copied().fold(f64::INFINITY, f64::min);
    let (mut sum, mut weight) = (DVec3::ZERO, 0.0);
    for ((a, b), y) in before.iter().zip(after).zip(&mid) {
        let w = (-(y - floor) / PIVOT_SOFTNESS).exp();
        sum += (*b - *a) * w;
        weight += w;
    }
    sum / weight
}

/// Root positions of `poses` (root-at-origin configurations at consecutive
/// frames, the last one the first frame of the next cycle) that keep the
/// stance foot planted (see the module docs); the first root is at x = z = 0.
fn root_track(model: &Model, rig: &Rig, poses: &[Vec<f64>]) -> Vec<DVec3> {
    let mut data = Data::new(model);
    let feet: Vec<[Vec<DVec3>; 2]> = poses.iter().map(|q| foot_corners(model, rig, &mut data, q)).collect();
    let height = |f: &[Vec<DVec3>; 2]| -lowest(&f[0]).min(lowest(&f[1]));
    let mut track = vec![DVec3::new(0.0, height(&feet[0]), 0.0)];
    for k in 0..poses.len() - 1 {
        let w = 0.5 * (left_stance_weight(&feet[k]) + left_stance_weight(&feet[k + 1]));
        let d = pivot_displacement(&feet[k][0], &feet[k + 1][0]) * w + pivot_displacement(&feet[k][1], &feet[k + 1][1]) * (1.0 - w);
        let prev = track[k];
        track.push(DVec3::new(prev.x - d.x, height(&feet[k + 1]), prev.z - d.z));
    }
    track
}

/// Checks that every DoF of `q` is within the model's limits.
fn check_limits(model: &Model, q: &[f64], frame: usize) -> Result<(), GaitError> {
    for b in &model.bodies {
        let values: Vec<f64> = match b.joint {
            JointKind::Ball => ball_rotation_vector(&q[b.idx_q..]).to_array().to_vec(),
            JointKind::Revolute { .. } => vec![q[b.idx_q]],
            _ => continue,
        };
        for (k, value) in values.into_iter().enumerate() {
            let (lower, upper) = (model.dofs.lower[b.idx_v + k], model.dofs.upper[b.idx_v + k]);
            if !(lower..=upper).contains(&value) {
                return Err(GaitError::JointLimit { model: model.source.clone(), frame, dof: model.dof_name(b.idx_v + k), value, lower, upper });
            }
        }
    }
    Ok(())
}

/// Generates one reference gait cycle for `model` (see the module docs).
pub fn reference_cycle(model: &Model, params: &GaitParams) -> Result<ReferenceCycle, GaitError> {
    let positive = |field: &'static str, v: f64| {
        if v.is_finite() && v > 0.0 { Ok(()) } else { Err(GaitError::Parameter { field, message: format!("must be positive and finite, got {v}") }) }
    };
    positive("cadence", params.cadence)?;
    positive("stride_length", params.stride_length)?;
    positive("frame_rate", params.frame_rate)?;
    let period = 120.0 / params.cadence;
    let half = (period * params.frame_rate / 2.0).round();
    if !(8.0..=50_000.0).contains(&half) {
        return Err(GaitError::Parameter { field: "frame_rate", message: format!("gives {} frames per cycle; 16 to 100000 are supported", 2.0 * half) });
    }
    let n = 2 * half as usize;
    let rig = Rig::new(model)?;
    let curves = Curves::new(&params.curves)?;
    let poses = |scale: f64| -> Vec<Vec<f64>> { (0..=n).map(|k| joint_configuration(model, &rig, &curves, k as f64 / n as f64, scale)).collect() };
    let stride_of = |scale: f64| {
        let track = root_track(model, &rig, &poses(scale));
        track[n].z - track[0].z
    };
    // Secant search for the hip excursion scale that gives the requested stride.
    let target = params.stride_length;
    let (mut s0, mut s1) = (1.0, 1.1);
    let (mut f0, mut f1) = (stride_of(s0) - target, stride_of(s1) - target);
    for _ in 0..40 {
        if f1.abs() <= 1e-9 * target {
            break;
        }
        if f1 == f0 {
            return Err(GaitError::Stride { requested: target, message: format!("the stride does not change with the hip excursion near scale {s1}") });
        }
        let s2 = s1 - f1 * (s1 - s0) / (f1 - f0);
        if !(0.2..=3.0).contains(&s2) {
            return Err(GaitError::Stride { requested: target, message: format!("it needs the hip excursion scaled by {s2:.2} (0.2 to 3 allowed)") });
        }
        (s0, f0, s1) = (s1, f1, s2);
        f1 = stride_of(s1) - target;
    }
    if f1.abs() > 1e-6 * target {
        return Err(GaitError::Stride { requested: target, message: format!("the search stopped {f1:.2e} m short at hip excursion scale {s1}") });
    }
    let mut frames = poses(s1);
    let track = root_track(model, &rig, &frames);
    // Centre the lateral sway so that frame k + N/2 is the mirror of frame k.
    let centre = -0.5 * (track[n / 2].x - track[0].x);
    frames.truncate(n);
    for (k, (q, p)) in frames.iter_mut().zip(&track).enumerate() {
        q[..3].copy_from_slice(&[p.x + centre, p.y, p.z]);
        check_limits(model, q, k)?;
    }
    Ok(ReferenceCycle { frames, frame_time: period / n as f64, stride: track[n].z - track[0].z, hip_excursion_scale: s1 })
}

/// Interpolates configurations on the manifold: positions and revolute
/// angles linearly, quaternions by slerp; `t` ∈ [0, 1].
pub fn interpolate(model: &Model, q0: &[f64], q1: &[f64], t: f64) -> Vec<f64> {
    let mut out = q0.to_vec();
    let slerp = |a: &[f64], b: &[f64]| DQuat::from_slice(a).slerp(DQuat::from_slice(b), t).normalize().to_array();
    for b in &model.bodies {
        let k = b.idx_q;
        match b.joint {
            JointKind::Free => {
                for i in k..k + 3 {
                    out[i] = q0[i] + (q1[i] - q0[i]) * t;
                }
                out[k + 3..k + 7].copy_from_slice(&slerp(&q0[k + 3..k + 7], &q1[k + 3..k + 7]));
            }
            JointKind::Ball => out[k..k + 4].copy_from_slice(&slerp(&q0[k..k + 4], &q1[k..k + 4])),
            JointKind::Revolute { .. } => out[k] = q0[k] + (q1[k] - q0[k]) * t,
            JointKind::Fixed => {}
        }
    }
    out
}

impl ReferenceCycle {
    /// Duration of the cycle, s.
    pub fn period(&self) -> f64 {
        self.frames.len() as f64 * self.frame_time
    }

    /// Average forward speed, m/s.
    pub fn speed(&self) -> f64 {
        self.stride / self.period()
    }

    /// Frame `k` of the unrolled motion (any integer): frame `k mod N` moved
    /// forward by the stride once per completed cycle.
    pub fn frame(&self, k: i64) -> Vec<f64> {
        let n = self.frames.len() as i64;
        let mut q = self.frames[k.rem_euclid(n) as usize].clone();
        q[2] += self.stride * k.div_euclid(n) as f64;
        q
    }

    /// The configuration at `phase` (cycles since frame 0, any real),
    /// interpolated between frames; `model` is the one the cycle was made for.
    pub fn pose_at(&self, model: &Model, phase: f64) -> Vec<f64> {
        let x = phase * self.frames.len() as f64;
        let k = x.floor();
        interpolate(model, &self.frame(k as i64), &self.frame(k as i64 + 1), x - k)
    }

    /// The velocity (layout of `v`) at `phase`: the central difference on the
    /// manifold of the poses one frame before and after.
    pub fn velocity_at(&self, model: &Model, phase: f64) -> Vec<f64> {
        let h = 1.0 / self.frames.len() as f64;
        let mut v = vec![0.0; model.nv];
        difference(model, &self.pose_at(model, phase - h), &self.pose_at(model, phase + h), &mut v);
        v.iter_mut().for_each(|x| *x /= 2.0 * self.frame_time);
        v
    }

    /// The cycle as a BVH clip in centimetres with the model's body names.
    pub fn to_bvh(&self, model: &Model) -> Result<Bvh, BvhError> {
        configurations_to_bvh(model, &self.frames, self.frame_time, CENTIMETRE)
    }
}
