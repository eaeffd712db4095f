//! The leg's moment arms against a published standard model: OpenSim 4.6's
//! own computation on Rajagopal–Lai–Uhlrich 2023 (`data/rajagopal2023_moment_arms.json`,
//! its provenance in the file), right side, each joint coordinate swept
//! alone with the others at zero.
//!
//! A reference muscle is matched to the units of the same anatomical muscle
//! (its lines averaged on both sides: the reference's `glmax1..3` against our
//! six gluteus maximus lines). Coordinates map onto our DoFs with their signs
//! (`anatomy::functions`): hip flexion is −x of the femur, adduction +z,
//! internal rotation +y; knee flexion the tibia's angle; ankle dorsiflexion
//! −x of the talus, subtalar inversion +z. The sweep keeps the reference's
//! angles that lie inside our range of motion. A pair's **departure** is the
//! RMS over those angles of (ours − reference), over the RMS of the
//! reference: 0.3 is "within 30 % RMS of its size".

use crate::BuilderError;
use anatomy::analysis::{Evaluator, moment_arm, single_dof_pose};
use anatomy::{Anatomy, AnatomyError};
use serde::Deserialize;

/// The reference file, built in.
pub const REFERENCE_JSON: &str = include_str!("../data/rajagopal2023_moment_arms.json");

/// Pairs whose reference moment arm stays below this RMS over the sweep are
/// not compared: a muscle that barely crosses a joint has no size to be within 30 % of, mm.
pub const MIN_REFERENCE_RMS_MM: f64 = 5.0;

#[derive(Deserialize)]
struct ReferenceFile {
    pairs: Vec<ReferencePair>,
}

#[derive(Deserialize)]
struct ReferencePair {
    muscle: String,
    coordinate: String,
    angles_deg: Vec<f64>,
    moment_arm_mm: Vec<f64>,
}

/// The reference's muscles (their name without `_r` and line number) and ours.
const MUSCLES: &[(&str, &str)] = &[
    ("addbrev", "adductor brevis"),
    ("addlong", "adductor longus"),
    ("addmag", "adductor magnus"),
    ("bflh", "biceps femoris long head"),
    ("bfsh", "biceps femoris short head"),
    ("edl", "extensor digitorum longus"),
    ("ehl", "extensor hallucis longus"),
    ("fdl", "flexor digitorum longus"),
    ("fhl", "flexor hallucis longus"),
    ("gaslat", "gastrocnemius lateral head"),
    ("gasmed", "gastrocnemius medial head"),
    ("glmax", "gluteus maximus"),
    ("glmed", "gluteus medius"),
    ("glmin", "gluteus minimus"),
    ("grac", "gracilis"),
    ("iliacus", "iliacus"),
    ("perbrev", "peroneus brevis"),
    ("perlong", "peroneus longus"),
    ("piri", "piriformis"),
    ("psoas", "psoas major"),
    ("recfem", "rectus femoris"),
    ("sart", "sartorius"),
    ("semimem", "semimembranosus"),
    ("semiten", "semitendinosus"),
    ("soleus", "soleus"),
    ("tfl", "tensor fasciae latae"),
    ("tibant", "tibialis anterior"),
    ("tibpost", "tibialis posterior"),
    ("vasint", "vastus intermedius"),
    ("vaslat", "vastus lateralis"),
    ("vasmed", "vastus medialis"),
];

/// The reference's coordinates: (name, our body without side, DoF, sign: our
/// coordinate and moment arm are `sign` times the reference's).
const COORDINATES: &[(&str, &str, usize, f64)] = &[
    ("hip_flexion_r", "Femur", 0, -1.0),
    ("hip_rotation_r", "Femur", 1, 1.0),
    ("hip_adduction_r", "Femur", 2, 1.0),
    ("knee_angle_r", "Tibia", 0, 1.0),
    ("ankle_angle_r", "Talus", 0, -1.0),
    ("subtalar_angle_r", "Talus", 2, 1.0),
];

