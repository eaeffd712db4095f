//! The musculotendon force law: from the path length `L` (m) and lengthening
//! velocity `L̇` (m/s) of a unit to its tendon force
//! `F = f_max (a · f_L(l̃) · f_V(ṽ) + f_P(l̃)) · cos α` (N), Eq. 1 of the paper
//! with the pennation projection. The tendon is rigid in the GaitNet law; the
//! physiological law may give long tendons elasticity ([`crate::tendon`]),
//! with the force still affine in the activation.
//!
//! Normalisation (both laws): with optimal fibre length `l_opt` and tendon
//! slack length `l_s` in metres, the fibre's projection on the line of action
//! is `x = L − l_s`, the normalised fibre length `l̃ = l_M / l_opt`.
//!
//! - [`ForceLaw::GaitNet`]: no pennation and no force–velocity term, so
//!   `l̃ = (L − l_s) / l_opt`. With `l_opt = lm · L0`, `l_s = lt · L0` this is
//!   the original's `x = (L/L0 − lt) / lm` (L0: zero-pose path length).
//! - [`ForceLaw::Physiological`]: De Groote et al. (2016) curves, constant
//!   fibre thickness pennation `l_M sin α = l_opt sin α_opt`, so
//!   `l_M = √(x² + h²)`, `cos α = x / l_M` and the fibre velocity is
//!   `v_M = L̇ cos α`; `ṽ = v_M / (v_max l_opt)` with `v_max` in optimal
//!   lengths per second. When `x ≤ 0` the tendon is slack and the force is 0.
//!   Beyond the maximal shortening speed (`ṽ < −1`) the force–velocity
//!   multiplier is 0 rather than negative (a fibre cannot push). With an
//!   [`ElasticTendon`], units whose tendon is long enough instead take the
//!   balance of fibre and tendon of [`crate::tendon`]: then `l̃`, `f_L`, `f_P`
//!   and `cos α` are those of full activation, `f_V` is taken at the fibre's
//!   share of the path velocity, and `F(a) = F(0) + a (F(1) − F(0))`.

use crate::curves::{DeGrooteCurves, GaitNetCurves, PassiveCurve};
use crate::lanes;
use crate::tendon::{
    Balance, BalanceTask, ElasticTendon, FibreCurves, Solved, balance, cold_start,
    is_slack_at_rest, max_projection, slack_balance, solve_batch, solve_one,
};

/// The physiological force law (De Groote et al. 2016 curves, pennation, force–velocity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysiologicalLaw {
    /// The dimensionless curves.
    pub curves: DeGrooteCurves,
    /// Maximal contraction velocity, optimal fibre lengths per second
    /// (10 in De Groote et al. 2016).
    pub max_contraction_velocity: f64,
    /// Elastic tendons (`None`: every tendon rigid).
    pub tendon: Option<ElasticTendon>,
}

impl Default for PhysiologicalLaw {
    /// De Groote et al. 2016's curves, v_max = 10 l_opt/s, rigid tendons.
    fn default() -> Self {
        PhysiologicalLaw {
            curves: DeGrooteCurves::default(),
            max_contraction_velocity: 10.0,
            tendon: None,
        }
    }
}

/// Which force law a muscle model uses (one law per model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ForceLaw {
    /// The Generative GaitNet law: Gaussian active and exponential passive
    /// force–length curves, no force–velocity, no pennation.
    GaitNet(GaitNetCurves),
    /// De Groote et al. (2016) curves with force–velocity and pennation.
    Physiological(PhysiologicalLaw),
}

impl Default for ForceLaw {
    /// The GaitNet-compatible law with the GaitNet constants.
    fn default() -> Self {
        ForceLaw::GaitNet(GaitNetCurves::default())
    }
}

impl ForceLaw {
    /// Checks the law's constants.
    pub(crate) fn validate(&self) -> Result<(), String> {
        match self {
            ForceLaw::GaitNet(c) => c.validate(),
            ForceLaw::Physiological(p) => {
                p.curves.validate()?;
                if !(p.max_contraction_velocity.is_finite() && p.max_contraction_velocity > 0.0) {
                    return Err(format!(
                        "max_contraction_velocity must be positive, got {}",
                        p.max_contraction_velocity
                    ));
                }
                p.tendon.as_ref().map_or(Ok(()), ElasticTendon::validate)
            }
        }
    }
}

/// The parameters of one unit after its conditions are applied, in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MtuParams {
    /// Maximal isometric force, N (weakness applied).
    pub f_max: f64,
    /// Optimal fibre length, m (contracture applied).
    pub l_opt: f64,
    /// Tendon slack length, m (contracture applied).
    pub l_slack: f64,
    /// Pennation height `l_opt sin α_opt`, m (physiological law only).
    pub pennation_height: f64,
}

