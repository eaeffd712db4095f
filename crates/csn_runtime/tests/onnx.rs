//! ONNX policies: outputs against numpy, contract violations named.
//! The networks are written by `gaitnet_train.make_test_networks` with the
//! project's virtual environment; the tests fail, saying what is missing, without
//! it or the ONNX Runtime library (`scripts/setup.sh` installs both).

use csn_runtime::Network;
use csn_runtime::onnx::{OnnxError, OnnxNetwork, runtime_available};
use std::path::PathBuf;
use std::process::Command;

fn networks(extra: &[String]) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let python = root.join(".venv/bin/python");
    assert!(
        python.exists(),
        "{} is absent: run scripts/setup.sh first",
        python.display()
    );
    if let Err(e) = runtime_available() {
        panic!("the ONNX Runtime library is not usable (scripts/setup.sh installs it): {e}");
    }
    let dir = std::env::temp_dir().join(format!(
        "gaitnet-onnx-test-{}-{}",
        std::process::id(),
        extra.len()
    ));
    let status = Command::new(&python)
        .current_dir(root.join("python_train"))
        .args(["-m", "gaitnet_train.make_test_networks"])
        .arg(&dir)
        .args(extra)
        .status()
        .expect("python runs");
    assert!(status.success(), "gaitnet_train.make_test_networks failed");
    dir
}

