//! The musculotendon force law: from the path length `L` (m) and lengthening
//! velocity `L̇` (m/s) of a unit to its tendon force
//! `F = f_max (a · f_L(l̃) · f_V(ṽ) + f_P(l̃)) · cos α` (N), Eq. 1 of the paper
//! with the pennation projection. The tendon is rigid in the GaitNet law; the
//! physiological law may give long tendons elasticity ([`crate::tendon`]),
//! with the force still affine in the activation.
//!
//! Normalisation (both laws): with optimal fibre length `l_opt` and tendon
//! slack length `l_s` in metres, the fibre's projection on the line of action
//! is `x = L − l_s`, the normalised fibre length `l̃ = l_M / l_opt`.
//!
//! - [`ForceLaw::GaitNet`]: no pennation and no force–velocity term, so
//!   `l̃ = (L − l_s) / l_opt`. With `l_opt = lm · L0`, `l_s = lt · L0` this is
//!   the original's `x = (L/L0 − lt) / lm` (L0: zero-pose path length).
//! - [`ForceLaw::Physiological`]: De Groote et al. (2016) curves, constant
//!   fibre thickness pennation `l_M sin α = l_opt sin α_opt`, so
//!   `l_M = √(x² + h²)`, `cos α = x / l_M` and the fibre velocity is
//!   `v_M = L̇ cos α`; `ṽ = v_M / (v_max l_opt)` with `v_max` in optimal
//!   lengths per second. When `x ≤ 0` the tendon is slack and the force is 0.
//!   Beyond the maximal shortening speed (`ṽ < −1`) the force–velocity
//!   multiplier is 0 rather than negative (a fibre cannot push). With an
//!   [`ElasticTendon`], units whose tendon is long enough instead take the
//!   balance of fibre and tendon of [`crate::tendon`]: then `l̃`, `f_L`, `f_P`
//!   and `cos α` are those of full activation, `f_V` is taken at the fibre's
//!   share of the path velocity, and `F(a) = F(0) + a (F(1) − F(0))`.

use crate::curves::{DeGrooteCurves, GaitNetCurves, PassiveCurve};
use crate::tendon::{ElasticTendon, FibreCurves, balance};

/// The physiological force law (De Groote et al. 2016 curves, pennation, force–velocity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysiologicalLaw {
    /// The dimensionless curves.
    pub curves: DeGrooteCurves,
    /// Maximal contraction velocity, optimal fibre lengths per second
    /// (10 in De Groote et al. 2016).
    pub max_contraction_velocity: f64,
    /// Elastic tendons (`None`: every tendon rigid).
    pub tendon: Option<ElasticTendon>,
}

impl Default for PhysiologicalLaw {
    /// De Groote et al. 2016's curves, v_max = 10 l_opt/s, rigid tendons.
    fn default() -> Self {
        PhysiologicalLaw { curves: DeGrooteCurves::default(), max_contraction_velocity: 10.0, tendon: None }
    }
}

/// Which force law a muscle model uses (one law per model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ForceLaw {
    /// The Generative GaitNet law: Gaussian active and exponential passive
    /// force–length curves, no force–velocity, no pennation.
    GaitNet(GaitNetCurves),
    /// De Groote et al. (2016) curves with force–velocity and pennation.
    Physiological(PhysiologicalLaw),
}

impl Default for ForceLaw {
    /// The GaitNet-compatible law with the GaitNet constants.
    fn default() -> Self {
        ForceLaw::GaitNet(GaitNetCurves::default())
    }
}

impl ForceLaw {
    /// Checks the law's constants.
    pub(crate) fn validate(&self) -> Result<(), String> {
        match self {
            ForceLaw::GaitNet(c) => c.validate(),
            ForceLaw::Physiological(p) => {
                p.curves.validate()?;
                if !(p.max_contraction_velocity.is_finite() && p.max_contraction_velocity > 0.0) {
                    return Err(format!("max_contraction_velocity must be positive, got {}", p.max_contraction_velocity));
                }
                p.tendon.as_ref().map_or(Ok(()), ElasticTendon::validate)
            }
        }
    }
}

