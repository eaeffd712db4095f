//! Muscle forces applied to the skeleton: internal (no net wrench), consistent
//! with J^c a + F^p, momentum conserving, mirror symmetric.

use super::common::*;
use muscle_sim::{Coordination, MuscleData, MuscleModel, MuscleOptions, ViaPointForces};
use skeleton::{Force, JointVector, Model, SplitMix64, StepConfig};

fn net_world_wrench(sd: &skeleton::Data, fext: &[Force]) -> Force {
    let mut w = Force::ZERO;
    for (x, f) in sd.pose.iter().zip(fext) {
        w += x.force_to_parent(f);
    }
    w
}

fn check_internal_and_consistent(skel: &Model, muscles: &MuscleModel, seed: u64) {
    let mut rng = SplitMix64::new(seed);
    let mut md = MuscleData::new(muscles);
    let mut sd = skeleton::Data::new(skel);
    let mut zero_g = skel.clone();
    zero_g.gravity = glam::DVec3::ZERO;
    let mut sd0 = skeleton::Data::new(&zero_g);
    for _ in 0..4 {
        let q = skeleton::random_configuration(skel, &mut rng, 0.6);
        let v = skeleton::random_vector(&mut rng, skel.nv, 1.0);
        let a = activations(&mut rng, muscles.len(), 0.0, 1.0);
        let fext = muscle_sim::update(muscles, &mut md, &mut sd, &q, &v, &a)
            .unwrap()
            .to_vec();
        // Scale: the sum of |force| over every anchor force.
        let scale: f64 = md.forces().iter().map(|f| f.abs()).sum::<f64>().max(1.0);
        let w = net_world_wrench(&sd, &fext);
        assert!(
            w.f.length() < 1e-12 * scale,
            "net force {:?} (scale {scale} N)",
            w.f
        );
        assert!(
            w.n.length() < 1e-12 * scale,
            "net moment {:?} about the world origin",
            w.n
        );
        // Generalised force of fext (−RNEA at zero velocity and acceleration,
        // no gravity) equals J^c a + F^p, root rows zero.
        let zeros = vec![0.0; skel.nv];
        let tau_fext: Vec<f64> = skeleton::rnea(&zero_g, &mut sd0, &q, &zeros, &zeros, Some(&fext))
            .iter()
            .map(|t| -t)
            .collect();
        let c = muscle_sim::coordination_data(muscles, &mut md).unwrap();
        let mut tau = vec![0.0; skel.nv];
        c.torque(&a, &mut tau).unwrap();
        let tscale = tau.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        for k in 0..skel.nv {
            assert!(
                (tau[k] - tau_fext[k]).abs() < 1e-10 * tscale,
                "DoF {}: J^c a + F^p = {} vs fext {}",
                skel.dof_name(k),
                tau[k],
                tau_fext[k]
            );
        }
        for k in 0..muscles.root_dofs() {
            assert!(tau_fext[k].abs() < 1e-10 * tscale && tau[k] == 0.0);
        }
    }
}

#[test]
fn forces_are_internal_and_match_coordination_data() {
    for mode in [ViaPointForces::PrimaryBody, ViaPointForces::Blended] {
        let (skel, muscles) = humanoid(MuscleOptions {
            via_point_forces: mode,
            ..Default::default()
        });
        check_internal_and_consistent(&skel, &muscles, 3);
    }
}

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn forces_are_internal_and_match_coordination_data_on_gaitnet() {
    for mode in [ViaPointForces::PrimaryBody, ViaPointForces::Blended] {
        let (skel, muscles) = gaitnet(MuscleOptions {
            via_point_forces: mode,
            ..Default::default()
        });
        check_internal_and_consistent(&skel, &muscles, 4);
    }
}

/// What a muscles-only run on the floating body did.
#[derive(Debug)]
struct Drift {
    /// Largest deviation of the total linear momentum, kg·m/s.
    linear: f64,
    /// Largest deviation of the total angular momentum about the world origin, kg·m²/s.
    angular: f64,
    /// Gross linear impulse the muscles applied, Σ_steps h Σ_bodies |f_b|, N·s.
    gross_linear: f64,
    /// Gross angular impulse about the body's centre of mass, N·m·s.
    gross_angular: f64,
}

