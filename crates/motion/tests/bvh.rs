//! BVH reader, writer and model mapping.

use glam::{DQuat, DVec3};
use motion::bvh::{
    Bvh, BvhError, BvhMapping, CENTIMETRE, Channel, bvh_to_configurations, configurations_to_bvh,
};
use skeleton::*;
use std::path::PathBuf;

/// GaitNet's walk clip in the shared reference folder (panics naming the path when absent).
fn walk_bvh() -> Bvh {
    let p =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/anchors/gaitnet/walk.bvh");
    assert!(
        p.exists(),
        "{} is absent: this test needs the shared reference folder",
        p.display()
    );
    Bvh::load(&p).expect("walk.bvh parses")
}

/// A small clip with unusual channel orders, an End Site and two frames.
const SMALL: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 0 90 0
  CHANNELS 6 Zrotation Yposition Xrotation Xposition Yrotation Zposition
  JOINT Leg
  {
    OFFSET -10 -5 0
    CHANNELS 3 Yrotation Xrotation Zrotation
    End Site
    {
      OFFSET 0 -40 0
    }
  }
  JOINT Chest
  {
    OFFSET 0 20 1.5
    CHANNELS 1 Xrotation
  }
}
MOTION
Frames: 2
Frame Time: 0.0083333333333
10 91 20 1.5 30 -2 5 15 25 -7
-10 92 -20 2.5 -30 -3 -5 -15 -25 7.25
";

/// True when two unit quaternions are the same rotation (either sign) to 1e-12.
fn same_rotation(a: DQuat, b: DQuat) -> bool {
    (a - b).length().min((a + b).length()) < 1e-12
}

