//! The UI end to end without a GPU: a body slider dragged with the pointer
//! changes the running simulation's model (rescaled, heavier).

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use std::time::{Duration, Instant};
use viewer::app::{ViewBackend, ViewerApp};
use viewer::simulation::Simulation;

/// Steps the UI until `done` holds (the simulation runs on its own thread).
fn step_until(h: &mut Harness<'_, ViewerApp>, what: &str, done: impl Fn(&ViewerApp) -> bool) {
    let t = Instant::now();
    while !done(h.state()) {
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "timed out waiting for {what}"
        );
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn dragging_a_body_slider_rescales_the_running_model() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let c = csn_runtime::Conditions::healthy(a.units.len());
    let sim = Simulation::new(a.clone(), c.clone(), csn_runtime::Actuation::Muscles).unwrap();
    let app = ViewerApp::new(
        &a,
        c,
        sim,
        ViewBackend::Unavailable("UI test".into()),
        "healthy",
    )
    .unwrap();
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 1400.0))
        .build_ui_state(|ui, app: &mut ViewerApp| app.draw(ui), app);
    step_until(&mut h, "the first snapshot", |app| app.latest.is_some());
    let mass0 = h.state().latest.as_ref().unwrap().mass;
    assert_eq!(
        h.state()
            .editor
            .conditions
            .body
            .get("body.thigh_l")
            .unwrap(),
        1.0
    );
    // Press on the slider near its right end and release: the value jumps there.
    let rect = h.get_by_role_and_label(Role::Slider, "thigh_l").rect();
    let pos = egui::pos2(rect.left() + 0.95 * rect.width(), rect.center().y);
    h.hover_at(pos);
    h.step();
    h.drag_at(pos);
    h.step();
    h.drop_at(pos);
    h.step();
    let thigh = h
        .state()
        .editor
        .conditions
        .body
        .get("body.thigh_l")
        .unwrap();
    assert!(thigh > 1.05, "slider value {thigh}");
    assert!(h.state().conditions_version() >= 1);
    step_until(&mut h, "the simulation to apply the change", |app| {
        app.latest
            .as_ref()
            .is_some_and(|s| s.conditions_version == app.conditions_version())
    });
    let mass1 = h.state().latest.as_ref().unwrap().mass;
    assert!(mass1 > mass0 + 0.1, "mass {mass0} -> {mass1} kg");
    assert_eq!(
        h.state().stats.latencies.len(),
        h.state().stats.apply_times.len()
    );
    assert!(!h.state().stats.latencies.is_empty());
}
