//! Musculature retargeting (the paper cites Ryu et al. 2021): after the body
//! is scaled ([`crate::scaling`]), each unit's optimal fibre length `l_opt`,
//! tendon slack length `l_s` and maximal isometric force `f_max` are refitted
//! so that the muscle works as it did on the unscaled body.
//!
//! **Reference poses**: [`REFERENCE_PHASES`] evenly spaced phases of the
//! reference gait cycle of the unscaled model
//! (`motion::reference_gait::reference_cycle`, default parameters), plus
//! the neutral pose. The same joint angles are applied to the scaled model.
//!
//! **Lengths**: with `x_k = (L_k − l_s)/l_opt` the unscaled unit's normalised
//! fibre length at pose k (the GaitNet law's fibre length) and `L'_k` the
//! scaled path length, `(l_opt', l_s')` minimise `Σ_k ((L'_k − l_s') − l_opt' x_k)²`:
//! the line fit `l_opt' = Σ(x−x̄)(L'−L̄') / Σ(x−x̄)²`, `l_s' = L̄' − l_opt' x̄`.
//! When the unit barely moves over the poses (standard deviation of `x_k`
//! below [`MIN_EXCURSION`], e.g. a hand or neck unit in walking) the slope is
//! not determined by the data; then `l_opt' = s·l_opt`, with `s = L0'/L0` the
//! ratio of neutral-pose path lengths, and `l_s'` from the same mean condition.
//! A fitted `l_s' < 0` (possible for units with a short tendon and a small
//! excursion) is replaced by the constrained optimum on `l_s' = 0`,
//! `l_opt' = Σ x L' / Σ x²`.
//!
//! Measured on the shipped model (tests/scaling.rs), every parameter alone
//! at each bound and all at once at each bound: the normalised fibre length
//! at the reference poses changes by at most 0.016 (semimembranosus), at
//! most 3.0 % relative where l̃ ≥ 0.5 (the line fit alone, on the
//! rigid-tendon model shipped earlier: 0.033 and 3.9 %); over the normative
//! gait cycle every leg unit stays in the fitness band of
//! `crate::physiology`.
//!
//! With the physiological law (pennation, and elastic tendons whose
//! stretch under load shortens the fibre) the fibre length is not the
//! line `(L − l_s)/l_opt`: there the line fit is the start of at most
//! [`REFINEMENT_STEPS`] Gauss–Newton steps on the law's own fibre length at
//! full activation against the unscaled model's, `Σ_k (l̃'(L'_k) − l̃_k)²`,
//! with a weak pull toward the line fit where the data leave l_opt and l_s
//! undetermined (`refine`).
//!
//! **Force**: f_max ∝ PCSA = muscle volume / l_opt (Lieber & Fridén 2000,
//! Muscle Nerve 23:1647). Under the geometric similarity of the scaling the
//! muscle's volume scales with the cube of its path, `s³`, so
//! `f_max' = f_max · s³ · l_opt / l_opt'` (≈ `s²·f_max` when `l_opt' ≈ s·l_opt`).

use crate::analysis::Evaluator;
use crate::error::AnatomyError;
use crate::footwear::Footwear;
use crate::model::{Anatomy, muscle_options};
use crate::scaling::{BodyParameters, scale_file};
use motion::reference_gait::{GaitParams, reference_cycle};
use muscle_sim::{ForceLaw, MtuParams, MuscleModel};

/// Gauss–Newton steps of the physiological law's refinement (module docs).
pub const REFINEMENT_STEPS: usize = 8;

/// Number of gait-cycle phases among the reference poses (the neutral pose is added).
pub const REFERENCE_PHASES: usize = 12;

/// Standard deviation of the normalised fibre length over the reference poses
/// below which a unit's slope `l_opt` is not fitted (see the module doc).
pub const MIN_EXCURSION: f64 = 0.01;

/// Scales a base model to body parameters and retargets its muscles. Built
/// once per base model (it generates the reference poses and the base's
/// normalised fibre lengths); [`Retargeter::scale`] is then cheap.
#[derive(Clone, Debug)]
pub struct Retargeter {
    base: Anatomy,
    poses: Vec<Vec<f64>>,
    /// Per unit, the base's normalised fibre length at each pose.
    targets: Vec<Vec<f64>>,
    /// Per unit, the base engine's normalised fibre length at full activation at each pose
    /// (the physiological law's refinement; empty for the GaitNet law).
    engine_targets: Vec<Vec<f64>>,
}

