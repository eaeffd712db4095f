//! Is a model fit to walk? The figures `gaitnet model check` prints and the
//! validation tests assert, for any model file with the humanoid joint
//! structure (the shipped one, a converted MASS model, a user's):
//!
//! 1. peak maximal isometric torques of the six sagittal leg actions against
//!    Anderson et al. 2007 (J Biomech 40:3105–3113, young men, mean ± 2 SD),
//!    and the joint angle of each peak;
//! 2. moment arms of key leg muscles at three angles against published curves;
//! 3. the normalised fibre length of every leg unit over standing and the
//!    normative gait cycle ([`crate::gait_cycle`]): at most 1.3 anywhere, at
//!    least 0.5 wherever the unit is active (the band of
//!    [`crate::generator::FIBRE_BAND`]); with elastic tendons the longest
//!    is taken at rest and the shortest at full activation, the two ends of
//!    what the tendon's stretch allows;
//! 4. passive joint torque (F^p) at 90 % of each end of the leg's range of
//!    motion (< 200 N·m) and over the normative gait cycle
//!    ([`CYCLE_PASSIVE_BOUND_NM_PER_KG`]).
//!
//! Beyond the range of motion the skeleton's joint-limit springs resist
//! (one-sided, 1000 N·m/rad; `docs/design.md`, "Joint limits"); the muscles' passive
//! force is capped at 1.5 l_opt ([`crate::generator::physiological_law`]).
//! Anderson et al. 2007's passive joint-torque terms are not modelled.
//!
//! Angles are the DoF coordinates of the right side (hip flexion negative,
//! knee flexion positive, ankle plantarflexion positive), in degrees.

use crate::BuilderError;
use crate::gait_cycle::{GaitCycle, SAMPLES};
use crate::generator::FIBRE_BAND;
use anatomy::AnatomyError;
use anatomy::analysis::{Evaluator, capacity, moment_arm, single_dof_pose};
use anatomy::format::Side;
use anatomy::functions::Function;
use anatomy::model::{Anatomy, body_extent};
use serde_json::{Value, json};

/// A published band of a peak maximal isometric joint torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueBand {
    /// The joint action, e.g. `knee: extension`.
    pub action: &'static str,
    /// Angles swept for the peak, deg.
    pub sweep_deg: (f64, f64),
    /// Published mean − 2 SD and mean + 2 SD, N·m.
    pub band_nm: (f64, f64),
    /// Published mean angle of the peak, deg.
    pub peak_mean_deg: f64,
    /// Published mean − 2 SD and mean + 2 SD of the angle of the peak, deg.
    pub peak_at_deg: (f64, f64),
}

impl TorqueBand {
    /// The published mean, N·m (the middle of the ± 2 SD band).
    pub fn mean_nm(&self) -> f64 {
        0.5 * (self.band_nm.0 + self.band_nm.1)
    }
}

