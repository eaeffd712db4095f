//! Wrapping cylinders: moment arms against −dL/dq, lengthening velocity
//! against dL/dt, continuity across engagement, and where the wrap engages.

use super::common::*;
use glam::DVec3;
use muscle_sim::{MuscleData, MuscleModel, MuscleOptions, MuscleSpec, WaypointSpec, WrapSpec};
use skeleton::{Model, SplitMix64};

/// Knee centre of the built-in humanoid's right leg at the neutral pose
/// (hip (−0.0877, 0.8941, 0), knee 0.4133 m below).
const KNEE: [f64; 3] = [-0.087724, 0.480795, 0.0];
const RADIUS: f64 = 0.025;

/// A point `(up, fwd)` from the right knee centre, m.
fn at_knee(x: f64, up: f64, fwd: f64) -> [f64; 3] {
    [x, KNEE[1] + up, KNEE[2] + fwd]
}

fn wp(body: &str, p: [f64; 3]) -> WaypointSpec {
    WaypointSpec {
        body: body.into(),
        position: DVec3::from_array(p),
        line: None,
    }
}

/// Two wrapped units on the right leg: a gastrocnemius behind a femoral
/// cylinder about the knee axis, and a hamstring from the pelvis to the tibia
/// over a femoral cylinder (a body that is neither end's), plus the test
/// muscles without wraps.
fn model() -> (Model, MuscleModel) {
    let skel = skeleton::builtin::humanoid();
    let cylinder = |after: usize, centre: [f64; 3]| WrapSpec {
        body: "FemurR".into(),
        centre: DVec3::from_array(centre),
        axis: DVec3::X,
        radius: RADIUS,
        after_waypoint: after,
        side: -DVec3::Z,
        line: None,
    };
    let mut specs = humanoid_specs();
    specs.push(MuscleSpec {
        name: "R_WrappedGastrocnemius".into(),
        f_max: 1500.0,
        lm: 0.5,
        lt: 0.5,
        pennation: 0.3,
        type1_fraction: 0.5,
        waypoints: vec![
            wp("FemurR", at_knee(-0.09, 0.03, -0.012)),
            wp("TibiaR", at_knee(-0.09, -0.30, -0.045)),
            wp("TalusR", [-0.088, 0.045, -0.06]),
        ],
        wrap: Some(cylinder(0, KNEE)),
        line: None,
    });
    specs.push(MuscleSpec {
        name: "R_WrappedHamstring".into(),
        f_max: 1200.0,
        lm: 0.7,
        lt: 0.35,
        pennation: 0.15,
        type1_fraction: 0.5,
        waypoints: vec![
            wp("Pelvis", [-0.06, 0.92, -0.07]),
            wp("TibiaR", at_knee(-0.095, -0.03, -0.012)),
        ],
        wrap: Some(cylinder(0, at_knee(-0.09, 0.005, 0.003))),
        line: None,
    });
    let muscles = MuscleModel::new(&skel, &specs, MuscleOptions::default(), "<wrap test>")
        .expect("valid wrapped units");
    (skel, muscles)
}

fn update(muscles: &MuscleModel, md: &mut MuscleData, q: &[f64], v: &[f64]) {
    let a = vec![0.5; muscles.len()];
    coordinate(muscles, md, q, v, &a);
}

fn lengths(muscles: &MuscleModel, q: &[f64]) -> Vec<f64> {
    let mut md = MuscleData::new(muscles);
    update(muscles, &mut md, q, &vec![0.0; muscles.skeleton().nv]);
    md.lengths().to_vec()
}

fn knee_q(skel: &Model) -> usize {
    skel.bodies[skel.body_index("TibiaR").unwrap()].idx_q
}

fn knee_v(skel: &Model) -> usize {
    skel.bodies[skel.body_index("TibiaR").unwrap()].idx_v
}

/// A pose with the knee at `knee` rad and, with `rng`, the other actuated DoFs moved a little.
fn pose(skel: &Model, knee: f64, rng: Option<&mut SplitMix64>) -> Vec<f64> {
    let root_nv = skel.bodies[0].joint.nv();
    let mut dq = vec![0.0; skel.nv];
    if let Some(rng) = rng {
        for x in dq.iter_mut().skip(root_nv) {
            *x = rng.uniform(-0.3, 0.3);
        }
    }
    dq[knee_v(skel)] = 0.0;
    let mut q = vec![0.0; skel.nq];
    skeleton::integrate(skel, &skel.neutral(), &dq, 1.0, &mut q);
    q[knee_q(skel)] = knee;
    q
}

fn wrapped_units(muscles: &MuscleModel) -> Vec<(usize, usize)> {
    muscles
        .units()
        .iter()
        .enumerate()
        .filter_map(|(m, u)| u.wrap.map(|w| (m, w)))
        .collect()
}

