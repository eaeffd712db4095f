//! The viewer takes the shipped policy of each actuation mode, which walks:
//! the muscle-mode GaitNet policy (its muscle regression network by default,
//! the exact coordination QP on request) and the torque-mode policy.

use csn_runtime::{Actuation, Conditions};
use viewer::simulation::Simulation;

/// Advances 3 s and checks the pelvis went forward by more than half the
/// reference speed (1.24 m/s) without a restart (a restart puts it back).
fn walks_three_seconds(sim: &mut Simulation) {
    let z0 = sim.env().state_qv().0[2];
    for _ in 0..90 {
        sim.advance().unwrap();
    }
    let advance = sim.env().state_qv().0[2] - z0;
    assert!(
        advance > 0.5 * 1.2375 * 3.0,
        "{}: the pelvis advanced {advance} m in 3 s",
        sim.controller()
    );
}

#[test]
fn each_mode_takes_its_shipped_policy_and_walks() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let mut sim = Simulation::new(
        a.clone(),
        Conditions::healthy(a.units.len()),
        Actuation::Muscles,
    )
    .unwrap();
    assert!(
        sim.controller().starts_with("no policy loaded"),
        "{}",
        sim.controller()
    );
    assert!(sim.load_shipped_policy().unwrap());
    assert!(
        sim.controller()
            .starts_with("the shipped GaitNet policy, muscle regression network"),
        "{}",
        sim.controller()
    );
    assert!(sim.network_coordinator());
    walks_three_seconds(&mut sim);
    sim.set_network_coordinator(false).unwrap();
    assert!(
        sim.controller()
            .starts_with("the shipped GaitNet policy, exact coordination QP"),
        "{}",
        sim.controller()
    );
    walks_three_seconds(&mut sim);
    sim.set_actuation(Actuation::Torques).unwrap();
    assert!(
        sim.controller()
            .starts_with("the shipped torque-mode CSN policy"),
        "{}",
        sim.controller()
    );
    walks_three_seconds(&mut sim);
    sim.set_actuation(Actuation::Muscles).unwrap();
    assert!(
        sim.controller().starts_with("the shipped GaitNet policy"),
        "{}",
        sim.controller()
    );
    sim.unload_policy().unwrap();
    assert!(
        sim.controller().starts_with("no policy loaded"),
        "{}",
        sim.controller()
    );
}
