//! OpenSim inverse-kinematics results as references: the generated cycle of
//! the shipped model written as a `.mot` in OpenSim coordinate names (a
//! writer of this test's own, the inverse of the mapping in the
//! `motion::capture` docs) and read back through `load_captured_cycle`;
//! both sign conventions; what single coordinates do to the model; and the
//! errors of files that cannot be read.

use glam::{DQuat, DVec3, EulerRot};
use motion::capture::{CaptureError, CaptureOptions, CapturedCycle, load_captured_cycle};
use motion::opensim::{Convention, configurations_from_coordinates};
use motion::reference_gait::{GaitParams, ReferenceCycle, reference_cycle};
use motion::storage::{read_storage, write_storage};
use skeleton::{BodySpec, Model};

/// The cut cycle's period (so its cadence) agrees with the generated one's within this fraction.
const CADENCE_TOLERANCE: f64 = 1e-9;
/// The stride within this fraction (the root path follows the grounded feet, as for BVH clips).
const STRIDE_TOLERANCE: f64 = 0.01;
/// Each foot's stance within this fraction of the cycle.
const STANCE_TOLERANCE: f64 = 0.03;
/// Hips, knees, toes, lumbar, shoulders, elbows and the pelvis back within this many degrees.
const JOINT_TOLERANCE_DEG: f64 = 0.05;
/// The ankle's sagittal angle (the x angle of the foot's x-z-y sequence relative to the shank), degrees.
const ANKLE_SAGITTAL_TOLERANCE_DEG: f64 = 2.0;
/// The whole rotation of the foot relative to the shank, degrees: the OpenSim models' two oblique
/// ankle and subtalar axes cannot carry every rotation of our ball ankle, such as the generated
/// cycle's 7° toe-out about the shank's long axis (this writer fits the two to it).
const ANKLE_TOLERANCE_DEG: f64 = 10.0;

/// The shipped model's skeleton, read from `assets/model.json`.
fn shipped() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/model.json");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let bodies: Vec<BodySpec> = serde_json::from_value(v["bodies"].clone()).unwrap();
    let g: [f64; 3] = serde_json::from_value(v["gravity"].clone()).unwrap();
    Model::from_specs(&bodies, DVec3::from_array(g), path).unwrap()
}

fn ball(model: &Model, q: &[f64], body: &str) -> DQuat {
    let k = model.bodies[model.body_index(body).unwrap()].idx_q;
    DQuat::from_slice(&q[k..k + 4])
}

fn hinge(model: &Model, q: &[f64], body: &str) -> f64 {
    q[model.bodies[model.body_index(body).unwrap()].idx_q]
}

/// Our axes of the OpenSim coordinates, right side (`motion::capture` docs).
const ANKLE: [f64; 3] = [-0.97912632, -0.17402245, -0.10501355];
const SUBTALAR: [f64; 3] = [0.12094949, 0.60474746, 0.78717961];

/// Angles (α, β) with `r = R_a(α)·R_b(β)`, exact where `r` is such a rotation, else a close one.
fn two_axes(r: DQuat, a: DVec3, b: DVec3) -> (f64, f64) {
    // R_a(α) takes b to r·b.
    let angle_about = |axis: DVec3, p: DVec3, q: DVec3| {
        let (p, q) = (p - axis * axis.dot(p), q - axis * axis.dot(q));
        axis.dot(p.cross(q)).atan2(p.dot(q))
    };
    let alpha = angle_about(a, b, r * b);
    let rest = DQuat::from_axis_angle(a, alpha).inverse() * r;
    let v = b.cross(DVec3::X).normalize();
    (alpha, angle_about(b, v, rest * v))
}

