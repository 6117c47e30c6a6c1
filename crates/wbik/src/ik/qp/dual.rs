//! The exact dual active-set method on the least-distance form, tried before Clarabel.

use super::{Buf, QpCache, factor_gram};

impl QpCache {
    /// The Goldfarb–Idnani dual method for `min ½‖w‖²  s.t.  G w ≤ h` (rows of `self.rows`,
    /// `self.rhs`): from the unconstrained optimum `w = 0`, take the most violated row and
    /// move along its direction projected on the null space of the active rows, dropping an
    /// active row whose multiplier reaches zero first (partial step), adding the row once it
    /// holds (full step). The dual objective grows at every step, so it terminates; the end
    /// point is checked against the KKT conditions. Returns false (and leaves `self.w`) on an
    /// infeasible or numerically degenerate problem.
    pub(super) fn dual_active_set(&mut self, n: usize) -> bool {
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
                    crate::ik::dense::cholesky_solve(&g, k, &mut r);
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
}
