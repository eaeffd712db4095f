//! The mutable workspace of the muscle computations, sized once for one
//! [`MuscleModel`] so that the per-step calls never allocate, with the
//! units' conditions (weakness, contracture) and the force-law parameters
//! they give.

use crate::error::MuscleError;
use crate::law::{FiberState, LawWorkspace, MtuParams};
use crate::model::{Condition, MuscleModel};
use crate::solver::SolverWorkspace;
use glam::{DMat3, DVec3};
use skeleton::{ActuatorLoad, Force, Motion, Transform};

/// How far the per-state computations have progressed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stage {
    /// Nothing computed yet for the current state.
    Empty,
    /// Paths, lengths, velocities and wrenches are current, not the fibre states ([`crate::update_paths`]).
    Paths,
    /// Geometry and fibre states are current ([`crate::update()`],
    /// [`crate::update_geometry`]); the forces when `forces_current`.
    Updated,
    /// J^c, F^p and s_joint are current as well ([`crate::coordination_data`]).
    Coordinated,
}

impl Stage {
    /// Whether the fibre states of the current state are computed.
    pub(crate) fn has_fibres(self) -> bool {
        matches!(self, Stage::Updated | Stage::Coordinated)
    }
}

/// Mutable buffers for one [`MuscleModel`]; create one per thread with [`MuscleData::new`].
#[derive(Clone, Debug)]
pub struct MuscleData {
    /// Each unit's condition.
    pub(crate) conditions: Vec<Condition>,
    /// Each unit's force-law parameters under its condition.
    pub(crate) params: Vec<MtuParams>,
    /// World pose of each link (copied from the skeleton data at update).
    pub(crate) pose: Vec<Transform>,
    /// World spatial velocity of each body about the world origin.
    pub(crate) twist: Vec<Motion>,
    /// Muscle wrench on each body, world frame, about the world origin.
    pub(crate) wrench: Vec<Force>,
    /// Muscle wrench on each body in its link frame, about the link origin.
    pub(crate) fext: Vec<Force>,
    /// World position of each anchor, m.
    pub(crate) points: Vec<DVec3>,
    /// World positions of a blended anchor's images on its two bodies, m (unused for rigid anchors).
    pub(crate) images: Vec<[DVec3; 2]>,
    /// Unit direction from each anchor to the next of its unit (zero for the
    /// last); over a wrap, the path's direction towards its first tangent point.
    pub(crate) seg_dir: Vec<DVec3>,
    /// Per wrapping cylinder: the path's direction into the wrapped segment's
    /// end point (the straight segment's direction when it does not wrap).
    pub(crate) wrap_exit: Vec<DVec3>,
    /// Per wrapping cylinder: its tangent points when the path wraps, m.
    pub(crate) wrap_points: Vec<Option<[DVec3; 2]>>,
    /// Wrench per unit tension on each touched-body slot (world, about the origin).
    pub(crate) unit_wrench: Vec<Force>,
    pub(crate) length: Vec<f64>,
    pub(crate) velocity: Vec<f64>,
    pub(crate) fiber: Vec<FiberState>,
    pub(crate) activation: Vec<f64>,
    pub(crate) force: Vec<f64>,
    /// `−∂L/∂q` per related-DoF slot, m (or m/rad).
    pub(crate) moment_arm: Vec<f64>,
    /// J^c per related-DoF slot, N·m per unit activation.
    pub(crate) jc: Vec<f64>,
    /// F^p, length nv.
    pub(crate) passive: Vec<f64>,
    /// (F^c_min, F^c_max, F^p) per actuated DoF.
    pub(crate) s_joint: Vec<[f64; 3]>,
    /// The implicit force–velocity damping of each body's joint, N·m·s/rad
    /// ([`crate::joint_damping`]).
    pub(crate) joint_damping: Vec<DMat3>,
    pub(crate) stage: Stage,
    /// The skeleton moved since the last update ([`MuscleData::invalidate`]).
    pub(crate) skeleton_moved: bool,
    /// Forces, activations and fext belong to the current geometry (false
    /// after [`crate::update_geometry`] until [`crate::set_activations`]).
    pub(crate) forces_current: bool,
    pub(crate) solver: SolverWorkspace,
    /// The force law's warm starts and batch buffers.
    pub(crate) law: LawWorkspace,
}

impl MuscleData {
    /// Allocates the workspace for `model`.
    pub fn new(model: &MuscleModel) -> MuscleData {
        let nb = model.skeleton.nbodies();
        let na = model.anchors.len();
        let m = model.units.len();
        let slots = model.slot_dofs.len();
        MuscleData {
            conditions: vec![Condition::default(); m],
            params: model.units.iter().map(|u| u.reference).collect(),
            pose: vec![Transform::IDENTITY; nb],
            twist: vec![Motion::ZERO; nb],
            wrench: vec![Force::ZERO; nb],
            fext: vec![Force::ZERO; nb],
            points: vec![DVec3::ZERO; na],
            images: vec![[DVec3::ZERO; 2]; na],
            seg_dir: vec![DVec3::ZERO; na],
            wrap_exit: vec![DVec3::ZERO; model.wraps.len()],
            wrap_points: vec![None; model.wraps.len()],
            unit_wrench: vec![Force::ZERO; model.touched.len()],
            length: vec![0.0; m],
            velocity: vec![0.0; m],
            fiber: vec![FiberState::default(); m],
            activation: vec![0.0; m],
            force: vec![0.0; m],
            moment_arm: vec![0.0; slots],
            joint_damping: vec![DMat3::ZERO; nb],
            jc: vec![0.0; slots],
            passive: vec![0.0; model.skeleton.nv],
            s_joint: vec![[0.0; 3]; model.n_actuated()],
            stage: Stage::Empty,
            skeleton_moved: false,
            forces_current: false,
            solver: SolverWorkspace::new(model),
            law: LawWorkspace::new(m),
        }
    }

