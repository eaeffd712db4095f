//! `Model.description()`: one plain dict per body with everything needed to
//! rebuild the model in another library (e.g. Pinocchio), in SI units.

use crate::convert::{array1, array2};
use crate::engine::mat3_row_major;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use skeleton::{JointKind, Model};

/// The dict describing body `i` of `model` (keys documented on `Model.description`).
pub fn body_dict<'py>(py: Python<'py>, model: &Model, i: usize) -> PyResult<Bound<'py, PyDict>> {
    let b = &model.bodies[i];
    let d = PyDict::new(py);
    d.set_item("name", &b.name)?;
    d.set_item("parent", b.parent.map_or(-1, |p| p as i64))?;
    d.set_item("joint", b.joint.name())?;
    match b.joint {
        JointKind::Revolute { axis } => d.set_item("axis", array1(py, axis.to_array().to_vec()))?,
        _ => d.set_item("axis", py.None())?,
    }
    d.set_item(
        "placement_rotation",
        array2(py, mat3_row_major(&b.placement.rot).to_vec(), 3, 3)?,
    )?;
    d.set_item(
        "placement_translation",
        array1(py, b.placement.pos.to_array().to_vec()),
    )?;
    d.set_item("mass", b.inertia.mass)?;
    d.set_item("com", array1(py, b.inertia.com.to_array().to_vec()))?;
    d.set_item(
        "inertia",
        array2(py, mat3_row_major(&b.inertia.inertia_com).to_vec(), 3, 3)?,
    )?;
    d.set_item("idx_q", b.idx_q)?;
    d.set_item("idx_v", b.idx_v)?;
    d.set_item("nq", b.joint.nq())?;
    d.set_item("nv", b.joint.nv())?;
    let r = b.idx_v..b.idx_v + b.joint.nv();
    let dofs = &model.dofs;
    d.set_item("lower", array1(py, dofs.lower[r.clone()].to_vec()))?;
    d.set_item("upper", array1(py, dofs.upper[r.clone()].to_vec()))?;
    d.set_item("kp", array1(py, dofs.kp[r.clone()].to_vec()))?;
    d.set_item("kv", array1(py, dofs.kv[r.clone()].to_vec()))?;
    d.set_item("damping", array1(py, dofs.damping[r].to_vec()))?;
    let boxes = PyList::empty(py);
    for bx in &b.contact_boxes {
        let e = PyDict::new(py);
        e.set_item(
            "rotation",
            array2(py, mat3_row_major(&bx.pose.rot).to_vec(), 3, 3)?,
        )?;
        e.set_item("translation", array1(py, bx.pose.pos.to_array().to_vec()))?;
        e.set_item("size", array1(py, bx.size.to_array().to_vec()))?;
        boxes.append(e)?;
    }
    d.set_item("contact_boxes", boxes)?;
    Ok(d)
}

/// The list of body dicts, in body order (parents first).
pub fn description<'py>(py: Python<'py>, model: &Model) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for i in 0..model.nbodies() {
        list.append(body_dict(py, model, i)?)?;
    }
    Ok(list)
}
