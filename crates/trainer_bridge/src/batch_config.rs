//! The configuration of a batch of environments ([`crate::batch::EnvBatch`]),
//! read from JSON (a Python dict is converted with `json.dumps`).
//!
//! ```json
//! { "actuation": "torques",            // or "muscles" (default)
//!   "model": null,                     // project-format model file; default: the shipped model
//!   "horizon": 10.0,                   // episode length, s (a truncation)
//!   "sim_hz": 480, "control_hz": 30, "coordination_every": 2,
//!   "mirror": true, "pose_optimization": true,
//!   "action_scale": 0.04, "phase_scale": 0.001,     // rad and cycles per action unit
//!   "fall_height_ratio": 0.8, "max_trunk_tilt": 1.0, // termination: COM height / start, rad
//!   "torque_capacity": "control_step",               // or "simulation_step"
//!   "impact": { "allowance": 1.2, "sigma": 0.25 },   // the reward's foot-impact term,
//!                                                    // body weights (absent: off)
//!   "domain": { "body": false, "stride": [0.75, 1.25], "cadence": [0.75, 1.25],
//!               "muscles": ["L_Soleus", "R_Soleus"], "weakness": [0.2, 1.0], "contracture": [0.7, 1.0],
//!               "weakness_exponent": 1.0,     // weakness lo + (hi - lo) u^p; uniform sampling only
//!               "per_muscle": false,          // one draw per anatomical muscle instead of per unit
//!               "unilateral": 0.5,            // with per_muscle: probability that only one side takes it
//!               "affected": 0.25,             // with per_muscle: probability that a muscle takes a draw at all
//!               "groups": [["soleus", "gastrocnemius medial head"]], // with per_muscle: anatomical
//!                                             // muscles that share one draw (the others draw alone)
//!               "impairment": {"weakness": 0.4, "contracture": 0.4, "both": 0.2},
//!                                             // with per_muscle: what an affected muscle loses (default: both)
//!               "insole": [0.0, 0.08] },      // m, under one foot at random (absent: barefoot)
//!   "sampling": "uniform",             // or {"corners_plus_noise": 0.025} or {"fixed": <conditions JSON>}
//!   "cascade": { "manifest": "runs/pi0/csn.json", "children": ["base"] },
//!   "threads": 0,                      // worker threads; 0: one per core
//!   "record_coordination": 0,          // keep every k-th coordination problem (muscle mode); 0: off
//!   "muscle_network": null,            // an ONNX muscle network: the network coordinator drives the muscles
//!   "reference": null }                // or {"bvh": "walk.bvh", "symmetrise": false, "max_slide": 0.03}:
//!                                      // a motion-capture walk as the reference (motion::capture;
//!                                      // the file a .bvh clip or an OpenSim .mot, by its extension)
//! ```
//!
//! Every key is optional; omitted ones take the environment's defaults
//! (`csn_runtime::EnvConfig::default()`, the gait-only domain, uniform
//! sampling). `cascade` freezes the networks of a CSN manifest: the trained
//! network joins them as a new node subsuming `children` (names in the
//! manifest), its action composed with theirs by Eq. 13 with its own β.
//! `muscle_network` (muscle mode) coordinates with that network instead of
//! the exact QP; under a `cascade` it is the trained network's, composed with
//! the frozen networks' (which the manifest must list). With
//! `record_coordination` the kept problems are then labelled by the exact QP
//! at the states the networks lead to (DAgger).
//! Errors name the field and the value.

use csn_runtime::{
    Actuation, Conditions, Coordinator, Domain, EnvConfig, Impairment, Range, RewardConfig,
    Sampling, TorqueCapacity,
};
use motion::capture::CaptureOptions;
use serde_json::{Map, Value};
use std::path::PathBuf;

