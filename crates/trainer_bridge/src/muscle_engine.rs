//! The validated muscle operations on one skeleton, independent of Python.
//!
//! A [`MuscleEngine`] owns a [`MuscleModel`] built against the skeleton of an
//! [`Engine`], its [`MuscleData`] workspace (which carries the coordination
//! solver's warm start from one solve to the next) and a skeleton workspace.
//! Every operation is stateless apart from that warm start: it validates its
//! arguments (returning an [`ArgError`] naming the bad one), runs the
//! kinematics and the muscle update at the given state, and copies the results
//! out.
//!
//! Output layouts (row-major): `fext` `nbodies × 6` rows `[moment; force]` in
//! the link frames; the dense J^c `n_actuated × M` (row k is v-index
//! `root_dofs + k`); `s_joint` `3 × n_actuated` (rows F^c_min, F^c_max, F^p).

use crate::args::{Arg, non_negative, positive};
use crate::engine::Engine;
use crate::errors::{ArgError, MuscleCallError};
use muscle_sim::{
    Bhargava2004, EnergyRate, ForceLaw, MuscleData, MuscleError, MuscleModel, MuscleOptions,
    PhysiologicalLaw, SolveReport, SolverOptions, ViaPointForces,
};
use std::path::Path;
use std::sync::Arc;

/// A muscle model on a skeleton, with its workspaces.
#[derive(Debug)]
pub struct MuscleEngine {
    /// The skeleton (shared with the `gaitnet.Model` it was loaded for).
    pub skeleton: Arc<Engine>,
    /// The muscle model.
    pub muscles: MuscleModel,
    /// Its state, with the conditions of [`MuscleEngine::set_conditions`].
    data: MuscleData,
    sk: skeleton::Data,
    /// Zero activations, for the updates that only need the geometry.
    zeros: Vec<f64>,
}

/// The muscle state at (q, v, a).
#[derive(Clone, Debug, PartialEq)]
pub struct UpdateOut {
    /// Path lengths L, m (M).
    pub lengths: Vec<f64>,
    /// Lengthening velocities L̇, m/s (M).
    pub velocities: Vec<f64>,
    /// Tendon forces, N, tension positive (M).
    pub forces: Vec<f64>,
    /// Per-body muscle wrenches, `nbodies × 6` rows `[moment (N·m) about the link origin; force (N)]`, link frames.
    pub fext: Vec<f64>,
    /// Normalised fibre lengths l̃ = l_M / l_opt (M).
    pub norm_fiber_lengths: Vec<f64>,
}

/// The coordination data at (q, v).
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinationOut {
    /// Dense J^c on the actuated DoFs, row-major `n_actuated × M`, N·m per unit activation.
    pub jc: Vec<f64>,
    /// The packed J^c values: unit m's values on its related DoFs, in unit order.
    pub jc_packed: Vec<f64>,
    /// The moment arms −∂L/∂q in the packed layout, m (or m/rad).
    pub moment_arms_packed: Vec<f64>,
    /// F^p on the actuated DoFs, N·m (n_actuated).
    pub passive: Vec<f64>,
    /// `s_joint`, row-major `3 × n_actuated`: F^c_min, F^c_max, F^p, N·m.
    pub s_joint: Vec<f64>,
}

/// The energy measures at (q, v, a).
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyOut {
    /// Σ a².
    pub effort: f64,
    /// Total Bhargava et al. (2004) metabolic rate, W.
    pub metabolic_rate: f64,
    /// Per-unit rates, W.
    pub rates: Vec<EnergyRate>,
    /// Per-unit muscle mass, kg.
    pub mass: Vec<f64>,
}

