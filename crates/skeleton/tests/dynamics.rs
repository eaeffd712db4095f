//! ABA, RNEA and CRBA agree with each other; conservation laws hold.

mod common;
use common::*;
use glam::DVec3;
use skeleton::*;

/// The built-in humanoid and random trees (the GaitNet skeleton has its own test below).
fn models() -> Vec<(String, Model)> {
    let mut out = vec![("built-in humanoid".to_string(), builtin::humanoid())];
    let mut rng = SplitMix64::new(7);
    for k in 0..5 {
        let n = 3 + (rng.next_u64() % 28) as usize;
        out.push((
            format!("random tree {k} ({n} bodies)"),
            random_tree(&mut rng, n),
        ));
    }
    out
}

fn random_fext(rng: &mut SplitMix64, nb: usize) -> Vec<Force> {
    (0..nb)
        .map(|_| {
            let r = random_vector(rng, 6, 20.0);
            Force::new(DVec3::new(r[0], r[1], r[2]), DVec3::new(r[3], r[4], r[5]))
        })
        .collect()
}

#[test]
fn aba_equals_mass_matrix_solve_and_inverts_rnea() {
    check_aba_against_crba_and_rnea(models());
}

fn check_aba_against_crba_and_rnea(models: Vec<(String, Model)>) {
    for (name, model) in models {
        let mut data = Data::new(&model);
        let mut rng = SplitMix64::new(42);
        let nv = model.nv;
        let mut worst = (0.0f64, 0.0f64);
        for _ in 0..120 {
            let q = random_configuration(&model, &mut rng, 1.5);
            let v = random_vector(&mut rng, nv, 3.0);
            let tau = random_vector(&mut rng, nv, 50.0);
            let fext = random_fext(&mut rng, model.nbodies());
            let qdd = aba(&model, &mut data, &q, &v, &tau, Some(&fext)).to_vec();
            // CRBA⁻¹ (τ − RNEA(q, v, 0, fext)).
            let bias = rnea(&model, &mut data, &q, &v, &vec![0.0; nv], Some(&fext)).to_vec();
            crba(&model, &mut data, &q);
            factorize_mass_matrix(&model, &mut data, &[])
                .expect("mass matrix is positive definite");
            let mut x: Vec<f64> = tau.iter().zip(&bias).map(|(t, b)| t - b).collect();
            solve_mass_matrix(&model, &data, &mut x);
            let e1 = rel_err(&qdd, &x);
            // RNEA(q, v, ABA(q, v, τ)) = τ.
            let tau_back = rnea(&model, &mut data, &q, &v, &qdd, Some(&fext)).to_vec();
            let e2 = rel_err(&tau_back, &tau);
            worst = (worst.0.max(e1), worst.1.max(e2));
        }
        eprintln!(
            "{name}: max rel err ABA vs CRBA solve {:.2e}, RNEA(ABA) vs tau {:.2e}",
            worst.0, worst.1
        );
        assert!(worst.0 <= 1e-9 && worst.1 <= 1e-9, "{name}: {worst:?}");
    }
}

#[test]
fn crba_is_symmetric_and_matches_rnea_columns() {
    let model = builtin::humanoid();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(3);
    let nv = model.nv;
    let q = random_configuration(&model, &mut rng, 1.0);
    let m = crba(&model, &mut data, &q).to_vec();
    let zero = vec![0.0; nv];
    let g = rnea(&model, &mut data, &q, &zero, &zero, None).to_vec();
    for j in 0..nv {
        let mut e = vec![0.0; nv];
        e[j] = 1.0;
        let col: Vec<f64> = rnea(&model, &mut data, &q, &zero, &e, None)
            .iter()
            .zip(&g)
            .map(|(a, b)| a - b)
            .collect();
        for i in 0..nv {
            assert!((m[i * nv + j] - col[i]).abs() < 1e-10, "M[{i},{j}]");
            assert!((m[i * nv + j] - m[j * nv + i]).abs() < 1e-12);
        }
    }
}

#[test]
fn free_fall_com_accelerates_with_gravity() {
    check_free_fall(models());
}

fn check_free_fall(models: Vec<(String, Model)>) {
    for (name, model) in models {
        let mut data = Data::new(&model);
        let mut rng = SplitMix64::new(11);
        for _ in 0..20 {
            let q = random_configuration(&model, &mut rng, 1.5);
            let v = random_vector(&mut rng, model.nv, 3.0);
            let tau = random_vector(&mut rng, model.nv, 30.0);
            // Internal joint torques only: the root is unactuated.
            let mut tau = tau;
            tau[..6].iter_mut().for_each(|t| *t = 0.0);
            let qdd = aba(&model, &mut data, &q, &v, &tau, None).to_vec();
            forward_kinematics_acceleration(&model, &mut data, &q, &v, &qdd);
            let a = center_of_mass_acceleration(&model, &data);
            assert!(
                (a - model.gravity).length() < 1e-10,
                "{name}: COM acceleration {a:?}"
            );
        }
    }
}