/// The parameters of one unit after its conditions are applied, in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MtuParams {
    /// Maximal isometric force, N (weakness applied).
    pub f_max: f64,
    /// Optimal fibre length, m (contracture applied).
    pub l_opt: f64,
    /// Tendon slack length, m (contracture applied).
    pub l_slack: f64,
    /// Pennation height `l_opt sin α_opt`, m (physiological law only).
    pub pennation_height: f64,
}

impl MtuParams {
    /// The parameters of a unit with pennation angle `pennation` (rad) at the
    /// optimal fibre length; forces in N, lengths in m.
    pub fn new(f_max: f64, l_opt: f64, l_slack: f64, pennation: f64) -> MtuParams {
        MtuParams { f_max, l_opt, l_slack, pennation_height: l_opt * pennation.sin() }
    }
}

/// The state of a unit's fibre and its tendon-force coefficients.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FiberState {
    /// Normalised fibre length `l̃ = l_M / l_opt` (elastic tendon: at full activation).
    pub norm_length: f64,
    /// Normalised fibre length at rest (a = 0): with an elastic tendon the
    /// fibre is longer at rest than at full activation; otherwise `norm_length`.
    pub rest_norm_length: f64,
    /// Fibre lengthening velocity `v_M`, m/s (negative when shortening).
    pub fiber_velocity: f64,
    /// Cosine of the pennation angle (1 for the GaitNet law).
    pub cos_pennation: f64,
    /// Active force–length multiplier `f_L(l̃)`.
    pub f_l: f64,
    /// Force–velocity multiplier `f_V(ṽ)` (1 for the GaitNet law).
    pub f_v: f64,
    /// Passive multiplier `f_P(l̃)`.
    pub f_p: f64,
    /// Tendon force per unit activation, `f_max f_L f_V cos α`, N (elastic
    /// tendon: `F(1) − F(0)`).
    pub active_force: f64,
    /// Passive tendon force `f_max f_P cos α`, N (elastic tendon: `F(0)`).
    pub passive_force: f64,
}

impl FiberState {
    /// Normalised fibre length at activation `a`: `rest + a (full − rest)`,
    /// the interpolation of the elastic tendon's force (exact for rigid tendons).
    #[inline]
    pub fn norm_length_at(&self, a: f64) -> f64 {
        self.rest_norm_length + a * (self.norm_length - self.rest_norm_length)
    }
}

/// A force law with its constant factors precomputed (the form used in the hot path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PreparedLaw {
    law: ForceLaw,
    /// The passive curve.
    passive: PassiveCurve,
}

impl ForceLaw {
    /// Precomputes the law's constant factors.
    pub(crate) fn prepare(&self) -> PreparedLaw {
        let passive = match self {
            ForceLaw::GaitNet(c) => PassiveCurve::new(c.k_pe, c.e_mo, c.passive_cap_beyond),
            ForceLaw::Physiological(p) => PassiveCurve::new(p.curves.k_pe, p.curves.e0, p.curves.passive_cap_beyond),
        };
        PreparedLaw { law: *self, passive }
    }

    /// Evaluates the law for a unit with parameters `p` at path length
    /// `length` (m) and lengthening velocity `velocity` (m/s).
    pub fn evaluate(&self, p: &MtuParams, length: f64, velocity: f64) -> FiberState {
        self.prepare().evaluate(p, length, velocity)
    }
}

impl PreparedLaw {
    /// The passive multiplier (the same curve as the laws' `passive_force_length`).
    #[inline]
    fn passive(&self, l: f64) -> f64 {
        self.passive.eval(l)
    }

