//! Feet, footsteps, gait timing and the swing-foot trajectory.
//!
//! A foot pose is the sole frame in the world: origin at the sole centre on the ground
//! (x forward along the sole, z up), so its position is where the ZMP reference sits during
//! single support on that foot, and its sole is a `sole_length` × `sole_width` rectangle
//! centred there. Yaw is about world z (rad).

use std::f64::consts::PI;

use nalgebra::{Rotation2, Vector2, Vector3};

use crate::error::{PreviewError, StepFault};
use crate::gains::positive;
use crate::polygon::ConvexPolygon;

/// Longest accepted duration of one gait phase (s).
pub const MAX_PHASE_DURATION: f64 = 60.0;

/// Left or right foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Foot {
    /// The left foot (at +y in the robot frame).
    Left,
    /// The right foot.
    Right,
}

impl Foot {
    /// Both feet, left first: the order of every per-foot array (`[T; 2]`, indexed by a
    /// `Foot`) in the workspace.
    pub const ALL: [Foot; 2] = [Foot::Left, Foot::Right];

    /// Position in [`Foot::ALL`]: 0 for the left foot, 1 for the right.
    pub const fn index(self) -> usize {
        match self {
            Foot::Left => 0,
            Foot::Right => 1,
        }
    }

    /// `"left"` or `"right"`.
    pub const fn name(self) -> &'static str {
        match self {
            Foot::Left => "left",
            Foot::Right => "right",
        }
    }

    /// The other foot.
    pub fn other(self) -> Foot {
        match self {
            Foot::Left => Foot::Right,
            Foot::Right => Foot::Left,
        }
    }
}

impl<T> std::ops::Index<Foot> for [T; 2] {
    type Output = T;
    fn index(&self, foot: Foot) -> &T {
        &self[foot.index()]
    }
}

impl<T> std::ops::IndexMut<Foot> for [T; 2] {
    fn index_mut(&mut self, foot: Foot) -> &mut T {
        &mut self[foot.index()]
    }
}

/// Pose of a sole frame in the world (position m, yaw rad about world z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPose {
    /// Sole-frame origin (sole centre on the ground) in world coordinates (m); z normally 0.
    pub position: Vector3<f64>,
    /// Yaw about world z (rad). Trajectories keep it continuous (not wrapped).
    pub yaw: f64,
}

impl FootPose {
    /// A pose at `(x, y, 0)` with `yaw`.
    pub fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self { position: Vector3::new(x, y, 0.0), yaw }
    }

    /// The sole rectangle of this pose in the ground plane.
    pub fn sole(&self, sole_length: f64, sole_width: f64) -> ConvexPolygon {
        ConvexPolygon::rectangle(self.position.xy(), self.yaw, sole_length, sole_width)
    }

    fn is_finite(&self) -> bool {
        self.position.iter().all(|v| v.is_finite()) && self.yaw.is_finite()
    }
}

/// Time derivative of a foot pose: linear (m/s or m/s²) and yaw (rad/s or rad/s²) parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootRate {
    /// Derivative of the position (world frame).
    pub linear: Vector3<f64>,
    /// Derivative of the yaw.
    pub yaw: f64,
}

/// Both feet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feet {
    /// Left sole pose.
    pub left: FootPose,
    /// Right sole pose.
    pub right: FootPose,
}

impl Feet {
    /// Feet side by side, facing `yaw`, their centres `separation` (m) apart around `center`
    /// (e.g. HRP-2's half-sitting stance, 0.19 m).
    pub fn side_by_side(center: Vector2<f64>, yaw: f64, separation: f64) -> Self {
        let lateral = Rotation2::new(yaw) * Vector2::new(0.0, separation / 2.0);
        let (l, r) = (center + lateral, center - lateral);
        Self { left: FootPose::new(l.x, l.y, yaw), right: FootPose::new(r.x, r.y, yaw) }
    }

    /// The pose of `foot`.
    pub fn get(&self, foot: Foot) -> &FootPose {
        match foot {
            Foot::Left => &self.left,
            Foot::Right => &self.right,
        }
    }

    /// Mutable pose of `foot`.
    pub fn get_mut(&mut self, foot: Foot) -> &mut FootPose {
        match foot {
            Foot::Left => &mut self.left,
            Foot::Right => &mut self.right,
        }
    }

