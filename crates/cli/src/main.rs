//! `gaitnet`: the command-line front end of the gait simulator.

mod bench;
mod convert;
mod error;
mod interrupt;
mod model_cmd;
mod models;
mod report;
mod simulate;
mod soak;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "gaitnet",
    version,
    about = "Predictive gait simulator: benchmarks and tools"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Time the dynamics kernels (µs per call, median and minimum over interleaved rounds).
    Bench(bench::BenchArgs),
    /// Run the environment headless and write the trajectory, contacts, activations and rewards.
    Simulate(simulate::SimulateArgs),
    /// Describe (`info`) or compare (`compare`) musculoskeletal models.
    Model(model_cmd::ModelArgs),
    /// Convert a MASS-XML model (skeleton + muscles) to the project's model file.
    Convert(convert::ConvertArgs),
    /// Episodes back to back over the shipped policy's domain and the presets, both coordinators: a summary of how each ended and of memory over time.
    Soak(soak::SoakArgs),
    /// Clinical gait report of a run folder: events, spatiotemporal table, kinematics against norms, kinetics, muscles, GPS, exports.
    Report(report::ReportArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Bench(args) => bench::run(&args),
        Command::Model(args) => model_cmd::run(&args),
        Command::Convert(args) => convert::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Soak(args) => soak::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gaitnet: {e}");
            ExitCode::FAILURE
        }
    }
}
