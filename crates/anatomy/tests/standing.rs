//! The whole shipped model stands stably for 5 s under stable PD toward its
//! initial pose, with every muscle passive (a = 0, passive forces applied).

use anatomy::Anatomy;
use glam::DVec3;
use skeleton::{
    Data, StepConfig, difference, finish_step, forward_kinematics_positions, prepare_step,
    stable_pd_prepared,
};

#[test]
fn stands_five_seconds_with_passive_muscles() {
    let a = Anatomy::shipped().unwrap();
    // Gains ×4, as the skeleton crate's standing test: the file gains are
    // below the inverted-pendulum stiffness needed without a balance controller.
    let mut model = a.skeleton.clone();
    model.dofs.kp.iter_mut().for_each(|k| *k *= 4.0);
    model.dofs.kv.iter_mut().for_each(|k| *k *= 2.0);
    let mut data = Data::new(&model);
    let mut q = model.neutral();
    forward_kinematics_positions(&model, &mut data, &q);
    let lowest = data
        .contact
        .points
        .iter()
        .map(|p| data.pose[p.body].point_to_parent(p.local).y)
        .fold(f64::INFINITY, f64::min);
    q[1] -= lowest;
    let target = q.clone();
    let mut v = vec![0.0; model.nv];
    let cfg = StepConfig::default();
    let mut md = muscle_sim::MuscleData::new(&a.muscles);
    let mut msd = Data::new(&a.skeleton);
    let zero = vec![0.0; a.muscles.len()];
    let steps = (5.0 / cfg.h).round() as usize;
    let (mut max_err, mut max_passive, mut max_pen) = (0.0f64, 0.0f64, 0.0f64);
    let mut e = vec![0.0; model.nv];
    let start_com = {
        forward_kinematics_positions(&model, &mut data, &q);
        skeleton::center_of_mass(&model, &data)
    };
    for s in 0..steps {
        let fext = muscle_sim::update(&a.muscles, &mut md, &mut msd, &q, &v, &zero)
            .expect("muscle state finite")
            .to_vec();
        max_passive = max_passive.max(md.forces().iter().fold(0.0f64, |m, f| m.max(f.abs())));
        prepare_step(&model, &mut data, &q, &v, Some(&fext), &cfg).unwrap();
        let tau = stable_pd_prepared(&model, &mut data, &q, &v, &target, cfg.h);
        finish_step(&model, &mut data, &mut q, &mut v, &tau, None, &cfg)
            .expect("standing stays finite");
        if s as f64 * cfg.h >= 0.5 {
            difference(&model, &target, &q, &mut e);
            max_err = max_err.max(e[6..].iter().fold(0.0f64, |m, x| m.max(x.abs())));
            max_pen = max_pen.max(
                data.contact
                    .bodies
                    .iter()
                    .map(|b| b.max_penetration)
                    .fold(0.0, f64::max),
            );
        }
    }
    forward_kinematics_positions(&model, &mut data, &q);
    let com = skeleton::center_of_mass(&model, &data);
    let drift = DVec3::new(com.x - start_com.x, 0.0, com.z - start_com.z).length();
    eprintln!(
        "5 s standing: joint error ≤ {max_err:.4} rad, largest passive muscle force {max_passive:.2} N, penetration ≤ {:.2} mm, COM drift {:.2} mm",
        max_pen * 1e3,
        drift * 1e3
    );
    assert!(max_err < 0.1, "joints sagged {max_err} rad");
    assert!(max_pen < 5e-3, "penetration {max_pen} m");
    // The PD servo sags by load/kp (a slow ankle sway); the centre of mass must stay well inside the 20 cm long feet.
    assert!(drift < 0.05, "centre of mass drifted {drift} m");
    assert!(
        max_passive < 200.0,
        "passive muscle force {max_passive} N while standing"
    );
    assert!(v.iter().all(|x| x.abs() < 0.5), "still moving: {v:?}");
}
