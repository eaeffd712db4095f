//! `gaitnet bench` on a model that blows up reports an error, not a panic.

use std::process::Command;

#[test]
fn a_model_that_blows_up_is_reported_as_an_error() {
    // The shipped skeleton under a gravity no integrator survives.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/model.json"
    ))
    .unwrap();
    let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
    let obj = m.as_object_mut().unwrap();
    obj.retain(|k, _| ["format", "version", "gravity", "bodies"].contains(&k.as_str()));
    obj.insert("format".into(), "gaitnet-model".into());
    obj.insert("gravity".into(), serde_json::json!([0.0, -1e300, 0.0]));
    let path =
        std::env::temp_dir().join(format!("gaitnet-bench-blowup-{}.json", std::process::id()));
    std::fs::write(&path, m.to_string()).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args(["bench", "--rounds", "1", "--calls", "2", "--model"])
        .arg(&path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(
        !err.contains("panicked") && err.contains("non-finite"),
        "{err}"
    );
    let _ = std::fs::remove_file(&path);
}
