//! The immutable muscle model: units with their reference parameters,
//! anchors, the bodies that receive forces and the DoFs each unit spans.
//!
//! A [`MuscleModel`] is built once from [`MuscleSpec`]s against a skeleton
//! [`Model`] (it keeps a copy of that skeleton, whose kinematics it was built
//! for) and does not change afterwards. Everything that changes while
//! simulating lives in [`crate::MuscleData`], the units' conditions among it
//! ([`crate::MuscleData::set_conditions`]).

use crate::anchor::Anchor;
use crate::cholesky::CholeskyPattern;
use crate::error::MuscleError;
use crate::law::{ForceLaw, MtuParams, PreparedLaw};
use crate::wrap::{WrapCylinder, WrapSpec, perpendicular, turn_of_side, wrap_segment};
use glam::DVec3;
use skeleton::{Data, Model};
use std::ops::Range;

/// Default radius within which a via point blends the two bodies of a joint, m (original §1.4).
pub const DEFAULT_BLEND_RADIUS: f64 = 0.08;
/// Most force-bearing bodies one unit may touch (the related-joint masks are 32-bit).
pub const MAX_TOUCHED_BODIES: usize = 32;

/// One waypoint of a unit as written in a muscle file.
#[derive(Clone, Debug, PartialEq)]
pub struct WaypointSpec {
    /// Name of the body the waypoint is attached to.
    pub body: String,
    /// World position at the skeleton's zero (neutral) pose, m.
    pub position: DVec3,
    /// Line in the source file, for messages.
    pub line: Option<u32>,
}

/// The description of one musculotendon unit (the MASS `Unit`).
#[derive(Clone, Debug, PartialEq)]
pub struct MuscleSpec {
    /// Unique name; `L_`/`R_` prefixes (or a final `L`/`R`) pair mirror twins.
    pub name: String,
    /// Maximal isometric force f_max, N (> 0).
    pub f_max: f64,
    /// Optimal fibre length as a fraction of the zero-pose path length L0 (> 0).
    pub lm: f64,
    /// Tendon slack length as a fraction of L0 (≥ 0).
    pub lt: f64,
    /// Pennation angle at optimal fibre length, rad, in [0, π/2) (physiological law only).
    pub pennation: f64,
    /// Slow-twitch (type I) fibre fraction in [0, 1], for the metabolic model (default 0.5).
    pub type1_fraction: f64,
    /// Waypoints from origin to insertion (at least 2).
    pub waypoints: Vec<WaypointSpec>,
    /// A wrapping cylinder between two consecutive waypoints ([`crate::wrap`]).
    pub wrap: Option<WrapSpec>,
    /// Line of the unit in the source file, for messages.
    pub line: Option<u32>,
}

impl MuscleSpec {
    /// The path length at the neutral pose L0, m, over the wrapping cylinder
    /// where the unit has one (the length the fractions `lm`, `lt` refer to).
    /// Assumes waypoints and wrap as [`MuscleModel::new`] accepts them.
    pub fn rest_length(&self) -> f64 {
        let mut length = 0.0;
        for (k, w) in self.waypoints.windows(2).enumerate() {
            length += match &self.wrap {
                Some(wrap) if wrap.after_waypoint == k => {
                    wrapped_rest_length(w[0].position, w[1].position, wrap)
                }
                _ => (w[1].position - w[0].position).length(),
            };
        }
        length
    }
}

/// The neutral-pose length of the segment `p → s` over `wrap` (straight when it does not wrap).
fn wrapped_rest_length(p: DVec3, s: DVec3, wrap: &WrapSpec) -> f64 {
    let a = wrap.axis.normalize();
    let turn = turn_of_side(p, s, a, wrap.side).unwrap_or(1.0);
    wrap_segment(p, s, wrap.centre, a, perpendicular(a), wrap.radius, turn)
        .map_or((s - p).length(), |w| w.length)
}

