//! Exact muscle coordination (paper Eq. 10):
//! `min_a f(a) = ½‖J a − b‖² + ½ w ‖a‖²` subject to `0 ≤ a ≤ 1`, with
//! `J` = the actuated rows of J^c (n × M, n = 50 DoFs, M = 304 units for the
//! GaitNet model) and `b = τ_des − F^p` (actuated rows). The factor ½ leaves
//! the minimiser of Eq. 10 unchanged.
//!
//! ## Method: block pivoting, then a primal active set, on an n × n reduced system
//! Both phases work with a working set W of units held at a bound (0 or 1)
//! and the minimiser on its face, by the Woodbury identity `a_F = J_Fᵀ y` with
//! `(w I + J_F J_Fᵀ) y = b − J_W a_W`: an n × n system whatever the number of
//! free units, factorised by the `cholesky` module, which skips the structural
//! zeros of the limb/trunk coupling (one such face solve is one *iteration*).
//! Within a solve the factor follows the working set by rank-one updates and
//! downdates of the changed units' columns (at most 16 per iteration, 64 in a
//! row, else it is refactorised; a face whose free units are left with a
//! gradient above the tolerance after modifications is solved again with a
//! fresh factor, so rounding drift never changes the answer).
//!
//! 1. **Block pivoting** (the infeasible primal–dual active-set iteration;
//!    Kunisch & Rendl 2003, SIAM J. Optim. 14:35, safeguarded after
//!    Júdice & Pires 1994, Comput. Oper. Res. 21:587): at the face minimiser
//!    c, every free unit outside the box is held at the bound it passes and
//!    every held unit whose gradient points into the box is freed, all at
//!    once. It ends at the KKT point when nothing changes, and hands over to
//!    phase 2 at the feasible point clip(c) as soon as the number of changes
//!    stops falling (the iteration can cycle on a Hessian such as `JᵀJ + wI`,
//!    which is not an M-matrix), so it takes at most M + 1 face solves.
//! 2. **Primal active set** (Nocedal & Wright 2006, "Numerical Optimization",
//!    2nd ed., Alg. 16.3, specialised to bounds), which terminates from any
//!    feasible point:
//!    - when the face minimiser leaves the box, the step goes to the first
//!      minimiser of f along the *projected path* towards it (found exactly
//!      over the path's breakpoints, the generalised Cauchy point), which
//!      holds every unit whose bound it passes and lowers f at least as much
//!      as the classical step to the first bound (which holds one unit);
//!    - at a face minimiser the solve ends when the KKT residual is below the
//!      tolerance; otherwise the held units whose gradient points into the
//!      box are freed, the most violating first, at most a limit at once: the
//!      limit starts at M, halves whenever a freed unit blocks at once (a step
//!      of zero length) and doubles again after a drop that reaches the next
//!      face minimiser unblocked, at most 32 times per solve, so that it ends
//!      at one-at-a-time freeing, which excludes cycling. f decreases
//!      monotonically and no face repeats, so the phase terminates.
//!
//! A cold start begins at the unconstrained minimiser clipped to the box; a
//! warm start at the previous solution and its working set. The residual
//! `J a − b` is carried through the iterations: each face solve yields it at
//! its minimiser, and the path search updates it as it goes, so no iteration
//! makes a separate pass over J for it. In the environment's muscle mode (a
//! solve every two 480 Hz steps, the rigid-tendon model, the benchmark's run of 368
//! solves) a solve took a mean of 7.1 iterations (median 5, at most 24), and
//! 56 % ended in phase 1; the first solve of a control step, when the PD
//! target moves, a mean of 8.5 (at most 14). The primal method alone took a
//! mean of 8.6 over the same run and 19.5 (at most 32) on the first solves.
//! An unchanged problem takes one.
//!
//! ## Convergence measure
//! The KKT residual in activation units: with `g = Jᵀ(J a − b) + w a` and the
//! diagonal `h_m = ‖J_m‖² + w`, `π_m = |a_m − clip(a_m − g_m / h_m, 0, 1)|`,
//! zero exactly at the KKT point (free units have `g_m = 0`, units at 0 have
//! `g_m ≥ 0`, units at 1 have `g_m ≤ 0`). It is reported and tested relative
//! to the size of the terms of `g_m`, `max_m π_m / (1 + ‖J_m‖ ‖J a − b‖ / h_m)`,
//! so that an infeasible instance with a large residual torque is held to the
//! rounding level of its gradient rather than to an unreachable absolute
//! level. Default tolerance 1e-9.
//!
//! ## Regularisation
//! `w = w_rel · ‖J‖_F² / M`: relative to the mean squared column norm, so the
//! trade-off does not depend on the units or on the number of muscles. With
//! the default `w_rel = 1e-4`, feasible instances (τ_des = J^c a + F^p for some
//! a in the box) keep a residual of 1e-4 to 2e-3 of ‖b‖ (measured on the test
//! muscles and the GaitNet model). With all columns zero, `w = w_rel`.