/// Muscle-model settings from their Python names: `law` is `"gaitnet"` or
/// `"physiological"`, `via_point_forces` is `"blended"` or `"primary"`, the
/// blend radius is in m (≥ 0).
pub fn muscle_options(
    law: &str,
    via_point_forces: &str,
    blend_radius: f64,
) -> Result<MuscleOptions, ArgError> {
    let law = match law {
        "gaitnet" => ForceLaw::default(),
        "physiological" => ForceLaw::Physiological(PhysiologicalLaw::default()),
        other => {
            return Err(ArgError::new(
                "law",
                format!("must be \"gaitnet\" or \"physiological\", got {other:?}"),
            ));
        }
    };
    let via_point_forces = match via_point_forces {
        "blended" => ViaPointForces::Blended,
        "primary" => ViaPointForces::PrimaryBody,
        other => {
            return Err(ArgError::new(
                "via_point_forces",
                format!("must be \"blended\" or \"primary\", got {other:?}"),
            ));
        }
    };
    let blend_radius = non_negative("blend_radius", blend_radius)?;
    Ok(MuscleOptions {
        law,
        via_point_forces,
        blend_radius,
    })
}

/// Solver settings, checked: `regularization` (relative, > 0), `tolerance` (> 0), `max_iterations` (≥ 1).
pub fn solver_options(
    regularization: f64,
    tolerance: f64,
    max_iterations: usize,
    warm_start: bool,
) -> Result<SolverOptions, ArgError> {
    let regularization = positive("regularization", regularization)?;
    let tolerance = positive("tolerance", tolerance)?;
    if max_iterations == 0 {
        return Err(ArgError::new("max_iterations", "must be >= 1, got 0"));
    }
    Ok(SolverOptions {
        regularization,
        tolerance,
        max_iterations,
        warm_start,
        ..Default::default()
    })
}

/// Splits a condition error into the argument it concerns.
fn condition_error(e: MuscleError) -> ArgError {
    match &e {
        MuscleError::Condition { parameter, .. } => ArgError::new(parameter, e.to_string()),
        MuscleError::Shape { what, .. } => ArgError::new(what, e.to_string()),
        _ => ArgError::new("conditions", e.to_string()),
    }
}

impl MuscleEngine {
    /// Wraps a muscle model built against `skeleton.model`.
    pub fn new(muscles: MuscleModel, skeleton: Arc<Engine>) -> MuscleEngine {
        let data = MuscleData::new(&muscles);
        let sk = skeleton::Data::new(&skeleton.model);
        let zeros = vec![0.0; muscles.len()];
        MuscleEngine {
            skeleton,
            muscles,
            data,
            sk,
            zeros,
        }
    }

    /// Loads a MASS muscle file for the skeleton of `skeleton`.
    pub fn load(
        path: &Path,
        skeleton: Arc<Engine>,
        options: MuscleOptions,
    ) -> Result<MuscleEngine, MuscleError> {
        let muscles = muscle_sim::load_mass_muscles(path, &skeleton.model, options)?;
        Ok(MuscleEngine::new(muscles, skeleton))
    }

    /// Number of units M.
    pub fn len(&self) -> usize {
        self.muscles.len()
    }

    /// True when the model has no units.
    pub fn is_empty(&self) -> bool {
        self.muscles.is_empty()
    }