impl MtuParams {
    /// The parameters of a unit with pennation angle `pennation` (rad) at the
    /// optimal fibre length; forces in N, lengths in m.
    pub fn new(f_max: f64, l_opt: f64, l_slack: f64, pennation: f64) -> MtuParams {
        MtuParams {
            f_max,
            l_opt,
            l_slack,
            pennation_height: l_opt * pennation.sin(),
        }
    }
}

/// The state of a unit's fibre and its tendon-force coefficients.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FiberState {
    /// Normalised fibre length `l̃ = l_M / l_opt` (elastic tendon: at full activation).
    pub norm_length: f64,
    /// Normalised fibre length at rest (a = 0): with an elastic tendon the
    /// fibre is longer at rest than at full activation; otherwise `norm_length`.
    pub rest_norm_length: f64,
    /// Fibre lengthening velocity `v_M`, m/s (negative when shortening).
    pub fiber_velocity: f64,
    /// Cosine of the pennation angle (1 for the GaitNet law).
    pub cos_pennation: f64,
    /// Active force–length multiplier `f_L(l̃)`.
    pub f_l: f64,
    /// Force–velocity multiplier `f_V(ṽ)` (1 for the GaitNet law).
    pub f_v: f64,
    /// Passive multiplier `f_P(l̃)`.
    pub f_p: f64,
    /// Tendon force per unit activation, `f_max f_L f_V cos α`, N (elastic
    /// tendon: `F(1) − F(0)`).
    pub active_force: f64,
    /// Passive tendon force `f_max f_P cos α`, N (elastic tendon: `F(0)`).
    pub passive_force: f64,
    /// `∂ active_force / ∂L̇` at the current length, N·s/m per unit
    /// activation: the force–velocity relation's damping (0 for the GaitNet
    /// law, a slack tendon, or beyond the maximal shortening speed; elastic
    /// tendon: the rigid-fibre bound `f_max f_L cos α ∂f_V/∂L̇`, which the
    /// tendon's give only lowers).
    pub active_damping: f64,
}

impl FiberState {
    /// Normalised fibre length at activation `a`: `rest + a (full − rest)`,
    /// the interpolation of the elastic tendon's force (exact for rigid tendons).
    #[inline]
    pub fn norm_length_at(&self, a: f64) -> f64 {
        self.rest_norm_length + a * (self.norm_length - self.rest_norm_length)
    }
}

/// A force law with its constant factors precomputed (the form used in the hot path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PreparedLaw {
    law: ForceLaw,
    /// The passive curve.
    passive: PassiveCurve,
}

impl ForceLaw {
    /// Precomputes the law's constant factors.
    pub(crate) fn prepare(&self) -> PreparedLaw {
        let passive = match self {
            ForceLaw::GaitNet(c) => PassiveCurve::new(c.k_pe, c.e_mo, c.passive_cap_beyond),
            ForceLaw::Physiological(p) => {
                PassiveCurve::new(p.curves.k_pe, p.curves.e0, p.curves.passive_cap_beyond)
            }
        };
        PreparedLaw {
            law: *self,
            passive,
        }
    }

    /// Evaluates the law for a unit with parameters `p` at path length
    /// `length` (m) and lengthening velocity `velocity` (m/s).
    pub fn evaluate(&self, p: &MtuParams, length: f64, velocity: f64) -> FiberState {
        self.prepare().evaluate(p, length, velocity)
    }

    /// The normalised fibre length at full activation of an isometric unit
    /// with parameters `p` at path length `length` (m): `evaluate(p, length,
    /// 0).norm_length`, without the balance at rest an elastic tendon's
    /// state also needs.
    pub fn isometric_norm_length(&self, p: &MtuParams, length: f64) -> f64 {
        self.isometric_norm_lengths(p, &[length], &mut [f64::NAN])[0]
    }