use crate::cholesky::CholeskyPattern;
use crate::data::{MuscleData, Stage};
use crate::error::MuscleError;
use crate::model::{MuscleModel, MuscleUnit};

/// Times per solve the number of units freed at once may double again.
const MAX_DOUBLINGS: usize = 32;

/// Settings of the coordination solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverOptions {
    /// Relative regularisation `w_rel` (w = w_rel · ‖J‖_F² / M); must be positive.
    pub regularization: f64,
    /// Tolerance on the scaled KKT residual, activation units.
    pub tolerance: f64,
    /// Safety cap on the iterations (face solves); the method terminates finitely.
    pub max_iterations: usize,
    /// Start from the previous solve's activations when there is one.
    pub warm_start: bool,
    /// Begin with the block-pivoting phase (see the module docs); without it
    /// the primal active-set method alone solves, to the same answer.
    pub block_pivoting: bool,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            regularization: 1e-4,
            tolerance: 1e-9,
            max_iterations: 1000,
            warm_start: true,
            block_pivoting: true,
        }
    }
}

/// What a solve did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveReport {
    /// Face solves, both phases.
    pub iterations: usize,
    /// Face solves of the block-pivoting phase (the rest are the primal method's).
    pub pivoting_iterations: usize,
    /// Face factors computed afresh (the others were brought to their face by rank-one modifications).
    pub factorizations: usize,
    /// Final scaled KKT residual (see the module docs), activation units.
    pub kkt_residual: f64,
    /// `‖τ_des − (J^c a + F^p)‖₂` over the actuated DoFs, N·m.
    pub residual_torque: f64,
    /// The absolute regularisation weight w used, (N·m)².
    pub regularization: f64,
    /// Units at a = 0.
    pub at_lower: usize,
    /// Units at a = 1.
    pub at_upper: usize,
    /// True when the KKT residual reached the tolerance.
    pub converged: bool,
    /// True when the solve started from the previous solution.
    pub warm_started: bool,
}

/// Preallocated buffers of the solver (vectors of length n are in the
/// Cholesky pattern's permuted order).
#[derive(Clone, Debug)]
pub(crate) struct SolverWorkspace {
    b: Vec<f64>,
    /// `J a − b` at the current activations.
    r: Vec<f64>,
    /// `J c − b` at the face minimiser c, then the path direction `J (c − a)`.
    r_face: Vec<f64>,
    rhs: Vec<f64>,
    a: Vec<f64>,
    dir: Vec<f64>,
    /// The KKT residual's per-unit scales, and the scaled gradient (M).
    units: UnitScales,
    scaled: Vec<f64>,
    fixed: Vec<bool>,
    dropped: Vec<bool>,
    /// Held units freed at a face minimiser (capacity M).
    order: Vec<usize>,
    /// Breakpoints of the projected path: (t, unit) (capacity M).
    breaks: Vec<(f64, usize)>,
    face: FaceFactor,
    warm: bool,
}

impl SolverWorkspace {
    pub(crate) fn new(model: &MuscleModel) -> SolverWorkspace {
        let n = model.pattern.n();
        let m = model.units.len();
        SolverWorkspace {
            b: vec![0.0; n],
            r: vec![0.0; n],
            r_face: vec![0.0; n],
            rhs: vec![0.0; n],
            a: vec![0.0; m],
            dir: vec![0.0; m],
            units: UnitScales {
                inv_h: vec![0.0; m],
                col_norm: vec![0.0; m],
            },
            scaled: vec![0.0; m],
            fixed: vec![false; m],
            dropped: vec![false; m],
            order: Vec::with_capacity(m),
            breaks: Vec::with_capacity(m),
            face: FaceFactor::new(n, m),
            warm: false,
        }
    }
}

