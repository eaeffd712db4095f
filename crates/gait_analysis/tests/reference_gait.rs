//! The whole pipeline on the kinematic reference gait: what it was
//! generated with comes back out, and the exports parse.

use gait_analysis::angles::ClinicalRig;
use gait_analysis::norms::Norms;
use gait_analysis::playback::{PlaybackOptions, playback};
use gait_analysis::report::{analyse, write_report};
use gait_analysis::{Side, Trajectory};
use motion::reference_gait::{GaitParams, reference_cycle};
use skeleton::{Data, Model, forward_kinematics_positions};

fn setup() -> (Model, motion::reference_gait::ReferenceCycle, GaitParams) {
    let model = anatomy::Anatomy::shipped().unwrap().skeleton;
    let params = GaitParams::default();
    let cycle = reference_cycle(&model, &params).unwrap();
    (model, cycle, params)
}

/// Stance fraction of the left foot straight from the cycle's frames: frames whose lowest foot corner is within the contact height.
fn stance_from_frames(
    model: &Model,
    cycle: &motion::reference_gait::ReferenceCycle,
    height: f64,
) -> f64 {
    let rig = ClinicalRig::new(model).unwrap();
    let mut data = Data::new(model);
    let foot = rig.foot(Side::Left);
    let below = |mut b: usize| loop {
        if b == foot {
            return true;
        }
        match model.bodies[b].parent {
            Some(p) => b = p,
            None => return false,
        }
    };
    let on = cycle
        .frames
        .iter()
        .filter(|q| {
            forward_kinematics_positions(model, &mut data, q);
            data.contact
                .points
                .iter()
                .filter(|p| below(p.body))
                .any(|p| data.pose[p.body].point_to_parent(p.local).y <= height)
        })
        .count();
    100.0 * on as f64 / cycle.frames.len() as f64
}

#[test]
fn the_reference_gait_is_recovered_within_two_percent() {
    let (model, cycle, params) = setup();
    let options = PlaybackOptions::default();
    let t = playback(&model, &cycle, 6.0, options).unwrap();
    let a = analyse(&model, &t, &Norms::shipped().unwrap(), "reference gait").unwrap();
    let mean = |n: &str| a.spatiotemporal.get(n).unwrap().both.unwrap().mean;
    let within = |got: f64, want: f64, what: &str| {
        assert!(
            ((got - want) / want).abs() < 0.02,
            "{what}: {got} vs {want}"
        )
    };
    within(mean("stride_length"), params.stride_length, "stride");
    within(mean("cadence"), params.cadence, "cadence");
    within(
        mean("speed"),
        params.stride_length * params.cadence / 120.0,
        "speed",
    );
    within(
        mean("step_length"),
        params.stride_length / 2.0,
        "step length",
    );
    within(mean("step_time"), 60.0 / params.cadence, "step time");
    let stance = stance_from_frames(&model, &cycle, options.contact_height);
    within(mean("stance"), stance, "stance");
    assert!(a.cycles.iter().filter(|c| c.side == Side::Left).count() >= 4);
    // Symmetric by construction.
    assert!(
        a.spatiotemporal
            .get("step_length")
            .unwrap()
            .symmetry_index
            .unwrap()
            .abs()
            < 2.0
    );
    println!(
        "stride {:.4} m, cadence {:.2} /min, stance {:.2} % (frames: {stance:.2} %), GPS {:.2} deg",
        mean("stride_length"),
        mean("cadence"),
        mean("stance"),
        a.gps.overall
    );
}

