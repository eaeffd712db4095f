//! The Python class `gaitnet.Model`: an immutable articulated body and its
//! stateless dynamics functions.

use crate::convert::{arg, array1, array2, array3, opt_arg};
use crate::description::description;
use crate::engine::Engine;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::path::PathBuf;
use std::sync::Arc;

/// An articulated rigid-body model (immutable) with its dynamics functions.
///
/// Conventions (SI units: m, kg, s, rad, N, N·m):
///
/// - World frame: right-handed, y up, walking along +z, x to the subject's
///   left. Gravity is ``Model.gravity`` (default (0, -9.81, 0) m/s²).
/// - Each body has a *link frame*: its joint frame moved by the joint. Mass
///   properties and external forces of a body are in its link frame.
/// - ``q`` (length ``nq``): free root = world position (3) + unit quaternion
///   (x, y, z, w) (4); ball = unit quaternion (x, y, z, w) of the child in its
///   joint frame (4); revolute = angle (1).
/// - ``v`` (length ``nv``), and accelerations and joint forces in the same
///   layout: free root = linear velocity of the root origin in the root link
///   frame (3), then the angular velocity in the same frame (3) (for ``tau``:
///   body-frame force then moment); ball = angular velocity of the child
///   relative to the parent, in the child frame (3); revolute = rate (1).
/// - Spatial vectors are ``[angular; linear]``: motions (ω, v of the point at
///   the frame origin), forces (moment about the frame origin, force).
///
/// These match Pinocchio's free-flyer / spherical / revolute conventions,
/// except that Pinocchio orders spatial vectors ``[linear; angular]``.
///
/// All methods validate their arguments and raise ``ValueError`` naming the
/// bad one (shape, non-finite entry, non-unit quaternion); they release the
/// GIL while computing and are safe to call from several threads.
#[pyclass(frozen, module = "gaitnet", name = "Model")]
pub struct PyModel {
    pub(crate) engine: Arc<Engine>,
}

impl PyModel {
    fn model(&self) -> &skeleton::Model {
        &self.engine.model
    }
}

