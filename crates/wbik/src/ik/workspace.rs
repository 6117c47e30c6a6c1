//! Per-solve scratch of the IK, sized once for the largest level: evaluation does not
//! allocate. Rows and columns are in the weighted velocity coordinates `u = v / scale`.

use nalgebra::{Matrix3xX, Matrix6xX};

use super::dense::{Buf, dot};

/// The scratch of one solve: `n = 6 + nq` velocities, up to `m_max` rows a level.
#[derive(Debug, Clone)]
pub(super) struct Workspace {
    pub(super) n: usize,
    pub(super) m_max: usize,
    /// The level's weighted rows, one per buffer column (row `i` of A is `a.col(i, n)`).
    pub(super) a: Buf,
    pub(super) b: Vec<f64>,
    /// Orthonormal basis of the velocity space; columns `s..n` span the free space left.
    pub(super) z: Buf,
    /// The solution so far (levels solved), weighted coordinates.
    pub(super) v: Vec<f64>,
    /// A level's candidate solution, checked against the bounds before it replaces `v`.
    pub(super) cand: Vec<f64>,
    /// `M = A Z` by rows: row `i` of M (length d) is `mt.col(i, d)`; i.e. `Mᵀ`, column-major,
    /// which is also the matrix the rank-revealing QR factors.
    pub(super) mt: Buf,
    pub(super) g: Buf,
    pub(super) r: Vec<f64>,
    pub(super) w: Vec<f64>,
    pub(super) y: Vec<f64>,
    pub(super) tau: Vec<f64>,
    pub(super) norms: Vec<f64>,
    pub(super) tmp: Vec<f64>,
    /// Velocity bounds, weighted coordinates (the base rows are unbounded).
    pub(super) lb: Vec<f64>,
    pub(super) ub: Vec<f64>,
    /// Joints whose bound rows the reduced QP includes.
    pub(super) active: Vec<bool>,
    pub(super) q_new: Vec<f64>,
    /// Velocity already spent this tick (the main step, during the correction).
    pub(super) spent: Vec<f64>,
    /// Velocity of the whole tick: the main step plus the corrections.
    pub(super) total: Vec<f64>,
    pub(super) jac6: Matrix6xX<f64>,
    pub(super) jcom: Matrix3xX<f64>,
    /// Rows of the levels solved so far (row-major, weighted) and their achieved values.
    pub(super) fixed_a: Vec<f64>,
    pub(super) fixed_c: Vec<f64>,
}

impl Workspace {
    pub(super) fn new(n: usize, m_max: usize) -> Workspace {
        let m = m_max.max(1);
        let sq = m.max(n);
        Workspace {
            n,
            m_max: m,
            a: Buf::new(n, m),
            b: vec![0.0; m],
            z: Buf::new(n, n),
            v: vec![0.0; n],
            cand: vec![0.0; n],
            mt: Buf::new(n, m),
            g: Buf::new(sq, sq),
            r: vec![0.0; m],
            w: vec![0.0; sq],
            y: vec![0.0; n],
            tau: vec![0.0; m],
            norms: vec![0.0; m],
            tmp: vec![0.0; n],
            lb: vec![0.0; n],
            ub: vec![0.0; n],
            active: vec![false; n],
            q_new: vec![0.0; n - 6],
            spent: vec![0.0; n],
            total: vec![0.0; n],
            jac6: Matrix6xX::zeros(n),
            jcom: Matrix3xX::zeros(n),
            fixed_a: Vec::new(),
            fixed_c: Vec::new(),
        }
    }
}

/// Whether `x` keeps the joint bounds (`ws.lb`, `ws.ub`) to `tol`; the base is free.
pub(super) fn within_bounds(ws: &Workspace, x: &[f64], tol: f64) -> bool {
    (6..ws.n).all(|i| x[i] >= ws.lb[i] - tol && x[i] <= ws.ub[i] + tol)
}

/// `cand += Z[:, s..s+d] y`.
pub(super) fn add_zy(ws: &mut Workspace, s: usize, d: usize) {
    let n = ws.n;
    for c in 0..d {
        let yc = ws.y[c];
        if yc != 0.0 {
            let zc = ws.z.col(s + c, n);
            for (x, z) in ws.cand.iter_mut().zip(zc) {
                *x += z * yc;
            }
        }
    }
}

/// `‖A v − b‖` over the level's `m` weighted rows.
pub(super) fn residual(ws: &Workspace, m: usize) -> f64 {
    (0..m)
        .map(|i| {
            let av = dot(ws.a.col(i, ws.n), &ws.v);
            (av - ws.b[i]).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}
