//! The Python class `gaitnet.VecEnv`: a batch of GaitNet environments
//! ([`crate::batch::EnvBatch`]) stepped in parallel with the GIL released,
//! reading actions from and writing observations into numpy arrays without
//! copies.

use crate::batch::{BatchStepError, EnvBatch, Row, StepInfo};
use crate::batch_config::BatchConfig;
use crate::errors::SimulationError;
use csn_runtime::Termination;
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::sync::Mutex;

/// ``n`` GaitNet environments (paper §4: 480 Hz simulation, 30 Hz control)
/// stepped in parallel on Rust threads with the GIL released.
///
/// ``VecEnv(n, config=None)``: ``config`` is a dict (or its JSON text) with
/// the keys documented in ``trainer_bridge::batch_config`` (``actuation``:
/// ``"muscles"`` or ``"torques"``; ``horizon`` (s); ``domain`` (ranges and
/// muscle names whose conditions are sampled per episode); ``sampling``;
/// ``cascade`` (a CSN manifest of frozen networks the trained one joins);
/// ``threads``; ...). Unknown keys and bad values raise ``ValueError``
/// naming the field and value.
///
/// Arrays: observations ``float32`` (n, obs_dim) in the state layout of
/// ``layout`` (SI units, y up, walking along +z); actions (n, action_dim):
/// ΔM per actuated DoF (× 0.04 rad), Δφ (× 0.01 cycle), and β last in a
/// cascade. ``reset`` and ``step`` return the env's own buffers, overwritten
/// by the next call: copy what you keep.
///
/// Auto-reset (Gymnasium's same-step mode): an environment whose episode
/// ended in a step (``terminated``: fall or instability; ``truncated``: the
/// horizon) is reset at once with new conditions and a random start phase;
/// its ``obs`` row is the new episode's first state and
/// ``info["final_obs"]`` holds the state it ended in (rows marked by
/// ``info["_final_obs"]``).
#[pyclass(module = "gaitnet", name = "VecEnv")]
pub struct PyVecEnv {
    /// The engine; in a `Mutex` only to make the class `Sync` (used through `&mut self`, never locked).
    batch: Mutex<EnvBatch>,
    /// Sizes and names, fixed at construction.
    meta: Meta,
    obs: Py<PyArray2<f32>>,
    final_obs: Py<PyArray2<f32>>,
    reward: Py<PyArray1<f32>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
}

/// One reward term of a step's info.
type Term = fn(&StepInfo) -> f64;
/// One array of a coordination sample.
type SampleField = fn(&crate::batch::RecordedProblem) -> &[f64];

/// What the getters report, fixed at construction.
struct Meta {
    num_envs: usize,
    obs_dim: usize,
    action_dim: usize,
    n_actuated: usize,
    layout: Vec<(String, usize, usize, f64)>,
    muscle_names: Vec<String>,
    domain_muscles: Vec<String>,
    pattern: Vec<(usize, usize)>,
}

impl Meta {
    fn of(b: &EnvBatch) -> Meta {
        Meta {
            num_envs: b.len(),
            obs_dim: b.obs_dim(),
            action_dim: b.action_dim(),
            n_actuated: b.n_actuated(),
            layout: b
                .layout()
                .blocks
                .iter()
                .map(|x| (x.name.to_string(), x.offset, x.len, x.scale))
                .collect(),
            muscle_names: b.unit_names().to_vec(),
            domain_muscles: b
                .domain()
                .muscles
                .iter()
                .map(|&m| b.unit_names()[m].clone())
                .collect(),
            pattern: b.coordination_pattern().to_vec(),
        }
    }
}

