//! Wrapping cylinders: a unit's path may wrap over a cylinder fixed on a body
//! between two consecutive path points (e.g. the hamstrings and the
//! gastrocnemius over the femoral condyles).
//!
//! **The cylinder** is fixed on one body: a centre and an axis in that body's
//! link frame and a radius (infinitely long). **The side** is given at the
//! neutral pose by a direction `side` (in world coordinates in a
//! [`WrapSpec`], in the body's link frame in the model file): the path passes
//! the cylinder on that side. It fixes the sense in which the path turns about
//! the axis, `σ = sign(((side⊥) × (p₁ − p₀)) · axis)` at the neutral pose
//! (`side⊥` its component perpendicular to the axis, `p₀ → p₁` the wrapped
//! segment), which the wrap keeps in every pose, like the quadrant of
//! OpenSim's `WrapCylinder`.
//!
//! **Geometry** ([`wrap_segment`]). Both end points `P`, `S` of the segment
//! are projected onto the plane perpendicular to the axis (centre `C`). With
//! `ρ` their distances to the axis and `r` the radius, the path leaves `P`
//! along the tangent to the circle that turns in the sense σ, touching it at
//! `T₁` (polar angle `θ_P + σ acos(r/ρ_P)`), follows the arc in the sense σ
//! to `T₂` (`θ_S − σ acos(r/ρ_S)`) and leaves along the tangent to `S`. The
//! arc's angle `Δ = σ (θ_T₂ − θ_T₁)` is taken in (−π, π]: **the path wraps
//! when Δ > 0**, i.e. when the straight segment would cut the circle, or pass
//! the axis on the other side than σ (then the path is held on its side, as
//! OpenSim's quadrant constraint holds it); with `Δ ≤ 0` the straight segment
//! clears the cylinder on its side and is used. At `Δ = 0` the tangent points
//! meet and the straight segment is tangent to the circle, so the length and
//! its gradient are continuous across engagement (C¹). The axial coordinate
//! is distributed linearly along the projected length `l = l_P + r Δ + l_S`
//! (`l_P = √(ρ_P² − r²)`): developed onto a plane, the path is one straight
//! line, the geodesic of the cylinder (a helix on the arc), of length
//! `√(l² + Δz²)`. While an end point lies inside the cylinder (ρ ≤ r) the
//! segment stays straight, as OpenSim skips such a wrap (a scaled model
//! whose cylinder grew with its body past a point on the next body gets
//! there; the length jumps when the point leaves the cylinder).
//!
//! **Forces** (virtual work). With the tangent points taken as momentary
//! anchors on the cylinder's body, the derivative of the length with respect
//! to their sliding vanishes (tangency), so the per-anchor sums of
//! [`crate::update`] carry over: `P` is pulled along the path's direction at
//! `T₁` (per unit tension `u₁`), `S` back along its direction at `T₂`
//! (`−u₂`), and the cylinder's body receives `−u₁` at `T₁` and `u₂` at `T₂`
//! (the tension on the arc is internal to it). The generalised force is then
//! exactly `−∂L/∂q · F` and the lengthening velocity `L̇`.

use glam::DVec3;
use std::f64::consts::PI;

/// A wrapping cylinder as written in a muscle description (world
/// coordinates at the skeleton's neutral pose, like [`crate::WaypointSpec`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WrapSpec {
    /// Name of the body the cylinder is fixed on.
    pub body: String,
    /// A point of the axis, world position at the neutral pose, m.
    pub centre: DVec3,
    /// Direction of the axis at the neutral pose (any length but zero; its sign is irrelevant).
    pub axis: DVec3,
    /// Radius, m (> 0).
    pub radius: f64,
    /// The wrapped segment runs from waypoint `after_waypoint` to the next (0-based).
    pub after_waypoint: usize,
    /// The side the path passes at the neutral pose (a direction, not parallel to the axis).
    pub side: DVec3,
    /// Line in the source file, for messages.
    pub line: Option<u32>,
}

/// A built wrapping cylinder (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrapCylinder {
    /// The body the cylinder is fixed on.
    pub body: usize,
    /// A point of the axis in the body's link frame, m.
    pub centre: DVec3,
    /// Unit axis in the body's link frame.
    pub axis: DVec3,
    /// A unit vector perpendicular to the axis, link frame (the projected plane's first axis).
    pub e1: DVec3,
    /// Radius, m.
    pub radius: f64,
    /// Sense of turning about `axis`: +1 or −1.
    pub turn: f64,
    /// Index in the model's anchors of the wrapped segment's first point.
    pub segment: usize,
    /// The unit it belongs to.
    pub unit: usize,
}

