//! Spatiotemporal parameters per cycle, per side (mean and cycle-to-cycle
//! SD), both sides together, and left/right symmetry indices.
//!
//! Foot positions are footprints: each foot's heel (the rearmost contact
//! corner of its talus) at its own initial contact, as on a walkway. Per
//! cycle of side S from its initial contact: stride length = forward (+z)
//! distance between S's consecutive footprints; step length = forward
//! distance from the opposite foot's previous footprint to S's; step width
//! = lateral distance between those two footprints; step time = from the
//! opposite IC before to S's IC; stance = IC to TO; initial
//! double support = IC to opposite TO; single support = opposite TO to
//! opposite IC; terminal double support = opposite IC to TO; cadence = 120 /
//! stride time (steps/min); speed = stride length / stride time. Foot angle
//! = mean foot progression over the stance phase. Non-dimensional speed
//! `v / √(g L)` (Froude number's root; Hof 1996, Gait & Posture 4:222) and
//! stride / L use the leg length L = height of the hip joint centre above
//! the sole at the neutral pose. Symmetry index (Robinson et al. 1987,
//! J. Manipulative Physiol. Ther. 10:172): `SI = 100 (L − R) / ((L + R) / 2)` %.

use crate::Side;
use crate::cycles::Cycle;
use crate::error::AnalysisError;
use serde::Serialize;
use std::collections::BTreeMap;

/// Parameter names, units, in table order.
pub const PARAMETERS: [(&str, &str); 17] = [
    ("speed", "m/s"),
    ("cadence", "steps/min"),
    ("stride_length", "m"),
    ("step_length", "m"),
    ("stride_time", "s"),
    ("step_time", "s"),
    ("stance", "% GC"),
    ("swing", "% GC"),
    ("initial_double_support", "% GC"),
    ("terminal_double_support", "% GC"),
    ("double_support", "% GC"),
    ("single_support", "% GC"),
    ("step_width", "m"),
    ("foot_angle", "deg"),
    ("stride_length_per_leg_length", "1"),
    ("step_length_per_leg_length", "1"),
    ("nondimensional_speed", "1"),
];

/// Mean and cycle-to-cycle SD of one parameter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stat {
    /// Mean over cycles.
    pub mean: f64,
    /// Sample standard deviation over cycles (0 for one cycle).
    pub sd: f64,
    /// Number of cycles.
    pub n: usize,
}

impl Stat {
    fn of(values: &[f64]) -> Option<Stat> {
        if values.is_empty() {
            return None;
        }
        let n = values.len();
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n < 2 {
            0.0
        } else {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        };
        Some(Stat { mean, sd, n })
    }
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Parameter name ([`PARAMETERS`]).
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Left cycles.
    pub left: Option<Stat>,
    /// Right cycles.
    pub right: Option<Stat>,
    /// All cycles of both sides.
    pub both: Option<Stat>,
    /// Symmetry index, % (absent when a side is missing or the sum is zero).
    pub symmetry_index: Option<f64>,
}

/// The spatiotemporal table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spatiotemporal {
    /// Leg length used for normalisation, m.
    pub leg_length: f64,
    /// One row per parameter, in [`PARAMETERS`] order.
    pub rows: Vec<Row>,
}

impl Spatiotemporal {
    /// The row named `name`.
    pub fn get(&self, name: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.name == name)
    }
}

/// What the table needs at any time: heel positions (world, m) and foot progression (deg) per side.
pub trait FootKinematics {
    /// Heel of `side` at time `t`, s.
    fn heel(&self, side: Side, t: f64) -> [f64; 3];
    /// Mean foot progression of `side` over [t0, t1], deg.
    fn mean_foot_progression(&self, side: Side, t0: f64, t1: f64) -> f64;
}

/// The previous initial contact of `side` before `t` among `cycles` (their starts and ends).
fn previous_contact(cycles: &[Cycle], side: Side, t: f64) -> Option<f64> {
    cycles
        .iter()
        .filter(|c| c.side == side)
        .flat_map(|c| [c.start, c.end])
        .filter(|&x| x < t)
        .max_by(f64::total_cmp)
}

