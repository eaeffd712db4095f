//! `gaitnet model`: describe a musculoskeletal model, check whether it is fit
//! to walk, compare two, or export one for OpenSim.

use crate::error::CliError;
use crate::models::load_anatomy;
use anatomy::analysis::{CAPACITY_ACTIONS, capacity, segment_masses};
use anatomy::format::Side;
use anatomy_builder::physiology;
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct ModelArgs {
    #[command(subcommand)]
    command: ModelCommand,
}

#[derive(Subcommand)]
enum ModelCommand {
    /// Bodies, DoFs, MTUs, mass and height of a model (default: the shipped model).
    Info {
        /// Model file, or `gaitnet` for the GaitNet files of the shared folder.
        path: Option<String>,
        /// Print one JSON object (keys bodies, nq, nv, mtus, leg_mtus, mass_kg, height_m).
        #[arg(long)]
        json: bool,
    },
    /// Is the model fit to walk? Peak isometric torques against Anderson et al.
    /// 2007, moment arms, every leg unit's fibre length over the normative
    /// gait cycle, passive torques near the ROM ends and over the cycle
    /// (`anatomy_builder::physiology`), each against its published band.
    Check {
        /// Model file, or `gaitnet` for the GaitNet files of the shared folder (default: the shipped model).
        path: Option<String>,
        /// Print one JSON object (keys ok, failures, peak_isometric_torques, moment_arms,
        /// fibre_lengths, passive_rom_ends, passive_gait_cycle, ...).
        #[arg(long)]
        json: bool,
    },
    /// Compare two models: segment masses and peak joint torque capacity.
    Compare {
        /// First model file (or `gaitnet`).
        a: String,
        /// Second model file (or `gaitnet`).
        b: String,
    },
    /// Write the model as an OpenSim 4.x model file (bodies, joints,
    /// DeGrooteFregly2016 muscles; docs/opensim.md lists the mappings).
    Export {
        /// The OpenSim model file to write (.osim).
        #[arg(long)]
        osim: PathBuf,
        /// Model file, or `gaitnet` for the GaitNet files of the shared folder (default: the shipped model).
        path: Option<String>,
    },
}

pub fn run(args: &ModelArgs) -> Result<(), CliError> {
    match &args.command {
        ModelCommand::Info { path, json } => info(path.as_deref(), *json),
        ModelCommand::Check { path, json } => check(path.as_deref(), *json),
        ModelCommand::Compare { a, b } => compare(a, b),
        ModelCommand::Export { osim, path } => export(path.as_deref(), osim),
    }
}

fn info(path: Option<&str>, json: bool) -> Result<(), CliError> {
    let (a, label) = load_anatomy(path)?;
    let s = &a.skeleton;
    let (mtus, legs, mass, height) = (
        a.muscles.len(),
        a.leg_units().len(),
        s.total_mass(),
        a.height(),
    );
    if json {
        let v = serde_json::json!({
            "bodies": s.nbodies(), "nq": s.nq, "nv": s.nv, "mtus": mtus, "leg_mtus": legs, "mass_kg": mass, "height_m": (height * 1e4).round() / 1e4,
        });
        println!("{v}");
    } else {
        println!("model     {label}");
        println!("bodies    {}", s.nbodies());
        println!("nq, nv    {}, {}", s.nq, s.nv);
        println!("MTUs      {mtus} ({legs} in the legs)");
        println!("mass      {mass:.2} kg");
        println!("height    {height:.3} m");
        println!("{}", a.file.description);
    }
    Ok(())
}

fn export(path: Option<&str>, osim: &Path) -> Result<(), CliError> {
    let (a, label) = load_anatomy(path)?;
    gait_analysis::output::write_atomically(osim, anatomy::osim::osim_model(&a).as_bytes())?;
    println!(
        "wrote {}: {label}, {} bodies, {} coordinates, {} muscles; approximations:",
        osim.display(),
        a.skeleton.nbodies(),
        a.skeleton.nv,
        a.muscles.len()
    );
    for line in anatomy::osim::approximations(&a) {
        println!("  - {line}");
    }
    Ok(())
}

