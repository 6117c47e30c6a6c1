//! Clarabel's interior point on the IK's QPs: solver objects cached per problem shape, the
//! reference path's problems solved as given, and the exact active-set polish of the answers.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::{Buf, DenseQp, QpCache, QpFailure, factor_gram};
use crate::ik::settings::QpSettings;

/// A Clarabel solver built for one problem shape `(n, neq, nin, robust)`.
pub(super) struct Cached {
    shape: (usize, usize, usize, bool),
    solver: DefaultSolver<f64>,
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

impl QpSettings {
    /// The fast profile skips equilibration and iterative refinement (the least-distance form is
    /// already well scaled); the robust profile, used only when the fast one stalls, keeps
    /// Clarabel's defaults for both.
    pub(super) fn clarabel(&self, robust: bool) -> Result<DefaultSettings<f64>, QpFailure> {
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

impl QpCache {
    /// The reference path: Clarabel on the problem as given (objective scaled so the largest
    /// curvature is 1), then the active-set polish on the KKT system in `x`. Allocates; not
    /// used on the fast path.
    pub(super) fn solve_direct(&mut self, qp: &DenseQp, x: &mut [f64]) -> Result<u32, QpFailure> {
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

    pub(super) fn solve_ldp(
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
                crate::ik::dense::cholesky_solve(&g, k, &mut self.lambda);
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
