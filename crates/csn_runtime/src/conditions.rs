//! Conditions (paper §3): the gait goal and per-muscle deficits, their names,
//! ranges, validation and seeded sampling for training.
//!
//! Names and ranges are the model's (`anatomy::conditions`). Gait conditions
//! are ratios to the reference gait (stride and cadence, the paper's ±25 % domain). Muscle conditions follow the muscle engine:
//! weakness `c_w ∈ (0, 1]` scales f_max, contracture `c_c ∈ [0.5, 1]` the
//! optimal fibre and tendon slack lengths. Body proportions are the model's
//! ten ratios, applied by scaling and musculature retargeting at reset.
//! Footwear (an insole under either foot, `anatomy::footwear`) is part of the
//! conditions of an episode and of condition files, but not of the paper's
//! condition vector: no network sees it as an input.

use skeleton::SplitMix64;
use thiserror::Error;

/// An out-of-range or malformed condition.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("condition `{name}`: {message}")]
pub struct ConditionError {
    /// Stable name of the condition (e.g. `gait.stride`, `weakness.L_Soleus`).
    pub name: String,
    /// What is wrong, with the value.
    pub message: String,
}

use anatomy::Footwear;
pub use anatomy::conditions::{
    CADENCE_RANGE, CONTRACTURE_RANGE, Range, STRIDE_RANGE, WEAKNESS_RANGE,
};
use anatomy::footwear::{INSOLE_NAMES, INSOLE_RANGE};
use anatomy::scaling::{BODY_PARAMETERS, BodyParameters};

fn check(range: &Range, name: &str, v: f64) -> Result<(), ConditionError> {
    if v.is_finite() && v >= range.lo && v <= range.hi {
        Ok(())
    } else {
        Err(ConditionError {
            name: name.to_string(),
            message: format!("{v} is outside [{}, {}]", range.lo, range.hi),
        })
    }
}

/// The conditions of one episode.
#[derive(Clone, Debug, PartialEq)]
pub struct Conditions {
    /// The ten body-proportion ratios C_body (paper Eq. 2; see `anatomy::scaling`).
    pub body: BodyParameters,
    /// Stride length as a ratio of the reference stride.
    pub stride: f64,
    /// Cadence as a ratio of the reference cadence.
    pub cadence: f64,
    /// Weakness per muscle unit.
    pub weakness: Vec<f64>,
    /// Contracture per muscle unit.
    pub contracture: Vec<f64>,
    /// Insoles under the feet (not in the condition vector).
    pub footwear: Footwear,
}

impl Conditions {
    /// Healthy conditions at the reference gait for `n_units` muscles.
    pub fn healthy(n_units: usize) -> Conditions {
        Conditions {
            body: BodyParameters::default(),
            stride: 1.0,
            cadence: 1.0,
            weakness: vec![1.0; n_units],
            contracture: vec![1.0; n_units],
            footwear: Footwear::default(),
        }
    }

    /// Checks every value against its range; `unit_names` names the muscles.
    pub fn validate(&self, unit_names: &[String]) -> Result<(), ConditionError> {
        for (p, v) in BODY_PARAMETERS.iter().zip(self.body.values) {
            check(&p.range, p.name, v)?;
        }
        for (name, t) in INSOLE_NAMES.iter().zip(self.footwear.insole) {
            check(&INSOLE_RANGE, name, t)?;
        }
        check(&STRIDE_RANGE, "gait.stride", self.stride)?;
        check(&CADENCE_RANGE, "gait.cadence", self.cadence)?;
        for (what, values, range) in [
            ("weakness", &self.weakness, WEAKNESS_RANGE),
            ("contracture", &self.contracture, CONTRACTURE_RANGE),
        ] {
            if values.len() != unit_names.len() {
                return Err(ConditionError {
                    name: what.to_string(),
                    message: format!(
                        "{} values for {} muscle units",
                        values.len(),
                        unit_names.len()
                    ),
                });
            }
            for (v, n) in values.iter().zip(unit_names) {
                check(&range, &format!("{what}.{n}"), *v)?;
            }
        }
        Ok(())
    }
}