/// Muscles only (no gravity, contact, limits or damping) on the floating
/// body, from rest at the zero pose with constant activations in [0, a_max].
fn momentum_drift(
    skel: &Model,
    muscles: &MuscleModel,
    h: f64,
    seconds: f64,
    a_max: f64,
    seed: u64,
) -> Drift {
    let mut free = skel.clone();
    free.gravity = glam::DVec3::ZERO;
    free.dofs.damping.iter_mut().for_each(|d| *d = 0.0);
    let cfg = StepConfig {
        h,
        ground: None,
        limits: None,
        ..Default::default()
    };
    let mut rng = SplitMix64::new(seed);
    let a = activations(&mut rng, muscles.len(), 0.0, a_max);
    let mut q = free.neutral();
    let mut v = vec![0.0; free.nv];
    let mut md = MuscleData::new(muscles);
    let mut sd = skeleton::Data::new(&free);
    let zero = vec![0.0; free.nv];
    skeleton::forward_kinematics(&free, &mut sd, &q, &v);
    let h0 = skeleton::momentum(&free, &sd);
    let mut d = Drift {
        linear: 0.0,
        angular: 0.0,
        gross_linear: 0.0,
        gross_angular: 0.0,
    };
    for _ in 0..(seconds / h).round() as usize {
        let fext = muscle_sim::update(muscles, &mut md, &mut sd, &q, &v, &a)
            .unwrap()
            .to_vec();
        let com = skeleton::center_of_mass(&free, &sd);
        for (x, f) in sd.pose.iter().zip(&fext) {
            let w = x.force_to_parent(f);
            d.gross_linear += h * w.f.length();
            d.gross_angular += h * (w.n - com.cross(w.f)).length();
        }
        skeleton::step(&free, &mut sd, &mut q, &mut v, &zero, Some(&fext), &cfg).unwrap();
        skeleton::forward_kinematics(&free, &mut sd, &q, &v);
        let hm = skeleton::momentum(&free, &sd);
        d.linear = d.linear.max((hm.f - h0.f).length());
        d.angular = d.angular.max((hm.n - h0.n).length());
    }
    d
}

/// The muscle forces are internal, so the momentum is constant up to the
/// integrator: semi-implicit Euler conserves momentum only to O(h) per unit
/// time (the momentum map depends on q, which moves after v is updated), while
/// the exact rate is zero (`momentum_rate_is_zero`). Tolerance: the drift over
/// 1 s must fall like h (below 0.65× per halving of h, three step sizes; an
/// unbalanced force would leave a floor), and at 480 Hz be below 2e-3 (linear)
/// and 1e-2 (angular) of the gross impulse the muscles exchanged between the
/// bodies.
#[test]
fn muscles_alone_conserve_momentum() {
    // Without joint limits, damping or ground, the light distal segments (the
    // 0.1 kg toes) are whipped beyond the skeleton's 500 rad/s speed check
    // within the second unless the motion stays gentle: the toe units are left
    // out and the activations kept at most 0.02.
    let specs: Vec<_> = humanoid_specs()
        .into_iter()
        .filter(|s| !s.name.contains("Toe"))
        .collect();
    let skel = skeleton::builtin::humanoid();
    for mode in [ViaPointForces::PrimaryBody, ViaPointForces::Blended] {
        let muscles = muscle_sim::MuscleModel::new(
            &skel,
            &specs,
            MuscleOptions {
                via_point_forces: mode,
                ..Default::default()
            },
            "<test muscles>",
        )
        .unwrap();
        let d: Vec<Drift> = [480.0, 960.0, 1920.0]
            .iter()
            .map(|hz| momentum_drift(&skel, &muscles, 1.0 / hz, 1.0, 0.02, 9))
            .collect();
        eprintln!("{mode:?}: {d:#?}");
        assert!(
            d[0].gross_linear > 100.0,
            "the muscles must actually act ({:?})",
            d[0]
        );
        assert!(
            d[0].linear < 2e-3 * d[0].gross_linear && d[0].angular < 1e-2 * d[0].gross_angular,
            "{:?}",
            d[0]
        );
        for k in 1..3 {
            assert!(
                d[k].linear < 0.65 * d[k - 1].linear && d[k].angular < 0.65 * d[k - 1].angular,
                "drift must be first order in h: {d:?}"
            );
        }
    }
}