impl PyVecEnv {
    fn batch_mut(&mut self) -> &mut EnvBatch {
        // Never locked, so never poisoned; `get_mut` needs no lock.
        self.batch.get_mut().unwrap_or_else(|p| p.into_inner())
    }
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The config as JSON text: a str as is, anything else through `json.dumps`.
fn config_text(py: Python<'_>, config: Option<&Bound<'_, PyAny>>) -> PyResult<String> {
    match config {
        None => Ok("{}".into()),
        Some(c) if c.is_none() => Ok("{}".into()),
        Some(c) => match c.cast::<PyString>() {
            Ok(s) => Ok(s.to_str()?.to_string()),
            Err(_) => py.import("json")?.call_method1("dumps", (c,))?.extract(),
        },
    }
}

fn termination_name(t: &Option<Termination>) -> String {
    t.as_ref().map_or_else(String::new, Termination::to_string)
}

#[pymethods]
impl PyVecEnv {
    #[new]
    #[pyo3(signature = (n, config = None))]
    fn new(py: Python<'_>, n: usize, config: Option<&Bound<'_, PyAny>>) -> PyResult<PyVecEnv> {
        let text = config_text(py, config)?;
        let cfg = BatchConfig::from_json(&text).map_err(value_error)?;
        let batch = py.detach(|| EnvBatch::new(n, &cfg)).map_err(value_error)?;
        let d = batch.obs_dim();
        Ok(PyVecEnv {
            meta: Meta::of(&batch),
            obs: PyArray2::zeros(py, [n, d], false).unbind(),
            final_obs: PyArray2::zeros(py, [n, d], false).unbind(),
            reward: PyArray1::zeros(py, n, false).unbind(),
            terminated: PyArray1::from_vec(py, vec![false; n]).unbind(),
            truncated: PyArray1::from_vec(py, vec![false; n]).unbind(),
            batch: Mutex::new(batch),
        })
    }

    /// Conditions drawn from the environments' domain as training draws
    /// them, seeded by ``seed`` alone: JSON text in the conditions-file
    /// format of ``gaitnet simulate --conditions``.
    fn sample_conditions(&mut self, seed: u64) -> String {
        self.batch_mut().sample_conditions(seed).to_string()
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.meta.num_envs
    }

    fn __len__(&self) -> usize {
        self.meta.num_envs
    }

    /// Observation dimension (the state of Eq. 3 for the domain).
    #[getter]
    fn obs_dim(&self) -> usize {
        self.meta.obs_dim
    }

    /// Action dimension: actuated DoFs + 1 (Δφ) (+ 1 for β in a cascade).
    #[getter]
    fn action_dim(&self) -> usize {
        self.meta.action_dim
    }

    /// Number of actuated DoFs.
    #[getter]
    fn n_actuated(&self) -> usize {
        self.meta.n_actuated
    }

    /// The state layout: a list of ``(name, offset, length, scale)`` blocks.
    #[getter]
    fn layout(&self) -> Vec<(String, usize, usize, f64)> {
        self.meta.layout.clone()
    }

    /// Names of the model's muscle units.
    #[getter]
    fn muscle_names(&self) -> Vec<String> {
        self.meta.muscle_names.clone()
    }

    /// Names of the units whose conditions the domain varies (the state's ``conditions`` block).
    #[getter]
    fn domain_muscles(&self) -> Vec<String> {
        self.meta.domain_muscles.clone()
    }

    /// ``(unit, actuated_dof)`` int64 arrays, one entry per packed J^c entry
    /// (the layout of ``coordination_samples()["jc_packed"]``).
    #[getter]
    fn coordination_pattern<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>) {
        let p = &self.meta.pattern;
        (
            PyArray1::from_iter(py, p.iter().map(|x| x.0 as i64)),
            PyArray1::from_iter(py, p.iter().map(|x| x.1 as i64)),
        )
    }

