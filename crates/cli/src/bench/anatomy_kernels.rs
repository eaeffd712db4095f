//! Kernels of the model: reading and building the shipped musculoskeletal
//! model from its JSON file, and scaling it to other body proportions
//! (skeleton, muscle paths and parameters retargeted), as a slider change does.

use super::Kernel;
use crate::error::CliError;
use anatomy::{Anatomy, BodyParameters, Footwear, Retargeter};
use std::hint::black_box;

struct LoadModel {
    text: String,
}

impl Kernel for LoadModel {
    fn key(&self) -> &str {
        "model_load"
    }
    fn name(&self) -> &str {
        "shipped model: parse + build"
    }
    fn calls_divisor(&self) -> usize {
        200
    }
    fn run(&mut self, _i: usize) -> Result<(), CliError> {
        black_box(
            Anatomy::parse(&self.text, "model.json")
                .map_err(CliError::at("the shipped model parses"))?,
        );
        Ok(())
    }
}

struct Retarget {
    retargeter: Retargeter,
    params: BodyParameters,
}

impl Kernel for Retarget {
    fn key(&self) -> &str {
        "retarget"
    }
    fn name(&self) -> &str {
        "body proportions: scale + retarget"
    }
    fn calls_divisor(&self) -> usize {
        200
    }
    fn run(&mut self, _i: usize) -> Result<(), CliError> {
        black_box(
            self.retargeter
                .scale(&self.params, &Footwear::default())
                .map_err(CliError::at("the bench proportions are in range"))?,
        );
        Ok(())
    }
}

/// Model load and retargeting on the shipped model (three body parameters off 1).
pub fn kernels() -> Result<Vec<Box<dyn Kernel>>, CliError> {
    let text = anatomy::SHIPPED_MODEL_JSON.to_string();
    let retargeter = Retargeter::new(Anatomy::parse(&text, "model.json")?)?;
    let mut params = BodyParameters::default();
    for (name, v) in [
        ("body.thigh_l", 1.08),
        ("body.shank_r", 0.93),
        ("body.torso", 1.1),
    ] {
        params.set(name, v)?;
    }
    Ok(vec![
        Box::new(LoadModel { text }),
        Box::new(Retarget { retargeter, params }),
    ])
}