/// Which bodies receive the force of a blended via point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ViaPointForces {
    /// The whole anchor force acts on the primary body at the blended point,
    /// as in the original code. The generalised force is then *not*
    /// `−∂L/∂q · F` for units with blended anchors: the motion of the joint
    /// between the two blended bodies changes the length but receives no work,
    /// and passive forces are not conservative. With via points near most
    /// joints, as in the GaitNet muscle file, the error is often a sizeable
    /// fraction of a unit's largest moment arm. Kept to reproduce the original.
    PrimaryBody,
    /// The anchor force is split between the two bodies by the blend weights,
    /// each part at that body's own image of the point. Virtual-work
    /// consistent: the generalised force is exactly `−∂L/∂q · F`. The default.
    #[default]
    Blended,
}

/// Settings of a muscle model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleOptions {
    /// The force law of every unit.
    pub law: ForceLaw,
    /// How blended via points apply their forces.
    pub via_point_forces: ViaPointForces,
    /// Via points closer than this to a joint origin are blended, m (0 disables blending).
    pub blend_radius: f64,
}

impl Default for MuscleOptions {
    /// The GaitNet law, blended via-point forces, a 0.08 m blend radius.
    fn default() -> Self {
        MuscleOptions {
            law: ForceLaw::default(),
            via_point_forces: ViaPointForces::default(),
            blend_radius: DEFAULT_BLEND_RADIUS,
        }
    }
}

/// The deficits of one unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Condition {
    /// Weakness c_w ∈ (0, 1]: scales f_max.
    pub weakness: f64,
    /// Contracture c_c ∈ [0.5, 1]: scales the optimal fibre length and the
    /// tendon slack length (the whole rest length L0, as the original scales L0).
    pub contracture: f64,
}

impl Default for Condition {
    /// A healthy unit (1, 1).
    fn default() -> Self {
        Condition {
            weakness: 1.0,
            contracture: 1.0,
        }
    }
}

impl Condition {
    /// Checks the ranges; the error names the muscle and the value.
    pub fn validate(&self, muscle: &str) -> Result<(), MuscleError> {
        if !(self.weakness > 0.0 && self.weakness <= 1.0) {
            return Err(MuscleError::Condition {
                muscle: muscle.to_string(),
                parameter: "weakness",
                value: self.weakness,
                range: "(0, 1]",
            });
        }
        if !(0.5..=1.0).contains(&self.contracture) {
            return Err(MuscleError::Condition {
                muscle: muscle.to_string(),
                parameter: "contracture",
                value: self.contracture,
                range: "[0.5, 1]",
            });
        }
        Ok(())
    }
}

/// A joint a unit spans, with the unit's force-bearing bodies beyond it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SpannedJoint {
    /// The body whose parent joint is spanned.
    pub body: usize,
    /// Bit t set: the unit's touched body t lies in the subtree of `body`.
    pub mask: u32,
    /// First related-DoF slot of this joint (its DoFs are consecutive).
    pub slot: usize,
}

/// One musculotendon unit of a built model.
#[derive(Clone, Debug, PartialEq)]
pub struct MuscleUnit {
    /// Name.
    pub name: String,
    /// Reference maximal isometric force, N (before weakness).
    pub f_max: f64,
    /// Reference optimal fibre length `lm · L0`, m (before contracture).
    pub l_opt: f64,
    /// Reference tendon slack length `lt · L0`, m (before contracture).
    pub l_slack: f64,
    /// Pennation angle at optimal fibre length, rad.
    pub pennation: f64,
    /// Slow-twitch fibre fraction.
    pub type1_fraction: f64,
    /// Zero-pose path length L0, m.
    pub rest_length: f64,
    /// The unit's anchors in [`MuscleModel::anchors`].
    pub anchors: Range<usize>,
    /// The mirror twin (by name), if the model has one.
    pub twin: Option<usize>,
    /// The unit's wrapping cylinder in [`MuscleModel::wraps`], if any.
    pub wrap: Option<usize>,
    /// The reference parameters as the force law takes them (a healthy unit's).
    pub(crate) reference: MtuParams,
    /// Range in the model's touched-body list.
    pub(crate) touched: Range<usize>,
    /// Range in the model's spanned-joint list.
    pub(crate) joints: Range<usize>,
    /// Range of related-DoF slots.
    pub(crate) slots: Range<usize>,
}

impl MuscleUnit {
    /// The reference parameters as the force law takes them (a healthy unit's).
    pub fn reference_params(&self) -> &MtuParams {
        &self.reference
    }

