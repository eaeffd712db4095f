//! `gaitnet simulate` end to end on the shipped model.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn simulate_writes_its_files() {
    let out = std::env::temp_dir().join(format!("gaitnet-sim-test-{}", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args(["simulate", "--seconds", "0.3", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let traj = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header = traj.lines().next().unwrap();
    assert!(
        header.starts_with("time,phase,cycle,Pelvis.x,Pelvis.y,Pelvis.z,Pelvis.qx"),
        "{header}"
    );
    assert_eq!(header.split(',').count(), 3 + 71);
    let rows = traj.lines().count() - 1;
    assert!((1..=9).contains(&rows), "{rows} rows for 0.3 s at 30 Hz");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["control_steps"].as_u64().unwrap() as usize, rows);
    assert!(
        std::fs::read_to_string(out.join("contacts.csv"))
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .contains("TalusR.fy")
    );
    assert!(
        std::fs::read_to_string(out.join("rewards.csv"))
            .unwrap()
            .starts_with("time,head,stride,velocity,energy,total")
    );
    let acts = std::fs::read_to_string(out.join("activations.csv")).unwrap();
    assert_eq!(acts.lines().next().unwrap().split(',').count(), 1 + 316);
    assert_eq!(summary["actuation"], "muscles");
    // The reference gait of the default conditions: 1.35 m strides at 110 steps/min.
    let reference = &summary["reference"];
    assert!(
        (reference["cadence_steps_per_min"].as_f64().unwrap() - 110.0).abs() < 0.5,
        "{reference}"
    );
    assert!(
        (reference["speed_m_s"].as_f64().unwrap() - 1.35 * 110.0 / 120.0).abs() < 0.01,
        "{reference}"
    );
    assert_eq!(summary["reference_source"], "generated");
    let _ = std::fs::remove_dir_all(&out);
}

/// A model whose elbow hinges turn about y (as the MASS human's do) is
/// simulated, not refused: the reference gait holds that hinge at neutral and says so.
#[test]
fn a_model_with_a_non_sagittal_elbow_simulates() {
    let dir = std::env::temp_dir().join(format!("gaitnet-elbow-y-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shipped = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/model.json");
    let mut model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shipped).unwrap()).unwrap();
    for forearm in model["bodies"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .filter(|b| b["name"].as_str().unwrap().starts_with("ForeArm"))
    {
        forearm["joint"]["axis"] = serde_json::json!([0.0, 1.0, 0.0]);
    }
    std::fs::write(dir.join("model.json"), model.to_string()).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args(["simulate", "--torque", "--seconds", "10", "--model"])
        .arg(dir.join("model.json"))
        .arg("--out")
        .arg(dir.join("run"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout.contains("hinges held at neutral")
            && stdout.contains("ForeArmL (axis [0, 1, 0]), ForeArmR (axis [0, 1, 0])"),
        "{stdout}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run/summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        summary["hinges_held_at_neutral"],
        serde_json::json!(["ForeArmL (axis [0, 1, 0])", "ForeArmR (axis [0, 1, 0])"])
    );
    assert!(summary["simulated_s"].as_f64().unwrap() > 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_are_reported() {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args(["simulate", "--seconds=-1", "--out", "/tmp/x"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--seconds must be positive"));
    let cond = std::env::temp_dir().join(format!("gaitnet-cond-{}.json", std::process::id()));
    std::fs::write(&cond, r#"{"gait": {"stride": 3.0}}"#).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args(["simulate", "--out", "/tmp/x", "--conditions"])
        .arg(&cond)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("gait.stride") && err.contains('3'),
        "{err}"
    );
    let _ = std::fs::remove_file(&cond);
    let out = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args([
            "simulate",
            "--no-policy",
            "--coordinator",
            "network",
            "--out",
            "/tmp/x",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--coordinator network needs a policy manifest"),
        "{err}"
    );
}

#[test]
fn playback_with_report_writes_the_report_folder() {
    let out = std::env::temp_dir().join(format!("gaitnet-playback-test-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args([
            "simulate",
            "--playback",
            "--seconds",
            "4",
            "--report",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "trajectory.csv",
        "contacts.csv",
        "model.json",
        "report/report.json",
        "report/kinematics.png",
        "report/index.html",
        "report/motion.glb",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report/report.json")).unwrap())
            .unwrap();
    let cadence = r["spatiotemporal"]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["name"] == "cadence")
        .unwrap()["both"]["mean"]
        .as_f64()
        .unwrap();
    assert!((cadence - 110.0).abs() < 2.2, "{cadence}");
    // `gaitnet report` on the same folder, elsewhere; a folder without a run is a named error.
    let again = out.join("again");
    assert!(
        Command::new(env!("CARGO_BIN_EXE_gaitnet"))
            .arg("report")
            .arg(&out)
            .arg("--out")
            .arg(&again)
            .status()
            .unwrap()
            .success()
    );
    assert!(again.join("spatiotemporal.csv").exists());
    let bad = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .arg("report")
        .arg(out.join("report"))
        .output()
        .unwrap();
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("model.json"));
    let _ = std::fs::remove_dir_all(&out);
}

/// Runs `gaitnet simulate` with `flags` for 4 s from start phases 0.1 and 0.6
/// on the shipped model's default policy of the mode: each run names the
/// shipped manifest `manifest_dir`, reaches the horizon and walks forward at
/// more than half the reference speed (1.35 m × 110 / 120 = 1.24 m/s).
fn shipped_policy_walks(flags: &[&str], manifest_dir: &str) {
    for phase in ["0.1", "0.6"] {
        let out = std::env::temp_dir().join(format!(
            "gaitnet-shipped-{}-{phase}-{}",
            flags.join(""),
            std::process::id()
        ));
        let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
            .arg("simulate")
            .args(flags)
            .args(["--seconds", "4", "--phase", phase, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stdout).contains("the shipped policy of this mode"));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(
            summary["ended_by"], "horizon",
            "{flags:?} phase {phase}: {summary}"
        );
        assert!(
            summary["policy"]
                .as_str()
                .unwrap()
                .ends_with(&format!("assets/policies/{manifest_dir}/csn.json")),
            "{summary}"
        );
        let traj = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
        let z = |line: &str| line.split(',').nth(5).unwrap().parse::<f64>().unwrap();
        let rows: Vec<&str> = traj.lines().skip(1).collect();
        let advance = z(rows[rows.len() - 1]) - z(rows[0]);
        assert!(
            advance > 0.5 * 1.2375 * 4.0 * (rows.len() - 1) as f64 / rows.len() as f64,
            "{flags:?} phase {phase}: the pelvis advanced {advance} m"
        );
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// The shipped muscle-mode GaitNet policy drives `simulate` by default (exact coordination QP).
#[test]
fn muscle_mode_walks_with_the_shipped_gaitnet_policy() {
    shipped_policy_walks(&[], "gaitnet");
}

/// The shipped GaitNet policy walks with its own muscle regression network (`--coordinator network`).
#[test]
fn muscle_mode_walks_with_the_shipped_muscle_network() {
    shipped_policy_walks(&["--coordinator", "network"], "gaitnet");
}

/// The shipped torque-mode policy drives `--torque` by default; `--no-policy` is the zero-action controller.
#[test]
fn torque_mode_walks_with_the_shipped_policy() {
    shipped_policy_walks(&["--torque"], "torque");
    let out = std::env::temp_dir().join(format!("gaitnet-no-policy-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args([
            "simulate",
            "--torque",
            "--no-policy",
            "--seconds",
            "0.2",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        o.status.success()
            && String::from_utf8_lossy(&o.stdout).contains("controller: zero action")
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["policy"].is_null());
    let _ = std::fs::remove_dir_all(&out);
    // A cascade whose children name muscle units drives torque mode too (their
    // confidences read the muscles' capacity under the preset's weakness).
    let cascade = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/policies/gaitnet/csn.json");
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args(["simulate", "--torque", "--preset", "trendelenburg"])
        .args(["--seconds", "0.2", "--policy"])
        .arg(&cascade)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&out);
}

/// The report's value `name` (mean over both sides) of `report.json`.
fn report_value(dir: &std::path::Path, name: &str) -> f64 {
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report/report.json")).unwrap())
            .unwrap();
    r["spatiotemporal"]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["name"] == name)
        .unwrap()["both"]["mean"]
        .as_f64()
        .unwrap()
}

/// `gaitnet simulate --playback --seconds 6 --report --reference walk --out out`, which must succeed.
fn play_capture(walk: &std::path::Path, out: &std::path::Path) -> std::process::Output {
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args([
            "simulate",
            "--playback",
            "--seconds",
            "6",
            "--report",
            "--reference",
        ])
        .arg(walk)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// `--reference walk.bvh --playback --report` on a capture the test writes
/// (the shipped body's generated cycle at 100 steps/min and 1.2 m, 2.6
/// cycles from phase 0.3): the report gives the capture's cadence, stride
/// and stance; a clip shorter than a cycle is refused, naming the file.
#[test]
fn a_captured_walk_is_the_reference_of_a_playback() {
    let anatomy = anatomy::Anatomy::shipped().unwrap();
    let model = &anatomy.skeleton;
    let params = motion::reference_gait::GaitParams {
        cadence: 100.0,
        stride_length: 1.2,
        ..Default::default()
    };
    let cycle = motion::reference_gait::reference_cycle(model, &params).unwrap();
    let dir = std::env::temp_dir().join(format!("gaitnet-capture-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |cycles: f64, name: &str| {
        let n = cycle.frames.len() as f64;
        let frames: Vec<Vec<f64>> = (0..(cycles * n).round() as usize)
            .map(|k| cycle.pose_at(model, 0.3 + k as f64 / n))
            .collect();
        let path = dir.join(name);
        motion::bvh::configurations_to_bvh(
            model,
            &frames,
            cycle.frame_time,
            motion::bvh::CENTIMETRE,
        )
        .unwrap()
        .save(&path, 5)
        .unwrap();
        path
    };
    let walk = write(2.6, "walk.bvh");
    let out = dir.join("run");
    let o = play_capture(&walk, &out);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("reference: ") && stdout.contains("walk.bvh"),
        "{stdout}"
    );
    let (cadence, stride, stance) = (
        report_value(&out, "cadence"),
        report_value(&out, "stride_length"),
        report_value(&out, "stance"),
    );
    assert!((cadence - 100.0).abs() < 1.0, "cadence {cadence}");
    assert!((stride - 1.2).abs() < 0.02, "stride {stride}");
    assert!((55.0..68.0).contains(&stance), "stance {stance} %");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        summary["reference_source"]
            .as_str()
            .unwrap()
            .ends_with("walk.bvh")
    );
    let short = write(0.9, "short.bvh");
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args(["simulate", "--playback", "--reference"])
        .arg(&short)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("short.bvh") && err.contains("no gait cycle"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--reference` reads by extension: a file neither `.bvh` nor `.mot` is
/// refused, naming it and the formats; a `.mot` without the required
/// coordinates is refused, naming the column.
#[test]
fn a_reference_is_read_by_its_extension() {
    let dir = std::env::temp_dir().join(format!("gaitnet-reference-ext-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
            .args(["simulate", "--playback", "--reference"])
            .arg(&path)
            .arg("--out")
            .arg(dir.join("run"))
            .output()
            .unwrap();
        assert!(!o.status.success());
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let err = run("walk.trc", "");
    assert!(
        err.contains("walk.trc") && err.contains(".bvh") && err.contains(".mot"),
        "{err}"
    );
    let err = run(
        "legs.mot",
        "Coordinates\ninDegrees=yes\nendheader\ntime\tpelvis_tilt\n0\t0\n0.01\t0\n",
    );
    assert!(
        err.contains("legs.mot") && err.contains("no column pelvis_list"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A real motion-capture walk, GaitNet's walk.bvh (one 1.1 s cycle at
/// 120 Hz): the report's cadence is the clip's, 109.1 steps/min, and its
/// stance is within a frame or two of the capture's contact rule.
#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn the_gaitnet_walk_capture_plays_with_its_cadence() {
    let walk = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/anchors/gaitnet/walk.bvh");
    let out = std::env::temp_dir().join(format!("gaitnet-capture-walk-{}", std::process::id()));
    play_capture(&walk, &out);
    let cadence = report_value(&out, "cadence");
    assert!((cadence - 120.0 / 1.1).abs() < 0.5, "cadence {cadence}");
    let stance = report_value(&out, "stance");
    assert!((55.0..62.0).contains(&stance), "stance {stance} %");
    let _ = std::fs::remove_dir_all(&out);
}

/// The shipped policies are found at run time in the data directory
/// (`csn_runtime::data`): `$GAITNET_DATA` holding a copy of the torque
/// policy drives a run started in another directory, an empty one leaves the
/// zero-action controller (an explicit data directory is never replaced),
/// and an installed layout (`PREFIX/bin/gaitnet`, `PREFIX/share/gaitnet`)
/// finds its own without the variable.
#[test]
fn shipped_policies_come_from_the_data_directory() {
    let root = std::env::temp_dir().join(format!("gaitnet-data-dir-{}", std::process::id()));
    let data = root.join("share/gaitnet");
    let policy = data.join("policies/torque");
    std::fs::create_dir_all(&policy).unwrap();
    std::fs::create_dir_all(root.join("bin")).unwrap();
    let installed = root.join("bin/gaitnet");
    std::fs::copy(env!("CARGO_BIN_EXE_gaitnet"), &installed).unwrap();
    let shipped =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/policies/torque");
    for f in ["csn.json", "base.onnx"] {
        std::fs::copy(shipped.join(f), policy.join(f)).unwrap();
    }
    let run = |exe: &std::path::Path, data_dir: Option<&std::path::Path>| {
        let mut cmd = Command::new(exe);
        cmd.current_dir(&root).env_remove("GAITNET_DATA").args([
            "simulate",
            "--torque",
            "--seconds",
            "0.2",
            "--out",
            "run",
        ]);
        if let Some(d) = data_dir {
            cmd.env("GAITNET_DATA", d);
        }
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let expected = format!(
        "controller: CSN policy {}",
        policy.join("csn.json").canonicalize().unwrap().display()
    );
    let stdout = run(
        std::path::Path::new(env!("CARGO_BIN_EXE_gaitnet")),
        Some(&data),
    );
    assert!(stdout.contains(&expected), "{stdout}");
    let empty = root.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let stdout = run(
        std::path::Path::new(env!("CARGO_BIN_EXE_gaitnet")),
        Some(&empty),
    );
    assert!(stdout.contains("controller: zero action"), "{stdout}");
    let stdout = run(&installed, None);
    assert!(stdout.contains(&expected), "{stdout}");
    let _ = std::fs::remove_dir_all(&root);
}

/// A body whose light shoulder girdle is held by strongly active muscles:
/// draw 22 of the lower-body child's domain (right vasti contracted to 0.70,
/// iliopsoas weakened, the body scaled). Under the base policy with the
/// muscles' force–velocity damping applied explicitly, the left shoulder
/// girdle oscillated at the step rate and the run exploded at 0.03 s
/// (docs/reliability.md); taken implicitly, it stays up for half a second.
#[test]
fn strongly_held_shoulder_girdle_does_not_explode() {
    let out = std::env::temp_dir().join(format!("gaitnet-shoulder-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let conditions = out.join("conditions.json");
    std::fs::write(
        &conditions,
        r#"{"body": {"forearm_l": 1.0665207764923355, "forearm_r": 1.0574670147147665,
  "head": 1.0844385321599936, "shank_l": 1.0417918007543214, "shank_r": 1.0993618850484388,
  "thigh_l": 0.9566737490849119, "thigh_r": 1.0215614369771615, "torso": 1.1307808634275232,
  "upper_arm_l": 0.9153097762226098, "upper_arm_r": 1.0344887971831938},
 "contracture": {"L_psoas_1": 0.9974298372129708, "L_psoas_2": 0.9974298372129708,
  "R_psoas_1": 0.9974298372129708, "R_psoas_2": 0.9974298372129708,
  "R_vastus_intermedius_1": 0.6973518243670379, "R_vastus_intermedius_2": 0.6973518243670379,
  "R_vastus_lateralis_1": 0.6973518243670379, "R_vastus_lateralis_2": 0.6973518243670379,
  "R_vastus_lateralis_3": 0.6973518243670379, "R_vastus_medialis_1": 0.6973518243670379,
  "R_vastus_medialis_2": 0.6973518243670379},
 "gait": {"cadence": 1.0900366973970692, "stride": 0.9454531478584626},
 "weakness": {"L_iliacus_1": 0.07770869071682844, "L_iliacus_2": 0.07770869071682844,
  "L_psoas_1": 0.7860004317161583, "L_psoas_2": 0.7860004317161583,
  "R_iliacus_1": 0.07770869071682844, "R_iliacus_2": 0.07770869071682844,
  "R_psoas_1": 0.7860004317161583, "R_psoas_2": 0.7860004317161583}}"#,
    )
    .unwrap();
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/policies/gaitnet/base.json");
    let run = out.join("run");
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args([
            "simulate",
            "--seconds",
            "0.5",
            "--phase",
            "0.1",
            "--conditions",
        ])
        .arg(&conditions)
        .arg("--policy")
        .arg(&base)
        .arg("--out")
        .arg(&run)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["ended_by"], "horizon", "{summary}");
    let _ = std::fs::remove_dir_all(&out);
}
