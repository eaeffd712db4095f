//! Faults a long `gaitnet simulate` meets: a stop signal, a policy that turns
//! NaN, an output folder that cannot be written. Each keeps what was
//! simulated, or refuses before simulating, and says what happened.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn gaitnet() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gaitnet"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitnet-faults-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn summary(run: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap()
}

/// Data rows of a run-folder CSV, each checked finite.
fn finite_rows(file: &Path) -> usize {
    let text = std::fs::read_to_string(file).unwrap();
    for (k, line) in text.lines().enumerate().skip(1) {
        assert!(
            line.split(',')
                .all(|x| x.parse::<f64>().is_ok_and(f64::is_finite)),
            "{}: row {k} is not finite: {line}",
            file.display()
        );
    }
    text.lines().count() - 1
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn sigterm_keeps_every_frame_simulated() {
    let run = scratch("sigterm");
    let child = gaitnet()
        .args(["simulate", "--seconds", "600", "--out"])
        .arg(&run)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The folder appears once the model and policy are loaded, just before the first step.
    let t0 = Instant::now();
    while !run.exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "simulate did not start"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_secs(1));
    assert!(
        Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .unwrap()
            .success()
    );
    let o = child.wait_with_output().unwrap();
    assert!(
        !o.status.success() && stderr(&o).contains("interrupted at t = "),
        "{}",
        stderr(&o)
    );
    let s = summary(&run);
    assert_eq!(s["ended_by"], "interrupted");
    let steps = s["control_steps"].as_u64().unwrap() as usize;
    assert!(
        steps > 0 && s["simulated_s"].as_f64().unwrap() < 600.0,
        "{s}"
    );
    for file in [
        "trajectory.csv",
        "contacts.csv",
        "activations.csv",
        "muscle_forces.csv",
        "metabolic.csv",
        "rewards.csv",
    ] {
        assert_eq!(finite_rows(&run.join(file)), steps, "{file}");
    }
    // The report reads it (noting the interruption) or refuses naming it.
    let r = gaitnet().arg("report").arg(&run).output().unwrap();
    let said = format!("{}{}", String::from_utf8_lossy(&r.stdout), stderr(&r));
    assert!(said.contains("interrupted at t = "), "{said}");
    let _ = std::fs::remove_dir_all(&run);
}

#[test]
fn a_run_interrupted_before_a_full_cycle_is_refused_by_the_report() {
    let run = scratch("short");
    assert!(
        gaitnet()
            .args(["simulate", "--seconds", "0.4", "--out"])
            .arg(&run)
            .output()
            .unwrap()
            .status
            .success()
    );
    // As an interruption after 0.4 s leaves it.
    let mut s = summary(&run);
    s["ended_by"] = "interrupted".into();
    std::fs::write(run.join("summary.json"), s.to_string()).unwrap();
    let r = gaitnet().arg("report").arg(&run).output().unwrap();
    assert!(
        !r.status.success()
            && stderr(&r).contains("interrupted at t = 0.40 s, before a full gait cycle"),
        "{}",
        stderr(&r)
    );
    let _ = std::fs::remove_dir_all(&run);
}

#[test]
fn a_policy_that_turns_nan_mid_run_keeps_the_steps_before_it() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let anatomy = anatomy::Anatomy::shipped().unwrap();
    let model = &anatomy.skeleton;
    let layout = csn_runtime::StateLayout::new(model.nbodies(), model.n_actuated(), 0);
    let phase = layout
        .blocks
        .iter()
        .find(|b| b.name == "gait")
        .unwrap()
        .offset;
    let nets = scratch("nan-policy");
    let python = root.join(".venv/bin/python");
    assert!(
        python.exists(),
        "{} is absent: run scripts/setup.sh first",
        python.display()
    );
    let args = [layout.dim(), model.n_actuated(), phase].map(|n| n.to_string());
    let made = Command::new(&python)
        .current_dir(root.join("python_train"))
        .args(["-m", "gaitnet_train.make_test_networks"])
        .arg(&nets)
        .arg("--nan-policy")
        .args(args)
        .status()
        .unwrap();
    assert!(made.success(), "gaitnet_train.make_test_networks failed");
    let run = scratch("nan-run");
    let o = gaitnet()
        .args(["simulate", "--seconds", "3", "--phase", "0.3", "--policy"])
        .arg(nets.join("nan_csn.json"))
        .arg("--out")
        .arg(&run)
        .output()
        .unwrap();
    let e = stderr(&o);
    assert!(
        !o.status.success()
            && e.contains("policy")
            && e.contains("non-finite")
            && e.contains("simulation failed at t = "),
        "{e}"
    );
    let s = summary(&run);
    assert_eq!(s["ended_by"], "error");
    assert!(s["error"].as_str().unwrap().contains("non-finite"), "{s}");
    // The NaN comes at phase 0.5 (seen as 0 by the mirrored policy), 0.22 s in at 110 steps/min: the frames before it are kept, all finite.
    let steps = finite_rows(&run.join("trajectory.csv"));
    assert_eq!(steps as u64, s["control_steps"].as_u64().unwrap());
    assert!(
        (4..=9).contains(&steps),
        "{steps} control steps before the NaN"
    );
    let _ = std::fs::remove_dir_all(&run);
    let _ = std::fs::remove_dir_all(&nets);
}

#[test]
fn an_unwritable_output_folder_is_refused_before_simulating() {
    let dir = scratch("unwritable");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("a-file"), "").unwrap();
    let o = gaitnet()
        .args(["simulate", "--seconds", "600", "--out"])
        .arg(dir.join("a-file/run"))
        .output()
        .unwrap();
    assert!(
        !o.status.success() && stderr(&o).contains("a-file/run: cannot create"),
        "{}",
        stderr(&o)
    );
    assert!(
        !String::from_utf8_lossy(&o.stdout).contains("simulated "),
        "refused only after simulating"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
