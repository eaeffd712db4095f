//! `gaitnet simulate`: a headless run of the environment, written to a folder.
//!
//! The controller is a cascade of ONNX policies (`--policy MANIFEST`; on the
//! shipped model the shipped policy of the actuation mode by default,
//! `csn_runtime::manifest::shipped_policy`); `--no-policy` (or a model
//! without a shipped policy) tracks the reference gait with zero action. `--coordinator network` replaces the exact coordination QP
//! by the manifest's muscle regression networks (its `muscle` entries,
//! `csn_runtime::muscle_net`). The run folder is `gait_analysis::trajectory`'s (one row per
//! 30 Hz control step): `trajectory.csv` (time, phase, cycle, q by DoF
//! coordinate), `contacts.csv` (ground force and centre of pressure per
//! contact body), in muscle mode `activations.csv`, `muscle_forces.csv` and
//! `metabolic.csv` (Bhargava et al. 2004 model), `model.json` (the simulated
//! skeleton), plus `rewards.csv` (each term) and `summary.json`.
//!
//! `--playback` plays the kinematic reference gait instead (no physics;
//! contact from foot height, `gait_analysis::playback`); `--report` writes
//! the clinical gait report into `OUT/report` afterwards (`gaitnet report`).

use clap::{Args, ValueEnum};
use csn_runtime::{Actuation, Conditions, Coordinator, Domain, Env, EnvConfig, Termination};
use gait_analysis::Trajectory;
use gait_analysis::playback::{PlaybackOptions, playback};
use indicatif::{ProgressBar, ProgressStyle};
use motion::capture::{CaptureOptions, load_captured_cycle};
use motion::reference_gait::{GaitParams, reference_cycle};
use muscle_sim::{Bhargava2004, EnergyRate};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use crate::error::CliError;
use crate::interrupt::StopFlag;

/// `--coordinator`: who sets the activations in muscle mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CoordinatorArg {
    /// The exact coordination QP.
    Qp,
    /// The muscle regression networks of the `--policy` manifest.
    Network,
}

/// `--mot-convention`: the sign convention of an OpenSim `.mot` reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MotConventionArg {
    /// Rajagopal et al. 2016 (and 2015, and Rajagopal–Lai–Uhlrich 2023): knee flexion positive.
    Rajagopal,
    /// gait2392 / gait2354 (and Hamner 2010): knee flexion negative.
    Gait2392,
}

