//! The validated operations on one model, independent of Python.
//!
//! An [`Engine`] owns an immutable [`skeleton::Model`] and a small pool of
//! [`skeleton::Data`] workspaces, so that stateless calls (`aba`, `rnea`, ...)
//! reuse buffers and may run on several threads at once. Every operation
//! first validates its arguments (shapes, finiteness, unit quaternions) and
//! returns an [`ArgError`] naming the bad one instead of panicking.
//!
//! Output layouts (all row-major): rotations `nb × 3 × 3` (columns are the
//! link axes in world coordinates), positions `nb × 3`, spatial vectors
//! `nb × 6` as `[angular; linear]`, the mass matrix `nv × nv`.

use crate::args::{Arg, non_negative, positive};
use crate::errors::{ArgError, StepError};
use glam::{DMat3, DVec3};
use skeleton::{Data, Force, Ground, JointVector, Model, SplitMix64, StepConfig};
use std::sync::Mutex;

/// How many idle workspaces an engine keeps.
const POOL_SIZE: usize = 8;

/// A model with a pool of workspaces.
#[derive(Debug)]
pub struct Engine {
    /// The model (immutable).
    pub model: Model,
    pool: Mutex<Vec<Data>>,
}

/// World poses of all link frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Poses {
    /// Row-major rotations, `nb × 3 × 3`.
    pub rotations: Vec<f64>,
    /// Origins, `nb × 3`, m.
    pub positions: Vec<f64>,
}

/// Row-major entries of a 3×3 matrix (glam is column-major).
pub fn mat3_row_major(m: &DMat3) -> [f64; 9] {
    m.transpose().to_cols_array()
}

/// A 3×3 matrix from row-major entries.
pub fn mat3_from_row_major(r: &[f64]) -> DMat3 {
    DMat3::from_cols_slice(r).transpose()
}

/// Spatial forces from rows `[moment (3), force (3)]`, one row per body.
pub fn forces_from_rows(rows: &[f64]) -> Vec<Force> {
    rows.chunks_exact(6)
        .map(|r| Force::new(DVec3::new(r[0], r[1], r[2]), DVec3::new(r[3], r[4], r[5])))
        .collect()
}

impl Engine {
    /// Wraps a model.
    pub fn new(model: Model) -> Engine {
        Engine {
            model,
            pool: Mutex::new(Vec::new()),
        }
    }

    /// Runs `f` with a workspace from the pool (a new one when the pool is empty).
    pub fn with_data<R>(&self, f: impl FnOnce(&Model, &mut Data) -> R) -> R {
        let taken = self.pool.lock().unwrap_or_else(|e| e.into_inner()).pop();
        let mut data = taken.unwrap_or_else(|| Data::new(&self.model));
        let r = f(&self.model, &mut data);
        let mut pool = self.pool.lock().unwrap_or_else(|e| e.into_inner());
        if pool.len() < POOL_SIZE {
            pool.push(data);
        }
        r
    }

