//! Dense strictly convex QPs `min ½ xᵀPx + qᵀx  s.t.  E x = e,  G x ≤ h`, solved by Clarabel
//! after a change of variables that makes the objective perfectly conditioned.
//!
//! With `P = L Lᵀ` and the unconstrained minimiser `x₀ = −P⁻¹q`, the substitution
//! `x = x₀ + L⁻ᵀ w` turns the problem into the least-distance problem
//! `min ½‖w‖²  s.t.  (E L⁻ᵀ) w = e − E x₀,  (G L⁻ᵀ) w ≤ h − G x₀` (rows normalised).
//! The IK's levels have curvatures from μ² (damping) to σ² (task): solved as given, an interior
//! point method stops with errors of order sqrt(tol)/μ along the damped directions; in `w` every
//! direction has unit curvature and the error in `x` stays of order tol/μ.
//!
//! Solver objects are cached per problem shape and reused (`update_P/q/A/b`), so repeated
//! solves of one shape do not rebuild Clarabel's structures.

// Index loops read like the triangular solves they implement.
#![allow(clippy::needless_range_loop)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::dense::{Buf, cholesky};

/// Clarabel settings used for the IK's QPs.
#[derive(Debug, Clone, PartialEq)]
pub struct QpSettings {
    /// Absolute and relative duality-gap tolerance (default 1e-10).
    pub tol_gap: f64,
    /// Feasibility tolerance (default 1e-10).
    pub tol_feas: f64,
    /// Iteration cap (default 100).
    pub max_iter: u32,
}

impl Default for QpSettings {
    fn default() -> Self {
        QpSettings { tol_gap: 1e-10, tol_feas: 1e-10, max_iter: 100 }
    }
}

impl QpSettings {
    /// The fast profile skips equilibration and iterative refinement (the least-distance form is
    /// already well scaled); the robust profile, used only when the fast one stalls, keeps
    /// Clarabel's defaults for both.
    fn clarabel(&self, robust: bool) -> Result<DefaultSettings<f64>, QpFailure> {
        DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.max_iter)
            .tol_gap_abs(self.tol_gap)
            .tol_gap_rel(self.tol_gap)
            .tol_feas(self.tol_feas)
            .equilibrate_enable(robust)
            .iterative_refinement_enable(robust)
            .presolve_enable(false)
            .build()
            .map_err(|e| QpFailure::Setup(e.to_string()))
    }
}

/// A QP in dense form, `n` variables. Reusing one value across solves reuses its buffers.
#[derive(Debug, Default, Clone)]
pub(crate) struct DenseQp {
    pub n: usize,
    /// `n × n`, column-major, symmetric positive definite.
    pub p: Vec<f64>,
    pub q: Vec<f64>,
    /// Equality rows, row-major `neq × n`.
    pub eq: Vec<f64>,
    pub e: Vec<f64>,
    /// Inequality rows, row-major `nin × n`.
    pub g: Vec<f64>,
    pub h: Vec<f64>,
}

impl DenseQp {
    /// Drops the constraint rows, keeping the objective.
    pub fn clear_rows(&mut self) {
        self.eq.clear();
        self.e.clear();
        self.g.clear();
        self.h.clear();
    }

    /// Clears the problem to `n` variables, keeping the buffers.
    pub fn reset(&mut self, n: usize) {
        self.n = n;
        self.p.clear();
        self.p.resize(n * n, 0.0);
        self.q.clear();
        self.q.resize(n, 0.0);
        self.eq.clear();
        self.e.clear();
        self.g.clear();
        self.h.clear();
    }
}

/// Why a QP failed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum QpFailure {
    Setup(String),
    Status(String),
}

struct Cached {
    shape: (usize, usize, usize, bool),
    solver: DefaultSolver<f64>,
}

