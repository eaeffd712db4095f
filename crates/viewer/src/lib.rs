//! # viewer — the real-time musculoskeletal gait viewer
//!
//! The desktop app of the project (paper §6, Fig. 4): the shipped model
//! walking in the GaitNet environment while body proportions, gait goal and
//! every muscle's weakness and contracture change under sliders.
//!
//! - [`simulation`]: the environment with the viewer's controller (CSN
//!   policy, zero-action controller, or kinematic reference playback) and
//!   the [`snapshot`] it publishes after every control step;
//! - [`runner`]: the simulation thread, paced against the wall clock and
//!   talking to the UI only through channels;
//! - [`scene`], [`camera`], [`meshes`], [`render`]: the 3D view as wgpu
//!   draws, usable without a window; [`viewport`] puts it into egui through a
//!   paint callback, [`offscreen`] renders it headless (lavapipe) and for
//!   the glow backend;
//! - [`conditions_panel`], [`plots`], [`gait_cycle`], [`export`], [`app`]:
//!   the UI, its live gait plots and the files it writes;
//! - [`headless`], [`script`]: `viewer --headless` and scripted window runs
//!   (screenshots, measurements);
//! - [`error`]: what can fail, as [`error::ViewerError`].
//!
//! World frame as everywhere in the project: SI units, y up, walking along
//! +z, x to the subject's left.

pub mod app;
pub mod camera;
pub mod conditions_panel;
pub mod error;
pub mod export;
pub mod gait_cycle;
pub mod headless;
pub mod meshes;
pub mod offscreen;
pub mod plots;
pub mod render;
pub mod runner;
pub mod scene;
pub mod script;
pub mod simulation;
pub mod snapshot;
pub mod viewport;
pub mod watch;
