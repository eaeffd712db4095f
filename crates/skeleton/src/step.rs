//! One simulation step (semi-implicit Euler), top-down:
//!
//! 1. forward kinematics (link poses, body velocities);
//! 2. external forces: the caller's, plus implicit penalty ground contact ([`crate::contact`]);
//! 3. passive joint forces: damping and limit penalties, implicit ([`crate::passive`]);
//! 4. forward dynamics by ABA with the implicit armature (passive, and the
//!    actuators' joint damping) and the contact stiffness as added inertia
//!    ([`crate::aba`]), solved again without the contact points that would
//!    pull; then the actual contact forces;
//! 5. `v ← v + h q̈`, then `q ← q ⊕ h v` on the manifold ([`crate::configuration`]);
//! 6. the new state is checked: a non-finite or exploding coordinate is an error.

use crate::aba::{Armature, aba_from_kinematics};
use crate::configuration::integrate_in_place;
use crate::contact::{
    ContactParams, Ground, finish_contact, prepare_contact, release_pulling_points,
};
use crate::data::Data;
use crate::kinematics::forward_kinematics;
use crate::model::Model;
use crate::passive::{LimitParams, passive_forces};
use crate::spatial::Force;
use glam::DMat3;
use thiserror::Error;

/// What actuators apply over a step besides joint torques (e.g. muscles).
#[derive(Clone, Copy, Debug)]
pub struct ActuatorLoad<'a> {
    /// Body forces, per body, link frame, about the link origin (N, N·m).
    pub forces: &'a [Force],
    /// Their damping of the joints, taken implicitly (`h D` joins the
    /// armature): per body, a symmetric block for the DoFs of its parent
    /// joint, N·m·s/rad (ball: 3×3 in the link frame; revolute: the
    /// `x_axis.x` entry; root and fixed joints: unused). `None`: no damping.
    pub joint_damping: Option<&'a [DMat3]>,
}

/// Settings of the stepping function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepConfig {
    /// Time step, s (default 1/480).
    pub h: f64,
    /// Ground plane; `None` disables contact.
    pub ground: Option<Ground>,
    /// Contact law.
    pub contact: ContactParams,
    /// Joint-limit penalties; `None` disables them.
    pub limits: Option<LimitParams>,
    /// Largest admissible |v| component (rad/s or m/s) before the state is declared exploded.
    pub max_speed: f64,
}

impl Default for StepConfig {
    fn default() -> Self {
        StepConfig {
            h: 1.0 / 480.0,
            ground: Some(Ground::default()),
            contact: ContactParams::default(),
            limits: Some(LimitParams::default()),
            max_speed: 500.0,
        }
    }
}

/// A simulation failure, naming where it happened.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// An input or state value is NaN or infinite.
    #[error("non-finite {quantity} at DoF {dof} ({dof_name}, body '{body}'): {value}")]
    NonFinite {
        /// `position`, `velocity` or `joint force`.
        quantity: &'static str,
        /// Body name.
        body: String,
        /// DoF index.
        dof: usize,
        /// DoF name.
        dof_name: String,
        /// The value.
        value: f64,
    },
    /// A velocity exceeded `max_speed`: the simulation blew up.
    #[error(
        "simulation exploded: velocity {value} at DoF {dof} ({dof_name}, body '{body}') exceeds {limit}"
    )]
    Exploded {
        /// Body name.
        body: String,
        /// DoF index.
        dof: usize,
        /// DoF name.
        dof_name: String,
        /// The velocity.
        value: f64,
        /// The bound.
        limit: f64,
    },
    /// An input has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    Shape {
        /// Which argument.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The expected length.
        expected: usize,
    },
}

fn non_finite(model: &Model, quantity: &'static str, dof: usize, value: f64) -> SimError {
    SimError::NonFinite {
        quantity,
        body: model.bodies[model.dof_body[dof]].name.clone(),
        dof,
        dof_name: model.dof_name(dof),
        value,
    }
}

/// Checks that `v` is finite and below `max_speed`, and `q` finite.
pub fn check_state(model: &Model, q: &[f64], v: &[f64], max_speed: f64) -> Result<(), SimError> {
    for b in &model.bodies {
        for k in 0..b.joint.nq() {
            let x = q[b.idx_q + k];
            if !x.is_finite() {
                let dof = b.idx_v + k.min(b.joint.nv().saturating_sub(1));
                return Err(non_finite(model, "position", dof, x));
            }
        }
    }
    for (k, &x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(non_finite(model, "velocity", k, x));
        }
        if x.abs() > max_speed {
            return Err(SimError::Exploded {
                body: model.bodies[model.dof_body[k]].name.clone(),
                dof: k,
                dof_name: model.dof_name(k),
                value: x,
                limit: max_speed,
            });
        }
    }
    Ok(())
}

/// Advances (q, v) by one step of `cfg.h` under joint forces `tau` (length nv)
/// and optional external spatial forces `fext` (per body, link frame):
/// [`prepare_step`] then [`finish_step`]. After the call `data` holds the
/// step's contact forces (`data.contact.bodies`, and in `data.fext` with the
/// caller's) and passive forces (`data.tau_passive`). On error (q, v) are left
/// as they were before the step.
pub fn step(
    model: &Model,
    data: &mut Data,
    q: &mut [f64],
    v: &mut [f64],
    tau: &[f64],
    fext: Option<&[Force]>,
    cfg: &StepConfig,
) -> Result<(), SimError> {
    prepare_step(model, data, q, v, fext, cfg)?;
    finish_step(model, data, q, v, tau, None, cfg)
}

