//! The generator of the shipped model (`assets/model.json`) from readable
//! landmark tables, one module per region.
//!
//! Each table row is one musculotendon line of the **right** side: a name,
//! the anatomical muscle, the literature source of its parameters, f_max
//! (N, per line: a muscle split into k lines gets 1/k of the source's force
//! unless the source itself gives the lines), the source's optimal fibre
//! length (m, for the source's subject), pennation (deg), slow-twitch fibre
//! fraction, its functions, and its path as body-local landmark points.
//!
//! **Landmark coordinates** are `(lat, up, fwd)` in metres in the link frame
//! of the named body, whose origin is the body's joint centre (for the pelvis:
//! the root origin between the hip joints, 5.1 cm above them) and whose axes
//! are world-aligned at the neutral pose: `lat` lateral (away from the
//! midline), `up` superior, `fwd` anterior. The right side's link x is −lat;
//! the left side mirrors (x = +lat), so left/right symmetry is exact. The
//! points were authored for the built-in humanoid's bone geometry
//! (`skeleton::builtin`) from anatomical landmarks (descriptions in each table).
//!
//! **Lengths.** The source's optimal fibre length is scaled by the ratio of
//! statures (168.7 cm / the source subject's). Rigid-tendon models are very
//! sensitive to the tendon slack length, and a source's slack length belongs
//! to its own path geometry, so ours is fitted to our paths (the same rule for
//! every unit): over the normative gait ranges of the joints the unit crosses
//! ([`functional_range`], each DoF moved alone from the neutral pose), let
//! `ΔL` be the sum over DoFs of the largest lengthening from the neutral
//! path length `L0`. The normalised fibre length at the neutral pose is
//! `l̃₀ = min(1, 1.1 − ΔL / l_opt)`, floored at 0.5, so that the fibre is at
//! most 1.1 optimal lengths over the gait ranges (passive force ≤ 2 % of
//! f_max under the GaitNet curve) and never stretched at standing, as most
//! lower-limb fibres operate on the ascending limb and plateau in walking
//! (Arnold & Delp 2011, Phil Trans R Soc B 366:1530–1539). Then
//! `l_s = L0 − l̃₀ · l_opt · cos α`; where that would leave less than 5 % of L0
//! for the tendon, `l_s = 0.05 L0` and `l_opt = 0.95 L0 / (l̃₀ cos α)`.
//!
//! Parameter values were transcribed from the cited tables and rounded; a
//! muscle the sources split differently was re-split with its force divided
//! evenly (noted per table).

mod ankle_foot;
mod arm;
mod hip;
mod knee;
mod neck;
mod shoulder;
mod trunk;

use crate::format::{FORMAT, ModelFile, MuscleEntry, Side, VERSION, WaypointEntry};
use glam::DVec3;
use muscle_sim::{MuscleData, MuscleModel, MuscleOptions, MuscleSpec, WaypointSpec};
use crate::analysis::single_dof_pose;
use skeleton::{Data, Model, builtin};

/// A literature source of muscle parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Source {
    /// The citation.
    pub citation: &'static str,
    /// Stature of the source's model subject, m (for length scaling).
    pub stature: f64,
}

/// Delp et al. 1990 lower limb (the parameter set distributed with OpenSim's gait2392 model).
pub const DELP1990: Source = Source {
    citation: "Delp et al. 1990, IEEE Trans Biomed Eng 37(8):757-767 (gait2392 parameter set)",
    stature: 1.80,
};
/// Arnold et al. 2010 lower limb.
pub const ARNOLD2010: Source = Source { citation: "Arnold et al. 2010, Ann Biomed Eng 38(2):269-279", stature: 1.70 };
/// Horsman et al. 2007 (Twente Lower Extremity Model), for the small hip rotators absent from Delp 1990.
pub const HORSMAN2007: Source = Source { citation: "Horsman et al. 2007, Clin Biomech 22(2):239-247 (TLEM, PCSA x 61 N/cm2)", stature: 1.74 };
/// Christophy et al. 2012 lumbar spine.
pub const CHRISTOPHY2012: Source =
    Source { citation: "Christophy et al. 2012, Biomech Model Mechanobiol 11:19-34 (fascicles lumped)", stature: 1.75 };
/// Anderson & Pandy 1999 lumped back and abdominal muscles (gait2392 torso).
pub const ANDERSON1999: Source = Source { citation: "Anderson & Pandy 1999, Comput Methods Biomech Biomed Eng 2:201-231 (gait2392 torso)", stature: 1.80 };
/// Vasavada, Li & Delp 1998 neck.
pub const VASAVADA1998: Source = Source { citation: "Vasavada, Li & Delp 1998, Spine 23(4):412-422", stature: 1.75 };
/// Garner & Pandy 2001 shoulder girdle.
pub const GARNER2001: Source = Source { citation: "Garner & Pandy 2001, Comput Methods Biomech Biomed Eng 4(2):93-126", stature: 1.80 };
/// Holzbaur, Murray & Delp 2005 upper limb.
pub const HOLZBAUR2005: Source = Source { citation: "Holzbaur, Murray & Delp 2005, Ann Biomed Eng 33(6):829-840", stature: 1.75 };

