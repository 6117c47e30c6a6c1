//! Where to step: the foot, the displacement, the yaw, the fallback to smaller steps, the
//! rotation steps and the recovery plan. Plain functions of the feet and the head; the crate
//! docs state the rules with their sign conventions.

use nalgebra::{Rotation2, Vector2, Vector3};
use zmp_preview::{Feet, Foot, FootPose, Footstep, wrap_angle};

use crate::check::{Strictness, check_step};
use crate::error::Rejection;
use crate::params::StepperParams;

/// |sin 22.5°|: a motion component below this fraction of the motion is ignored, so the
/// motion falls in one of eight 45° sectors (forward, forward-left, left, ...).
const SECTOR: f64 = 0.382_683_432_365_089_8;

/// Planned poses closer than this to their target count as there (m, rad).
const AT_TARGET: f64 = 1e-9;

/// +1 for the left foot, −1 for the right: the sign of the foot's side in the body frame.
pub fn side(foot: Foot) -> f64 {
    match foot {
        Foot::Left => 1.0,
        Foot::Right => -1.0,
    }
}

/// The body heading of a stance: the mean of the two foot yaws, taken the short way (rad).
pub fn body_heading(feet: &Feet) -> f64 {
    feet.right.yaw + wrap_angle(feet.left.yaw - feet.right.yaw) / 2.0
}

/// The heading frame of a translation step (rad): halfway between the body heading and the
/// head yaw, the latter clamped to `max_step_yaw` from the body heading. It is the heading
/// the body takes with the step; for parallel feet it is the mean of the support and landing
/// yaws.
pub fn step_heading(params: &StepperParams, feet: &Feet, head_yaw: f64) -> f64 {
    let body = body_heading(feet);
    let turn = wrap_angle(head_yaw - body).clamp(-params.max_step_yaw, params.max_step_yaw);
    body + turn / 2.0
}

/// Motion direction in the heading frame, in eight 45° sectors: `forward` (+1 forward, −1
/// backward, 0 neither) and `left` (+1 left, −1 right, 0 neither).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Direction {
    /// Sign of the forward component: +1, 0 or −1.
    pub forward: i8,
    /// Sign of the leftward component: +1, 0 or −1.
    pub left: i8,
}

impl Direction {
    /// Classifies `motion` (any length) given in the heading frame; `None` for a zero or
    /// non-finite vector. A component counts when it exceeds sin 22.5° of the length
    /// (exactly 22.5° off the forward axis is still forward).
    pub fn classify(motion: Vector2<f64>) -> Option<Direction> {
        let n = motion.norm();
        if !(n.is_finite() && n > 0.0) {
            return None;
        }
        let sign = |c: f64| {
            if c / n > SECTOR {
                1
            } else if c / n < -SECTOR {
                -1
            } else {
                0
            }
        };
        Some(Direction { forward: sign(motion.x), left: sign(motion.y) })
    }

    /// The sector's unit vector in the heading frame.
    pub fn unit(self) -> Vector2<f64> {
        Vector2::new(self.forward as f64, self.left as f64).normalize()
    }
}

/// Which foot steps for a motion in `direction` (heading frame `heading`, rad).
///
/// The lead `e` of the left foot along the motion, relative to the nominal stance (feet level,
/// αy apart), is `e = u · (R(−heading)(p_left − p_right) − (0, αy))` with `u` the sector's unit
/// vector. The foot that is behind steps: `e < −level_tolerance` → left,
/// `e > level_tolerance` → right (the paper's exceptions: with one foot already forward, or
/// out to the side, the other foot steps, so the feet leapfrog). With level feet
/// (|e| ≤ `level_tolerance`), the foot on the side of the motion steps (the paper's rule:
/// left motion → left foot); for a purely forward or backward motion, the foot that did not
/// take `last_step`, or the right foot if none.
pub fn choose_foot(
    params: &StepperParams,
    feet: &Feet,
    heading: f64,
    direction: Direction,
    last_step: Option<Foot>,
) -> Foot {
    let apart = Rotation2::new(-heading) * (feet.left.position.xy() - feet.right.position.xy());
    let lead = direction.unit().dot(&(apart - Vector2::new(0.0, params.alpha_y)));
    if lead < -params.level_tolerance {
        Foot::Left
    } else if lead > params.level_tolerance {
        Foot::Right
    } else if direction.left > 0 {
        Foot::Left
    } else if direction.left < 0 {
        Foot::Right
    } else {
        last_step.map_or(Foot::Right, Foot::other)
    }
}

/// The displacement `(Δx, Δy)` of a translation step of `foot`, relative to the support foot,
/// in the heading frame (m):
///
/// `Δx = s_x·αx + βx·Δx_head`, `Δy = σ·αy + o·σ·side_step + βy·Δy_head`,
///
/// with `s_x = direction.forward`, `σ` the foot's side (+1 left, −1 right), `o = 1` for an
/// outward side step (`direction.left == σ`) else 0, and `head_offset = (Δx_head, Δy_head)`
/// the head's ground projection minus the support centre, in the heading frame (m). With the
/// head just past the safe circle (|Δ_head| ≈ 0.07 m) the β terms are ≈ 3.5 mm.
pub fn displacement(
    params: &StepperParams,
    foot: Foot,
    direction: Direction,
    head_offset: Vector2<f64>,
) -> Vector2<f64> {
    let s = side(foot);
    let outward = if direction.left as f64 == s { 1.0 } else { 0.0 };
    Vector2::new(
        direction.forward as f64 * params.alpha_x + params.beta_x * head_offset.x,
        s * params.alpha_y + outward * s * params.side_step + params.beta_y * head_offset.y,
    )
}

