//! Shared fixtures: the built-in humanoid with hand-placed, left/right
//! symmetric test muscles, and the GaitNet model when the reference data is present.

use glam::DVec3;
use muscle_sim::{MuscleData, MuscleModel, MuscleOptions, MuscleSpec, WaypointSpec};
use skeleton::Model;
use std::path::PathBuf;

/// Directory of the GaitNet reference files: the shared reference folder
/// beside the checkout (not part of the repository).
pub fn gaitnet_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/anchors/gaitnet")
}

struct TestUnit {
    name: &'static str,
    f_max: f64,
    lm: f64,
    lt: f64,
    pennation: f64,
    /// (body, world position at the zero pose, right side).
    points: &'static [(&'static str, [f64; 3])],
}

/// Right-side test units on the built-in humanoid (168.7 cm): joint centres
/// hip (−0.088, 0.894, 0), knee (−0.088, 0.481, 0), ankle (−0.088, 0.066, 0).
const RIGHT_UNITS: &[TestUnit] = &[
    // Hip flexor: crosses the hip only.
    TestUnit {
        name: "R_Iliacus",
        f_max: 800.0,
        lm: 0.9,
        lt: 0.15,
        pennation: 0.1,
        points: &[
            ("Pelvis", [-0.07, 0.99, 0.06]),
            ("FemurR", [-0.08, 0.80, 0.03]),
        ],
    },
    // Crosses hip and knee; its third point lies near the knee and is blended Tibia/Femur.
    TestUnit {
        name: "R_Rectus_Femoris",
        f_max: 1100.0,
        lm: 0.8,
        lt: 0.25,
        pennation: 0.2,
        points: &[
            ("Pelvis", [-0.07, 0.96, 0.07]),
            ("FemurR", [-0.085, 0.70, 0.06]),
            ("FemurR", [-0.088, 0.50, 0.05]),
            ("TibiaR", [-0.088, 0.42, 0.045]),
        ],
    },
    TestUnit {
        name: "R_Hamstring",
        f_max: 1200.0,
        lm: 0.7,
        lt: 0.35,
        pennation: 0.15,
        points: &[
            ("Pelvis", [-0.06, 0.92, -0.07]),
            ("TibiaR", [-0.095, 0.43, -0.035]),
        ],
    },
    // Knee and ankle, a rigid via point on the shank.
    TestUnit {
        name: "R_Gastrocnemius",
        f_max: 1500.0,
        lm: 0.5,
        lt: 0.5,
        pennation: 0.3,
        points: &[
            ("FemurR", [-0.09, 0.52, -0.04]),
            ("TibiaR", [-0.09, 0.30, -0.05]),
            ("TalusR", [-0.088, 0.045, -0.06]),
        ],
    },
    // Passively loaded at the zero pose ((1 − lt)/lm > 1).
    TestUnit {
        name: "R_Soleus",
        f_max: 2500.0,
        lm: 0.6,
        lt: 0.35,
        pennation: 0.4,
        points: &[
            ("TibiaR", [-0.09, 0.33, -0.03]),
            ("TalusR", [-0.088, 0.045, -0.06]),
        ],
    },
    // Dorsiflexor with a blended via point at the ankle.
    TestUnit {
        name: "R_Tibialis_Anterior",
        f_max: 900.0,
        lm: 0.7,
        lt: 0.3,
        pennation: 0.1,
        points: &[
            ("TibiaR", [-0.075, 0.33, 0.03]),
            ("TibiaR", [-0.08, 0.10, 0.05]),
            ("TalusR", [-0.085, 0.03, 0.12]),
        ],
    },
    // Ankle and toe.
    TestUnit {
        name: "R_Toe_Extensor",
        f_max: 300.0,
        lm: 0.6,
        lt: 0.4,
        pennation: 0.05,
        points: &[
            ("TibiaR", [-0.07, 0.25, 0.035]),
            ("TalusR", [-0.07, 0.04, 0.10]),
            ("FootThumbR", [-0.068, 0.02, 0.17]),
        ],
    },
    // Two ball joints of the trunk (Spine, Torso).
    TestUnit {
        name: "R_Oblique",
        f_max: 600.0,
        lm: 1.0,
        lt: 0.1,
        pennation: 0.0,
        points: &[
            ("Pelvis", [-0.10, 1.00, 0.05]),
            ("Torso", [-0.05, 1.22, 0.08]),
        ],
    },
    // Elbow (revolute about −x).
    TestUnit {
        name: "R_Biceps",
        f_max: 500.0,
        lm: 0.8,
        lt: 0.2,
        pennation: 0.0,
        points: &[
            ("ArmR", [-0.18, 1.33, 0.03]),
            ("ForeArmR", [-0.18, 1.00, 0.03]),
        ],
    },
    // Shoulder girdle and shoulder (two ball joints).
    TestUnit {
        name: "R_Deltoid",
        f_max: 700.0,
        lm: 0.9,
        lt: 0.15,
        pennation: 0.25,
        points: &[
            ("Torso", [-0.05, 1.35, 0.05]),
            ("ArmR", [-0.19, 1.30, 0.02]),
        ],
    },
];

