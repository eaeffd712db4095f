//! The MASS-XML muscle importer: the GaitNet file, and broken files.

use super::common::*;
use muscle_sim::{MuscleError, MuscleOptions};
use std::path::PathBuf;

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn gaitnet_muscles_load() {
    let (skel, muscles) = gaitnet(MuscleOptions::default());
    assert_eq!(muscles.len(), 304);
    let lengths = lengths_at(&skel, &muscles, &skel.neutral());
    for (u, l) in muscles.units().iter().zip(&lengths) {
        assert!(
            u.rest_length > 0.0,
            "unit {} has rest length {}",
            u.name,
            u.rest_length
        );
        // The anchors reproduce the file's waypoints at the zero pose.
        assert!(
            (l - u.rest_length).abs() < 1e-12 * u.rest_length,
            "unit {}: {l} vs {}",
            u.name,
            u.rest_length
        );
        let twin = &muscles.units()[u
            .twin
            .unwrap_or_else(|| panic!("unit {} has no twin", u.name))];
        assert_eq!(twin.f_max, u.f_max);
        assert!(
            u.anchors.len() >= 2
                && !muscles
                    .related_dofs(muscles.unit_index(&u.name).unwrap())
                    .is_empty()
        );
    }
    let blended = muscles
        .anchors()
        .iter()
        .filter(|a| a.blend.is_some())
        .count();
    eprintln!(
        "GaitNet muscles: {} units, {} anchors ({blended} blended), {} related DoFs",
        muscles.len(),
        muscles.anchors().len(),
        muscles.total_related_dofs()
    );
}

