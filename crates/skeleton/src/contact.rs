//! Penalty ground contact on the corners of the bodies' contact boxes.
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
use crate::spatial::Force;
use glam::DVec3;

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
        Ground { normal: DVec3::Y, offset: 0.0 }
    }
}

impl Ground {
    /// A plane through the origin inclined by `angle` rad about the world x axis
    /// (descending toward +z for a positive angle).
    pub fn inclined(angle: f64) -> Ground {
        Ground { normal: DVec3::new(0.0, angle.cos(), angle.sin()), offset: 0.0 }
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
        ContactParams { stiffness: 2.0e4, damping: 40.0, friction: 1.0, tangential_stiffness: 2.0e4, tangential_damping: 40.0 }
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
    /// Per contact body results of the last evaluation.
    pub bodies: Vec<BodyContact>,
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
            bodies.push(BodyContact { body: i, ..Default::default() });
        }
        ContactState { anchors: vec![None; points.len()], points, point_entry, cop_weight: vec![0.0; bodies.len()], bodies }
    }

    /// Forgets all stick anchors (after a reset or teleport).
    pub fn reset(&mut self) {
        self.anchors.iter_mut().for_each(|a| *a = None);
        for b in &mut self.bodies {
            *b = BodyContact { body: b.body, ..Default::default() };
        }
    }

    /// Total ground force on all bodies, world frame, N.
    pub fn total_force(&self) -> DVec3 {
        self.bodies.iter().map(|b| b.force).sum()
    }
}

/// Evaluates the contact forces for the poses and velocities in `data`
/// (from [`crate::forward_kinematics`]), adds them to `data.fext` (link
/// frames) and records them in `data.contact.bodies`. Updates stick anchors.
pub fn contact_forces(data: &mut Data, ground: &Ground, params: &ContactParams) {
    let cs = &mut data.contact;
    cs.cop_weight.iter_mut().for_each(|w| *w = 0.0);
    for b in cs.bodies.iter_mut() {
        *b = BodyContact { body: b.body, ..Default::default() };
    }
    let n = ground.normal;
    for (k, pt) in cs.points.iter().enumerate() {
        let x = &data.pose[pt.body];
        let p = x.point_to_parent(pt.local);
        let depth = ground.offset - n.dot(p);
        if depth <= 0.0 {
            cs.anchors[k] = None;
            continue;
        }
        let vb = &data.vel[pt.body];
        let vel = x.rot * (vb.v + vb.w.cross(pt.local));
        let vn = n.dot(vel);
        let fn_ = (params.stiffness * depth - params.damping * vn).max(0.0);
        let anchor = *cs.anchors[k].get_or_insert(p);
        let delta = p - anchor;
        let delta_t = delta - n * n.dot(delta);
        let vel_t = vel - n * vn;
        let mut ft = -delta_t * params.tangential_stiffness - vel_t * params.tangential_damping;
        let cap = params.friction * fn_;
        let ft_len = ft.length();
        if ft_len > cap {
            ft *= if ft_len > 0.0 { cap / ft_len } else { 0.0 };
            // Slip: drag the anchor so the spring sits on the friction cone.
            cs.anchors[k] = Some(p + ft / params.tangential_stiffness);
        }
        let f = n * fn_ + ft;
        let local_f = x.rot.transpose() * f;
        data.fext[pt.body] += Force::at_point(pt.local, local_f);
        let e = cs.point_entry[k];
        let bc = &mut cs.bodies[e];
        bc.force += f;
        bc.points += 1;
        bc.max_penetration = bc.max_penetration.max(depth);
        bc.cop += (p + n * depth) * fn_;
        cs.cop_weight[e] += fn_;
    }
    for (b, &w) in cs.bodies.iter_mut().zip(&cs.cop_weight) {
        if w > 0.0 {
            b.cop /= w;
        }
    }
}
