//! The generator of the shipped model (`assets/model.json`) from readable
//! landmark tables, one module per region.
//!
//! Each table row is one musculotendon line of the **right** side: a name,
//! the anatomical muscle, the literature source of its parameters, f_max
//! (N, per line: a muscle split into k lines gets 1/k of the source's force
//! unless the source itself gives the lines), the source's optimal fibre
//! length (m, for the source's subject), pennation (deg), slow-twitch fibre
//! fraction, its functions, and its path as body-local landmark points.
//!
//! **Landmark coordinates** are `(lat, up, fwd)` in metres in the link frame
//! of the named body, whose origin is the body's joint centre (for the pelvis:
//! the root origin between the hip joints, 5.1 cm above them) and whose axes
//! are world-aligned at the neutral pose: `lat` lateral (away from the
//! midline), `up` superior, `fwd` anterior. The right side's link x is −lat;
//! the left side mirrors (x = +lat), so left/right symmetry is exact. The
//! points were authored for the built-in humanoid's bone geometry
//! (`skeleton::builtin`) from anatomical landmarks (descriptions in each table).
//!
//! **Lengths.** The source's optimal fibre length is scaled by the ratio of
//! statures (168.7 cm / the source subject's); f_max is the source's, for the leg
//! units then calibrated to dynamometry ([`strength`]). A
//! rigid-tendon model is very sensitive to the tendon slack length, and a
//! source's slack length belongs to its own path geometry, so ours is fitted
//! to our paths.
//!
//! *Leg units* (a path point on a femur, tibia, foot or toe) by
//! [`fit_tendon_slack_length`]: the path-length range covers standing and the
//! normative gait cycle ([`crate::gait_cycle`], 100 samples), plus, for each
//! DoF the cycle does not move (toes, ankle inversion/eversion), its
//! [`functional_range`] moved alone from the neutral pose (excursions
//! added). The slack length puts the law's normalised fibre length (for
//! the shipped [`physiological_law`] the fibre's balance with its elastic
//! tendon, with pennation; for [`rigid_tendon_law`] `l̃ = (L − l_s) / l_opt`)
//! inside [`FIBRE_BAND`], less [`FIT_MARGIN`] at either end: at most its top
//! everywhere at rest (passive force), at least its bottom at full
//! activation wherever the unit is active (the file's EMG windows;
//! everywhere for a unit without one). Within that the
//! range is centred on [`PREFERRED_CENTRE`] when the excursion allows, with
//! its top at most [`PREFERRED_MAX`] while the bottom stays in the band,
//! most lower-limb fibres working on the ascending limb and plateau in
//! walking (Arnold & Delp 2011, Phil Trans R Soc B 366:1530–1539); where the
//! path is too short for that, the tendon slack length is 0. A unit that
//! cannot be placed so is an error naming it: nothing is floored or rescaled.
//!
//! *Trunk, neck and arm units* keep the neutral-pose rule: over the
//! functional ranges of the joints they cross (each DoF moved alone, the
//! largest lengthenings `ΔL` added) the fibre is at most [`MAX_FIBRE_LENGTH`]
//! optimal lengths, `l̃₀ = min(1, 1.1 − ΔL / l_opt)` at standing, floored at
//! [`MIN_NEUTRAL_FIBRE_LENGTH`]; `l_s = L0 − l̃₀ l_opt cos α`, and where that
//! would leave less than [`MIN_TENDON_FRACTION`] of `L0` for the tendon,
//! `l_s = 0.05 L0` and `l_opt = 0.95 L0 / (l̃₀ cos α)`.
//!
//! Parameter values were transcribed from the cited tables and rounded; a
//! muscle the sources split differently was re-split with its force divided
//! evenly (noted per table).

pub mod angles;
mod ankle_foot;
mod arm;
pub mod body;
mod hip;
mod knee;
mod neck;
mod shoulder;
pub mod strength;
mod trunk;

use crate::BuilderError;
use crate::gait_cycle::GaitCycle;
use anatomy::analysis::single_dof_pose;
use anatomy::format::{
    CurvesEntry, ElasticTendonEntry, FORMAT, ModelFile, MuscleEntry, PhysiologicalLawEntry, Side,
    VERSION, WaypointEntry, WrapEntry,
};
use glam::DVec3;
use muscle_sim::{
    ForceLaw, MtuParams, MuscleData, MuscleModel, MuscleOptions, MuscleSpec, PhysiologicalLaw,
    WaypointSpec,
};
use skeleton::{Data, Model, builtin};

/// A literature source of muscle parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Source {
    /// The citation.
    pub citation: &'static str,
    /// Stature of the source's model subject, m (for length scaling).
    pub stature: f64,
}