/// Frozen networks under the trained one.
#[derive(Clone, Debug, PartialEq)]
pub struct CascadeConfig {
    /// The CSN manifest of the frozen networks.
    pub manifest: PathBuf,
    /// Names (in the manifest) of the networks the trained one subsumes.
    pub children: Vec<String>,
}

/// A motion-capture walk as the reference motion.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceConfig {
    /// The walk's file: a BVH clip or OpenSim coordinates (`.mot`), read by its extension.
    pub bvh: PathBuf,
    /// Symmetrising and checks.
    pub options: CaptureOptions,
}

/// A per-muscle draw (`csn_runtime::MuscleDraw::PerMuscle`) as configured.
#[derive(Clone, Debug, PartialEq)]
pub struct PerMuscleDraw {
    /// Probability that an affected muscle's draw acts on one side only.
    pub unilateral: f64,
    /// Probability that a muscle is affected at all.
    pub affected: f64,
    /// Functional groups: anatomical muscle names that share one draw.
    pub groups: Vec<Vec<String>>,
    /// What an affected muscle or group loses.
    pub impairment: Impairment,
}

/// Everything a batch needs besides its size.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchConfig {
    /// Model file; `None`: the shipped model.
    pub model: Option<PathBuf>,
    /// The environment settings.
    pub env: EnvConfig,
    /// Muscle units named by the domain (resolved against the model at construction).
    pub domain_muscles: Vec<String>,
    /// The domain, `muscles` still empty (see `domain_muscles`).
    pub domain: Domain,
    /// With one draw per anatomical muscle (the groups are formed from the
    /// model at construction); `None`: per unit.
    pub per_muscle: Option<PerMuscleDraw>,
    /// Sampling scheme; `Fixed` conditions are parsed once the muscle names are known.
    pub sampling: SamplingConfig,
    /// Frozen networks, if the trained network is a cascade child.
    pub cascade: Option<CascadeConfig>,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Keep every k-th coordination problem (0: off).
    pub record_coordination: usize,
    /// The muscle network (ONNX) of the network coordinator; `None`: the exact QP.
    pub muscle_network: Option<PathBuf>,
    /// A captured reference (resolved against the model at construction); `None`: the generated cycle.
    pub reference: Option<ReferenceConfig>,
}

/// The sampling scheme as configured.
#[derive(Clone, Debug, PartialEq)]
pub enum SamplingConfig {
    /// A sampling that needs no model data.
    Ready(Sampling),
    /// Fixed conditions, as JSON text in `Conditions::from_json`'s format.
    Fixed(String),
}

impl SamplingConfig {
    /// The sampling for a model with muscle units `unit_names`.
    pub fn resolve(&self, unit_names: &[String]) -> Result<Sampling, BatchConfigError> {
        match self {
            SamplingConfig::Ready(s) => Ok(s.clone()),
            SamplingConfig::Fixed(text) => {
                Conditions::from_json(text, "VecEnv config field `sampling.fixed`", unit_names)
                    .map(Sampling::Fixed)
                    .map_err(|e| BatchConfigError::Sampling(e.to_string()))
            }
        }
    }
}

/// A VecEnv configuration that cannot be used: which field, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchConfigError {
    /// The text is not JSON.
    #[error("VecEnv config: invalid JSON: {0}")]
    Json(String),
    /// The JSON value (shown) is not an object.
    #[error("VecEnv config: expected an object, got {0}")]
    NotAnObject(String),
    /// A field has an invalid value, or is unknown or missing.
    #[error("VecEnv config: field `{field}`: {message}")]
    Field {
        /// The field's path (`domain.stride`).
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// The fixed conditions of `sampling.fixed` do not fit the model.
    #[error("{0}")]
    Sampling(String),
    /// The simulation and control rates do not fit together.
    #[error("VecEnv config: {0}")]
    Substeps(#[from] csn_runtime::config::SubstepsError),
}

fn err(field: &str, message: impl std::fmt::Display) -> BatchConfigError {
    BatchConfigError::Field {
        field: field.to_string(),
        message: message.to_string(),
    }
}

fn number(v: &Value, field: &str) -> Result<f64, BatchConfigError> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| err(field, format!("expected a finite number, got {v}")))
}

