//! Motion-capture references: cycle extraction on synthetic walks written by
//! the tests (the generated cycle exported as BVH under capture-style joint
//! names, starting mid-cycle, so the strike frames are known), symmetry,
//! and the errors of clips that are not usable walks.

use motion::bvh::{Bvh, CENTIMETRE, configurations_to_bvh};
use motion::capture::{CaptureError, CaptureOptions, captured_cycle};
use motion::reference_gait::{GaitParams, ReferenceCycle, reference_cycle};
use skeleton::*;

/// Mixamo-style names for the project's body names (the rest keep theirs).
fn capture_name(body: &str) -> String {
    let side = |s: &str| if s.ends_with('L') { "Left" } else { "Right" };
    let (stem, s) = body.split_at(body.len() - 1);
    let limb = match stem {
        "Femur" => Some("UpLeg"),
        "Tibia" => Some("Leg"),
        "Talus" => Some("Foot"),
        "FootThumb" => Some("ToeBase"),
        "Shoulder" | "Arm" | "ForeArm" | "Hand" => Some(stem),
        _ => None,
    };
    let name = match (limb, s) {
        (Some(l), "L" | "R") => format!("{}{l}", side(body)),
        _ => match body {
            "Pelvis" => "Hips".into(),
            "Torso" => "Spine1".into(),
            other => other.into(),
        },
    };
    format!("mixamorig:{name}")
}

/// `cycles` cycles of `cycle` from phase `start`, as a BVH clip in centimetres
/// with capture-style joint names; `edit` changes each configuration (frame index, q).
fn clip(
    model: &Model,
    cycle: &ReferenceCycle,
    start: f64,
    cycles: f64,
    edit: &dyn Fn(usize, &mut Vec<f64>),
) -> Bvh {
    let n = cycle.frames.len() as f64;
    let count = (cycles * n).round() as usize;
    let frames: Vec<Vec<f64>> = (0..count)
        .map(|k| {
            let mut q = cycle.pose_at(model, start + k as f64 / n);
            edit(k, &mut q);
            q
        })
        .collect();
    let bvh = configurations_to_bvh(model, &frames, cycle.frame_time, CENTIMETRE).unwrap();
    let mut joints = bvh.joints().to_vec();
    joints
        .iter_mut()
        .for_each(|j| j.name = capture_name(&j.name));
    Bvh::new(
        joints,
        bvh.frame_time(),
        bvh.frames().to_vec(),
        "synthetic_walk.bvh",
    )
    .unwrap()
}

fn setup() -> (Model, ReferenceCycle) {
    let model = builtin::humanoid();
    let cycle = reference_cycle(&model, &GaitParams::default()).unwrap();
    (model, cycle)
}

