//! Conversion of the MASS-XML GaitNet model and the comparison of the
//! shipped model against it. The GaitNet files (in `../shared`) are only a
//! yardstick: these tests are `#[ignore]`d (a clone without them lists them as
//! ignored), and `scripts/test.sh` runs them when the folder is present.

use anatomy::Anatomy;
use anatomy::analysis::{CAPACITY_ACTIONS, capacity, segment_masses};
use anatomy::format::Side;
use anatomy_builder::convert::convert_mass;
use std::path::PathBuf;

/// The GaitNet skeleton and muscle files (panics naming the folder when absent).
fn gaitnet_files() -> (PathBuf, PathBuf) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/anchors/gaitnet");
    let (s, m) = (dir.join("skeleton_v11.xml"), dir.join("muscle_v6.xml"));
    assert!(
        s.exists() && m.exists(),
        "the GaitNet files are not in {}: this test needs the shared reference folder",
        dir.display()
    );
    (s, m)
}

/// The converted file reloads to the same skeleton and the same muscle
/// paths and parameters (rest lengths, l_opt, l_s in metres) as the MASS files.
#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn conversion_round_trips() {
    let (s, m) = gaitnet_files();
    let file = convert_mass(&s, &m).unwrap();
    let text = file.to_json();
    let converted = Anatomy::parse(&text, "converted.json").unwrap();
    let skel = skeleton::mass_xml::load_mass_skeleton(&s, &Default::default()).unwrap();
    let original =
        muscle_sim::load_mass_muscles(&m, &skel, muscle_sim::MuscleOptions::default()).unwrap();
    assert_eq!(converted.muscles.len(), original.len());
    assert_eq!(
        (converted.skeleton.nq, converted.skeleton.nv),
        (skel.nq, skel.nv)
    );
    for (a, b) in converted.muscles.units().iter().zip(original.units()) {
        assert_eq!(a.name, b.name);
        for (x, y) in [
            (a.rest_length, b.rest_length),
            (a.l_opt, b.l_opt),
            (a.l_slack, b.l_slack),
            (a.f_max, b.f_max),
        ] {
            assert!(
                (x - y).abs() < 1e-9 * y.abs().max(1.0),
                "{}: {x} vs {y}",
                a.name
            );
        }
        assert_eq!(a.anchors.len(), b.anchors.len());
    }
    for (a, b) in converted.muscles.anchors().iter().zip(original.anchors()) {
        assert_eq!(
            (a.body, a.blend.map(|x| x.body)),
            (b.body, b.blend.map(|x| x.body))
        );
        assert!((a.local - b.local).length() < 1e-9);
    }
    eprintln!(
        "converted {} units, {} leg units",
        converted.muscles.len(),
        converted.leg_units().len()
    );
}

/// Prints the comparison report (masses, torque capacity) of the shipped model
/// against the GaitNet model, and checks the totals agree where they must.
#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn comparison_against_gaitnet() {
    let (s, m) = gaitnet_files();
    let ours = Anatomy::shipped().unwrap();
    let theirs = Anatomy::from_file(convert_mass(&s, &m).unwrap(), "GaitNet").unwrap();
    assert!(
        (ours.skeleton.total_mass() - theirs.skeleton.total_mass()).abs() < 0.01,
        "both are the 72.9 kg subject"
    );
    eprintln!("{:14} {:>9} {:>9}", "segment", "ours kg", "GaitNet");
    let theirs_masses = segment_masses(&theirs.skeleton);
    for (name, mass) in segment_masses(&ours.skeleton) {
        let t = theirs_masses
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(f64::NAN, |x| x.1);
        eprintln!("{name:14} {mass:9.2} {t:9.2}");
    }
    eprintln!(
        "{:24} {:>10} {:>10}",
        "peak torque (right)", "ours N·m", "GaitNet"
    );
    for action in CAPACITY_ACTIONS {
        let a = capacity(&ours, action, Side::Right, None, 30).unwrap();
        let b = capacity(&theirs, action, Side::Right, None, 30).unwrap();
        eprintln!("{action:24} {:10.1} {:10.1}", a.peak_nm, b.peak_nm);
        assert!(a.peak_nm > 0.0 && b.peak_nm > 0.0, "{action}");
    }
}

/// The fitness figures of `anatomy_builder::physiology` on the converted GaitNet
/// model (printed as a yardstick; its units have other names, so no moment
/// arms): the check runs on a foreign model and finds its leg units.
#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn fitness_figures_of_the_gaitnet_model() {
    let (s, m) = gaitnet_files();
    let converted = Anatomy::from_file(convert_mass(&s, &m).unwrap(), "converted.json").unwrap();
    let r = anatomy_builder::physiology::check(&converted).unwrap();
    for t in &r.torques {
        eprintln!(
            "GaitNet {:24} {:6.1} N·m at {:6.1}°",
            t.band.action, t.peak_nm, t.at_deg
        );
    }
    let (lo, hi) = r
        .fibres
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), f| {
            (lo.min(f.min), hi.max(f.max))
        });
    eprintln!(
        "GaitNet leg fibres {lo:.2}–{hi:.2} l_opt; {} figures outside their bands",
        r.failures().len()
    );
    assert_eq!(r.torques.len(), 6);
    assert!(r.moment_arms.iter().all(|a| a.mm.is_none()));
    assert_eq!(r.fibres.len(), converted.leg_units().len());
    assert!(r.fibres.len() > 100);
}
