//! Gait cycles: segmentation of the event sequence into strides (initial
//! contact to the next ipsilateral initial contact) and time normalisation
//! to 0–100 % of the cycle (101 points for plots, 51 for the GPS).

use crate::Side;
use crate::error::AnalysisError;
use crate::events::{EventKind, GaitEvent};
use serde::Serialize;

/// Points of the plotting grid (every 1 % of the cycle).
pub const PLOT_POINTS: usize = 101;
/// Points of the index grid (every 2 %, Baker et al. 2009 GPS, Schwartz & Rozumalski 2008 GDI).
pub const INDEX_POINTS: usize = 51;

/// One complete gait cycle of one side; all times in s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Cycle {
    /// The side whose initial contacts bound the cycle.
    pub side: Side,
    /// Initial contact that starts the cycle.
    pub start: f64,
    /// Contralateral toe-off (ends the initial double support).
    pub opposite_toe_off: f64,
    /// Contralateral initial contact (starts the terminal double support).
    pub opposite_contact: f64,
    /// Ipsilateral toe-off (ends the stance phase).
    pub toe_off: f64,
    /// The next ipsilateral initial contact.
    pub end: f64,
}

impl Cycle {
    /// Stride time, s.
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }

    /// Percent of the cycle at time `t`.
    pub fn percent(&self, t: f64) -> f64 {
        100.0 * (t - self.start) / self.duration()
    }
}

/// The complete cycles in `events` (time-ordered), per side in time order:
/// from an initial contact to the next one of the same side, with exactly
/// the walking order IC, opposite TO, opposite IC, TO, IC. Cycles that
/// miss an event (the start and end of a recording, a stumble) are left out.
pub fn segment_cycles(events: &[GaitEvent]) -> Vec<Cycle> {
    let mut out = Vec::new();
    for side in Side::BOTH {
        let ics: Vec<usize> = events
            .iter()
            .enumerate()
            .filter(|(_, e)| e.side == side && e.kind == EventKind::InitialContact)
            .map(|(i, _)| i)
            .collect();
        for w in ics.windows(2) {
            let inner = &events[w[0] + 1..w[1]];
            let kinds: Vec<(bool, EventKind)> =
                inner.iter().map(|e| (e.side == side, e.kind)).collect();
            if kinds
                == [
                    (false, EventKind::ToeOff),
                    (false, EventKind::InitialContact),
                    (true, EventKind::ToeOff),
                ]
            {
                out.push(Cycle {
                    side,
                    start: events[w[0]].time,
                    opposite_toe_off: inner[0].time,
                    opposite_contact: inner[1].time,
                    toe_off: inner[2].time,
                    end: events[w[1]].time,
                });
            }
        }
    }
    out
}

/// `values` sampled at increasing `time` (s), resampled by linear
/// interpolation at `n` evenly spaced times from `start` to `end` inclusive.
pub fn normalise(
    time: &[f64],
    values: &[f64],
    start: f64,
    end: f64,
    n: usize,
) -> Result<Vec<f64>, AnalysisError> {
    if time.len() != values.len() || time.len() < 2 {
        return Err(AnalysisError::Input(format!(
            "normalise: {} times and {} values (need equal lengths, at least 2)",
            time.len(),
            values.len()
        )));
    }
    if end.is_nan() || end <= start || n < 2 || start < time[0] || end > time[time.len() - 1] {
        return Err(AnalysisError::Input(format!(
            "normalise: interval [{start}, {end}] s is not inside the samples [{}, {}] s",
            time[0],
            time[time.len() - 1]
        )));
    }
    let mut k = 0;
    Ok((0..n)
        .map(|i| {
            let t = start + (end - start) * i as f64 / (n - 1) as f64;
            while k + 2 < time.len() && time[k + 1] < t {
                k += 1;
            }
            let s = ((t - time[k]) / (time[k + 1] - time[k])).clamp(0.0, 1.0);
            values[k] + s * (values[k + 1] - values[k])
        })
        .collect())
}

