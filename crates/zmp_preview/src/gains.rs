//! Preview-control settings and gains (Katayama et al. 1985; Kajita et al., ICRA 2003).
//!
//! The cart-table model is augmented with the integrated ZMP error. With
//! `e(k) = p(k) − p_ref(k)`, `Δx(k) = x(k) − x(k−1)` and `Δu(k) = u(k) − u(k−1)`:
//!
//! ```text
//! [e(k+1) ]   [1  CA] [e(k) ]   [CB]           [1]
//! [Δx(k+1)] = [0  A ] [Δx(k)] + [B ] Δu(k)  −  [0] Δp_ref(k+1)
//! ```
//!
//! Minimising `Σ Q e² + R Δu²` gives, after summing the increments, the preview law
//!
//! ```text
//! u(k) = −Gi Σ_{i≤k} e(i) − Gx x(k) − Σ_{j=1..N} Gp(j) p_ref(k+j)
//! ```
//!
//! with `K = [Gi, Gx] = (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ` and
//! `Gp(j) = −(R + B̃ᵀPB̃)⁻¹ B̃ᵀ (Ã − B̃K)ᵀ^(j−1) P [1 0 0 0]ᵀ`, where P solves the DARE of the
//! augmented system (see the `riccati` module). Note `Gp(1) = −Gi`.

use nalgebra::{Matrix4, RowVector3, Vector4};

use crate::cart_table::CartTable;
use crate::error::PreviewError;
use crate::riccati::{dare_residual, solve_dare};

/// Largest accepted preview horizon N (samples): 100 000 samples is 500 s at 5 ms, far beyond
/// where the gains have decayed to zero, and keeps the gain vector and the preview buffer small.
pub const MAX_PREVIEW_STEPS: usize = 100_000;

/// Settings of the preview controller. Defaults are those of HRP-2's pattern generator in
/// Kajita et al. 2003 (z_c = 0.814 m, Δt = 5 ms, 1.6 s preview, Q = 1, R = 10⁻⁶).
///
/// ```
/// use zmp_preview::PreviewSettings;
/// let s = PreviewSettings::builder().com_height(0.8).preview_steps(320).build()?;
/// assert_eq!(s.dt, 0.005);
/// # Ok::<(), zmp_preview::PreviewError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewSettings {
    /// CoM height above the ground z_c (m). Default 0.814.
    pub com_height: f64,
    /// Sampling period Δt (s). Default 0.005.
    pub dt: f64,
    /// Preview horizon N (samples); the preview time is `N·Δt`. Default 320 (1.6 s).
    pub preview_steps: usize,
    /// Weight Q of the squared ZMP error (1/m²). Default 1.
    pub q: f64,
    /// Weight R of the squared jerk increment (s⁶/m²). Default 10⁻⁶.
    pub r: f64,
    /// Gravitational acceleration g (m/s²). Default 9.81.
    pub gravity: f64,
    /// Relative change of the Riccati iterate at which the doubling stops. Default 10⁻¹³.
    pub riccati_tolerance: f64,
    /// Doubling iterations allowed before [`PreviewError::RiccatiNotConverged`]. Default 64
    /// (each doubles the horizon; the defaults converge in about 15).
    pub riccati_max_iterations: usize,
}

impl Default for PreviewSettings {
    fn default() -> Self {
        Self {
            com_height: 0.814,
            dt: 0.005,
            preview_steps: 320,
            q: 1.0,
            r: 1e-6,
            gravity: 9.81,
            riccati_tolerance: 1e-13,
            riccati_max_iterations: 64,
        }
    }
}

impl PreviewSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> PreviewSettingsBuilder {
        PreviewSettingsBuilder { settings: PreviewSettings::default() }
    }

    /// A builder starting from these settings.
    pub fn into_builder(self) -> PreviewSettingsBuilder {
        PreviewSettingsBuilder { settings: self }
    }
}

/// Builds [`PreviewSettings`]; [`PreviewSettingsBuilder::build`] validates.
#[derive(Debug, Clone, Copy)]
pub struct PreviewSettingsBuilder {
    settings: PreviewSettings,
}

impl PreviewSettingsBuilder {
    /// Sets the CoM height z_c (m).
    pub fn com_height(mut self, com_height: f64) -> Self {
        self.settings.com_height = com_height;
        self
    }
    /// Sets the sampling period Δt (s).
    pub fn dt(mut self, dt: f64) -> Self {
        self.settings.dt = dt;
        self
    }
    /// Sets the preview horizon N (samples).
    pub fn preview_steps(mut self, preview_steps: usize) -> Self {
        self.settings.preview_steps = preview_steps;
        self
    }
    /// Sets the ZMP-error weight Q.
    pub fn q(mut self, q: f64) -> Self {
        self.settings.q = q;
        self
    }
    /// Sets the jerk-increment weight R.
    pub fn r(mut self, r: f64) -> Self {
        self.settings.r = r;
        self
    }
    /// Sets gravity g (m/s²).
    pub fn gravity(mut self, gravity: f64) -> Self {
        self.settings.gravity = gravity;
        self
    }
    /// Sets the Riccati convergence tolerance (relative change).
    pub fn riccati_tolerance(mut self, tolerance: f64) -> Self {
        self.settings.riccati_tolerance = tolerance;
        self
    }
    /// Sets the Riccati iteration limit.
    pub fn riccati_max_iterations(mut self, iterations: usize) -> Self {
        self.settings.riccati_max_iterations = iterations;
        self
    }