/// One muscle on one coordinate, ours beside the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct PairComparison {
    /// Our anatomical muscle name.
    pub muscle: String,
    /// The reference's coordinate, e.g. `knee_angle_r`.
    pub coordinate: String,
    /// The angles compared, deg (reference coordinate).
    pub angles_deg: Vec<f64>,
    /// Our moment arm (mean of the muscle's right-side units), mm, reference sign.
    pub ours_mm: Vec<f64>,
    /// The reference's (mean of its lines), mm.
    pub reference_mm: Vec<f64>,
    /// RMS of (ours − reference) over RMS of the reference.
    pub departure: f64,
}

/// Compares the right leg of `anatomy` with the reference, every pair whose
/// reference moment arm has an RMS of at least [`MIN_REFERENCE_RMS_MM`].
pub fn compare(anatomy: &Anatomy) -> Result<Vec<PairComparison>, BuilderError> {
    let file: ReferenceFile =
        serde_json::from_str(REFERENCE_JSON).map_err(BuilderError::MomentArmReference)?;
    let skel = &anatomy.skeleton;
    let mut ev = Evaluator::new(anatomy);
    let mut out = Vec::new();
    for &(prefix, ours) in MUSCLES {
        let units: Vec<usize> = anatomy
            .units
            .iter()
            .enumerate()
            .filter(|(m, u)| u.muscle == ours && anatomy.specs[*m].name.starts_with("R_"))
            .map(|(m, _)| m)
            .collect();
        if units.is_empty() {
            return Err(BuilderError::NoRightUnits(ours));
        }
        for &(coordinate, body, dof, sign) in COORDINATES {
            let lines: Vec<&ReferencePair> = file
                .pairs
                .iter()
                .filter(|p| p.coordinate == coordinate && line_of(&p.muscle) == prefix)
                .collect();
            let Some(first) = lines.first() else { continue };
            let b = skel
                .body_index(&format!("{body}R"))
                .ok_or_else(|| AnatomyError::NoBody(format!("{body}R")))?;
            let v = skel.bodies[b].idx_v + dof;
            let (lo, hi) = (skel.dofs.lower[v], skel.dofs.upper[v]);
            let (mut angles, mut ours_mm, mut reference_mm) = (vec![], vec![], vec![]);
            for (i, &deg) in first.angles_deg.iter().enumerate() {
                let q = sign * deg.to_radians();
                if !(lo..=hi).contains(&q) {
                    continue;
                }
                let c = ev.at(&single_dof_pose(skel, b, dof, q))?;
                let mean = units
                    .iter()
                    .map(|&m| moment_arm(&c, anatomy, m, v))
                    .sum::<f64>()
                    / units.len() as f64;
                angles.push(deg);
                ours_mm.push(sign * mean * 1e3);
                reference_mm.push(
                    lines.iter().map(|p| p.moment_arm_mm[i]).sum::<f64>() / lines.len() as f64,
                );
            }
            let rms = |x: &mut dyn Iterator<Item = f64>| {
                (x.map(|v| v * v).sum::<f64>() / angles.len().max(1) as f64).sqrt()
            };
            let size = rms(&mut reference_mm.iter().copied());
            if angles.is_empty() || size < MIN_REFERENCE_RMS_MM {
                continue;
            }
            let departure = rms(&mut ours_mm.iter().zip(&reference_mm).map(|(a, b)| a - b)) / size;
            out.push(PairComparison {
                muscle: ours.to_string(),
                coordinate: coordinate.to_string(),
                angles_deg: angles,
                ours_mm,
                reference_mm,
                departure,
            });
        }
    }
    Ok(out)
}

/// The muscle of a reference line: `glmax2_r` → `glmax`, `addmagIsch_r` → `addmag`.
fn line_of(name: &str) -> &str {
    let base = name.trim_end_matches("_r");
    let base = base.trim_end_matches(|c: char| c.is_ascii_digit());
    ["Dist", "Isch", "Mid", "Prox"]
        .iter()
        .find_map(|s| base.strip_suffix(s))
        .unwrap_or(base)
}