    /// A configuration argument: length nq, finite, unit quaternions (tolerance 1e-6).
    pub fn configuration<'a>(&self, a: &'a Arg) -> Result<&'a [f64], ArgError> {
        let q = a.expect_shape(&[self.model.nq], "nq")?;
        self.model
            .check_configuration(q)
            .map_err(|m| a.error(m.to_string()))?;
        Ok(q)
    }

    /// A tangent argument (velocity, acceleration, joint force): length nv, finite.
    pub fn tangent<'a>(&self, a: &'a Arg) -> Result<&'a [f64], ArgError> {
        let x = a.expect_shape(&[self.model.nv], "nv")?;
        a.expect_finite(|i| format!("entry {i} ({})", self.model.dof_name(i)))?;
        Ok(x)
    }

    /// An optional external-force argument: shape (nb, 6), rows `[moment, force]`
    /// in each body's link frame, finite.
    pub fn external_forces(&self, a: Option<&Arg>) -> Result<Option<Vec<Force>>, ArgError> {
        let Some(a) = a else { return Ok(None) };
        let rows = a.expect_shape(&[self.model.nbodies(), 6], "nbodies, 6")?;
        a.expect_finite(|i| {
            format!(
                "entry {} (body '{}')",
                a.index_str(i),
                self.model.bodies[i / 6].name
            )
        })?;
        Ok(Some(forces_from_rows(rows)))
    }

    /// World poses of the link frames.
    pub fn fk(&self, q: &Arg) -> Result<Poses, ArgError> {
        let q = self.configuration(q)?;
        Ok(self.with_data(|m, d| {
            skeleton::forward_kinematics_positions(m, d, q);
            let mut rotations = Vec::with_capacity(9 * m.nbodies());
            let mut positions = Vec::with_capacity(3 * m.nbodies());
            for x in &d.pose {
                rotations.extend(mat3_row_major(&x.rot));
                positions.extend(x.pos.to_array());
            }
            Poses {
                rotations,
                positions,
            }
        }))
    }

    /// Spatial velocities of the bodies in their link frames, `nb × 6` `[ω; v]`.
    pub fn fk_velocity(&self, q: &Arg, v: &Arg) -> Result<Vec<f64>, ArgError> {
        let (q, v) = (self.configuration(q)?, self.tangent(v)?);
        Ok(self.with_data(|m, d| {
            skeleton::forward_kinematics(m, d, q, v);
            d.vel
                .iter()
                .flat_map(|s| s.w.to_array().into_iter().chain(s.v.to_array()))
                .collect()
        }))
    }

    /// Forward dynamics by ABA.
    pub fn aba(
        &self,
        q: &Arg,
        v: &Arg,
        tau: &Arg,
        fext: Option<&Arg>,
    ) -> Result<Vec<f64>, ArgError> {
        let (q, v, tau) = (self.configuration(q)?, self.tangent(v)?, self.tangent(tau)?);
        let fext = self.external_forces(fext)?;
        Ok(self.with_data(|m, d| skeleton::aba(m, d, q, v, tau, fext.as_deref()).to_vec()))
    }

    /// Inverse dynamics by RNEA.
    pub fn rnea(
        &self,
        q: &Arg,
        v: &Arg,
        a: &Arg,
        fext: Option<&Arg>,
    ) -> Result<Vec<f64>, ArgError> {
        let (q, v, a) = (self.configuration(q)?, self.tangent(v)?, self.tangent(a)?);
        let fext = self.external_forces(fext)?;
        Ok(self.with_data(|m, d| skeleton::rnea(m, d, q, v, a, fext.as_deref()).to_vec()))
    }

    /// The mass matrix by CRBA, row-major nv × nv (both triangles filled; symmetric up to rounding).
    pub fn crba(&self, q: &Arg) -> Result<Vec<f64>, ArgError> {
        let q = self.configuration(q)?;
        Ok(self.with_data(|m, d| skeleton::crba(m, d, q).to_vec()))
    }

    /// Stable-PD joint torques toward `q_target` for a step of `h` seconds.
    pub fn stable_pd(
        &self,
        q: &Arg,
        v: &Arg,
        q_target: &Arg,
        h: f64,
        tau_other: Option<&Arg>,
        fext: Option<&Arg>,
    ) -> Result<Vec<f64>, ArgError> {
        let (q, v, qt) = (
            self.configuration(q)?,
            self.tangent(v)?,
            self.configuration(q_target)?,
        );
        let h = positive("h", h)?;
        let other = match tau_other {
            Some(t) => self.tangent(t)?.to_vec(),
            None => Vec::new(),
        };
        let fext = self.external_forces(fext)?;
        Ok(self.with_data(|m, d| skeleton::stable_pd(m, d, q, v, qt, h, &other, fext.as_deref())))
    }

    /// Centre of mass in world coordinates, m.
    pub fn center_of_mass(&self, q: &Arg) -> Result<[f64; 3], ArgError> {
        let q = self.configuration(q)?;
        Ok(self.with_data(|m, d| {
            skeleton::forward_kinematics_positions(m, d, q);
            skeleton::center_of_mass(m, d).to_array()
        }))
    }

    /// The step settings for time step `h`, with or without ground contact.
    pub fn step_config(h: f64, contact: bool) -> Result<StepConfig, ArgError> {
        let h = positive("h", h)?;
        Ok(StepConfig {
            h,
            ground: contact.then(Ground::default),
            ..StepConfig::default()
        })
    }

    /// One stateless step from (q, v): contact stick anchors start fresh.
    /// `tau` must have length nv; its finiteness is checked by the simulator
    /// (a non-finite entry is a [`StepError::Sim`]).
    pub fn step(
        &self,
        q: &Arg,
        v: &Arg,
        tau: &Arg,
        fext: Option<&Arg>,
        cfg: &StepConfig,
    ) -> Result<(Vec<f64>, Vec<f64>), StepError> {
        let (mut q, mut v) = (self.configuration(q)?.to_vec(), self.tangent(v)?.to_vec());
        let tau = tau.expect_shape(&[self.model.nv], "nv")?;
        let fext = self.external_forces(fext)?;
        self.with_data(|m, d| {
            d.contact.reset();
            skeleton::step(m, d, &mut q, &mut v, tau, fext.as_deref(), cfg)
        })?;
        Ok((q, v))
    }

    /// Mirrors `x` about the sagittal plane; `kind` is `"q"` (configuration) or `"v"` (tangent).
    pub fn mirror(&self, x: &Arg, kind: &str) -> Result<Vec<f64>, ArgError> {
        let (jv, xs) = match kind {
            "q" => (JointVector::Configuration, self.configuration(x)?),
            "v" => (JointVector::Tangent, self.tangent(x)?),
            other => {
                return Err(ArgError::new(
                    "kind",
                    format!(
                        "must be \"q\" (configuration) or \"v\" (velocity, acceleration or force), got {other:?}"
                    ),
                ));
            }
        };
        self.model
            .mirror(xs, jv)
            .map_err(|m| x.error(format!("cannot mirror: {m}")))
    }

    /// A reproducible random configuration (see [`skeleton::random_configuration`]).
    pub fn random_configuration(&self, seed: u64, max_angle: f64) -> Result<Vec<f64>, ArgError> {
        let max_angle = non_negative("max_angle", max_angle)?;
        Ok(skeleton::random_configuration(
            &self.model,
            &mut SplitMix64::new(seed),
            max_angle,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine() -> Engine {
        Engine::new(skeleton::builtin::humanoid())
    }

    #[test]
    fn row_major_round_trip() {
        let m = DMat3::from_cols(
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(4.0, 5.0, 6.0),
            DVec3::new(7.0, 8.0, 9.0),
        );
        let r = mat3_row_major(&m);
        assert_eq!(r, [1.0, 4.0, 7.0, 2.0, 5.0, 8.0, 3.0, 6.0, 9.0]);
        assert_eq!(mat3_from_row_major(&r), m);
    }

    #[test]
    fn forces_are_moment_then_force() {
        let f = forces_from_rows(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(
            f,
            vec![Force::new(
                DVec3::new(1.0, 2.0, 3.0),
                DVec3::new(4.0, 5.0, 6.0)
            )]
        );
    }

    #[test]
    fn validation_names_arguments() {
        let e = engine();
        let (nq, nv) = (e.model.nq, e.model.nv);
        let q = Arg::vector("q", e.model.neutral());
        let v = Arg::vector("v", vec![0.0; nv]);
        let short = Arg::vector("tau", vec![0.0; nv - 1]);
        assert_eq!(e.aba(&q, &v, &short, None).unwrap_err().arg, "tau");
        let mut bad = e.model.neutral();
        bad[nq - 1] = 2.0; // last ball joint's w
        let err = e.aba(&Arg::vector("q", bad), &v, &v, None).unwrap_err();
        assert_eq!(err.arg, "q");
        assert!(err.message.contains("norm"), "{err}");
        let mut nan = vec![0.0; nv];
        nan[7] = f64::NAN;
        let err = e.rnea(&q, &Arg::vector("v", nan), &v, None).unwrap_err();
        assert!(
            err.to_string().starts_with("argument 'v': entry 7 ("),
            "{err}"
        );
        let fext = Arg {
            name: "fext",
            data: vec![0.0; 6],
            shape: vec![1, 6],
        };
        assert_eq!(e.aba(&q, &v, &v, Some(&fext)).unwrap_err().arg, "fext");
        assert_eq!(
            e.stable_pd(&q, &v, &q, 0.0, None, None).unwrap_err().arg,
            "h"
        );
        assert_eq!(e.mirror(&q, "x").unwrap_err().arg, "kind");
        assert!(e.random_configuration(1, f64::NAN).is_err());
    }

    #[test]
    fn aba_inverts_rnea_and_crba_is_symmetric() {
        let e = engine();
        let nv = e.model.nv;
        let mut rng = SplitMix64::new(7);
        let q = Arg::vector("q", e.random_configuration(3, 0.8).unwrap());
        let v = Arg::vector("v", skeleton::random_vector(&mut rng, nv, 1.0));
        let tau = Arg::vector("tau", skeleton::random_vector(&mut rng, nv, 10.0));
        let fext = Arg {
            name: "fext",
            data: skeleton::random_vector(&mut rng, 6 * e.model.nbodies(), 5.0),
            shape: vec![e.model.nbodies(), 6],
        };
        let a = e.aba(&q, &v, &tau, Some(&fext)).unwrap();
        let back = e.rnea(&q, &v, &Arg::vector("a", a), Some(&fext)).unwrap();
        for (x, y) in back.iter().zip(&tau.data) {
            assert!((x - y).abs() < 1e-8 * (1.0 + y.abs()), "{x} vs {y}");
        }
        let m = e.crba(&q).unwrap();
        for i in 0..nv {
            for j in 0..nv {
                assert!((m[i * nv + j] - m[j * nv + i]).abs() < 1e-12, "M[{i},{j}]");
            }
        }
    }

    #[test]
    fn fk_shapes_and_root_pose() {
        let e = engine();
        let q0 = e.model.neutral();
        let p = e.fk(&Arg::vector("q", q0.clone())).unwrap();
        assert_eq!(p.rotations.len(), 9 * e.model.nbodies());
        assert_eq!(&p.positions[..3], &q0[..3]);
        let vel = e
            .fk_velocity(
                &Arg::vector("q", q0),
                &Arg::vector("v", vec![0.0; e.model.nv]),
            )
            .unwrap();
        assert!(vel.iter().all(|x| *x == 0.0));
    }

    #[test]
    fn step_reports_nan_tau_as_simulation_error() {
        let e = engine();
        let q = Arg::vector("q", e.model.neutral());
        let v = Arg::vector("v", vec![0.0; e.model.nv]);
        let mut t = vec![0.0; e.model.nv];
        t[10] = f64::NAN;
        let cfg = Engine::step_config(1.0 / 480.0, true).unwrap();
        assert!(matches!(
            e.step(&q, &v, &Arg::vector("tau", t), None, &cfg),
            Err(StepError::Sim(_))
        ));
        let (q1, v1) = e
            .step(
                &q,
                &v,
                &Arg::vector("tau", vec![0.0; e.model.nv]),
                None,
                &cfg,
            )
            .unwrap();
        assert_eq!((q1.len(), v1.len()), (e.model.nq, e.model.nv));
        assert!(Engine::step_config(-1.0, true).is_err());
    }

    #[test]
    fn mirror_is_an_involution() {
        let e = engine();
        let q = e.random_configuration(11, 0.5).unwrap();
        let m = e.mirror(&Arg::vector("x", q.clone()), "q").unwrap();
        let mm = e.mirror(&Arg::vector("x", m), "q").unwrap();
        for (a, b) in q.iter().zip(&mm) {
            assert!((a - b).abs() < 1e-15);
        }
    }
}