/// The landing yaw of `foot` following the head: the support foot's yaw plus the head yaw
/// relative to it, clamped to ±`max_step_yaw` (rad, continuous with the support yaw).
pub fn follow_yaw(params: &StepperParams, feet: &Feet, foot: Foot, head_yaw: f64) -> f64 {
    let support = feet.get(foot.other()).yaw;
    support + wrap_angle(head_yaw - support).clamp(-params.max_step_yaw, params.max_step_yaw)
}

/// A translation step as wanted (before the checks). `motion` is the direction of the user's
/// motion and `head_offset` the head's ground projection minus the support centre, both in
/// the world frame; `None` when `motion` is zero.
pub fn translation_step(
    params: &StepperParams,
    feet: &Feet,
    motion: Vector2<f64>,
    head_offset: Vector2<f64>,
    head_yaw: f64,
    last_step: Option<Foot>,
) -> Option<Footstep> {
    let heading = step_heading(params, feet, head_yaw);
    let to_heading = Rotation2::new(-heading);
    let direction = Direction::classify(to_heading * motion)?;
    let foot = choose_foot(params, feet, heading, direction, last_step);
    let d = displacement(params, foot, direction, to_heading * head_offset);
    let support = feet.get(foot.other());
    let p = support.position.xy() + Rotation2::new(heading) * d;
    Some(Footstep {
        foot,
        position: Vector3::new(p.x, p.y, support.position.z),
        yaw: follow_yaw(params, feet, foot, head_yaw),
    })
}

/// A rotation step of `foot` towards `target_yaw`: the yaw is [`follow_yaw`] (up to
/// `max_step_yaw` beyond the support foot), and the foot lands where the turn about the pivot
/// keeps it: `p = p_support + (R(ψ_support) + R(ψ_landing)) · (0, σ·turn_width/2)`. The pivot
/// `p_support + R(ψ_support)(0, σ·turn_width/2)` lies `turn_width/2` inside the support foot
/// and is the same for every step of a turn, so the robot turns on the spot with its sole
/// centres `turn_width/2` from the pivot (the first step moves the pivot by half the
/// difference between `turn_width` and the current stance width).
pub fn rotation_step(params: &StepperParams, feet: &Feet, foot: Foot, target_yaw: f64) -> Footstep {
    let support = feet.get(foot.other());
    let yaw = follow_yaw(params, feet, foot, target_yaw);
    let half = Vector2::new(0.0, side(foot) * params.turn_width / 2.0);
    let p = support.position.xy() + Rotation2::new(support.yaw) * half + Rotation2::new(yaw) * half;
    Footstep { foot, position: Vector3::new(p.x, p.y, support.position.z), yaw }
}

/// The outcome of fitting a wanted step: the first scale that passed, and the rejections of
/// the larger ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The accepted step and its scale, or `None` when every scale was rejected.
    pub accepted: Option<(Footstep, f64)>,
    /// Rejected scales, largest first, with the reason.
    pub rejected: Vec<(f64, Rejection)>,
}

/// Tries `wanted`, then smaller versions of it: for each scale `k` of
/// [`StepperParams::step_scales`] the foot moves the fraction `k` of the way from its current
/// pose to `wanted` (position on the straight line, yaw the short way). The first that passes
/// [`check_step`] with `strictness` is accepted.
pub fn fit_step(
    params: &StepperParams,
    feet: &Feet,
    wanted: &Footstep,
    strictness: Strictness,
) -> Fit {
    let from = feet.get(wanted.foot);
    let mut rejected = Vec::new();
    for k in params.step_scales() {
        let step = scaled(from, wanted, k);
        match check_step(params, feet, &step, strictness) {
            Ok(()) => return Fit { accepted: Some((step, k)), rejected },
            Err(reason) => rejected.push((k, reason)),
        }
    }
    Fit { accepted: None, rejected }
}

fn scaled(from: &FootPose, wanted: &Footstep, k: f64) -> Footstep {
    if k == 1.0 {
        return *wanted;
    }
    Footstep {
        foot: wanted.foot,
        position: from.position + (wanted.position - from.position) * k,
        yaw: from.yaw + wrap_angle(wanted.yaw - from.yaw) * k,
    }
}

