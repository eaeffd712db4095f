//! The MASS-XML skeleton importer and the project's JSON model format.

mod common;
use common::*;
use skeleton::mass_xml::parse_mass_skeleton;
use skeleton::*;

#[test]
#[ignore = "needs ../shared/anchors/gaitnet"]
fn gaitnet_skeleton_loads() {
    let model = gaitnet_model();
    assert_eq!(model.nbodies(), 23);
    assert_eq!(model.nq, 71);
    assert_eq!(model.nv, 56);
    assert_eq!(model.n_actuated(), 50);
    assert!(
        (model.total_mass() - 72.9).abs() < 1e-9,
        "mass {}",
        model.total_mass()
    );
    // The neutral configuration reproduces the file's zero pose.
    let mut data = Data::new(&model);
    forward_kinematics_positions(&model, &mut data, &model.neutral());
    let femur = model.body_index("FemurR").unwrap();
    assert!((data.pose[femur].pos - glam::DVec3::new(-0.0903, 0.9337, -0.0116)).length() < 1e-12);
    // Gains: kv = √(2 kp); Spine has no kp attribute and takes the default 200.
    let spine = &model.bodies[model.body_index("Spine").unwrap()];
    assert_eq!(model.dofs.kp[spine.idx_v], 200.0);
    assert!((model.dofs.kv[femur_dof(&model)] - (2.0f64 * 250.0).sqrt()).abs() < 1e-12);
    // Six contact boxes on the feet.
    let boxes: usize = model.bodies.iter().map(|b| b.contact_boxes.len()).sum();
    assert_eq!(boxes, 6);
}

fn femur_dof(model: &Model) -> usize {
    model.bodies[model.body_index("FemurR").unwrap()].idx_v
}

#[test]
fn json_round_trip_preserves_the_model() {
    let model = builtin::humanoid();
    let text = ModelFile::from_model(&model).to_json();
    let back = ModelFile::parse(&text, "mem.json")
        .unwrap()
        .to_model("mem.json")
        .unwrap();
    assert_eq!(back.nv, model.nv);
    let mut rng = SplitMix64::new(1);
    let (mut d1, mut d2) = (Data::new(&model), Data::new(&back));
    let q = random_configuration(&model, &mut rng, 1.0);
    let v = random_vector(&mut rng, model.nv, 1.0);
    let tau = random_vector(&mut rng, model.nv, 10.0);
    let a1 = aba(&model, &mut d1, &q, &v, &tau, None).to_vec();
    let a2 = aba(&back, &mut d2, &q, &v, &tau, None).to_vec();
    assert!(rel_err(&a1, &a2) < 1e-12);
}

const GOOD: &str = r#"<Skeleton name="T">
  <Node name="Root" parent="None">
    <Body type="Box" mass="8.0" size="0.2 0.1 0.1" contact="Off">
      <Transformation linear="1 0 0 0 1 0 0 0 1" translation="0 1 0"/>
    </Body>
    <Joint type="Free">
      <Transformation linear="1 0 0 0 1 0 0 0 1" translation="0 1 0"/>
    </Joint>
  </Node>
  <Node name="Leg" parent="Root">
    <Body type="Box" mass="3.0" size="0.1 0.4 0.1" contact="On">
      <Transformation linear="1 0 0 0 1 0 0 0 1" translation="0 0.7 0"/>
    </Body>
    <Joint type="Revolute" axis="1 0 0" lower="-1" upper="1" kp="100">
      <Transformation linear="1 0 0 0 1 0 0 0 1" translation="0 0.9 0"/>
    </Joint>
  </Node>
</Skeleton>"#;

fn err(text: &str) -> String {
    parse_mass_skeleton(text, "broken.xml", &Default::default())
        .expect_err("must fail")
        .to_string()
}

#[test]
fn small_file_loads() {
    let m = parse_mass_skeleton(GOOD, "good.xml", &Default::default()).unwrap();
    assert_eq!((m.nq, m.nv, m.nbodies()), (8, 7, 2));
    assert_eq!(m.dofs.damping[6], 0.4);
}

#[test]
fn broken_files_give_named_errors() {
    let cases = [
        (
            GOOD.replace("mass=\"3.0\"", "mass=\"-3\""),
            ["broken.xml", "Node 'Leg' / Body", "mass", "-3"].as_slice(),
        ),
        (
            GOOD.replace("mass=\"3.0\"", "mass=\"abc\""),
            &["Node 'Leg' / Body", "mass", "'abc'"],
        ),
        (
            GOOD.replace("parent=\"Root\"", "parent=\"Nope\""),
            &["Node 'Leg'", "parent", "Nope"],
        ),
        (
            GOOD.replace("type=\"Revolute\"", "type=\"Planar\""),
            &["Node 'Leg' / Joint", "type", "Planar"],
        ),
        (
            GOOD.replace("axis=\"1 0 0\" ", ""),
            &["Node 'Leg' / Joint", "axis", "missing"],
        ),
        (
            GOOD.replace("translation=\"0 0.7 0\"", "translation=\"0 0.7\""),
            &["Transformation", "translation", "expected 3"],
        ),
        (
            GOOD.replace(
                "linear=\"1 0 0 0 1 0 0 0 1\" translation=\"0 0.9 0\"",
                "linear=\"1 0 0 0 0 0 0 0 1\" translation=\"0 0.9 0\"",
            ),
            &["Transformation", "linear", "singular"],
        ),
        (
            GOOD.replace("kp=\"100\"", "kp=\"100 3\""),
            &["Joint", "kp", "expected 1 or 1"],
        ),
        (
            GOOD.replace("lower=\"-1\"", "lower=\"2\""),
            &["Leg", "lower", "lower 2 > upper 1"],
        ),
        (
            GOOD.replace("</Skeleton>", ""),
            &["broken.xml", "XML error"],
        ),
        (
            GOOD.replace("<Skeleton name=\"T\">", "<Skelet name=\"T\">")
                .replace("</Skeleton>", "</Skelet>"),
            &["<Skelet>", "root element"],
        ),
    ];
    for (text, needles) in cases {
        let e = err(&text);
        for n in needles {
            assert!(e.contains(n), "error `{e}` lacks `{n}`");
        }
    }
}

#[test]
fn bad_json_gives_named_errors() {
    let model = builtin::humanoid();
    let good = ModelFile::from_model(&model).to_json();
    let e = ModelFile::parse(&good.replacen("\"mass\": ", "\"mas\": ", 1), "m.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("m.json") && e.contains("mas"), "{e}");
    let bad_mass = good.replacen("\"mass\": 8.", "\"mass\": -8.", 1);
    let e = ModelFile::parse(&bad_mass, "m.json")
        .unwrap()
        .to_model("m.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("body 'Pelvis'") && e.contains("mass") && e.contains("-8"),
        "{e}"
    );
    let e = ModelFile::parse(&good.replace("\"version\": 1", "\"version\": 9"), "m.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("version") && e.contains('9'), "{e}");
}
