//! Settings of the IK and of its QP solver. Defaults are documented per field.

use super::IkError;

/// How the hierarchy is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Null-space projection, with Clarabel only for levels whose bounds are active.
    NullSpace,
    /// Clarabel on every level (reference formulation).
    Clarabel,
}

/// IK settings. Defaults are documented per field.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Control period (s); default 0.005.
    pub dt: f64,
    /// Fraction of the distance to a position limit one tick may close (0, 1]; default 0.5.
    pub limit_gain: f64,
    /// Fraction of each URDF velocity limit the IK may use (0, 1]; default 1.0.
    pub velocity_scale: f64,
    /// Relative tolerance below which a direction counts as outside a level's rank; default 1e-9.
    pub rank_tolerance: f64,
    /// Solution path; default [`Method::NullSpace`].
    pub method: Method,
    /// Rounds of adding violated bound rows before using all of them; default 3.
    pub bound_rounds: usize,
    /// Clarabel settings.
    pub qp: QpSettings,
    /// Number of top levels re-projected after integrating (default 0). Each tick then ends
    /// with a dead-beat solve of those levels alone at the new configuration (and, if more
    /// than one, of the top level once more), which removes the linearisation error of the
    /// step from them: the feet stay put to ~1e-9 m even while the rest of the body moves at
    /// its velocity limits.
    pub correction_levels: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            dt: 0.005,
            limit_gain: 0.5,
            velocity_scale: 1.0,
            rank_tolerance: 1e-9,
            method: Method::NullSpace,
            bound_rounds: 3,
            qp: QpSettings::default(),
            correction_levels: 0,
        }
    }
}

impl IkSettings {
    /// Sets the control period (s).
    pub fn dt(mut self, dt: f64) -> Self {
        self.dt = dt;
        self
    }
    /// Sets the solution path.
    pub fn method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }
    /// Sets the limit gain.
    pub fn limit_gain(mut self, g: f64) -> Self {
        self.limit_gain = g;
        self
    }
    /// Sets the number of re-projected top levels.
    pub fn correction_levels(mut self, n: usize) -> Self {
        self.correction_levels = n;
        self
    }
    /// Sets the velocity-limit scale.
    pub fn velocity_scale(mut self, s: f64) -> Self {
        self.velocity_scale = s;
        self
    }

    pub(super) fn validate(&self) -> Result<(), IkError> {
        let ok = self.dt.is_finite()
            && self.dt > 0.0
            && self.limit_gain > 0.0
            && self.limit_gain <= 1.0
            && self.velocity_scale > 0.0
            && self.velocity_scale <= 1.0
            && self.rank_tolerance > 0.0
            && self.rank_tolerance < 1e-2;
        if ok { Ok(()) } else { Err(IkError::Settings(format!("{self:?}"))) }
    }
}

/// Clarabel settings used for the IK's QPs.
#[derive(Debug, Clone, PartialEq)]
pub struct QpSettings {
    /// Absolute and relative duality-gap tolerance (default 1e-10).
    pub tol_gap: f64,
    /// Feasibility tolerance (default 1e-10).
    pub tol_feas: f64,
    /// Iteration cap (default 100).
    pub max_iter: u32,
}

impl Default for QpSettings {
    fn default() -> Self {
        QpSettings { tol_gap: 1e-10, tol_feas: 1e-10, max_iter: 100 }
    }
}
