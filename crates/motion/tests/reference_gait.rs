//! The procedural reference gait cycle: planted feet, speed, symmetry,
//! validity, periodicity, interpolation, and the shipped BVH asset.

use glam::DVec3;
use motion::bvh::{Bvh, BvhMapping, CENTIMETRE, bvh_to_configurations};
use motion::reference_gait::{
    FootContact, GaitCurves, GaitError, GaitParams, ReferenceCycle, reference_cycle,
};
use skeleton::*;
use std::path::PathBuf;

fn default_cycle() -> (Model, ReferenceCycle) {
    let model = builtin::humanoid();
    let cycle = reference_cycle(&model, &GaitParams::default()).expect("default reference cycle");
    (model, cycle)
}

/// Largest |a ⊖ b| component.
fn manifold_gap(model: &Model, a: &[f64], b: &[f64]) -> f64 {
    let mut d = vec![0.0; model.nv];
    difference(model, a, b, &mut d);
    d.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// World positions of all contact corners (indexed like `data.contact.points`) in frame `k` of the unrolled motion.
fn corners(model: &Model, data: &mut Data, cycle: &ReferenceCycle, k: i64) -> Vec<DVec3> {
    forward_kinematics_positions(model, data, &cycle.frame(k));
    data.contact
        .points
        .iter()
        .map(|p| data.pose[p.body].point_to_parent(p.local))
        .collect()
}

/// Three walking speeds used across the tests: default, slow and fast.
fn speeds() -> [GaitParams; 3] {
    [
        GaitParams::default(),
        GaitParams {
            cadence: 100.0,
            stride_length: 1.2,
            frame_rate: 100.0,
            ..Default::default()
        },
        GaitParams {
            cadence: 118.0,
            stride_length: 1.45,
            frame_rate: 240.0,
            ..Default::default()
        },
    ]
}

/// Touching corners slide at most 5 mm per stance, nothing sinks more than
/// 2 mm into the ground, and in every frame some corner is within the
/// contact band (`BLEND_HEIGHT`, 1 cm) of the ground: the stance foot stops
/// a few mm short where the knee would hyperextend.
#[test]
fn stance_feet_stay_planted() {
    let model = builtin::humanoid();
    for params in speeds() {
        let cycle = reference_cycle(&model, &params).unwrap();
        let FootContact {
            slide,
            runs,
            penetration,
            ground_gap,
        } = cycle.foot_contact(&model);
        eprintln!(
            "reference gait at {} steps/min, {} m: max stance slide {:.2} mm over {runs} touching runs, max penetration {penetration:.1e} m, max |lowest corner height| {ground_gap:.1e} m",
            params.cadence,
            params.stride_length,
            slide * 1e3
        );
        assert!(runs >= 8, "{runs}");
        assert!(slide <= 0.005, "stance slide {slide} m");
        assert!(penetration <= 0.002, "penetration {penetration} m");
        assert!(
            ground_gap < motion::reference_gait::BLEND_HEIGHT,
            "{ground_gap}"
        );
    }
}

/// The swing foot clears the ground in mid-swing.
#[test]
fn swing_foot_clears_the_ground() {
    let (model, cycle) = default_cycle();
    let mut data = Data::new(&model);
    let right_foot = ["TalusR", "FootPinkyR", "FootThumbR"].map(|n| model.body_index(n).unwrap());
    let right: Vec<usize> = data
        .contact
        .points
        .iter()
        .enumerate()
        .filter(|(_, p)| right_foot.contains(&p.body))
        .map(|(i, _)| i)
        .collect();
    let n = cycle.frames.len();
    // Right mid-swing: 70–90 % of the right cycle, i.e. 20–40 % of the left-started cycle.
    let clearance = (n / 5..2 * n / 5)
        .map(|k| {
            let c = corners(&model, &mut data, &cycle, k as i64);
            right.iter().map(|&i| c[i].y).fold(f64::INFINITY, f64::min)
        })
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "reference gait: minimum right-foot clearance in mid-swing {:.1} mm",
        clearance * 1e3
    );
    assert!(clearance > 0.005, "{clearance}");
}

