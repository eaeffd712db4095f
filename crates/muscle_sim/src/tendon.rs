//! Elastic tendons: the tendon force–strain curve of De Groote et al. (2016)
//! and the quasi-static balance of fibre and tendon that the physiological
//! law ([`crate::PhysiologicalLaw`]) uses for units with long tendons.
//!
//! **Why quasi-static.** A compliant tendon makes the fibre length a state
//! of its own (Millard et al. 2013, J Biomech Eng 135:021005); integrating
//! it beside a stiff tendon at 480 Hz is a stiff problem, and the
//! coordination QP (Eq. 10 of the paper) needs the tendon force affine in
//! the activation. So at every state the fibre takes the length at which the
//! fibre force along the line of action and the tendon force balance, solved
//! at rest (a = 0) and at full activation (a = 1), and the force is linear in
//! between: `F(a) = F(0) + a (F(1) − F(0))`. The linearisation is exact at
//! both ends; in between the true balance (`a` times the active fibre force
//! at a longer fibre) differs by the curvature of the active force–length
//! curve over the tendon's stretch: at a = 0.5, for a soleus-like unit (5 cm
//! fibres, 25 cm tendon) over its working range, by at most 0.051 f_max
//! (`law::tests::an_elastic_tendon_is_affine_in_activation_between_its_balances`).
//!
//! **Fibre velocity.** The fibre takes the share `∂x/∂L = k_T / (k_T + k_F)`
//! of a path-length change (two springs in series at the isometric balance
//! at full activation: `k_T` the tendon's stiffness, `k_F` the fibre's
//! along the line of action), so `v_M = cos α · ∂x/∂L · L̇`; where the pair is
//! not stable (`k_T + k_F ≤ 0`, the fibre on the descending limb) or the
//! share leaves [0, 1] it is 1, the rigid tendon's. The force at full
//! activation is then the balance with the active fibre force scaled by
//! `f_V(v_M)`.
//!
//! **Solving.** Newton's method on the projection x inside the bracket
//! (0, x_max) (bisection where a step leaves it or stalls), one branch-free
//! kernel over lanes of units (module `lanes`): the balances of a whole
//! model are solved four at a time, and a single balance is the kernel's one
//! lane, with the same bits. Without a drive the fibre is slack, and the
//! balance trivial, exactly when it is no longer than l_opt with the tendon
//! at its slack end; with one the Gaussian active
//! curve always pulls. A balance starts from the tendon stretched by the
//! fibre's force at x_max (the cold start) or from a nearby solution (the
//! law's warm starts, [`crate::law`]).
//!
//! Lengths: `x` is the fibre's projection on the line of action
//! (`l_M cos α`), the tendon length `L − x`, its normalised length
//! `l̃_T = (L − x) / l_s`.

use crate::curves::{DeGrooteCurves, PassiveCurve};
use crate::lanes;
use crate::law::MtuParams;

/// De Groote et al. (2016) tendon curve constants c1, c2, c3 (Eq. S1).
const C1: f64 = 0.2;
const C2: f64 = 0.995;
const C3: f64 = 0.25;
/// Convergence of the balance: a step below this, m of fibre projection, or
/// a force imbalance below [`FORCE_TOLERANCE`].
const TOLERANCE_M: f64 = 1e-12;
/// Force imbalance of a converged balance, over f_max.
const FORCE_TOLERANCE: f64 = 1e-12;
/// Most iterations of the balance (bisection steps included).
const MAX_ITERATIONS: usize = 100;

/// An elastic tendon, `f_T(l̃_T) = c1 exp(k_T (l̃_T − c2)) − c3` (De Groote
/// et al. 2016, Eq. S1; c1 = 0.2, c2 = 0.995, c3 = 0.25), 0 where that is
/// negative (a slack tendon does not push): with `k_T = 35` the tendon
/// carries nothing below 0.14 % strain and f_max at 4.7 %.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticTendon {
    /// Stiffness factor k_T (35 in De Groote et al. 2016).
    pub stiffness: f64,
    /// Units whose tendon slack length is below this many optimal fibre
    /// lengths keep a rigid tendon (1: Millard et al. 2013's advice that a
    /// tendon shorter than the fibre changes little and costs time).
    pub rigid_below: f64,
}

impl Default for ElasticTendon {
    /// k_T = 35, rigid below one optimal fibre length.
    fn default() -> Self {
        ElasticTendon {
            stiffness: 35.0,
            rigid_below: 1.0,
        }
    }
}