/// The knee sweep (flexion is the tibia's positive angle), −3° to 135°.
fn knee_angles() -> Vec<f64> {
    (0..=24).map(|k| 0.1 * k as f64 - 0.05).collect()
}

#[test]
fn moment_arms_equal_minus_dl_dq_over_a_knee_sweep() {
    let (skel, muscles) = model();
    let mut rng = SplitMix64::new(7);
    let eps = 1e-6;
    let mut md = MuscleData::new(&muscles);
    let mut checked = [0usize; 2];
    for (i, knee) in knee_angles().into_iter().enumerate() {
        let q = pose(&skel, knee, (i % 2 == 1).then_some(&mut rng));
        update(&muscles, &mut md, &q, &vec![0.0; skel.nv]);
        let wrapped: Vec<bool> = md.wrap_points().iter().map(|p| p.is_some()).collect();
        let arms: Vec<Vec<f64>> = (0..muscles.len())
            .map(|m| full_moment_arms(&muscles, &md, m))
            .collect();
        for k in 0..skel.nv {
            let mut e = vec![0.0; skel.nv];
            e[k] = 1.0;
            let (mut qp, mut qm) = (vec![0.0; skel.nq], vec![0.0; skel.nq]);
            skeleton::integrate(&skel, &q, &e, eps, &mut qp);
            skeleton::integrate(&skel, &q, &e, -eps, &mut qm);
            let (lp, lm) = (lengths(&muscles, &qp), lengths(&muscles, &qm));
            for (m, w) in wrapped_units(&muscles) {
                let fd = -(lp[m] - lm[m]) / (2.0 * eps);
                assert!(
                    (fd - arms[m][k]).abs() < 1e-7,
                    "unit {m} DoF {k} knee {knee:.2} (wrapped {}): J {} vs −dL/dq {fd}",
                    wrapped[w],
                    arms[m][k]
                );
            }
        }
        for (_, w) in wrapped_units(&muscles) {
            checked[w] += usize::from(wrapped[w]);
        }
    }
    assert!(
        checked.iter().all(|&n| n >= 3),
        "the sweep wraps each unit: {checked:?}"
    );
}

#[test]
fn lengthening_velocity_is_dl_dt() {
    let (skel, muscles) = model();
    let mut rng = SplitMix64::new(11);
    let h = 1e-6;
    let mut md = MuscleData::new(&muscles);
    for knee in [0.2, 0.7, 1.2, 1.8] {
        let q = pose(&skel, knee, Some(&mut rng));
        let v: Vec<f64> = (0..skel.nv).map(|_| rng.uniform(-1.0, 1.0)).collect();
        update(&muscles, &mut md, &q, &v);
        let (mut qp, mut qm) = (vec![0.0; skel.nq], vec![0.0; skel.nq]);
        skeleton::integrate(&skel, &q, &v, h, &mut qp);
        skeleton::integrate(&skel, &q, &v, -h, &mut qm);
        let (lp, lm) = (lengths(&muscles, &qp), lengths(&muscles, &qm));
        for (m, w) in wrapped_units(&muscles) {
            let fd = (lp[m] - lm[m]) / (2.0 * h);
            assert!(
                (fd - md.velocities()[m]).abs() < 1e-7,
                "unit {m} knee {knee} (wrapped {}): L̇ {} vs dL/dt {fd}",
                md.wrap_points()[w].is_some(),
                md.velocities()[m]
            );
        }
    }
}