    /// The force law's parameters under `c`: f_max scaled by the weakness, the
    /// optimal fibre length and the tendon slack length by the contracture.
    pub fn params_under(&self, c: Condition) -> MtuParams {
        MtuParams::new(
            self.f_max * c.weakness,
            self.l_opt * c.contracture,
            self.l_slack * c.contracture,
            self.pennation,
        )
    }
}

/// The immutable muscle model.
#[derive(Clone, Debug)]
pub struct MuscleModel {
    pub(crate) skeleton: Model,
    pub(crate) units: Vec<MuscleUnit>,
    pub(crate) anchors: Vec<Anchor>,
    /// Touched-body slot of each anchor's primary body and (blended forces) secondary body.
    pub(crate) anchor_slots: Vec<[usize; 2]>,
    /// The wrapping cylinders, in unit order.
    pub(crate) wraps: Vec<WrapCylinder>,
    /// Touched-body slot (within its unit) of each cylinder's body.
    pub(crate) wrap_slots: Vec<usize>,
    /// Force-bearing bodies per unit (ranges in `MuscleUnit::touched`).
    pub(crate) touched: Vec<usize>,
    pub(crate) joints: Vec<SpannedJoint>,
    /// DoF index of each related-DoF slot.
    pub(crate) slot_dofs: Vec<usize>,
    pub(crate) options: MuscleOptions,
    pub(crate) law: PreparedLaw,
    /// Number of DoFs of the root joint (not actuated).
    pub(crate) root_nv: usize,
    pub(crate) pattern: CholeskyPattern,
    /// Position in the pattern's permuted order of each related-DoF slot's actuated DoF.
    pub(crate) slot_pos: Vec<usize>,
    pub(crate) source: String,
}

/// Checks a unit's wrapping cylinder and builds it (link frame of its body);
/// an error gives the attribute and the message. `a0` is the index of the
/// unit's first anchor.
fn check_wrap(
    s: &MuscleSpec,
    w: &WrapSpec,
    unit: usize,
    a0: usize,
    skeleton: &Model,
    poses: &[skeleton::Transform],
) -> Result<WrapCylinder, (&'static str, String)> {
    let body = skeleton
        .body_index(&w.body)
        .ok_or_else(|| ("body", format!("unknown body '{}'", w.body)))?;
    if !w.centre.is_finite() {
        return Err(("centre", format!("non-finite centre {:?}", w.centre)));
    }
    if !(w.axis.is_finite() && w.axis.length() > 1e-9) {
        return Err((
            "axis",
            format!("the axis must be finite and non-zero, got {:?}", w.axis),
        ));
    }
    if !(w.radius.is_finite() && w.radius > 0.0) {
        return Err((
            "radius",
            format!("must be positive and finite, got {}", w.radius),
        ));
    }
    let n = s.waypoints.len();
    if w.after_waypoint + 1 >= n {
        return Err((
            "after_waypoint",
            format!(
                "the wrapped segment starts at waypoint {} (0-based), but the last segment starts at {}",
                w.after_waypoint,
                n - 2
            ),
        ));
    }
    let a = w.axis.normalize();
    let (p, q) = (
        s.waypoints[w.after_waypoint].position,
        s.waypoints[w.after_waypoint + 1].position,
    );
    let turn = turn_of_side(p, q, a, w.side).ok_or_else(|| {
        (
            "side",
            format!(
                "the side {:?} must be finite and point across both the axis and the wrapped segment",
                w.side
            ),
        )
    })?;
    let rot_t = poses[body].rot.transpose();
    let axis = rot_t * a;
    Ok(WrapCylinder {
        body,
        centre: poses[body].point_to_child(w.centre),
        axis,
        e1: perpendicular(axis),
        radius: w.radius,
        turn,
        segment: a0 + w.after_waypoint,
        unit,
    })
}

/// Checks that every entry of `x` is finite and in [0, 1].
pub(crate) fn check_unit_interval(what: &'static str, x: &[f64]) -> Result<(), MuscleError> {
    match x.iter().position(|v| !(0.0..=1.0).contains(v)) {
        Some(i) => Err(MuscleError::Value {
            what,
            index: i,
            value: x[i],
            reason: "must be in [0, 1]",
        }),
        None => Ok(()),
    }
}