#[derive(Args)]
pub struct SimulateArgs {
    /// Musculoskeletal model file (the project's JSON; `gaitnet convert` brings
    /// MASS-XML files), or `gaitnet` for the reference files; default: the shipped model.
    #[arg(long)]
    model: Option<String>,
    /// Conditions file (JSON: gait, body, weakness, contracture and footwear entries that differ from healthy).
    #[arg(long)]
    conditions: Option<PathBuf>,
    /// Pathology preset (paper §6.1).
    #[arg(long, conflicts_with = "conditions", value_parser = clap::builder::PossibleValuesParser::new(csn_runtime::presets::PRESETS))]
    preset: Option<String>,
    /// Conditions drawn, with this seed, from the base network's training
    /// domain (body proportions and gait goals, uniform over their ranges),
    /// as training draws them; summary.json lists them.
    #[arg(long, conflicts_with_all = ["conditions", "preset"])]
    domain_sample: Option<u64>,
    /// CSN manifest of the controller. Default on the shipped model: the
    /// shipped policy of the mode (muscles: assets/policies/gaitnet, --torque:
    /// assets/policies/torque); on another model, zero action (the reference tracked by stable PD).
    #[arg(long)]
    policy: Option<PathBuf>,
    /// Zero action even where a shipped policy exists.
    #[arg(long, conflicts_with = "policy")]
    no_policy: bool,
    /// Muscle coordinator: `qp` (exact QP) or `network` (the muscle networks of the policy's manifest).
    #[arg(long, value_enum, default_value_t = CoordinatorArg::Qp, conflicts_with = "torque")]
    coordinator: CoordinatorArg,
    /// ONNX Runtime intra-op threads per network.
    #[arg(long, default_value_t = 1)]
    onnx_threads: usize,
    /// Stable-PD torques (clipped to the muscles' capacity) instead of muscles.
    #[arg(long)]
    torque: bool,
    /// Simulated seconds.
    #[arg(long, default_value_t = 5.0)]
    seconds: f64,
    /// Start phase in [0, 1).
    #[arg(long, default_value_t = 0.1)]
    phase: f64,
    /// Start from the optimised initial pose (paper Eq. 11) instead of the
    /// reference pose and velocity at the start phase, which is where training starts.
    #[arg(long)]
    optimize_start: bool,
    /// Output folder (created).
    #[arg(long)]
    out: PathBuf,
    /// Play the kinematic reference gait (no physics, contact from foot height) instead of simulating.
    #[arg(long, conflicts_with_all = ["policy", "torque"])]
    playback: bool,
    /// Write the clinical gait report into OUT/report afterwards.
    #[arg(long)]
    report: bool,
    /// A walk as the reference motion instead of the generated cycle, read
    /// by its extension: a motion-capture clip (`.bvh`) or an OpenSim
    /// inverse-kinematics result (`.mot`, coordinates of the Rajagopal or
    /// gait2392/gait2354 models); one cycle cut from it and retargeted onto
    /// the model (joint and coordinate names, scale and checks: the
    /// `motion::capture` docs).
    #[arg(long)]
    reference: Option<PathBuf>,
    /// With --reference: make the captured cycle left/right symmetric.
    #[arg(long, requires = "reference")]
    symmetrise: bool,
    /// With a `.mot` --reference: the sign convention of its knee and toe
    /// coordinates; by default the model named in its header, else the sign
    /// of its knee flexion.
    #[arg(long, requires = "reference", value_enum)]
    mot_convention: Option<MotConventionArg>,
    /// Frames per second of the run folder's files: the control rate (30,
    /// the default), the simulation rate (480), or a rate between whose
    /// frames are whole simulation steps that divide the control step
    /// (60, 120, 240). Each frame's ground force is its mean over the frame.
    #[arg(long, conflicts_with = "playback")]
    frame_rate: Option<f64>,
}

pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        return Err(CliError::NotPositive {
            flag: "--seconds",
            value: args.seconds,
        });
    }
    let (anatomy, _) = crate::models::load_anatomy(args.model.as_deref())?;
    let model = anatomy.skeleton.clone();
    let actuation = if args.torque {
        Actuation::Torques
    } else {
        Actuation::Muscles
    };
    let unit_names: Vec<String> = anatomy.muscles.unit_names();
    let conditions = match (&args.conditions, &args.preset, args.domain_sample) {
        (_, Some(name), _) => csn_runtime::presets::preset(name, &anatomy)?,
        (Some(p), None, _) => {
            let text = std::fs::read_to_string(p).map_err(|source| CliError::Read {
                path: p.clone(),
                source,
            })?;
            Conditions::from_json(&text, &p.display().to_string(), &unit_names)?
        }
        (None, None, Some(seed)) => Domain::body_and_gait().sample(
            unit_names.len(),
            &mut skeleton::SplitMix64::new(seed),
            &csn_runtime::Sampling::Uniform,
        ),
        (None, None, None) => Conditions::healthy(unit_names.len()),
    };
    let coordinator = match args.coordinator {
        CoordinatorArg::Qp => Coordinator::ExactQp,
        CoordinatorArg::Network => Coordinator::Network,
    };
    let pose_optimization = args.optimize_start.then(Default::default);
    let mut cfg = EnvConfig {
        actuation,
        coordinator,
        horizon: args.seconds,
        pose_optimization,
        ..Default::default()
    };
    if let Some(path) = &args.reference {
        let opts = CaptureOptions {
            symmetrise: args.symmetrise,
            opensim_convention: args.mot_convention.map(|c| match c {
                MotConventionArg::Rajagopal => motion::opensim::Convention::Rajagopal,
                MotConventionArg::Gait2392 => motion::opensim::Convention::Gait2392,
            }),
            ..Default::default()
        };
        let captured = load_captured_cycle(&model, path, &opts)?;
        println!("reference: {}: {}", path.display(), captured.describe());
        cfg = cfg.with_captured_reference(captured.cycle);
    }
    if args.playback {
        return play(args, &model, &conditions, &cfg);
    }
    let control_hz = cfg.control_hz;
    let policy = controller_policy(args);
    match &policy {
        Some(p) => println!(
            "controller: CSN policy {}{}",
            p.display(),
            if args.policy.is_none() {
                " (the shipped policy of this mode; --no-policy for zero action)"
            } else {
                ""
            }
        ),
        None => println!("controller: zero action (the reference tracked by stable PD)"),
    }
    let coordination = match coordinator {
        Coordinator::ExactQp => csn_runtime::Coordination::ExactQp,
        Coordinator::Network => csn_runtime::Coordination::Network,
    };
    let mut controller = match &policy {
        Some(p) => Some(csn_runtime::Controller::load(
            p,
            &model,
            Some(&anatomy.muscles),
            coordination,
            args.onnx_threads,
        )?),
        None if coordinator == Coordinator::Network => {
            return Err(CliError::NetworkWithoutPolicy);
        }
        None => None,
    };
    let muscle_networks = controller.as_mut().and_then(|c| c.muscle_networks.take());
    let held = motion::reference_gait::hinges_held_at_neutral(&model).unwrap_or_default();
    if !held.is_empty() {
        println!(
            "reference gait: hinges held at neutral by the PD controller (axes not sagittal): {}",
            held.join(", ")
        );
    }
    let mut env = Env::with_anatomy(anatomy, cfg, Domain::gait_only())?;
    if let Some(hz) = args.frame_rate {
        env.set_frame_rate(hz)?;
    }
    if let Some(nets) = muscle_networks {
        env.set_muscle_networks(nets)?;
    }
    env.reset(conditions.clone(), args.phase)?;
    gait_analysis::output::check_writable(&args.out)?;
    let stop = StopFlag::install()?;

    let contact_names: Vec<String> = env
        .contacts()
        .iter()
        .map(|c| model.bodies[c.body].name.clone())
        .collect();
    let muscles = !unit_names.is_empty();
    let mut traj = Trajectory::new(
        &contact_names,
        muscles.then(|| unit_names.clone()),
        muscles,
        muscles,
    );
    let energy = Bhargava2004::default();
    let mut rates = vec![EnergyRate::default(); unit_names.len()];
    let mut rewards = String::from("time,head,stride,velocity,energy,total\n");
    let steps = (args.seconds * control_hz).round() as u64;
    let bar = ProgressBar::new(steps);
    bar.set_style(ProgressStyle::with_template(
        "{bar:40} {pos}/{len} control steps {elapsed}",
    )?);
    let zero = vec![0.0; env.action_dim()];
    let (mut end, mut reward_sum, mut n, mut unconverged) = (RunEnd::Horizon, 0.0, 0u64, 0usize);
    // A metabolic-rate failure inside a frame, taken after its step.
    let energy_failure = std::cell::Cell::new(None);
    let mut record = |env: &Env| {
        let power = match (env.muscles(), env.muscle_data()) {
            (Some(m), Some(md)) => match energy.rates(m, md, None, &mut rates) {
                Ok(power) => Some(power),
                Err(e) => {
                    energy_failure.set(Some(e));
                    return;
                }
            },
            _ => None,
        };
        let clock = env.clock();
        let (q, _) = env.state_qv();
        traj.push_frame(env.time(), clock.phi, clock.cycle, q);
        traj.push_contacts(env.frame_contacts().iter().map(|c| (c.force, c.cop)));
        if let (Some(md), Some(power)) = (env.muscle_data(), power) {
            traj.push_muscles(env.activations(), md.forces());
            traj.metabolic_power
                .get_or_insert_with(Vec::new)
                .push(power);
        }
    };
    let t0 = Instant::now();
    for _ in 0..steps {
        if stop.raised() {
            end = RunEnd::Interrupted;
            break;
        }
        let step = match &mut controller {
            Some(c) => env
                .step_csn_observed(&mut c.cascade.csn, &c.cascade.domains, &mut record)
                .map(|(out, _)| out),
            None => env.step_observed(&zero, &mut record),
        };
        let out = match step {
            Ok(out) => out,
            Err(e) => {
                end = RunEnd::Failed(e.into());
                break;
            }
        };
        if let Some(e) = energy_failure.take() {
            end = RunEnd::Failed(e.into());
            break;
        }
        let t = env.time();
        unconverged += out.unconverged_solves;
        let r = out.reward;
        let _ = writeln!(
            rewards,
            "{t},{},{},{},{},{}",
            r.head, r.stride, r.velocity, r.energy, r.total
        );
        reward_sum += r.total;
        n += 1;
        bar.inc(1);
        if let Some(term) = out.terminated {
            end = RunEnd::Terminated(term);
            break;
        }
        if out.truncated {
            break;
        }
    }
    bar.finish_and_clear();
    let wall = t0.elapsed().as_secs_f64();
    let simulated = traj.time.last().copied().unwrap_or(0.0);
    let write = |name: &str, text: &str| {
        gait_analysis::output::write_atomically(&args.out.join(name), text.as_bytes())
    };
    traj.write(env.model(), &args.out)?;
    write("rewards.csv", &rewards)?;
    let summary = serde_json::json!({
        "model": model.source,
        "policy": policy.as_ref().map(|p| p.display().to_string()),
        "actuation": if actuation == Actuation::Muscles { "muscles" } else { "torques" },
        "coordinator": coordinator.name(),
        "muscles": unit_names.len(),
        "conditions": conditions.to_json(&unit_names),
        "reference_source": args.reference.as_ref().map_or_else(|| "generated".to_string(), |p| p.display().to_string()),
        "reference": env.reference().map(|c| serde_json::json!({
            "stride_m": c.stride,
            "cadence_steps_per_min": c.cadence(),
            "speed_m_s": c.speed(),
        })),
        "hinges_held_at_neutral": held,
        "requested_s": args.seconds,
        "simulated_s": simulated,
        "control_steps": n,
        "frame_rate_hz": env.frame_rate(),
        "ended_by": end.label(),
        "error": match &end { RunEnd::Failed(e) => Some(e.to_string()), _ => None },
        "unconverged_qp_solves": unconverged,
        "mean_reward": if n > 0 { reward_sum / n as f64 } else { 0.0 },
        "real_time_factor": simulated / wall,
    });
    // summary.json last: its presence marks a run folder whose other files are complete.
    write(
        "summary.json",
        &serde_json::to_string_pretty(&summary).map_err(CliError::Encode)?,
    )?;
    println!(
        "simulated {simulated:.2} s in {wall:.2} s ({:.1}x real time), ended by {}; wrote {}",
        simulated / wall,
        end.label(),
        args.out.display()
    );
    if unconverged > 0 {
        println!(
            "warning: {unconverged} coordination QP solves stopped at their iteration limit before the KKT tolerance (summary.json: unconverged_qp_solves)"
        );
    }
    match end {
        RunEnd::Failed(e) => Err(CliError::SimulationFailed {
            time: simulated,
            steps: n,
            out: args.out.clone(),
            source: Box::new(e),
        }),
        RunEnd::Interrupted => Err(CliError::Interrupted {
            time: simulated,
            steps: n,
            out: args.out.clone(),
        }),
        _ => finish(args),
    }
}