/// The knee angle in (lo, hi) at which unit `w`'s wrap engages, by bisection.
fn engagement(skel: &Model, muscles: &MuscleModel, w: usize, mut lo: f64, mut hi: f64) -> f64 {
    let mut md = MuscleData::new(muscles);
    let mut wraps = |knee: f64| {
        update(
            muscles,
            &mut md,
            &pose(skel, knee, None),
            &vec![0.0; skel.nv],
        );
        md.wrap_points()[w].is_some()
    };
    let at_lo = wraps(lo);
    assert_ne!(at_lo, wraps(hi), "the wrap toggles between {lo} and {hi}");
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if wraps(mid) == at_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_wrap_engages_where_the_segment_touches_the_cylinder_and_the_length_is_c1() {
    let (skel, muscles) = model();
    let gastrocnemius = muscles.unit_index("R_WrappedGastrocnemius").unwrap();
    let w = muscles.units()[gastrocnemius].wrap.unwrap();
    // Straight in deep flexion (the segment passes 3 cm from the knee axis),
    // wrapped at the neutral pose (it would pass 1.8 cm behind it).
    let mut md = MuscleData::new(&muscles);
    update(
        &muscles,
        &mut md,
        &pose(&skel, 1.5, None),
        &vec![0.0; skel.nv],
    );
    assert!(md.wrap_points()[w].is_none());
    update(
        &muscles,
        &mut md,
        &pose(&skel, 0.0, None),
        &vec![0.0; skel.nv],
    );
    let [t1, t2] = md.wrap_points()[w].expect("wraps at the neutral pose");
    let knee = DVec3::from_array(KNEE);
    for t in [t1, t2] {
        let d = t - knee;
        assert!(((d.y * d.y + d.z * d.z).sqrt() - RADIUS).abs() < 1e-12);
        assert!(d.z < 0.0, "on the posterior side");
    }
    // At the engagement angle the straight segment is tangent to the cylinder.
    let at = engagement(&skel, &muscles, w, 0.0, 1.5);
    let mut sd = skeleton::Data::new(&skel);
    skeleton::forward_kinematics_positions(&skel, &mut sd, &pose(&skel, at, None));
    let a = &muscles.anchors()[muscles.units()[gastrocnemius].anchors.clone()];
    let (p, s) = (a[0].world(&sd.pose), a[1].world(&sd.pose));
    let femur = muscles.wraps()[w].body;
    let c = sd.pose[femur].point_to_parent(muscles.wraps()[w].centre);
    let u = (s - p).normalize();
    let axis = sd.pose[femur].rot * muscles.wraps()[w].axis;
    // Distance between the segment's line and the axis.
    let n = u.cross(axis).normalize();
    assert!(((p - c).dot(n).abs() - RADIUS).abs() < 1e-9);
    // Length continuous and smooth across it: one-sided slopes agree.
    let l = |knee: f64| lengths(&muscles, &pose(&skel, knee, None))[gastrocnemius];
    let h = 1e-5;
    let left = (l(at) - l(at - 2.0 * h)) / (2.0 * h);
    let right = (l(at + 2.0 * h) - l(at)) / (2.0 * h);
    assert!(
        (left - right).abs() < 1e-6,
        "slopes {left} and {right} m/rad"
    );
    assert!((l(at + 1e-9) - l(at - 1e-9)).abs() < 1e-10);
}

#[test]
fn a_wrapped_unit_holds_its_knee_moment_arm_near_the_radius() {
    let (skel, muscles) = model();
    let m = muscles.unit_index("R_WrappedGastrocnemius").unwrap();
    let k = knee_v(&skel);
    let mut md = MuscleData::new(&muscles);
    for knee in [-0.05, 0.1, 0.25] {
        update(
            &muscles,
            &mut md,
            &pose(&skel, knee, None),
            &vec![0.0; skel.nv],
        );
        assert!(md.wrap_points()[muscles.units()[m].wrap.unwrap()].is_some());
        let r = full_moment_arms(&muscles, &md, m)[k].abs();
        assert!((r - RADIUS).abs() < 1e-9, "knee {knee}: {r} m");
    }
}

#[test]
fn wraps_are_checked() {
    let skel = skeleton::builtin::humanoid();
    let base = MuscleSpec {
        name: "R_X".into(),
        f_max: 100.0,
        lm: 0.5,
        lt: 0.5,
        pennation: 0.0,
        type1_fraction: 0.5,
        waypoints: vec![
            wp("FemurR", at_knee(-0.09, 0.03, -0.012)),
            wp("TibiaR", at_knee(-0.09, -0.30, -0.045)),
        ],
        wrap: Some(WrapSpec {
            body: "FemurR".into(),
            centre: DVec3::from_array(KNEE),
            axis: DVec3::X,
            radius: RADIUS,
            after_waypoint: 0,
            side: -DVec3::Z,
            line: None,
        }),
        line: None,
    };
    let err = |f: &dyn Fn(&mut WrapSpec)| {
        let mut s = base.clone();
        f(s.wrap.as_mut().unwrap());
        MuscleModel::new(&skel, &[s], MuscleOptions::default(), "w.xml")
            .unwrap_err()
            .to_string()
    };
    assert!(
        MuscleModel::new(
            &skel,
            std::slice::from_ref(&base),
            MuscleOptions::default(),
            "w.xml"
        )
        .is_ok()
    );
    for (f, want) in [
        (
            &(|w: &mut WrapSpec| w.body = "Nope".into()) as &dyn Fn(&mut WrapSpec),
            "unknown body 'Nope'",
        ),
        (&|w: &mut WrapSpec| w.radius = -1.0, "radius"),
        (&|w: &mut WrapSpec| w.after_waypoint = 1, "after_waypoint"),
        (&|w: &mut WrapSpec| w.axis = DVec3::ZERO, "axis"),
        (&|w: &mut WrapSpec| w.side = DVec3::X, "side"),
    ] {
        let e = err(f);
        assert!(
            e.contains(want) && e.contains("w.xml") && e.contains("R_X"),
            "{e}"
        );
    }
}