/// The OpenSim coordinates (Rajagopal names; `convention` signs) of configuration `q`, degrees and m.
fn coordinates(model: &Model, q: &[f64], convention: Convention) -> Vec<(String, f64)> {
    let deg = f64::to_degrees;
    let flex = match convention {
        Convention::Rajagopal => 1.0,
        Convention::Gait2392 => -1.0,
    };
    let mut out: Vec<(String, f64)> = vec![];
    let mut put = |n: &str, v: f64| out.push((n.to_string(), v));
    // Pelvis: R = Rx(−tilt)·Rz(list)·Ry(rotation) in our axes.
    let (a, b, c) = DQuat::from_slice(&q[3..7]).to_euler(EulerRot::XZY);
    put("pelvis_tilt", -deg(a));
    put("pelvis_list", deg(b));
    put("pelvis_rotation", deg(c));
    put("pelvis_tx", q[2]);
    put("pelvis_ty", q[1]);
    put("pelvis_tz", -q[0]);
    for (s, side, m) in [("R", "r", 1.0), ("L", "l", -1.0)] {
        let (a, b, c) = ball(model, q, &format!("Femur{s}")).to_euler(EulerRot::XZY);
        put(&format!("hip_flexion_{side}"), -deg(a));
        put(&format!("hip_adduction_{side}"), m * deg(b));
        put(&format!("hip_rotation_{side}"), m * deg(c));
        put(
            &format!("knee_angle_{side}"),
            flex * deg(hinge(model, q, &format!("Tibia{s}"))),
        );
        let mirror = |v: [f64; 3]| DVec3::new(v[0], m * v[1], m * v[2]).normalize();
        let (ankle, subtalar) = two_axes(
            ball(model, q, &format!("Talus{s}")),
            mirror(ANKLE),
            mirror(SUBTALAR),
        );
        put(&format!("ankle_angle_{side}"), deg(ankle));
        put(&format!("subtalar_angle_{side}"), deg(subtalar));
        put(
            &format!("mtp_angle_{side}"),
            flex * deg(hinge(model, q, &format!("FootThumb{s}"))),
        );
        let arm = ball(model, q, &format!("Shoulder{s}")) * ball(model, q, &format!("Arm{s}"));
        let (a, b, c) = arm.to_euler(EulerRot::XZY);
        put(&format!("arm_flex_{side}"), -deg(a));
        put(&format!("arm_add_{side}"), m * deg(b));
        put(&format!("arm_rot_{side}"), m * deg(c));
        put(
            &format!("elbow_flex_{side}"),
            deg(hinge(model, q, &format!("ForeArm{s}"))),
        );
    }
    let (a, b, c) = (ball(model, q, "Spine") * ball(model, q, "Torso")).to_euler(EulerRot::XZY);
    put("lumbar_extension", -deg(a));
    put("lumbar_bending", deg(b));
    put("lumbar_rotation", deg(c));
    out
}

/// `cycles` cycles of `cycle` from phase `start` as `.mot` text, 100 Hz-style
/// rows at the cycle's frame time, with a coordinate OpenSim has and we lack.
fn mot(
    model: &Model,
    cycle: &ReferenceCycle,
    start: f64,
    cycles: f64,
    convention: Convention,
) -> String {
    let n = cycle.frames.len() as f64;
    let count = (cycles * n).round() as usize;
    let mut columns = vec!["time".to_string()];
    let mut rows = vec![];
    for k in 0..count {
        let q = cycle.pose_at(model, start + k as f64 / n);
        let c = coordinates(model, &q, convention);
        if k == 0 {
            columns.extend(c.iter().map(|(n, _)| n.clone()));
            columns.push("knee_angle_r_beta".into());
        }
        let mut row = vec![k as f64 * cycle.frame_time];
        row.extend(c.iter().map(|(_, v)| *v));
        row.push(0.0);
        rows.push(row);
    }
    write_storage("Coordinates", true, &columns, &rows)
}

fn setup() -> (Model, ReferenceCycle) {
    let model = shipped();
    let cycle = reference_cycle(&model, &GaitParams::default()).unwrap();
    (model, cycle)
}