    /// A vector of per-unit values in [0, 1] (activations, excitations): length M, finite.
    pub fn unit_interval<'a>(&self, a: &'a Arg) -> Result<&'a [f64], ArgError> {
        let units = self.muscles.units();
        let x = a.expect_shape(&[units.len()], "number of muscles")?;
        a.expect_finite(|i| format!("entry {i} (muscle '{}')", units[i].name))?;
        match x.iter().position(|v| !(0.0..=1.0).contains(v)) {
            Some(i) => Err(a.error(format!(
                "entry {i} (muscle '{}') is {}, must be in [0, 1]",
                units[i].name, x[i]
            ))),
            None => Ok(x),
        }
    }

    /// Kinematics and muscle update at (q, v) with activations `a`.
    fn run_update(&mut self, q: &Arg, v: &Arg, a: Option<&Arg>) -> Result<(), MuscleCallError> {
        let (q, v) = (self.skeleton.configuration(q)?, self.skeleton.tangent(v)?);
        let a = match a {
            Some(a) => self.unit_interval(a)?,
            None => &self.zeros,
        };
        muscle_sim::update(&self.muscles, &mut self.data, &mut self.sk, q, v, a)?;
        Ok(())
    }

    /// Update, then the coordination data, at (q, v).
    fn run_coordination(&mut self, q: &Arg, v: &Arg) -> Result<(), MuscleCallError> {
        self.run_update(q, v, None)?;
        muscle_sim::coordination_data(&self.muscles, &mut self.data)?;
        Ok(())
    }

    /// Lengths, velocities, forces and body wrenches at (q, v) with activations `a`.
    pub fn update(&mut self, q: &Arg, v: &Arg, a: &Arg) -> Result<UpdateOut, MuscleCallError> {
        self.run_update(q, v, Some(a))?;
        let d = &self.data;
        Ok(UpdateOut {
            lengths: d.lengths().to_vec(),
            velocities: d.velocities().to_vec(),
            forces: d.forces().to_vec(),
            fext: d
                .fext()
                .iter()
                .flat_map(|f| f.n.to_array().into_iter().chain(f.f.to_array()))
                .collect(),
            norm_fiber_lengths: d
                .fiber_states()
                .iter()
                .zip(d.activations())
                .map(|(s, &a)| s.norm_length_at(a))
                .collect(),
        })
    }

    /// J^c (dense and packed), moment arms, F^p and s_joint at (q, v).
    pub fn coordination(&mut self, q: &Arg, v: &Arg) -> Result<CoordinationOut, MuscleCallError> {
        self.run_coordination(q, v)?;
        let c = muscle_sim::Coordination::of(&self.muscles, &self.data)?;
        let (n, root) = (self.muscles.n_actuated(), self.muscles.root_dofs());
        let mut jc = vec![0.0; n * self.muscles.len()];
        c.dense_actuated(&mut jc)?;
        let moment_arms_packed = (0..self.muscles.len())
            .flat_map(|m| c.moment_arms(m).iter().copied())
            .collect();
        let mut s_joint = vec![0.0; 3 * n];
        for (k, row) in c.s_joint().iter().enumerate() {
            for (r, x) in row.iter().enumerate() {
                s_joint[r * n + k] = *x;
            }
        }
        Ok(CoordinationOut {
            jc,
            jc_packed: c.packed().to_vec(),
            moment_arms_packed,
            passive: c.passive()[root..].to_vec(),
            s_joint,
        })
    }

    /// The generalised muscle force `J^c a + F^p` (length nv, root entries zero) at (q, v).
    pub fn torque(&mut self, q: &Arg, v: &Arg, a: &Arg) -> Result<Vec<f64>, MuscleCallError> {
        let act = self.unit_interval(a)?.to_vec();
        self.run_coordination(q, v)?;
        let mut out = vec![0.0; self.skeleton.model.nv];
        muscle_sim::Coordination::of(&self.muscles, &self.data)?.torque(&act, &mut out)?;
        Ok(out)
    }

    /// The coordination QP at (q, v) for `tau_des` (length nv, root entries
    /// ignored): the activations and the solver's report.
    pub fn solve(
        &mut self,
        q: &Arg,
        v: &Arg,
        tau_des: &Arg,
        opts: &SolverOptions,
    ) -> Result<(Vec<f64>, SolveReport), MuscleCallError> {
        let tau = self.skeleton.tangent(tau_des)?;
        self.run_coordination(q, v)?;
        let report = muscle_sim::solve(&self.muscles, &mut self.data, tau, opts)?;
        Ok((self.data.coordination_solution().to_vec(), report))
    }

    /// Forgets the solver's warm start.
    pub fn reset_warm_start(&mut self) {
        self.data.reset_warm_start();
    }

    /// Effort Σa² and the Bhargava et al. (2004) metabolic rates at (q, v)
    /// with activations `a`; `excitation` (default: the activations) drives the heat terms.
    pub fn energy(
        &mut self,
        q: &Arg,
        v: &Arg,
        a: &Arg,
        excitation: Option<&Arg>,
    ) -> Result<EnergyOut, MuscleCallError> {
        let u = match excitation {
            Some(e) => Some(self.unit_interval(e)?.to_vec()),
            None => None,
        };
        self.run_update(q, v, Some(a))?;
        let model = Bhargava2004::default();
        let mut rates = vec![EnergyRate::default(); self.muscles.len()];
        let metabolic_rate = model.rates(&self.muscles, &self.data, u.as_deref(), &mut rates)?;
        let mass = self
            .data
            .params()
            .iter()
            .map(|p| model.muscle_mass(p))
            .collect();
        Ok(EnergyOut {
            effort: muscle_sim::effort(self.data.activations()),
            metabolic_rate,
            rates,
            mass,
        })
    }

    /// The conditions in effect: (weakness, contracture), each of length M.
    pub fn conditions(&self) -> (Vec<f64>, Vec<f64>) {
        self.data
            .conditions()
            .iter()
            .map(|c| (c.weakness, c.contracture))
            .unzip()
    }

    /// Sets the conditions (each of length M; `None` keeps the current values).
    /// Nothing changes unless all are valid; an out-of-range value is an error naming the muscle.
    pub fn set_conditions(
        &mut self,
        weakness: Option<&Arg>,
        contracture: Option<&Arg>,
    ) -> Result<(), ArgError> {
        let m = self.muscles.len();
        let (mut w, mut c) = self.conditions();
        if let Some(a) = weakness {
            w.copy_from_slice(a.expect_shape(&[m], "number of muscles")?);
        }
        if let Some(a) = contracture {
            c.copy_from_slice(a.expect_shape(&[m], "number of muscles")?);
        }
        self.data
            .set_conditions(&self.muscles, &w, &c)
            .map_err(condition_error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skeleton::SplitMix64;
    use std::io::Write;

    /// Four units on the built-in humanoid (hip, knee + hip with a via point near the knee, ankle, elbow).
    const XML: &str = r#"<Muscle>
  <Unit name="R_Iliacus" f0="800" lm="0.9" lt="0.15">
    <Waypoint body="Pelvis" p="-0.07 0.99 0.06"/>
    <Waypoint body="FemurR" p="-0.08 0.80 0.03"/>
  </Unit>
  <Unit name="R_Rectus_Femoris" f0="1100" lm="0.8" lt="0.25">
    <Waypoint body="Pelvis" p="-0.07 0.96 0.07"/>
    <Waypoint body="FemurR" p="-0.085 0.70 0.06"/>
    <Waypoint body="FemurR" p="-0.088 0.50 0.05"/>
    <Waypoint body="TibiaR" p="-0.088 0.42 0.045"/>
  </Unit>
  <Unit name="R_Soleus" f0="2500" lm="0.6" lt="0.35">
    <Waypoint body="TibiaR" p="-0.09 0.33 -0.03"/>
    <Waypoint body="TalusR" p="-0.088 0.045 -0.06"/>
  </Unit>
  <Unit name="R_Biceps" f0="500" lm="0.8" lt="0.2">
    <Waypoint body="ArmR" p="-0.18 1.33 0.03"/>
    <Waypoint body="ForeArmR" p="-0.18 1.00 0.03"/>
  </Unit>
</Muscle>
"#;

    fn engine() -> MuscleEngine {
        let skel = Arc::new(Engine::new(skeleton::builtin::humanoid()));
        let specs = muscle_sim::parse_mass_muscles(XML, "<test>").unwrap();
        let muscles =
            MuscleModel::new(&skel.model, &specs, MuscleOptions::default(), "<test>").unwrap();
        MuscleEngine::new(muscles, skel)
    }

    fn state(e: &MuscleEngine, seed: u64) -> (Arg, Arg) {
        let q = e.skeleton.random_configuration(seed, 0.3).unwrap();
        let v = skeleton::random_vector(&mut SplitMix64::new(seed), e.skeleton.model.nv, 0.5);
        (Arg::vector("q", q), Arg::vector("v", v))
    }

    #[test]
    fn options_by_name() {
        assert!(muscle_options("gaitnet", "blended", 0.08).is_ok());
        assert!(matches!(
            muscle_options("physiological", "primary", 0.0).unwrap().law,
            ForceLaw::Physiological(_)
        ));
        assert_eq!(
            muscle_options("hill", "blended", 0.08).unwrap_err().arg,
            "law"
        );
        assert_eq!(
            muscle_options("gaitnet", "both", 0.08).unwrap_err().arg,
            "via_point_forces"
        );
        assert_eq!(
            muscle_options("gaitnet", "blended", -1.0).unwrap_err().arg,
            "blend_radius"
        );
        assert_eq!(
            solver_options(0.0, 1e-9, 10, true).unwrap_err().arg,
            "regularization"
        );
        assert_eq!(
            solver_options(1e-4, f64::NAN, 10, true).unwrap_err().arg,
            "tolerance"
        );
        assert_eq!(
            solver_options(1e-4, 1e-9, 0, true).unwrap_err().arg,
            "max_iterations"
        );
    }

    #[test]
    fn load_reports_file_line_and_attribute() {
        let dir =
            std::env::temp_dir().join(format!("trainer_bridge_muscles_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.xml");
        let bad = XML.replace("f0=\"2500\"", "f0=\"-3\"");
        std::fs::File::create(&path)
            .unwrap()
            .write_all(bad.as_bytes())
            .unwrap();
        let skel = Arc::new(Engine::new(skeleton::builtin::humanoid()));
        let err = MuscleEngine::load(&path, skel.clone(), MuscleOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("bad.xml:12") && err.contains("f0") && err.contains("R_Soleus"),
            "{err}"
        );
        let good = dir.join("good.xml");
        std::fs::write(&good, XML).unwrap();
        assert_eq!(
            MuscleEngine::load(&good, skel, MuscleOptions::default())
                .unwrap()
                .len(),
            4
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn validation_names_arguments_and_muscles() {
        let mut e = engine();
        let (q, v) = state(&e, 1);
        let mut a = vec![0.5; 4];
        a[2] = 1.5;
        let err = e
            .update(&q, &v, &Arg::vector("a", a))
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("argument 'a': entry 2 (muscle 'R_Soleus') is 1.5"),
            "{err}"
        );
        let err = e
            .update(&q, &v, &Arg::vector("a", vec![0.5; 3]))
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("argument 'a': has shape (3,)"), "{err}");
        let tau = Arg::vector("tau_des", vec![0.0; e.skeleton.model.n_actuated()]);
        let opts = SolverOptions::default();
        assert!(
            e.solve(&q, &v, &tau, &opts)
                .unwrap_err()
                .to_string()
                .starts_with("argument 'tau_des'")
        );
        let mut w = vec![1.0; 4];
        w[1] = 0.0;
        let err = e
            .set_conditions(Some(&Arg::vector("weakness", w)), None)
            .unwrap_err();
        assert_eq!(err.arg, "weakness");
        assert!(err.message.contains("R_Rectus_Femoris"), "{err}");
        let err = e
            .set_conditions(
                None,
                Some(&Arg::vector("contracture", vec![1.0, 1.0, f64::NAN, 1.0])),
            )
            .unwrap_err();
        assert!(err.to_string().contains("R_Soleus"), "{err}");
        assert_eq!(e.conditions(), (vec![1.0; 4], vec![1.0; 4]));
        e.set_conditions(
            Some(&Arg::vector("weakness", vec![0.5, 1.0, 1.0, 1.0])),
            Some(&Arg::vector("contracture", vec![1.0, 0.7, 1.0, 1.0])),
        )
        .unwrap();
        assert_eq!(
            e.conditions(),
            (vec![0.5, 1.0, 1.0, 1.0], vec![1.0, 0.7, 1.0, 1.0])
        );
    }

    #[test]
    fn coordination_matches_update_forces() {
        let mut e = engine();
        let nv = e.skeleton.model.nv;
        for seed in 0..5 {
            let (q, v) = state(&e, seed);
            let a = Arg::vector("a", vec![0.1 + 0.2 * seed as f64, 0.8, 0.3, 1.0]);
            let c = e.coordination(&q, &v).unwrap();
            let tau = e.torque(&q, &v, &a).unwrap();
            let u = e.update(&q, &v, &a).unwrap();
            // The generalised force of the wrenches: rnea without them minus rnea with them.
            let zero = Arg::vector("a", vec![0.0; nv]);
            let fext = Arg {
                name: "fext",
                data: u.fext.clone(),
                shape: vec![e.skeleton.model.nbodies(), 6],
            };
            let with = e.skeleton.rnea(&q, &v, &zero, Some(&fext)).unwrap();
            let without = e.skeleton.rnea(&q, &v, &zero, None).unwrap();
            let (n, root, m) = (e.muscles.n_actuated(), e.muscles.root_dofs(), e.len());
            let scale = tau.iter().fold(1.0f64, |s, x| s.max(x.abs()));
            for i in 0..nv {
                let from_fext = without[i] - with[i];
                let from_jc = if i < root {
                    0.0
                } else {
                    c.passive[i - root]
                        + (0..m)
                            .map(|mi| c.jc[(i - root) * m + mi] * a.data[mi])
                            .sum::<f64>()
                };
                assert!(
                    (from_fext - tau[i]).abs() <= 1e-9 * scale,
                    "dof {i}: {from_fext} vs {}",
                    tau[i]
                );
                assert!(
                    (from_jc - tau[i]).abs() <= 1e-9 * scale,
                    "dof {i}: {from_jc} vs {}",
                    tau[i]
                );
            }
            for k in 0..n {
                assert!(c.s_joint[k] <= 0.0 && c.s_joint[n + k] >= 0.0);
                assert_eq!(c.s_joint[2 * n + k], c.passive[k]);
            }
            assert_eq!(c.jc_packed.len(), e.muscles.total_related_dofs());
        }
    }

    #[test]
    fn solve_reaches_feasible_targets_and_energy_is_consistent() {
        let mut e = engine();
        let (q, v) = state(&e, 3);
        let a_true = Arg::vector("a", vec![0.2, 0.4, 0.6, 0.8]);
        let tau = e.torque(&q, &v, &a_true).unwrap();
        let (a, report) = e
            .solve(
                &q,
                &v,
                &Arg::vector("tau_des", tau.clone()),
                &SolverOptions::default(),
            )
            .unwrap();
        assert!(report.converged, "{report:?}");
        assert!(a.iter().all(|x| (0.0..=1.0).contains(x)));
        let back = e.torque(&q, &v, &Arg::vector("a", a.clone())).unwrap();
        let norm = tau.iter().map(|x| x * x).sum::<f64>().sqrt();
        let res = tau
            .iter()
            .zip(&back)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            (res - report.residual_torque).abs() <= 1e-9 * norm,
            "{res} vs {}",
            report.residual_torque
        );
        let en = e
            .energy(&q, &v, &Arg::vector("a", a.clone()), None)
            .unwrap();
        assert!((en.effort - a.iter().map(|x| x * x).sum::<f64>()).abs() < 1e-15);
        assert!((en.metabolic_rate - en.rates.iter().map(|r| r.total()).sum::<f64>()).abs() < 1e-9);
        assert!(en.mass.iter().all(|m| *m > 0.0));
        e.reset_warm_start();
        let (_, cold) = e
            .solve(
                &q,
                &v,
                &Arg::vector("tau_des", tau),
                &SolverOptions::default(),
            )
            .unwrap();
        assert!(!cold.warm_started);
    }
}