/// How a simulated run ended (`summary.json`: `ended_by`).
enum RunEnd {
    /// The requested seconds were simulated.
    Horizon,
    /// The environment ended the episode (fall, tilt, instability).
    Terminated(Termination),
    /// SIGINT, SIGTERM or SIGHUP.
    Interrupted,
    /// A step failed (policy, coordination, muscle network), or its metabolic rates.
    Failed(CliError),
}

impl RunEnd {
    fn label(&self) -> String {
        match self {
            RunEnd::Horizon => "horizon".into(),
            RunEnd::Terminated(t) => t.to_string(),
            RunEnd::Interrupted => "interrupted".into(),
            RunEnd::Failed(_) => "error".into(),
        }
    }
}

/// The manifest that drives the run: `--policy`, else in torque mode on the
/// shipped model the shipped torque-mode policy where it exists, else none.
fn controller_policy(args: &SimulateArgs) -> Option<PathBuf> {
    if args.no_policy {
        return None;
    }
    args.policy.clone().or_else(|| {
        let actuation = if args.torque {
            Actuation::Torques
        } else {
            Actuation::Muscles
        };
        let shipped =
            csn_runtime::manifest::shipped_policy(actuation).filter(|_| args.model.is_none())?;
        Some(shipped.canonicalize().unwrap_or(shipped))
    })
}