/// A wrapped segment (world coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrapped {
    /// Tangent point of the path from the segment's first point, m.
    pub t1: DVec3,
    /// Tangent point of the path towards the segment's second point, m.
    pub t2: DVec3,
    /// Unit direction of the path from the first point to `t1` (and at `t1`).
    pub enter: DVec3,
    /// Unit direction of the path at `t2` and on to the second point.
    pub exit: DVec3,
    /// Length of the wrapped segment, m.
    pub length: f64,
    /// Angle of the arc, rad, in (0, π].
    pub arc: f64,
}

/// A unit vector perpendicular to the unit vector `a` (deterministic).
pub(crate) fn perpendicular(a: DVec3) -> DVec3 {
    let other = if a.x.abs() <= a.y.abs() && a.x.abs() <= a.z.abs() {
        DVec3::X
    } else if a.y.abs() <= a.z.abs() {
        DVec3::Y
    } else {
        DVec3::Z
    };
    a.cross(other).normalize()
}

/// Below this fraction of |side| |s − p| the side is taken as along the axis
/// or the segment (no sense of turning: the rounding level of the products).
const SIDE_ACROSS_AT_LEAST: f64 = 1e-6;

/// The sense of turning σ = ±1 of a path passing on side `side` of an axis
/// `axis` while running from `p` to `s`, or `None` when the side is (nearly)
/// along the axis or along the segment.
pub fn turn_of_side(p: DVec3, s: DVec3, axis: DVec3, side: DVec3) -> Option<f64> {
    let a = axis.normalize();
    let d = side - a * side.dot(a);
    let t = s - p;
    let x = d.cross(t).dot(a);
    if x.is_nan() || x.abs() <= SIDE_ACROSS_AT_LEAST * side.length() * t.length() {
        return None;
    }
    Some(x.signum())
}

