//! `gaitnet soak`: the shipped policy under long load. Episodes run back to
//! back on two long-lived environments, one per coordinator (the exact QP
//! and the muscle networks, alternating), over conditions drawn from the
//! base network's domain (body proportions and gait goals) with every third
//! episode a pathology preset, from random start phases. Each episode ends
//! by its horizon, a named termination (fall, tilt, instability: a
//! non-finite state caught), an error, a panic (caught, the environment
//! rebuilt) or a non-finite state that got past the environment's checks.
//! The JSON summary (rewritten atomically every minute and at the end)
//! counts them, with unconverged QP solves and resident memory over time.
//!
//! `--corners` runs each corner of the domain once per coordinator instead:
//! every body proportion at its minimum and maximum with the others at 1,
//! and the four stride × cadence corners.

use crate::error::CliError;
use crate::interrupt::StopFlag;
use anatomy::scaling::BODY_PARAMETERS;
use clap::Args;
use csn_runtime::{
    Actuation, Conditions, Controller, Coordination, Coordinator, Domain, Env, EnvConfig,
    Termination,
};
use serde_json::{Value, json};
use skeleton::SplitMix64;
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args)]
pub struct SoakArgs {
    /// Wall-clock minutes to run (ignored with --corners).
    #[arg(long, default_value_t = 60.0)]
    minutes: f64,
    /// Summary file (JSON).
    #[arg(long)]
    out: PathBuf,
    /// Seed of the condition draws and start phases.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Simulated seconds per episode.
    #[arg(long, default_value_t = 10.0)]
    horizon: f64,
    /// CSN manifest with muscle networks; default the shipped GaitNet policy.
    #[arg(long)]
    policy: Option<PathBuf>,
    /// Each corner of the domain once per coordinator, instead of random draws.
    #[arg(long)]
    corners: bool,
}

/// Seconds between resident-memory samples.
const MEMORY_SAMPLE_S: f64 = 10.0;
/// Seconds between summary rewrites.
const SUMMARY_EVERY_S: f64 = 60.0;
/// Memory growth is measured from this time (the issue's "after the first
/// five minutes": allocator pools and caches have settled), or from a
/// quarter of the run when it is shorter than 20 minutes.
const MEMORY_REFERENCE_S: f64 = 300.0;
/// Problems listed in the summary (all are counted).
const MAX_LISTED_PROBLEMS: usize = 100;
/// Every this many episodes, one is a pathology preset.
const PRESET_EVERY: usize = 3;

/// What one episode runs.
struct Plan {
    label: String,
    conditions: Conditions,
    coordinator: Coordinator,
    phase: f64,
}

/// How an episode ended: a summary key and its detail.
struct Ending {
    kind: &'static str,
    detail: String,
}

impl Ending {
    fn new(kind: &'static str, detail: impl Into<String>) -> Ending {
        Ending {
            kind,
            detail: detail.into(),
        }
    }

    fn from_termination(t: &Termination) -> Ending {
        Ending::new(t.kind(), t.to_string())
    }

    /// Horizon and named terminations are how an episode should end.
    fn is_problem(&self) -> bool {
        matches!(self.kind, "error" | "panic" | "non-finite state propagated")
    }
}

/// One finished episode.
struct Episode {
    ending: Ending,
    simulated_s: f64,
    control_steps: u64,
    unconverged: usize,
}

/// The environments (one per coordinator) and the controller they share.
struct Rig {
    horizon: f64,
    /// The shipped model, for the presets.
    anatomy: anatomy::Anatomy,
    qp: Env,
    network: Env,
    controller: Controller,
}

impl Rig {
    fn new(manifest: &Path, horizon: f64) -> Result<Rig, CliError> {
        let anatomy = anatomy::Anatomy::shipped()?;
        let mut controller = Controller::load(
            manifest,
            &anatomy.skeleton,
            Some(&anatomy.muscles),
            Coordination::Network,
            1,
        )?;
        let networks =
            controller
                .muscle_networks
                .take()
                .ok_or_else(|| CliError::NoMuscleNetworks {
                    manifest: manifest.to_path_buf(),
                })?;
        let env = |anatomy, coordinator| {
            let cfg = EnvConfig {
                actuation: Actuation::Muscles,
                coordinator,
                horizon,
                ..Default::default()
            };
            Env::with_anatomy(anatomy, cfg, Domain::gait_only())
        };
        let qp = env(anatomy.clone(), Coordinator::ExactQp)?;
        let mut network = env(anatomy.clone(), Coordinator::Network)?;
        network.set_muscle_networks(networks)?;
        Ok(Rig {
            horizon,
            anatomy,
            qp,
            network,
            controller,
        })
    }

