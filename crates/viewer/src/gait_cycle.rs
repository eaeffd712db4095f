//! Live gait-cycle curves: each snapshot's sagittal angles and vertical
//! ground force filed under the percent of its side's gait cycle, and the
//! normative band to compare them with.
//!
//! The crate `gait_analysis` (event detection from forces, cycle
//! normalisation, normative bands) was not yet in the workspace when this
//! viewer was written, so this small module does what the live plots need:
//! cycles are cut by the phase clock (left initial contact at φ = 0, right
//! at φ = 0.5, the reference gait's events), which also works for kinematic
//! playback where there are no forces; the normative curve is the project's
//! healthy reference (`skeleton::reference_gait::GaitCurves::default()`,
//! after Winter 2009, Kadaba et al. 1990 and Perry & Burnfield 2010),
//! linearly interpolated between its knots, with a ±5° band, about one
//! between-subject standard deviation of sagittal hip, knee and ankle angles
//! in healthy adults (Kadaba et al. 1989, J. Orthop. Res. 7:849).

use crate::snapshot::Snapshot;
use skeleton::reference_gait::GaitCurves;

/// Half width of the normative band, degrees.
pub const BAND_DEG: f64 = 5.0;

/// The quantities plotted over the cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Hip flexion, degrees.
    Hip,
    /// Knee flexion, degrees.
    Knee,
    /// Ankle dorsiflexion, degrees.
    Ankle,
    /// Anterior pelvic tilt, degrees.
    PelvicTilt,
    /// Vertical ground force under the foot, N.
    Grf,
}

/// Every plotted quantity.
pub const QUANTITIES: [Quantity; 5] = [Quantity::Hip, Quantity::Knee, Quantity::Ankle, Quantity::PelvicTilt, Quantity::Grf];

impl Quantity {
    /// Plot title with unit.
    pub fn title(self) -> &'static str {
        match self {
            Quantity::Hip => "hip flexion (°)",
            Quantity::Knee => "knee flexion (°)",
            Quantity::Ankle => "ankle dorsiflexion (°)",
            Quantity::PelvicTilt => "pelvic tilt, anterior (°)",
            Quantity::Grf => "vertical GRF (N)",
        }
    }

    fn of(self, s: &Snapshot, side: usize) -> f64 {
        let a = &s.angles[side];
        match self {
            Quantity::Hip => a.hip,
            Quantity::Knee => a.knee,
            Quantity::Ankle => a.ankle,
            Quantity::PelvicTilt => s.pelvic_tilt,
            Quantity::Grf => s.grf[side],
        }
    }

    /// Normative value at `percent` of the cycle, if the quantity has one.
    pub fn normative(self, percent: f64) -> Option<f64> {
        let c = GaitCurves::default();
        let (knots, period) = match self {
            Quantity::Hip => (c.hip_flexion, 100.0),
            Quantity::Knee => (c.knee_flexion, 100.0),
            Quantity::Ankle => (c.ankle_dorsiflexion, 100.0),
            Quantity::PelvicTilt => (c.pelvic_tilt, 50.0),
            Quantity::Grf => return None,
        };
        Some(periodic_linear(&knots, period, percent))
    }
}

/// Periodic piecewise-linear interpolation of (x, y) knots with period `period`.
fn periodic_linear(knots: &[(f64, f64)], period: f64, x: f64) -> f64 {
    let x = x.rem_euclid(period);
    let n = knots.len();
    for k in 0..n {
        let (x0, y0) = knots[k];
        let (x1, y1) = if k + 1 < n { knots[k + 1] } else { (knots[0].0 + period, knots[0].1) };
        let xx = if x < x0 { x + period } else { x };
        if xx >= x0 && xx <= x1 {
            return y0 + (y1 - y0) * (xx - x0) / (x1 - x0);
        }
    }
    knots[0].1
}

/// One side's samples of one cycle: (percent, value per quantity).
type Samples = Vec<(f64, [f64; 5])>;

/// The cycles of both sides: the one in progress and the last complete one.
#[derive(Clone, Debug, Default)]
pub struct GaitCycles {
    current: [Samples; 2],
    last: [Samples; 2],
    previous_percent: [f64; 2],
    /// Completed cycles per side.
    pub completed: [usize; 2],
}

impl GaitCycles {
    /// Files a snapshot; side 0 (left) starts its cycle at φ = 0, side 1 at φ = 0.5.
    pub fn push(&mut self, s: &Snapshot) {
        for side in 0..2 {
            let percent = 100.0 * (s.phase - 0.5 * side as f64).rem_euclid(1.0);
            if percent < self.previous_percent[side] && !self.current[side].is_empty() {
                self.last[side] = std::mem::take(&mut self.current[side]);
                self.completed[side] += 1;
            }
            self.previous_percent[side] = percent;
            self.current[side].push((percent, QUANTITIES.map(|q| q.of(s, side))));
        }
    }

    /// Forgets all cycles (after a reset or a condition change that restarts).
    pub fn clear(&mut self) {
        *self = GaitCycles::default();
    }

    /// Points (percent, value) of `q` on `side` (0 left, 1 right): the last
    /// complete cycle if there is one, else the cycle so far.
    pub fn curve(&self, q: Quantity, side: usize) -> Vec<[f64; 2]> {
        let k = QUANTITIES.iter().position(|x| *x == q).unwrap_or(0);
        let samples = if self.last[side].is_empty() { &self.current[side] } else { &self.last[side] };
        samples.iter().map(|(p, v)| [*p, v[k]]).collect()
    }

    /// The last complete cycle of `side` resampled at 0, 2, …, 100 % (linear
    /// interpolation), per quantity; `None` before the first complete cycle.
    pub fn normalised(&self, side: usize) -> Option<Vec<[f64; 5]>> {
        let s = &self.last[side];
        if s.len() < 2 {
            return None;
        }
        Some(
            (0..=50)
                .map(|i| {
                    let p = 2.0 * i as f64;
                    let j = s.partition_point(|(x, _)| *x < p).clamp(1, s.len() - 1);
                    let ((x0, a), (x1, b)) = (s[j - 1], s[j]);
                    let t = if x1 > x0 { ((p - x0) / (x1 - x0)).clamp(0.0, 1.0) } else { 0.0 };
                    std::array::from_fn(|k| a[k] + t * (b[k] - a[k]))
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normative_curves_pass_through_their_knots_and_wrap() {
        let c = GaitCurves::default();
        for &(x, y) in &c.knee_flexion {
            assert!((Quantity::Knee.normative(x).unwrap() - y).abs() < 1e-9);
        }
        let (x0, y0) = c.knee_flexion[c.knee_flexion.len() - 1];
        let (x1, y1) = (c.knee_flexion[0].0 + 100.0, c.knee_flexion[0].1);
        let mid = 0.5 * (x0 + x1);
        assert!((Quantity::Knee.normative(mid).unwrap() - 0.5 * (y0 + y1)).abs() < 1e-9);
        assert_eq!(Quantity::PelvicTilt.normative(10.0), Quantity::PelvicTilt.normative(60.0));
        assert!(Quantity::Grf.normative(10.0).is_none());
    }
}