/// The factor of the face matrix `w I + J_F J_Fᵀ` for a free set F, kept
/// across the iterations of one solve and brought to the next face by
/// rank-one modifications when few units change.
#[derive(Clone, Debug)]
struct FaceFactor {
    /// L (permuted, row-major n × n).
    l: Vec<f64>,
    /// The free set L belongs to (M).
    free: Vec<bool>,
    /// Its units, ascending.
    free_units: Vec<usize>,
    /// False until the first factorisation of a solve.
    valid: bool,
    /// Rank-one modifications since the last factorisation.
    modifications: usize,
    /// Factorisations in the current solve.
    factorizations: usize,
    /// Scratch column (n).
    x: Vec<f64>,
}

/// Most units changed by modifications instead of a factorisation.
const MODIFY_AT_MOST: usize = 16;
/// Modifications after which the factor is computed afresh (bounds rounding drift).
const REFACTOR_AFTER: usize = 64;

impl FaceFactor {
    fn new(n: usize, m: usize) -> FaceFactor {
        FaceFactor {
            l: vec![0.0; n * n],
            free: vec![false; m],
            free_units: Vec::with_capacity(m),
            valid: false,
            modifications: 0,
            factorizations: 0,
            x: vec![0.0; n],
        }
    }

    /// True when L was factorised afresh since its last modification.
    fn fresh(&self) -> bool {
        self.valid && self.modifications == 0
    }

    /// Brings L to the free set `!fixed` and lists its units.
    fn prepare(
        &mut self,
        p: &Problem,
        pattern: &CholeskyPattern,
        w: f64,
        fixed: &[bool],
    ) -> Result<(), usize> {
        self.bring_to(p, pattern, w, fixed)?;
        // The free units listed without a branch per unit (free and held alternate unpredictably).
        self.free_units.resize(fixed.len(), 0);
        let mut k = 0;
        for (mi, &f) in self.free.iter().enumerate() {
            self.free_units[k] = mi;
            k += usize::from(f);
        }
        self.free_units.truncate(k);
        Ok(())
    }

    /// Brings L to the free set `!fixed`: by rank-one modifications when at
    /// most [`MODIFY_AT_MOST`] units change, else (or when a downdate fails) by
    /// assembling and factorising the matrix.
    fn bring_to(
        &mut self,
        p: &Problem,
        pattern: &CholeskyPattern,
        w: f64,
        fixed: &[bool],
    ) -> Result<(), usize> {
        if self.valid {
            let changes = fixed
                .iter()
                .zip(&self.free)
                .filter(|(f, fr)| **f == **fr)
                .count();
            if changes <= MODIFY_AT_MOST
                && self.modifications + changes <= REFACTOR_AFTER
                && self.modify(p, pattern, fixed).is_ok()
            {
                return Ok(());
            }
        }
        let n = p.n;
        let g = &mut self.l;
        g.iter_mut().for_each(|x| *x = 0.0);
        for k in 0..n {
            g[k * n + k] = w;
        }
        for (mi, &fx) in fixed.iter().enumerate() {
            self.free[mi] = !fx;
            if fx {
                continue;
            }
            let (v, pos) = p.column(mi);
            for (i, (&v1, &p1)) in v.iter().zip(pos).enumerate() {
                for (&v2, &p2) in v[..=i].iter().zip(&pos[..=i]) {
                    let idx = if p1 >= p2 { p1 * n + p2 } else { p2 * n + p1 };
                    g[idx] += v1 * v2;
                }
            }
        }
        self.valid = false;
        self.factorizations += 1;
        pattern.factor(g)?;
        self.valid = true;
        self.modifications = 0;
        Ok(())
    }

    /// Adds the columns of newly freed units and removes those of newly held ones.
    fn modify(
        &mut self,
        p: &Problem,
        pattern: &CholeskyPattern,
        fixed: &[bool],
    ) -> Result<(), usize> {
        for (mi, &fx) in fixed.iter().enumerate() {
            if fx != self.free[mi] {
                continue;
            }
            let (v, pos) = p.column(mi);
            for (&v, &k) in v.iter().zip(pos) {
                self.x[k] = v;
            }
            self.free[mi] = !fx;
            self.modifications += 1;
            if let Err(k) = pattern.modify(&mut self.l, &mut self.x, !fx) {
                self.x.iter_mut().for_each(|x| *x = 0.0);
                self.valid = false;
                return Err(k);
            }
        }
        Ok(())
    }

