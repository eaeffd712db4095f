//! Bhargava et al. (2004) metabolic rate and the effort Σa².

use glam::DVec3;
use muscle_sim::{
    Bhargava2004, EnergyRate, ForceLaw, MuscleData, MuscleModel, MuscleOptions, MuscleSpec,
    WaypointSpec,
};

/// One hip unit whose fibre is at its optimal length at the zero pose (lm = 1 − lt).
fn single_unit(law: ForceLaw) -> MuscleModel {
    let skel = skeleton::builtin::humanoid();
    let wp = |body: &str, p: [f64; 3]| WaypointSpec {
        body: body.into(),
        position: DVec3::from_array(p),
        line: None,
    };
    let spec = MuscleSpec {
        name: "R_Iliacus".into(),
        f_max: 1000.0,
        lm: 0.8,
        lt: 0.2,
        pennation: 0.0,
        type1_fraction: 0.5,
        waypoints: vec![
            wp("Pelvis", [-0.07, 0.99, 0.06]),
            wp("FemurR", [-0.08, 0.80, 0.03]),
        ],
        wrap: None,
        line: None,
    };
    MuscleModel::new(
        &skel,
        &[spec],
        MuscleOptions {
            law,
            ..Default::default()
        },
        "<energy test>",
    )
    .unwrap()
}

fn rates(muscles: &MuscleModel, v: &[f64], a: f64, u: Option<f64>) -> (EnergyRate, MuscleData) {
    let skel = muscles.skeleton();
    let mut md = MuscleData::new(muscles);
    let mut sd = skeleton::Data::new(skel);
    muscle_sim::update(muscles, &mut md, &mut sd, &skel.neutral(), v, &[a]).unwrap();
    let mut out = [EnergyRate::default()];
    let ex = u.map(|x| [x]);
    let total = Bhargava2004::default()
        .rates(muscles, &md, ex.as_ref().map(|x| x.as_slice()), &mut out)
        .unwrap();
    assert!((total - out[0].total()).abs() < 1e-12);
    (out[0], md)
}

#[test]
fn bhargava_rates_at_published_operating_points() {
    let muscles = single_unit(ForceLaw::default());
    let unit = &muscles.units()[0];
    // m = ρ f_max l_opt / σ.
    let mass = 1059.7 * 1000.0 * (0.8 * unit.rest_length) / 0.25e6;
    assert!((Bhargava2004::default().muscle_mass(unit.reference_params()) - mass).abs() < 1e-15);
    let nv = muscles.skeleton().nv;
    // Isometric, fully excited, at optimal length, half slow-twitch:
    // (0.5·40 + 0.5·133) + 1·(0.5·74 + 0.5·111) = 179 W/kg, no shortening heat or work.
    let (e, md) = rates(&muscles, &vec![0.0; nv], 1.0, None);
    assert!((md.fiber_states()[0].norm_length - 1.0).abs() < 1e-12);
    assert!((e.total() - 179.0 * mass).abs() < 1e-9 * mass, "{e:?}");
    assert_eq!((e.shortening, e.work), (0.0, 0.0));
    // Relaxed: nothing.
    let (e, _) = rates(&muscles, &vec![0.0; nv], 0.0, None);
    assert_eq!(e.total(), 0.0);
    // Shortening: flex the hip (the unit's femur end moves up toward its origin).
    let k = muscles.skeleton().bodies[muscles.skeleton().body_index("FemurR").unwrap()].idx_v;
    let mut v = vec![0.0; nv];
    v[k] = -2.0;
    let (e, md) = rates(&muscles, &v, 0.6, Some(0.8));
    let s = md.fiber_states()[0];
    assert!(
        s.fiber_velocity < 0.0,
        "the unit must shorten, v = {}",
        s.fiber_velocity
    );
    let f_iso = 0.6 * s.f_l * 1000.0;
    let f = f_iso * s.f_v + s.f_p * 1000.0;
    assert!(
        (e.shortening - (-(0.16 * f_iso + 0.18 * f) * s.fiber_velocity)).abs() < 1e-9
            && e.shortening > 0.0
    );
    assert!((e.work - (-f_iso * s.f_v * s.fiber_velocity)).abs() < 1e-9 && e.work > 0.0);
    let slow = 0.5 * (0.8 * std::f64::consts::FRAC_PI_2).sin();
    let fast = 0.5 * (1.0 - (0.8 * std::f64::consts::FRAC_PI_2).cos());
    assert!((e.activation - mass * (40.0 * slow + 133.0 * fast)).abs() < 1e-9);
    // Lengthening: negative work, eccentric heat coefficient 0.157.
    v[k] = 2.0;
    let (e, md) = rates(&muscles, &v, 0.6, None);
    let s = md.fiber_states()[0];
    assert!(s.fiber_velocity > 0.0 && e.work < 0.0);
    let f = 0.6 * s.f_l * s.f_v * 1000.0 + s.f_p * 1000.0;
    assert!((e.shortening + 0.157 * f * s.fiber_velocity).abs() < 1e-9);
}

#[test]
fn energy_uses_the_physiological_fibre_state() {
    let muscles = single_unit(ForceLaw::Physiological(Default::default()));
    let nv = muscles.skeleton().nv;
    let k = muscles.skeleton().bodies[muscles.skeleton().body_index("FemurR").unwrap()].idx_v;
    let mut v = vec![0.0; nv];
    v[k] = -2.0;
    let (e, md) = rates(&muscles, &v, 1.0, None);
    let s = md.fiber_states()[0];
    // Concentric: force–velocity below 1, positive work.
    assert!(s.f_v < 1.0 && s.f_v > 0.0 && e.work > 0.0);
}

#[test]
fn effort_is_the_sum_of_squares() {
    assert_eq!(muscle_sim::effort(&[0.5, 0.25, 1.0]), 0.25 + 0.0625 + 1.0);
    assert_eq!(muscle_sim::effort(&[]), 0.0);
}