fn assert_same_clip(a: &Bvh, b: &Bvh, tol: f64) {
    assert_eq!(a.joints().len(), b.joints().len());
    for (x, y) in a.joints().iter().zip(b.joints()) {
        assert_eq!(
            (&x.name, x.parent, &x.channels),
            (&y.name, y.parent, &y.channels)
        );
        assert!(
            (x.offset - y.offset).abs().max_element() <= tol,
            "{}: {} vs {}",
            x.name,
            x.offset,
            y.offset
        );
        assert_eq!(x.end_site.is_some(), y.end_site.is_some(), "{}", x.name);
        if let (Some(e), Some(f)) = (x.end_site, y.end_site) {
            assert!((e - f).abs().max_element() <= tol);
        }
    }
    assert_eq!(a.frame_time(), b.frame_time());
    assert_eq!(a.frames().len(), b.frames().len());
    let worst = a
        .frames()
        .iter()
        .flatten()
        .zip(b.frames().iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(worst <= tol, "largest channel difference {worst:e}");
}

#[test]
fn reads_any_channel_order() {
    let clip = Bvh::parse(SMALL, "small.bvh").unwrap();
    assert_eq!(clip.joints().len(), 3);
    assert_eq!(clip.channel_count(), 10);
    assert_eq!(clip.joints()[2].parent, Some(0));
    assert_eq!(clip.joints()[1].end_site, Some(DVec3::new(0.0, -40.0, 0.0)));
    assert_eq!(clip.joints()[0].channels[1], Channel::Yposition);
    // Position channels replace the offset; rotations multiply in file order.
    assert_eq!(clip.local_translation(0, 1), DVec3::new(2.5, 92.0, -3.0));
    let expected = DQuat::from_rotation_z((-10f64).to_radians())
        * DQuat::from_rotation_x((-20f64).to_radians())
        * DQuat::from_rotation_y((-30f64).to_radians());
    assert!(same_rotation(clip.local_rotation(0, 1), expected));
    let leg = DQuat::from_rotation_y((-5f64).to_radians())
        * DQuat::from_rotation_x((-15f64).to_radians())
        * DQuat::from_rotation_z((-25f64).to_radians());
    assert!(same_rotation(clip.local_rotation(1, 1), leg));
    assert!(same_rotation(
        clip.local_rotation(2, 0),
        DQuat::from_rotation_x((-7f64).to_radians())
    ));
    // World transforms compose offsets and rotations (metres).
    let w = clip.world_transforms(0, CENTIMETRE);
    let hips = w[0];
    let leg_origin = hips.point_to_parent(DVec3::new(-10.0, -5.0, 0.0) * CENTIMETRE);
    assert!((w[1].pos - leg_origin).length() < 1e-12);
}

#[test]
fn writer_round_trips() {
    let small = Bvh::parse(SMALL, "small.bvh").unwrap();
    let again = Bvh::parse(&small.to_text(15), "again.bvh").unwrap();
    assert_same_clip(&small, &again, 1e-12);
}

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn writer_round_trips_the_walk_clip() {
    let walk = walk_bvh();
    let text = walk.to_text(12);
    let again = Bvh::parse(&text, "walk-again.bvh").unwrap();
    assert_same_clip(&walk, &again, 1e-9);
    // Writing the re-read clip reproduces the text exactly.
    assert_eq!(again.to_text(12), text);
}

/// Each broken file fails with the file name, the line and what is wrong.
#[test]
fn malformed_files_are_reported() {
    let cases: Vec<(String, usize, &str)> = vec![
        (String::new(), 1, "expected 'HIERARCHY'"),
        (
            SMALL.replace("HIERARCHY", "HIERARCH"),
            1,
            "expected 'HIERARCHY', found 'HIERARCH'",
        ),
        (
            SMALL.replace(
                "Yrotation Xrotation Zrotation",
                "Yrotation Xrotation Wrotation",
            ),
            9,
            "unknown channel 'Wrotation'",
        ),
        (
            SMALL.replace("CHANNELS 3 Yrotation", "CHANNELS 9 Yrotation"),
            9,
            "channel count '9'",
        ),
        (
            SMALL.replace(
                "CHANNELS 3 Yrotation Xrotation Zrotation",
                "CHANNELS 3 Yrotation Xrotation Yrotation",
            ),
            9,
            "channel Yrotation repeated",
        ),
        (
            SMALL.replace("OFFSET -10 -5 0", "OFFSET -10 five 0"),
            8,
            "OFFSET y: 'five' is not a finite number",
        ),
        (
            SMALL.replace("    OFFSET 0 20 1.5\n", ""),
            18,
            "joint 'Chest' (line 15) has no OFFSET",
        ),
        (
            SMALL.replace("JOINT Chest", "JOINT Leg"),
            15,
            "duplicate joint name 'Leg'",
        ),
        (
            SMALL.replace("Frame Time: 0.0083333333333", "Frame Time: -0.01"),
            23,
            "Frame Time must be positive",
        ),
        (
            SMALL.replace("Frames: 2", "Frames: two"),
            22,
            "frame count 'two'",
        ),
        (
            SMALL.replace("Frames: 2", "Frames: 3"),
            25,
            "'Frames: 3' but the file has 2 frame rows",
        ),
        (
            SMALL.replace("Frames: 2", "Frames: 1"),
            25,
            "more frame rows than the 1 declared",
        ),
        (
            SMALL.replace("5 15 25 -7\n", "5 15 25\n"),
            24,
            "frame 0 has 9 values, the hierarchy declares 10 channels",
        ),
        (
            SMALL.replace("-25 7.25", "-25 nan"),
            25,
            "value #10 'nan' is not a finite number",
        ),
        (
            SMALL[..SMALL.find("  }\n}\nMOTION").unwrap()].to_string(),
            18,
            "unexpected end of file, expected the closing '}' of joint 'Chest' (opened on line 15)",
        ),
        (
            SMALL.replace("JOINT Chest", "BONE Chest"),
            15,
            "unexpected 'BONE'",
        ),
        (SMALL.replace("MOTION", "ROOT Other"), 21, "a second ROOT"),
    ];
    for (text, line, message) in cases {
        match Bvh::parse(&text, "broken.bvh") {
            Err(e @ BvhError::Parse { .. }) => {
                let BvhError::Parse { file, line: l, .. } = &e else {
                    unreachable!()
                };
                let shown = e.to_string();
                assert_eq!((file.as_str(), *l), ("broken.bvh", line), "{shown}");
                assert!(shown.contains(message), "'{shown}' lacks '{message}'");
                assert!(
                    shown.starts_with(&format!("broken.bvh:{line}: ")),
                    "{shown}"
                );
            }
            other => panic!("expected a parse error containing '{message}', got {other:?}"),
        }
    }
    let missing = Bvh::load(std::path::Path::new("/nonexistent/clip.bvh")).unwrap_err();
    assert!(
        matches!(missing, BvhError::Io { .. })
            && missing.to_string().starts_with("/nonexistent/clip.bvh: "),
        "{missing}"
    );
}

#[test]
fn built_clips_are_validated() {
    let small = Bvh::parse(SMALL, "small.bvh").unwrap();
    let mut joints = small.joints().to_vec();
    let bad_rows = Bvh::new(joints.clone(), 0.01, vec![vec![0.0; 9]], "mem").unwrap_err();
    assert!(
        bad_rows
            .to_string()
            .contains("frame 0 has 9 values, the hierarchy has 10 channels"),
        "{bad_rows}"
    );
    joints[2].parent = Some(1);
    joints[1].parent = Some(2);
    let bad_order = Bvh::new(joints, 0.01, vec![], "mem").unwrap_err();
    assert!(
        bad_order
            .to_string()
            .contains("breaks the depth-first joint order"),
        "{bad_order}"
    );
}

/// Model → BVH → text → BVH → model gives back the configurations, and the
/// BVH's own forward kinematics reproduces the model's.
#[test]
fn model_round_trip_and_forward_kinematics() {
    let model = builtin::humanoid();
    let mut rng = SplitMix64::new(5);
    let frames: Vec<Vec<f64>> = (0..10)
        .map(|_| random_configuration(&model, &mut rng, 1.0))
        .collect();
    let clip = configurations_to_bvh(&model, &frames, 1.0 / 120.0, CENTIMETRE).unwrap();
    assert_eq!(clip.joints().len(), model.nbodies());
    let clip = Bvh::parse(&clip.to_text(12), "model.bvh").unwrap();
    let back =
        bvh_to_configurations(&model, &clip, &BvhMapping::same_names(&model, CENTIMETRE)).unwrap();
    let mut data = Data::new(&model);
    let mut d = vec![0.0; model.nv];
    let (mut worst_q, mut worst_x) = (0.0f64, 0.0f64);
    for (f, (q, qb)) in frames.iter().zip(&back).enumerate() {
        model.check_configuration(qb).unwrap();
        difference(&model, q, qb, &mut d);
        worst_q = d.iter().fold(worst_q, |m, x| m.max(x.abs()));
        forward_kinematics_positions(&model, &mut data, q);
        for (t, b) in clip
            .world_transforms(f, CENTIMETRE)
            .iter()
            .zip(clip.joints())
        {
            let i = model.body_index(&b.name).unwrap();
            worst_x = worst_x.max((t.pos - data.pose[i].pos).length());
            worst_x = worst_x.max(
                (t.rot - data.pose[i].rot)
                    .to_cols_array()
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs())),
            );
        }
    }
    eprintln!(
        "model round trip: max |q ⊖ q'| = {worst_q:.2e}, max BVH-vs-model FK difference = {worst_x:.2e}"
    );
    assert!(worst_q < 1e-9, "{worst_q}");
    assert!(worst_x < 1e-9, "{worst_x}");
}