/// `text` as a `.mot` file in a fresh folder, read back through the CLI's loader.
fn load(name: &str, text: &str, opts: &CaptureOptions) -> Result<CapturedCycle, CaptureError> {
    let dir = std::env::temp_dir().join(format!("motion_mot_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let got = load_captured_cycle(&shipped(), &path, opts);
    let _ = std::fs::remove_dir_all(&dir);
    got
}

/// The angle of the rotation from `a` to `b`, degrees.
fn apart(a: DQuat, b: DQuat) -> f64 {
    let w = (a.inverse() * b).normalize().w.abs().min(1.0);
    2.0 * w.acos().to_degrees()
}

/// The joints the round trip carries, with their tolerance: (largest error, degrees) per joint.
fn joint_errors(model: &Model, ours: &[f64], theirs: &[f64]) -> Vec<(String, f64, f64)> {
    let mut out = vec![];
    let pelvis = |q: &[f64]| DQuat::from_slice(&q[3..7]);
    out.push((
        "Pelvis".into(),
        apart(pelvis(ours), pelvis(theirs)),
        JOINT_TOLERANCE_DEG,
    ));
    for s in ["L", "R"] {
        for (body, tolerance) in [
            ("Femur", JOINT_TOLERANCE_DEG),
            ("Talus", ANKLE_TOLERANCE_DEG),
        ] {
            let b = format!("{body}{s}");
            out.push((
                b.clone(),
                apart(ball(model, ours, &b), ball(model, theirs, &b)),
                tolerance,
            ));
        }
        let talus = format!("Talus{s}");
        let sagittal = |q: &[f64]| {
            ball(model, q, &talus)
                .to_euler(EulerRot::XZY)
                .0
                .to_degrees()
        };
        out.push((
            format!("{talus} sagittal"),
            (sagittal(ours) - sagittal(theirs)).abs(),
            ANKLE_SAGITTAL_TOLERANCE_DEG,
        ));
        let arm = |q: &[f64]| {
            ball(model, q, &format!("Shoulder{s}")) * ball(model, q, &format!("Arm{s}"))
        };
        out.push((
            format!("Arm{s}"),
            apart(arm(ours), arm(theirs)),
            JOINT_TOLERANCE_DEG,
        ));
        for body in ["Tibia", "FootThumb", "FootPinky", "ForeArm"] {
            let b = format!("{body}{s}");
            out.push((
                b.clone(),
                (hinge(model, ours, &b) - hinge(model, theirs, &b))
                    .abs()
                    .to_degrees(),
                JOINT_TOLERANCE_DEG,
            ));
        }
    }
    let lumbar = |q: &[f64]| ball(model, q, "Spine") * ball(model, q, "Torso");
    out.push((
        "Spine·Torso".into(),
        apart(lumbar(ours), lumbar(theirs)),
        JOINT_TOLERANCE_DEG,
    ));
    out
}

/// Stance of each foot of the generated cycle by the capture's contact rule.
fn generated_stance(model: &Model, cycle: &ReferenceCycle) -> [f64; 2] {
    // The BVH path's own figures for the same walk: its clip is the model's, so its cut is the reference.
    let bvh_frames: Vec<Vec<f64>> = (0..(2.6 * cycle.frames.len() as f64).round() as usize)
        .map(|k| cycle.pose_at(model, 0.3 + k as f64 / cycle.frames.len() as f64))
        .collect();
    let bvh =
        motion::bvh::configurations_to_bvh(model, &bvh_frames, cycle.frame_time, 1.0).unwrap();
    motion::capture::captured_cycle(model, &bvh, &CaptureOptions::default())
        .unwrap()
        .stance
}

/// The generated cycle, written as a Rajagopal-convention `.mot` of 2.6
/// cycles starting mid-cycle and read back: the cut cycle has the walk's
/// cadence, stride, stance and joint angles; a gait2392-sign file gives the same cycle.
#[test]
fn a_mot_round_trip_gives_the_walk_back() {
    let (model, cycle) = setup();
    let n = cycle.frames.len();
    let start = 0.3;
    let text = mot(&model, &cycle, start, 2.6, Convention::Rajagopal);
    let got = load("walk.mot", &text, &CaptureOptions::default()).unwrap();
    let c = &got.cycle;
    println!("{}", got.describe());
    let line = got.describe();
    assert!(
        line.contains("rajagopal convention (from the knees' sign")
            && line.contains("ignored (no such joint in the model): knee_angle_r_beta")
            && line.contains("HandR"),
        "{line}"
    );
    assert!(
        (c.cadence() / cycle.cadence() - 1.0).abs() < CADENCE_TOLERANCE,
        "cadence {} against {}",
        c.cadence(),
        cycle.cadence()
    );
    assert!(
        (c.stride / cycle.stride - 1.0).abs() < STRIDE_TOLERANCE,
        "stride {} against {}",
        c.stride,
        cycle.stride
    );
    let stance = generated_stance(&model, &cycle);
    for side in 0..2 {
        assert!(
            (got.stance[side] - stance[side]).abs() < STANCE_TOLERANCE,
            "stance {:?} against {stance:?}",
            got.stance
        );
    }
    assert!(
        (got.right_strike - 0.5).abs() < 0.03,
        "right strike at {}",
        got.right_strike
    );
    // The cut's frame k is the walk's phase start + (strike + k) / N.
    assert_eq!(c.frames.len(), n);
    let mut worst: Vec<(String, f64, f64)> = vec![];
    for (k, frame) in c.frames.iter().enumerate() {
        let theirs = cycle.pose_at(&model, start + (got.strikes.0 + k) as f64 / n as f64);
        for (joint, e, tolerance) in joint_errors(&model, frame, &theirs) {
            match worst.iter_mut().find(|w| w.0 == joint) {
                Some(w) => w.1 = w.1.max(e),
                None => worst.push((joint, e, tolerance)),
            }
        }
    }
    println!("largest joint errors, degrees: {worst:?}");
    for (joint, e, tolerance) in &worst {
        assert!(e < tolerance, "{joint}: {e}° off (tolerance {tolerance}°)");
    }
    // The gait2392 signs (knee and toes turned over) give the same cycle.
    let text = mot(&model, &cycle, start, 2.6, Convention::Gait2392);
    let other = load("walk2392.mot", &text, &CaptureOptions::default()).unwrap();
    assert!(
        other
            .describe()
            .contains("gait2392 convention (from the knees' sign")
    );
    assert_eq!(other.strikes, got.strikes);
    for (a, b) in other.cycle.frames.iter().zip(&c.frames) {
        assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9));
    }
}