    /// Runs `plan` to its end; a panic is caught and the rig rebuilt.
    fn run(&mut self, plan: &Plan, stop: &StopFlag) -> Result<Episode, CliError> {
        let outcome = catch_unwind(AssertUnwindSafe(|| self.episode(plan, stop)));
        match outcome {
            Ok(episode) => Ok(episode),
            Err(payload) => {
                let message = payload
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()));
                *self = Rig::new(&self.controller.manifest.clone(), self.horizon)?;
                let ending = Ending::new(
                    "panic",
                    message.unwrap_or_else(|| "a panic without a message".into()),
                );
                Ok(Episode {
                    ending,
                    simulated_s: 0.0,
                    control_steps: 0,
                    unconverged: 0,
                })
            }
        }
    }

    fn episode(&mut self, plan: &Plan, stop: &StopFlag) -> Episode {
        let env = match plan.coordinator {
            Coordinator::ExactQp => &mut self.qp,
            Coordinator::Network => &mut self.network,
        };
        let mut episode = Episode {
            ending: Ending::new("horizon", ""),
            simulated_s: 0.0,
            control_steps: 0,
            unconverged: 0,
        };
        if let Err(e) = env.reset(plan.conditions.clone(), plan.phase) {
            episode.ending = Ending::new("error", format!("reset: {e}"));
            return episode;
        }
        loop {
            if stop.raised() {
                episode.ending = Ending::new("interrupted", "");
                break;
            }
            let out = match env.step_csn(
                &mut self.controller.cascade.csn,
                &self.controller.cascade.domains,
            ) {
                Ok((out, _)) => out,
                Err(e) => {
                    episode.ending = Ending::new("error", e.to_string());
                    break;
                }
            };
            episode.control_steps += 1;
            episode.simulated_s = env.time();
            episode.unconverged += out.unconverged_solves;
            let (q, v) = env.state_qv();
            if ![&out.state[..], q, v, env.activations()]
                .iter()
                .all(|xs| xs.iter().all(|x| x.is_finite()))
            {
                episode.ending = Ending::new(
                    "non-finite state propagated",
                    format!("at t = {:.4} s", env.time()),
                );
                break;
            }
            if let Some(t) = &out.terminated {
                episode.ending = Ending::from_termination(t);
                break;
            }
            if out.truncated {
                break;
            }
        }
        episode
    }
}

/// The process's resident memory, MB (Linux `/proc/self/status`; `None` elsewhere).
fn resident_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// The `i`-th episode of a random soak.
fn random_plan(
    i: usize,
    rng: &mut SplitMix64,
    anatomy: &anatomy::Anatomy,
) -> Result<Plan, CliError> {
    let coordinator = if i.is_multiple_of(2) {
        Coordinator::ExactQp
    } else {
        Coordinator::Network
    };
    let (label, conditions) = if i % PRESET_EVERY == PRESET_EVERY - 1 {
        let name =
            csn_runtime::presets::PRESETS[(i / PRESET_EVERY) % csn_runtime::presets::PRESETS.len()];
        (
            format!("preset {name}"),
            csn_runtime::presets::preset(name, anatomy)?,
        )
    } else {
        (
            "domain draw".to_string(),
            Domain::body_and_gait().sample(
                anatomy.muscles.len(),
                rng,
                &csn_runtime::Sampling::Uniform,
            ),
        )
    };
    Ok(Plan {
        label,
        conditions,
        coordinator,
        phase: rng.uniform(0.0, 1.0),
    })
}

/// The corners of the base network's domain, each with both coordinators.
fn corner_plans(units: &[String]) -> Vec<Plan> {
    let domain = Domain::body_and_gait();
    let mut corners: Vec<(String, Conditions)> = vec![];
    for (k, p) in BODY_PARAMETERS.iter().enumerate() {
        for (end, value) in [("min", p.range.lo), ("max", p.range.hi)] {
            let mut c = Conditions::healthy(units.len());
            c.body.values[k] = value;
            corners.push((format!("{} {end} ({value})", p.name), c));
        }
    }
    for stride in [domain.stride.lo, domain.stride.hi] {
        for cadence in [domain.cadence.lo, domain.cadence.hi] {
            let mut c = Conditions::healthy(units.len());
            (c.stride, c.cadence) = (stride, cadence);
            corners.push((format!("stride {stride} × cadence {cadence}"), c));
        }
    }
    corners
        .into_iter()
        .flat_map(|(label, conditions)| {
            [Coordinator::ExactQp, Coordinator::Network].map(|coordinator| Plan {
                label: label.clone(),
                conditions: conditions.clone(),
                coordinator,
                phase: 0.1,
            })
        })
        .collect()
}

