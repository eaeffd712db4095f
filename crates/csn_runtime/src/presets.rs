//! Pathology presets (paper §6.1) as conditions for a musculoskeletal model.
//!
//! Muscles are selected by their anatomical name in the model file, so the
//! presets work on any model with those muscles. The presets take the
//! paper's muscles and values:
//!
//! - foot drop: tibialis anterior, extensor hallucis longus and extensor
//!   digitorum longus weakened to 0.05;
//! - equinus: gastrocnemius and soleus contracture 0.8;
//! - lumbar hyperlordosis: psoas major contracture 0.65;
//! - stiff knee: contracture of the vasti 0.87, tibialis posterior 0.78,
//!   peroneus tertius 0.71, the gluteals (maximus, medius, minimus) 0.85 and
//!   extensor digiti minimi 0.87;
//! - crouch: contracture of adductor brevis 0.7, psoas major 0.65, biceps
//!   femoris short head 0.65, extensor digitorum longus 0.8, extensor
//!   hallucis longus 0.75, flexor digiti minimi brevis 0.78, tibialis
//!   anterior 0.8 and tibialis posterior 0.78.
//!
//! Two of the paper's muscles are not in the shipped model and a neighbour
//! stands in, at the paper's value ([`STAND_INS`]): extensor digiti minimi, a
//! forearm extensor of the little finger that joins the extensor digitorum
//! (stand-in: extensor digitorum), and flexor digiti minimi brevis, the
//! flexor of the fifth toe's metatarsophalangeal joint (stand-in: flexor
//! digitorum brevis, the short flexor of the lateral four toes).
//!
//! Where the paper gives no value the presets make documented choices:
//! Trendelenburg = left gluteus medius/minimus weakness 0.1, waddling = the
//! same on both sides; leg-length discrepancy = the left shank (4 cm) or the
//! left thigh and shank (8 cm) scaled so that the leg is exactly that much
//! shorter at the neutral pose (the ratios are solved for the model at
//! hand), and the 8 cm case compensated by an 8 cm insole under the left
//! foot. The clinical variants of two presets keep their own names:
//! `stiff_knee_rectus_femoris` (rectus femoris contracture 0.8, the spastic
//! rectus of stiff-knee gait) and `crouch_hamstrings` (hamstring contracture 0.75).

use crate::conditions::Conditions;
use anatomy::{Anatomy, Side};

/// One change of a preset: which muscles (on which side; `None`: both), what change.
struct Change {
    muscles: &'static [&'static str],
    side: Option<Side>,
    weakness: Option<f64>,
    contracture: Option<f64>,
}

impl Change {
    const fn contracture(muscles: &'static [&'static str], value: f64) -> Change {
        Change {
            muscles,
            side: None,
            weakness: None,
            contracture: Some(value),
        }
    }

    const fn weakness(muscles: &'static [&'static str], side: Option<Side>, value: f64) -> Change {
        Change {
            muscles,
            side,
            weakness: Some(value),
            contracture: None,
        }
    }
}

/// Why a preset cannot be applied.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// No preset has this name.
    #[error("unknown preset '{0}' (known: {known})", known = PRESETS.join(", "))]
    Unknown(String),
    /// The model has none of the muscles a change of the preset names.
    #[error("preset '{preset}': the model has none of the muscles {muscles:?}")]
    NoMuscles {
        /// The preset.
        preset: String,
        /// The muscles of the change.
        muscles: &'static [&'static str],
    },
    /// A leg-length preset needs a body the model lacks.
    #[error("the leg-length presets need a body '{0}'")]
    NoBody(String),
    /// A body parameter could not be set.
    #[error("preset '{preset}': {source}")]
    Body {
        /// The preset.
        preset: String,
        /// The error setting the parameter.
        source: Box<anatomy::AnatomyError>,
    },
}

/// The paper's muscles the shipped model lacks, and the muscle that stands in for each.
pub const STAND_INS: [(&str, &str); 2] = [
    ("extensor digiti minimi", "extensor digitorum"),
    ("flexor digiti minimi brevis", "flexor digitorum brevis"),
];

const FOOT_DROP: &[&str] = &[
    "tibialis anterior",
    "extensor hallucis longus",
    "extensor digitorum longus",
];
const TRICEPS_SURAE: &[&str] = &[
    "gastrocnemius medial head",
    "gastrocnemius lateral head",
    "soleus",
];
const VASTI: &[&str] = &["vastus lateralis", "vastus medialis", "vastus intermedius"];
const GLUTEALS: &[&str] = &["gluteus maximus", "gluteus medius", "gluteus minimus"];
const HAMSTRINGS: &[&str] = &[
    "semimembranosus",
    "semitendinosus",
    "biceps femoris long head",
];
const HIP_ABDUCTORS: &[&str] = &["gluteus medius", "gluteus minimus"];