impl Conditions {
    /// Reads conditions from JSON text naming only what differs from healthy:
    /// `{"gait": {"stride": 1.1, "cadence": 0.9}, "body": {"thigh_l": 0.95},
    /// "weakness": {"L_Soleus": 0.5}, "contracture": {"R_Gastrocnemius_Medial": 0.8},
    /// "footwear": {"insole_l": 0.08}}` (insole thickness in m). Unknown keys or
    /// muscles and out-of-range values are errors naming the file and entry.
    pub fn from_json(
        text: &str,
        file: &str,
        unit_names: &[String],
    ) -> Result<Conditions, ConditionError> {
        let err = |name: &str, message: String| ConditionError {
            name: format!("{file}: {name}"),
            message,
        };
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| err("(file)", format!("invalid JSON: {e}")))?;
        let obj = v
            .as_object()
            .ok_or_else(|| err("(file)", "expected a JSON object".into()))?;
        let mut c = Conditions::healthy(unit_names.len());
        for (key, val) in obj {
            let entries = val
                .as_object()
                .ok_or_else(|| err(key, "expected an object of name: value".into()))?;
            for (name, x) in entries {
                let x = x.as_f64().ok_or_else(|| {
                    err(
                        &format!("{key}.{name}"),
                        format!("expected a number, got {x}"),
                    )
                })?;
                match key.as_str() {
                    "gait" => match name.as_str() {
                        "stride" => c.stride = x,
                        "cadence" => c.cadence = x,
                        _ => {
                            return Err(err(
                                &format!("gait.{name}"),
                                "unknown gait condition (expected stride or cadence)".into(),
                            ));
                        }
                    },
                    "body" => {
                        let full = format!("body.{name}");
                        let k = BODY_PARAMETERS
                            .iter()
                            .position(|p| p.name == full)
                            .ok_or_else(|| err(&full, "unknown body parameter".into()))?;
                        c.body.values[k] = x;
                    }
                    "footwear" => {
                        let full = format!("footwear.{name}");
                        let side =
                            INSOLE_NAMES
                                .iter()
                                .position(|n| *n == full)
                                .ok_or_else(|| {
                                    err(
                                        &full,
                                        "unknown footwear entry (expected insole_l or insole_r)"
                                            .into(),
                                    )
                                })?;
                        c.footwear.insole[side] = x;
                    }
                    "weakness" | "contracture" => {
                        let m = unit_names.iter().position(|n| n == name).ok_or_else(|| {
                            err(
                                &format!("{key}.{name}"),
                                "no muscle unit of that name".into(),
                            )
                        })?;
                        if key == "weakness" {
                            c.weakness[m] = x
                        } else {
                            c.contracture[m] = x
                        }
                    }
                    _ => return Err(err(
                        key,
                        "unknown section (expected gait, body, weakness, contracture or footwear)"
                            .into(),
                    )),
                }
            }
        }
        c.validate(unit_names).map_err(|e| ConditionError {
            name: format!("{file}: {}", e.name),
            message: e.message,
        })?;
        Ok(c)
    }

    /// The conditions as JSON in the format [`Conditions::from_json`] reads,
    /// naming only what differs from healthy.
    pub fn to_json(&self, unit_names: &[String]) -> serde_json::Value {
        use serde_json::{Map, Value, json};
        let differs = |pairs: Vec<(String, f64)>, default: f64| -> Map<String, Value> {
            pairs
                .into_iter()
                .filter(|(_, v)| *v != default)
                .map(|(n, v)| (n, json!(v)))
                .collect()
        };
        let short = |name: &str| name.split_once('.').map_or(name, |(_, n)| n).to_string();
        let units = |values: &[f64]| {
            differs(
                unit_names
                    .iter()
                    .cloned()
                    .zip(values.iter().copied())
                    .collect(),
                1.0,
            )
        };
        let sections = [
            (
                "gait",
                differs(
                    vec![
                        ("stride".into(), self.stride),
                        ("cadence".into(), self.cadence),
                    ],
                    1.0,
                ),
            ),
            (
                "body",
                differs(
                    BODY_PARAMETERS
                        .iter()
                        .map(|p| short(p.name))
                        .zip(self.body.values)
                        .collect(),
                    1.0,
                ),
            ),
            ("weakness", units(&self.weakness)),
            ("contracture", units(&self.contracture)),
            (
                "footwear",
                differs(
                    INSOLE_NAMES
                        .iter()
                        .map(|n| short(n))
                        .zip(self.footwear.insole)
                        .collect(),
                    0.0,
                ),
            ),
        ];
        Value::Object(
            sections
                .into_iter()
                .filter(|(_, m)| !m.is_empty())
                .map(|(k, m)| (k.to_string(), Value::Object(m)))
                .collect(),
        )
    }
}

