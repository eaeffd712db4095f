//! The implicit force–velocity damping (`muscle_sim::damping`): a per-joint
//! bound of the muscles' true damping `−∂τ/∂v`, exact for units that span one joint.

use super::common::*;
use muscle_sim::{
    ElasticTendon, ForceLaw, MuscleData, MuscleModel, MuscleOptions, PhysiologicalLaw,
};
use skeleton::{Model, SplitMix64};

/// Central-difference step of the velocity, rad/s: small against the
/// force–velocity curve's scale (v_max l_opt ≈ 1 m/s over moment arms of cm).
const VELOCITY_STEP: f64 = 1e-5;
/// Relative tolerance of a central difference at that step (rounding of
/// torques of ~100 N·m over the step, and the elastic balances' tolerance).
const DIFFERENCE_TOLERANCE: f64 = 1e-4;

/// `xᵀ D x` with `D = −∂τ/∂v` (τ = J^c a + F^p) by central differences along `x`.
fn true_damping(
    muscles: &MuscleModel,
    md: &mut MuscleData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    x: &[f64],
) -> f64 {
    let nv = v.len();
    let torque_at = |md: &mut MuscleData, sign: f64| {
        let vs: Vec<f64> = (0..nv)
            .map(|k| v[k] + sign * VELOCITY_STEP * x[k])
            .collect();
        coordinate(muscles, md, q, &vs, a);
        let mut tau = vec![0.0; nv];
        muscle_sim::Coordination::of(muscles, md)
            .unwrap()
            .torque(a, &mut tau)
            .unwrap();
        tau
    };
    let (plus, minus) = (torque_at(md, 1.0), torque_at(md, -1.0));
    -(0..nv).map(|k| x[k] * (plus[k] - minus[k])).sum::<f64>() / (2.0 * VELOCITY_STEP)
}

/// `xᵀ D̂ x` from the per-body blocks of the last update.
fn bound_damping(skel: &Model, md: &MuscleData, x: &[f64]) -> f64 {
    let mut total = 0.0;
    for (b, block) in skel.bodies.iter().zip(md.joint_damping()) {
        let k = b.idx_v;
        total += match b.joint {
            skeleton::JointKind::Revolute { .. } => block.x_axis.x * x[k] * x[k],
            skeleton::JointKind::Ball => {
                let y = glam::DVec3::new(x[k], x[k + 1], x[k + 2]);
                y.dot(*block * y)
            }
            _ => 0.0,
        };
    }
    total
}

fn physiological(tendon: Option<ElasticTendon>) -> MuscleOptions {
    MuscleOptions {
        law: ForceLaw::Physiological(PhysiologicalLaw {
            tendon,
            ..Default::default()
        }),
        ..Default::default()
    }
}

/// A random state, activations in [0.2, 1) and a random direction (no root motion).
fn random_case(
    skel: &Model,
    m: usize,
    rng: &mut SplitMix64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = skeleton::random_configuration(skel, rng, 0.5);
    let v: Vec<f64> = (0..skel.nv).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let a = activations(rng, m, 0.2, 1.0);
    let root = skel.bodies[0].joint.nv();
    let x: Vec<f64> = (0..skel.nv)
        .map(|k| {
            if k < root {
                0.0
            } else {
                rng.uniform(-1.0, 1.0)
            }
        })
        .collect();
    (q, v, a, x)
}

#[test]
fn joint_damping_bounds_the_muscles_damping() {
    for tendon in [
        None,
        Some(ElasticTendon {
            stiffness: 35.0,
            rigid_below: 0.0,
        }),
    ] {
        let (skel, muscles) = humanoid(physiological(tendon));
        let mut md = MuscleData::new(&muscles);
        let mut rng = SplitMix64::new(7);
        let mut largest = 0.0f64;
        for _ in 0..20 {
            let (q, v, a, x) = random_case(&skel, muscles.len(), &mut rng);
            let truth = true_damping(&muscles, &mut md, &q, &v, &a, &x);
            coordinate(&muscles, &mut md, &q, &v, &a);
            let bound = bound_damping(&skel, &md, &x);
            let slack = DIFFERENCE_TOLERANCE * bound.abs().max(1.0);
            assert!(
                truth >= -slack,
                "{tendon:?}: the muscles' damping is not positive: {truth}"
            );
            assert!(
                bound >= truth - slack,
                "{tendon:?}: bound {bound} below the damping {truth}"
            );
            largest = largest.max(truth);
        }
        assert!(
            largest > 1e-3,
            "{tendon:?}: the cases exercise no damping ({largest} N·m·s)"
        );
    }
}

#[test]
fn joint_damping_is_exact_for_a_unit_spanning_one_joint() {
    let (skel, muscles) = humanoid(physiological(None));
    let mut md = MuscleData::new(&muscles);
    let mut rng = SplitMix64::new(11);
    let single: Vec<usize> = (0..muscles.len())
        .filter(|&m| {
            let dofs = muscles.related_dofs(m);
            dofs.iter()
                .all(|&d| skel.dof_body[d] == skel.dof_body[dofs[0]])
        })
        .collect();
    assert!(
        !single.is_empty(),
        "the test muscles have units spanning one joint"
    );
    for &m in &single {
        let (q, v, _, x) = random_case(&skel, muscles.len(), &mut rng);
        let mut a = vec![0.0; muscles.len()];
        a[m] = 0.8;
        let truth = true_damping(&muscles, &mut md, &q, &v, &a, &x);
        coordinate(&muscles, &mut md, &q, &v, &a);
        let bound = bound_damping(&skel, &md, &x);
        assert!(
            (bound - truth).abs() <= DIFFERENCE_TOLERANCE * truth.abs().max(1e-3),
            "unit {m}: bound {bound}, damping {truth}"
        );
    }
}

#[test]
fn the_gaitnet_law_has_no_joint_damping() {
    let (skel, muscles) = humanoid(MuscleOptions::default());
    let mut md = MuscleData::new(&muscles);
    let mut rng = SplitMix64::new(3);
    let (q, v, a, _) = random_case(&skel, muscles.len(), &mut rng);
    coordinate(&muscles, &mut md, &q, &v, &a);
    assert!(md.joint_damping().iter().all(|b| *b == glam::DMat3::ZERO));
}
