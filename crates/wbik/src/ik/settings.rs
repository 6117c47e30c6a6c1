//! Settings of the IK, of its QP solver and of the paper's stack: plain data with documented defaults, built by a
//! builder whose `build()` checks every field; nothing is clamped.

use super::IkError;

/// How the hierarchy is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Null-space projection, with Clarabel only for levels whose bounds are active.
    NullSpace,
    /// Clarabel on every level (reference formulation).
    Clarabel,
}

/// IK settings. Build with [`IkSettings::builder`] or take [`IkSettings::default`];
/// [`crate::ik::WholeBodyIk::new`] checks them again ([`IkSettings::validate`]).
///
/// | field | default | allowed |
/// |---|---|---|
/// | `dt` | 0.005 s | finite, > 0 |
/// | `limit_gain` | 0.5 | (0, 1] |
/// | `velocity_scale` | 1.0 | (0, 1] |
/// | `rank_tolerance` | 1e-9 | (0, 0.01) |
/// | `method` | [`Method::NullSpace`] | any |
/// | `bound_rounds` | 3 | any |
/// | `qp` | [`QpSettings::default`] | see [`QpSettings`] |
/// | `correction_levels` | 0 | any |
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Control period (s): each tick integrates the velocity over `dt`.
    pub dt: f64,
    /// Fraction of the distance to a position limit one tick may close, in (0, 1].
    pub limit_gain: f64,
    /// Fraction of each URDF velocity limit the IK may use, in (0, 1].
    pub velocity_scale: f64,
    /// Relative tolerance below which a direction counts as outside a level's rank.
    pub rank_tolerance: f64,
    /// Solution path.
    pub method: Method,
    /// Rounds of adding violated bound rows to a bounded level's QP before using all of them
    /// (0: all of them at once).
    pub bound_rounds: usize,
    /// Clarabel settings.
    pub qp: QpSettings,
    /// Number of top levels re-projected after integrating (a number above the stack's level
    /// count re-projects every level). Each tick then ends with a dead-beat solve of those
    /// levels alone at the new configuration (and, if more than one, of the top level once
    /// more), which removes the linearisation error of the step from them: the feet stay put to
    /// ~1e-9 m even while the rest of the body moves at its velocity limits.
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

/// `Err(Settings(msg()))` unless `ok`.
fn check(ok: bool, msg: impl FnOnce() -> String) -> Result<(), IkError> {
    if ok { Ok(()) } else { Err(IkError::Settings(msg())) }
}

impl IkSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> IkSettingsBuilder {
        IkSettingsBuilder { settings: IkSettings::default() }
    }

    /// Checks every field's range; the error names the first field out of range.
    pub fn validate(&self) -> Result<(), IkError> {
        let s = self;
        check(s.dt.is_finite() && s.dt > 0.0, || {
            format!("dt = {} s must be finite and > 0", s.dt)
        })?;
        check(s.limit_gain > 0.0 && s.limit_gain <= 1.0, || {
            format!("limit_gain = {} must be in (0, 1]", s.limit_gain)
        })?;
        check(s.velocity_scale > 0.0 && s.velocity_scale <= 1.0, || {
            format!("velocity_scale = {} must be in (0, 1]", s.velocity_scale)
        })?;
        check(s.rank_tolerance > 0.0 && s.rank_tolerance < 1e-2, || {
            format!("rank_tolerance = {} must be in (0, 0.01)", s.rank_tolerance)
        })?;
        s.qp.validate()
    }
}

/// Builder of [`IkSettings`]; [`IkSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct IkSettingsBuilder {
    settings: IkSettings,
}

