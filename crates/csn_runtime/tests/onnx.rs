//! ONNX policies: outputs against numpy, contract violations named.
//! The networks are written by `python_train/make_test_networks.py` with the
//! project's virtual environment; the test says why it skips when that or the
//! ONNX Runtime library is missing (`scripts/setup.sh` installs both).

use csn_runtime::Network;
use csn_runtime::onnx::{OnnxError, OnnxNetwork, runtime_available};
use std::path::PathBuf;
use std::process::Command;

fn networks(extra: &[String]) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let python = root.join(".venv/bin/python");
    if !python.exists() {
        eprintln!("skipping: {} is absent (run scripts/setup.sh)", python.display());
        return None;
    }
    if let Err(e) = runtime_available() {
        eprintln!("skipping: {e}");
        return None;
    }
    let dir = std::env::temp_dir().join(format!("gaitnet-onnx-test-{}-{}", std::process::id(), extra.len()));
    let status = Command::new(&python).arg(root.join("python_train/make_test_networks.py")).arg(&dir).args(extra).status().expect("python runs");
    assert!(status.success(), "make_test_networks.py failed");
    Some(dir)
}

#[test]
fn onnx_policy_matches_numpy_and_checks_its_contract() {
    let Some(dir) = networks(&[]) else { return };
    let mut net = OnnxNetwork::load(&dir.join("mlp.onnx"), 7, 4, 1).unwrap();
    let expected: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("mlp.expected.json")).unwrap()).unwrap();
    let mut worst = 0.0f64;
    for (x, y) in expected["inputs"].as_array().unwrap().iter().zip(expected["outputs"].as_array().unwrap()) {
        let x: Vec<f64> = x.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let out = net.forward(&x).unwrap();
        for (a, b) in out.iter().zip(y.as_array().unwrap()) {
            worst = worst.max((a - b.as_f64().unwrap()).abs());
        }
    }
    eprintln!("max |onnx − numpy| = {worst:.2e}");
    assert!(worst < 1e-5, "{worst}");
    assert!(net.forward(&[0.0; 3]).unwrap_err().contains("expected 7"));

    let err = |file: &str, n_in, n_out| match OnnxNetwork::load(&dir.join(file), n_in, n_out, 1) {
        Err(e) => e,
        Ok(_) => panic!("{file} should violate the contract"),
    };
    let e = err("wrong_input_name.onnx", 7, 4);
    assert!(matches!(&e, OnnxError::Contract { what, actual, .. } if what == "inputs" && actual == "x"), "{e}");
    let e = err("wrong_input_dim.onnx", 7, 4).to_string();
    assert!(e.contains("wrong_input_dim.onnx") && e.contains("[batch, 7]") && e.contains("6"), "{e}");
    let e = err("wrong_output_dim.onnx", 7, 4).to_string();
    assert!(e.contains("output `action` dims") && e.contains("[batch, 4]") && e.contains("5"), "{e}");
    let e = err("mlp.onnx", 9, 4).to_string();
    assert!(e.contains("[batch, 9]"), "{e}");
    assert!(matches!(err("missing.onnx", 7, 4), OnnxError::File { .. }));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A two-network cascade from a manifest drives the environment; the child,
/// with no extra conditions (distance 0), has negligible confidence.
#[test]
fn manifest_cascade_drives_the_environment() {
    use csn_runtime::*;
    let model = skeleton::builtin::humanoid();
    let n_state = StateLayout::new(model.nbodies(), model.n_actuated(), 0).dim();
    let Some(dir) = networks(&["--csn".into(), n_state.to_string(), model.n_actuated().to_string()]) else { return };
    let mut loaded = csn_runtime::manifest::load_csn(&dir.join("csn.json"), &model, &[], 1).unwrap();
    assert_eq!(loaded.csn.len(), 2);
    let cfg = EnvConfig { actuation: Actuation::Torques, ..Default::default() };
    let mut env = Env::new(model.clone(), None, cfg, Domain::gait_only()).unwrap();
    env.reset(Conditions::healthy(0), 0.1).unwrap();
    for _ in 0..5 {
        let (out, decision) = env.step_csn(&mut loaded.csn, &loaded.domains).unwrap();
        assert_eq!(decision.alpha[0], 1.0);
        assert!(decision.alpha[1] < 1e-3, "α = {}", decision.alpha[1]);
        assert!(out.state.iter().all(|x| x.is_finite()));
    }
    // A manifest naming an unknown muscle or a missing child is a named error.
    let mut bad: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("csn.json")).unwrap()).unwrap();
    bad["networks"][1]["children"] = serde_json::json!(["nope"]);
    std::fs::write(dir.join("bad.json"), bad.to_string()).unwrap();
    let e = csn_runtime::manifest::load_csn(&dir.join("bad.json"), &model, &[], 1).err().unwrap();
    assert!(e.contains("bad.json") && e.contains("network 'child'") && e.contains("'nope'"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
