//! The fast path: level `k` solved in the null space of the levels above it.
//!
//! The free space left by levels `0..k` is spanned by columns `s..n` of the orthonormal `Z`
//! (`s` = the rank those levels removed). Over `v = v_prev + Z[:, s..] y` the level is a damped
//! least squares in `y` (`d = n − s` unknowns), solved through the smaller of its two normal
//! matrices. Within the bounds that is the exact constrained optimum; if it leaves them, the
//! level goes to the reduced QP ([`super::reduced_qp`]). Then the level's row space is peeled
//! off `Z` by a column-pivoted Householder QR, so the levels below cannot disturb it.

use super::dense::{apply_reflectors_right, cholesky, cholesky_solve, dot, householder_rank};
use super::workspace::{add_zy, residual, within_bounds};
use super::{IkError, LevelReport, WholeBodyIk};

impl WholeBodyIk {
    /// Level `k` by null-space projection (Clarabel if bounds bind). `m` rows in `ws.a`/`ws.b`.
    pub(super) fn level_null_space(
        &mut self,
        k: usize,
        m: usize,
        z_start: &mut usize,
        last: bool,
    ) -> Result<LevelReport, IkError> {
        let mu2 = self.levels[k].damping.powi(2);
        let ws = &mut self.ws;
        let n = ws.n;
        let s = *z_start;
        let d = n - s;
        let mut rep = LevelReport { exact: true, ..LevelReport::default() };
        if m == 0 || d == 0 {
            rep.residual = residual(ws, m);
            return Ok(rep);
        }
        // r = b − A v;  M = A Z  (m × d), stored by rows.
        for i in 0..m {
            ws.r[i] = ws.b[i] - dot(ws.a.col(i, n), &ws.v);
        }
        for i in 0..m {
            if s == 0 {
                // The top level's free space is everything: Z = I.
                let (src, dst) = (i * ws.a.ld, i * ws.mt.ld);
                let row: &[f64] = &ws.a.data[src..src + n];
                ws.mt.data[dst..dst + n].copy_from_slice(row);
            } else {
                // Rows are sparse (a foot moves through 12 of 36 velocities, a posture row
                // through one): accumulate over the non-zeros, a row of Z each.
                let (ld, zld) = (ws.mt.ld, ws.z.ld);
                let out = &mut ws.mt.data[i * ld..i * ld + d];
                out.fill(0.0);
                for (j, &aij) in ws.a.col(i, n).iter().enumerate() {
                    if aij != 0.0 {
                        let zrow = ws.z.data[(s * zld + j)..].iter().step_by(zld);
                        for (o, zj) in out.iter_mut().zip(zrow) {
                            *o += aij * zj;
                        }
                    }
                }
            }
        }
        // Damped least squares in the reduced space, through the smaller normal matrix.
        let ok = if m <= d {
            for i in 0..m {
                for j in 0..=i {
                    let v = dot(ws.mt.col(i, d), ws.mt.col(j, d)) + if i == j { mu2 } else { 0.0 };
                    ws.g.set(i, j, v);
                }
            }
            let ok = cholesky(&mut ws.g, m);
            if ok {
                ws.w[..m].copy_from_slice(&ws.r[..m]);
                cholesky_solve(&ws.g, m, &mut ws.w[..m]);
                ws.y[..d].fill(0.0);
                for i in 0..m {
                    let wi = ws.w[i];
                    for (y, mi) in ws.y[..d].iter_mut().zip(ws.mt.col(i, d)) {
                        *y += wi * mi;
                    }
                }
            }
            ok
        } else {
            for a in 0..d {
                for b in 0..=a {
                    ws.g.set(a, b, if a == b { mu2 } else { 0.0 });
                }
            }
            ws.y[..d].fill(0.0);
            for i in 0..m {
                let ri = ws.r[i];
                let row = ws.mt.col(i, d);
                for a in 0..d {
                    let ra = row[a];
                    if ra == 0.0 {
                        continue;
                    }
                    ws.y[a] += ri * ra;
                    // Lower triangle, row a: G[a, b] for b ≤ a lives at column b, row a.
                    for (b, rb) in row.iter().enumerate().take(a + 1) {
                        let idx = b * ws.g.ld + a;
                        ws.g.data[idx] += ra * rb;
                    }
                }
            }
            let ok = cholesky(&mut ws.g, d);
            if ok {
                cholesky_solve(&ws.g, d, &mut ws.y[..d]);
            }
            ok
        };
        if !ok {
            return Err(IkError::Solver {
                level: k,
                reason: "singular level (no damping); give the level a damping > 0".into(),
            });
        }
        ws.cand.copy_from_slice(&ws.v);
        add_zy(ws, s, d);
        if within_bounds(ws, &ws.cand, 1e-12) {
            // Clip rounding-level excursions so the next level starts strictly feasible.
            for i in 6..n {
                ws.cand[i] = ws.cand[i].clamp(ws.lb[i], ws.ub[i]);
            }
            std::mem::swap(&mut ws.v, &mut ws.cand);
        } else {
            rep.constrained = true;
            rep.qp_iterations = self.reduced_qp(k, m, s, mu2)?;
            rep.exact = self.qp.exact;
        }
        let ws = &mut self.ws;
        rep.residual = residual(ws, m);
        if !last {
            // Peel the level's row space off the free space: Z ← (Z Q)[:, rank..].
            let rank = householder_rank(
                &mut ws.mt,
                d,
                m,
                &mut ws.tau,
                &mut ws.norms,
                self.settings.rank_tolerance,
            );
            apply_reflectors_right(&mut ws.z, n, s, &ws.mt, d, rank, &ws.tau, &mut ws.tmp);
            *z_start += rank;
            rep.rank = rank;
        }
        Ok(rep)
    }
}