fn boolean(v: &Value, field: &str) -> Result<bool, BatchConfigError> {
    v.as_bool()
        .ok_or_else(|| err(field, format!("expected true or false, got {v}")))
}

fn count(v: &Value, field: &str) -> Result<usize, BatchConfigError> {
    v.as_u64()
        .map(|x| x as usize)
        .ok_or_else(|| err(field, format!("expected a non-negative integer, got {v}")))
}

fn string(v: &Value, field: &str) -> Result<String, BatchConfigError> {
    v.as_str()
        .map(str::to_string)
        .ok_or_else(|| err(field, format!("expected a string, got {v}")))
}

fn names(v: &Value, field: &str) -> Result<Vec<String>, BatchConfigError> {
    let list = v
        .as_array()
        .ok_or_else(|| err(field, format!("expected a list of names, got {v}")))?;
    list.iter()
        .enumerate()
        .map(|(i, x)| string(x, &format!("{field}[{i}]")))
        .collect()
}

/// A `[lo, hi]` range inside `allowed`.
fn range(v: &Value, field: &str, allowed: Range) -> Result<Range, BatchConfigError> {
    let pair = v
        .as_array()
        .filter(|a| a.len() == 2)
        .ok_or_else(|| err(field, format!("expected [lo, hi], got {v}")))?;
    let (lo, hi) = (number(&pair[0], field)?, number(&pair[1], field)?);
    if !(lo <= hi && lo >= allowed.lo && hi <= allowed.hi) {
        return Err(err(
            field,
            format!(
                "[{lo}, {hi}] is not an interval inside [{}, {}]",
                allowed.lo, allowed.hi
            ),
        ));
    }
    Ok(Range { lo, hi })
}

/// Calls `f` for each key of `obj`, refusing keys outside `known`.
fn fields(
    obj: &Map<String, Value>,
    prefix: &str,
    known: &[&str],
    mut f: impl FnMut(&str, &Value, &str) -> Result<(), BatchConfigError>,
) -> Result<(), BatchConfigError> {
    for (key, value) in obj {
        let field = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        if !known.contains(&key.as_str()) {
            return Err(err(
                &field,
                format!("unknown key (known: {})", known.join(", ")),
            ));
        }
        f(key, value, &field)?;
    }
    Ok(())
}

/// The reward's foot-impact term: `{"allowance": body weights, "sigma": (body weights)²}`.
fn impact(v: &Value, reward: &mut RewardConfig) -> Result<(), BatchConfigError> {
    let obj = v
        .as_object()
        .ok_or_else(|| err("impact", format!("expected an object, got {v}")))?;
    let mut allowance = None;
    fields(
        obj,
        "impact",
        &["allowance", "sigma"],
        |key, value, field| {
            let x = number(value, field)?;
            if x <= 0.0 {
                return Err(err(field, format!("must be > 0, got {x}")));
            }
            if key == "allowance" {
                allowance = Some(x);
            } else {
                reward.sigma_impact = x;
            }
            Ok(())
        },
    )?;
    reward.impact_allowance =
        allowance.ok_or_else(|| err("impact.allowance", "missing (the term needs it)"))?;
    Ok(())
}

