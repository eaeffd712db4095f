//! `gaitnet model check` on the shipped model and on bad input.

use std::process::Command;

fn gaitnet(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn check_reports_every_figure_as_json() {
    let out = gaitnet(&["model", "check", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let torques = v["peak_isometric_torques"].as_array().unwrap();
    assert_eq!(torques.len(), 6);
    assert!(
        torques.iter().any(
            |t| t["action"] == "ankle: plantarflexion" && t["anderson2007_band_nm"][1] == 168.0
        )
    );
    assert!(v["moment_arms"].as_array().unwrap().len() >= 20);
    let fibres = v["fibre_lengths"].as_array().unwrap();
    assert!(fibres.len() >= 140, "{} leg units", fibres.len());
    assert!(
        fibres.iter().all(|f| f["max"].as_f64().unwrap() <= 1.301),
        "fibre lengths of the shipped model stay below 1.3 l_opt"
    );
    assert!(v["passive_rom_ends"].as_array().unwrap().len() >= 6);
    assert!(
        v["passive_gait_cycle"]["max_nm"].as_f64().unwrap()
            < v["passive_gait_cycle"]["bound_nm"].as_f64().unwrap()
    );
    // ok agrees with the failure list.
    assert_eq!(
        v["ok"].as_bool().unwrap(),
        v["failures"].as_array().unwrap().is_empty()
    );
    let text = gaitnet(&["model", "check"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("Anderson et al. 2007") && text.contains("fit to walk:"),
        "{text}"
    );
}

#[test]
fn check_names_a_bad_file() {
    let path = std::env::temp_dir().join(format!("gaitnet-check-{}.json", std::process::id()));
    std::fs::write(&path, "{\"format\": \"nope\"}").unwrap();
    let out = gaitnet(&["model", "check", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains(path.to_str().unwrap()),
        "{err}"
    );
    let _ = std::fs::remove_file(&path);
}
