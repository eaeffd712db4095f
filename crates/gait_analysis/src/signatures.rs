//! Clinical signatures: the figures by which the paper's pathologies are
//! recognised, read off the mean cycle of each side, each beside the same
//! figure of the normative curves.
//!
//! Over the 101-point mean curves of [`crate::report::Curve`], with the side's
//! mean toe-off `TO` and single stance `OTO … OIC` (the opposite foot's toe-off
//! to its initial contact; percents of the cycle, [`Phases`]):
//! - knee: minimum knee flexion in stance (0 … TO), peak knee flexion in swing (TO … 100);
//! - ankle: mean dorsiflexion over 0–10 %, peak dorsiflexion in stance, the
//!   angle at mid-swing ((TO + 100) / 2);
//! - pelvis and trunk: the ranges of pelvic obliquity and of the trunk's
//!   lateral lean in the lab, the maximum anterior pelvic tilt, and the means
//!   of both over single stance (the side's hemipelvis up +, the trunk leaning
//!   toward the side +: Trendelenburg's contralateral drop and lean over the
//!   weak side read positive on the weak side);
//! - hip: peak hip extension in stance (the negated minimum of hip flexion);
//! - stance: stance per side (TO) and the difference left − right.
//!
//! The norm of each comes from the normative mean curve with the norm's
//! phases ([`Phases::of_norms`]); its SD is the band's at the extremum (the mean SD over a
//! window), none for ranges and differences. [`FootStrike`] tells which part
//! of the foot meets the ground first at each initial contact.

use crate::Side;
use crate::angles::Variable;
use crate::norms::{Band, Norms};
use crate::report::Curve;
use serde::Serialize;

/// A signature of one side (`None`: of both) beside its norm.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Signature {
    /// Name, e.g. `min_stance_knee_flexion`.
    pub name: &'static str,
    /// Unit (`deg` or `% GC`).
    pub unit: &'static str,
    /// The side, `None` for a figure of both sides.
    pub side: Option<Side>,
    /// The simulated figure.
    pub value: f64,
    /// The same figure of the norms: mean, and SD where one applies.
    pub norm: Option<(f64, Option<f64>)>,
}

/// What one curve gives: the value on the grid and, on a band, the SD that goes with it.
#[derive(Clone, Copy)]
enum Reading {
    /// Minimum over percents [from, to].
    Min(f64, f64),
    /// Maximum over percents [from, to].
    Max(f64, f64),
    /// Mean over percents [from, to].
    Mean(f64, f64),
    /// The value at a percent.
    At(f64),
    /// Maximum − minimum over the cycle.
    Range,
}

impl Reading {
    /// The reading of `mean` (and its SD from `sd`, where it applies) on the 0–100 % grid.
    fn of(self, mean: &[f64], sd: Option<&[f64]>) -> (f64, Option<f64>) {
        let last = mean.len() - 1;
        let index = |p: f64| ((p / 100.0 * last as f64).round() as usize).min(last);
        let window = |a: f64, b: f64| index(a)..=index(b).max(index(a));
        let extremum = |a: f64, b: f64, larger: bool| {
            window(a, b)
                .max_by(|&i, &j| {
                    let o = mean[i].total_cmp(&mean[j]);
                    if larger { o } else { o.reverse() }
                })
                .unwrap_or(0)
        };
        let sd_at = |i: usize| sd.map(|s| s[i]);
        match self {
            Reading::Min(a, b) => {
                let i = extremum(a, b, false);
                (mean[i], sd_at(i))
            }
            Reading::Max(a, b) => {
                let i = extremum(a, b, true);
                (mean[i], sd_at(i))
            }
            Reading::Mean(a, b) => {
                let w = window(a, b);
                let n = w.clone().count() as f64;
                let avg = |x: &[f64]| w.clone().map(|i| x[i]).sum::<f64>() / n;
                (avg(mean), sd.map(avg))
            }
            Reading::At(p) => (mean[index(p)], sd_at(index(p))),
            Reading::Range => {
                let (lo, hi) = mean
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                        (l.min(x), h.max(x))
                    });
                (hi - lo, None)
            }
        }
    }
}

/// When, in percent of one side's cycle, its foot leaves the ground and its single stance lies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phases {
    /// The side's toe-off.
    pub toe_off: f64,
    /// Single stance: the opposite foot's toe-off and its initial contact.
    pub single_stance: (f64, f64),
}

/// The norms' phases where `norms` lacks them: 60 % stance, single stance 10–50 % (Perry & Burnfield 2010).
const DEFAULT_NORM_PHASES: Phases = Phases {
    toe_off: 60.0,
    single_stance: (10.0, 50.0),
};

impl Phases {
    /// The normative phases: stance, initial double support and single support of `norms`.
    pub fn of_norms(norms: &Norms) -> Phases {
        let mean = |name: &str, default: f64| norms.scalar(name).map_or(default, |n| n.mean);
        let d = DEFAULT_NORM_PHASES;
        let from = mean("initial_double_support", d.single_stance.0);
        let length = mean("single_support", d.single_stance.1 - d.single_stance.0);
        Phases {
            toe_off: mean("stance", d.toe_off),
            single_stance: (from, from + length),
        }
    }
}

