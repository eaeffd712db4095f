//! Joint and segment angles in clinical conventions, from poses.
//!
//! ## Segment frames
//! Each segment's anatomical frame is its link frame rotated back by the
//! link frame's orientation at the neutral pose (`q = model.neutral()`), so
//! at the neutral pose every segment frame is the world frame (y up, +z
//! forward, x to the subject's left) and every angle is zero. The direction
//! of progression is +z.
//!
//! ## Angle definitions (degrees; Kadaba et al. 1990, J. Orthop. Res. 8:383;
//! Baker 2001 rotation–obliquity–tilt pelvis order; joint Cardan sequence
//! flexion, ab/adduction, rotation after Grood & Suntay 1983 and Wu et al. 2002)
//! - **Pelvis** (segment relative to the world): `R = Ry(ψ)·Rz(ζ)·Rx(ξ)`;
//!   anterior tilt = ξ; obliquity (ipsilateral side up) = `s·ζ`; rotation
//!   (ipsilateral side forward) = `−s·ψ`, with `s = +1` on the left and `−1`
//!   on the right.
//! - **Trunk** relative to the pelvis (thorax = the `Torso` body), the same
//!   sequence and signs: forward tilt, ipsilateral side up, ipsilateral side forward.
//! - **Trunk lateral lean** (thorax relative to the world, the pelvis's
//!   sequence): `−s·ζ`, leaning toward the ipsilateral side positive.
//! - **Hip** (femur relative to pelvis), **knee** (tibia relative to femur),
//!   **ankle** (talus relative to tibia): `R = Rx(α)·Rz(β)·Ry(γ)`; sagittal =
//!   `−α` for hip flexion, `+α` for knee flexion, `−α` for ankle
//!   dorsiflexion; frontal = `−s·β` (hip and knee adduction / varus, ankle
//!   inversion); transverse = `−s·γ` (internal rotation).
//! - **Foot progression**: the angle, in the ground plane, between the foot's
//!   long axis (the talus segment's +z) and the direction of progression,
//!   internal (toes toward the midline) positive, so normal gait reads negative.

use crate::Side;
use crate::error::AnalysisError;
use glam::{DMat3, DQuat, DVec3, EulerRot};
use serde::Serialize;
use skeleton::{Data, Model, forward_kinematics_positions};

/// Anatomical plane of an angle (the column of the clinical layout).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// Flexion–extension, tilt.
    Sagittal,
    /// Ab/adduction, obliquity, inversion.
    Frontal,
    /// Rotation, foot progression.
    Transverse,
}

/// A kinematic variable of one side (see the module docs for its definition).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// Anterior pelvic tilt (+).
    PelvisTilt,
    /// Pelvic obliquity, ipsilateral side up (+).
    PelvisObliquity,
    /// Pelvis rotation, ipsilateral side forward (+).
    PelvisRotation,
    /// Hip flexion (+) / extension (−).
    HipFlexion,
    /// Hip adduction (+) / abduction (−).
    HipAdduction,
    /// Hip internal (+) / external (−) rotation.
    HipRotation,
    /// Knee flexion (+).
    KneeFlexion,
    /// Knee varus (+) / valgus (−).
    KneeAdduction,
    /// Knee internal rotation (+) of the tibia relative to the femur.
    KneeRotation,
    /// Ankle dorsiflexion (+) / plantarflexion (−).
    AnkleDorsiflexion,
    /// Ankle inversion (+) / eversion (−).
    AnkleInversion,
    /// Internal rotation (+) of the foot relative to the tibia.
    AnkleRotation,
    /// Foot progression, internal (+) / external (−).
    FootProgression,
    /// Trunk (thorax) forward tilt relative to the pelvis (+).
    TrunkTilt,
    /// Trunk obliquity relative to the pelvis, ipsilateral side up (+).
    TrunkObliquity,
    /// Trunk rotation relative to the pelvis, ipsilateral side forward (+).
    TrunkRotation,
    /// Trunk (thorax) lateral lean in the lab frame, toward the ipsilateral side (+).
    TrunkLateralLean,
}

impl Variable {
    /// Every variable, in the order of [`Angles`] rows.
    pub const ALL: [Variable; 17] = [
        Variable::PelvisTilt,
        Variable::PelvisObliquity,
        Variable::PelvisRotation,
        Variable::HipFlexion,
        Variable::HipAdduction,
        Variable::HipRotation,
        Variable::KneeFlexion,
        Variable::KneeAdduction,
        Variable::KneeRotation,
        Variable::AnkleDorsiflexion,
        Variable::AnkleInversion,
        Variable::AnkleRotation,
        Variable::FootProgression,
        Variable::TrunkTilt,
        Variable::TrunkObliquity,
        Variable::TrunkRotation,
        Variable::TrunkLateralLean,
    ];