/// Names of the presets.
pub const PRESETS: [&str; 13] = [
    "healthy",
    "foot_drop",
    "equinus",
    "lumbar_hyperlordosis",
    "stiff_knee",
    "crouch",
    "trendelenburg",
    "waddling",
    "leg_length_4cm",
    "leg_length_8cm",
    "leg_length_8cm_insole",
    "stiff_knee_rectus_femoris",
    "crouch_hamstrings",
];

/// The muscle changes of preset `name` (empty for healthy and the leg-length presets).
fn changes(name: &str) -> Result<Vec<Change>, PresetError> {
    Ok(match name {
        "healthy" | "leg_length_4cm" | "leg_length_8cm" | "leg_length_8cm_insole" => vec![],
        "foot_drop" => vec![Change::weakness(FOOT_DROP, None, 0.05)],
        "equinus" => vec![Change::contracture(TRICEPS_SURAE, 0.8)],
        "lumbar_hyperlordosis" => vec![Change::contracture(&["psoas major"], 0.65)],
        "stiff_knee" => vec![
            Change::contracture(VASTI, 0.87),
            Change::contracture(&["tibialis posterior"], 0.78),
            Change::contracture(&["peroneus tertius"], 0.71),
            Change::contracture(GLUTEALS, 0.85),
            Change::contracture(&["extensor digiti minimi"], 0.87),
        ],
        "crouch" => vec![
            Change::contracture(&["adductor brevis"], 0.7),
            Change::contracture(&["psoas major"], 0.65),
            Change::contracture(&["biceps femoris short head"], 0.65),
            Change::contracture(&["extensor digitorum longus"], 0.8),
            Change::contracture(&["extensor hallucis longus"], 0.75),
            Change::contracture(&["flexor digiti minimi brevis"], 0.78),
            Change::contracture(&["tibialis anterior"], 0.8),
            Change::contracture(&["tibialis posterior"], 0.78),
        ],
        "trendelenburg" => vec![Change::weakness(HIP_ABDUCTORS, Some(Side::Left), 0.1)],
        "waddling" => vec![Change::weakness(HIP_ABDUCTORS, None, 0.1)],
        "stiff_knee_rectus_femoris" => vec![Change::contracture(&["rectus femoris"], 0.8)],
        "crouch_hamstrings" => vec![Change::contracture(HAMSTRINGS, 0.75)],
        _ => {
            return Err(PresetError::Unknown(name.to_string()));
        }
    })
}

/// The model's muscle for a muscle a preset names: itself, or its stand-in when the model lacks it.
fn present_or_stand_in<'a>(muscle: &'a str, anatomy: &Anatomy) -> &'a str {
    let present = |m: &str| anatomy.units.iter().any(|u| u.muscle == m);
    match STAND_INS.iter().find(|(lacking, _)| *lacking == muscle) {
        Some((_, stand_in)) if !present(muscle) => stand_in,
        _ => muscle,
    }
}

/// The conditions of preset `name` for `anatomy` (gait at the reference).
pub fn preset(name: &str, anatomy: &Anatomy) -> Result<Conditions, PresetError> {
    let changes = changes(name)?;
    let mut c = Conditions::healthy(anatomy.units.len());
    for ch in &changes {
        let muscles: Vec<&str> = ch
            .muscles
            .iter()
            .map(|m| present_or_stand_in(m, anatomy))
            .collect();
        let mut matched = 0;
        for (m, unit) in anatomy.units.iter().enumerate() {
            if muscles.contains(&unit.muscle.as_str()) && ch.side.is_none_or(|s| s == unit.side) {
                if let Some(w) = ch.weakness {
                    c.weakness[m] = w;
                }
                if let Some(x) = ch.contracture {
                    c.contracture[m] = x;
                }
                matched += 1;
            }
        }
        if matched == 0 {
            return Err(PresetError::NoMuscles {
                preset: name.to_string(),
                muscles: ch.muscles,
            });
        }
    }
    // The shortened segments (body parameter, and the body whose joint ends the segment) and by how much, m.
    let (segments, shortening): (&[(&str, &str)], f64) = match name {
        "leg_length_4cm" => (&[("body.shank_l", "TalusL")], 0.04),
        "leg_length_8cm" | "leg_length_8cm_insole" => (
            &[("body.thigh_l", "TibiaL"), ("body.shank_l", "TalusL")],
            0.08,
        ),
        _ => (&[], 0.0),
    };
    if !segments.is_empty() {
        let length = segments
            .iter()
            .map(|(_, end)| joint_drop(anatomy, end))
            .sum::<Result<f64, PresetError>>()?;
        for (p, _) in segments {
            c.body
                .set(p, 1.0 - shortening / length)
                .map_err(|source| PresetError::Body {
                    preset: name.to_string(),
                    source: Box::new(source),
                })?;
        }
    }
    if name == "leg_length_8cm_insole" {
        c.footwear.insole[0] = shortening;
    }
    Ok(c)
}

