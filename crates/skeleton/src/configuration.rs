//! Operations on configurations: integration on the manifold, position
//! differences, random states.
//!
//! Ball and free joints store unit quaternions `(x, y, z, w)`; their velocity
//! coordinates are body-frame angular velocities, so integration uses the
//! exponential map: `R ← R exp([ω] dt)`. The root moves along the screw of
//! its body-frame twist `(v, ω)` held constant over `dt` (the SE(3)
//! exponential): `p ← p + R V(ω dt) v dt`, `V(θ) = I + (1 − cos|θ|)/|θ|² [θ]×
//! + (|θ| − sin|θ|)/|θ|³ [θ]×²`.

use crate::model::{JointKind, Model, quat_exp, quat_log};
use glam::{DQuat, DVec3};

#[inline]
fn read_quat(q: &[f64]) -> DQuat {
    DQuat::from_xyzw(q[0], q[1], q[2], q[3])
}

#[inline]
fn write_quat(q: &mut [f64], r: DQuat) {
    q[0] = r.x;
    q[1] = r.y;
    q[2] = r.z;
    q[3] = r.w;
}

/// `out = q ⊕ v·dt`: moves configuration `q` along velocity `v` for `dt` seconds.
/// `out` may not alias `q`; use [`integrate_in_place`] for that.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], dt: f64, out: &mut [f64]) {
    out.copy_from_slice(q);
    integrate_in_place(model, out, v, dt);
}

/// `q ← q ⊕ v·dt` (quaternions are re-normalised).
pub fn integrate_in_place(model: &Model, q: &mut [f64], v: &[f64], dt: f64) {
    for b in &model.bodies {
        let (iq, iv) = (b.idx_q, b.idx_v);
        match b.joint {
            JointKind::Free => {
                let r = read_quat(&q[iq + 3..]);
                let w = DVec3::new(v[iv + 3], v[iv + 4], v[iv + 5]) * dt;
                let lin = r * screw_translation(w, DVec3::new(v[iv], v[iv + 1], v[iv + 2]) * dt);
                q[iq] += lin.x;
                q[iq + 1] += lin.y;
                q[iq + 2] += lin.z;
                write_quat(&mut q[iq + 3..], (r * quat_exp(w)).normalize());
            }
            JointKind::Ball => {
                let r = read_quat(&q[iq..]);
                let w = DVec3::new(v[iv], v[iv + 1], v[iv + 2]) * dt;
                write_quat(&mut q[iq..], (r * quat_exp(w)).normalize());
            }
            JointKind::Revolute { .. } => q[iq] += v[iv] * dt,
            JointKind::Fixed => {}
        }
    }
}

/// `V(θ) d`: the displacement, in the starting body frame, after moving with
/// constant body twist whose rotation is `theta` and translation `d` (SE(3) exponential).
fn screw_translation(theta: DVec3, d: DVec3) -> DVec3 {
    let a2 = theta.length_squared();
    let (c1, c2) = if a2 < 1e-10 {
        (0.5 - a2 / 24.0, 1.0 / 6.0 - a2 / 120.0)
    } else {
        let a = a2.sqrt();
        ((1.0 - a.cos()) / a2, (a - a.sin()) / (a2 * a))
    };
    let td = theta.cross(d);
    d + td * c1 + theta.cross(td) * c2
}

/// Inverse of [`screw_translation`]: `V(θ)⁻¹ p`.
fn screw_translation_inverse(theta: DVec3, p: DVec3) -> DVec3 {
    let a2 = theta.length_squared();
    let c = if a2 < 1e-10 {
        1.0 / 12.0 + a2 / 720.0
    } else {
        let a = a2.sqrt();
        (1.0 - a * a.sin() / (2.0 * (1.0 - a.cos()))) / a2
    };
    let tp = theta.cross(p);
    p - tp * 0.5 + theta.cross(tp) * c
}