#[test]
fn speed_matches_stride_and_cadence() {
    let model = builtin::humanoid();
    for params in speeds() {
        let cycle = reference_cycle(&model, &params).unwrap();
        let expected = params.stride_length * params.cadence / 120.0;
        // Measured from the configurations: the root one cycle later, over the period.
        let travel = DVec3::from_slice(&cycle.pose_at(&model, 1.0)[..3])
            - DVec3::from_slice(&cycle.pose_at(&model, 0.0)[..3]);
        let speed = travel.z / cycle.period();
        let err = (speed - expected).abs() / expected;
        eprintln!(
            "reference gait at {} steps/min, {} m stride, {} Hz: {} frames of {:.6} s, speed {speed:.4} m/s vs {expected:.4} (rel. err {err:.1e}), hip excursion ×{:.3}, lateral drift {:.1e} m",
            params.cadence,
            params.stride_length,
            params.frame_rate,
            cycle.frames.len(),
            cycle.frame_time,
            cycle.hip_excursion_scale,
            travel.x
        );
        assert!(err < 0.02, "{err}");
        assert!((cycle.period() - 120.0 / params.cadence).abs() < 1e-12);
        assert!(travel.x.abs() < 1e-9 && travel.y.abs() < 1e-9, "{travel}");
        assert!(((1.0 / cycle.frame_time) - params.frame_rate).abs() / params.frame_rate < 0.01);
    }
}

/// The centre of mass moves like a walker's: forward speed within ±20 % of
/// the mean (the fore-aft force of ±0.2 BW in Winter 2009 implies ≈ ±12 % at
/// this cadence); the pelvis 2–5 cm peak to peak vertically, highest in
/// mid-stance, and swaying 1–4 cm toward the stance foot.
#[test]
fn pelvis_motion_is_plausible() {
    let (model, cycle) = default_cycle();
    let n = cycle.frames.len() as i64;
    let mut data = Data::new(&model);
    let com: Vec<DVec3> = (-1..=n)
        .map(|k| {
            forward_kinematics_positions(&model, &mut data, &cycle.frame(k));
            center_of_mass(&model, &data)
        })
        .collect();
    let speed: Vec<f64> = (1..=n as usize)
        .map(|k| (com[k + 1].z - com[k - 1].z) / (2.0 * cycle.frame_time))
        .collect();
    let worst = speed
        .iter()
        .map(|v| (v / cycle.speed() - 1.0).abs())
        .fold(0.0f64, f64::max);
    let pelvis_speed: Vec<f64> = (0..n)
        .map(|k| (cycle.frame(k + 1)[2] - cycle.frame(k - 1)[2]) / (2.0 * cycle.frame_time))
        .collect();
    let pelvis_worst = pelvis_speed
        .iter()
        .map(|v| (v / cycle.speed() - 1.0).abs())
        .fold(0.0f64, f64::max);
    let height: Vec<f64> = cycle.frames.iter().map(|q| q[1]).collect();
    let (lo, hi) = height
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &y| (a.min(y), b.max(y)));
    let at = |percent: i64| (n * percent / 100) as usize;
    let sway = |percent: i64| cycle.frames[at(percent)][0];
    eprintln!(
        "reference gait: centre-of-mass forward speed within ±{:.1} % of {:.3} m/s (pelvis ±{:.1} %), pelvis height {lo:.3}…{hi:.3} m, lateral position at left mid-stance {:+.1} cm, at right mid-stance {:+.1} cm",
        worst * 100.0,
        cycle.speed(),
        pelvis_worst * 100.0,
        sway(30) * 100.0,
        sway(80) * 100.0
    );
    assert!(worst < 0.2, "{worst}");
    assert!((0.02..0.05).contains(&(hi - lo)), "{lo} {hi}");
    assert!(height[at(25)] > height[at(0)] + 0.01 && height[at(75)] > height[at(50)] + 0.01);
    assert!(
        (0.01..0.04).contains(&sway(30)) && (-0.04..-0.01).contains(&sway(80)),
        "{} {}",
        sway(30),
        sway(80)
    );
}

