//! Analysis of a musculoskeletal model at static poses: moment arms, maximal
//! isometric (all agonists at a = 1) and passive joint torques, segment masses.
//!
//! Moment arms are the muscle engine's `−∂L/∂q` (m per rad of the DoF; the
//! engine's virtual-work-consistent via-point forces make J^c per newton
//! exactly that). Torques use the model's force law at zero velocity: the
//! maximal active torque about a DoF in a direction is the sum over the
//! units whose moment arm has that sign of `r · f_max · f_L(l̃)` (the row
//! sums `F^c_max`, `F^c_min` of J^c, Park et al. 2022 §4.2); passive torque is F^p.

use crate::AnatomyError;
use crate::format::Side;
use crate::functions::Function;
use crate::model::Anatomy;
use glam::DVec3;
use muscle_sim::{Coordination, MuscleData, MuscleError};
use skeleton::{Data, JointKind, Model, model::quat_exp};

/// Configuration with DoF `dof` of body `b`'s joint at `angle` (rad;
/// ball joints: rotation vector `angle · e_dof`) and the rest neutral.
pub fn single_dof_pose(skel: &Model, b: usize, dof: usize, angle: f64) -> Vec<f64> {
    let mut q = skel.neutral();
    let body = &skel.bodies[b];
    match body.joint {
        JointKind::Ball => {
            let mut e = DVec3::ZERO;
            e[dof] = angle;
            let r = quat_exp(e);
            q[body.idx_q..body.idx_q + 4].copy_from_slice(&[r.x, r.y, r.z, r.w]);
        }
        JointKind::Revolute { .. } => q[body.idx_q] = angle,
        JointKind::Free | JointKind::Fixed => {}
    }
    q
}

/// Evaluates muscle geometry and forces at static poses (zero velocity, zero activation).
pub struct Evaluator<'a> {
    anatomy: &'a Anatomy,
    md: MuscleData,
    sd: Data,
    zero_v: Vec<f64>,
    zero_a: Vec<f64>,
}

impl<'a> Evaluator<'a> {
    /// A workspace for `anatomy`.
    pub fn new(anatomy: &'a Anatomy) -> Self {
        Evaluator {
            anatomy,
            md: MuscleData::new(&anatomy.muscles),
            sd: Data::new(&anatomy.skeleton),
            zero_v: vec![0.0; anatomy.skeleton.nv],
            zero_a: vec![0.0; anatomy.muscles.len()],
        }
    }

    /// The coordination data (moment arms, J^c, F^p, s_joint) at configuration `q`.
    pub fn at(&mut self, q: &[f64]) -> Result<Coordination<'_>, MuscleError> {
        let mm = &self.anatomy.muscles;
        muscle_sim::update(
            mm,
            &mut self.md,
            &mut self.sd,
            q,
            &self.zero_v,
            &self.zero_a,
        )?;
        muscle_sim::coordination_data(mm, &mut self.md)
    }

    /// Path lengths of all units at `q`, m.
    pub fn lengths(&mut self, q: &[f64]) -> Result<Vec<f64>, MuscleError> {
        muscle_sim::update(
            &self.anatomy.muscles,
            &mut self.md,
            &mut self.sd,
            q,
            &self.zero_v,
            &self.zero_a,
        )?;
        Ok(self.md.lengths().to_vec())
    }

    /// Normalised fibre lengths of all units at `q` (elastic tendons: at full activation).
    pub fn fibre_lengths(&mut self, q: &[f64]) -> Result<Vec<f64>, MuscleError> {
        Ok(self
            .fibre_length_pairs(q)?
            .into_iter()
            .map(|(_, full)| full)
            .collect())
    }

    /// Normalised fibre lengths of all units at `q`, at rest and at full
    /// activation (equal with rigid tendons; elastic ones stretch under load).
    pub fn fibre_length_pairs(&mut self, q: &[f64]) -> Result<Vec<(f64, f64)>, MuscleError> {
        muscle_sim::update(
            &self.anatomy.muscles,
            &mut self.md,
            &mut self.sd,
            q,
            &self.zero_v,
            &self.zero_a,
        )?;
        Ok(self
            .md
            .fiber_states()
            .iter()
            .map(|f| (f.rest_norm_length, f.norm_length))
            .collect())
    }
}