/// Running totals of a soak.
#[derive(Default)]
struct Tally {
    episodes: usize,
    simulated_s: f64,
    control_steps: u64,
    unconverged: usize,
    ended: BTreeMap<&'static str, usize>,
    by_coordinator: BTreeMap<&'static str, (usize, f64)>,
    /// Per condition source ("domain draw", "preset NAME"): ending → episodes.
    by_condition: BTreeMap<String, BTreeMap<&'static str, usize>>,
    problems: Vec<Value>,
    problem_count: usize,
    memory: Vec<(f64, f64)>,
}

impl Tally {
    fn add(&mut self, plan: &Plan, episode: &Episode, units: &[String]) {
        self.episodes += 1;
        self.simulated_s += episode.simulated_s;
        self.control_steps += episode.control_steps;
        self.unconverged += episode.unconverged;
        *self.ended.entry(episode.ending.kind).or_default() += 1;
        let c = self
            .by_coordinator
            .entry(plan.coordinator.name())
            .or_default();
        (c.0, c.1) = (c.0 + 1, c.1 + episode.simulated_s);
        *self
            .by_condition
            .entry(plan.label.clone())
            .or_default()
            .entry(episode.ending.kind)
            .or_default() += 1;
        if episode.ending.is_problem() {
            self.problem_count += 1;
            if self.problems.len() < MAX_LISTED_PROBLEMS {
                self.problems.push(json!({
                    "episode": self.episodes - 1,
                    "label": plan.label,
                    "coordinator": plan.coordinator.name(),
                    "phase": plan.phase,
                    "conditions": plan.conditions.to_json(units),
                    "ended_by": episode.ending.kind,
                    "detail": episode.ending.detail,
                }));
            }
        }
    }

    fn summary(&self, args: &SoakArgs, wall: f64, ended_by: &str) -> Value {
        let reference_s = MEMORY_REFERENCE_S.min(wall / 4.0);
        let reference = self
            .memory
            .iter()
            .find(|(t, _)| *t >= reference_s)
            .or(self.memory.last())
            .map(|m| m.1);
        let end = self.memory.last().map(|m| m.1);
        let growth = reference.zip(end).map(|(r, e)| 100.0 * (e - r) / r);
        json!({
            "seed": args.seed,
            "horizon_s": args.horizon,
            "minutes_requested": args.minutes,
            "wall_s": wall,
            "ended_by": ended_by,
            "episodes": self.episodes,
            "simulated_s": self.simulated_s,
            "control_steps": self.control_steps,
            "real_time_factor": self.simulated_s / wall.max(f64::MIN_POSITIVE),
            "by_coordinator": self.by_coordinator.iter().map(|(k, (n, s))| (k.to_string(), json!({"episodes": n, "simulated_s": s}))).collect::<serde_json::Map<_, _>>(),
            "episodes_ended_by": self.ended,
            "ended_by_condition": self.by_condition,
            "panics": self.ended.get("panic").copied().unwrap_or(0),
            "errors": self.ended.get("error").copied().unwrap_or(0),
            "non_finite_states_caught": self.ended.get("instability").copied().unwrap_or(0),
            "non_finite_states_propagated": self.ended.get("non-finite state propagated").copied().unwrap_or(0),
            "unconverged_qp_solves": self.unconverged,
            "problems": self.problems,
            "memory": {
                "reference_s": reference_s,
                "resident_mb_at_reference": reference,
                "resident_mb_at_end": end,
                "growth_percent": growth,
                "samples_s_mb": self.memory,
            },
        })
    }
}

fn write_summary(path: &Path, summary: &Value) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(summary).map_err(CliError::Encode)?;
    Ok(gait_analysis::output::write_atomically(
        path,
        text.as_bytes(),
    )?)
}