/// Frame k + N/2 is the mirror of frame k, half a stride further on.
#[test]
fn cycle_is_left_right_symmetric() {
    let (model, cycle) = default_cycle();
    let n = cycle.frames.len();
    assert_eq!(n % 2, 0);
    let mut worst = 0.0f64;
    for k in 0..n {
        let mut mirrored = model
            .mirror(&cycle.frames[k], JointVector::Configuration)
            .unwrap();
        mirrored[2] += 0.5 * cycle.stride;
        worst = worst.max(manifold_gap(
            &model,
            &cycle.frame((k + n / 2) as i64),
            &mirrored,
        ));
    }
    eprintln!("reference gait: max symmetry error |q(φ+½) ⊖ mirror(q(φ))| = {worst:.2e}");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn configurations_are_valid_and_within_limits() {
    let (model, cycle) = default_cycle();
    let mut margin = f64::INFINITY;
    for (k, q) in cycle.frames.iter().enumerate() {
        model
            .check_configuration(q)
            .unwrap_or_else(|e| panic!("frame {k}: {e}"));
        for b in &model.bodies[1..] {
            let values = match b.joint {
                JointKind::Ball => skeleton::configuration::ball_rotation_vector(&q[b.idx_q..])
                    .to_array()
                    .to_vec(),
                JointKind::Revolute { .. } => vec![q[b.idx_q]],
                _ => continue,
            };
            for (d, v) in values.iter().enumerate() {
                let (lo, hi) = (model.dofs.lower[b.idx_v + d], model.dofs.upper[b.idx_v + d]);
                assert!(
                    *v >= lo && *v <= hi,
                    "frame {k}: {} = {v} outside [{lo}, {hi}]",
                    model.dof_name(b.idx_v + d)
                );
                margin = margin.min(v - lo).min(hi - v);
            }
        }
    }
    eprintln!("reference gait: smallest distance to a joint limit {margin:.3} rad");
}

/// Sagittal joint angles have normative peaks.
#[test]
fn sagittal_angles_are_normative() {
    let (model, cycle) = default_cycle();
    let idx = |name: &str| model.bodies[model.body_index(name).unwrap()].idx_q;
    let range = |f: &dyn Fn(&[f64]) -> f64| {
        cycle
            .frames
            .iter()
            .map(|q| f(q).to_degrees())
            .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)))
    };
    let ball_x =
        |i: usize| move |q: &[f64]| skeleton::configuration::ball_rotation_vector(&q[i..]).x;
    let (tilt_lo, tilt_hi) = range(&|q| skeleton::configuration::ball_rotation_vector(&q[3..]).x);
    let (hip_lo, hip_hi) = range(&ball_x(idx("FemurL")));
    let (knee_lo, knee_hi) = range(&|q| q[idx("TibiaL")]);
    let (ank_lo, ank_hi) = range(&ball_x(idx("TalusL")));
    // Model rotations about +x: hip flexion and ankle dorsiflexion are negative; clinical hip angles are relative to the pelvis.
    eprintln!(
        "reference gait (left): hip flexion {:.1}°…{:.1}°, knee flexion {knee_lo:.1}°…{knee_hi:.1}°, ankle dorsiflexion {:.1}°…{:.1}°, pelvic tilt {tilt_lo:.1}°…{tilt_hi:.1}°",
        -hip_hi, -hip_lo, -ank_hi, -ank_lo
    );
    assert!(
        (25.0..40.0).contains(&-hip_lo) && (-20.0..-5.0).contains(&-hip_hi),
        "hip {hip_lo} {hip_hi}"
    );
    assert!(
        (55.0..70.0).contains(&knee_hi) && knee_lo >= 0.0,
        "knee {knee_lo} {knee_hi}"
    );
    assert!(
        (5.0..15.0).contains(&-ank_lo) && (-25.0..-10.0).contains(&-ank_hi),
        "ankle {ank_lo} {ank_hi}"
    );
}

/// The frame after the last continues the motion: the manifold step across
/// the cycle boundary and its change are like those inside the cycle.
#[test]
fn cycle_is_periodic() {
    let (model, cycle) = default_cycle();
    let n = cycle.frames.len() as i64;
    let step = |k: i64| {
        let mut d = vec![0.0; model.nv];
        difference(&model, &cycle.frame(k), &cycle.frame(k + 1), &mut d);
        d
    };
    let change = |k: i64| {
        step(k)
            .iter()
            .zip(step(k - 1))
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
    };
    let interior = (2..n - 2).map(change).fold(0.0f64, f64::max);
    let boundary = [n - 1, n, n + 1]
        .into_iter()
        .map(change)
        .fold(0.0f64, f64::max);
    eprintln!(
        "reference gait: largest step change across the cycle boundary {boundary:.2e}, inside {interior:.2e}"
    );
    assert!(
        boundary <= interior * 1.01 + 1e-12,
        "{boundary} vs {interior}"
    );
    assert!((cycle.frame(n)[2] - cycle.frames[0][2] - cycle.stride).abs() < 1e-12);
}