    /// Forgets the factor (the next [`FaceFactor::prepare`] factorises).
    fn invalidate(&mut self) {
        self.valid = false;
    }
}

/// Solves Eq. 10 for the desired generalised forces `tau_des` (length nv; the
/// root's entries are ignored) with the coordination data of the current state
/// (after [`crate::coordination_data`]). The activations are then in
/// [`MuscleData::coordination_solution`]. Allocation-free.
pub fn solve(
    model: &MuscleModel,
    data: &mut MuscleData,
    tau_des: &[f64],
    opts: &SolverOptions,
) -> Result<SolveReport, MuscleError> {
    let nv = model.skeleton.nv;
    if tau_des.len() != nv {
        return Err(MuscleError::Shape {
            what: "tau_des",
            got: tau_des.len(),
            expected: nv,
        });
    }
    if let Some(i) = tau_des.iter().position(|x| !x.is_finite()) {
        return Err(MuscleError::Value {
            what: "tau_des",
            index: i,
            value: tau_des[i],
            reason: "not finite",
        });
    }
    if !(opts.regularization.is_finite() && opts.regularization > 0.0) {
        return Err(MuscleError::Usage(format!(
            "the regularisation must be positive and finite, got {}",
            opts.regularization
        )));
    }
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(MuscleError::Usage(format!(
            "the KKT tolerance must be positive and finite, got {}",
            opts.tolerance
        )));
    }
    if data.stage != Stage::Coordinated {
        return Err(MuscleError::Usage(
            "solve needs the coordination data: call update, then coordination_data".into(),
        ));
    }
    let pattern = &model.pattern;
    let n = pattern.n();
    let m = model.units.len();
    let root = model.root_nv;
    let ws = &mut data.solver;
    let p = Problem {
        units: &model.units,
        jc: &data.jc,
        pos: &model.slot_pos,
        n,
    };
    for k in 0..n {
        ws.b[pattern.position(k)] = tau_des[root + k] - data.passive[root + k];
    }
    // Column norms and the regularisation weight.
    let mut frob = 0.0;
    for mi in 0..m {
        let c: f64 = p.jc[p.units[mi].slots.clone()].iter().map(|v| v * v).sum();
        ws.units.col_norm[mi] = c.sqrt();
        frob += c;
    }
    let w = if frob > 0.0 {
        opts.regularization * frob / m.max(1) as f64
    } else {
        opts.regularization
    };
    for (inv_h, &norm) in ws.units.inv_h.iter_mut().zip(&ws.units.col_norm) {
        *inv_h = 1.0 / (norm * norm + w);
    }
    let warm_started = opts.warm_start && ws.warm;
    // J and w change between solves: the first face of this one is factorised afresh.
    ws.face.invalidate();
    ws.face.factorizations = 0;
    let pivot_error = |k: usize| {
        MuscleError::Usage(format!(
            "coordination solve: non-positive pivot at DoF {}",
            root + pattern.original(k)
        ))
    };
    if !warm_started {
        // Cold start: the unconstrained minimiser clipped to the box.
        ws.fixed.iter_mut().for_each(|f| *f = false);
        p.face_newton(
            pattern,
            w,
            &ws.b,
            &ws.fixed,
            &mut ws.a,
            &mut ws.rhs,
            &mut ws.r_face,
            &mut ws.face,
        )
        .map_err(pivot_error)?;
        ws.a.iter_mut().for_each(|a| *a = a.clamp(0.0, 1.0));
    }
    hold_units_at_bounds(&ws.a, &mut ws.fixed);
    let mut run = Run {
        iterations: 0,
        kkt: f64::INFINITY,
    };
    let solved = opts.block_pivoting
        && block_pivoting(&p, pattern, w, ws, opts, &mut run).map_err(pivot_error)?;
    let pivoting_iterations = run.iterations;
    if !solved {
        // Phase 2 starts at the feasible point clip(c) with the units at a bound held.
        hold_units_at_bounds(&ws.a, &mut ws.fixed);
        p.residual(&ws.a, &ws.b, &mut ws.r);
        if run.iterations >= opts.max_iterations {
            run.kkt = p.kkt(&ws.a, w, &ws.units, &ws.r, &mut ws.scaled, |_| true);
        }
        primal_active_set(&p, pattern, w, ws, opts, &mut run).map_err(pivot_error)?;
    }
    ws.warm = true;
    let residual_torque = ws.r.iter().map(|x| x * x).sum::<f64>().sqrt();
    Ok(SolveReport {
        iterations: run.iterations,
        pivoting_iterations,
        factorizations: ws.face.factorizations,
        kkt_residual: run.kkt,
        residual_torque,
        regularization: w,
        at_lower: ws.a.iter().filter(|&&a| a == 0.0).count(),
        at_upper: ws.a.iter().filter(|&&a| a == 1.0).count(),
        converged: run.kkt <= opts.tolerance,
        warm_started,
    })
}

