//! Weakness and contracture.

use super::common::*;
use muscle_sim::{
    Condition, Coordination, ForceLaw, MuscleData, MuscleError, MuscleModel, MuscleOptions,
};
use skeleton::{Model, model::quat_exp};

/// The v-index of the right ankle's rotation about x (plantarflexion positive:
/// a positive rotation about +x turns the toes (+z) down (−y)).
fn ankle_dof(skel: &Model) -> usize {
    skel.bodies[skel.body_index("TalusR").unwrap()].idx_v
}

/// s_joint of the ankle DoF and the J^c entries of every unit on it at q,
/// with the conditions of `conditions`.
fn ankle_capacity(
    muscles: &MuscleModel,
    conditions: &MuscleData,
    q: &[f64],
) -> ([f64; 3], Vec<f64>) {
    let skel = muscles.skeleton();
    let k = ankle_dof(skel);
    let mut md = conditions.clone();
    coordinate(
        muscles,
        &mut md,
        q,
        &vec![0.0; skel.nv],
        &vec![0.0; muscles.len()],
    );
    let c = Coordination::of(muscles, &md).unwrap();
    let entries = (0..muscles.len())
        .map(|m| {
            let (dofs, vals) = c.column(m);
            dofs.iter().position(|&d| d == k).map_or(0.0, |i| vals[i])
        })
        .collect();
    (c.s_joint()[k - muscles.root_dofs()], entries)
}

fn check_weakness(muscles: &MuscleModel, expect: &[&str]) {
    let q = muscles.skeleton().neutral();
    let mut md = MuscleData::new(muscles);
    let (healthy, entries) = ankle_capacity(muscles, &md, &q);
    let plantarflexors: Vec<usize> = (0..muscles.len()).filter(|&m| entries[m] > 0.0).collect();
    let names: Vec<&str> = plantarflexors
        .iter()
        .map(|&m| muscles.units()[m].name.as_str())
        .collect();
    for e in expect {
        assert!(
            names.iter().any(|n| n.contains(e)),
            "{e} should plantarflex the right ankle (plantarflexors: {names:?})"
        );
    }
    for &m in &plantarflexors {
        md.set_condition(
            muscles,
            m,
            Condition {
                weakness: 0.05,
                contracture: 1.0,
            },
        )
        .unwrap();
    }
    let (weak, _) = ankle_capacity(muscles, &md, &q);
    assert!(healthy[1] > 0.0);
    assert!(
        (weak[1] - 0.05 * healthy[1]).abs() < 1e-12 * healthy[1],
        "max plantarflexion torque {} → {}",
        healthy[1],
        weak[1]
    );
    // The dorsiflexion capacity (sum of the negative entries) is untouched.
    assert!((weak[0] - healthy[0]).abs() < 1e-12 * healthy[0].abs().max(1.0));
    eprintln!(
        "{}: max plantarflexion torque {:.1} → {:.2} N·m ({} plantarflexors)",
        muscles.source(),
        healthy[1],
        weak[1],
        plantarflexors.len()
    );
}

#[test]
fn weakness_lowers_the_plantarflexion_capacity() {
    let (_, muscles) = humanoid(MuscleOptions::default());
    check_weakness(&muscles, &["R_Soleus", "R_Gastrocnemius"]);
}

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn weakness_lowers_the_plantarflexion_capacity_on_gaitnet() {
    let (_, muscles) = gaitnet(MuscleOptions::default());
    check_weakness(&muscles, &["R_Soleus", "R_Gastrocnemius"]);
}