    /// The left/right reflection the environments mirror states with:
    /// ``(unit_twins, dof_twins, dof_signs)``, the twin of each unit (itself
    /// when unpaired) and of each actuated DoF (int64) and each actuated DoF's
    /// sign (float64): a joint-force vector ``x`` over the actuated DoFs
    /// reflects to ``dof_signs * x[dof_twins]``. ``ValueError`` when the model
    /// is not left/right symmetric.
    #[allow(clippy::type_complexity)]
    fn mirror_maps<'py>(
        &mut self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let m = self.batch_mut().mirror().map_err(value_error)?;
        Ok((
            PyArray1::from_iter(py, m.unit_twin.iter().map(|&u| u as i64)),
            PyArray1::from_iter(py, m.dof_twin().iter().map(|&d| d as i64)),
            PyArray1::from_slice(py, m.dof_sign()),
        ))
    }

    /// Resets every environment (seeded: environment i draws from the i-th
    /// stream of ``seed``) and returns ``(obs, info)``.
    #[pyo3(signature = (seed = 0))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyDict>)> {
        let obs = self.obs.bind(py).clone();
        {
            let mut rw = obs.readwrite();
            let slice = rw.as_slice_mut().map_err(|e| value_error(e.to_string()))?;
            let batch = self.batch_mut();
            py.detach(|| batch.reset(seed, slice))
                .map_err(value_error)?;
        }
        Ok((obs, PyDict::new(py)))
    }

    /// Steps every environment with its row of ``actions`` (n, action_dim)
    /// (float32 is read in place; other dtypes are converted) and returns
    /// ``(obs, reward, terminated, truncated, info)``. ``info`` holds
    /// float64 arrays ``reward_head``, ``reward_stride``, ``reward_velocity``,
    /// ``reward_energy`` (the terms of Eq. 6–9), ``reward_impact`` (1 while
    /// off), ``termination`` (a list of
    /// reasons, ``""`` where none), ``final_obs`` and its mask ``_final_obs``,
    /// ``episode_return`` and ``episode_length`` (NaN and 0 where no episode
    /// ended), ``unconverged_solves`` (exact-QP solves that stopped before
    /// their tolerance) and, in a cascade, ``alpha`` (the trained node's
    /// confidence). A policy or simulation step that fails for a reason other
    /// than instability (which is a termination) raises ``SimulationError``.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyArrayLike2<'py, f32, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (n, a) = (self.meta.num_envs, self.meta.action_dim);
        let shape = actions.as_array().shape().to_vec();
        if shape != [n, a] {
            return Err(value_error(format!(
                "argument 'actions': has shape ({}), expected ({n}, {a}) (num_envs, action_dim)",
                shape
                    .iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let owned;
        let actions: &[f32] = match actions.as_slice() {
            Ok(s) => s,
            Err(_) => {
                owned = actions.as_array().iter().copied().collect::<Vec<f32>>();
                &owned
            }
        };
        let (obs, final_obs, reward, terminated, truncated) = (
            self.obs.bind(py).clone(),
            self.final_obs.bind(py).clone(),
            self.reward.bind(py).clone(),
            self.terminated.bind(py).clone(),
            self.truncated.bind(py).clone(),
        );
        let infos: Vec<StepInfo> = {
            let (mut o, mut f, mut r, mut te, mut tr) = (
                obs.readwrite(),
                final_obs.readwrite(),
                reward.readwrite(),
                terminated.readwrite(),
                truncated.readwrite(),
            );
            let contiguous = |e: numpy::AsSliceError| value_error(e.to_string());
            let d = self.meta.obs_dim;
            let rows: Vec<Row<'_>> = o
                .as_slice_mut()
                .map_err(contiguous)?
                .chunks_mut(d)
                .zip(f.as_slice_mut().map_err(contiguous)?.chunks_mut(d))
                .zip(r.as_slice_mut().map_err(contiguous)?)
                .zip(te.as_slice_mut().map_err(contiguous)?)
                .zip(tr.as_slice_mut().map_err(contiguous)?)
                .map(
                    |((((obs, final_obs), reward), terminated), truncated)| Row {
                        obs,
                        final_obs,
                        reward,
                        terminated,
                        truncated,
                    },
                )
                .collect();
            let batch = self.batch_mut();
            py.detach(|| batch.step(actions, rows))
                .map_err(|e| match e {
                    BatchStepError::Input(m) => value_error(m),
                    BatchStepError::Simulation(m) => SimulationError::new_err(m),
                })?
        };
        let info = PyDict::new(py);
        let terms: [(&str, Term); 5] = [
            ("reward_head", |i| i.reward.head),
            ("reward_stride", |i| i.reward.stride),
            ("reward_velocity", |i| i.reward.velocity),
            ("reward_impact", |i| i.reward.impact),
            ("reward_energy", |i| i.reward.energy),
        ];
        for (name, f) in terms {
            info.set_item(name, PyArray1::from_iter(py, infos.iter().map(f)))?;
        }
        info.set_item(
            "unconverged_solves",
            PyArray1::from_iter(py, infos.iter().map(|i| i.unconverged_solves as i64)),
        )?;
        info.set_item(
            "termination",
            PyList::new(py, infos.iter().map(|i| termination_name(&i.termination)))?,
        )?;
        info.set_item("final_obs", &final_obs)?;
        info.set_item(
            "_final_obs",
            PyArray1::from_iter(py, infos.iter().map(|i| i.episode.is_some())),
        )?;
        info.set_item(
            "episode_return",
            PyArray1::from_iter(
                py,
                infos.iter().map(|i| i.episode.map_or(f64::NAN, |e| e.0)),
            ),
        )?;
        info.set_item(
            "episode_length",
            PyArray1::from_iter(
                py,
                infos.iter().map(|i| i.episode.map_or(0, |e| e.1 as i64)),
            ),
        )?;
        if infos.iter().any(|i| i.alpha.is_some()) {
            info.set_item(
                "alpha",
                PyArray1::from_iter(py, infos.iter().map(|i| i.alpha.unwrap_or(f64::NAN))),
            )?;
        }
        Ok((obs, reward, terminated, truncated, info)
            .into_pyobject(py)?
            .into_any())
    }

    /// Installs the ONNX muscle network at ``path`` as every environment's
    /// network coordinator; episodes go on. The VecEnv must have been made
    /// with one (config ``muscle_network``).
    fn set_muscle_network(&mut self, path: std::path::PathBuf) -> PyResult<()> {
        self.batch_mut()
            .set_muscle_network(&path)
            .map_err(value_error)
    }

    /// The coordination problems recorded since the last call (config
    /// ``record_coordination`` = k keeps every k-th QP of muscle mode), as a
    /// dict of float64 arrays: ``jc_packed`` (N, P) (N·m per unit activation,
    /// layout ``coordination_pattern``), ``passive`` F^p (N, actuated DoFs),
    /// ``tau_des`` (N, actuated DoFs) (N·m) and ``activations`` (N, units),
    /// the exact QP's solution.
    fn coordination_samples<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let recorded = self.batch_mut().take_coordination_samples();
        let (p, k, m) = (
            self.meta.pattern.len(),
            self.meta.n_actuated,
            self.meta.muscle_names.len(),
        );
        let out = PyDict::new(py);
        let fields: [(&str, usize, SampleField); 4] = [
            ("jc_packed", p, |r| &r.sample.jc_packed),
            ("passive", k, |r| &r.sample.passive),
            ("tau_des", k, |r| &r.sample.tau_des),
            ("activations", m, |r| &r.sample.activations),
        ];
        for (name, cols, f) in fields {
            let flat: Vec<f64> = recorded.iter().flat_map(|r| f(r).iter().copied()).collect();
            out.set_item(
                name,
                PyArray1::from_vec(py, flat).reshape([recorded.len(), cols])?,
            )?;
        }
        let alpha: Vec<f64> = recorded.iter().map(|r| r.alpha).collect();
        out.set_item(
            "alpha",
            PyArray1::from_vec(py, alpha).reshape([recorded.len(), 1])?,
        )?;
        if !recorded.is_empty() && recorded.iter().all(|r| !r.frozen_logits.is_empty()) {
            let flat: Vec<f64> = recorded
                .iter()
                .flat_map(|r| r.frozen_logits.iter().copied())
                .collect();
            out.set_item(
                "frozen_logits",
                PyArray1::from_vec(py, flat).reshape([recorded.len(), m])?,
            )?;
        }
        Ok(out)
    }
}