/// Single coordinates turn the model's joints as the capture docs' table says.
#[test]
fn each_coordinate_turns_its_joint() {
    let model = shipped();
    let row = |pairs: &[(&str, f64)], convention: Option<Convention>| {
        let mut columns: Vec<String> = vec!["time".into()];
        let mut values = vec![0.0];
        let required = [
            "pelvis_tilt",
            "pelvis_list",
            "pelvis_rotation",
            "pelvis_tx",
            "pelvis_ty",
            "pelvis_tz",
            "hip_flexion_r",
            "hip_adduction_r",
            "hip_rotation_r",
            "knee_angle_r",
            "ankle_angle_r",
            "hip_flexion_l",
            "hip_adduction_l",
            "hip_rotation_l",
            "knee_angle_l",
            "ankle_angle_l",
        ];
        for n in required.iter().chain(pairs.iter().map(|p| &p.0)) {
            if !columns.iter().any(|c| c == n) {
                columns.push(n.to_string());
                values.push(pairs.iter().find(|p| p.0 == *n).map_or(0.0, |p| p.1));
            }
        }
        let mut later = values.clone();
        later[0] = 0.01;
        let s = read_storage(
            &write_storage("Coordinates", true, &columns, &[values, later]),
            "one.mot",
        )
        .unwrap();
        configurations_from_coordinates(&model, &s, "one.mot", convention)
            .unwrap()
            .frames
            .remove(0)
    };
    let raj = Some(Convention::Rajagopal);
    let close = |a: DQuat, b: DQuat| assert!(apart(a, b) < 1e-9, "{a:?} against {b:?}");
    let deg = f64::to_radians;
    // Right hip flexion: about −x (the thigh swings forward); left adduction: about −z (toward +x, the midline).
    let q = row(&[("hip_flexion_r", 30.0), ("hip_adduction_l", 10.0)], raj);
    close(
        ball(&model, &q, "FemurR"),
        DQuat::from_rotation_x(-deg(30.0)),
    );
    close(
        ball(&model, &q, "FemurL"),
        DQuat::from_rotation_z(-deg(10.0)),
    );
    // Knee flexion is positive in Rajagopal's files and negative in gait2392's: our hinge angle is flexion.
    let q = row(&[("knee_angle_r", 40.0), ("mtp_angle_r", 20.0)], raj);
    assert!((hinge(&model, &q, "TibiaR") - deg(40.0)).abs() < 1e-12);
    assert!((hinge(&model, &q, "FootThumbR") - deg(20.0)).abs() < 1e-12);
    let q = row(
        &[("knee_angle_r", -40.0), ("mtp_angle_r", 20.0)],
        Some(Convention::Gait2392),
    );
    assert!((hinge(&model, &q, "TibiaR") - deg(40.0)).abs() < 1e-12);
    assert!((hinge(&model, &q, "FootPinkyR") + deg(20.0)).abs() < 1e-12);
    // Dorsiflexion lifts the toes: mostly about −x.
    let q = row(&[("ankle_angle_l", 10.0)], raj);
    let (axis, angle) = ball(&model, &q, "TalusL").to_axis_angle();
    assert!(
        axis.x < -0.97 && (angle - deg(10.0)).abs() < 1e-12,
        "{axis} {angle}"
    );
    // The pelvis: anterior tilt is negative pelvis_tilt (about our +x); the translation changes frame.
    let q = row(
        &[
            ("pelvis_tilt", -12.0),
            ("pelvis_tx", 1.0),
            ("pelvis_ty", 0.9),
            ("pelvis_tz", 0.1),
        ],
        raj,
    );
    close(
        DQuat::from_slice(&q[3..7]),
        DQuat::from_rotation_x(deg(12.0)),
    );
    assert!((DVec3::from_slice(&q[..3]) - DVec3::new(-0.1, 0.9, 1.0)).length() < 1e-12);
    // The lumbar joint is shared by Spine and Torso; the hand's zero is the neutral forearm (pro_sup 90°),
    // where wrist flexion turns the right hand toward the midline (about +z).
    let q = row(
        &[
            ("lumbar_extension", -20.0),
            ("pro_sup_r", 90.0),
            ("wrist_flex_r", 30.0),
        ],
        raj,
    );
    close(ball(&model, &q, "Spine"), DQuat::from_rotation_x(deg(10.0)));
    close(ball(&model, &q, "Torso"), DQuat::from_rotation_x(deg(10.0)));
    let hand = ball(&model, &q, "HandR");
    let (axis, angle) = hand.to_axis_angle();
    // (The radioulnar axis leans 3° off the forearm's long axis.)
    assert!(
        axis.z > 0.998 && (angle - deg(30.0)).abs() < 1e-9,
        "{axis} {angle}"
    );
}

