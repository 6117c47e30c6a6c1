//! The reference path ([`super::Method::Clarabel`]): every level one Clarabel QP over all
//! `6 + nq` variables, the levels above as equality rows and every joint bound as an
//! inequality row. The textbook formulation of the hierarchy, slower; the tests compare the
//! fast path against it.

use super::dense::dot;
use super::workspace::{residual, within_bounds};
use super::{IkError, LevelReport, WholeBodyIk};

impl WholeBodyIk {
    /// Level `k` as one Clarabel QP over all variables (the reference formulation).
    pub(super) fn level_clarabel(&mut self, k: usize, m: usize) -> Result<LevelReport, IkError> {
        let mu2 = self.levels[k].damping.powi(2);
        let ws = &mut self.ws;
        let n = ws.n;
        let p = &mut self.problem;
        p.reset(n);
        for i in 0..n {
            for j in 0..n {
                let mut acc = if i == j { mu2 } else { 0.0 };
                for rr in 0..m {
                    acc += ws.a.at(i, rr) * ws.a.at(j, rr);
                }
                p.p[j * n + i] = 2.0 * acc;
            }
            let atb: f64 = (0..m).map(|rr| ws.a.at(i, rr) * ws.b[rr]).sum();
            p.q[i] = -2.0 * (atb + mu2 * ws.v[i]);
        }
        p.eq.extend_from_slice(&ws.fixed_a);
        p.e.extend_from_slice(&ws.fixed_c);
        for i in 6..n {
            if ws.ub[i].is_finite() {
                p.g.extend((0..n).map(|c| if c == i { 1.0 } else { 0.0 }));
                p.h.push(ws.ub[i]);
            }
            if ws.lb[i].is_finite() {
                p.g.extend((0..n).map(|c| if c == i { -1.0 } else { 0.0 }));
                p.h.push(-ws.lb[i]);
            }
        }
        let its = self
            .qp
            .solve(&self.problem, &mut ws.cand)
            .map_err(|e| IkError::Solver { level: k, reason: format!("{e:?}") })?;

        for i in 6..n {
            ws.cand[i] = ws.cand[i].clamp(ws.lb[i], ws.ub[i]);
        }
        std::mem::swap(&mut ws.v, &mut ws.cand);
        for rr in 0..m {
            let row: Vec<f64> = ws.a.col(rr, n).to_vec();
            let val = dot(&row, &ws.v);
            ws.fixed_a.extend_from_slice(&row);
            ws.fixed_c.push(val);
        }
        let active = !within_bounds(ws, &ws.v, -1e-9);
        Ok(LevelReport {
            residual: residual(ws, m),
            rank: m,
            constrained: active,
            qp_iterations: its,
            exact: self.qp.exact,
        })
    }
}
