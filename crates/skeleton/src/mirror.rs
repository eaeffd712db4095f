//! Left/right mirroring about the sagittal plane `x = 0`.
//!
//! Bodies pair by name: a trailing `L`/`R` (`FemurL`/`FemurR`) or a leading
//! `L_`/`R_` (`L_Femur`/`R_Femur`); other bodies are their own twin. The
//! reflection `M = diag(−1, 1, 1)` maps polar vectors (positions, linear
//! velocities, forces) to `(−x, y, z)` and pseudo-vectors (rotation vectors,
//! angular velocities, moments) to `(x, −y, −z)`; a quaternion `(x, y, z, w)`
//! becomes `(x, −y, −z, w)`. Revolute angles map with the sign relating the
//! mirrored axis to the twin's axis. Mirroring needs twins to have mirrored
//! joint frames (`R_twin = M R M`); [`Model::mirror_available`] says whether they do.

use crate::model::{JointKind, MirrorPair, Model};
use glam::{DMat3, DVec3};

const M: DMat3 = DMat3::from_cols(DVec3::new(-1.0, 0.0, 0.0), DVec3::Y, DVec3::Z);

/// The side of a name with the unit convention's prefix (`L_…` left, `R_…`
/// right) and the rest of the name; `None` without such a prefix.
pub fn split_side_prefix(name: &str) -> Option<(Side, &str)> {
    name.strip_prefix("L_")
        .map(|rest| (Side::Left, rest))
        .or_else(|| name.strip_prefix("R_").map(|rest| (Side::Right, rest)))
}

/// Why [`Model::mirror`] cannot mirror a vector.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MirrorError {
    /// The model is not left/right symmetric; the message says where.
    #[error("{0}")]
    Unavailable(String),
    /// The vector has the wrong length for its kind.
    #[error("vector has length {got}, expected {expected}")]
    Length {
        /// Length given.
        got: usize,
        /// Length nq or nv.
        expected: usize,
    },
}

/// A side of the body (the subject's left is +x; crate docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The subject's left (+x).
    Left,
    /// The subject's right (−x).
    Right,
}

impl Side {
    /// Left, then right.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// 0 for left, 1 for right.
    pub fn index(self) -> usize {
        self as usize
    }

    /// +1 on the left (x > 0), −1 on the right.
    pub fn lateral(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The other side.
    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// `left` or `right`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// The name of the mirror twin of `name`, if it follows a left/right
/// convention: the `L_`/`R_` prefix of units, else a final `L`/`R` (bodies).
pub fn twin_name(name: &str) -> Option<String> {
    let swap = |c: char| if c == 'L' { 'R' } else { 'L' };
    if let Some((_, rest)) = split_side_prefix(name) {
        return Some(format!("{}_{rest}", swap(name.chars().next()?)));
    }
    let last = name.chars().last()?;
    if name.len() > 1 && (last == 'L' || last == 'R') {
        return Some(format!("{}{}", &name[..name.len() - 1], swap(last)));
    }
    None
}

#[inline]
fn mirror_pseudo(v: DVec3) -> DVec3 {
    DVec3::new(v.x, -v.y, -v.z)
}

fn rot_close(a: &DMat3, b: &DMat3) -> bool {
    (*a - *b).to_cols_array().iter().all(|x| x.abs() < 1e-6)
}

pub(crate) fn build_mirror_map(model: &Model) -> Result<Vec<MirrorPair>, String> {
    let mut map = Vec::with_capacity(model.nbodies());
    for (i, b) in model.bodies.iter().enumerate() {
        let twin = match twin_name(&b.name) {
            Some(t) => model
                .body_index(&t)
                .ok_or_else(|| format!("body '{}' has no twin '{t}'", b.name))?,
            None => i,
        };
        let t = &model.bodies[twin];
        let parent_twin = b.parent.map(|p| {
            twin_name(&model.bodies[p].name)
                .and_then(|n| model.body_index(&n))
                .unwrap_or(p)
        });
        if t.parent != parent_twin {
            return Err(format!(
                "bodies '{}' and '{}' have parents that are not twins",
                b.name, t.name
            ));
        }
        if !rot_close(&t.placement.rot, &(M * b.placement.rot * M)) {
            return Err(format!(
                "joint frames of '{}' and '{}' are not mirror images",
                b.name, t.name
            ));
        }
        let revolute_sign = match (b.joint, t.joint) {
            (JointKind::Revolute { axis: a }, JointKind::Revolute { axis: at }) => {
                let m = mirror_pseudo(a);
                if (m - at).length() < 1e-6 {
                    1.0
                } else if (m + at).length() < 1e-6 {
                    -1.0
                } else {
                    return Err(format!(
                        "revolute axes of '{}' and '{}' are not mirror images",
                        b.name, t.name
                    ));
                }
            }
            (x, y) if std::mem::discriminant(&x) == std::mem::discriminant(&y) => 1.0,
            _ => {
                return Err(format!(
                    "bodies '{}' and '{}' have different joint types",
                    b.name, t.name
                ));
            }
        };
        map.push(MirrorPair {
            twin,
            revolute_sign,
        });
    }
    Ok(map)
}

/// Which kind of vector is being mirrored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointVector {
    /// A configuration (length nq).
    Configuration,
    /// A velocity, acceleration or joint-force vector (length nv).
    Tangent,
}

impl Model {
    /// True when the model is left/right symmetric in its joint structure, so
    /// that [`Model::mirror`] is available.
    pub fn mirror_available(&self) -> Result<(), MirrorError> {
        match &self.mirror_error {
            Some(e) => Err(MirrorError::Unavailable(e.clone())),
            None => Ok(()),
        }
    }

    /// Mirrors a configuration (`kind = Configuration`, length nq) or a joint-space
    /// velocity/acceleration/force (`kind = Tangent`, length nv) about the sagittal plane.
    pub fn mirror(&self, x: &[f64], kind: JointVector) -> Result<Vec<f64>, MirrorError> {
        let map = self.mirror.as_ref().ok_or_else(|| {
            MirrorError::Unavailable(self.mirror_error.clone().unwrap_or_default())
        })?;
        let expected = if kind == JointVector::Configuration {
            self.nq
        } else {
            self.nv
        };
        if x.len() != expected {
            return Err(MirrorError::Length {
                got: x.len(),
                expected,
            });
        }
        let mut out = vec![0.0; x.len()];
        for (b, pair) in self.bodies.iter().zip(map) {
            let t = &self.bodies[pair.twin];
            let (src, dst) = match kind {
                JointVector::Configuration => (t.idx_q, b.idx_q),
                JointVector::Tangent => (t.idx_v, b.idx_v),
            };
            let s = &x[src..];
            let d = &mut out[dst..];
            match (b.joint, kind) {
                (JointKind::Free, JointVector::Configuration) => {
                    d[..7].copy_from_slice(&[-s[0], s[1], s[2], s[3], -s[4], -s[5], s[6]])
                }
                (JointKind::Free, JointVector::Tangent) => {
                    d[..6].copy_from_slice(&[-s[0], s[1], s[2], s[3], -s[4], -s[5]])
                }
                (JointKind::Ball, JointVector::Configuration) => {
                    d[..4].copy_from_slice(&[s[0], -s[1], -s[2], s[3]])
                }
                (JointKind::Ball, JointVector::Tangent) => {
                    d[..3].copy_from_slice(&[s[0], -s[1], -s[2]])
                }
                (JointKind::Revolute { .. }, _) => d[0] = pair.revolute_sign * s[0],
                (JointKind::Fixed, _) => {}
            }
        }
        Ok(out)
    }
}
