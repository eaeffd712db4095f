//! Spatial (6-D) algebra in Featherstone's notation.
//!
//! Spatial vectors are stored as an angular and a linear 3-vector, in the
//! order `[angular; linear]` (Featherstone 2008, "Rigid Body Dynamics
//! Algorithms"). Motion vectors are `(ω, v)` with `v` the velocity of the
//! point at the frame origin; force vectors are `(n, f)` with `n` the moment
//! about the frame origin.

use glam::{DMat3, DVec3};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// Skew-symmetric matrix `[v]×` with `[v]× w = v × w`.
#[inline]
pub fn skew(v: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, v.z, -v.y),
        DVec3::new(-v.z, 0.0, v.x),
        DVec3::new(v.y, -v.x, 0.0),
    )
}

/// Outer product `a bᵀ`.
#[inline]
pub fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// A spatial motion vector: angular velocity `w` (rad/s) and linear velocity
/// `v` (m/s) of the point at the frame origin (or their time derivatives).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part.
    pub w: DVec3,
    /// Linear part, of the point at the frame origin.
    pub v: DVec3,
}

/// A spatial force vector: moment `n` (N·m) about the frame origin and force `f` (N).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Moment about the frame origin.
    pub n: DVec3,
    /// Force.
    pub f: DVec3,
}

impl Motion {
    /// The zero motion.
    pub const ZERO: Motion = Motion {
        w: DVec3::ZERO,
        v: DVec3::ZERO,
    };

    /// Builds a motion from its angular and linear parts.
    #[inline]
    pub fn new(w: DVec3, v: DVec3) -> Self {
        Motion { w, v }
    }

    /// Spatial cross product for motions, `self ×ₘ m`.
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: self.w.cross(m.w),
            v: self.w.cross(m.v) + self.v.cross(m.w),
        }
    }

    /// Spatial cross product for forces, `self ×* f`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: self.w.cross(f.n) + self.v.cross(f.f),
            f: self.w.cross(f.f),
        }
    }

    /// Power (scalar product) of this motion with a force, in W.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.w.dot(f.n) + self.v.dot(f.f)
    }

    /// True when all six components are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.w.is_finite() && self.v.is_finite()
    }
}

impl Force {
    /// The zero force.
    pub const ZERO: Force = Force {
        n: DVec3::ZERO,
        f: DVec3::ZERO,
    };

    /// Builds a force from its moment and linear parts.
    #[inline]
    pub fn new(n: DVec3, f: DVec3) -> Self {
        Force { n, f }
    }

    /// The spatial force of a pure force `f` acting at point `p` (both in this frame).
    #[inline]
    pub fn at_point(p: DVec3, f: DVec3) -> Self {
        Force { n: p.cross(f), f }
    }
}

macro_rules! spatial_ops {
    ($t:ident, $a:ident, $b:ident) => {
        impl Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                $t {
                    $a: self.$a + o.$a,
                    $b: self.$b + o.$b,
                }
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                $t {
                    $a: self.$a - o.$a,
                    $b: self.$b - o.$b,
                }
            }
        }
        impl AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.$a += o.$a;
                self.$b += o.$b;
            }
        }
        impl SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: $t) {
                self.$a -= o.$a;
                self.$b -= o.$b;
            }
        }
        impl Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                $t {
                    $a: -self.$a,
                    $b: -self.$b,
                }
            }
        }
        impl Mul<f64> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, s: f64) -> $t {
                $t {
                    $a: self.$a * s,
                    $b: self.$b * s,
                }
            }
        }
    };
}
spatial_ops!(Motion, w, v);
spatial_ops!(Force, n, f);

/// A rigid transform: the pose of a child frame in a parent frame.
///
/// `rot` has the child's axes as columns, expressed in the parent frame, and
/// `pos` is the child's origin in parent coordinates. A point `p_c` in child
/// coordinates is `rot * p_c + pos` in parent coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Orientation of the child frame in the parent frame.
    pub rot: DMat3,
    /// Position of the child origin in the parent frame, m.
    pub pos: DVec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform = Transform {
        rot: DMat3::IDENTITY,
        pos: DVec3::ZERO,
    };

    /// Builds a transform from an orientation and a position.
    #[inline]
    pub fn new(rot: DMat3, pos: DVec3) -> Self {
        Transform { rot, pos }
    }

    /// Composition `self ∘ child`: the pose of a grandchild frame given the
    /// child's pose in this frame (`self`) and the grandchild's pose in the child.
    #[inline]
    pub fn compose(&self, child: &Transform) -> Transform {
        Transform {
            rot: self.rot * child.rot,
            pos: self.pos + self.rot * child.pos,
        }
    }

    /// The inverse transform (parent pose in the child frame).
    #[inline]
    pub fn inverse(&self) -> Transform {
        let rt = self.rot.transpose();
        Transform {
            rot: rt,
            pos: -(rt * self.pos),
        }
    }

    /// Maps a point from child to parent coordinates.
    #[inline]
    pub fn point_to_parent(&self, p: DVec3) -> DVec3 {
        self.rot * p + self.pos
    }

    /// Maps a point from parent to child coordinates.
    #[inline]
    pub fn point_to_child(&self, p: DVec3) -> DVec3 {
        self.rot.transpose() * (p - self.pos)
    }

    /// Expresses a parent-frame motion in the child frame (`X m`).
    #[inline]
    pub fn motion_to_child(&self, m: &Motion) -> Motion {
        let rt = self.rot.transpose();
        Motion {
            w: rt * m.w,
            v: rt * (m.v - self.pos.cross(m.w)),
        }
    }

    /// Expresses a child-frame motion in the parent frame (`X⁻¹ m`).
    #[inline]
    pub fn motion_to_parent(&self, m: &Motion) -> Motion {
        let w = self.rot * m.w;
        Motion {
            w,
            v: self.rot * m.v + self.pos.cross(w),
        }
    }

    /// Expresses a child-frame force in the parent frame (`Xᵀ f`).
    #[inline]
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let ff = self.rot * f.f;
        Force {
            n: self.rot * f.n + self.pos.cross(ff),
            f: ff,
        }
    }

    /// Expresses a parent-frame force in the child frame (`X* f`).
    #[inline]
    pub fn force_to_child(&self, f: &Force) -> Force {
        let rt = self.rot.transpose();
        Force {
            n: rt * (f.n - self.pos.cross(f.f)),
            f: rt * f.f,
        }
    }
}

