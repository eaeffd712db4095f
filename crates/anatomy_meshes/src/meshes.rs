//! Procedural bone meshes for display: one closed triangle mesh per body,
//! derived from the skeleton's own geometry (joint offsets, inertia solids,
//! contact boxes), so they follow any model, scaled ones included.
//!
//! **Frame and units.** Vertices are in metres in the body's **link frame**
//! (origin at the body's joint centre, axes world-aligned at the neutral
//! pose: y up, z forward, x to the subject's left). [`BoneMesh::neutral`] is
//! the link frame's world placement at the neutral pose, so placing every
//! mesh by it shows the skeleton standing.
//!
//! **Shapes**, chosen from the body's structure (not its name):
//! - a **long bone** (femur, tibia, clavicle, humerus, forearm): a body with
//!   one child whose joint lies at least [`LONG_BONE_RATIO`] times the
//!   solid's largest cross extent away: a surface of revolution from the
//!   joint to the child's joint, a slim shaft widening into rounded
//!   epiphyses, its radii taken from the solid's cross extents;
//! - a **foot** (talus and the bones before the toes): a body with contact
//!   boxes and children that have contact boxes too: a loft along the
//!   contact box, rounded at heel and tip, high at the heel and low at the
//!   front, flat where it meets the ground;
//! - a **toe** (a contact body without children): a rounded box filling its
//!   contact box;
//! - everything else (pelvis, lumbar spine, thorax, neck, head, hand): a
//!   superellipsoid inscribed in the body's solid, box-like for bodies with
//!   several children (pelvis, thorax), an ellipsoid otherwise (head, hand).
//!
//! Normals are area-weighted averages of the face normals (unit length,
//! pointing outwards); triangles wind counter-clockwise seen from outside.
//! The shipped `assets/bones.glb` is written from the shipped model by
//! `cargo run -p anatomy_meshes --release --example write_meshes` (see [`crate::glb`]).

use anatomy::AnatomyError;
use glam::DVec3;
use skeleton::model::{BoxShape, Solid};
use skeleton::spatial::Transform;
use skeleton::{Data, Model};
use std::f64::consts::PI;

/// A long bone's child joint is at least this many times the solid's largest
/// cross extent (perpendicular to the bone axis) away from its own joint.
pub const LONG_BONE_RATIO: f64 = 2.0;
/// Vertices around each ring of a mesh.
const AROUND: usize = 24;
/// Rings from pole to pole of a superellipsoid.
const RINGS: usize = 16;
/// Rings along a long bone's shaft (between its end caps).
const SHAFT_RINGS: usize = 14;
/// Rings of each rounded end cap of a long bone.
const CAP_RINGS: usize = 4;
/// Rings along a foot's loft.
const FOOT_RINGS: usize = 22;
/// Gap left between a long bone's ends and the joint centres, as a fraction of its length.
const JOINT_GAP: f64 = 0.02;

/// The display mesh of one body.
#[derive(Clone, Debug, PartialEq)]
pub struct BoneMesh {
    /// The body's name.
    pub body: String,
    /// World placement of the body's link frame at the neutral pose.
    pub neutral: Transform,
    /// Vertex positions in the link frame, m.
    pub positions: Vec<[f32; 3]>,
    /// Unit outward vertex normals in the link frame.
    pub normals: Vec<[f32; 3]>,
    /// Triangles, counter-clockwise seen from outside (indices into `positions`).
    pub indices: Vec<u16>,
}

impl BoneMesh {
    /// Number of triangles.
    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }
}

/// The display meshes of every body of `model`, in body order. `file` names
/// the model in errors (a body with neither a solid nor a contact box has
/// nothing to size its mesh by).
pub fn bone_meshes(model: &Model, file: &str) -> Result<Vec<BoneMesh>, AnatomyError> {
    let mut data = Data::new(model);
    skeleton::forward_kinematics_positions(model, &mut data, &model.neutral());
    let children =
        |b: usize| (0..model.nbodies()).filter(move |&c| model.bodies[c].parent == Some(b));
    model
        .bodies
        .iter()
        .enumerate()
        .map(|(b, body)| {
            let kids: Vec<usize> = children(b).collect();
            let extent = extent_box(model, b).ok_or_else(|| {
                AnatomyError::invalid(
                    file,
                    format!("body '{}'", body.name),
                    "solid",
                    "no solid or contact box to size its display mesh by",
                )
            })?;
            let foot = !body.contact_boxes.is_empty()
                && kids
                    .iter()
                    .any(|&c| !model.bodies[c].contact_boxes.is_empty());
            let surface = if foot {
                foot_loft(&body.contact_boxes[0])
            } else if !body.contact_boxes.is_empty() && kids.is_empty() {
                superellipsoid(&body.contact_boxes[0], 0.4)
            } else if let [child] = kids[..]
                && let Some(radius) = long_bone_radius(&extent, model.bodies[child].placement.pos)
            {
                long_bone(model.bodies[child].placement.pos, radius)
            } else {
                superellipsoid(&extent, if kids.len() > 1 { 0.5 } else { 1.0 })
            };
            surface.into_mesh(&body.name, data.pose[b], file)
        })
        .collect()
}