/// How far the joint of `body` lies below its parent's origin at the neutral pose, m
/// (the vertical length of the segment it ends: the thigh for `TibiaL`).
fn joint_drop(anatomy: &Anatomy, body: &str) -> Result<f64, PresetError> {
    let model = &anatomy.skeleton;
    let b = model
        .body_index(body)
        .ok_or_else(|| PresetError::NoBody(body.to_string()))?;
    Ok(-model.bodies[b].placement.pos.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_change_the_documented_units() {
        let a = Anatomy::shipped().unwrap();
        for name in PRESETS {
            let c = preset(name, &a).unwrap();
            let names: Vec<String> = a.muscles.unit_names();
            c.validate(&names).unwrap();
        }
        let fd = preset("foot_drop", &a).unwrap();
        let weak: Vec<&str> = a
            .units
            .iter()
            .zip(&fd.weakness)
            .filter(|(_, w)| **w == 0.05)
            .map(|(u, _)| u.muscle.as_str())
            .collect();
        assert!(!weak.is_empty() && weak.iter().all(|m| FOOT_DROP.contains(m)));
        // The paper's stiff knee: five values, the lacking forearm extensor by its stand-in.
        let sk = preset("stiff_knee", &a).unwrap();
        let contracture_of = |c: &Conditions, muscle: &str| -> Vec<f64> {
            a.units
                .iter()
                .zip(&c.contracture)
                .filter(|(u, _)| u.muscle == muscle)
                .map(|(_, x)| *x)
                .collect()
        };
        for (muscle, value) in [
            ("vastus lateralis", 0.87),
            ("tibialis posterior", 0.78),
            ("peroneus tertius", 0.71),
            ("gluteus maximus", 0.85),
            ("extensor digitorum", 0.87),
        ] {
            let x = contracture_of(&sk, muscle);
            assert!(
                !x.is_empty() && x.iter().all(|x| *x == value),
                "{muscle}: {x:?}"
            );
        }
        assert!(
            contracture_of(&sk, "rectus femoris")
                .iter()
                .all(|x| *x == 1.0)
        );
        let crouch = preset("crouch", &a).unwrap();
        assert!(
            contracture_of(&crouch, "flexor digitorum brevis")
                .iter()
                .all(|x| *x == 0.78)
        );
        assert!(
            contracture_of(&crouch, "semitendinosus")
                .iter()
                .all(|x| *x == 1.0)
        );
        let t = preset("trendelenburg", &a).unwrap();
        assert!(a.units.iter().zip(&t.weakness).all(|(u, w)| (*w < 1.0)
            == (HIP_ABDUCTORS.contains(&u.muscle.as_str()) && u.side == Side::Left)));
        // The shortening in metres: (1 − ratio) × the segments' vertical lengths.
        let drop = |b: &str| {
            -a.skeleton.bodies[a.skeleton.body_index(b).unwrap()]
                .placement
                .pos
                .y
        };
        let short = |c: &Conditions, p: &str| 1.0 - c.body.get(p).unwrap();
        let four = preset("leg_length_4cm", &a).unwrap();
        assert!((short(&four, "body.shank_l") * drop("TalusL") - 0.04).abs() < 1e-12);
        let eight = preset("leg_length_8cm", &a).unwrap();
        let shortening = short(&eight, "body.thigh_l") * drop("TibiaL")
            + short(&eight, "body.shank_l") * drop("TalusL");
        assert!((shortening - 0.08).abs() < 1e-12, "{shortening}");
        let insole = preset("leg_length_8cm_insole", &a).unwrap();
        assert_eq!(insole.body, eight.body);
        assert_eq!(insole.footwear.insole, [0.08, 0.0]);
        assert!(
            preset("nope", &a)
                .unwrap_err()
                .to_string()
                .contains("unknown preset")
        );
    }
}