impl Retargeter {
    /// Prepares retargeting from `base` (the unscaled model).
    pub fn new(base: Anatomy) -> Result<Retargeter, AnatomyError> {
        let cycle = reference_cycle(&base.skeleton, &GaitParams::default())?;
        let mut poses: Vec<Vec<f64>> = (0..REFERENCE_PHASES)
            .map(|k| cycle.pose_at(&base.skeleton, k as f64 / REFERENCE_PHASES as f64))
            .collect();
        poses.push(base.skeleton.neutral());
        let targets = normalised_fibre_lengths(&base, &poses)?;
        let engine_targets = if matches!(base.muscles.options().law, ForceLaw::Physiological(_)) {
            per_unit(&base, &poses, |e, q| e.fibre_lengths(q))?
        } else {
            Vec::new()
        };
        Ok(Retargeter {
            base,
            poses,
            targets,
            engine_targets,
        })
    }

    /// The unscaled model.
    pub fn base(&self) -> &Anatomy {
        &self.base
    }

    /// The reference poses (configurations of the base; they apply to every scaled model).
    pub fn poses(&self) -> &[Vec<f64>] {
        &self.poses
    }

    /// The base model scaled to `params` and shod with `footwear`, with
    /// retargeted muscles (the insoles change no muscle path).
    pub fn scale(
        &self,
        params: &BodyParameters,
        footwear: &Footwear,
    ) -> Result<Anatomy, AnatomyError> {
        let source = self.base.skeleton.source.as_str();
        let mut scaled = Anatomy::from_file(
            scale_file(&self.base.file, params, footwear, source)?,
            source,
        )?;
        let lengths = path_lengths(&scaled, &self.poses)?;
        for (m, unit) in self.base.muscles.units().iter().enumerate() {
            let rest = scaled.muscles.units()[m].rest_length;
            let s = rest / unit.rest_length;
            let mut fitted = fit(&self.targets[m], &lengths[m], s * unit.l_opt);
            if let Some(targets) = self.engine_targets.get(m) {
                fitted = refine(
                    &self.base.muscles.options().law,
                    unit.pennation,
                    targets,
                    &lengths[m],
                    fitted,
                );
            }
            let (l_opt, l_slack) = fitted;
            if !(l_opt > 0.0 && l_slack >= 0.0) {
                return Err(AnatomyError::invalid(
                    source,
                    format!("muscle '{}'", unit.name),
                    "optimal_fibre_length_m",
                    format!(
                        "retargeting gives l_opt = {l_opt:.4} m, l_s = {l_slack:.4} m for {params:?}"
                    ),
                ));
            }
            let f_max = unit.f_max * s.powi(3) * unit.l_opt / l_opt;
            let entry = &mut scaled.file.muscles[m];
            (
                entry.f_max_n,
                entry.optimal_fibre_length_m,
                entry.tendon_slack_length_m,
            ) = (f_max, l_opt, l_slack);
            let spec = &mut scaled.specs[m];
            (spec.f_max, spec.lm, spec.lt) = (f_max, l_opt / rest, l_slack / rest);
        }
        scaled.muscles = MuscleModel::new(
            &scaled.skeleton,
            &scaled.specs,
            muscle_options(&scaled.file),
            source,
        )?;
        Ok(scaled)
    }
}

/// Least-squares `(l_opt, l_s)` with `L_k ≈ l_s + l_opt x_k`; `fallback_l_opt`
/// is the slope used when the `x_k` barely vary (see the module doc).
fn fit(x: &[f64], lengths: &[f64], fallback_l_opt: f64) -> (f64, f64) {
    let n = x.len() as f64;
    let x_mean = x.iter().sum::<f64>() / n;
    let l_mean = lengths.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|v| (v - x_mean).powi(2)).sum();
    let sxl: f64 = x
        .iter()
        .zip(lengths)
        .map(|(v, l)| (v - x_mean) * (l - l_mean))
        .sum();
    let l_opt = if sxx / n >= MIN_EXCURSION * MIN_EXCURSION {
        sxl / sxx
    } else {
        fallback_l_opt
    };
    let l_slack = l_mean - l_opt * x_mean;
    if l_slack >= 0.0 {
        (l_opt, l_slack)
    } else {
        // The convex problem's constrained optimum lies on l_s = 0: L_k ≈ l_opt x_k.
        let sxx0: f64 = x.iter().map(|v| v * v).sum();
        (
            x.iter().zip(lengths).map(|(v, l)| v * l).sum::<f64>() / sxx0,
            0.0,
        )
    }
}

