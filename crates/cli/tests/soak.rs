//! `gaitnet soak`, its short version: two minutes of episodes over the
//! shipped policy's domain and the presets, both coordinators, and the
//! domain's corners. No panic, no error, no non-finite state past the
//! environment's checks, every episode ended by its horizon or a named
//! termination, and memory settled.

use std::process::Command;

fn soak(args: &[&str], name: &str) -> serde_json::Value {
    let out = std::env::temp_dir().join(format!("gaitnet-soak-{name}-{}.json", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_gaitnet"))
        .arg("soak")
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let summary = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let _ = std::fs::remove_file(&out);
    summary
}

/// How an episode may end.
const NAMED_ENDINGS: [&str; 4] = ["horizon", "fall", "tilt", "instability"];

#[test]
fn two_minutes_of_episodes_end_only_by_horizon_or_a_named_termination() {
    let s = soak(&["--minutes", "2", "--seed", "7"], "short");
    assert_eq!(s["ended_by"], "time");
    for key in ["panics", "errors", "non_finite_states_propagated"] {
        assert_eq!(s[key], 0, "{key}: {}", s["problems"]);
    }
    let ended = s["episodes_ended_by"].as_object().unwrap();
    assert!(
        ended.keys().all(|k| NAMED_ENDINGS.contains(&k.as_str())),
        "{ended:?}"
    );
    assert_eq!(
        ended.values().map(|n| n.as_u64().unwrap()).sum::<u64>(),
        s["episodes"].as_u64().unwrap()
    );
    assert!(
        ended["horizon"].as_u64().unwrap() > 0,
        "some episodes walk to the horizon"
    );
    for c in ["qp", "network"] {
        assert!(
            s["by_coordinator"][c]["episodes"].as_u64().unwrap() > 0,
            "{c}"
        );
    }
    assert!(
        s["ended_by_condition"]
            .as_object()
            .unwrap()
            .keys()
            .any(|k| k.starts_with("preset "))
    );
    let growth = s["memory"]["growth_percent"].as_f64().unwrap();
    assert!(
        growth.abs() < 5.0,
        "resident memory grew {growth} %: {}",
        s["memory"]
    );
}

#[test]
fn every_corner_of_the_domain_ends_by_horizon_or_a_named_termination() {
    let s = soak(&["--corners", "--horizon", "3"], "corners");
    let rows = s["corners"].as_array().unwrap();
    // Ten body proportions at both ends and four gait corners, each with both coordinators.
    assert_eq!(rows.len(), (2 * 10 + 4) * 2);
    for r in rows {
        assert!(
            NAMED_ENDINGS.contains(&r["ended_by"].as_str().unwrap()),
            "{r}"
        );
    }
}