/// The minimiser on the current face into `ws.dir`, starting from `ws.a`
/// (the held units keep their bounds); the error is a non-positive pivot's (permuted) DoF.
fn face_direction(
    p: &Problem,
    pattern: &CholeskyPattern,
    w: f64,
    ws: &mut SolverWorkspace,
) -> Result<(), usize> {
    ws.dir.copy_from_slice(&ws.a);
    p.face_newton(
        pattern,
        w,
        &ws.b,
        &ws.fixed,
        &mut ws.dir,
        &mut ws.rhs,
        &mut ws.r_face,
        &mut ws.face,
    )
}

/// Phase 1, block pivoting, from the feasible point `ws.a` with the units at
/// a bound held: every unit whose status is wrong at the face minimiser c
/// changes at once, while the number of changes falls (so at most M + 1
/// times). Returns whether it reached the KKT point (`run.kkt` then holds its
/// residual); otherwise `ws.a` is the feasible point clip(c) to go on from.
/// The error is a non-positive pivot's (permuted) DoF.
fn block_pivoting(
    p: &Problem,
    pattern: &CholeskyPattern,
    w: f64,
    ws: &mut SolverWorkspace,
    opts: &SolverOptions,
    run: &mut Run,
) -> Result<bool, usize> {
    let m = p.units.len();
    let mut last_changes = usize::MAX;
    while run.iterations < opts.max_iterations {
        run.iterations += 1;
        face_direction(p, pattern, w, ws)?;
        // The held units' gradients first: the free ones matter only once nothing changes.
        let kkt_held = p.kkt(&ws.dir, w, &ws.units, &ws.r_face, &mut ws.scaled, |mi| {
            ws.fixed[mi]
        });
        let mut changes = 0;
        for mi in 0..m {
            if ws.fixed[mi] {
                // Freed when its gradient points into the box (on the KKT residual's scale).
                if into_box(ws.a[mi], ws.scaled[mi]) > opts.tolerance {
                    ws.fixed[mi] = false;
                    changes += 1;
                }
            } else {
                // Held at the bound it passes; a keeps the feasible point clip(c).
                let c = ws.dir[mi];
                ws.a[mi] = c.clamp(0.0, 1.0);
                if !(0.0..=1.0).contains(&c) {
                    ws.fixed[mi] = true;
                    changes += 1;
                }
            }
        }
        if changes == 0 {
            // c is in the box and no held unit wants to leave: the KKT point
            // unless the factor drifted (then phase 2 solves the face again).
            std::mem::swap(&mut ws.r, &mut ws.r_face);
            run.kkt = kkt_held.max(p.kkt(&ws.a, w, &ws.units, &ws.r, &mut ws.scaled, |mi| {
                !ws.fixed[mi]
            }));
            return Ok(run.kkt <= opts.tolerance);
        }
        if changes >= last_changes {
            return Ok(false);
        }
        last_changes = changes;
    }
    Ok(false)
}

/// Face solves so far and the last KKT residual of one solve.
struct Run {
    iterations: usize,
    kkt: f64,
}