    /// See [`ForceLaw::evaluate`].
    #[inline]
    pub(crate) fn evaluate(&self, p: &MtuParams, length: f64, velocity: f64) -> FiberState {
        let x = length - p.l_slack;
        match &self.law {
            ForceLaw::GaitNet(c) => {
                let l = x / p.l_opt;
                let f_l = c.active_force_length(l);
                let f_p = self.passive(l);
                FiberState {
                    norm_length: l,
                    rest_norm_length: l,
                    fiber_velocity: velocity,
                    cos_pennation: 1.0,
                    f_l,
                    f_v: 1.0,
                    f_p,
                    active_force: p.f_max * f_l,
                    passive_force: p.f_max * f_p,
                }
            }
            ForceLaw::Physiological(PhysiologicalLaw { tendon: Some(tendon), .. }) if !tendon.is_rigid_for(p) => self.elastic(tendon, p, length, velocity),
            ForceLaw::Physiological(law) => {
                let h = p.pennation_height;
                if x <= 0.0 {
                    // Slack tendon: the fibre cannot transmit force.
                    return FiberState { norm_length: h / p.l_opt, rest_norm_length: h / p.l_opt, f_v: 1.0, ..FiberState::default() };
                }
                let l_m = (x * x + h * h).sqrt();
                let cos_a = x / l_m;
                let l = l_m / p.l_opt;
                let v_m = velocity * cos_a;
                let v_norm = v_m / (law.max_contraction_velocity * p.l_opt);
                let f_l = law.curves.active_force_length(l);
                let f_v = law.curves.force_velocity(v_norm).max(0.0);
                let f_p = self.passive(l);
                FiberState {
                    norm_length: l,
                    rest_norm_length: l,
                    fiber_velocity: v_m,
                    cos_pennation: cos_a,
                    f_l,
                    f_v,
                    f_p,
                    active_force: p.f_max * f_l * f_v * cos_a,
                    passive_force: p.f_max * f_p * cos_a,
                }
            }
        }
    }
}

