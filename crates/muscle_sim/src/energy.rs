//! Energy measures: the metabolic energy rate of Bhargava, Pandy & Anderson
//! (2004), "A phenomenological model for estimating metabolic energy
//! consumption in muscle contraction", J. Biomech. 37(1):81–88, and the simple
//! effort `Σ a²` of the paper's energy reward (Eq. 9).
//!
//! Per unit with excitation u (the activation when there are no activation
//! dynamics), slow-twitch fraction r, mass m, fibre velocity v (m/s,
//! lengthening positive), active fibre force `F_CE = a f_L f_V f_max`,
//! isometric force `F_iso = a f_L f_max` and total fibre force
//! `F = F_CE + f_P f_max` (all N, along the fibre):
//! - activation heat `Ȧ = m (A_s r sin(πu/2) + A_f (1 − r)(1 − cos(πu/2)))`,
//!   A_s = 40, A_f = 133 W/kg;
//! - maintenance heat `Ṁ = m L(l̃) (M_s r sin(πu/2) + M_f (1 − r)(1 − cos(πu/2)))`,
//!   M_s = 74, M_f = 111 W/kg, `L` piecewise linear through (0, 0.5),
//!   (0.5, 0.5), (1, 1), (1.5, 0), (2, 0) and constant outside;
//! - shortening heat `Ṡ = −α v` with `α = 0.16 F_iso + 0.18 F` when shortening
//!   (v ≤ 0) and `α = 0.157 F` when lengthening;
//! - mechanical work rate `Ẇ = −F_CE v`.
//!
//! `Ė = Ȧ + Ṁ + Ṡ + Ẇ` (W), without the basal rate and without the optional
//! clamps some implementations add. Muscle mass `m = ρ f_max l_opt / σ` with
//! ρ = 1059.7 kg/m³ and specific tension σ = 25 N/cm², from the parameters in
//! effect (a weakened or contracted unit is lighter, as in the original code).

use crate::data::{MuscleData, Stage};
use crate::error::MuscleError;
use crate::law::MtuParams;
use crate::model::{MuscleModel, check_unit_interval};
use std::f64::consts::FRAC_PI_2;

/// Constants of the Bhargava et al. (2004) model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bhargava2004 {
    /// Activation heat constant of slow-twitch fibres, W/kg (40).
    pub activation_slow: f64,
    /// Activation heat constant of fast-twitch fibres, W/kg (133).
    pub activation_fast: f64,
    /// Maintenance heat constant of slow-twitch fibres, W/kg (74).
    pub maintenance_slow: f64,
    /// Maintenance heat constant of fast-twitch fibres, W/kg (111).
    pub maintenance_fast: f64,
    /// Specific tension, N/m² (25 N/cm²).
    pub specific_tension: f64,
    /// Muscle density, kg/m³ (1059.7).
    pub density: f64,
}

impl Default for Bhargava2004 {
    fn default() -> Self {
        Bhargava2004 {
            activation_slow: 40.0,
            activation_fast: 133.0,
            maintenance_slow: 74.0,
            maintenance_fast: 111.0,
            specific_tension: 0.25e6,
            density: 1059.7,
        }
    }
}

/// The length dependence of the maintenance heat.
fn maintenance_length_factor(l: f64) -> f64 {
    const X: [f64; 5] = [0.0, 0.5, 1.0, 1.5, 2.0];
    const Y: [f64; 5] = [0.5, 0.5, 1.0, 0.0, 0.0];
    if l <= X[0] {
        return Y[0];
    }
    for k in 1..X.len() {
        if l <= X[k] {
            let t = (l - X[k - 1]) / (X[k] - X[k - 1]);
            return Y[k - 1] + t * (Y[k] - Y[k - 1]);
        }
    }
    Y[X.len() - 1]
}

/// The heat and work rates of one unit, W.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyRate {
    /// Activation heat rate Ȧ.
    pub activation: f64,
    /// Maintenance heat rate Ṁ.
    pub maintenance: f64,
    /// Shortening heat rate Ṡ.
    pub shortening: f64,
    /// Mechanical work rate Ẇ of the contractile element.
    pub work: f64,
}

impl EnergyRate {
    /// Ė = Ȧ + Ṁ + Ṡ + Ẇ, W.
    pub fn total(&self) -> f64 {
        self.activation + self.maintenance + self.shortening + self.work
    }
}

impl Bhargava2004 {
    /// Mass of a unit with force-law parameters `p` (those in effect,
    /// [`MuscleData::params`]), kg.
    pub fn muscle_mass(&self, p: &MtuParams) -> f64 {
        self.density * p.f_max * p.l_opt / self.specific_tension
    }

    /// Energy rates of every unit at the last [`crate::update()`] into `out`
    /// (length M); returns the total, W. `excitation` (length M, in [0, 1])
    /// drives the heat terms; `None` uses the activations.
    pub fn rates(
        &self,
        model: &MuscleModel,
        data: &MuscleData,
        excitation: Option<&[f64]>,
        out: &mut [EnergyRate],
    ) -> Result<f64, MuscleError> {
        let m = model.units.len();
        if data.stage == Stage::Empty || !data.forces_current {
            return Err(MuscleError::Usage(
                "energy rates need the muscle state and forces: call update (or set_activations after update_geometry) first".into(),
            ));
        }
        if out.len() != m {
            return Err(MuscleError::Shape {
                what: "energy output",
                got: out.len(),
                expected: m,
            });
        }
        if let Some(u) = excitation {
            if u.len() != m {
                return Err(MuscleError::Shape {
                    what: "excitation",
                    got: u.len(),
                    expected: m,
                });
            }
            check_unit_interval("excitation", u)?;
        }
        let mut total = 0.0;
        for (mi, unit) in model.units.iter().enumerate() {
            let a = data.activation[mi];
            let u = excitation.map_or(a, |e| e[mi]);
            let s = &data.fiber[mi];
            let f_max = data.params[mi].f_max;
            let mass = self.muscle_mass(&data.params[mi]);
            let r = unit.type1_fraction;
            let slow = r * (FRAC_PI_2 * u).sin();
            let fast = (1.0 - r) * (1.0 - (FRAC_PI_2 * u).cos());
            let f_iso = a * s.f_l * f_max;
            let f_ce = f_iso * s.f_v;
            let f_fiber = f_ce + s.f_p * f_max;
            let v = s.fiber_velocity;
            let alpha = if v <= 0.0 {
                0.16 * f_iso + 0.18 * f_fiber
            } else {
                0.157 * f_fiber
            };
            let e = EnergyRate {
                activation: mass * (self.activation_slow * slow + self.activation_fast * fast),
                maintenance: mass
                    * maintenance_length_factor(s.norm_length)
                    * (self.maintenance_slow * slow + self.maintenance_fast * fast),
                shortening: -alpha * v,
                work: -f_ce * v,
            };
            total += e.total();
            out[mi] = e;
        }
        Ok(total)
    }
}

/// The effort `Σ a²` of activations `a`.
pub fn effort(activations: &[f64]) -> f64 {
    activations.iter().map(|a| a * a).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maintenance_factor_is_the_published_polyline() {
        for (x, y) in [
            (-1.0, 0.5),
            (0.25, 0.5),
            (0.75, 0.75),
            (1.0, 1.0),
            (1.25, 0.5),
            (1.5, 0.0),
            (3.0, 0.0),
        ] {
            assert!((maintenance_length_factor(x) - y).abs() < 1e-15, "L({x})");
        }
    }
}