#[test]
fn mirrored_muscles_give_mirrored_torques() {
    let (skel, muscles) = humanoid(MuscleOptions {
        law: muscle_sim::ForceLaw::Physiological(Default::default()),
        ..Default::default()
    });
    skel.mirror_available().unwrap();
    let twin: Vec<usize> = (0..muscles.len())
        .map(|m| muscles.units()[m].twin.expect("every test unit has a twin"))
        .collect();
    let mut rng = SplitMix64::new(21);
    let mut md = MuscleData::new(&muscles);
    for _ in 0..5 {
        let q = skeleton::random_configuration(&skel, &mut rng, 0.6);
        let v = skeleton::random_vector(&mut rng, skel.nv, 1.0);
        let a = activations(&mut rng, muscles.len(), 0.0, 1.0);
        coordinate(&muscles, &mut md, &q, &v, &a);
        let mut tau = vec![0.0; skel.nv];
        Coordination::of(&muscles, &md)
            .unwrap()
            .torque(&a, &mut tau)
            .unwrap();
        let sj = Coordination::of(&muscles, &md).unwrap().s_joint().to_vec();
        let forces = md.forces().to_vec();
        // Mirrored state and swapped activations.
        let qm = skel.mirror(&q, JointVector::Configuration).unwrap();
        let vm = skel.mirror(&v, JointVector::Tangent).unwrap();
        let am: Vec<f64> = (0..muscles.len()).map(|m| a[twin[m]]).collect();
        coordinate(&muscles, &mut md, &qm, &vm, &am);
        let mut tau_m = vec![0.0; skel.nv];
        Coordination::of(&muscles, &md)
            .unwrap()
            .torque(&am, &mut tau_m)
            .unwrap();
        let expected = skel.mirror(&tau, JointVector::Tangent).unwrap();
        let scale = tau.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        for k in 0..skel.nv {
            assert!(
                (tau_m[k] - expected[k]).abs() < 1e-9 * scale,
                "DoF {}: {} vs mirrored {}",
                skel.dof_name(k),
                tau_m[k],
                expected[k]
            );
        }
        for m in 0..muscles.len() {
            assert!(
                (md.forces()[m] - forces[twin[m]]).abs() < 1e-9 * forces[twin[m]].abs().max(1.0)
            );
        }
        // s_joint mirrors too: F^p like a torque; F^c_min/max swap where the DoF's sign flips.
        let sj_m = Coordination::of(&muscles, &md).unwrap().s_joint().to_vec();
        let root = muscles.root_dofs();
        let col = |s: &[[f64; 3]], i: usize| -> Vec<f64> {
            let mut full = vec![0.0; skel.nv];
            for k in 0..s.len() {
                full[root + k] = s[k][i];
            }
            full
        };
        let (min0, max0, p0) = (col(&sj, 0), col(&sj, 1), col(&sj, 2));
        let (pm, mmin, mmax) = (
            skel.mirror(&p0, JointVector::Tangent).unwrap(),
            skel.mirror(&min0, JointVector::Tangent).unwrap(),
            skel.mirror(&max0, JointVector::Tangent).unwrap(),
        );
        for k in 0..sj_m.len() {
            let d = root + k;
            assert!((sj_m[k][2] - pm[d]).abs() < 1e-9 * scale);
            // A mirrored DoF either keeps its sign (min ↔ min) or flips it (min ↔ −max).
            let same = (sj_m[k][0] - mmin[d]).abs() < 1e-9 * scale
                && (sj_m[k][1] - mmax[d]).abs() < 1e-9 * scale;
            let flipped = (sj_m[k][0] - mmax[d]).abs() < 1e-9 * scale
                && (sj_m[k][1] - mmin[d]).abs() < 1e-9 * scale;
            assert!(
                same || flipped,
                "s_joint of DoF {} not mirrored",
                skel.dof_name(d)
            );
        }
    }
}

/// The rate of change of the total momentum under the muscle forces alone,
/// from the skeleton's forward dynamics at random states: zero, without
/// integration error.
#[test]
fn momentum_rate_is_zero() {
    let (skel, muscles) = humanoid(MuscleOptions::default());
    let mut free = skel.clone();
    free.gravity = glam::DVec3::ZERO;
    let mut rng = SplitMix64::new(12);
    let mut md = MuscleData::new(&muscles);
    let mut sd = skeleton::Data::new(&free);
    for _ in 0..5 {
        let q = skeleton::random_configuration(&free, &mut rng, 0.6);
        let v = skeleton::random_vector(&mut rng, free.nv, 2.0);
        let a = activations(&mut rng, muscles.len(), 0.0, 1.0);
        let fext = muscle_sim::update(&muscles, &mut md, &mut sd, &q, &v, &a)
            .unwrap()
            .to_vec();
        let zero = vec![0.0; free.nv];
        let qdd = skeleton::aba(&free, &mut sd, &q, &v, &zero, Some(&fext)).to_vec();
        skeleton::forward_kinematics_acceleration(&free, &mut sd, &q, &v, &qdd);
        // dh/dt = Σ_b X_bᵀ (I_b a_b + v_b ×* I_b v_b), world frame about the origin.
        let mut rate = Force::ZERO;
        let mut scale = 0.0f64;
        for (i, b) in free.bodies.iter().enumerate() {
            let iv = b.inertia.mul_motion(&sd.vel[i]);
            let r = b.inertia.mul_motion(&sd.acc[i]) + sd.vel[i].cross_force(&iv);
            rate += sd.pose[i].force_to_parent(&r);
            scale = scale.max(sd.pose[i].force_to_parent(&fext[i]).f.length());
        }
        eprintln!("momentum rate {:?} (largest body force {scale:.1} N)", rate);
        assert!(
            rate.f.length() < 1e-9 * scale && rate.n.length() < 1e-9 * scale,
            "{rate:?}"
        );
    }
}

