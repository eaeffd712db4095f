//! Initial-pose optimisation (paper Eq. 11):
//!
//! ```text
//! min_q  F_pᵀ W F_p + w_com ‖p_com − p_stance‖²
//! ```
//!
//! `F_p` are the muscles' passive generalised forces on the actuated DoFs (a
//! contracted muscle stretched by the reference pose pulls hard), `W` weighs
//! the DoFs of the legs (joints whose subtree touches the ground) 1 and the
//! others `upper_body_weight`, and the second term keeps the whole-body COM
//! above the stance foot (horizontal distance). Projected gradient descent
//! with forward-difference gradients and backtracking; every iterate is
//! projected into the joint limits (ball joints: per rotation-vector
//! component, as the limits are defined), so the result never leaves the ROM.

use glam::{DQuat, DVec3};
use muscle_sim::{MuscleData, MuscleModel};
use skeleton::model::{quat_exp, quat_log};
use skeleton::{Data, JointKind, Model, center_of_mass, forward_kinematics_positions, integrate};

/// Settings of the optimisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseOptimization {
    /// Gradient iterations.
    pub iterations: usize,
    /// Weight of the COM term, (N·m)²/m².
    pub w_com: f64,
    /// Weight of upper-body DoFs relative to the legs'.
    pub upper_body_weight: f64,
    /// Forward-difference step, rad.
    pub fd_step: f64,
}

impl Default for PoseOptimization {
    fn default() -> Self {
        PoseOptimization {
            iterations: 20,
            w_com: 1.0e4,
            upper_body_weight: 0.1,
            fd_step: 1e-5,
        }
    }
}

/// The problem at one reset.
pub struct PoseProblem<'a> {
    model: &'a Model,
    muscles: Option<(&'a MuscleModel, &'a mut MuscleData)>,
    data: Data,
    weights: Vec<f64>,
    stance_foot: usize,
    opts: PoseOptimization,
}

impl<'a> PoseProblem<'a> {
    /// Sets up the problem; `stance_foot` is the body whose COM the whole-body COM should be above.
    pub fn new(
        model: &'a Model,
        muscles: Option<(&'a MuscleModel, &'a mut MuscleData)>,
        stance_foot: usize,
        opts: PoseOptimization,
    ) -> Self {
        // Whether each body's subtree carries contact geometry (the legs).
        let mut touches_ground: Vec<bool> = model
            .bodies
            .iter()
            .map(|b| !b.contact_boxes.is_empty())
            .collect();
        for i in (1..model.nbodies()).rev() {
            if let Some(p) = model.bodies[i].parent {
                touches_ground[p] |= touches_ground[i];
            }
        }
        let root = model.bodies[0].joint.nv();
        let weights = (root..model.nv)
            .map(|k| {
                if touches_ground[model.dof_body[k]] {
                    1.0
                } else {
                    opts.upper_body_weight
                }
            })
            .collect();
        PoseProblem {
            model,
            muscles,
            data: Data::new(model),
            weights,
            stance_foot,
            opts,
        }
    }

    /// The Eq. 11 objective at `q`.
    pub fn objective(&mut self, q: &[f64]) -> f64 {
        let model = self.model;
        forward_kinematics_positions(model, &mut self.data, q);
        let com = center_of_mass(model, &self.data);
        let foot = self.data.pose[self.stance_foot]
            .point_to_parent(model.bodies[self.stance_foot].inertia.com);
        let d = DVec3::new(com.x - foot.x, 0.0, com.z - foot.z);
        let mut f = self.opts.w_com * d.length_squared();
        if let Some((m, md)) = &mut self.muscles {
            // Passive forces need the muscle geometry at q (velocities do not matter for F_p).
            let v = vec![0.0; model.nv];
            let zero = vec![0.0; m.len()];
            skeleton::forward_kinematics(model, &mut self.data, q, &v);
            if muscle_sim::update_from_kinematics(m, md, &self.data, &zero).is_ok()
                && let Ok(c) = muscle_sim::coordination_data(m, md)
            {
                let root = model.bodies[0].joint.nv();
                f += c.passive()[root..]
                    .iter()
                    .zip(&self.weights)
                    .map(|(p, w)| w * p * p)
                    .sum::<f64>();
            }
        }
        f
    }

    /// Projects `q` into the joint limits in place.
    pub fn project(&self, q: &mut [f64]) {
        let (lo, hi) = (&self.model.dofs.lower, &self.model.dofs.upper);
        for b in &self.model.bodies {
            let (iq, iv) = (b.idx_q, b.idx_v);
            match b.joint {
                JointKind::Revolute { .. } => q[iq] = q[iq].clamp(lo[iv], hi[iv]),
                JointKind::Ball => {
                    let r = quat_log(DQuat::from_xyzw(q[iq], q[iq + 1], q[iq + 2], q[iq + 3]));
                    let c = DVec3::new(
                        r.x.clamp(lo[iv], hi[iv]),
                        r.y.clamp(lo[iv + 1], hi[iv + 1]),
                        r.z.clamp(lo[iv + 2], hi[iv + 2]),
                    );
                    if c != r {
                        let out = quat_exp(c);
                        q[iq..iq + 4].copy_from_slice(&[out.x, out.y, out.z, out.w]);
                    }
                }
                JointKind::Free | JointKind::Fixed => {}
            }
        }
    }

    /// Optimises from `q0` (root position and orientation included: the root
    /// may tilt to bring the COM over the foot). Returns the pose and the
    /// objective before and after.
    pub fn solve(&mut self, q0: &[f64]) -> (Vec<f64>, f64, f64) {
        let nv = self.model.nv;
        let mut q = q0.to_vec();
        self.project(&mut q);
        let f0 = self.objective(&q);
        let mut f = f0;
        let mut step = 1e-3;
        let mut trial = vec![0.0; q.len()];
        let mut dir = vec![0.0; nv];
        for _ in 0..self.opts.iterations {
            // Forward-difference gradient over the root rotation and all joints
            // (not the root translation: the pose is placed on the ground afterwards).
            let mut grad = vec![0.0; nv];
            for (k, g) in grad.iter_mut().enumerate().skip(3) {
                dir.iter_mut().for_each(|d| *d = 0.0);
                dir[k] = 1.0;
                integrate(self.model, &q, &dir, self.opts.fd_step, &mut trial);
                *g = (self.objective(&trial) - f) / self.opts.fd_step;
            }
            let gnorm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            if gnorm < 1e-12 {
                break;
            }
            // Backtracking along the projected steepest descent.
            let mut improved = false;
            for _ in 0..12 {
                for (d, g) in dir.iter_mut().zip(&grad) {
                    *d = -g / gnorm;
                }
                integrate(self.model, &q, &dir, step, &mut trial);
                self.project(&mut trial);
                let ft = self.objective(&trial);
                if ft < f {
                    q.copy_from_slice(&trial);
                    f = ft;
                    step *= 1.5;
                    improved = true;
                    break;
                }
                step *= 0.3;
            }
            if !improved {
                break;
            }
        }
        (q, f0, f)
    }
}