    /// The nine variables of the Gait Profile Score (Baker et al. 2009).
    pub const GPS: [Variable; 9] = [
        Variable::PelvisTilt,
        Variable::PelvisObliquity,
        Variable::PelvisRotation,
        Variable::HipFlexion,
        Variable::HipAdduction,
        Variable::HipRotation,
        Variable::KneeFlexion,
        Variable::AnkleDorsiflexion,
        Variable::FootProgression,
    ];

    /// Position in [`Variable::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Snake-case name used in files, e.g. `hip_flexion`.
    pub fn name(self) -> &'static str {
        [
            "pelvis_tilt",
            "pelvis_obliquity",
            "pelvis_rotation",
            "hip_flexion",
            "hip_adduction",
            "hip_rotation",
            "knee_flexion",
            "knee_adduction",
            "knee_rotation",
            "ankle_dorsiflexion",
            "ankle_inversion",
            "ankle_rotation",
            "foot_progression",
            "trunk_tilt",
            "trunk_obliquity",
            "trunk_rotation",
            "trunk_lateral_lean",
        ][self.index()]
    }

    /// The variable named `name` ([`Variable::name`]).
    pub fn from_name(name: &str) -> Option<Variable> {
        Variable::ALL.into_iter().find(|v| v.name() == name)
    }

    /// Plot title with the sign convention, e.g. `Hip flexion (+) / ext`.
    pub fn label(self) -> &'static str {
        [
            "Pelvic tilt (ant +)",
            "Pelvic obliquity (up +)",
            "Pelvic rotation (fwd +)",
            "Hip flexion (+)",
            "Hip adduction (+)",
            "Hip rotation (int +)",
            "Knee flexion (+)",
            "Knee varus (+)",
            "Knee rotation (int +)",
            "Ankle dorsiflexion (+)",
            "Ankle inversion (+)",
            "Foot rotation (int +)",
            "Foot progression (int +)",
            "Trunk tilt (fwd +)",
            "Trunk obliquity (up +)",
            "Trunk rotation (fwd +)",
            "Trunk lean, lab (ipsi +)",
        ][self.index()]
    }

    /// Anatomical plane.
    pub fn plane(self) -> Plane {
        use Variable::*;
        match self {
            PelvisTilt | HipFlexion | KneeFlexion | AnkleDorsiflexion | TrunkTilt => {
                Plane::Sagittal
            }
            PelvisObliquity | HipAdduction | KneeAdduction | AnkleInversion | TrunkObliquity
            | TrunkLateralLean => Plane::Frontal,
            PelvisRotation | HipRotation | KneeRotation | AnkleRotation | FootProgression
            | TrunkRotation => Plane::Transverse,
        }
    }
}

/// Angles of one side at one frame, degrees, indexed by [`Variable::index`].
pub type Angles = [f64; 17];

/// The segments the clinical angles need, with their neutral-pose orientations.
#[derive(Clone, Debug)]
pub struct ClinicalRig {
    pelvis: usize,
    torso: usize,
    /// Per side (left, right): femur, tibia, talus.
    legs: [[usize; 3]; 2],
    /// World orientation of every body's link frame at the neutral pose.
    neutral: Vec<DMat3>,
}

impl ClinicalRig {
    /// Finds `Pelvis`, `Torso`, `Femur{L,R}`, `Tibia{L,R}`, `Talus{L,R}` in `model`.
    pub fn new(model: &Model) -> Result<ClinicalRig, AnalysisError> {
        let body = |n: &str| {
            model.body_index(n).ok_or_else(|| {
                AnalysisError::Input(format!(
                    "{}: the clinical angles need a body '{n}'",
                    model.source
                ))
            })
        };
        let leg = |s: &str| -> Result<[usize; 3], AnalysisError> {
            Ok([
                body(&format!("Femur{s}"))?,
                body(&format!("Tibia{s}"))?,
                body(&format!("Talus{s}"))?,
            ])
        };
        let mut data = Data::new(model);
        forward_kinematics_positions(model, &mut data, &model.neutral());
        Ok(ClinicalRig {
            pelvis: body("Pelvis")?,
            torso: body("Torso")?,
            legs: [leg("L")?, leg("R")?],
            neutral: data.pose.iter().map(|x| x.rot).collect(),
        })
    }

    /// Body index of the talus (foot) of `side`.
    pub fn foot(&self, side: Side) -> usize {
        self.legs[side.index()][2]
    }

