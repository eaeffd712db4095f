//! The whole pipeline on the kinematic reference gait: what it was
//! generated with comes back out, and the exports parse.

use gait_analysis::angles::ClinicalRig;
use gait_analysis::norms::Norms;
use gait_analysis::playback::{PlaybackOptions, playback};
use gait_analysis::report::{analyse, write_report};
use gait_analysis::{Side, Trajectory};
use skeleton::reference_gait::{GaitParams, reference_cycle};
use skeleton::{Data, Model, forward_kinematics_positions};

fn setup() -> (Model, skeleton::reference_gait::ReferenceCycle, GaitParams) {
    let model = anatomy::Anatomy::shipped().unwrap().skeleton;
    let params = GaitParams::default();
    let cycle = reference_cycle(&model, &params).unwrap();
    (model, cycle, params)
}

/// Stance fraction of the left foot straight from the cycle's frames: frames whose lowest foot corner is within the contact height.
fn stance_from_frames(model: &Model, cycle: &skeleton::reference_gait::ReferenceCycle, height: f64) -> f64 {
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
            data.contact.points.iter().filter(|p| below(p.body)).any(|p| data.pose[p.body].point_to_parent(p.local).y <= height)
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
    let within = |got: f64, want: f64, what: &str| assert!(((got - want) / want).abs() < 0.02, "{what}: {got} vs {want}");
    within(mean("stride_length"), params.stride_length, "stride");
    within(mean("cadence"), params.cadence, "cadence");
    within(mean("speed"), params.stride_length * params.cadence / 120.0, "speed");
    within(mean("step_length"), params.stride_length / 2.0, "step length");
    within(mean("step_time"), 60.0 / params.cadence, "step time");
    let stance = stance_from_frames(&model, &cycle, options.contact_height);
    within(mean("stance"), stance, "stance");
    assert!(a.cycles.iter().filter(|c| c.side == Side::Left).count() >= 4);
    // Symmetric by construction.
    assert!(a.spatiotemporal.get("step_length").unwrap().symmetry_index.unwrap().abs() < 2.0);
    println!("stride {:.4} m, cadence {:.2} /min, stance {:.2} % (frames: {stance:.2} %), GPS {:.2} deg", mean("stride_length"), mean("cadence"), mean("stance"), a.gps.overall);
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
    for f in ["report.json", "spatiotemporal.csv", "kinematics.csv", "kinetics.csv", "events.csv", "index.html", "kinematics.png", "kinetics.png", "gps.png", "motion.bvh", "motion.glb", "kinematics.mot", "grf.sto", "angles.csv"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert!(json["gps"]["overall"].as_f64().unwrap() > 0.0);
    // BVH re-imported: same frame count, the poses back.
    let bvh = skeleton::bvh::Bvh::load(&out.join("motion.bvh")).unwrap();
    assert_eq!(bvh.frames().len(), t.len());
    let qs = skeleton::bvh::bvh_to_configurations(&model, &bvh, &skeleton::bvh::BvhMapping::same_names(&model, skeleton::bvh::CENTIMETRE)).unwrap();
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
    let grf = gait_analysis::opensim::read_storage(&std::fs::read_to_string(out.join("grf.sto")).unwrap(), "grf.sto").unwrap();
    assert_eq!(grf.rows.len(), t.len());
    assert!(grf.columns.contains(&"l_ground_force_vy".to_string()));
    let _ = std::fs::remove_dir_all(&dir);
}
