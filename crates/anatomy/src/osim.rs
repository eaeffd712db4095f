//! OpenSim 4.x model files (`.osim`): the musculoskeletal model as OpenSim
//! reads it ([`osim_model`]), for a gait lab's own tools (scaling, inverse
//! kinematics, static optimisation, Moco). `docs/opensim.md` has the table
//! of mappings; [`approximations`] lists those that are not exact for a model.
//! [`osim_skeleton`] writes a skeleton without muscles; [`coordinate_values`]
//! turns a configuration into the export's coordinates (a report's `coordinates.mot`).
//!
//! Frames: each OpenSim body frame is the body's link frame and ground is
//! the world (y up, walking along +z, x to the subject's left), so every
//! point and inertia is copied as it is. Units: m, kg, rad, N.
//!
//! - **Bodies**: the skeleton's mass, centre of mass and inertia about it
//!   (link-frame axes; derived from the solids where the file gives none).
//! - **Joints** (`<child>_joint`): the parent frame is an offset frame at the
//!   joint placement (the free root's: ground itself), the child frame the body.
//!   - free root: a CustomJoint on ground, rotations about ground's y, z, x
//!     (`<body>_ry`, `_rz`, `_rx`: the pelvis sequence of
//!     `gait_analysis::angles`), then translations along x, y, z (`_tx`, `_ty`, `_tz`);
//!   - ball: a CustomJoint, rotations about the joint frame's x, z, y
//!     (`<body>_rx`, `_rz`, `_ry`), `R = Rx·Rz·Ry`: the clinical joint
//!     sequence of `gait_analysis::angles` where link frames are world-aligned
//!     at the zero pose (as in the shipped model). The file's limits bound
//!     exponential-map components; each Euler coordinate's range is the limit
//!     of its axis, exact only for a rotation about that axis alone;
//!   - revolute: a CustomJoint with one rotation about the axis, its
//!     coordinate named after the body (the `.mot` column of `gait_analysis::opensim`);
//!   - fixed: a WeldJoint.
//!
//!   Coordinates are unclamped (our limits are penalties, not stops);
//!   unlimited rotations get the range ±π, the root's translations ±50 m.
//! - **Muscles**: DeGrooteFregly2016Muscle with the unit's reference
//!   parameters (the model file's: conditions belong to a run), its path points on their bodies (a via
//!   point blended between two bodies is put on its primary body), the
//!   passive strain at f_max, the maximal contraction velocity (l_opt/s),
//!   `tendon_strain_at_one_norm_force` = the strain at which our tendon
//!   carries f_max (4.736 % for k_T = 35), `ignore_tendon_compliance` for
//!   rigid tendons, and OpenSim's activation dynamics with the time
//!   constants of `muscle_sim::ActivationDynamics` (10 ms, 40 ms; its law is
//!   De Groote et al.'s, not our optional Winters form). Our controller
//!   outputs activations: `ignore_activation_dynamics` reproduces that, but
//!   OpenSim's explicit elastic-tendon dynamics then fail at zero excitation.
//!
//! Not exported: contact boxes, the ground-contact law, PD gains, joint
//! damping and the limit penalties, meshes.

use crate::model::{Anatomy, force_law};
use glam::{DMat3, DQuat, DVec3, EulerRot};
use muscle_sim::{ActivationDynamics, ElasticTendon, ForceLaw};
use skeleton::{JointKind, Model, Transform};
use std::f64::consts::PI;
use std::fmt::{Display, Write as _};

/// The document version written: OpenSim 4.0's format (4.6 reads it, upgrading on load).
const DOCUMENT_VERSION: u32 = 40000;
/// Half-width of the range of the root's translations, m.
const ROOT_TRANSLATION_RANGE_M: f64 = 50.0;

/// The `.osim` text of `anatomy` (see the module docs).
pub fn osim_model(anatomy: &Anatomy) -> String {
    document(
        &anatomy.skeleton,
        &anatomy.file.description,
        &approximations(anatomy),
        Some(anatomy),
    )
}

/// The `.osim` text of the skeleton `model` alone, without muscles (a
/// skeleton with no muscle file, such as a run's `model.json`); `credits` describes it.
pub fn osim_skeleton(model: &Model, credits: &str) -> String {
    document(model, credits, &skeleton_approximations(model), None)
}

