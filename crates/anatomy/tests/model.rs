//! The shipped model file: up to date with its generator, its counts, load
//! time, left/right symmetry, and load errors that name file, entry and field.

use anatomy::format::Side;
use anatomy::{Anatomy, shipped_model_path};
use anatomy_builder::generator;

#[test]
fn shipped_file_is_what_the_generator_writes() {
    let shipped =
        std::fs::read_to_string(shipped_model_path()).expect("assets/model.json is present");
    let generated = generator::generate()
        .expect("the generator tables are valid")
        .to_json();
    assert!(
        shipped == generated,
        "assets/model.json is stale: run `cargo run -p anatomy_builder --example write_model`"
    );
}

#[test]
fn counts_mass_height_and_structure() {
    let a = Anatomy::shipped().unwrap();
    let s = &a.skeleton;
    assert_eq!((s.nbodies(), s.nq, s.nv), (23, 71, 56));
    assert!(
        (s.total_mass() - 72.9).abs() < 1e-9,
        "mass {}",
        s.total_mass()
    );
    assert!((a.height() - 1.687).abs() < 1e-6, "height {}", a.height());
    let n = a.muscles.len();
    let legs = a.leg_units().len();
    eprintln!("{n} MTUs, {legs} in the legs");
    assert!(n >= 290, "{n} MTUs");
    assert!(legs >= 140, "{legs} leg MTUs");
    // Strict L/R pairs: every unit has its twin, named with the other prefix.
    for (m, u) in a.muscles.units().iter().enumerate() {
        let t = u.twin.unwrap_or_else(|| panic!("{} has no twin", u.name));
        assert_eq!(a.muscles.units()[t].twin, Some(m));
        assert_ne!(a.units[m].side, Side::Midline);
        assert_ne!(a.units[m].side, a.units[t].side);
        assert!(
            !a.units[m].functions.is_empty(),
            "{} has no function annotation",
            u.name
        );
        assert!(!a.units[m].source.is_empty());
    }
    // Every muscle the issue lists is present on both sides.
    let required = [
        "gluteus maximus",
        "gluteus medius",
        "gluteus minimus",
        "iliacus",
        "psoas major",
        "tensor fasciae latae",
        "sartorius",
        "adductor longus",
        "adductor brevis",
        "adductor magnus",
        "gracilis",
        "pectineus",
        "piriformis",
        "gemellus superior",
        "gemellus inferior",
        "obturator internus",
        "obturator externus",
        "quadratus femoris",
        "rectus femoris",
        "vastus lateralis",
        "vastus medialis",
        "vastus intermedius",
        "semimembranosus",
        "semitendinosus",
        "biceps femoris long head",
        "biceps femoris short head",
        "popliteus",
        "gastrocnemius medial head",
        "gastrocnemius lateral head",
        "soleus",
        "tibialis anterior",
        "tibialis posterior",
        "peroneus longus",
        "peroneus brevis",
        "peroneus tertius",
        "extensor digitorum longus",
        "extensor hallucis longus",
        "flexor digitorum longus",
        "flexor hallucis longus",
        "rectus abdominis",
        "external oblique",
        "internal oblique",
        "iliocostalis lumborum",
        "longissimus thoracis",
        "multifidus",
        "quadratus lumborum",
        "sternocleidomastoid",
        "splenius capitis",
        "trapezius",
        "serratus anterior",
        "deltoid middle",
        "supraspinatus",
        "biceps brachii",
        "triceps brachii",
        "brachialis",
    ];
    for r in required {
        for side in [Side::Left, Side::Right] {
            assert!(
                a.units.iter().any(|u| u.muscle == r && u.side == side),
                "missing {r} ({side:?})"
            );
        }
    }
    // Several lines each for the multi-line muscles.
    for (r, lines) in [
        ("gluteus maximus", 6),
        ("gluteus medius", 3),
        ("gluteus minimus", 3),
        ("adductor magnus", 4),
        ("soleus", 3),
    ] {
        let k = a
            .units
            .iter()
            .filter(|u| u.muscle == r && u.side == Side::Right)
            .count();
        assert_eq!(k, lines, "{r}");
    }
}