pub fn run(args: &SoakArgs) -> Result<(), CliError> {
    for (flag, value) in [("--horizon", args.horizon), ("--minutes", args.minutes)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(CliError::NotPositive { flag, value });
        }
    }
    let manifest = match &args.policy {
        Some(p) => p.clone(),
        None => csn_runtime::manifest::shipped_policy(Actuation::Muscles)
            .ok_or(CliError::NoShippedPolicy)?,
    };
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        gait_analysis::output::check_writable(dir)?;
    }
    let stop = StopFlag::install()?;
    let mut rig = Rig::new(&manifest, args.horizon)?;
    if args.corners {
        return corners(args, &mut rig, &stop);
    }
    let units = rig.anatomy.muscles.unit_names();
    let mut rng = SplitMix64::new(args.seed);
    let (t0, mut tally) = (Instant::now(), Tally::default());
    let (mut next_sample, mut next_summary) = (0.0, SUMMARY_EVERY_S);
    let deadline = 60.0 * args.minutes;
    let mut ended_by = "time";
    while t0.elapsed().as_secs_f64() < deadline {
        let wall = t0.elapsed().as_secs_f64();
        if wall >= next_sample {
            tally.memory.extend(resident_mb().map(|mb| (wall, mb)));
            next_sample += MEMORY_SAMPLE_S;
        }
        if wall >= next_summary {
            write_summary(&args.out, &tally.summary(args, wall, "running"))?;
            next_summary += SUMMARY_EVERY_S;
        }
        let plan = random_plan(tally.episodes, &mut rng, &rig.anatomy)?;
        let episode = rig.run(&plan, &stop)?;
        if episode.ending.kind == "interrupted" {
            ended_by = "interrupted";
            break;
        }
        tally.add(&plan, &episode, &units);
    }
    let wall = t0.elapsed().as_secs_f64();
    tally.memory.extend(resident_mb().map(|mb| (wall, mb)));
    let summary = tally.summary(args, wall, ended_by);
    write_summary(&args.out, &summary)?;
    println!(
        "{} episodes, {:.0} s simulated in {wall:.0} s; ended by {}; memory {} MB at {:.0} s, {} MB at the end; wrote {}",
        tally.episodes,
        tally.simulated_s,
        summary["episodes_ended_by"],
        summary["memory"]["resident_mb_at_reference"],
        summary["memory"]["reference_s"].as_f64().unwrap_or(0.0),
        summary["memory"]["resident_mb_at_end"],
        args.out.display()
    );
    if tally.problem_count > 0 {
        return Err(CliError::Problems {
            count: tally.problem_count,
            what: "episodes",
            summary: args.out.clone(),
        });
    }
    if ended_by == "interrupted" {
        Err(CliError::SoakInterrupted {
            summary: Some(args.out.clone()),
        })
    } else {
        Ok(())
    }
}

/// `--corners`: one episode per corner and coordinator, a table printed and written.
fn corners(args: &SoakArgs, rig: &mut Rig, stop: &StopFlag) -> Result<(), CliError> {
    let units = rig.anatomy.muscles.unit_names();
    let t0 = Instant::now();
    let mut rows = vec![];
    let mut problems = 0;
    println!("| condition | coordinator | ended by | seconds |\n| --- | --- | --- | --- |");
    for plan in corner_plans(&units) {
        let episode = rig.run(&plan, stop)?;
        if episode.ending.kind == "interrupted" {
            return Err(CliError::SoakInterrupted { summary: None });
        }
        problems += usize::from(episode.ending.is_problem());
        let ended = if episode.ending.detail.is_empty() {
            episode.ending.kind.to_string()
        } else {
            episode.ending.detail.clone()
        };
        println!(
            "| {} | {} | {ended} | {:.2} |",
            plan.label,
            plan.coordinator.name(),
            episode.simulated_s
        );
        rows.push(json!({
            "condition": plan.label,
            "coordinator": plan.coordinator.name(),
            "ended_by": episode.ending.kind,
            "detail": episode.ending.detail,
            "simulated_s": episode.simulated_s,
            "unconverged_qp_solves": episode.unconverged,
        }));
    }
    let summary = json!({ "horizon_s": args.horizon, "phase": 0.1, "wall_s": t0.elapsed().as_secs_f64(), "corners": rows });
    write_summary(&args.out, &summary)?;
    if problems > 0 {
        return Err(CliError::Problems {
            count: problems,
            what: "corners",
            summary: args.out.clone(),
        });
    }
    Ok(())
}