impl IkSettingsBuilder {
    /// Control period (s).
    pub fn dt(mut self, dt: f64) -> Self {
        self.settings.dt = dt;
        self
    }
    /// Fraction of the distance to a position limit one tick may close.
    pub fn limit_gain(mut self, gain: f64) -> Self {
        self.settings.limit_gain = gain;
        self
    }
    /// Fraction of each URDF velocity limit the IK may use.
    pub fn velocity_scale(mut self, scale: f64) -> Self {
        self.settings.velocity_scale = scale;
        self
    }
    /// Relative rank tolerance of the null-space peeling.
    pub fn rank_tolerance(mut self, tolerance: f64) -> Self {
        self.settings.rank_tolerance = tolerance;
        self
    }
    /// Solution path.
    pub fn method(mut self, method: Method) -> Self {
        self.settings.method = method;
        self
    }
    /// Rounds of adding violated bound rows before using all of them.
    pub fn bound_rounds(mut self, rounds: usize) -> Self {
        self.settings.bound_rounds = rounds;
        self
    }
    /// Clarabel settings.
    pub fn qp(mut self, qp: QpSettings) -> Self {
        self.settings.qp = qp;
        self
    }
    /// Number of top levels re-projected after integrating.
    pub fn correction_levels(mut self, levels: usize) -> Self {
        self.settings.correction_levels = levels;
        self
    }
    /// The validated settings.
    pub fn build(self) -> Result<IkSettings, IkError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// Clarabel settings used for the IK's QPs. Build with [`QpSettings::builder`] or take
/// [`QpSettings::default`].
///
/// | field | default | allowed |
/// |---|---|---|
/// | `tol_gap` | 1e-10 | finite, > 0 |
/// | `tol_feas` | 1e-10 | finite, > 0 |
/// | `max_iter` | 100 | ≥ 1 |
#[derive(Debug, Clone, PartialEq)]
pub struct QpSettings {
    /// Absolute and relative duality-gap tolerance.
    pub tol_gap: f64,
    /// Feasibility tolerance.
    pub tol_feas: f64,
    /// Iteration cap of one interior-point solve.
    pub max_iter: u32,
}

impl Default for QpSettings {
    fn default() -> Self {
        QpSettings { tol_gap: 1e-10, tol_feas: 1e-10, max_iter: 100 }
    }
}

impl QpSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> QpSettingsBuilder {
        QpSettingsBuilder { settings: QpSettings::default() }
    }

    /// Checks every field's range; the error names the first field out of range.
    pub fn validate(&self) -> Result<(), IkError> {
        let s = self;
        check(s.tol_gap.is_finite() && s.tol_gap > 0.0, || {
            format!("qp.tol_gap = {} must be finite and > 0", s.tol_gap)
        })?;
        check(s.tol_feas.is_finite() && s.tol_feas > 0.0, || {
            format!("qp.tol_feas = {} must be finite and > 0", s.tol_feas)
        })?;
        check(s.max_iter >= 1, || format!("qp.max_iter = {} must be >= 1", s.max_iter))
    }
}

/// Builder of [`QpSettings`]; [`QpSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct QpSettingsBuilder {
    settings: QpSettings,
}

impl QpSettingsBuilder {
    /// Absolute and relative duality-gap tolerance.
    pub fn tol_gap(mut self, tol: f64) -> Self {
        self.settings.tol_gap = tol;
        self
    }
    /// Feasibility tolerance.
    pub fn tol_feas(mut self, tol: f64) -> Self {
        self.settings.tol_feas = tol;
        self
    }
    /// Iteration cap of one interior-point solve.
    pub fn max_iter(mut self, iterations: u32) -> Self {
        self.settings.max_iter = iterations;
        self
    }
    /// The validated settings.
    pub fn build(self) -> Result<QpSettings, IkError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// Gains (1/s), dampings and weights of the paper's stack ([`super::PaperStack`]). Build with
/// [`StackSettings::builder`] or take [`StackSettings::default`]; defaults are documented per
/// field. Every field must be finite and ≥ 0, `arm_weight` > 0 (it is a velocity weight).
#[derive(Debug, Clone, PartialEq)]
pub struct StackSettings {
    /// Sole pose gain (default 100: half the error closed each 5 ms tick).
    pub feet_gain: f64,
    /// CoM gain (default 100).
    pub com_gain: f64,
    /// Head pose gain (default 100).
    pub head_gain: f64,
    /// Posture and waist-orientation gain (default 2: a slow return to half-sitting).
    pub posture_gain: f64,
    /// Damping of the feet and CoM levels (default 1e-3: corrections shrink by μ²/σ² ~ 1e-6).
    pub hard_damping: f64,
    /// Damping of the head level (default 0.02, limits speed at the edge of the reach).
    pub head_damping: f64,
    /// Damping of the posture level (default 1e-3).
    pub posture_damping: f64,
    /// Weight of the waist's orientation against one joint in the posture level (default
    /// 100): held firmly, so head motions do not slowly yaw the waist (which would trigger
    /// rotation steps while the user only looks around).
    pub waist_weight: f64,
    /// Velocity weight of the joints that move neither a sole nor the head, i.e. the arms
    /// (default 100): the upper levels then balance with the legs and torso, and the arms
    /// stay near their posture instead of swinging to keep the CoM.
    pub arm_weight: f64,
    /// Posture weight of the torso joints (those that move the head but no sole) against a
    /// leg joint's 1 (default 10).
    pub torso_posture_weight: f64,
}

impl Default for StackSettings {
    fn default() -> Self {
        StackSettings {
            feet_gain: 100.0,
            com_gain: 100.0,
            head_gain: 100.0,
            posture_gain: 2.0,
            hard_damping: 1e-3,
            head_damping: 0.02,
            posture_damping: 1e-3,
            waist_weight: 100.0,
            arm_weight: 100.0,
            torso_posture_weight: 10.0,
        }
    }
}

impl StackSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> StackSettingsBuilder {
        StackSettingsBuilder { settings: StackSettings::default() }
    }