/// The recovery stance: both feet `recovery_feet_distance` apart, parallel, facing
/// `head_yaw`, centred on `head_ground` (the head's ground projection). The yaw is taken
/// continuous with the body heading of `feet`.
pub fn recovery_stance(
    params: &StepperParams,
    feet: &Feet,
    head_ground: Vector2<f64>,
    head_yaw: f64,
) -> Feet {
    let body = body_heading(feet);
    let yaw = body + wrap_angle(head_yaw - body);
    let mut target = Feet::side_by_side(head_ground, yaw, params.recovery_feet_distance);
    target.left.position.z = feet.left.position.z;
    target.right.position.z = feet.right.position.z;
    target
}

/// The recovery plan from `feet` to [`recovery_stance`], overruling the user.
///
/// The feet step alternately. Each step turns the foot towards the target yaw by up to
/// `max_step_yaw` beyond the support foot; while the target yaw is not reached the foot lands
/// on the turning circle of [`rotation_step`] about the target centre, once reached it lands on
/// its target pose. A step farther than `max_reach` is shortened to it, and each step falls
/// back to smaller scales ([`fit_step`], [`Strictness::Recovery`]: along the swing the soles
/// must only not touch, the landing must keep the margins). A foot already on its target is
/// skipped. The turning-side foot starts (the foot farther from its target when there is no
/// turn); if that order fails, the other is tried. Errors with the last rejection when neither
/// order reaches the stance within `max_recovery_steps` steps (`TooFar` with the distance
/// still to go when the step budget ran out).
pub fn recovery_plan(
    params: &StepperParams,
    feet: &Feet,
    head_ground: Vector2<f64>,
    head_yaw: f64,
) -> Result<Vec<Footstep>, Rejection> {
    let target = recovery_stance(params, feet, head_ground, head_yaw);
    let turn = wrap_angle(target.left.yaw - body_heading(feet));
    let first = if turn > AT_TARGET {
        Foot::Left
    } else if turn < -AT_TARGET {
        Foot::Right
    } else {
        let gap = |f: Foot| (feet.get(f).position - target.get(f).position).norm();
        if gap(Foot::Left) > gap(Foot::Right) { Foot::Left } else { Foot::Right }
    };
    let mut last_error = Rejection::TooFar { distance: f64::INFINITY, max: params.max_reach };
    for start in [first, first.other()] {
        match recovery_sequence(params, feet, &target, head_ground, start) {
            Ok(plan) => return Ok(plan),
            Err(e) => last_error = e,
        }
    }
    Err(last_error)
}

fn at_target(pose: &FootPose, target: &FootPose) -> bool {
    (pose.position - target.position).norm() <= AT_TARGET
        && wrap_angle(pose.yaw - target.yaw).abs() <= AT_TARGET
}

fn recovery_sequence(
    params: &StepperParams,
    feet: &Feet,
    target: &Feet,
    centre: Vector2<f64>,
    start: Foot,
) -> Result<Vec<Footstep>, Rejection> {
    let mut planned = *feet;
    let mut plan = Vec::new();
    let mut foot = start;
    // Each round either steps or skips a foot already in place; two skips in a row end it.
    for _ in 0..2 * params.max_recovery_steps {
        if at_target(planned.get(Foot::Left), target.get(Foot::Left))
            && at_target(planned.get(Foot::Right), target.get(Foot::Right))
        {
            return Ok(plan);
        }
        if plan.len() >= params.max_recovery_steps {
            break;
        }
        if at_target(planned.get(foot), target.get(foot)) {
            foot = foot.other();
            continue;
        }
        let wanted = recovery_step(params, &planned, target, centre, foot);
        let fit = fit_step(params, &planned, &wanted, Strictness::Recovery);
        let Some((step, _)) = fit.accepted else {
            return Err(fit
                .rejected
                .last()
                .map(|r| r.1)
                .unwrap_or(Rejection::TooFar { distance: f64::INFINITY, max: params.max_reach }));
        };
        let pose = planned.get_mut(foot);
        pose.yaw += wrap_angle(step.yaw - pose.yaw);
        pose.position = step.position;
        plan.push(Footstep { yaw: pose.yaw, ..step });
        foot = foot.other();
    }
    let reached = at_target(planned.get(Foot::Left), target.get(Foot::Left))
        && at_target(planned.get(Foot::Right), target.get(Foot::Right));
    if reached {
        Ok(plan)
    } else {
        Err(Rejection::TooFar {
            distance: (planned.center() - target.center()).norm(),
            max: params.max_reach,
        })
    }
}

fn recovery_step(
    params: &StepperParams,
    planned: &Feet,
    target: &Feet,
    centre: Vector2<f64>,
    foot: Foot,
) -> Footstep {
    let support = planned.get(foot.other());
    let goal = target.get(foot);
    let yaw = follow_yaw(params, planned, foot, goal.yaw);
    let mut p = if wrap_angle(goal.yaw - yaw).abs() <= AT_TARGET {
        goal.position.xy()
    } else {
        centre + Rotation2::new(yaw) * Vector2::new(0.0, side(foot) * params.turn_width / 2.0)
    };
    let offset = p - support.position.xy();
    let reach = offset.norm();
    if reach > params.max_reach {
        p = support.position.xy() + offset * (params.max_reach * (1.0 - 1e-9) / reach);
    }
    Footstep { foot, position: Vector3::new(p.x, p.y, goal.position.z), yaw }
}