#[test]
fn mapping_errors_name_body_and_joint() {
    let model = builtin::humanoid();
    let clip = Bvh::parse(SMALL, "small.bvh").unwrap();
    let err = bvh_to_configurations(&model, &clip, &BvhMapping::gaitnet()).unwrap_err();
    assert!(err.to_string().contains("small.bvh: mapping drives body 'Pelvis' by joint 'Character1_Hips', which the clip lacks"), "{err}");
    let odd = BvhMapping {
        joints: vec![("Tail".into(), "Hips".into())],
        length_scale: CENTIMETRE,
        align_rest: false,
    };
    let err = bvh_to_configurations(&model, &clip, &odd).unwrap_err();
    assert!(err.to_string().contains("body 'Tail'"), "{err}");
    let mut bad = model.neutral();
    bad[3] = 2.0;
    let err = configurations_to_bvh(&model, &[model.neutral(), bad], 0.01, CENTIMETRE).unwrap_err();
    assert!(
        err.to_string()
            .contains("frame 1: quaternion of joint 'Pelvis'"),
        "{err}"
    );
}

/// GaitNet's walk clip: 132 frames at 120 Hz, about 1.36 m of travel along
/// +z per cycle; mapped onto the built-in humanoid it gives finite
/// configurations with unit quaternions.
#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn walk_clip_maps_onto_the_humanoid() {
    let walk = walk_bvh();
    assert_eq!(walk.frames().len(), 132);
    assert_eq!(walk.channel_count(), 114);
    assert!(
        (1.0 / walk.frame_time() - 120.0).abs() < 1e-6,
        "{}",
        walk.frame_time()
    );
    let model = builtin::humanoid();
    let frames = bvh_to_configurations(&model, &walk, &BvhMapping::gaitnet()).unwrap();
    assert_eq!(frames.len(), 132);
    for (f, q) in frames.iter().enumerate() {
        model
            .check_configuration(q)
            .unwrap_or_else(|e| panic!("frame {f}: {e}"));
    }
    let root = |f: usize| DVec3::from_slice(&frames[f][..3]);
    // The original advances the root by the first-to-last displacement per completed cycle.
    let travel = root(131) - root(0);
    eprintln!(
        "walk.bvh: root travel per cycle {travel:?} m, height {:.3} m",
        root(0).y
    );
    assert!((travel.z - 1.36).abs() < 0.01, "{travel}");
    assert!(travel.x.abs() < 0.05 && travel.y.abs() < 0.02, "{travel}");
    // The knee flexes by tens of degrees over the cycle.
    let knee = model.bodies[model.body_index("TibiaR").unwrap()].idx_q;
    let range = frames
        .iter()
        .map(|q| q[knee])
        .fold((f64::MAX, f64::MIN), |(lo, hi), k| (lo.min(k), hi.max(k)));
    eprintln!(
        "walk.bvh: right knee angle range {:.1}° … {:.1}°",
        range.0.to_degrees(),
        range.1.to_degrees()
    );
    assert!(range.1 - range.0 > 0.7, "{range:?}");
}