    /// Checks every field's range; the error names the first field out of range.
    pub fn validate(&self) -> Result<(), IkError> {
        let s = self;
        for (name, v) in [
            ("feet_gain", s.feet_gain),
            ("com_gain", s.com_gain),
            ("head_gain", s.head_gain),
            ("posture_gain", s.posture_gain),
            ("hard_damping", s.hard_damping),
            ("head_damping", s.head_damping),
            ("posture_damping", s.posture_damping),
            ("waist_weight", s.waist_weight),
            ("torso_posture_weight", s.torso_posture_weight),
        ] {
            check(v.is_finite() && v >= 0.0, || {
                format!("{name} must be finite and >= 0, got {v}")
            })?;
        }
        check(s.arm_weight.is_finite() && s.arm_weight > 0.0, || {
            format!("arm_weight must be finite and > 0, got {}", s.arm_weight)
        })
    }
}

/// Builder of [`StackSettings`]; [`StackSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct StackSettingsBuilder {
    settings: StackSettings,
}

impl StackSettingsBuilder {
    /// Sole pose gain (1/s).
    pub fn feet_gain(mut self, gain: f64) -> Self {
        self.settings.feet_gain = gain;
        self
    }
    /// CoM gain (1/s).
    pub fn com_gain(mut self, gain: f64) -> Self {
        self.settings.com_gain = gain;
        self
    }
    /// Head pose gain (1/s).
    pub fn head_gain(mut self, gain: f64) -> Self {
        self.settings.head_gain = gain;
        self
    }
    /// Posture and waist-orientation gain (1/s).
    pub fn posture_gain(mut self, gain: f64) -> Self {
        self.settings.posture_gain = gain;
        self
    }
    /// Damping of the feet and CoM levels.
    pub fn hard_damping(mut self, damping: f64) -> Self {
        self.settings.hard_damping = damping;
        self
    }
    /// Damping of the head level.
    pub fn head_damping(mut self, damping: f64) -> Self {
        self.settings.head_damping = damping;
        self
    }
    /// Damping of the posture level.
    pub fn posture_damping(mut self, damping: f64) -> Self {
        self.settings.posture_damping = damping;
        self
    }
    /// Weight of the waist's orientation against one joint in the posture level.
    pub fn waist_weight(mut self, weight: f64) -> Self {
        self.settings.waist_weight = weight;
        self
    }
    /// Velocity weight of the arm joints.
    pub fn arm_weight(mut self, weight: f64) -> Self {
        self.settings.arm_weight = weight;
        self
    }
    /// Posture weight of the torso joints.
    pub fn torso_posture_weight(mut self, weight: f64) -> Self {
        self.settings.torso_posture_weight = weight;
        self
    }
    /// The validated settings.
    pub fn build(self) -> Result<StackSettings, IkError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}