/// Largest |a ⊖ b| component.
fn gap(model: &Model, a: &[f64], b: &[f64]) -> f64 {
    let mut d = vec![0.0; model.nv];
    difference(model, a, b, &mut d);
    d.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The strikes of a walk whose left strikes fall at frames 0.7 N and 1.7 N
/// are found within three frames (120 Hz; the contact band is 2 cm); the cycle has the walk's period, stride and
/// stance, and it is the walk's motion.
#[test]
fn a_cycle_is_cut_at_two_left_strikes() {
    let (model, cycle) = setup();
    let n = cycle.frames.len();
    let bvh = clip(&model, &cycle, 0.3, 2.6, &|_, _| {});
    let got = captured_cycle(&model, &bvh, &CaptureOptions::default()).unwrap();
    let want = [0.7, 1.7].map(|p| p * n as f64);
    let (a, b) = got.strikes;
    assert!(
        (a as f64 - want[0]).abs() <= 3.0 && (b as f64 - want[1]).abs() <= 3.0,
        "strikes {a}, {b}; the walk's {want:?}"
    );
    assert!(
        (got.length_scale - CENTIMETRE).abs() < 1e-12,
        "the clip is the model in cm: scale {}",
        got.length_scale
    );
    let c = &got.cycle;
    assert_eq!(c.frames.len() % 2, 0);
    // The stride within 1 %: the root path is the one that keeps the grounded feet from slipping (the generated cycle's slip ≤ 5 mm).
    assert!(
        (c.period() - cycle.period()).abs() < 1e-9 && (c.stride / cycle.stride - 1.0).abs() < 0.01,
        "period {} stride {}",
        c.period(),
        c.stride
    );
    assert!(
        (got.right_strike - 0.5).abs() < 0.03,
        "right strike at {}",
        got.right_strike
    );
    // The generated cycle slides ≤ 5 mm at a 5 mm touch band; the 2 cm band also counts corners about to touch.
    assert!(got.slide.iter().all(|s| *s < 0.02), "slide {:?}", got.slide);
    // The generated cycle's stance, from its own contact bands.
    assert!(
        got.stance.iter().all(|s| (0.55..0.68).contains(s)),
        "stance {:?}",
        got.stance
    );
    // The motion is the walk's: the joint angles one cycle in agree with the generated ones (shifted by the strike's frame).
    let offset = (a as f64 - want[0]) / n as f64;
    for k in (0..c.frames.len()).step_by(7) {
        let phase = k as f64 / c.frames.len() as f64 + offset;
        let (mut ours, mut theirs) = (c.frames[k].clone(), cycle.pose_at(&model, phase));
        ours[..7].fill(0.0);
        theirs[..7].fill(0.0);
        let e = gap(&model, &ours, &theirs);
        assert!(e < 0.05, "frame {k}: joint angles off by {e} rad");
    }
}

/// With `symmetrise`, frame k + N/2 is frame k mirrored, half a stride on.
#[test]
fn symmetrised_cycles_have_the_half_cycle_symmetry() {
    let (model, cycle) = setup();
    // An asymmetric walk: the right knee bends 0.1 rad more throughout.
    let knee = model.bodies[model.body_index("TibiaR").unwrap()].idx_q;
    let bvh = clip(&model, &cycle, 0.3, 2.6, &|_, q| q[knee] += 0.1);
    let opts = CaptureOptions {
        symmetrise: true,
        ..Default::default()
    };
    let c = captured_cycle(&model, &bvh, &opts).unwrap().cycle;
    let half = c.frames.len() / 2;
    for k in 0..half {
        let mut m = model
            .mirror(&c.frames[k], JointVector::Configuration)
            .unwrap();
        m[2] += c.stride / 2.0;
        let e = gap(&model, &m, &c.frames[k + half]);
        assert!(
            e < 1e-9,
            "frame {}: off the mirror of frame {k} by {e}",
            k + half
        );
    }
    let plain = captured_cycle(&model, &bvh, &CaptureOptions::default())
        .unwrap()
        .cycle;
    let mirrored = model
        .mirror(&plain.frames[0], JointVector::Configuration)
        .unwrap();
    assert!(
        gap(&model, &mirrored, &plain.frame(half as i64)) > 0.05,
        "without symmetrise the asymmetry stays"
    );
}

/// The clip's length unit and leg length are taken out: a clip of the same
/// walk in other units gives the same cycle.
#[test]
fn the_root_path_is_scaled_by_leg_length() {
    let (model, cycle) = setup();
    let bvh = clip(&model, &cycle, 0.3, 2.6, &|_, _| {});
    // The same clip in millimetres.
    let mut joints = bvh.joints().to_vec();
    joints.iter_mut().for_each(|j| j.offset *= 10.0);
    let root_channels = joints[0]
        .channels
        .iter()
        .filter(|c| !c.is_rotation())
        .count();
    let frames: Vec<Vec<f64>> = bvh
        .frames()
        .iter()
        .map(|f| {
            f.iter()
                .enumerate()
                .map(|(i, x)| if i < root_channels { x * 10.0 } else { *x })
                .collect()
        })
        .collect();
    let mm = Bvh::new(joints, bvh.frame_time(), frames, "walk_mm.bvh").unwrap();
    let (a, b) = (
        captured_cycle(&model, &bvh, &Default::default()).unwrap(),
        captured_cycle(&model, &mm, &Default::default()).unwrap(),
    );
    assert!((b.length_scale * 10.0 - a.length_scale).abs() < 1e-12);
    assert!((a.cycle.stride - b.cycle.stride).abs() < 1e-9);
}

/// Clips that are not usable walks are refused, naming the file and the fault.
#[test]
fn unusable_clips_are_refused_with_the_reason() {
    let (model, cycle) = setup();
    // Missing joints.
    let bvh = clip(&model, &cycle, 0.3, 2.6, &|_, _| {});
    let mut joints = bvh.joints().to_vec();
    joints
        .iter_mut()
        .filter(|j| j.name == "mixamorig:LeftFoot")
        .for_each(|j| j.name = "mixamorig:LeftPaw".into());
    let renamed = Bvh::new(joints, bvh.frame_time(), bvh.frames().to_vec(), "pawed.bvh").unwrap();
    let e = captured_cycle(&model, &renamed, &Default::default()).unwrap_err();
    assert!(matches!(e, CaptureError::MissingJoints { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("pawed.bvh") && msg.contains("TalusL") && msg.contains("LeftFoot"),
        "{msg}"
    );
    // Less than a cycle.
    let short = clip(&model, &cycle, 0.3, 0.9, &|_, _| {});
    let e = captured_cycle(&model, &short, &Default::default()).unwrap_err();
    assert!(
        matches!(e, CaptureError::NoCycle { .. }) && e.to_string().contains("synthetic_walk.bvh"),
        "{e}"
    );
    // Sliding feet: what slides after the root path is fitted to the grounded feet (the generated cycle's
    // corners: a few mm) against a 1 mm limit.
    let bvh = clip(&model, &cycle, 0.3, 2.6, &|_, _| {});
    let e = captured_cycle(
        &model,
        &bvh,
        &CaptureOptions {
            max_slide: 0.001,
            ..Default::default()
        },
    )
    .unwrap_err();
    let CaptureError::Sliding {
        slide_mm, limit_mm, ..
    } = &e
    else {
        panic!("expected a slide error, got {e}")
    };
    assert!(
        *slide_mm > *limit_mm
            && e.to_string().contains("synthetic_walk.bvh")
            && e.to_string().contains("foot slides"),
        "{e}"
    );
    // Standing still.
    let standing = clip(&model, &cycle, 0.3, 2.6, &|_, q| {
        q.copy_from_slice(&model.neutral())
    });
    let e = captured_cycle(&model, &standing, &Default::default()).unwrap_err();
    assert!(e.to_string().contains("synthetic_walk.bvh"), "{e}");
}
