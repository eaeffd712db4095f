//! The stepping function: determinism, limits, and failure reporting.

mod common;
use skeleton::*;

fn run(model: &Model, steps: usize) -> (Vec<f64>, Vec<f64>) {
    let mut data = Data::new(model);
    let mut rng = SplitMix64::new(99);
    let mut q = model.neutral();
    q[1] += 0.05;
    let mut v = random_vector(&mut rng, model.nv, 0.5);
    let target = model.neutral();
    let cfg = StepConfig::default();
    for _ in 0..steps {
        prepare_step(model, &mut data, &q, &v, None, &cfg).unwrap();
        let tau = stable_pd_prepared(model, &mut data, &q, &v, &target, cfg.h);
        finish_step(model, &mut data, &mut q, &mut v, &tau, None, &cfg).unwrap();
    }
    (q, v)
}

#[test]
fn same_inputs_give_bit_identical_trajectories() {
    let model = builtin::humanoid();
    let (q1, v1) = run(&model, 300);
    let (q2, v2) = run(&model, 300);
    assert!(q1.iter().zip(&q2).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(v1.iter().zip(&v2).all(|(a, b)| a.to_bits() == b.to_bits()));
}

#[test]
fn joint_limit_stops_a_driven_knee() {
    let mut model = builtin::humanoid();
    model.gravity = glam::DVec3::ZERO;
    let mut data = Data::new(&model);
    let knee = model.bodies[model.body_index("TibiaR").unwrap()].idx_v;
    let upper = model.dofs.upper[knee];
    let mut q = model.neutral();
    let mut v = vec![0.0; model.nv];
    let mut tau = vec![0.0; model.nv];
    // A constant 20 N·m flexion torque against the 1000 N·m/rad limit spring: rests 0.02 rad beyond.
    tau[knee] = 20.0;
    let cfg = StepConfig {
        ground: None,
        ..Default::default()
    };
    for _ in 0..2400 {
        step(&model, &mut data, &mut q, &mut v, &tau, None, &cfg).unwrap();
    }
    let angle = q[model.bodies[model.body_index("TibiaR").unwrap()].idx_q];
    let expected = upper + 20.0 / LimitParams::default().stiffness;
    assert!(
        (angle - expected).abs() < 2e-3,
        "knee at {angle}, expected ≈ {expected}"
    );
    assert!(v[knee].abs() < 1e-3);
}

#[test]
fn non_finite_torque_is_reported_with_body_and_dof() {
    let model = builtin::humanoid();
    let mut data = Data::new(&model);
    let mut q = model.neutral();
    let mut v = vec![0.0; model.nv];
    let mut tau = vec![0.0; model.nv];
    let knee = model.bodies[model.body_index("TibiaL").unwrap()].idx_v;
    tau[knee] = f64::NAN;
    let q0 = q.clone();
    let e = step(
        &model,
        &mut data,
        &mut q,
        &mut v,
        &tau,
        None,
        &StepConfig::default(),
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("TibiaL") && msg.contains(&format!("DoF {knee}")) && msg.contains("NaN"),
        "{msg}"
    );
    assert_eq!(q, q0, "state untouched on error");
}

#[test]
fn exploding_state_is_detected() {
    let model = builtin::humanoid();
    let mut data = Data::new(&model);
    let mut q = model.neutral();
    let mut v = vec![0.0; model.nv];
    let mut tau = vec![0.0; model.nv];
    let hand = model.bodies[model.body_index("HandR").unwrap()].idx_v;
    tau[hand] = 1e9;
    let e = step(
        &model,
        &mut data,
        &mut q,
        &mut v,
        &tau,
        None,
        &StepConfig::default(),
    )
    .unwrap_err();
    assert!(matches!(e, SimError::Exploded { .. }), "{e}");
    assert!(
        e.to_string().contains("exceeds 500") && e.to_string().contains("body '"),
        "{e}"
    );
    // A NaN state given as input is rejected before stepping.
    v[3] = f64::INFINITY;
    let e = step(
        &model,
        &mut data,
        &mut q,
        &mut v,
        &vec![0.0; model.nv],
        None,
        &StepConfig::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("Pelvis"), "{e}");
}

#[test]
fn wrong_lengths_are_errors() {
    let model = builtin::humanoid();
    let mut data = Data::new(&model);
    let mut q = model.neutral();
    let mut v = vec![0.0; model.nv];
    let e = step(
        &model,
        &mut data,
        &mut q,
        &mut v,
        &[0.0; 3],
        None,
        &StepConfig::default(),
    )
    .unwrap_err();
    assert_eq!(
        e,
        SimError::Shape {
            what: "tau",
            got: 3,
            expected: model.nv
        }
    );
}

/// Stable PD toward a target velocity: a zero target is the plain
/// controller, bit for bit; the change from it is linear in the target
/// velocity and pushes the joints toward it.
#[test]
fn a_target_velocity_shifts_the_damping_toward_it() {
    let model = builtin::humanoid();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(5);
    let mut q = model.neutral();
    q[1] += 0.05;
    let v = random_vector(&mut rng, model.nv, 0.5);
    let mut v_target = random_vector(&mut rng, model.nv, 0.5);
    v_target[..6].fill(0.0);
    let target = model.neutral();
    let cfg = StepConfig::default();
    prepare_step(&model, &mut data, &q, &v, None, &cfg).unwrap();
    let plain = stable_pd_prepared(&model, &mut data, &q, &v, &target, cfg.h);
    let zero = stable_pd_prepared_tracking(
        &model,
        &mut data,
        &q,
        &v,
        &target,
        Some(&vec![0.0; model.nv]),
        cfg.h,
    );
    assert!(
        plain
            .iter()
            .zip(&zero)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    let once =
        stable_pd_prepared_tracking(&model, &mut data, &q, &v, &target, Some(&v_target), cfg.h);
    let doubled: Vec<f64> = v_target.iter().map(|x| 2.0 * x).collect();
    let twice =
        stable_pd_prepared_tracking(&model, &mut data, &q, &v, &target, Some(&doubled), cfg.h);
    let shift: Vec<f64> = once.iter().zip(&plain).map(|(a, b)| a - b).collect();
    let scale = shift.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for ((t, p), s) in twice.iter().zip(&plain).zip(&shift) {
        assert!((t - p - 2.0 * s).abs() <= 1e-9 * scale, "{t} {p} {s}");
    }
    let power: f64 = shift.iter().zip(&v_target).map(|(s, w)| s * w).sum();
    assert!(scale > 0.0 && power > 0.0, "{scale} {power}");
}

/// An actuator's joint damping (`ActuatorLoad::joint_damping`) is taken as
/// implicitly as the model's own joint damping: the humanoid with its joint
/// damping moved from the model into the load (its force −D v as joint
/// torques, D as the blocks) follows the same trajectory.
#[test]
fn actuator_joint_damping_is_implicit_like_the_joint_damping() {
    let damped = builtin::humanoid();
    let mut undamped = damped.clone();
    let root = damped.bodies[0].joint.nv();
    for k in root..damped.nv {
        undamped.dofs.damping[k] = 0.0;
    }
    let blocks: Vec<glam::DMat3> = damped
        .bodies
        .iter()
        .map(|b| match b.joint {
            JointKind::Revolute { .. } | JointKind::Ball => {
                let d = &damped.dofs.damping[b.idx_v..b.idx_v + b.joint.nv()];
                let mut diag = [0.0; 3];
                diag[..d.len()].copy_from_slice(d);
                glam::DMat3::from_diagonal(glam::DVec3::from_array(diag))
            }
            JointKind::Free | JointKind::Fixed => glam::DMat3::ZERO,
        })
        .collect();
    let no_forces = vec![Force::ZERO; damped.nbodies()];
    let mut rng = SplitMix64::new(5);
    let start_v = random_vector(&mut rng, damped.nv, 2.0);
    let cfg = StepConfig::default();
    let mut end = vec![];
    for moved in [false, true] {
        let model = if moved { &undamped } else { &damped };
        let mut data = Data::new(model);
        let (mut q, mut v) = (model.neutral(), start_v.clone());
        for _ in 0..200 {
            prepare_step(model, &mut data, &q, &v, None, &cfg).unwrap();
            let mut tau = vec![0.0; model.nv];
            let load = moved.then(|| {
                for k in root..model.nv {
                    tau[k] = -damped.dofs.damping[k] * v[k];
                }
                ActuatorLoad {
                    forces: &no_forces,
                    joint_damping: Some(&blocks),
                }
            });
            finish_step(model, &mut data, &mut q, &mut v, &tau, load, &cfg).unwrap();
        }
        end.push(q);
    }
    let err = common::rel_err(&end[0], &end[1]);
    assert!(err < 1e-12, "relative difference {err}");
}
