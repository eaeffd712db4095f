//! Penalty contact: a standing character and a box on a slope.

mod common;
use common::*;
use glam::{DMat3, DVec3};
use skeleton::model::{BoxSpec, JointSpec, PoseSpec, Solid, SolidSpec};
use skeleton::*;

/// Lowers (or raises) the root so the lowest contact corner touches y = 0.
fn place_on_ground(model: &Model, q: &mut [f64]) {
    let mut data = Data::new(model);
    forward_kinematics_positions(model, &mut data, q);
    let lowest = data
        .contact
        .points
        .iter()
        .map(|p| data.pose[p.body].point_to_parent(p.local).y)
        .fold(f64::INFINITY, f64::min);
    q[1] -= lowest;
}

struct StandResult {
    max_penetration: f64,
    foot_drift: f64,
    max_joint_error: f64,
    max_pose_change: f64,
    support: f64,
}

fn stand(model: &Model, seconds: f64, gain_scale: f64) -> StandResult {
    let mut model = model.clone();
    model.dofs.kp.iter_mut().for_each(|k| *k *= gain_scale);
    model
        .dofs
        .kv
        .iter_mut()
        .for_each(|k| *k *= gain_scale.sqrt());
    let mut data = Data::new(&model);
    let mut q = model.neutral();
    place_on_ground(&model, &mut q);
    let target = q.clone();
    let mut v = vec![0.0; model.nv];
    let cfg = StepConfig::default();
    let feet: Vec<usize> = data.contact.bodies.iter().map(|b| b.body).collect();
    let foot_pos = |data: &Data| -> Vec<DVec3> { feet.iter().map(|&b| data.pose[b].pos).collect() };
    let (mut max_pen, mut drift, mut joint_err, mut pose_change) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut settled_pose: Option<Vec<f64>> = None;
    let mut start_feet = None;
    let steps = (seconds / cfg.h).round() as usize;
    let mut support = 0.0;
    for s in 0..steps {
        prepare_step(&model, &mut data, &q, &v, None, &cfg).unwrap();
        let tau = stable_pd_prepared(&model, &mut data, &q, &v, &target, cfg.h);
        finish_step(&model, &mut data, &mut q, &mut v, &tau, None, &cfg)
            .expect("standing stays finite");
        forward_kinematics_positions(&model, &mut data, &q);
        // Settling: the first 0.5 s load the contact springs.
        if s as f64 * cfg.h >= 0.5 {
            let now = foot_pos(&data);
            let start = start_feet.get_or_insert_with(|| now.clone());
            for (a, b) in now.iter().zip(start.iter()) {
                drift = drift.max(DVec3::new(a.x - b.x, 0.0, a.z - b.z).length());
            }
            max_pen = max_pen.max(
                data.contact
                    .bodies
                    .iter()
                    .map(|b| b.max_penetration)
                    .fold(0.0, f64::max),
            );
            let mut e = vec![0.0; model.nv];
            difference(&model, &target, &q, &mut e);
            joint_err = joint_err.max(e[6..].iter().fold(0.0f64, |m, x| m.max(x.abs())));
            if s as f64 * cfg.h >= 1.0 {
                let settled = settled_pose.get_or_insert_with(|| q.clone());
                difference(&model, settled, &q, &mut e);
                pose_change = pose_change.max(e.iter().fold(0.0f64, |m, x| m.max(x.abs())));
            }
            support = data.contact.total_force().y / (model.total_mass() * 9.81);
        }
    }
    StandResult {
        max_penetration: max_pen,
        foot_drift: drift,
        max_joint_error: joint_err,
        max_pose_change: pose_change,
        support,
    }
}

/// The 72.9 kg GaitNet skeleton (or the built-in humanoid without the shared
/// folder) stands for 5 s under stable PD toward its initial pose.
///
/// The gains are the file's, scaled by 4: the file's ankle gains (250 N·m/rad
/// per ankle) are below the inverted-pendulum stiffness `m g l ≈ 620 N·m/rad`
/// needed to hold a rigid body upright without a balance controller.
/// A PD servo sags under gravity by load/kp (up to 0.07 rad at the GaitNet
/// shoulders, kp 120 N·m/rad after scaling); from t = 1 s on, the pose
/// must stay within 0.05 rad and 5 cm of where it settled (a slow ankle sway remains).
#[test]
fn character_stands_on_both_feet() {
    check_standing("built-in humanoid", &builtin::humanoid());
}

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn gaitnet_skeleton_stands_on_both_feet() {
    let model = gaitnet_model();
    assert!((model.total_mass() - 72.9).abs() < 1e-9);
    check_standing("GaitNet skeleton", &model);
}

fn check_standing(name: &str, model: &Model) {
    let r = stand(model, 5.0, 4.0);
    eprintln!(
        "{name}: penetration ≤ {:.2} mm, foot drift {:.4} mm, sag ≤ {:.4} rad, pose change after settling ≤ {:.2e}, support {:.4} body weights",
        r.max_penetration * 1e3,
        r.foot_drift * 1e3,
        r.max_joint_error,
        r.max_pose_change,
        r.support
    );
    assert!(
        r.max_penetration <= 5e-3,
        "{name}: penetration {}",
        r.max_penetration
    );
    assert!(r.foot_drift <= 1e-3, "{name}: foot drift {}", r.foot_drift);
    assert!(
        r.max_joint_error < 0.1,
        "{name}: PD sag {} rad",
        r.max_joint_error
    );
    assert!(
        r.max_pose_change < 0.05,
        "{name}: pose not held ({})",
        r.max_pose_change
    );
    assert!(
        (r.support - 1.0).abs() < 0.02,
        "{name}: ground carries {} body weights",
        r.support
    );
}