/// The box a body's mesh is sized by, in its link frame: the solid's bounding
/// box, else the first contact box.
fn extent_box(model: &Model, b: usize) -> Option<BoxShape> {
    let body = &model.bodies[b];
    match body.solid {
        Some((solid, pose)) => {
            let size = match solid {
                Solid::Box { size } => DVec3::from_array(size),
                Solid::Sphere { radius } => DVec3::splat(2.0 * radius),
                Solid::Capsule { radius, height } => {
                    DVec3::new(2.0 * radius, height + 2.0 * radius, 2.0 * radius)
                }
            };
            Some(BoxShape { pose, size })
        }
        None => body.contact_boxes.first().copied(),
    }
}

/// For a bone from the link origin to the child joint at `end`: the
/// epiphysis radius (m) when the body is a long bone, else `None`.
fn long_bone_radius(extent: &BoxShape, end: DVec3) -> Option<f64> {
    let axis = end.normalize_or_zero();
    // Full extents of the box perpendicular to the axis, per box axis.
    let cross: Vec<f64> = (0..3)
        .map(|k| {
            let dir = extent.pose.rot.col(k);
            (extent.size[k], dir.dot(axis).abs())
        })
        .filter(|&(_, along)| along < 0.5)
        .map(|(size, _)| size)
        .collect();
    let widest = cross.iter().copied().fold(0.0, f64::max);
    let narrowest = cross.iter().copied().fold(f64::INFINITY, f64::min);
    (widest > 0.0 && end.length() >= LONG_BONE_RATIO * widest).then_some(0.25 * narrowest)
}

/// A closed surface as rings of points between two poles (before triangulation).
struct Rings {
    first_pole: DVec3,
    rings: Vec<Vec<DVec3>>,
    last_pole: DVec3,
}

impl Rings {
    /// Triangulates (quads between rings, fans at the poles), orients the
    /// triangles outwards and computes the vertex normals.
    fn into_mesh(
        self,
        body: &str,
        neutral: Transform,
        file: &str,
    ) -> Result<BoneMesh, AnatomyError> {
        let n = self.rings.len() * AROUND + 2;
        if n > usize::from(u16::MAX) {
            return Err(AnatomyError::invalid(
                file,
                format!("body '{body}'"),
                "mesh",
                format!("{n} vertices exceed the u16 index range"),
            ));
        }
        let mut points = vec![self.first_pole];
        points.extend(self.rings.iter().flatten());
        points.push(self.last_pole);
        let ring = |r: usize, k: usize| (1 + r * AROUND + k % AROUND) as u16;
        let last = (n - 1) as u16;
        let mut tris: Vec<[u16; 3]> = Vec::new();
        for k in 0..AROUND {
            tris.push([0, ring(0, k + 1), ring(0, k)]);
            for r in 0..self.rings.len() - 1 {
                tris.push([ring(r, k), ring(r, k + 1), ring(r + 1, k + 1)]);
                tris.push([ring(r, k), ring(r + 1, k + 1), ring(r + 1, k)]);
            }
            let r = self.rings.len() - 1;
            tris.push([last, ring(r, k), ring(r, k + 1)]);
        }
        let face = |t: &[u16; 3]| {
            let [a, b, c] = t.map(|i| points[usize::from(i)]);
            (b - a).cross(c - a)
        };
        // Outward orientation: the signed volume of a closed surface is positive.
        let volume: f64 = tris
            .iter()
            .map(|t| points[usize::from(t[0])].dot(face(t)))
            .sum();
        if volume < 0.0 {
            tris.iter_mut().for_each(|t| t.swap(1, 2));
        }
        let mut normals = vec![DVec3::ZERO; n];
        for t in &tris {
            let f = face(t);
            t.iter().for_each(|&i| normals[usize::from(i)] += f);
        }
        let f32s = |v: DVec3| v.as_vec3().to_array();
        Ok(BoneMesh {
            body: body.to_string(),
            neutral,
            positions: points.into_iter().map(f32s).collect(),
            normals: normals.into_iter().map(|v| f32s(v.normalize())).collect(),
            indices: tris.into_iter().flatten().collect(),
        })
    }
}

