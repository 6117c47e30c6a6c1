//! Is a step safe? Reach, yaw, crossing, sole collision and knee collision, at touch-down and
//! along the swing.
//!
//! The swing is sampled like the preview walker's (`zmp_preview`): the swing foot follows
//! [`SwingTrajectory`] (minimum-jerk in x, y and yaw, the short way round) from its current pose
//! to the landing pose, and the checks run at the fractions 1/16, 2/16, ..., 1 (lift-off, where
//! the feet are as they stand, is not checked). Everything is in the ground plane: the sole is
//! its `sole_length × sole_width` rectangle, the knee a disc of `knee_radius` around the knee
//! point, `knee_forward` ahead of the sole centre along the foot (conservative: the swing knee
//! is in fact higher and more forward).

use nalgebra::{Rotation2, Vector2};
use zmp_preview::{ConvexPolygon, Feet, Foot, FootPose, Footstep, SwingTrajectory, wrap_angle};

use crate::error::Rejection;
use crate::params::StepperParams;

/// Number of swing samples checked (as the preview walker).
pub const SWING_CHECKS: usize = 16;

/// How strictly a step is checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strictness {
    /// A step the user asked for: `sole_margin` and the knee distance hold at every sample.
    Safe,
    /// A recovery step, taken even from a stance that is already too tight: along the swing
    /// the soles must only not touch; the landing stance must satisfy the [`Safe`] rules.
    ///
    /// [`Safe`]: Strictness::Safe
    Recovery,
}

/// The sole rectangle of `pose` in the ground plane.
pub fn sole(params: &StepperParams, pose: &FootPose) -> ConvexPolygon {
    pose.sole(params.sole_length, params.sole_width)
}

/// The knee point of a foot at `pose`: `knee_forward` ahead of the sole centre along the foot
/// (world ground plane, m).
pub fn knee_point(params: &StepperParams, pose: &FootPose) -> Vector2<f64> {
    pose.position.xy() + Rotation2::new(pose.yaw) * Vector2::new(params.knee_forward, 0.0)
}

/// The swing from the current pose of `step.foot` in `feet` to `step` (duration 1, no height:
/// only the ground-plane path matters here).
pub fn swing(feet: &Feet, step: &Footstep) -> SwingTrajectory {
    let from = *feet.get(step.foot);
    let to = FootPose { position: step.position, yaw: from.yaw + wrap_angle(step.yaw - from.yaw) };
    SwingTrajectory { from, to, height: 0.0, duration: 1.0 }
}

/// Checks a stance (both feet on the ground): soles at least `sole_margin` apart, knees at
/// least `2 · knee_radius` apart. `at_fraction` in a rejection is 1.
pub fn check_stance(params: &StepperParams, feet: &Feet) -> Result<(), Rejection> {
    check_pair(params, &feet.left, &feet.right, 1.0, Strictness::Safe)
}

/// Checks `step` taken from `feet` (the support foot is the other foot of `feet`):
/// 0. every number finite ([`Rejection::NonFinite`]);
/// 1. reach: landing within `max_reach` of the support sole centre ([`Rejection::TooFar`]);
/// 2. yaw: within `max_step_yaw` of the support foot ([`Rejection::YawTooLarge`]);
/// 3. side: a left foot lands left of the right foot (positive y in the right sole's frame),
///    a right foot right of the left one ([`Rejection::Crossing`]);
/// 4. soles and knees at the [`SWING_CHECKS`] swing samples, with `strictness`
///    ([`Rejection::SoleCollision`], [`Rejection::KneeCollision`]).
pub fn check_step(
    params: &StepperParams,
    feet: &Feet,
    step: &Footstep,
    strictness: Strictness,
) -> Result<(), Rejection> {
    let finite = |p: &FootPose| p.position.iter().all(|v| v.is_finite()) && p.yaw.is_finite();
    let support = feet.get(step.foot.other());
    let landing = FootPose { position: step.position, yaw: step.yaw };
    if !(finite(&landing) && finite(support) && finite(feet.get(step.foot))) {
        return Err(Rejection::NonFinite);
    }
    let offset = step.position.xy() - support.position.xy();
    let distance = offset.norm();
    if distance > params.max_reach {
        return Err(Rejection::TooFar { distance, max: params.max_reach });
    }
    let relative_yaw = wrap_angle(step.yaw - support.yaw);
    if relative_yaw.abs() > params.max_step_yaw + 1e-12 {
        return Err(Rejection::YawTooLarge { relative_yaw, max: params.max_step_yaw });
    }
    let lateral = (Rotation2::new(-support.yaw) * offset).y;
    let own_side = match step.foot {
        Foot::Left => lateral > 0.0,
        Foot::Right => lateral < 0.0,
    };
    if !own_side {
        return Err(Rejection::Crossing { lateral });
    }
    let trajectory = swing(feet, step);
    for i in 1..=SWING_CHECKS {
        let at_fraction = i as f64 / SWING_CHECKS as f64;
        let pose = trajectory.pose_at_fraction(at_fraction);
        let rule = if i == SWING_CHECKS { Strictness::Safe } else { strictness };
        check_pair(params, &pose, support, at_fraction, rule)?;
    }
    Ok(())
}

fn check_pair(
    params: &StepperParams,
    a: &FootPose,
    b: &FootPose,
    at_fraction: f64,
    strictness: Strictness,
) -> Result<(), Rejection> {
    let (sa, sb) = (sole(params, a), sole(params, b));
    let touching = sa.intersects(&sb);
    match strictness {
        Strictness::Safe => {
            let gap = if touching { 0.0 } else { sa.distance_to(&sb) };
            if touching || gap < params.sole_margin {
                return Err(Rejection::SoleCollision { at_fraction, gap });
            }
            let distance = (knee_point(params, a) - knee_point(params, b)).norm();
            if distance < 2.0 * params.knee_radius {
                return Err(Rejection::KneeCollision { at_fraction, distance });
            }
        }
        Strictness::Recovery => {
            if touching {
                return Err(Rejection::SoleCollision { at_fraction, gap: 0.0 });
            }
        }
    }
    Ok(())
}
