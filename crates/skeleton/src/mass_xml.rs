//! Importer for skeletons in the MASS / Generative GaitNet XML format.
//!
//! The format lists `Node` elements (name, parent) in creation order, each with
//! a `Body` (type, mass, size, contact, obj, and a `Transformation` giving the
//! body frame in world coordinates at the zero pose) and a `Joint` (type,
//! axis, lower, upper, kp, kv, damping, and a `Transformation` giving the
//! joint frame in world coordinates at the zero pose).
//!
//! Conversion: each body's link frame is its joint frame at the zero pose, so
//! the neutral configuration reproduces the file's pose. Inertias are those of
//! uniform boxes (or the named primitive). Defaults follow the original code:
//! missing `kp` takes [`MassXmlOptions::default_kp`], missing `kv` is `√(2 kp)`,
//! missing `damping` is 0.4 for free and revolute joints and 0.01 for ball
//! joints; the root has no PD gains. `Weld` joints become fixed joints.
//! Bodies with `contact="On"` get their box as contact geometry.

use crate::model::{
    BodySpec, BoxSpec, JointSpec, Model, ModelError, PoseSpec, STANDARD_GRAVITY, Solid, SolidSpec,
    orthonormalize,
};
use crate::spatial::Transform;
use glam::{DMat3, DVec3};
use std::path::Path;

/// Options of the MASS-XML importer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassXmlOptions {
    /// kp for joints without a `kp` attribute (the GaitNet metadata uses 200).
    pub default_kp: f64,
    /// Gravity, m/s².
    pub gravity: DVec3,
}

impl Default for MassXmlOptions {
    fn default() -> Self {
        MassXmlOptions {
            default_kp: 200.0,
            gravity: DVec3::new(0.0, -STANDARD_GRAVITY, 0.0),
        }
    }
}

/// Loads a MASS-XML skeleton file.
pub fn load_mass_skeleton(path: &Path, opts: &MassXmlOptions) -> Result<Model, ModelError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::File {
        file: file.clone(),
        message: format!("cannot read: {e}"),
    })?;
    parse_mass_skeleton(&text, &file, opts)
}

struct Ctx<'a> {
    file: &'a str,
    doc: &'a roxmltree::Document<'a>,
}

impl Ctx<'_> {
    fn entry(&self, node: roxmltree::Node, what: &str) -> String {
        let pos = self.doc.text_pos_at(node.range().start);
        format!("line {}: {what}", pos.row)
    }

    fn err(
        &self,
        node: roxmltree::Node,
        what: &str,
        attr: &str,
        msg: impl Into<String>,
    ) -> ModelError {
        ModelError::invalid(self.file, &self.entry(node, what), attr, msg)
    }

    fn attr<'b>(
        &self,
        node: roxmltree::Node<'b, 'b>,
        what: &str,
        name: &str,
    ) -> Result<&'b str, ModelError> {
        node.attribute(name)
            .ok_or_else(|| self.err(node, what, name, "missing attribute"))
    }

    fn floats(
        &self,
        node: roxmltree::Node,
        what: &str,
        name: &str,
        text: &str,
        n: Option<usize>,
    ) -> Result<Vec<f64>, ModelError> {
        let vals: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
        let vals = vals.map_err(|_| {
            self.err(
                node,
                what,
                name,
                format!("'{text}' is not a list of numbers"),
            )
        })?;
        if let Some(v) = vals.iter().find(|v| !v.is_finite()) {
            return Err(self.err(node, what, name, format!("non-finite value {v}")));
        }
        if let Some(n) = n
            && vals.len() != n
        {
            return Err(self.err(
                node,
                what,
                name,
                format!("expected {n} numbers, got {} ('{text}')", vals.len()),
            ));
        }
        Ok(vals)
    }

    fn transformation(&self, parent: roxmltree::Node, what: &str) -> Result<Transform, ModelError> {
        let t = parent
            .children()
            .find(|c| c.has_tag_name("Transformation"))
            .ok_or_else(|| {
                self.err(
                    parent,
                    what,
                    "Transformation",
                    "missing Transformation element",
                )
            })?;
        let w = format!("{what} / Transformation");
        let lin = self.floats(t, &w, "linear", self.attr(t, &w, "linear")?, Some(9))?;
        let tr = self.floats(
            t,
            &w,
            "translation",
            self.attr(t, &w, "translation")?,
            Some(3),
        )?;
        let m = DMat3::from_cols_array(&[
            lin[0], lin[3], lin[6], lin[1], lin[4], lin[7], lin[2], lin[5], lin[8],
        ]);
        if m.determinant() <= 1e-6 {
            return Err(self.err(
                t,
                &w,
                "linear",
                format!(
                    "matrix is singular or a reflection (determinant {:.4})",
                    m.determinant()
                ),
            ));
        }
        Ok(Transform::new(orthonormalize(m), DVec3::from_slice(&tr)))
    }
}

