//! `gaitnet convert`: MASS-XML skeleton and muscles to the project's model file.

use crate::error::CliError;
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct ConvertArgs {
    /// MASS skeleton XML.
    skeleton: PathBuf,
    /// MASS muscle XML.
    muscles: PathBuf,
    /// Output model file (JSON).
    out: PathBuf,
}

pub fn run(args: &ConvertArgs) -> Result<(), CliError> {
    let file = anatomy_builder::convert::convert_mass(&args.skeleton, &args.muscles)?;
    // Check that the result loads before writing it.
    let model = anatomy::Anatomy::from_file(file.clone(), &args.out.display().to_string())?;
    std::fs::write(&args.out, file.to_json()).map_err(|source| CliError::Write {
        path: args.out.clone(),
        source,
    })?;
    println!(
        "wrote {} ({} bodies, {} MTUs)",
        args.out.display(),
        model.skeleton.nbodies(),
        model.muscles.len()
    );
    Ok(())
}