/// Anderson et al. 2007 (J Biomech 40:3105–3113), Table 3, young men
/// (18–25 years), mean ± 2 SD. Peak torques (their C1, normalised by body
/// weight × height, here for the shipped 72.9 kg, 1.687 m subject): hip
/// extension 194 ± 59, hip flexion 136 ± 30, knee extension 197 ± 48, knee
/// flexion 105 ± 18, plantarflexion 115 ± 27, dorsiflexion 40 ± 6 N·m.
/// Angles of the peaks (their C3, rad, with hip and knee flexion and ankle
/// dorsiflexion positive, 0 at the neutral posture): hip extension 0.932 ±
/// 0.358, hip flexion −0.214 ± 0.245, knee extension 1.133 ± 0.073, knee
/// flexion 0.522 ± 0.317, plantarflexion 0.408 ± 0.083, dorsiflexion −0.187
/// ± 0.067; here in degrees and in the DoF coordinate of the module docs
/// (signs flipped for the hip and the ankle).
pub const ANDERSON2007: [TorqueBand; 6] = [
    TorqueBand {
        action: "hip: extension",
        sweep_deg: (-90.0, 15.0),
        band_nm: (76.0, 312.0),
        peak_mean_deg: -53.4,
        peak_at_deg: (-94.4, -12.4),
    },
    TorqueBand {
        action: "hip: flexion",
        sweep_deg: (-90.0, 15.0),
        band_nm: (76.0, 197.0),
        peak_mean_deg: 12.3,
        peak_at_deg: (-15.8, 40.3),
    },
    TorqueBand {
        action: "knee: extension",
        sweep_deg: (0.0, 90.0),
        band_nm: (100.0, 293.0),
        peak_mean_deg: 64.9,
        peak_at_deg: (56.5, 73.3),
    },
    TorqueBand {
        action: "knee: flexion",
        sweep_deg: (0.0, 90.0),
        band_nm: (69.0, 141.0),
        peak_mean_deg: 29.9,
        peak_at_deg: (-6.4, 66.2),
    },
    TorqueBand {
        action: "ankle: plantarflexion",
        sweep_deg: (-20.0, 30.0),
        band_nm: (62.0, 168.0),
        peak_mean_deg: -23.4,
        peak_at_deg: (-32.9, -13.9),
    },
    TorqueBand {
        action: "ankle: dorsiflexion",
        sweep_deg: (-20.0, 30.0),
        band_nm: (28.0, 52.0),
        peak_mean_deg: 10.7,
        peak_at_deg: (3.0, 18.4),
    },
];

impl TorqueFigure {
    /// Whether the peak is inside its body-scaled band.
    pub fn magnitude_ok(&self) -> bool {
        within(self.peak_nm, self.band_nm)
    }

    /// Whether the peak's angle is inside the published region.
    pub fn angle_ok(&self) -> bool {
        within(self.at_deg, self.band.peak_at_deg)
    }
}

/// A published band of a moment arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentArmBand {
    /// Unit name without side prefix.
    pub unit: &'static str,
    /// The action whose sign the moment arm is taken with.
    pub action: &'static str,
    /// DoF angle, deg.
    pub angle_deg: f64,
    /// Lowest and highest published value, mm.
    pub band_mm: (f64, f64),
    /// Where the numbers come from.
    pub source: &'static str,
}

