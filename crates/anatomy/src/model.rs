//! A loaded musculoskeletal model: the skeleton, the muscle engine's model
//! and each unit's side, anatomical muscle, functions and source.

use crate::error::AnatomyError;
use crate::format::{
    CurvesEntry, FORMAT, GroundContactEntry, ModelFile, MuscleEntry, PhysiologicalLawEntry, Side,
    VERSION, WrapEntry,
};
use crate::functions::Function;
use glam::DVec3;
use muscle_sim::{
    DeGrooteCurves, ElasticTendon, ForceLaw, GaitNetCurves, MuscleModel, MuscleOptions, MuscleSpec,
    PhysiologicalLaw, WaypointSpec, WrapSpec,
};
use skeleton::{ContactParams, Data, Model, model::Solid};
use std::path::{Path, PathBuf};

/// What the file says about one unit beyond its engine parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitInfo {
    /// Side of the body.
    pub side: Side,
    /// The anatomical muscle the unit is a line of.
    pub muscle: String,
    /// Parsed function annotations.
    pub functions: Vec<Function>,
    /// Literature source of the parameters.
    pub source: String,
}

/// A musculoskeletal model ready to simulate.
#[derive(Clone, Debug)]
pub struct Anatomy {
    /// The file it was built from.
    pub file: ModelFile,
    /// The skeleton.
    pub skeleton: Model,
    /// The engine's unit descriptions (world waypoints at the neutral pose, lengths as fractions of L0).
    pub specs: Vec<MuscleSpec>,
    /// The muscle model (GaitNet force law, the file's blend radius).
    pub muscles: MuscleModel,
    /// Per unit, in the order of `muscles`.
    pub units: Vec<UnitInfo>,
    /// The file's ground-contact law (`None`: the simulator's default).
    pub ground_contact: Option<ContactParams>,
}

/// Path of the shipped model, `assets/model.json` in the source checkout
/// (where `write_model` regenerates it; [`Anatomy::shipped`] needs no file).
pub fn shipped_model_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/model.json")
}

/// The shipped model file's text, built into the binaries from
/// `assets/model.json`, so that an installed binary or wheel runs anywhere.
pub const SHIPPED_MODEL_JSON: &str = include_str!("../../../assets/model.json");

