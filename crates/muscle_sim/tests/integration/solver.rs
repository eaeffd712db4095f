//! The coordination QP (Eq. 10): KKT conditions, agreement with an
//! independent projected-gradient solver, warm starts.

use super::common::*;
use muscle_sim::{
    Coordination, MuscleData, MuscleError, MuscleModel, MuscleOptions, SolveReport, SolverOptions,
};
use skeleton::{Model, SplitMix64};

/// The dense problem: J (n × M row-major), b = τ_des − F^p on the actuated DoFs.
fn dense_problem(muscles: &MuscleModel, md: &MuscleData, tau_des: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let c = Coordination::of(muscles, md).unwrap();
    let (n, m) = (muscles.n_actuated(), muscles.len());
    let mut j = vec![0.0; n * m];
    c.dense_actuated(&mut j).unwrap();
    let root = muscles.root_dofs();
    let b = (0..n)
        .map(|k| tau_des[root + k] - c.passive()[root + k])
        .collect();
    (j, b)
}

/// Checks the KKT conditions of ½‖Ja − b‖² + ½w‖a‖², 0 ≤ a ≤ 1, independently
/// of the solver, to `tol` in activation units (g_m / (‖J_m‖² + w)) relative
/// to the size of the gradient's terms (1 + ‖J_m‖ ‖r‖ / (‖J_m‖² + w)).
fn assert_kkt(j: &[f64], b: &[f64], w: f64, a: &[f64], tol: f64) {
    let (n, m) = (b.len(), a.len());
    let r: Vec<f64> = (0..n)
        .map(|k| (0..m).map(|i| j[k * m + i] * a[i]).sum::<f64>() - b[k])
        .collect();
    let r_norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
    for i in 0..m {
        assert!(
            (0.0..=1.0).contains(&a[i]),
            "a[{i}] = {} outside the box",
            a[i]
        );
        let norm2: f64 = (0..n).map(|k| j[k * m + i] * j[k * m + i]).sum();
        let t = tol * (1.0 + norm2.sqrt() * r_norm / (norm2 + w));
        let g = ((0..n).map(|k| j[k * m + i] * r[k]).sum::<f64>() + w * a[i]) / (norm2 + w);
        if a[i] == 0.0 {
            assert!(g >= -t, "a[{i}] = 0 but the gradient {g} points inside");
        } else if a[i] == 1.0 {
            assert!(g <= t, "a[{i}] = 1 but the gradient {g} points inside");
        } else {
            assert!(
                g.abs() <= t,
                "a[{i}] = {} free but the gradient is {g}",
                a[i]
            );
        }
    }
}

/// Accelerated projected gradient on the dense primal (the independent reference).
fn reference_solution(j: &[f64], b: &[f64], w: f64, m: usize) -> Vec<f64> {
    let n = b.len();
    let grad = |a: &[f64]| -> Vec<f64> {
        let r: Vec<f64> = (0..n)
            .map(|k| (0..m).map(|i| j[k * m + i] * a[i]).sum::<f64>() - b[k])
            .collect();
        (0..m)
            .map(|i| (0..n).map(|k| j[k * m + i] * r[k]).sum::<f64>() + w * a[i])
            .collect()
    };
    // Lipschitz constant by power iteration on JᵀJ + wI.
    let mut x = vec![1.0; m];
    let mut lip = 1.0;
    for _ in 0..200 {
        let jx: Vec<f64> = (0..n)
            .map(|k| (0..m).map(|i| j[k * m + i] * x[i]).sum())
            .collect();
        let y: Vec<f64> = (0..m)
            .map(|i| (0..n).map(|k| j[k * m + i] * jx[k]).sum::<f64>() + w * x[i])
            .collect();
        lip = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        x = y.iter().map(|v| v / lip).collect();
    }
    let lip = 1.01 * lip;
    let q = (w / lip).sqrt();
    let beta = (1.0 - q) / (1.0 + q);
    let mut a = vec![0.0; m];
    let mut y = a.clone();
    for _ in 0..200_000 {
        let g = grad(&y);
        let next: Vec<f64> = (0..m)
            .map(|i| (y[i] - g[i] / lip).clamp(0.0, 1.0))
            .collect();
        y = (0..m).map(|i| next[i] + beta * (next[i] - a[i])).collect();
        a = next;
    }
    a
}

fn run(
    muscles: &MuscleModel,
    md: &mut MuscleData,
    tau: &[f64],
    opts: &SolverOptions,
) -> SolveReport {
    let r = muscle_sim::solve(muscles, md, tau, opts).unwrap();
    assert!(r.converged, "{r:?}");
    r
}

