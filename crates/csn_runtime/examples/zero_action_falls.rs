//! How long the zero-action controller stays up in torque mode, from ten
//! start phases (0.0, 0.1, …, 0.9), for each reference construction
//! (planted-root and balanced cycle) and each stable-PD target velocity
//! (zero and the reference's). Shipped model, healthy conditions, the
//! default environment settings otherwise (initial-pose optimisation on).
//!
//! `cargo run --release -p csn_runtime --example zero_action_falls [-- SECONDS]`
//!
//! Prints one row per combination: the time, s, until the episode ended
//! (fall or instability) or `SECONDS` (default 5) passed, per start phase, and the mean.

use csn_runtime::{Actuation, Conditions, Domain, Env, EnvConfig, PdTargetVelocity};
use motion::reference_gait::Balance;

fn main() -> Result<(), String> {
    let seconds: f64 = std::env::args().nth(1).map_or(Ok(5.0), |s| {
        s.parse().map_err(|e| format!("SECONDS '{s}': {e}"))
    })?;
    let anatomy = anatomy::Anatomy::shipped().map_err(|e| e.to_string())?;
    let healthy = Conditions::healthy(anatomy.muscles.len());
    println!("cycle, PD target velocity: time up, s, from start phases 0.0 … 0.9 | mean");
    for (cycle, balance) in [
        ("planted-root", None),
        ("balanced", Some(Balance::default())),
    ] {
        for target in [PdTargetVelocity::Zero, PdTargetVelocity::Reference] {
            let config = EnvConfig {
                actuation: Actuation::Torques,
                horizon: seconds,
                reference_balance: balance,
                pd_target_velocity: target,
                ..Default::default()
            };
            let mut env = Env::with_anatomy(anatomy.clone(), config, Domain::gait_only())
                .map_err(|e| e.to_string())?;
            let zero = vec![0.0; env.action_dim()];
            let mut times = Vec::new();
            for k in 0..10 {
                env.reset(healthy.clone(), k as f64 / 10.0)
                    .map_err(|e| e.to_string())?;
                loop {
                    let out = env.step(&zero).map_err(|e| e.to_string())?;
                    if out.terminated.is_some() || out.truncated {
                        break;
                    }
                }
                times.push(env.time());
            }
            let row: Vec<String> = times.iter().map(|t| format!("{t:.2}")).collect();
            println!(
                "{cycle}, {target:?}: {} | {:.2}",
                row.join(" "),
                times.iter().sum::<f64>() / times.len() as f64
            );
        }
    }
    Ok(())
}
