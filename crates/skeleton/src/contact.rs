//! Penalty ground contact on the corners of the bodies' contact boxes.
//!
//! The springs are integrated **implicitly**: the force at the end of the
//! step is linearised in the touching point's acceleration, `f = f₀ − C a`
//! with `C = k h² + d h` along the loaded directions, and `C` enters the
//! articulated-body solve as an added point inertia of the body. The
//! dynamics solve thus accounts for the springs exactly to first order, so
//! stiff contact stays stable on light segments (toes of 0.1 kg) at 480 Hz.
//! A point takes part in a step when its explicit trial force is
//! compressive; after the solve, a point whose normal force at the end of the
//! step would pull the body toward the ground is released and the dynamics
//! are solved again ([`release_pulling_points`]), so every contact force of a
//! step pushes. Without that, a light foot segment lifted quickly is held by
//! its springs while its trial force, which sets the friction cone, is large:
//! the sliding corners' friction then drives the segment's yaw at the step
//! rate until the state explodes.
//!
//! Normal law (linear Kelvin–Voigt spring–damper, one-sided):
//! `f_n = max(0, k δ − d v_n)`, with `δ` the penetration depth below the
//! ground plane and `v_n` the point's separating velocity.
//!
//! Friction: each touching point carries a *stick anchor*, the point where it
//! first touched. The tangential force is a spring–damper toward the anchor,
//! `f_t = −k_t Δ_t − d_t v_t`, capped at the Coulomb cone `|f_t| ≤ μ f_n`;
//! when the cap is hit the point slips and the anchor is dragged along so the
//! spring stays at the cone. A loaded foot therefore stays put (static
//! friction, drift bounded by `μ f_n / k_t`) and a sliding one feels exactly
//! `μ f_n`. The anchor is dropped when the point leaves the ground.

use crate::data::Data;
use crate::model::Model;
use crate::spatial::{Force, SpatialMatrix, outer, skew};
use glam::{DMat3, DVec3};

/// The ground: the plane `{x : normal · x = offset}` with `normal` pointing out of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    /// Unit normal, world frame.
    pub normal: DVec3,
    /// Plane offset along the normal, m.
    pub offset: f64,
}

impl Default for Ground {
    fn default() -> Self {
        Ground {
            normal: DVec3::Y,
            offset: 0.0,
        }
    }
}

impl Ground {
    /// A plane through the origin inclined by `angle` rad about the world x axis
    /// (descending toward +z for a positive angle).
    pub fn inclined(angle: f64) -> Ground {
        Ground {
            normal: DVec3::new(0.0, angle.cos(), angle.sin()),
            offset: 0.0,
        }
    }
}

/// Contact law parameters (per contact point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactParams {
    /// Normal stiffness, N/m.
    pub stiffness: f64,
    /// Normal damping, N·s/m.
    pub damping: f64,
    /// Coulomb friction coefficient μ.
    pub friction: f64,
    /// Tangential (stick) stiffness, N/m.
    pub tangential_stiffness: f64,
    /// Tangential damping, N·s/m.
    pub tangential_damping: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            stiffness: 5.0e4,
            damping: 300.0,
            friction: 1.0,
            tangential_stiffness: 5.0e4,
            tangential_damping: 300.0,
        }
    }
}

/// A contact point fixed on a body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPoint {
    /// Body index.
    pub body: usize,
    /// Position in the link frame, m.
    pub local: DVec3,
}

/// The contact result of one body for the last step.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BodyContact {
    /// Body index.
    pub body: usize,
    /// Total ground force on the body, world frame, N.
    pub force: DVec3,
    /// Centre of pressure on the ground, world frame, m (meaningful when `points > 0`).
    pub cop: DVec3,
    /// Number of points touching the ground.
    pub points: usize,
    /// Deepest penetration among its points, m.
    pub max_penetration: f64,
}

/// Contact points, their stick anchors and the last contact forces.
#[derive(Clone, Debug)]
pub struct ContactState {
    /// All contact points (the corners of every contact box).
    pub points: Vec<ContactPoint>,
    anchors: Vec<Option<DVec3>>,
    point_entry: Vec<usize>,
    cop_weight: Vec<f64>,
    active: Vec<ActivePoint>,
    /// Linearised contact stiffness of each body for the implicit solve (link frames).
    pub(crate) added_inertia: Vec<SpatialMatrix>,
    /// Per contact body results of the last evaluation.
    pub bodies: Vec<BodyContact>,
}

