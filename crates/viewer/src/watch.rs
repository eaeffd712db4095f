//! A conditions file watched while the viewer runs: each change that reads
//! as valid conditions is applied; a change that does not (a half-written
//! file, a typo, a removed file) is reported, naming the file and the
//! entry, and the conditions in use stay as they are.

use crate::error::ViewerError;
use csn_runtime::Conditions;
use std::path::{Path, PathBuf};

/// Seconds between looks at the watched file.
pub const WATCH_INTERVAL_S: f64 = 0.5;

/// The watched file and what it held when last looked at.
pub struct ConditionsWatch {
    path: PathBuf,
    /// Content seen last (`Err`: the kind of error that kept it from being
    /// read), so that each change is reported once.
    seen: Result<Vec<u8>, std::io::ErrorKind>,
}

impl ConditionsWatch {
    /// Watches `path`; its present content counts as already applied.
    pub fn new(path: &Path) -> ConditionsWatch {
        ConditionsWatch {
            path: path.to_path_buf(),
            seen: std::fs::read(path).map_err(|e| e.kind()),
        }
    }

    /// The watched file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `None` while the file is unchanged; after a change, the conditions it
    /// now holds, or the error that keeps them from being used.
    pub fn poll(&mut self, unit_names: &[String]) -> Option<Result<Conditions, ViewerError>> {
        let now = std::fs::read(&self.path);
        let unchanged = match (&now, &self.seen) {
            (Ok(now), Ok(seen)) => now == seen,
            (Err(now), Err(seen)) => now.kind() == *seen,
            _ => false,
        };
        if unchanged {
            return None;
        }
        let path = self.path.clone();
        Some(match now {
            Ok(bytes) => {
                let conditions = match std::str::from_utf8(&bytes) {
                    Ok(text) => {
                        Conditions::from_json(text, &path.display().to_string(), unit_names)
                            .map_err(ViewerError::from)
                    }
                    Err(source) => Err(ViewerError::NotUtf8 { path, source }),
                };
                self.seen = Ok(bytes);
                conditions
            }
            Err(source) => {
                self.seen = Err(source.kind());
                Err(ViewerError::Read { path, source })
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_change_is_applied_or_reported_once_and_a_bad_one_changes_nothing() {
        let names = vec!["L_Soleus".to_string(), "R_Soleus".to_string()];
        let dir = std::env::temp_dir().join(format!("viewer-watch-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.json");
        std::fs::write(&path, r#"{"gait": {"stride": 1.1}}"#).unwrap();
        let mut watch = ConditionsWatch::new(&path);
        assert!(
            watch.poll(&names).is_none(),
            "the content at the start is already applied"
        );

        std::fs::write(&path, r#"{"weakness": {"R_Soleus": 0.4}}"#).unwrap();
        let c = watch.poll(&names).unwrap().unwrap();
        assert_eq!((c.weakness[1], c.stride), (0.4, 1.0));
        assert!(watch.poll(&names).is_none());

        // Half-written, then a bad entry, then gone: each reported once, naming the file.
        std::fs::write(&path, r#"{"weakness": {"R_Sol"#).unwrap();
        let e = watch.poll(&names).unwrap().unwrap_err().to_string();
        assert!(e.contains("c.json"), "{e}");
        assert!(
            watch.poll(&names).is_none(),
            "the same bad content is reported once"
        );
        std::fs::write(&path, r#"{"weakness": {"R_Soleus": 7}}"#).unwrap();
        let e = watch.poll(&names).unwrap().unwrap_err().to_string();
        assert!(
            e.contains("c.json") && e.contains("weakness.R_Soleus"),
            "{e}"
        );
        std::fs::remove_file(&path).unwrap();
        let e = watch.poll(&names).unwrap().unwrap_err().to_string();
        assert!(e.contains("c.json: cannot read"), "{e}");
        assert!(watch.poll(&names).is_none());

        std::fs::write(&path, r#"{"contracture": {"L_Soleus": 0.8}}"#).unwrap();
        assert_eq!(watch.poll(&names).unwrap().unwrap().contracture[0], 0.8);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