/// A landmark: a body (without side suffix) and `(lat, up, fwd)` in its link frame, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct P(pub &'static str, pub f64, pub f64, pub f64);

/// One table row: a right-side musculotendon line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Unit name without side prefix.
    pub name: &'static str,
    /// Anatomical muscle.
    pub muscle: &'static str,
    /// Parameter source.
    pub source: Source,
    /// Maximal isometric force of this line, N.
    pub f_max: f64,
    /// Optimal fibre length for the source's subject, m.
    pub l_opt: f64,
    /// Pennation at optimal fibre length, deg.
    pub pennation_deg: f64,
    /// Slow-twitch fibre fraction (Johnson et al. 1973, J Neurol Sci 18:111-129, where reported; else 0.5).
    pub type1: f64,
    /// Function annotations.
    pub functions: &'static [&'static str],
    /// Origin, via points, insertion.
    pub path: &'static [P],
}

/// Shorthand for a row.
#[allow(clippy::too_many_arguments)]
pub(crate) const fn row(
    name: &'static str,
    muscle: &'static str,
    source: Source,
    f_max: f64,
    l_opt: f64,
    pennation_deg: f64,
    type1: f64,
    functions: &'static [&'static str],
    path: &'static [P],
) -> Row {
    Row { name, muscle, source, f_max, l_opt, pennation_deg, type1, functions, path }
}

/// Every table, in the order the units appear in the file.
pub fn rows() -> Vec<Row> {
    [hip::ROWS, knee::ROWS, ankle_foot::ROWS, trunk::ROWS, neck::ROWS, shoulder::ROWS, arm::ROWS].concat()
}

/// Largest normalised fibre length over the gait ranges.
pub const MAX_FIBRE_LENGTH: f64 = 1.1;
/// Smallest normalised fibre length at the neutral pose.
pub const MIN_NEUTRAL_FIBRE_LENGTH: f64 = 0.5;
/// Smallest tendon slack length as a fraction of the neutral path length.
pub const MIN_TENDON_FRACTION: f64 = 0.05;

/// Normative gait range of DoF `dof` of the joint of body `base` (no side
/// suffix), for the right side, rad: (lower, upper). Hip 35° flexion to 15°
/// extension, knee 0–65°, ankle 15° dorsi- to 20° plantarflexion, toes 30°
/// extension to 10° flexion (Perry & Burnfield 2010, Gait Analysis, 2nd ed.,
/// ch. 4–7, with ~5° margins); hip and ankle frontal/transverse ±10°; trunk,
/// neck and head ±10°; shoulder ±30° flexion/extension, ±15° rotation, 20°
/// abduction to 6° adduction; elbow 0–60°; wrist ±15°; shoulder girdle ±6°.
pub fn functional_range(base: &str, dof: usize) -> (f64, f64) {
    let d = |x: f64| x.to_radians();
    match (base, dof) {
        ("Femur", 0) => (d(-35.0), d(15.0)),
        ("Femur", _) => (d(-10.0), d(10.0)),
        ("Tibia", _) => (0.0, d(65.0)),
        ("Talus", 0) => (d(-15.0), d(20.0)),
        ("Talus", _) => (d(-10.0), d(10.0)),
        ("FootThumb" | "FootPinky", _) => (d(-30.0), d(10.0)),
        ("Arm", 0) => (d(-30.0), d(30.0)),
        ("Arm", 1) => (d(-15.0), d(15.0)),
        ("Arm", _) => (d(-20.0), d(6.0)),
        ("ForeArm", _) => (0.0, d(60.0)),
        ("Hand", _) => (d(-15.0), d(15.0)),
        ("Shoulder", _) => (d(-6.0), d(6.0)),
        _ => (d(-10.0), d(10.0)),
    }
}

/// The body name without its side suffix.
pub fn base_name(name: &str) -> &str {
    name.strip_suffix('R').or_else(|| name.strip_suffix('L')).filter(|b| !b.is_empty() && b.ends_with(|c: char| c.is_ascii_lowercase())).unwrap_or(name)
}

fn sided(skel: &Model, base: &str, side: Side) -> String {
    let suffixed = format!("{base}{}", if side == Side::Left { 'L' } else { 'R' });
    if skel.body_index(&suffixed).is_some() { suffixed } else { base.to_string() }
}

fn waypoints(skel: &Model, r: &Row, side: Side) -> Vec<WaypointEntry> {
    let s = if side == Side::Left { 1.0 } else { -1.0 };
    r.path.iter().map(|p| WaypointEntry { body: sided(skel, p.0, side), point: [s * p.1, p.2, p.3] }).collect()
}

fn round(x: f64, unit: f64) -> f64 {
    (x / unit).round() * unit
}

/// The (body, DoF within its joint) of every velocity index.
fn dof_owner(skel: &Model) -> Vec<(usize, usize)> {
    let mut out = vec![(0, 0); skel.nv];
    for (b, body) in skel.bodies.iter().enumerate() {
        for k in 0..body.joint.nv() {
            out[body.idx_v + k] = (b, k);
        }
    }
    out
}