/// Files that cannot be read as a walk are refused, naming the file and the fault.
#[test]
fn unusable_mot_files_are_refused_with_the_reason() {
    let (model, cycle) = setup();
    let text = mot(&model, &cycle, 0.3, 2.6, Convention::Rajagopal);
    let opts = CaptureOptions::default();
    // A required coordinate missing.
    let s = read_storage(&text, "x").unwrap();
    let keep: Vec<usize> = (0..s.columns.len())
        .filter(|&i| s.columns[i] != "knee_angle_l")
        .collect();
    let columns: Vec<String> = keep.iter().map(|&i| s.columns[i].clone()).collect();
    let rows: Vec<Vec<f64>> = s
        .rows
        .iter()
        .map(|r| keep.iter().map(|&i| r[i]).collect())
        .collect();
    let e = load(
        "kneeless.mot",
        &write_storage("Coordinates", true, &columns, &rows),
        &opts,
    )
    .unwrap_err();
    assert!(matches!(e, CaptureError::MissingColumns { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("kneeless.mot") && msg.contains("no column knee_angle_l"),
        "{msg}"
    );
    // Knees that never flex: the convention cannot be told.
    let rows: Vec<Vec<f64>> = s
        .rows
        .iter()
        .map(|r| {
            let mut r = r.clone();
            for k in ["knee_angle_r", "knee_angle_l"] {
                r[s.column(k).unwrap()] = 2.0;
            }
            r
        })
        .collect();
    let stiff = write_storage("Coordinates", true, &s.columns, &rows);
    let e = load("stiff.mot", &stiff, &opts).unwrap_err().to_string();
    assert!(
        e.contains("stiff.mot") && e.contains("--mot-convention"),
        "{e}"
    );
    // A header naming the other family than the knees' sign.
    let named = text.replacen("Coordinates", "Coordinates of gait2392", 1);
    let e = load("named.mot", &named, &opts).unwrap_err().to_string();
    assert!(e.contains("names a gait2392 model"), "{e}");
    // Time that runs backwards, and an unknown extension.
    let mut rows = s.rows.clone();
    rows[5][0] = rows[3][0];
    let back = write_storage("Coordinates", true, &s.columns, &rows);
    let e = load("back.mot", &back, &opts).unwrap_err().to_string();
    assert!(
        e.contains("back.mot") && e.contains("time does not increase"),
        "{e}"
    );
    let e = load("walk.trc", &text, &opts).unwrap_err().to_string();
    assert!(e.contains("walk.trc") && e.contains(".trc"), "{e}");
}

/// Rows at uneven times are resampled at the median step, and the note says so.
#[test]
fn uneven_rows_are_resampled() {
    let (model, cycle) = setup();
    let text = mot(&model, &cycle, 0.3, 2.6, Convention::Rajagopal);
    let s = read_storage(&text, "x").unwrap();
    // Every fifth row dropped.
    let rows: Vec<Vec<f64>> = s
        .rows
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 5 != 3)
        .map(|(_, r)| r.clone())
        .collect();
    let got = load(
        "gappy.mot",
        &write_storage("Coordinates", true, &s.columns, &rows),
        &CaptureOptions::default(),
    )
    .unwrap();
    assert!(
        got.describe().contains("resampled at the median step"),
        "{}",
        got.describe()
    );
    assert!((got.cycle.cadence() / cycle.cadence() - 1.0).abs() < 0.01);
    assert!((got.cycle.stride / cycle.stride - 1.0).abs() < STRIDE_TOLERANCE);
}

/// A treadmill walk (the root held in place, the stance feet moving back at
/// the walking speed) is walked overground: the same cadence and stride.
#[test]
fn a_treadmill_walk_is_walked_overground() {
    let (model, cycle) = setup();
    let text = mot(&model, &cycle, 0.3, 2.6, Convention::Rajagopal);
    let s = read_storage(&text, "x").unwrap();
    let tx = s.column("pelvis_tx").unwrap();
    let speed = cycle.speed();
    let rows: Vec<Vec<f64>> = s
        .rows
        .iter()
        .map(|r| {
            let mut r = r.clone();
            r[tx] -= speed * r[0];
            r
        })
        .collect();
    let got = load(
        "treadmill.mot",
        &write_storage("Coordinates", true, &s.columns, &rows),
        &CaptureOptions::default(),
    )
    .unwrap();
    assert!(
        got.describe().contains("a treadmill walk"),
        "{}",
        got.describe()
    );
    assert!((got.cycle.cadence() / cycle.cadence() - 1.0).abs() < CADENCE_TOLERANCE);
    assert!(
        (got.cycle.stride / cycle.stride - 1.0).abs() < STRIDE_TOLERANCE,
        "stride {} against {}",
        got.cycle.stride,
        cycle.stride
    );
}