fn check_contracture(muscles: &MuscleModel) {
    let skel = muscles.skeleton().clone();
    // Ankle dorsiflexed by 0.25 rad: the plantarflexors are stretched.
    let mut q = skel.neutral();
    let iq = skel.bodies[skel.body_index("TalusR").unwrap()].idx_q;
    let r = quat_exp(glam::DVec3::new(-0.25, 0.0, 0.0));
    q[iq..iq + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
    let mut conditions = MuscleData::new(muscles);
    let (_, entries) = ankle_capacity(muscles, &conditions, &skel.neutral());
    let plantarflexors: Vec<usize> = (0..muscles.len()).filter(|&m| entries[m] > 0.0).collect();
    let passive = |conditions: &MuscleData| {
        let mut md = conditions.clone();
        coordinate(
            muscles,
            &mut md,
            &q,
            &vec![0.0; skel.nv],
            &vec![0.0; muscles.len()],
        );
        let c = Coordination::of(muscles, &md).unwrap();
        let forces: Vec<f64> = md.fiber_states().iter().map(|s| s.passive_force).collect();
        (c.passive()[ankle_dof(&skel)], forces)
    };
    let (tau0, f0) = passive(&conditions);
    for &m in &plantarflexors {
        conditions
            .set_condition(
                muscles,
                m,
                Condition {
                    weakness: 1.0,
                    contracture: 0.8,
                },
            )
            .unwrap();
        let (u, p) = (&muscles.units()[m], &conditions.params()[m]);
        assert!(
            (p.l_opt - 0.8 * u.l_opt).abs() < 1e-15 && (p.l_slack - 0.8 * u.l_slack).abs() < 1e-15
        );
    }
    let (tau1, f1) = passive(&conditions);
    for m in 0..muscles.len() {
        if plantarflexors.contains(&m) {
            assert!(
                f1[m] >= f0[m],
                "unit {}: passive force {} → {}",
                muscles.units()[m].name,
                f0[m],
                f1[m]
            );
        } else {
            assert_eq!(f1[m], f0[m]);
        }
    }
    assert!(plantarflexors.iter().any(|&m| f1[m] > f0[m]));
    assert!(
        tau1 > tau0 + 1.0,
        "passive plantarflexion torque {tau0} → {tau1} N·m"
    );
    eprintln!(
        "{}: passive plantarflexion torque at 0.25 rad dorsiflexion {tau0:.2} → {tau1:.2} N·m",
        muscles.source()
    );
}

#[test]
fn contracture_raises_the_passive_torque() {
    for law in [
        ForceLaw::default(),
        ForceLaw::Physiological(Default::default()),
    ] {
        let (_, muscles) = humanoid(MuscleOptions {
            law,
            ..Default::default()
        });
        check_contracture(&muscles);
    }
}

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn contracture_raises_the_passive_torque_on_gaitnet() {
    for law in [
        ForceLaw::default(),
        ForceLaw::Physiological(Default::default()),
    ] {
        let (_, muscles) = gaitnet(MuscleOptions {
            law,
            ..Default::default()
        });
        check_contracture(&muscles);
    }
}

#[test]
fn out_of_range_conditions_are_errors() {
    let (_, muscles) = humanoid(MuscleOptions::default());
    let mut md = MuscleData::new(&muscles);
    for (w, c, param) in [
        (0.0, 1.0, "weakness"),
        (1.2, 1.0, "weakness"),
        (f64::NAN, 1.0, "weakness"),
        (0.5, 0.45, "contracture"),
        (0.5, 1.01, "contracture"),
    ] {
        match md.set_condition(
            &muscles,
            4,
            Condition {
                weakness: w,
                contracture: c,
            },
        ) {
            Err(MuscleError::Condition {
                muscle,
                parameter,
                value,
                ..
            }) => {
                assert_eq!(muscle, "R_Soleus");
                assert_eq!(parameter, param);
                assert!(value == if param == "weakness" { w } else { c } || value.is_nan());
            }
            other => panic!("expected a condition error, got {other:?}"),
        }
    }
    assert_eq!(md.conditions()[4], Condition::default());
    let m = muscles.len();
    let mut weak = vec![0.5; m];
    weak[7] = -0.1;
    let err = md
        .set_conditions(&muscles, &weak, &vec![1.0; m])
        .unwrap_err();
    assert!(
        err.to_string().contains(&muscles.units()[7].name) && err.to_string().contains("-0.1"),
        "{err}"
    );
    // Nothing was applied.
    assert!(md.conditions().iter().all(|c| *c == Condition::default()));
    assert!(matches!(
        md.set_conditions(&muscles, &weak[1..], &vec![1.0; m]),
        Err(MuscleError::Shape { .. })
    ));
    assert!(matches!(
        md.set_condition(&muscles, 999, Condition::default()),
        Err(MuscleError::Usage(_))
    ));
}