/// Moment-arm bands at 0°, 30° and 60° knee flexion and at 10° extension,
/// 30° and 60° flexion of the hip, wide enough for the spread between the
/// cited studies and narrow enough that a flexor turned extensor, a moment
/// arm twice the published one or one that does not follow the published
/// trend with angle leaves them.
pub const MOMENT_ARMS: &[MomentArmBand] = &[
    // Knee extensors: the patellar-tendon moment arm rises from ≈ 4 cm at full extension to a 4.5–5 cm peak at 30–60°.
    MomentArmBand {
        unit: "vastus_lateralis_2",
        action: "knee: extension",
        angle_deg: 0.0,
        band_mm: (25.0, 55.0),
        source: "Buford et al. 1997 IEEE TRE 5:367; Herzog & Read 1993 J Anat 182:213",
    },
    MomentArmBand {
        unit: "vastus_lateralis_2",
        action: "knee: extension",
        angle_deg: 30.0,
        band_mm: (30.0, 60.0),
        source: "Buford et al. 1997; Herzog & Read 1993",
    },
    MomentArmBand {
        unit: "vastus_lateralis_2",
        action: "knee: extension",
        angle_deg: 60.0,
        band_mm: (30.0, 60.0),
        source: "Buford et al. 1997; Herzog & Read 1993",
    },
    MomentArmBand {
        unit: "rectus_femoris_1",
        action: "knee: extension",
        angle_deg: 30.0,
        band_mm: (30.0, 60.0),
        source: "Buford et al. 1997; Herzog & Read 1993",
    },
    // Knee flexors: hamstrings 1.5–3 cm near extension, rising to 3–6 cm at 60°.
    MomentArmBand {
        unit: "semitendinosus",
        action: "knee: flexion",
        angle_deg: 0.0,
        band_mm: (15.0, 45.0),
        source: "Herzog & Read 1993; Buford et al. 1997; Spoor & van Leeuwen 1992 J Biomech 25:201",
    },
    MomentArmBand {
        unit: "semitendinosus",
        action: "knee: flexion",
        angle_deg: 30.0,
        band_mm: (20.0, 60.0),
        source: "Herzog & Read 1993; Buford et al. 1997",
    },
    MomentArmBand {
        unit: "semitendinosus",
        action: "knee: flexion",
        angle_deg: 60.0,
        band_mm: (25.0, 70.0),
        source: "Herzog & Read 1993; Buford et al. 1997",
    },
    MomentArmBand {
        unit: "biceps_femoris_long",
        action: "knee: flexion",
        angle_deg: 0.0,
        band_mm: (10.0, 40.0),
        source: "Herzog & Read 1993; Buford et al. 1997",
    },
    MomentArmBand {
        unit: "biceps_femoris_long",
        action: "knee: flexion",
        angle_deg: 30.0,
        band_mm: (15.0, 50.0),
        source: "Herzog & Read 1993; Buford et al. 1997",
    },
    MomentArmBand {
        unit: "biceps_femoris_long",
        action: "knee: flexion",
        angle_deg: 60.0,
        band_mm: (15.0, 55.0),
        source: "Herzog & Read 1993; Buford et al. 1997",
    },
    // Gastrocnemius at the knee: 1–3.5 cm over 0–60°.
    MomentArmBand {
        unit: "gastrocnemius_medial_1",
        action: "knee: flexion",
        angle_deg: 0.0,
        band_mm: (10.0, 35.0),
        source: "Spoor et al. 1990 J Biomech 23:1247; Buford et al. 1997",
    },
    MomentArmBand {
        unit: "gastrocnemius_medial_1",
        action: "knee: flexion",
        angle_deg: 30.0,
        band_mm: (10.0, 40.0),
        source: "Spoor et al. 1990; Buford et al. 1997",
    },
    MomentArmBand {
        unit: "gastrocnemius_medial_1",
        action: "knee: flexion",
        angle_deg: 60.0,
        band_mm: (10.0, 40.0),
        source: "Spoor et al. 1990; Buford et al. 1997",
    },
    // Hip extensors: hamstrings 5–7 cm near neutral, gluteus maximus 5–8 cm, falling with flexion.
    MomentArmBand {
        unit: "biceps_femoris_long",
        action: "hip: extension",
        angle_deg: 10.0,
        band_mm: (35.0, 80.0),
        source: "Németh & Ohlsén 1985 J Biomech 18:129; Arnold et al. 2000 J Biomech 33:1229",
    },
    MomentArmBand {
        unit: "biceps_femoris_long",
        action: "hip: extension",
        angle_deg: -30.0,
        band_mm: (40.0, 85.0),
        source: "Németh & Ohlsén 1985; Arnold et al. 2000",
    },
    MomentArmBand {
        unit: "biceps_femoris_long",
        action: "hip: extension",
        angle_deg: -60.0,
        band_mm: (30.0, 85.0),
        source: "Németh & Ohlsén 1985; Arnold et al. 2000",
    },
    MomentArmBand {
        unit: "gluteus_maximus_3",
        action: "hip: extension",
        angle_deg: 10.0,
        band_mm: (40.0, 95.0),
        source: "Németh & Ohlsén 1985; Dostal et al. 1986 Phys Ther 66:351",
    },
    MomentArmBand {
        unit: "gluteus_maximus_3",
        action: "hip: extension",
        angle_deg: -30.0,
        band_mm: (30.0, 90.0),
        source: "Németh & Ohlsén 1985; Dostal et al. 1986",
    },
    MomentArmBand {
        unit: "gluteus_maximus_3",
        action: "hip: extension",
        angle_deg: -60.0,
        band_mm: (15.0, 80.0),
        source: "Németh & Ohlsén 1985; Dostal et al. 1986",
    },
    // Hip flexors: iliopsoas 1.5–5 cm, rectus femoris 3–5 cm.
    MomentArmBand {
        unit: "psoas_1",
        action: "hip: flexion",
        angle_deg: 10.0,
        band_mm: (10.0, 50.0),
        source: "Dostal et al. 1986; Arnold et al. 2000 (psoas 1.5–4 cm)",
    },
    MomentArmBand {
        unit: "psoas_1",
        action: "hip: flexion",
        angle_deg: -30.0,
        band_mm: (15.0, 60.0),
        source: "Dostal et al. 1986; Arnold et al. 2000",
    },
    MomentArmBand {
        unit: "psoas_1",
        action: "hip: flexion",
        angle_deg: -60.0,
        band_mm: (15.0, 65.0),
        source: "Dostal et al. 1986; Arnold et al. 2000",
    },
    MomentArmBand {
        unit: "rectus_femoris_1",
        action: "hip: flexion",
        angle_deg: 10.0,
        band_mm: (25.0, 60.0),
        source: "Németh & Ohlsén 1985 (3.5–5 cm at 0°); Arnold et al. 2000",
    },
    MomentArmBand {
        unit: "rectus_femoris_1",
        action: "hip: flexion",
        angle_deg: -30.0,
        band_mm: (25.0, 65.0),
        source: "Németh & Ohlsén 1985; Arnold et al. 2000",
    },
    MomentArmBand {
        unit: "rectus_femoris_1",
        action: "hip: flexion",
        angle_deg: -60.0,
        band_mm: (20.0, 65.0),
        source: "Németh & Ohlsén 1985; Arnold et al. 2000",
    },
];