impl MuscleModel {
    /// Builds a model from unit descriptions against `skeleton`. `source`
    /// names the origin of the specs in error messages (a file name or `<memory>`).
    pub fn new(
        skeleton: &Model,
        specs: &[MuscleSpec],
        options: MuscleOptions,
        source: &str,
    ) -> Result<MuscleModel, MuscleError> {
        let invalid = |line: Option<u32>, element: String, attribute: &str, message: String| {
            MuscleError::Invalid {
                file: source.to_string(),
                line,
                element,
                attribute: attribute.to_string(),
                message,
            }
        };
        options
            .law
            .validate()
            .map_err(|m| MuscleError::Usage(format!("{source}: {m}")))?;
        if !(options.blend_radius.is_finite() && options.blend_radius >= 0.0) {
            return Err(MuscleError::Usage(format!(
                "{source}: blend radius must be finite and ≥ 0, got {}",
                options.blend_radius
            )));
        }
        let mut sk = Data::new(skeleton);
        let q0 = skeleton.neutral();
        skeleton::forward_kinematics_positions(skeleton, &mut sk, &q0);
        let poses = &sk.pose;
        let root_nv = skeleton.bodies[0].joint.nv();
        let mut model = MuscleModel {
            skeleton: skeleton.clone(),
            units: Vec::with_capacity(specs.len()),
            anchors: Vec::new(),
            anchor_slots: Vec::new(),
            wraps: Vec::new(),
            wrap_slots: Vec::new(),
            touched: Vec::new(),
            joints: Vec::new(),
            slot_dofs: Vec::new(),
            options,
            law: options.law.prepare(),
            root_nv,
            pattern: CholeskyPattern::new(0, std::iter::empty()),
            slot_pos: Vec::new(),
            source: source.to_string(),
        };
        for (ui, s) in specs.iter().enumerate() {
            let element = if s.name.is_empty() {
                format!("Unit #{}", ui + 1)
            } else {
                format!("Unit '{}'", s.name)
            };
            if s.name.is_empty() {
                return Err(invalid(s.line, element, "name", "empty name".into()));
            }
            if let Some(prev) = model.units.iter().position(|u| u.name == s.name) {
                return Err(invalid(
                    s.line,
                    element,
                    "name",
                    format!("duplicate unit name (also unit #{})", prev + 1),
                ));
            }
            let positive = |v: f64, attr: &str, what: &str| -> Result<(), MuscleError> {
                if v.is_finite() && v > 0.0 {
                    Ok(())
                } else {
                    Err(invalid(
                        s.line,
                        element.clone(),
                        attr,
                        format!("{what} must be positive and finite, got {v}"),
                    ))
                }
            };
            positive(s.f_max, "f0", "maximal isometric force")?;
            positive(s.lm, "lm", "optimal fibre length fraction")?;
            if !(s.lt.is_finite() && s.lt >= 0.0) {
                return Err(invalid(
                    s.line,
                    element,
                    "lt",
                    format!(
                        "tendon slack length fraction must be finite and ≥ 0, got {}",
                        s.lt
                    ),
                ));
            }
            if !(s.pennation >= 0.0 && s.pennation < std::f64::consts::FRAC_PI_2) {
                return Err(invalid(
                    s.line,
                    element,
                    "pen_angle",
                    format!(
                        "pennation angle must be in [0, π/2) rad, got {}",
                        s.pennation
                    ),
                ));
            }
            if !(0.0..=1.0).contains(&s.type1_fraction) {
                return Err(invalid(
                    s.line,
                    element,
                    "type1_fraction",
                    format!(
                        "slow-twitch fraction must be in [0, 1], got {}",
                        s.type1_fraction
                    ),
                ));
            }
            if s.waypoints.len() < 2 {
                return Err(invalid(
                    s.line,
                    element,
                    "Waypoint",
                    format!(
                        "a unit needs at least 2 waypoints, got {}",
                        s.waypoints.len()
                    ),
                ));
            }
            let a0 = model.anchors.len();
            let n = s.waypoints.len();
            let mut rest_length = 0.0;
            for (k, w) in s.waypoints.iter().enumerate() {
                let we = format!("{element} / Waypoint #{}", k + 1);
                let body = skeleton.body_index(&w.body).ok_or_else(|| {
                    invalid(
                        w.line,
                        we.clone(),
                        "body",
                        format!("unknown body '{}'", w.body),
                    )
                })?;
                if !w.position.is_finite() {
                    return Err(invalid(
                        w.line,
                        we,
                        "p",
                        format!("non-finite position {:?}", w.position),
                    ));
                }
                if k > 0 {
                    let d = (w.position - s.waypoints[k - 1].position).length();
                    if d < 1e-9 {
                        return Err(invalid(
                            w.line,
                            we,
                            "p",
                            format!("coincides with waypoint #{k} (segment length {d:.3e} m)"),
                        ));
                    }
                    rest_length += d;
                }
                let interior = k > 0 && k + 1 < n;
                model.anchors.push(Anchor::new(
                    skeleton,
                    poses,
                    body,
                    w.position,
                    interior,
                    options.blend_radius,
                ));
            }
            let wrap = match &s.wrap {
                None => None,
                Some(w) => {
                    let cylinder = check_wrap(s, w, ui, a0, skeleton, poses).map_err(
                        |(attribute, message)| {
                            invalid(
                                w.line.or(s.line),
                                format!("{element} / Wrap"),
                                attribute,
                                message,
                            )
                        },
                    )?;
                    rest_length = s.rest_length();
                    model.wraps.push(cylinder);
                    Some(model.wraps.len() - 1)
                }
            };
            let mut unit = MuscleUnit {
                name: s.name.clone(),
                f_max: s.f_max,
                l_opt: s.lm * rest_length,
                l_slack: s.lt * rest_length,
                pennation: s.pennation,
                type1_fraction: s.type1_fraction,
                rest_length,
                anchors: a0..model.anchors.len(),
                twin: None,
                wrap,
                reference: MtuParams {
                    f_max: 0.0,
                    l_opt: 0.0,
                    l_slack: 0.0,
                    pennation_height: 0.0,
                },
                touched: 0..0,
                joints: 0..0,
                slots: 0..0,
            };
            unit.reference = unit.params_under(Condition::default());
            model
                .layout_unit(&mut unit)
                .map_err(|m| invalid(s.line, element, "Waypoint", m))?;
            model.units.push(unit);
        }
        for i in 0..model.units.len() {
            model.units[i].twin = skeleton::mirror::twin_name(&model.units[i].name)
                .and_then(|t| model.units.iter().position(|u| u.name == t));
        }
        let n_act = skeleton.nv - root_nv;
        let cliques: Vec<Vec<usize>> = model
            .units
            .iter()
            .map(|u| {
                model.slot_dofs[u.slots.clone()]
                    .iter()
                    .map(|d| d - root_nv)
                    .collect()
            })
            .collect();
        model.pattern = CholeskyPattern::new(n_act, cliques.iter().map(|c| c.as_slice()));
        model.slot_pos = model
            .slot_dofs
            .iter()
            .map(|&d| model.pattern.position(d - root_nv))
            .collect();
        Ok(model)
    }

