//! A conditions file watched while the viewer runs: each change that reads
//! as valid conditions is applied; a change that does not (a half-written
//! file, a typo, a removed file) is reported, naming the file and the
//! entry, and the conditions in use stay as they are.

use csn_runtime::Conditions;
use std::path::{Path, PathBuf};

/// Seconds between looks at the watched file.
pub const WATCH_INTERVAL_S: f64 = 0.5;

/// The watched file and what it held when last looked at.
pub struct ConditionsWatch {
    path: PathBuf,
    /// Content seen last (`Err`: why it could not be read), so that each change is reported once.
    seen: Result<Vec<u8>, String>,
}

impl ConditionsWatch {
    /// Watches `path`; its present content counts as already applied.
    pub fn new(path: &Path) -> ConditionsWatch {
        ConditionsWatch {
            path: path.to_path_buf(),
            seen: read(path),
        }
    }

    /// The watched file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `None` while the file is unchanged; after a change, the conditions it
    /// now holds, or the error that keeps them from being used.
    pub fn poll(&mut self, unit_names: &[String]) -> Option<Result<Conditions, String>> {
        let now = read(&self.path);
        if now == self.seen {
            return None;
        }
        self.seen = now;
        let file = self.path.display().to_string();
        Some(match &self.seen {
            Ok(bytes) => {
                let text =
                    std::str::from_utf8(bytes).map_err(|e| format!("{file}: not UTF-8 text: {e}"));
                text.and_then(|t| {
                    Conditions::from_json(t, &file, unit_names).map_err(|e| e.to_string())
                })
            }
            Err(e) => Err(e.clone()),
        })
    }
}

fn read(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))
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
        let e = watch.poll(&names).unwrap().unwrap_err();
        assert!(e.contains("c.json"), "{e}");
        assert!(
            watch.poll(&names).is_none(),
            "the same bad content is reported once"
        );
        std::fs::write(&path, r#"{"weakness": {"R_Soleus": 7}}"#).unwrap();
        let e = watch.poll(&names).unwrap().unwrap_err();
        assert!(
            e.contains("c.json") && e.contains("weakness.R_Soleus"),
            "{e}"
        );
        std::fs::remove_file(&path).unwrap();
        let e = watch.poll(&names).unwrap().unwrap_err();
        assert!(e.contains("c.json: cannot read"), "{e}");
        assert!(watch.poll(&names).is_none());

        std::fs::write(&path, r#"{"contracture": {"L_Soleus": 0.8}}"#).unwrap();
        assert_eq!(watch.poll(&names).unwrap().unwrap().contracture[0], 0.8);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