/// Solver objects by shape, plus the scratch of the change of variables.
#[derive(Default)]
pub(crate) struct QpCache {
    entries: Vec<Cached>,
    settings: QpSettings,
    l: Option<Buf>,
    x0: Vec<f64>,
    rows: Vec<f64>,
    rhs: Vec<f64>,
    a_vals: Vec<f64>,
    q_zero: Vec<f64>,
    p_vals: Vec<f64>,
    w: Vec<f64>,
    active: Vec<usize>,
    gram: Option<Buf>,
    lambda: Vec<f64>,
    wp: Vec<f64>,
    x0_scratch: Vec<f64>,
    /// Skip the dual active-set method (tests of the Clarabel route).
    pub(crate) clarabel_only: bool,
    /// Whether the last solve ended on a verified KKT point (see `polish`).
    pub exact: bool,
    /// Clarabel solves so far.
    pub solves: u64,
    /// QPs solved by the active-set iteration alone (no Clarabel).
    pub warm_hits: u64,
}

impl std::fmt::Debug for QpCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "QpCache({} solvers)", self.entries.len())
    }
}

/// Cholesky factor of the Gram matrix of the `active` rows (each `n` long in `rows`) into
/// `g`; false if it is not positive definite or a pivot's root falls to `min_pivot` or below.
fn factor_gram(g: &mut Buf, rows: &[f64], n: usize, active: &[usize], min_pivot: f64) -> bool {
    let row = |i: usize| &rows[i * n..(i + 1) * n];
    let k = active.len();
    for a in 0..k {
        for b in 0..=a {
            let v: f64 = row(active[a]).iter().zip(row(active[b])).map(|(x, y)| x * y).sum();
            g.set(a, b, v);
        }
    }
    k == 0 || (cholesky(g, k) && (0..k).all(|i| g.at(i, i) > min_pivot))
}

/// Identity upper-triangular CSC pattern (the least-distance objective).
fn identity_csc(n: usize, vals: &[f64]) -> CscMatrix<f64> {
    CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), vals.to_vec())
}

/// Dense CSC pattern of an `m × n` matrix.
fn dense_csc(m: usize, n: usize, vals: &[f64]) -> CscMatrix<f64> {
    let colptr = (0..=n).map(|j| j * m).collect();
    let rowval = (0..n).flat_map(|_| 0..m).collect();
    CscMatrix::new(m, n, colptr, rowval, vals.to_vec())
}

impl QpCache {
    pub fn new(settings: &QpSettings) -> QpCache {
        QpCache { settings: settings.clone(), ..QpCache::default() }
    }

    /// Solves the QP; the solution is written to `x` (length `n`). Returns the iterations.
    ///
    /// Inequality-only problems (the null-space path's) go through the least-distance form;
    /// problems with equality rows (the reference path's) are solved as given, because
    /// whitening makes equality rows with components along weakly damped directions nearly
    /// parallel. Either way the interior point's answer is then polished by an exact
    /// active-set iteration.
    pub fn solve(&mut self, qp: &DenseQp, x: &mut [f64]) -> Result<u32, QpFailure> {
        if !qp.e.is_empty() {
            return self.solve_direct(qp, x);
        }
        let n = qp.n;
        // P = L Lᵀ. The factor's buffer is taken out of `self` for the duration of the solve.
        let mut l = self.l.take().unwrap_or_else(|| Buf::new(n, n));
        if l.ld < n || l.data.len() < n * l.ld {
            l = Buf::new(n, n);
        }
        let r = self.solve_factored(qp, &mut l, x);
        self.l = Some(l);
        r
    }