impl Anatomy {
    /// Loads a model file.
    pub fn load(path: &Path) -> Result<Anatomy, AnatomyError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| AnatomyError::file(&file, format!("cannot read: {e}")))?;
        Anatomy::parse(&text, &file)
    }

    /// The shipped model ([`SHIPPED_MODEL_JSON`], built in; errors and
    /// reports name it by its checkout path).
    pub fn shipped() -> Result<Anatomy, AnatomyError> {
        Anatomy::parse(
            SHIPPED_MODEL_JSON,
            &shipped_model_path().display().to_string(),
        )
    }

    /// Parses file text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Anatomy, AnatomyError> {
        let mf: ModelFile = serde_json::from_str(text)
            .map_err(|e| AnatomyError::file(file, format!("invalid model file: {e}")))?;
        Anatomy::from_file(mf, file)
    }

    /// Checks a parsed file and builds the skeleton and muscle models.
    pub fn from_file(mf: ModelFile, file: &str) -> Result<Anatomy, AnatomyError> {
        let bad =
            |entry: &str, field: &str, msg: String| AnatomyError::invalid(file, entry, field, msg);
        if mf.format != FORMAT {
            return Err(bad(
                "model",
                "format",
                format!("expected \"{FORMAT}\", got \"{}\"", mf.format),
            ));
        }
        if mf.version != VERSION {
            return Err(bad(
                "model",
                "version",
                format!(
                    "unsupported version {} (this build reads {VERSION})",
                    mf.version
                ),
            ));
        }
        if !(mf.via_point_blend_radius.is_finite() && mf.via_point_blend_radius >= 0.0) {
            return Err(bad(
                "model",
                "via_point_blend_radius",
                format!(
                    "must be finite and ≥ 0 m, got {}",
                    mf.via_point_blend_radius
                ),
            ));
        }
        let law = force_law(&mf).map_err(|(field, msg)| bad("model", &field, msg))?;
        let ground_contact = mf
            .ground_contact
            .as_ref()
            .map(ground_contact)
            .transpose()
            .map_err(|(field, msg)| bad("model", &field, msg))?;
        if !DVec3::from_array(mf.gravity).is_finite() {
            return Err(bad(
                "model",
                "gravity",
                format!("non-finite gravity {:?}", mf.gravity),
            ));
        }
        let skeleton = Model::from_specs(&mf.bodies, DVec3::from_array(mf.gravity), file)?;
        let mut data = Data::new(&skeleton);
        skeleton::forward_kinematics_positions(&skeleton, &mut data, &skeleton.neutral());
        let mut specs = Vec::with_capacity(mf.muscles.len());
        let mut units = Vec::with_capacity(mf.muscles.len());
        for (i, m) in mf.muscles.iter().enumerate() {
            let entry = if m.name.is_empty() {
                format!("muscle #{}", i + 1)
            } else {
                format!("muscle '{}'", m.name)
            };
            if let Some(j) = mf.muscles[..i].iter().position(|o| o.name == m.name) {
                return Err(bad(
                    &entry,
                    "name",
                    format!("duplicate name (also muscle #{})", j + 1),
                ));
            }
            let (spec, info) = check_entry(m, &entry, &skeleton, &data, file)?;
            specs.push(spec);
            units.push(info);
        }
        let muscles = MuscleModel::new(
            &skeleton,
            &specs,
            MuscleOptions {
                law,
                ..muscle_options(&mf)
            },
            file,
        )?;
        for (m, info) in units.iter().enumerate() {
            let related = muscles.related_dofs(m);
            for (k, f) in info.functions.iter().enumerate() {
                let body = skeleton.body_index(&f.body(info.side)).ok_or_else(|| {
                    bad(
                        &format!("muscle '{}'", specs[m].name),
                        &format!("functions[{k}]"),
                        format!(
                            "the skeleton has no body '{}' for \"{}\"",
                            f.body(info.side),
                            f.text()
                        ),
                    )
                })?;
                if !related.contains(&(skeleton.bodies[body].idx_v + f.dof)) {
                    return Err(bad(
                        &format!("muscle '{}'", specs[m].name),
                        &format!("functions[{k}]"),
                        format!("the unit does not cross the joint of \"{}\"", f.text()),
                    ));
                }
            }
        }
        Ok(Anatomy {
            file: mf,
            skeleton,
            specs,
            muscles,
            units,
            ground_contact,
        })
    }

    /// Indices of the leg units: those with a waypoint on a body (not the
    /// root) whose subtree carries contact boxes, i.e. on a leg segment.
    pub fn leg_units(&self) -> Vec<usize> {
        let n = self.skeleton.nbodies();
        let mut has_contact: Vec<bool> = self
            .skeleton
            .bodies
            .iter()
            .map(|b| !b.contact_boxes.is_empty())
            .collect();
        for b in (1..n).rev() {
            if let Some(p) = self.skeleton.bodies[b].parent
                && has_contact[b]
            {
                has_contact[p] = true;
            }
        }
        has_contact[0] = false;
        let leg = |name: &str| {
            self.skeleton
                .body_index(name)
                .is_some_and(|b| has_contact[b])
        };
        (0..self.specs.len())
            .filter(|&m| self.specs[m].waypoints.iter().any(|w| leg(&w.body)))
            .collect()
    }

    /// Standing height at the neutral pose: the vertical extent of all solids and contact boxes, m.
    pub fn height(&self) -> f64 {
        body_extent(&self.skeleton)
    }
}