fn mirror_body(name: &str) -> String {
    match name.strip_suffix('R') {
        Some(base) => format!("{base}L"),
        None => name.to_string(),
    }
}

/// The test units, right then left, the left ones mirrored (x → −x).
pub fn humanoid_specs() -> Vec<MuscleSpec> {
    let mut out = Vec::new();
    for left in [false, true] {
        for u in RIGHT_UNITS {
            let waypoints = u
                .points
                .iter()
                .map(|(b, p)| WaypointSpec {
                    body: if left { mirror_body(b) } else { b.to_string() },
                    position: DVec3::new(if left { -p[0] } else { p[0] }, p[1], p[2]),
                    line: None,
                })
                .collect();
            let name = if left {
                u.name.replacen("R_", "L_", 1)
            } else {
                u.name.to_string()
            };
            out.push(MuscleSpec {
                name,
                f_max: u.f_max,
                lm: u.lm,
                lt: u.lt,
                pennation: u.pennation,
                type1_fraction: 0.5,
                waypoints,
                wrap: None,
                line: None,
            });
        }
    }
    out
}

/// The built-in humanoid with the test muscles.
pub fn humanoid(options: MuscleOptions) -> (Model, MuscleModel) {
    let skel = skeleton::builtin::humanoid();
    let muscles = MuscleModel::new(&skel, &humanoid_specs(), options, "<test muscles>")
        .expect("test muscles are valid");
    (skel, muscles)
}

/// The GaitNet skeleton and muscles (panics naming the folder when the
/// reference data is absent; the tests that call this are ignored by default).
pub fn gaitnet(options: MuscleOptions) -> (Model, MuscleModel) {
    let dir = gaitnet_dir();
    let (sk, mu) = (dir.join("skeleton_v11.xml"), dir.join("muscle_v6.xml"));
    assert!(
        sk.exists() && mu.exists(),
        "{} is absent: this test needs the shared reference folder",
        dir.display()
    );
    let skel = skeleton::mass_xml::load_mass_skeleton(&sk, &Default::default())
        .expect("GaitNet skeleton loads");
    let muscles = muscle_sim::load_mass_muscles(&mu, &skel, options).expect("GaitNet muscles load");
    (skel, muscles)
}

/// Path lengths of all units at configuration q, computed independently of
/// the update (forward kinematics and `Anchor::world`).
pub fn lengths_at(skel: &Model, muscles: &MuscleModel, q: &[f64]) -> Vec<f64> {
    let mut sd = skeleton::Data::new(skel);
    skeleton::forward_kinematics_positions(skel, &mut sd, q);
    muscles
        .units()
        .iter()
        .map(|u| {
            let a = &muscles.anchors()[u.anchors.clone()];
            a.windows(2)
                .map(|w| (w[1].world(&sd.pose) - w[0].world(&sd.pose)).length())
                .sum()
        })
        .collect()
}

/// Updates the muscles at (q, v, a) and computes the coordination data.
pub fn coordinate(muscles: &MuscleModel, md: &mut MuscleData, q: &[f64], v: &[f64], a: &[f64]) {
    let mut sd = skeleton::Data::new(muscles.skeleton());
    muscle_sim::update(muscles, md, &mut sd, q, v, a).expect("update");
    muscle_sim::coordination_data(muscles, md).expect("coordination data");
}

/// Moment arms of unit m expanded to all nv DoFs (zero outside its related DoFs).
pub fn full_moment_arms(muscles: &MuscleModel, md: &MuscleData, m: usize) -> Vec<f64> {
    let c = muscle_sim::Coordination::of(muscles, md).expect("coordination data");
    let mut out = vec![0.0; muscles.skeleton().nv];
    for (&d, &r) in muscles.related_dofs(m).iter().zip(c.moment_arms(m)) {
        out[d] = r;
    }
    out
}

/// A deterministic activation vector in [lo, hi).
pub fn activations(rng: &mut skeleton::SplitMix64, m: usize, lo: f64, hi: f64) -> Vec<f64> {
    (0..m).map(|_| rng.uniform(lo, hi)).collect()
}
