//! Strength: the sources' forces scaled to the dynamometry of young men.
//!
//! The leg rows' maximal isometric forces (Rajagopal et al. 2016's, from
//! Handsfield et al. 2014's muscle volumes, [`super::RAJAGOPAL_LAI`];
//! gait2392's for its exceptions) give our 72.9 kg body peak isometric leg
//! torques far above the means of Anderson et al. 2007 (J Biomech
//! 40:3105–3113; the six sagittal actions of [`ANDERSON2007`]; gait2392's
//! alone gave 1.6–3.1 times, plantarflexion 352 N·m against 115 ± 27). A
//! model that strong cannot be weakened into a patient's dynamometry with
//! the condition sliders, and it walks with activations far below the EMG
//! of people. So the generator keeps the sources' distribution of force
//! over the units and calibrates its magnitude, the way subject-
//! specific models are calibrated to a subject's dynamometry: each leg unit's
//! f_max is multiplied by a factor chosen so that the peak maximal isometric
//! torque of each of the six actions (all agonists at a = 1, other joints
//! neutral, [`crate::physiology::check`]) equals Anderson 2007's mean.
//!
//! A unit's factor is the geometric mean of the factors of the calibrated
//! actions its function annotations name (the hamstrings: hip extension and
//! knee flexion; gastrocnemius: plantarflexion and knee flexion); the
//! factors are found by fixed-point iteration on the torques themselves, so
//! biarticular units and every unit's moment arm and force–length operating
//! point are accounted for. Leg units that name none of the six actions (hip
//! rotators and abductors, ankle invertors and evertors, toe muscles) take
//! the f_max-weighted geometric mean of the calibrated units' factors: the
//! same specific tension. Trunk, neck and arm units keep their sources'
//! forces. The frontal-plane torques that result are not calibrated; the
//! validation tests hold them to their own published ranges.
//!
//! The model's figures pose every other joint neutral (the knee straight
//! for the ankle's actions, so the gastrocnemii contribute fully); where the
//! dynamometer posture differed, the calibration inherits the difference.
//! The resulting factors (soleus 0.13, gluteus maximus 0.10, vastus
//! lateralis 0.46, iliacus 0.58, tibialis anterior 0.50 of the source's
//! f_max) are in each unit's `source` in the model file.

use super::Row;
use crate::BuilderError;
use crate::physiology::ANDERSON2007;
use anatomy::AnatomyError;
use anatomy::analysis::capacity;
use anatomy::format::{ModelFile, MuscleEntry, Side};
use anatomy::functions::Function;
use anatomy::model::Anatomy;

/// Calibration stops when every action's peak torque is within this relative error of its target.
pub const TOLERANCE: f64 = 0.005;
/// Most fixed-point iterations.
const MAX_ITERATIONS: usize = 60;
/// Samples of the angle sweep of each action (as in [`crate::physiology::check`]).
const SWEEP_STEPS: usize = 90;

/// The outcome of the calibration.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// Per table row (the order of [`super::rows`]), the factor applied to f_max.
    pub factors: Vec<f64>,
    /// Per action of [`ANDERSON2007`]: the peak before and after, N·m.
    pub peaks_nm: Vec<(f64, f64)>,
    /// Iterations used.
    pub iterations: usize,
}

/// The peak maximal isometric torque of each action of [`ANDERSON2007`], right side, N·m.
fn peaks(model: &ModelFile) -> Result<Vec<f64>, AnatomyError> {
    let anatomy = Anatomy::from_file(model.clone(), "<generator>")?;
    ANDERSON2007
        .iter()
        .map(|band| {
            capacity(
                &anatomy,
                band.action,
                Side::Right,
                Some(band.sweep_deg),
                SWEEP_STEPS,
            )
            .map(|c| c.peak_nm)
        })
        .collect()
}

/// Which actions of [`ANDERSON2007`] a row's annotations name.
pub(super) fn groups_of(row: &Row) -> Result<Vec<usize>, AnatomyError> {
    let mut out = Vec::new();
    for text in row.functions {
        let f = Function::parse(text)?;
        if let Some(g) = ANDERSON2007.iter().position(|b| b.action == f.text()) {
            out.push(g);
        }
    }
    Ok(out)
}

