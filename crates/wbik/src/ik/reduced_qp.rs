//! A bounded level of the null-space path: the QP over the level's free space.
//!
//! In the reduced coordinates `y` (`v = v_prev + Z y`, `d` unknowns) the level is
//! `min ‖M y − r‖² + μ²‖y‖²` subject to the bound rows `lb ≤ v_prev + Z y ≤ ub` of the joints
//! that matter. Rows are added in rounds (the joints the unconstrained step violates or that
//! sit on a bound, then any newly violated one), and all of them in the last round, so the
//! QP stays small in the common case of a few active bounds.

use super::workspace::add_zy;
use super::{IkError, WholeBodyIk};

impl WholeBodyIk {
    /// Re-solves a level whose unconstrained optimum leaves the bounds: a QP in the reduced
    /// coordinates `y` (`v = v_prev + Z y`) with the bound rows of the joints that matter.
    pub(super) fn reduced_qp(
        &mut self,
        k: usize,
        m: usize,
        s: usize,
        mu2: f64,
    ) -> Result<u32, IkError> {
        let n = self.ws.n;
        let d = n - s;
        // Start with the joints the unconstrained step violates or that sit on a bound.
        for i in 6..n {
            let (x, v) = (self.ws.cand[i], self.ws.v[i]);
            let (lo, hi) = (self.ws.lb[i], self.ws.ub[i]);
            self.ws.active[i] = x < lo || x > hi || v <= lo + 1e-9 || v >= hi - 1e-9;
        }
        let mut iterations = 0;
        let rounds = self.settings.bound_rounds;
        for round in 0..=rounds {
            if round == rounds {
                for i in 6..n {
                    self.ws.active[i] = true;
                }
            }
            let ws = &self.ws;
            let p = &mut self.problem;
            if round == 0 {
                // The objective is the same every round: P = 2(MᵀM + μ²I), q = −2Mᵀr, built
                // from M's rows by rank-one updates over contiguous memory.
                p.reset(d);
                for i in 0..d {
                    p.p[i * d + i] = 2.0 * mu2;
                }
                for rr in 0..m {
                    let row = ws.mt.col(rr, d);
                    let rhs = ws.r[rr];
                    for (a, &ra) in row.iter().enumerate() {
                        if ra == 0.0 {
                            continue;
                        }
                        p.q[a] -= 2.0 * ra * rhs;
                        for (pa, rb) in p.p[a * d..a * d + d].iter_mut().zip(row) {
                            *pa += 2.0 * ra * rb;
                        }
                    }
                }
            } else {
                p.clear_rows();
            }
            for i in 6..n {
                if !ws.active[i] {
                    continue;
                }
                // A joint the higher levels already fix cannot be moved here: no row.
                let zrow_norm: f64 = (0..d).map(|c| ws.z.at(i, s + c).powi(2)).sum();
                if zrow_norm < 1e-18 {
                    continue;
                }
                if ws.ub[i].is_finite() {
                    p.g.extend((0..d).map(|c| ws.z.at(i, s + c)));
                    p.h.push((ws.ub[i] - ws.v[i]).max(0.0));
                }
                if ws.lb[i].is_finite() {
                    p.g.extend((0..d).map(|c| -ws.z.at(i, s + c)));
                    p.h.push((ws.v[i] - ws.lb[i]).max(0.0));
                }
            }
            let ws = &mut self.ws;
            iterations += self
                .qp
                .solve(&self.problem, &mut ws.y)
                .map_err(|e| IkError::Solver { level: k, reason: format!("{e:?}") })?;
            ws.cand.copy_from_slice(&ws.v);
            add_zy(ws, s, d);
            let mut violated = false;
            for i in 6..n {
                if ws.cand[i] < ws.lb[i] - 1e-9 || ws.cand[i] > ws.ub[i] + 1e-9 {
                    violated |= !ws.active[i];
                    ws.active[i] = true;
                }
            }
            if !violated {
                // Interior-point solutions sit within tolerance of the bounds: clip the rest.
                for i in 6..n {
                    ws.cand[i] = ws.cand[i].clamp(ws.lb[i], ws.ub[i]);
                }
                std::mem::swap(&mut ws.v, &mut ws.cand);
                return Ok(iterations);
            }
        }
        Err(IkError::Solver { level: k, reason: "bounds could not be met".into() })
    }
}