/// `--report`: the gait report of the run just written.
fn finish(args: &SimulateArgs) -> Result<(), CliError> {
    if args.report {
        crate::report::report(&args.out, &args.out.join("report"), None)
    } else {
        Ok(())
    }
}

/// `--playback`: the reference gait of the conditions' stride and cadence, played kinematically.
fn play(
    args: &SimulateArgs,
    model: &skeleton::Model,
    conditions: &Conditions,
    cfg: &EnvConfig,
) -> Result<(), CliError> {
    if conditions.body != anatomy::BodyParameters::default() || !conditions.footwear.is_barefoot() {
        return Err(CliError::PlaybackConditions);
    }
    let cadence = cfg.reference_cadence * conditions.cadence;
    let cycle = match &cfg.reference_capture {
        Some(captured) => captured.scaled(conditions.stride, conditions.cadence),
        None => reference_cycle(
            model,
            &GaitParams {
                cadence,
                stride_length: cfg.reference_stride * conditions.stride,
                ..Default::default()
            },
        )?,
    };
    // A captured cycle's feet are in contact by the capture's rule (2 cm band, slow), not the generated cycle's 1 cm band.
    let options = match &cfg.reference_capture {
        Some(_) => {
            let capture = CaptureOptions::default();
            PlaybackOptions {
                contact_height: capture.contact_height,
                contact_speed: Some(capture.contact_speed),
                min_contact_frames: capture.min_contact_frames,
                ..Default::default()
            }
        }
        None => PlaybackOptions::default(),
    };
    let traj = playback(model, &cycle, args.seconds, options)?;
    traj.write(model, &args.out)?;
    let summary = serde_json::json!({
        "model": model.source,
        "playback": "kinematic reference gait",
        "reference_source": args.reference.as_ref().map_or_else(|| "generated".to_string(), |p| p.display().to_string()),
        "conditions": { "stride": conditions.stride, "cadence": conditions.cadence },
        "reference": { "stride_m": cycle.stride, "cadence_steps_per_min": cadence, "speed_m_s": cycle.speed(), "frame_time_s": cycle.frame_time },
        "simulated_s": traj.duration(),
        "frames": traj.len(),
    });
    let text = serde_json::to_string_pretty(&summary).map_err(CliError::Encode)?;
    gait_analysis::output::write_atomically(&args.out.join("summary.json"), text.as_bytes())?;
    println!(
        "played {:.2} s of the reference gait ({} frames); wrote {}",
        traj.duration(),
        traj.len(),
        args.out.display()
    );
    finish(args)
}