/// OpenSim's gait2392 lower limb as distributed, for the leg muscles
/// [`RAJAGOPAL_LAI`] lacks (pectineus, the gemelli, quadratus femoris,
/// peroneus tertius) and for rectus femoris, whose 7.6 cm fibres there
/// (Ward et al. 2009) cannot be placed in the fibre band over the gait
/// cycle: with the tendon that keeps them at most 1.27 l_opt at rest they
/// reach 0.51 l_opt at full activation while active, below the fit's
/// 0.53 ([`fit_tendon_slack_length`] rejects them); gait2392's 11.4 cm
/// can be placed. gait2392
/// derives from Delp et al. 1990 but revised the shank muscles and rectus
/// femoris: the values here are the distributed file's, not the 1990
/// tables'. Its subject: 1.80 m, 75.2 kg.
pub const GAIT2392: Source = Source {
    citation: "OpenSim gait2392 as distributed (opensim-models, Models/Gait2392_Simbody/gait2392_simbody.osim: max_isometric_force, optimal_fiber_length, pennation_angle; after Delp et al. 1990, IEEE Trans Biomed Eng 37:757-767)",
    stature: 1.80,
};
/// Rajagopal et al. 2016's full-body model as revised by Lai et al. 2017,
/// as distributed: the parameter set every hip, knee and shank row it has
/// takes its f_max, l_opt and pennation from, one model throughout.
/// Rajagopal's optimal fibre lengths and pennation come from Ward et al.
/// 2009's 21 cadavers and its forces from Handsfield et al. 2014's MRI
/// muscle volumes. Lai et al. changed the optimal fibre lengths of the
/// vasti (9.7–9.9 → 11.0–11.7 cm), gastrocnemii, semimembranosus, gluteus
/// medius and minimus and tensor fasciae latae, with other tendon slack
/// lengths, so that the model reaches the deep hip and knee flexion of
/// running and pedalling without the excessive passive forces that made
/// the original co-activate antagonists. The file's later changes (Uhlrich
/// et al. 2022: passive curves, abductor paths) concern nothing taken here
/// (paths and curves are this project's own). Its
/// subject: 1.70 m, 75.3 kg.
pub const RAJAGOPAL_LAI: Source = Source {
    citation: "Rajagopal et al. 2016, IEEE Trans Biomed Eng 63:2068-2079, with Lai et al. 2017, Ann Biomed Eng 45:2762-2774 (opensim-models, Models/Rajagopal/RajagopalLaiUhlrich2023.osim: max_isometric_force, optimal_fiber_length, pennation_angle_at_optimal)",
    stature: 1.70,
};
/// Arnold et al. 2010 lower limb.
pub const ARNOLD2010: Source = Source {
    citation: "Arnold et al. 2010, Ann Biomed Eng 38(2):269-279",
    stature: 1.70,
};
/// Horsman et al. 2007 (Twente Lower Extremity Model), for the small hip rotators absent from Delp 1990.
pub const HORSMAN2007: Source = Source {
    citation: "Horsman et al. 2007, Clin Biomech 22(2):239-247 (TLEM, PCSA x 61 N/cm2)",
    stature: 1.74,
};
/// Christophy et al. 2012 lumbar spine.
pub const CHRISTOPHY2012: Source = Source {
    citation: "Christophy et al. 2012, Biomech Model Mechanobiol 11:19-34 (fascicles lumped)",
    stature: 1.75,
};
/// Anderson & Pandy 1999 lumped back and abdominal muscles (gait2392 torso).
pub const ANDERSON1999: Source = Source {
    citation: "Anderson & Pandy 1999, Comput Methods Biomech Biomed Eng 2:201-231 (gait2392 torso)",
    stature: 1.80,
};
/// Vasavada, Li & Delp 1998 neck.
pub const VASAVADA1998: Source = Source {
    citation: "Vasavada, Li & Delp 1998, Spine 23(4):412-422",
    stature: 1.75,
};
/// Garner & Pandy 2001 shoulder girdle.
pub const GARNER2001: Source = Source {
    citation: "Garner & Pandy 2001, Comput Methods Biomech Biomed Eng 4(2):93-126",
    stature: 1.80,
};
/// Holzbaur, Murray & Delp 2005 upper limb.
pub const HOLZBAUR2005: Source = Source {
    citation: "Holzbaur, Murray & Delp 2005, Ann Biomed Eng 33(6):829-840",
    stature: 1.75,
};

/// A landmark: a body (without side suffix) and `(lat, up, fwd)` in its link frame, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct P(pub &'static str, pub f64, pub f64, pub f64);

/// A wrapping cylinder of a row: fixed on a body (without side suffix),
/// centre `(lat, up, fwd)` and axis direction in its link frame, radius (m),
/// the segment it wraps (from path point `after`, 0-based, to the next) and
/// the side the path passes it at the neutral pose (a direction).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrap {
    /// Body without side suffix.
    pub body: &'static str,
    /// A point of the axis, `(lat, up, fwd)`, m.
    pub centre: (f64, f64, f64),
    /// Axis direction, `(lat, up, fwd)`.
    pub axis: (f64, f64, f64),
    /// Radius, m.
    pub radius: f64,
    /// The wrapped segment starts at this path point.
    pub after: usize,
    /// The side the path passes, `(lat, up, fwd)`.
    pub side: (f64, f64, f64),
}

