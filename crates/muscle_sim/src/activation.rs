//! Optional first-order activation dynamics: excitation `u` → activation `a`.
//!
//! Thelen (2003), "Adjustment of muscle mechanics model parameters to simulate
//! dynamic contractions in older adults", J. Biomech. Eng. 125:70–77, Eqs. 1–2
//! (after Winters 1995): `ȧ = (u − a) / τ(u, a)` with
//! `τ = τ_act (0.5 + 1.5 a)` while activating (`u > a`) and
//! `τ = τ_deact / (0.5 + 1.5 a)` while deactivating, τ_act = 10 ms,
//! τ_deact = 40 ms. The original GaitNet code offers the same law behind its
//! `use_excitation` flag (off by default); without it the controller's output
//! is the activation itself, and so it is here unless this module is used.
//!
//! Integration: over a step `h` the time constant is frozen at its value at the
//! start of the step and the linear ODE is solved exactly,
//! `a ← u + (a − u) exp(−h / τ)`, which is unconditionally stable and keeps
//! `a` between its old value and `u` (so within [0, 1]) for any `h`.

use crate::error::MuscleError;

/// Activation and deactivation time constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActivationDynamics {
    /// Activation time constant τ_act, s (10 ms).
    pub tau_activation: f64,
    /// Deactivation time constant τ_deact, s (40 ms).
    pub tau_deactivation: f64,
}

impl Default for ActivationDynamics {
    fn default() -> Self {
        ActivationDynamics {
            tau_activation: 0.010,
            tau_deactivation: 0.040,
        }
    }
}

impl ActivationDynamics {
    /// The time constant τ(u, a), s.
    #[inline]
    pub fn time_constant(&self, excitation: f64, activation: f64) -> f64 {
        if excitation > activation {
            self.tau_activation * (0.5 + 1.5 * activation)
        } else {
            self.tau_deactivation / (0.5 + 1.5 * activation)
        }
    }

    /// Advances `activation` by `h` seconds under `excitation` (both length M,
    /// values in [0, 1]). Allocation-free.
    pub fn step(
        &self,
        excitation: &[f64],
        activation: &mut [f64],
        h: f64,
    ) -> Result<(), MuscleError> {
        if excitation.len() != activation.len() {
            return Err(MuscleError::Shape {
                what: "excitation",
                got: excitation.len(),
                expected: activation.len(),
            });
        }
        if !(h.is_finite() && h >= 0.0) {
            return Err(MuscleError::Value {
                what: "time step",
                index: 0,
                value: h,
                reason: "must be finite and ≥ 0",
            });
        }
        if !(self.tau_activation > 0.0
            && self.tau_deactivation > 0.0
            && self.tau_activation.is_finite()
            && self.tau_deactivation.is_finite())
        {
            return Err(MuscleError::Usage(format!(
                "activation time constants must be positive and finite, got {} and {}",
                self.tau_activation, self.tau_deactivation
            )));
        }
        crate::model::check_unit_interval("excitation", excitation)?;
        crate::model::check_unit_interval("activation", activation)?;
        for (a, &u) in activation.iter_mut().zip(excitation) {
            let tau = self.time_constant(u, *a);
            *a = u + (*a - u) * (-h / tau).exp();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates a single unit from `a0` under constant `u` until time `t`.
    fn run(u: f64, a0: f64, t: f64, h: f64) -> f64 {
        let d = ActivationDynamics::default();
        let mut a = [a0];
        let n = (t / h).round() as usize;
        for _ in 0..n {
            d.step(&[u], &mut a, h).unwrap();
        }
        a[0]
    }

    #[test]
    fn rise_and_decay_times_match_closed_form() {
        // Activation from 0 under u = 1: t(A) = τ_act (−1.5 A − 2 ln(1 − A)).
        let a_target: f64 = 0.9;
        let t = 0.010 * (-1.5 * a_target - 2.0 * (1.0 - a_target).ln());
        let a = run(1.0, 0.0, t, 1e-6);
        assert!((a - a_target).abs() < 1e-4, "a({t}) = {a}");
        // Deactivation from 1 under u = 0: t(A) = 2 τ_deact ln((0.5 + 1.5 A) / (2 A)).
        let a_target: f64 = 0.1;
        let t = 2.0 * 0.040 * ((0.5 + 1.5 * a_target) / (2.0 * a_target)).ln();
        let a = run(0.0, 1.0, t, 1e-6);
        assert!((a - a_target).abs() < 1e-4, "a({t}) = {a}");
    }

    #[test]
    fn large_steps_stay_bounded() {
        let a = run(1.0, 0.0, 0.5, 0.1);
        assert!(a > 0.999 && a <= 1.0);
        let a = run(0.0, 1.0, 1.0, 0.25);
        assert!((0.0..0.01).contains(&a));
    }

    #[test]
    fn bad_inputs_are_errors() {
        let d = ActivationDynamics::default();
        let mut a = [0.5];
        assert!(matches!(
            d.step(&[1.5], &mut a, 0.01),
            Err(MuscleError::Value { .. })
        ));
        assert!(matches!(
            d.step(&[0.5, 0.5], &mut a, 0.01),
            Err(MuscleError::Shape { .. })
        ));
        assert!(d.step(&[0.5], &mut a, f64::NAN).is_err());
    }
}