    /// [`ForceLaw::isometric_norm_length`] at each of `lengths` (m), an
    /// elastic tendon's balances solved together in lanes. `projections`
    /// (one per length) holds where each balance starts, the fibre's
    /// projection x in m (a value outside the balance's bracket, e.g. NaN:
    /// the cold start), and receives where it ended, to start a call at
    /// nearby parameters from: the roots are the cold solve's to within the
    /// balance's tolerance.
    pub fn isometric_norm_lengths(
        &self,
        p: &MtuParams,
        lengths: &[f64],
        projections: &mut [f64],
    ) -> Vec<f64> {
        assert_eq!(
            lengths.len(),
            projections.len(),
            "one start projection per path length"
        );
        let prepared = self.prepare();
        let Some((law, tendon)) = prepared
            .elastic_tendon()
            .filter(|(_, t)| !t.is_rigid_for(p))
        else {
            return lengths
                .iter()
                .map(|&l| prepared.evaluate(p, l, 0.0).norm_length)
                .collect();
        };
        let curves = FibreCurves {
            active: &law.curves,
            passive: &prepared.passive,
            tendon,
        };
        let pulling: Vec<usize> = (0..lengths.len())
            .filter(|&k| lengths[k] > p.l_slack * tendon.slack_end())
            .collect();
        let tasks: Vec<BalanceTask> = pulling
            .iter()
            .map(|&k| {
                let (length, start) = (lengths[k], projections[k]);
                let inside = start > 0.0 && start < max_projection(tendon, p, length);
                BalanceTask {
                    params: *p,
                    length,
                    drive: 1.0,
                    start: if inside {
                        start
                    } else {
                        cold_start(&curves, p, length, 1.0)
                    },
                }
            })
            .collect();
        let mut solved = vec![Solved::default(); tasks.len()];
        solve_batch::<true>(&curves, &tasks, &mut solved);
        let mut out: Vec<f64> = lengths
            .iter()
            .map(|_| slack_tendon_state(p).norm_length)
            .collect();
        for ((&k, task), solved) in pulling.iter().zip(&tasks).zip(&mut solved) {
            if solved.bisected || !solved.stable {
                // As a warm start elsewhere: the cold start's root.
                *solved = solve_one(
                    &curves,
                    &BalanceTask {
                        start: cold_start(&curves, p, task.length, 1.0),
                        ..*task
                    },
                );
            }
            out[k] = solved.balance.norm_length;
            projections[k] = solved.balance.projection;
        }
        out
    }
}

impl PreparedLaw {
    /// The passive multiplier (the same curve as the laws' `passive_force_length`).
    #[inline]
    fn passive(&self, l: f64) -> f64 {
        self.passive.eval(l)
    }

    /// See [`ForceLaw::evaluate`].
    #[inline]
    pub(crate) fn evaluate(&self, p: &MtuParams, length: f64, velocity: f64) -> FiberState {
        let x = length - p.l_slack;
        match &self.law {
            ForceLaw::GaitNet(c) => {
                let l = x / p.l_opt;
                let f_l = c.active_force_length(l);
                let f_p = self.passive(l);
                FiberState {
                    norm_length: l,
                    rest_norm_length: l,
                    fiber_velocity: velocity,
                    cos_pennation: 1.0,
                    f_l,
                    f_v: 1.0,
                    f_p,
                    active_force: p.f_max * f_l,
                    passive_force: p.f_max * f_p,
                    active_damping: 0.0,
                }
            }
            ForceLaw::Physiological(PhysiologicalLaw {
                tendon: Some(tendon),
                ..
            }) if !tendon.is_rigid_for(p) => self.elastic(tendon, p, length, velocity),
            ForceLaw::Physiological(law) => {
                self.rigid_physiological(law, &[*p], &[length], &[velocity])[0]
            }
        }
    }

    /// The physiological law with a rigid tendon for `N` units at once (one
    /// unit is the single lane: the same bits).
    #[inline(always)]
    fn rigid_physiological<const N: usize>(
        &self,
        law: &PhysiologicalLaw,
        p: &[MtuParams; N],
        length: &[f64; N],
        velocity: &[f64; N],
    ) -> [FiberState; N] {
        let mut x = [0.0; N];
        let mut l_m = [0.0; N];
        let mut l = [0.0; N];
        for i in 0..N {
            x[i] = length[i] - p[i].l_slack;
            let h = p[i].pennation_height;
            l_m[i] = (x[i] * x[i] + h * h).sqrt();
            l[i] = l_m[i] / p[i].l_opt;
        }
        let (f_l, _) = law.curves.active_force_length_with_slope_lanes(l);
        let (f_p, _) = self.passive.eval_with_slope_lanes(l);
        std::array::from_fn(|i| {
            let (p, h) = (&p[i], p[i].pennation_height);
            if x[i] <= 0.0 {
                // Slack tendon: the fibre cannot transmit force.
                return FiberState {
                    norm_length: h / p.l_opt,
                    rest_norm_length: h / p.l_opt,
                    f_v: 1.0,
                    ..FiberState::default()
                };
            }
            let cos_a = x[i] / l_m[i];
            let fv = FibreVelocity::of(law, p, cos_a, velocity[i]);
            let (v_m, f_v) = (fv.v_m, fv.f_v);
            FiberState {
                norm_length: l[i],
                rest_norm_length: l[i],
                fiber_velocity: v_m,
                cos_pennation: cos_a,
                f_l: f_l[i],
                f_v,
                f_p: f_p[i],
                active_force: p.f_max * f_l[i] * f_v * cos_a,
                passive_force: p.f_max * f_p[i] * cos_a,
                active_damping: p.f_max * f_l[i] * cos_a * fv.drive_rate,
            }
        })
    }
}

