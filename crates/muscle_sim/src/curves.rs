//! Dimensionless Hill-type muscle curves.
//!
//! All curves take the **normalised fibre length** `l̃ = l_M / l_opt` (fibre
//! length over optimal fibre length) or the **normalised fibre velocity**
//! `ṽ = v_M / (v_max · l_opt)` (positive = lengthening) and return a force as
//! a fraction of the maximal isometric force.
//!
//! Two families:
//! - [`GaitNetCurves`]: the curves of the Generative GaitNet code (Park et al.
//!   2022; see the crate docs), a Gaussian active force–length curve and an
//!   exponential passive curve, no force–velocity relation.
//! - [`DeGrooteCurves`]: the smooth curves of De Groote, Kinney, Rao & Fregly
//!   (2016), "Evaluation of direct collocation optimal control problem
//!   formulations for solving the muscle redundancy problem", Ann. Biomed.
//!   Eng. 44(10):2922–2936, supplementary material (Eqs. S2–S4), with the two
//!   normalising corrections used by OpenSim's `DeGrooteFregly2016Muscle`
//!   (b11 chosen so that `f_L(1) = 1`; d1 and d4 re-solved so that the
//!   force–velocity curve passes exactly through (−1, 0) and (0, 1)).

use crate::lanes;

/// The GaitNet force–length curves (no force–velocity relation).
///
/// - active: `f_L(x) = exp(−(x − 1)² / γ)`;
/// - passive: `f_P(x) = (exp(k_pe (x − 1) / e_mo) − 1) / (exp(k_pe) − 1)` for
///   `x ≥ 1`, else 0, so `f_P(1 + e_mo) = 1`; beyond `x_cap =
///   passive_cap_beyond` it stays at `f_P(x_cap)`, which bounds the force a
///   stretched fibre produces at extreme poses. GaitNet has no cap
///   (`passive_cap_beyond = ∞`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitNetCurves {
    /// Width γ of the active Gaussian (0.45 in GaitNet, 0.5 in MASS).
    pub gamma: f64,
    /// Passive shape factor k_pe (5.5 in GaitNet, 4.0 in MASS).
    pub k_pe: f64,
    /// Passive strain e_mo at which the passive force equals f_max (0.3 in GaitNet, 0.6 in MASS).
    pub e_mo: f64,
    /// Normalised fibre length beyond which the passive force stays constant (∞ in GaitNet and MASS).
    pub passive_cap_beyond: f64,
}

impl Default for GaitNetCurves {
    /// The Generative GaitNet constants: γ = 0.45, k_pe = 5.5, e_mo = 0.3, no cap.
    fn default() -> Self {
        GaitNetCurves {
            gamma: 0.45,
            k_pe: 5.5,
            e_mo: 0.3,
            passive_cap_beyond: f64::INFINITY,
        }
    }
}

impl GaitNetCurves {
    /// Active force–length multiplier at normalised fibre length `x`.
    #[inline]
    pub fn active_force_length(&self, x: f64) -> f64 {
        let d = x - 1.0;
        (-d * d / self.gamma).exp()
    }

    /// Passive force multiplier at normalised fibre length `x` (0 below 1).
    #[inline]
    pub fn passive_force_length(&self, x: f64) -> f64 {
        PassiveCurve::new(self.k_pe, self.e_mo, self.passive_cap_beyond).eval(x)
    }

    /// Checks that the constants are positive and finite and the cap starts beyond 1.
    pub(crate) fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("gamma", self.gamma),
            ("k_pe", self.k_pe),
            ("e_mo", self.e_mo),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "GaitNet curve constant {name} must be positive and finite, got {v}"
                ));
            }
        }
        if self.passive_cap_beyond.is_nan() || self.passive_cap_beyond <= 1.0 {
            return Err(format!(
                "GaitNet curve constant passive_cap_beyond must exceed 1 (or be ∞), got {}",
                self.passive_cap_beyond
            ));
        }
        Ok(())
    }
}

/// The exponential passive curve `(exp(k (x − 1) / e) − 1) / (exp(k) − 1)`
/// (0 below 1), constant beyond `cap_beyond`, with its constant factors precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PassiveCurve {
    /// k / e: the exponential rate.
    rate: f64,
    /// 1 / (exp(k) − 1).
    scale: f64,
    /// Start of the constant part (∞: none).
    cap_beyond: f64,
}