/// Moment arm of unit `m` on velocity DoF `dof` from coordination data (0 when the unit does not span it), m.
pub fn moment_arm(c: &Coordination, anatomy: &Anatomy, m: usize, dof: usize) -> f64 {
    let related = anatomy.muscles.related_dofs(m);
    related
        .iter()
        .position(|&d| d == dof)
        .map_or(0.0, |i| c.moment_arms(m)[i])
}

/// Maximal active torque about velocity DoF `dof` in direction `sign` (±1),
/// all agonists fully active, as a positive number, N·m.
pub fn max_active_torque(c: &Coordination, anatomy: &Anatomy, dof: usize, sign: f64) -> f64 {
    let s = c.s_joint()[dof - anatomy.muscles.root_dofs()];
    if sign > 0.0 { s[1] } else { -s[0] }
}

/// Velocity index of a function's DoF for a unit on `side`, if the skeleton has the body.
pub fn function_dof(skel: &Model, f: &Function, side: Side) -> Option<usize> {
    skel.body_index(&f.body(side))
        .map(|b| skel.bodies[b].idx_v + f.dof)
}

/// The peak over the DoF's range of motion of the maximal active torque of one joint action.
#[derive(Clone, Debug, PartialEq)]
pub struct Capacity {
    /// The action, e.g. `hip: flexion`.
    pub action: String,
    /// Side.
    pub side: Side,
    /// Peak torque, N·m (positive).
    pub peak_nm: f64,
    /// DoF angle of the peak, deg.
    pub at_deg: f64,
}

/// The joint actions of the torque-capacity report.
pub const CAPACITY_ACTIONS: &[&str] = &[
    "hip: flexion",
    "hip: extension",
    "hip: abduction",
    "hip: adduction",
    "knee: flexion",
    "knee: extension",
    "ankle: plantarflexion",
    "ankle: dorsiflexion",
    "ankle: inversion",
    "ankle: eversion",
    "lumbar: flexion",
    "lumbar: extension",
    "shoulder: flexion",
    "shoulder: extension",
    "shoulder: abduction",
    "elbow: flexion",
    "elbow: extension",
];

/// Peak maximal isometric torque of `action` on `side`, sweeping its DoF in
/// `steps` + 1 samples over `range_deg` (right-side DoF coordinate, deg;
/// mirrored for the left side like annotation ranges) or, when `None`, over
/// the skeleton's range of motion, other joints neutral.
pub fn capacity(
    anatomy: &Anatomy,
    action: &str,
    side: Side,
    range_deg: Option<(f64, f64)>,
    steps: usize,
) -> Result<Capacity, AnatomyError> {
    let mut f = Function::parse(action)?;
    f.range_deg = range_deg;
    let skel = &anatomy.skeleton;
    let b = skel
        .body_index(&f.body(side))
        .ok_or_else(|| AnatomyError::NoBody(f.body(side)))?;
    let dof = skel.bodies[b].idx_v + f.dof;
    let (lo, hi) = f.range(
        side,
        skel.dofs.lower[dof].max(-std::f64::consts::PI),
        skel.dofs.upper[dof].min(std::f64::consts::PI),
    );
    let mut ev = Evaluator::new(anatomy);
    let mut best = Capacity {
        action: f.text(),
        side,
        peak_nm: 0.0,
        at_deg: 0.0,
    };
    for i in 0..=steps {
        let angle = lo + (hi - lo) * i as f64 / steps as f64;
        let q = single_dof_pose(skel, b, f.dof, angle);
        let c = ev.at(&q)?;
        let t = max_active_torque(&c, anatomy, dof, f.sign(side));
        if t > best.peak_nm {
            best.peak_nm = t;
            best.at_deg = angle.to_degrees();
        }
    }
    Ok(best)
}

/// Body masses by name, kg.
pub fn segment_masses(skel: &Model) -> Vec<(String, f64)> {
    skel.bodies
        .iter()
        .map(|b| (b.name.clone(), b.inertia.mass))
        .collect()
}