/// The angle signatures: name, variable, sign (−1 reads the negated curve), reading given the phases.
fn definitions(phases: Phases) -> [(&'static str, Variable, f64, Reading); 11] {
    use Variable::*;
    let to = phases.toe_off;
    let (single_from, single_to) = phases.single_stance;
    [
        (
            "min_stance_knee_flexion",
            KneeFlexion,
            1.0,
            Reading::Min(0.0, to),
        ),
        (
            "peak_swing_knee_flexion",
            KneeFlexion,
            1.0,
            Reading::Max(to, 100.0),
        ),
        (
            "mean_ankle_dorsiflexion_0_10",
            AnkleDorsiflexion,
            1.0,
            Reading::Mean(0.0, 10.0),
        ),
        (
            "peak_stance_dorsiflexion",
            AnkleDorsiflexion,
            1.0,
            Reading::Max(0.0, to),
        ),
        (
            "mid_swing_ankle_dorsiflexion",
            AnkleDorsiflexion,
            1.0,
            Reading::At((to + 100.0) / 2.0),
        ),
        (
            "pelvic_obliquity_range",
            PelvisObliquity,
            1.0,
            Reading::Range,
        ),
        (
            "trunk_lateral_lean_range",
            TrunkLateralLean,
            1.0,
            Reading::Range,
        ),
        (
            "single_stance_pelvic_obliquity",
            PelvisObliquity,
            1.0,
            Reading::Mean(single_from, single_to),
        ),
        (
            "single_stance_trunk_lateral_lean",
            TrunkLateralLean,
            1.0,
            Reading::Mean(single_from, single_to),
        ),
        (
            "max_anterior_pelvic_tilt",
            PelvisTilt,
            1.0,
            Reading::Max(0.0, 100.0),
        ),
        (
            "peak_stance_hip_extension",
            HipFlexion,
            -1.0,
            Reading::Max(0.0, to),
        ),
    ]
}

/// The signatures of `kinematics` (the report's curves) with the sides' mean
/// phases `phases` (left, right), against `norms` (with their own phases,
/// [`Phases::of_norms`]).
pub fn signatures(
    kinematics: &[Curve],
    phases: [Option<Phases>; 2],
    norms: &Norms,
) -> Vec<Signature> {
    let norm_phases = Phases::of_norms(norms);
    let mut out = Vec::new();
    for side in Side::BOTH {
        let Some(side_phases) = phases[side.index()] else {
            continue;
        };
        for ((name, v, sign, reading), (_, _, _, norm_reading)) in definitions(side_phases)
            .into_iter()
            .zip(definitions(norm_phases))
        {
            let Some(c) = kinematics
                .iter()
                .find(|c| c.name == v.name() && c.side == side)
            else {
                continue;
            };
            let signed = |x: &[f64]| x.iter().map(|x| sign * x).collect::<Vec<_>>();
            let (value, _) = reading.of(&signed(&c.mean), None);
            let norm = norms
                .band(v, c.mean.len())
                .map(|Band { mean, sd }| norm_reading.of(&signed(&mean), Some(&sd)));
            out.push(Signature {
                name,
                unit: "deg",
                side: Some(side),
                value,
                norm,
            });
        }
        out.push(Signature {
            name: "stance",
            unit: "% GC",
            side: Some(side),
            value: side_phases.toe_off,
            norm: Some((norm_phases.toe_off, None)),
        });
    }
    if let [Some(l), Some(r)] = phases.map(|p| p.map(|p| p.toe_off)) {
        out.push(Signature {
            name: "stance_difference_left_minus_right",
            unit: "% GC",
            side: None,
            value: l - r,
            norm: Some((0.0, None)),
        });
    }
    out
}

/// Which part of the foot meets the ground first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StrikePart {
    /// The rear third of the foot (a heel strike).
    Heel,
    /// The middle third (a flat foot).
    Midfoot,
    /// The front third (forefoot or toes).
    Forefoot,
}

/// The rear and front boundaries of the midfoot, fractions of the foot's
/// length from the heel (thirds, as clinicians split the foot into rear-,
/// mid- and forefoot for the strike pattern).
const MIDFOOT: (f64, f64) = (1.0 / 3.0, 2.0 / 3.0);

impl StrikePart {
    /// The part under a centre of pressure `fraction` of the foot's length in front of the heel.
    pub fn at(fraction: f64) -> StrikePart {
        if fraction < MIDFOOT.0 {
            StrikePart::Heel
        } else if fraction > MIDFOOT.1 {
            StrikePart::Forefoot
        } else {
            StrikePart::Midfoot
        }
    }
}