    /// Finds the force-bearing bodies of a unit, the joints its path spans and
    /// their DoFs (the related DoFs), once, from the tree topology: a joint is
    /// spanned when it lies between two of the unit's bodies, i.e. on the path
    /// from a touched body up to (excluding) their lowest common ancestor.
    fn layout_unit(&mut self, unit: &mut MuscleUnit) -> Result<(), String> {
        let bodies = &self.skeleton.bodies;
        let t0 = self.touched.len();
        let slot_of =
            |touched: &mut Vec<usize>, b: usize| match touched[t0..].iter().position(|&x| x == b) {
                Some(i) => i,
                None => {
                    touched.push(b);
                    touched.len() - 1 - t0
                }
            };
        for a in &self.anchors[unit.anchors.clone()] {
            let s0 = slot_of(&mut self.touched, a.body);
            let s1 = match (self.options.via_point_forces, &a.blend) {
                (ViaPointForces::Blended, Some(b)) => slot_of(&mut self.touched, b.body),
                _ => s0,
            };
            self.anchor_slots.push([s0, s1]);
        }
        if let Some(w) = unit.wrap {
            let s = slot_of(&mut self.touched, self.wraps[w].body);
            self.wrap_slots.push(s);
        }
        let touched = &self.touched[t0..];
        if touched.len() > MAX_TOUCHED_BODIES {
            return Err(format!(
                "the path touches {} bodies, at most {MAX_TOUCHED_BODIES} are supported",
                touched.len()
            ));
        }
        let chain = |mut b: usize| {
            let mut c = vec![b];
            while let Some(p) = bodies[b].parent {
                c.push(p);
                b = p;
            }
            c
        };
        // Lowest common ancestor: the deepest body on every touched body's chain.
        let chains: Vec<Vec<usize>> = touched.iter().map(|&b| chain(b)).collect();
        let lca = chains[0]
            .iter()
            .copied()
            .find(|b| chains.iter().all(|c| c.contains(b)))
            .unwrap_or(0);
        let mut spanned: Vec<(usize, u32)> = Vec::new();
        for (t, c) in chains.iter().enumerate() {
            for &b in c.iter().take_while(|&&b| b != lca) {
                match spanned.iter_mut().find(|(x, _)| *x == b) {
                    Some((_, m)) => *m |= 1 << t,
                    None => spanned.push((b, 1 << t)),
                }
            }
        }
        spanned.retain(|(b, _)| bodies[*b].joint.nv() > 0);
        spanned.sort_by_key(|(b, _)| *b);
        if spanned.is_empty() {
            let names: Vec<&str> = touched.iter().map(|&b| bodies[b].name.as_str()).collect();
            return Err(format!(
                "the path spans no joint with degrees of freedom (force-bearing bodies: {})",
                names.join(", ")
            ));
        }
        let j0 = self.joints.len();
        let s0 = self.slot_dofs.len();
        for (b, mask) in spanned {
            self.joints.push(SpannedJoint {
                body: b,
                mask,
                slot: self.slot_dofs.len(),
            });
            let body = &bodies[b];
            self.slot_dofs
                .extend(body.idx_v..body.idx_v + body.joint.nv());
        }
        unit.touched = t0..self.touched.len();
        unit.joints = j0..self.joints.len();
        unit.slots = s0..self.slot_dofs.len();
        Ok(())
    }