fn box_model() -> Model {
    let id = PoseSpec::from_transform(&Transform::IDENTITY);
    let spec = BodySpec {
        name: "box".into(),
        parent: None,
        joint: JointSpec {
            kind: "free".into(),
            axis: None,
            placement: id,
            lower: vec![],
            upper: vec![],
            kp: vec![],
            kv: vec![],
            damping: 0.0,
        },
        mass: 2.0,
        com: [0.0; 3],
        inertia: None,
        solid: Some(SolidSpec {
            shape: Solid::Box {
                size: [0.2, 0.1, 0.3],
            },
            pose: id,
        }),
        contact_boxes: vec![BoxSpec {
            size: [0.2, 0.1, 0.3],
            pose: id,
        }],
        mesh: None,
    };
    Model::from_specs(&[spec], DVec3::new(0.0, -9.81, 0.0), "<box>").unwrap()
}

/// Places the box resting on the inclined plane and runs it; returns the
/// displacement along the slope after settling (0.5 s) and after `t` more seconds.
fn slide(mu: f64, angle: f64, t: f64) -> (f64, f64) {
    let model = box_model();
    let mut data = Data::new(&model);
    let ground = Ground::inclined(angle);
    let cfg = StepConfig {
        ground: Some(ground),
        contact: ContactParams {
            friction: mu,
            ..Default::default()
        },
        ..Default::default()
    };
    // Box axes aligned with the slope: rotate about x by `angle`.
    let r = DMat3::from_axis_angle(DVec3::X, angle);
    let quat = glam::DQuat::from_mat3(&r);
    let centre = ground.normal * (0.05 - 0.002);
    let mut q = vec![centre.x, centre.y, centre.z, quat.x, quat.y, quat.z, quat.w];
    let mut v = vec![0.0; 6];
    let downhill = DVec3::new(0.0, -angle.sin(), angle.cos());
    let tau = vec![0.0; 6];
    let mut run = |secs: f64, q: &mut Vec<f64>, v: &mut Vec<f64>| {
        for _ in 0..(secs / cfg.h).round() as usize {
            step(&model, &mut data, q, v, &tau, None, &cfg).unwrap();
        }
        DVec3::new(q[0], q[1], q[2]).dot(downhill)
    };
    let s0 = run(0.5, &mut q, &mut v);
    let s1 = run(t, &mut q, &mut v);
    (s0, s1 - s0)
}

#[test]
fn box_sticks_on_slope_with_mu_1() {
    let (_, moved) = slide(1.0, 20f64.to_radians(), 2.0);
    eprintln!("μ = 1 on 20°: moved {:.4} mm in 2 s", moved * 1e3);
    assert!(moved.abs() < 1e-4, "box crept {moved} m");
}

#[test]
fn box_slides_on_slope_with_mu_02() {
    let theta = 20f64.to_radians();
    let mu = 0.2;
    let t = 1.0;
    // Measure acceleration from the displacement over two windows: s = v0 t + a t²/2.
    let model_a = 9.81 * (theta.sin() - mu * theta.cos());
    let (_, d1) = slide(mu, theta, t);
    let (_, d2) = slide(mu, theta, 2.0 * t);
    // With s(t) = v0 t + a t²/2 from the same start: a = (s(2t) − 2 s(t)) / t².
    let a = (d2 - 2.0 * d1) / (t * t);
    eprintln!("μ = 0.2 on 20°: measured a = {a:.4} m/s², expected {model_a:.4}");
    assert!(
        (a - model_a).abs() <= 0.05 * model_a,
        "a = {a}, expected {model_a}"
    );
}

/// A resting box yanked upward at `lift` body weights: every step's ground
/// force on it pushes (never pulls), and it leaves the ground.
#[test]
fn ground_never_pulls_a_box_lifted_off_it() {
    let model = box_model();
    let mut data = Data::new(&model);
    let cfg = StepConfig::default();
    let mut q = vec![0.0, 0.05 - 0.001, 0.0, 0.0, 0.0, 0.0, 1.0];
    let mut v = vec![0.0; 6];
    let tau = vec![0.0; 6];
    for _ in 0..(0.5 / cfg.h).round() as usize {
        step(&model, &mut data, &mut q, &mut v, &tau, None, &cfg).unwrap();
    }
    let weight = model.total_mass() * 9.81;
    assert!(
        (data.contact.total_force().y / weight - 1.0).abs() < 0.01,
        "the box rests on the ground"
    );
    let lift = 20.0;
    let fext = [Force::at_point(
        DVec3::ZERO,
        DVec3::new(0.0, lift * weight, 0.0),
    )];
    let mut least = f64::INFINITY;
    for _ in 0..(0.05 / cfg.h).round() as usize {
        step(&model, &mut data, &mut q, &mut v, &tau, Some(&fext), &cfg).unwrap();
        least = least.min(data.contact.total_force().y);
    }
    eprintln!("lifted at {lift} body weights: least ground force {least:.3} N");
    assert!(least >= 0.0, "the ground pulled with {least} N");
    assert!(q[1] > 0.06, "the box is still on the ground: y = {}", q[1]);
}
