//! `gaitnet bench`: microbenchmarks of the dynamics kernels.
//!
//! Every kernel runs in each round, one after the other (interleaved), on
//! the same pre-generated inputs (fixed seed). A round times `calls` calls of
//! a kernel and records µs per call; the report gives the median and the
//! minimum over rounds. Single-threaded, release build.

use crate::models::load_or_default;
use clap::Args;
use skeleton::*;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct BenchArgs {
    /// Model file (MASS XML or the project's JSON); default: the GaitNet
    /// skeleton from the shared reference folder when present, else the built-in humanoid.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Number of interleaved rounds.
    #[arg(long, default_value_t = 31)]
    rounds: usize,
    /// Calls per kernel per round.
    #[arg(long, default_value_t = 2000)]
    calls: usize,
    /// Seed of the random states.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Run only the kernels with these keys (e.g. `--only crba`), for profiling.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
}

/// A named kernel: runs one call on input `i`.
struct Kernel<'a> {
    name: &'static str,
    key: &'static str,
    run: Box<dyn FnMut(usize) + 'a>,
}

/// A standing state: the model settled on both feet under stable PD.
fn standing_state(model: &Model, cfg: &StepConfig) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>), String> {
    let mut data = Data::new(model);
    let mut q = model.neutral();
    forward_kinematics_positions(model, &mut data, &q);
    let lowest = data.contact.points.iter().map(|p| data.pose[p.body].point_to_parent(p.local).y).fold(f64::INFINITY, f64::min);
    if !lowest.is_finite() {
        return Err("the model has no contact boxes to stand on".into());
    }
    q[1] -= lowest;
    let target = q.clone();
    let mut v = vec![0.0; model.nv];
    for _ in 0..240 {
        prepare_step(model, &mut data, &q, &v, None, cfg).map_err(|e| e.to_string())?;
        let tau = stable_pd_prepared(model, &mut data, &q, &v, &target, cfg.h);
        finish_step(model, &mut data, &mut q, &mut v, &tau, cfg).map_err(|e| format!("settling the standing pose: {e}"))?;
    }
    Ok((q, v, target))
}

pub fn run(args: &BenchArgs) -> Result<(), String> {
    if args.rounds == 0 || args.calls == 0 {
        return Err("--rounds and --calls must be positive".into());
    }
    let (model, label) = load_or_default(args.model.as_deref())?;
    let nv = model.nv;
    let mut rng = SplitMix64::new(args.seed);
    const N: usize = 64;
    let qs: Vec<Vec<f64>> = (0..N).map(|_| random_configuration(&model, &mut rng, 1.0)).collect();
    let vs: Vec<Vec<f64>> = (0..N).map(|_| random_vector(&mut rng, nv, 2.0)).collect();
    let taus: Vec<Vec<f64>> = (0..N).map(|_| random_vector(&mut rng, nv, 20.0)).collect();
    let cfg = StepConfig::default();
    let (q_stand, v_stand, target) = standing_state(&model, &cfg)?;
    let tau_stand = {
        let mut d = Data::new(&model);
        prepare_step(&model, &mut d, &q_stand, &v_stand, None, &cfg).map_err(|e| e.to_string())?;
        stable_pd_prepared(&model, &mut d, &q_stand, &v_stand, &target, cfg.h)
    };

    let mut data = Data::new(&model);
    let data = std::cell::RefCell::new(&mut data);
    let m = &model;
    // The full step, standing on both feet: each call restarts from the standing state.
    let step_data = std::cell::RefCell::new(Data::new(&model));
    let (mut q_s, mut v_s) = (q_stand.clone(), v_stand.clone());
    {
        let mut d = step_data.borrow_mut();
        step(m, &mut d, &mut q_s, &mut v_s, &tau_stand, None, &cfg).map_err(|e| e.to_string())?;
    }
    let state = std::cell::RefCell::new((q_s, v_s));
    let mut kernels: Vec<Kernel> = vec![
        Kernel { name: "forward kinematics (poses + velocities)", key: "fk", run: Box::new(|i| forward_kinematics(m, &mut data.borrow_mut(), &qs[i], &vs[i])) },
        Kernel {
            name: "aba (forward dynamics)",
            key: "aba",
            run: Box::new(|i| {
                black_box(aba(m, &mut data.borrow_mut(), &qs[i], &vs[i], &taus[i], None));
            }),
        },
        Kernel {
            name: "rnea (inverse dynamics)",
            key: "rnea",
            run: Box::new(|i| {
                black_box(rnea(m, &mut data.borrow_mut(), &qs[i], &vs[i], &taus[i], None));
            }),
        },
        Kernel {
            name: "crba (mass matrix)",
            key: "crba",
            run: Box::new(|i| {
                black_box(crba(m, &mut data.borrow_mut(), &qs[i]));
            }),
        },
        Kernel {
            name: "stable PD (incl. its (M + h Kd) solve)",
            key: "spd",
            run: Box::new(|i| {
                black_box(stable_pd(m, &mut data.borrow_mut(), &qs[i], &vs[i], &q_stand, cfg.h, &[], None));
            }),
        },
    ];
    kernels.push(Kernel {
        name: "480 Hz step standing (contact + ABA + integration)",
        key: "step",
        run: Box::new(|_| {
            let mut st = state.borrow_mut();
            let (q, v) = &mut *st;
            q.copy_from_slice(&q_stand);
            v.copy_from_slice(&v_stand);
            step(m, &mut step_data.borrow_mut(), q, v, &tau_stand, None, &cfg).expect("standing step");
        }),
    });

    if !args.only.is_empty() {
        if let Some(k) = args.only.iter().find(|k| !kernels.iter().any(|x| x.key == k.as_str())) {
            let keys: Vec<&str> = kernels.iter().map(|x| x.key).collect();
            return Err(format!("--only: unknown kernel '{k}' (known: {})", keys.join(", ")));
        }
        kernels.retain(|k| args.only.iter().any(|o| o == k.key));
    }
    let mut samples: Vec<Vec<f64>> = vec![Vec::with_capacity(args.rounds); kernels.len()];
    // One warm-up round, then the timed ones.
    for round in 0..=args.rounds {
        for (k, kernel) in kernels.iter_mut().enumerate() {
            let t0 = Instant::now();
            for c in 0..args.calls {
                (kernel.run)(c % N);
            }
            let us = t0.elapsed().as_secs_f64() * 1e6 / args.calls as f64;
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
    if args.json {
        let mut obj = serde_json::Map::new();
        obj.insert("model".into(), label.into());
        obj.insert("nq".into(), model.nq.into());
        obj.insert("nv".into(), model.nv.into());
        obj.insert("rounds".into(), args.rounds.into());
        obj.insert("calls".into(), args.calls.into());
        for (kernel, (median, min)) in kernels.iter().zip(&stats) {
            obj.insert(format!("{}_us", kernel.key), (*median).into());
            obj.insert(format!("{}_min_us", kernel.key), (*min).into());
        }
        println!("{}", serde_json::Value::Object(obj));
    } else {
        println!("model: {label} (nq = {}, nv = {}, {} bodies)", model.nq, model.nv, model.nbodies());
        println!("{} interleaved rounds × {} calls, one thread\n", args.rounds, args.calls);
        println!("{:<52} {:>12} {:>12}", "kernel", "median µs", "min µs");
        for (kernel, (median, min)) in kernels.iter().zip(&stats) {
            println!("{:<52} {:>12.3} {:>12.3}", kernel.name, median, min);
        }
    }
    Ok(())
}