    /// The skeleton this model was built against.
    pub fn skeleton(&self) -> &Model {
        &self.skeleton
    }

    /// The units.
    pub fn units(&self) -> &[MuscleUnit] {
        &self.units
    }

    /// The units' names, in unit order (the names conditions files and manifests use).
    pub fn unit_names(&self) -> Vec<String> {
        self.units.iter().map(|u| u.name.clone()).collect()
    }

    /// Number of units M.
    pub fn len(&self) -> usize {
        self.units.len()
    }

    /// True when the model has no units.
    pub fn is_empty(&self) -> bool {
        self.units.is_empty()
    }

    /// Index of the unit named `name`.
    pub fn unit_index(&self, name: &str) -> Option<usize> {
        self.units.iter().position(|u| u.name == name)
    }

    /// The wrapping cylinders; unit m's is `wraps()[i]` with `units()[m].wrap == Some(i)`.
    pub fn wraps(&self) -> &[WrapCylinder] {
        &self.wraps
    }

    /// All anchors; unit m's are `anchors()[units()[m].anchors.clone()]`.
    pub fn anchors(&self) -> &[Anchor] {
        &self.anchors
    }

    /// The DoF indices (into v, length nv) unit `m` spans, ascending: the rows
    /// of its sparse J^c column.
    pub fn related_dofs(&self, m: usize) -> &[usize] {
        &self.slot_dofs[self.units[m].slots.clone()]
    }

    /// Total number of related DoFs over all units (length of the packed J^c).
    pub fn total_related_dofs(&self) -> usize {
        self.slot_dofs.len()
    }

    /// The settings the model was built with.
    pub fn options(&self) -> &MuscleOptions {
        &self.options
    }

    /// Number of root DoFs (not actuated); actuated DoF k is v-index `root_dofs() + k`.
    pub fn root_dofs(&self) -> usize {
        self.root_nv
    }

    /// Number of actuated DoFs (nv − root DoFs).
    pub fn n_actuated(&self) -> usize {
        self.skeleton.nv - self.root_nv
    }

    /// Where the specs came from.
    pub fn source(&self) -> &str {
        &self.source
    }
}