/// Tolerance of the fibre-length band, optimal fibre lengths.
pub const FIBRE_TOLERANCE: f64 = 1e-3;

/// Largest passive joint torque at 90 % of a range-of-motion end, N·m (the fitness bound).
pub const ROM_END_PASSIVE_BOUND_NM: f64 = 200.0;

/// Largest passive joint torque over the normative gait cycle, N·m per kg
/// of body mass: about twice the largest passive moments estimated in
/// walking, ≈ 0.1–0.15 N·m/kg at the hip in terminal stance (Whittington et
/// al. 2008, Gait Posture 27:628–634; Silder et al. 2007, J Biomech
/// 40:2628–2635).
pub const CYCLE_PASSIVE_BOUND_NM_PER_KG: f64 = 0.3;

/// The leg DoFs of the passive range-of-motion check: (body, DoF within the joint).
const PASSIVE_DOFS: [(&str, usize); 4] =
    [("FemurR", 0), ("FemurR", 2), ("TibiaR", 0), ("TalusR", 0)];

/// One peak-torque figure.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueFigure {
    /// The published band.
    pub band: TorqueBand,
    /// The published band scaled to the model's body ([`Report::strength_scale`]), N·m.
    pub band_nm: (f64, f64),
    /// Peak torque, N·m.
    pub peak_nm: f64,
    /// Its angle, deg.
    pub at_deg: f64,
}

/// One moment-arm figure.
#[derive(Clone, Debug, PartialEq)]
pub struct MomentArmFigure {
    /// The published band.
    pub band: MomentArmBand,
    /// The model's moment arm, mm (`None`: the model has no unit of that name).
    pub mm: Option<f64>,
}

/// The fibre-length range of one leg unit over standing and the gait cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct FibreFigure {
    /// Unit name.
    pub unit: String,
    /// Shortest anywhere, in optimal fibre lengths (at full activation).
    pub min: f64,
    /// Longest anywhere (at rest).
    pub max: f64,
    /// Shortest while active (at full activation).
    pub min_active: f64,
}