/// The first-contact parts of one side's initial contacts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FootStrike {
    /// The side.
    pub side: Side,
    /// Initial contacts that met the ground with the heel, the midfoot, the forefoot.
    pub heel: usize,
    /// See `heel`.
    pub midfoot: usize,
    /// See `heel`.
    pub forefoot: usize,
    /// The centre of pressure of the first contact frame, mean over contacts, fraction of the foot's length from the heel.
    pub mean_fraction: f64,
    /// When the forefoot first carries load (the first frame a toe body
    /// pushes on the ground), % of the cycle after initial contact, mean over
    /// the side's cycles; `None` for a foot without toe bodies or cycles.
    pub forefoot_contact: Option<f64>,
    /// The healthy window of `forefoot_contact` (the norms' foot flat), % of the cycle.
    pub forefoot_contact_norm: Option<(f64, f64)>,
}

impl FootStrike {
    /// Counts the parts of `fractions` (one per initial contact) of `side`,
    /// with the forefoot's first load `forefoot` (% of the cycle, one per
    /// cycle) and its healthy window `norm`; `None` without contacts.
    pub fn of(
        side: Side,
        fractions: &[f64],
        forefoot: &[f64],
        norm: Option<(f64, f64)>,
    ) -> Option<FootStrike> {
        if fractions.is_empty() {
            return None;
        }
        let count = |p: StrikePart| {
            fractions
                .iter()
                .filter(|&&f| StrikePart::at(f) == p)
                .count()
        };
        Some(FootStrike {
            side,
            heel: count(StrikePart::Heel),
            midfoot: count(StrikePart::Midfoot),
            forefoot: count(StrikePart::Forefoot),
            mean_fraction: fractions.iter().sum::<f64>() / fractions.len() as f64,
            forefoot_contact: (!forefoot.is_empty())
                .then(|| forefoot.iter().sum::<f64>() / forefoot.len() as f64),
            forefoot_contact_norm: norm,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readings_take_extrema_windows_and_ranges_on_the_grid() {
        let mean: Vec<f64> = (0..=100).map(|i| (i as f64 - 30.0).abs()).collect();
        let sd: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
        assert_eq!(
            Reading::Min(0.0, 60.0).of(&mean, Some(&sd)),
            (0.0, Some(0.3))
        );
        assert_eq!(Reading::Max(60.0, 100.0).of(&mean, None), (70.0, None));
        let (m, s) = Reading::Mean(0.0, 10.0).of(&mean, Some(&sd));
        assert!((m - 25.0).abs() < 1e-12 && (s.unwrap() - 0.05).abs() < 1e-12);
        assert_eq!(Reading::At(80.0).of(&mean, None).0, 50.0);
        assert_eq!(Reading::Range.of(&mean, Some(&sd)), (70.0, None));
        assert_eq!(StrikePart::at(0.1), StrikePart::Heel);
        assert_eq!(StrikePart::at(0.5), StrikePart::Midfoot);
        assert_eq!(StrikePart::at(0.8), StrikePart::Forefoot);
        let s =
            FootStrike::of(Side::Left, &[0.1, 0.2, 0.9], &[2.0, 4.0], Some((7.0, 20.0))).unwrap();
        assert_eq!((s.heel, s.midfoot, s.forefoot), (2, 0, 1));
        assert_eq!(s.forefoot_contact, Some(3.0));
        let s = FootStrike::of(Side::Left, &[0.1], &[], None).unwrap();
        assert_eq!(s.forefoot_contact, None);
    }

    #[test]
    fn single_stance_means_take_the_side_s_window_and_the_norms_their_own() {
        let norms = Norms::shipped().unwrap();
        // Obliquity 5° over 20–40 % of the left cycle, 0 elsewhere: a single stance of 20–40 % reads 5°.
        let curve = |name: &str| Curve {
            name: name.into(),
            unit: "deg".into(),
            side: Side::Left,
            mean: (0..=100)
                .map(|i| if (20..=40).contains(&i) { 5.0 } else { 0.0 })
                .collect(),
            sd: vec![0.0; 101],
            cycles: 1,
        };
        let kinematics = [curve("pelvis_obliquity"), curve("trunk_lateral_lean")];
        let left = Phases {
            toe_off: 62.0,
            single_stance: (20.0, 40.0),
        };
        let out = signatures(&kinematics, [Some(left), None], &norms);
        let value = |name: &str| out.iter().find(|s| s.name == name).unwrap();
        for name in [
            "single_stance_pelvic_obliquity",
            "single_stance_trunk_lateral_lean",
        ] {
            assert_eq!(
                (value(name).value, value(name).side),
                (5.0, Some(Side::Left))
            );
        }
        assert_eq!(value("pelvic_obliquity_range").value, 5.0);
        assert_eq!(value("stance").value, 62.0);
        assert!(
            !out.iter()
                .any(|s| s.side == Some(Side::Right) || s.side.is_none())
        );
        let norm = Phases::of_norms(&norms);
        assert_eq!((norm.toe_off, norm.single_stance), (60.0, (10.0, 50.0)));
    }
}
