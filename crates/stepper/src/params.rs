//! The stepper's parameters: the paper's (`[stepping]` of a robot config) and our own.

use std::f64::consts::PI;

use serde::Deserialize;
use zmp_preview::GaitSettings;

use crate::error::StepperError;

/// Parameters of the stepper. SI units (m, s), angles in radians.
///
/// The first group is Sreenivasa et al. 2009, Sec. V, as in the `[stepping]` table of
/// `models/hrp2c/hrp2c.toml`. The rest are this crate's, with the reasoning behind each
/// default. Build with [`Default`] and the setters (`StepperParams::default().safe_radius(0.08)`)
/// or [`from_toml_str`](Self::from_toml_str); [`Stepper::new`](crate::Stepper::new) validates.
#[derive(Debug, Clone, PartialEq)]
pub struct StepperParams {
    // --- The paper's parameters ([S09] Sec. V).
    /// Radius of the safe circle around the support-polygon centre (m). Default 0.07.
    pub safe_radius: f64,
    /// αx: forward/backward step length from the support foot (m). Default 0.15.
    pub alpha_x: f64,
    /// αy: lateral distance of the landing foot from the support foot (m), the stance width
    /// of a step. Default 0.20.
    pub alpha_y: f64,
    /// βx: weight of the head's forward offset Δx_head (m per m, dimensionless). Default 0.05.
    pub beta_x: f64,
    /// βy: weight of the head's lateral offset Δy_head (dimensionless). Default 0.05.
    pub beta_y: f64,
    /// Head yaw relative to the waist beyond which a rotation step is taken (rad). Default 40°
    /// (TOML `yaw_limit_deg = 40`).
    pub yaw_limit: f64,
    /// Lean of the waist from the vertical that triggers a step while the head is driven
    /// (rad; TOML `lean_limit_deg`). Default 15°. Our addition to the paper's two triggers:
    /// a head pushed near its reach can make the IK lean the whole body while the CoM stays
    /// over the feet (the cart-table model does not see it, a real robot topples); stepping
    /// towards the head takes the lean away.
    pub lean_limit: f64,
    /// Distance between the sole centres after a recovery (m), the half-sitting stance.
    /// Default 0.20.
    pub recovery_feet_distance: f64,

    // --- Timing (ours, from the paper's figures).
    /// Time given to the filter to stop the head (s). Default 0.25, the paper's ~250 ms.
    pub stop_time: f64,
    /// Longest wait for the filter's `head_stopped` report (s); after it the stepper goes on
    /// regardless (event `HeadStopped { timed_out: true }`). Default 1.0.
    pub stop_timeout: f64,
    /// Time to bring chest and waist back to vertical and aligned (s). Default 1.0, the
    /// paper's ~1 s.
    pub straighten_time: f64,