/// The document of skeleton `model`, with the muscles of `anatomy` when given.
fn document(
    model: &Model,
    credits: &str,
    approximations: &[String],
    anatomy: Option<&Anatomy>,
) -> String {
    let mut x = Xml::default();
    x.line(r#"<?xml version="1.0" encoding="UTF-8" ?>"#);
    x.open(&format!(r#"OpenSimDocument Version="{DOCUMENT_VERSION}""#));
    x.open(r#"Model name="gaitnet""#);
    x.line("<!--Approximations of this export (docs/opensim.md):");
    for a in approximations {
        x.line(&format!("  - {}", a.replace("--", "- -")));
    }
    x.line("-->");
    x.leaf("credits", escape(credits));
    x.leaf("length_units", "meters");
    x.leaf("force_units", "N");
    x.leaf("gravity", v3(model.gravity));
    x.open(r#"BodySet name="bodyset""#);
    x.open("objects");
    for b in &model.bodies {
        let i = &b.inertia;
        let m = i.inertia_com;
        x.open(&format!(r#"Body name="{}""#, escape(&b.name)));
        if let Some(anatomy) = anatomy {
            wrap_objects(&mut x, anatomy, &b.name);
        }
        x.leaf("mass", i.mass);
        x.leaf("mass_center", v3(i.com));
        x.leaf(
            "inertia",
            format!(
                "{} {} {} {} {} {}",
                m.x_axis.x, m.y_axis.y, m.z_axis.z, m.y_axis.x, m.z_axis.x, m.z_axis.y
            ),
        );
        x.close("Body");
    }
    x.close("objects");
    x.close("BodySet");
    x.open(r#"JointSet name="jointset""#);
    x.open("objects");
    for b in 0..model.nbodies() {
        joint(&mut x, model, b);
    }
    x.close("objects");
    x.close("JointSet");
    if let Some(anatomy) = anatomy {
        x.open(r#"ForceSet name="forceset""#);
        x.open("objects");
        muscles(&mut x, anatomy);
        x.close("objects");
        x.close("ForceSet");
    }
    x.close("Model");
    x.close("OpenSimDocument");
    x.s
}

/// What of `anatomy` the export maps only approximately, one sentence each.
pub fn approximations(anatomy: &Anatomy) -> Vec<String> {
    let mut out = skeleton_approximations(&anatomy.skeleton);
    out.push(
        "activation dynamics: OpenSim's (De Groote et al.'s law, our time constants); our \
         controller outputs activations directly"
            .to_string(),
    );
    match force_law(&anatomy.file).expect("the file was checked at load") {
        ForceLaw::Physiological(law) => {
            out.push(format!(
                "passive fibre force: OpenSim's curve is offset to vanish at 0.2 l_opt and has no \
                 cap; ours vanishes below l_opt and is constant beyond {} l_opt",
                law.curves.passive_cap_beyond
            ));
            if law.curves.k_pe != 4.0 {
                out.push(format!(
                    "passive shape factor {}: OpenSim's DeGrooteFregly2016Muscle fixes 4",
                    law.curves.k_pe
                ));
            }
            if law.tendon.is_some() {
                out.push(
                    "elastic tendons: OpenSim rescales De Groote et al.'s tendon curve to vanish \
                     at the slack length and reach f_max at the same strain as ours"
                        .to_string(),
                );
            }
        }
        ForceLaw::GaitNet(c) => out.push(format!(
            "the GaitNet force law has no OpenSim counterpart: exported with rigid tendons and \
             passive strain {} at f_max; its Gaussian active curve (width {}), passive shape \
             factor {} and lack of a force-velocity relation are not represented",
            c.e_mo, c.gamma, c.k_pe
        )),
    }
    let blended: Vec<&str> = anatomy
        .muscles
        .units()
        .iter()
        .filter(|u| {
            anatomy.muscles.anchors()[u.anchors.clone()]
                .iter()
                .any(|a| a.blend.is_some())
        })
        .map(|u| u.name.as_str())
        .collect();
    if !blended.is_empty() {
        out.push(format!(
            "via points blended between two bodies (blend radius {} m) are fixed on their \
             primary body, so these {} units' paths are exact only at the zero pose: {}",
            anatomy.file.via_point_blend_radius,
            blended.len(),
            blended.join(", ")
        ));
    }
    out
}

/// What of the skeleton `model` the export maps only approximately.
fn skeleton_approximations(model: &Model) -> Vec<String> {
    let mut out = Vec::new();
    if model.bodies.iter().any(|b| b.joint == JointKind::Ball) {
        out.push(
            "ball joints are three Euler coordinates (about x, z, y); their ranges are the \
             exponential-map limits of the same axes, exact only for a rotation about one axis"
                .to_string(),
        );
    }
    out.push(
        "joint limits are penalties here, so coordinates are unclamped; PD gains, joint \
         damping, contact boxes and the ground-contact law are not exported"
            .to_string(),
    );
    out
}

/// One coordinate of the export.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportCoordinate {
    /// Its name: `Pelvis_ry`, `FemurR_rx`, `TibiaR`, ...
    pub name: String,
    /// A rotation (rad; degrees in a `.mot`), else a translation (m).
    pub rotation: bool,
}

/// The coordinates of `model`'s export in the file's order (bodies in
/// order, each joint's rotations then translations), the order of [`coordinate_values`].
pub fn export_coordinates(model: &Model) -> Vec<ExportCoordinate> {
    (0..model.nbodies())
        .filter_map(|b| spatial_transform(model, b))
        .flat_map(|axes| {
            axes.into_iter().enumerate().filter_map(|(k, a)| {
                a.coordinate.map(|c| ExportCoordinate {
                    name: c.name,
                    rotation: k < 3,
                })
            })
        })
        .collect()
}

/// The export's coordinate values at configuration `q` of `model` (rad,
/// m), in the order of [`export_coordinates`]: the inverse of how the
/// CustomJoints compose them. Free root: the angles (y, z, x) of its world
/// quaternion, `R = Ry·Rz·Rx`, then its world position; ball: the angles
/// (x, z, y) of its quaternion, `R = Rx·Rz·Ry`; revolute: the angle. The
/// Euler angles are the principal ones (the middle one within ±π/2).
pub fn coordinate_values(model: &Model, q: &[f64]) -> Vec<f64> {
    let quat = |s: &[f64]| DQuat::from_slice(s).normalize();
    let mut out = Vec::with_capacity(model.nv);
    for b in &model.bodies {
        let k = b.idx_q;
        match b.joint {
            JointKind::Free => {
                let (ry, rz, rx) = quat(&q[k + 3..k + 7]).to_euler(EulerRot::YZX);
                out.extend([ry, rz, rx, q[k], q[k + 1], q[k + 2]]);
            }
            JointKind::Ball => {
                let (rx, rz, ry) = quat(&q[k..k + 4]).to_euler(EulerRot::XZY);
                out.extend([rx, rz, ry]);
            }
            JointKind::Revolute { .. } => out.push(q[k]),
            JointKind::Fixed => {}
        }
    }
    out
}

/// An OpenSim coordinate.
struct Coordinate {
    name: String,
    range: (f64, f64),
    default: f64,
}

/// One TransformAxis of a CustomJoint: its axis in the joint's parent frame
/// and the coordinate that drives it (`None`: it stays at 0).
struct TransformAxis {
    axis: DVec3,
    coordinate: Option<Coordinate>,
}

impl TransformAxis {
    fn fixed(axis: DVec3) -> TransformAxis {
        TransformAxis {
            axis,
            coordinate: None,
        }
    }

    fn driven(axis: DVec3, name: String, range: (f64, f64), default: f64) -> TransformAxis {
        TransformAxis {
            axis,
            coordinate: Some(Coordinate {
                name,
                range,
                default,
            }),
        }
    }
}

/// The rotations and the translations of body `b`'s CustomJoint (`None`: a
/// fixed joint, exported as a WeldJoint).
fn spatial_transform(model: &Model, b: usize) -> Option<[TransformAxis; 6]> {
    let body = &model.bodies[b];
    let name = &body.name;
    let range = |k: usize| {
        let (lo, hi) = (
            model.dofs.lower[body.idx_v + k],
            model.dofs.upper[body.idx_v + k],
        );
        (
            if lo.is_finite() { lo } else { -PI },
            if hi.is_finite() { hi } else { PI },
        )
    };
    let unlimited = (-PI, PI);
    let [x, y, z] = [DVec3::X, DVec3::Y, DVec3::Z];
    match body.joint {
        JointKind::Free => {
            let (ry, rz, rx) = DQuat::from_mat3(&body.placement.rot).to_euler(EulerRot::YZX);
            let p = body.placement.pos;
            let t = (-ROOT_TRANSLATION_RANGE_M, ROOT_TRANSLATION_RANGE_M);
            Some([
                TransformAxis::driven(y, format!("{name}_ry"), unlimited, ry),
                TransformAxis::driven(z, format!("{name}_rz"), unlimited, rz),
                TransformAxis::driven(x, format!("{name}_rx"), unlimited, rx),
                TransformAxis::driven(x, format!("{name}_tx"), t, p.x),
                TransformAxis::driven(y, format!("{name}_ty"), t, p.y),
                TransformAxis::driven(z, format!("{name}_tz"), t, p.z),
            ])
        }
        JointKind::Ball => Some([
            TransformAxis::driven(x, format!("{name}_rx"), range(0), 0.0),
            TransformAxis::driven(z, format!("{name}_rz"), range(2), 0.0),
            TransformAxis::driven(y, format!("{name}_ry"), range(1), 0.0),
            TransformAxis::fixed(x),
            TransformAxis::fixed(y),
            TransformAxis::fixed(z),
        ]),
        JointKind::Revolute { axis } => {
            let (u, v) = axis.any_orthonormal_pair();
            Some([
                TransformAxis::driven(axis, name.clone(), range(0), 0.0),
                TransformAxis::fixed(u),
                TransformAxis::fixed(v),
                TransformAxis::fixed(x),
                TransformAxis::fixed(y),
                TransformAxis::fixed(z),
            ])
        }
        JointKind::Fixed => None,
    }
}

/// Writes body `b`'s joint to its parent (ground for the root).
fn joint(x: &mut Xml, model: &Model, b: usize) {
    let body = &model.bodies[b];
    let transform = spatial_transform(model, b);
    let kind = if transform.is_some() {
        "CustomJoint"
    } else {
        "WeldJoint"
    };
    let parent = match body.parent {
        Some(p) => format!("/bodyset/{}", escape(&model.bodies[p].name)),
        None => "/ground".to_string(),
    };
    // The free root's coordinates hold its world pose: its placement is only their default.
    let offset = (body.joint != JointKind::Free).then_some(body.placement);
    x.open(&format!(r#"{kind} name="{}_joint""#, escape(&body.name)));
    match &offset {
        Some(_) => x.leaf("socket_parent_frame", "parent_offset"),
        None => x.leaf("socket_parent_frame", &parent),
    }
    x.leaf(
        "socket_child_frame",
        format!("/bodyset/{}", escape(&body.name)),
    );
    if let Some(axes) = &transform {
        x.open("coordinates");
        for c in axes.iter().filter_map(|a| a.coordinate.as_ref()) {
            x.open(&format!(r#"Coordinate name="{}""#, escape(&c.name)));
            x.leaf("default_value", c.default);
            x.leaf("range", format!("{} {}", c.range.0, c.range.1));
            x.leaf("clamped", "false");
            x.leaf("locked", "false");
            x.close("Coordinate");
        }
        x.close("coordinates");
    }
    if let Some(placement) = &offset {
        x.open("frames");
        offset_frame(x, "parent_offset", &parent, placement);
        x.close("frames");
    }
    if let Some(axes) = &transform {
        x.open("SpatialTransform");
        let names = [
            "rotation1",
            "rotation2",
            "rotation3",
            "translation1",
            "translation2",
            "translation3",
        ];
        for (name, a) in names.iter().zip(axes) {
            x.open(&format!(r#"TransformAxis name="{name}""#));
            match &a.coordinate {
                Some(c) => {
                    x.leaf("coordinates", escape(&c.name));
                    x.leaf("axis", v3(a.axis));
                    x.open(r#"LinearFunction name="function""#);
                    x.leaf("coefficients", "1 0");
                    x.close("LinearFunction");
                }
                None => {
                    x.leaf("coordinates", "");
                    x.leaf("axis", v3(a.axis));
                    x.open(r#"Constant name="function""#);
                    x.leaf("value", 0);
                    x.close("Constant");
                }
            }
            x.close("TransformAxis");
        }
        x.close("SpatialTransform");
    }
    x.close(kind);
}

/// Axial length of an exported wrapping cylinder, m: long enough that no
/// path leaves it along the axis (ours are infinite).
const WRAP_CYLINDER_LENGTH_M: f64 = 1.0;

/// The WrapCylinders on body `body` of the units that wrap (one per unit,
/// named `<unit>-cylinder`): its z axis the unit's axis, its x the side the
/// path passes at the neutral pose, wrapping restricted to the `+x` half (quadrant).
fn wrap_objects(x: &mut Xml, anatomy: &Anatomy, body: &str) {
    let wraps: Vec<(&str, &crate::format::WrapEntry)> = anatomy
        .file
        .muscles
        .iter()
        .filter_map(|m| m.wrap.as_ref().map(|w| (m.name.as_str(), w)))
        .filter(|(_, w)| w.body == body)
        .collect();
    if wraps.is_empty() {
        return;
    }
    x.open("WrapObjectSet");
    x.open("objects");
    for (unit, w) in wraps {
        let z = DVec3::from_array(w.axis).normalize();
        let side = DVec3::from_array(w.side);
        let xa = (side - z * side.dot(z)).normalize();
        let rot = DMat3::from_cols(xa, z.cross(xa), z);
        x.open(&format!(r#"WrapCylinder name="{}-cylinder""#, escape(unit)));
        x.leaf("xyz_body_rotation", v3(body_fixed_xyz(rot)));
        x.leaf("translation", v3(DVec3::from_array(w.centre)));
        x.leaf("quadrant", "+x");
        x.leaf("radius", w.radius);
        x.leaf("length", WRAP_CYLINDER_LENGTH_M);
        x.close("WrapCylinder");
    }
    x.close("objects");
    x.close("WrapObjectSet");
}

/// A PhysicalOffsetFrame at `pose` in `parent` (an absolute component path).
fn offset_frame(x: &mut Xml, name: &str, parent: &str, pose: &Transform) {
    x.open(&format!(r#"PhysicalOffsetFrame name="{name}""#));
    x.leaf("socket_parent", parent);
    x.leaf("translation", v3(pose.pos));
    x.leaf("orientation", v3(body_fixed_xyz(pose.rot)));
    x.close("PhysicalOffsetFrame");
}

/// The frame-fixed x-y-z angles (a, b, c) of `r = Rx(a)·Ry(b)·Rz(c)`, rad:
/// an OpenSim offset frame's `orientation`.
fn body_fixed_xyz(r: DMat3) -> DVec3 {
    let (a, b, c) = DQuat::from_mat3(&r).to_euler(EulerRot::XYZ);
    DVec3::new(a, b, c)
}

/// Writes every unit as a DeGrooteFregly2016Muscle.
fn muscles(x: &mut Xml, anatomy: &Anatomy) {
    let model = &anatomy.skeleton;
    let law = force_law(&anatomy.file).expect("the file was checked at load");
    let (passive_strain, max_velocity, tendon): (f64, f64, Option<ElasticTendon>) = match law {
        ForceLaw::Physiological(p) => (p.curves.e0, p.max_contraction_velocity, p.tendon),
        // GaitNet's law has no force–velocity relation: OpenSim's default v_max.
        ForceLaw::GaitNet(c) => (c.e_mo, 10.0, None),
    };
    let activation = ActivationDynamics::default();
    let anchors = anatomy.muscles.anchors();
    for unit in anatomy.muscles.units() {
        let p = unit.reference_params();
        let name = escape(&unit.name);
        x.open(&format!(r#"DeGrooteFregly2016Muscle name="{name}""#));
        x.open(r#"GeometryPath name="path""#);
        x.open("PathPointSet");
        x.open("objects");
        for (k, a) in anchors[unit.anchors.clone()].iter().enumerate() {
            x.open(&format!(r#"PathPoint name="{name}-P{}""#, k + 1));
            x.leaf(
                "socket_parent_frame",
                format!("/bodyset/{}", escape(&model.bodies[a.body].name)),
            );
            x.leaf("location", v3(a.local));
            x.close("PathPoint");
        }
        x.close("objects");
        x.close("PathPointSet");
        if let Some(w) = anatomy
            .file
            .muscles
            .iter()
            .find(|m| m.name == unit.name)
            .and_then(|m| m.wrap.as_ref())
        {
            x.open("PathWrapSet");
            x.open("objects");
            x.open(&format!(r#"PathWrap name="{name}-wrap""#));
            x.leaf("wrap_object", format!("{name}-cylinder"));
            x.leaf("method", "hybrid");
            // The wrapped segment, 1-based path points.
            x.leaf(
                "range",
                format!("{} {}", w.after_waypoint + 1, w.after_waypoint + 2),
            );
            x.close("PathWrap");
            x.close("objects");
            x.close("PathWrapSet");
        }
        x.close("GeometryPath");
        x.leaf("max_isometric_force", p.f_max);
        x.leaf("optimal_fiber_length", p.l_opt);
        x.leaf("tendon_slack_length", p.l_slack);
        x.leaf("pennation_angle_at_optimal", unit.pennation);
        x.leaf("max_contraction_velocity", max_velocity);
        x.leaf("passive_fiber_strain_at_one_norm_force", passive_strain);
        let rigid = tendon.is_none_or(|t| t.is_rigid_for(p));
        x.leaf("ignore_tendon_compliance", rigid);
        if let Some(t) = &tendon {
            x.leaf("tendon_strain_at_one_norm_force", t.length_at(1.0) - 1.0);
        }
        x.leaf("activation_time_constant", activation.tau_activation);
        x.leaf("deactivation_time_constant", activation.tau_deactivation);
        x.leaf("fiber_damping", 0);
        x.close("DeGrooteFregly2016Muscle");
    }
}

fn v3(v: DVec3) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

/// `s` with the XML special characters escaped.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// An indenting XML writer (tab per level, as OpenSim writes).
#[derive(Default)]
struct Xml {
    s: String,
    depth: usize,
}

impl Xml {
    fn line(&mut self, text: &str) {
        for _ in 0..self.depth {
            self.s.push('\t');
        }
        self.s.push_str(text);
        self.s.push('\n');
    }

    /// Opens an element; `head` is its tag and attributes.
    fn open(&mut self, head: &str) {
        self.line(&format!("<{head}>"));
        self.depth += 1;
    }

    fn close(&mut self, tag: &str) {
        self.depth -= 1;
        self.line(&format!("</{tag}>"));
    }

    /// An element holding `text` (escaped by the caller where it needs it).
    fn leaf(&mut self, tag: &str, text: impl Display) {
        let mut t = String::new();
        let _ = write!(t, "<{tag}>{text}</{tag}>");
        self.line(&t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_frame_angles_compose_back_to_the_rotation() {
        let r = DMat3::from_quat(DQuat::from_axis_angle(
            DVec3::new(0.3, -0.5, 0.8).normalize(),
            1.1,
        ));
        let a = body_fixed_xyz(r);
        let back =
            DMat3::from_rotation_x(a.x) * DMat3::from_rotation_y(a.y) * DMat3::from_rotation_z(a.z);
        assert!(back.abs_diff_eq(r, 1e-12), "{back:?} vs {r:?}");
    }

    #[test]
    fn the_shipped_model_exports_every_body_coordinate_and_unit() {
        let a = Anatomy::shipped().unwrap();
        let text = osim_model(&a);
        let count = |s: &str| text.matches(s).count();
        assert_eq!(count("<Body name="), a.skeleton.nbodies());
        assert_eq!(count("<Coordinate name="), a.skeleton.nv);
        assert_eq!(count("<DeGrooteFregly2016Muscle name="), a.muscles.len());
        assert!(text.contains(r#"<Coordinate name="TibiaR">"#));
        assert!(text.contains(r#"<Coordinate name="FemurR_rx">"#));
        // k_T = 35: f_max at 4.736 % strain.
        assert!(text.contains("<tendon_strain_at_one_norm_force>0.04735947"));
        let opened = count("<") - count("</") - count("<?") - count("<!--");
        assert_eq!(opened, count("</"), "unbalanced elements");
    }

    #[test]
    fn coordinate_values_compose_back_to_the_configuration() {
        let model = Anatomy::shipped().unwrap().skeleton;
        let names = export_coordinates(&model);
        assert_eq!(names.len(), model.nv);
        assert_eq!(names[0].name, "Pelvis_ry");
        assert!(!names[3].rotation && names[6].rotation);
        let mut q = model.neutral();
        q[..3].copy_from_slice(&[0.1, 0.9, 2.0]);
        let turn = |axis: DVec3, angle: f64| DQuat::from_axis_angle(axis.normalize(), angle);
        q[3..7].copy_from_slice(&turn(DVec3::new(0.2, 1.0, -0.3), 0.7).to_array());
        let femur = &model.bodies[model.body_index("FemurR").unwrap()];
        let f = turn(DVec3::new(1.0, -0.4, 0.5), -0.9);
        q[femur.idx_q..femur.idx_q + 4].copy_from_slice(&f.to_array());
        let c = coordinate_values(&model, &q);
        let [x, y, z] = [DVec3::X, DVec3::Y, DVec3::Z];
        let root = turn(y, c[0]) * turn(z, c[1]) * turn(x, c[2]);
        assert!(root.dot(DQuat::from_slice(&q[3..7])).abs() > 1.0 - 1e-12);
        assert_eq!(&c[3..6], &q[..3]);
        let i = names.iter().position(|n| n.name == "FemurR_rx").unwrap();
        let ball = turn(x, c[i]) * turn(z, c[i + 1]) * turn(y, c[i + 2]);
        assert!(ball.dot(f).abs() > 1.0 - 1e-12, "{ball:?} vs {f:?}");
    }
}
