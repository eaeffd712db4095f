//! Body parameters C_body (paper Eq. 2): ten segment-size ratios, and the
//! scaling of a model file's skeleton and muscle paths by them.
//!
//! **Scaling rule: uniform scaling of each segment** (geometric similarity).
//! A ratio `r` scales everything in the link frame of its bodies by `r` in
//! all three directions: the centre of mass, the solid (box, sphere or capsule
//! sizes and its pose), the contact boxes, the muscle waypoints (they are
//! fixed in bone-local coordinates, so they move with the bone), the centre
//! and radius of a muscle's wrapping cylinder (with the cylinder's body; its
//! axis and side are directions, unchanged) and the joint
//! placements of the body's children (so the segment's length, e.g. hip to
//! knee for the thigh, scales by `r`). Mass follows volume, `m ∝ r³`; inertia
//! is re-derived from the scaled solid (`I ∝ m·length² ∝ r⁵`), and an explicit
//! inertia tensor is scaled by `r⁵`. Uniform scaling is chosen over
//! length-only scaling because segment circumferences correlate with segment
//! lengths across adults (Zatsiorsky 2002, Kinetics of Human Motion, ch. 4),
//! and it keeps every box in proportion. Rotations, joint axes, limits and
//! gains are unchanged.
//!
//! `body.head` scales `Head`; `body.torso` scales `Spine` and `Torso` (so the
//! neck and the shoulders sit on the scaled torso); each limb ratio scales its
//! one segment (`ArmL/R`, `ForeArmL/R`, `FemurL/R`, `TibiaL/R`). The root is
//! then moved vertically so that the lowest contact-box point at the neutral
//! pose stays where it was: the subject keeps standing on the ground (on the
//! lower sole when [`crate::footwear`] adds insoles).
//!
//! Muscle parameters (f_max, l_opt, l_s) are not touched here; see
//! [`crate::retarget`].

use crate::conditions::Range;
use crate::error::AnatomyError;
use crate::footwear::{Footwear, add_insoles};
use crate::format::ModelFile;
use glam::DVec3;
use skeleton::model::Solid;
use skeleton::{BodySpec, Data, Model};

/// One body parameter: its stable name, the bodies it scales and its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyParameter {
    /// Stable name, `body.<segment>`.
    pub name: &'static str,
    /// The bodies (shipped-model names) whose link frames it scales.
    pub bodies: &'static [&'static str],
    /// Admissible ratios to the unscaled segment.
    pub range: Range,
}

/// Head and torso bounds, ±15 % (paper §6).
const TRUNK: Range = Range::new(0.85, 1.15);
/// Limb segment bounds, ±10 % (paper §6).
const LIMB: Range = Range::new(0.9, 1.1);

/// The ten body parameters in C_body order.
pub const BODY_PARAMETERS: [BodyParameter; 10] = [
    BodyParameter {
        name: "body.head",
        bodies: &["Head"],
        range: TRUNK,
    },
    BodyParameter {
        name: "body.torso",
        bodies: &["Spine", "Torso"],
        range: TRUNK,
    },
    BodyParameter {
        name: "body.upper_arm_l",
        bodies: &["ArmL"],
        range: LIMB,
    },
    BodyParameter {
        name: "body.upper_arm_r",
        bodies: &["ArmR"],
        range: LIMB,
    },
    BodyParameter {
        name: "body.forearm_l",
        bodies: &["ForeArmL"],
        range: LIMB,
    },
    BodyParameter {
        name: "body.forearm_r",
        bodies: &["ForeArmR"],
        range: LIMB,
    },
    BodyParameter {
        name: "body.thigh_l",
        bodies: &["FemurL"],
        range: LIMB,
    },
    BodyParameter {
        name: "body.thigh_r",
        bodies: &["FemurR"],
        range: LIMB,
    },
    BodyParameter {
        name: "body.shank_l",
        bodies: &["TibiaL"],
        range: LIMB,
    },
    BodyParameter {
        name: "body.shank_r",
        bodies: &["TibiaR"],
        range: LIMB,
    },
];

/// Values of C_body: one ratio per [`BODY_PARAMETERS`] entry, in its order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyParameters {
    /// Ratios to the unscaled segments (1 = unscaled).
    pub values: [f64; 10],
}

impl Default for BodyParameters {
    /// The unscaled body (all ratios 1).
    fn default() -> Self {
        BodyParameters { values: [1.0; 10] }
    }
}

