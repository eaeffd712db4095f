//! Where the shipped data are found at run time. The model, the gait norms
//! and the bone meshes are embedded in the binaries; the shipped policies
//! (ONNX networks and their manifests) and the ONNX Runtime library are files.
//!
//! **The data directory** holds the layout of the checkout's `assets/`
//! folder (`policies/gaitnet/csn.json`, `policies/torque/csn.json`; an
//! installed copy may add `lib/libonnxruntime.so.<version>`). It is the
//! first of these that exists:
//! 1. `$GAITNET_DATA`, when set (then the only one: an explicit choice is
//!    never silently replaced);
//! 2. `share/gaitnet` beside the executable's folder (`PREFIX/bin/gaitnet`
//!    → `PREFIX/share/gaitnet`, the layout `scripts/install.sh` writes; for
//!    Python, `VENV/bin/python` → `VENV/share/gaitnet`);
//! 3. the `assets/` folder of the source checkout the binary was built from.
//!
//! **The ONNX Runtime library** (`libonnxruntime.so.<version>`, loaded at run
//! time by `ort`) is the first found of: `$ORT_DYLIB_PATH`; `lib/` of a data
//! directory; the `onnxruntime` wheel of a Python environment: the active
//! one (`$VIRTUAL_ENV`), the one whose `bin/` holds the executable, `./.venv`,
//! then the checkout's `.venv`.

use std::path::{Path, PathBuf};

/// The folder of the running executable, if it can be found.
fn exe_dir() -> Option<PathBuf> {
    std::env::current_exe()
        .ok()?
        .parent()
        .map(Path::to_path_buf)
}

/// The root of the source checkout the binary was built from.
fn checkout() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The candidate data directories, in the module's order (those that exist).
pub fn data_dirs() -> Vec<PathBuf> {
    if let Some(dir) = std::env::var_os("GAITNET_DATA") {
        return vec![PathBuf::from(dir)];
    }
    let beside_exe = exe_dir().and_then(|d| d.parent().map(|p| p.join("share/gaitnet")));
    beside_exe
        .into_iter()
        .chain(std::iter::once(checkout().join("assets")))
        .filter(|d| d.is_dir())
        .collect()
}

/// The first data directory holding `relative` (e.g. `policies/gaitnet/csn.json`), with that path appended.
pub fn find(relative: &str) -> Option<PathBuf> {
    data_dirs()
        .into_iter()
        .map(|d| d.join(relative))
        .find(|p| p.exists())
}

/// The newest `libonnxruntime.so.*` directly in `dir`.
fn library_in(dir: &Path) -> Option<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .flatten()
        .map(|f| f.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libonnxruntime.so."))
        })
        .collect();
    found.sort();
    found.pop()
}

/// The `onnxruntime` wheel's library in the Python environment at `env`.
fn library_in_python_env(env: &Path) -> Option<PathBuf> {
    let pythons = std::fs::read_dir(env.join("lib")).ok()?;
    pythons
        .flatten()
        .find_map(|py| library_in(&py.path().join("site-packages/onnxruntime/capi")))
}

/// The Python environments whose `onnxruntime` wheel may hold the library, in order (module docs).
fn python_envs() -> Vec<PathBuf> {
    let active = std::env::var_os("VIRTUAL_ENV").map(PathBuf::from);
    let of_exe = exe_dir().and_then(|d| d.parent().map(Path::to_path_buf));
    active
        .into_iter()
        .chain(of_exe)
        .chain([PathBuf::from(".venv"), checkout().join(".venv")])
        .collect()
}

/// Why the ONNX Runtime library was not found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrtLibraryError {
    /// `ORT_DYLIB_PATH` names a file that does not exist.
    #[error("ORT_DYLIB_PATH={} does not exist", .0.display())]
    EnvPathMissing(PathBuf),
    /// No library in the data directories' `lib` folders nor in a Python environment's wheel.
    #[error(
        "libonnxruntime.so.* not found in [{}] nor in the onnxruntime wheel of the Python environments [{}]: install the onnxruntime wheel (scripts/setup.sh does, into .venv), or set ORT_DYLIB_PATH to site-packages/onnxruntime/capi/libonnxruntime.so.<version>",
        list(lib_dirs),
        list(envs)
    )]
    NotFound {
        /// The `lib` folders searched.
        lib_dirs: Vec<PathBuf>,
        /// The Python environments searched.
        envs: Vec<PathBuf>,
    },
}

fn list(v: &[PathBuf]) -> String {
    v.iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The ONNX Runtime library by the module's rule, or an error naming where it looked.
pub fn onnx_runtime_library() -> Result<PathBuf, OrtLibraryError> {
    if let Some(p) = std::env::var_os("ORT_DYLIB_PATH") {
        let p = PathBuf::from(p);
        return if p.exists() {
            Ok(p)
        } else {
            Err(OrtLibraryError::EnvPathMissing(p))
        };
    }
    let lib_dirs: Vec<PathBuf> = data_dirs().into_iter().map(|d| d.join("lib")).collect();
    let envs = python_envs();
    lib_dirs
        .iter()
        .find_map(|d| library_in(d))
        .or_else(|| envs.iter().find_map(|e| library_in_python_env(e)))
        .ok_or_else(|| OrtLibraryError::NotFound {
            lib_dirs: lib_dirs.clone(),
            envs: envs.clone(),
        })
}