fn domain(v: &Value, c: &mut BatchConfig) -> Result<(), BatchConfigError> {
    let obj = v
        .as_object()
        .ok_or_else(|| err("domain", format!("expected an object, got {v}")))?;
    let (mut per_muscle, mut unilateral, mut affected) = (false, None, None);
    let (mut groups, mut impairment_given) = (None, None);
    let (d, muscles) = (&mut c.domain, &mut c.domain_muscles);
    fields(
        obj,
        "domain",
        &[
            "body",
            "stride",
            "cadence",
            "muscles",
            "weakness",
            "weakness_exponent",
            "contracture",
            "per_muscle",
            "unilateral",
            "affected",
            "groups",
            "impairment",
            "insole",
        ],
        |key, value, field| {
            match key {
                "body" => d.body = boolean(value, field)?,
                "stride" => d.stride = range(value, field, csn_runtime::conditions::STRIDE_RANGE)?,
                "cadence" => {
                    d.cadence = range(value, field, csn_runtime::conditions::CADENCE_RANGE)?
                }
                "weakness" => {
                    d.weakness = range(value, field, csn_runtime::conditions::WEAKNESS_RANGE)?
                }
                "weakness_exponent" => {
                    let p = number(value, field)?;
                    if !(p > 0.0 && p.is_finite()) {
                        return Err(err(field, format!("a positive exponent, got {p}")));
                    }
                    d.weakness_exponent = p;
                }
                "contracture" => {
                    d.contracture = range(value, field, csn_runtime::conditions::CONTRACTURE_RANGE)?
                }
                "per_muscle" => per_muscle = boolean(value, field)?,
                "unilateral" => unilateral = Some(probability(value, field)?),
                "affected" => affected = Some(probability(value, field)?),
                "groups" => groups = Some(functional_groups(value, field)?),
                "impairment" => impairment_given = Some(impairment(value, field)?),
                "insole" => d.insole = Some(range(value, field, anatomy::footwear::INSOLE_RANGE)?),
                _ => *muscles = names(value, field)?,
            }
            Ok(())
        },
    )?;
    let given = [
        ("unilateral", unilateral.is_some()),
        ("affected", affected.is_some()),
        ("groups", groups.is_some()),
        ("impairment", impairment_given.is_some()),
    ];
    for (key, given) in given {
        if given && !per_muscle {
            return Err(err(
                &format!("domain.{key}"),
                "needs \"per_muscle\": true (it draws per muscle, not per unit)",
            ));
        }
    }
    c.per_muscle = per_muscle.then(|| PerMuscleDraw {
        unilateral: unilateral.unwrap_or(0.0),
        affected: affected.unwrap_or(1.0),
        groups: groups.unwrap_or_default(),
        impairment: impairment_given.unwrap_or(Impairment::BOTH),
    });
    Ok(())
}

/// `[["soleus", "gastrocnemius medial head"], ...]`: each anatomical muscle in one group at most.
fn functional_groups(v: &Value, field: &str) -> Result<Vec<Vec<String>>, BatchConfigError> {
    let list = v.as_array().ok_or_else(|| {
        err(
            field,
            format!("expected a list of lists of muscle names, got {v}"),
        )
    })?;
    let mut groups: Vec<Vec<String>> = Vec::new();
    for (i, g) in list.iter().enumerate() {
        let group = names(g, &format!("{field}[{i}]"))?;
        if let Some(m) = group
            .iter()
            .find(|m| groups.iter().flatten().any(|n| n == *m))
        {
            return Err(err(
                &format!("{field}[{i}]"),
                format!("'{m}' is already in an earlier group"),
            ));
        }
        groups.push(group);
    }
    Ok(groups)
}

/// `{"weakness": p, "contracture": q, "both": r}`, probabilities summing to 1 (absent ones 0).
fn impairment(v: &Value, field: &str) -> Result<Impairment, BatchConfigError> {
    let obj = v
        .as_object()
        .ok_or_else(|| err(field, format!("expected an object, got {v}")))?;
    let mut p = Impairment {
        weakness: 0.0,
        contracture: 0.0,
        both: 0.0,
    };
    fields(
        obj,
        field,
        &["weakness", "contracture", "both"],
        |key, value, f| {
            let x = probability(value, f)?;
            match key {
                "weakness" => p.weakness = x,
                "contracture" => p.contracture = x,
                _ => p.both = x,
            }
            Ok(())
        },
    )?;
    let sum = p.weakness + p.contracture + p.both;
    if (sum - 1.0).abs() > Impairment::SUM_TOLERANCE {
        return Err(err(
            field,
            format!("the probabilities must sum to 1, got {sum}"),
        ));
    }
    Ok(p)
}