    /// The condition of each unit.
    pub fn conditions(&self) -> &[Condition] {
        &self.conditions
    }

    /// The force-law parameters of each unit under its condition.
    pub fn params(&self) -> &[MtuParams] {
        &self.params
    }

    /// Sets every unit's condition for `model` (each slice of length M) and
    /// the parameters they give; also after `model` replaced the one this
    /// data was made for (a rescaled body with the same units). Nothing
    /// changes unless all are valid; an out-of-range value is an error naming
    /// the muscle. The paths stay; the fibre states and forces must be
    /// updated afterwards ([`crate::update_fibres`] or a whole update).
    pub fn set_conditions(
        &mut self,
        model: &MuscleModel,
        weakness: &[f64],
        contracture: &[f64],
    ) -> Result<(), MuscleError> {
        let m = model.units.len();
        for (what, got) in [
            ("weakness", weakness.len()),
            ("contracture", contracture.len()),
            ("muscle data units", self.conditions.len()),
        ] {
            if got != m {
                return Err(MuscleError::Shape {
                    what,
                    got,
                    expected: m,
                });
            }
        }
        for (u, (&w, &c)) in model.units.iter().zip(weakness.iter().zip(contracture)) {
            Condition {
                weakness: w,
                contracture: c,
            }
            .validate(&u.name)?;
        }
        for (mi, (&w, &c)) in weakness.iter().zip(contracture).enumerate() {
            self.apply_condition(
                model,
                mi,
                Condition {
                    weakness: w,
                    contracture: c,
                },
            );
        }
        Ok(())
    }

    /// Sets the condition of unit `m` of `model` (see [`MuscleData::set_conditions`]).
    pub fn set_condition(
        &mut self,
        model: &MuscleModel,
        m: usize,
        condition: Condition,
    ) -> Result<(), MuscleError> {
        let count = model.units.len();
        let unit = model.units.get(m).ok_or_else(|| {
            MuscleError::Usage(format!(
                "unit index {m} out of range (model has {count} units)"
            ))
        })?;
        condition.validate(&unit.name)?;
        self.apply_condition(model, m, condition);
        Ok(())
    }

    /// Puts a checked condition on unit `m`: its parameters, and the fibre
    /// states and forces marked for recomputation (the paths stay).
    fn apply_condition(&mut self, model: &MuscleModel, m: usize, condition: Condition) {
        self.conditions[m] = condition;
        self.params[m] = model.units[m].params_under(condition);
        if self.stage != Stage::Empty {
            self.stage = Stage::Paths;
        }
        self.forces_current = false;
    }

    /// Marks the muscle state as that of an earlier skeleton state (the
    /// skeleton moved since its update): its values stay readable, and
    /// [`MuscleData::is_current`] is false until the next update.
    pub fn invalidate(&mut self) {
        self.skeleton_moved = true;
    }

    /// Whether the muscle state, its forces and its coordination data are
    /// complete and of the skeleton state they were updated at (not
    /// invalidated since): a step starting there need not update them.
    pub fn is_current(&self) -> bool {
        self.stage == Stage::Coordinated && self.forces_current && !self.skeleton_moved
    }

    /// Path length L of each unit at the last update, m.
    pub fn lengths(&self) -> &[f64] {
        &self.length
    }

    /// Lengthening velocity L̇ of each unit at the last update, m/s.
    pub fn velocities(&self) -> &[f64] {
        &self.velocity
    }

    /// Tendon force of each unit at the last update, N (tension positive).
    pub fn forces(&self) -> &[f64] {
        &self.force
    }

    /// The activations of the last update.
    pub fn activations(&self) -> &[f64] {
        &self.activation
    }

    /// Fibre state of each unit at the last update.
    pub fn fiber_states(&self) -> &[FiberState] {
        &self.fiber
    }

    /// World position of each anchor at the last update, m (see [`MuscleModel::anchors`]).
    pub fn anchor_points(&self) -> &[DVec3] {
        &self.points
    }

    /// The tangent points of each wrapping cylinder ([`MuscleModel::wraps`])
    /// at the last update, m: `None` where the path did not wrap. Between
    /// them the path follows the cylinder (a helix, see [`crate::wrap`]).
    pub fn wrap_points(&self) -> &[Option<[DVec3; 2]>] {
        &self.wrap_points
    }

    /// The muscle forces on each body at the last update, in its link frame
    /// about the link origin: the `fext` argument of `skeleton::aba`/`step`
    /// (after [`crate::update_geometry`], those of the following
    /// [`crate::set_activations`]).
    pub fn fext(&self) -> &[Force] {
        &self.fext
    }

    /// The implicit force–velocity damping ([`crate::damping`]) of the
    /// forces of the last update: per body, a symmetric block for the
    /// DoFs of its parent joint, N·m·s/rad (ball: 3×3 in the link frame;
    /// revolute: the `x_axis.x` entry; root and fixed joints: zero).
    pub fn joint_damping(&self) -> &[DMat3] {
        &self.joint_damping
    }

    /// What the muscles apply over a step, for `skeleton::finish_step`: the
    /// body forces [`MuscleData::fext`] and the damping [`MuscleData::joint_damping`].
    pub fn actuator_load(&self) -> ActuatorLoad<'_> {
        ActuatorLoad {
            forces: &self.fext,
            joint_damping: Some(&self.joint_damping),
        }
    }
}