/// A touching point of the current step.
#[derive(Clone, Copy, Debug)]
struct ActivePoint {
    point: usize,
    c_world: DMat3,
    f_known: DVec3,
    depth: f64,
}

impl ContactState {
    /// Builds the contact points of `model`.
    pub fn new(model: &Model) -> ContactState {
        let mut points = Vec::new();
        let mut bodies = Vec::new();
        let mut point_entry = Vec::new();
        for (i, b) in model.bodies.iter().enumerate() {
            if b.contact_boxes.is_empty() {
                continue;
            }
            for bx in &b.contact_boxes {
                for c in bx.corners() {
                    points.push(ContactPoint { body: i, local: c });
                    point_entry.push(bodies.len());
                }
            }
            bodies.push(BodyContact {
                body: i,
                ..Default::default()
            });
        }
        ContactState {
            anchors: vec![None; points.len()],
            points,
            point_entry,
            cop_weight: vec![0.0; bodies.len()],
            active: Vec::new(),
            added_inertia: vec![SpatialMatrix::ZERO; model.nbodies()],
            bodies,
        }
    }

    /// Forgets all stick anchors (after a reset or teleport).
    pub fn reset(&mut self) {
        self.anchors.iter_mut().for_each(|a| *a = None);
        for b in &mut self.bodies {
            *b = BodyContact {
                body: b.body,
                ..Default::default()
            };
        }
    }

    /// Total ground force on all bodies, world frame, N.
    pub fn total_force(&self) -> DVec3 {
        self.bodies.iter().map(|b| b.force).sum()
    }

    /// Height (world y) of the lowest contact point at the `poses` forward
    /// kinematics left in [`crate::Data`], m; `None` without contact boxes.
    pub fn lowest_height(&self, poses: &[crate::Transform]) -> Option<f64> {
        self.points
            .iter()
            .map(|p| poses[p.body].point_to_parent(p.local).y)
            .reduce(f64::min)
    }
}

/// Stage 1 of the implicit contact evaluation, after forward kinematics:
/// decides which points touch and whether they stick, adds the
/// acceleration-independent part of their forces to `data.fext` (link frames)
/// and their linearised stiffness to `data.contact.added_inertia`. Updates
/// stick anchors. `gravity` is the model's, `h` the step.
pub fn prepare_contact(
    data: &mut Data,
    ground: &Ground,
    params: &ContactParams,
    gravity: DVec3,
    h: f64,
) {
    let cs = &mut data.contact;
    cs.active.clear();
    for b in &cs.bodies {
        cs.added_inertia[b.body] = SpatialMatrix::ZERO;
    }
    let n = ground.normal;
    let nn = outer(n, n);
    let tangent_projector = DMat3::IDENTITY - nn;
    let (k, d, kt, dt) = (
        params.stiffness,
        params.damping,
        params.tangential_stiffness,
        params.tangential_damping,
    );
    for (idx, pt) in cs.points.iter().enumerate() {
        let x = &data.pose[pt.body];
        let p = x.point_to_parent(pt.local);
        let depth = ground.offset - n.dot(p);
        let vb = &data.vel[pt.body];
        let vel_local = vb.v + vb.w.cross(pt.local);
        let vel = x.rot * vel_local;
        let vn = n.dot(vel);
        let fn_trial = k * depth - d * vn;
        if depth <= 0.0 || fn_trial <= 0.0 {
            cs.anchors[idx] = None;
            continue;
        }
        let anchor = *cs.anchors[idx].get_or_insert(p);
        let delta = p - anchor;
        let delta_t = delta - n * n.dot(delta);
        let vel_t = vel - n * vn;
        let ft_trial = -delta_t * kt - vel_t * dt;
        let cap = params.friction * fn_trial;
        let stick = ft_trial.length() <= cap;
        // Forces at the end of the step, linear in the point's acceleration a:
        // f = f_known − C a, with C = (k h² + d h) on the constrained directions.
        let mut c_world = nn * (k * h * h + d * h);
        let mut f_known = n * (k * depth - (k * h + d) * vn);
        if stick {
            c_world += tangent_projector * (kt * h * h + dt * h);
            f_known += -delta_t * kt - vel_t * (kt * h + dt);
        } else {
            let ft = ft_trial * (cap / ft_trial.length());
            // Slip: drag the anchor so the spring sits on the friction cone.
            cs.anchors[idx] = Some(p + ft / kt);
            f_known += ft;
        }
        // The velocity-product and gravity parts of the point's acceleration are known now.
        let known_acc = gravity + x.rot * vb.w.cross(vel_local);
        f_known -= c_world * known_acc;
        let rt = x.rot.transpose();
        data.fext[pt.body] += Force::at_point(pt.local, rt * f_known);
        cs.added_inertia[pt.body] += point_inertia(rt * c_world * x.rot, pt.local);
        cs.active.push(ActivePoint {
            point: idx,
            c_world,
            f_known,
            depth,
        });
    }
}

