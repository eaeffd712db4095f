//! OpenSim storage files (`.mot`, `.sto`): a header of `key=value` lines
//! (`version`, `nRows`, `nColumns`, `inDegrees`, ...) and free text, ended
//! by `endheader`, then a line of column labels (`time` first) and the rows.
//!
//! Both header styles OpenSim writes are read: the `Storage` class's, whose
//! first line is the table's name (`Coordinates` for an inverse-kinematics
//! result), and `STOFileAdapter`'s, which starts with a `key=value` line and
//! has no name. `nRows` and `nColumns` are checked against the data where
//! the header gives them. Cells are separated by tabs (a line without a tab
//! is split at whitespace, as older files are); padding around a cell and a
//! trailing tab are ignored.
//!
//! The writer, [`write_storage`], writes the `Storage` style with `version=1`.

use std::fmt::Write as _;
use thiserror::Error;

/// A parsed storage file.
#[derive(Clone, Debug, PartialEq)]
pub struct Storage {
    /// The table's name: the first header line when it is not a `key=value` line, else empty.
    pub name: String,
    /// The header lines after the name, up to `endheader`, trimmed, empty ones left out.
    pub header: Vec<String>,
    /// `inDegrees=yes` (`Some(true)`) or `=no` (`Some(false)`); `None` where the header has no such line.
    pub in_degrees: Option<bool>,
    /// Column labels, `time` first.
    pub columns: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

/// A storage file that cannot be read; `file` names it.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{file}: {message}")]
pub struct StorageError {
    /// Path or label of the file.
    pub file: String,
    /// What is wrong, with the line or field.
    pub message: String,
}

fn error(file: &str, message: impl Into<String>) -> StorageError {
    StorageError {
        file: file.to_string(),
        message: message.into(),
    }
}

/// The cells of a header-less line (see the module docs).
fn cells(line: &str) -> Vec<&str> {
    let line = line.trim_end();
    if line.contains('\t') {
        line.split('\t').map(str::trim).collect()
    } else {
        line.split_whitespace().collect()
    }
}

/// Parses `.mot`/`.sto` text; `file` names it in errors.
pub fn read_storage(text: &str, file: &str) -> Result<Storage, StorageError> {
    let mut lines = text.lines();
    let first = lines
        .next()
        .ok_or_else(|| error(file, "empty file"))?
        .trim();
    let mut header_lines: Vec<&str> = vec![];
    let name = if first.contains('=') || first == "endheader" {
        header_lines.push(first);
        String::new()
    } else {
        first.to_string()
    };
    let mut ended = header_lines.first() == Some(&"endheader");
    if !ended {
        for line in lines.by_ref() {
            let line = line.trim();
            if line == "endheader" {
                ended = true;
                break;
            }
            header_lines.push(line);
        }
    }
    if !ended {
        return Err(error(file, "no endheader line"));
    }
    header_lines.retain(|l| !l.is_empty() && *l != "endheader");
    let (mut rows_n, mut cols_n, mut in_degrees) = (None, None, None);
    for line in &header_lines {
        if let Some((k, v)) = line.split_once('=') {
            let (k, v) = (k.trim(), v.trim());
            let count = || {
                v.parse::<usize>()
                    .map_err(|_| error(file, format!("header {k}: '{v}' is not a count")))
            };
            match k {
                "nRows" => rows_n = Some(count()?),
                "nColumns" => cols_n = Some(count()?),
                "inDegrees" => {
                    in_degrees = Some(match v {
                        "yes" => true,
                        "no" => false,
                        _ => {
                            return Err(error(
                                file,
                                format!("header inDegrees: '{v}' is neither yes nor no"),
                            ));
                        }
                    })
                }
                _ => {}
            }
        }
    }
    let columns: Vec<String> = cells(
        lines
            .next()
            .ok_or_else(|| error(file, "no column labels after endheader"))?,
    )
    .into_iter()
    .map(str::to_string)
    .collect();
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let r: Vec<f64> = cells(line)
            .into_iter()
            .map(str::parse::<f64>)
            .collect::<Result<_, _>>()
            .map_err(|e| error(file, format!("data row {i}: {e}")))?;
        if r.len() != columns.len() {
            return Err(error(
                file,
                format!(
                    "data row {i}: {} values for {} columns",
                    r.len(),
                    columns.len()
                ),
            ));
        }
        rows.push(r);
    }
    if rows_n.is_some_and(|n| n != rows.len()) || cols_n.is_some_and(|n| n != columns.len()) {
        return Err(error(
            file,
            format!(
                "header nRows={} nColumns={}, the data have {} rows of {} columns",
                rows_n.map_or("(none)".into(), |n| n.to_string()),
                cols_n.map_or("(none)".into(), |n| n.to_string()),
                rows.len(),
                columns.len()
            ),
        ));
    }
    Ok(Storage {
        name,
        header: header_lines.iter().map(|l| l.to_string()).collect(),
        in_degrees,
        columns,
        rows,
    })
}

/// [`read_storage`] of the file at `path`.
pub fn load_storage(path: &std::path::Path) -> Result<Storage, StorageError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| error(&file, e.to_string()))?;
    read_storage(&text, &file)
}

/// The storage text of `rows` under `columns` (`time` first), the table named `name`.
pub fn write_storage(
    name: &str,
    in_degrees: bool,
    columns: &[String],
    rows: &[Vec<f64>],
) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "{name}\nversion=1\nnRows={}\nnColumns={}\ninDegrees={}\nendheader\n",
        rows.len(),
        columns.len(),
        if in_degrees { "yes" } else { "no" }
    );
    s.push_str(&columns.join("\t"));
    s.push('\n');
    for r in rows {
        let cells: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
        s.push_str(&cells.join("\t"));
        s.push('\n');
    }
    s
}

impl Storage {
    /// The index of the column labelled `label`.
    pub fn column(&self, label: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == label)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_header_styles_are_read() {
        let columns = ["time".to_string(), "a".to_string()];
        let text = write_storage(
            "Coordinates",
            true,
            &columns,
            &[vec![0.0, 1.5], vec![0.01, 2.0]],
        );
        let s = read_storage(&text, "k.mot").unwrap();
        assert_eq!(
            (s.name.as_str(), s.in_degrees, s.columns.len(), s.rows.len()),
            ("Coordinates", Some(true), 2, 2)
        );
        assert_eq!(s.rows[1], vec![0.01, 2.0]);
        // STOFileAdapter: no name, no counts; padded cells and a trailing tab (as OpenSim's IK writes).
        let adapter = "inDegrees=no\nDataType=double\nversion=3\nendheader\ntime\ta\t\n      0\t   1\t\n0.5\t2\n";
        let s = read_storage(adapter, "a.sto").unwrap();
        assert_eq!(
            (s.name.as_str(), s.in_degrees, s.columns.len()),
            ("", Some(false), 2)
        );
        assert_eq!(s.rows, vec![vec![0.0, 1.0], vec![0.5, 2.0]]);
        assert_eq!(s.header.len(), 3);
        let broken = text.replacen("nRows=", "nRows=1", 1);
        let e = read_storage(&broken, "k.mot").unwrap_err().to_string();
        assert!(e.starts_with("k.mot: ") && e.contains("nRows=12"), "{e}");
        let e = read_storage("name\nversion=1\n", "n.mot")
            .unwrap_err()
            .to_string();
        assert!(e.contains("endheader"), "{e}");
    }
}