fn probability(v: &Value, field: &str) -> Result<f64, BatchConfigError> {
    let p = number(v, field)?;
    if !(0.0..=1.0).contains(&p) {
        return Err(err(field, format!("a probability in [0, 1], got {p}")));
    }
    Ok(p)
}

fn sampling(v: &Value) -> Result<SamplingConfig, BatchConfigError> {
    match v {
        Value::String(s) if s == "uniform" => Ok(SamplingConfig::Ready(Sampling::Uniform)),
        Value::Object(o) if o.len() == 1 && o.contains_key("corners_plus_noise") => {
            let sd = number(&o["corners_plus_noise"], "sampling.corners_plus_noise")?;
            if sd < 0.0 {
                return Err(err(
                    "sampling.corners_plus_noise",
                    format!("the noise sd must be >= 0, got {sd}"),
                ));
            }
            Ok(SamplingConfig::Ready(Sampling::CornersPlusNoise { sd }))
        }
        Value::Object(o) if o.len() == 1 && o.contains_key("fixed") => {
            Ok(SamplingConfig::Fixed(o["fixed"].to_string()))
        }
        other => Err(err(
            "sampling",
            format!(
                "expected \"uniform\", {{\"corners_plus_noise\": sd}} or {{\"fixed\": conditions}}, got {other}"
            ),
        )),
    }
}

fn cascade(v: &Value) -> Result<CascadeConfig, BatchConfigError> {
    let obj = v
        .as_object()
        .ok_or_else(|| err("cascade", format!("expected an object, got {v}")))?;
    let (mut manifest, mut children) = (None, None);
    fields(
        obj,
        "cascade",
        &["manifest", "children"],
        |key, value, field| {
            match key {
                "manifest" => manifest = Some(PathBuf::from(string(value, field)?)),
                _ => children = Some(names(value, field)?),
            }
            Ok(())
        },
    )?;
    let manifest = manifest.ok_or_else(|| {
        err(
            "cascade.manifest",
            "missing (the CSN manifest of the frozen networks)",
        )
    })?;
    let children = children.ok_or_else(|| {
        err(
            "cascade.children",
            "missing (names of the frozen networks the trained one subsumes)",
        )
    })?;
    if children.is_empty() {
        return Err(err(
            "cascade.children",
            "must name at least one frozen network",
        ));
    }
    Ok(CascadeConfig { manifest, children })
}

fn reference(v: &Value) -> Result<ReferenceConfig, BatchConfigError> {
    let obj = v
        .as_object()
        .ok_or_else(|| err("reference", format!("expected an object, got {v}")))?;
    let (mut bvh, mut options) = (None, CaptureOptions::default());
    fields(
        obj,
        "reference",
        &["bvh", "symmetrise", "max_slide"],
        |key, value, field| {
            match key {
                "bvh" => bvh = Some(PathBuf::from(string(value, field)?)),
                "symmetrise" => options.symmetrise = boolean(value, field)?,
                _ => {
                    options.max_slide = number(value, field).and_then(|x| {
                        if x > 0.0 {
                            Ok(x)
                        } else {
                            Err(err(field, format!("must be > 0 m, got {x}")))
                        }
                    })?
                }
            }
            Ok(())
        },
    )?;
    let bvh = bvh.ok_or_else(|| {
        err(
            "reference.bvh",
            "missing (the motion-capture walk, .bvh or OpenSim .mot)",
        )
    })?;
    Ok(ReferenceConfig { bvh, options })
}