/// The spatial "added mass" of a 3×3 matrix `c` acting at point `r` (link frame):
/// the spatial force `−(this) a` is the point force `−c a_p` with `a_p = a.v + a.w × r`.
fn point_inertia(c: DMat3, r: DVec3) -> SpatialMatrix {
    let rx = skew(r);
    SpatialMatrix {
        a: -(rx * c * rx),
        b: rx * c,
        c,
    }
}

/// Between the dynamics solve and stage 2: releases the touching points whose
/// normal force at the end of the step, from the bodies' accelerations `acc`
/// (as in [`finish_contact`]), would pull toward the ground. Their forces
/// leave `fext` and their stiffness leaves `added` (both per body, link
/// frames); their stick anchors are dropped. Returns how many were released:
/// the caller solves the dynamics again when any were.
pub(crate) fn release_pulling_points(
    cs: &mut ContactState,
    poses: &[crate::Transform],
    acc: &[crate::spatial::Motion],
    fext: &mut [Force],
    added: &mut [SpatialMatrix],
    ground: &Ground,
) -> usize {
    let before = cs.active.len();
    let (points, anchors) = (&cs.points, &mut cs.anchors);
    cs.active.retain(|ap| {
        let pt = points[ap.point];
        let f = ap.f_known + acceleration_force(ap, &pt, poses, acc);
        if ground.normal.dot(f) >= 0.0 {
            return true;
        }
        let x = &poses[pt.body];
        let rt = x.rot.transpose();
        fext[pt.body] -= Force::at_point(pt.local, rt * ap.f_known);
        added[pt.body] -= point_inertia(rt * ap.c_world * x.rot, pt.local);
        anchors[ap.point] = None;
        false
    });
    before - cs.active.len()
}

/// The part of touching point `ap`'s end-of-step force that the solved
/// accelerations `acc` set, `−C a_point` (world frame, N).
fn acceleration_force(
    ap: &ActivePoint,
    pt: &ContactPoint,
    poses: &[crate::Transform],
    acc: &[crate::spatial::Motion],
) -> DVec3 {
    let x = &poses[pt.body];
    let a = &acc[pt.body];
    let a_point = x.rot * (a.v + a.w.cross(pt.local));
    -(ap.c_world * a_point)
}

/// Stage 2, after the dynamics solve: the actual contact forces from the
/// bodies' accelerations `acc` (link frames, offset by gravity as ABA
/// computes them), added to `data.fext` and recorded in `data.contact.bodies`.
pub(crate) fn finish_contact(data: &mut Data, acc: &[crate::spatial::Motion], ground: &Ground) {
    let cs = &mut data.contact;
    cs.cop_weight.iter_mut().for_each(|w| *w = 0.0);
    for b in cs.bodies.iter_mut() {
        *b = BodyContact {
            body: b.body,
            ..Default::default()
        };
    }
    let n = ground.normal;
    for ap in &cs.active {
        let pt = cs.points[ap.point];
        let x = &data.pose[pt.body];
        let correction = acceleration_force(ap, &pt, &data.pose, acc);
        data.fext[pt.body] += Force::at_point(pt.local, x.rot.transpose() * correction);
        let f = ap.f_known + correction;
        let p = x.point_to_parent(pt.local);
        let e = cs.point_entry[ap.point];
        let bc = &mut cs.bodies[e];
        bc.force += f;
        bc.points += 1;
        bc.max_penetration = bc.max_penetration.max(ap.depth);
        let w = n.dot(f).max(0.0);
        bc.cop += (p + n * ap.depth) * w;
        cs.cop_weight[e] += w;
    }
    for (b, &w) in cs.bodies.iter_mut().zip(&cs.cop_weight) {
        if w > 0.0 {
            b.cop /= w;
        }
    }
}