/// The exact dynamics conserve momentum without gravity: d/dt of the total
/// spatial momentum, from ABA's accelerations, is zero to round-off.
#[test]
fn momentum_rate_is_zero_without_external_forces() {
    check_momentum_rate(models());
}

fn check_momentum_rate(models: Vec<(String, Model)>) {
    let mut rng = SplitMix64::new(5);
    for (name, mut model) in models {
        model.gravity = DVec3::ZERO;
        let mut data = Data::new(&model);
        let q = random_configuration(&model, &mut rng, 1.5);
        let v = random_vector(&mut rng, model.nv, 3.0);
        let mut tau = random_vector(&mut rng, model.nv, 30.0);
        tau[..6].iter_mut().for_each(|t| *t = 0.0);
        let qdd = aba(&model, &mut data, &q, &v, &tau, None).to_vec();
        let h = 1e-6;
        // Central difference of the momentum along the exact trajectory's tangent.
        let mk = |s: f64, data: &mut Data| {
            let mut qs = vec![0.0; model.nq];
            let vs: Vec<f64> = v.iter().zip(&qdd).map(|(a, b)| a + s * b).collect();
            integrate(&model, &q, &v, s, &mut qs);
            forward_kinematics(&model, data, &qs, &vs);
            momentum(&model, data)
        };
        let (hp, hm) = (mk(h, &mut data), mk(-h, &mut data));
        forward_kinematics(&model, &mut data, &q, &v);
        let scale = 1.0 + momentum(&model, &data).f.length() + momentum(&model, &data).n.length();
        let rate = ((hp.f - hm.f).length() + (hp.n - hm.n).length()) / (2.0 * h);
        // Finite-difference truncation O(h²)·|d³h/dt³| and round-off ~1e-16/h dominate.
        assert!(rate / scale < 1e-5, "{name}: momentum rate {rate}");
    }
}

/// Runs `steps` steps of `h` s from a random state; returns the relative
/// drift of linear momentum, angular momentum about the COM, and kinetic energy.
fn drift_without_gravity(model: &Model, h: f64, steps: usize) -> (f64, f64, f64) {
    let mut model = without_passive(model);
    model.gravity = DVec3::ZERO;
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(9);
    let mut q = random_configuration(&model, &mut rng, 1.0);
    let mut v = random_vector(&mut rng, model.nv, 1.0);
    let cfg = StepConfig {
        h,
        ground: None,
        limits: None,
        ..Default::default()
    };
    forward_kinematics(&model, &mut data, &q, &v);
    let (p0, l0, k0) = (
        momentum(&model, &data).f,
        angular_momentum_about_com(&model, &data),
        kinetic_energy(&model, &data),
    );
    let tau = vec![0.0; model.nv];
    for _ in 0..steps {
        step(&model, &mut data, &mut q, &mut v, &tau, None, &cfg).unwrap();
    }
    forward_kinematics(&model, &mut data, &q, &v);
    let (p1, l1, k1) = (
        momentum(&model, &data).f,
        angular_momentum_about_com(&model, &data),
        kinetic_energy(&model, &data),
    );
    (
        (p1 - p0).length() / p0.length(),
        (l1 - l0).length() / l0.length(),
        (k1 - k0).abs() / k0,
    )
}

/// Without gravity, contact or damping, momentum and kinetic energy are
/// invariants. Semi-implicit Euler is first order, so over 1 s they drift by
/// O(h): the test bounds the drift at 480 Hz by 1 % (measured ≈ 0.5 % on the
/// humanoid with 1 rad/s on every DoF) and checks the first-order
/// convergence, i.e. that halving h halves the drift (ratio 2 ± 0.2): a wrong
/// force or integration term would leave an O(1) error that does not shrink.
#[test]
fn momentum_and_energy_drift_is_first_order() {
    check_drift_order(models().into_iter().take(2).collect());
}

fn check_drift_order(models: Vec<(String, Model)>) {
    for (name, model) in models {
        let a = drift_without_gravity(&model, 1.0 / 480.0, 480);
        let b = drift_without_gravity(&model, 1.0 / 960.0, 960);
        eprintln!(
            "{name}: drift over 1 s at 480 Hz: linear {:.2e}, angular {:.2e}, energy {:.2e}; at 960 Hz: {:.2e}, {:.2e}, {:.2e}",
            a.0, a.1, a.2, b.0, b.1, b.2
        );
        for (x, y) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)] {
            assert!(x < 1e-2, "{name}: drift {x}");
            assert!(
                (x / y - 2.0).abs() < 0.2,
                "{name}: drift ratio {} is not first order",
                x / y
            );
        }
    }
}

