//! The vocabulary of function annotations (`"hip: flexion"`) and what each
//! means in the skeleton's coordinates.
//!
//! A function names a joint and an action. It holds when the unit's moment
//! arm `r = −∂L/∂q` (m per rad) on one DoF of that joint has a given sign.
//! The skeleton's conventions (x to the subject's left, y up, z forward; ball
//! joints' DoFs are the x, y, z components of the child's angular velocity in
//! its own frame, which is world-aligned at the neutral pose) give, for a
//! **right-side** unit:
//!
//! | joint (body) | DoF | + direction | − direction |
//! |---|---|---|---|
//! | hip (Femur), shoulder (Arm) | x | extension | flexion |
//! | | y | internal rotation | external rotation |
//! | | z | adduction | abduction |
//! | knee (Tibia, revolute +x) | 0 | flexion | extension |
//! | elbow (ForeArm, revolute −x) | 0 | flexion | extension |
//! | ankle (Talus) | x | plantarflexion | dorsiflexion |
//! | | z | inversion | eversion |
//! | medial toes (FootThumb: hallux and 2nd toe), lateral toes (FootPinky), revolute +x | 0 | flexion | extension |
//! | lumbar (Spine), thoracic (Torso), neck (Neck), head (Head) | x | flexion | extension |
//! | | y | contralateral rotation | ipsilateral rotation |
//! | | z | ipsilateral lateral bending | — |
//! | shoulder girdle (Shoulder) | y | protraction | retraction |
//! | | z | depression | elevation |
//! | wrist (Hand; palm faces medially, thumb forward) | x | ulnar deviation | radial deviation |
//! | | y | pronation | supination |
//! | | z | flexion | extension |
//!
//! A left-side unit mirrors: the y and z components of ball joints change
//! sign (they are pseudo-vector components), x components and revolute
//! angles do not. Forearm rotation is lumped into the wrist's ball joint.
//!
//! **Validity range.** By default a function claims its sign over the whole
//! range of motion of that DoF (the skeleton's limits, the DoF moved alone
//! from the neutral pose). Where a muscle's action reverses inside the range
//! of motion (e.g. the anterior deltoid stops flexing the shoulder in deep
//! flexion, the iliopsoas line in deep hip flexion), the annotation states
//! the range where it holds, in degrees of the right side's DoF coordinate:
//! `"shoulder: flexion [-65, 86]"` (for the left side the range of a ball
//! joint's y or z component mirrors to `[-86, 65]`).

use crate::AnatomyError;
use crate::format::Side;

/// One joint an annotation can name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// The name used in annotations, e.g. `hip`.
    pub name: &'static str,
    /// Body whose parent joint this is, without side suffix (e.g. `Femur`).
    pub body: &'static str,
    /// Whether the body has left/right twins (`FemurL`, `FemurR`).
    pub sided: bool,
    /// Whether the joint is a ball joint (y, z components mirror).
    pub ball: bool,
    /// Actions: name, DoF within the joint, sign of the moment arm for a right-side unit.
    pub actions: &'static [(&'static str, usize, f64)],
}

const LIMB_BALL: &[(&str, usize, f64)] = &[
    ("flexion", 0, -1.0),
    ("extension", 0, 1.0),
    ("internal rotation", 1, 1.0),
    ("external rotation", 1, -1.0),
    ("adduction", 2, 1.0),
    ("abduction", 2, -1.0),
];
const HINGE: &[(&str, usize, f64)] = &[("flexion", 0, 1.0), ("extension", 0, -1.0)];
const AXIAL: &[(&str, usize, f64)] = &[
    ("flexion", 0, 1.0),
    ("extension", 0, -1.0),
    ("contralateral rotation", 1, 1.0),
    ("ipsilateral rotation", 1, -1.0),
    ("lateral bending", 2, 1.0),
];