/// The part of the condition space a network is trained on: which muscle
/// units vary, and the ranges sampled.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// Whether the body proportions vary (each over its range in `anatomy::scaling::BODY_PARAMETERS`).
    pub body: bool,
    /// Stride ratio range.
    pub stride: Range,
    /// Cadence ratio range.
    pub cadence: Range,
    /// Indices of the muscle units whose conditions vary (the rest stay healthy).
    pub muscles: Vec<usize>,
    /// Weakness range of the varying units.
    pub weakness: Range,
    /// Under uniform sampling a unit's weakness is `lo + (hi − lo) u^p`
    /// for `u` uniform in [0, 1] and this exponent `p`: 1 is uniform, 2 puts
    /// 40 % of the draws in the weakest sixth of the range (where the base fails).
    pub weakness_exponent: f64,
    /// Contracture range of the varying units.
    pub contracture: Range,
    /// How the varying units' conditions are drawn.
    pub muscle_draw: MuscleDraw,
    /// Insole thickness range, m, under one foot chosen at random (`None`: barefoot).
    pub insole: Option<Range>,
}

/// How a domain draws the conditions of its varying units.
#[derive(Clone, Debug, PartialEq)]
pub enum MuscleDraw {
    /// Each unit its own weakness and contracture.
    PerUnit,
    /// One weakness and one contracture per group of units (an anatomical
    /// muscle, or a functional group of muscles): `groups[g]` lists the
    /// group's varying units on the left and on the right side. Each group
    /// is affected with probability `affected`; an affected group's draw
    /// acts, with probability `unilateral`, on one side only (chosen at
    /// random; the other stays healthy), otherwise on both, and impairs it
    /// as `impairment` picks.
    PerMuscle {
        /// Per group: its units (left, right).
        groups: Vec<[Vec<usize>; 2]>,
        /// Probability of a one-sided condition, in [0, 1].
        unilateral: f64,
        /// Probability that a group takes a draw at all, in [0, 1]; the
        /// others stay healthy (a pathology touches a few muscles).
        affected: f64,
        /// What an affected group loses: its strength, its length or both.
        impairment: Impairment,
    },
}

/// The probabilities that an affected group is weakened only, contracted
/// only, or both (they sum to 1). Paresis and contracture are distinct
/// impairments in the clinic: a weak dorsiflexor (foot drop) keeps its
/// length, a contracted triceps surae (equinus) its strength.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impairment {
    /// Probability of weakness alone (contracture stays 1).
    pub weakness: f64,
    /// Probability of contracture alone (weakness stays 1).
    pub contracture: f64,
    /// Probability of both.
    pub both: f64,
}

impl Impairment {
    /// Every affected group takes both a weakness and a contracture.
    pub const BOTH: Impairment = Impairment {
        weakness: 0.0,
        contracture: 0.0,
        both: 1.0,
    };

    /// How far the three probabilities' sum may stray from 1 (decimal fractions in a config).
    pub const SUM_TOLERANCE: f64 = 1e-9;

    /// `(weakness, contracture)` of an affected group from its drawn values `w`
    /// and `x` (no random draw when every group takes both: the same seeds give
    /// the same conditions as before this choice existed).
    fn apply(&self, w: f64, x: f64, rng: &mut SplitMix64) -> (f64, f64) {
        if self.both >= 1.0 {
            return (w, x);
        }
        let u = rng.uniform(0.0, 1.0);
        if u < self.weakness {
            (w, 1.0)
        } else if u < self.weakness + self.contracture {
            (1.0, x)
        } else {
            (w, x)
        }
    }
}

impl Domain {
    /// The base network's domain in the paper: body and gait, healthy muscles.
    pub fn body_and_gait() -> Domain {
        Domain {
            body: true,
            ..Domain::gait_only()
        }
    }