/// Stages 1–3 of a step: kinematics, external and contact forces, passive
/// forces. Controllers that need the step's forces (stable PD, muscle
/// coordination) run between this and [`finish_step`].
pub fn prepare_step(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    fext: Option<&[Force]>,
    cfg: &StepConfig,
) -> Result<(), SimError> {
    for (what, got, expected) in [("q", q.len(), model.nq), ("v", v.len(), model.nv)] {
        if got != expected {
            return Err(SimError::Shape {
                what,
                got,
                expected,
            });
        }
    }
    if let Some(f) = fext
        && f.len() != model.nbodies()
    {
        return Err(SimError::Shape {
            what: "fext",
            got: f.len(),
            expected: model.nbodies(),
        });
    }
    check_state(model, q, v, f64::INFINITY)?;
    // 1. Kinematics.
    forward_kinematics(model, data, q, v);
    // 2. External forces.
    match fext {
        Some(f) => data.fext.copy_from_slice(f),
        None => data.fext.iter_mut().for_each(|f| *f = Force::ZERO),
    }
    if let Some(ground) = &cfg.ground {
        prepare_contact(data, ground, &cfg.contact, model.gravity, cfg.h);
    }
    // 3. Passive forces and their implicit armature.
    passive_forces(
        model,
        q,
        v,
        cfg.h,
        cfg.limits.as_ref(),
        &mut data.tau_passive,
        &mut data.armature,
    );
    Ok(())
}

/// Stages 4–6 of a step set up by [`prepare_step`] with the same (q, v) and
/// `cfg`: forward dynamics under joint forces `tau` and the actuators' load
/// `actuation` (e.g. the muscles' `MuscleData::fext` and `joint_damping`;
/// its body forces are added to the external and contact forces of
/// [`prepare_step`], so `data.fext` holds them all after the call), contact
/// forces, integration and the state check.
pub fn finish_step(
    model: &Model,
    data: &mut Data,
    q: &mut [f64],
    v: &mut [f64],
    tau: &[f64],
    actuation: Option<ActuatorLoad>,
    cfg: &StepConfig,
) -> Result<(), SimError> {
    let nv = model.nv;
    if tau.len() != nv {
        return Err(SimError::Shape {
            what: "tau",
            got: tau.len(),
            expected: nv,
        });
    }
    if let Some(k) = tau.iter().position(|t| !t.is_finite()) {
        return Err(non_finite(model, "joint force", k, tau[k]));
    }
    let mut joint_damping = None;
    if let Some(load) = actuation {
        for (what, got) in [
            ("actuation body forces", load.forces.len()),
            (
                "actuation joint damping",
                load.joint_damping.map_or(model.nbodies(), <[DMat3]>::len),
            ),
        ] {
            if got != model.nbodies() {
                return Err(SimError::Shape {
                    what,
                    got,
                    expected: model.nbodies(),
                });
            }
        }
        for (total, g) in data.fext.iter_mut().zip(load.forces) {
            *total += *g;
        }
        joint_damping = load.joint_damping.map(|d| (d, cfg.h));
    }
    let mut rhs = std::mem::take(&mut data.scratch_nv);
    for k in 0..nv {
        rhs[k] = tau[k] + data.tau_passive[k];
    }
    // 4. Forward dynamics, then the actual contact forces.
    let mut fext_all = std::mem::take(&mut data.fext);
    let diagonal = std::mem::take(&mut data.armature);
    let mut added = cfg
        .ground
        .is_some()
        .then(|| std::mem::take(&mut data.contact.added_inertia));
    loop {
        aba_from_kinematics(
            model,
            data,
            v,
            &rhs,
            Some(&fext_all),
            Armature {
                diagonal: Some(&diagonal),
                joint_blocks: joint_damping,
            },
            added.as_deref(),
        );
        // Each pass releases at least one point or ends the loop.
        let released = match (&cfg.ground, added.as_deref_mut()) {
            (Some(ground), Some(added)) => release_pulling_points(
                &mut data.contact,
                &data.pose,
                &data.c,
                &mut fext_all,
                added,
                ground,
            ),
            _ => 0,
        };
        if released == 0 {
            break;
        }
    }
    data.fext = fext_all;
    data.armature = diagonal;
    data.scratch_nv = rhs;
    if let (Some(ground), Some(added)) = (&cfg.ground, added) {
        data.contact.added_inertia = added;
        let acc = std::mem::take(&mut data.c);
        finish_contact(data, &acc, ground);
        data.c = acc;
    }
    // 5. Semi-implicit Euler on the manifold.
    let (mut q_new, mut v_new) = (
        std::mem::take(&mut data.next_q),
        std::mem::take(&mut data.next_v),
    );
    v_new.copy_from_slice(v);
    for (x, a) in v_new.iter_mut().zip(&data.ddq) {
        *x += cfg.h * a;
    }
    q_new.copy_from_slice(q);
    integrate_in_place(model, &mut q_new, &v_new, cfg.h);
    // 6. Check.
    let checked = check_state(model, &q_new, &v_new, cfg.max_speed);
    if checked.is_ok() {
        q.copy_from_slice(&q_new);
        v.copy_from_slice(&v_new);
    }
    (data.next_q, data.next_v) = (q_new, v_new);
    checked
}