#[test]
fn a_run_folder_round_trips_and_the_report_and_exports_are_written() {
    let (model, cycle, _) = setup();
    let t = playback(&model, &cycle, 3.0, PlaybackOptions::default()).unwrap();
    let dir = std::env::temp_dir().join(format!("gait-analysis-test-{}", std::process::id()));
    let run = dir.join("run");
    t.write(&model, &run).unwrap();
    let (back, model_back): (Trajectory, Model) = Trajectory::read(&run).unwrap();
    assert_eq!(back, t);
    assert_eq!(model_back.nq, model.nq);
    let norms = Norms::shipped().unwrap();
    let a = analyse(&model_back, &back, &norms, "run").unwrap();
    let out = dir.join("report");
    write_report(&a, &model_back, &back, &norms, &out).unwrap();
    for f in [
        "report.json",
        "spatiotemporal.csv",
        "kinematics.csv",
        "kinetics.csv",
        "events.csv",
        "index.html",
        "kinematics.png",
        "kinetics.png",
        "gps.png",
        "motion.bvh",
        "motion.glb",
        "kinematics.mot",
        "grf.sto",
        "angles.csv",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert!(json["gps"]["overall"].as_f64().unwrap() > 0.0);
    // BVH re-imported: same frame count, the poses back.
    let bvh = motion::bvh::Bvh::load(&out.join("motion.bvh")).unwrap();
    assert_eq!(bvh.frames().len(), t.len());
    let qs = motion::bvh::bvh_to_configurations(
        &model,
        &bvh,
        &motion::bvh::BvhMapping::same_names(&model, motion::bvh::CENTIMETRE),
    )
    .unwrap();
    let mut d = vec![0.0; model.nv];
    skeleton::difference(&model, &qs[7], &t.q[7], &mut d);
    assert!(d.iter().all(|x| x.abs() < 1e-4), "{d:?}");
    // glTF: one animation, a node per body, keys = frames.
    let (doc, buffers, _) = gltf::import(out.join("motion.glb")).unwrap();
    assert_eq!(doc.nodes().count(), model.nbodies());
    let anim = doc.animations().next().unwrap();
    assert_eq!(anim.channels().count(), 2 * model.nbodies());
    let ch = anim.channels().next().unwrap();
    let reader = ch.reader(|b| Some(&buffers[b.index()]));
    assert_eq!(reader.read_inputs().unwrap().count(), t.len());
    // OpenSim files parse with their headers.
    let grf = gait_analysis::opensim::read_storage(
        &std::fs::read_to_string(out.join("grf.sto")).unwrap(),
        "grf.sto",
    )
    .unwrap();
    assert_eq!(grf.rows.len(), t.len());
    assert!(grf.columns.contains(&"l_ground_force_vy".to_string()));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The playback-report figures of the shipped cycle's implied ground force
/// and joint curves (left and right side averaged where a figure is per side).
struct Figures {
    /// Largest vertical GRF in the first / second half of stance, % BW.
    peaks: [f64; 2],
    /// Smallest vertical GRF between the two peaks, % BW.
    valley: f64,
    /// Most negative (braking) and most positive (propulsion) fore-aft GRF, % BW.
    fore_aft: [f64; 2],
    /// Largest |medio-lateral GRF|, % BW, and its mean over single support (medial +).
    lateral: f64,
    lateral_mean: f64,
    /// Toe-off, % of the cycle.
    toe_off: f64,
    /// Root residual force, % BW RMS.
    residual: f64,
    /// Per normed kinematic variable (and side), the fraction of the cycle inside the normative mean ± 1 SD.
    inside_band: Vec<(String, f64)>,
}

impl Figures {
    /// The share of the cycle inside ±1 SD, averaged over the variables and sides.
    fn inside_mean(&self) -> f64 {
        self.inside_band.iter().map(|b| b.1).sum::<f64>() / self.inside_band.len() as f64
    }
}

fn figures(model: &Model, cycle: &motion::reference_gait::ReferenceCycle) -> Figures {
    let norms = Norms::shipped().unwrap();
    let t = playback(model, cycle, 10.0, PlaybackOptions::default()).unwrap();
    let a = analyse(model, &t, &norms, "reference gait").unwrap();
    let curve = |name: &str, side: Side| {
        a.kinetics
            .iter()
            .find(|c| c.name == name && c.side == side)
            .unwrap()
            .mean
            .clone()
    };
    let toe_off = a.toe_off_percent.values().sum::<f64>() / a.toe_off_percent.len() as f64;
    let (mut peaks, mut valley, mut fore_aft, mut lateral, mut lateral_mean) =
        ([0.0; 2], 0.0, [0.0; 2], 0.0f64, 0.0);
    for s in Side::BOTH {
        let to = a.toe_off_percent[s.name()].round() as usize;
        let vertical = curve("grf_vertical", s);
        let argmax = |r: std::ops::Range<usize>| {
            r.max_by(|&i, &j| vertical[i].total_cmp(&vertical[j]))
                .unwrap()
        };
        let (p1, p2) = (argmax(0..to / 2), argmax(to / 2..to));
        peaks[0] += 0.5 * vertical[p1];
        peaks[1] += 0.5 * vertical[p2];
        valley += 0.5
            * vertical[p1..=p2]
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min);
        let anterior = curve("grf_anterior", s);
        fore_aft[0] += 0.5 * anterior.iter().copied().fold(f64::INFINITY, f64::min);
        fore_aft[1] += 0.5 * anterior.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let medial = curve("grf_medial", s);
        lateral = lateral.max(medial.iter().fold(0.0f64, |m, x| m.max(x.abs())));
        // Single support: from the opposite toe-off (≈ 10 %) to the opposite initial contact (≈ 50 %).
        lateral_mean += 0.5 * medial[15..45].iter().sum::<f64>() / 30.0;
    }
    let mut inside_band = Vec::new();
    for c in &a.kinematics {
        let Some(band) = gait_analysis::angles::Variable::from_name(&c.name)
            .and_then(|v| norms.band(v, c.mean.len()))
        else {
            continue;
        };
        let inside = c
            .mean
            .iter()
            .zip(band.mean.iter().zip(&band.sd))
            .filter(|(x, (m, sd))| (*x - *m).abs() <= **sd)
            .count();
        inside_band.push((
            format!("{} {}", c.side.name(), c.name),
            inside as f64 / c.mean.len() as f64,
        ));
    }
    Figures {
        peaks,
        valley,
        fore_aft,
        lateral,
        lateral_mean,
        toe_off,
        residual: a.residual_force_rms,
        inside_band,
    }
}

/// The ground force the shipped (balanced) cycle's centre-of-mass motion
/// implies has the shape of healthy walking, and its joint curves spend at
/// least 90 % of the cycle inside the normative mean ± 1 SD band on average
/// over the normed variables and sides (the planted-root construction's
/// figures are printed beside it).
/// Bands: vertical peaks ≈ 1.1–1.2 BW and mid-stance trough ≈ 0.7–0.8 BW,
/// fore-aft ≈ ±0.2 BW, medio-lateral ≈ 0.05–0.1 BW (Winter 2009, Perry &
/// Burnfield 2010), toe-off ≈ 60–62 % (Perry & Burnfield 2010), each widened
/// by the spread between subjects and speeds (peaks 100–135, trough 60–92,
/// fore-aft within ±30, medio-lateral within 12 % BW, toe-off 57–64 %).
#[test]
fn the_implied_ground_force_has_the_human_shape() {
    let (model, balanced, _) = setup();
    let planted = reference_cycle(
        &model,
        &GaitParams {
            balance: None,
            ..Default::default()
        },
    )
    .unwrap();
    for (name, cycle) in [("planted-root", &planted), ("balanced", &balanced)] {
        let f = figures(&model, cycle);
        println!(
            "{name} reference gait playback: vertical GRF peaks {:.1} / {:.1} % BW, valley {:.1}, fore-aft {:.1} … {:+.1}, medio-lateral |max| {:.1} (single-support mean {:+.1}, medial +), toe-off {:.1} %, root residual {:.1} % BW RMS, joint curves inside ±1 SD: {:.1} % of the cycle on average",
            f.peaks[0],
            f.peaks[1],
            f.valley,
            f.fore_aft[0],
            f.fore_aft[1],
            f.lateral,
            f.lateral_mean,
            f.toe_off,
            f.residual,
            100.0 * f.inside_mean()
        );
        for (name, inside) in &f.inside_band {
            println!("  {name}: {:.0} % inside ±1 SD", 100.0 * inside);
        }
    }
    let f = figures(&model, &balanced);
    assert!(
        f.peaks.iter().all(|p| (100.0..=135.0).contains(p)),
        "vertical peaks {:?}",
        f.peaks
    );
    assert!((60.0..=92.0).contains(&f.valley), "valley {}", f.valley);
    assert!(
        f.fore_aft[0] < -5.0 && f.fore_aft[1] > 5.0 && f.fore_aft.iter().all(|x| x.abs() <= 30.0),
        "fore-aft {:?}",
        f.fore_aft
    );
    assert!(
        f.lateral <= 12.0 && f.lateral_mean > 0.0,
        "medio-lateral {} (mean {})",
        f.lateral,
        f.lateral_mean
    );
    assert!((57.0..=64.0).contains(&f.toe_off), "toe-off {}", f.toe_off);
    assert!(f.residual < 20.0, "root residual {}", f.residual);
    let inside = f.inside_mean();
    assert!(
        inside >= 0.9,
        "joint curves inside ±1 SD over {:.1} % of the cycle: {:?}",
        100.0 * inside,
        f.inside_band
    );
}