/// One table row: a right-side musculotendon line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Unit name without side prefix.
    pub name: &'static str,
    /// Anatomical muscle.
    pub muscle: &'static str,
    /// Parameter source.
    pub source: Source,
    /// Maximal isometric force of this line, N.
    pub f_max: f64,
    /// Optimal fibre length for the source's subject, m.
    pub l_opt: f64,
    /// Pennation at optimal fibre length, deg.
    pub pennation_deg: f64,
    /// Slow-twitch fibre fraction (Johnson et al. 1973, J Neurol Sci 18:111-129, where reported; else 0.5).
    pub type1: f64,
    /// Function annotations.
    pub functions: &'static [&'static str],
    /// Origin, via points, insertion.
    pub path: &'static [P],
    /// A wrapping cylinder, if any ([`Row::wrapped`]).
    pub wrap: Option<Wrap>,
}

impl Row {
    /// The row with its path wrapping over `wrap`.
    pub(crate) const fn wrapped(self, wrap: Wrap) -> Row {
        Row {
            wrap: Some(wrap),
            ..self
        }
    }
}

/// Shorthand for a row.
#[allow(clippy::too_many_arguments)]
pub(crate) const fn row(
    name: &'static str,
    muscle: &'static str,
    source: Source,
    f_max: f64,
    l_opt: f64,
    pennation_deg: f64,
    type1: f64,
    functions: &'static [&'static str],
    path: &'static [P],
) -> Row {
    Row {
        name,
        muscle,
        source,
        f_max,
        l_opt,
        pennation_deg,
        type1,
        functions,
        path,
        wrap: None,
    }
}

/// Every table, in the order the units appear in the file.
pub fn rows() -> Vec<Row> {
    [
        hip::ROWS,
        knee::ROWS,
        ankle_foot::ROWS,
        trunk::ROWS,
        neck::ROWS,
        shoulder::ROWS,
        arm::ROWS,
    ]
    .concat()
}

/// The band of normalised fibre lengths a unit must stay in over standing
/// and the normative gait cycle (about 0.5–1.3 optimal lengths: the range
/// over which fibres of walking humans operate; Arnold & Delp 2011).
pub const FIBRE_BAND: (f64, f64) = (0.5, 1.3);
/// Margin the fit keeps inside [`FIBRE_BAND`], optimal fibre lengths: the
/// musculature retargeting of a scaled body (`anatomy::retarget`, a line fit
/// over the reference gait) moves the extremes of the leg units' ranges by
/// up to 0.01 l_opt at the bounds of the body parameters (0.526–1.194
/// against 0.530–1.185 unscaled; tests/scaling.rs; 0.026 on the rigid-tendon
/// model shipped earlier).
pub const FIT_MARGIN: f64 = 0.03;
/// Preferred centre of a unit's fibre-length range.
pub const PREFERRED_CENTRE: f64 = 0.95;
/// Preferred top of a unit's fibre-length range: the end of the active
/// plateau (no passive force below it), so that a unit works on the ascending
/// limb and plateau (Arnold & Delp 2011) and its isometric torque peaks where
/// the muscle is long, as in dynamometry.
pub const PREFERRED_MAX: f64 = 1.0;

/// Trunk, neck and arm units: largest normalised fibre length over the functional ranges.
pub const MAX_FIBRE_LENGTH: f64 = 1.1;
/// Trunk, neck and arm units: smallest normalised fibre length at the neutral pose.
pub const MIN_NEUTRAL_FIBRE_LENGTH: f64 = 0.5;
/// Trunk, neck and arm units: smallest tendon slack length as a fraction of the neutral path length.
pub const MIN_TENDON_FRACTION: f64 = 0.05;

/// The force law a generated model file names.
#[derive(Clone, Debug, PartialEq)]
pub enum GeneratedLaw {
    /// The GaitNet-compatible law with these curves (rigid tendons).
    GaitNet(CurvesEntry),
    /// The physiological law with these constants.
    Physiological(PhysiologicalLawEntry),
}

/// The shipped model's law: [`physiological_law`].
pub fn shipped_law() -> GeneratedLaw {
    physiological_law()
}