/// Phase 2, the primal active-set method, from the feasible point `ws.a`
/// with the units at a bound held and `ws.r` its residual; from here on `r`
/// follows a: recomputed at face minimisers, carried along the path steps.
/// Counts its face solves into `run`; the error is a non-positive pivot's (permuted) DoF.
fn primal_active_set(
    p: &Problem,
    pattern: &CholeskyPattern,
    w: f64,
    ws: &mut SolverWorkspace,
    opts: &SolverOptions,
    run: &mut Run,
) -> Result<(), usize> {
    let m = p.units.len();
    let mut drop_limit = m;
    let mut last_dropped = m;
    let mut doublings = 0;
    let mut blocked_since_drop = false;
    while run.iterations < opts.max_iterations {
        // Minimiser on the current face, then the ratio test towards it.
        run.iterations += 1;
        face_direction(p, pattern, w, ws)?;
        let mut alpha = 1.0f64;
        for &mi in &ws.face.free_units {
            let (a, c) = (ws.a[mi], ws.dir[mi]);
            if c < 0.0 {
                alpha = alpha.min(a / (a - c));
            } else if c > 1.0 {
                alpha = alpha.min((1.0 - a) / (c - a));
            }
        }
        if alpha < 1.0 {
            // The first minimiser of f along the projected path from a towards
            // the face minimiser: it holds every unit whose bound it passes.
            let (t_star, passed, blocked_dropped) = p.path_search(
                w,
                &ws.face.free_units,
                &ws.dropped,
                &ws.a,
                &mut ws.dir,
                &mut ws.breaks,
                &mut ws.r,
                &mut ws.r_face,
            );
            for &mi in &ws.face.free_units {
                let a = (ws.a[mi] + t_star * ws.dir[mi]).clamp(0.0, 1.0);
                ws.a[mi] = a;
                ws.fixed[mi] = a == 0.0 || a == 1.0;
            }
            // The units passed stop at their bound exactly.
            for &(_, mi) in &ws.breaks[..passed] {
                ws.a[mi] = ws.a[mi].round();
                ws.fixed[mi] = true;
            }
            ws.dropped.iter_mut().for_each(|d| *d = false);
            // A unit freed at this point blocked at once and nothing moved: free fewer at a time.
            if blocked_dropped && t_star <= 1e-14 {
                drop_limit = (last_dropped.min(drop_limit) / 2).max(1);
            }
            blocked_since_drop = true;
            if run.iterations >= opts.max_iterations {
                p.residual(&ws.a, &ws.b, &mut ws.r);
                run.kkt = p.kkt(&ws.a, w, &ws.units, &ws.r, &mut ws.scaled, |_| true);
                break;
            }
            continue;
        }
        for &mi in &ws.face.free_units {
            ws.a[mi] = ws.dir[mi];
        }
        std::mem::swap(&mut ws.r, &mut ws.r_face);
        ws.dropped.iter_mut().for_each(|d| *d = false);
        // At the face minimiser: optimal when no held unit wants to leave its bound.
        run.kkt = p.kkt(&ws.a, w, &ws.units, &ws.r, &mut ws.scaled, |_| true);
        if run.kkt <= opts.tolerance || run.iterations >= opts.max_iterations {
            break;
        }
        // How far a held unit's gradient points into the box, on the KKT residual's scale.
        let scaled_grad = |mi: usize| ws.scaled[mi];
        if !ws.face.fresh()
            && (0..m).any(|mi| !ws.fixed[mi] && scaled_grad(mi).abs() > opts.tolerance)
        {
            // The modified factor drifted by rounding: solve this face again with a fresh one.
            ws.face.invalidate();
            continue;
        }
        let wrong = |mi: usize| into_box(ws.a[mi], scaled_grad(mi));
        if !blocked_since_drop && doublings < MAX_DOUBLINGS && drop_limit < m {
            drop_limit = (2 * drop_limit).min(m);
            doublings += 1;
        }
        blocked_since_drop = false;
        ws.order.clear();
        ws.order
            .extend((0..m).filter(|&mi| ws.fixed[mi] && wrong(mi) > opts.tolerance));
        if ws.order.len() > drop_limit {
            ws.order
                .select_nth_unstable_by(drop_limit - 1, |&x, &y| wrong(y).total_cmp(&wrong(x)));
            ws.order.truncate(drop_limit);
        }
        let dropped = ws.order.len();
        for &mi in &ws.order {
            ws.fixed[mi] = false;
            ws.dropped[mi] = true;
        }
        last_dropped = dropped.max(1);
        if dropped == 0 {
            // The free units are as optimal as rounding allows.
            break;
        }
    }
    Ok(())
}