impl PreparedLaw {
    /// The elastic tendon of a physiological law that has one.
    fn elastic_tendon(&self) -> Option<(&PhysiologicalLaw, &ElasticTendon)> {
        match &self.law {
            ForceLaw::Physiological(
                law @ PhysiologicalLaw {
                    tendon: Some(tendon),
                    ..
                },
            ) => Some((law, tendon)),
            _ => None,
        }
    }

    /// The physiological law with an elastic tendon ([`crate::tendon`]).
    fn elastic(
        &self,
        tendon: &ElasticTendon,
        p: &MtuParams,
        length: f64,
        velocity: f64,
    ) -> FiberState {
        let ForceLaw::Physiological(law) = &self.law else {
            unreachable!("elastic tendons belong to the physiological law")
        };
        if length <= p.l_slack * tendon.slack_end() {
            return slack_tendon_state(p);
        }
        let curves = FibreCurves {
            active: &law.curves,
            passive: &self.passive,
            tendon,
        };
        let rest = balance(&curves, p, length, 0.0, None);
        let isometric = balance(&curves, p, length, 1.0, None);
        let fv = fibre_velocity(law, p, &isometric, velocity);
        let full = match full_balance_start(&isometric, fv.v_m, fv.f_v) {
            FullBalance::Isometric => isometric,
            FullBalance::Rest => rest_as_full(law, &rest),
            FullBalance::From(start) => balance(&curves, p, length, fv.f_v, Some(start)),
        };
        elastic_state(p, &rest, &full, &fv)
    }

    /// [`ForceLaw::evaluate`] for every unit, of parameters `params(m)`, at
    /// path lengths `length` and lengthening velocities `velocity` into
    /// `fiber` (all of the units' length), the elastic tendons' balances batched in lanes
    /// and started from the unit's balances of the last call, moved to first
    /// order in the length change, where `ws` has them. A warm-started balance
    /// that needs bisection or ends on an unstable branch (where a path may
    /// have several roots) is solved again from the cold start, so both give
    /// the cold solve's root to within the balance's tolerance.
    /// Allocation-free once `ws` has the model's size.
    pub(crate) fn evaluate_units(
        &self,
        params: impl Fn(usize) -> MtuParams,
        length: &[f64],
        velocity: &[f64],
        fiber: &mut [FiberState],
        ws: &mut LawWorkspace,
    ) {
        let Some((law, tendon)) = self.elastic_tendon() else {
            for mi in 0..length.len() {
                fiber[mi] = self.evaluate(&params(mi), length[mi], velocity[mi]);
            }
            return;
        };
        let curves = FibreCurves {
            active: &law.curves,
            passive: &self.passive,
            tendon,
        };
        ws.clear();
        // 1. Rigid and slack units at once; the elastic ones' balances at rest and at full activation as tasks.
        for mi in 0..length.len() {
            let (p, l) = (&params(mi), length[mi]);
            if tendon.is_rigid_for(p) {
                ws.rigid.push(mi);
                continue;
            }
            if l <= p.l_slack * tendon.slack_end() {
                fiber[mi] = slack_tendon_state(p);
                ws.warm[mi] = None;
                continue;
            }
            let x_max = max_projection(tendon, p, l);
            let warm = ws.warm[mi];
            let predicted = |(x, share): (f64, f64), from: f64| {
                Some(x + share * (l - from)).filter(|x| *x > 0.0 && *x < x_max)
            };
            let rest = (!is_slack_at_rest(p, x_max)).then(|| {
                let warm_start = warm.and_then(|w| w.rest.and_then(|r| predicted(r, w.length)));
                let start = warm_start.unwrap_or_else(|| cold_start(&curves, p, l, 0.0));
                ws.rest.push(
                    BalanceTask {
                        params: *p,
                        length: l,
                        drive: 0.0,
                        start,
                    },
                    warm_start.is_some(),
                )
            });
            let warm_start = warm.and_then(|w| predicted(w.isometric, w.length));
            let start = warm_start.unwrap_or_else(|| cold_start(&curves, p, l, 1.0));
            let isometric = ws.isometric.push(
                BalanceTask {
                    params: *p,
                    length: l,
                    drive: 1.0,
                    start,
                },
                warm_start.is_some(),
            );
            ws.elastic.push(ElasticUnit {
                unit: mi,
                rest,
                isometric,
                full: FullSource::Isometric,
                velocity: FibreVelocity::ISOMETRIC,
            });
        }
        for group in ws.rigid.chunks(lanes::WIDTH) {
            // A partial group's free lanes repeat its last unit.
            let unit: [usize; lanes::WIDTH] =
                std::array::from_fn(|i| group[i.min(group.len() - 1)]);
            let states = self.rigid_physiological(
                law,
                &unit.map(&params),
                &unit.map(|mi| length[mi]),
                &unit.map(|mi| velocity[mi]),
            );
            for (&mi, state) in group.iter().zip(states) {
                fiber[mi] = state;
            }
        }
        ws.rest.solve::<false>(&curves);
        ws.isometric.solve::<true>(&curves);
        // 2. The fibre velocity from the isometric balance, then the balances at the drive f_V.
        for e in &mut ws.elastic {
            let iso = &ws.isometric.solved[e.isometric].balance;
            e.velocity = fibre_velocity(law, &params(e.unit), iso, velocity[e.unit]);
            e.full = match full_balance_start(iso, e.velocity.v_m, e.velocity.f_v) {
                FullBalance::From(start) => {
                    let (p, l) = (params(e.unit), length[e.unit]);
                    let x_max = max_projection(tendon, &p, l);
                    let start = if start > 0.0 && start < x_max {
                        start
                    } else {
                        cold_start(&curves, &p, l, e.velocity.f_v)
                    };
                    // Started as the scalar path starts it, from the isometric balance: not a warm start.
                    FullSource::Task(ws.full.push(
                        BalanceTask {
                            params: p,
                            length: l,
                            drive: e.velocity.f_v,
                            start,
                        },
                        false,
                    ))
                }
                FullBalance::Isometric => FullSource::Isometric,
                FullBalance::Rest => FullSource::Rest,
            };
        }
        ws.full.solve::<true>(&curves);
        // 3. The fibre states, and the warm starts of the next call.
        for e in &ws.elastic {
            let p = &params(e.unit);
            let iso = ws.isometric.solved[e.isometric].balance;
            let rest = e.rest.map_or_else(
                || slack_balance(p, max_projection(tendon, p, length[e.unit])),
                |k| ws.rest.solved[k].balance,
            );
            let full = match e.full {
                FullSource::Task(k) => ws.full.solved[k].balance,
                FullSource::Rest => rest_as_full(law, &rest),
                FullSource::Isometric => iso,
            };
            fiber[e.unit] = elastic_state(p, &rest, &full, &e.velocity);
            ws.warm[e.unit] = Some(WarmBalance {
                length: length[e.unit],
                rest: e.rest.map(|_| (rest.projection, rest.fibre_share)),
                isometric: (iso.projection, iso.fibre_share),
            });
        }
    }
}

