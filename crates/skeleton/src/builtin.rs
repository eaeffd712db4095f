//! A built-in 23-body humanoid with the joint structure of the GaitNet family
//! (free root; ball hips, ankles, spine, torso, neck, head, shoulders, arms,
//! hands; revolute knees, elbows and two toe segments per foot: nq = 71,
//! nv = 56), standing with arms at the sides, for a 168.7 cm, 72.9 kg subject.
//!
//! Sources: segment mass fractions from de Leva (1996), "Adjustments to
//! Zatsiorsky–Seluyanov's segment inertia parameters", J. Biomech. 29(9),
//! Table 4 (male); joint-centre heights as fractions of stature from Winter
//! (2009), "Biomechanics and Motor Control of Human Movement", Fig. 4.1.
//! Segments are uniform boxes; a finer anatomical model is a separate asset.

use crate::model::{
    BodySpec, BoxSpec, JointSpec, Model, PoseSpec, STANDARD_GRAVITY, Solid, SolidSpec,
};
use glam::DVec3;

/// Stature of the built-in subject, m.
pub const HEIGHT: f64 = 1.687;
/// Mass of the built-in subject, kg.
pub const MASS: f64 = 72.9;

struct Seg {
    name: String,
    parent: Option<String>,
    kind: &'static str,
    axis: Option<[f64; 3]>,
    /// Joint centre in world coordinates at the zero pose, as fractions of stature.
    joint: [f64; 3],
    /// Box centre (world, fractions of stature) and full size (fractions of stature).
    centre: [f64; 3],
    size: [f64; 3],
    /// Mass fraction of body mass.
    mass: f64,
    lower: [f64; 3],
    upper: [f64; 3],
    kp: f64,
    contact: bool,
}

fn pose(p: DVec3) -> PoseSpec {
    PoseSpec {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: p.to_array(),
    }
}

fn right_side() -> Vec<Seg> {
    const I: [f64; 3] = [f64::INFINITY; 3];
    const NI: [f64; 3] = [f64::NEG_INFINITY; 3];
    let seg = |name: &str,
               parent: &str,
               kind,
               axis,
               joint,
               centre,
               size,
               mass,
               lower,
               upper,
               kp,
               contact| Seg {
        name: name.to_string(),
        parent: Some(parent.to_string()),
        kind,
        axis,
        joint,
        centre,
        size,
        mass,
        lower,
        upper,
        kp,
        contact,
    };
    vec![
        Seg {
            name: "Pelvis".to_string(),
            parent: None,
            kind: "free",
            axis: None,
            joint: [0.0, 0.560, 0.0],
            centre: [0.0, 0.560, -0.005],
            size: [0.180, 0.080, 0.100],
            mass: 0.1117,
            lower: NI,
            upper: I,
            kp: 0.0,
            contact: false,
        },
        seg(
            "FemurR",
            "Pelvis",
            "ball",
            None,
            [-0.052, 0.530, 0.0],
            [-0.052, 0.408, 0.0],
            [0.085, 0.245, 0.090],
            0.1416,
            [-2.0, -0.8, -0.8],
            [0.6, 0.8, 0.5],
            300.0,
            false,
        ),
        seg(
            "TibiaR",
            "FemurR",
            "revolute",
            Some([1.0, 0.0, 0.0]),
            [-0.052, 0.285, 0.0],
            [-0.052, 0.162, -0.005],
            [0.060, 0.245, 0.065],
            0.0433,
            [-0.1; 3],
            [2.4; 3],
            300.0,
            false,
        ),
        seg(
            "TalusR",
            "TibiaR",
            "ball",
            None,
            [-0.052, 0.039, 0.0],
            [-0.052, 0.0178, 0.012],
            [0.055, 0.0356, 0.118],
            0.0110,
            [-0.5, -0.5, -0.5],
            [0.9, 0.5, 0.5],
            300.0,
            true,
        ),
        seg(
            "FootPinkyR",
            "TalusR",
            "revolute",
            Some([1.0, 0.0, 0.0]),
            [-0.062, 0.010, 0.071],
            [-0.066, 0.0075, 0.088],
            [0.027, 0.015, 0.034],
            0.00135,
            [-0.6; 3],
            [0.6; 3],
            60.0,
            true,
        ),
        seg(
            "FootThumbR",
            "TalusR",
            "revolute",
            Some([1.0, 0.0, 0.0]),
            [-0.040, 0.010, 0.071],
            [-0.038, 0.0075, 0.090],
            [0.027, 0.015, 0.038],
            0.00135,
            [-0.6; 3],
            [0.6; 3],
            60.0,
            true,
        ),
        seg(
            "Spine",
            "Pelvis",
            "ball",
            None,
            [0.0, 0.600, -0.010],
            [0.0, 0.648, -0.010],
            [0.170, 0.095, 0.110],
            0.1633,
            [-0.4, -0.4, -0.3],
            [0.4, 0.4, 0.3],
            300.0,
            false,
        ),
        seg(
            "Torso",
            "Spine",
            "ball",
            None,
            [0.0, 0.696, -0.010],
            [0.0, 0.760, -0.010],
            [0.200, 0.128, 0.130],
            0.1596 - 2.0 * 0.0137,
            [-0.4, -0.4, -0.3],
            [0.4, 0.4, 0.3],
            300.0,
            false,
        ),
        seg(
            "Neck",
            "Torso",
            "ball",
            None,
            [0.0, 0.830, -0.010],
            [0.0, 0.850, -0.005],
            [0.060, 0.040, 0.060],
            0.0137,
            [-0.6, -0.6, -0.4],
            [0.6, 0.6, 0.4],
            100.0,
            false,
        ),
        seg(
            "Head",
            "Neck",
            "ball",
            None,
            [0.0, 0.870, 0.0],
            [0.0, 0.935, 0.010],
            [0.090, 0.130, 0.115],
            0.0694 - 0.0137,
            [-0.6, -0.6, -0.4],
            [0.6, 0.6, 0.4],
            100.0,
            false,
        ),
        seg(
            "ShoulderR",
            "Torso",
            "ball",
            None,
            [-0.015, 0.818, 0.0],
            [-0.060, 0.818, 0.0],
            [0.090, 0.025, 0.025],
            0.0137,
            [-0.2, -0.2, -0.2],
            [0.2, 0.2, 0.2],
            100.0,
            false,
        ),
        seg(
            "ArmR",
            "ShoulderR",
            "ball",
            None,
            [-0.107, 0.818, 0.0],
            [-0.107, 0.724, 0.0],
            [0.050, 0.188, 0.050],
            0.0271,
            [-2.0, -1.5, -2.5],
            [1.5, 1.5, 0.3],
            100.0,
            false,
        ),
        seg(
            "ForeArmR",
            "ArmR",
            "revolute",
            Some([-1.0, 0.0, 0.0]),
            [-0.107, 0.630, 0.0],
            [-0.107, 0.5575, 0.0],
            [0.040, 0.145, 0.040],
            0.0162,
            [0.0; 3],
            [2.4; 3],
            60.0,
            false,
        ),
        seg(
            "HandR",
            "ForeArmR",
            "ball",
            None,
            [-0.107, 0.485, 0.0],
            [-0.107, 0.4465, 0.0],
            [0.020, 0.077, 0.050],
            0.0061,
            [-0.8, -0.4, -0.4],
            [0.8, 0.4, 0.4],
            30.0,
            false,
        ),
    ]
}