/// The table of `cycles` (from [`crate::cycles::segment_cycles`]) with foot
/// kinematics `feet`, gravity `g` (m/s²) and leg length `leg_length` (m).
pub fn spatiotemporal(
    cycles: &[Cycle],
    feet: &dyn FootKinematics,
    g: f64,
    leg_length: f64,
) -> Result<Spatiotemporal, AnalysisError> {
    if cycles.is_empty() {
        return Err(AnalysisError::Input(
            "no complete gait cycle: cannot compute the spatiotemporal parameters".into(),
        ));
    }
    let mut values: [BTreeMap<&str, Vec<f64>>; 2] = [BTreeMap::new(), BTreeMap::new()];
    for c in cycles {
        let (s, o) = (c.side, c.side.opposite());
        let t = c.duration();
        let pct = |a: f64, b: f64| 100.0 * (b - a) / t;
        let (a0, a1) = (feet.heel(s, c.start), feet.heel(s, c.end));
        let stride = a1[2] - a0[2];
        let mut put = |k: &'static str, v: f64| values[s.index()].entry(k).or_default().push(v);
        put("speed", stride / t);
        put("cadence", motion::reference_gait::cadence_of_stride(t));
        put("stride_length", stride);
        put("stride_time", t);
        if let Some(prev) = previous_contact(cycles, o, c.start) {
            let other = feet.heel(o, prev);
            put("step_time", c.start - prev);
            put("step_length", a0[2] - other[2]);
            put(
                "step_length_per_leg_length",
                (a0[2] - other[2]) / leg_length,
            );
            put("step_width", (a0[0] - other[0]).abs());
        }
        put("stance", pct(c.start, c.toe_off));
        put("swing", pct(c.toe_off, c.end));
        put("initial_double_support", pct(c.start, c.opposite_toe_off));
        put(
            "terminal_double_support",
            pct(c.opposite_contact, c.toe_off),
        );
        put(
            "double_support",
            pct(c.start, c.opposite_toe_off) + pct(c.opposite_contact, c.toe_off),
        );
        put(
            "single_support",
            pct(c.opposite_toe_off, c.opposite_contact),
        );
        put(
            "foot_angle",
            feet.mean_foot_progression(s, c.start, c.toe_off),
        );
        put("stride_length_per_leg_length", stride / leg_length);
        put("nondimensional_speed", stride / t / (g * leg_length).sqrt());
    }
    let rows = PARAMETERS
        .iter()
        .map(|&(name, unit)| {
            let l = values[0].get(name).map(Vec::as_slice).unwrap_or_default();
            let r = values[1].get(name).map(Vec::as_slice).unwrap_or_default();
            let (left, right) = (Stat::of(l), Stat::of(r));
            let all: Vec<f64> = l.iter().chain(r).copied().collect();
            let symmetry_index = match (left, right) {
                (Some(a), Some(b)) if (a.mean + b.mean).abs() > 1e-12 => {
                    Some(100.0 * (a.mean - b.mean) / (0.5 * (a.mean + b.mean)))
                }
                _ => None,
            };
            Row {
                name: name.to_string(),
                unit: unit.to_string(),
                left,
                right,
                both: Stat::of(&all),
                symmetry_index,
            }
        })
        .collect();
    Ok(Spatiotemporal { leg_length, rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feet walking at 1.2 m/s, each stepping half a stride in front of the other, 8 cm apart.
    struct Walker;
    impl FootKinematics for Walker {
        fn heel(&self, side: Side, t: f64) -> [f64; 3] {
            // Foot positions jump forward by a stride during swing; at its own IC (t = k, or k + 0.5 for right) a foot
            // lands at 1.2 (t); the other foot is half a stride behind.
            let phase = if side == Side::Left { t } else { t - 0.5 };
            [
                0.04 * side.lateral(),
                0.0,
                1.2 * phase.floor() + if side == Side::Left { 0.0 } else { 0.6 },
            ]
        }
        fn mean_foot_progression(&self, _: Side, _: f64, _: f64) -> f64 {
            -7.0
        }
    }

    #[test]
    fn the_table_of_a_regular_walk() {
        let mut cycles = Vec::new();
        for k in 0..3 {
            let t = k as f64;
            cycles.push(Cycle {
                side: Side::Left,
                start: t,
                opposite_toe_off: t + 0.1,
                opposite_contact: t + 0.5,
                toe_off: t + 0.6,
                end: t + 1.0,
            });
            cycles.push(Cycle {
                side: Side::Right,
                start: t + 0.5,
                opposite_toe_off: t + 0.6,
                opposite_contact: t + 1.0,
                toe_off: t + 1.1,
                end: t + 1.5,
            });
        }
        let table = spatiotemporal(&cycles, &Walker, 9.81, 0.9).unwrap();
        let mean = |n: &str| table.get(n).unwrap().both.unwrap().mean;
        assert!((mean("speed") - 1.2).abs() < 1e-9);
        assert!((mean("cadence") - 120.0).abs() < 1e-9);
        assert!((mean("stride_length") - 1.2).abs() < 1e-9);
        assert!(
            (mean("step_length") - 0.6).abs() < 1e-9,
            "{}",
            mean("step_length")
        );
        assert!((mean("stance") - 60.0).abs() < 1e-9);
        assert!((mean("double_support") - 20.0).abs() < 1e-9);
        assert!((mean("single_support") - 40.0).abs() < 1e-9);
        assert!((mean("step_width") - 0.08).abs() < 1e-9);
        assert!((mean("step_time") - 0.5).abs() < 1e-9);
        assert!(table.get("speed").unwrap().symmetry_index.unwrap().abs() < 1e-9);
        assert_eq!(
            table.get("step_time").unwrap().left.unwrap().n,
            2,
            "the first left IC has no right IC before it"
        );
        assert!(spatiotemporal(&[], &Walker, 9.81, 0.9).is_err());
    }
}
