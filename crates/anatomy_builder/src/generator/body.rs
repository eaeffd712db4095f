//! The shipped model's body around its muscles: the built-in humanoid's
//! skeleton with the knee's passive extension stop at full extension, and
//! the soles' ground-contact law.
//!
//! **Knee extension stop.** The built-in humanoid lets the knee extend to
//! −0.1 rad (5.7° of hyperextension) before its limit spring acts; the
//! normal passive range of the knee is 0° of extension to about 135° of
//! flexion (American Academy of Orthopaedic Surgeons, Greene & Heckman
//! 1994, *The Clinical Measurement of Joint Motion*), and a healthy stance
//! knee does not hyperextend (minimum flexion about 5°, Perry & Burnfield
//! 2010). The stop is placed at 0°.
//!
//! **Soles.** Each contact box corner is a linear spring–damper
//! (`skeleton::contact`). With the simulator's default (5·10⁴ N/m,
//! 300 N·s/m per corner) the heel strike was a stiff, under-damped impact:
//! vertical force 160–190 % of body weight at 3–8 % of the cycle, then a
//! rebound. The shipped soles take 1.5·10⁴ N/m and 1500 N·s/m per corner,
//! chosen by measured runs of the shipped policy (`docs/physiology.md`,
//! "Heel strike"), not taken from a tissue measurement: the four sole
//! corners of a heel box then compress by about 12 mm under body weight,
//! and the damping takes most of the strike's energy. Friction and the
//! tangential stick spring keep the simulator's defaults.

use anatomy::GroundContactEntry;
use skeleton::BodySpec;
use skeleton::builtin;

/// The knee's extension limit, rad (0: full extension; see the module docs).
pub const KNEE_EXTENSION_STOP_RAD: f64 = 0.0;

/// The skeleton of the shipped model: the built-in humanoid with the knee's extension stop.
pub fn skeleton_specs() -> Vec<BodySpec> {
    let mut bodies = builtin::humanoid_specs();
    for b in bodies.iter_mut().filter(|b| b.name.starts_with("Tibia")) {
        b.joint.lower = vec![KNEE_EXTENSION_STOP_RAD];
    }
    bodies
}

/// The soles' ground-contact law (see the module docs).
pub fn ground_contact() -> GroundContactEntry {
    let simulator = skeleton::ContactParams::default();
    GroundContactEntry {
        stiffness_n_per_m: 1.5e4,
        damping_n_s_per_m: 1500.0,
        friction: simulator.friction,
        tangential_stiffness_n_per_m: simulator.tangential_stiffness,
        tangential_damping_n_s_per_m: simulator.tangential_damping,
        source:
            "soles chosen by measured runs of the heel strike; anatomy_builder::generator::body"
                .into(),
    }
}