/// The fibre state of a unit whose tendon is slack: the fibre cannot transmit force.
fn slack_tendon_state(p: &MtuParams) -> FiberState {
    let slack = p.pennation_height / p.l_opt;
    FiberState {
        norm_length: slack,
        rest_norm_length: slack,
        f_v: 1.0,
        ..FiberState::default()
    }
}

/// A fibre's velocity and its force–velocity multiplier.
#[derive(Clone, Copy, Debug)]
struct FibreVelocity {
    /// Fibre lengthening velocity `v_M`, m/s.
    v_m: f64,
    /// `f_V` at `v_M` (0 beyond the maximal shortening speed).
    f_v: f64,
    /// `∂f_V/∂L̇`, s/m (0 where `f_V` is held at 0).
    drive_rate: f64,
}

impl FibreVelocity {
    /// An isometric fibre.
    const ISOMETRIC: FibreVelocity = FibreVelocity {
        v_m: 0.0,
        f_v: 1.0,
        drive_rate: 0.0,
    };

    /// The fibre of a unit with parameters `p` whose fibre moves at `share`
    /// times the path's lengthening velocity `velocity` (m/s).
    #[inline]
    fn of(law: &PhysiologicalLaw, p: &MtuParams, share: f64, velocity: f64) -> FibreVelocity {
        let scale = law.max_contraction_velocity * p.l_opt;
        let v_m = share * velocity;
        let (f_v, slope) = law.curves.force_velocity_with_slope(v_m / scale);
        if f_v > 0.0 {
            FibreVelocity {
                v_m,
                f_v,
                drive_rate: slope * share / scale,
            }
        } else {
            FibreVelocity {
                v_m,
                f_v: 0.0,
                drive_rate: 0.0,
            }
        }
    }
}

/// The fibre velocity of an elastic unit lengthening at `velocity` (m/s):
/// its share of the path's at the isometric balance.
fn fibre_velocity(
    law: &PhysiologicalLaw,
    p: &MtuParams,
    isometric: &Balance,
    velocity: f64,
) -> FibreVelocity {
    let share = isometric.cos_pennation * isometric.fibre_share;
    FibreVelocity::of(law, p, share, velocity)
}