/// Generates the shipped model.
pub fn generate() -> ModelFile {
    let bodies = builtin::humanoid_specs();
    let skel = builtin::humanoid();
    let rows = rows();
    // Right-side units with placeholder lengths, to measure the paths.
    let mut data = Data::new(&skel);
    skeleton::forward_kinematics_positions(&skel, &mut data, &skel.neutral());
    let specs: Vec<MuscleSpec> = rows
        .iter()
        .map(|r| MuscleSpec {
            name: format!("R_{}", r.name),
            f_max: r.f_max,
            lm: 0.5,
            lt: 0.5,
            pennation: 0.0,
            type1_fraction: r.type1,
            waypoints: waypoints(&skel, r, Side::Right)
                .iter()
                .map(|w| {
                    let b = skel.body_index(&w.body).unwrap_or_else(|| panic!("table row '{}': unknown body '{}'", r.name, w.body));
                    WaypointSpec { body: w.body.clone(), position: data.pose[b].point_to_parent(DVec3::from_array(w.point)), line: None }
                })
                .collect(),
            line: None,
        })
        .collect();
    let options = MuscleOptions { blend_radius: 0.0, ..MuscleOptions::default() };
    let mm = MuscleModel::new(&skel, &specs, options, "<generator>").unwrap_or_else(|e| panic!("generator tables: {e}"));
    let lengths_at = |q: &[f64]| -> Vec<f64> {
        let mut md = MuscleData::new(&mm);
        let mut sd = Data::new(&skel);
        let zero_v = vec![0.0; skel.nv];
        let a = vec![0.0; mm.len()];
        muscle_sim::update(&mm, &mut md, &mut sd, q, &zero_v, &a).expect("neutral-range poses are finite");
        md.lengths().to_vec()
    };
    let l0 = lengths_at(&skel.neutral());
    let owner = dof_owner(&skel);
    let mut stretch = vec![0.0; rows.len()];
    let root_nv = skel.bodies[0].joint.nv();
    for (v, &(b, k)) in owner.iter().enumerate().skip(root_nv) {
        let (lo, hi) = functional_range(base_name(&skel.bodies[b].name), k);
        let (l_lo, l_hi) = (lengths_at(&single_dof_pose(&skel, b, k, lo)), lengths_at(&single_dof_pose(&skel, b, k, hi)));
        for m in 0..rows.len() {
            if mm.related_dofs(m).contains(&v) {
                stretch[m] += (l_lo[m] - l0[m]).max(l_hi[m] - l0[m]).max(0.0);
            }
        }
    }
    let mut muscles = Vec::with_capacity(2 * rows.len());
    for (m, r) in rows.iter().enumerate() {
        let pennation = round(r.pennation_deg.to_radians(), 1e-4);
        let mut l_opt = r.l_opt * builtin::HEIGHT / r.source.stature;
        let neutral = (MAX_FIBRE_LENGTH - stretch[m] / l_opt).clamp(MIN_NEUTRAL_FIBRE_LENGTH, 1.0);
        let mut l_slack = l0[m] - neutral * l_opt * pennation.cos();
        if l_slack < MIN_TENDON_FRACTION * l0[m] {
            l_slack = MIN_TENDON_FRACTION * l0[m];
            l_opt = (l0[m] - l_slack) / (neutral * pennation.cos());
        }
        let source = format!(
            "{}: f_max, l_opt (x stature ratio {:.3}), pennation; tendon slack length fitted to this path (anatomy::generator)",
            r.source.citation,
            builtin::HEIGHT / r.source.stature
        );
        for side in [Side::Right, Side::Left] {
            let prefix = if side == Side::Left { "L_" } else { "R_" };
            muscles.push(MuscleEntry {
                name: format!("{prefix}{}", r.name),
                side,
                muscle: r.muscle.to_string(),
                f_max_n: round(r.f_max, 0.1),
                optimal_fibre_length_m: round(l_opt, 1e-5),
                tendon_slack_length_m: round(l_slack, 1e-5),
                pennation_rad: pennation,
                type1_fraction: r.type1,
                source: source.clone(),
                functions: r.functions.iter().map(|f| f.to_string()).collect(),
                waypoints: waypoints(&skel, r, side),
            });
        }
    }
    ModelFile {
        format: FORMAT.to_string(),
        version: VERSION,
        description: format!(
            "The project's full-body musculoskeletal model for a {:.1} cm, {:.1} kg adult male. Skeleton: skeleton::builtin (de Leva 1996 mass fractions, Winter 2009 joint heights). Muscles: generated by anatomy::generator from the landmark tables in crates/anatomy/src/generator/ (sources per unit). Regenerate with `cargo run -p anatomy --example write_model`.",
            builtin::HEIGHT * 100.0,
            builtin::MASS
        ),
        gravity: skel.gravity.to_array(),
        via_point_blend_radius: 0.0,
        bodies,
        muscles,
    }
}
