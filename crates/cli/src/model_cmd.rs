//! `gaitnet model`: describe a musculoskeletal model, or compare two.

use crate::models::load_anatomy;
use anatomy::analysis::{CAPACITY_ACTIONS, capacity, segment_masses};
use anatomy::format::Side;
use clap::{Args, Subcommand};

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
    /// Compare two models: segment masses and peak joint torque capacity.
    Compare {
        /// First model file (or `gaitnet`).
        a: String,
        /// Second model file (or `gaitnet`).
        b: String,
    },
}

pub fn run(args: &ModelArgs) -> Result<(), String> {
    match &args.command {
        ModelCommand::Info { path, json } => info(path.as_deref(), *json),
        ModelCommand::Compare { a, b } => compare(a, b),
    }
}

fn info(path: Option<&str>, json: bool) -> Result<(), String> {
    let (a, label) = load_anatomy(path)?;
    let s = &a.skeleton;
    let (mtus, legs, mass, height) = (a.muscles.len(), a.leg_units().len(), s.total_mass(), a.height());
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

fn compare(a: &str, b: &str) -> Result<(), String> {
    let (ma, la) = load_anatomy(Some(a))?;
    let (mb, lb) = load_anatomy(Some(b))?;
    println!("{:28} {:>14} {:>14}", "", la, lb);
    println!("{:28} {:>14.2} {:>14.2}", "total mass, kg", ma.skeleton.total_mass(), mb.skeleton.total_mass());
    println!("{:28} {:>14.3} {:>14.3}", "height, m", ma.height(), mb.height());
    println!("{:28} {:>14} {:>14}", "MTUs (legs)", format!("{} ({})", ma.muscles.len(), ma.leg_units().len()), format!("{} ({})", mb.muscles.len(), mb.leg_units().len()));
    println!("segment masses, kg");
    let mbm = segment_masses(&mb.skeleton);
    for (name, mass) in segment_masses(&ma.skeleton) {
        let other = mbm.iter().find(|(n, _)| *n == name).map_or("—".to_string(), |x| format!("{:.2}", x.1));
        println!("  {name:26} {mass:>14.2} {other:>14}");
    }
    println!("peak maximal isometric torque (right side, all agonists at a = 1, over the DoF's range of motion), N·m");
    for action in CAPACITY_ACTIONS {
        let ca = capacity(&ma, action, Side::Right, None, 30)?;
        let cb = capacity(&mb, action, Side::Right, None, 30)?;
        println!("  {action:26} {:>14.1} {:>14.1}", ca.peak_nm, cb.peak_nm);
    }
    Ok(())
}
