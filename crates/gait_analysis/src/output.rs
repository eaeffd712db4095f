//! Files written so that a kill, a full disk or a failing writer at any
//! moment leaves either the previous file or the new one, never a torn one:
//! the bytes go to a temporary file beside the target (`.NAME.PID.tmp`),
//! are flushed to disk, and the temporary is renamed over the target (an
//! atomic replace on POSIX). On failure the temporary is removed.

use crate::AnalysisError;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically; the error names the file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), AnalysisError> {
    write_atomically_through(path, bytes, |f| f)
}

/// [`write_atomically`] with the temporary file wrapped by `wrap` before
/// the bytes are written (tests wrap it in a writer that fails after N
/// bytes, as a full disk does).
pub fn write_atomically_through<W: Write>(
    path: &Path,
    bytes: &[u8],
    wrap: impl FnOnce(File) -> W,
) -> Result<(), AnalysisError> {
    let tmp = temporary_beside(path);
    let result = (|| {
        let mut writer = wrap(File::create(&tmp)?);
        writer.write_all(bytes)?;
        writer.flush()?;
        drop(writer);
        File::open(&tmp)?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        AnalysisError::file(path.display(), format!("cannot write: {e}"))
    })
}

/// Checks that files can be created in `dir` (created if absent) before a
/// long computation writes there; the error names the folder.
pub fn check_writable(dir: &Path) -> Result<(), AnalysisError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| AnalysisError::file(dir.display(), format!("cannot create: {e}")))?;
    let probe = temporary_beside(&dir.join("write-probe"));
    File::create(&probe)
        .and_then(|_| std::fs::remove_file(&probe))
        .map_err(|e| AnalysisError::file(dir.display(), format!("cannot write in it: {e}")))
}

fn temporary_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that accepts `budget` bytes, then fails as a full disk does.
    struct FullAfter<W> {
        inner: W,
        budget: usize,
    }

    impl<W: Write> Write for FullAfter<W> {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.budget == 0 {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::StorageFull,
                    "no space left on device",
                ));
            }
            let n = buf.len().min(self.budget);
            self.budget -= n;
            self.inner.write(&buf[..n])
        }
        fn flush(&mut self) -> std::io::Result<()> {
            self.inner.flush()
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("gait-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_full_disk_leaves_the_previous_file_and_no_temporary() {
        let dir = scratch("full");
        let path = dir.join("trajectory.csv");
        write_atomically(&path, b"old,complete\n").unwrap();
        let e = write_atomically_through(&path, &[b'x'; 10_000], |f| FullAfter {
            inner: f,
            budget: 4096,
        })
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("trajectory.csv") && e.contains("no space left"),
            "{e}"
        );
        assert_eq!(std::fs::read(&path).unwrap(), b"old,complete\n");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(
            left,
            vec![std::ffi::OsString::from("trajectory.csv")],
            "the temporary must be removed"
        );
        // A new file that fails is never created at all.
        assert!(
            write_atomically_through(&dir.join("new.csv"), &[b'x'; 100], |f| FullAfter {
                inner: f,
                budget: 10
            })
            .is_err()
        );
        assert!(!dir.join("new.csv").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_unwritable_folder_is_named() {
        let dir = scratch("unwritable");
        let blocker = dir.join("a-file");
        std::fs::write(&blocker, "").unwrap();
        let e = check_writable(&blocker.join("run"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("a-file/run") && e.contains("cannot create"),
            "{e}"
        );
        check_writable(&dir.join("run")).unwrap();
        assert_eq!(
            std::fs::read_dir(dir.join("run")).unwrap().count(),
            0,
            "the probe is removed"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