    // --- Where to step (ours).
    /// Largest yaw of a landing foot relative to the support foot (rad). Default 40°: the
    /// paper's rotation steps turn "by up to 40°"; below the preview walker's 0.8 rad.
    pub max_step_yaw: f64,
    /// Extra lateral opening of an outward side step (m), added to αy when the foot on the
    /// side of a sideways motion steps outward. Default 0.12: the paper's αy alone would move
    /// a 0.19 m stance by 1 cm; with 0.12 the support centre moves about 6 cm, close to the
    /// safe radius, and a diagonal step (0.15, 0.32) stays within `max_reach`. 0 gives the
    /// paper's formula exactly.
    pub side_step: f64,
    /// Distance between the sole centres while turning on the spot (m). Default 0.24: with
    /// 40° between the feet the inner heels (or toes) come within `sole_margin` below about
    /// 0.235 m (at 0.24 they keep 1.5 cm, at 0.20 the soles overlap), and the knee points
    /// within `2 · knee_radius` below about 0.215 m (0.106 m apart at 0.20, 0.143 m at 0.24).
    pub turn_width: f64,
    /// A rotation ends (with a step that makes the feet parallel) once the head yaw is within
    /// this of the last landed foot (rad). Default 10°.
    pub rotation_done_yaw: f64,
    /// Between two rotation steps, the head counts as no longer turning below this yaw rate
    /// (rad/s); the next step is then taken at once. Default 2°/s (TOML
    /// `turn_rate_settled_deg`, in °/s).
    pub turn_rate_settled: f64,
    /// Longest wait between two rotation steps for the head to lead the last landed foot by a
    /// full `max_step_yaw` (s). Default 3.0: a head turning at 7.5°/s or faster gets full 40°
    /// steps (a step takes 2.4 s with the default gait).
    pub turn_wait: f64,
    /// Largest distance between landing and support sole centres (m). Default 0.38, inside the
    /// preview walker's 0.40 so that the β terms never push a step over it.
    pub max_reach: f64,
    /// Feet whose lead along the motion differs from the nominal stance by at most this count
    /// as level (m); see the foot choice in the crate docs. Default 0.05.
    pub level_tolerance: f64,
    /// Smallest fraction of a wanted step tried before giving up (recovery). Candidates are
    /// the step scaled by 1, 0.75, 0.5, 0.25, ..., down to this. Default 0.25.
    pub min_step_scale: f64,
    /// Largest number of steps in a recovery plan. Default 8.
    pub max_recovery_steps: usize,

    // --- Geometry of the checks (ours).
    /// Sole length (m). Default 0.23 (hrp2c, `[feet] length`).
    pub sole_length: f64,
    /// Sole width (m). Default 0.14 (hrp2c, `[feet] width`).
    pub sole_width: f64,
    /// Smallest gap between the soles at touch-down and along the swing (m). Default 0.01.
    pub sole_margin: f64,
    /// Knee point ahead of the sole centre, along the foot's x (m). Default 0.12: in
    /// half-sitting the hrp2c shin (0.30 m) leans 24° forward, 0.30 · sin 24° = 0.122 m.
    pub knee_forward: f64,
    /// Knee radius (m): two knee points closer than twice this collide. Default 0.06 (the
    /// hrp2c thigh and shin boxes are 0.11 and 0.10 m wide, plus a centimetre).
    pub knee_radius: f64,
}

impl Default for StepperParams {
    fn default() -> Self {
        Self {
            safe_radius: 0.07,
            alpha_x: 0.15,
            alpha_y: 0.20,
            beta_x: 0.05,
            beta_y: 0.05,
            yaw_limit: 40f64.to_radians(),
            lean_limit: 15f64.to_radians(),
            recovery_feet_distance: 0.20,
            stop_time: 0.25,
            stop_timeout: 1.0,
            straighten_time: 1.0,
            max_step_yaw: 40f64.to_radians(),
            side_step: 0.12,
            turn_width: 0.24,
            rotation_done_yaw: 10f64.to_radians(),
            turn_rate_settled: 2f64.to_radians(),
            turn_wait: 3.0,
            max_reach: 0.38,
            level_tolerance: 0.05,
            min_step_scale: 0.25,
            max_recovery_steps: 8,
            sole_length: 0.23,
            sole_width: 0.14,
            sole_margin: 0.01,
            knee_forward: 0.12,
            knee_radius: 0.06,
        }
    }
}