/// Wraps the segment `p → s` over the cylinder through `c` along the unit
/// axis `a`, with `e1` a unit vector perpendicular to `a`, radius `r` and
/// sense of turning `turn` (±1). `None`: the straight segment is the path.
#[inline]
pub fn wrap_segment(
    p: DVec3,
    s: DVec3,
    c: DVec3,
    a: DVec3,
    e1: DVec3,
    r: f64,
    turn: f64,
) -> Option<Wrapped> {
    let e2 = a.cross(e1);
    let (dp, ds) = (p - c, s - c);
    let (px, py, pz) = (dp.dot(e1), dp.dot(e2), dp.dot(a));
    let (sx, sy, sz) = (ds.dot(e1), ds.dot(e2), ds.dot(a));
    let (rho_p2, rho_s2) = (px * px + py * py, sx * sx + sy * sy);
    let r2 = r * r;
    if !(rho_p2 > r2 && rho_s2 > r2) {
        return None;
    }
    let (lp, ls) = ((rho_p2 - r2).sqrt(), (rho_s2 - r2).sqrt());
    // Unit directions of the tangent points from the axis: from P's unit
    // direction û, T = (r/ρ) û + σ (l/ρ) û⊥ (û⊥ = û turned by +90°); for S, −σ.
    let tangent_dir = |x: f64, y: f64, rho2: f64, l: f64, sense: f64| {
        let k = rho2.recip();
        ((r * x - sense * l * y) * k, (r * y + sense * l * x) * k)
    };
    let (c1, s1) = tangent_dir(px, py, rho_p2, lp, turn);
    let (c2, s2) = tangent_dir(sx, sy, rho_s2, ls, -turn);
    // Angle from T₁ to T₂ in the sense σ, in (−π, π].
    let cross = c1 * s2 - s1 * c2;
    let dot = c1 * c2 + s1 * s2;
    let mut arc = (turn * cross).atan2(dot);
    if arc <= -PI {
        arc += 2.0 * PI;
    }
    if arc <= 0.0 {
        return None;
    }
    let arc_len = r * arc;
    let l2 = lp + arc_len + ls;
    let dz = sz - pz;
    let length = (l2 * l2 + dz * dz).sqrt();
    let inv = length.recip();
    let (z1, z2) = (pz + dz * lp / l2, pz + dz * (lp + arc_len) / l2);
    let point = |cx: f64, sy_: f64, z: f64| c + e1 * (r * cx) + e2 * (r * sy_) + a * z;
    // Path directions at the tangent points: the circle's tangent in the sense σ, with the pitch.
    let direction =
        |cx: f64, sy_: f64| (e1 * (-sy_) + e2 * cx) * (turn * l2 * inv) + a * (dz * inv);
    Some(Wrapped {
        t1: point(c1, s1, z1),
        t2: point(c2, s2, z2),
        enter: direction(c1, s1),
        exit: direction(c2, s2),
        length,
        arc,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight_or_wrapped(p: DVec3, s: DVec3, turn: f64) -> f64 {
        wrap_segment(p, s, DVec3::ZERO, DVec3::Z, DVec3::X, 1.0, turn)
            .map_or((s - p).length(), |w| w.length)
    }

    #[test]
    fn half_turn_and_tangent_geometry() {
        // P above, S below, both 2 from the axis, passing on the −x side (σ = +1).
        let (p, s) = (DVec3::new(0.0, 2.0, 0.0), DVec3::new(0.0, -2.0, 0.0));
        let w = wrap_segment(p, s, DVec3::ZERO, DVec3::Z, DVec3::X, 1.0, 1.0).unwrap();
        assert!((w.arc - PI / 3.0).abs() < 1e-12, "{}", w.arc);
        let expect = 2.0 * 3f64.sqrt() + PI / 3.0;
        assert!((w.length - expect).abs() < 1e-12);
        assert!((w.t1 - DVec3::new(-(3f64.sqrt()) / 2.0, 0.5, 0.0)).length() < 1e-12);
        assert!(w.t1.x < 0.0 && w.t2.x < 0.0 && (w.t2.y + 0.5).abs() < 1e-12);
        assert!(((w.t1 - p).normalize() - w.enter).length() < 1e-12);
        assert!(((s - w.t2).normalize() - w.exit).length() < 1e-12);
        // The other sense wraps the +x side, by symmetry the same length.
        let v = wrap_segment(p, s, DVec3::ZERO, DVec3::Z, DVec3::X, 1.0, -1.0).unwrap();
        assert!((v.length - w.length).abs() < 1e-12 && v.t1.x > 0.0);
        // A segment that clears the circle on its side stays straight.
        let q = DVec3::new(-3.0, 2.0, 0.0);
        assert!(wrap_segment(p, q, DVec3::ZERO, DVec3::Z, DVec3::X, 1.0, 1.0).is_none());
    }

    #[test]
    fn helical_length_is_the_developed_straight_line() {
        let (p, s) = (DVec3::new(0.0, 2.0, -0.3), DVec3::new(0.0, -2.0, 0.5));
        let w = wrap_segment(p, s, DVec3::ZERO, DVec3::Z, DVec3::X, 1.0, 1.0).unwrap();
        let l2 = 2.0 * 3f64.sqrt() + PI / 3.0;
        assert!((w.length - (l2 * l2 + 0.64).sqrt()).abs() < 1e-12);
        let lp = 3f64.sqrt() * (1.0 + 0.8 * 0.8 / (l2 * l2)).sqrt();
        assert!(((w.t1 - p).length() - lp).abs() < 1e-12);
        assert!(((w.t1 - p).normalize() - w.enter).length() < 1e-12);
        assert!(((s - w.t2).normalize() - w.exit).length() < 1e-12);
    }

    #[test]
    fn length_is_c1_across_engagement() {
        // S slides so that the straight line sweeps across the tangent position x = −1.
        let p = DVec3::new(-1.0, 3.0, 0.2);
        let length = |x: f64| straight_or_wrapped(p, DVec3::new(x, -3.0, -0.1), 1.0);
        // Tangent at x = −1 exactly (the line x = −1 touches the circle at (−1, 0)).
        let x0 = -1.0;
        assert!(
            wrap_segment(
                p,
                DVec3::new(x0 - 1e-3, -3.0, -0.1),
                DVec3::ZERO,
                DVec3::Z,
                DVec3::X,
                1.0,
                1.0
            )
            .is_none()
        );
        assert!(
            wrap_segment(
                p,
                DVec3::new(x0 + 1e-3, -3.0, -0.1),
                DVec3::ZERO,
                DVec3::Z,
                DVec3::X,
                1.0,
                1.0
            )
            .is_some()
        );
        let h = 1e-6;
        let jump = length(x0 + h) - length(x0 - h);
        let slope_left = (length(x0 - h) - length(x0 - 3.0 * h)) / (2.0 * h);
        let slope_right = (length(x0 + 3.0 * h) - length(x0 + h)) / (2.0 * h);
        assert!((jump - 2.0 * h * slope_left).abs() < 1e-9, "{jump}");
        assert!(
            (slope_left - slope_right).abs() < 1e-5,
            "{slope_left} {slope_right}"
        );
    }

    #[test]
    fn the_side_sets_the_sense() {
        let (p, s) = (DVec3::new(0.0, 2.0, 0.0), DVec3::new(0.0, -2.0, 0.0));
        assert_eq!(turn_of_side(p, s, DVec3::Z, -DVec3::X), Some(1.0));
        assert_eq!(turn_of_side(p, s, -DVec3::Z, -DVec3::X), Some(-1.0));
        assert_eq!(turn_of_side(p, s, DVec3::Z, DVec3::Z), None);
        assert_eq!(turn_of_side(p, s, DVec3::Z, DVec3::Y), None);
    }
}
