//! `gaitnet report RUN_DIR`: the clinical gait report of a run folder
//! (written by `gaitnet simulate`, with or without `--playback`) into
//! `RUN_DIR/report` or `--out`: `report.json`, CSV tables, PNG figures,
//! motion exports and `index.html` (see the `gait_analysis` crate).

use crate::error::CliError;
use clap::Args;
use gait_analysis::Trajectory;
use gait_analysis::norms::Norms;
use gait_analysis::report::{analyse, write_report};
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct ReportArgs {
    /// Run folder (trajectory.csv, contacts.csv, model.json, …).
    run_dir: PathBuf,
    /// Output folder; default RUN_DIR/report.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Normative reference file; default the shipped assets/gait_norms.json.
    #[arg(long)]
    norms: Option<PathBuf>,
}

/// Analyses `run_dir` and writes the report into `out`; prints a summary line.
pub fn report(run_dir: &Path, out: &Path, norms: Option<&Path>) -> Result<(), CliError> {
    let (trajectory, model) = Trajectory::read(run_dir)?;
    let norms = match norms {
        Some(p) => Norms::load(p),
        None => Norms::shipped(),
    }?;
    let cut_short = cut_short(run_dir)?;
    let analysis = match analyse(&model, &trajectory, &norms, &run_dir.display().to_string()) {
        Ok(analysis) => analysis,
        Err(source) => {
            return Err(match cut_short {
                Some(how) => CliError::CutShort {
                    run_dir: run_dir.to_path_buf(),
                    how,
                    source,
                },
                None => source.into(),
            });
        }
    };
    if let Some(how) = &cut_short {
        println!("note: the run was {how}; the report covers the cycles simulated before it");
    }
    write_report(&analysis, &model, &trajectory, &norms, out)?;
    let st = |n: &str| {
        analysis
            .spatiotemporal
            .get(n)
            .and_then(|r| r.both)
            .map_or(f64::NAN, |s| s.mean)
    };
    println!(
        "{} cycles: speed {:.2} m/s, cadence {:.1} steps/min, stride {:.3} m, stance {:.1} %, GPS {:.2} deg; wrote {}",
        analysis.cycles.len(),
        st("speed"),
        st("cadence"),
        st("stride_length"),
        st("stance"),
        analysis.gps.overall,
        out.join("index.html").display()
    );
    Ok(())
}

/// How the run in `run_dir` was cut short ("interrupted at t = 1.03 s",
/// "stopped by an error at …"), from its `summary.json`; `None` when it ran
/// to its horizon or termination, or has no summary (a folder written by another tool).
fn cut_short(run_dir: &Path) -> Result<Option<String>, CliError> {
    let path = run_dir.join("summary.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(None);
    };
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|source| CliError::InvalidJson { path, source })?;
    let at = summary["simulated_s"].as_f64().unwrap_or(0.0);
    Ok(match summary["ended_by"].as_str() {
        Some("interrupted") => Some(format!("interrupted at t = {at:.2} s")),
        Some("error") => Some(format!(
            "stopped by an error at t = {at:.2} s ({})",
            summary["error"].as_str().unwrap_or("no message")
        )),
        _ => None,
    })
}

pub fn run(args: &ReportArgs) -> Result<(), CliError> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.run_dir.join("report"));
    report(&args.run_dir, &out, args.norms.as_deref())
}
