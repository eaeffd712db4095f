//! Footwear: a raised sole under each foot (a shoe lift or thick insole),
//! the usual compensation of a leg-length discrepancy (paper §6.1.7).
//!
//! An insole of thickness `t` under a foot lowers the bottom face of every
//! contact box of that foot (the bodies with contact boxes distal to the
//! side's shank, `body.shank_l`/`body.shank_r`) by `t` along the world
//! vertical at the neutral pose, keeping the top face: the sole runs under
//! heel and toes alike (a full-length lift, the form prescribed for larger
//! discrepancies; Gurney 2002, Gait & Posture 15:195). The lift is rigid and
//! massless (a lift of a few centimetres weighs well under 1 % of body
//! mass). It is not one of the paper's condition-vector entries: networks do
//! not see it as an input, they feel it through the state.

use crate::conditions::Range;
use crate::error::AnatomyError;
use crate::scaling::BODY_PARAMETERS;
use glam::{DMat3, DVec3};
use skeleton::{BodySpec, Data, Model};

/// Admissible insole thickness, m.
pub const INSOLE_RANGE: Range = Range::new(0.0, 0.10);

/// Stable names of the footwear entries (left, right), as in condition files.
pub const INSOLE_NAMES: [&str; 2] = ["footwear.insole_l", "footwear.insole_r"];

/// The shank parameters whose distal contact bodies make each foot (left, right).
const SHANKS: [&str; 2] = ["body.shank_l", "body.shank_r"];

/// Sole thickness under each foot.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footwear {
    /// Insole thickness under the left and the right foot, m (0 = barefoot).
    pub insole: [f64; 2],
}

impl Footwear {
    /// Checks both thicknesses against [`INSOLE_RANGE`]; the error names the entry.
    pub fn validate(&self) -> Result<(), AnatomyError> {
        INSOLE_NAMES.iter().zip(self.insole).try_for_each(|(name, t)| INSOLE_RANGE.check(name, t))
    }

    /// Whether both feet are barefoot.
    pub fn is_barefoot(&self) -> bool {
        self.insole == [0.0; 2]
    }
}

/// Adds the insoles of `footwear` to the contact boxes of `bodies` (see the
/// module doc); `source` names the file in errors. A foot box must have one
/// axis vertical at the neutral pose.
pub(crate) fn add_insoles(bodies: &mut [BodySpec], footwear: &Footwear, gravity: DVec3, source: &str) -> Result<(), AnatomyError> {
    footwear.validate()?;
    if footwear.is_barefoot() {
        return Ok(());
    }
    let model = Model::from_specs(bodies, gravity, source)?;
    let mut data = Data::new(&model);
    skeleton::forward_kinematics_positions(&model, &mut data, &model.neutral());
    for (shank, t) in SHANKS.iter().zip(footwear.insole) {
        if t == 0.0 {
            continue;
        }
        let shank_body = BODY_PARAMETERS.iter().find(|p| p.name == *shank).map(|p| p.bodies[0]).expect("shank parameters are body parameters");
        let root = model.body_index(shank_body).ok_or_else(|| AnatomyError::invalid(source, shank_body, "bodies", "an insole needs this shank body"))?;
        let foot: Vec<usize> = (0..model.nbodies()).filter(|&b| is_below(&model, b, root) && !model.bodies[b].contact_boxes.is_empty()).collect();
        if foot.is_empty() {
            return Err(AnatomyError::invalid(source, shank_body, "contact_boxes", "an insole needs contact boxes below the shank"));
        }
        for b in foot {
            let body_rot = data.pose[b].rot;
            for (k, bx) in bodies[b].contact_boxes.iter_mut().enumerate() {
                let box_rot = DMat3::from_cols_array_2d(&bx.pose.rotation).transpose();
                let world = body_rot * box_rot;
                let axis = (0..3).find(|&i| world.col(i).y.abs() > 1.0 - 1e-9).ok_or_else(|| {
                    AnatomyError::invalid(source, &model.bodies[b].name, format!("contact_boxes[{k}].pose"), "an insole needs a box with one axis vertical at the neutral pose")
                })?;
                let up = world.col(axis).y.signum();
                bx.size[axis] += t;
                let shift = box_rot.col(axis) * (-up * 0.5 * t);
                bx.pose.translation = (DVec3::from_array(bx.pose.translation) + shift).to_array();
            }
        }
    }
    Ok(())
}

/// Whether body `b` is `root` or one of its descendants.
fn is_below(model: &Model, b: usize, root: usize) -> bool {
    let mut at = Some(b);
    while let Some(i) = at {
        if i == root {
            return true;
        }
        at = model.bodies[i].parent;
    }
    false
}