/// τ_des = J^c a_true + F^p (feasible) and a torque three times beyond the capacity (infeasible).
fn instances(
    skel: &Model,
    muscles: &MuscleModel,
    md: &mut MuscleData,
    rng: &mut SplitMix64,
) -> Vec<(Vec<f64>, bool)> {
    let q = skeleton::random_configuration(skel, rng, 0.5);
    let v = skeleton::random_vector(rng, skel.nv, 0.5);
    let a = activations(rng, muscles.len(), 0.0, 0.5);
    coordinate(muscles, md, &q, &v, &a);
    let c = Coordination::of(muscles, md).unwrap();
    let a_true = activations(rng, muscles.len(), 0.1, 0.9);
    let mut feasible = vec![0.0; skel.nv];
    c.torque(&a_true, &mut feasible).unwrap();
    let root = muscles.root_dofs();
    let mut infeasible = vec![0.0; skel.nv];
    for (k, s) in c.s_joint().iter().enumerate() {
        infeasible[root + k] =
            3.0 * if rng.uniform(0.0, 1.0) < 0.5 {
                s[0]
            } else {
                s[1]
            } + s[2];
    }
    vec![(feasible, true), (infeasible, false)]
}

fn check_model(skel: &Model, muscles: &MuscleModel, seed: u64, with_reference: bool) {
    let mut rng = SplitMix64::new(seed);
    let mut md = MuscleData::new(muscles);
    // Solves that ended in the block-pivoting phase, and those that went on to the primal method.
    let mut phases = [0, 0];
    for _ in 0..3 {
        for (tau, feasible) in instances(skel, muscles, &mut md, &mut rng) {
            md.reset_warm_start();
            let opts = SolverOptions::default();
            let r = run(muscles, &mut md, &tau, &opts);
            let (j, b) = dense_problem(muscles, &md, &tau);
            let a = md.coordination_solution().to_vec();
            assert_kkt(&j, &b, r.regularization, &a, 1e-8);
            // The reported residual is the true one.
            let n = b.len();
            let m = a.len();
            let res = (0..n)
                .map(|k| ((0..m).map(|i| j[k * m + i] * a[i]).sum::<f64>() - b[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(
                (res - r.residual_torque).abs() <= 1e-9 * res.max(1.0),
                "{res} vs {}",
                r.residual_torque
            );
            // The primal method alone reaches the same minimiser.
            let solution = md.coordination_solution().to_vec();
            md.reset_warm_start();
            let primal = run(
                muscles,
                &mut md,
                &tau,
                &SolverOptions {
                    block_pivoting: false,
                    ..opts
                },
            );
            assert_eq!(primal.pivoting_iterations, 0);
            for (x, y) in solution.iter().zip(md.coordination_solution()) {
                assert!(
                    (x - y).abs() < 1e-8,
                    "with and without block pivoting: {x} vs {y}"
                );
            }
            phases[usize::from(r.iterations > r.pivoting_iterations)] += 1;
            let bnorm = b.iter().map(|x| x * x).sum::<f64>().sqrt();
            if feasible {
                eprintln!(
                    "feasible instance: residual {:.3e} of ‖b‖ = {bnorm:.1} N·m, {} iterations",
                    r.residual_torque / bnorm,
                    r.iterations
                );
                assert!(
                    r.residual_torque < 5e-3 * bnorm,
                    "feasible instance left {} of {bnorm} N·m",
                    r.residual_torque
                );
            } else {
                assert!(
                    r.at_upper > 0 && r.residual_torque > 0.1 * bnorm,
                    "infeasible instance: {r:?}"
                );
            }
            if with_reference {
                // A stronger regularisation keeps the first-order reference fast; same problem otherwise.
                let opts = SolverOptions {
                    regularization: 1e-2,
                    ..Default::default()
                };
                md.reset_warm_start();
                let r = run(muscles, &mut md, &tau, &opts);
                let reference = reference_solution(&j, &b, r.regularization, m);
                for i in 0..m {
                    let ai = md.coordination_solution()[i];
                    assert!(
                        (ai - reference[i]).abs() < 1e-7,
                        "unit {i}: {ai} vs reference {}",
                        reference[i]
                    );
                }
            }
        }
    }
    // Both paths of the solver were taken.
    assert!(
        phases[0] > 0 && phases[1] > 0,
        "solves ending in block pivoting / going on to the primal method: {phases:?}"
    );
}

#[test]
fn kkt_conditions_hold_on_feasible_and_infeasible_instances() {
    let (skel, muscles) = humanoid(MuscleOptions::default());
    check_model(&skel, &muscles, 17, true);
}

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn kkt_conditions_hold_on_gaitnet_instances() {
    let (skel, muscles) = gaitnet(MuscleOptions::default());
    check_model(&skel, &muscles, 18, false);
}

/// Solves a sequence of nearby instances (a trajectory sampled at 480 Hz with a
/// drifting desired torque) cold and warm; returns the total iterations (warm, cold).
fn warm_vs_cold(skel: &Model, muscles: &MuscleModel, seed: u64) -> (usize, usize) {
    let mut rng = SplitMix64::new(seed);
    let mut cold_md = MuscleData::new(muscles);
    let mut warm_md = MuscleData::new(muscles);
    let (mut warm_total, mut cold_total) = (0, 0);
    let mut q = skeleton::random_configuration(skel, &mut rng, 0.4);
    let v = skeleton::random_vector(&mut rng, skel.nv, 1.0);
    let a = activations(&mut rng, muscles.len(), 0.0, 0.5);
    let a_true = activations(&mut rng, muscles.len(), 0.0, 1.0);
    for step in 0..10 {
        let mut next = vec![0.0; skel.nq];
        skeleton::integrate(skel, &q, &v, 1.0 / 480.0, &mut next);
        q = next;
        coordinate(muscles, &mut cold_md, &q, &v, &a);
        coordinate(muscles, &mut warm_md, &q, &v, &a);
        let mut tau = vec![0.0; skel.nv];
        let a_t: Vec<f64> = a_true
            .iter()
            .map(|x| (x + 0.01 * step as f64).min(1.0))
            .collect();
        Coordination::of(muscles, &cold_md)
            .unwrap()
            .torque(&a_t, &mut tau)
            .unwrap();
        // Partly beyond the capacity, so that bounds are active.
        tau.iter_mut().for_each(|t| *t *= 1.5);
        cold_md.reset_warm_start();
        let cold = run(muscles, &mut cold_md, &tau, &SolverOptions::default());
        let warm = run(muscles, &mut warm_md, &tau, &SolverOptions::default());
        assert!(!cold.warm_started && warm.warm_started == (step > 0));
        for (x, y) in warm_md
            .coordination_solution()
            .iter()
            .zip(cold_md.coordination_solution())
        {
            assert!(
                (x - y).abs() < 1e-8,
                "warm and cold solutions differ: {x} vs {y}"
            );
        }
        if step > 0 {
            cold_total += cold.iterations;
            warm_total += warm.iterations;
        }
    }
    (warm_total, cold_total)
}

#[test]
fn warm_start_converges_in_fewer_iterations() {
    let (skel, muscles) = humanoid(MuscleOptions::default());
    let (w, c) = warm_vs_cold(&skel, &muscles, 31);
    eprintln!("test muscles: warm {w} vs cold {c} iterations over 10 solves");
    assert!(w < c);
}

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn warm_start_converges_in_fewer_iterations_on_gaitnet() {
    let (skel, muscles) = gaitnet(MuscleOptions::default());
    let (w, c) = warm_vs_cold(&skel, &muscles, 32);
    eprintln!("GaitNet: warm {w} vs cold {c} iterations over 10 solves");
    assert!(w < c);
}

#[test]
fn solve_rejects_bad_calls() {
    let (skel, muscles) = humanoid(MuscleOptions::default());
    let mut md = MuscleData::new(&muscles);
    let tau = vec![0.0; skel.nv];
    assert!(matches!(
        muscle_sim::solve(&muscles, &mut md, &tau, &SolverOptions::default()),
        Err(MuscleError::Usage(_))
    ));
    let q = skel.neutral();
    let v = vec![0.0; skel.nv];
    coordinate(&muscles, &mut md, &q, &v, &vec![0.0; muscles.len()]);
    assert!(matches!(
        muscle_sim::solve(&muscles, &mut md, &tau[1..], &SolverOptions::default()),
        Err(MuscleError::Shape { .. })
    ));
    let mut bad = tau.clone();
    bad[10] = f64::NAN;
    assert!(matches!(
        muscle_sim::solve(&muscles, &mut md, &bad, &SolverOptions::default()),
        Err(MuscleError::Value { index: 10, .. })
    ));
    let opts = SolverOptions {
        regularization: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        muscle_sim::solve(&muscles, &mut md, &tau, &opts),
        Err(MuscleError::Usage(_))
    ));
}
