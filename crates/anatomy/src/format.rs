//! The project's musculoskeletal model file: versioned, human-readable JSON
//! holding the skeleton and the musculotendon units (MTUs).
//!
//! ```json
//! { "format": "gaitnet-musculoskeletal-model", "version": 1,
//!   "description": "...", "gravity": [0, -9.81, 0], "via_point_blend_radius": 0.0,
//!   "force_length_curves": { "active_width": 0.45, "passive_shape": 4.0,
//!                            "passive_strain_at_f_max": 0.6, "passive_cap_beyond": 1.5 },
//!   "bodies": [ { "name": "Pelvis", "parent": null, "joint": { ... }, ... } ],
//!   "muscles": [ { "name": "R_soleus_1", "side": "right", "muscle": "soleus",
//!                  "f_max_n": 1183.0, "optimal_fibre_length_m": 0.0469,
//!                  "tendon_slack_length_m": 0.3116, "pennation_rad": 0.436,
//!                  "type1_fraction": 0.8, "source": "...",
//!                  "functions": ["ankle: plantarflexion"],
//!                  "waypoints": [ { "body": "TibiaR", "point": [0.01, -0.1, -0.02] }, ... ] } ] }
//! ```
//!
//! - `bodies`: the skeleton crate's [`BodySpec`]s (see `skeleton::model_file`
//!   for their fields and units).
//! - Muscle `waypoints` are in the **link frame of their body** (metres),
//!   origin first, insertion last, via points in between.
//! - Lengths are **in metres** (not fractions): the optimal fibre length
//!   `l_opt` and the tendon slack length `l_s`. The muscle engine takes them
//!   as fractions of the zero-pose path length L0; [`crate::Anatomy`]
//!   converts at load (`lm = l_opt / L0`, `lt = l_s / L0`).
//! - `pennation_rad` is the pennation angle at optimal fibre length;
//!   `type1_fraction` the slow-twitch fibre fraction (metabolic model).
//! - `functions`: annotations `"joint: action"` (vocabulary in [`crate::functions`]).
//! - `wrap` (optional, [`WrapEntry`]): a wrapping cylinder between waypoints
//!   `after_waypoint` and `after_waypoint + 1`, fixed on `body`: `centre` (a
//!   point of the axis) and `axis` in that body's link frame (m), `radius`
//!   (m), and `side`, a direction in the same frame: the side of the cylinder
//!   the path passes at the neutral pose (the muscle engine keeps that sense
//!   of turning about the axis; `muscle_sim::wrap`), e.g.
//!   `"wrap": { "body": "FemurR", "centre": [0.0, -0.4133, 0.0], "axis": [1, 0, 0],
//!              "radius": 0.025, "after_waypoint": 0, "side": [0, 0, -1] }`.
//!   A left unit mirrors its right twin's cylinder with x → −x of the
//!   centre, the axis and the side.
//! - `force_length_curves` (optional): the constants of the GaitNet-compatible
//!   force law's curves for this file's units ([`CurvesEntry`]); absent, the
//!   Generative GaitNet constants (so converted MASS models behave as in GaitNet).
//! - `physiological_law` (optional, exclusive with `force_length_curves`):
//!   the units take the physiological law instead ([`PhysiologicalLawEntry`]:
//!   De Groote et al. 2016's curves, pennation, force–velocity and, with
//!   `elastic_tendon`, elastic tendons), e.g.
//!   `{ "passive_shape": 4.0, "passive_strain_at_f_max": 0.6, "passive_cap_beyond": 1.5,
//!      "max_contraction_velocity": 10.0,
//!      "elastic_tendon": { "stiffness": 35.0, "rigid_below_fibre_lengths": 1.0 } }`.
//! - `via_point_blend_radius` (m) is passed to the muscle engine: via points
//!   closer than this to a joint origin are blended between the two bodies
//!   (the MASS rule); 0 keeps every via point rigid on its body, as the
//!   shipped model's via points are placed as bone-fixed wrapping points.
//! - `ground_contact` (optional, [`GroundContactEntry`]): the penalty contact
//!   law of every contact point of the soles (the heel pad's and the shoe's
//!   compliance belongs to the body); absent, the simulator's default law.
//!
//! Unknown fields are errors.

use serde::{Deserialize, Serialize};
use skeleton::BodySpec;

/// Identifier in the `format` field.
pub const FORMAT: &str = "gaitnet-musculoskeletal-model";
/// The version this code reads and writes.
pub const VERSION: u32 = 1;

/// The side of a unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Left (its bodies at positive x).
    Left,
    /// Right.
    Right,
    /// Unpaired (only in converted files whose units do not follow the L/R naming).
    Midline,
}

impl Side {
    /// The side a unit name implies: `L_`/`R_` prefix, else a final `L`/`R`.
    pub fn of_name(name: &str) -> Side {
        match skeleton::mirror::split_side_prefix(name) {
            Some((skeleton::Side::Left, _)) => Side::Left,
            Some((skeleton::Side::Right, _)) => Side::Right,
            None if name.ends_with('L') => Side::Left,
            None if name.ends_with('R') => Side::Right,
            None => Side::Midline,
        }
    }
}

/// One waypoint: a body and a point in its link frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointEntry {
    /// Body name.
    pub body: String,
    /// Point in the body's link frame, m.
    pub point: [f64; 3],
}

