//! Gait events from vertical ground reaction force, per side: initial
//! contact (IC, the force rising through the threshold) and toe-off (TO, the
//! force falling through it).
//!
//! The threshold is a fixed force, [`EventOptions::threshold`] (default
//! 20 N, about 3 % of body weight for a 70 kg adult: above the penalty
//! contact's touch-down noise, well below the loading peak). The crossing
//! time is interpolated linearly between the two samples around it, so the
//! events are finer than the frame rate. A crossing counts only when the new
//! state lasts [`EventOptions::min_duration`] (default 50 ms), which rejects
//! chatter of a foot touching and leaving; that makes the detector report an
//! event that much after it happened.
//!
//! [`EventDetector`] is incremental (one sample at a time, for live views);
//! [`detect_events`] runs it over recorded signals.

use crate::Side;
use serde::Serialize;

/// Detection thresholds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventOptions {
    /// Vertical force, N, above which a foot is in contact.
    pub threshold: f64,
    /// Time, s, a new contact state must last to count.
    pub min_duration: f64,
}

impl Default for EventOptions {
    fn default() -> Self {
        EventOptions {
            threshold: 20.0,
            min_duration: 0.05,
        }
    }
}

/// Kind of a gait event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// Initial contact (foot strike).
    InitialContact,
    /// Toe-off (foot off).
    ToeOff,
}

/// One gait event.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GaitEvent {
    /// The foot.
    pub side: Side,
    /// What happened.
    pub kind: EventKind,
    /// When, s (interpolated between samples).
    pub time: f64,
}

/// Contact-state tracker of one foot.
#[derive(Clone, Debug)]
struct FootDetector {
    /// Confirmed contact state (`None` before the first sample).
    contact: Option<bool>,
    /// A crossing waiting for confirmation: the new state and its time.
    pending: Option<(bool, f64)>,
    /// The previous sample (time, force).
    last: Option<(f64, f64)>,
}

impl FootDetector {
    fn push(&mut self, t: f64, f: f64, o: &EventOptions) -> Option<(bool, f64)> {
        let now = f > o.threshold;
        let mut out = None;
        match (self.contact, self.last) {
            (Some(state), Some((t0, f0))) => {
                match self.pending {
                    Some((p, _)) if p != now => self.pending = None,
                    _ => {}
                }
                if self.pending.is_none() && now != state {
                    let crossing = t0 + (o.threshold - f0) / (f - f0) * (t - t0);
                    self.pending = Some((now, crossing));
                }
                if let Some((p, tc)) = self.pending
                    && t - tc >= o.min_duration
                {
                    self.contact = Some(p);
                    self.pending = None;
                    out = Some((p, tc));
                }
            }
            _ => self.contact = Some(now),
        }
        self.last = Some((t, f));
        out
    }
}

/// Incremental event detector for both feet.
#[derive(Clone, Debug)]
pub struct EventDetector {
    options: EventOptions,
    feet: [FootDetector; 2],
}

impl EventDetector {
    /// A detector with `options`; the first sample sets the initial contact states (no event).
    pub fn new(options: EventOptions) -> EventDetector {
        let foot = FootDetector {
            contact: None,
            pending: None,
            last: None,
        };
        EventDetector {
            options,
            feet: [foot.clone(), foot],
        }
    }

    /// Feeds the vertical ground force of each foot (left, right; N) at time
    /// `t` (s, increasing); returns the events confirmed by this sample, in time order.
    pub fn push(&mut self, t: f64, vertical_force: [f64; 2]) -> Vec<GaitEvent> {
        let mut out: Vec<GaitEvent> = Side::BOTH
            .iter()
            .zip(&mut self.feet)
            .zip(vertical_force)
            .filter_map(|((&side, d), f)| {
                d.push(t, f, &self.options).map(|(on, time)| GaitEvent {
                    side,
                    kind: if on {
                        EventKind::InitialContact
                    } else {
                        EventKind::ToeOff
                    },
                    time,
                })
            })
            .collect();
        out.sort_by(|a, b| a.time.total_cmp(&b.time));
        out
    }

    /// The confirmed contact state of `side` (`None` before the first sample).
    pub fn in_contact(&self, side: Side) -> Option<bool> {
        self.feet[side.index()].contact
    }
}