fn pose_spec(t: &Transform) -> PoseSpec {
    PoseSpec::from_transform(t)
}

/// Parses MASS-XML skeleton text; `file` names it in errors.
pub fn parse_mass_skeleton(
    text: &str,
    file: &str,
    opts: &MassXmlOptions,
) -> Result<Model, ModelError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| ModelError::File {
        file: file.to_string(),
        message: format!("XML error: {e}"),
    })?;
    let cx = Ctx { file, doc: &doc };
    let root = doc.root_element();
    if !root.has_tag_name("Skeleton") {
        return Err(cx.err(
            root,
            &format!("<{}>", root.tag_name().name()),
            "",
            "root element must be <Skeleton>",
        ));
    }
    let mut specs: Vec<BodySpec> = Vec::new();
    let mut joint_world: Vec<(String, Transform)> = Vec::new();
    for node in root.children().filter(|n| n.has_tag_name("Node")) {
        let name = cx.attr(node, "Node", "name")?.to_string();
        let what = format!("Node '{name}'");
        let parent = match cx.attr(node, &what, "parent")? {
            "None" => None,
            p => Some(p.to_string()),
        };
        let body = node
            .children()
            .find(|c| c.has_tag_name("Body"))
            .ok_or_else(|| cx.err(node, &what, "Body", "missing Body element"))?;
        let joint = node
            .children()
            .find(|c| c.has_tag_name("Joint"))
            .ok_or_else(|| cx.err(node, &what, "Joint", "missing Joint element"))?;
        let bw = format!("{what} / Body");
        let jw = format!("{what} / Joint");
        let body_world = cx.transformation(body, &bw)?;
        let jworld = cx.transformation(joint, &jw)?;
        let mass = cx.floats(body, &bw, "mass", cx.attr(body, &bw, "mass")?, Some(1))?[0];
        if mass <= 0.0 {
            return Err(cx.err(
                body,
                &bw,
                "mass",
                format!("mass must be positive, got {mass}"),
            ));
        }
        let shape_type = cx.attr(body, &bw, "type")?;
        let solid = match shape_type {
            "Box" => {
                let s = cx.floats(body, &bw, "size", cx.attr(body, &bw, "size")?, Some(3))?;
                if s.iter().any(|v| *v <= 0.0) {
                    return Err(cx.err(
                        body,
                        &bw,
                        "size",
                        format!("box extents must be positive, got {s:?}"),
                    ));
                }
                Solid::Box {
                    size: [s[0], s[1], s[2]],
                }
            }
            "Sphere" => Solid::Sphere {
                radius: cx.floats(body, &bw, "radius", cx.attr(body, &bw, "radius")?, Some(1))?[0],
            },
            "Capsule" | "Cylinder" => Solid::Capsule {
                radius: cx.floats(body, &bw, "radius", cx.attr(body, &bw, "radius")?, Some(1))?[0],
                height: cx.floats(body, &bw, "height", cx.attr(body, &bw, "height")?, Some(1))?[0],
            },
            other => {
                return Err(cx.err(
                    body,
                    &bw,
                    "type",
                    format!(
                        "unknown body type '{other}' (expected Box, Sphere, Capsule or Cylinder)"
                    ),
                ));
            }
        };
        let contact = match body.attribute("contact").unwrap_or("Off") {
            "On" => true,
            "Off" => false,
            other => {
                return Err(cx.err(
                    body,
                    &bw,
                    "contact",
                    format!("expected On or Off, got '{other}'"),
                ));
            }
        };
        // The link frame is the joint frame at the zero pose.
        let body_in_link = jworld.inverse().compose(&body_world);
        let (kind, nv) =
            match cx.attr(joint, &jw, "type")? {
                "Free" => ("free", 6),
                "Ball" => ("ball", 3),
                "Revolute" => ("revolute", 1),
                "Weld" => ("fixed", 0),
                other => return Err(cx.err(
                    joint,
                    &jw,
                    "type",
                    format!(
                        "unsupported joint type '{other}' (expected Free, Ball, Revolute or Weld)"
                    ),
                )),
            };
        let axis = match kind {
            "revolute" => {
                let a = cx.floats(joint, &jw, "axis", cx.attr(joint, &jw, "axis")?, Some(3))?;
                Some([a[0], a[1], a[2]])
            }
            _ => None,
        };
        let per_dof = |attr: &str| -> Result<Vec<f64>, ModelError> {
            match joint.attribute(attr) {
                None => Ok(vec![]),
                Some(t) => {
                    let v = cx.floats(joint, &jw, attr, t, None)?;
                    if v.len() == 1 || v.len() == nv {
                        Ok(v)
                    } else {
                        Err(cx.err(
                            joint,
                            &jw,
                            attr,
                            format!("expected 1 or {nv} numbers, got {}", v.len()),
                        ))
                    }
                }
            }
        };
        let (lower, upper) = (per_dof("lower")?, per_dof("upper")?);
        let mut kp = per_dof("kp")?;
        let kv = per_dof("kv")?;
        if kind == "free" {
            kp = vec![0.0];
        } else if kp.is_empty() && nv > 0 {
            kp = vec![opts.default_kp];
        }
        let kv = if kind == "free" { vec![0.0] } else { kv };
        let damping = match joint.attribute("damping") {
            Some(t) => cx.floats(joint, &jw, "damping", t, Some(1))?[0],
            None if kind == "ball" => 0.01,
            None => 0.4,
        };
        let placement = match &parent {
            None => jworld,
            Some(p) => {
                let pw = joint_world
                    .iter()
                    .find(|(n, _)| n == p)
                    .ok_or_else(|| {
                        cx.err(
                            node,
                            &what,
                            "parent",
                            format!("unknown parent '{p}' (parents must come first)"),
                        )
                    })?
                    .1;
                pw.inverse().compose(&jworld)
            }
        };
        let pose = pose_spec(&body_in_link);
        specs.push(BodySpec {
            name: name.clone(),
            parent,
            joint: JointSpec {
                kind: kind.to_string(),
                axis,
                placement: pose_spec(&placement),
                lower,
                upper,
                kp,
                kv,
                damping,
            },
            mass,
            com: body_in_link.pos.to_array(),
            inertia: None,
            solid: Some(SolidSpec { shape: solid, pose }),
            contact_boxes: match (contact, solid) {
                (true, Solid::Box { size }) => vec![BoxSpec { size, pose }],
                (true, _) => {
                    return Err(cx.err(
                        body,
                        &bw,
                        "contact",
                        "contact is supported on Box bodies only",
                    ));
                }
                (false, _) => vec![],
            },
            mesh: body.attribute("obj").map(str::to_string),
        });
        joint_world.push((name, jworld));
    }
    if specs.is_empty() {
        return Err(cx.err(root, "Skeleton", "Node", "no Node elements"));
    }
    Model::from_specs(&specs, opts.gravity, file)
}