    /// Midpoint of the two sole centres in the ground plane (m).
    pub fn center(&self) -> Vector2<f64> {
        (self.left.position.xy() + self.right.position.xy()) / 2.0
    }
}

/// One planned step: `foot` swings to the sole pose (`position`, `yaw`); the other foot supports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footstep {
    /// The stepping (swing) foot.
    pub foot: Foot,
    /// Landing sole-frame origin in world coordinates (m); z normally 0.
    pub position: Vector3<f64>,
    /// Landing yaw about world z (rad); only its value modulo 2π matters, the foot turns the
    /// short way.
    pub yaw: f64,
}

impl Footstep {
    /// A step of `foot` to `(x, y, 0)` with `yaw`.
    pub fn new(foot: Foot, x: f64, y: f64, yaw: f64) -> Self {
        Self { foot, position: Vector3::new(x, y, 0.0), yaw }
    }
}

/// Which feet are on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SupportPhase {
    /// Both feet on the ground (also while standing).
    DoubleSupport,
    /// Only `support` is on the ground; the other foot swings.
    SingleSupport {
        /// The foot on the ground.
        support: Foot,
    },
}

impl SupportPhase {
    /// The support foot in single support, `None` in double support.
    pub fn support_foot(self) -> Option<Foot> {
        match self {
            SupportPhase::DoubleSupport => None,
            SupportPhase::SingleSupport { support } => Some(support),
        }
    }
}

/// Gait timing, swing shape, sole geometry and footstep limits.
///
/// Timing defaults: 0.8 s single support and 0.1 s double support, a 0.9 s step, unhurried
/// enough for the on-demand stepping of Sreenivasa et al. 2009. A longer double support buys
/// nothing here: with the default preview settings the measured ZMP tracking error in steady
/// walking is 2.0 mm with 0.1 s and 1.7 mm with 0.2 s, and the ZMP stays at least 6.8 cm inside
/// the 7 cm half-width sole either way (crate README, `tests/walking.rs`). The initial double
/// support is longer (0.8 s) because the CoM must start from rest: the ZMP first swings away
/// from the coming support foot (5.4 cm with 0.8 s, 7.0 cm with 0.6 s), while both soles still
/// support it. The final double support (0.8 s) moves the reference back to the centre between
/// the feet, where the CoM settles. All durations are rounded to whole samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitSettings {
    /// Single-support (swing) duration (s). Default 0.8.
    pub single_support: f64,
    /// Double-support duration between two steps (s). Default 0.1.
    pub double_support: f64,
    /// Double support before the first step, or before a step that follows a stop (s).
    /// Default 0.8.
    pub initial_double_support: f64,
    /// Double support after the last step, while the ZMP moves to the centre between the feet
    /// (s). Default 0.8.
    pub final_double_support: f64,
    /// Swing-foot apex height above the straight line between lift-off and touch-down (m).
    /// Default 0.05.
    pub step_height: f64,
    /// Sole length along the foot's x (m). Default 0.23 (HRP-2-like).
    pub sole_length: f64,
    /// Sole width along the foot's y (m). Default 0.14 (HRP-2-like).
    pub sole_width: f64,
    /// Largest horizontal distance between the landing sole centre and the support sole centre
    /// (m). Default 0.4, a margin above the paper's steps: `αx + βx·dx ≈ 0.15` forward and
    /// `αy + βy·dy ≈ 0.2–0.25` sideways, about 0.3 m.
    pub max_step_length: f64,
    /// Largest yaw between the landing foot and the support foot (rad). Default 0.8 (≈ 46°):
    /// the paper turns 360° in 11 steps, ≈ 33° between the feet.
    pub max_relative_yaw: f64,
    /// Largest height difference between the landing foot and the support foot (m).
    /// Default 0.1.
    pub max_step_rise: f64,
    /// Smallest allowed gap between the two soles, at touch-down and along the swing (m).
    /// Default 0: only intersecting (or touching) soles are rejected.
    pub min_sole_gap: f64,
    /// The CoM counts as settled once its position and the ZMP are within this distance of
    /// the final reference (m). Default 0.001.
    pub settle_position_tolerance: f64,
    /// ... and its speed below this (m/s). Default 0.001.
    pub settle_velocity_tolerance: f64,
}