/// One musculotendon unit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleEntry {
    /// Unique unit name; the `L_`/`R_` prefix pairs mirror twins.
    pub name: String,
    /// Side; must agree with the name's prefix.
    pub side: Side,
    /// The anatomical muscle this unit is a line of (e.g. `gluteus maximus`).
    pub muscle: String,
    /// Maximal isometric force, N.
    pub f_max_n: f64,
    /// Optimal fibre length, m.
    pub optimal_fibre_length_m: f64,
    /// Tendon slack length, m.
    pub tendon_slack_length_m: f64,
    /// Pennation angle at optimal fibre length, rad, in [0, π/2).
    pub pennation_rad: f64,
    /// Slow-twitch fibre fraction in [0, 1].
    pub type1_fraction: f64,
    /// Literature source of the parameters and how they were adapted.
    pub source: String,
    /// Function annotations, `"joint: action"`.
    pub functions: Vec<String>,
    /// Origin, via points, insertion.
    pub waypoints: Vec<WaypointEntry>,
    /// A wrapping cylinder between two consecutive waypoints (absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wrap: Option<WrapEntry>,
}

/// A unit's wrapping cylinder, in the link frame of its body (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrapEntry {
    /// Body the cylinder is fixed on.
    pub body: String,
    /// A point of the axis, m.
    pub centre: [f64; 3],
    /// Direction of the axis (non-zero; its sign does not matter).
    pub axis: [f64; 3],
    /// Radius, m.
    pub radius: f64,
    /// The wrapped segment runs from this waypoint (0-based) to the next.
    pub after_waypoint: usize,
    /// The side the path passes the cylinder at the neutral pose (a direction across the axis).
    pub side: [f64; 3],
}

/// The constants of the GaitNet-compatible law's force–length curves
/// (`muscle_sim::GaitNetCurves`): active `exp(−(l̃ − 1)² / γ)`, passive
/// `(exp(k (l̃ − 1) / e) − 1) / (exp(k) − 1)` above `l̃ = 1`, constant beyond
/// `passive_cap_beyond`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurvesEntry {
    /// Width γ of the active Gaussian.
    pub active_width: f64,
    /// Passive shape factor k.
    pub passive_shape: f64,
    /// Fibre strain e at which the passive force equals f_max.
    pub passive_strain_at_f_max: f64,
    /// Normalised fibre length beyond which the passive force stays constant.
    pub passive_cap_beyond: f64,
}

/// The constants of the physiological force law (`muscle_sim::PhysiologicalLaw`):
/// De Groote et al. (2016)'s active force–length and force–velocity curves
/// with pennation, their passive curve `(exp(k (l̃ − 1) / e) − 1) / (exp(k) − 1)`
/// above `l̃ = 1`, constant beyond `passive_cap_beyond`, and optionally
/// elastic tendons.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysiologicalLawEntry {
    /// Passive shape factor k.
    pub passive_shape: f64,
    /// Fibre strain e at which the passive force equals f_max.
    pub passive_strain_at_f_max: f64,
    /// Normalised fibre length beyond which the passive force stays constant.
    pub passive_cap_beyond: f64,
    /// Maximal contraction velocity, optimal fibre lengths per second.
    pub max_contraction_velocity: f64,
    /// Elastic tendons (absent: every tendon rigid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elastic_tendon: Option<ElasticTendonEntry>,
}

/// Elastic tendons (`muscle_sim::ElasticTendon`): De Groote et al. (2016)'s
/// tendon curve of stiffness factor `stiffness`, for the units whose tendon
/// slack length is at least `rigid_below_fibre_lengths` optimal fibre lengths.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElasticTendonEntry {
    /// Stiffness factor k_T (35 in De Groote et al. 2016).
    pub stiffness: f64,
    /// Tendons shorter than this many optimal fibre lengths stay rigid.
    pub rigid_below_fibre_lengths: f64,
}

/// The ground-contact law of the model's contact points
/// (`skeleton::ContactParams`: a linear spring–damper along the normal,
/// a stick spring–damper capped by Coulomb friction along the ground).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundContactEntry {
    /// Normal stiffness per contact point, N/m.
    pub stiffness_n_per_m: f64,
    /// Normal damping per contact point, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Tangential (stick) stiffness per contact point, N/m.
    pub tangential_stiffness_n_per_m: f64,
    /// Tangential damping per contact point, N·s/m.
    pub tangential_damping_n_s_per_m: f64,
    /// Where the values come from.
    pub source: String,
}

/// The top-level object of a model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Format version, [`VERSION`].
    pub version: u32,
    /// Free text: the subject, the sources, how the file was made.
    pub description: String,
    /// Gravity in world coordinates, m/s².
    pub gravity: [f64; 3],
    /// Via-point blend radius for the muscle engine, m (0: rigid via points).
    pub via_point_blend_radius: f64,
    /// The force–length curves of the GaitNet-compatible law (absent: the GaitNet constants).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_length_curves: Option<CurvesEntry>,
    /// The physiological law instead (exclusive with `force_length_curves`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physiological_law: Option<PhysiologicalLawEntry>,
    /// The ground-contact law (absent: the simulator's default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_contact: Option<GroundContactEntry>,
    /// Bodies, parents first.
    pub bodies: Vec<BodySpec>,
    /// Musculotendon units.
    pub muscles: Vec<MuscleEntry>,
}

impl ModelFile {
    /// Serialises to pretty JSON (with a final newline).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("model files serialise");
        s.push('\n');
        s
    }
}
