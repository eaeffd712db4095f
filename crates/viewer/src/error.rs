//! The viewer's error type: what failed, naming the file, folder or value,
//! with the library's error as its source.

use std::path::PathBuf;
use thiserror::Error;

/// Why a viewer operation failed.
#[derive(Debug, Error)]
pub enum ViewerError {
    /// The model could not be loaded, or its footwear not fitted.
    #[error(transparent)]
    Anatomy(#[from] anatomy::AnatomyError),
    /// A conditions file is invalid.
    #[error(transparent)]
    Conditions(#[from] csn_runtime::conditions::ConditionError),
    /// A policy's CSN manifest cannot be loaded.
    #[error(transparent)]
    Manifest(#[from] csn_runtime::manifest::ManifestError),
    /// The environment refused a set-up or failed a step.
    #[error(transparent)]
    Env(#[from] csn_runtime::EnvError),
    /// The gait analysis (readouts, norms, report, exports) failed.
    #[error(transparent)]
    Analysis(#[from] gait_analysis::AnalysisError),
    /// `--seconds` is negative or not a number.
    #[error("--seconds must be a non-negative number, got {0}")]
    Seconds(f64),
    /// A playback speed outside [`crate::runner::SPEED_RANGE`].
    #[error(
        "speed {0} is outside [{lo}, {hi}]",
        lo = crate::runner::SPEED_RANGE.0,
        hi = crate::runner::SPEED_RANGE.1
    )]
    Speed(f64),
    /// A file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// A folder could not be created.
    #[error("{}: cannot create: {source}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file is not UTF-8 text.
    #[error("{}: not UTF-8 text: {source}", path.display())]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// Where the bytes stop being UTF-8.
        #[source]
        source: std::str::Utf8Error,
    },
    /// Conditions could not be encoded as JSON.
    #[error("cannot encode JSON: {0}")]
    Encode(#[source] serde_json::Error),
    /// An image could not be encoded as PNG.
    #[error("{}: cannot encode PNG: {source}", path.display())]
    Png {
        /// The file it was for.
        path: PathBuf,
        /// The encoder's error.
        #[source]
        source: image::ImageError,
    },
    /// An export before the first control step was recorded.
    #[error("nothing recorded yet")]
    NothingRecorded,
    /// The run has no complete gait cycle to report on; its motion exports were written.
    #[error("{}: wrote the motion exports but no report: {source}", dir.display())]
    NoReport {
        /// The export folder.
        dir: PathBuf,
        /// Why the run could not be analysed.
        #[source]
        source: gait_analysis::AnalysisError,
    },
    /// Playback before the episode was started.
    #[error("no reference cycle (the episode was not started)")]
    NoReference,
    /// The gait norms lack a curve the plots show.
    #[error("the gait norms have no curve '{0}'")]
    NoNormCurve(&'static str),
    /// A bone-mesh file is not a glTF binary.
    #[error("{file}: not a glTF binary: {source}")]
    Gltf {
        /// The file.
        file: String,
        /// The glTF reader's error.
        #[source]
        source: gltf::Error,
    },
    /// A bone-mesh file has no binary chunk.
    #[error("{file}: no binary chunk")]
    NoBinaryChunk {
        /// The file.
        file: String,
    },
    /// A body's bone mesh is missing or malformed.
    #[error("{file}: body '{body}': {message}")]
    BoneMesh {
        /// The file.
        file: String,
        /// The body.
        body: String,
        /// What is wrong, with the counts.
        message: String,
    },
    /// The machine has no wgpu adapter.
    #[error(
        "no wgpu adapter ({0}); on a machine without a GPU install lavapipe: apt-get install mesa-vulkan-drivers libvulkan1"
    )]
    NoAdapter(#[source] wgpu::RequestAdapterError),
    /// The adapter would not open a device.
    #[error("wgpu adapter {adapter}: cannot open a device: {source}")]
    NoDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's error.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// The renderer was asked for its image before it had a target.
    #[error("renderer has no target")]
    NoTarget,
    /// Waiting for the GPU failed.
    #[error("waiting for the GPU: {0}")]
    Poll(#[source] wgpu::PollError),
    /// The rendered image could not be mapped for reading.
    #[error("reading the image back: {0}")]
    ReadBack(#[source] wgpu::MapRangeError),
    /// An image's pixels do not fill its size.
    #[error("{0} has the wrong size")]
    ImageSize(&'static str),
}