impl Default for GaitSettings {
    fn default() -> Self {
        Self {
            single_support: 0.8,
            double_support: 0.1,
            initial_double_support: 0.8,
            final_double_support: 0.8,
            step_height: 0.05,
            sole_length: 0.23,
            sole_width: 0.14,
            max_step_length: 0.4,
            max_relative_yaw: 0.8,
            max_step_rise: 0.1,
            min_sole_gap: 0.0,
            settle_position_tolerance: 1e-3,
            settle_velocity_tolerance: 1e-3,
        }
    }
}

impl GaitSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> GaitSettingsBuilder {
        GaitSettingsBuilder { settings: GaitSettings::default() }
    }

    /// A builder starting from these settings.
    pub fn into_builder(self) -> GaitSettingsBuilder {
        GaitSettingsBuilder { settings: self }
    }
}

/// Builds [`GaitSettings`]; [`GaitSettingsBuilder::build`] validates.
#[derive(Debug, Clone, Copy)]
pub struct GaitSettingsBuilder {
    settings: GaitSettings,
}

impl GaitSettingsBuilder {
    /// The settings, validated.
    pub fn build(self) -> Result<GaitSettings, PreviewError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

macro_rules! builder {
    ($($(#[$doc:meta])* $name:ident;)*) => {
        impl GaitSettingsBuilder {
            $(
                $(#[$doc])*
                pub fn $name(mut self, value: f64) -> Self {
                    self.settings.$name = value;
                    self
                }
            )*
        }
    };
}

builder! {
    /// Sets the single-support duration (s).
    single_support;
    /// Sets the double-support duration (s).
    double_support;
    /// Sets the initial double-support duration (s).
    initial_double_support;
    /// Sets the final double-support duration (s).
    final_double_support;
    /// Sets the swing apex height (m).
    step_height;
    /// Sets the sole length (m).
    sole_length;
    /// Sets the sole width (m).
    sole_width;
    /// Sets the largest step length (m).
    max_step_length;
    /// Sets the largest yaw between the feet (rad).
    max_relative_yaw;
    /// Sets the largest height change of a step (m).
    max_step_rise;
    /// Sets the smallest gap between the soles (m).
    min_sole_gap;
    /// Sets the settling position tolerance (m).
    settle_position_tolerance;
    /// Sets the settling speed tolerance (m/s).
    settle_velocity_tolerance;
}

/// Durations of the gait in samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct GaitSamples {
    pub single: u64,
    pub double: u64,
    pub initial: u64,
    pub final_: u64,
}

impl GaitSettings {
    /// Checks every field: durations, sole size, step length, yaw limit and tolerances finite
    /// and positive; step height, rise limit and sole gap finite and non-negative;
    /// `max_relative_yaw ≤ π`. (Durations are also checked against the sampling period, at
    /// least one sample and at most [`MAX_PHASE_DURATION`], when a walker is built.)
    pub fn validate(&self) -> Result<(), PreviewError> {
        positive("single_support", self.single_support)?;
        positive("double_support", self.double_support)?;
        positive("initial_double_support", self.initial_double_support)?;
        positive("final_double_support", self.final_double_support)?;
        positive("sole_length", self.sole_length)?;
        positive("sole_width", self.sole_width)?;
        positive("max_step_length", self.max_step_length)?;
        positive("max_relative_yaw", self.max_relative_yaw)?;
        positive("settle_position_tolerance", self.settle_position_tolerance)?;
        positive("settle_velocity_tolerance", self.settle_velocity_tolerance)?;
        non_negative("step_height", self.step_height)?;
        non_negative("max_step_rise", self.max_step_rise)?;
        non_negative("min_sole_gap", self.min_sole_gap)?;
        if self.max_relative_yaw > PI {
            return Err(PreviewError::InvalidSetting {
                name: "max_relative_yaw",
                value: self.max_relative_yaw,
                reason: "must be at most π",
            });
        }
        Ok(())
    }

    /// Validates and converts the durations to whole samples of `dt`: each must round to at
    /// least one sample and last at most [`MAX_PHASE_DURATION`] (which bounds the memory of a
    /// batch pattern).
    pub(crate) fn samples(&self, dt: f64) -> Result<GaitSamples, PreviewError> {
        self.validate()?;
        let n = |name: &'static str, t: f64| {
            let n = (t / dt).round();
            if n >= 1.0 && t <= MAX_PHASE_DURATION {
                Ok(n as u64)
            } else {
                Err(PreviewError::InvalidSetting {
                    name,
                    value: t,
                    reason: "must last at least one sample and at most 60 s",
                })
            }
        };
        Ok(GaitSamples {
            single: n("single_support", self.single_support)?,
            double: n("double_support", self.double_support)?,
            initial: n("initial_double_support", self.initial_double_support)?,
            final_: n("final_double_support", self.final_double_support)?,
        })
    }

    /// Checks `feet` as an initial stance: finite and soles not overlapping.
    pub(crate) fn check_stance(&self, feet: &Feet) -> Result<(), PreviewError> {
        if !(feet.left.is_finite() && feet.right.is_finite()) {
            return Err(PreviewError::NonFinite { what: "initial feet" });
        }
        let (l, r) = (self.sole_of(&feet.left), self.sole_of(&feet.right));
        let gap = l.distance_to(&r);
        if l.intersects(&r) || gap < self.min_sole_gap {
            return Err(PreviewError::InitialFeetOverlap { gap, min_gap: self.min_sole_gap });
        }
        Ok(())
    }

    /// Checks `step` (the `index`-th of the plan) taken from `feet`, and returns the swing
    /// trajectory it gives, lasting `duration` (s).
    ///
    /// Rules, all relative to the support foot (the other foot of `feet`): finite; horizontal
    /// distance ≤ `max_step_length`; |height change| ≤ `max_step_rise`; |yaw| ≤
    /// `max_relative_yaw`; landing on the swing foot's own side (no crossed legs); and the swing
    /// sole neither intersecting nor closer than `min_sole_gap` to the support sole, at touch-down
    /// and at 16 points along the swing. Two steps of the same foot in a row are allowed (the
    /// support stays on the other foot).
    pub(crate) fn check_step(
        &self,
        feet: &Feet,
        step: &Footstep,
        index: usize,
        duration: f64,
    ) -> Result<SwingTrajectory, PreviewError> {
        let fault = |fault| PreviewError::InvalidFootstep { index, foot: step.foot, fault };
        if !(step.position.iter().all(|v| v.is_finite()) && step.yaw.is_finite()) {
            return Err(fault(StepFault::NonFinite));
        }
        let support = feet.get(step.foot.other());
        let offset = step.position - support.position;
        let distance = offset.xy().norm();
        if distance > self.max_step_length {
            return Err(fault(StepFault::TooLong { distance, max: self.max_step_length }));
        }
        if offset.z.abs() > self.max_step_rise {
            return Err(fault(StepFault::RiseTooLarge { rise: offset.z, max: self.max_step_rise }));
        }
        let relative_yaw = wrap_angle(step.yaw - support.yaw);
        if relative_yaw.abs() > self.max_relative_yaw {
            return Err(fault(StepFault::YawTooLarge { relative_yaw, max: self.max_relative_yaw }));
        }
        let lateral = (Rotation2::new(-support.yaw) * offset.xy()).y;
        let own_side = match step.foot {
            Foot::Left => lateral > 0.0,
            Foot::Right => lateral < 0.0,
        };
        if !own_side {
            return Err(fault(StepFault::Crossing { lateral }));
        }
        let from = *feet.get(step.foot);
        let to =
            FootPose { position: step.position, yaw: from.yaw + wrap_angle(step.yaw - from.yaw) };
        let swing = SwingTrajectory { from, to, height: self.step_height, duration };
        let support_sole = self.sole_of(support);
        const CHECKS: usize = 16;
        for i in 1..=CHECKS {
            let at_fraction = i as f64 / CHECKS as f64;
            let sole = self.sole_of(&swing.pose_at_fraction(at_fraction));
            let gap = sole.distance_to(&support_sole);
            if sole.intersects(&support_sole) || gap < self.min_sole_gap {
                return Err(fault(StepFault::SoleOverlap { at_fraction, gap }));
            }
        }
        Ok(swing)
    }

    fn sole_of(&self, pose: &FootPose) -> ConvexPolygon {
        pose.sole(self.sole_length, self.sole_width)
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), PreviewError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(PreviewError::InvalidSetting { name, value, reason: "must be finite and non-negative" })
    }
}

/// `angle` wrapped to [−π, π] (rad).
pub fn wrap_angle(angle: f64) -> f64 {
    angle - 2.0 * PI * (angle / (2.0 * PI)).round()
}

/// Swing-foot trajectory from lift-off (`t = 0`) to touch-down (`t = duration`).
///
/// x, y, z and yaw follow the minimum-jerk law `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = t/duration`,
/// from `from` to `to` (yaw is interpolated as given, not wrapped). The height adds the bump
/// `height · 64 τ³(1 − τ)³`, which peaks at `height` at mid-swing. Both have zero first and
/// second derivatives at τ = 0 and τ = 1, so the foot lifts off and touches down with zero
/// velocity and acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingTrajectory {
    /// Pose at lift-off.
    pub from: FootPose,
    /// Pose at touch-down.
    pub to: FootPose,
    /// Apex height of the bump (m).
    pub height: f64,
    /// Swing duration (s).
    pub duration: f64,
}