/// Every joint of the vocabulary.
pub const JOINTS: &[Joint] = &[
    Joint {
        name: "hip",
        body: "Femur",
        sided: true,
        ball: true,
        actions: LIMB_BALL,
    },
    Joint {
        name: "knee",
        body: "Tibia",
        sided: true,
        ball: false,
        actions: HINGE,
    },
    Joint {
        name: "ankle",
        body: "Talus",
        sided: true,
        ball: true,
        actions: &[
            ("plantarflexion", 0, 1.0),
            ("dorsiflexion", 0, -1.0),
            ("inversion", 2, 1.0),
            ("eversion", 2, -1.0),
        ],
    },
    Joint {
        name: "medial toes",
        body: "FootThumb",
        sided: true,
        ball: false,
        actions: HINGE,
    },
    Joint {
        name: "lateral toes",
        body: "FootPinky",
        sided: true,
        ball: false,
        actions: HINGE,
    },
    Joint {
        name: "lumbar",
        body: "Spine",
        sided: false,
        ball: true,
        actions: AXIAL,
    },
    Joint {
        name: "thoracic",
        body: "Torso",
        sided: false,
        ball: true,
        actions: AXIAL,
    },
    Joint {
        name: "neck",
        body: "Neck",
        sided: false,
        ball: true,
        actions: AXIAL,
    },
    Joint {
        name: "head",
        body: "Head",
        sided: false,
        ball: true,
        actions: AXIAL,
    },
    Joint {
        name: "shoulder girdle",
        body: "Shoulder",
        sided: true,
        ball: true,
        actions: &[
            ("protraction", 1, 1.0),
            ("retraction", 1, -1.0),
            ("depression", 2, 1.0),
            ("elevation", 2, -1.0),
        ],
    },
    Joint {
        name: "shoulder",
        body: "Arm",
        sided: true,
        ball: true,
        actions: LIMB_BALL,
    },
    Joint {
        name: "elbow",
        body: "ForeArm",
        sided: true,
        ball: false,
        actions: HINGE,
    },
    Joint {
        name: "wrist",
        body: "Hand",
        sided: true,
        ball: true,
        actions: &[
            ("ulnar deviation", 0, 1.0),
            ("radial deviation", 0, -1.0),
            ("pronation", 1, 1.0),
            ("supination", 1, -1.0),
            ("flexion", 2, 1.0),
            ("extension", 2, -1.0),
        ],
    },
];

/// A parsed annotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Function {
    /// The joint.
    pub joint: &'static Joint,
    /// The action's name.
    pub action: &'static str,
    /// DoF within the joint (0 for revolute joints).
    pub dof: usize,
    /// Sign of the moment arm for a right-side unit.
    pub sign_right: f64,
    /// Stated validity range (right-side DoF coordinate, deg); `None`: the whole range of motion.
    pub range_deg: Option<(f64, f64)>,
}

impl Function {
    /// Parses `"joint: action"` or `"joint: action [lo, hi]"`; the error lists what is accepted.
    pub fn parse(text: &str) -> Result<Function, AnatomyError> {
        let annotation = |problem| AnatomyError::Annotation {
            text: text.to_string(),
            problem,
        };
        let (j, a) = text
            .split_once(':')
            .ok_or_else(|| annotation("not of the form \"joint: action\""))?;
        let (j, mut a) = (j.trim(), a.trim());
        let mut range_deg = None;
        if let Some(open) = a.find('[') {
            let inner = a[open + 1..]
                .strip_suffix(']')
                .ok_or_else(|| annotation("a range must end the annotation, as in [-60, 30]"))?;
            let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
            let nums: Result<Vec<f64>, _> = parts.iter().map(|p| p.parse::<f64>()).collect();
            match nums.as_deref() {
                Ok([lo, hi]) if lo.is_finite() && hi.is_finite() && lo < hi => {
                    range_deg = Some((*lo, *hi))
                }
                _ => {
                    return Err(annotation(
                        "the range must be two increasing numbers of degrees, as in [-60, 30]",
                    ));
                }
            }
            a = a[..open].trim();
        }
        let joint = JOINTS
            .iter()
            .find(|x| x.name == j)
            .ok_or_else(|| AnatomyError::UnknownJoint(j.to_string()))?;
        let &(action, dof, sign_right) =
            joint
                .actions
                .iter()
                .find(|x| x.0 == a)
                .ok_or_else(|| AnatomyError::UnknownAction {
                    joint,
                    action: a.to_string(),
                })?;
        Ok(Function {
            joint,
            action,
            dof,
            sign_right,
            range_deg,
        })
    }

