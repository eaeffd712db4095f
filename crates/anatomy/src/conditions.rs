//! The condition vector (paper §3, Eq. 2): every input a user, a file or a
//! network sets, with its stable name, admissible range and default.
//!
//! - `C_anatomy` = (C_body: the ten [`crate::scaling::BODY_PARAMETERS`],
//!   `body.<name>`; then `weakness.<unit>` for every unit; then
//!   `contracture.<unit>` for every unit, in the model's unit order).
//! - `C_gait` = (`gait.stride`, `gait.cadence`): ratios to the reference gait.
//!
//! The names and ranges are those of the environment (`csn_runtime::Conditions`),
//! which lists the same gait and muscle entries (gait first); this module
//! adds the body parameters and is the model-level source of truth.

use crate::error::AnatomyError;
use crate::model::Anatomy;
use crate::scaling::BODY_PARAMETERS;

/// A closed interval of admissible values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Range {
    /// The interval [lo, hi].
    pub const fn new(lo: f64, hi: f64) -> Range {
        Range { lo, hi }
    }

    /// Checks `value` (finite, in range); the error names the entry `name`.
    pub fn check(&self, name: &str, value: f64) -> Result<(), AnatomyError> {
        if value.is_finite() && (self.lo..=self.hi).contains(&value) {
            Ok(())
        } else {
            Err(AnatomyError::Parameter {
                name: name.to_string(),
                value,
                lo: self.lo,
                hi: self.hi,
            })
        }
    }
}

/// Weakness c_w (scales f_max). The lower bound keeps f_max > 0, which the
/// muscle engine requires (it rejects c_w = 0; the paper samples weakness
/// down to near-paralysis, not to zero force).
pub const WEAKNESS_RANGE: Range = Range::new(0.05, 1.0);
/// Contracture c_c (scales optimal fibre and tendon slack lengths), the muscle engine's range.
pub const CONTRACTURE_RANGE: Range = Range::new(0.5, 1.0);
/// Stride ratio to the reference gait (paper §6: ±25 %).
pub const STRIDE_RANGE: Range = Range::new(0.75, 1.25);
/// Cadence ratio to the reference gait (paper §6: ±25 %).
pub const CADENCE_RANGE: Range = Range::new(0.75, 1.25);

/// One entry of a condition vector.
#[derive(Clone, Debug, PartialEq)]
pub struct ConditionEntry {
    /// Stable name, e.g. `body.thigh_l`, `weakness.L_soleus_1`, `gait.stride`.
    pub name: String,
    /// Admissible values.
    pub range: Range,
    /// The healthy, unscaled value (1 for every entry).
    pub default: f64,
}

impl ConditionEntry {
    fn new(name: String, range: Range) -> ConditionEntry {
        ConditionEntry {
            name,
            range,
            default: 1.0,
        }
    }
}

/// `C_anatomy` for `anatomy`: the ten body parameters, then weakness and
/// contracture per unit in the model's unit order.
pub fn anatomy_conditions(anatomy: &Anatomy) -> Vec<ConditionEntry> {
    let units = anatomy.muscles.units();
    let body = BODY_PARAMETERS
        .iter()
        .map(|p| ConditionEntry::new(p.name.to_string(), p.range));
    let weakness = units
        .iter()
        .map(|u| ConditionEntry::new(format!("weakness.{}", u.name), WEAKNESS_RANGE));
    let contracture = units
        .iter()
        .map(|u| ConditionEntry::new(format!("contracture.{}", u.name), CONTRACTURE_RANGE));
    body.chain(weakness).chain(contracture).collect()
}

/// `C_gait`: stride and cadence ratios.
pub fn gait_conditions() -> Vec<ConditionEntry> {
    vec![
        ConditionEntry::new("gait.stride".into(), STRIDE_RANGE),
        ConditionEntry::new("gait.cadence".into(), CADENCE_RANGE),
    ]
}
