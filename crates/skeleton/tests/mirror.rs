//! Left/right mirroring commutes with the dynamics.

mod common;
use common::*;
use skeleton::*;

/// On the built-in humanoid, which is exactly symmetric, `aba(mirror(x)) = mirror(aba(x))` to round-off.
#[test]
fn aba_commutes_with_mirror_on_a_symmetric_model() {
    let model = builtin::humanoid();
    model
        .mirror_available()
        .expect("built-in humanoid is symmetric");
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(17);
    let mut worst = 0.0f64;
    for _ in 0..100 {
        let q = random_configuration(&model, &mut rng, 1.2);
        let v = random_vector(&mut rng, model.nv, 3.0);
        let tau = random_vector(&mut rng, model.nv, 40.0);
        let a = aba(&model, &mut data, &q, &v, &tau, None).to_vec();
        let qm = model.mirror(&q, JointVector::Configuration).unwrap();
        let vm = model.mirror(&v, JointVector::Tangent).unwrap();
        let tm = model.mirror(&tau, JointVector::Tangent).unwrap();
        let am = aba(&model, &mut data, &qm, &vm, &tm, None).to_vec();
        worst = worst.max(rel_err(
            &am,
            &model.mirror(&a, JointVector::Tangent).unwrap(),
        ));
    }
    eprintln!("built-in humanoid: max rel err of aba(mirror) vs mirror(aba): {worst:.2e}");
    assert!(worst < 1e-10, "{worst}");
}

/// Mirroring twice is the identity, and the mirrored pose is the reflected pose.
#[test]
fn mirror_reflects_body_positions() {
    let model = builtin::humanoid();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(2);
    let q = random_configuration(&model, &mut rng, 1.0);
    let qm = model.mirror(&q, JointVector::Configuration).unwrap();
    assert!(rel_err(&model.mirror(&qm, JointVector::Configuration).unwrap(), &q) < 1e-15);
    forward_kinematics_positions(&model, &mut data, &q);
    let poses = data.pose.clone();
    forward_kinematics_positions(&model, &mut data, &qm);
    for (i, b) in model.bodies.iter().enumerate() {
        let twin = skeleton::mirror::twin_name(&b.name)
            .and_then(|n| model.body_index(&n))
            .unwrap_or(i);
        let p = poses[twin].pos;
        let pm = data.pose[i].pos;
        assert!(
            (pm - glam::DVec3::new(-p.x, p.y, p.z)).length() < 1e-12,
            "{}",
            b.name
        );
    }
}

/// The GaitNet skeleton's file is exactly left/right symmetric, so its
/// mirrored dynamics agree to round-off too.
#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn gaitnet_skeleton_is_symmetric() {
    let model = gaitnet_model();
    model
        .mirror_available()
        .expect("GaitNet joint structure is symmetric");
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(4);
    let mut worst = 0.0f64;
    for _ in 0..50 {
        let q = random_configuration(&model, &mut rng, 1.0);
        let v = random_vector(&mut rng, model.nv, 2.0);
        let tau = random_vector(&mut rng, model.nv, 40.0);
        let a = aba(&model, &mut data, &q, &v, &tau, None).to_vec();
        let am = aba(
            &model,
            &mut data,
            &model.mirror(&q, JointVector::Configuration).unwrap(),
            &model.mirror(&v, JointVector::Tangent).unwrap(),
            &model.mirror(&tau, JointVector::Tangent).unwrap(),
            None,
        )
        .to_vec();
        worst = worst.max(rel_err(
            &am,
            &model.mirror(&a, JointVector::Tangent).unwrap(),
        ));
    }
    eprintln!("GaitNet skeleton: max rel err of aba(mirror) vs mirror(aba): {worst:.2e}");
    assert!(worst < 1e-10, "{worst}");
}

#[test]
fn twin_names() {
    assert_eq!(
        skeleton::mirror::twin_name("FemurR").as_deref(),
        Some("FemurL")
    );
    assert_eq!(
        skeleton::mirror::twin_name("L_Gluteus").as_deref(),
        Some("R_Gluteus")
    );
    assert_eq!(skeleton::mirror::twin_name("Pelvis"), None);
}