/// The spatial inertia of a rigid body: mass (kg), centre of mass `com` (m)
/// and rotational inertia about the centre of mass `inertia_com` (kg·m²), all
/// in the frame the inertia is expressed in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidInertia {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass, m.
    pub com: DVec3,
    /// Rotational inertia about the centre of mass, kg·m².
    pub inertia_com: DMat3,
}

impl RigidInertia {
    /// Momentum `I m` of the body moving with spatial velocity `m`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        let p = (m.v + m.w.cross(self.com)) * self.mass;
        Force {
            n: self.inertia_com * m.w + self.com.cross(p),
            f: p,
        }
    }

    /// The same inertia as a general symmetric 6×6 block matrix.
    pub fn to_matrix(&self) -> SpatialMatrix {
        let cx = skew(self.com);
        SpatialMatrix {
            a: self.inertia_com - cx * cx * self.mass,
            b: cx * self.mass,
            c: DMat3::from_diagonal(DVec3::splat(self.mass)),
        }
    }

    /// Kinetic energy `½ mᵀ I m`, J.
    #[inline]
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.mul_motion(m))
    }
}

/// A rigid-body (or composite rigid-body) inertia about the frame origin:
/// mass (kg), first moment `h = m c` (kg·m) and rotational inertia about the
/// origin (kg·m²). Sums of rigid bodies keep this form, and it re-expresses in
/// another frame more cheaply than a general [`SpatialMatrix`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OriginInertia {
    /// Mass, kg.
    pub mass: f64,
    /// First moment of mass `m c`, kg·m.
    pub h: DVec3,
    /// Rotational inertia about the frame origin, kg·m².
    pub i_o: DMat3,
}

impl OriginInertia {
    /// From mass, centre of mass and inertia about the centre of mass.
    pub fn from_rigid(r: &RigidInertia) -> Self {
        let cx = skew(r.com);
        OriginInertia {
            mass: r.mass,
            h: r.com * r.mass,
            i_o: r.inertia_com - cx * cx * r.mass,
        }
    }

    /// Momentum `I m` of a motion.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            n: self.i_o * m.w + self.h.cross(m.v),
            f: m.v * self.mass - self.h.cross(m.w),
        }
    }

    /// Re-expresses a child-frame inertia in the parent frame (`x`: the child's pose in the parent).
    #[inline]
    pub fn to_parent(&self, x: &Transform) -> OriginInertia {
        let (r, p) = (x.rot, x.pos);
        let rh = r * self.h;
        let diag = self.mass * p.length_squared() + 2.0 * p.dot(rh);
        let i_o = r * self.i_o * r.transpose() + DMat3::from_diagonal(DVec3::splat(diag))
            - outer(p, p) * self.mass
            - outer(rh, p)
            - outer(p, rh);
        OriginInertia {
            mass: self.mass,
            h: rh + p * self.mass,
            i_o,
        }
    }
}

impl AddAssign for OriginInertia {
    #[inline]
    fn add_assign(&mut self, o: OriginInertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}

/// A symmetric 6×6 spatial matrix (rigid, composite or articulated inertia)
/// in block form `[[a, b], [bᵀ, c]]`, mapping motions to forces:
/// `n = a ω + b v`, `f = bᵀ ω + c v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialMatrix {
    /// Angular–angular block (symmetric).
    pub a: DMat3,
    /// Angular–linear coupling block.
    pub b: DMat3,
    /// Linear–linear block (symmetric).
    pub c: DMat3,
}

impl Default for SpatialMatrix {
    fn default() -> Self {
        SpatialMatrix::ZERO
    }
}