#[pymethods]
impl PyModel {
    /// Loads a model file: a MASS/GaitNet skeleton ``.xml`` or the project's
    /// JSON model format (any other extension). Raises ``FileNotFoundError``
    /// when the file does not exist and ``ValueError`` (naming the file, body
    /// and field) when it is invalid.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyModel> {
        if !path.exists() {
            return Err(PyFileNotFoundError::new_err(format!(
                "model file not found: {}",
                path.display()
            )));
        }
        let model =
            skeleton::load_model(&path).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyModel {
            engine: Arc::new(Engine::new(model)),
        })
    }

    /// The built-in 23-body humanoid (168.7 cm, 72.9 kg; nq = 71, nv = 56).
    #[staticmethod]
    fn builtin() -> PyModel {
        PyModel {
            engine: Arc::new(Engine::new(skeleton::builtin::humanoid())),
        }
    }

    /// Number of configuration coordinates (length of ``q``).
    #[getter]
    fn nq(&self) -> usize {
        self.model().nq
    }

    /// Number of velocity coordinates / degrees of freedom (length of ``v``, ``a``, ``tau``).
    #[getter]
    fn nv(&self) -> usize {
        self.model().nv
    }

    /// Number of bodies (rows of ``fext`` and of the ``fk`` outputs).
    #[getter]
    fn nbodies(&self) -> usize {
        self.model().nbodies()
    }

    /// Number of actuated DoFs (``nv`` minus the root's).
    #[getter]
    fn n_actuated(&self) -> usize {
        self.model().n_actuated()
    }

    /// Body names, in body order (parents before children; body 0 is the root).
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.model().bodies.iter().map(|b| b.name.clone()).collect()
    }

    /// DoF names in ``v`` order, e.g. ``"FemurR[1]"`` for a ball joint's second DoF.
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        (0..self.model().nv)
            .map(|i| self.model().dof_name(i))
            .collect()
    }

    /// Total mass, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model().total_mass()
    }

    /// Gravity acceleration in world coordinates, m/s², shape (3,).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.model().gravity.to_array().to_vec())
    }

    /// Where the model came from (file name or ``<built-in humanoid>``).
    #[getter]
    fn source(&self) -> String {
        self.model().source.clone()
    }

    /// The neutral configuration, shape (nq,): every joint at its zero pose
    /// (identity quaternions, zero angles), the root at its placement.
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.model().neutral())
    }

    /// A reproducible random configuration, shape (nq,): every joint rotated
    /// by up to ``max_angle`` rad about a random axis (revolute: uniform in
    /// ±max_angle), the root displaced by up to 0.5 m per axis from its
    /// neutral position and rotated like a ball joint. ``seed`` (non-negative
    /// integer) seeds a SplitMix64 generator, so a seed gives the same ``q``
    /// on every platform.
    #[pyo3(signature = (seed, max_angle = 0.5))]
    fn random_configuration<'py>(
        &self,
        py: Python<'py>,
        seed: u64,
        max_angle: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array1(
            py,
            self.engine.random_configuration(seed, max_angle)?,
        ))
    }

    /// Everything needed to rebuild the model elsewhere: a list with one dict
    /// per body, in body order (parents first). Keys:
    ///
    /// - ``name`` (str); ``parent`` (int, index into this list, -1 for the root);
    /// - ``joint``: ``"free"``, ``"ball"``, ``"revolute"`` or ``"fixed"``;
    /// - ``axis``: unit rotation axis in the joint frame, shape (3,), for
    ///   revolute joints, else None;
    /// - ``placement_rotation`` (3, 3) and ``placement_translation`` (3,) m:
    ///   the joint frame in the parent's link frame (a point p in the joint
    ///   frame is ``R @ p + t`` in the parent link frame). For the free root
    ///   this is only its neutral world pose: ``q`` holds the root's world pose
    ///   directly, so rebuild the root joint with an identity placement;
    /// - ``mass`` kg; ``com`` (3,) m, in the link frame; ``inertia`` (3, 3)
    ///   kg·m², about the centre of mass, in link-frame axes;
    /// - ``idx_q``, ``idx_v``: first index of the joint in ``q`` and ``v``;
    ///   ``nq``, ``nv``: its number of coordinates;
    /// - per-DoF arrays of length ``nv``: ``lower``, ``upper`` (rad, or m for
    ///   translations; ball joints bound the rotation-vector components; ±inf
    ///   when unlimited), ``kp`` (N·m/rad), ``kv`` (N·m·s/rad), ``damping``
    ///   (N·m·s/rad);
    /// - ``contact_boxes``: list of dicts with ``rotation`` (3, 3),
    ///   ``translation`` (3,) of the box centre in the link frame and ``size``
    ///   (3,) full extents, m.
    fn description<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        description(py, self.model())
    }

    /// Forward kinematics: world poses of the link frames for ``q`` (nq,).
    ///
    /// Returns ``(rotations, positions)`` with ``rotations`` of shape
    /// (nbodies, 3, 3) (columns are the link axes in world coordinates, so a
    /// link-frame point p is at ``rotations[i] @ p + positions[i]``) and
    /// ``positions`` (nbodies, 3) the link origins in m.
    #[allow(clippy::type_complexity)]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray3<f64>>, Bound<'py, PyArray2<f64>>)> {
        let q = arg(q, "q")?;
        let p = py.detach(|| self.engine.fk(&q))?;
        let nb = self.model().nbodies();
        Ok((
            array3(py, p.rotations, nb, 3, 3)?,
            array2(py, p.positions, nb, 3)?,
        ))
    }

    /// Body velocities: the spatial velocity of each body in its own link
    /// frame, shape (nbodies, 6), rows ``[ω (rad/s); v (m/s)]`` with ``v`` the
    /// velocity of the link origin (Pinocchio's ``data.v[i]`` with the halves swapped).
    fn fk_velocity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (q, v) = (arg(q, "q")?, arg(v, "v")?);
        let out = py.detach(|| self.engine.fk_velocity(&q, &v))?;
        array2(py, out, self.model().nbodies(), 6)
    }

    /// Forward dynamics (articulated-body algorithm): the joint accelerations
    /// ``a`` (nv,) for configuration ``q`` (nq,), velocity ``v`` (nv,), joint
    /// forces ``tau`` (nv,; N·m, the root's entries a body-frame force then
    /// moment) under gravity, and optional external forces ``fext`` of shape
    /// (nbodies, 6): per body a spatial force ``[moment (N·m) about the link
    /// origin; force (N)]`` in its link frame.
    #[pyo3(signature = (q, v, tau, fext = None))]
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        fext: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, tau, fext) = (
            arg(q, "q")?,
            arg(v, "v")?,
            arg(tau, "tau")?,
            opt_arg(fext, "fext")?,
        );
        Ok(array1(
            py,
            py.detach(|| self.engine.aba(&q, &v, &tau, fext.as_ref()))?,
        ))
    }

    /// Inverse dynamics (recursive Newton–Euler): the joint forces ``tau``
    /// (nv,) that produce accelerations ``a`` (nv,) at (``q``, ``v``) under
    /// gravity and the optional external forces ``fext`` (nbodies, 6; rows
    /// ``[moment; force]`` in link frames). ``rnea(q, v, 0)`` is the bias
    /// vector (Coriolis, centrifugal and gravity forces).
    #[pyo3(signature = (q, v, a, fext = None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        fext: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, a, fext) = (
            arg(q, "q")?,
            arg(v, "v")?,
            arg(a, "a")?,
            opt_arg(fext, "fext")?,
        );
        Ok(array1(
            py,
            py.detach(|| self.engine.rnea(&q, &v, &a, fext.as_ref()))?,
        ))
    }

    /// The joint-space mass matrix M(q) (composite-rigid-body algorithm),
    /// shape (nv, nv), both triangles filled (symmetric up to rounding; kg,
    /// kg·m, kg·m² by block).
    fn crba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = arg(q, "q")?;
        let nv = self.model().nv;
        array2(py, py.detach(|| self.engine.crba(&q))?, nv, nv)
    }

    /// Stable-PD joint torques (Tan, Liu & Turk 2011), shape (nv,), toward the
    /// target configuration ``q_target`` (nq,) for a step of ``h`` s, with the
    /// model's gains (``kp``, ``kv``) and a zero target velocity:
    /// ``tau = -kp (q ⊕ h v ⊖ q_target) - kv v - h kv a`` with ``a`` the
    /// acceleration the step will produce. ``tau_other`` (nv,) are the other
    /// joint forces acting during the step and ``fext`` (nbodies, 6) the
    /// external forces (both optional, default zero). The root's six entries are zero.
    #[pyo3(signature = (q, v, q_target, h = 1.0 / 480.0, tau_other = None, fext = None))]
    #[allow(clippy::too_many_arguments)]
    fn stable_pd<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        q_target: &Bound<'py, PyAny>,
        h: f64,
        tau_other: Option<&Bound<'py, PyAny>>,
        fext: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, v, qt) = (arg(q, "q")?, arg(v, "v")?, arg(q_target, "q_target")?);
        let (other, fext) = (opt_arg(tau_other, "tau_other")?, opt_arg(fext, "fext")?);
        Ok(array1(
            py,
            py.detach(|| {
                self.engine
                    .stable_pd(&q, &v, &qt, h, other.as_ref(), fext.as_ref())
            })?,
        ))
    }

    /// Centre of mass of the whole model in world coordinates, m, shape (3,).
    fn center_of_mass<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = arg(q, "q")?;
        Ok(array1(
            py,
            py.detach(|| self.engine.center_of_mass(&q))?.to_vec(),
        ))
    }

    /// One semi-implicit Euler step of ``h`` s (default 1/480) from (``q``,
    /// ``v``) under joint forces ``tau`` (nv,) and optional external forces
    /// ``fext`` (nbodies, 6; link frames, ``[moment; force]``), with joint
    /// damping, joint-limit penalties and, when ``contact`` is true, penalty
    /// ground contact on the plane y = 0. Returns the new ``(q, v)`` as new
    /// arrays; the inputs are not modified.
    ///
    /// Stateless: friction stick anchors start fresh at every call; use
    /// ``Simulator`` to keep them across steps. Raises ``ValueError`` for
    /// malformed arguments and ``SimulationError`` (a ``RuntimeError``) with
    /// the simulator's message when ``tau`` has a non-finite entry or the new
    /// state is non-finite or exploded (a speed above 500).
    #[pyo3(signature = (q, v, tau, h = 1.0 / 480.0, contact = true, fext = None))]
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        h: f64,
        contact: bool,
        fext: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        let (q, v, tau, fext) = (
            arg(q, "q")?,
            arg(v, "v")?,
            arg(tau, "tau")?,
            opt_arg(fext, "fext")?,
        );
        let cfg = Engine::step_config(h, contact)?;
        let (q1, v1) = py.detach(|| self.engine.step(&q, &v, &tau, fext.as_ref(), &cfg))?;
        Ok((array1(py, q1), array1(py, v1)))
    }

    /// Mirrors ``x`` about the sagittal plane x = 0 (left ↔ right): ``kind="q"``
    /// for a configuration (nq,), ``kind="v"`` for a velocity, acceleration or
    /// joint-force vector (nv,). Raises ``ValueError`` when the model is not
    /// left/right symmetric.
    #[pyo3(signature = (x, kind = "q"))]
    fn mirror<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        kind: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = arg(x, "x")?;
        let kind = kind.to_string();
        Ok(array1(py, py.detach(|| self.engine.mirror(&x, &kind))?))
    }

    fn __repr__(&self) -> String {
        let m = self.model();
        format!(
            "gaitnet.Model(source={:?}, nbodies={}, nq={}, nv={}, total_mass={:.3} kg)",
            m.source,
            m.nbodies(),
            m.nq,
            m.nv,
            m.total_mass()
        )
    }
}
