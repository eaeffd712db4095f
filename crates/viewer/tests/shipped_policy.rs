//! Torque mode in the viewer takes the shipped torque-mode policy, which
//! walks; muscle mode drops it again.

use csn_runtime::{Actuation, Conditions};
use viewer::simulation::Simulation;

#[test]
fn torque_mode_takes_the_shipped_policy_and_walks() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let mut sim = Simulation::new(a.clone(), Conditions::healthy(a.units.len()), Actuation::Muscles).unwrap();
    assert!(sim.controller().starts_with("no policy loaded"), "{}", sim.controller());
    sim.set_actuation(Actuation::Torques).unwrap();
    assert!(sim.controller().starts_with("the shipped torque-mode CSN policy"), "{}", sim.controller());
    let z0 = sim.env().state_qv().0[2];
    for _ in 0..90 {
        sim.advance().unwrap();
    }
    // 3 s: more than half the reference speed (1.24 m/s) without a restart (a restart puts the pelvis back).
    let advance = sim.env().state_qv().0[2] - z0;
    assert!(advance > 0.5 * 1.2375 * 3.0, "the pelvis advanced {advance} m in 3 s");
    sim.set_actuation(Actuation::Muscles).unwrap();
    assert!(sim.controller().starts_with("no policy loaded"), "{}", sim.controller());
}