    fn solve_factored(
        &mut self,
        qp: &DenseQp,
        l: &mut Buf,
        x: &mut [f64],
    ) -> Result<u32, QpFailure> {
        let n = qp.n;
        for j in 0..n {
            for i in j..n {
                l.set(i, j, qp.p[j * n + i]);
            }
        }
        if !cholesky(l, n) {
            return Err(QpFailure::Setup("objective is not positive definite".into()));
        }
        let l = &*l;
        // x0 = −P⁻¹ q.
        self.x0.clear();
        self.x0.extend(qp.q.iter().map(|v| -v));
        super::dense::cholesky_solve(l, n, &mut self.x0);
        // Transformed, normalised rows ĝ = L⁻¹ g (forward substitution), right-hand sides.
        let neq = qp.e.len();
        let nin = qp.h.len();
        self.rows.clear();
        self.rhs.clear();
        let mut kept_eq = 0;
        for (k, (row, &rhs)) in
            qp.eq.chunks_exact(n).zip(&qp.e).chain(qp.g.chunks_exact(n).zip(&qp.h)).enumerate()
        {
            let start = self.rows.len();
            self.rows.extend_from_slice(row);
            let r = &mut self.rows[start..];
            super::dense::forward_solve(l, n, r);
            let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            let b = rhs - row.iter().zip(&self.x0).map(|(a, x)| a * x).sum::<f64>();
            if norm < 1e-12 {
                // A row the variables cannot move: drop it (an equality must then hold as is).
                self.rows.truncate(start);
                if k < neq && b.abs() > 1e-9 {
                    return Err(QpFailure::Status("inconsistent equality row".into()));
                }
                if k >= neq && b < -1e-9 {
                    return Err(QpFailure::Status("infeasible bound row".into()));
                }
                continue;
            }
            for v in r.iter_mut() {
                *v /= norm;
            }
            self.rhs.push(b / norm);
            if k < neq {
                kept_eq += 1;
            }
        }
        let m = self.rhs.len();
        let kept_in = m - kept_eq;
        let _ = nin;
        // Column-major values of the stacked constraint matrix.
        self.a_vals.clear();
        self.a_vals.resize(m * n, 0.0);
        for (i, row) in self.rows.chunks_exact(n).enumerate() {
            for (j, v) in row.iter().enumerate() {
                self.a_vals[j * m + i] = *v;
            }
        }
        self.q_zero.clear();
        self.q_zero.resize(n, 0.0);
        self.p_vals.clear();
        self.p_vals.resize(n, 1.0);
        self.w.clear();
        self.w.resize(n, 0.0);
        self.exact = true;
        // First the exact dual active-set method (Goldfarb–Idnani on the least-distance
        // form): with a handful of bounds active it ends in a few steps on a verified KKT
        // point, and Clarabel is not needed.
        let its = if m == 0 {
            0
        } else if kept_eq == 0 && !self.clarabel_only && self.dual_active_set(n) {
            self.warm_hits += 1;
            0
        } else {
            // Equality rows need iterative refinement: without it the KKT regularisation
            // leaves residuals of order δ·λ on them, and the multipliers can be large.
            let robust = kept_eq > 0;
            match self.solve_ldp(n, kept_eq, kept_in, robust) {
                Ok(its) => its,
                Err(QpFailure::Status(_)) if !robust => {
                    self.solve_ldp(n, kept_eq, kept_in, true)?
                }
                Err(e) => return Err(e),
            }
        };
        // x = x0 + L⁻ᵀ w (back substitution).
        let mut w = std::mem::take(&mut self.w);
        super::dense::backward_solve(l, n, &mut w);
        for i in 0..n {
            x[i] = self.x0[i] + w[i];
        }
        self.w = w;
        if x[..n].iter().any(|v| !v.is_finite()) {
            return Err(QpFailure::Status("non-finite solution".into()));
        }
        Ok(its)
    }