/// `out = q1 ⊖ q0`: the constant velocity that moves `q0` to `q1` in one
/// second (rotation vectors in the body frame of `q0` for ball and free
/// joints; for the root the body-frame twist, the SE(3) logarithm), so that
/// `integrate(q0, q1 ⊖ q0, 1) = q1`.
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) {
    for b in &model.bodies {
        let (iq, iv) = (b.idx_q, b.idx_v);
        match b.joint {
            JointKind::Free => {
                let r0 = read_quat(&q0[iq + 3..]);
                let r1 = read_quat(&q1[iq + 3..]);
                let w = quat_log(r0.inverse() * r1);
                let d = screw_translation_inverse(
                    w,
                    r0.inverse()
                        * DVec3::new(
                            q1[iq] - q0[iq],
                            q1[iq + 1] - q0[iq + 1],
                            q1[iq + 2] - q0[iq + 2],
                        ),
                );
                out[iv..iv + 3].copy_from_slice(&d.to_array());
                out[iv + 3..iv + 6].copy_from_slice(&w.to_array());
            }
            JointKind::Ball => {
                let w = quat_log(read_quat(&q0[iq..]).inverse() * read_quat(&q1[iq..]));
                out[iv..iv + 3].copy_from_slice(&w.to_array());
            }
            JointKind::Revolute { .. } => out[iv] = q1[iq] - q0[iq],
            JointKind::Fixed => {}
        }
    }
}

/// The rotation vector (rad) of a ball joint's rotation: the coordinates its
/// position limits bound.
pub fn ball_rotation_vector(q: &[f64]) -> DVec3 {
    quat_log(read_quat(q))
}

/// A small deterministic random number generator (SplitMix64), used for
/// reproducible random states in tests and benchmarks.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// Creates the generator from a seed.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// A random configuration: every joint rotated by up to `max_angle` rad about a
/// random axis (revolute: a uniform angle in ±`max_angle`), the root displaced
/// by up to 0.5 m from its neutral position.
pub fn random_configuration(model: &Model, rng: &mut SplitMix64, max_angle: f64) -> Vec<f64> {
    let mut q = model.neutral();
    for b in &model.bodies {
        let iq = b.idx_q;
        let mut rot = || {
            let axis = DVec3::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            )
            .normalize_or(DVec3::X);
            quat_exp(axis * rng.uniform(-max_angle, max_angle))
        };
        match b.joint {
            JointKind::Free => {
                let r = read_quat(&q[iq + 3..]) * rot();
                write_quat(&mut q[iq + 3..], r);
                for k in 0..3 {
                    q[iq + k] += rng.uniform(-0.5, 0.5);
                }
            }
            JointKind::Ball => write_quat(&mut q[iq..], rot()),
            JointKind::Revolute { .. } => q[iq] = rng.uniform(-max_angle, max_angle),
            JointKind::Fixed => {}
        }
    }
    q
}

/// A random vector of `n` entries uniform in ±`scale`.
pub fn random_vector(rng: &mut SplitMix64, n: usize, scale: f64) -> Vec<f64> {
    (0..n).map(|_| rng.uniform(-scale, scale)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn difference_inverts_integrate() {
        let model = crate::builtin::humanoid();
        let mut rng = SplitMix64::new(1);
        for _ in 0..20 {
            let q0 = random_configuration(&model, &mut rng, 1.2);
            let v = random_vector(&mut rng, model.nv, 2.0);
            let mut q1 = vec![0.0; model.nq];
            integrate(&model, &q0, &v, 0.7, &mut q1);
            let mut d = vec![0.0; model.nv];
            difference(&model, &q0, &q1, &mut d);
            for k in 0..model.nv {
                assert!(
                    (d[k] - 0.7 * v[k]).abs() < 1e-10,
                    "DoF {k}: {} vs {}",
                    d[k],
                    0.7 * v[k]
                );
            }
        }
    }
}