/// Point-wise mean and sample standard deviation (0 for one curve) of equal-length `curves`.
pub fn mean_sd(curves: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let Some(first) = curves.first() else {
        return (vec![], vec![]);
    };
    let n = curves.len() as f64;
    let mean: Vec<f64> = (0..first.len())
        .map(|i| curves.iter().map(|c| c[i]).sum::<f64>() / n)
        .collect();
    let sd = (0..first.len())
        .map(|i| {
            if curves.len() < 2 {
                0.0
            } else {
                (curves.iter().map(|c| (c[i] - mean[i]).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
            }
        })
        .collect();
    (mean, sd)
}

/// Incremental cycle segmentation for live views: feed events as the
/// detector confirms them; a cycle is returned when its closing initial contact arrives.
#[derive(Clone, Debug, Default)]
pub struct CycleTracker {
    /// Events since the oldest still-open initial contact.
    events: Vec<GaitEvent>,
}

impl CycleTracker {
    /// An empty tracker.
    pub fn new() -> CycleTracker {
        CycleTracker::default()
    }

    /// Adds `event` (in time order); returns the cycle it completes, if any.
    pub fn push(&mut self, event: GaitEvent) -> Option<Cycle> {
        self.events.push(event);
        let done = if event.kind == EventKind::InitialContact {
            segment_cycles(&self.events)
                .into_iter()
                .find(|c| c.side == event.side && c.end == event.time)
        } else {
            None
        };
        // Keep only what an open cycle may still need: from the latest initial contact of each side on.
        let keep_from = Side::BOTH
            .iter()
            .map(|&s| {
                self.events
                    .iter()
                    .rposition(|e| e.side == s && e.kind == EventKind::InitialContact)
                    .unwrap_or(0)
            })
            .min()
            .unwrap_or(0);
        self.events.drain(..keep_from);
        done
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(side: Side, kind: EventKind, time: f64) -> GaitEvent {
        GaitEvent { side, kind, time }
    }

    fn walking(cycles: usize) -> Vec<GaitEvent> {
        // Period 1 s, stance 60 %, right half a cycle later.
        let mut e = Vec::new();
        for k in 0..cycles {
            let t = k as f64;
            e.push(ev(Side::Left, EventKind::InitialContact, t));
            e.push(ev(Side::Right, EventKind::ToeOff, t + 0.1));
            e.push(ev(Side::Right, EventKind::InitialContact, t + 0.5));
            e.push(ev(Side::Left, EventKind::ToeOff, t + 0.6));
        }
        e.push(ev(Side::Left, EventKind::InitialContact, cycles as f64));
        e
    }

    #[test]
    fn cycles_are_segmented_from_ic_to_ic() {
        let cycles = segment_cycles(&walking(3));
        let left: Vec<&Cycle> = cycles.iter().filter(|c| c.side == Side::Left).collect();
        let right: Vec<&Cycle> = cycles.iter().filter(|c| c.side == Side::Right).collect();
        assert_eq!((left.len(), right.len()), (3, 2));
        assert_eq!(
            *left[1],
            Cycle {
                side: Side::Left,
                start: 1.0,
                opposite_toe_off: 1.1,
                opposite_contact: 1.5,
                toe_off: 1.6,
                end: 2.0
            }
        );
        assert!((right[0].percent(right[0].toe_off) - 60.0).abs() < 1e-9);
    }

    #[test]
    fn a_missing_event_drops_the_cycle() {
        let mut e = walking(3);
        e.remove(6); // right IC of the second cycle
        let cycles = segment_cycles(&e);
        assert_eq!(cycles.iter().filter(|c| c.side == Side::Left).count(), 2);
    }

    #[test]
    fn the_tracker_returns_the_same_cycles_as_the_batch() {
        let e = walking(4);
        let mut tracker = CycleTracker::new();
        let live: Vec<Cycle> = e.iter().filter_map(|&x| tracker.push(x)).collect();
        let mut batch = segment_cycles(&e);
        batch.sort_by(|a, b| a.end.total_cmp(&b.end));
        assert_eq!(live, batch);
        assert!(tracker.events.len() <= 4);
    }

    #[test]
    fn normalisation_resamples_linearly() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let v = [0.0, 10.0, 20.0, 40.0];
        let r = normalise(&t, &v, 0.5, 2.5, 5).unwrap();
        assert_eq!(r, vec![5.0, 10.0, 15.0, 20.0, 30.0]);
        assert_eq!(normalise(&t, &v, 0.0, 3.0, INDEX_POINTS).unwrap().len(), 51);
        assert!(normalise(&t, &v, 0.0, 3.5, 11).is_err());
        let (m, s) = mean_sd(&[vec![1.0, 2.0], vec![3.0, 2.0]]);
        assert_eq!(m, vec![2.0, 2.0]);
        assert!((s[0] - 2f64.sqrt()).abs() < 1e-12 && s[1] == 0.0);
    }
}
