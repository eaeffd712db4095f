//! The Python class `gaitnet.Muscles`: the musculotendon units of a
//! `gaitnet.Model` (crate `muscle_sim`), their forces, coordination data, the
//! coordination QP and energy measures.

use crate::convert::{arg, array1, array2, opt_arg};
use crate::model::PyModel;
use crate::muscle_engine::{MuscleEngine, muscle_options, solver_options};
use numpy::PyArray1;
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// The musculotendon units (MTUs) of a ``Model``: Hill-type muscles routed
/// through waypoints fixed on the bodies, with their deficits (weakness,
/// contracture), the forces they apply to the skeleton, the coordination
/// data of Generative GaitNet (Park et al. 2022, Eq. 4:
/// ``tau = Jc a + Fp``), the exact muscle-coordination QP (Eq. 10) and
/// energy measures.
///
/// Create with ``Muscles.load(path, model)``. Conventions are the
/// ``Model``'s (SI units, y up, spatial forces ``[moment; force]`` in link
/// frames about the link origin). With ``M = n`` units and ``n_actuated`` the
/// non-root DoFs: per-unit arrays have shape (M,); activations ``a`` are in
/// [0, 1]; "actuated DoF k" is entry ``root_dofs + k`` of ``v``.
///
/// Every method takes the state explicitly (``q`` (nq,), ``v`` (nv,)),
/// validates its arguments (``ValueError`` naming the argument, and the
/// muscle for per-unit values), runs the kinematics and muscle update at that
/// state and returns new arrays. The only state kept between calls is the
/// QP solver's warm start (see ``solve``) and the conditions. A numerical
/// failure (a non-finite tendon force of a path stretched far beyond its rest
/// length) raises ``SimulationError``. The GIL is released while computing;
/// one ``Muscles`` object serves one thread at a time (create one per thread).
#[pyclass(module = "gaitnet", name = "Muscles")]
pub struct PyMuscles {
    engine: MuscleEngine,
}

impl PyMuscles {
    /// Wraps an engine (for loaders outside this module).
    pub(crate) fn from_engine(engine: MuscleEngine) -> PyMuscles {
        PyMuscles { engine }
    }
}

/// A dict of named float64 arrays and scalars.
fn dict<'py>(py: Python<'py>) -> Bound<'py, PyDict> {
    PyDict::new(py)
}