/// The physiological law: De Groote et al. 2016's curves (active
/// force–length, force–velocity with v_max = 10 l_opt/s, passive k = 4,
/// strain 0.6 at f_max), capped beyond 1.5 l_opt like [`gaitnet_curves`],
/// with their elastic tendon (k_T = 35) wherever the tendon is at least as
/// long as the fibre ([`muscle_sim::tendon`]).
pub fn physiological_law() -> GeneratedLaw {
    GeneratedLaw::Physiological(PhysiologicalLawEntry {
        passive_shape: 4.0,
        passive_strain_at_f_max: 0.6,
        passive_cap_beyond: 1.5,
        max_contraction_velocity: 10.0,
        elastic_tendon: Some(ElasticTendonEntry {
            stiffness: 35.0,
            rigid_below_fibre_lengths: 1.0,
        }),
    })
}

/// The rigid-tendon variant: the GaitNet-compatible law with
/// [`gaitnet_curves`] (the model the policies before the physiological law
/// were trained on; `write_model -- --rigid-tendons PATH`).
pub fn rigid_tendon_law() -> GeneratedLaw {
    GeneratedLaw::GaitNet(gaitnet_curves())
}

/// The curves of the rigid-tendon variant's GaitNet-compatible law: the GaitNet
/// active Gaussian (γ = 0.45); the passive curve of Thelen 2003 (J Biomech
/// Eng 125:70-77, young adults: k = 4, strain 0.6 at f_max, the same as De
/// Groote et al. 2016 and MASS) instead of GaitNet's k = 5.5 / 0.3, which is
/// f_max at 1.3 l_opt; capped beyond 1.5 l_opt, the end of the fibres'
/// working range, at 0.5 f_max, so that extreme poses give bounded forces
/// (the skeleton's joint-limit springs resist beyond the range of motion).
pub fn gaitnet_curves() -> CurvesEntry {
    CurvesEntry {
        active_width: 0.45,
        passive_shape: 4.0,
        passive_strain_at_f_max: 0.6,
        passive_cap_beyond: 1.5,
    }
}

/// The tendon slack length (m) of a leg unit with optimal fibre length
/// `l_opt` (m) whose path is at most `l_hi` long (m) anywhere and at least
/// `l_lo_active` while it is active, by the rule of the module docs, with the
/// normalised fibre lengths it gives there (the shortest while active at full
/// activation, the longest at rest); an error when no slack length keeps them
/// in [`FIBRE_BAND`]. `fibre(l_s, L)` is the law's normalised fibre length
/// at path length `L` with slack length `l_s`, at rest and at full activation
/// (the same with a rigid tendon), longer for a longer path and a shorter
/// tendon. The preferred range is placed on the fibre length at activation
/// `fit_activation` ∈ [0, 1], `rest + a (full − rest)` (the law's
/// interpolation; [`angles`] chooses it).
pub fn fit_tendon_slack_length(
    l_lo_active: f64,
    l_hi: f64,
    l_opt: f64,
    fit_activation: f64,
    fibre: impl Fn(f64, f64) -> (f64, f64),
) -> Result<(f64, (f64, f64)), BuilderError> {
    let (lo, hi) = (FIBRE_BAND.0 + FIT_MARGIN, FIBRE_BAND.1 - FIT_MARGIN);
    // The preferred top of the range at full activation for an excursion `e` (optimal lengths).
    let preferred_top = |e: f64| {
        if e <= 2.0 * (PREFERRED_MAX - PREFERRED_CENTRE) {
            PREFERRED_CENTRE + 0.5 * e
        } else if e <= PREFERRED_MAX - lo {
            PREFERRED_MAX
        } else {
            lo + e
        }
    };
    let full = |l_s: f64, l: f64| fibre(l_s, l).1;
    let placed = |l_s: f64, l: f64| {
        let (rest, full) = fibre(l_s, l);
        rest + fit_activation * (full - rest)
    };
    let excess = |l_s: f64| {
        let top = placed(l_s, l_hi);
        top - preferred_top(top - placed(l_s, l_lo_active))
    };
    // The slack length where `f(l_s)` changes sign, f falling as the tendon lengthens.
    let root = |f: &dyn Fn(f64) -> f64, mut a: f64| {
        let mut b = l_hi;
        for _ in 0..200 {
            let mid = 0.5 * (a + b);
            if f(mid) > 0.0 {
                a = mid
            } else {
                b = mid
            }
            if b - a < 1e-15 {
                break;
            }
        }
        0.5 * (a + b)
    };
    // The top where the rule prefers it; 0 when the path is too short for that.
    let mut l_s = if excess(0.0) > 0.0 {
        root(&excess, 0.0)
    } else {
        0.0
    };
    // Within the band wherever that placement leaves it: at full activation
    // at least its bottom while active (a shorter tendon where not), at rest
    // at most its top (a longer tendon where not; an elastic tendon lets the
    // fibre lengthen at rest).
    let active_shortfall = |l_s: f64| full(l_s, l_lo_active) - lo;
    if active_shortfall(l_s) < 0.0 && active_shortfall(0.0) > 0.0 {
        l_s = root(&active_shortfall, 0.0);
    }
    let rest_excess = |l_s: f64| fibre(l_s, l_hi).0 - hi;
    if rest_excess(l_s) > 0.0 {
        l_s = root(&rest_excess, l_s);
    }
    let (top, bottom) = (full(l_s, l_hi), full(l_s, l_lo_active));
    let e = placed(l_s, l_hi) - placed(l_s, l_lo_active);
    const EPS: f64 = 1e-9;
    if preferred_top(e) > hi + EPS {
        return Err(BuilderError::Excursion {
            excursion_mm: (l_hi - l_lo_active) * 1e3,
            excursion: e,
            l_opt_mm: l_opt * 1e3,
            lo,
            hi,
        });
    }
    if bottom < lo - EPS {
        return Err(BuilderError::PathTooShort {
            longest_mm: l_hi * 1e3,
            longest: top,
            shortest: bottom,
        });
    }
    let rest_top = fibre(l_s, l_hi).0;
    Ok((l_s, (bottom, rest_top)))
}

