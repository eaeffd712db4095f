//! The Python class `gaitnet.Simulator`: a model with its own state (q, v,
//! time) and workspace, stepped in place. Unlike `Model.step`, it keeps the
//! contact friction anchors and the last step's passive and contact forces.

use crate::args::{Arg, positive};
use crate::convert::{arg, array1, array2, opt_arg};
use crate::engine::Engine;
use crate::errors::StepError;
use crate::model::PyModel;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use skeleton::{Data, StepConfig};
use std::sync::Arc;

/// A stateful simulation of one ``Model``: holds ``q`` (nq,), ``v`` (nv,), the
/// time (s) and a workspace, and advances them in place with ``step``.
///
/// ``Simulator(model, q=None, v=None, h=1/480, contact=True)``: ``q``
/// defaults to ``model.neutral()``, ``v`` to zeros; ``h`` is the time step in
/// s; ``contact`` enables penalty ground contact on the plane y = 0.
#[pyclass(module = "gaitnet")]
pub struct Simulator {
    engine: Arc<Engine>,
    data: Data,
    q: Vec<f64>,
    v: Vec<f64>,
    cfg: StepConfig,
    time: f64,
}

impl Simulator {
    fn set_state(&mut self, q: Option<Arg>, v: Option<Arg>) -> PyResult<()> {
        let q = match q {
            Some(a) => self.engine.configuration(&a)?.to_vec(),
            None => self.engine.model.neutral(),
        };
        let v = match v {
            Some(a) => self.engine.tangent(&a)?.to_vec(),
            None => vec![0.0; self.engine.model.nv],
        };
        self.q = q;
        self.v = v;
        self.time = 0.0;
        self.data.contact.reset();
        self.data.tau_passive.iter_mut().for_each(|t| *t = 0.0);
        self.data
            .fext
            .iter_mut()
            .for_each(|f| *f = skeleton::Force::ZERO);
        Ok(())
    }
}

#[pymethods]
impl Simulator {
    #[new]
    #[pyo3(signature = (model, q = None, v = None, h = 1.0 / 480.0, contact = true))]
    fn new(
        model: &Bound<'_, PyModel>,
        q: Option<&Bound<'_, PyAny>>,
        v: Option<&Bound<'_, PyAny>>,
        h: f64,
        contact: bool,
    ) -> PyResult<Simulator> {
        let engine = model.get().engine.clone();
        let cfg = Engine::step_config(h, contact)?;
        let data = Data::new(&engine.model);
        let mut sim = Simulator {
            q: vec![],
            v: vec![],
            data,
            cfg,
            time: 0.0,
            engine,
        };
        sim.set_state(opt_arg(q, "q")?, opt_arg(v, "v")?)?;
        Ok(sim)
    }

    /// The model being simulated.
    #[getter]
    fn model(&self) -> PyModel {
        PyModel {
            engine: self.engine.clone(),
        }
    }

    /// Current configuration, shape (nq,) (a copy). Assigning validates it.
    #[getter]
    fn get_q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.q.clone())
    }

    #[setter]
    fn set_q(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let a = arg(q, "q")?;
        self.q = self.engine.configuration(&a)?.to_vec();
        Ok(())
    }

    /// Current velocity, shape (nv,) (a copy; root part in the root link frame). Assigning validates it.
    #[getter]
    fn get_v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.v.clone())
    }

    #[setter]
    fn set_v(&mut self, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let a = arg(v, "v")?;
        self.v = self.engine.tangent(&a)?.to_vec();
        Ok(())
    }

    /// Simulated time since construction or the last ``reset``, s.
    #[getter]
    fn time(&self) -> f64 {
        self.time
    }

    /// Time step, s.
    #[getter]
    fn get_h(&self) -> f64 {
        self.cfg.h
    }

    #[setter]
    fn set_h(&mut self, h: f64) -> PyResult<()> {
        self.cfg.h = positive("h", h)?;
        Ok(())
    }

    /// Resets the state to ``q`` (default neutral) and ``v`` (default zero),
    /// the time to 0 and forgets contact anchors and last-step forces.
    #[pyo3(signature = (q = None, v = None))]
    fn reset(
        &mut self,
        q: Option<&Bound<'_, PyAny>>,
        v: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        self.set_state(opt_arg(q, "q")?, opt_arg(v, "v")?)
    }

    /// Advances the state by ``n`` steps of ``h`` s under joint forces ``tau``
    /// (nv,; held constant) and optional external forces ``fext``
    /// (nbodies, 6; link frames, rows ``[moment; force]``). Raises
    /// ``SimulationError`` (a ``RuntimeError``) when ``tau`` is non-finite or
    /// the state blows up; the state is then the one before the failed step.
    #[pyo3(signature = (tau, fext = None, n = 1))]
    fn step(
        &mut self,
        py: Python<'_>,
        tau: &Bound<'_, PyAny>,
        fext: Option<&Bound<'_, PyAny>>,
        n: usize,
    ) -> PyResult<()> {
        let (tau, fext) = (arg(tau, "tau")?, opt_arg(fext, "fext")?);
        let Simulator {
            engine,
            data,
            q,
            v,
            cfg,
            time,
        } = self;
        py.detach(|| -> Result<(), StepError> {
            let tau = tau.expect_shape(&[engine.model.nv], "nv")?;
            let fext = engine.external_forces(fext.as_ref())?;
            for _ in 0..n {
                skeleton::step(&engine.model, data, q, v, tau, fext.as_deref(), cfg)?;
                *time += cfg.h;
            }
            Ok(())
        })?;
        Ok(())
    }

    /// Stable-PD torques (nv,) toward ``q_target`` (nq,) from the current
    /// state for the next step, accounting for the last step's passive joint
    /// forces and external (contact and caller) forces, as the GaitNet
    /// controller does. See ``Model.stable_pd``.
    fn stable_pd<'py>(
        &mut self,
        py: Python<'py>,
        q_target: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let qt = arg(q_target, "q_target")?;
        let Simulator {
            engine,
            data,
            q,
            v,
            cfg,
            ..
        } = self;
        let tau = py.detach(|| -> Result<Vec<f64>, StepError> {
            let qt = engine.configuration(&qt)?;
            let (other, fext) = (data.tau_passive.clone(), data.fext.clone());
            Ok(skeleton::stable_pd(
                &engine.model,
                data,
                q,
                v,
                qt,
                cfg.h,
                &other,
                Some(&fext),
            ))
        })?;
        Ok(array1(py, tau))
    }

    /// Ground contact forces of the last step, world frame, N: shape
    /// (nbodies, 3), zero rows for bodies without contact boxes.
    #[getter]
    fn contact_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let nb = self.engine.model.nbodies();
        let mut out = vec![0.0; 3 * nb];
        for c in &self.data.contact.bodies {
            out[3 * c.body..3 * c.body + 3].copy_from_slice(&c.force.to_array());
        }
        array2(py, out, nb, 3)
    }

    /// Passive joint forces (damping, limit penalties) of the last step, shape (nv,).
    #[getter]
    fn tau_passive<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.data.tau_passive.clone())
    }

    fn __repr__(&self) -> String {
        format!(
            "gaitnet.Simulator(model={:?}, h={}, contact={}, time={:.6})",
            self.engine.model.source,
            self.cfg.h,
            self.cfg.ground.is_some(),
            self.time
        )
    }
}
