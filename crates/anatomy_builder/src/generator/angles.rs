//! The angle of peak strength: where elastic tendons' fibres work,
//! calibrated to dynamometry.
//!
//! An elastic tendon stretches under load, so a fibre is shorter at full
//! activation than at rest, by up to a quarter of its optimal length for the
//! triceps surae. The tendon-slack fit ([`super::fit_tendon_slack_length`])
//! places the preferred fibre range on the fibre length at a *fit
//! activation* `a` ∈ [0, 1] (at rest, at full activation, or in between);
//! that choice sets the joint angle at which the maximal isometric torque
//! peaks, as a tendon slack length does in a subject-specific model
//! calibrated to dynamometry. The generator chooses one fit activation per
//! sagittal action of [`ANDERSON2007`] so that the angle of its peak comes as
//! close as [0, 1] allows to Anderson et al. 2007's mean (bisection; the
//! angle moves monotonically with `a`): a unit takes the mean of the fit
//! activations of the actions its annotations name weighted by the inverse
//! variance of each action's published peak angle (SD a quarter of the
//! mean ± 2 SD band), so that a two-joint unit is placed for the action
//! whose angle is known more precisely (gastrocnemius: plantarflexion, SD
//! 4.8°, rather than knee flexion, SD 18.2°); a leg unit naming none takes
//! the weighted mean of all six. The fibre-band constraints of the fit hold whatever
//! `a` is; the validation bands stay mean ± 2 SD. Where [0, 1] cannot reach
//! the mean, the check says how far the angle stays from it. Rigid-tendon
//! laws skip this (`a` changes nothing there).

use super::{Layout, is_leg_row, strength};
use crate::BuilderError;
use crate::physiology::ANDERSON2007;
use anatomy::AnatomyError;
use anatomy::analysis::capacity;
use anatomy::format::{ModelFile, Side};
use anatomy::model::Anatomy;

/// Bisection steps per action (a resolution of 1/64 in `a`).
const STEPS: usize = 6;
/// Samples of each action's angle sweep (as in [`crate::physiology::check`]).
const SWEEP_STEPS: usize = 90;

/// The model file of `layout` with each action's fit activation calibrated (module docs).
pub(super) fn calibrate(layout: &Layout) -> Result<ModelFile, BuilderError> {
    let rows = &layout.rows;
    let groups: Vec<Vec<usize>> = rows
        .iter()
        .map(strength::groups_of)
        .collect::<Result<_, _>>()?;
    let n = ANDERSON2007.len();
    // Inverse-variance weights of the actions (SD = a quarter of the mean ± 2 SD band, deg⁻²).
    let weight: Vec<f64> = ANDERSON2007
        .iter()
        .map(|b| (4.0 / (b.peak_at_deg.1 - b.peak_at_deg.0)).powi(2))
        .collect();
    let all: Vec<usize> = (0..n).collect();
    let per_row = |a: &[f64]| -> Vec<f64> {
        let mean = |g: &[usize]| {
            g.iter().map(|&k| weight[k] * a[k]).sum::<f64>()
                / g.iter().map(|&k| weight[k]).sum::<f64>()
        };
        rows.iter()
            .zip(&groups)
            .map(|(r, g)| match (is_leg_row(r), g.is_empty()) {
                (false, _) => 0.0,
                (true, true) => mean(&all),
                (true, false) => mean(g),
            })
            .collect()
    };
    // The model and each action's angle-of-peak error (deg) at fit activations `a`.
    let evaluate = |a: &[f64]| -> Result<(ModelFile, Vec<f64>), BuilderError> {
        let file = layout.build(&per_row(a))?;
        let anatomy = Anatomy::from_file(file.clone(), "<generator>")?;
        let errors = ANDERSON2007
            .iter()
            .map(|b| {
                capacity(
                    &anatomy,
                    b.action,
                    Side::Right,
                    Some(b.sweep_deg),
                    SWEEP_STEPS,
                )
                .map(|c| c.at_deg - b.peak_mean_deg)
            })
            .collect::<Result<Vec<_>, AnatomyError>>()?;
        Ok((file, errors))
    };
    let (mut lo, mut hi) = (vec![0.0; n], vec![1.0; n]);
    let (mut e_lo, mut e_hi) = (evaluate(&lo)?.1, evaluate(&hi)?.1);
    let bracketed: Vec<bool> = (0..n)
        .map(|k| e_lo[k].signum() != e_hi[k].signum())
        .collect();
    for _ in 0..STEPS {
        let mid: Vec<f64> = (0..n)
            .map(|k| {
                if bracketed[k] {
                    0.5 * (lo[k] + hi[k])
                } else {
                    lo[k]
                }
            })
            .collect();
        let (_, e) = evaluate(&mid)?;
        for k in (0..n).filter(|&k| bracketed[k]) {
            if e[k].signum() == e_lo[k].signum() {
                (lo[k], e_lo[k]) = (mid[k], e[k]);
            } else {
                (hi[k], e_hi[k]) = (mid[k], e[k]);
            }
        }
    }
    // The end of each bracket (or of [0, 1]) closest to the mean.
    let a: Vec<f64> = (0..n)
        .map(|k| {
            if e_lo[k].abs() <= e_hi[k].abs() {
                lo[k]
            } else {
                hi[k]
            }
        })
        .collect();
    let (mut file, _) = evaluate(&a)?;
    for (r, a) in rows.iter().zip(per_row(&a)).filter(|(r, _)| is_leg_row(r)) {
        for m in strength::units_of(&mut file, r) {
            m.source.push_str(&format!(
                "; fibre range placed at activation {a:.3}, calibrated to the angles of peak torque of Anderson et al. 2007 (anatomy_builder::generator::angles)"
            ));
        }
    }
    Ok(file)
}
