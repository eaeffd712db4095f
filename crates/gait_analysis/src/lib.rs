//! # gait_analysis — clinical gait analysis of simulated trajectories
//!
//! Pure analysis of a recorded motion ([`Trajectory`]: time, `q`, ground
//! contact per contact body, activations, muscle forces, metabolic power),
//! the way a gait laboratory reads it, and the files other tools open.
//! Used by `gaitnet report`, the desktop viewer and the Python module.
//! Conventions are the skeleton crate's (SI, y up, walking along +z, x to
//! the subject's left); angles are reported in degrees, in the clinical
//! conventions of [`angles`].
//!
//! ## Pipeline (batch, [`report::analyse`])
//! 1. [`feet`]: contact bodies summed per foot; [`events`]: initial contact
//!    and toe-off per side from the vertical force (20 N threshold, crossings
//!    interpolated between samples); [`cycles`]: strides from IC to the next
//!    ipsilateral IC, normalised to 101 points (51 for indices).
//! 2. [`angles`]: pelvis, hip, knee, ankle, foot progression and trunk
//!    angles per side and frame.
//! 3. [`spatiotemporal`]: speed, cadence, stride/step length and time,
//!    stance/swing, double/single support, step width, symmetry indices.
//! 4. [`kinetics`]: GRF (% body weight) and COP per foot; joint moments
//!    (N·m/kg) and powers (W/kg) by inverse dynamics (`skeleton::rnea`)
//!    with the contact forces.
//! 5. [`muscles`]: activation and force per anatomical muscle (MTU lines
//!    grouped), on/off timing against EMG windows, cost of transport.
//! 6. [`norms`]: the shipped normative reference (`assets/gait_norms.json`);
//!    [`gps`]: GVS/GPS (Baker et al. 2009).
//! 7. [`plots`]: PNG figures in the clinical layout; [`report`]: the report
//!    folder (`report.json`, CSVs, PNGs, `index.html`).
//! 8. Files are written atomically ([`output`]): a kill or a full disk
//!    leaves the previous file or the new one, never a torn one.
//! 9. Exports: [`export`] (BVH, CSV), [`opensim`] (`.mot`, `.sto`),
//!    [`opensim_set`] (model, coordinates and external loads for OpenSim), glTF
//!    binary with node animation (`anatomy_meshes::glb::to_glb_animated`, via [`export::write_glb`]).
//!
//! [`playback`] turns the kinematic reference gait into a trajectory (no
//! physics; contact from foot height, forces from the centre-of-mass
//! acceleration), so the whole pipeline can be checked on known data.
//!
//! ## Live use (viewer)
//! Feed samples one at a time: [`events::EventDetector::push`] (time and the
//! two feet's vertical forces) returns confirmed events;
//! [`cycles::CycleTracker::push`] turns them into completed [`cycles::Cycle`]s;
//! [`angles::ClinicalRig::angles`] gives the angles of a pose;
//! [`cycles::normalise`] resamples a buffered signal over a cycle; and
//! [`norms::Norms::band`] gives the normative mean ± SD on the same grid.
//!
//! ```no_run
//! use gait_analysis::{cycles::{CycleTracker, normalise, PLOT_POINTS}, events::{EventDetector, EventOptions}, norms::Norms, angles::Variable};
//! let norms = Norms::shipped().unwrap();
//! let (mut detector, mut tracker) = (EventDetector::new(EventOptions::default()), CycleTracker::new());
//! let (mut times, mut knee) = (Vec::new(), Vec::new());
//! # let samples: Vec<(f64, [f64; 2], f64)> = vec![];
//! for (t, vertical_force, knee_flexion_deg) in samples {
//!     times.push(t);
//!     knee.push(knee_flexion_deg);
//!     for event in detector.push(t, vertical_force) {
//!         if let Some(cycle) = tracker.push(event) {
//!             let curve = normalise(&times, &knee, cycle.start, cycle.end, PLOT_POINTS).unwrap();
//!             let band = norms.band(Variable::KneeFlexion, PLOT_POINTS).unwrap();
//!             # let _ = (curve, band);
//!         }
//!     }
//! }
//! ```

pub mod angles;
pub mod c3d;
pub mod cycles;
pub mod error;
pub mod events;
pub mod export;
pub mod feet;
pub mod gps;
pub mod kinetics;
pub mod markers;
pub mod muscles;
pub mod norms;
pub mod opensim;
pub mod opensim_set;
pub mod output;
pub mod playback;
pub mod plots;
pub mod report;
pub mod signatures;
pub mod spatiotemporal;
pub mod trajectory;

pub use error::AnalysisError;
/// A side of the body (skeleton's).
pub use skeleton::Side;
pub use trajectory::Trajectory;
