//! The command's error type: what failed, naming the file, flag, run or
//! bench kernel, with the library's error as its source.

use std::path::PathBuf;
use thiserror::Error;

/// Why a `gaitnet` command failed.
#[derive(Debug, Error)]
pub enum CliError {
    /// A skeleton file could not be loaded.
    #[error(transparent)]
    Model(#[from] skeleton::ModelError),
    /// A skeleton step refused its inputs or failed.
    #[error(transparent)]
    Skeleton(#[from] skeleton::SimError),
    /// A muscle file or computation failed.
    #[error(transparent)]
    Muscle(#[from] muscle_sim::MuscleError),
    /// A musculoskeletal model could not be loaded, converted or scaled.
    #[error(transparent)]
    Anatomy(#[from] anatomy::AnatomyError),
    /// A model could not be generated or its figures computed.
    #[error(transparent)]
    Builder(#[from] anatomy_builder::BuilderError),
    /// The reference gait could not be generated.
    #[error(transparent)]
    Gait(#[from] motion::reference_gait::GaitError),
    /// No gait cycle could be cut from a motion capture.
    #[error(transparent)]
    Capture(#[from] motion::capture::CaptureError),
    /// A conditions file is invalid.
    #[error(transparent)]
    Conditions(#[from] csn_runtime::conditions::ConditionError),
    /// A preset cannot be applied to the model.
    #[error(transparent)]
    Preset(#[from] csn_runtime::presets::PresetError),
    /// A CSN manifest cannot be loaded.
    #[error(transparent)]
    Manifest(#[from] csn_runtime::manifest::ManifestError),
    /// A cascade cannot be set up or decide.
    #[error(transparent)]
    Csn(#[from] csn_runtime::CsnError),
    /// The environment refused a set-up or failed a step.
    #[error(transparent)]
    Env(#[from] csn_runtime::EnvError),
    /// A run could not be read, analysed or written.
    #[error(transparent)]
    Analysis(#[from] gait_analysis::AnalysisError),
    /// The progress bar's template is invalid.
    #[error(transparent)]
    Progress(#[from] indicatif::style::TemplateError),
    /// A numeric flag must be positive.
    #[error("{flag} must be positive, got {value}")]
    NotPositive {
        /// The flag, e.g. `--seconds`.
        flag: &'static str,
        /// The value given.
        value: f64,
    },
    /// A file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file is not valid JSON.
    #[error("{}: invalid JSON: {source}", path.display())]
    InvalidJson {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A summary could not be encoded as JSON.
    #[error("cannot encode JSON: {0}")]
    Encode(#[source] serde_json::Error),
    /// The SIGINT/SIGTERM/SIGHUP handler could not be installed.
    #[error("cannot install the interrupt handler: {0}")]
    Interrupt(#[source] ctrlc::Error),
    /// `gaitnet` was asked for but the shared reference folder is absent.
    #[error("the GaitNet files (shared/anchors/gaitnet) are not present")]
    NoGaitnetFiles,
    /// `--coordinator network` without a policy manifest.
    #[error(
        "--coordinator network needs a policy manifest whose networks list muscle networks (field `muscle`)"
    )]
    NetworkWithoutPolicy,
    /// `--playback` with conditions that change the body.
    #[error(
        "--playback plays the reference body: body-proportion and footwear conditions need the simulation"
    )]
    PlaybackConditions,
    /// A control step failed mid-run; the steps before it were written.
    #[error(
        "the simulation failed at t = {time:.4} s: {source} (the {steps} control steps before it are in {})",
        out.display()
    )]
    SimulationFailed {
        /// Simulated time reached, s.
        time: f64,
        /// Control steps written.
        steps: u64,
        /// The run folder.
        out: PathBuf,
        /// What failed.
        #[source]
        source: Box<CliError>,
    },
    /// A run stopped by a signal; the steps before it were written.
    #[error(
        "interrupted at t = {time:.4} s; the {steps} control steps simulated are in {}",
        out.display()
    )]
    Interrupted {
        /// Simulated time reached, s.
        time: f64,
        /// Control steps written.
        steps: u64,
        /// The run folder.
        out: PathBuf,
    },
    /// A run cut short before a full gait cycle, so it cannot be analysed.
    #[error(
        "{}: the run was {how}, before a full gait cycle could be analysed ({source})",
        run_dir.display()
    )]
    CutShort {
        /// The run folder.
        run_dir: PathBuf,
        /// How it was cut short, e.g. `interrupted at t = 0.40 s`.
        how: String,
        /// Why the analysis failed.
        #[source]
        source: gait_analysis::AnalysisError,
    },
    /// The fitness-to-walk figures of a model could not be computed.
    #[error("{label}: {source}")]
    ModelCheck {
        /// The model, as the report names it.
        label: String,
        /// What failed.
        #[source]
        source: Box<anatomy_builder::BuilderError>,
    },
    /// `gaitnet soak` without `--policy` and without the shipped policy.
    #[error("the shipped GaitNet policy is not in the data directory: pass --policy")]
    NoShippedPolicy,
    /// The soak's manifest lists no muscle networks.
    #[error(
        "{}: the network coordination loaded no muscle networks",
        manifest.display()
    )]
    NoMuscleNetworks {
        /// The manifest.
        manifest: PathBuf,
    },
    /// Soak episodes or corners that ended by an error, a panic or a non-finite state.
    #[error(
        "{count} {what} ended by an error, a panic or a non-finite state (listed in {})",
        summary.display()
    )]
    Problems {
        /// How many.
        count: usize,
        /// `episodes` or `corners`.
        what: &'static str,
        /// The summary listing them.
        summary: PathBuf,
    },
    /// A soak stopped by a signal.
    #[error("interrupted{}", summary.as_ref().map_or(String::new(), |p| format!("; the summary so far is in {}", p.display())))]
    SoakInterrupted {
        /// The summary written so far, if any.
        summary: Option<PathBuf>,
    },
    /// `--only` names a kernel the bench does not have.
    #[error("--only: unknown kernel '{key}' (known: {})", known.join(", "))]
    UnknownKernel {
        /// The key given.
        key: String,
        /// The kernels' keys.
        known: Vec<String>,
    },
    /// The bench model has no contact boxes to stand on.
    #[error("the model has no contact boxes to stand on")]
    NoContactBoxes,
    /// A stage of a bench kernel's set-up or call failed.
    #[error("{stage}: {source}")]
    Stage {
        /// The stage, e.g. `muscle update`.
        stage: &'static str,
        /// What failed.
        #[source]
        source: Box<CliError>,
    },
    /// A timed call of a bench kernel failed.
    #[error("bench kernel '{key}' ({name}), call {call}: {source}")]
    Kernel {
        /// The kernel's key.
        key: String,
        /// The kernel's name.
        name: String,
        /// The call that failed.
        call: usize,
        /// What failed.
        #[source]
        source: Box<CliError>,
    },
}

impl CliError {
    /// Names the stage an error happened in, for `map_err`.
    pub fn at<E: Into<CliError>>(stage: &'static str) -> impl FnOnce(E) -> CliError {
        move |e| CliError::Stage {
            stage,
            source: Box::new(e.into()),
        }
    }
}
