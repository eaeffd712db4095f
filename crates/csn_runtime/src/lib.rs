//! # csn_runtime — the Generative GaitNet environment
//!
//! The environment of Park et al. (SIGGRAPH 2022) §4: conditions, the state
//! (Eq. 3, [`state`]), the action `u = (ΔM, Δφ)` and its PD target (Eq. 5,
//! [`target`]), variable phase stepping ([`phase`]), the reward (Eq. 6–9,
//! [`reward`]) and the 30 Hz / 480 Hz loop ([`env`]), in muscle mode (exact
//! coordination QP every `coordination_every` simulation steps) or torque
//! mode (stable PD every step). Conventions are the skeleton crate's (SI, y
//! up, walking along +z, x to the subject's left).
//!
//! The cascade ([`csn`]) composes any number of networks (Algorithm 1,
//! Eq. 13); [`onnx`] runs policies exported to ONNX through ONNX Runtime,
//! checking the input/output contract on load.
//!
//! Muscle mode has two coordinators ([`Coordinator`], in [`EnvConfig`]):
//! the exact QP (default) or the muscle regression networks of
//! [`muscle_net`] (one per cascade node, listed in the manifest's optional
//! per-network `muscle` field, [`manifest`]), fed the same packed
//! `(vec(J^c), F^p, τ_des)` as their training tuples and composed with the
//! cascade's confidences before one sigmoid.
//!
//! ## Decisions on the original's quirks
//! - Phase: the paper's clipping rule, the phase never runs backwards
//!   (original: time step floored), no hard clamp of local time.
//! - Reward: the paper's product form with the original's constants as
//!   widths; the energy term averages over sub-steps (rate independent).
//! - Speed: the COM displacement over the last cycle, all three axes,
//!   judged once a quarter cycle has passed (the original waited 1.5 cycles).
//! - Fall: COM below 0.6 m, as the original.
//! - Mirroring: on by default; the state of the mirrored body half a cycle
//!   earlier for φ ≥ 0.5, joint capacities and conditions reflected with
//!   their twins, the action's joint part reflected back.
//! - Body proportions: at reset the model is scaled and its muscles
//!   retargeted (`Env::with_anatomy`); the reference cycle is generated on the
//!   reference body and its root path scaled by the mean leg-segment ratio,
//!   which also scales the desired stride (longer legs, longer strides).
//! - Initial state: the reference pose and velocity at the start phase,
//!   the pose optimised by Eq. 11 ([`initial_pose`]: passive forces, lower body
//!   weighted 10×, and the COM over the stance foot, within the ROM), then
//!   lowered onto the ground.

pub mod capacity;
pub mod conditions;
pub mod config;
pub mod controller;
pub mod coordination_log;
pub mod csn;
pub mod data;
pub mod env;
pub mod initial_pose;
pub mod int8_weights;
pub mod manifest;
pub mod mirroring;
pub mod muscle_net;
pub mod onnx;
pub mod phase;
pub mod presets;
pub mod reward;
pub mod state;
pub mod target;

pub use conditions::{Conditions, Domain, Impairment, MuscleDraw, Range, Sampling};
pub use config::{Actuation, Coordinator, EnvConfig, PdTargetVelocity, TorqueCapacity};
pub use controller::{Controller, Coordination};
pub use coordination_log::CoordinationSample;
pub use csn::{Csn, CsnError, Decision, Network, NetworkError, Node};
pub use env::{Env, EnvError, QpEffort, StepError, StepOutcome, Termination};
pub use muscle_net::MuscleNetworks;
pub use phase::PhaseClock;
pub use reward::{RewardConfig, RewardTerms};
pub use state::StateLayout;