/// The neutral-pose rule of trunk, neck and arm units (module docs): `(l_opt, l_s)`, m.
fn neutral_rule(l0: f64, stretch: f64, l_opt: f64, pennation: f64) -> (f64, f64) {
    let neutral = (MAX_FIBRE_LENGTH - stretch / l_opt).clamp(MIN_NEUTRAL_FIBRE_LENGTH, 1.0);
    let l_slack = l0 - neutral * l_opt * pennation.cos();
    if l_slack < MIN_TENDON_FRACTION * l0 {
        let l_slack = MIN_TENDON_FRACTION * l0;
        ((l0 - l_slack) / (neutral * pennation.cos()), l_slack)
    } else {
        (l_opt, l_slack)
    }
}

/// Whether a table row is a leg unit (a path point on a femur, tibia, foot or toe).
fn is_leg_row(r: &Row) -> bool {
    r.path
        .iter()
        .any(|p| matches!(p.0, "Femur" | "Tibia" | "Talus" | "FootThumb" | "FootPinky"))
}

/// Normative gait range of DoF `dof` of the joint of body `base` (no side
/// suffix), for the right side, rad: (lower, upper). Hip 35° flexion to 15°
/// extension, knee 0–65°, ankle 15° dorsi- to 20° plantarflexion, toes 30°
/// extension to 10° flexion (Perry & Burnfield 2010, Gait Analysis, 2nd ed.,
/// ch. 4–7, with ~5° margins); hip and ankle frontal/transverse ±10°; trunk,
/// neck and head ±10°; shoulder ±30° flexion/extension, ±15° rotation, 20°
/// abduction to 6° adduction; elbow 0–60°; wrist ±15°; shoulder girdle ±6°.
pub fn functional_range(base: &str, dof: usize) -> (f64, f64) {
    let d = |x: f64| x.to_radians();
    match (base, dof) {
        ("Femur", 0) => (d(-35.0), d(15.0)),
        ("Femur", _) => (d(-10.0), d(10.0)),
        ("Tibia", _) => (0.0, d(65.0)),
        ("Talus", 0) => (d(-15.0), d(20.0)),
        ("Talus", _) => (d(-10.0), d(10.0)),
        ("FootThumb" | "FootPinky", _) => (d(-30.0), d(10.0)),
        ("Arm", 0) => (d(-30.0), d(30.0)),
        ("Arm", 1) => (d(-15.0), d(15.0)),
        ("Arm", _) => (d(-20.0), d(6.0)),
        ("ForeArm", _) => (0.0, d(60.0)),
        ("Hand", _) => (d(-15.0), d(15.0)),
        ("Shoulder", _) => (d(-6.0), d(6.0)),
        _ => (d(-10.0), d(10.0)),
    }
}

/// The body name without its side suffix.
pub fn base_name(name: &str) -> &str {
    name.strip_suffix('R')
        .or_else(|| name.strip_suffix('L'))
        .filter(|b| !b.is_empty() && b.ends_with(|c: char| c.is_ascii_lowercase()))
        .unwrap_or(name)
}

fn sided(skel: &Model, base: &str, side: Side) -> String {
    let suffixed = format!("{base}{}", if side == Side::Left { 'L' } else { 'R' });
    if skel.body_index(&suffixed).is_some() {
        suffixed
    } else {
        base.to_string()
    }
}

fn waypoints(skel: &Model, r: &Row, side: Side) -> Vec<WaypointEntry> {
    let s = if side == Side::Left { 1.0 } else { -1.0 };
    r.path
        .iter()
        .map(|p| WaypointEntry {
            body: sided(skel, p.0, side),
            point: [s * p.1, p.2, p.3],
        })
        .collect()
}

/// The file's wrap entry of a row on `side` (x = −lat on the right, +lat on the left).
fn wrap_entry(skel: &Model, r: &Row, side: Side) -> Option<WrapEntry> {
    let s = if side == Side::Left { 1.0 } else { -1.0 };
    let v = |(lat, up, fwd): (f64, f64, f64)| [s * lat, up, fwd];
    r.wrap.map(|w| WrapEntry {
        body: sided(skel, w.body, side),
        centre: v(w.centre),
        axis: v(w.axis),
        radius: w.radius,
        after_waypoint: w.after,
        side: v(w.side),
    })
}