#[test]
fn onnx_policy_matches_numpy_and_checks_its_contract() {
    let dir = networks(&[]);
    let mut net = OnnxNetwork::load(&dir.join("mlp.onnx"), 7, 4, 1).unwrap();
    let expected: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("mlp.expected.json")).unwrap())
            .unwrap();
    let mut worst = 0.0f64;
    for (x, y) in expected["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(expected["outputs"].as_array().unwrap())
    {
        let x: Vec<f64> = x
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let out = net.forward(&x).unwrap();
        for (a, b) in out.iter().zip(y.as_array().unwrap()) {
            worst = worst.max((a - b.as_f64().unwrap()).abs());
        }
    }
    eprintln!("max |onnx − numpy| = {worst:.2e}");
    assert!(worst < 1e-5, "{worst}");
    assert!(
        net.forward(&[0.0; 3])
            .unwrap_err()
            .to_string()
            .contains("expected 7")
    );

    let err = |file: &str, n_in, n_out| match OnnxNetwork::load(&dir.join(file), n_in, n_out, 1) {
        Err(e) => e,
        Ok(_) => panic!("{file} should violate the contract"),
    };
    let e = err("wrong_input_name.onnx", 7, 4);
    assert!(
        matches!(&e, OnnxError::Contract { what, actual, .. } if what == "inputs" && actual == "x"),
        "{e}"
    );
    let e = err("wrong_input_dim.onnx", 7, 4).to_string();
    assert!(
        e.contains("wrong_input_dim.onnx") && e.contains("[batch, 7]") && e.contains("6"),
        "{e}"
    );
    let e = err("wrong_output_dim.onnx", 7, 4).to_string();
    assert!(
        e.contains("output `action` dims") && e.contains("[batch, 4]") && e.contains("5"),
        "{e}"
    );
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
    let dir = networks(&[
        "--csn".into(),
        n_state.to_string(),
        model.n_actuated().to_string(),
    ]);
    let mut loaded =
        csn_runtime::manifest::load_csn(&dir.join("csn.json"), &model, &[], 1).unwrap();
    assert_eq!(loaded.csn.len(), 2);
    let cfg = EnvConfig {
        actuation: Actuation::Torques,
        ..Default::default()
    };
    let mut env = Env::new(model.clone(), None, cfg, Domain::gait_only()).unwrap();
    env.reset(Conditions::healthy(0), 0.1).unwrap();
    for _ in 0..5 {
        let (out, decision) = env.step_csn(&mut loaded.csn, &loaded.domains).unwrap();
        assert_eq!(decision.alpha[0], 1.0);
        assert!(decision.alpha[1] < 1e-3, "α = {}", decision.alpha[1]);
        assert!(out.state.iter().all(|x| x.is_finite()));
    }
    // A manifest naming an unknown muscle or a missing child is a named error.
    let mut bad: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("csn.json")).unwrap()).unwrap();
    bad["networks"][1]["children"] = serde_json::json!(["nope"]);
    std::fs::write(dir.join("bad.json"), bad.to_string()).unwrap();
    let e = csn_runtime::manifest::load_csn(&dir.join("bad.json"), &model, &[], 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("bad.json") && e.contains("network 'child'") && e.contains("'nope'"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The network coordinator: a cascade whose muscle networks reproduce known
/// pre-sigmoid outputs sets exactly those activations (composed with the
/// decision's α); the contract and manifest errors name file, field and dims.
#[test]
fn muscle_networks_drive_the_environment() {
    use csn_runtime::*;
    let anatomy = anatomy::Anatomy::shipped().unwrap();
    let model = anatomy.skeleton.clone();
    let muscles = anatomy.muscles.clone();
    let names: Vec<String> = muscles.unit_names();
    let (n_state, n_act) = (
        StateLayout::new(model.nbodies(), model.n_actuated(), 0).dim(),
        model.n_actuated(),
    );
    let n_in = muscle_net::input_dim(&muscles);
    let args = [
        "--muscle".to_string(),
        n_state.to_string(),
        n_act.to_string(),
        n_in.to_string(),
        muscles.len().to_string(),
    ];
    let dir = networks(&args);
    let expected: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("muscle.expected.json")).unwrap())
            .unwrap();
    let pre = |k: &str| {
        expected[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect::<Vec<f64>>()
    };
    let (base, child) = (pre("base"), pre("child"));

    let manifest = dir.join("muscle_csn.json");
    let mut loaded = manifest::load_csn(&manifest, &model, &names, 1).unwrap();
    let nets = manifest::load_muscle_networks(&manifest, &muscles, 1).unwrap();
    assert_eq!(nets.len(), 2);
    let cfg = EnvConfig {
        coordinator: Coordinator::Network,
        pose_optimization: None,
        ..Default::default()
    };
    let mut env = Env::with_anatomy(anatomy, cfg, Domain::gait_only()).unwrap();
    env.reset(Conditions::healthy(names.len()), 0.1).unwrap();
    let e = env.step(&vec![0.0; n_act + 1]).unwrap_err().to_string();
    assert!(
        e.contains("network coordinator needs muscle networks"),
        "{e}"
    );
    env.set_muscle_networks(nets).unwrap();
    let q0 = env.state_qv().0.to_vec();
    for _ in 0..3 {
        let (out, decision) = env.step_csn(&mut loaded.csn, &loaded.domains).unwrap();
        assert!(out.terminated.is_none() && out.state.iter().all(|x| x.is_finite()));
        let want = csn::compose_activations(&[base.clone(), child.clone()], &decision.alpha);
        let worst = env
            .activations()
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "activations off the networks' by {worst}");
    }
    // The muscles were driven: the body moved, and the activations are the base network's (child α ≈ 0).
    assert!(
        env.state_qv()
            .0
            .iter()
            .zip(&q0)
            .any(|(a, b)| (a - b).abs() > 1e-4)
    );
    let sig = |z: f64| 1.0 / (1.0 + (-z).exp());
    assert!(
        env.activations()
            .iter()
            .zip(&base)
            .all(|(a, z)| (a - sig(*z)).abs() < 1e-3)
    );
    // DAgger labels: every kept problem is solved by the exact QP as well, while the network drives.
    env.record_coordination(Some(1));
    let (_, decision) = env.step_csn(&mut loaded.csn, &loaded.domains).unwrap();
    let samples = env.take_coordination_samples();
    assert_eq!(
        samples.len(),
        8,
        "16 simulation steps, a coordination every 2"
    );
    let want = csn::compose_activations(&[base.clone(), child.clone()], &decision.alpha);
    assert!(
        env.activations()
            .iter()
            .zip(&want)
            .all(|(a, b)| (a - b).abs() < 1e-6),
        "the network's activations drive"
    );
    let label = &samples[7].activations;
    assert!(label.iter().all(|a| (0.0..=1.0).contains(a)));
    assert!(
        label
            .iter()
            .zip(env.activations())
            .any(|(a, b)| (a - b).abs() > 1e-3),
        "the label is the QP's, not the network's"
    );

    // Contract errors name the file, the expected and the actual dims.
    let e = muscle_net::load(&dir.join("muscle_wrong_dim.onnx"), &muscles, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("muscle_wrong_dim.onnx")
            && e.contains("input `coordination` dims")
            && e.contains(&format!("[batch, {n_in}]"))
            && e.contains(&(n_in + 1).to_string()),
        "{e}"
    );
    let e = muscle_net::load(&dir.join("policy_base.onnx"), &muscles, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("policy_base.onnx")
            && e.contains("one input named `coordination`")
            && e.contains("obs"),
        "{e}"
    );
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
        f(&mut v);
        std::fs::write(dir.join("edited.json"), v.to_string()).unwrap();
        dir.join("edited.json")
    };
    let wrong = edit(&|v| v["networks"][1]["muscle"] = "muscle_wrong_dim.onnx".into());
    let e = manifest::load_muscle_networks(&wrong, &muscles, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("edited.json")
            && e.contains("network 'child'")
            && e.contains("muscle_wrong_dim.onnx")
            && e.contains(&format!("[batch, {n_in}]")),
        "{e}"
    );
    let narrow = edit(&|v| v["networks"][0]["muscle"] = "muscle_wrong_width.onnx".into());
    let e = manifest::load_muscle_networks(&narrow, &muscles, 1)
        .err()
        .unwrap()
        .to_string();
    let units = muscles.len();
    assert!(
        e.contains("network 'base'")
            && e.contains("output `pre_activation` dims")
            && e.contains(&format!("[batch, {units}]"))
            && e.contains(&(units - 1).to_string()),
        "{e}"
    );
    // A manifest naming a file that is not there: the error names the manifest, the network and the file.
    let missing = edit(&|v| v["networks"][1]["muscle"] = "gone.onnx".into());
    let e = manifest::load_muscle_networks(&missing, &muscles, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("edited.json") && e.contains("network 'child'") && e.contains("gone.onnx"),
        "{e}"
    );
    let missing = edit(&|v| v["networks"][0]["policy"] = "gone.onnx".into());
    let e = manifest::load_csn(&missing, &model, &names, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("edited.json") && e.contains("network 'base'") && e.contains("gone.onnx"),
        "{e}"
    );
    let v1 = edit(&|v| v["contract_version"] = 1.into());
    let e = manifest::load_csn(&v1, &model, &names, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("network 'base'") && e.contains("`muscle` needs contract_version 2"),
        "{e}"
    );
    let mixed = edit(&|v| drop(v["networks"][1].as_object_mut().unwrap().remove("muscle")));
    let e = manifest::load_csn(&mixed, &model, &names, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("network 'child': no field `muscle`") && e.contains("network 'base' has one"),
        "{e}"
    );
    // A policy-only manifest (version 1) still loads, and has no muscle networks.
    let plain = edit(&|v| {
        v["contract_version"] = 1.into();
        for n in v["networks"].as_array_mut().unwrap() {
            n.as_object_mut().unwrap().remove("muscle");
        }
    });
    assert_eq!(
        manifest::load_csn(&plain, &model, &names, 1)
            .unwrap()
            .csn
            .len(),
        2
    );
    let e = manifest::load_muscle_networks(&plain, &muscles, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("lists no muscle networks"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