impl ElasticTendon {
    /// Tendon force over f_max at normalised tendon length `l̃_T`.
    #[inline]
    pub fn force(&self, l: f64) -> f64 {
        self.force_with_slope(l).0
    }

    /// The force over f_max and its derivative with respect to `l̃_T`.
    #[inline]
    pub fn force_with_slope(&self, l: f64) -> (f64, f64) {
        let (f, df) = self.force_with_slope_lanes([l]);
        (f[0], df[0])
    }

    /// [`ElasticTendon::force_with_slope`] in every lane.
    #[inline(always)]
    fn force_with_slope_lanes<const N: usize>(&self, l: [f64; N]) -> ([f64; N], [f64; N]) {
        let e = lanes::exp(l.map(|l| self.stiffness * (l - C2))).map(|e| C1 * e);
        let force = e.map(|e| if e <= C3 { 0.0 } else { e - C3 });
        let slope = e.map(|e| if e <= C3 { 0.0 } else { self.stiffness * e });
        (force, slope)
    }

    /// The normalised tendon length at which it carries `force` (over f_max, > 0).
    #[inline]
    pub fn length_at(&self, force: f64) -> f64 {
        C2 + ((force + C3) / C1).ln() / self.stiffness
    }

    /// The normalised tendon length below which the tendon carries no force.
    pub fn slack_end(&self) -> f64 {
        C2 + (C3 / C1).ln() / self.stiffness
    }

    /// Whether a unit of parameters `p` keeps a rigid tendon.
    pub fn is_rigid_for(&self, p: &MtuParams) -> bool {
        p.l_slack < self.rigid_below * p.l_opt
    }

    /// Checks the constants.
    pub(crate) fn validate(&self) -> Result<(), String> {
        if !(self.stiffness.is_finite() && self.stiffness > 0.0) {
            return Err(format!(
                "tendon stiffness must be positive and finite, got {}",
                self.stiffness
            ));
        }
        if !(self.rigid_below.is_finite() && self.rigid_below >= 0.0) {
            return Err(format!(
                "tendon rigid_below must be finite and ≥ 0, got {}",
                self.rigid_below
            ));
        }
        Ok(())
    }
}

/// The balance of fibre and tendon at one activation, forces over f_max.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Balance {
    /// Tendon force over f_max (the fibre's along the line of action, equal at the balance).
    pub force: f64,
    /// Normalised fibre length.
    pub norm_length: f64,
    /// Cosine of the pennation angle.
    pub cos_pennation: f64,
    /// Active force–length multiplier (0 for a balance without drive, where it is not needed).
    pub f_l: f64,
    /// Passive multiplier.
    pub f_p: f64,
    /// Share of a path-length change the fibre takes, in [0, 1].
    pub fibre_share: f64,
    /// The fibre's projection on the line of action x, m.
    pub projection: f64,
    /// How the balance's x moves with the drive `a f_V`, m per unit (0 where the pair is not stable).
    pub drive_slope: f64,
}

/// The curves a balance needs.
pub(crate) struct FibreCurves<'a> {
    pub active: &'a DeGrooteCurves,
    pub passive: &'a PassiveCurve,
    pub tendon: &'a ElasticTendon,
}

/// One balance to solve: the unit, its path length (m, beyond the tendon's
/// slack end), the drive `a f_V` and the projection x (m) Newton's method
/// starts from, inside (0, x_max).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BalanceTask {
    pub params: MtuParams,
    pub length: f64,
    pub drive: f64,
    pub start: f64,
}

/// A solved balance: whether the iteration fell back to bisection, and
/// whether fibre and tendon form a stable pair there (`k_T + k_F > 0`; not
/// on a branch of the descending limb, where a path may have several roots).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Solved {
    pub balance: Balance,
    pub bisected: bool,
    pub stable: bool,
}

/// The largest projection x of a unit at path length `length`: the tendon at its slack end.
#[inline]
pub(crate) fn max_projection(tendon: &ElasticTendon, p: &MtuParams, length: f64) -> f64 {
    length - p.l_slack * tendon.slack_end()
}

/// The per-lane constants of `N` balance tasks, structure of arrays.
struct TaskLanes<const N: usize> {
    length: [f64; N],
    drive: [f64; N],
    inv_l_opt: [f64; N],
    inv_l_slack: [f64; N],
    /// Pennation height squared, m².
    h2: [f64; N],
    x_max: [f64; N],
}