/// New activations at the same state give exactly what a full update with them gives.
#[test]
fn set_activations_equals_a_full_update() {
    let (skel, muscles) = humanoid(MuscleOptions::default());
    let mut rng = SplitMix64::new(31);
    let (mut md1, mut md2) = (MuscleData::new(&muscles), MuscleData::new(&muscles));
    let mut sd = skeleton::Data::new(&skel);
    assert!(
        muscle_sim::set_activations(&muscles, &mut md1, &vec![0.5; muscles.len()]).is_err(),
        "needs an update first"
    );
    for _ in 0..5 {
        let q = skeleton::random_configuration(&skel, &mut rng, 0.6);
        let v = skeleton::random_vector(&mut rng, skel.nv, 1.0);
        let (a0, a1) = (
            activations(&mut rng, muscles.len(), 0.0, 1.0),
            activations(&mut rng, muscles.len(), 0.0, 1.0),
        );
        muscle_sim::update(&muscles, &mut md1, &mut sd, &q, &v, &a0).unwrap();
        muscle_sim::coordination_data(&muscles, &mut md1).unwrap();
        let f1 = muscle_sim::set_activations(&muscles, &mut md1, &a1)
            .unwrap()
            .to_vec();
        let f2 = muscle_sim::update(&muscles, &mut md2, &mut sd, &q, &v, &a1)
            .unwrap()
            .to_vec();
        assert_eq!(f1, f2);
        assert_eq!(md1.forces(), md2.forces());
        assert!(
            Coordination::of(&muscles, &md1).is_ok(),
            "coordination data stay valid"
        );
    }
}

/// The geometry alone, then the activations, gives exactly what a full update
/// gives; until the activations are set, the energy rates are refused.
#[test]
fn geometry_then_activations_equals_a_full_update() {
    let (skel, muscles) = humanoid(MuscleOptions::default());
    let mut rng = SplitMix64::new(37);
    let (mut md1, mut md2) = (MuscleData::new(&muscles), MuscleData::new(&muscles));
    let mut sd = skeleton::Data::new(&skel);
    let energy = muscle_sim::Bhargava2004::default();
    let mut rates = vec![Default::default(); muscles.len()];
    for _ in 0..5 {
        let q = skeleton::random_configuration(&skel, &mut rng, 0.6);
        let v = skeleton::random_vector(&mut rng, skel.nv, 1.0);
        let a = activations(&mut rng, muscles.len(), 0.0, 1.0);
        skeleton::forward_kinematics(&skel, &mut sd, &q, &v);
        muscle_sim::update_geometry(&muscles, &mut md1, &sd).unwrap();
        let jc1 = muscle_sim::coordination_data(&muscles, &mut md1)
            .unwrap()
            .packed()
            .to_vec();
        assert!(
            energy.rates(&muscles, &md1, None, &mut rates).is_err(),
            "no forces before set_activations"
        );
        let f1 = muscle_sim::set_activations(&muscles, &mut md1, &a)
            .unwrap()
            .to_vec();
        let f2 = muscle_sim::update(&muscles, &mut md2, &mut sd, &q, &v, &a)
            .unwrap()
            .to_vec();
        let jc2 = muscle_sim::coordination_data(&muscles, &mut md2)
            .unwrap()
            .packed()
            .to_vec();
        assert_eq!(f1, f2);
        assert_eq!(md1.forces(), md2.forces());
        assert_eq!(jc1, jc2);
        let e1 = energy.rates(&muscles, &md1, None, &mut rates).unwrap();
        assert_eq!(e1, energy.rates(&muscles, &md2, None, &mut rates).unwrap());
    }
}
