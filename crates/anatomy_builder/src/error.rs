//! The crate's error type. Every variant says where the problem is: the
//! table row, the gait-norms field, the body or muscle, with the figures
//! that fail.

use thiserror::Error;

/// Errors of generating a model or computing its figures.
#[derive(Debug, Error)]
pub enum BuilderError {
    /// The generator's skeleton is invalid (the error names the body and field).
    #[error(transparent)]
    Skeleton(#[from] skeleton::ModelError),
    /// A muscle computation at a pose failed.
    #[error(transparent)]
    Muscle(#[from] muscle_sim::MuscleError),
    /// The model is invalid, an annotation does not parse, or the skeleton
    /// lacks a body a figure needs.
    #[error(transparent)]
    Anatomy(#[from] anatomy::AnatomyError),
    /// A constant of the generator's force law is invalid.
    #[error("the generator's law, {field}: {message}")]
    Law {
        /// The law's field, e.g. `physiological_law.passive_shape`.
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// A leg unit's path lengthens more than the fibre band allows.
    #[error(
        "path excursion {excursion_mm:.1} mm is {excursion:.2} optimal fibre lengths ({l_opt_mm:.1} mm), more than the band {lo}–{hi} allows"
    )]
    Excursion {
        /// The path's excursion, mm.
        excursion_mm: f64,
        /// The excursion in optimal fibre lengths (at the fit activation).
        excursion: f64,
        /// The optimal fibre length, mm.
        l_opt_mm: f64,
        /// Bottom of the band (with the fit's margin).
        lo: f64,
        /// Top of the band (with the fit's margin).
        hi: f64,
    },
    /// A leg unit's fibre falls below the band while active, whatever its tendon.
    #[error(
        "the path ({longest_mm:.1} mm at the longest) is too short or the tendon too elastic: the fibre is {longest:.2} l_opt at the longest, {shortest:.2} at the shortest while active (both at full activation)"
    )]
    PathTooShort {
        /// The longest path length, mm.
        longest_mm: f64,
        /// Normalised fibre length there, at full activation.
        longest: f64,
        /// Normalised fibre length at the shortest path while active, at full activation.
        shortest: f64,
    },
    /// Table rows whose fibre lengths no tendon slack length keeps in the band.
    #[error(
        "{} table rows cannot keep their fibres in the band {band:?}:\n  {}",
        rows.len(),
        rows_text(rows)
    )]
    Unfitted {
        /// The fibre band.
        band: (f64, f64),
        /// Each row's name and why it does not fit.
        rows: Vec<(&'static str, BuilderError)>,
    },
    /// The strength calibration did not reach its tolerance.
    #[error(
        "strength calibration did not converge in {iterations} iterations: {}",
        peaks_text(peaks)
    )]
    Calibration {
        /// Iterations run.
        iterations: usize,
        /// Per action: its name, the peak torque reached and the target, N·m.
        peaks: Vec<(&'static str, f64, f64)>,
    },
    /// The gait norms are not valid JSON.
    #[error("gait norms: invalid JSON: {0}")]
    NormsJson(#[source] serde_json::Error),
    /// A field of the gait norms is missing or invalid.
    #[error("gait norms: {field}: {message}")]
    Norms {
        /// The field, e.g. `kinematics.knee_flexion.knots`.
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// The skeleton has no body the normative gait cycle poses.
    #[error("the skeleton has no body '{0}' for the gait cycle")]
    GaitCycleBody(String),
    /// A body the normative gait cycle poses has another kind of joint.
    #[error("body '{body}' has no {joint} joint for the gait cycle")]
    GaitCycleJoint {
        /// The body.
        body: String,
        /// The joint the cycle needs: `ball` or `hinge`.
        joint: &'static str,
    },
    /// The moment-arm reference file does not parse.
    #[error("the moment-arm reference: {0}")]
    MomentArmReference(#[source] serde_json::Error),
    /// The model has no right-side units of a muscle the reference compares.
    #[error("the model has no right-side units of '{0}'")]
    NoRightUnits(&'static str),
}

fn rows_text(rows: &[(&'static str, BuilderError)]) -> String {
    rows.iter()
        .map(|(row, e)| format!("{row}: {e}"))
        .collect::<Vec<_>>()
        .join("\n  ")
}

fn peaks_text(peaks: &[(&'static str, f64, f64)]) -> String {
    peaks
        .iter()
        .map(|(action, p, t)| format!("{action} {p:.1} N·m (target {t:.1})"))
        .collect::<Vec<_>>()
        .join(", ")
}
