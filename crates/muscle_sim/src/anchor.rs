//! Path points ("anchors") of a musculotendon unit, fixed on one body or
//! blended between two bodies near a joint.
//!
//! Rule (the original code's `AddAnchor`, reference §1.4), applied at the
//! zero pose to a waypoint given in world coordinates:
//! - the first and last waypoints are rigid on the body the file names;
//! - an interior waypoint looks for the body whose joint origin (the origin of
//!   its link frame, i.e. its parent-joint location) is nearest. If that
//!   distance `d₀` is below the blend radius (0.08 m), the anchor blends that
//!   body (the *primary* body) and its parent with weights ∝ `1/√d`, each
//!   body's own joint distance, normalised to sum to 1; a root without parent
//!   makes the anchor rigid on the root. Otherwise the anchor is rigid on the
//!   named body. A waypoint exactly on a joint origin is rigid on that body.
//!
//! The blended world point is `p = w p₀ + (1 − w) p₁` with `pₖ = Tₖ · localₖ`,
//! where each body keeps the local offset of the waypoint at the zero pose, so
//! `p` reproduces the waypoint exactly at the zero pose.

use glam::DVec3;
use skeleton::{Model, Transform};

/// The second body of a blended anchor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blend {
    /// Weight of the primary body, in (0, 1); the secondary gets `1 − weight`.
    pub weight: f64,
    /// Secondary body (the primary body's parent).
    pub body: usize,
    /// The point's offset in the secondary body's link frame, m.
    pub local: DVec3,
}

/// One path point of a unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anchor {
    /// Primary body: the body that receives the anchor's force (unless forces
    /// are blended, see [`crate::ViaPointForces`]).
    pub body: usize,
    /// The point's offset in the primary body's link frame, m.
    pub local: DVec3,
    /// The blend with the parent body, for via points near a joint.
    pub blend: Option<Blend>,
}

impl Anchor {
    /// Builds the anchor of a waypoint at world position `p` (zero pose) named
    /// on body `named`. `interior` selects the via-point rule; `poses` are the
    /// link poses at the neutral configuration.
    pub(crate) fn new(
        model: &Model,
        poses: &[Transform],
        named: usize,
        p: DVec3,
        interior: bool,
        radius: f64,
    ) -> Anchor {
        let rigid = |b: usize| Anchor {
            body: b,
            local: poses[b].point_to_child(p),
            blend: None,
        };
        if !interior {
            return rigid(named);
        }
        let dist = |b: usize| (p - poses[b].pos).length();
        let mut nearest = 0;
        for b in 1..poses.len() {
            if dist(b) < dist(nearest) {
                nearest = b;
            }
        }
        let d0 = dist(nearest);
        if d0 >= radius {
            return rigid(named);
        }
        let parent = match model.bodies[nearest].parent {
            Some(parent) if d0 > 1e-12 => parent,
            _ => return rigid(nearest),
        };
        let (w0, w1) = (1.0 / d0.sqrt(), 1.0 / dist(parent).sqrt());
        Anchor {
            body: nearest,
            local: poses[nearest].point_to_child(p),
            blend: Some(Blend {
                weight: w0 / (w0 + w1),
                body: parent,
                local: poses[parent].point_to_child(p),
            }),
        }
    }

    /// World position for link poses `poses`, m.
    #[inline]
    pub fn world(&self, poses: &[Transform]) -> DVec3 {
        let p0 = poses[self.body].point_to_parent(self.local);
        match &self.blend {
            None => p0,
            Some(b) => p0 * b.weight + poses[b.body].point_to_parent(b.local) * (1.0 - b.weight),
        }
    }
}