    /// Gait goals only: reference body, healthy muscles.
    pub fn gait_only() -> Domain {
        Domain {
            body: false,
            stride: STRIDE_RANGE,
            cadence: CADENCE_RANGE,
            muscles: vec![],
            weakness: WEAKNESS_RANGE,
            weakness_exponent: 1.0,
            contracture: CONTRACTURE_RANGE,
            muscle_draw: MuscleDraw::PerUnit,
            insole: None,
        }
    }
}

/// How training samples conditions from a domain.
#[derive(Clone, Debug, PartialEq)]
pub enum Sampling {
    /// Uniform over every range.
    Uniform,
    /// The original's scheme: each varying value at one end of its range
    /// (chosen with equal probability) plus Gaussian noise of `sd`, kept inside the range.
    CornersPlusNoise {
        /// Standard deviation of the noise.
        sd: f64,
    },
    /// Always these conditions.
    Fixed(Conditions),
}

fn gaussian(rng: &mut SplitMix64) -> f64 {
    // Box–Muller.
    let u1 = rng.uniform(f64::MIN_POSITIVE, 1.0);
    let u2 = rng.uniform(0.0, 1.0);
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

fn draw(r: &Range, rng: &mut SplitMix64, sampling: &Sampling) -> f64 {
    match sampling {
        Sampling::CornersPlusNoise { sd } => {
            let end = if rng.next_u64() & 1 == 0 { r.lo } else { r.hi };
            (end + sd * gaussian(rng)).clamp(r.lo, r.hi)
        }
        _ => rng.uniform(r.lo, r.hi),
    }
}

impl Domain {
    /// One weakness draw (see [`Domain::weakness_exponent`]).
    fn draw_weakness(&self, rng: &mut SplitMix64, sampling: &Sampling) -> f64 {
        let (r, p) = (&self.weakness, self.weakness_exponent);
        match sampling {
            Sampling::Uniform if p != 1.0 => r.lo + (r.hi - r.lo) * rng.uniform(0.0, 1.0).powf(p),
            _ => draw(r, rng, sampling),
        }
    }

    /// Samples conditions for `n_units` muscles (seeded, deterministic).
    pub fn sample(&self, n_units: usize, rng: &mut SplitMix64, sampling: &Sampling) -> Conditions {
        if let Sampling::Fixed(c) = sampling {
            return c.clone();
        }
        let mut c = Conditions::healthy(n_units);
        if self.body {
            for (v, p) in c.body.values.iter_mut().zip(BODY_PARAMETERS.iter()) {
                *v = draw(&p.range, rng, sampling);
            }
        }
        c.stride = draw(&self.stride, rng, sampling);
        c.cadence = draw(&self.cadence, rng, sampling);
        match &self.muscle_draw {
            MuscleDraw::PerUnit => {
                for &m in &self.muscles {
                    c.weakness[m] = self.draw_weakness(rng, sampling);
                    c.contracture[m] = draw(&self.contracture, rng, sampling);
                }
            }
            MuscleDraw::PerMuscle {
                groups,
                unilateral,
                affected,
                impairment,
            } => {
                for sides in groups {
                    // No draw when every muscle is affected: the same seeds give the same conditions as before.
                    if *affected < 1.0 && rng.uniform(0.0, 1.0) >= *affected {
                        continue;
                    }
                    let (w, x) = impairment.apply(
                        self.draw_weakness(rng, sampling),
                        draw(&self.contracture, rng, sampling),
                        rng,
                    );
                    let both = sides.iter().all(|s| !s.is_empty());
                    let only = (both && rng.uniform(0.0, 1.0) < *unilateral)
                        .then(|| (rng.next_u64() & 1) as usize);
                    for (side, units) in sides.iter().enumerate() {
                        if only.is_some_and(|o| o != side) {
                            continue;
                        }
                        for &m in units {
                            c.weakness[m] = w;
                            c.contracture[m] = x;
                        }
                    }
                }
            }
        }
        if let Some(r) = &self.insole {
            let side = (rng.next_u64() & 1) as usize;
            c.footwear.insole[side] = draw(r, rng, sampling);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_values_are_named() {
        let names = vec!["L_Soleus".to_string(), "R_Soleus".to_string()];
        let mut c = Conditions::healthy(2);
        c.weakness[1] = 0.0;
        let e = c.validate(&names).unwrap_err();
        assert_eq!(e.name, "weakness.R_Soleus");
        c.weakness[1] = 1.0;
        c.stride = 1.4;
        assert_eq!(c.validate(&names).unwrap_err().name, "gait.stride");
    }

    #[test]
    fn json_conditions_name_their_errors() {
        let names = vec!["L_Soleus".to_string(), "R_Soleus".to_string()];
        let c = Conditions::from_json(r#"{"gait": {"stride": 1.1}, "body": {"thigh_l": 0.95}, "weakness": {"R_Soleus": 0.5}}"#, "c.json", &names).unwrap();
        assert_eq!(
            (c.stride, c.cadence, c.weakness[1], c.weakness[0]),
            (1.1, 1.0, 0.5, 1.0)
        );
        assert_eq!(c.body.get("body.thigh_l").unwrap(), 0.95);
        let e =
            Conditions::from_json(r#"{"body": {"thigh_l": 1.3}}"#, "c.json", &names).unwrap_err();
        assert!(
            e.name.ends_with("body.thigh_l") && e.message.contains("1.3"),
            "{e}"
        );
        let e = Conditions::from_json(r#"{"weakness": {"R_Solus": 0.5}}"#, "c.json", &names)
            .unwrap_err();
        assert_eq!(e.name, "c.json: weakness.R_Solus");
        let e = Conditions::from_json(r#"{"contracture": {"L_Soleus": 0.2}}"#, "c.json", &names)
            .unwrap_err();
        assert!(
            e.name.ends_with("contracture.L_Soleus") && e.message.contains("0.2"),
            "{e}"
        );
        let e = Conditions::from_json(r#"{"footwear": {"insole_r": -0.01}}"#, "c.json", &names)
            .unwrap_err();
        assert!(
            e.name == "c.json: footwear.insole_r" && e.message.contains("-0.01"),
            "{e}"
        );
        let e = Conditions::from_json(r#"{"footwear": {"heel_l": 0.01}}"#, "c.json", &names)
            .unwrap_err();
        assert_eq!(e.name, "c.json: footwear.heel_l");
    }

    #[test]
    fn json_conditions_round_trip() {
        let names = vec!["L_Soleus".to_string(), "R_Soleus".to_string()];
        let mut c = Conditions::healthy(2);
        assert_eq!(c.to_json(&names), serde_json::json!({}));
        c.cadence = 0.9;
        c.body.set("body.shank_l", 0.92).unwrap();
        c.weakness[1] = 0.3;
        c.contracture[0] = 0.8;
        c.footwear.insole[0] = 0.04;
        let text = c.to_json(&names).to_string();
        assert_eq!(Conditions::from_json(&text, "c.json", &names).unwrap(), c);
        assert!(
            text.contains(r#""footwear":{"insole_l":0.04}"#)
                && text.contains(r#""body":{"shank_l":0.92}"#),
            "{text}"
        );
    }

    #[test]
    fn sampling_is_seeded_and_in_range() {
        let d = Domain {
            muscles: vec![0, 3],
            ..Domain::gait_only()
        };
        for s in [Sampling::Uniform, Sampling::CornersPlusNoise { sd: 0.025 }] {
            let a = d.sample(5, &mut SplitMix64::new(4), &s);
            let b = d.sample(5, &mut SplitMix64::new(4), &s);
            assert_eq!(a, b);
            let names: Vec<String> = (0..5).map(|i| format!("m{i}")).collect();
            a.validate(&names).unwrap();
            assert_eq!(a.weakness[1], 1.0);
        }
    }

    #[test]
    fn per_muscle_draws_share_a_value_and_may_spare_one_side() {
        // Units 0, 1 a muscle's left lines, 2 its right; unit 3 a one-sided muscle; 4 stays healthy.
        let groups = vec![[vec![0, 1], vec![2]], [vec![3], vec![]]];
        let d = |unilateral| Domain {
            muscles: vec![0, 1, 2, 3],
            muscle_draw: MuscleDraw::PerMuscle {
                groups: groups.clone(),
                unilateral,
                affected: 1.0,
                impairment: Impairment::BOTH,
            },
            insole: Some(Range::new(0.0, 0.08)),
            ..Domain::gait_only()
        };
        let mut one_sided = 0;
        for seed in 0..200 {
            let c = d(0.5).sample(5, &mut SplitMix64::new(seed), &Sampling::Uniform);
            assert_eq!(
                c.weakness[0], c.weakness[1],
                "a muscle's lines share the draw"
            );
            assert_eq!(c.weakness[4], 1.0);
            let (left, right) = (c.weakness[0] < 1.0, c.weakness[2] < 1.0);
            assert!(left || right);
            if left != right {
                one_sided += 1;
            } else {
                assert_eq!(c.weakness[0], c.weakness[2]);
            }
            assert!(c.footwear.insole.iter().filter(|t| **t > 0.0).count() <= 1);
            let bilateral = d(0.0).sample(5, &mut SplitMix64::new(seed), &Sampling::Uniform);
            assert_eq!(bilateral.weakness[0], bilateral.weakness[2]);
        }
        assert!(
            (70..130).contains(&one_sided),
            "{one_sided} of 200 one-sided"
        );
    }

    #[test]
    fn an_impairment_weakens_or_contracts_or_both() {
        let d = Domain {
            muscles: vec![0, 1],
            muscle_draw: MuscleDraw::PerMuscle {
                groups: vec![[vec![0], vec![1]]],
                unilateral: 0.0,
                affected: 1.0,
                impairment: Impairment {
                    weakness: 0.5,
                    contracture: 0.3,
                    both: 0.2,
                },
            },
            ..Domain::gait_only()
        };
        let mut counts = [0; 3];
        for seed in 0..1000 {
            let c = d.sample(2, &mut SplitMix64::new(seed), &Sampling::Uniform);
            let (weak, short) = (c.weakness[0] < 1.0, c.contracture[0] < 1.0);
            assert!(weak || short, "an affected group is impaired");
            assert_eq!(
                (c.weakness[0], c.contracture[0]),
                (c.weakness[1], c.contracture[1])
            );
            counts[match (weak, short) {
                (true, false) => 0,
                (false, true) => 1,
                _ => 2,
            }] += 1;
        }
        // Three-sigma bands of 1000 draws at 0.5, 0.3 and 0.2.
        assert!((450..550).contains(&counts[0]), "{counts:?}");
        assert!((257..343).contains(&counts[1]), "{counts:?}");
        assert!((162..238).contains(&counts[2]), "{counts:?}");
    }

    #[test]
    fn a_weakness_exponent_draws_more_severe_weakness() {
        let d = |p| Domain {
            muscles: vec![0],
            weakness_exponent: p,
            ..Domain::gait_only()
        };
        let (lo, hi) = (WEAKNESS_RANGE.lo, WEAKNESS_RANGE.hi);
        let sixth = lo + (hi - lo) / 6.0;
        let share = |p| {
            (0..2000)
                .filter(|&seed| {
                    let c = d(p).sample(1, &mut SplitMix64::new(seed), &Sampling::Uniform);
                    assert!((lo..=hi).contains(&c.weakness[0]));
                    c.weakness[0] < sixth
                })
                .count()
        };
        // 1/6 and sqrt(1/6) = 0.41 of 2000 draws, with three-sigma bands.
        assert!((286..381).contains(&share(1.0)), "{}", share(1.0));
        assert!((756..877).contains(&share(2.0)), "{}", share(2.0));
    }

    #[test]
    fn per_muscle_draws_affect_a_fraction_of_the_muscles() {
        let groups: Vec<[Vec<usize>; 2]> =
            (0..10).map(|g| [vec![2 * g], vec![2 * g + 1]]).collect();
        let d = Domain {
            muscles: (0..20).collect(),
            muscle_draw: MuscleDraw::PerMuscle {
                groups,
                unilateral: 0.0,
                affected: 0.3,
                impairment: Impairment::BOTH,
            },
            ..Domain::gait_only()
        };
        let mut affected = 0;
        for seed in 0..100 {
            let c = d.sample(20, &mut SplitMix64::new(seed), &Sampling::Uniform);
            for g in 0..10 {
                assert_eq!(c.weakness[2 * g], c.weakness[2 * g + 1], "bilateral draws");
                affected += usize::from(c.weakness[2 * g] < 1.0);
            }
        }
        // 1000 muscles at p = 0.3: 300 ± 14.5 (1 SD); the band is ±4 SD.
        assert!(
            (242..358).contains(&affected),
            "{affected} of 1000 affected"
        );
    }
}