impl<const N: usize> TaskLanes<N> {
    #[inline(always)]
    fn new(tendon: &ElasticTendon, t: &[BalanceTask; N]) -> TaskLanes<N> {
        TaskLanes {
            length: t.map(|t| t.length),
            drive: t.map(|t| t.drive),
            inv_l_opt: t.map(|t| 1.0 / t.params.l_opt),
            inv_l_slack: t.map(|t| 1.0 / t.params.l_slack),
            h2: t.map(|t| t.params.pennation_height * t.params.pennation_height),
            x_max: t.map(|t| max_projection(tendon, &t.params, t.length)),
        }
    }
}

/// The fibre figures at projections `x`, per lane.
struct FibreLanes<const N: usize> {
    /// Fibre force along the line of action over f_max.
    force: [f64; N],
    /// Its slope in x, f_max per m.
    slope: [f64; N],
    norm_length: [f64; N],
    cos_pennation: [f64; N],
    f_l: [f64; N],
    f_p: [f64; N],
}

/// The fibre force along the line of action over f_max at projection `x`
/// with `drive = a f_V` (`ACTIVE` false: no drive, the active curve is not
/// evaluated), its slope in x, and the fibre figures, per lane.
#[inline(always)]
fn fibre<const N: usize, const ACTIVE: bool>(
    c: &FibreCurves,
    t: &TaskLanes<N>,
    x: &[f64; N],
) -> FibreLanes<N> {
    let mut inv_l_m = [0.0; N];
    let mut l = [0.0; N];
    let mut cos_a = [0.0; N];
    for i in 0..N {
        let l_m = (x[i] * x[i] + t.h2[i]).sqrt();
        inv_l_m[i] = 1.0 / l_m;
        cos_a[i] = x[i] * inv_l_m[i];
        l[i] = l_m * t.inv_l_opt[i];
    }
    let (f_l, df_l) = if ACTIVE {
        c.active.active_force_length_with_slope_lanes(l)
    } else {
        ([0.0; N], [0.0; N])
    };
    let (f_p, df_p) = c.passive.eval_with_slope_lanes(l);
    let mut force = [0.0; N];
    let mut slope = [0.0; N];
    for i in 0..N {
        let along = t.drive[i] * f_l[i] + f_p[i];
        // dl̃/dx = cos α / l_opt, d cos α / dx = h² / l_M³.
        let inv_l_m3 = inv_l_m[i] * inv_l_m[i] * inv_l_m[i];
        slope[i] = (t.drive[i] * df_l[i] + df_p[i]) * cos_a[i] * cos_a[i] * t.inv_l_opt[i]
            + along * t.h2[i] * inv_l_m3;
        force[i] = along * cos_a[i];
    }
    FibreLanes {
        force,
        slope,
        norm_length: l,
        cos_pennation: cos_a,
        f_l,
        f_p,
    }
}

/// Where the balance of a unit of parameters `p` at path length `length`
/// (beyond the tendon's slack end) with `drive` starts without a nearby
/// solution: the tendon stretched by the fibre's force at x_max. Needs a
/// fibre that pulls there: with a drive it always does (the active curve, a
/// sum of Gaussians, is positive); without one, where it is not
/// [`is_slack_at_rest`].
pub(crate) fn cold_start(c: &FibreCurves, p: &MtuParams, length: f64, drive: f64) -> f64 {
    let x_max = max_projection(c.tendon, p, length);
    let task = TaskLanes::new(
        c.tendon,
        &[BalanceTask {
            params: *p,
            length,
            drive,
            start: x_max,
        }],
    );
    let fib_hi = if drive == 0.0 {
        fibre::<1, false>(c, &task, &[x_max]).force[0]
    } else {
        fibre::<1, true>(c, &task, &[x_max]).force[0]
    };
    let x = x_max - p.l_slack * (c.tendon.length_at(fib_hi) - c.tendon.slack_end());
    if x > 0.0 && x < x_max { x } else { 0.5 * x_max }
}

/// Whether the fibre without drive is slack with the tendon at its slack
/// end (`x_max`): no longer than l_opt, where the passive curve is 0.
#[inline]
pub(crate) fn is_slack_at_rest(p: &MtuParams, x_max: f64) -> bool {
    let h = p.pennation_height;
    x_max * x_max + h * h <= p.l_opt * p.l_opt
}

