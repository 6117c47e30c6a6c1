//! Small dense kernels on column-major buffers, allocation-free: Cholesky solves and a
//! column-pivoted Householder QR used to peel null spaces level by level.

// Index loops read like the textbook formulas these kernels implement.
#![allow(clippy::needless_range_loop)]

/// A column-major matrix buffer with a fixed capacity; the used block is given per call.
#[derive(Debug, Clone)]
pub(crate) struct Buf {
    /// Leading dimension (row capacity).
    pub ld: usize,
    pub data: Vec<f64>,
}

impl Buf {
    pub fn new(rows: usize, cols: usize) -> Buf {
        Buf { ld: rows.max(1), data: vec![0.0; rows.max(1) * cols.max(1)] }
    }

    #[inline]
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.data[j * self.ld + i]
    }

    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[j * self.ld + i] = v;
    }

    #[inline]
    pub fn col(&self, j: usize, rows: usize) -> &[f64] {
        &self.data[j * self.ld..j * self.ld + rows]
    }

    #[inline]
    pub fn col_mut(&mut self, j: usize, rows: usize) -> &mut [f64] {
        let ld = self.ld;
        &mut self.data[j * ld..j * ld + rows]
    }
}

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// In-place Cholesky of the leading `n × n` block of a symmetric positive-definite `g`
/// (lower triangle used and overwritten). Returns false if a pivot is not positive.
/// Right-looking, by columns, so every inner loop runs over contiguous memory.
pub(crate) fn cholesky(g: &mut Buf, n: usize) -> bool {
    let ld = g.ld;
    for j in 0..n {
        let (left, right) = g.data.split_at_mut((j + 1) * ld);
        let col = &mut left[j * ld..j * ld + n];
        let d = col[j];
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        col[j] = d;
        for v in &mut col[j + 1..n] {
            *v /= d;
        }
        // Trailing update: column k (rows k..n) -= L[k, j] · L[k..n, j].
        for k in j + 1..n {
            let lkj = col[k];
            if lkj != 0.0 {
                let ck = &mut right[(k - j - 1) * ld + k..(k - j - 1) * ld + n];
                for (c, l) in ck.iter_mut().zip(&col[k..n]) {
                    *c -= lkj * l;
                }
            }
        }
    }
    true
}

/// Solves `L y = b` in place (forward substitution, by columns).
pub(crate) fn forward_solve(l: &Buf, n: usize, x: &mut [f64]) {
    for c in 0..n {
        let col = l.col(c, n);
        let xc = x[c] / col[c];
        x[c] = xc;
        if xc != 0.0 {
            for (xi, lc) in x[c + 1..n].iter_mut().zip(&col[c + 1..n]) {
                *xi -= xc * lc;
            }
        }
    }
}

/// Solves `Lᵀ x = y` in place (back substitution, dot products down columns).
pub(crate) fn backward_solve(l: &Buf, n: usize, x: &mut [f64]) {
    for i in (0..n).rev() {
        let col = l.col(i, n);
        let s = x[i] - dot(&col[i + 1..n], &x[i + 1..n]);
        x[i] = s / col[i];
    }
}

/// Solves `L Lᵀ x = b` in place with the factor from [`cholesky`].
pub(crate) fn cholesky_solve(l: &Buf, n: usize, x: &mut [f64]) {
    forward_solve(l, n, x);
    backward_solve(l, n, x);
}

/// Column-pivoted Householder QR of the leading `rows × cols` block of `x`, stopping at the
/// numerical rank. On return column `k < rank` of `x` holds reflector `k` (entries `k..rows`,
/// unit-normalised so that `H = I − τ u uᵀ`), `tau[k]` its factor. Returns the rank.
///
/// `norms` is scratch of length ≥ `cols`.
pub(crate) fn householder_rank(
    x: &mut Buf,
    rows: usize,
    cols: usize,
    tau: &mut [f64],
    norms: &mut [f64],
    rel_tol: f64,
) -> usize {
    for (j, n) in norms.iter_mut().enumerate().take(cols) {
        *n = dot(x.col(j, rows), x.col(j, rows));
    }
    let first = norms[..cols].iter().cloned().fold(0.0, f64::max).sqrt();
    if first == 0.0 {
        return 0;
    }
    let kmax = rows.min(cols);
    for k in 0..kmax {
        // Pivot: the column with the largest remaining norm.
        let (p, best) = (k..cols)
            .map(|j| (j, norms[j]))
            .fold((k, -1.0), |acc, c| if c.1 > acc.1 { c } else { acc });
        // Recompute the pivot's norm exactly (the running update loses accuracy).
        if p != k {
            for i in 0..rows {
                let (a, b) = (x.at(i, k), x.at(i, p));
                x.set(i, k, b);
                x.set(i, p, a);
            }
            norms.swap(k, p);
        }
        let _ = best;
        let alpha: f64 = x.col(k, rows)[k..].iter().map(|v| v * v).sum::<f64>().sqrt();
        if alpha <= rel_tol * first {
            return k;
        }
        let x0 = x.at(k, k);
        let beta = if x0 >= 0.0 { -alpha } else { alpha };
        // u = x - beta e_k, normalised to u_k = 1.
        let u0 = x0 - beta;
        {
            let c = x.col_mut(k, rows);
            for v in &mut c[k + 1..] {
                *v /= u0;
            }
            c[k] = 1.0;
        }
        let t = (beta - x0) / beta;
        tau[k] = t;
        // Apply H to the remaining columns.
        for j in k + 1..cols {
            let s = {
                let u = &x.col(k, rows)[k..];
                let c = &x.col(j, rows)[k..];
                dot(u, c)
            } * t;
            let ld = x.ld;
            let (left, right) = x.data.split_at_mut(j * ld);
            let u = &left[k * ld + k..k * ld + rows];
            for (c, ui) in right[k..rows].iter_mut().zip(u) {
                *c -= s * ui;
            }
            let r = x.at(k, j);
            norms[j] = (norms[j] - r * r).max(0.0);
        }
    }
    kmax
}