/// Scales the f_max of `model`'s leg units by the module's rule and notes
/// each leg unit's factor in its `source`: the units of table row `r` are
/// `R_`/`L_` and its name, `is_leg` says which rows are leg rows. An error
/// when the iteration does not reach [`TOLERANCE`].
pub fn calibrate(
    model: &mut ModelFile,
    rows: &[Row],
    is_leg: impl Fn(&Row) -> bool,
) -> Result<Calibration, BuilderError> {
    let groups: Vec<Vec<usize>> = rows.iter().map(groups_of).collect::<Result<_, _>>()?;
    let base_f_max: Vec<f64> = rows.iter().map(|r| r.f_max).collect();
    let target: Vec<f64> = ANDERSON2007.iter().map(|b| b.mean_nm()).collect();
    let mut log_group = vec![0.0; ANDERSON2007.len()];
    let before = peaks(model)?;
    let mut now = before.clone();
    let mut factors = vec![1.0; rows.len()];
    for iteration in 1..=MAX_ITERATIONS {
        for (g, lg) in log_group.iter_mut().enumerate() {
            *lg += (target[g] / now[g]).ln();
        }
        factors = unit_factors(rows, &groups, &log_group, &is_leg);
        apply(model, rows, &base_f_max, &factors);
        now = peaks(model)?;
        if now
            .iter()
            .zip(&target)
            .all(|(p, t)| (p / t - 1.0).abs() <= TOLERANCE)
        {
            annotate(model, rows, &factors, &is_leg);
            return Ok(Calibration {
                factors,
                peaks_nm: before.into_iter().zip(now).collect(),
                iterations: iteration,
            });
        }
    }
    Err(BuilderError::Calibration {
        iterations: MAX_ITERATIONS,
        peaks: ANDERSON2007
            .iter()
            .zip(now.iter().zip(&target))
            .map(|(b, (p, t))| (b.action, *p, *t))
            .collect(),
    })
}

/// Per-row factors from the actions' log factors (module docs).
fn unit_factors(
    rows: &[Row],
    groups: &[Vec<usize>],
    log_group: &[f64],
    is_leg: &impl Fn(&Row) -> bool,
) -> Vec<f64> {
    let own: Vec<Option<f64>> = groups
        .iter()
        .map(|g| {
            (!g.is_empty()).then(|| g.iter().map(|&k| log_group[k]).sum::<f64>() / g.len() as f64)
        })
        .collect();
    let (mut sum, mut weight) = (0.0, 0.0);
    for (r, l) in rows.iter().zip(&own) {
        if let Some(l) = l {
            sum += r.f_max * l;
            weight += r.f_max;
        }
    }
    let shared = sum / weight;
    rows.iter()
        .zip(&own)
        .map(|(r, l)| {
            if is_leg(r) {
                l.unwrap_or(shared).exp()
            } else {
                1.0
            }
        })
        .collect()
}

/// The units (both sides) of table row `r`.
pub(super) fn units_of<'a>(
    model: &'a mut ModelFile,
    r: &'a Row,
) -> impl Iterator<Item = &'a mut MuscleEntry> {
    model
        .muscles
        .iter_mut()
        .filter(move |m| crate::physiology::base_unit(&m.name) == r.name)
}

/// Writes `base_f_max[i] · factors[i]` into both sides' units of row `i`.
fn apply(model: &mut ModelFile, rows: &[Row], base_f_max: &[f64], factors: &[f64]) {
    for (i, r) in rows.iter().enumerate() {
        for m in units_of(model, r) {
            m.f_max_n = super::round(base_f_max[i] * factors[i], 0.1);
        }
    }
}

/// Notes each leg unit's factor in its `source`.
fn annotate(model: &mut ModelFile, rows: &[Row], factors: &[f64], is_leg: &impl Fn(&Row) -> bool) {
    for (r, factor) in rows.iter().zip(factors).filter(|(r, _)| is_leg(r)) {
        for m in units_of(model, r) {
            m.source.push_str(&format!("; f_max x {factor:.3}, strength calibrated to Anderson et al. 2007 (anatomy_builder::generator::strength)"));
        }
    }
}
