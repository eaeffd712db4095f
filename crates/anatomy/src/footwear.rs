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
use skeleton::model::BoxShape;
use skeleton::spatial::Transform;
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
        INSOLE_NAMES
            .iter()
            .zip(self.insole)
            .try_for_each(|(name, t)| INSOLE_RANGE.check(name, t))
    }

    /// Whether both feet are barefoot.
    pub fn is_barefoot(&self) -> bool {
        self.insole == [0.0; 2]
    }
}

/// Adds the insoles of `footwear` to the contact boxes of `bodies` (see the
/// module doc); `source` names the file in errors. A foot box must have one
/// axis vertical at the neutral pose.
pub(crate) fn add_insoles(
    bodies: &mut [BodySpec],
    footwear: &Footwear,
    gravity: DVec3,
    source: &str,
) -> Result<(), AnatomyError> {
    footwear.validate()?;
    if footwear.is_barefoot() {
        return Ok(());
    }
    let model = Model::from_specs(bodies, gravity, source)?;
    let neutral = neutral_poses(&model);
    for (side, t) in footwear.insole.into_iter().enumerate() {
        if t == 0.0 {
            continue;
        }
        for b in foot_bodies(&model, side, source)? {
            for (k, bx) in bodies[b].contact_boxes.iter_mut().enumerate() {
                let box_rot = DMat3::from_cols_array_2d(&bx.pose.rotation).transpose();
                let (axis, up) = vertical_axis(neutral[b].rot * box_rot).ok_or_else(|| {
                    AnatomyError::invalid(
                        source,
                        &model.bodies[b].name,
                        format!("contact_boxes[{k}].pose"),
                        "an insole needs a box with one axis vertical at the neutral pose",
                    )
                })?;
                bx.size[axis] += t;
                let shift = box_rot.col(axis) * (-up * 0.5 * t);
                bx.pose.translation = (DVec3::from_array(bx.pose.translation) + shift).to_array();
            }
        }
    }
    Ok(())
}

/// The insoles of a model shod with `footwear`, for display: per contact box
/// of a shod foot, its body and the bottom slab of the box as thick as the
/// insole, in the body's link frame. Boxes without a vertical axis are skipped.
pub fn insole_slabs(
    model: &Model,
    footwear: &Footwear,
) -> Result<Vec<(usize, BoxShape)>, AnatomyError> {
    let neutral = neutral_poses(model);
    let mut out = Vec::new();
    for (side, t) in footwear.insole.into_iter().enumerate() {
        if t == 0.0 {
            continue;
        }
        for b in foot_bodies(model, side, &model.source)? {
            for bx in &model.bodies[b].contact_boxes {
                if let Some((axis, up)) = vertical_axis(neutral[b].rot * bx.pose.rot) {
                    let mut size = bx.size;
                    size[axis] = t;
                    let pos =
                        bx.pose.pos + bx.pose.rot.col(axis) * (-up * 0.5 * (bx.size[axis] - t));
                    out.push((
                        b,
                        BoxShape {
                            pose: Transform {
                                rot: bx.pose.rot,
                                pos,
                            },
                            size,
                        },
                    ));
                }
            }
        }
    }
    Ok(out)
}

/// World poses of the bodies at the neutral pose.
fn neutral_poses(model: &Model) -> Vec<Transform> {
    let mut data = Data::new(model);
    skeleton::forward_kinematics_positions(model, &mut data, &model.neutral());
    data.pose
}

/// The bodies with contact boxes at or below the shank of `side` (0 left, 1 right).
fn foot_bodies(model: &Model, side: usize, source: &str) -> Result<Vec<usize>, AnatomyError> {
    let shank = BODY_PARAMETERS
        .iter()
        .find(|p| p.name == SHANKS[side])
        .map(|p| p.bodies[0])
        .expect("shank parameters are body parameters");
    let root = model.body_index(shank).ok_or_else(|| {
        AnatomyError::invalid(source, shank, "bodies", "an insole needs this shank body")
    })?;
    let foot: Vec<usize> = (0..model.nbodies())
        .filter(|&b| is_below(model, b, root) && !model.bodies[b].contact_boxes.is_empty())
        .collect();
    if foot.is_empty() {
        return Err(AnatomyError::invalid(
            source,
            shank,
            "contact_boxes",
            "an insole needs contact boxes below the shank",
        ));
    }
    Ok(foot)
}

/// The box axis (index, and +1 if it points up, −1 if down) that is vertical for box-to-world rotation `world`.
fn vertical_axis(world: DMat3) -> Option<(usize, f64)> {
    (0..3)
        .find(|&i| world.col(i).y.abs() > 1.0 - 1e-9)
        .map(|i| (i, world.col(i).y.signum()))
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