/// Gauss–Newton refinement of `(l_opt, l_s)` on `law`'s fibre length at full
/// activation against `targets` at path lengths `lengths` (module docs): at
/// most [`REFINEMENT_STEPS`] steps, none where the start already matches to
/// 1e-12 l_opt (the unscaled body, an insole); each step costs three
/// evaluations of the fibre lengths at the poses (the Jacobian by forward
/// differences of 1e-6 l_opt, and the step's cost). The data can leave a valley
/// in which l_opt and l_s trade off with no change of the fit (a unit of
/// small excursion), so a weak pull toward the start,
/// `1e-8 · n · |Δp|² / l_opt²` (n poses; 1e-14 of the error for a change of
/// 0.1 % of l_opt), picks one point of it; a step is kept where it lowers
/// the sum by more than 1e-9 of it.
fn refine(
    law: &ForceLaw,
    pennation: f64,
    targets: &[f64],
    lengths: &[f64],
    start: (f64, f64),
) -> (f64, f64) {
    // Every evaluation is at nearby parameters: each starts its balances where the last ended.
    let projections = std::cell::RefCell::new(vec![f64::NAN; lengths.len()]);
    let fibres = |(l_opt, l_slack): (f64, f64)| {
        law.isometric_norm_lengths(
            &MtuParams::new(1.0, l_opt, l_slack, pennation),
            lengths,
            &mut projections.borrow_mut(),
        )
    };
    let mu = 1e-8 * lengths.len() as f64 / (start.0 * start.0);
    let pull = |p: (f64, f64)| mu * ((p.0 - start.0).powi(2) + (p.1 - start.1).powi(2));
    let cost = |p: (f64, f64), at: &[f64]| {
        at.iter()
            .zip(targets)
            .map(|(f, t)| (f - t).powi(2))
            .sum::<f64>()
            + pull(p)
    };
    let mut p = start;
    let mut at = fibres(p);
    let mut best = cost(p, &at);
    if best <= 1e-24 * lengths.len() as f64 {
        return start;
    }
    for _ in 0..REFINEMENT_STEPS {
        let h = 1e-6 * p.0;
        // Normal equations of the linearised residuals (forward differences from the
        // fibre lengths at p, which the last step's cost evaluated) and the pull.
        let (mut a, mut b, mut c, mut g0, mut g1) =
            (mu, 0.0, mu, mu * (p.0 - start.0), mu * (p.1 - start.1));
        let (up0, up1) = (fibres((p.0 + h, p.1)), fibres((p.0, p.1 + h)));
        for (k, t) in targets.iter().enumerate() {
            let r = at[k] - t;
            let j0 = (up0[k] - at[k]) / h;
            let j1 = (up1[k] - at[k]) / h;
            (a, b, c, g0, g1) = (
                a + j0 * j0,
                b + j0 * j1,
                c + j1 * j1,
                g0 + j0 * r,
                g1 + j1 * r,
            );
        }
        let det = a * c - b * b;
        let step = (-(c * g0 - b * g1) / det, -(a * g1 - b * g0) / det);
        let next = (p.0 + step.0, (p.1 + step.1).max(0.0));
        if next.0 > 0.0 {
            let next_at = fibres(next);
            let next_cost = cost(next, &next_at);
            // A gain below 1e-9 of the sum is rounding: stop there.
            if next_cost < best * (1.0 - 1e-9) {
                (p, at, best) = (next, next_at, next_cost);
                continue;
            }
        }
        break;
    }
    p
}

/// Path lengths per unit (outer) and pose (inner), m.
fn path_lengths(anatomy: &Anatomy, poses: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, AnatomyError> {
    per_unit(anatomy, poses, |e, q| e.lengths(q))
}

/// A per-unit figure of the evaluator at every pose, per unit (outer) and pose (inner).
fn per_unit<'a>(
    anatomy: &'a Anatomy,
    poses: &[Vec<f64>],
    figure: impl Fn(&mut Evaluator<'a>, &[f64]) -> Result<Vec<f64>, muscle_sim::MuscleError>,
) -> Result<Vec<Vec<f64>>, AnatomyError> {
    let mut eval = Evaluator::new(anatomy);
    let mut out = vec![Vec::with_capacity(poses.len()); anatomy.muscles.len()];
    for q in poses {
        for (m, x) in figure(&mut eval, q)?.into_iter().enumerate() {
            out[m].push(x);
        }
    }
    Ok(out)
}

/// Normalised fibre lengths `(L − l_s)/l_opt` per unit (outer) and pose
/// (inner), from the units' `l_opt` and `l_s` (before contracture).
pub fn normalised_fibre_lengths(
    anatomy: &Anatomy,
    poses: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, AnatomyError> {
    let mut lengths = path_lengths(anatomy, poses)?;
    for (ls, u) in lengths.iter_mut().zip(anatomy.muscles.units()) {
        ls.iter_mut().for_each(|l| *l = (*l - u.l_slack) / u.l_opt);
    }
    Ok(lengths)
}