/// Passive torque at 90 % of a range-of-motion end.
#[derive(Clone, Debug, PartialEq)]
pub struct PassiveFigure {
    /// DoF name.
    pub dof: String,
    /// The pose's DoF angle, deg.
    pub at_deg: f64,
    /// Passive torque, N·m (positive when it resists moving further towards that end).
    pub resisting_nm: f64,
}

/// All figures of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Peak isometric torques.
    pub torques: Vec<TorqueFigure>,
    /// Body mass × standing height of the model over those of the built-in
    /// humanoid (168.7 cm, 72.9 kg, the subject the published torque bands
    /// are taken for): joint torques of bodies of one build scale with mass ×
    /// length (Hof 1996, Gait Posture 4:222–223), and so do the bands.
    pub strength_scale: f64,
    /// Moment arms.
    pub moment_arms: Vec<MomentArmFigure>,
    /// Fibre lengths of the leg units.
    pub fibres: Vec<FibreFigure>,
    /// Passive torques near the ends of the range of motion.
    pub rom_ends: Vec<PassiveFigure>,
    /// Largest |passive torque| on a leg DoF over the cycle: (N·m, DoF name, phase in cycles).
    pub cycle_passive: (f64, String, f64),
    /// The cycle bound for this body, N·m.
    pub cycle_passive_bound_nm: f64,
}

/// Which check a failure belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Check {
    /// Peak isometric torques.
    Strength,
    /// The joint angles of the peaks.
    PeakAngles,
    /// Moment arms.
    MomentArms,
    /// Fibre lengths over the gait cycle.
    FibreLengths,
    /// Passive torques near the ends of the range of motion.
    PassiveRomEnds,
    /// Passive torques over the normative gait cycle.
    PassiveGaitCycle,
}

/// A figure outside its band.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The check.
    pub check: Check,
    /// What is outside which band.
    pub text: String,
}

fn within(x: f64, (lo, hi): (f64, f64)) -> bool {
    (lo..=hi).contains(&x)
}

impl Report {
    /// Every figure outside its band.
    pub fn failures(&self) -> Vec<Failure> {
        let mut out = Vec::new();
        let mut push = |check: Check, text: String| out.push(Failure { check, text });
        for t in &self.torques {
            if !t.magnitude_ok() {
                push(
                    Check::Strength,
                    format!(
                        "{}: peak {:.1} N·m outside Anderson 2007's ({:.1}, {:.1}) (x {:.3} for this body)",
                        t.band.action, t.peak_nm, t.band_nm.0, t.band_nm.1, self.strength_scale
                    ),
                );
            }
            if !t.angle_ok() {
                push(
                    Check::PeakAngles,
                    format!(
                        "{}: peak at {:.1}° outside {:?}",
                        t.band.action, t.at_deg, t.band.peak_at_deg
                    ),
                );
            }
        }
        for a in &self.moment_arms {
            match a.mm {
                Some(r) if !within(r, a.band.band_mm) => push(
                    Check::MomentArms,
                    format!(
                        "{} {} at {}°: {r:.1} mm outside {:?} ({})",
                        a.band.unit, a.band.action, a.band.angle_deg, a.band.band_mm, a.band.source
                    ),
                ),
                _ => {}
            }
        }
        let (lo, hi) = FIBRE_BAND;
        for f in &self.fibres {
            // Tolerance: model files round lengths to 10 µm (≤ 5·10⁻⁴ l_opt for fibres ≥ 2 cm).
            if f.max > hi + FIBRE_TOLERANCE || f.min_active < lo - FIBRE_TOLERANCE {
                push(
                    Check::FibreLengths,
                    format!(
                        "{}: fibre {:.2}–{:.2} l_opt ({:.2} while active) outside {lo}–{hi}",
                        f.unit, f.min, f.max, f.min_active
                    ),
                );
            }
        }
        for p in &self.rom_ends {
            if p.resisting_nm.abs() >= ROM_END_PASSIVE_BOUND_NM {
                push(
                    Check::PassiveRomEnds,
                    format!(
                        "{} at {:.1}°: passive torque {:.1} N·m, not below {ROM_END_PASSIVE_BOUND_NM}",
                        p.dof, p.at_deg, p.resisting_nm
                    ),
                );
            }
        }
        if self.cycle_passive.0 >= self.cycle_passive_bound_nm {
            push(
                Check::PassiveGaitCycle,
                format!(
                    "passive torque {:.1} N·m on {} at {:.0} % of the gait cycle, not below {:.1}",
                    self.cycle_passive.0,
                    self.cycle_passive.1,
                    self.cycle_passive.2 * 100.0,
                    self.cycle_passive_bound_nm
                ),
            );
        }
        out
    }