    /// The reference path: Clarabel on the problem as given (objective scaled so the largest
    /// curvature is 1), then the active-set polish on the KKT system in `x`. Allocates; not
    /// used on the fast path.
    fn solve_direct(&mut self, qp: &DenseQp, x: &mut [f64]) -> Result<u32, QpFailure> {
        use nalgebra::{DMatrix, DVector};
        let n = qp.n;
        let (neq, nin) = (qp.e.len(), qp.h.len());
        let m = neq + nin;
        let pmax = (0..n).map(|i| qp.p[i * n + i].abs()).fold(0.0, f64::max).max(1e-300);
        let scale = 1.0 / pmax;
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut pv = Vec::new();
        for j in 0..n {
            for i in 0..=j {
                rowval.push(i);
                pv.push(qp.p[j * n + i] * scale);
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(n, n, colptr, rowval, pv);
        let qs: Vec<f64> = qp.q.iter().map(|v| v * scale).collect();
        let mut av = vec![0.0; m * n];
        for j in 0..n {
            for i in 0..neq {
                av[j * m + i] = qp.eq[i * n + j];
            }
            for i in 0..nin {
                av[j * m + neq + i] = qp.g[i * n + j];
            }
        }
        let a = dense_csc(m, n, &av);
        let b: Vec<f64> = qp.e.iter().chain(&qp.h).copied().collect();
        let mut cones = vec![SupportedConeT::ZeroConeT(neq)];
        if nin > 0 {
            cones.push(SupportedConeT::NonnegativeConeT(nin));
        }
        let settings = self.settings.clarabel(true)?;
        let mut solver = DefaultSolver::new(&p, &qs, &a, &b, &cones, settings)
            .map_err(|e| QpFailure::Setup(e.to_string()))?;
        solver.solve();
        self.solves += 1;
        let sol = &solver.solution;
        // A stalled solve (insufficient progress, iteration cap) still ends near the optimum:
        // its active set goes to the polish, and only a failed polish makes it an error.
        let converged = matches!(sol.status, SolverStatus::Solved | SolverStatus::AlmostSolved);
        let stalled =
            matches!(sol.status, SolverStatus::InsufficientProgress | SolverStatus::MaxIterations);
        if !(converged || stalled) || sol.x.iter().any(|v| !v.is_finite()) {
            return Err(QpFailure::Status(format!("{:?}", sol.status)));
        }
        let status = sol.status;
        x[..n].copy_from_slice(&sol.x);
        let its = sol.iterations;
        // Active-set polish on the KKT system.
        let pm = DMatrix::from_column_slice(n, n, &qp.p);
        let row = |i: usize| -> &[f64] {
            if i < neq {
                &qp.eq[i * n..(i + 1) * n]
            } else {
                &qp.g[(i - neq) * n..(i - neq + 1) * n]
            }
        };
        let rhs = |i: usize| if i < neq { qp.e[i] } else { qp.h[i - neq] };
        // Zero equality rows (a task row with weight 0) carry no constraint.
        let nonzero = |i: usize| row(i).iter().any(|v| v.abs() > 1e-14);
        let mut active: Vec<usize> = (0..neq).filter(|&i| nonzero(i)).collect();
        active.extend((neq..m).filter(|&i| sol.z[i] > sol.s[i]));
        self.exact = false;
        for _ in 0..2 * m + 2 {
            let k = active.len();
            let mut kkt = DMatrix::zeros(n + k, n + k);
            kkt.view_mut((0, 0), (n, n)).copy_from(&pm);
            let mut r = DVector::zeros(n + k);
            for i in 0..n {
                r[i] = -qp.q[i];
            }
            for (c, &i) in active.iter().enumerate() {
                for (j, v) in row(i).iter().enumerate() {
                    kkt[(n + c, j)] = *v;
                    kkt[(j, n + c)] = *v;
                }
                r[n + c] = rhs(i);
            }
            let Some(z) = kkt.clone().lu().solve(&r) else { break };
            if (&kkt * &z - &r).amax() > 1e-9 * (1.0 + r.amax()) {
                break; // degenerate active set
            }
            // Multipliers of `≤` rows must be ≥ 0 (KKT: P x + q + Aᵀν = 0).
            let worst = (0..k).filter(|&c| active[c] >= neq).map(|c| (c, z[n + c])).fold(
                None,
                |acc: Option<(usize, f64)>, c| match acc {
                    Some(a) if a.1 <= c.1 => Some(a),
                    _ => Some(c),
                },
            );
            if let Some((c, nu)) = worst
                && nu < -1e-9
            {
                active.remove(c);
                continue;
            }
            let xs = z.rows(0, n);
            let viol = (neq..m)
                .filter(|i| !active.contains(i))
                .map(|i| {
                    (i, row(i).iter().zip(xs.iter()).map(|(a, b)| a * b).sum::<f64>() - rhs(i))
                })
                .fold(None, |acc: Option<(usize, f64)>, c| match acc {
                    Some(a) if a.1 >= c.1 => Some(a),
                    _ => Some(c),
                });
            match viol {
                Some((i, v)) if v > 1e-10 => active.push(i),
                _ => {
                    x[..n].copy_from_slice(xs.as_slice());
                    self.exact = true;
                    break;
                }
            }
        }
        if !converged && !self.exact {
            return Err(QpFailure::Status(format!("{status:?}")));
        }
        Ok(its)
    }

    fn solve_ldp(
        &mut self,
        n: usize,
        neq: usize,
        nin: usize,
        robust: bool,
    ) -> Result<u32, QpFailure> {
        let shape = (n, neq, nin, robust);
        let idx = match self.entries.iter().position(|c| c.shape == shape) {
            Some(i) => {
                let c = &mut self.entries[i];
                c.solver
                    .update_A(&self.a_vals)
                    .and_then(|_| c.solver.update_b(&self.rhs))
                    .map_err(|e| QpFailure::Setup(e.to_string()))?;
                i
            }
            None => {
                let p = identity_csc(n, &self.p_vals);
                let a = dense_csc(neq + nin, n, &self.a_vals);
                let mut cones = Vec::new();
                if neq > 0 {
                    cones.push(SupportedConeT::ZeroConeT(neq));
                }
                if nin > 0 {
                    cones.push(SupportedConeT::NonnegativeConeT(nin));
                }
                let settings = self.settings.clarabel(robust)?;
                let solver = DefaultSolver::new(&p, &self.q_zero, &a, &self.rhs, &cones, settings)
                    .map_err(|e| QpFailure::Setup(e.to_string()))?;
                self.entries.push(Cached { shape, solver });
                self.entries.len() - 1
            }
        };
        let c = &mut self.entries[idx];
        c.solver.solve();
        self.solves += 1;
        let sol = &c.solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                self.w.copy_from_slice(&sol.x);
                // Active set as the interior point sees it: equalities, and inequalities whose
                // multiplier exceeds their slack.
                self.active.clear();
                self.active.extend(0..neq);
                self.active.extend((neq..neq + nin).filter(|&i| sol.z[i] > sol.s[i]));
                let its = sol.iterations;
                self.exact = self.polish(n, neq);
                Ok(its)
            }
            other => Err(QpFailure::Status(format!("{other:?}"))),
        }
    }

