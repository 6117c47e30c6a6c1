//! Discrete algebraic Riccati equation (DARE) for a 4-state, 1-input system, solved with the
//! structure-preserving doubling algorithm (SDA; Chu, Fan, Lin, Wang, Int. J. Control 2004).
//!
//! The DARE `P = AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA + Q` is written as `P = AᵀP (I + GP)⁻¹ A + Q`
//! with `G = B R⁻¹ Bᵀ`. SDA iterates
//!
//! ```text
//! W = I + G_k H_k
//! A_{k+1} = A_k W⁻¹ A_k
//! G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ
//! H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k
//! ```
//!
//! from `A_0 = A`, `G_0 = G`, `H_0 = Q`; `H_k` converges quadratically to the stabilising
//! solution when (A, B) is stabilisable and (A, Q^½) detectable. Each iteration doubles the
//! horizon, so the error after k iterations falls like `ρ(A − BK)^(2^(k+1))`.

use nalgebra::{Matrix4, Vector4};

use crate::error::PreviewError;

/// Stabilising solution of the DARE and how it was reached.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DareSolution {
    /// The solution P (symmetric positive semi-definite).
    pub p: Matrix4<f64>,
    /// Doubling iterations done.
    pub iterations: usize,
}

/// Solves `P = AᵀPA − AᵀPb (r + bᵀPb)⁻¹ bᵀPA + Q` for the stabilising P.
///
/// Stops when the relative Frobenius change of `H_k` is at most `tolerance`; fails with
/// [`PreviewError::RiccatiNotConverged`] after `max_iterations`.
pub(crate) fn solve_dare(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    tolerance: f64,
    max_iterations: usize,
) -> Result<DareSolution, PreviewError> {
    let mut ak = *a;
    let mut gk = b * b.transpose() / r;
    let mut hk = *q;
    let mut change = f64::INFINITY;
    for iteration in 1..=max_iterations {
        let w = Matrix4::identity() + gk * hk;
        let lu = w.lu();
        let (Some(w_a), Some(w_g)) = (lu.solve(&ak), lu.solve(&gk)) else {
            return Err(PreviewError::RiccatiFailed { reason: "singular matrix I + G·H" });
        };
        let h_next = symmetric(hk + ak.transpose() * hk * w_a);
        let g_next = symmetric(gk + ak * w_g * ak.transpose());
        ak *= w_a;
        if !(h_next.iter().chain(g_next.iter()).chain(ak.iter())).all(|v| v.is_finite()) {
            return Err(PreviewError::RiccatiFailed { reason: "non-finite iterate" });
        }
        change = (h_next - hk).norm() / h_next.norm().max(f64::MIN_POSITIVE);
        hk = h_next;
        gk = g_next;
        if change <= tolerance {
            return Ok(DareSolution { p: hk, iterations: iteration });
        }
    }
    Err(PreviewError::RiccatiNotConverged { iterations: max_iterations, change })
}

/// Relative residual `‖AᵀPA − P − AᵀPb (r + bᵀPb)⁻¹ bᵀPA + Q‖_F / ‖P‖_F` of a candidate P.
pub(crate) fn dare_residual(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> f64 {
    let pb = p * b;
    let s = r + b.dot(&pb);
    let bpa = pb.transpose() * a;
    let lhs = a.transpose() * p * a - p - bpa.transpose() * bpa / s + q;
    lhs.norm() / p.norm().max(f64::MIN_POSITIVE)
}

fn symmetric(m: Matrix4<f64>) -> Matrix4<f64> {
    (m + m.transpose()) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scalar DARE `p = a²p − (abp)²/(r + b²p) + q`, positive root in closed form.
    fn scalar_dare(a: f64, b: f64, q: f64, r: f64) -> f64 {
        let beta = r * (1.0 - a * a) - q * b * b;
        (-beta + (beta * beta + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b)
    }

    #[test]
    fn decoupled_system_matches_closed_forms() {
        // Mode 0: unstable and controlled (scalar DARE). Modes 1..3: stable, uncontrolled, so
        // P_ii is the Stein (discrete Lyapunov) solution q_i / (1 − a_i²).
        let diag = [1.2, 0.5, -0.3, 0.9];
        let qd = [2.0, 1.0, 0.5, 3.0];
        let a = Matrix4::from_diagonal(&Vector4::from(diag));
        let b = Vector4::new(0.7, 0.0, 0.0, 0.0);
        let q = Matrix4::from_diagonal(&Vector4::from(qd));
        let r = 0.4;
        let sol = solve_dare(&a, &b, &q, r, 1e-15, 60).unwrap();
        let mut expected = Matrix4::zeros();
        expected[(0, 0)] = scalar_dare(diag[0], 0.7, qd[0], r);
        for i in 1..4 {
            expected[(i, i)] = qd[i] / (1.0 - diag[i] * diag[i]);
        }
        assert!((sol.p - expected).amax() < 1e-12 * expected.amax(), "{}", sol.p);
        assert!(dare_residual(&a, &b, &q, r, &sol.p) < 1e-14);
    }

    #[test]
    fn unstabilisable_system_is_reported() {
        // An unstable mode that the input cannot reach: no stabilising solution, H_k diverges.
        let a = Matrix4::from_diagonal(&Vector4::new(1.0, 1.5, 0.5, 0.5));
        let b = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let q = Matrix4::identity();
        let err = solve_dare(&a, &b, &q, 1.0, 1e-14, 200).unwrap_err();
        assert!(
            matches!(
                err,
                PreviewError::RiccatiNotConverged { .. } | PreviewError::RiccatiFailed { .. }
            ),
            "{err:?}"
        );
    }
}
