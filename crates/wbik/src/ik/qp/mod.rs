//! Dense strictly convex QPs `min ½ xᵀPx + qᵀx  s.t.  E x = e,  G x ≤ h` (the bounded levels of
//! the IK), solved after a change of variables that makes the objective perfectly conditioned.
//!
//! With `P = L Lᵀ` and the unconstrained minimiser `x₀ = −P⁻¹q`, the substitution
//! `x = x₀ + L⁻ᵀ w` turns the problem into the least-distance problem
//! `min ½‖w‖²  s.t.  (E L⁻ᵀ) w = e − E x₀,  (G L⁻ᵀ) w ≤ h − G x₀` (rows normalised).
//! The IK's levels have curvatures from μ² (damping) to σ² (task): solved as given, an interior
//! point method stops with errors of order sqrt(tol)/μ along the damped directions; in `w` every
//! direction has unit curvature and the error in `x` stays of order tol/μ.
//!
//! - this module: the problem ([`DenseQp`]), the change of variables and the choice of method;
//! - [`dual`]: the exact Goldfarb–Idnani dual active-set method, tried first;
//! - [`interior`]: Clarabel's interior point (solver objects cached per problem shape, reused
//!   through `update_A/b`) with an exact active-set polish, when the dual method gives up, and
//!   the reference path's problems with equality rows.

// Index loops read like the triangular solves they implement.
#![allow(clippy::needless_range_loop)]

mod dual;
mod interior;
#[cfg(test)]
mod tests;

use super::dense::{Buf, cholesky};
use super::settings::QpSettings;
use interior::Cached;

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
        crate::ik::dense::cholesky_solve(l, n, &mut self.x0);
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
            crate::ik::dense::forward_solve(l, n, r);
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
        crate::ik::dense::backward_solve(l, n, &mut w);
        for i in 0..n {
            x[i] = self.x0[i] + w[i];
        }
        self.w = w;
        if x[..n].iter().any(|v| !v.is_finite()) {
            return Err(QpFailure::Status("non-finite solution".into()));
        }
        Ok(its)
    }
}
