//! Elastic tendons: the tendon force–strain curve of De Groote et al. (2016)
//! and the quasi-static balance of fibre and tendon that the physiological
//! law ([`crate::PhysiologicalLaw`]) uses for units with long tendons.
//!
//! **Why quasi-static.** A compliant tendon makes the fibre length a state
//! of its own (Millard et al. 2013, J Biomech Eng 135:021005); integrating
//! it beside a stiff tendon at 480 Hz is a stiff problem, and the
//! coordination QP (Eq. 10 of the paper) needs the tendon force affine in
//! the activation. So at every state the fibre takes the length at which the
//! fibre force along the line of action and the tendon force balance, solved
//! at rest (a = 0) and at full activation (a = 1), and the force is linear in
//! between: `F(a) = F(0) + a (F(1) − F(0))`. The linearisation is exact at
//! both ends; in between the true balance (`a` times the active fibre force
//! at a longer fibre) differs by the curvature of the active force–length
//! curve over the tendon's stretch: at a = 0.5, for a soleus-like unit (5 cm
//! fibres, 25 cm tendon) over its working range, by at most 0.051 f_max
//! (`law::tests::an_elastic_tendon_is_affine_in_activation_between_its_balances`).
//!
//! **Fibre velocity.** The fibre takes the share `∂x/∂L = k_T / (k_T + k_F)`
//! of a path-length change (two springs in series at the isometric balance
//! at full activation: `k_T` the tendon's stiffness, `k_F` the fibre's
//! along the line of action), so `v_M = cos α · ∂x/∂L · L̇`; where the pair is
//! not stable (`k_T + k_F ≤ 0`, the fibre on the descending limb) or the
//! share leaves [0, 1] it is 1, the rigid tendon's. The force at full
//! activation is then the balance with the active fibre force scaled by
//! `f_V(v_M)`.
//!
//! Lengths: `x` is the fibre's projection on the line of action
//! (`l_M cos α`), the tendon length `L − x`, its normalised length
//! `l̃_T = (L − x) / l_s`.

use crate::curves::{DeGrooteCurves, PassiveCurve};
use crate::law::MtuParams;

/// De Groote et al. (2016) tendon curve constants c1, c2, c3 (Eq. S1).
const C1: f64 = 0.2;
const C2: f64 = 0.995;
const C3: f64 = 0.25;
/// Convergence of the balance: a step below this, m of fibre projection, or
/// a force imbalance below [`FORCE_TOLERANCE`].
const TOLERANCE_M: f64 = 1e-12;
/// Force imbalance of a converged balance, over f_max.
const FORCE_TOLERANCE: f64 = 1e-12;
/// Most iterations of the balance (bisection steps included).
const MAX_ITERATIONS: usize = 100;

/// An elastic tendon, `f_T(l̃_T) = c1 exp(k_T (l̃_T − c2)) − c3` (De Groote
/// et al. 2016, Eq. S1; c1 = 0.2, c2 = 0.995, c3 = 0.25), 0 where that is
/// negative (a slack tendon does not push): with `k_T = 35` the tendon
/// carries nothing below 0.14 % strain and f_max at 4.7 %.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticTendon {
    /// Stiffness factor k_T (35 in De Groote et al. 2016).
    pub stiffness: f64,
    /// Units whose tendon slack length is below this many optimal fibre
    /// lengths keep a rigid tendon (1: Millard et al. 2013's advice that a
    /// tendon shorter than the fibre changes little and costs time).
    pub rigid_below: f64,
}

impl Default for ElasticTendon {
    /// k_T = 35, rigid below one optimal fibre length.
    fn default() -> Self {
        ElasticTendon { stiffness: 35.0, rigid_below: 1.0 }
    }
}

impl ElasticTendon {
    /// Tendon force over f_max at normalised tendon length `l̃_T`.
    #[inline]
    pub fn force(&self, l: f64) -> f64 {
        self.force_with_slope(l).0
    }

    /// The force over f_max and its derivative with respect to `l̃_T`.
    #[inline]
    pub fn force_with_slope(&self, l: f64) -> (f64, f64) {
        let e = C1 * (self.stiffness * (l - C2)).exp();
        if e <= C3 { (0.0, 0.0) } else { (e - C3, self.stiffness * e) }
    }

    /// The normalised tendon length at which it carries `force` (over f_max, > 0).
    #[inline]
    pub fn length_at(&self, force: f64) -> f64 {
        C2 + ((force + C3) / C1).ln() / self.stiffness
    }

    /// The normalised tendon length below which the tendon carries no force.
    pub fn slack_end(&self) -> f64 {
        C2 + (C3 / C1).ln() / self.stiffness
    }

