//! Rough single-thread timings of the muscle pipeline on the GaitNet model
//! (304 units), along a 1 s trajectory sampled at 480 Hz. Needs the GaitNet
//! reference files (not part of the repository); without them it says so and
//! exits. Each figure is the best of 5 passes over the trajectory.
//!
//! `cargo run -p muscle_sim --release --example bench [-- DIR]`, DIR holding
//! skeleton_v11.xml and muscle_v6.xml (default /work/shared/anchors/gaitnet).

use muscle_sim::{MuscleData, MuscleOptions, SolverOptions};
use std::path::PathBuf;
use std::time::Instant;

/// Best time per call over 5 passes of `f` over `n` calls, µs.
fn best(n: usize, mut f: impl FnMut(usize)) -> f64 {
    (0..5)
        .map(|_| {
            let t = Instant::now();
            for k in 0..n {
                f(k);
            }
            t.elapsed().as_secs_f64() / n as f64 * 1e6
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "/work/shared/anchors/gaitnet".into()));
    let (sk_path, mu_path) = (dir.join("skeleton_v11.xml"), dir.join("muscle_v6.xml"));
    if !sk_path.exists() || !mu_path.exists() {
        eprintln!("{} has no skeleton_v11.xml / muscle_v6.xml; nothing to time", dir.display());
        return;
    }
    let skel = skeleton::mass_xml::load_mass_skeleton(&sk_path, &Default::default()).expect("skeleton");
    let muscles = muscle_sim::load_mass_muscles(&mu_path, &skel, MuscleOptions::default()).expect("muscles");
    let mut md = MuscleData::new(&muscles);
    let mut sd = skeleton::Data::new(&skel);
    let mut rng = skeleton::SplitMix64::new(1);
    let v = skeleton::random_vector(&mut rng, skel.nv, 0.5);
    let a: Vec<f64> = (0..muscles.len()).map(|_| rng.uniform(0.0, 0.3)).collect();
    let a_true: Vec<f64> = (0..muscles.len()).map(|_| rng.uniform(0.0, 1.0)).collect();
    let n = 480;
    let mut qs = vec![skeleton::random_configuration(&skel, &mut rng, 0.3)];
    for k in 1..n {
        let mut next = vec![0.0; skel.nq];
        skeleton::integrate(&skel, &qs[k - 1], &v, 1.0 / 480.0, &mut next);
        qs.push(next);
    }
    // Desired torques 30 % beyond what a random activation pattern produces.
    let taus: Vec<Vec<f64>> = qs
        .iter()
        .map(|q| {
            muscle_sim::update(&muscles, &mut md, &mut sd, q, &v, &a).unwrap();
            let c = muscle_sim::coordination_data(&muscles, &mut md).unwrap();
            let mut tau = vec![0.0; skel.nv];
            c.torque(&a_true, &mut tau).unwrap();
            tau.iter().map(|t| 1.3 * t).collect()
        })
        .collect();
    let fk = best(n, |k| skeleton::forward_kinematics(&skel, &mut sd, &qs[k], &v));
    skeleton::forward_kinematics(&skel, &mut sd, &qs[0], &v);
    let upd = best(n, |_| {
        muscle_sim::update_from_kinematics(&muscles, &mut md, &sd, &a).unwrap();
    });
    let coord = best(n, |_| {
        muscle_sim::coordination_data(&muscles, &mut md).unwrap();
    });
    // Warm-started solves along the trajectory (the geometry is refreshed
    // outside the timed region).
    let (mut warm_time, mut warm_iters, mut worst_kkt) = (f64::INFINITY, 0, 0.0f64);
    for _ in 0..5 {
        let (mut t_sum, mut it) = (0.0, 0);
        for (q, tau) in qs.iter().zip(&taus) {
            muscle_sim::update(&muscles, &mut md, &mut sd, q, &v, &a).unwrap();
            muscle_sim::coordination_data(&muscles, &mut md).unwrap();
            let t = Instant::now();
            let r = muscle_sim::solve(&muscles, &mut md, tau, &SolverOptions::default()).unwrap();
            t_sum += t.elapsed().as_secs_f64();
            assert!(r.converged, "{r:?}");
            it += r.iterations;
            worst_kkt = worst_kkt.max(r.kkt_residual);
        }
        warm_time = warm_time.min(t_sum / n as f64 * 1e6);
        warm_iters = it;
    }
    let (mut cold_time, mut cold_iters) = (0.0, 0);
    for (q, tau) in qs.iter().zip(&taus).step_by(8) {
        muscle_sim::update(&muscles, &mut md, &mut sd, q, &v, &a).unwrap();
        muscle_sim::coordination_data(&muscles, &mut md).unwrap();
        md.reset_warm_start();
        let t = Instant::now();
        cold_iters += muscle_sim::solve(&muscles, &mut md, tau, &SolverOptions::default()).unwrap().iterations;
        cold_time += t.elapsed().as_secs_f64();
    }
    let cold_n = n.div_ceil(8);
    println!("GaitNet model: {} units, {} anchors, {} related DoFs", muscles.len(), muscles.anchors().len(), muscles.total_related_dofs());
    println!("forward kinematics (skeleton)        {fk:7.2} µs");
    println!("muscle update (L, L̇, F, fext)        {upd:7.2} µs");
    println!("J^c + F^p + s_joint                  {coord:7.2} µs");
    println!("coordination solve, warm started     {warm_time:7.2} µs ({:.2} iterations on average, worst KKT {worst_kkt:.1e})", warm_iters as f64 / n as f64);
    println!(
        "coordination solve, cold             {:7.2} µs ({:.1} iterations on average)",
        cold_time / cold_n as f64 * 1e6,
        cold_iters as f64 / cold_n as f64
    );
}