fn check(path: Option<&str>, json: bool) -> Result<(), CliError> {
    let (a, label) = load_anatomy(path)?;
    let r = physiology::check(&a).map_err(|source| CliError::ModelCheck {
        label: label.clone(),
        source: Box::new(source),
    })?;
    if json {
        println!("{}", r.to_json());
        return Ok(());
    }
    let mark = |ok: bool| if ok { "  " } else { "!!" };
    println!("model {label}");
    println!(
        "peak maximal isometric torque, right side, all agonists at a = 1 (Anderson et al. 2007, mean ± 2 SD, x {:.3} for this body's mass x height)",
        r.strength_scale
    );
    for t in &r.torques {
        let ok = t.magnitude_ok() && t.angle_ok();
        println!(
            "{} {:24} {:7.1} N·m at {:6.1}°   band {:.0}–{:.0} N·m, peak at {:.0}…{:.0}° (mean {:.0}°)",
            mark(ok),
            t.band.action,
            t.peak_nm,
            t.at_deg,
            t.band_nm.0,
            t.band_nm.1,
            t.band.peak_at_deg.0,
            t.band.peak_at_deg.1,
            t.band.peak_mean_deg
        );
    }
    println!("moment arms, right side, mm");
    for m in &r.moment_arms {
        let (text, ok) = match m.mm {
            Some(x) => (
                format!("{x:6.1}"),
                (m.band.band_mm.0..=m.band.band_mm.1).contains(&x),
            ),
            None => ("     —".to_string(), true),
        };
        println!(
            "{} {:24} {:18} at {:5.1}°: {text}   band {:.0}–{:.0}",
            mark(ok),
            m.band.unit,
            m.band.action,
            m.band.angle_deg,
            m.band.band_mm.0,
            m.band.band_mm.1
        );
    }
    let (lo, hi) = anatomy_builder::generator::FIBRE_BAND;
    println!(
        "normalised fibre length over standing and the normative gait cycle (band {lo}–{hi}; the lower bound while active)"
    );
    for f in &r.fibres {
        let ok = f.max <= hi + physiology::FIBRE_TOLERANCE
            && f.min_active >= lo - physiology::FIBRE_TOLERANCE;
        println!(
            "{} {:34} {:5.2}–{:5.2}, {:5.2} while active",
            mark(ok),
            f.unit,
            f.min,
            f.max,
            f.min_active
        );
    }
    println!(
        "passive joint torque at 90 % of the ROM ends, resisting (bound {:.0} N·m)",
        physiology::ROM_END_PASSIVE_BOUND_NM
    );
    for p in &r.rom_ends {
        println!(
            "{} {:12} at {:7.1}°: {:8.1} N·m",
            mark(p.resisting_nm.abs() < physiology::ROM_END_PASSIVE_BOUND_NM),
            p.dof,
            p.at_deg,
            p.resisting_nm
        );
    }
    let (t, dof, phase) = &r.cycle_passive;
    println!(
        "{} largest passive joint torque over the gait cycle: {t:.1} N·m on {dof} at {:.0} % (bound {:.1} N·m)",
        mark(*t < r.cycle_passive_bound_nm),
        phase * 100.0,
        r.cycle_passive_bound_nm
    );
    let failures = r.failures();
    if failures.is_empty() {
        println!("fit to walk: every figure is inside its band");
    } else {
        println!(
            "fit to walk: no, {} figures outside their bands (marked !!)",
            failures.len()
        );
    }
    Ok(())
}

fn compare(a: &str, b: &str) -> Result<(), CliError> {
    let (ma, la) = load_anatomy(Some(a))?;
    let (mb, lb) = load_anatomy(Some(b))?;
    println!("{:28} {:>14} {:>14}", "", la, lb);
    println!(
        "{:28} {:>14.2} {:>14.2}",
        "total mass, kg",
        ma.skeleton.total_mass(),
        mb.skeleton.total_mass()
    );
    println!(
        "{:28} {:>14.3} {:>14.3}",
        "height, m",
        ma.height(),
        mb.height()
    );
    println!(
        "{:28} {:>14} {:>14}",
        "MTUs (legs)",
        format!("{} ({})", ma.muscles.len(), ma.leg_units().len()),
        format!("{} ({})", mb.muscles.len(), mb.leg_units().len())
    );
    println!("segment masses, kg");
    let mbm = segment_masses(&mb.skeleton);
    for (name, mass) in segment_masses(&ma.skeleton) {
        let other = mbm
            .iter()
            .find(|(n, _)| *n == name)
            .map_or("—".to_string(), |x| format!("{:.2}", x.1));
        println!("  {name:26} {mass:>14.2} {other:>14}");
    }
    println!(
        "peak maximal isometric torque (right side, all agonists at a = 1, over the DoF's range of motion), N·m"
    );
    for action in CAPACITY_ACTIONS {
        let ca = capacity(&ma, action, Side::Right, None, 30)?;
        let cb = capacity(&mb, action, Side::Right, None, 30)?;
        println!("  {action:26} {:>14.1} {:>14.1}", ca.peak_nm, cb.peak_nm);
    }
    Ok(())
}