macro_rules! setters {
    ($($(#[$doc:meta])* $name:ident: $ty:ty;)*) => {
        impl StepperParams {
            $(
                $(#[$doc])*
                pub fn $name(mut self, value: $ty) -> Self {
                    self.$name = value;
                    self
                }
            )*
        }
    };
}

setters! {
    /// Sets the safe radius (m).
    safe_radius: f64;
    /// Sets αx (m).
    alpha_x: f64;
    /// Sets αy (m).
    alpha_y: f64;
    /// Sets βx.
    beta_x: f64;
    /// Sets βy.
    beta_y: f64;
    /// Sets the yaw trigger (rad).
    yaw_limit: f64;
    /// Sets the lean trigger (rad).
    lean_limit: f64;
    /// Sets the recovery feet distance (m).
    recovery_feet_distance: f64;
    /// Sets the head stop time (s).
    stop_time: f64;
    /// Sets the head stop timeout (s).
    stop_timeout: f64;
    /// Sets the straightening time (s).
    straighten_time: f64;
    /// Sets the largest step yaw (rad).
    max_step_yaw: f64;
    /// Sets the side-step opening (m).
    side_step: f64;
    /// Sets the turning stance width (m).
    turn_width: f64;
    /// Sets the yaw within which a rotation ends (rad).
    rotation_done_yaw: f64;
    /// Sets the settled head yaw rate (rad/s).
    turn_rate_settled: f64;
    /// Sets the longest wait between rotation steps (s).
    turn_wait: f64;
    /// Sets the largest step reach (m).
    max_reach: f64;
    /// Sets the level-feet tolerance (m).
    level_tolerance: f64;
    /// Sets the smallest step scale tried.
    min_step_scale: f64;
    /// Sets the largest number of recovery steps.
    max_recovery_steps: usize;
    /// Sets the sole length (m).
    sole_length: f64;
    /// Sets the sole width (m).
    sole_width: f64;
    /// Sets the sole margin (m).
    sole_margin: f64;
    /// Sets the knee point's forward offset (m).
    knee_forward: f64;
    /// Sets the knee radius (m).
    knee_radius: f64;
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> StepperError {
    StepperError::InvalidParameter { name, value, reason }
}

fn positive(name: &'static str, value: f64) -> Result<(), StepperError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be finite and positive"))
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), StepperError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be finite and non-negative"))
    }
}

impl StepperParams {
    /// Checks every parameter: lengths, times and angles finite and positive (βx, βy,
    /// `side_step`, `level_tolerance`, `sole_margin`, `turn_rate_settled` may be 0; `knee_forward` any finite value);
    /// angles below π, `rotation_done_yaw ≤ yaw_limit`; `stop_timeout ≥ stop_time`;
    /// `min_step_scale ≤ 1`; αy, `recovery_feet_distance` and `turn_width` above
    /// `sole_width + sole_margin` (side-by-side soles keep the margin); `max_reach` at least
    /// hypot(αx, αy), `recovery_feet_distance` and `turn_width`; `max_recovery_steps ≥ 2`.
    pub fn validate(&self) -> Result<(), StepperError> {
        for (name, value) in [
            ("safe_radius", self.safe_radius),
            ("alpha_x", self.alpha_x),
            ("alpha_y", self.alpha_y),
            ("yaw_limit", self.yaw_limit),
            ("lean_limit", self.lean_limit),
            ("recovery_feet_distance", self.recovery_feet_distance),
            ("stop_time", self.stop_time),
            ("stop_timeout", self.stop_timeout),
            ("straighten_time", self.straighten_time),
            ("max_step_yaw", self.max_step_yaw),
            ("turn_width", self.turn_width),
            ("rotation_done_yaw", self.rotation_done_yaw),
            ("turn_wait", self.turn_wait),
            ("max_reach", self.max_reach),
            ("min_step_scale", self.min_step_scale),
            ("sole_length", self.sole_length),
            ("sole_width", self.sole_width),
            ("knee_radius", self.knee_radius),
        ] {
            positive(name, value)?;
        }
        for (name, value) in [
            ("beta_x", self.beta_x),
            ("beta_y", self.beta_y),
            ("side_step", self.side_step),
            ("level_tolerance", self.level_tolerance),
            ("sole_margin", self.sole_margin),
            ("turn_rate_settled", self.turn_rate_settled),
        ] {
            non_negative(name, value)?;
        }
        if !self.knee_forward.is_finite() {
            return Err(invalid("knee_forward", self.knee_forward, "must be finite"));
        }
        for (name, value) in [("yaw_limit", self.yaw_limit), ("max_step_yaw", self.max_step_yaw)] {
            if value >= PI {
                return Err(invalid(name, value, "must be below π"));
            }
        }
        if self.lean_limit >= PI / 2.0 {
            return Err(invalid("lean_limit", self.lean_limit, "must be below π/2"));
        }
        if self.rotation_done_yaw > self.yaw_limit {
            return Err(invalid(
                "rotation_done_yaw",
                self.rotation_done_yaw,
                "must not exceed yaw_limit",
            ));
        }
        if self.stop_timeout < self.stop_time {
            return Err(invalid("stop_timeout", self.stop_timeout, "must be at least stop_time"));
        }
        if self.min_step_scale > 1.0 {
            return Err(invalid("min_step_scale", self.min_step_scale, "must be at most 1"));
        }
        let side_by_side = self.sole_width + self.sole_margin;
        for (name, value) in [
            ("alpha_y", self.alpha_y),
            ("recovery_feet_distance", self.recovery_feet_distance),
            ("turn_width", self.turn_width),
        ] {
            if value <= side_by_side {
                return Err(invalid(name, value, "must exceed sole_width + sole_margin"));
            }
        }
        let needed =
            self.alpha_x.hypot(self.alpha_y).max(self.recovery_feet_distance).max(self.turn_width);
        if self.max_reach < needed {
            return Err(invalid(
                "max_reach",
                self.max_reach,
                "must reach hypot(alpha_x, alpha_y), recovery_feet_distance and turn_width",
            ));
        }
        if self.max_recovery_steps < 2 {
            return Err(invalid(
                "max_recovery_steps",
                self.max_recovery_steps as f64,
                "must be at least 2",
            ));
        }
        Ok(())
    }

    /// Checks that every step the stepper accepts also passes the preview walker's footstep
    /// rules for `gait`: `max_reach ≤ max_step_length`, `max_step_yaw ≤ max_relative_yaw`,
    /// soles at least as large as the gait's, `sole_margin ≥ min_sole_gap`.
    pub fn check_gait(&self, gait: &GaitSettings) -> Result<(), StepperError> {
        if self.max_reach > gait.max_step_length {
            return Err(StepperError::IncompatibleGait("max_reach exceeds max_step_length"));
        }
        if self.max_step_yaw > gait.max_relative_yaw {
            return Err(StepperError::IncompatibleGait("max_step_yaw exceeds max_relative_yaw"));
        }
        if self.sole_length < gait.sole_length || self.sole_width < gait.sole_width {
            return Err(StepperError::IncompatibleGait("soles smaller than the gait's"));
        }
        if self.sole_margin < gait.min_sole_gap {
            return Err(StepperError::IncompatibleGait("sole_margin below min_sole_gap"));
        }
        Ok(())
    }

    /// Reads a robot config (TOML text such as `models/hrp2c/hrp2c.toml`): the `[stepping]`
    /// table, which must exist, and the sole size from `[feet]` (`length`, `width`) when
    /// present. Every `[stepping]` key is optional (missing keys keep their defaults); an
    /// unknown key or a wrong type is an error, and the result is validated. Keys: the field
    /// names, with angles in degrees under `yaw_limit_deg`, `lean_limit_deg`, `max_step_yaw_deg`,
    /// `rotation_done_yaw_deg` and `turn_rate_settled_deg` (°/s). Other tables belong to other crates and are ignored.
    pub fn from_toml_str(text: &str) -> Result<StepperParams, StepperError> {
        let view: ConfigView =
            toml::from_str(text).map_err(|e| StepperError::Config(toml_message(&e, text)))?;
        let s = view
            .stepping
            .ok_or_else(|| StepperError::Config("missing [stepping] table".to_string()))?;
        let mut p = StepperParams::default();
        let set = |field: &mut f64, value: Option<f64>| {
            if let Some(v) = value {
                *field = v;
            }
        };
        set(&mut p.safe_radius, s.safe_radius);
        set(&mut p.alpha_x, s.alpha_x);
        set(&mut p.alpha_y, s.alpha_y);
        set(&mut p.beta_x, s.beta_x);
        set(&mut p.beta_y, s.beta_y);
        set(&mut p.yaw_limit, s.yaw_limit_deg.map(f64::to_radians));
        set(&mut p.lean_limit, s.lean_limit_deg.map(f64::to_radians));
        set(&mut p.recovery_feet_distance, s.recovery_feet_distance);
        set(&mut p.stop_time, s.stop_time);
        set(&mut p.stop_timeout, s.stop_timeout);
        set(&mut p.straighten_time, s.straighten_time);
        set(&mut p.max_step_yaw, s.max_step_yaw_deg.map(f64::to_radians));
        set(&mut p.side_step, s.side_step);
        set(&mut p.turn_width, s.turn_width);
        set(&mut p.rotation_done_yaw, s.rotation_done_yaw_deg.map(f64::to_radians));
        set(&mut p.turn_rate_settled, s.turn_rate_settled_deg.map(f64::to_radians));
        set(&mut p.turn_wait, s.turn_wait);
        set(&mut p.max_reach, s.max_reach);
        set(&mut p.level_tolerance, s.level_tolerance);
        set(&mut p.min_step_scale, s.min_step_scale);
        set(&mut p.sole_margin, s.sole_margin);
        set(&mut p.knee_forward, s.knee_forward);
        set(&mut p.knee_radius, s.knee_radius);
        if let Some(n) = s.max_recovery_steps {
            p.max_recovery_steps = n;
        }
        if let Some(feet) = view.feet {
            set(&mut p.sole_length, feet.length);
            set(&mut p.sole_width, feet.width);
        }
        p.validate()?;
        Ok(p)
    }

    /// The step scales tried, largest first: 1, 0.75, 0.5, ... down to `min_step_scale`.
    pub fn step_scales(&self) -> impl Iterator<Item = f64> + '_ {
        (0..)
            .map(|i| 1.0 - SCALE_DECREMENT * i as f64)
            .take_while(|&s| s > 0.0 && s >= self.min_step_scale - 1e-12)
    }
}

/// Decrement between two tried step scales.
const SCALE_DECREMENT: f64 = 0.25;

#[derive(Deserialize)]
struct ConfigView {
    stepping: Option<SteppingTable>,
    feet: Option<FeetTable>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SteppingTable {
    safe_radius: Option<f64>,
    alpha_x: Option<f64>,
    alpha_y: Option<f64>,
    beta_x: Option<f64>,
    beta_y: Option<f64>,
    yaw_limit_deg: Option<f64>,
    lean_limit_deg: Option<f64>,
    recovery_feet_distance: Option<f64>,
    stop_time: Option<f64>,
    stop_timeout: Option<f64>,
    straighten_time: Option<f64>,
    max_step_yaw_deg: Option<f64>,
    side_step: Option<f64>,
    turn_width: Option<f64>,
    rotation_done_yaw_deg: Option<f64>,
    turn_rate_settled_deg: Option<f64>,
    turn_wait: Option<f64>,
    max_reach: Option<f64>,
    level_tolerance: Option<f64>,
    min_step_scale: Option<f64>,
    max_recovery_steps: Option<usize>,
    sole_margin: Option<f64>,
    knee_forward: Option<f64>,
    knee_radius: Option<f64>,
}

/// Only the sole size; the table belongs to `wbik`, which checks the rest.
#[derive(Deserialize)]
struct FeetTable {
    length: Option<f64>,
    width: Option<f64>,
}

/// A TOML error on one line: `line L, column C: message` where the parser knows the place.
fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}