/// How the balance at the drive f_V is had.
enum FullBalance {
    /// An isometric fibre: the balance at full activation.
    Isometric,
    /// No drive (shortening at or beyond v_max): the balance at rest.
    Rest,
    /// Newton's method from this projection: the isometric balance moved to first order in the drive.
    From(f64),
}

fn full_balance_start(isometric: &Balance, v_m: f64, f_v: f64) -> FullBalance {
    if v_m == 0.0 {
        FullBalance::Isometric
    } else if f_v == 0.0 {
        FullBalance::Rest
    } else {
        FullBalance::From(isometric.projection + (f_v - 1.0) * isometric.drive_slope)
    }
}

/// The rest balance as the balance at drive 0, with the active multiplier at its fibre length.
fn rest_as_full(law: &PhysiologicalLaw, rest: &Balance) -> Balance {
    Balance {
        f_l: law.curves.active_force_length(rest.norm_length),
        ..*rest
    }
}

/// The fibre state of an elastic unit from its balances at rest and at the drive f_V.
fn elastic_state(p: &MtuParams, rest: &Balance, full: &Balance, fv: &FibreVelocity) -> FiberState {
    FiberState {
        norm_length: full.norm_length,
        rest_norm_length: rest.norm_length,
        fiber_velocity: fv.v_m,
        cos_pennation: full.cos_pennation,
        f_l: full.f_l,
        f_v: fv.f_v,
        f_p: full.f_p,
        active_force: p.f_max * (full.force - rest.force),
        passive_force: p.f_max * rest.force,
        active_damping: p.f_max * full.f_l * full.cos_pennation * fv.drive_rate,
    }
}

/// Where the last balances of an elastic unit ended: its path length, m,
/// and the (projection x, m; fibre share) at rest (`None`: slack) and at full activation.
#[derive(Clone, Copy, Debug)]
struct WarmBalance {
    length: f64,
    rest: Option<(f64, f64)>,
    isometric: (f64, f64),
}

/// An elastic unit of one [`PreparedLaw::evaluate_units`] call and its tasks' indices.
#[derive(Clone, Copy, Debug)]
struct ElasticUnit {
    unit: usize,
    /// Its rest balance's task (`None`: slack at rest).
    rest: Option<usize>,
    isometric: usize,
    /// Where its balance at the drive f_V comes from.
    full: FullSource,
    /// Its fibre velocity (from the isometric balance).
    velocity: FibreVelocity,
}

/// Where an elastic unit's balance at the drive f_V comes from ([`FullBalance`], solved).
#[derive(Clone, Copy, Debug)]
enum FullSource {
    Isometric,
    Rest,
    /// Its own task in the call's list.
    Task(usize),
}

/// Balance tasks of one kind, whether each was warm-started, and their solutions.
#[derive(Clone, Debug, Default)]
struct TaskList {
    tasks: Vec<BalanceTask>,
    warm: Vec<bool>,
    solved: Vec<Solved>,
}

impl TaskList {
    fn with_capacity(m: usize) -> TaskList {
        TaskList {
            tasks: Vec::with_capacity(m),
            warm: Vec::with_capacity(m),
            solved: Vec::with_capacity(m),
        }
    }

    fn clear(&mut self) {
        self.tasks.clear();
        self.warm.clear();
        self.solved.clear();
    }

    /// Adds a task; returns its index.
    fn push(&mut self, task: BalanceTask, warm: bool) -> usize {
        self.tasks.push(task);
        self.warm.push(warm);
        self.tasks.len() - 1
    }

    /// Solves every task; a warm-started one that bisected or ended unstable again from the cold start.
    fn solve<const ACTIVE: bool>(&mut self, curves: &FibreCurves) {
        self.solved.resize(self.tasks.len(), Solved::default());
        solve_batch::<ACTIVE>(curves, &self.tasks, &mut self.solved);
        for ((task, solved), &warm) in self.tasks.iter().zip(&mut self.solved).zip(&self.warm) {
            if warm && (solved.bisected || !solved.stable) {
                let start = cold_start(curves, &task.params, task.length, task.drive);
                *solved = solve_one(curves, &BalanceTask { start, ..*task });
            }
        }
    }
}

/// Buffers of [`PreparedLaw::evaluate_units`]: the elastic units' warm
/// starts and the call's balance tasks, sized once for a model.
#[derive(Clone, Debug)]
pub(crate) struct LawWorkspace {
    /// Per unit: where its last balances ended (`None`: none to start from).
    warm: Vec<Option<WarmBalance>>,
    /// The call's units with rigid tendons.
    rigid: Vec<usize>,
    elastic: Vec<ElasticUnit>,
    rest: TaskList,
    isometric: TaskList,
    full: TaskList,
}