/// A scratch directory for broken files, unique to this process.
fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("muscle_sim_xml_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const GOOD_UNIT: &str = r#"  <Unit name="R_Test" f0="500" lm="0.9" lt="0.1" pen_angle="0.0" lmax="-0.1">
    <Waypoint body="Pelvis" p="-0.07 0.99 0.06"/>
    <Waypoint body="FemurR" p="-0.08 0.80 0.03"/>
  </Unit>"#;

/// Writes `<Muscle>` + a good unit + `unit`, loads it against the built-in humanoid.
fn load(name: &str, body: &str) -> (String, Result<muscle_sim::MuscleModel, MuscleError>) {
    let path = scratch().join(name);
    std::fs::write(&path, format!("<Muscle>\n{GOOD_UNIT}\n{body}\n</Muscle>\n")).unwrap();
    let skel = skeleton::builtin::humanoid();
    (
        path.display().to_string(),
        muscle_sim::load_mass_muscles(&path, &skel, MuscleOptions::default()),
    )
}

fn expect_invalid(
    name: &str,
    body: &str,
    line: u32,
    element: &str,
    attribute: &str,
    message: &str,
) {
    let (file, r) = load(name, body);
    let e = r.expect_err("the file is broken");
    match &e {
        MuscleError::Invalid {
            file: f,
            line: l,
            element: el,
            attribute: a,
            message: m,
        } => {
            assert_eq!(f, &file);
            assert_eq!(*l, Some(line), "{e}");
            assert!(
                el.contains(element),
                "element '{el}' should mention '{element}'"
            );
            assert_eq!(a, attribute, "{e}");
            assert!(
                m.contains(message),
                "message '{m}' should contain '{message}'"
            );
        }
        other => panic!("expected an invalid-value error, got {other:?}"),
    }
    let text = e.to_string();
    assert!(text.starts_with(&format!("{file}:{line}: ")), "{text}");
}

#[test]
fn broken_files_give_named_errors() {
    let good = "";
    // The good unit alone loads.
    let (_, r) = load("good.xml", good);
    assert_eq!(r.unwrap().len(), 1);
    let wp = |body: &str, p: &str| format!(r#"    <Waypoint body="{body}" p="{p}"/>"#);
    let unit = |attrs: &str, wps: &[String]| {
        format!(
            "  <Unit name=\"R_Bad\" {attrs}>\n{}\n  </Unit>",
            wps.join("\n")
        )
    };
    let ok = r#"f0="400" lm="1.0" lt="0.1""#;
    let two = [
        wp("Pelvis", "-0.06 0.92 -0.07"),
        wp("TibiaR", "-0.095 0.43 -0.035"),
    ];
    // Lines: 1 <Muscle>, 2–5 good unit, 6 bad unit, 7 first waypoint, 8 second.
    expect_invalid(
        "unknown_body.xml",
        &unit(ok, &[two[0].clone(), wp("Nope", "0 0.5 0")]),
        8,
        "Unit 'R_Bad' / Waypoint #2",
        "body",
        "unknown body 'Nope'",
    );
    expect_invalid(
        "nan_f0.xml",
        &unit(r#"f0="strong" lm="1.0" lt="0.1""#, &two),
        6,
        "Unit 'R_Bad'",
        "f0",
        "'strong' is not a number",
    );
    expect_invalid(
        "negative_f0.xml",
        &unit(r#"f0="-5" lm="1.0" lt="0.1""#, &two),
        6,
        "Unit 'R_Bad'",
        "f0",
        "got -5",
    );
    expect_invalid(
        "one_waypoint.xml",
        &unit(ok, &two[..1]),
        6,
        "Unit 'R_Bad'",
        "Waypoint",
        "at least 2 waypoints, got 1",
    );
    expect_invalid(
        "missing_lm.xml",
        &unit(r#"f0="400" lt="0.1""#, &two),
        6,
        "Unit 'R_Bad'",
        "lm",
        "missing attribute",
    );
    expect_invalid(
        "short_p.xml",
        &unit(ok, &[two[0].clone(), wp("TibiaR", "0.1 0.2")]),
        8,
        "Waypoint #2",
        "p",
        "expected 3 finite numbers",
    );
    expect_invalid(
        "coincident.xml",
        &unit(ok, &[two[0].clone(), two[0].clone()]),
        8,
        "Waypoint #2",
        "p",
        "coincides with waypoint #1",
    );
    expect_invalid(
        "negative_lt.xml",
        &unit(r#"f0="400" lm="1.0" lt="-0.2""#, &two),
        6,
        "Unit 'R_Bad'",
        "lt",
        "got -0.2",
    );
    expect_invalid(
        "bad_type1.xml",
        &unit(r#"f0="400" lm="1.0" lt="0.1" type1_fraction="1.5""#, &two),
        6,
        "Unit 'R_Bad'",
        "type1_fraction",
        "got 1.5",
    );
    expect_invalid(
        "one_body.xml",
        &unit(
            ok,
            &[wp("TibiaR", "-0.09 0.4 0"), wp("TibiaR", "-0.09 0.2 0")],
        ),
        6,
        "Unit 'R_Bad'",
        "Waypoint",
        "spans no joint",
    );
    expect_invalid(
        "duplicate.xml",
        GOOD_UNIT,
        6,
        "Unit 'R_Test'",
        "name",
        "duplicate unit name",
    );
    expect_invalid(
        "stray.xml",
        "  <Tendon/>",
        6,
        "<Tendon>",
        "",
        "unexpected element",
    );
    // Not XML at all, and a missing file.
    let (file, r) = load("not_xml.xml", "<Unit name=\"x\"");
    match r {
        Err(MuscleError::File { file: f, message }) => {
            assert!(f == file && message.contains("XML error"), "{message}")
        }
        other => panic!("expected a file error, got {other:?}"),
    }
    let skel = skeleton::builtin::humanoid();
    let missing = scratch().join("does_not_exist.xml");
    match muscle_sim::load_mass_muscles(&missing, &skel, MuscleOptions::default()) {
        Err(MuscleError::File { message, .. }) => assert!(message.contains("cannot read")),
        other => panic!("expected a file error, got {other:?}"),
    }
    let path = scratch().join("wrong_root.xml");
    std::fs::write(&path, "<Skeleton/>").unwrap();
    assert!(matches!(
        muscle_sim::load_mass_muscles(&path, &skel, MuscleOptions::default()),
        Err(MuscleError::Invalid { line: Some(1), .. })
    ));
}

/// The GaitNet-compatible law on the GaitNet files behaves as the original
/// code (`core/Muscle.cpp`): at random poses, including ones that stretch
/// fibres far past 1.5 optimal lengths, every unit's force is
/// `f0 (a fA(x) + fP(x))` with `x = (L/L0 − lt)/lm`, the Gaussian of width
/// 0.45 and the uncapped exponential with k_pe = 5.5, e_mo = 0.3, evaluated
/// here from the path lengths alone, independently of the force law.
#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn gaitnet_law_reproduces_the_original_forces() {
    let (skel, muscles) = gaitnet(MuscleOptions::default());
    let mut rng = skeleton::SplitMix64::new(16);
    let original = |x: f64, a: f64, f0: f64| {
        let fa = (-(x - 1.0) * (x - 1.0) / 0.45).exp();
        let fp = if x < 1.0 {
            0.0
        } else {
            ((5.5 * (x - 1.0) / 0.3).exp() - 1.0) / (5.5f64.exp() - 1.0)
        };
        f0 * (a * fa + fp)
    };
    let (mut far, mut checked) = (0, 0);
    for _ in 0..20 {
        let q = skeleton::random_configuration(&skel, &mut rng, 1.2);
        let a = activations(&mut rng, muscles.len(), 0.0, 1.0);
        let mut md = muscle_sim::MuscleData::new(&muscles);
        let mut sd = skeleton::Data::new(&skel);
        muscle_sim::update(&muscles, &mut md, &mut sd, &q, &vec![0.0; skel.nv], &a).unwrap();
        let lengths = lengths_at(&skel, &muscles, &q);
        for (m, u) in muscles.units().iter().enumerate() {
            let (lm, lt) = (u.l_opt / u.rest_length, u.l_slack / u.rest_length);
            let x = (lengths[m] / u.rest_length - lt) / lm;
            let expected = original(x, a[m], u.f_max);
            let f = &md.fiber_states()[m];
            let got = a[m] * f.active_force + f.passive_force;
            assert!(
                (got - expected).abs() <= 1e-9 * expected.abs().max(1.0),
                "{} at x = {x}: {got} vs {expected}",
                u.name
            );
            far += usize::from(x > 1.5);
            checked += 1;
        }
    }
    eprintln!("{checked} unit forces checked, {far} with x > 1.5");
    assert!(
        far > 20,
        "the poses must reach the region a passive cap would change ({far} units beyond 1.5)"
    );
}
