//! # muscle_sim — Hill-type musculotendon units for the skeleton crate
//!
//! Musculotendon units (MTUs) routed through waypoints fixed on the bodies of
//! a [`skeleton::Model`], their force laws and deficits (weakness,
//! contracture), the forces they apply to the skeleton, the coordination data
//! of Generative GaitNet (Park et al., SIGGRAPH 2022, Eq. 4), the exact
//! muscle-coordination QP (Eq. 10), and energy measures.
//!
//! Conventions are the skeleton crate's: SI units, y up, +z forward, spatial
//! vectors `[angular; linear]`, external forces per body in its link frame
//! about the link origin.
//!
//! ## Layout
//! An immutable [`MuscleModel`] (units, reference parameters, anchors,
//! related DoFs, solver pattern) and a mutable [`MuscleData`] (the units'
//! conditions and the parameters they give, lengths, velocities, forces,
//! activations, J^c, F^p, the solver's and the elastic tendons' warm
//! starts), as the
//! skeleton crate splits `Model` and `Data`. The per-step calls
//! ([`update()`], [`coordination_data`], [`solve`]) do not allocate.
//!
//! ## A step
//! ```no_run
//! # fn demo(muscles: &muscle_sim::MuscleModel, skel: &skeleton::Model, q: &mut [f64], v: &mut [f64], a: &[f64], tau_des: &[f64]) -> Result<(), Box<dyn std::error::Error>> {
//! let mut md = muscle_sim::MuscleData::new(muscles);
//! let mut sd = skeleton::Data::new(skel);
//! let fext = muscle_sim::update(muscles, &mut md, &mut sd, q, v, a)?.to_vec();
//! let zero = vec![0.0; skel.nv];
//! skeleton::step(skel, &mut sd, q, v, &zero, Some(&fext), &skeleton::StepConfig::default())?;
//! // Coordination at a state: the geometry (the forces wait for the
//! // activations), J^c, F^p, s_joint, the QP, then the forces.
//! skeleton::forward_kinematics(skel, &mut sd, q, v);
//! muscle_sim::update_geometry(muscles, &mut md, &sd)?;
//! let c = muscle_sim::coordination_data(muscles, &mut md)?;
//! let _s_joint = c.s_joint();
//! let report = muscle_sim::solve(muscles, &mut md, tau_des, &muscle_sim::SolverOptions::default())?;
//! let activations = md.coordination_solution().to_vec();
//! let _fext = muscle_sim::set_activations(muscles, &mut md, &activations)?;
//! # let _ = report; Ok(()) }
//! ```
//!
//! ## Decisions
//! - **Paths and via points.** Anchors follow the original code's rule
//!   ([`anchor`]): end points rigid; interior points within 0.08 m of a joint
//!   origin blended between that body and its parent, weights ∝ 1/√d. The
//!   blended point is used for lengths and force points. By default
//!   ([`ViaPointForces::Blended`]) its force is split between the two bodies
//!   by the blend weights, which is exactly `−∂L/∂q · F` (virtual work). The
//!   original puts the whole force on the primary body
//!   ([`ViaPointForces::PrimaryBody`], kept as an option): on the GaitNet
//!   file, where 214 of 304 units have blended anchors, that gives generalised
//!   forces off by a median 10 % of a unit's largest moment arm (up to 9×), and
//!   non-conservative passive forces, so we do not default to it.
//! - **Wrapping cylinders** ([`wrap`]): a unit may wrap over one cylinder
//!   fixed on a body between two consecutive path points, on a given side
//!   (the sense of turning about the axis is kept in every pose). The 2D
//!   tangent construction in the plane across the axis, the axial offset
//!   distributed linearly along the projected length (the cylinder's
//!   geodesic); the path wraps when the straight segment would cut the
//!   cylinder or pass it on the other side, the length is C¹ across
//!   engagement. The tangent points act as momentary anchors on the
//!   cylinder's body (a touched body of the unit), so forces and velocities
//!   stay `−∂L/∂q` and `L̇`.
//! - **Related DoFs** are fixed at load from the tree topology: the DoFs of
//!   every joint between the unit's force-bearing bodies (below their lowest
//!   common ancestor). The original thresholds |JtA| > 1e-10 at the zero pose
//!   instead, which would drop a DoF whose moment arm happens to vanish there;
//!   on the GaitNet files both rules give the same total.
//! - **Force laws** ([`law`], [`curves`]): the GaitNet-compatible law
//!   (default; γ 0.45, k_pe 5.5, e_mo 0.3, no force–velocity, no pennation) or
//!   a physiological law (De Groote et al. 2016 curves, force–velocity with
//!   v_max = 10 l_opt/s, constant-thickness pennation). The GaitNet law has a
//!   rigid tendon, `l̃ = (L − l_s)/l_opt`; the physiological law a rigid one
//!   (with pennation) or, for units whose tendon is longer than the fibre, an
//!   elastic one ([`tendon`]: De Groote 2016's tendon curve, the fibre at its
//!   quasi-static balance with the tendon at rest and at full activation, the
//!   force linear in the activation between them, so the QP stays a QP).
//!   Parameters come from `lm`, `lt` given as fractions of the zero-pose path
//!   length L0. Activation dynamics are optional ([`activation`]).
//! - **Conditions** ([`Condition`]): weakness c_w ∈ (0, 1] scales f_max;
//!   contracture c_c ∈ [0.5, 1] scales both l_opt and the tendon slack length
//!   (i.e. L0, as the original does) in both laws, so passive force starts at
//!   a c_c times shorter path. Out-of-range values are errors, never clamped.
//! - **Forces into the skeleton** ([`update()`]): equal and opposite point
//!   forces along every segment, summed per body as link-frame wrenches.
//! - **Coordination data** ([`coordination`]): J^c per unit activation,
//!   sparse per unit over its related DoFs, computed by walking only the
//!   spanned joints; F^p; s_joint = (row sums of the negative entries, of the
//!   positive entries, F^p) per actuated DoF.
//! - **QP** ([`solver`]): block pivoting, then a primal active-set method, whose face solves
//!   use the n × n system `w I + J_F J_Fᵀ` (n = actuated DoFs) instead of the
//!   M × M normal equations; w = 1e-4 · ‖J‖_F²/M, KKT tolerance 1e-9 in
//!   activation units, warm started from the previous solution.
//! - **Energy** ([`energy`]): Bhargava et al. (2004) metabolic rate and Σa².

pub mod activation;
pub mod anchor;
mod cholesky;
pub mod coordination;
pub mod curves;
pub mod damping;
pub mod data;
pub mod energy;
pub mod error;
mod lanes;
pub mod law;
pub mod mass_xml;
pub mod model;
pub mod solver;
pub mod tendon;
pub mod update;
pub mod wrap;

pub use activation::ActivationDynamics;
pub use anchor::{Anchor, Blend};
pub use coordination::{Coordination, coordination_data};
pub use curves::{DeGrooteCurves, GaitNetCurves};
pub use data::MuscleData;
pub use energy::{Bhargava2004, EnergyRate, effort};
pub use error::MuscleError;
pub use law::{FiberState, ForceLaw, MtuParams, PhysiologicalLaw};
pub use mass_xml::{load_mass_muscles, parse_mass_muscles};
pub use model::{
    Condition, MuscleModel, MuscleOptions, MuscleSpec, MuscleUnit, ViaPointForces, WaypointSpec,
};
pub use solver::{SolveReport, SolverOptions, solve};
pub use tendon::ElasticTendon;
pub use update::{
    set_activations, update, update_fibres, update_from_kinematics, update_geometry, update_paths,
};
pub use wrap::{WrapCylinder, WrapSpec};