impl LawWorkspace {
    /// The buffers for `m` units.
    pub(crate) fn new(m: usize) -> LawWorkspace {
        LawWorkspace {
            warm: vec![None; m],
            rigid: Vec::with_capacity(m),
            elastic: Vec::with_capacity(m),
            rest: TaskList::with_capacity(m),
            isometric: TaskList::with_capacity(m),
            full: TaskList::with_capacity(m),
        }
    }

    fn clear(&mut self) {
        self.rigid.clear();
        self.elastic.clear();
        self.rest.clear();
        self.isometric.clear();
        self.full.clear();
    }

    /// Forgets the warm starts: the next call solves every balance from its cold start.
    pub(crate) fn forget(&mut self) {
        self.warm.iter_mut().for_each(|w| *w = None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> MtuParams {
        MtuParams {
            f_max: 1000.0,
            l_opt: 0.1,
            l_slack: 0.2,
            pennation_height: 0.0,
        }
    }

    #[test]
    fn gaitnet_normalisation_matches_original() {
        // L0 = 0.3 m, lm = 1/3, lt = 2/3: x = (L/L0 − lt)/lm.
        let law = ForceLaw::default();
        let s = law.evaluate(&params(), 0.33, 0.0);
        let x: f64 = (0.33 / 0.3 - 2.0 / 3.0) / (1.0 / 3.0);
        assert!((s.norm_length - x).abs() < 1e-12);
        let c = GaitNetCurves::default();
        assert!((s.active_force - 1000.0 * c.active_force_length(x)).abs() < 1e-9);
        assert!((s.passive_force - 1000.0 * c.passive_force_length(x)).abs() < 1e-9);
    }

    #[test]
    fn pennation_and_force_velocity() {
        let law = ForceLaw::Physiological(PhysiologicalLaw::default());
        let alpha0: f64 = 0.3;
        let p = MtuParams {
            pennation_height: 0.1 * alpha0.sin(),
            ..params()
        };
        // At optimal fibre length the pennation angle is α_opt.
        let s = law.evaluate(&p, 0.2 + 0.1 * alpha0.cos(), 0.0);
        assert!((s.norm_length - 1.0).abs() < 1e-12);
        assert!((s.cos_pennation - alpha0.cos()).abs() < 1e-12);
        assert!((s.active_force - 1000.0 * alpha0.cos()).abs() < 1e-8);
        // Shortening at the maximal speed gives no active force, lengthening more.
        let vmax_mtu = 10.0 * 0.1 / alpha0.cos();
        let s = law.evaluate(&p, 0.2 + 0.1 * alpha0.cos(), -vmax_mtu);
        assert!(s.f_v.abs() < 1e-12);
        let s = law.evaluate(&p, 0.2 + 0.1 * alpha0.cos(), 0.3);
        assert!(s.f_v > 1.0);
        // Slack tendon.
        let s = law.evaluate(&p, 0.19, 0.0);
        assert_eq!((s.active_force, s.passive_force), (0.0, 0.0));
    }

    #[test]
    fn a_stiff_elastic_tendon_is_the_rigid_tendon() {
        let rigid = PhysiologicalLaw::default();
        let tendon = ElasticTendon {
            stiffness: 1e6,
            ..ElasticTendon::default()
        };
        let stiff = ForceLaw::Physiological(PhysiologicalLaw {
            tendon: Some(tendon),
            ..rigid
        });
        let alpha: f64 = 0.2;
        let p = MtuParams {
            f_max: 1000.0,
            l_opt: 0.05,
            l_slack: 0.25,
            pennation_height: 0.05 * alpha.sin(),
        };
        // The stiff tendon carries force from l_s · slack_end on: the rigid tendon of that length.
        let p_rigid = MtuParams {
            l_slack: 0.25 * tendon.slack_end(),
            ..p
        };
        for length in [0.27, 0.29, 0.30, 0.31] {
            for velocity in [-0.2, 0.0, 0.1] {
                let (e, r) = (
                    stiff.evaluate(&p, length, velocity),
                    ForceLaw::Physiological(rigid).evaluate(&p_rigid, length, velocity),
                );
                assert!(
                    (e.norm_length - r.norm_length).abs() < 1e-4,
                    "L {length}: {e:?} {r:?}"
                );
                assert!(
                    (e.active_force - r.active_force).abs() < 0.5
                        && (e.passive_force - r.passive_force).abs() < 0.5,
                    "L {length}, v {velocity}: {e:?} {r:?}"
                );
            }
        }
    }

    /// The physiological law with an elastic tendon and the passive force
    /// capped beyond 1.5 l_opt, as the shipped model has it.
    fn elastic_law() -> PhysiologicalLaw {
        PhysiologicalLaw {
            tendon: Some(ElasticTendon::default()),
            curves: DeGrooteCurves {
                passive_cap_beyond: 1.5,
                ..DeGrooteCurves::default()
            },
            ..PhysiologicalLaw::default()
        }
    }

    #[test]
    fn an_elastic_tendon_is_affine_in_activation_between_its_balances() {
        use crate::tendon::{FibreCurves, balance};
        let law = elastic_law();
        let prepared = ForceLaw::Physiological(law).prepare();
        let curves = FibreCurves {
            active: &law.curves,
            passive: &prepared.passive,
            tendon: law.tendon.as_ref().unwrap(),
        };
        // A soleus-like unit over its working range: 5 cm fibres on a 25 cm tendon.
        let p = MtuParams {
            f_max: 1000.0,
            l_opt: 0.05,
            l_slack: 0.25,
            pennation_height: 0.05 * 0.4f64.sin(),
        };
        let mut worst: f64 = 0.0;
        for i in 0..=40 {
            let length = 0.27 + i as f64 * 0.001;
            let s = prepared.evaluate(&p, length, 0.0);
            let full = balance(&curves, &p, length, 1.0, None);
            let rest = balance(&curves, &p, length, 0.0, None);
            assert!(s.active_force >= 0.0 && s.passive_force >= 0.0, "{s:?}");
            assert!(
                (s.active_force + s.passive_force - p.f_max * full.force).abs() < 1e-9
                    && (s.passive_force - p.f_max * rest.force).abs() < 1e-9,
                "L {length}: {s:?} {full:?} {rest:?}"
            );
            // The exact balance at half activation against the linear force.
            let half = balance(&curves, &p, length, 0.5, None);
            worst = worst.max(
                (p.f_max * half.force - (0.5 * s.active_force + s.passive_force)).abs() / p.f_max,
            );
        }
        eprintln!(
            "largest departure of the linear force from the balance at a = 0.5: {worst:.4} f_max"
        );
        // Measured: 0.051 f_max (the module docs quote it).
        assert!(worst < 0.06, "{worst}");
    }

    /// How far a warm-started balance may land from the cold solve's root,
    /// over f_max: both stop within the balance's 1e-12 tolerances; the force
    /// is the fibre's at the root, so its slope (≲ 10³ f_max/m) times twice
    /// the step tolerance, with room for rounding.
    const WARM_FORCE_TOLERANCE: f64 = 1e-8;

    #[test]
    fn batched_units_are_the_scalar_law_cold_and_its_root_warm() {
        let law = elastic_law();
        let prepared = ForceLaw::Physiological(law).prepare();
        // Elastic units of several proportions, one rigid (l_s < l_opt), one whose tendon goes slack.
        let units: Vec<MtuParams> = (0..9)
            .map(|i| {
                let l_slack = if i == 7 { 0.03 } else { 0.2 + 0.02 * i as f64 };
                MtuParams::new(800.0, 0.05 + 0.003 * i as f64, l_slack, 0.3)
            })
            .collect();
        let velocity: Vec<f64> = (0..9).map(|i| 0.05 * (i as f64 - 4.0)).collect();
        let lengths = |t: f64| -> Vec<f64> {
            (0..9)
                .map(|i| {
                    if i == 8 {
                        0.1
                    } else {
                        units[i].l_slack + 0.06 + 0.01 * t
                    }
                })
                .collect()
        };
        let mut ws = LawWorkspace::new(units.len());
        let mut fiber = vec![FiberState::default(); units.len()];
        for t in 0..5 {
            let length = lengths(t as f64);
            prepared.evaluate_units(|mi| units[mi], &length, &velocity, &mut fiber, &mut ws);
            for (mi, p) in units.iter().enumerate() {
                let scalar = prepared.evaluate(p, length[mi], velocity[mi]);
                if t == 0 {
                    // No warm start yet: the same arithmetic as the scalar law.
                    assert_eq!(fiber[mi], scalar, "unit {mi}");
                } else {
                    let tol = WARM_FORCE_TOLERANCE * p.f_max;
                    let (f, s) = (&fiber[mi], &scalar);
                    assert!(
                        (f.active_force - s.active_force).abs() < tol
                            && (f.passive_force - s.passive_force).abs() < tol,
                        "unit {mi}, step {t}: {f:?} {s:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_isometric_fibre_length_is_the_evaluated_one() {
        let law = ForceLaw::Physiological(PhysiologicalLaw {
            tendon: Some(ElasticTendon::default()),
            ..PhysiologicalLaw::default()
        });
        for (l_slack, length) in [(0.25, 0.31), (0.25, 0.2), (0.03, 0.1)] {
            let p = MtuParams::new(900.0, 0.06, l_slack, 0.2);
            assert_eq!(
                law.isometric_norm_length(&p, length),
                law.evaluate(&p, length, 0.0).norm_length
            );
        }
    }
}