/// Applies reflectors `0..rank` from [`householder_rank`] on the right of the column block
/// `z[:, start..start + rows]` (`n` rows): `Z ← Z H₀ H₁ … H_{rank−1}`.
#[allow(clippy::too_many_arguments)] // the reflectors, their target block and scratch
pub(crate) fn apply_reflectors_right(
    z: &mut Buf,
    n: usize,
    start: usize,
    x: &Buf,
    rows: usize,
    rank: usize,
    tau: &[f64],
    tmp: &mut [f64],
) {
    for k in 0..rank {
        let t = tau[k];
        let u = &x.col(k, rows)[k..];
        // w = Z[:, start+k..] u
        let w = &mut tmp[..n];
        w.fill(0.0);
        for (ii, &ui) in u.iter().enumerate() {
            if ui != 0.0 {
                for (wr, cr) in w.iter_mut().zip(z.col(start + k + ii, n)) {
                    *wr += cr * ui;
                }
            }
        }
        for (ii, &ui) in u.iter().enumerate() {
            let f = t * ui;
            if f != 0.0 {
                for (cr, wr) in z.col_mut(start + k + ii, n).iter_mut().zip(w.iter()) {
                    *cr -= wr * f;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// The peeled basis is orthonormal and orthogonal to the rows, and has the right size.
    #[test]
    fn reflectors_peel_an_orthonormal_null_space() {
        let mut seed = 1;
        for (n, m, rank) in [(10, 3, 3), (12, 5, 3), (8, 8, 8), (9, 4, 1)] {
            // Rows of rank `rank`: combinations of `rank` random vectors.
            let basis: Vec<Vec<f64>> =
                (0..rank).map(|_| (0..n).map(|_| lcg(&mut seed)).collect()).collect();
            let rows: Vec<Vec<f64>> = (0..m)
                .map(|_| {
                    let c: Vec<f64> = (0..rank).map(|_| lcg(&mut seed)).collect();
                    (0..n).map(|j| (0..rank).map(|k| c[k] * basis[k][j]).sum()).collect()
                })
                .collect();
            let mut x = Buf::new(n, m);
            for (i, r) in rows.iter().enumerate() {
                x.col_mut(i, n).copy_from_slice(r);
            }
            let (mut tau, mut norms, mut tmp) = (vec![0.0; m], vec![0.0; m], vec![0.0; n]);
            let got = householder_rank(&mut x, n, m, &mut tau, &mut norms, 1e-10);
            assert_eq!(got, rank);
            let mut z = Buf::new(n, n);
            for i in 0..n {
                z.set(i, i, 1.0);
            }
            apply_reflectors_right(&mut z, n, 0, &x, n, got, &tau, &mut tmp);
            for a in 0..n {
                for b in 0..n {
                    let d = dot(z.col(a, n), z.col(b, n));
                    assert!((d - if a == b { 1.0 } else { 0.0 }).abs() < 1e-12);
                }
            }
            for r in &rows {
                for c in rank..n {
                    assert!(dot(r, z.col(c, n)).abs() < 1e-12, "row not orthogonal to null basis");
                }
            }
        }
    }

    #[test]
    fn cholesky_solves() {
        let mut g = Buf::new(3, 3);
        let a = [[4.0, 2.0, 0.6], [2.0, 5.0, 1.0], [0.6, 1.0, 3.0]];
        for i in 0..3 {
            for j in 0..3 {
                g.set(i, j, a[i][j]);
            }
        }
        assert!(cholesky(&mut g, 3));
        let mut x = [1.0, -2.0, 0.5];
        cholesky_solve(&g, 3, &mut x);
        for i in 0..3 {
            let ax: f64 = (0..3).map(|j| a[i][j] * x[j]).sum();
            assert!((ax - [1.0, -2.0, 0.5][i]).abs() < 1e-14);
        }
    }
}
