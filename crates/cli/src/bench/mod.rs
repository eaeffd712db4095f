//! `gaitnet bench`: microbenchmarks of the simulation kernels.
//!
//! Every kernel runs in each round, one after the other (interleaved), on
//! pre-generated inputs (fixed seed). A round times `calls` calls of a kernel
//! (kernels with untimed per-call set-up are timed call by call) and records
//! µs per call; the report gives the median and the minimum over rounds.
//! Single-threaded, release build.

mod anatomy_kernels;
mod env_kernels;
mod muscle_kernels;
mod skeleton_kernels;
mod stage_kernels;

use crate::error::CliError;
use crate::models::{load_or_default, shared_gaitnet_muscles};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct BenchArgs {
    /// Model file (MASS XML or the project's JSON); default: the GaitNet
    /// skeleton from the shared reference folder when present, else the built-in humanoid.
    #[arg(long)]
    model: Option<PathBuf>,
    /// MASS-XML muscle file for the model; default: the GaitNet muscles when
    /// the default GaitNet skeleton is used. Without muscles the muscle kernels are skipped.
    #[arg(long)]
    muscles: Option<PathBuf>,
    /// Musculoskeletal model (the project's JSON) of the environment kernels; default: the shipped model.
    #[arg(long)]
    env_model: Option<PathBuf>,
    /// The rigid-tendon variant timed beside the environment model in the
    /// muscle-step stage kernels (`*_rigid`); default: generated from the
    /// shipped model's generator with rigid tendons (about 3 s).
    #[arg(long)]
    rigid_model: Option<PathBuf>,
    /// Number of interleaved rounds.
    #[arg(long, default_value_t = 31)]
    rounds: usize,
    /// Calls per kernel per round (slow kernels use a fixed fraction).
    #[arg(long, default_value_t = 2000)]
    calls: usize,
    /// Seed of the random states.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// CSN manifest to time one cascade decision (the networks must take the
    /// state of the environment's model without muscle conditions).
    #[arg(long)]
    csn: Option<PathBuf>,
    /// ONNX Runtime intra-op threads per network for `--csn`.
    #[arg(long, default_value_t = 1)]
    onnx_threads: usize,
    /// Threads over which a CSN decision spreads its networks for `--csn`.
    #[arg(long, default_value_t = 1)]
    csn_threads: usize,
    /// Run only the kernels with these keys (e.g. `--only crba,aba`), for profiling.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
}

/// Number of pre-generated inputs the kernels cycle through.
pub const INPUTS: usize = 64;

/// One timed operation.
pub trait Kernel {
    /// JSON key stem (`KEY_us`, `KEY_min_us`).
    fn key(&self) -> &str;
    /// Human-readable name.
    fn name(&self) -> &str;
    /// Figures the kernel counted over its calls (key, value), printed below the table.
    fn notes(&self) -> Vec<(String, f64)> {
        Vec::new()
    }
    /// Untimed set-up before call `i`; kernels that override it return true from `has_prepare`.
    fn prepare(&mut self, _i: usize) -> Result<(), CliError> {
        Ok(())
    }
    /// Whether `prepare` does anything (then calls are timed one by one).
    fn has_prepare(&self) -> bool {
        false
    }
    /// Divides `--calls` for slow kernels.
    fn calls_divisor(&self) -> usize {
        1
    }
    /// The timed call on input `i`; an error (a model that fails, e.g. blows
    /// up) ends the benchmark with it.
    fn run(&mut self, i: usize) -> Result<(), CliError>;
}

fn time_round(k: &mut dyn Kernel, calls: usize) -> Result<f64, CliError> {
    let calls = (calls / k.calls_divisor()).max(1);
    let failed = |k: &dyn Kernel, c: usize, e: CliError| CliError::Kernel {
        key: k.key().to_string(),
        name: k.name().to_string(),
        call: c,
        source: Box::new(e),
    };
    if k.has_prepare() {
        let mut total = 0.0;
        for c in 0..calls {
            k.prepare(c % INPUTS).map_err(|e| failed(k, c, e))?;
            let t = Instant::now();
            k.run(c % INPUTS).map_err(|e| failed(k, c, e))?;
            total += t.elapsed().as_secs_f64();
        }
        Ok(total * 1e6 / calls as f64)
    } else {
        let t = Instant::now();
        for c in 0..calls {
            k.run(c % INPUTS).map_err(|e| failed(k, c, e))?;
        }
        Ok(t.elapsed().as_secs_f64() * 1e6 / calls as f64)
    }
}

pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    for (flag, value) in [("--rounds", args.rounds), ("--calls", args.calls)] {
        if value == 0 {
            return Err(CliError::NotPositive { flag, value: 0.0 });
        }
    }
    let (model, label) = load_or_default(args.model.as_deref())?;
    let muscle_path = match (&args.muscles, &args.model) {
        (Some(p), _) => Some(p.clone()),
        (None, None) => shared_gaitnet_muscles(),
        (None, Some(_)) => None,
    };
    let muscles = match &muscle_path {
        Some(p) => Some(muscle_sim::load_mass_muscles(
            p,
            &model,
            Default::default(),
        )?),
        None => None,
    };
    // The environment runs on a musculoskeletal model of the project's format
    // (the reference-gait generator needs its joint layout; the GaitNet
    // T-pose skeleton is not accepted): the shipped one or `--env-model`.
    let env_anatomy = match &args.env_model {
        Some(path) => anatomy::Anatomy::load(path),
        None => anatomy::Anatomy::shipped(),
    }?;
    // The muscle step's stages, on the environment model and its rigid-tendon variant.
    let wants_rigid = args.only.is_empty() || args.only.iter().any(|k| k.ends_with("_rigid"));
    let mut variants = vec![("env", env_anatomy.clone())];
    if wants_rigid {
        let rigid = match &args.rigid_model {
            Some(path) => anatomy::Anatomy::load(path)?,
            None => {
                let file = anatomy_builder::generator::generate_with(
                    &anatomy_builder::generator::rigid_tendon_law(),
                )
                .map_err(CliError::at("the rigid-tendon variant"))?;
                anatomy::Anatomy::from_file(file, "rigid-tendon variant of the shipped model")?
            }
        };
        variants.push(("rigid", rigid));
    }
    let mut kernels: Vec<Box<dyn Kernel + '_>> = skeleton_kernels::kernels(&model, args.seed)?;
    if let Some(m) = &muscles {
        kernels.extend(muscle_kernels::kernels(&model, m, args.seed)?);
    }
    let rigid = variants
        .iter()
        .find(|(label, _)| *label == "rigid")
        .map(|(_, a)| a);
    kernels.extend(env_kernels::kernels(&env_anatomy, rigid)?);
    kernels.extend(stage_kernels::kernels(&variants, args.seed)?);
    kernels.extend(anatomy_kernels::kernels()?);
    let env_model = &env_anatomy.skeleton;
    if let Some(path) = &args.csn {
        kernels.push(env_kernels::csn_kernel(
            path,
            env_model,
            args.onnx_threads,
            args.csn_threads,
        )?);
    }
    if !args.only.is_empty() {
        if let Some(k) = args
            .only
            .iter()
            .find(|k| !kernels.iter().any(|x| x.key() == k.as_str()))
        {
            return Err(CliError::UnknownKernel {
                key: k.clone(),
                known: kernels.iter().map(|x| x.key().to_string()).collect(),
            });
        }
        kernels.retain(|k| args.only.iter().any(|o| o == k.key()));
    }
    let mut samples: Vec<Vec<f64>> = vec![Vec::with_capacity(args.rounds); kernels.len()];
    // One warm-up round, then the timed ones.
    for round in 0..=args.rounds {
        for (k, kernel) in kernels.iter_mut().enumerate() {
            let us = time_round(kernel.as_mut(), args.calls)?;
            if round > 0 {
                samples[k].push(us);
            }
        }
    }
    let stats: Vec<(f64, f64)> = samples
        .iter_mut()
        .map(|s| {
            s.sort_by(f64::total_cmp);
            (s[s.len() / 2], s[0])
        })
        .collect();
    let env_label = match &args.env_model {
        Some(path) => format!("{} ({} units)", path.display(), env_anatomy.muscles.len()),
        None => format!("shipped model ({} units)", env_anatomy.muscles.len()),
    };
    let muscle_label = match (&muscle_path, &muscles) {
        (Some(p), Some(m)) => format!("{} ({} units)", p.display(), m.len()),
        _ => "none".to_string(),
    };
    if args.json {
        let mut obj = serde_json::Map::new();
        obj.insert("model".into(), label.into());
        obj.insert("muscles".into(), muscle_label.into());
        obj.insert("env_model".into(), env_label.into());
        obj.insert("nq".into(), model.nq.into());
        obj.insert("nv".into(), model.nv.into());
        obj.insert("rounds".into(), args.rounds.into());
        obj.insert("calls".into(), args.calls.into());
        for (kernel, (median, min)) in kernels.iter().zip(&stats) {
            obj.insert(format!("{}_us", kernel.key()), (*median).into());
            obj.insert(format!("{}_min_us", kernel.key()), (*min).into());
            for (key, value) in kernel.notes() {
                obj.insert(key, value.into());
            }
        }
        println!("{}", serde_json::Value::Object(obj));
    } else {
        println!(
            "model: {label} (nq = {}, nv = {}, {} bodies)",
            model.nq,
            model.nv,
            model.nbodies()
        );
        println!("muscles: {muscle_label}");
        println!("environment kernels: {env_label}");
        println!(
            "{} interleaved rounds × {} calls, one thread\n",
            args.rounds, args.calls
        );
        println!(
            "{:<58} {:>20} {:>11} {:>11}",
            "kernel", "key", "median µs", "min µs"
        );
        for (kernel, (median, min)) in kernels.iter().zip(&stats) {
            println!(
                "{:<58} {:>20} {:>11.3} {:>11.3}",
                kernel.name(),
                kernel.key(),
                median,
                min
            );
        }
        let notes: Vec<(String, f64)> = kernels.iter().flat_map(|k| k.notes()).collect();
        if !notes.is_empty() {
            println!();
            for (key, value) in notes {
                println!("{key}: {value:.2}");
            }
        }
    }
    Ok(())
}