/// Every paired quantity mirrors exactly: parameters, and the waypoints under x → −x.
#[test]
fn left_right_symmetry() {
    let a = Anatomy::shipped().unwrap();
    let units = a.muscles.units();
    for (m, u) in units.iter().enumerate() {
        let t = &units[u.twin.unwrap()];
        let rel = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(1.0);
        assert!(
            rel(u.f_max, t.f_max)
                && rel(u.l_opt, t.l_opt)
                && rel(u.l_slack, t.l_slack)
                && rel(u.rest_length, t.rest_length),
            "{}",
            u.name
        );
        assert_eq!(u.pennation, t.pennation);
        let (wa, wb) = (&a.specs[m].waypoints, &a.specs[u.twin.unwrap()].waypoints);
        assert_eq!(wa.len(), wb.len());
        for (p, q) in wa.iter().zip(wb) {
            assert!(
                (p.position.x + q.position.x).abs() < 1e-12
                    && (p.position.y - q.position.y).abs() < 1e-12
                    && (p.position.z - q.position.z).abs() < 1e-12,
                "{}",
                u.name
            );
            assert_eq!(
                skeleton::mirror::twin_name(&p.body).unwrap_or_else(|| p.body.clone()),
                q.body
            );
        }
        let (wa, wb) = (&a.specs[m].wrap, &a.specs[u.twin.unwrap()].wrap);
        assert_eq!(wa.is_some(), wb.is_some(), "{}", u.name);
        if let (Some(p), Some(q)) = (wa, wb) {
            let mirrored = |v: glam::DVec3, w: glam::DVec3| {
                (v.x + w.x).abs() < 1e-12 && (v.y - w.y).abs() < 1e-12 && (v.z - w.z).abs() < 1e-12
            };
            assert!(
                mirrored(p.centre, q.centre)
                    && mirrored(p.axis, q.axis)
                    && mirrored(p.side, q.side)
                    && p.radius == q.radius
                    && p.after_waypoint == q.after_waypoint,
                "{}",
                u.name
            );
        }
    }
}

fn shipped_text() -> String {
    std::fs::read_to_string(shipped_model_path()).unwrap()
}

fn error_of(text: &str) -> String {
    Anatomy::parse(text, "bad.json")
        .expect_err("the file must be rejected")
        .to_string()
}