impl BatchConfig {
    /// Parses the JSON text of a configuration.
    pub fn from_json(text: &str) -> Result<BatchConfig, BatchConfigError> {
        let v: Value =
            serde_json::from_str(text).map_err(|e| BatchConfigError::Json(e.to_string()))?;
        let obj = v
            .as_object()
            .ok_or_else(|| BatchConfigError::NotAnObject(v.to_string()))?;
        let mut c = BatchConfig {
            model: None,
            env: EnvConfig::default(),
            domain_muscles: vec![],
            domain: Domain::gait_only(),
            per_muscle: None,
            sampling: SamplingConfig::Ready(Sampling::Uniform),
            cascade: None,
            threads: 0,
            record_coordination: 0,
            muscle_network: None,
            reference: None,
        };
        let known = [
            "actuation",
            "model",
            "horizon",
            "sim_hz",
            "control_hz",
            "coordination_every",
            "mirror",
            "pose_optimization",
            "action_scale",
            "phase_scale",
            "fall_height_ratio",
            "max_trunk_tilt",
            "torque_capacity",
            "impact",
            "domain",
            "sampling",
            "cascade",
            "threads",
            "record_coordination",
            "muscle_network",
            "reference",
        ];
        let positive = |value: &Value, field: &str| {
            number(value, field).and_then(|x| {
                if x > 0.0 {
                    Ok(x)
                } else {
                    Err(err(field, format!("must be > 0, got {x}")))
                }
            })
        };
        fields(obj, "", &known, |key, value, field| {
            match key {
                "actuation" => {
                    c.env.actuation = match value.as_str() {
                        Some("muscles") => Actuation::Muscles,
                        Some("torques") => Actuation::Torques,
                        _ => {
                            return Err(err(
                                field,
                                format!("expected \"muscles\" or \"torques\", got {value}"),
                            ));
                        }
                    }
                }
                "model" => {
                    c.model = if value.is_null() {
                        None
                    } else {
                        Some(PathBuf::from(string(value, field)?))
                    }
                }
                "horizon" => c.env.horizon = positive(value, field)?,
                "action_scale" => c.env.action_scale = positive(value, field)?,
                "phase_scale" => c.env.phase_scale = positive(value, field)?,
                "fall_height_ratio" => {
                    c.env.fall_height_ratio = number(value, field).and_then(|r| {
                        if (0.0..1.0).contains(&r) {
                            Ok(r)
                        } else {
                            Err(err(field, format!("must be in [0, 1), got {r}")))
                        }
                    })?
                }
                "max_trunk_tilt" => c.env.max_trunk_tilt = positive(value, field)?,
                "torque_capacity" => {
                    c.env.torque_capacity = match value.as_str() {
                        Some("control_step") => TorqueCapacity::EveryControlStep,
                        Some("simulation_step") => TorqueCapacity::EverySimulationStep,
                        _ => {
                            return Err(err(
                                field,
                                format!(
                                    "expected \"control_step\" or \"simulation_step\", got {value}"
                                ),
                            ));
                        }
                    }
                }
                "sim_hz" => c.env.sim_hz = number(value, field)?,
                "control_hz" => c.env.control_hz = number(value, field)?,
                "coordination_every" => c.env.coordination_every = count(value, field)?,
                "mirror" => c.env.mirror = boolean(value, field)?,
                "pose_optimization" => {
                    c.env.pose_optimization = boolean(value, field)?.then(Default::default)
                }
                "impact" => impact(value, &mut c.env.reward)?,
                "domain" => domain(value, &mut c)?,
                "sampling" => c.sampling = sampling(value)?,
                "cascade" => {
                    c.cascade = if value.is_null() {
                        None
                    } else {
                        Some(cascade(value)?)
                    }
                }
                "threads" => c.threads = count(value, field)?,
                "reference" => {
                    c.reference = if value.is_null() {
                        None
                    } else {
                        Some(reference(value)?)
                    }
                }
                "muscle_network" => {
                    c.muscle_network = if value.is_null() {
                        None
                    } else {
                        Some(PathBuf::from(string(value, field)?))
                    };
                    c.env.coordinator = if c.muscle_network.is_some() {
                        Coordinator::Network
                    } else {
                        Coordinator::ExactQp
                    };
                }
                _ => c.record_coordination = count(value, field)?,
            }
            Ok(())
        })?;
        c.env.substeps()?;
        if c.domain.weakness_exponent != 1.0
            && !matches!(c.sampling, SamplingConfig::Ready(Sampling::Uniform))
        {
            return Err(err(
                "domain.weakness_exponent",
                format!(
                    "applies under uniform sampling only, got {} with `sampling` {}",
                    c.domain.weakness_exponent,
                    obj.get("sampling")
                        .map_or("unset".to_string(), Value::to_string)
                ),
            ));
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error message of an invalid config.
    fn config_error(json: &str) -> String {
        BatchConfig::from_json(json).unwrap_err().to_string()
    }

    #[test]
    fn defaults_and_fields() {
        let c = BatchConfig::from_json("{}").unwrap();
        assert_eq!(
            (c.env.clone(), c.domain.clone(), c.threads),
            (EnvConfig::default(), Domain::gait_only(), 0)
        );
        let c = BatchConfig::from_json(
            r#"{"actuation": "torques", "horizon": 4, "domain": {"stride": [0.9, 1.1], "muscles": ["L_Soleus"]}, "sampling": {"corners_plus_noise": 0.02}}"#,
        )
        .unwrap();
        assert_eq!(c.env.actuation, Actuation::Torques);
        assert_eq!(
            (c.env.horizon, c.domain.stride.lo, c.domain.stride.hi),
            (4.0, 0.9, 1.1)
        );
        assert_eq!(c.domain_muscles, vec!["L_Soleus".to_string()]);
        assert_eq!(
            c.sampling,
            SamplingConfig::Ready(Sampling::CornersPlusNoise { sd: 0.02 })
        );
    }

    #[test]
    fn errors_name_field_and_value() {
        let e = config_error(r#"{"actuaton": "torques"}"#);
        assert!(e.contains("`actuaton`") && e.contains("unknown key"), "{e}");
        let c = BatchConfig::from_json(
            r#"{"domain": {"muscles": ["L_Soleus"], "per_muscle": true, "unilateral": 0.25, "affected": 0.5, "insole": [0.0, 0.05]}}"#,
        )
        .unwrap();
        assert_eq!(
            c.per_muscle,
            Some(PerMuscleDraw {
                unilateral: 0.25,
                affected: 0.5,
                groups: vec![],
                impairment: Impairment::BOTH,
            })
        );
        let grouped = BatchConfig::from_json(
            r#"{"domain": {"per_muscle": true, "groups": [["soleus", "plantaris"]], "impairment": {"weakness": 0.5, "contracture": 0.5}}}"#,
        )
        .unwrap();
        let draw = grouped.per_muscle.unwrap();
        assert_eq!(
            draw.groups,
            vec![vec!["soleus".to_string(), "plantaris".to_string()]]
        );
        assert_eq!((draw.impairment.weakness, draw.impairment.both), (0.5, 0.0));
        let e = config_error(
            r#"{"domain": {"per_muscle": true, "impairment": {"weakness": 0.5, "both": 0.6}}}"#,
        );
        assert!(
            e.contains("`domain.impairment`") && e.contains("1.1"),
            "{e}"
        );
        let e = config_error(
            r#"{"domain": {"per_muscle": true, "groups": [["soleus"], ["soleus", "plantaris"]]}}"#,
        );
        assert!(
            e.contains("`domain.groups[1]`") && e.contains("soleus"),
            "{e}"
        );
        assert_eq!(c.domain.insole, Some(Range { lo: 0.0, hi: 0.05 }));
        let c = BatchConfig::from_json(r#"{"impact": {"allowance": 1.2, "sigma": 0.1}}"#).unwrap();
        assert_eq!(
            (c.env.reward.impact_allowance, c.env.reward.sigma_impact),
            (1.2, 0.1)
        );
        let e = config_error(r#"{"impact": {"sigma": 0.1}}"#);
        assert!(e.contains("`impact.allowance`"), "{e}");
        let e = config_error(r#"{"impact": {"allowance": -1}}"#);
        assert!(e.contains("`impact.allowance`") && e.contains("-1"), "{e}");
        let e = config_error(r#"{"domain": {"unilateral": 0.5}}"#);
        assert!(
            e.contains("`domain.unilateral`") && e.contains("per_muscle"),
            "{e}"
        );
        let e = config_error(r#"{"domain": {"affected": 0.5}}"#);
        assert!(e.contains("`domain.affected`"), "{e}");
        let e = config_error(r#"{"domain": {"per_muscle": true, "unilateral": 2}}"#);
        assert!(e.contains("[0, 1], got 2"), "{e}");
        let e = config_error(r#"{"domain": {"stride": [0.5, 1.0]}}"#);
        assert!(
            e.contains("`domain.stride`") && e.contains("[0.5, 1]"),
            "{e}"
        );
        let c =
            BatchConfig::from_json(r#"{"phase_scale": 0.002, "fall_height_ratio": 0.7, "max_trunk_tilt": 0.9, "torque_capacity": "simulation_step"}"#).unwrap();
        assert_eq!(
            (
                c.env.phase_scale,
                c.env.fall_height_ratio,
                c.env.max_trunk_tilt
            ),
            (0.002, 0.7, 0.9)
        );
        assert_eq!(c.env.torque_capacity, TorqueCapacity::EverySimulationStep);
        let e = config_error(r#"{"fall_height_ratio": 1.2}"#);
        assert!(
            e.contains("`fall_height_ratio`") && e.contains("1.2"),
            "{e}"
        );
        let e = config_error(r#"{"torque_capacity": "sometimes"}"#);
        assert!(
            e.contains("`torque_capacity`") && e.contains("sometimes"),
            "{e}"
        );
        let c = BatchConfig::from_json(
            r#"{"reference": {"bvh": "walk.bvh", "symmetrise": true}, "muscle_network": "m.onnx"}"#,
        )
        .unwrap();
        let r = c.reference.unwrap();
        assert_eq!(
            (r.bvh, r.options.symmetrise),
            (PathBuf::from("walk.bvh"), true)
        );
        assert_eq!(
            (c.muscle_network, c.env.coordinator),
            (Some(PathBuf::from("m.onnx")), Coordinator::Network)
        );
        let e = config_error(r#"{"reference": {"symmetrise": true}}"#);
        assert!(
            e.contains("`reference.bvh`") && e.contains("missing"),
            "{e}"
        );
        let e = config_error(r#"{"reference": {"bvh": "w.bvh", "max_slide": 0}}"#);
        assert!(e.contains("`reference.max_slide`"), "{e}");
        let e = config_error(r#"{"horizon": -1}"#);
        assert!(e.contains("`horizon`") && e.contains("-1"), "{e}");
        let e = config_error(r#"{"control_hz": 7}"#);
        assert!(e.contains("whole number"), "{e}");
        let e = config_error(r#"{"cascade": {"manifest": "csn.json"}}"#);
        assert!(e.contains("`cascade.children`"), "{e}");
        let e = config_error(r#"{"sampling": "corners"}"#);
        assert!(e.contains("`sampling`") && e.contains("\"corners\""), "{e}");
        let e = config_error(
            r#"{"domain": {"weakness_exponent": 2}, "sampling": {"corners_plus_noise": 0.02}}"#,
        );
        assert!(
            e.contains("`domain.weakness_exponent`") && e.contains("corners_plus_noise"),
            "{e}"
        );
    }
}