    /// Body indices (femur, tibia, talus) of the leg of `side`.
    pub fn leg(&self, side: Side) -> [usize; 3] {
        self.legs[side.index()]
    }

    /// The segment-frame direction `axis` of body `b` expressed in its link frame.
    pub fn link_axis(&self, b: usize, axis: DVec3) -> DVec3 {
        self.neutral[b].transpose() * axis
    }

    /// Body index of the pelvis.
    pub fn pelvis(&self) -> usize {
        self.pelvis
    }

    /// Anatomical frame of body `b` given the world poses in `data`.
    fn segment(&self, data: &Data, b: usize) -> DMat3 {
        data.pose[b].rot * self.neutral[b].transpose()
    }

    /// Foot long axis (unit, world) of `side` from the poses in `data`.
    pub fn foot_axis(&self, data: &Data, side: Side) -> DVec3 {
        self.segment(data, self.foot(side)) * DVec3::Z
    }

    /// The angles of both sides from the world poses in `data` (after forward kinematics).
    pub fn angles(&self, data: &Data) -> [Angles; 2] {
        let pelvis = self.segment(data, self.pelvis);
        let thorax = self.segment(data, self.torso);
        let trunk = pelvis.transpose() * thorax;
        let yzx = |r: DMat3| DQuat::from_mat3(&r).to_euler(EulerRot::YZX);
        let xzy = |r: DMat3| DQuat::from_mat3(&r).to_euler(EulerRot::XZY);
        let (py, pz, px) = yzx(pelvis);
        let (ty, tz, tx) = yzx(trunk);
        let (_, lean, _) = yzx(thorax);
        Side::BOTH.map(|side| {
            let s = side.lateral();
            let [femur, tibia, talus] = self.legs[side.index()].map(|b| self.segment(data, b));
            let mut a = [0.0; Variable::ALL.len()];
            let mut put = |v: Variable, rad: f64| a[v.index()] = rad.to_degrees();
            put(Variable::PelvisTilt, px);
            put(Variable::PelvisObliquity, s * pz);
            put(Variable::PelvisRotation, -s * py);
            put(Variable::TrunkTilt, tx);
            put(Variable::TrunkObliquity, s * tz);
            put(Variable::TrunkRotation, -s * ty);
            put(Variable::TrunkLateralLean, -s * lean);
            let joints = [
                (
                    pelvis,
                    femur,
                    -1.0,
                    [
                        Variable::HipFlexion,
                        Variable::HipAdduction,
                        Variable::HipRotation,
                    ],
                ),
                (
                    femur,
                    tibia,
                    1.0,
                    [
                        Variable::KneeFlexion,
                        Variable::KneeAdduction,
                        Variable::KneeRotation,
                    ],
                ),
                (
                    tibia,
                    talus,
                    -1.0,
                    [
                        Variable::AnkleDorsiflexion,
                        Variable::AnkleInversion,
                        Variable::AnkleRotation,
                    ],
                ),
            ];
            for (parent, child, sagittal, [v0, v1, v2]) in joints {
                let (alpha, beta, gamma) = xzy(parent.transpose() * child);
                put(v0, sagittal * alpha);
                put(v1, -s * beta);
                put(v2, -s * gamma);
            }
            let f = talus * DVec3::Z;
            put(Variable::FootProgression, (-s * f.x).atan2(f.z));
            a
        })
    }