impl PassiveCurve {
    /// The curve of shape factor `k` and strain `e` at f_max, constant beyond `cap_beyond`.
    pub(crate) fn new(k: f64, e: f64, cap_beyond: f64) -> PassiveCurve {
        PassiveCurve {
            rate: k / e,
            scale: 1.0 / (k.exp() - 1.0),
            cap_beyond,
        }
    }

    /// The multiplier at normalised fibre length `x`.
    #[inline]
    pub(crate) fn eval(&self, x: f64) -> f64 {
        self.eval_with_slope(x).0
    }

    /// The multiplier and its derivative with respect to `x` (0 below 1 and beyond the cap).
    #[inline]
    pub(crate) fn eval_with_slope(&self, x: f64) -> (f64, f64) {
        let (f, df) = self.eval_with_slope_lanes([x]);
        (f[0], df[0])
    }

    /// [`PassiveCurve::eval_with_slope`] in every lane.
    #[inline(always)]
    pub(crate) fn eval_with_slope_lanes<const N: usize>(
        &self,
        x: [f64; N],
    ) -> ([f64; N], [f64; N]) {
        let e = lanes::exp(x.map(|x| self.rate * (x.min(self.cap_beyond) - 1.0)));
        let mut value = [0.0; N];
        let mut slope = [0.0; N];
        for i in 0..N {
            let below = x[i] < 1.0;
            value[i] = if below {
                0.0
            } else {
                (e[i] - 1.0) * self.scale
            };
            slope[i] = if below || x[i] >= self.cap_beyond {
                0.0
            } else {
                self.rate * e[i] * self.scale
            };
        }
        (value, slope)
    }
}

/// Parameters of one Gaussian-like term `b1 exp(−½ (x − b2)² / (b3 + b4 x)²)`.
struct Gauss {
    b1: f64,
    b2: f64,
    b3: f64,
    b4: f64,
}

impl Gauss {
    /// The exponent `−½ r²`, `r = (x − b2) / (b3 + b4 x)`, with the factor
    /// of the derivative, `d/dx (−½ r²) = −r (den − num b4) / den²`.
    #[inline(always)]
    fn exponent_and_factor(&self, x: f64) -> (f64, f64) {
        let num = x - self.b2;
        let den = self.b3 + self.b4 * x;
        let inv_den = 1.0 / den;
        let r = num * inv_den;
        (-0.5 * r * r, -r * (den - num * self.b4) * inv_den * inv_den)
    }
}

/// De Groote et al. (2016) active force–length terms (supplement, Eq. S2);
/// b11 normalised so that the sum is exactly 1 at `l̃ = 1` (as in OpenSim).
const DE_GROOTE_FL: [Gauss; 3] = [
    Gauss {
        b1: 0.815_067_113_424_354_2,
        b2: 1.055_033_428_970_575,
        b3: 0.162_384_573_599_574,
        b4: 0.063_303_448_465_465,
    },
    Gauss {
        b1: 0.433_004_984_392_647,
        b2: 0.716_775_413_397_760,
        b3: -0.029_947_116_970_696,
        b4: 0.200_356_847_296_188,
    },
    Gauss {
        b1: 0.1,
        b2: 1.0,
        b3: 0.353_553_390_593_274,
        b4: 0.0,
    },
];

/// De Groote et al. (2016) force–velocity constants (Eq. S4): d2, d3 as
/// published; d1, d4 re-solved (OpenSim) so that `f_V(−1) = 0`, `f_V(0) = 1`.
const DE_GROOTE_FV: [f64; 4] = [
    -0.321_134_612_798_980_8,
    -8.149,
    -0.374,
    0.882_532_773_324_991_2,
];