/// The balance of a slack fibre without drive: the tendon at its slack end, no force.
pub(crate) fn slack_balance(p: &MtuParams, x_max: f64) -> Balance {
    let l_m = (x_max * x_max + p.pennation_height * p.pennation_height).sqrt();
    Balance {
        norm_length: l_m / p.l_opt,
        cos_pennation: x_max / l_m,
        fibre_share: 1.0,
        projection: x_max,
        ..Balance::default()
    }
}

/// The balances of `N` tasks at once (module docs): Newton's method on the
/// projection x, kept inside the bracket (0, x_max) (bisection where a step
/// leaves it or does not at least halve the one before), each lane stopping
/// on its own test; lanes that stopped are carried along unchanged.
/// `ACTIVE` false: every task has drive 0.
#[inline(always)]
fn solve_lanes<const N: usize, const ACTIVE: bool>(
    c: &FibreCurves,
    t: &[BalanceTask; N],
) -> [Solved; N] {
    // Whole-lane steps without branches (selects), so that the compiler vectorises them.
    let k = TaskLanes::new(c.tendon, t);
    let mut x = t.map(|t| t.start);
    let mut lo = [0.0; N];
    let mut hi = k.x_max;
    // The last two step lengths: a Newton step that does not at least halve
    // the one before is replaced by bisection (slow progress on the
    // tendon's exponential, or an unstable fibre).
    let mut step = k.x_max;
    let mut step_before = k.x_max;
    let mut live = [true; N];
    let mut bisected = [false; N];
    // The figures of each lane's last evaluation while it was live.
    let mut out = FibreLanes {
        force: [0.0; N],
        slope: [0.0; N],
        norm_length: [0.0; N],
        cos_pennation: [0.0; N],
        f_l: [0.0; N],
        f_p: [0.0; N],
    };
    let mut at = [0.0; N];
    let mut k_t = [0.0; N];
    for _ in 0..MAX_ITERATIONS {
        let fib = fibre::<N, ACTIVE>(c, &k, &x);
        let mut stretch = [0.0; N];
        for i in 0..N {
            stretch[i] = (k.length[i] - x[i]) * k.inv_l_slack[i];
        }
        let (tendon, d_tendon) = c.tendon.force_with_slope_lanes(stretch);
        for i in 0..N {
            let live_i = live[i];
            // The fibre's force: at the balance the tendon's, and far better
            // conditioned than a stiff tendon's near it.
            out.force[i] = if live_i { fib.force[i] } else { out.force[i] };
            out.slope[i] = if live_i { fib.slope[i] } else { out.slope[i] };
            out.norm_length[i] = if live_i {
                fib.norm_length[i]
            } else {
                out.norm_length[i]
            };
            out.cos_pennation[i] = if live_i {
                fib.cos_pennation[i]
            } else {
                out.cos_pennation[i]
            };
            out.f_l[i] = if live_i { fib.f_l[i] } else { out.f_l[i] };
            out.f_p[i] = if live_i { fib.f_p[i] } else { out.f_p[i] };
            at[i] = if live_i { x[i] } else { at[i] };
            // g(x) = tendon − fibre, decreasing where the pair is stable.
            let g = tendon[i] - fib.force[i];
            let kt = d_tendon[i] * k.inv_l_slack[i];
            k_t[i] = if live_i { kt } else { k_t[i] };
            // Converged: the imbalance is negligible, or the last step was (this
            // evaluation is then past it, so the result is a smooth function of
            // the length to rounding, not of where the iteration stopped).
            let going = live_i && !(g.abs() < FORCE_TOLERANCE || step[i].abs() < TOLERANCE_M);
            let (lo_i, hi_i) = if g > 0.0 {
                (x[i], hi[i])
            } else {
                (lo[i], x[i])
            };
            let dg = -kt - fib.slope[i];
            let newton = x[i] - g / dg;
            let take_newton = dg < 0.0
                && newton > lo_i
                && newton < hi_i
                && (2.0 * g).abs() <= (step_before[i] * dg).abs();
            let half = 0.5 * (hi_i - lo_i);
            let (next_step, next_x) = if take_newton {
                (newton - x[i], newton)
            } else {
                (half, lo_i + half)
            };
            lo[i] = if going { lo_i } else { lo[i] };
            hi[i] = if going { hi_i } else { hi[i] };
            step_before[i] = if going { step[i] } else { step_before[i] };
            step[i] = if going { next_step } else { step[i] };
            x[i] = if going { next_x } else { x[i] };
            bisected[i] |= going && !take_newton;
            live[i] = going;
        }
        if !live.iter().any(|&l| l) {
            break;
        }
    }
    std::array::from_fn(|i| {
        let (k_t, k_f) = (k_t[i], out.slope[i]);
        let stable = k_t + k_f > 0.0;
        let share = k_t / (k_t + k_f);
        let cos_pennation = out.cos_pennation[i];
        let balance = Balance {
            force: out.force[i],
            norm_length: out.norm_length[i],
            cos_pennation,
            f_l: out.f_l[i],
            f_p: out.f_p[i],
            fibre_share: if stable && (0.0..=1.0).contains(&share) {
                share
            } else {
                1.0
            },
            projection: at[i],
            // Implicit differentiation of g(x, drive) = 0: ∂x/∂drive = −f_L cos α / (k_T + k_F).
            drive_slope: if stable {
                -out.f_l[i] * cos_pennation / (k_t + k_f)
            } else {
                0.0
            },
        };
        Solved {
            balance,
            bisected: bisected[i],
            stable,
        }
    })
}

