//! One tick of the minimum-jerk model for a fixed horizon D: the two discretisations.

use nalgebra::Matrix3;

/// Taylor terms of the scaled exponential. With ‖X‖∞ ≤ 1/2 the remainder after 16 terms is below
/// 0.5¹⁷/17! · e^½ ≈ 4e-20, far under one rounding unit of ‖e^X‖ ≥ e^-½.
const TAYLOR_TERMS: u32 = 16;

/// The map q(i) ↦ q(i+1) of one axis for a fixed target x_f.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Transition {
    /// The paper's matrices, kept as their four distinct coefficients.
    Paper {
        /// Δt, s.
        dt: f64,
        /// 60Δt/D³, 1/s².
        k_x: f64,
        /// 36Δt/D², 1/s.
        k_v: f64,
        /// 1 − 9Δt/D.
        k_a: f64,
    },
    /// Φ = exp(ΔtF), applied to the error state [x − x_f, v, a].
    Exact(Matrix3<f64>),
}

impl Transition {
    /// The paper's A and B for step `dt` and horizon `d` (both in s).
    pub(crate) fn paper(dt: f64, d: f64) -> Self {
        Self::Paper {
            dt,
            k_x: 60.0 * dt / (d * d * d),
            k_v: 36.0 * dt / (d * d),
            k_a: 1.0 - 9.0 * dt / d,
        }
    }

    /// The zero-order-hold discretisation for step `dt` and horizon `d` (both in s).
    pub(crate) fn exact(dt: f64, d: f64) -> Self {
        Self::Exact(exact_phi(dt, d))
    }

    /// Advances one axis state [x, v, a] by one tick towards target `xf`.
    #[inline]
    pub(crate) fn apply(&self, q: &mut [f64; 3], xf: f64) {
        let (x, v, a) = (q[0], q[1], q[2]);
        match self {
            // q(i+1) = A q(i) + B x_f, literally as printed.
            Self::Paper { dt, k_x, k_v, k_a } => {
                q[0] = x + dt * v + dt * dt * a;
                q[1] = v + dt * a;
                q[2] = -k_x * x - k_v * v + k_a * a + k_x * xf;
            }
            // [x_f, 0, 0] is the equilibrium, so the ZOH step is exact in error coordinates; this
            // form keeps the DC gain exactly 1 (B = (I − Φ)e₁ would lose digits to cancellation).
            Self::Exact(phi) => {
                let e = x - xf;
                q[0] = phi[(0, 0)] * e + phi[(0, 1)] * v + phi[(0, 2)] * a + xf;
                q[1] = phi[(1, 0)] * e + phi[(1, 1)] * v + phi[(1, 2)] * a;
                q[2] = phi[(2, 0)] * e + phi[(2, 1)] * v + phi[(2, 2)] * a;
            }
        }
    }
}

/// Φ = exp(ΔtF) with F = [[0, 1, 0], [0, 0, 1], [−60/D³, −36/D², −9/D]].
///
/// Computed on the scaled state [x, vD, aD²], where the generator is r·F₁ with r = Δt/D and
/// F₁ = [[0, 1, 0], [0, 0, 1], [−60, −36, −9]], so the result is equally accurate for any D.
pub(crate) fn exact_phi(dt: f64, d: f64) -> Matrix3<f64> {
    let r = dt / d;
    let generator = Matrix3::new(0.0, r, 0.0, 0.0, 0.0, r, -60.0 * r, -36.0 * r, -9.0 * r);
    let e = expm(&generator);
    // Back to [x, v, a]: Φ_ij = E_ij · D^(j−i).
    Matrix3::from_fn(|i, j| e[(i, j)] * d.powi(j as i32 - i as i32))
}

/// Matrix exponential by scaling and squaring with a Taylor series.
fn expm(m: &Matrix3<f64>) -> Matrix3<f64> {
    let norm = (0..3).map(|i| m.row(i).iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.5 && squarings < 1100 {
        scale *= 0.5;
        squarings += 1;
    }
    let x = m * scale;
    let mut term = Matrix3::identity();
    let mut sum = Matrix3::identity();
    for k in 1..=TAYLOR_TERMS {
        term = term * x / f64::from(k);
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// exp(ΔtF) by classic RK4 on q' = Fq, one column per unit vector, `n` sub-steps.
    fn rk4_phi(dt: f64, d: f64, n: usize) -> Matrix3<f64> {
        let f = |q: [f64; 3]| {
            [q[1], q[2], -60.0 / d.powi(3) * q[0] - 36.0 / d.powi(2) * q[1] - 9.0 / d * q[2]]
        };
        let axpy =
            |q: [f64; 3], k: [f64; 3], s: f64| [q[0] + s * k[0], q[1] + s * k[1], q[2] + s * k[2]];
        let h = dt / n as f64;
        let mut out = Matrix3::zeros();
        for col in 0..3 {
            let mut q = [0.0; 3];
            q[col] = 1.0;
            for _ in 0..n {
                let k1 = f(q);
                let k2 = f(axpy(q, k1, h / 2.0));
                let k3 = f(axpy(q, k2, h / 2.0));
                let k4 = f(axpy(q, k3, h));
                for i in 0..3 {
                    q[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            for i in 0..3 {
                out[(i, col)] = q[i];
            }
        }
        out
    }

    #[test]
    fn exponential_matches_fine_rk4_over_one_step() {
        let dt = 0.005;
        // From the default constant horizon down to the shortest receding midpoint (Δt/D = 2).
        for d in [5.0 / 6.0, 0.25, 0.05, 0.0245, 0.01, 0.005, 0.0025] {
            let phi = exact_phi(dt, d);
            let reference = rk4_phi(dt, d, 4000);
            for i in 0..3 {
                for j in 0..3 {
                    // Entries carry units D^(j−i); compare on that scale. RK4 with 4000 sub-steps
                    // is accurate to ~(4.7·Δt/D/4000)⁴ ≪ 1e-12 here.
                    let s = d.powi(j as i32 - i as i32);
                    let err = (phi[(i, j)] - reference[(i, j)]).abs() / s;
                    assert!(err < 1e-12, "D = {d}, entry ({i},{j}): error {err:e}");
                }
            }
        }
    }
}