/// Vertical extent (max y − min y) of the solids and contact boxes at the neutral pose, m.
pub fn body_extent(skeleton: &Model) -> f64 {
    let mut data = Data::new(skeleton);
    skeleton::forward_kinematics_positions(skeleton, &mut data, &skeleton.neutral());
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut add = |y: f64| {
        lo = lo.min(y);
        hi = hi.max(y);
    };
    for (b, body) in skeleton.bodies.iter().enumerate() {
        let pose = &data.pose[b];
        for c in body.contact_boxes.iter().flat_map(|bx| bx.corners()) {
            add(pose.point_to_parent(c).y);
        }
        if let Some((solid, sp)) = &body.solid {
            let centre = pose.point_to_parent(sp.pos);
            let half = match *solid {
                Solid::Box { size } => {
                    let axes = pose.rot * sp.rot;
                    (0..3)
                        .map(|k| (axes.col(k) * size[k] * 0.5).y.abs())
                        .sum::<f64>()
                }
                Solid::Sphere { radius } => radius,
                Solid::Capsule { radius, height } => {
                    radius + 0.5 * height * (pose.rot * sp.rot).col(1).y.abs()
                }
            };
            add(centre.y - half);
            add(centre.y + half);
        }
    }
    hi - lo
}

/// The muscle engine's options for a checked file ([`force_law`]): its law and its blend radius.
pub(crate) fn muscle_options(mf: &ModelFile) -> MuscleOptions {
    let law = force_law(mf).expect("the file was checked at load");
    MuscleOptions {
        law,
        blend_radius: mf.via_point_blend_radius,
        ..MuscleOptions::default()
    }
}

/// The force law a file names: the physiological law with its constants
/// (`physiological_law`), else the GaitNet-compatible law with the file's
/// curves (GaitNet's when it names none). An error names the field and the value.
pub fn force_law(mf: &ModelFile) -> Result<ForceLaw, (String, String)> {
    match (&mf.force_length_curves, &mf.physiological_law) {
        (Some(_), Some(_)) => Err((
            "physiological_law".into(),
            "a file names one force law: it has both force_length_curves and physiological_law"
                .into(),
        )),
        (_, Some(p)) => physiological_law(p),
        (Some(c), None) => gaitnet_law(c),
        (None, None) => Ok(ForceLaw::GaitNet(GaitNetCurves::default())),
    }
}

/// The GaitNet-compatible law of a file's `force_length_curves` entry; an error names the field and the value.
pub fn gaitnet_law(c: &CurvesEntry) -> Result<ForceLaw, (String, String)> {
    let f = |name: &str| format!("force_length_curves.{name}");
    positive(f("active_width"), c.active_width)?;
    positive(f("passive_shape"), c.passive_shape)?;
    positive(f("passive_strain_at_f_max"), c.passive_strain_at_f_max)?;
    beyond_one(f("passive_cap_beyond"), c.passive_cap_beyond)?;
    Ok(ForceLaw::GaitNet(GaitNetCurves {
        gamma: c.active_width,
        k_pe: c.passive_shape,
        e_mo: c.passive_strain_at_f_max,
        passive_cap_beyond: c.passive_cap_beyond,
    }))
}

/// The physiological law of a file's `physiological_law` entry; an error names the field and the value.
pub fn physiological_law(p: &PhysiologicalLawEntry) -> Result<ForceLaw, (String, String)> {
    let f = |name: &str| format!("physiological_law.{name}");
    positive(f("passive_shape"), p.passive_shape)?;
    positive(f("passive_strain_at_f_max"), p.passive_strain_at_f_max)?;
    beyond_one(f("passive_cap_beyond"), p.passive_cap_beyond)?;
    positive(f("max_contraction_velocity"), p.max_contraction_velocity)?;
    let tendon = match &p.elastic_tendon {
        None => None,
        Some(t) => {
            positive(f("elastic_tendon.stiffness"), t.stiffness)?;
            if !(t.rigid_below_fibre_lengths.is_finite() && t.rigid_below_fibre_lengths >= 0.0) {
                return Err((
                    f("elastic_tendon.rigid_below_fibre_lengths"),
                    format!(
                        "must be finite and ≥ 0, got {}",
                        t.rigid_below_fibre_lengths
                    ),
                ));
            }
            Some(ElasticTendon {
                stiffness: t.stiffness,
                rigid_below: t.rigid_below_fibre_lengths,
            })
        }
    };
    Ok(ForceLaw::Physiological(PhysiologicalLaw {
        curves: DeGrooteCurves {
            k_pe: p.passive_shape,
            e0: p.passive_strain_at_f_max,
            passive_cap_beyond: p.passive_cap_beyond,
        },
        max_contraction_velocity: p.max_contraction_velocity,
        tendon,
    }))
}