    /// The angles of both sides at configuration `q` (runs forward kinematics on `data`).
    pub fn angles_at(&self, model: &Model, data: &mut Data, q: &[f64]) -> [Angles; 2] {
        forward_kinematics_positions(model, data, q);
        self.angles(data)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skeleton::JointKind;

    fn shipped() -> Model {
        anatomy::Anatomy::shipped().unwrap().skeleton
    }

    fn set_ball(model: &Model, q: &mut [f64], body: &str, r: DQuat) {
        let b = &model.bodies[model.body_index(body).unwrap()];
        q[b.idx_q..b.idx_q + 4].copy_from_slice(&r.to_array());
    }

    /// Every angle except `expect` (variable, side, value) is zero.
    fn check(angles: &[Angles; 2], expect: &[(Variable, Side, f64)]) {
        for side in Side::BOTH {
            for v in Variable::ALL {
                let want = expect
                    .iter()
                    .find(|e| e.0 == v && e.1 == side)
                    .map_or(0.0, |e| e.2);
                let got = angles[side.index()][v.index()];
                assert!(
                    (got - want).abs() < 1e-9,
                    "{side:?} {}: {got}, expected {want}",
                    v.name()
                );
            }
        }
    }

    #[test]
    fn a_pure_knee_flexion_reads_as_knee_flexion_only() {
        let model = shipped();
        let rig = ClinicalRig::new(&model).unwrap();
        let mut data = Data::new(&model);
        let mut q = model.neutral();
        check(&rig.angles_at(&model, &mut data, &q), &[]);
        let tibia = &model.bodies[model.body_index("TibiaL").unwrap()];
        let JointKind::Revolute { axis } = tibia.joint else {
            panic!("TibiaL is not revolute")
        };
        // Knee flexion rotates the shank backward: about +x (the knee axis is ±x).
        q[tibia.idx_q] = 30f64.to_radians() * axis.x.signum();
        check(
            &rig.angles_at(&model, &mut data, &q),
            &[(Variable::KneeFlexion, Side::Left, 30.0)],
        );
    }

    #[test]
    fn hip_ankle_and_pelvis_signs_follow_the_clinical_convention() {
        let model = shipped();
        let rig = ClinicalRig::new(&model).unwrap();
        let mut data = Data::new(&model);
        let deg = |d: f64| d.to_radians();
        // Right hip: flexion moves the thigh forward (about −x), adduction moves it toward +x (medial on the right).
        let mut q = model.neutral();
        set_ball(&model, &mut q, "FemurR", DQuat::from_rotation_x(-deg(20.0)));
        check(
            &rig.angles_at(&model, &mut data, &q),
            &[(Variable::HipFlexion, Side::Right, 20.0)],
        );
        let mut q = model.neutral();
        set_ball(&model, &mut q, "FemurR", DQuat::from_rotation_z(deg(10.0)));
        check(
            &rig.angles_at(&model, &mut data, &q),
            &[(Variable::HipAdduction, Side::Right, 10.0)],
        );
        // Left hip internal rotation turns the front of the thigh toward −x (medial on the left): about −y.
        let mut q = model.neutral();
        set_ball(&model, &mut q, "FemurL", DQuat::from_rotation_y(-deg(15.0)));
        // The foot turns with the thigh: it toes in by as much.
        check(
            &rig.angles_at(&model, &mut data, &q),
            &[
                (Variable::HipRotation, Side::Left, 15.0),
                (Variable::FootProgression, Side::Left, 15.0),
            ],
        );
        // Left ankle dorsiflexion lifts the toes: about −x; the foot, still pointing forward, keeps 0° progression.
        let mut q = model.neutral();
        set_ball(&model, &mut q, "TalusL", DQuat::from_rotation_x(-deg(10.0)));
        check(
            &rig.angles_at(&model, &mut data, &q),
            &[(Variable::AnkleDorsiflexion, Side::Left, 10.0)],
        );
        // Toeing out of the right foot by 8° about the vertical: external foot rotation and progression.
        let mut q = model.neutral();
        set_ball(&model, &mut q, "TalusR", DQuat::from_rotation_y(-deg(8.0)));
        check(
            &rig.angles_at(&model, &mut data, &q),
            &[
                (Variable::AnkleRotation, Side::Right, -8.0),
                (Variable::FootProgression, Side::Right, -8.0),
            ],
        );
        // Pelvis turned toward the right (about −y): left side forward; the legs follow the pelvis,
        // so both feet progress toward the right: the left internally, the right externally.
        let mut q = model.neutral();
        q[3..7].copy_from_slice(&DQuat::from_rotation_y(-deg(5.0)).to_array());
        check(
            &rig.angles_at(&model, &mut data, &q),
            &[
                (Variable::PelvisRotation, Side::Left, 5.0),
                (Variable::PelvisRotation, Side::Right, -5.0),
                (Variable::FootProgression, Side::Left, 5.0),
                (Variable::FootProgression, Side::Right, -5.0),
                (Variable::TrunkRotation, Side::Left, 0.0),
            ],
        );
        // Left side of the pelvis up (about +z), then an anterior tilt (about +x).
        let mut q = model.neutral();
        q[3..7].copy_from_slice(
            &(DQuat::from_rotation_z(deg(4.0)) * DQuat::from_rotation_x(deg(12.0))).to_array(),
        );
        let a = rig.angles_at(&model, &mut data, &q);
        for side in Side::BOTH {
            assert!((a[side.index()][Variable::PelvisTilt.index()] - 12.0).abs() < 1e-9);
            assert!(
                (a[side.index()][Variable::PelvisObliquity.index()] - 4.0 * side.lateral()).abs()
                    < 1e-9
            );
            // The thorax goes with the pelvis: in the lab it leans toward the right, 4°.
            assert!(
                (a[side.index()][Variable::TrunkLateralLean.index()] + 4.0 * side.lateral()).abs()
                    < 1e-9
            );
        }
    }
}
