//! Shared helpers of the skeleton integration tests.
#![allow(dead_code)]

use glam::{DMat3, DVec3};
use skeleton::model::{JointSpec, PoseSpec, Solid, SolidSpec};
use skeleton::spatial::exp_so3;
use skeleton::{BodySpec, Model, SplitMix64};
use std::path::PathBuf;

/// Reason of every test that needs the original's model files, which only the
/// shared reference folder beside the checkout has; `scripts/test.sh` runs
/// these ignored tests when the folder is present.
pub const NEEDS_SHARED: &str = "needs ../shared/anchors/gaitnet";

/// The GaitNet skeleton in the shared reference folder (panics naming the path when absent).
pub fn gaitnet_skeleton_path() -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/anchors/gaitnet/skeleton_v11.xml");
    assert!(
        p.exists(),
        "{} is absent: this test {NEEDS_SHARED}",
        p.display()
    );
    p
}

pub fn gaitnet_model() -> Model {
    skeleton::mass_xml::load_mass_skeleton(&gaitnet_skeleton_path(), &Default::default())
        .expect("GaitNet skeleton loads")
}

fn pose(rot: DMat3, pos: DVec3) -> PoseSpec {
    PoseSpec::from_transform(&skeleton::Transform::new(rot, pos))
}

fn random_rotation(rng: &mut SplitMix64) -> DMat3 {
    exp_so3(DVec3::new(
        rng.uniform(-2.0, 2.0),
        rng.uniform(-2.0, 2.0),
        rng.uniform(-2.0, 2.0),
    ))
}

/// A random tree of `n` bodies: free root, then ball, revolute and fixed
/// joints with random parents, placements and mass properties.
pub fn random_tree(rng: &mut SplitMix64, n: usize) -> Model {
    let mut specs = Vec::new();
    for i in 0..n {
        let kind = if i == 0 {
            "free"
        } else {
            match rng.next_u64() % 5 {
                0 | 1 => "ball",
                2 | 3 => "revolute",
                _ => "fixed",
            }
        };
        let parent = if i == 0 {
            None
        } else {
            Some(format!("b{}", rng.next_u64() as usize % i))
        };
        let size = [
            rng.uniform(0.05, 0.4),
            rng.uniform(0.05, 0.4),
            rng.uniform(0.05, 0.4),
        ];
        let axis = DVec3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        )
        .normalize();
        specs.push(BodySpec {
            name: format!("b{i}"),
            parent,
            joint: JointSpec {
                kind: kind.into(),
                axis: (kind == "revolute").then_some(axis.to_array()),
                placement: pose(
                    random_rotation(rng),
                    DVec3::new(
                        rng.uniform(-0.3, 0.3),
                        rng.uniform(-0.3, 0.3),
                        rng.uniform(-0.3, 0.3),
                    ),
                ),
                lower: vec![],
                upper: vec![],
                kp: vec![],
                kv: vec![],
                damping: 0.0,
            },
            mass: rng.uniform(0.2, 10.0),
            com: [
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
            ],
            inertia: None,
            solid: Some(SolidSpec {
                shape: Solid::Box { size },
                pose: pose(random_rotation(rng), DVec3::ZERO),
            }),
            contact_boxes: vec![],
            mesh: None,
        });
    }
    // The solid's pose sets the inertia orientation; move the COM off the solid centre too.
    Model::from_specs(&specs, DVec3::new(0.0, -9.81, 0.0), "<random tree>")
        .expect("random tree is valid")
}

/// Relative error ‖a − b‖∞ / max(1, ‖b‖∞).
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// A copy of `model` without damping, gains or limits.
pub fn without_passive(model: &Model) -> Model {
    let mut m = model.clone();
    m.dofs.damping.iter_mut().for_each(|d| *d = 0.0);
    m
}