impl SwingTrajectory {
    /// Pose at time `t` (s) after lift-off, clamped to `[0, duration]`.
    pub fn pose(&self, t: f64) -> FootPose {
        self.pose_at_fraction(t / self.duration)
    }

    /// Velocity at time `t` (s), zero outside `(0, duration)`.
    pub fn velocity(&self, t: f64) -> FootRate {
        let tau = t / self.duration;
        if !(0.0..=1.0).contains(&tau) {
            return FootRate { linear: Vector3::zeros(), yaw: 0.0 };
        }
        self.rate(min_jerk_d1(tau), bump_d1(tau), 1.0 / self.duration)
    }

    /// Acceleration at time `t` (s), zero outside `(0, duration)`.
    pub fn acceleration(&self, t: f64) -> FootRate {
        let tau = t / self.duration;
        if !(0.0..=1.0).contains(&tau) {
            return FootRate { linear: Vector3::zeros(), yaw: 0.0 };
        }
        let k = 1.0 / self.duration;
        self.rate(min_jerk_d2(tau), bump_d2(tau), k * k)
    }

    /// Pose at the swing fraction `tau` (clamped to [0, 1]).
    pub fn pose_at_fraction(&self, tau: f64) -> FootPose {
        let tau = tau.clamp(0.0, 1.0);
        let s = min_jerk(tau);
        let mut position = self.from.position + (self.to.position - self.from.position) * s;
        position.z += self.height * bump(tau);
        FootPose { position, yaw: self.from.yaw + (self.to.yaw - self.from.yaw) * s }
    }

