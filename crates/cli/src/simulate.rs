//! `gaitnet simulate`: a headless run of the environment, written to a folder.
//!
//! The controller is a cascade of ONNX policies (`--policy MANIFEST`);
//! without one it tracks the reference gait (zero action), so a fresh clone
//! can simulate. Files (one row per 30 Hz control step):
//! `trajectory.csv` (time, phase, cycle, q by DoF coordinate),
//! `contacts.csv` (ground force and centre of pressure per contact body),
//! `activations.csv` (muscle mode), `rewards.csv` (each term), and
//! `summary.json`.

use clap::Args;
use csn_runtime::{Actuation, Conditions, Domain, Env, EnvConfig, Termination};
use indicatif::{ProgressBar, ProgressStyle};
use skeleton::{JointKind, Model};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct SimulateArgs {
    /// Musculoskeletal model file (the project's JSON; `gaitnet convert` brings
    /// MASS-XML files), or `gaitnet` for the reference files; default: the shipped model.
    #[arg(long)]
    model: Option<String>,
    /// Conditions file (JSON: gait, weakness, contracture entries that differ from healthy).
    #[arg(long)]
    conditions: Option<PathBuf>,
    /// Pathology preset (paper §6.1): healthy, foot_drop, equinus, lumbar_hyperlordosis,
    /// stiff_knee, crouch, trendelenburg, waddling, leg_length_4cm, leg_length_8cm.
    #[arg(long, conflicts_with = "conditions")]
    preset: Option<String>,
    /// CSN manifest of the controller; without it the controller tracks the reference (zero action).
    #[arg(long)]
    policy: Option<PathBuf>,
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
    /// Output folder (created).
    #[arg(long)]
    out: PathBuf,
}

/// Column names of the configuration vector, e.g. `FemurR.qx`, `TibiaR.angle`, `Pelvis.z`.
fn q_names(model: &Model) -> Vec<String> {
    let mut out = Vec::with_capacity(model.nq);
    for b in &model.bodies {
        let parts: &[&str] = match b.joint {
            JointKind::Free => &["x", "y", "z", "qx", "qy", "qz", "qw"],
            JointKind::Ball => &["qx", "qy", "qz", "qw"],
            JointKind::Revolute { .. } => &["angle"],
            JointKind::Fixed => &[],
        };
        out.extend(parts.iter().map(|p| format!("{}.{p}", b.name)));
    }
    out
}

fn row(values: impl IntoIterator<Item = f64>) -> String {
    let mut s = String::new();
    for (i, v) in values.into_iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "{v}");
    }
    s.push('\n');
    s
}

pub fn run(args: &SimulateArgs) -> Result<(), String> {
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        return Err(format!("--seconds must be positive, got {}", args.seconds));
    }
    let (anatomy, _) = crate::models::load_anatomy(args.model.as_deref())?;
    let model = anatomy.skeleton.clone();
    let actuation = if args.torque { Actuation::Torques } else { Actuation::Muscles };
    let unit_names: Vec<String> = anatomy.muscles.units().iter().map(|u| u.name.clone()).collect();
    let conditions = match (&args.conditions, &args.preset) {
        (_, Some(name)) => csn_runtime::presets::preset(name, &anatomy)?,
        (Some(p), None) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("{}: cannot read: {e}", p.display()))?;
            Conditions::from_json(&text, &p.display().to_string(), &unit_names).map_err(|e| e.to_string())?
        }
        (None, None) => Conditions::healthy(unit_names.len()),
    };
    let cfg = EnvConfig { actuation, horizon: args.seconds, ..Default::default() };
    let control_hz = cfg.control_hz;
    let mut cascade = match &args.policy {
        Some(p) => Some(csn_runtime::manifest::load_csn(p, &model, &unit_names, args.onnx_threads)?),
        None => None,
    };
    let mut env = Env::with_anatomy(anatomy, cfg, Domain::gait_only()).map_err(|e| e.to_string())?;
    env.reset(conditions.clone(), args.phase).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: cannot create: {e}", args.out.display()))?;

    let contact_names: Vec<String> = env.contacts().iter().map(|c| model.bodies[c.body].name.clone()).collect();
    let mut traj = format!("time,phase,cycle,{}\n", q_names(&model).join(","));
    let mut contacts = String::from("time");
    for n in &contact_names {
        let _ = write!(contacts, ",{n}.fx,{n}.fy,{n}.fz,{n}.cop_x,{n}.cop_z");
    }
    contacts.push('\n');
    let mut acts = format!("time,{}\n", unit_names.join(","));
    let mut rewards = String::from("time,head,stride,velocity,energy,total\n");
    let steps = (args.seconds * control_hz).round() as u64;
    let bar = ProgressBar::new(steps);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} control steps {elapsed}").map_err(|e| e.to_string())?);
    let zero = vec![0.0; env.action_dim()];
    let (mut ended, mut reward_sum, mut n) = (None, 0.0, 0u64);
    let t0 = Instant::now();
    for _ in 0..steps {
        let out = match &mut cascade {
            Some(c) => env.step_csn(&mut c.csn, &c.domains).map_err(|e| e.to_string())?.0,
            None => env.step(&zero).map_err(|e| e.to_string())?,
        };
        let t = env.time();
        let clock = env.clock();
        let (q, _) = env.state_qv();
        traj.push_str(&row([t, clock.phi, clock.cycle as f64].into_iter().chain(q.iter().copied())));
        contacts.push_str(&row(std::iter::once(t).chain(env.contacts().iter().flat_map(|c| [c.force.x, c.force.y, c.force.z, c.cop.x, c.cop.z]))));
        if !unit_names.is_empty() {
            acts.push_str(&row(std::iter::once(t).chain(env.activations().iter().copied())));
        }
        let r = out.reward;
        rewards.push_str(&row([t, r.head, r.stride, r.velocity, r.energy, r.total]));
        reward_sum += r.total;
        n += 1;
        bar.inc(1);
        if let Some(term) = out.terminated {
            ended = Some(term);
            break;
        }
        if out.truncated {
            break;
        }
    }
    bar.finish_and_clear();
    let wall = t0.elapsed().as_secs_f64();
    let write = |name: &str, text: &str| std::fs::write(args.out.join(name), text).map_err(|e| format!("{}: {e}", args.out.join(name).display()));
    write("trajectory.csv", &traj)?;
    write("contacts.csv", &contacts)?;
    write("rewards.csv", &rewards)?;
    if !unit_names.is_empty() {
        write("activations.csv", &acts)?;
    }
    let termination = match &ended {
        None => "horizon".to_string(),
        Some(Termination::Fall { com_height }) => format!("fall (COM at {com_height:.3} m)"),
        Some(Termination::Instability(m)) => format!("instability: {m}"),
    };
    let summary = serde_json::json!({
        "model": model.source,
        "policy": args.policy.as_ref().map(|p| p.display().to_string()),
        "actuation": if actuation == Actuation::Muscles { "muscles" } else { "torques" },
        "muscles": unit_names.len(),
        "conditions": { "stride": conditions.stride, "cadence": conditions.cadence },
        "simulated_s": env.time(),
        "control_steps": n,
        "ended_by": termination,
        "mean_reward": if n > 0 { reward_sum / n as f64 } else { 0.0 },
        "real_time_factor": env.time() / wall,
    });
    write("summary.json", &serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?)?;
    println!("simulated {:.2} s in {wall:.2} s ({:.1}x real time), ended by {termination}; wrote {}", env.time(), env.time() / wall, args.out.display());
    Ok(())
}