    /// Name of the body whose joint the function concerns, for a unit on `side`.
    pub fn body(&self, side: Side) -> String {
        match (self.joint.sided, side) {
            (true, Side::Left) => format!("{}L", self.joint.body),
            (true, _) => format!("{}R", self.joint.body),
            (false, _) => self.joint.body.to_string(),
        }
    }

    /// Required sign of the moment arm for a unit on `side` (midline units use the right-side sign).
    pub fn sign(&self, side: Side) -> f64 {
        if side == Side::Left && self.joint.ball && self.dof > 0 {
            -self.sign_right
        } else {
            self.sign_right
        }
    }

    /// The stated validity range for a unit on `side`, rad, clipped to `[lower, upper]` (the DoF's range of motion).
    pub fn range(&self, side: Side, lower: f64, upper: f64) -> (f64, f64) {
        match self.range_deg {
            None => (lower, upper),
            Some((lo, hi)) => {
                let (lo, hi) = if side == Side::Left && self.joint.ball && self.dof > 0 {
                    (-hi, -lo)
                } else {
                    (lo, hi)
                };
                (lo.to_radians().max(lower), hi.to_radians().min(upper))
            }
        }
    }

    /// The annotation text without its range.
    pub fn text(&self) -> String {
        format!("{}: {}", self.joint.name, self.action)
    }
}

/// The joints annotations can name, for error messages.
pub(crate) fn known_joints() -> String {
    JOINTS.iter().map(|x| x.name).collect::<Vec<_>>().join(", ")
}

/// The actions of `joint`, for error messages.
pub(crate) fn known_actions(joint: &Joint) -> String {
    joint
        .actions
        .iter()
        .map(|x| x.0)
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_mirrors() {
        let f = Function::parse("hip: abduction").unwrap();
        assert_eq!(
            (f.dof, f.sign(Side::Right), f.sign(Side::Left)),
            (2, -1.0, 1.0)
        );
        assert_eq!(f.body(Side::Left), "FemurL");
        let k = Function::parse(" knee :flexion").unwrap();
        assert_eq!((k.dof, k.sign(Side::Left)), (0, 1.0));
        assert_eq!(
            Function::parse("lumbar: flexion")
                .unwrap()
                .body(Side::Right),
            "Spine"
        );
        assert!(
            Function::parse("hip flexion")
                .unwrap_err()
                .to_string()
                .contains("joint: action")
        );
        assert!(
            Function::parse("hip: plantarflexion")
                .unwrap_err()
                .to_string()
                .contains("known: flexion")
        );
        assert!(
            Function::parse("hop: flexion")
                .unwrap_err()
                .to_string()
                .contains("unknown joint 'hop'")
        );
        let r = Function::parse("shoulder: internal rotation [-40, 86]").unwrap();
        assert_eq!(
            (r.action, r.range_deg),
            ("internal rotation", Some((-40.0, 86.0)))
        );
        let (lo, hi) = r.range(Side::Left, -1.0, 1.0);
        assert!((lo + 1.0).abs() < 1e-12 && (hi - 40f64.to_radians()).abs() < 1e-12);
        assert!(
            Function::parse("hip: flexion [30, -10]")
                .unwrap_err()
                .to_string()
                .contains("increasing")
        );
        assert!(
            Function::parse("hip: flexion [30")
                .unwrap_err()
                .to_string()
                .contains("must end")
        );
    }
}