    /// The figures as JSON, with `ok` and `failures`.
    pub fn to_json(&self) -> Value {
        let failures: Vec<String> = self.failures().into_iter().map(|f| f.text).collect();
        json!({
            "ok": failures.is_empty(),
            "failures": failures,
            "strength_scale": self.strength_scale,
            "peak_isometric_torques": self.torques.iter().map(|t| json!({
                "action": t.band.action, "peak_nm": t.peak_nm, "at_deg": t.at_deg,
                "band_nm": [t.band_nm.0, t.band_nm.1], "anderson2007_band_nm": [t.band.band_nm.0, t.band.band_nm.1], "peak_at_band_deg": [t.band.peak_at_deg.0, t.band.peak_at_deg.1], "peak_at_mean_deg": t.band.peak_mean_deg,
            })).collect::<Vec<_>>(),
            "moment_arms": self.moment_arms.iter().map(|a| json!({
                "unit": a.band.unit, "action": a.band.action, "angle_deg": a.band.angle_deg, "mm": a.mm,
                "band_mm": [a.band.band_mm.0, a.band.band_mm.1], "source": a.band.source,
            })).collect::<Vec<_>>(),
            "fibre_length_band": [FIBRE_BAND.0, FIBRE_BAND.1],
            "fibre_lengths": self.fibres.iter().map(|f| json!({
                "unit": f.unit, "min": f.min, "max": f.max, "min_active": f.min_active,
            })).collect::<Vec<_>>(),
            "passive_rom_ends": self.rom_ends.iter().map(|p| json!({
                "dof": p.dof, "at_deg": p.at_deg, "resisting_nm": p.resisting_nm,
            })).collect::<Vec<_>>(),
            "passive_rom_end_bound_nm": ROM_END_PASSIVE_BOUND_NM,
            "passive_gait_cycle": { "max_nm": self.cycle_passive.0, "dof": self.cycle_passive.1, "phase": self.cycle_passive.2, "bound_nm": self.cycle_passive_bound_nm },
        })
    }
}

/// Unit name without its `L_`/`R_` prefix.
pub(crate) fn base_unit(name: &str) -> &str {
    skeleton::mirror::split_side_prefix(name).map_or(name, |(_, rest)| rest)
}