/// A hanging chain of `n` identical 1 kg, 0.3 × 0.08 × 0.08 m boxes joined by ball joints
/// (alternating with revolute ones), pinned at the top.
fn pendulum_chain(n: usize) -> Model {
    use skeleton::model::{JointSpec, PoseSpec, Solid, SolidSpec};
    let pose = |y: f64| {
        PoseSpec::from_transform(&Transform::new(
            glam::DMat3::IDENTITY,
            DVec3::new(0.0, y, 0.0),
        ))
    };
    let specs: Vec<BodySpec> = (0..n)
        .map(|i| BodySpec {
            name: format!("link{i}"),
            parent: (i > 0).then(|| format!("link{}", i - 1)),
            joint: JointSpec {
                kind: if i % 2 == 0 { "ball" } else { "revolute" }.into(),
                axis: (i % 2 == 1).then_some([0.6, 0.0, 0.8]),
                placement: pose(if i == 0 { 2.0 } else { -0.3 }),
                lower: vec![],
                upper: vec![],
                kp: vec![],
                kv: vec![],
                damping: 0.0,
            },
            mass: 1.0,
            com: [0.0, -0.15, 0.0],
            inertia: None,
            solid: Some(SolidSpec {
                shape: Solid::Box {
                    size: [0.08, 0.3, 0.08],
                },
                pose: pose(-0.15),
            }),
            contact_boxes: vec![],
            mesh: None,
        })
        .collect();
    Model::from_specs(&specs, DVec3::new(0.0, -9.81, 0.0), "<chain>").unwrap()
}

fn max_energy_error(model: &Model, h: f64, seconds: f64) -> (f64, f64) {
    let mut data = Data::new(model);
    let mut rng = SplitMix64::new(21);
    let mut q = random_configuration(model, &mut rng, 1.0);
    let mut v = random_vector(&mut rng, model.nv, 1.0);
    let cfg = StepConfig {
        h,
        ground: None,
        limits: None,
        ..Default::default()
    };
    let tau = vec![0.0; model.nv];
    forward_kinematics(model, &mut data, &q, &v);
    let e0 = kinetic_energy(model, &data) + potential_energy(model, &data);
    let (mut worst, mut kmax) = (0.0f64, 0.0f64);
    for _ in 0..(seconds / h).round() as usize {
        step(model, &mut data, &mut q, &mut v, &tau, None, &cfg).unwrap();
        forward_kinematics(model, &mut data, &q, &v);
        let k = kinetic_energy(model, &data);
        worst = worst.max((k + potential_energy(model, &data) - e0).abs());
        kmax = kmax.max(k);
    }
    (worst, kmax)
}

/// Gravity, no damping, contact or limits: a spatial double pendulum (ball +
/// revolute) swinging for 10 s at 480 Hz. Semi-implicit Euler is symplectic
/// only for separable Hamiltonians; with a configuration-dependent mass matrix
/// its energy error is O(h) and drifts slowly. Bound: 5 % of the chain's
/// potential-energy range `Σ m g (reach)` (11.8 J here), and halving h must
/// at least nearly halve the error (first order). Long chaotic runs of limp
/// many-link chains are poor subjects: energy flows into spins about thin
/// axes at hundreds of rad/s, beyond what a 480 Hz explicit scheme resolves;
/// muscles, PD and damping prevent that in use.
#[test]
fn energy_error_bounded_under_gravity() {
    let model = pendulum_chain(2);
    let (e480, kmax) = max_energy_error(&model, 1.0 / 480.0, 10.0);
    let (e960, _) = max_energy_error(&model, 1.0 / 960.0, 10.0);
    let scale = 2.0 * 9.81 * 0.6;
    eprintln!(
        "double pendulum: max |ΔE| over 10 s: {e480:.3e} J at 480 Hz, {e960:.3e} J at 960 Hz; max kinetic energy {kmax:.3e} J, energy scale {scale:.2} J"
    );
    assert!(
        e480 / scale < 5e-2,
        "energy error {e480} J vs scale {scale} J"
    );
    assert!(e960 < 0.6 * e480, "energy error does not shrink with h");
}

/// The same invariants on the original's GaitNet skeleton (23 bodies, 56 DoF).
#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn gaitnet_skeleton_dynamics_invariants() {
    let gaitnet = || vec![("GaitNet skeleton".to_string(), gaitnet_model())];
    check_aba_against_crba_and_rnea(gaitnet());
    check_free_fall(gaitnet());
    check_momentum_rate(gaitnet());
    check_drift_order(gaitnet());
}