/// All events of recorded vertical forces `vertical_force[side][frame]` (N)
/// at frame times `time` (s), in time order.
pub fn detect_events(
    time: &[f64],
    vertical_force: &[Vec<f64>; 2],
    options: EventOptions,
) -> Vec<GaitEvent> {
    let mut d = EventDetector::new(options);
    let mut out: Vec<GaitEvent> = (0..time.len())
        .flat_map(|k| d.push(time[k], [vertical_force[0][k], vertical_force[1][k]]))
        .collect();
    out.sort_by(|a, b| a.time.total_cmp(&b.time));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic walking force: contact on [ic, to) of each period, a
    /// half-sine of 700 N, sampled at `hz`.
    fn synthetic(
        period: f64,
        stance: f64,
        offset: f64,
        hz: f64,
        seconds: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let n = (seconds * hz) as usize;
        let t: Vec<f64> = (0..n).map(|k| k as f64 / hz).collect();
        let f = t
            .iter()
            .map(|&t| {
                let p = ((t - offset) / period).rem_euclid(1.0);
                if p < stance {
                    700.0 * (std::f64::consts::PI * p / stance).sin() + 30.0
                } else {
                    0.0
                }
            })
            .collect();
        (t, f)
    }

    #[test]
    fn events_of_a_synthetic_gait_are_found_at_the_generated_times() {
        let (period, stance) = (1.1, 0.62);
        let (t, left) = synthetic(period, stance, 0.2, 240.0, 5.0);
        let (_, right) = synthetic(period, stance, 0.2 + period / 2.0, 240.0, 5.0);
        let events = detect_events(&t, &[left, right], EventOptions::default());
        let ics: Vec<f64> = events
            .iter()
            .filter(|e| e.side == Side::Left && e.kind == EventKind::InitialContact)
            .map(|e| e.time)
            .collect();
        let tos: Vec<f64> = events
            .iter()
            .filter(|e| e.side == Side::Left && e.kind == EventKind::ToeOff)
            .map(|e| e.time)
            .collect();
        // ICs at 0.2 + k·1.1 (the force jumps from 0 to 30 N there); TOs at IC + 0.62·1.1.
        assert_eq!(ics.len(), 5, "{ics:?}");
        for (k, ic) in ics.iter().enumerate() {
            assert!(
                (ic - (0.2 + k as f64 * period)).abs() < 1.0 / 240.0,
                "IC {k} at {ic}"
            );
        }
        for (k, to) in tos.iter().enumerate() {
            assert!(
                (to - (0.2 + (k as f64 + stance) * period)).abs() < 1.0 / 240.0,
                "TO {k} at {to}"
            );
        }
        assert!(events.windows(2).all(|w| w[0].time <= w[1].time));
        assert!(events.iter().any(|e| e.side == Side::Right));
    }

    #[test]
    fn crossings_are_interpolated_between_samples() {
        // A ramp 0 → 100 N over one 0.1 s sample interval crosses 20 N at 0.02 s after it starts.
        let t: Vec<f64> = (0..20).map(|k| k as f64 * 0.1).collect();
        let f: Vec<f64> = t
            .iter()
            .map(|&t| if t < 0.95 { 0.0 } else { 100.0 })
            .collect();
        let events = detect_events(&t, &[f.clone(), vec![0.0; 20]], EventOptions::default());
        assert_eq!(events.len(), 1);
        assert!((events[0].time - 0.92).abs() < 1e-12, "{}", events[0].time);
    }

    #[test]
    fn chatter_shorter_than_the_minimum_duration_is_ignored() {
        let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
        // Contact from 0.3 s with a 20 ms lift-off at 0.5 s.
        let f: Vec<f64> = t
            .iter()
            .map(|&t| {
                if (0.3..1.0).contains(&t) && !(0.5..0.52).contains(&t) {
                    500.0
                } else {
                    0.0
                }
            })
            .collect();
        let events = detect_events(&t, &[f, vec![0.0; 100]], EventOptions::default());
        assert_eq!(events.len(), 1, "{events:?}");
        assert_eq!(events[0].kind, EventKind::InitialContact);
        let strict = detect_events(
            &t,
            &[
                t.iter()
                    .map(|&t| {
                        if (0.3..1.0).contains(&t) && !(0.5..0.52).contains(&t) {
                            500.0
                        } else {
                            0.0
                        }
                    })
                    .collect(),
                vec![0.0; 100],
            ],
            EventOptions {
                min_duration: 0.0,
                ..Default::default()
            },
        );
        assert_eq!(strict.len(), 3, "{strict:?}");
    }
}