    fn rate(&self, ds: f64, db: f64, scale: f64) -> FootRate {
        let mut linear = (self.to.position - self.from.position) * (ds * scale);
        linear.z += self.height * db * scale;
        FootRate { linear, yaw: (self.to.yaw - self.from.yaw) * ds * scale }
    }
}

/// Minimum-jerk timing law `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` (Flash & Hogan 1985).
pub(crate) fn min_jerk(t: f64) -> f64 {
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

fn min_jerk_d1(t: f64) -> f64 {
    30.0 * t * t * (1.0 - t) * (1.0 - t)
}

fn min_jerk_d2(t: f64) -> f64 {
    60.0 * t * (1.0 - t) * (1.0 - 2.0 * t)
}

fn bump(t: f64) -> f64 {
    let u = t * (1.0 - t);
    64.0 * u * u * u
}

fn bump_d1(t: f64) -> f64 {
    let u = t * (1.0 - t);
    192.0 * u * u * (1.0 - 2.0 * t)
}

fn bump_d2(t: f64) -> f64 {
    384.0 * t * (1.0 - t) * (1.0 - 5.0 * t + 5.0 * t * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timing_law_derivatives_match_finite_differences() {
        let h = 1e-6;
        for i in 1..20 {
            let t = i as f64 / 20.0;
            let fd1 = |f: fn(f64) -> f64| (f(t + h) - f(t - h)) / (2.0 * h);
            assert!((fd1(min_jerk) - min_jerk_d1(t)).abs() < 1e-8);
            assert!((fd1(min_jerk_d1) - min_jerk_d2(t)).abs() < 1e-7);
            assert!((fd1(bump) - bump_d1(t)).abs() < 1e-8);
            assert!((fd1(bump_d1) - bump_d2(t)).abs() < 1e-7);
        }
        assert_eq!((min_jerk(0.0), min_jerk(1.0), bump(0.5)), (0.0, 1.0, 1.0));
    }

    #[test]
    fn wrap_angle_range() {
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap_angle(-0.3) + 0.3).abs() < 1e-15);
        assert!((wrap_angle(10.0 * PI + 0.1) - 0.1).abs() < 1e-12);
    }
}