/// The De Groote et al. (2016) curves.
///
/// - active force–length: a sum of three Gaussian-like terms, `f_L(1) = 1`;
/// - passive: `f_P(l̃) = (exp(k_pe (l̃ − 1) / e0) − 1) / (exp(k_pe) − 1)` for
///   `l̃ ≥ 1`, so `f_P(1 + e0) = 1`. The published expression is negative below
///   `l̃ = 1` (a pushing fibre); here it is 0 there; beyond
///   `passive_cap_beyond` it stays at its value there (∞ in De Groote et al.: no cap);
/// - force–velocity: `f_V(ṽ) = d1 ln(d2 ṽ + d3 + √((d2 ṽ + d3)² + 1)) + d4`,
///   0 at `ṽ = −1` (maximal shortening speed), 1 at `ṽ = 0`, about 1.79 at `ṽ = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeGrooteCurves {
    /// Passive shape factor k_pe (4.0 in De Groote et al. 2016).
    pub k_pe: f64,
    /// Passive fibre strain e0 at which the passive force equals f_max (0.6).
    pub e0: f64,
    /// Normalised fibre length beyond which the passive force stays constant (∞: no cap).
    pub passive_cap_beyond: f64,
}

impl Default for DeGrooteCurves {
    /// k_pe = 4, e0 = 0.6 (De Groote et al. 2016, Eq. S3), no cap.
    fn default() -> Self {
        DeGrooteCurves {
            k_pe: 4.0,
            e0: 0.6,
            passive_cap_beyond: f64::INFINITY,
        }
    }
}

impl DeGrooteCurves {
    /// Active force–length multiplier at normalised fibre length `l̃`.
    #[inline]
    pub fn active_force_length(&self, l: f64) -> f64 {
        self.active_force_length_with_slope(l).0
    }

    /// The active force–length multiplier and its derivative with respect to `l̃`.
    #[inline]
    pub fn active_force_length_with_slope(&self, l: f64) -> (f64, f64) {
        let (f, df) = self.active_force_length_with_slope_lanes([l]);
        (f[0], df[0])
    }

    /// [`DeGrooteCurves::active_force_length_with_slope`] in every lane.
    #[inline(always)]
    pub(crate) fn active_force_length_with_slope_lanes<const N: usize>(
        &self,
        l: [f64; N],
    ) -> ([f64; N], [f64; N]) {
        let mut value = [0.0; N];
        let mut slope = [0.0; N];
        for g in &DE_GROOTE_FL {
            let terms = l.map(|l| g.exponent_and_factor(l));
            let e = lanes::exp(terms.map(|(exponent, _)| exponent));
            for i in 0..N {
                let v = g.b1 * e[i];
                value[i] += v;
                slope[i] += v * terms[i].1;
            }
        }
        (value, slope)
    }

    /// Passive force multiplier at normalised fibre length `l̃` (0 below 1).
    #[inline]
    pub fn passive_force_length(&self, l: f64) -> f64 {
        PassiveCurve::new(self.k_pe, self.e0, self.passive_cap_beyond).eval(l)
    }

    /// Force–velocity multiplier at normalised fibre velocity `ṽ` (lengthening positive).
    #[inline]
    pub fn force_velocity(&self, v: f64) -> f64 {
        self.force_velocity_with_slope(v).0
    }

    /// [`DeGrooteCurves::force_velocity`] and its derivative `df_V/dṽ`.
    #[inline]
    pub fn force_velocity_with_slope(&self, v: f64) -> (f64, f64) {
        let [d1, d2, d3, d4] = DE_GROOTE_FV;
        // asinh(s) = sign(s) ln(|s| + √(s² + 1)), without cancellation.
        let s = d2 * v + d3;
        let root = (s * s + 1.0).sqrt();
        let asinh = (s.abs() + root).ln().copysign(s);
        (d1 * asinh + d4, d1 * d2 / root)
    }