/// The engine's wrap of a row's right-side unit (world coordinates at the neutral pose).
fn wrap_spec(skel: &Model, data: &Data, r: &Row) -> Option<muscle_sim::WrapSpec> {
    wrap_entry(skel, r, Side::Right).map(|w| {
        let b = skel
            .body_index(&w.body)
            .unwrap_or_else(|| panic!("table row '{}': unknown body '{}'", r.name, w.body));
        let pose = &data.pose[b];
        muscle_sim::WrapSpec {
            body: w.body,
            centre: pose.point_to_parent(DVec3::from_array(w.centre)),
            axis: pose.rot * DVec3::from_array(w.axis),
            radius: w.radius,
            after_waypoint: w.after_waypoint,
            side: pose.rot * DVec3::from_array(w.side),
            line: None,
        }
    })
}

fn round(x: f64, unit: f64) -> f64 {
    (x / unit).round() * unit
}

/// A fitted tendon slack length rounded to 0.01 mm. Where `law` makes long
/// tendons elastic ([`muscle_sim::tendon::ElasticTendon::is_rigid_for`]) the
/// fibre length jumps at the class boundary, and a fit can end on it; such a
/// unit takes the rigid side, at least 0.01 mm from the boundary, so that
/// neither the rounding nor a retargeting's rounding errors change its class.
fn round_slack_length(law: &ForceLaw, l_opt: f64, l_slack: f64, pennation: f64) -> f64 {
    let rigid = |l_s: f64| match law {
        ForceLaw::Physiological(PhysiologicalLaw {
            tendon: Some(t), ..
        }) => t.is_rigid_for(&MtuParams::new(1.0, l_opt, l_s, pennation)),
        _ => true,
    };
    let nearest = round(l_slack, 1e-5);
    if rigid(nearest - 1e-5) && !rigid(nearest) {
        nearest - 1e-5
    } else {
        nearest
    }
}

/// The (body, DoF within its joint) of every velocity index.
fn dof_owner(skel: &Model) -> Vec<(usize, usize)> {
    let mut out = vec![(0, 0); skel.nv];
    for (b, body) in skel.bodies.iter().enumerate() {
        for k in 0..body.joint.nv() {
            out[body.idx_v + k] = (b, k);
        }
    }
    out
}

/// Whether DoF `dof` of body `base` (no side suffix) is moved by the gait cycle.
fn moved_by_gait_cycle(base: &str, dof: usize) -> bool {
    matches!((base, dof), ("Femur", _) | ("Tibia", _) | ("Talus", 0))
}

/// Generates the shipped model ([`shipped_law`]); an error lists every unit
/// whose fibre lengths cannot be placed in [`FIBRE_BAND`].
pub fn generate() -> Result<ModelFile, BuilderError> {
    generate_with(&shipped_law())
}