/// The contact law of a file's `ground_contact` entry; an error names the field and the value.
pub fn ground_contact(g: &GroundContactEntry) -> Result<ContactParams, (String, String)> {
    let f = |name: &str| format!("ground_contact.{name}");
    positive(f("stiffness_n_per_m"), g.stiffness_n_per_m)?;
    positive(
        f("tangential_stiffness_n_per_m"),
        g.tangential_stiffness_n_per_m,
    )?;
    for (name, v) in [
        ("damping_n_s_per_m", g.damping_n_s_per_m),
        ("friction", g.friction),
        (
            "tangential_damping_n_s_per_m",
            g.tangential_damping_n_s_per_m,
        ),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err((f(name), format!("must be finite and ≥ 0, got {v}")));
        }
    }
    Ok(ContactParams {
        stiffness: g.stiffness_n_per_m,
        damping: g.damping_n_s_per_m,
        friction: g.friction,
        tangential_stiffness: g.tangential_stiffness_n_per_m,
        tangential_damping: g.tangential_damping_n_s_per_m,
    })
}

fn positive(field: String, v: f64) -> Result<(), (String, String)> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((field, format!("must be positive and finite, got {v}")))
    }
}

fn beyond_one(field: String, v: f64) -> Result<(), (String, String)> {
    if v.is_nan() || v <= 1.0 {
        Err((
            field,
            format!("must exceed 1 (a normalised fibre length), got {v}"),
        ))
    } else {
        Ok(())
    }
}