#[test]
fn pose_and_velocity_lookup() {
    let (model, cycle) = default_cycle();
    let n = cycle.frames.len();
    for k in [0, 1, n / 2, n - 1] {
        let phase = k as f64 / n as f64;
        assert!(manifold_gap(&model, &cycle.pose_at(&model, phase), &cycle.frames[k]) < 1e-12);
        assert!(
            manifold_gap(
                &model,
                &cycle.pose_at(&model, phase + 2.0),
                &cycle.frame(k as i64 + 2 * n as i64)
            ) < 1e-12
        );
    }
    let between = cycle.pose_at(&model, 10.5 / n as f64);
    model.check_configuration(&between).unwrap();
    // Integrating the velocity over a short time lands on the later pose.
    let mut worst = 0.0f64;
    for i in 0..40 {
        let phase = -0.3 + i as f64 * 0.037;
        let dt = 0.2 * cycle.frame_time;
        let v = cycle.velocity_at(&model, phase);
        let mut q = vec![0.0; model.nq];
        integrate(&model, &cycle.pose_at(&model, phase), &v, dt, &mut q);
        let target = cycle.pose_at(&model, phase + dt / cycle.period());
        worst = worst.max(manifold_gap(&model, &q, &target));
    }
    let v = cycle.velocity_at(&model, 0.3);
    eprintln!(
        "reference gait: velocity-integration error over 0.2 frame {worst:.2e}; root forward velocity at 30 % {:.3} m/s",
        v[2]
    );
    // The stance-leg solve leaves the joint velocities a few kinks (contact,
    // foot flat, take-off and landing), where the central difference is less exact.
    assert!(worst < 1e-2, "{worst}");
    // The pelvis is slowest in mid-stance, while the swing leg passes it (the centre of mass is checked above).
    assert!((v[2] / cycle.speed() - 1.0).abs() < 0.3, "{}", v[2]);
}