/// `sign(w) |w|^e`, the superquadric power.
fn spow(w: f64, e: f64) -> f64 {
    w.signum() * w.abs().powf(e)
}

/// A superellipsoid inscribed in `shape`: exponent `e` = 1 is the ellipsoid,
/// smaller values approach the box.
fn superellipsoid(shape: &BoxShape, e: f64) -> Rings {
    let h = shape.size * 0.5;
    let at = |lat: f64, lon: f64| {
        let local = DVec3::new(
            h.x * spow(lat.cos(), e) * spow(lon.cos(), e),
            h.y * spow(lat.sin(), e),
            h.z * spow(lat.cos(), e) * spow(lon.sin(), e),
        );
        shape.pose.point_to_parent(local)
    };
    let rings = (1..RINGS)
        .map(|r| {
            let lat = -PI / 2.0 + PI * r as f64 / RINGS as f64;
            (0..AROUND)
                .map(|k| at(lat, 2.0 * PI * k as f64 / AROUND as f64))
                .collect()
        })
        .collect();
    Rings {
        first_pole: at(-PI / 2.0, 0.0),
        rings,
        last_pole: at(PI / 2.0, 0.0),
    }
}

/// A long bone from near the link origin to near `end` (the child joint, m):
/// rounded epiphyses of `radius` m at both ends, a shaft of 0.45 `radius`
/// between them.
fn long_bone(end: DVec3, radius: f64) -> Rings {
    let length = end.length();
    let axis = end / length;
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let start = axis * (JOINT_GAP * length);
    let span = length * (1.0 - 2.0 * JOINT_GAP);
    let cap = radius.min(span / 4.0);
    // Profile: (distance along the axis from `start`, radius).
    let mut profile: Vec<(f64, f64)> = Vec::new();
    for k in 1..=CAP_RINGS {
        let a = PI / 2.0 * k as f64 / CAP_RINGS as f64;
        profile.push((cap * (1.0 - a.cos()), radius * a.sin()));
    }
    for k in 1..SHAFT_RINGS {
        let t = k as f64 / SHAFT_RINGS as f64;
        // Epiphyses flare over the outer fifth of the shaft at either end.
        let flare = (-(t / 0.12).powi(2)).exp() + (-((1.0 - t) / 0.12).powi(2)).exp();
        profile.push((
            cap + t * (span - 2.0 * cap),
            radius * (0.45 + 0.55 * flare.min(1.0)),
        ));
    }
    for k in (1..=CAP_RINGS).rev() {
        let a = PI / 2.0 * k as f64 / CAP_RINGS as f64;
        profile.push((span - cap * (1.0 - a.cos()), radius * a.sin()));
    }
    let rings = profile
        .iter()
        .map(|&(s, r)| {
            (0..AROUND)
                .map(|k| {
                    let a = 2.0 * PI * k as f64 / AROUND as f64;
                    start + axis * s + (u * a.cos() + v * a.sin()) * r
                })
                .collect()
        })
        .collect();
    Rings {
        first_pole: start,
        rings,
        last_pole: start + axis * span,
    }
}

/// A foot inside the contact box `shape` (its z axis heel to tip, y up): a
/// loft of rounded-rectangle sections, widening from heel to forefoot,
/// lowering from the heel (full box height) to the tip (45 % of it), its
/// sole on the box bottom, rounded at both ends.
fn foot_loft(shape: &BoxShape) -> Rings {
    let h = shape.size * 0.5;
    // Half height of the section and its centre at t ∈ [0, 1] from heel to tip.
    let height = |t: f64| h.y * (1.0 - 0.55 * t);
    let point = |t: f64, x: f64, y: f64| {
        shape
            .pose
            .point_to_parent(DVec3::new(x, y - h.y + height(t), -h.z + 2.0 * h.z * t))
    };
    let rings = (1..=FOOT_RINGS)
        .map(|r| {
            let t = r as f64 / (FOOT_RINGS + 1) as f64;
            let round = (1.0 - (2.0 * t - 1.0).abs().powi(3)).cbrt();
            let (half_width, half_height) = (h.x * (0.75 + 0.25 * t) * round, height(t) * round);
            (0..AROUND)
                .map(|k| {
                    let a = 2.0 * PI * k as f64 / AROUND as f64;
                    point(
                        t,
                        half_width * spow(a.cos(), 0.6),
                        half_height * spow(a.sin(), 0.6),
                    )
                })
                .collect()
        })
        .collect();
    Rings {
        first_pole: point(0.0, 0.0, 0.0),
        rings,
        last_pole: point(1.0, 0.0, 0.0),
    }
}
