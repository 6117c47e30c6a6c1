//! The cart-table model of one horizontal axis, discretised exactly.
//!
//! State `x = [c, ċ, c̈]` (CoM position m, velocity m/s, acceleration m/s²), input the CoM jerk
//! `u` (m/s³) held constant over one period `dt`, output the ZMP `p = c − (z_c/g) c̈` (m)
//! (Kajita et al., ICRA 2003, eq. 5–7). With a constant jerk the triple integrator integrates in
//! closed form, so `A`, `B` below are exact, not an Euler approximation.

use nalgebra::{Matrix3, RowVector3, Vector3};

/// Cart-table model for one horizontal axis (x and y use the same model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartTable {
    /// Sampling period Δt (s).
    pub dt: f64,
    /// Constant CoM height above the ground z_c (m).
    pub com_height: f64,
    /// Gravitational acceleration g (m/s²).
    pub gravity: f64,
}

impl CartTable {
    /// A model with sampling period `dt` (s), CoM height `com_height` (m) and gravity (m/s²).
    /// Not validated here; [`PreviewSettings::validate`](crate::PreviewSettings::validate) does.
    pub fn new(dt: f64, com_height: f64, gravity: f64) -> Self {
        Self { dt, com_height, gravity }
    }

    /// State matrix `A = [[1, Δt, Δt²/2], [0, 1, Δt], [0, 0, 1]]`.
    pub fn a(&self) -> Matrix3<f64> {
        let t = self.dt;
        Matrix3::new(1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0)
    }

    /// Input vector `B = [Δt³/6, Δt²/2, Δt]`.
    pub fn b(&self) -> Vector3<f64> {
        let t = self.dt;
        Vector3::new(t * t * t / 6.0, t * t / 2.0, t)
    }

    /// Output row `C = [1, 0, −z_c/g]`: the ZMP of a state.
    pub fn c(&self) -> RowVector3<f64> {
        RowVector3::new(1.0, 0.0, -self.com_height / self.gravity)
    }

    /// The state one period later under constant jerk `jerk` (m/s³): `A x + B u`.
    pub fn step(&self, x: &Vector3<f64>, jerk: f64) -> Vector3<f64> {
        self.a() * x + self.b() * jerk
    }

    /// The ZMP (m) of state `x`: `c − (z_c/g) c̈`.
    pub fn zmp(&self, x: &Vector3<f64>) -> f64 {
        x[0] - self.com_height / self.gravity * x[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates the continuous triple integrator with RK4 in many substeps: an independent
    /// check of the closed-form discretisation.
    fn rk4(x: Vector3<f64>, jerk: f64, dt: f64, substeps: usize) -> Vector3<f64> {
        let f = |s: &Vector3<f64>| Vector3::new(s[1], s[2], jerk);
        let h = dt / substeps as f64;
        let mut s = x;
        for _ in 0..substeps {
            let k1 = f(&s);
            let k2 = f(&(s + k1 * (h / 2.0)));
            let k3 = f(&(s + k2 * (h / 2.0)));
            let k4 = f(&(s + k3 * h));
            s += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        s
    }

    #[test]
    fn discretisation_matches_numerical_integration() {
        let m = CartTable::new(0.005, 0.814, 9.81);
        let x = Vector3::new(0.1, -0.3, 2.0);
        for jerk in [-50.0, 0.0, 13.0] {
            let exact = m.step(&x, jerk);
            let numeric = rk4(x, jerk, m.dt, 100);
            assert!((exact - numeric).amax() < 1e-12, "{exact} vs {numeric}");
        }
    }

    #[test]
    fn zmp_is_the_output_row() {
        let m = CartTable::new(0.005, 0.814, 9.81);
        let x = Vector3::new(0.2, 0.5, -1.5);
        assert!((m.zmp(&x) - (m.c() * x)[0]).abs() < 1e-15);
        assert!((m.zmp(&x) - (0.2 + 0.814 / 9.81 * 1.5)).abs() < 1e-15);
    }
}