    /// The Goldfarb–Idnani dual method for `min ½‖w‖²  s.t.  G w ≤ h` (rows of `self.rows`,
    /// `self.rhs`): from the unconstrained optimum `w = 0`, take the most violated row and
    /// move along its direction projected on the null space of the active rows, dropping an
    /// active row whose multiplier reaches zero first (partial step), adding the row once it
    /// holds (full step). The dual objective grows at every step, so it terminates; the end
    /// point is checked against the KKT conditions. Returns false (and leaves `self.w`) on an
    /// infeasible or numerically degenerate problem.
    fn dual_active_set(&mut self, n: usize) -> bool {
        let m = self.rhs.len();
        let mut w = std::mem::take(&mut self.wp);
        w.clear();
        w.resize(n, 0.0);
        let mut g = self.gram.take().unwrap_or_else(|| Buf::new(n, n));
        if g.ld < n || g.data.len() < n * g.ld {
            g = Buf::new(n, n);
        }
        self.active.clear();
        self.lambda.clear();
        let mut r = std::mem::take(&mut self.w); // scratch for (A Aᵀ)⁻¹ A g_p
        let mut z = vec![0.0; 0];
        std::mem::swap(&mut z, &mut self.x0_scratch);
        z.clear();
        z.resize(n, 0.0);
        let mut ok = false;
        'outer: for _ in 0..4 * m + 8 {
            let rows = &self.rows;
            let row = |i: usize| &rows[i * n..(i + 1) * n];
            let dotw = |i: usize, w: &[f64]| row(i).iter().zip(w).map(|(a, b)| a * b).sum::<f64>();
            // Most violated row not yet active (rows are unit vectors: 1e-9 is rounding).
            let mut p = usize::MAX;
            let mut worst = 1e-9;
            for i in 0..m {
                let v = dotw(i, &w) - self.rhs[i];
                if v > worst && !self.active.contains(&i) {
                    worst = v;
                    p = i;
                }
            }
            if p == usize::MAX {
                ok = true;
                break;
            }
            let mut lam_p = 0.0;
            for _ in 0..m + 2 {
                let k = self.active.len();
                if !factor_gram(&mut g, rows, n, &self.active, 0.0) {
                    break 'outer;
                }
                r.clear();
                r.extend(
                    self.active
                        .iter()
                        .map(|&a| row(a).iter().zip(row(p)).map(|(x, y)| x * y).sum::<f64>()),
                );
                if k > 0 {
                    super::dense::cholesky_solve(&g, k, &mut r);
                }
                z.copy_from_slice(row(p));
                for (j, &a) in self.active.iter().enumerate() {
                    for (zi, ai) in z.iter_mut().zip(row(a)) {
                        *zi -= r[j] * ai;
                    }
                }
                // Partial step: the first active multiplier to reach zero.
                let (mut t1, mut drop) = (f64::INFINITY, usize::MAX);
                for (j, (&lj, &rj)) in self.lambda.iter().zip(&r).enumerate() {
                    if rj > 1e-12 && lj / rj < t1 {
                        t1 = lj / rj;
                        drop = j;
                    }
                }
                // Full step: the violated row holds.
                let zg: f64 = z.iter().zip(row(p)).map(|(a, b)| a * b).sum();
                let viol = dotw(p, &w) - self.rhs[p];
                let t2 = if zg > 1e-12 { viol.max(0.0) / zg } else { f64::INFINITY };
                let t = t1.min(t2);
                if !t.is_finite() {
                    break 'outer; // infeasible (or degenerate): leave it to Clarabel
                }
                for (wi, zi) in w.iter_mut().zip(&z) {
                    *wi -= t * zi;
                }
                for (lj, rj) in self.lambda.iter_mut().zip(&r) {
                    *lj -= t * rj;
                }
                lam_p += t;
                if t2 <= t1 {
                    self.active.push(p);
                    self.lambda.push(lam_p);
                    continue 'outer;
                }
                self.active.remove(drop);
                self.lambda.remove(drop);
            }
            break;
        }
        // Verify: feasible everywhere, active rows tight, multipliers non-negative.
        if ok {
            let rows = &self.rows;
            let dotw =
                |i: usize| rows[i * n..(i + 1) * n].iter().zip(&w).map(|(a, b)| a * b).sum::<f64>();
            ok = (0..m).all(|i| dotw(i) <= self.rhs[i] + 1e-9)
                && self.active.iter().all(|&i| (dotw(i) - self.rhs[i]).abs() <= 1e-9)
                && self.lambda.iter().all(|&l| l >= -1e-12);
        }
        self.w = r;
        self.w.clear();
        self.w.resize(n, 0.0);
        if ok {
            self.w.copy_from_slice(&w);
        }
        self.x0_scratch = z;
        self.wp = w;
        self.gram = Some(g);
        ok
    }

    /// Replaces the interior-point `w` by the exact optimum, found by an active-set iteration
    /// started from the interior point's active set: solve the least-distance point of the
    /// active rows, `w = Aₐᵀ λ` with `(Aₐ Aₐᵀ) λ = bₐ`; drop an inequality whose multiplier has
    /// the wrong sign, or add the most violated row; stop when neither happens (KKT hold: the
    /// point is the exact optimum). Interior points end with errors of order sqrt(tol) on
    /// weakly active rows; this removes them. Returns whether it succeeded; on failure (a
    /// degenerate set, or no convergence within `2m` changes) the interior-point `w` stays.
    fn polish(&mut self, n: usize, neq: usize) -> bool {
        let m = self.rhs.len();
        let mut wp = std::mem::take(&mut self.wp);
        let mut g = self.gram.take().unwrap_or_else(|| Buf::new(n, n));
        if g.ld < n || g.data.len() < n * g.ld {
            g = Buf::new(n, n);
        }
        let mut done = false;
        for _ in 0..2 * m + 2 {
            let k = self.active.len();
            if k > n {
                break;
            }
            let rows = &self.rows;
            let row = |i: usize| &rows[i * n..(i + 1) * n];
            if !factor_gram(&mut g, rows, n, &self.active, 1e-5) {
                break;
            }
            self.lambda.clear();
            self.lambda.extend(self.active.iter().map(|&i| self.rhs[i]));
            if k > 0 {
                super::dense::cholesky_solve(&g, k, &mut self.lambda);
            }
            // Wrong-signed inequality multiplier (w = Aᵀλ, so λ ≤ 0 for `≤` rows): drop it.
            let worst = self
                .active
                .iter()
                .zip(&self.lambda)
                .enumerate()
                .filter(|(_, (i, _))| **i >= neq)
                .map(|(pos, (_, l))| (pos, *l))
                .fold(None, |acc: Option<(usize, f64)>, c| match acc {
                    Some(a) if a.1 >= c.1 => Some(a),
                    _ => Some(c),
                });
            if let Some((pos, l)) = worst
                && l > 1e-12
            {
                self.active.remove(pos);
                continue;
            }
            wp.clear();
            wp.resize(n, 0.0);
            for (&i, &l) in self.active.iter().zip(&self.lambda) {
                for (wj, rj) in wp.iter_mut().zip(row(i)) {
                    *wj += l * rj;
                }
            }
            let dot = |i: usize| row(i).iter().zip(&wp).map(|(a, b)| a * b).sum::<f64>();
            let violated = (neq..m)
                .filter(|i| !self.active.contains(i))
                .map(|i| (i, dot(i) - self.rhs[i]))
                .fold(None, |acc: Option<(usize, f64)>, c| match acc {
                    Some(a) if a.1 >= c.1 => Some(a),
                    _ => Some(c),
                });
            match violated {
                Some((i, v)) if v > 1e-12 => self.active.push(i),
                _ => {
                    done = self.active.iter().all(|&i| (dot(i) - self.rhs[i]).abs() <= 1e-10);
                    break;
                }
            }
        }
        if done {
            self.w.copy_from_slice(&wp);
        }
        self.wp = wp;
        self.gram = Some(g);
        done
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// Exact solution by enumerating active sets (small problems only): for each subset of
    /// inequality rows held as equalities, solve the KKT system; keep the feasible one with
    /// the lowest objective.
    fn brute_force(qp: &DenseQp) -> DVector<f64> {
        let n = qp.n;
        let p = DMatrix::from_column_slice(n, n, &qp.p);
        let q = DVector::from_column_slice(&qp.q);
        let neq = qp.e.len();
        let nin = qp.h.len();
        let mut best: Option<(f64, DVector<f64>)> = None;
        for mask in 0u32..(1 << nin) {
            let act: Vec<usize> = (0..nin).filter(|i| mask >> i & 1 == 1).collect();
            let m = neq + act.len();
            let mut kkt = DMatrix::zeros(n + m, n + m);
            let mut rhs = DVector::zeros(n + m);
            kkt.view_mut((0, 0), (n, n)).copy_from(&p);
            rhs.rows_mut(0, n).copy_from(&(-&q));
            let mut put = |r: usize, row: &[f64], b: f64| {
                for j in 0..n {
                    kkt[(n + r, j)] = row[j];
                    kkt[(j, n + r)] = row[j];
                }
                rhs[n + r] = b;
            };
            for k in 0..neq {
                put(k, &qp.eq[k * n..(k + 1) * n], qp.e[k]);
            }
            for (r, &k) in act.iter().enumerate() {
                put(neq + r, &qp.g[k * n..(k + 1) * n], qp.h[k]);
            }
            let Some(sol) = kkt.clone().lu().solve(&rhs) else { continue };
            if (&kkt * &sol - &rhs).amax() > 1e-9 {
                continue; // singular KKT: this active set has no unique point
            }
            let x = sol.rows(0, n).into_owned();
            let feasible = (0..nin).all(|k| {
                let gx: f64 = (0..n).map(|j| qp.g[k * n + j] * x[j]).sum();
                gx <= qp.h[k] + 1e-9
            });
            if feasible {
                let f = 0.5 * x.dot(&(&p * &x)) + q.dot(&x);
                if best.as_ref().is_none_or(|(bf, _)| f < *bf) {
                    best = Some((f, x));
                }
            }
        }
        best.expect("a feasible active set").1
    }

    #[test]
    fn least_distance_form_matches_active_set_enumeration() {
        let mut seed = 3;
        let mut cache = QpCache::new(&QpSettings::default());
        let mut worst: f64 = 0.0;
        for case in 0..40 {
            let n = 2 + case % 5;
            let nin = 1 + case % 6;
            let neq = case % 3 % n.min(2);
            let mut qp = DenseQp::default();
            qp.reset(n);
            // Ill-conditioned SPD P: curvatures from 1e-6 to 1, as in a damped IK level.
            let a = DMatrix::from_fn(n, n, |_, _| lcg(&mut seed));
            let (qr_q, _) = a.qr().unpack();
            let diag = DVector::from_fn(n, |i, _| 10f64.powf(-6.0 * i as f64 / (n - 1) as f64));
            let p = &qr_q * DMatrix::from_diagonal(&diag) * qr_q.transpose();
            qp.p.copy_from_slice(p.as_slice());
            // q = −P x*: the unconstrained optimum x* is O(1), as a damped IK level's is.
            let xs = DVector::from_fn(n, |_, _| 3.0 * lcg(&mut seed));
            let qv = -(&p * &xs);
            qp.q.copy_from_slice(qv.as_slice());
            for _ in 0..neq {
                qp.eq.extend((0..n).map(|_| lcg(&mut seed)));
                qp.e.push(0.2 * lcg(&mut seed));
            }
            for _ in 0..nin {
                qp.g.extend((0..n).map(|_| lcg(&mut seed)));
                qp.h.push(0.5 + 0.5 * lcg(&mut seed));
            }
            // Keep the problem feasible: start from a point satisfying the equalities.
            let mut x = vec![0.0; n];
            cache.solve(&qp, &mut x).unwrap();
            let exact = brute_force(&qp);
            let err = (0..n).map(|i| (x[i] - exact[i]).abs()).fold(0.0, f64::max);
            // The Clarabel route (the fallback), polished, on the same problem.
            let mut y = vec![0.0; n];
            cache.clarabel_only = true;
            cache.solve(&qp, &mut y).unwrap();
            cache.clarabel_only = false;
            let err = (0..n).map(|i| (y[i] - exact[i]).abs()).fold(err, f64::max);
            let scale = exact.amax().max(1.0);
            worst = worst.max(err / scale);
        }
        assert!(worst < 1e-8, "worst relative error {worst}");
    }
}
