//! Pathology presets (paper §6.1) as conditions for a musculoskeletal model.
//!
//! Muscles are selected by their anatomical name in the model file, so the
//! presets work on any model with those muscles. Values the paper gives are
//! used as such (foot drop: dorsiflexor weakness 0.05; equinus: triceps surae
//! contracture 0.8; lumbar hyperlordosis: psoas contracture 0.65); the
//! others are documented choices: stiff knee = rectus femoris contracture 0.8
//! (the spastic rectus of stiff-knee gait), crouch = hamstring contracture
//! 0.75, Trendelenburg = left gluteus medius/minimus weakness 0.1, waddling =
//! the same on both sides, leg-length discrepancy = the left shank (4 cm) or
//! the left thigh and shank (8 cm) scaled so that the leg is exactly that much
//! shorter at the neutral pose (the ratios are solved for the model at hand),
//! and the 8 cm case compensated by an 8 cm insole under the left foot.

use crate::conditions::Conditions;
use anatomy::{Anatomy, Side};

/// One preset: which muscles, what change.
struct Change {
    muscles: &'static [&'static str],
    side: Option<Side>,
    weakness: Option<f64>,
    contracture: Option<f64>,
}

const DORSIFLEXORS: &[&str] = &[
    "tibialis anterior",
    "extensor digitorum longus",
    "extensor hallucis longus",
    "peroneus tertius",
];
const TRICEPS_SURAE: &[&str] = &[
    "gastrocnemius medial head",
    "gastrocnemius lateral head",
    "soleus",
];
const HAMSTRINGS: &[&str] = &[
    "semimembranosus",
    "semitendinosus",
    "biceps femoris long head",
];
const HIP_ABDUCTORS: &[&str] = &["gluteus medius", "gluteus minimus"];

/// Names of the presets.
pub const PRESETS: [&str; 11] = [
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
];

/// The conditions of preset `name` for `anatomy` (gait at the reference).
pub fn preset(name: &str, anatomy: &Anatomy) -> Result<Conditions, String> {
    let change = |muscles, side, weakness, contracture| {
        vec![Change {
            muscles,
            side,
            weakness,
            contracture,
        }]
    };
    let changes: Vec<Change> = match name {
        "healthy" => vec![],
        "foot_drop" => change(DORSIFLEXORS, None, Some(0.05), None),
        "equinus" => change(TRICEPS_SURAE, None, None, Some(0.8)),
        "lumbar_hyperlordosis" => change(&["psoas major"], None, None, Some(0.65)),
        "stiff_knee" => change(&["rectus femoris"], None, None, Some(0.8)),
        "crouch" => change(HAMSTRINGS, None, None, Some(0.75)),
        "trendelenburg" => change(HIP_ABDUCTORS, Some(Side::Left), Some(0.1), None),
        "waddling" => change(HIP_ABDUCTORS, None, Some(0.1), None),
        "leg_length_4cm" | "leg_length_8cm" | "leg_length_8cm_insole" => vec![],
        _ => {
            return Err(format!(
                "unknown preset '{name}' (known: {})",
                PRESETS.join(", ")
            ));
        }
    };
    let mut c = Conditions::healthy(anatomy.units.len());
    for ch in &changes {
        let mut matched = 0;
        for (m, unit) in anatomy.units.iter().enumerate() {
            if ch.muscles.contains(&unit.muscle.as_str()) && ch.side.is_none_or(|s| s == unit.side)
            {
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
            return Err(format!(
                "preset '{name}': the model has none of the muscles {:?}",
                ch.muscles
            ));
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
            .sum::<Result<f64, String>>()?;
        for (p, _) in segments {
            c.body
                .set(p, 1.0 - shortening / length)
                .map_err(|e| format!("preset '{name}': {e}"))?;
        }
    }
    if name == "leg_length_8cm_insole" {
        c.footwear.insole[0] = shortening;
    }
    Ok(c)
}

/// How far the joint of `body` lies below its parent's origin at the neutral pose, m
/// (the vertical length of the segment it ends: the thigh for `TibiaL`).
fn joint_drop(anatomy: &Anatomy, body: &str) -> Result<f64, String> {
    let model = &anatomy.skeleton;
    let b = model
        .body_index(body)
        .ok_or_else(|| format!("the leg-length presets need a body '{body}'"))?;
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
        assert!(!weak.is_empty() && weak.iter().all(|m| DORSIFLEXORS.contains(m)));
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
        assert!(preset("nope", &a).unwrap_err().contains("unknown preset"));
    }
}