/// The working set of activations `a`: the units at a bound (0 or 1) are held.
fn hold_units_at_bounds(a: &[f64], fixed: &mut [bool]) {
    for (f, &a) in fixed.iter_mut().zip(a) {
        *f = a == 0.0 || a == 1.0;
    }
}

/// How far the scaled gradient `g` of a unit held at `a` (0 or 1) points into the box.
fn into_box(a: f64, g: f64) -> f64 {
    if a == 0.0 { -g } else { g }
}

/// Per-unit scales of the KKT residual: `1 / h_m` with `h_m = ‖J_m‖² + w`, and `‖J_m‖`.
#[derive(Clone, Debug)]
struct UnitScales {
    inv_h: Vec<f64>,
    col_norm: Vec<f64>,
}

/// The sparse J (columns over related-DoF slots, rows in permuted order).
struct Problem<'a> {
    units: &'a [MuscleUnit],
    jc: &'a [f64],
    pos: &'a [usize],
    n: usize,
}

impl Problem<'_> {
    /// The values and permuted rows of column `mi`.
    #[inline]
    fn column(&self, mi: usize) -> (&[f64], &[usize]) {
        let r = self.units[mi].slots.clone();
        (&self.jc[r.clone()], &self.pos[r])
    }

    /// `J_mᵀ x`.
    #[inline]
    fn col_dot(&self, mi: usize, x: &[f64]) -> f64 {
        let (v, p) = self.column(mi);
        v.iter().zip(p).map(|(v, &p)| v * x[p]).sum()
    }

    /// The first local minimiser of f along the projected path
    /// `a(t) = clip(a + t (c − a))`, t ∈ [0, 1], of the `free` units (held units
    /// stay), found exactly: f is quadratic between the breakpoints where units
    /// reach a bound, and its slope and curvature follow by sparse column
    /// updates as units stop (the generalised Cauchy point of Conn, Gould &
    /// Toint 1988, Math. Comp. 50:399; Moré & Toraldo 1991, SIAM J. Optim. 1:93).
    /// `c` comes in `dir`, which receives the direction `c − a` of the free
    /// units; `r` comes as `J a − b` and leaves as `J a(t*) − b`; `q` comes
    /// as `J c − b` and is scratch. Returns t*, the number of units that
    /// reach their bound by t* (the first entries of `breaks`, as (t, unit))
    /// and whether one marked `dropped` stopped at t = 0.
    #[allow(clippy::too_many_arguments)]
    fn path_search(
        &self,
        w: f64,
        free: &[usize],
        dropped: &[bool],
        a: &[f64],
        dir: &mut [f64],
        breaks: &mut Vec<(f64, usize)>,
        r: &mut [f64],
        q: &mut [f64],
    ) -> (f64, usize, bool) {
        breaks.clear();
        // The path's initial direction in torque space, q = J (c − a) (held units do not move).
        q.iter_mut().zip(r.iter()).for_each(|(q, r)| *q -= r);
        // Over the moving units: Σ a_m(t) d_m and Σ d_m², with d = c − a.
        let (mut ad, mut dd) = (0.0, 0.0);
        for &mi in free {
            let d = dir[mi] - a[mi];
            dir[mi] = d;
            if d == 0.0 {
                continue;
            }
            let t = if d < 0.0 {
                a[mi] / -d
            } else {
                (1.0 - a[mi]) / d
            };
            if t < 1.0 {
                breaks.push((t, mi));
            }
            ad += a[mi] * d;
            dd += d * d;
        }
        breaks.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
        let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(x, y)| x * y).sum::<f64>();
        let (mut t, mut passed, mut blocked) = (0.0, 0, false);
        let t_star = loop {
            let slope = dot(r, q) + w * ad;
            if slope >= 0.0 {
                break t;
            }
            let next = breaks.get(passed).map_or(1.0, |bk| bk.0);
            let curvature = dot(q, q) + w * dd;
            if curvature > 0.0 && t - slope / curvature < next {
                break t - slope / curvature;
            }
            if passed == breaks.len() {
                break 1.0;
            }
            let dt = next - t;
            r.iter_mut().zip(q.iter()).for_each(|(r, q)| *r += dt * q);
            ad += dt * dd;
            t = next;
            while let Some(&(tb, mi)) = breaks.get(passed)
                && tb <= t
            {
                let d = dir[mi];
                ad -= if d < 0.0 { 0.0 } else { d };
                dd -= d * d;
                let (v, p) = self.column(mi);
                for (v, &p) in v.iter().zip(p) {
                    q[p] -= v * d;
                }
                blocked |= dropped[mi] && t <= 1e-14;
                passed += 1;
            }
        };
        r.iter_mut()
            .zip(q.iter())
            .for_each(|(r, q)| *r += (t_star - t) * q);
        (t_star, passed, blocked)
    }

    /// `r = J a − b`.
    fn residual(&self, a: &[f64], b: &[f64], r: &mut [f64]) {
        r.iter_mut().zip(b).for_each(|(r, b)| *r = -b);
        for (mi, &am) in a.iter().enumerate() {
            if am != 0.0 {
                let (v, p) = self.column(mi);
                for (v, &p) in v.iter().zip(p) {
                    r[p] += v * am;
                }
            }
        }
    }

    /// With `r = J a − b`, over the units m with `include(m)`: the gradient
    /// `g_m = J_mᵀ r + w a_m` and the scaled KKT residual
    /// `max |a_m − clip(a_m − g_m/h_m)| / (1 + ‖J_m‖ ‖r‖ / h_m)`.
    /// `scaled[m]` receives `g_m / h_m / (1 + ‖J_m‖ ‖r‖ / h_m)`.
    fn kkt(
        &self,
        a: &[f64],
        w: f64,
        units: &UnitScales,
        r: &[f64],
        scaled: &mut [f64],
        include: impl Fn(usize) -> bool,
    ) -> f64 {
        let r_norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut kkt = 0.0f64;
        for (mi, &am) in a.iter().enumerate() {
            if !include(mi) {
                continue;
            }
            let gm = self.col_dot(mi, r) + w * am;
            let inv_h = units.inv_h[mi];
            let inv_scale = 1.0 / (1.0 + units.col_norm[mi] * r_norm * inv_h);
            let step = gm * inv_h;
            scaled[mi] = step * inv_scale;
            kkt = kkt.max((am - (am - step).clamp(0.0, 1.0)).abs() * inv_scale);
        }
        kkt
    }

    /// The minimiser over the free units with the fixed ones at their values in
    /// `a` (`fixed[m]`): `a_F = J_Fᵀ y`, `(w I + J_F J_Fᵀ) y = b − J_B a_B`,
    /// written into the free entries of `a`, and `J a − b` at the result into
    /// `r`. `y` is scratch (n); `face` holds the factor of the matrix, brought
    /// to this face.
    #[allow(clippy::too_many_arguments)]
    fn face_newton(
        &self,
        pattern: &CholeskyPattern,
        w: f64,
        b: &[f64],
        fixed: &[bool],
        a: &mut [f64],
        y: &mut [f64],
        r: &mut [f64],
        face: &mut FaceFactor,
    ) -> Result<(), usize> {
        face.prepare(self, pattern, w, fixed)?;
        y.copy_from_slice(b);
        // Held units are at 0 or 1: those at 1 contribute (tested first, as they are few).
        for (mi, &fx) in fixed.iter().enumerate() {
            if a[mi] == 1.0 && fx {
                let (v, p) = self.column(mi);
                for (v, &p) in v.iter().zip(p) {
                    y[p] -= v;
                }
            }
        }
        r.iter_mut().zip(y.iter()).for_each(|(r, y)| *r = -y);
        pattern.solve(&face.l, y);
        for &mi in &face.free_units {
            let c = self.col_dot(mi, y);
            let (v, p) = self.column(mi);
            for (v, &p) in v.iter().zip(p) {
                r[p] += v * c;
            }
            a[mi] = c;
        }
        Ok(())
    }
}

impl MuscleData {
    /// The activations of the last [`solve`] (length M).
    pub fn coordination_solution(&self) -> &[f64] {
        &self.solver.a
    }

    /// Forgets the warm starts, so the next [`solve`] starts cold and the
    /// next update solves every elastic tendon's balance from its cold start.
    pub fn reset_warm_start(&mut self) {
        self.solver.warm = false;
        self.law.forget();
    }
}