/// Generates the model with the force law `law` (tendon slack lengths fitted
/// with that law's fibre lengths, strength calibrated with its torques).
pub fn generate_with(law: &GeneratedLaw) -> Result<ModelFile, BuilderError> {
    let (force_length_curves, physiological_law) = match law {
        GeneratedLaw::GaitNet(c) => (Some(c.clone()), None),
        GeneratedLaw::Physiological(p) => (None, Some(p.clone())),
    };
    let bodies = body::skeleton_specs();
    let gravity = DVec3::new(0.0, -skeleton::model::STANDARD_GRAVITY, 0.0);
    let skel = Model::from_specs(&bodies, gravity, "the shipped skeleton")?;
    let rows = rows();
    // Right-side units with placeholder lengths, to measure the paths.
    let mut data = Data::new(&skel);
    skeleton::forward_kinematics_positions(&skel, &mut data, &skel.neutral());
    let specs: Vec<MuscleSpec> = rows
        .iter()
        .map(|r| MuscleSpec {
            name: format!("R_{}", r.name),
            f_max: r.f_max,
            lm: 0.5,
            lt: 0.5,
            pennation: 0.0,
            type1_fraction: r.type1,
            waypoints: waypoints(&skel, r, Side::Right)
                .iter()
                .map(|w| {
                    let b = skel.body_index(&w.body).unwrap_or_else(|| {
                        panic!("table row '{}': unknown body '{}'", r.name, w.body)
                    });
                    WaypointSpec {
                        body: w.body.clone(),
                        position: data.pose[b].point_to_parent(DVec3::from_array(w.point)),
                        line: None,
                    }
                })
                .collect(),
            wrap: wrap_spec(&skel, &data, r),
            line: None,
        })
        .collect();
    let options = MuscleOptions {
        blend_radius: 0.0,
        ..MuscleOptions::default()
    };
    let mm = MuscleModel::new(&skel, &specs, options, "<generator>")
        .unwrap_or_else(|e| panic!("generator tables: {e}"));
    let lengths_at = |q: &[f64]| -> Vec<f64> {
        let mut md = MuscleData::new(&mm);
        let mut sd = Data::new(&skel);
        let zero_v = vec![0.0; skel.nv];
        let a = vec![0.0; mm.len()];
        muscle_sim::update(&mm, &mut md, &mut sd, q, &zero_v, &a)
            .expect("gait-cycle and functional-range poses are finite");
        md.lengths().to_vec()
    };
    let l0 = lengths_at(&skel.neutral());
    // Leg units: longest path anywhere, shortest while active, over standing and the gait cycle.
    let cycle = GaitCycle::normative();
    let (mut l_lo, mut l_hi) = (l0.clone(), l0.clone());
    for (i, q) in cycle.poses(&skel)?.iter().enumerate() {
        let phase = i as f64 / crate::gait_cycle::SAMPLES as f64;
        for (m, l) in lengths_at(q).into_iter().enumerate() {
            l_hi[m] = l_hi[m].max(l);
            if cycle.active(rows[m].name, phase).unwrap_or(true) {
                l_lo[m] = l_lo[m].min(l);
            }
        }
    }
    // DoFs the cycle does not move: their functional ranges, excursions added;
    // for the neutral rule, the lengthening over every DoF.
    let mut stretch = vec![0.0; rows.len()];
    let owner = dof_owner(&skel);
    let root_nv = skel.bodies[0].joint.nv();
    for (v, &(b, k)) in owner.iter().enumerate().skip(root_nv) {
        let base = base_name(&skel.bodies[b].name);
        let (lo, hi) = functional_range(base, k);
        let (at_lo, at_hi) = (
            lengths_at(&single_dof_pose(&skel, b, k, lo)),
            lengths_at(&single_dof_pose(&skel, b, k, hi)),
        );
        for m in 0..rows.len() {
            if mm.related_dofs(m).contains(&v) {
                let longer = (at_lo[m] - l0[m]).max(at_hi[m] - l0[m]).max(0.0);
                stretch[m] += longer;
                if !moved_by_gait_cycle(base, k) {
                    l_hi[m] += longer;
                    l_lo[m] -= (l0[m] - at_lo[m]).max(l0[m] - at_hi[m]).max(0.0);
                }
            }
        }
    }
    let law = match law {
        GeneratedLaw::GaitNet(c) => anatomy::model::gaitnet_law(c),
        GeneratedLaw::Physiological(p) => anatomy::model::physiological_law(p),
    }
    .map_err(|(field, message)| BuilderError::Law { field, message })?;
    let layout = Layout {
        rows,
        skel,
        bodies,
        l0,
        l_lo,
        l_hi,
        stretch,
        law,
        force_length_curves,
        physiological_law,
    };
    match &layout.law {
        ForceLaw::Physiological(PhysiologicalLaw {
            tendon: Some(_), ..
        }) => angles::calibrate(&layout),
        _ => layout.build(&vec![0.0; layout.rows.len()]),
    }
}

/// What the generator measured of the paths, with the law: enough to build
/// the file for any choice of fit activations.
struct Layout {
    rows: Vec<Row>,
    skel: Model,
    bodies: Vec<skeleton::BodySpec>,
    /// Per row: the neutral path length, the shortest while active, the longest, and the neutral rule's lengthening, m.
    l0: Vec<f64>,
    l_lo: Vec<f64>,
    l_hi: Vec<f64>,
    stretch: Vec<f64>,
    law: ForceLaw,
    force_length_curves: Option<CurvesEntry>,
    physiological_law: Option<PhysiologicalLawEntry>,
}