    /// Whether a unit of parameters `p` keeps a rigid tendon.
    pub fn is_rigid_for(&self, p: &MtuParams) -> bool {
        p.l_slack < self.rigid_below * p.l_opt
    }

    /// Checks the constants.
    pub(crate) fn validate(&self) -> Result<(), String> {
        if !(self.stiffness.is_finite() && self.stiffness > 0.0) {
            return Err(format!("tendon stiffness must be positive and finite, got {}", self.stiffness));
        }
        if !(self.rigid_below.is_finite() && self.rigid_below >= 0.0) {
            return Err(format!("tendon rigid_below must be finite and ≥ 0, got {}", self.rigid_below));
        }
        Ok(())
    }
}

/// The balance of fibre and tendon at one activation, forces over f_max.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Balance {
    /// Tendon force over f_max (the fibre's along the line of action, equal at the balance).
    pub force: f64,
    /// Normalised fibre length.
    pub norm_length: f64,
    /// Cosine of the pennation angle.
    pub cos_pennation: f64,
    /// Active force–length multiplier.
    pub f_l: f64,
    /// Passive multiplier.
    pub f_p: f64,
    /// Share of a path-length change the fibre takes, in [0, 1].
    pub fibre_share: f64,
    /// The fibre's projection on the line of action x, m.
    pub projection: f64,
    /// How the balance's x moves with the drive `a f_V`, m per unit (0 where the pair is not stable).
    pub drive_slope: f64,
}

/// The curves a balance needs.
pub(crate) struct FibreCurves<'a> {
    pub active: &'a DeGrooteCurves,
    pub passive: &'a PassiveCurve,
    pub tendon: &'a ElasticTendon,
}

/// The fibre force along the line of action over f_max at projection `x`
/// with `drive = a f_V`, its slope in x, and the fibre figures.
#[inline]
fn fibre(c: &FibreCurves, p: &MtuParams, x: f64, drive: f64) -> (f64, f64, Balance) {
    let h = p.pennation_height;
    let l_m = (x * x + h * h).sqrt();
    let cos_a = x / l_m;
    let l = l_m / p.l_opt;
    let (f_l, df_l) = c.active.active_force_length_with_slope(l);
    let (f_p, df_p) = c.passive.eval_with_slope(l);
    let along = drive * f_l + f_p;
    // dl̃/dx = cos α / l_opt, d cos α / dx = h² / l_M³.
    let slope = (drive * df_l + df_p) * cos_a * cos_a / p.l_opt + along * h * h / (l_m * l_m * l_m);
    let b = Balance { force: along * cos_a, norm_length: l, cos_pennation: cos_a, f_l, f_p, fibre_share: 1.0, projection: x, drive_slope: 0.0 };
    (along * cos_a, slope, b)
}

