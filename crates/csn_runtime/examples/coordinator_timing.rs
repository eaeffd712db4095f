//! Time per 30 Hz control step (muscle mode, shipped model, zero action) with
//! the exact QP and with the network coordinator of a manifest's muscle networks.
//!
//! `cargo run --release -p csn_runtime --example coordinator_timing -- MANIFEST [ROUNDS]`
//!
//! Rounds of 10 control steps alternate between the two coordinators; an
//! episode that ends is reset outside the timed span. Prints the median µs
//! per control step of each.

use csn_runtime::{Conditions, Coordinator, Domain, Env, EnvConfig, manifest};
use std::time::Instant;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: coordinator_timing MANIFEST [ROUNDS]")?;
    let rounds: usize = args.get(2).map_or(Ok(31), |r| {
        r.parse().map_err(|e| format!("ROUNDS '{r}': {e}"))
    })?;
    let anatomy = anatomy::Anatomy::shipped().map_err(|e| e.to_string())?;
    let healthy = Conditions::healthy(anatomy.muscles.len());
    let nets = manifest::load_muscle_networks(std::path::Path::new(path), &anatomy.muscles, 1)
        .map_err(|e| e.to_string())?;
    let make = |coordinator| {
        Env::with_anatomy(
            anatomy.clone(),
            EnvConfig {
                coordinator,
                pose_optimization: None,
                ..Default::default()
            },
            Domain::gait_only(),
        )
        .map_err(|e| e.to_string())
    };
    let mut envs = [make(Coordinator::ExactQp)?, make(Coordinator::Network)?];
    envs[1]
        .set_muscle_networks(nets)
        .map_err(|e| e.to_string())?;
    let zero = vec![0.0; envs[0].action_dim()];
    let mut times: [Vec<f64>; 2] = [vec![], vec![]];
    for env in &mut envs {
        env.reset(healthy.clone(), 0.1).map_err(|e| e.to_string())?;
    }
    for _ in 0..rounds {
        for (env, t) in envs.iter_mut().zip(&mut times) {
            let mut spent = 0.0;
            for _ in 0..10 {
                let t0 = Instant::now();
                let out = env.step(&zero).map_err(|e| e.to_string())?;
                spent += t0.elapsed().as_secs_f64();
                if out.terminated.is_some() || out.truncated {
                    env.reset(healthy.clone(), 0.1).map_err(|e| e.to_string())?;
                }
            }
            t.push(spent / 10.0 * 1e6);
        }
    }
    for (name, t) in ["exact QP", "network"].iter().zip(&mut times) {
        t.sort_by(f64::total_cmp);
        println!(
            "{name:>9}: median {:.0} µs per control step ({rounds} rounds of 10)",
            t[t.len() / 2]
        );
    }
    Ok(())
}