/// The balance of a unit of parameters `p` at path length `length` (m,
/// beyond the tendon's slack end) with the active fibre force scaled by
/// `drive = a f_V` (module docs), from `start` (m) when it is inside the
/// bracket, else from [`cold_start`].
pub(crate) fn balance(
    c: &FibreCurves,
    p: &MtuParams,
    length: f64,
    drive: f64,
    start: Option<f64>,
) -> Balance {
    let x_max = max_projection(c.tendon, p, length);
    debug_assert!(x_max > 0.0);
    if drive == 0.0 && is_slack_at_rest(p, x_max) {
        return slack_balance(p, x_max);
    }
    let start = start
        .filter(|x| *x > 0.0 && *x < x_max)
        .unwrap_or_else(|| cold_start(c, p, length, drive));
    solve_one(
        c,
        &BalanceTask {
            params: *p,
            length,
            drive,
            start,
        },
    )
    .balance
}

/// The balance of one task (the batch kernel's single lane).
pub(crate) fn solve_one(c: &FibreCurves, task: &BalanceTask) -> Solved {
    if task.drive == 0.0 {
        solve_lanes::<1, false>(c, &[*task])[0]
    } else {
        solve_lanes::<1, true>(c, &[*task])[0]
    }
}

/// The balances of `tasks` into `out` (same length), [`lanes::WIDTH`] at a
/// time, on the AVX2 build of the kernel where the CPU has it (the same
/// bits: see [`crate::lanes`]). `ACTIVE` false: every task has drive 0.
pub(crate) fn solve_batch<const ACTIVE: bool>(
    c: &FibreCurves,
    tasks: &[BalanceTask],
    out: &mut [Solved],
) {
    debug_assert_eq!(tasks.len(), out.len());
    #[cfg(target_arch = "x86_64")]
    if lanes::avx2_available() {
        // SAFETY: the CPU has AVX2 (checked just above).
        unsafe { solve_batch_avx2::<ACTIVE>(c, tasks, out) };
        return;
    }
    solve_batch_lanes::<ACTIVE>(c, tasks, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn solve_batch_avx2<const ACTIVE: bool>(
    c: &FibreCurves,
    tasks: &[BalanceTask],
    out: &mut [Solved],
) {
    solve_batch_lanes::<ACTIVE>(c, tasks, out);
}

#[inline(always)]
fn solve_batch_lanes<const ACTIVE: bool>(
    c: &FibreCurves,
    tasks: &[BalanceTask],
    out: &mut [Solved],
) {
    const W: usize = lanes::WIDTH;
    let full = tasks.len() / W * W;
    for (chunk, solved) in tasks[..full]
        .chunks_exact(W)
        .zip(out[..full].chunks_exact_mut(W))
    {
        let group: [BalanceTask; W] = chunk.try_into().expect("chunks of the lane width");
        solved.copy_from_slice(&solve_lanes::<W, ACTIVE>(c, &group));
    }
    if full < tasks.len() {
        // The last, partial group: its free lanes repeat its last task.
        let rest = &tasks[full..];
        let group: [BalanceTask; W] = std::array::from_fn(|i| rest[i.min(rest.len() - 1)]);
        let solved = solve_lanes::<W, ACTIVE>(c, &group);
        out[full..].copy_from_slice(&solved[..rest.len()]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tendon_curve_has_the_published_shape() {
        let t = ElasticTendon::default();
        // Slack below 0.14 % strain, f_max at 4.7 % (De Groote et al. 2016: k_T = 35).
        assert!(
            (t.slack_end() - 1.001_376).abs() < 1e-5,
            "{}",
            t.slack_end()
        );
        assert_eq!(t.force(1.0), 0.0);
        let at_f_max = t.length_at(1.0);
        assert!((t.force(at_f_max) - 1.0).abs() < 1e-12);
        assert!((at_f_max - 1.0474).abs() < 1e-3, "{at_f_max}");
        let h = 1e-7;
        let (_, s) = t.force_with_slope(1.03);
        assert!((s - (t.force(1.03 + h) - t.force(1.03 - h)) / (2.0 * h)).abs() < 1e-5);
    }

    #[test]
    fn the_balance_balances_fibre_and_tendon() {
        let active = DeGrooteCurves::default();
        let passive = PassiveCurve::new(active.k_pe, active.e0, f64::INFINITY);
        let tendon = ElasticTendon::default();
        let c = FibreCurves {
            active: &active,
            passive: &passive,
            tendon: &tendon,
        };
        let alpha: f64 = 0.3;
        // A soleus-like unit: 5 cm fibres, 25 cm tendon.
        let p = MtuParams {
            f_max: 1000.0,
            l_opt: 0.05,
            l_slack: 0.25,
            pennation_height: 0.05 * alpha.sin(),
        };
        for length in [0.28, 0.29, 0.30, 0.31, 0.32] {
            for drive in [0.0, 0.4, 1.0] {
                let b = balance(&c, &p, length, drive, None);
                let x = b.norm_length * p.l_opt * b.cos_pennation;
                let tendon_force = tendon.force((length - x) / p.l_slack);
                let fibre_force = (drive * active.active_force_length(b.norm_length)
                    + passive.eval(b.norm_length))
                    * b.cos_pennation;
                assert!(
                    (b.force - tendon_force).abs() < 1e-9
                        && (tendon_force - fibre_force).abs() < 1e-8,
                    "L {length}, drive {drive}: {b:?}"
                );
                assert!((0.0..=1.0).contains(&b.fibre_share));
            }
        }
        // Full activation stretches the tendon: the fibre is shorter than at rest.
        let rest = balance(&c, &p, 0.30, 0.0, None);
        let full = balance(&c, &p, 0.30, 1.0, None);
        // A start near the root finds the same balance.
        let again = balance(&c, &p, 0.30, 1.0, Some(full.projection * 0.99));
        assert!((again.force - full.force).abs() < 1e-9);
        // The drive slope predicts the balance at another drive to first order.
        let (drive, exact) = (0.9, balance(&c, &p, 0.30, 0.9, None));
        let predicted = full.projection + (drive - 1.0) * full.drive_slope;
        assert!(
            full.drive_slope < 0.0
                && (predicted - exact.projection).abs()
                    < 0.1 * (full.projection - exact.projection).abs(),
            "{predicted} {exact:?}"
        );
        assert!(
            full.force > rest.force && full.norm_length < rest.norm_length,
            "{rest:?} {full:?}"
        );
    }

    #[test]
    fn every_build_and_width_of_the_kernel_gives_the_same_bits() {
        let active = DeGrooteCurves::default();
        let passive = PassiveCurve::new(active.k_pe, active.e0, 1.5);
        let tendon = ElasticTendon::default();
        let c = FibreCurves {
            active: &active,
            passive: &passive,
            tendon: &tendon,
        };
        let tasks: Vec<BalanceTask> = (0..11)
            .map(|i| {
                let p = MtuParams {
                    f_max: 1000.0,
                    l_opt: 0.04 + 0.004 * i as f64,
                    l_slack: 0.25,
                    pennation_height: 0.01,
                };
                let length = 0.27 + 0.005 * i as f64;
                let drive = [0.3, 1.0, 0.7][i % 3];
                BalanceTask {
                    params: p,
                    length,
                    drive,
                    start: cold_start(&c, &p, length, drive),
                }
            })
            .collect();
        let mut batched = vec![Solved::default(); tasks.len()];
        solve_batch_lanes::<true>(&c, &tasks, &mut batched);
        let mut dispatched = vec![Solved::default(); tasks.len()];
        solve_batch::<true>(&c, &tasks, &mut dispatched);
        for ((task, b), d) in tasks.iter().zip(&batched).zip(&dispatched) {
            let one = solve_one(&c, task);
            assert_eq!(b.balance, one.balance, "{task:?}");
            assert_eq!(d.balance, one.balance, "{task:?}");
        }
    }
}