#[test]
fn errors_name_file_entry_and_field() {
    let text = shipped_text();
    let first = "\"name\": \"R_gluteus_maximus_1\"";
    assert!(text.contains(first));
    // A bad force.
    let bad = text.replacen("\"f_max_n\": ", "\"f_max_n\": -", 1);
    let e = error_of(&bad);
    assert!(
        e.contains("bad.json")
            && e.contains("muscle 'R_gluteus_maximus_1'")
            && e.contains("f_max_n"),
        "{e}"
    );
    // An unknown body in a waypoint.
    let bad = text.replacen("\"body\": \"FemurR\"", "\"body\": \"Femur\"", 1);
    let e = error_of(&bad);
    assert!(
        e.contains("bad.json")
            && e.contains("muscle 'R_gluteus_maximus_1'")
            && e.contains("waypoints[2].body")
            && e.contains("'Femur'"),
        "{e}"
    );
    // A misspelt function.
    let bad = text.replacen("\"hip: extension [-103, 34]\"", "\"hip: extention\"", 1);
    let e = error_of(&bad);
    assert!(
        e.contains("functions[0]") && e.contains("unknown action 'extention'"),
        "{e}"
    );
    // A side that contradicts the name.
    let bad = text.replacen("\"side\": \"right\"", "\"side\": \"left\"", 1);
    let e = error_of(&bad);
    assert!(e.contains("field `side`"), "{e}");
    // A function of a joint the unit does not cross.
    let bad = text.replacen("\"hip: extension [-103, 34]\"", "\"knee: flexion\"", 1);
    let e = error_of(&bad);
    assert!(
        e.contains("functions[0]") && e.contains("does not cross"),
        "{e}"
    );
    // A skeleton error names the body.
    let bad = text.replacen("\"mass\": ", "\"mass\": -", 1);
    let e = error_of(&bad);
    assert!(
        e.contains("bad.json") && e.contains("body 'Pelvis'") && e.contains("mass"),
        "{e}"
    );
    // Unknown fields and wrong versions.
    let e = error_of(&text.replacen("\"muscle\": ", "\"musle\": ", 1));
    assert!(
        e.contains("bad.json") && e.contains("unknown field `musle`"),
        "{e}"
    );
    let e = error_of(&text.replacen("\"version\": 1", "\"version\": 7", 1));
    assert!(
        e.contains("field `version`") && e.contains("unsupported version 7"),
        "{e}"
    );
    let e = Anatomy::load(std::path::Path::new("/nonexistent/model.json"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/nonexistent/model.json") && e.contains("cannot read"),
        "{e}"
    );
    // The shipped file's physiological law: its constants checked by name.
    let e = error_of(&text.replacen(
        "\"passive_cap_beyond\": 1.5",
        "\"passive_cap_beyond\": 0.9",
        1,
    ));
    assert!(
        e.contains("bad.json")
            && e.contains("physiological_law.passive_cap_beyond")
            && e.contains("0.9"),
        "{e}"
    );
    let e = error_of(&text.replacen("\"stiffness\": 35.0", "\"stiffness\": 0.0", 1));
    assert!(
        e.contains("bad.json")
            && e.contains("physiological_law.elastic_tendon.stiffness")
            && e.contains("got 0"),
        "{e}"
    );
    // The GaitNet-compatible law's curves instead: exclusive with the physiological law, checked by name.
    let curves = "\"force_length_curves\": { \"active_width\": 0.45, \"passive_shape\": SHAPE, \"passive_strain_at_f_max\": 0.6, \"passive_cap_beyond\": 1.5 },";
    let both = text.replacen(
        "\"bodies\": ",
        &format!("{}\n  \"bodies\": ", curves.replace("SHAPE", "4.0")),
        1,
    );
    let e = error_of(&both);
    assert!(
        e.contains("bad.json") && e.contains("physiological_law") && e.contains("both"),
        "{e}"
    );
    let start = text.find("\"physiological_law\"").unwrap();
    let end = start + text[start..].find("\n  },").unwrap() + 5;
    let only = format!(
        "{}{}{}",
        &text[..start],
        curves.replace("SHAPE", "4.0"),
        &text[end..]
    );
    let a = Anatomy::parse(&only, "curves.json").unwrap();
    assert!(matches!(
        a.muscles.options().law,
        muscle_sim::ForceLaw::GaitNet(_)
    ));
    let e = error_of(&only.replacen("\"passive_shape\": 4.0", "\"passive_shape\": -4.0", 1));
    assert!(
        e.contains("bad.json")
            && e.contains("force_length_curves.passive_shape")
            && e.contains("-4"),
        "{e}"
    );
}

/// A bad `wrap` entry is an error naming the file, the muscle, the field and the value.
#[test]
fn wrap_entries_are_checked() {
    let text = shipped_text();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let m = v["muscles"]
        .as_array()
        .unwrap()
        .iter()
        .position(|m| m.get("wrap").is_some())
        .expect("the shipped model has wrapped units");
    let name = v["muscles"][m]["name"].as_str().unwrap().to_string();
    let bad = |field: &str, value: serde_json::Value| {
        let mut w = v.clone();
        w["muscles"][m]["wrap"][field] = value;
        error_of(&serde_json::to_string(&w).unwrap())
    };
    for (field, value, want) in [
        ("radius", serde_json::json!(-0.02), "-0.02"),
        ("body", serde_json::json!("Nowhere"), "Nowhere"),
        ("axis", serde_json::json!([0, 0, 0]), "[0.0, 0.0, 0.0]"),
        ("after_waypoint", serde_json::json!(7), "7"),
        ("side", serde_json::json!([1, 0, 0]), "[1.0, 0.0, 0.0]"),
    ] {
        let e = bad(field, value);
        assert!(
            e.contains("bad.json")
                && e.contains(&name)
                && e.contains(&format!("wrap.{field}"))
                && e.contains(want),
            "{field}: {e}"
        );
    }
}