fn mirrored(s: &Seg) -> Option<Seg> {
    let to_left = |n: &str| n.strip_suffix('R').map(|base| format!("{base}L"));
    let name = to_left(&s.name)?;
    let parent = s
        .parent
        .as_deref()
        .map(|p| to_left(p).unwrap_or_else(|| p.to_string()));
    let m = |v: [f64; 3]| [-v[0], v[1], v[2]];
    // Rotation-vector limits mirror as pseudo-vectors: x kept, y and z negated (bounds swap).
    let (lower, upper) = if s.kind == "ball" {
        (
            [s.lower[0], -s.upper[1], -s.upper[2]],
            [s.upper[0], -s.lower[1], -s.lower[2]],
        )
    } else {
        (s.lower, s.upper)
    };
    Some(Seg {
        name,
        parent,
        kind: s.kind,
        axis: s.axis,
        joint: m(s.joint),
        centre: m(s.centre),
        size: s.size,
        mass: s.mass,
        lower,
        upper,
        kp: s.kp,
        contact: s.contact,
    })
}

/// Body descriptions of the built-in humanoid (right side first, then left, in GaitNet order).
pub fn humanoid_specs() -> Vec<BodySpec> {
    let right = right_side();
    let legs: Vec<Seg> = right[1..6].iter().filter_map(mirrored).collect();
    let arms: Vec<Seg> = right[10..].iter().filter_map(mirrored).collect();
    let mut order: Vec<&Seg> = Vec::new();
    order.push(&right[0]);
    order.extend(&right[1..6]);
    order.extend(&legs);
    order.extend(&right[6..10]);
    for k in 0..4 {
        order.push(&right[10 + k]);
    }
    order.extend(&arms);
    let joint_of = |name: &str| {
        order
            .iter()
            .find(|s| s.name == name)
            .map(|s| DVec3::from_array(s.joint) * HEIGHT)
            .expect("parent listed")
    };
    order
        .iter()
        .map(|s| {
            let j = DVec3::from_array(s.joint) * HEIGHT;
            let placement = match &s.parent {
                Some(p) => j - joint_of(p),
                None => j,
            };
            let centre = DVec3::from_array(s.centre) * HEIGHT - j;
            let size = (DVec3::from_array(s.size) * HEIGHT).to_array();
            let n = match s.kind {
                "ball" => 3,
                "revolute" => 1,
                _ => 0,
            };
            BodySpec {
                name: s.name.clone(),
                parent: s.parent.clone(),
                joint: JointSpec {
                    kind: s.kind.to_string(),
                    axis: s.axis,
                    placement: pose(placement),
                    lower: if n > 0 { s.lower[..n].to_vec() } else { vec![] },
                    upper: if n > 0 { s.upper[..n].to_vec() } else { vec![] },
                    kp: vec![s.kp],
                    kv: vec![],
                    damping: if s.kind == "ball" { 0.05 } else { 0.4 },
                },
                mass: s.mass * MASS,
                com: centre.to_array(),
                inertia: None,
                solid: Some(SolidSpec {
                    shape: Solid::Box { size },
                    pose: pose(centre),
                }),
                contact_boxes: if s.contact {
                    vec![BoxSpec {
                        size,
                        pose: pose(centre),
                    }]
                } else {
                    vec![]
                },
                mesh: None,
            }
        })
        .collect()
}

/// The built-in humanoid model.
pub fn humanoid() -> Model {
    Model::from_specs(
        &humanoid_specs(),
        DVec3::new(0.0, -STANDARD_GRAVITY, 0.0),
        "<built-in humanoid>",
    )
    .expect("the built-in humanoid is valid")
}