    /// Checks that the constants are positive and finite and the cap starts beyond 1.
    pub(crate) fn validate(&self) -> Result<(), String> {
        for (name, v) in [("k_pe", self.k_pe), ("e0", self.e0)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "De Groote curve constant {name} must be positive and finite, got {v}"
                ));
            }
        }
        if self.passive_cap_beyond.is_nan() || self.passive_cap_beyond <= 1.0 {
            return Err(format!(
                "De Groote curve constant passive_cap_beyond must exceed 1 (or be ∞), got {}",
                self.passive_cap_beyond
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaitnet_anchor_points() {
        let c = GaitNetCurves::default();
        assert!((c.active_force_length(1.0) - 1.0).abs() < 1e-15);
        // One "standard width" away the Gaussian falls to 1/e.
        let w = c.gamma.sqrt();
        assert!((c.active_force_length(1.0 + w) - (-1.0f64).exp()).abs() < 1e-15);
        assert!((c.active_force_length(1.0 - w) - (-1.0f64).exp()).abs() < 1e-15);
        assert_eq!(c.passive_force_length(0.9), 0.0);
        assert_eq!(c.passive_force_length(1.0), 0.0);
        assert!((c.passive_force_length(1.3) - 1.0).abs() < 1e-14);
        // MASS constants reach f_max at 1.6.
        let m = GaitNetCurves {
            gamma: 0.5,
            k_pe: 4.0,
            e_mo: 0.6,
            ..GaitNetCurves::default()
        };
        assert!((m.passive_force_length(1.6) - 1.0).abs() < 1e-14);
        // Capped beyond 1.5: continuous, constant after.
        let capped = GaitNetCurves {
            passive_cap_beyond: 1.5,
            ..m
        };
        let at = m.passive_force_length(1.5);
        assert!((at - 0.5043).abs() < 1e-3, "{at}");
        assert_eq!(capped.passive_force_length(1.5), at);
        assert_eq!(capped.passive_force_length(2.5), at);
        assert_eq!(
            capped.passive_force_length(1.2),
            m.passive_force_length(1.2)
        );
        assert!(
            GaitNetCurves {
                passive_cap_beyond: 1.0,
                ..m
            }
            .validate()
            .is_err()
        );
    }

    #[test]
    fn de_groote_anchor_points() {
        let c = DeGrooteCurves::default();
        assert!(
            (c.active_force_length(1.0) - 1.0).abs() < 1e-12,
            "f_L(1) = {}",
            c.active_force_length(1.0)
        );
        // The curve peaks near 1 and is small at 0.5 and 1.5 (published shape).
        assert!(c.active_force_length(0.5) < 0.3 && c.active_force_length(1.5) < 0.3);
        assert!(
            (c.force_velocity(0.0) - 1.0).abs() < 1e-12,
            "f_V(0) = {}",
            c.force_velocity(0.0)
        );
        assert!(
            c.force_velocity(-1.0).abs() < 1e-12,
            "f_V(-1) = {}",
            c.force_velocity(-1.0)
        );
        let ecc = c.force_velocity(1.0);
        assert!((ecc - 1.794).abs() < 5e-3, "eccentric plateau {ecc}");
        assert_eq!(c.passive_force_length(0.95), 0.0);
        assert!((c.passive_force_length(1.6) - 1.0).abs() < 1e-14);
        // Monotone force–velocity.
        let mut prev = c.force_velocity(-1.0);
        for i in 1..=40 {
            let f = c.force_velocity(-1.0 + i as f64 * 0.05);
            assert!(f > prev);
            prev = f;
        }
    }

    #[test]
    fn slopes_match_finite_differences() {
        let c = DeGrooteCurves {
            passive_cap_beyond: 1.5,
            ..DeGrooteCurves::default()
        };
        let passive = PassiveCurve::new(c.k_pe, c.e0, c.passive_cap_beyond);
        let h = 1e-6;
        for i in 0..=60 {
            let l = 0.4 + i as f64 * 0.0201;
            let (f, df) = c.active_force_length_with_slope(l);
            assert!((f - c.active_force_length(l)).abs() < 1e-15);
            let fd = (c.active_force_length(l + h) - c.active_force_length(l - h)) / (2.0 * h);
            assert!(
                (df - fd).abs() < 1e-6,
                "f_L'({l}) = {df}, finite difference {fd}"
            );
            let (p, dp) = passive.eval_with_slope(l);
            assert_eq!(p, passive.eval(l));
            if (l - 1.0).abs() > 2.0 * h && (l - 1.5).abs() > 2.0 * h {
                let fd = (passive.eval(l + h) - passive.eval(l - h)) / (2.0 * h);
                assert!(
                    (dp - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                    "f_P'({l}) = {dp}, finite difference {fd}"
                );
            }
        }
    }
}