/// Computes every figure of `anatomy` (right-side torques and moment arms;
/// fibre lengths of both legs' units).
pub fn check(anatomy: &Anatomy) -> Result<Report, BuilderError> {
    let skel = &anatomy.skeleton;
    let reference = skeleton::builtin::humanoid();
    let strength_scale =
        skel.total_mass() * anatomy.height() / (reference.total_mass() * body_extent(&reference));
    let torques = ANDERSON2007
        .iter()
        .map(|band| {
            let c = capacity(anatomy, band.action, Side::Right, Some(band.sweep_deg), 90)?;
            let band_nm = (
                band.band_nm.0 * strength_scale,
                band.band_nm.1 * strength_scale,
            );
            Ok(TorqueFigure {
                band: *band,
                band_nm,
                peak_nm: c.peak_nm,
                at_deg: c.at_deg,
            })
        })
        .collect::<Result<Vec<_>, AnatomyError>>()?;
    let mut ev = Evaluator::new(anatomy);
    let mut moment_arms = Vec::new();
    for band in MOMENT_ARMS {
        let f = Function::parse(band.action)?;
        let mm = match anatomy.muscles.unit_index(&format!("R_{}", band.unit)) {
            Some(m) => {
                let b = skel
                    .body_index(&f.body(Side::Right))
                    .ok_or_else(|| AnatomyError::NoBody(f.body(Side::Right)))?;
                let c = ev.at(&single_dof_pose(
                    skel,
                    b,
                    f.dof,
                    band.angle_deg.to_radians(),
                ))?;
                Some(
                    moment_arm(&c, anatomy, m, skel.bodies[b].idx_v + f.dof)
                        * f.sign(Side::Right)
                        * 1e3,
                )
            }
            None => None,
        };
        moment_arms.push(MomentArmFigure { band: *band, mm });
    }
    // Fibre lengths over standing and the cycle.
    let cycle = GaitCycle::normative();
    let legs = anatomy.leg_units();
    let mut fibres: Vec<FibreFigure> = legs
        .iter()
        .map(|&m| FibreFigure {
            unit: anatomy.specs[m].name.clone(),
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            min_active: f64::INFINITY,
        })
        .collect();
    let mut cycle_passive = (0.0, String::new(), 0.0);
    let leg_dofs: Vec<usize> = ["FemurR", "TibiaR", "TalusR", "FemurL", "TibiaL", "TalusL"]
        .iter()
        .filter_map(|n| skel.body_index(n))
        .flat_map(|b| skel.bodies[b].idx_v..skel.bodies[b].idx_v + skel.bodies[b].joint.nv())
        .collect();
    let standing = skel.neutral();
    let poses = std::iter::once((None, standing)).chain(
        cycle
            .poses(skel)?
            .into_iter()
            .enumerate()
            .map(|(i, q)| (Some(i as f64 / SAMPLES as f64), q)),
    );
    for (phase, q) in poses {
        let l = ev.fibre_length_pairs(&q)?;
        for (f, &m) in fibres.iter_mut().zip(&legs) {
            let (rest, full) = l[m];
            f.min = f.min.min(full);
            f.max = f.max.max(rest);
            let own_phase = phase.map(|p| {
                if anatomy.units[m].side == Side::Left {
                    p + 0.5
                } else {
                    p
                }
            });
            if own_phase.is_none_or(|p| cycle.active(base_unit(&f.unit), p).unwrap_or(true)) {
                f.min_active = f.min_active.min(full);
            }
        }
        if let Some(p) = phase {
            let c = ev.at(&q)?;
            for &v in &leg_dofs {
                let t = c.passive()[v].abs();
                if t > cycle_passive.0 {
                    cycle_passive = (t, skel.dof_name(v), p);
                }
            }
        }
    }
    let mut rom_ends = Vec::new();
    for (body, dof) in PASSIVE_DOFS {
        let Some(b) = skel.body_index(body) else {
            continue;
        };
        let v = skel.bodies[b].idx_v + dof;
        for end in [skel.dofs.lower[v], skel.dofs.upper[v]] {
            if end.abs() < 10f64.to_radians() {
                continue;
            }
            let angle = 0.9 * end.clamp(-std::f64::consts::PI, std::f64::consts::PI);
            let c = ev.at(&single_dof_pose(skel, b, dof, angle))?;
            rom_ends.push(PassiveFigure {
                dof: skel.dof_name(v),
                at_deg: angle.to_degrees(),
                resisting_nm: -c.passive()[v] * end.signum(),
            });
        }
    }
    Ok(Report {
        torques,
        strength_scale,
        moment_arms,
        fibres,
        rom_ends,
        cycle_passive,
        cycle_passive_bound_nm: CYCLE_PASSIVE_BOUND_NM_PER_KG * skel.total_mass(),
    })
}