fn check_entry(
    m: &MuscleEntry,
    entry: &str,
    skeleton: &Model,
    data: &Data,
    file: &str,
) -> Result<(MuscleSpec, UnitInfo), AnatomyError> {
    let bad = |field: &str, msg: String| AnatomyError::invalid(file, entry, field, msg);
    if m.name.is_empty() {
        return Err(bad("name", "empty name".into()));
    }
    let implied = Side::of_name(&m.name);
    if implied != m.side {
        return Err(bad(
            "side",
            format!(
                "{:?} disagrees with the name, which implies {:?}",
                m.side, implied
            ),
        ));
    }
    let positive = |v: f64, field: &str| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(bad(field, format!("must be positive and finite, got {v}")))
        }
    };
    positive(m.f_max_n, "f_max_n")?;
    positive(m.optimal_fibre_length_m, "optimal_fibre_length_m")?;
    if !(m.tendon_slack_length_m.is_finite() && m.tendon_slack_length_m >= 0.0) {
        return Err(bad(
            "tendon_slack_length_m",
            format!("must be finite and ≥ 0, got {}", m.tendon_slack_length_m),
        ));
    }
    if !(m.pennation_rad >= 0.0 && m.pennation_rad < std::f64::consts::FRAC_PI_2) {
        return Err(bad(
            "pennation_rad",
            format!("must be in [0, π/2), got {}", m.pennation_rad),
        ));
    }
    if !(0.0..=1.0).contains(&m.type1_fraction) {
        return Err(bad(
            "type1_fraction",
            format!("must be in [0, 1], got {}", m.type1_fraction),
        ));
    }
    let functions = m
        .functions
        .iter()
        .enumerate()
        .map(|(k, f)| {
            Function::parse(f).map_err(|e| bad(&format!("functions[{k}]"), e.to_string()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if m.waypoints.len() < 2 {
        return Err(bad(
            "waypoints",
            format!(
                "a unit needs at least 2 waypoints, got {}",
                m.waypoints.len()
            ),
        ));
    }
    let mut waypoints: Vec<WaypointSpec> = Vec::with_capacity(m.waypoints.len());
    let mut rest_length = 0.0;
    for (k, w) in m.waypoints.iter().enumerate() {
        let b = skeleton.body_index(&w.body).ok_or_else(|| {
            bad(
                &format!("waypoints[{k}].body"),
                format!("unknown body '{}'", w.body),
            )
        })?;
        let local = DVec3::from_array(w.point);
        if !local.is_finite() {
            return Err(bad(
                &format!("waypoints[{k}].point"),
                format!("non-finite point {:?}", w.point),
            ));
        }
        let world = data.pose[b].point_to_parent(local);
        if let Some(prev) = waypoints.last() {
            let d = (world - prev.position).length();
            if d < 1e-6 {
                return Err(bad(
                    &format!("waypoints[{k}].point"),
                    format!(
                        "coincides with waypoint {} at the neutral pose ({d:.2e} m apart)",
                        k - 1
                    ),
                ));
            }
            rest_length += d;
        }
        waypoints.push(WaypointSpec {
            body: w.body.clone(),
            position: world,
            line: None,
        });
    }
    let wrap = m
        .wrap
        .as_ref()
        .map(|w| check_wrap(w, &bad, skeleton, data, m.waypoints.len()))
        .transpose()?;
    let mut spec = MuscleSpec {
        name: m.name.clone(),
        f_max: m.f_max_n,
        lm: m.optimal_fibre_length_m / rest_length,
        lt: m.tendon_slack_length_m / rest_length,
        pennation: m.pennation_rad,
        type1_fraction: m.type1_fraction,
        waypoints,
        wrap,
        line: None,
    };
    if spec.wrap.is_some() {
        let rest_length = spec.rest_length();
        spec.lm = m.optimal_fibre_length_m / rest_length;
        spec.lt = m.tendon_slack_length_m / rest_length;
    }
    Ok((
        spec,
        UnitInfo {
            side: m.side,
            muscle: m.muscle.clone(),
            functions,
            source: m.source.clone(),
        },
    ))
}

/// Checks a unit's `wrap` entry and gives the engine's description (world
/// coordinates at the neutral pose); an error names the field and the value.
fn check_wrap(
    w: &WrapEntry,
    bad: &dyn Fn(&str, String) -> AnatomyError,
    skeleton: &Model,
    data: &Data,
    n_waypoints: usize,
) -> Result<WrapSpec, AnatomyError> {
    let b = skeleton
        .body_index(&w.body)
        .ok_or_else(|| bad("wrap.body", format!("unknown body '{}'", w.body)))?;
    let finite = |field: &str, v: [f64; 3]| {
        if DVec3::from_array(v).is_finite() {
            Ok(DVec3::from_array(v))
        } else {
            Err(bad(field, format!("non-finite {v:?}")))
        }
    };
    let centre = finite("wrap.centre", w.centre)?;
    let axis = finite("wrap.axis", w.axis)?;
    let side = finite("wrap.side", w.side)?;
    if axis.length() < 1e-9 {
        return Err(bad(
            "wrap.axis",
            format!("must be non-zero, got {:?}", w.axis),
        ));
    }
    if !(w.radius.is_finite() && w.radius > 0.0) {
        return Err(bad(
            "wrap.radius",
            format!("must be positive and finite, got {}", w.radius),
        ));
    }
    if w.after_waypoint + 1 >= n_waypoints {
        return Err(bad(
            "wrap.after_waypoint",
            format!(
                "{} leaves no next waypoint (the unit has {n_waypoints})",
                w.after_waypoint
            ),
        ));
    }
    let a = axis.normalize();
    if (side - a * side.dot(a)).length() < 1e-6 * side.length().max(1e-300) {
        return Err(bad(
            "wrap.side",
            format!("{:?} must point across the axis {:?}", w.side, w.axis),
        ));
    }
    let pose = &data.pose[b];
    Ok(WrapSpec {
        body: w.body.clone(),
        centre: pose.point_to_parent(centre),
        axis: pose.rot * axis,
        radius: w.radius,
        after_waypoint: w.after_waypoint,
        side: pose.rot * side,
        line: None,
    })
}