impl Layout {
    /// The model file with the leg rows' ranges placed at `fit_activation`
    /// (per row), strength calibrated.
    fn build(&self, fit_activation: &[f64]) -> Result<ModelFile, BuilderError> {
        let Layout {
            rows,
            skel,
            bodies,
            l0,
            l_lo,
            l_hi,
            stretch,
            law,
            force_length_curves,
            physiological_law,
        } = self;
        let mut muscles = Vec::with_capacity(2 * rows.len());
        let mut errors = Vec::new();
        for (m, r) in rows.iter().enumerate() {
            let pennation = round(r.pennation_deg.to_radians(), 1e-4);
            let scaled_l_opt = r.l_opt * builtin::HEIGHT / r.source.stature;
            let (l_opt, l_slack, rule) = if is_leg_row(r) {
                let l_opt = round(scaled_l_opt, 1e-5);
                let fibre = |l_slack: f64, l: f64| {
                    let s = law.evaluate(&MtuParams::new(1.0, l_opt, l_slack, pennation), l, 0.0);
                    (s.rest_norm_length, s.norm_length)
                };
                match fit_tendon_slack_length(l_lo[m], l_hi[m], l_opt, fit_activation[m], fibre) {
                    Ok((l_slack, _)) => (
                        l_opt,
                        l_slack,
                        "fitted over standing and the normative gait cycle",
                    ),
                    Err(e) => {
                        errors.push((r.name, e));
                        continue;
                    }
                }
            } else {
                let (l_opt, l_slack) = neutral_rule(l0[m], stretch[m], scaled_l_opt, pennation);
                (
                    round(l_opt, 1e-5),
                    l_slack,
                    "fitted to this path at the neutral pose",
                )
            };
            let source = format!(
                "{}: f_max, l_opt (x stature ratio {:.3}), pennation; tendon slack length {rule} (anatomy_builder::generator)",
                r.source.citation,
                builtin::HEIGHT / r.source.stature
            );
            for side in [Side::Right, Side::Left] {
                let prefix = if side == Side::Left { "L_" } else { "R_" };
                muscles.push(MuscleEntry {
                    name: format!("{prefix}{}", r.name),
                    side,
                    muscle: r.muscle.to_string(),
                    f_max_n: round(r.f_max, 0.1),
                    optimal_fibre_length_m: l_opt,
                    tendon_slack_length_m: round_slack_length(law, l_opt, l_slack, pennation),
                    pennation_rad: pennation,
                    type1_fraction: r.type1,
                    source: source.clone(),
                    functions: r.functions.iter().map(|f| f.to_string()).collect(),
                    waypoints: waypoints(skel, r, side),
                    wrap: wrap_entry(skel, r, side),
                });
            }
        }
        if !errors.is_empty() {
            return Err(BuilderError::Unfitted {
                band: FIBRE_BAND,
                rows: errors,
            });
        }
        let mut model = ModelFile {
            format: FORMAT.to_string(),
            version: VERSION,
            description: format!(
                "The project's full-body musculoskeletal model for a {:.1} cm, {:.1} kg adult male. Skeleton: skeleton::builtin (de Leva 1996 mass fractions, Winter 2009 joint heights). Muscles: generated by anatomy_builder::generator from the landmark tables in crates/anatomy_builder/src/generator/ (sources per unit; tendon slack lengths fitted over the normative gait cycle; leg strength calibrated to Anderson et al. 2007). Regenerate with `cargo run -p anatomy_builder --example write_model`.",
                builtin::HEIGHT * 100.0,
                builtin::MASS
            ),
            gravity: skel.gravity.to_array(),
            via_point_blend_radius: 0.0,
            force_length_curves: force_length_curves.clone(),
            physiological_law: physiological_law.clone(),
            ground_contact: Some(body::ground_contact()),
            bodies: bodies.clone(),
            muscles,
        };
        strength::calibrate(&mut model, rows, is_leg_row)?;
        Ok(model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fit_places_the_range_or_fails_loudly() {
        // Small excursion (0.05 l_opt): centred on 0.95.
        let rigid = |l_s: f64, l: f64| ((l - l_s) / 0.1, (l - l_s) / 0.1);
        let fit = |lo: f64, hi: f64, l_opt: f64| {
            fit_tendon_slack_length(lo, hi, l_opt, 0.0, |l_s, l| {
                ((l - l_s) / l_opt, (l - l_s) / l_opt)
            })
        };
        let (l_s, (lo, hi)) = fit_tendon_slack_length(0.30, 0.305, 0.1, 1.0, rigid).unwrap();
        assert!(
            (lo - 0.925).abs() < 1e-9
                && (hi - 0.975).abs() < 1e-9
                && (l_s - (0.305 - 0.0975)).abs() < 1e-12
        );
        // 0.2 l_opt: top at 1.0.
        let (_, (lo, hi)) = fit(0.30, 0.32, 0.1).unwrap();
        assert!((hi - 1.0).abs() < 1e-9 && (lo - 0.8).abs() < 1e-9);
        // 0.7 l_opt: bottom at the band's bottom plus the margin.
        let (_, (lo, hi)) = fit(0.30, 0.37, 0.1).unwrap();
        assert!((lo - 0.53).abs() < 1e-9 && (hi - 1.23).abs() < 1e-9);
        // More than the band allows, and a path too short for the fibre: errors naming the figures.
        let e = fit(0.30, 0.38, 0.1).unwrap_err().to_string();
        assert!(e.contains("0.80 optimal fibre lengths"), "{e}");
        let e = fit(0.050, 0.060, 0.1).unwrap_err().to_string();
        assert!(e.contains("too short"), "{e}");
        // A short path that fits without a tendon.
        let (l_s, (_, hi)) = fit(0.085, 0.1, 0.1).unwrap();
        assert!(l_s.abs() < 1e-12 && (hi - 1.0).abs() < 1e-9);
    }
}