impl BodyParameters {
    /// Index of the parameter called `name` (e.g. `body.thigh_l`).
    pub fn index(name: &str) -> Result<usize, AnatomyError> {
        BODY_PARAMETERS
            .iter()
            .position(|p| p.name == name)
            .ok_or_else(|| AnatomyError::UnknownParameter(name.to_string()))
    }

    /// The ratio called `name`.
    pub fn get(&self, name: &str) -> Result<f64, AnatomyError> {
        Ok(self.values[BodyParameters::index(name)?])
    }

    /// Sets the ratio called `name`, checking its range.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), AnatomyError> {
        let i = BodyParameters::index(name)?;
        BODY_PARAMETERS[i].range.check(name, value)?;
        self.values[i] = value;
        Ok(())
    }

    /// Checks every ratio against its range; the error names the first bad one.
    pub fn validate(&self) -> Result<(), AnatomyError> {
        BODY_PARAMETERS
            .iter()
            .zip(&self.values)
            .try_for_each(|(p, &v)| p.range.check(p.name, v))
    }
}

/// The file with its skeleton and muscle waypoints scaled by `params` (see
/// the module doc) and its feet shod with `footwear` ([`crate::footwear`]);
/// `source` names the file in errors. Muscle parameters are copied unchanged.
pub fn scale_file(
    mf: &ModelFile,
    params: &BodyParameters,
    footwear: &Footwear,
    source: &str,
) -> Result<ModelFile, AnatomyError> {
    params.validate()?;
    let index = |name: &str| mf.bodies.iter().position(|b| b.name == name);
    let mut ratio = vec![1.0; mf.bodies.len()];
    for (p, &r) in BODY_PARAMETERS.iter().zip(&params.values) {
        for &body in p.bodies {
            let b = index(body).ok_or_else(|| {
                AnatomyError::invalid(
                    source,
                    p.name,
                    "bodies",
                    format!("the model has no body '{body}' to scale"),
                )
            })?;
            ratio[b] = r;
        }
    }
    let mut out = mf.clone();
    for (b, spec) in out.bodies.iter_mut().enumerate() {
        if let Some(parent) = spec.parent.as_deref().and_then(index) {
            scale_array(&mut spec.joint.placement.translation, ratio[parent]);
        }
        scale_body(spec, ratio[b]);
    }
    for w in out.muscles.iter_mut().flat_map(|m| m.waypoints.iter_mut()) {
        if let Some(b) = index(&w.body) {
            scale_array(&mut w.point, ratio[b]);
        }
    }
    for w in out.muscles.iter_mut().filter_map(|m| m.wrap.as_mut()) {
        if let Some(b) = index(&w.body) {
            scale_array(&mut w.centre, ratio[b]);
            w.radius *= ratio[b];
        }
    }
    let gravity = DVec3::from_array(mf.gravity);
    add_insoles(&mut out.bodies, footwear, gravity, source)?;
    let before = lowest_contact_point(&Model::from_specs(&mf.bodies, gravity, source)?);
    let after = lowest_contact_point(&Model::from_specs(&out.bodies, gravity, source)?);
    if let (Some(before), Some(after)) = (before, after) {
        out.bodies[0].joint.placement.translation[1] += before - after;
    }
    Ok(out)
}

fn scale_array(v: &mut [f64; 3], r: f64) {
    v.iter_mut().for_each(|x| *x *= r);
}

/// Scales one body's link-frame geometry and mass properties by `r` (not its own joint placement).
fn scale_body(spec: &mut BodySpec, r: f64) {
    spec.mass *= r.powi(3);
    scale_array(&mut spec.com, r);
    if let Some(inertia) = spec.inertia.as_mut() {
        inertia.iter_mut().flatten().for_each(|x| *x *= r.powi(5));
    }
    if let Some(solid) = spec.solid.as_mut() {
        solid.shape = match solid.shape {
            Solid::Box { size } => Solid::Box {
                size: size.map(|x| x * r),
            },
            Solid::Sphere { radius } => Solid::Sphere { radius: radius * r },
            Solid::Capsule { radius, height } => Solid::Capsule {
                radius: radius * r,
                height: height * r,
            },
        };
        scale_array(&mut solid.pose.translation, r);
    }
    for bx in &mut spec.contact_boxes {
        scale_array(&mut bx.size, r);
        scale_array(&mut bx.pose.translation, r);
    }
}

/// Height (world y) of the lowest contact-box corner at the neutral pose, m; `None` without contact boxes.
fn lowest_contact_point(model: &Model) -> Option<f64> {
    let mut data = Data::new(model);
    skeleton::forward_kinematics_positions(model, &mut data, &model.neutral());
    data.contact.lowest_height(&data.pose)
}
