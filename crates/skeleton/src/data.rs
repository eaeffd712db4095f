//! The mutable workspace of the algorithms (Pinocchio's `Data`).

use crate::contact::ContactState;
use crate::model::Model;
use crate::spatial::{Force, Motion, OriginInertia, SpatialMatrix, Transform};
use glam::{DMat3, DVec3};

/// Per-joint intermediate quantities of the articulated-body algorithm.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct AbaJoint {
    /// Angular rows of `U = I^A S` (column k for DoF k).
    pub un: DMat3,
    /// Linear rows of `U`.
    pub uf: DMat3,
    /// `D⁻¹ = (Sᵀ U + armature)⁻¹`.
    pub dinv: DMat3,
    /// `u = τ − Sᵀ p^A`.
    pub u: DVec3,
}

/// Mutable buffers sized for one [`Model`]; create one per thread with [`Data::new`].
///
/// Per-body quantities are indexed like `model.bodies`. Spatial quantities of
/// body `i` are expressed in its link frame unless the field says otherwise.
#[derive(Clone, Debug)]
pub struct Data {
    /// Pose of each link frame in its parent's link frame (root: in the world).
    pub x_parent: Vec<Transform>,
    /// Pose of each link frame in the world.
    pub pose: Vec<Transform>,
    /// Spatial velocity of each body, in its link frame.
    pub vel: Vec<Motion>,
    /// Spatial acceleration of each body, in its link frame (filled by
    /// [`crate::forward_kinematics_acceleration`], without gravity).
    pub acc: Vec<Motion>,
    /// Joint-space accelerations computed by [`crate::aba`], length nv.
    pub ddq: Vec<f64>,
    /// Joint-space forces computed by [`crate::rnea`], length nv.
    pub tau: Vec<f64>,
    /// Dense joint-space mass matrix (row-major, nv × nv) computed by [`crate::crba`].
    pub mass_matrix: Vec<f64>,
    /// Sparse `Lᵀ D L` factor of the mass matrix (row-major, nv × nv), see [`crate::MassMatrixFactor`].
    pub(crate) ldl: Vec<f64>,
    /// External spatial forces per body in its link frame, assembled by the step.
    pub fext: Vec<Force>,
    /// Joint-space passive forces (damping, limits) of the last step, length nv.
    pub tau_passive: Vec<f64>,
    /// Ground contact state and the contact forces of the last step.
    pub contact: ContactState,
    pub(crate) body_inertia: Vec<SpatialMatrix>,
    pub(crate) ia: Vec<SpatialMatrix>,
    pub(crate) composite: Vec<OriginInertia>,
    pub(crate) body_origin_inertia: Vec<OriginInertia>,
    pub(crate) pa: Vec<Force>,
    pub(crate) c: Vec<Motion>,
    pub(crate) aba_joint: Vec<AbaJoint>,
    pub(crate) forces: Vec<Force>,
    pub(crate) scratch_nv: Vec<f64>,
    pub(crate) armature: Vec<f64>,
    /// Stable PD's buffers ([`crate::pd`]).
    pub(crate) pd: PdScratch,
    /// The next configuration (nq) and velocity (nv) of a step before its check.
    pub(crate) next_q: Vec<f64>,
    pub(crate) next_v: Vec<f64>,
}

/// Stable PD's buffers: the predicted configuration (nq), the position
/// error, the armature and the right-hand side of its ABA (nv each).
#[derive(Clone, Debug, Default)]
pub(crate) struct PdScratch {
    pub q_pred: Vec<f64>,
    pub err: Vec<f64>,
    pub arm: Vec<f64>,
    pub rhs: Vec<f64>,
}

impl Data {
    /// Allocates the workspace for `model`.
    pub fn new(model: &Model) -> Data {
        let nb = model.nbodies();
        let nv = model.nv;
        Data {
            x_parent: vec![Transform::IDENTITY; nb],
            pose: vec![Transform::IDENTITY; nb],
            vel: vec![Motion::ZERO; nb],
            acc: vec![Motion::ZERO; nb],
            ddq: vec![0.0; nv],
            tau: vec![0.0; nv],
            mass_matrix: vec![0.0; nv * nv],
            ldl: vec![0.0; nv * nv],
            fext: vec![Force::ZERO; nb],
            tau_passive: vec![0.0; nv],
            contact: ContactState::new(model),
            body_inertia: model.bodies.iter().map(|b| b.inertia.to_matrix()).collect(),
            ia: vec![SpatialMatrix::ZERO; nb],
            composite: model
                .bodies
                .iter()
                .map(|b| OriginInertia::from_rigid(&b.inertia))
                .collect(),
            body_origin_inertia: model
                .bodies
                .iter()
                .map(|b| OriginInertia::from_rigid(&b.inertia))
                .collect(),
            pa: vec![Force::ZERO; nb],
            c: vec![Motion::ZERO; nb],
            aba_joint: vec![AbaJoint::default(); nb],
            forces: vec![Force::ZERO; nb],
            scratch_nv: vec![0.0; nv],
            armature: vec![0.0; nv],
            pd: PdScratch {
                q_pred: vec![0.0; model.nq],
                err: vec![0.0; nv],
                arm: vec![0.0; nv],
                rhs: vec![0.0; nv],
            },
            next_q: vec![0.0; model.nq],
            next_v: vec![0.0; nv],
        }
    }
}