#[pymethods]
impl PyMuscles {
    /// Loads a MASS / Generative GaitNet muscle file (``<Muscle><Unit
    /// name f0 lm lt [pen_angle] [type1_fraction] [lmax]><Waypoint body
    /// p="x y z"/>...``; waypoints in world coordinates at the model's zero
    /// pose) for ``model``.
    ///
    /// Options: ``law`` = ``"gaitnet"`` (the GaitNet law: Gaussian active and
    /// exponential passive force–length curves, no force–velocity, no
    /// pennation; default) or ``"physiological"`` (De Groote et al. 2016
    /// curves, force–velocity, pennation); ``via_point_forces`` =
    /// ``"blended"`` (a via point blended between two bodies near a joint
    /// splits its force between them by the blend weights, so the
    /// generalised force is exactly ``-dL/dq * F``; default) or ``"primary"``
    /// (the whole force on the primary body, as the original code);
    /// ``blend_radius`` in m (default 0.08; 0 disables blending).
    ///
    /// Raises ``FileNotFoundError`` when the file does not exist and
    /// ``ValueError`` naming the file, line, element and attribute when it is
    /// invalid (e.g. an unknown body or a non-positive ``f0``).
    #[staticmethod]
    #[pyo3(signature = (path, model, law = "gaitnet", via_point_forces = "blended", blend_radius = 0.08))]
    fn load(
        py: Python<'_>,
        path: PathBuf,
        model: &Bound<'_, PyModel>,
        law: &str,
        via_point_forces: &str,
        blend_radius: f64,
    ) -> PyResult<PyMuscles> {
        if !path.exists() {
            return Err(PyFileNotFoundError::new_err(format!(
                "muscle file not found: {}",
                path.display()
            )));
        }
        let options = muscle_options(law, via_point_forces, blend_radius)?;
        let skeleton = model.get().engine.clone();
        let engine = py
            .detach(|| MuscleEngine::load(&path, skeleton, options))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyMuscles { engine })
    }

    /// The skeleton ``Model`` the muscles were loaded for.
    #[getter]
    fn model(&self) -> PyModel {
        PyModel {
            engine: self.engine.skeleton.clone(),
        }
    }

    /// Where the muscles came from (the file name).
    #[getter]
    fn source(&self) -> String {
        self.engine.muscles.source().to_string()
    }

    /// Number of units M.
    #[getter]
    fn n(&self) -> usize {
        self.engine.len()
    }

    fn __len__(&self) -> usize {
        self.engine.len()
    }

    /// Unit names, in file order (unique).
    #[getter]
    fn names(&self) -> Vec<String> {
        self.engine.muscles.unit_names()
    }

    /// Index of each unit's left/right mirror twin (by name: ``L_``/``R_``
    /// prefixes), or -1 when it has none, shape (M,), int64.
    #[getter]
    fn twins<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(
            py,
            self.engine
                .muscles
                .units()
                .iter()
                .map(|u| u.twin.map_or(-1, |t| t as i64))
                .collect(),
        )
    }

    /// Reference maximal isometric forces f_max, N, shape (M,) (before weakness).
    #[getter]
    fn f_max<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(
            py,
            self.engine
                .muscles
                .units()
                .iter()
                .map(|u| u.f_max)
                .collect(),
        )
    }

    /// Zero-pose path lengths L0, m, shape (M,): the path length at
    /// ``model.neutral()``, to which ``lm`` and ``lt`` are relative.
    #[getter]
    fn rest_lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(
            py,
            self.engine
                .muscles
                .units()
                .iter()
                .map(|u| u.rest_length)
                .collect(),
        )
    }

    /// Reference optimal fibre lengths ``lm * L0``, m, shape (M,) (before contracture).
    #[getter]
    fn optimal_fiber_lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(
            py,
            self.engine
                .muscles
                .units()
                .iter()
                .map(|u| u.l_opt)
                .collect(),
        )
    }

    /// Reference tendon slack lengths ``lt * L0``, m, shape (M,) (before contracture).
    #[getter]
    fn tendon_slack_lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(
            py,
            self.engine
                .muscles
                .units()
                .iter()
                .map(|u| u.l_slack)
                .collect(),
        )
    }

    /// The DoFs each unit spans: a list of M int64 arrays of indices into
    /// ``v`` (ascending), the DoFs of every joint between the unit's
    /// force-bearing bodies. Unit m's values in ``Jc_packed`` are its J^c
    /// entries on these DoFs.
    #[getter]
    fn related_dofs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let m = &self.engine.muscles;
        PyList::new(
            py,
            (0..m.len()).map(|i| {
                PyArray1::from_vec(py, m.related_dofs(i).iter().map(|&d| d as i64).collect())
            }),
        )
    }

    /// Total number of related DoFs over all units (length of ``Jc_packed``).
    #[getter]
    fn total_related_dofs(&self) -> usize {
        self.engine.muscles.total_related_dofs()
    }

    /// Number of actuated DoFs (``nv - root_dofs``): rows of ``Jc``.
    #[getter]
    fn n_actuated(&self) -> usize {
        self.engine.muscles.n_actuated()
    }

    /// Number of root DoFs (6 for a free root), never actuated by muscles.
    #[getter]
    fn root_dofs(&self) -> usize {
        self.engine.muscles.root_dofs()
    }

    /// Weakness c_w of each unit, shape (M,): f_max is scaled by c_w ∈ (0, 1] (1 = healthy).
    #[getter]
    fn weakness<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.engine.conditions().0)
    }

    /// Contracture c_c of each unit, shape (M,): the optimal fibre and tendon
    /// slack lengths are scaled by c_c ∈ [0.5, 1] (1 = healthy), so passive
    /// force starts at a shorter path.
    #[getter]
    fn contracture<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.engine.conditions().1)
    }

    /// Sets the conditions: ``weakness`` (M,) in (0, 1] and ``contracture``
    /// (M,) in [0.5, 1]; ``None`` keeps the current values. Nothing changes
    /// unless every value is valid; an out-of-range or non-finite value
    /// raises ``ValueError`` naming the argument, the muscle and the value.
    #[pyo3(signature = (weakness = None, contracture = None))]
    fn set_conditions(
        &mut self,
        weakness: Option<&Bound<'_, PyAny>>,
        contracture: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let (w, c) = (
            opt_arg(weakness, "weakness")?,
            opt_arg(contracture, "contracture")?,
        );
        Ok(self.engine.set_conditions(w.as_ref(), c.as_ref())?)
    }

    /// The muscle state at (``q`` (nq,), ``v`` (nv,)) with activations ``a``
    /// (M,) in [0, 1]. Returns a dict:
    ///
    /// - ``lengths`` (M,): path lengths L, m;
    /// - ``velocities`` (M,): lengthening velocities dL/dt, m/s;
    /// - ``forces`` (M,): tendon forces ``a * f_active + f_passive``, N (tension > 0);
    /// - ``norm_fiber_lengths`` (M,): normalised fibre lengths l_M / l_opt at the activations (elastic tendons: `muscle_sim::FiberState::norm_length_at`);
    /// - ``fext`` (nbodies, 6): the muscle forces on each body as a spatial
    ///   force ``[moment (N·m) about the link origin; force (N)]`` in its link
    ///   frame, the ``fext`` argument of ``Model.aba``/``step``/``rnea``. Its
    ///   generalised force is ``rnea(q, v, 0) - rnea(q, v, 0, fext) = Jc a +
    ///   Fp`` (zero on the root DoFs: muscle forces are internal).
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (q, v, a) = (arg(q, "q")?, arg(v, "v")?, arg(a, "a")?);
        let engine = &mut self.engine;
        let out = py.detach(|| engine.update(&q, &v, &a))?;
        let nb = self.engine.skeleton.model.nbodies();
        let d = dict(py);
        d.set_item("lengths", array1(py, out.lengths))?;
        d.set_item("velocities", array1(py, out.velocities))?;
        d.set_item("forces", array1(py, out.forces))?;
        d.set_item("norm_fiber_lengths", array1(py, out.norm_fiber_lengths))?;
        d.set_item("fext", array2(py, out.fext, nb, 6)?)?;
        Ok(d)
    }

    /// The coordination data at (``q`` (nq,), ``v`` (nv,)), Eq. 4 of the
    /// paper: ``tau = Jc a + Fp`` on the actuated DoFs. Returns a dict:
    ///
    /// - ``Jc`` (n_actuated, M): column m is unit m's generalised force per
    ///   unit activation, ``-dL_m/dq * f_active_m``, N·m (N for translational
    ///   DoFs); row k is actuated DoF k (v-index ``root_dofs + k``); zero
    ///   outside the unit's ``related_dofs``;
    /// - ``Jc_packed`` (total_related_dofs,): the same values, unit by unit on
    ///   its ``related_dofs`` (the regression input of the paper's §4.3);
    /// - ``moment_arms_packed`` (total_related_dofs,): ``-dL/dq``, m (m/rad),
    ///   in the same layout;
    /// - ``Fp`` (n_actuated,): the passive generalised force ``sum_m -dL_m/dq
    ///   * f_passive_m``, N·m;
    /// - ``s_joint`` (3, n_actuated): rows ``F^c_min`` (sum of the negative
    ///   entries of each row of Jc, ≤ 0), ``F^c_max`` (sum of the positive
    ///   entries, ≥ 0) and ``F^p`` (= ``Fp``): the least and most torque the
    ///   muscles around a DoF produce when each is off or fully on, minus the
    ///   passive part.
    fn coordination<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (q, v) = (arg(q, "q")?, arg(v, "v")?);
        let engine = &mut self.engine;
        let out = py.detach(|| engine.coordination(&q, &v))?;
        let (n, m) = (self.engine.muscles.n_actuated(), self.engine.len());
        let d = dict(py);
        d.set_item("Jc", array2(py, out.jc, n, m)?)?;
        d.set_item("Jc_packed", array1(py, out.jc_packed))?;
        d.set_item("moment_arms_packed", array1(py, out.moment_arms_packed))?;
        d.set_item("Fp", array1(py, out.passive))?;
        d.set_item("s_joint", array2(py, out.s_joint, 3, n)?)?;
        Ok(d)
    }

    /// The generalised muscle force ``Jc a + Fp`` at (``q``, ``v``) for
    /// activations ``a`` (M,), shape (nv,), N·m; the root entries are zero.
    fn torque<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, a) = (arg(q, "q")?, arg(v, "v")?, arg(a, "a")?);
        let engine = &mut self.engine;
        Ok(array1(py, py.detach(|| engine.torque(&q, &v, &a))?))
    }

    /// Muscle coordination (Eq. 10 of the paper) at (``q``, ``v``): the
    /// activations ``a`` in [0, 1]^M minimising
    /// ``||tau_des - (Jc a + Fp)||² + w ||a||²`` over the actuated DoFs, solved
    /// exactly (active-set method, KKT tolerance ``tolerance`` in activation
    /// units). ``tau_des`` has length **nv** (e.g. a ``stable_pd`` or
    /// ``rnea`` result); its root entries are ignored. The regularisation
    /// weight is ``w = regularization * ||Jc||_F² / M`` (N·m)².
    ///
    /// The solve starts from the previous solution when ``warm_start`` is
    /// true and there is one (call ``reset_warm_start`` to forget it).
    ///
    /// Returns ``(a, report)``: ``a`` (M,) and a dict with ``iterations``
    /// (face solves), ``pivoting_iterations`` (those of the block-pivoting
    /// phase), ``kkt_residual`` (scaled KKT residual, activation
    /// units), ``residual_torque`` (``||tau_des - (Jc a + Fp)||`` over the
    /// actuated DoFs, N·m), ``w_reg`` (the weight w used), ``converged``,
    /// ``warm_started``, ``at_lower`` and ``at_upper`` (units at 0 and at 1).
    #[pyo3(signature = (q, v, tau_des, regularization = 1e-4, tolerance = 1e-9, max_iterations = 1000, warm_start = true))]
    #[allow(clippy::too_many_arguments)]
    fn solve<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau_des: &Bound<'py, PyAny>,
        regularization: f64,
        tolerance: f64,
        max_iterations: usize,
        warm_start: bool,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
        let (q, v, tau) = (arg(q, "q")?, arg(v, "v")?, arg(tau_des, "tau_des")?);
        let opts = solver_options(regularization, tolerance, max_iterations, warm_start)?;
        let engine = &mut self.engine;
        let (a, r) = py.detach(|| engine.solve(&q, &v, &tau, &opts))?;
        let d = dict(py);
        d.set_item("iterations", r.iterations)?;
        d.set_item("pivoting_iterations", r.pivoting_iterations)?;
        d.set_item("kkt_residual", r.kkt_residual)?;
        d.set_item("residual_torque", r.residual_torque)?;
        d.set_item("w_reg", r.regularization)?;
        d.set_item("converged", r.converged)?;
        d.set_item("warm_started", r.warm_started)?;
        d.set_item("at_lower", r.at_lower)?;
        d.set_item("at_upper", r.at_upper)?;
        Ok((array1(py, a), d))
    }

    /// Forgets the solver's warm start: the next ``solve`` starts cold (from
    /// the unconstrained minimiser clipped to [0, 1]).
    fn reset_warm_start(&mut self) {
        self.engine.reset_warm_start();
    }

    /// Energy measures at (``q``, ``v``) with activations ``a`` (M,);
    /// ``excitation`` (M,, in [0, 1]; default the activations) drives the heat
    /// terms. Returns a dict: ``effort`` = sum a² (the paper's energy reward
    /// term); ``metabolic_rate``, W: the total Bhargava, Pandy & Anderson
    /// (2004) rate (activation + maintenance + shortening heat + mechanical
    /// work of the contractile elements, no basal rate); per-unit arrays (M,)
    /// ``activation_heat``, ``maintenance_heat``, ``shortening_heat``,
    /// ``work_rate`` and ``rate`` (their sum), W, and ``mass`` (the muscle
    /// mass ``density * f_max * l_opt / specific_tension`` with 1059.7 kg/m³
    /// and 25 N/cm², conditions applied), kg.
    #[pyo3(signature = (q, v, a, excitation = None))]
    fn energy<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        excitation: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (q, v, a, u) = (
            arg(q, "q")?,
            arg(v, "v")?,
            arg(a, "a")?,
            opt_arg(excitation, "excitation")?,
        );
        let engine = &mut self.engine;
        let out = py.detach(|| engine.energy(&q, &v, &a, u.as_ref()))?;
        let d = dict(py);
        d.set_item("effort", out.effort)?;
        d.set_item("metabolic_rate", out.metabolic_rate)?;
        d.set_item(
            "activation_heat",
            array1(py, out.rates.iter().map(|r| r.activation).collect()),
        )?;
        d.set_item(
            "maintenance_heat",
            array1(py, out.rates.iter().map(|r| r.maintenance).collect()),
        )?;
        d.set_item(
            "shortening_heat",
            array1(py, out.rates.iter().map(|r| r.shortening).collect()),
        )?;
        d.set_item(
            "work_rate",
            array1(py, out.rates.iter().map(|r| r.work).collect()),
        )?;
        d.set_item(
            "rate",
            array1(py, out.rates.iter().map(|r| r.total()).collect()),
        )?;
        d.set_item("mass", array1(py, out.mass))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let m = &self.engine.muscles;
        format!(
            "gaitnet.Muscles(source={:?}, n={}, n_actuated={}, total_related_dofs={})",
            m.source(),
            m.len(),
            m.n_actuated(),
            m.total_related_dofs()
        )
    }
}
