//! Variable phase stepping (paper §4.1).
//!
//! Two clocks run per gait cycle: the normalised time `t̂ ∈ [0, 1)` advances
//! at the fixed rate `dt / T`, and the phase `φ ∈ [0, 1]` advances by
//! `dt / T + Δφ`, where the policy chooses `Δφ`. They are re-synchronised at
//! the end of every cycle by the paper's clipping rule: if `t̂` reaches 1
//! before `φ` does, `φ` jumps to 1; if `φ` reaches 1 first, it is held at 1
//! until `t̂` ends the cycle. The phase never runs backwards (the increment
//! is floored at zero, as the original floors its time step).

/// The phase clock of one episode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseClock {
    /// Completed gait cycles.
    pub cycle: i64,
    /// Normalised time in the current cycle, [0, 1).
    pub t_hat: f64,
    /// Phase in the current cycle, [0, 1].
    pub phi: f64,
}

impl PhaseClock {
    /// A clock at the start of cycle 0 with phase and normalised time `phase`.
    pub fn new(phase: f64) -> PhaseClock {
        PhaseClock {
            cycle: 0,
            t_hat: phase,
            phi: phase,
        }
    }

    /// Advances by `dt_over_period` (`dt / T`) with the policy's phase
    /// increment `delta_phi` (cycles). Returns true when a cycle ended.
    pub fn advance(&mut self, dt_over_period: f64, delta_phi: f64) -> bool {
        let phi_next = (self.phi + (dt_over_period + delta_phi).max(0.0)).min(1.0);
        self.t_hat += dt_over_period;
        if self.t_hat >= 1.0 {
            // End of the cycle: φ jumps to 1 and both clocks wrap together.
            self.cycle += 1;
            self.t_hat -= 1.0;
            self.phi = self.t_hat;
            return true;
        }
        self.phi = phi_next;
        false
    }

    /// Cycles since the episode's cycle 0 at the current phase: the argument of the reference motion.
    pub fn reference_phase(&self) -> f64 {
        self.cycle as f64 + self.phi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_follows_time_without_increments() {
        let mut c = PhaseClock::new(0.0);
        for _ in 0..10 {
            c.advance(0.05, 0.0);
        }
        assert!((c.phi - 0.5).abs() < 1e-12 && (c.t_hat - 0.5).abs() < 1e-12);
    }

    #[test]
    fn late_phase_jumps_to_the_cycle_end() {
        // φ lags behind t̂; when t̂ wraps, φ is synchronised.
        let mut c = PhaseClock::new(0.9);
        c.phi = 0.8;
        let ended = c.advance(0.15, 0.0);
        assert!(ended);
        assert_eq!(c.cycle, 1);
        assert!((c.t_hat - 0.05).abs() < 1e-12 && (c.phi - 0.05).abs() < 1e-12);
    }

    #[test]
    fn early_phase_is_held_at_one() {
        let mut c = PhaseClock::new(0.8);
        c.advance(0.05, 0.3);
        assert_eq!(c.phi, 1.0);
        c.advance(0.05, 0.3);
        assert_eq!(c.phi, 1.0);
        assert_eq!(c.cycle, 0);
        assert!((c.t_hat - 0.9).abs() < 1e-12);
        assert!(c.advance(0.15, 0.0));
        assert!((c.phi - 0.05).abs() < 1e-12);
    }

    #[test]
    fn phase_never_runs_backwards() {
        let mut c = PhaseClock::new(0.3);
        c.advance(0.05, -1.0);
        assert_eq!(c.phi, 0.3);
    }
}