impl SpatialMatrix {
    /// The zero matrix.
    pub const ZERO: SpatialMatrix = SpatialMatrix {
        a: DMat3::ZERO,
        b: DMat3::ZERO,
        c: DMat3::ZERO,
    };

    /// Matrix–motion product.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            n: self.a * m.w + self.b * m.v,
            f: self.b.transpose() * m.w + self.c * m.v,
        }
    }

    /// Re-expresses a child-frame inertia in the parent frame, `Xᵀ I X`,
    /// where `x` is the child's pose in the parent.
    #[inline]
    pub fn to_parent(&self, x: &Transform) -> SpatialMatrix {
        let r = x.rot;
        let rt = r.transpose();
        let a = r * self.a * rt;
        let b = r * self.b * rt;
        let c = r * self.c * rt;
        let px = skew(x.pos);
        let pxc = px * c;
        let bpx = b * px;
        SpatialMatrix {
            a: a - bpx - bpx.transpose() - pxc * px,
            b: b + pxc,
            c,
        }
    }
}

impl Add for SpatialMatrix {
    type Output = SpatialMatrix;
    #[inline]
    fn add(self, o: SpatialMatrix) -> SpatialMatrix {
        SpatialMatrix {
            a: self.a + o.a,
            b: self.b + o.b,
            c: self.c + o.c,
        }
    }
}

impl AddAssign for SpatialMatrix {
    #[inline]
    fn add_assign(&mut self, o: SpatialMatrix) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}

impl SubAssign for SpatialMatrix {
    #[inline]
    fn sub_assign(&mut self, o: SpatialMatrix) {
        self.a -= o.a;
        self.b -= o.b;
        self.c -= o.c;
    }
}

/// Rotation matrix of the rotation vector `theta` (axis × angle, rad): the
/// exponential map of so(3), by Rodrigues' formula.
pub fn exp_so3(theta: DVec3) -> DMat3 {
    let angle2 = theta.length_squared();
    let k = skew(theta);
    let (s, c) = if angle2 < 1e-12 {
        (1.0 - angle2 / 6.0, 0.5 - angle2 / 24.0)
    } else {
        let angle = angle2.sqrt();
        (angle.sin() / angle, (1.0 - angle.cos()) / angle2)
    };
    DMat3::IDENTITY + k * s + k * k * c
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-12 * (1.0 + a.length())
    }

    #[test]
    fn transform_duality() {
        let x = Transform::new(
            exp_so3(DVec3::new(0.3, -0.2, 0.9)),
            DVec3::new(0.1, 0.5, -0.3),
        );
        let m = Motion::new(DVec3::new(1.0, 2.0, -0.5), DVec3::new(-0.3, 0.2, 0.7));
        let f = Force::new(DVec3::new(0.4, -1.0, 2.0), DVec3::new(3.0, 0.1, -0.2));
        // Power is frame independent: (X m)·(X* f) = m·f.
        let p0 = m.dot(&f);
        let p1 = x.motion_to_child(&m).dot(&x.force_to_child(&f));
        assert!((p0 - p1).abs() < 1e-12);
        let back = x.motion_to_parent(&x.motion_to_child(&m));
        assert!(close(back.w, m.w) && close(back.v, m.v));
        let fb = x.force_to_parent(&x.force_to_child(&f));
        assert!(close(fb.n, f.n) && close(fb.f, f.f));
    }

    #[test]
    fn inertia_to_parent_matches_transforms() {
        let x = Transform::new(
            exp_so3(DVec3::new(-0.7, 0.2, 0.4)),
            DVec3::new(0.3, -0.1, 0.25),
        );
        let body = RigidInertia {
            mass: 2.5,
            com: DVec3::new(0.05, -0.2, 0.01),
            inertia_com: DMat3::from_diagonal(DVec3::new(0.03, 0.01, 0.02)),
        };
        let ip = body.to_matrix().to_parent(&x);
        let m = Motion::new(DVec3::new(0.2, -1.0, 0.5), DVec3::new(1.0, 0.3, -0.4));
        // Xᵀ I X m computed two ways.
        let direct = x.force_to_parent(&body.mul_motion(&x.motion_to_child(&m)));
        let via = ip.mul_motion(&m);
        assert!(close(direct.n, via.n) && close(direct.f, via.f));
        let oi = OriginInertia::from_rigid(&body)
            .to_parent(&x)
            .mul_motion(&m);
        assert!(close(oi.n, via.n) && close(oi.f, via.f));
        let dm = body.to_matrix().mul_motion(&m);
        let dr = body.mul_motion(&m);
        assert!(close(dm.n, dr.n) && close(dm.f, dr.f));
    }

    #[test]
    fn exp_so3_is_rotation() {
        let r = exp_so3(DVec3::new(0.5, 1.2, -0.3));
        let e = (r * r.transpose() - DMat3::IDENTITY).to_cols_array();
        assert!(e.iter().all(|v| v.abs() < 1e-14));
        assert!((r.determinant() - 1.0).abs() < 1e-14);
        // Rotates its own axis onto itself.
        let axis = DVec3::new(0.5, 1.2, -0.3);
        assert!(close(r * axis, axis));
    }
}