/// The balance of a unit of parameters `p` at path length `length` (m)
/// with the active fibre force scaled by `drive = a f_V` (module docs):
/// Newton's method on the projection x, kept inside a bracket (bisection
/// where a step leaves it), from `start` (m) when given. Needs
/// `length > l_s · slack_end`.
pub(crate) fn balance(c: &FibreCurves, p: &MtuParams, length: f64, drive: f64, start: Option<f64>) -> Balance {
    let x_max = length - p.l_slack * c.tendon.slack_end();
    debug_assert!(x_max > 0.0);
    // At x_max the tendon is slack: if the fibre is slack there too, nothing pulls.
    let (fib_hi, _, at_hi) = fibre(c, p, x_max, drive);
    if fib_hi <= 0.0 {
        return Balance { fibre_share: 1.0, ..at_hi };
    }
    let (mut lo, mut hi) = (0.0, x_max);
    // First guess: the tendon stretched by the fibre's force at x_max
    // (`start`, when given, is a better one, e.g. a nearby balance's).
    let inside = |x: &f64| *x > 0.0 && *x < x_max;
    let mut x = start.filter(inside).unwrap_or_else(|| x_max - p.l_slack * (c.tendon.length_at(fib_hi) - c.tendon.slack_end()));
    if !inside(&x) {
        x = 0.5 * x_max;
    }
    let mut result = at_hi;
    let mut slopes = (0.0, 0.0);
    // The last two step lengths: a Newton step that does not at least halve
    // the one before is replaced by bisection (slow progress on the
    // tendon's exponential, or an unstable fibre).
    let (mut step, mut step_before) = (x_max, x_max);
    for _ in 0..MAX_ITERATIONS {
        let (t, dt) = c.tendon.force_with_slope((length - x) / p.l_slack);
        let (fib, dfib, b) = fibre(c, p, x, drive);
        // The fibre's force: at the balance the tendon's, and far better
        // conditioned than a stiff tendon's near it.
        result = b;
        // g(x) = tendon − fibre, decreasing where the pair is stable.
        let g = t - fib;
        let k_t = dt / p.l_slack;
        slopes = (k_t, dfib);
        // Converged: the imbalance is negligible, or the last step was (this
        // evaluation is then past it, so the result is a smooth function of
        // the length to rounding, not of where the iteration stopped).
        if g.abs() < FORCE_TOLERANCE || step.abs() < TOLERANCE_M {
            break;
        }
        if g > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let dg = -k_t - dfib;
        let newton = x - g / dg;
        let take_newton = dg < 0.0 && newton > lo && newton < hi && (2.0 * g).abs() <= (step_before * dg).abs();
        step_before = step;
        if take_newton {
            step = newton - x;
            x = newton;
        } else {
            step = 0.5 * (hi - lo);
            x = lo + step;
        }
    }
    let (k_t, k_f) = slopes;
    let share = k_t / (k_t + k_f);
    result.fibre_share = if k_t + k_f > 0.0 && (0.0..=1.0).contains(&share) { share } else { 1.0 };
    // Implicit differentiation of g(x, drive) = 0: ∂x/∂drive = −f_L cos α / (k_T + k_F).
    result.drive_slope = if k_t + k_f > 0.0 { -result.f_l * result.cos_pennation / (k_t + k_f) } else { 0.0 };
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tendon_curve_has_the_published_shape() {
        let t = ElasticTendon::default();
        // Slack below 0.14 % strain, f_max at 4.7 % (De Groote et al. 2016: k_T = 35).
        assert!((t.slack_end() - 1.001_376).abs() < 1e-5, "{}", t.slack_end());
        assert_eq!(t.force(1.0), 0.0);
        let at_f_max = t.length_at(1.0);
        assert!((t.force(at_f_max) - 1.0).abs() < 1e-12);
        assert!((at_f_max - 1.0474).abs() < 1e-3, "{at_f_max}");
        let h = 1e-7;
        let (_, s) = t.force_with_slope(1.03);
        assert!((s - (t.force(1.03 + h) - t.force(1.03 - h)) / (2.0 * h)).abs() < 1e-5);
    }

    #[test]
    fn the_balance_balances_fibre_and_tendon() {
        let active = DeGrooteCurves::default();
        let passive = PassiveCurve::new(active.k_pe, active.e0, f64::INFINITY);
        let tendon = ElasticTendon::default();
        let c = FibreCurves { active: &active, passive: &passive, tendon: &tendon };
        let alpha: f64 = 0.3;
        // A soleus-like unit: 5 cm fibres, 25 cm tendon.
        let p = MtuParams { f_max: 1000.0, l_opt: 0.05, l_slack: 0.25, pennation_height: 0.05 * alpha.sin() };
        for length in [0.28, 0.29, 0.30, 0.31, 0.32] {
            for drive in [0.0, 0.4, 1.0] {
                let b = balance(&c, &p, length, drive, None);
                let x = b.norm_length * p.l_opt * b.cos_pennation;
                let tendon_force = tendon.force((length - x) / p.l_slack);
                let fibre_force = (drive * active.active_force_length(b.norm_length) + passive.eval(b.norm_length)) * b.cos_pennation;
                assert!((b.force - tendon_force).abs() < 1e-9 && (tendon_force - fibre_force).abs() < 1e-8, "L {length}, drive {drive}: {b:?}");
                assert!((0.0..=1.0).contains(&b.fibre_share));
            }
        }
        // Full activation stretches the tendon: the fibre is shorter than at rest.
        let rest = balance(&c, &p, 0.30, 0.0, None);
        let full = balance(&c, &p, 0.30, 1.0, None);
        // A start near the root finds the same balance.
        let again = balance(&c, &p, 0.30, 1.0, Some(full.projection * 0.99));
        assert!((again.force - full.force).abs() < 1e-9);
        // The drive slope predicts the balance at another drive to first order.
        let (drive, exact) = (0.9, balance(&c, &p, 0.30, 0.9, None));
        let predicted = full.projection + (drive - 1.0) * full.drive_slope;
        assert!(full.drive_slope < 0.0 && (predicted - exact.projection).abs() < 0.1 * (full.projection - exact.projection).abs(), "{predicted} {exact:?}");
        assert!(full.force > rest.force && full.norm_length < rest.norm_length, "{rest:?} {full:?}");
    }
}