#[test]
fn bad_parameters_and_models_are_reported() {
    let model = builtin::humanoid();
    let err = reference_cycle(
        &model,
        &GaitParams {
            cadence: -1.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            GaitError::Parameter {
                field: "cadence",
                ..
            }
        ),
        "{err}"
    );
    let err = reference_cycle(
        &model,
        &GaitParams {
            frame_rate: 2.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("frame_rate"), "{err}");
    let err = reference_cycle(
        &model,
        &GaitParams {
            stride_length: 6.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(err, GaitError::Stride { .. }), "{err}");
    eprintln!("unreachable stride: {err}");
    let mut curves = GaitCurves::default();
    curves.knee_flexion[2].0 = 10.0;
    let err = reference_cycle(
        &model,
        &GaitParams {
            curves,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "gait parameter `curves.knee_flexion`: knot 2: percent 10 does not increase"
    );
    let mut curves = GaitCurves::default();
    curves.pelvic_tilt.push((60.0, 10.0));
    let err = reference_cycle(
        &model,
        &GaitParams {
            curves,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .contains("`curves.pelvic_tilt`: knot 4 (60, 10): percent must be in [0, 50)"),
        "{err}"
    );
    let mut specs = builtin::humanoid_specs();
    specs.retain(|s| s.name != "HandL" && s.name != "ForeArmL");
    let handless = Model::from_specs(&specs, DVec3::new(0.0, -9.81, 0.0), "handless").unwrap();
    let err = reference_cycle(&handless, &GaitParams::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "handless: the reference gait needs a body 'ForeArmL'"
    );
}

/// `assets/reference_gait.bvh` is what the generator and the BVH writer produce now.
#[test]
fn shipped_asset_matches_the_generator() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/reference_gait.bvh");
    let shipped = Bvh::load(&path).unwrap_or_else(|e| {
        panic!(
            "{e}; regenerate with `cargo run -p motion --release --example write_reference_gait`"
        )
    });
    let (model, cycle) = default_cycle();
    let fresh = cycle.to_bvh(&model).unwrap();
    let stale = "assets/reference_gait.bvh is stale; regenerate with `cargo run -p motion --release --example write_reference_gait`";
    assert_eq!(shipped.joints().len(), fresh.joints().len(), "{stale}");
    for (a, b) in shipped.joints().iter().zip(fresh.joints()) {
        assert_eq!(
            (&a.name, a.parent, &a.channels),
            (&b.name, b.parent, &b.channels),
            "{stale}"
        );
        assert!(
            (a.offset - b.offset).abs().max_element() < 1e-6,
            "{stale}: joint {}",
            a.name
        );
    }
    assert!(
        (shipped.frame_time() - fresh.frame_time()).abs() < 1e-15,
        "{stale}"
    );
    assert_eq!(shipped.frames().len(), fresh.frames().len(), "{stale}");
    let worst = shipped
        .frames()
        .iter()
        .flatten()
        .zip(fresh.frames().iter().flatten())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        worst < 1e-6,
        "{stale} (largest channel difference {worst:e})"
    );
    // Read back through the model mapping, it is the generated cycle.
    let frames = bvh_to_configurations(
        &model,
        &shipped,
        &BvhMapping::same_names(&model, CENTIMETRE),
    )
    .unwrap();
    let gap = frames
        .iter()
        .zip(&cycle.frames)
        .map(|(a, b)| manifold_gap(&model, a, b))
        .fold(0.0f64, f64::max);
    assert!(gap < 1e-6, "{gap}");
}

/// The balanced construction (centre of mass on a prescribed path, stance
/// legs solved): the speed is stride × cadence / 120 exactly, frame k + N/2
/// is the mirror of frame k, and no corner sinks more than 2 mm into the ground.
#[test]
fn balanced_cycle_keeps_speed_symmetry_and_the_ground() {
    let model = builtin::humanoid();
    let params = GaitParams {
        balance: Some(motion::reference_gait::Balance::default()),
        ..Default::default()
    };
    let cycle = reference_cycle(&model, &params).unwrap();
    let n = cycle.frames.len();
    let expected = params.stride_length * params.cadence / 120.0;
    let travel = cycle.frame(n as i64)[2] - cycle.frames[0][2];
    assert!(
        (travel / cycle.period() - expected).abs() < 1e-12 * expected,
        "{travel}"
    );
    let mut worst = 0.0f64;
    for k in 0..n {
        let mut mirrored = model
            .mirror(&cycle.frames[k], JointVector::Configuration)
            .unwrap();
        mirrored[2] += 0.5 * cycle.stride;
        worst = worst.max(manifold_gap(
            &model,
            &cycle.frame((k + n / 2) as i64),
            &mirrored,
        ));
    }
    let FootContact {
        slide,
        runs,
        penetration,
        ground_gap,
    } = cycle.foot_contact(&model);
    let height: Vec<f64> = cycle.frames.iter().map(|q| q[1]).collect();
    let (lo, hi) = height
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &y| (a.min(y), b.max(y)));
    let sway = cycle.frames.iter().map(|q| q[0]).fold(f64::MIN, f64::max);
    eprintln!(
        "balanced reference gait: symmetry error {worst:.1e}, max stance slide {:.2} mm over {runs} touching runs, max penetration {:.2} mm, max |lowest corner height| {:.2} mm, pelvis height {lo:.3}…{hi:.3} m ({:.1} cm), pelvis sway ±{:.1} cm",
        slide * 1e3,
        penetration * 1e3,
        ground_gap * 1e3,
        (hi - lo) * 100.0,
        sway * 100.0
    );
    assert!(worst < 1e-9, "{worst}");
    assert!(penetration <= 0.002, "penetration {penetration} m");
}

/// Over the corners of the environment's gait conditions (stride and
/// cadence at 0.75 and 1.25 of 1.35 m and 110 steps/min, paper §6) the
/// balanced cycle is generated, keeps its speed and does not sink into the ground.
#[test]
fn balanced_cycle_covers_the_condition_range() {
    let model = builtin::humanoid();
    for (stride, cadence) in [(0.75, 0.75), (0.75, 1.25), (1.25, 0.75), (1.25, 1.25)] {
        let params = GaitParams {
            cadence: 110.0 * cadence,
            stride_length: 1.35 * stride,
            ..Default::default()
        };
        let cycle = reference_cycle(&model, &params)
            .unwrap_or_else(|e| panic!("stride ×{stride}, cadence ×{cadence}: {e}"));
        let FootContact {
            slide,
            penetration,
            ground_gap,
            ..
        } = cycle.foot_contact(&model);
        eprintln!(
            "balanced reference gait at stride ×{stride}, cadence ×{cadence}: slide {:.2} mm, penetration {:.2} mm, lowest corner up to {:.2} mm",
            slide * 1e3,
            penetration * 1e3,
            ground_gap * 1e3
        );
        assert!((cycle.speed() - params.stride_length * params.cadence / 120.0).abs() < 1e-9);
        assert!(
            penetration <= 0.002 && ground_gap < motion::reference_gait::BLEND_HEIGHT,
            "{penetration} {ground_gap}"
        );
    }
}