    /// The settings, validated.
    pub fn build(self) -> Result<PreviewSettings, PreviewError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

impl PreviewSettings {
    /// Checks every setting: z_c, Δt, g, R and Q finite and positive (Q = 0 leaves the ZMP
    /// error unobserved, so the Riccati equation has no stabilising solution),
    /// `1 ≤ N ≤ MAX_PREVIEW_STEPS`, tolerance in (0, 1), at least one iteration.
    pub fn validate(&self) -> Result<(), PreviewError> {
        positive("com_height", self.com_height)?;
        positive("dt", self.dt)?;
        positive("gravity", self.gravity)?;
        positive("r", self.r)?;
        positive("q", self.q)?;
        if self.preview_steps == 0 || self.preview_steps > MAX_PREVIEW_STEPS {
            return Err(PreviewError::InvalidSetting {
                name: "preview_steps",
                value: self.preview_steps as f64,
                reason: "must be in 1..=100000",
            });
        }
        if !(self.riccati_tolerance > 0.0 && self.riccati_tolerance < 1.0) {
            return Err(PreviewError::InvalidSetting {
                name: "riccati_tolerance",
                value: self.riccati_tolerance,
                reason: "must be in (0, 1)",
            });
        }
        if self.riccati_max_iterations == 0 {
            return Err(PreviewError::InvalidSetting {
                name: "riccati_max_iterations",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        Ok(())
    }

    /// The cart-table model of these settings.
    pub fn cart_table(&self) -> CartTable {
        CartTable::new(self.dt, self.com_height, self.gravity)
    }

    /// The augmented system `(Ã, B̃, Q̃)` of the module docs.
    fn augmented(&self) -> (Matrix4<f64>, Vector4<f64>, Matrix4<f64>) {
        let m = self.cart_table();
        let (a, b, c) = (m.a(), m.b(), m.c());
        let ca: RowVector3<f64> = c * a;
        let cb = (c * b)[0];
        let mut at = Matrix4::zeros();
        at[(0, 0)] = 1.0;
        at.fixed_view_mut::<1, 3>(0, 1).copy_from(&ca);
        at.fixed_view_mut::<3, 3>(1, 1).copy_from(&a);
        let bt = Vector4::new(cb, b[0], b[1], b[2]);
        let mut qt = Matrix4::zeros();
        qt[(0, 0)] = self.q;
        (at, bt, qt)
    }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), PreviewError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PreviewError::InvalidSetting { name, value, reason: "must be finite and positive" })
    }
}

/// Gains of the preview controller for one [`PreviewSettings`]; the same gains serve both
/// horizontal axes. Computed once (a few microseconds for N = 320), then shared read-only.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewGains {
    /// Integral gain Gi on the summed ZMP error (m⁻¹·s⁻³ per m·sample).
    pub gi: f64,
    /// State gains Gx on `[c, ċ, c̈]`.
    pub gx: [f64; 3],
    /// Preview gains Gp(1..N): `gp[j − 1]` weighs `p_ref(k + j)`.
    pub gp: Vec<f64>,
    /// Stabilising solution P of the augmented Riccati equation (4×4, symmetric).
    pub p: Matrix4<f64>,
    /// Doubling iterations the Riccati solve took.
    pub riccati_iterations: usize,
    settings: PreviewSettings,
}

impl PreviewGains {
    /// Validates `settings`, solves the Riccati equation and derives Gi, Gx and Gp(1..N).
    pub fn compute(settings: &PreviewSettings) -> Result<Self, PreviewError> {
        settings.validate()?;
        let (at, bt, qt) = settings.augmented();
        let sol = solve_dare(
            &at,
            &bt,
            &qt,
            settings.r,
            settings.riccati_tolerance,
            settings.riccati_max_iterations,
        )?;
        let p = sol.p;
        let pb = p * bt;
        let s = settings.r + bt.dot(&pb);
        let k = pb.transpose() * at / s;
        let acl_t = (at - bt * k).transpose();
        let mut v = p.column(0).into_owned();
        let mut gp = Vec::with_capacity(settings.preview_steps);
        for _ in 0..settings.preview_steps {
            gp.push(-bt.dot(&v) / s);
            v = acl_t * v;
        }
        let gains = Self {
            gi: k[0],
            gx: [k[1], k[2], k[3]],
            gp,
            p,
            riccati_iterations: sol.iterations,
            settings: *settings,
        };
        if !(gains.gi.is_finite()
            && gains.gx.iter().all(|g| g.is_finite())
            && gains.gp.iter().all(|g| g.is_finite()))
        {
            return Err(PreviewError::RiccatiFailed { reason: "non-finite gain" });
        }
        Ok(gains)
    }

    /// The settings these gains were computed for.
    pub fn settings(&self) -> &PreviewSettings {
        &self.settings
    }

    /// Relative residual of the Riccati equation at P:
    /// `‖ÃᵀPÃ − P − ÃᵀPB̃ (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ + Q̃‖_F / ‖P‖_F`.
    pub fn residual(&self) -> f64 {
        let (at, bt, qt) = self.settings.augmented();
        dare_residual(&at, &bt, &qt, self.settings.r, &self.p)
    }
}