impl PreparedLaw {
    /// The physiological law with an elastic tendon ([`crate::tendon`]).
    fn elastic(&self, tendon: &ElasticTendon, p: &MtuParams, length: f64, velocity: f64) -> FiberState {
        let ForceLaw::Physiological(law) = &self.law else { unreachable!("elastic tendons belong to the physiological law") };
        if length <= p.l_slack * tendon.slack_end() {
            // Slack tendon: the fibre cannot transmit force.
            let slack = p.pennation_height / p.l_opt;
            return FiberState { norm_length: slack, rest_norm_length: slack, f_v: 1.0, ..FiberState::default() };
        }
        let curves = FibreCurves { active: &law.curves, passive: &self.passive, tendon };
        let rest = balance(&curves, p, length, 0.0, None);
        let isometric = balance(&curves, p, length, 1.0, None);
        let v_m = isometric.cos_pennation * isometric.fibre_share * velocity;
        let f_v = law.curves.force_velocity(v_m / (law.max_contraction_velocity * p.l_opt)).max(0.0);
        let full = if v_m == 0.0 {
            isometric
        } else {
            // Started from the isometric balance moved to first order in the drive.
            balance(&curves, p, length, f_v, Some(isometric.projection + (f_v - 1.0) * isometric.drive_slope))
        };
        FiberState {
            norm_length: full.norm_length,
            rest_norm_length: rest.norm_length,
            fiber_velocity: v_m,
            cos_pennation: full.cos_pennation,
            f_l: full.f_l,
            f_v,
            f_p: full.f_p,
            active_force: p.f_max * (full.force - rest.force),
            passive_force: p.f_max * rest.force,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> MtuParams {
        MtuParams { f_max: 1000.0, l_opt: 0.1, l_slack: 0.2, pennation_height: 0.0 }
    }

    #[test]
    fn gaitnet_normalisation_matches_original() {
        // L0 = 0.3 m, lm = 1/3, lt = 2/3: x = (L/L0 − lt)/lm.
        let law = ForceLaw::default();
        let s = law.evaluate(&params(), 0.33, 0.0);
        let x: f64 = (0.33 / 0.3 - 2.0 / 3.0) / (1.0 / 3.0);
        assert!((s.norm_length - x).abs() < 1e-12);
        let c = GaitNetCurves::default();
        assert!((s.active_force - 1000.0 * c.active_force_length(x)).abs() < 1e-9);
        assert!((s.passive_force - 1000.0 * c.passive_force_length(x)).abs() < 1e-9);
    }

    #[test]
    fn pennation_and_force_velocity() {
        let law = ForceLaw::Physiological(PhysiologicalLaw::default());
        let alpha0: f64 = 0.3;
        let p = MtuParams { pennation_height: 0.1 * alpha0.sin(), ..params() };
        // At optimal fibre length the pennation angle is α_opt.
        let s = law.evaluate(&p, 0.2 + 0.1 * alpha0.cos(), 0.0);
        assert!((s.norm_length - 1.0).abs() < 1e-12);
        assert!((s.cos_pennation - alpha0.cos()).abs() < 1e-12);
        assert!((s.active_force - 1000.0 * alpha0.cos()).abs() < 1e-8);
        // Shortening at the maximal speed gives no active force, lengthening more.
        let vmax_mtu = 10.0 * 0.1 / alpha0.cos();
        let s = law.evaluate(&p, 0.2 + 0.1 * alpha0.cos(), -vmax_mtu);
        assert!(s.f_v.abs() < 1e-12);
        let s = law.evaluate(&p, 0.2 + 0.1 * alpha0.cos(), 0.3);
        assert!(s.f_v > 1.0);
        // Slack tendon.
        let s = law.evaluate(&p, 0.19, 0.0);
        assert_eq!((s.active_force, s.passive_force), (0.0, 0.0));
    }

    #[test]
    fn a_stiff_elastic_tendon_is_the_rigid_tendon() {
        let rigid = PhysiologicalLaw::default();
        let tendon = ElasticTendon { stiffness: 1e6, ..ElasticTendon::default() };
        let stiff = ForceLaw::Physiological(PhysiologicalLaw { tendon: Some(tendon), ..rigid });
        let alpha: f64 = 0.2;
        let p = MtuParams { f_max: 1000.0, l_opt: 0.05, l_slack: 0.25, pennation_height: 0.05 * alpha.sin() };
        // The stiff tendon carries force from l_s · slack_end on: the rigid tendon of that length.
        let p_rigid = MtuParams { l_slack: 0.25 * tendon.slack_end(), ..p };
        for length in [0.27, 0.29, 0.30, 0.31] {
            for velocity in [-0.2, 0.0, 0.1] {
                let (e, r) = (stiff.evaluate(&p, length, velocity), ForceLaw::Physiological(rigid).evaluate(&p_rigid, length, velocity));
                assert!((e.norm_length - r.norm_length).abs() < 1e-4, "L {length}: {e:?} {r:?}");
                assert!(
                    (e.active_force - r.active_force).abs() < 0.5 && (e.passive_force - r.passive_force).abs() < 0.5,
                    "L {length}, v {velocity}: {e:?} {r:?}"
                );
            }
        }
    }

    #[test]
    fn an_elastic_tendon_is_affine_in_activation_between_its_balances() {
        use crate::tendon::{FibreCurves, balance};
        let law = PhysiologicalLaw {
            tendon: Some(ElasticTendon::default()),
            curves: DeGrooteCurves { passive_cap_beyond: 1.5, ..DeGrooteCurves::default() },
            ..PhysiologicalLaw::default()
        };
        let prepared = ForceLaw::Physiological(law).prepare();
        let curves = FibreCurves { active: &law.curves, passive: &prepared.passive, tendon: law.tendon.as_ref().unwrap() };
        // A soleus-like unit over its working range: 5 cm fibres on a 25 cm tendon.
        let p = MtuParams { f_max: 1000.0, l_opt: 0.05, l_slack: 0.25, pennation_height: 0.05 * 0.4f64.sin() };
        let mut worst: f64 = 0.0;
        for i in 0..=40 {
            let length = 0.27 + i as f64 * 0.001;
            let s = prepared.evaluate(&p, length, 0.0);
            let full = balance(&curves, &p, length, 1.0, None);
            let rest = balance(&curves, &p, length, 0.0, None);
            assert!(s.active_force >= 0.0 && s.passive_force >= 0.0, "{s:?}");
            assert!(
                (s.active_force + s.passive_force - p.f_max * full.force).abs() < 1e-9 && (s.passive_force - p.f_max * rest.force).abs() < 1e-9,
                "L {length}: {s:?} {full:?} {rest:?}"
            );
            // The exact balance at half activation against the linear force.
            let half = balance(&curves, &p, length, 0.5, None);
            worst = worst.max((p.f_max * half.force - (0.5 * s.active_force + s.passive_force)).abs() / p.f_max);
        }
        eprintln!("largest departure of the linear force from the balance at a = 0.5: {worst:.4} f_max");
        // Measured: 0.051 f_max (the module docs quote it).
        assert!(worst < 0.06, "{worst}");
    }
}
