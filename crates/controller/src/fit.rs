//! Stepping parameters checked against the robot they drive, at load: the paper's values are
//! HRP-2's, and a robot with shorter legs, narrower hips, smaller feet or a smaller hip yaw
//! range cannot do what they ask (Romeo's ±15° hip yaw under 40° rotation steps stalls the
//! swing foot above the ground).
//!
//! The legs are measured from the model: each sole's chain of joints from the waist, its hip
//! the chain's first joint, its hip yaw the chain joint whose axis is nearest the vertical in
//! half-sitting. `reach` is how far a sole can get horizontally from under its hip at the
//! half-sitting hip height with the leg straight (all joints at zero):
//! `reach = √(L² − h²)`, `L` the hip–sole distance straight, `h` the hip height. The bounds:
//! `max_step_yaw ≤ 2 ×` hip yaw range; `max_reach ≤` hip width + 2 reach; `alpha_x ≤ 2` reach
//! and `≤ max_reach`; `alpha_y`, `turn_width`, `recovery_feet_distance` between sole width +
//! margin and hip width + 2 reach; `safe_radius ≤ min(`sole length, stance half width`)`.

use stepper::StepperParams;
use wbik::{Data, Foot, Pose, Robot};

use crate::error::ControllerError;

/// The legs' measures that bound the stepping parameters (m, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegGeometry {
    /// Horizontal distance between the two hip joints in half-sitting, m.
    pub hip_width: f64,
    /// Hip height above the soles in half-sitting, m (the lower of the two legs).
    pub hip_height: f64,
    /// Hip–sole distance with every leg joint at zero (straight), m (the shorter leg).
    pub leg_length: f64,
    /// `√(leg_length² − hip_height²)`, m.
    pub reach: f64,
    /// The smaller side of either hip yaw joint's range, rad (`∞` for a continuous joint).
    pub hip_yaw_range: f64,
}

impl LegGeometry {
    /// Measures the legs of `robot` (its sole frames' chains) in half-sitting.
    pub fn of(robot: &Robot) -> Result<LegGeometry, ControllerError> {
        let model = &robot.model;
        let (base, q) = robot.config.half_sitting(model)?;
        let mut data = Data::new(model);
        model.forward_kinematics(&mut data, &base, &q)?;
        let mut straight = Data::new(model);
        model.forward_kinematics(&mut straight, &Pose::identity(), &vec![0.0; model.nq()])?;
        let ik_limits = robot.config.ik_limits(model)?;
        let mut hips = Vec::new();
        let (mut leg_length, mut hip_height, mut hip_yaw_range) =
            (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        for foot in [Foot::Left, Foot::Right] {
            let sole = robot.config.sole_id(model, foot)?;
            let chain = model.support(sole);
            let Some(&hip) = chain.first() else {
                return Err(ControllerError::Config(format!(
                    "the {foot:?} sole is on the base: no leg joint moves it"
                )));
            };
            // Joint i moves body i + 1, whose frame is the joint's.
            let at = |d: &Data, j: usize| d.body_pose(j + 1).translation.vector;
            let hip_point = at(&data, hip);
            hips.push(hip_point);
            hip_height = hip_height.min(hip_point.z - data.frame_pose(sole).translation.z);
            let l = (at(&straight, hip) - straight.frame_pose(sole).translation.vector).norm();
            leg_length = leg_length.min(l);
            hip_yaw_range = hip_yaw_range.min(hip_yaw_range_of(model, &data, chain, &ik_limits));
        }
        let hip_width = (hips[0] - hips[1]).xy().norm();
        let reach = (leg_length * leg_length - hip_height * hip_height).max(0.0).sqrt();
        Ok(LegGeometry { hip_width, hip_height, leg_length, reach, hip_yaw_range })
    }
}

/// The smaller side of the range of a leg's hip yaw (rad, `∞` for a continuous joint): among
/// the first three joints of the leg's `chain` (root to foot), the one whose axis is nearest
/// the vertical in the pose `data` was evaluated at; its range the URDF's, or the config's
/// `[ik_limits]` (`(joint, lower, upper)`, rad) where they name it: what the IK may use.
pub(crate) fn hip_yaw_range_of(
    model: &wbik::Model,
    data: &Data,
    chain: &[usize],
    ik_limits: &[(usize, f64, f64)],
) -> f64 {
    let yaw = chain
        .iter()
        .take(3)
        .max_by(|&&a, &&b| data.joint_axis(a).z.abs().total_cmp(&data.joint_axis(b).z.abs()));
    yaw.map_or(f64::INFINITY, |&j| {
        let lim = model.joints()[j].limits;
        let (lo, hi) = ik_limits
            .iter()
            .find(|l| l.0 == j)
            .map_or((lim.lower, lim.upper), |&(_, lo, hi)| (lo, hi));
        hi.min(-lo)
    })
}

/// Checks the stepping parameters against the robot's legs and feet; the error names the
/// `[stepping]` key (and its line in `text` when the key is there) and the bound.
pub fn check_stepping(
    robot: &Robot,
    p: &StepperParams,
    text: &str,
) -> Result<LegGeometry, ControllerError> {
    let g = LegGeometry::of(robot)?;
    let fail = |key: &str, what: String| {
        let place = wbik::toml_place(text, &["stepping", key])
            .map_or(" (the default)".to_string(), |pl| format!(" (line {})", pl.line));
        Err(ControllerError::Config(format!("[stepping] {key}{place}: {what}")))
    };
    let deg = f64::to_degrees;
    // A rotation step turns the landing foot by up to max_step_yaw from the support foot;
    // the waist between them takes half of it on each hip.
    if p.max_step_yaw > 2.0 * g.hip_yaw_range + 1e-9 {
        return fail(
            "max_step_yaw_deg",
            format!(
                "{:.1}° needs ±{:.1}° of hip yaw, the robot has ±{:.1}°: at most {:.1}°",
                deg(p.max_step_yaw),
                deg(p.max_step_yaw / 2.0),
                deg(g.hip_yaw_range),
                deg(2.0 * g.hip_yaw_range)
            ),
        );
    }
    let lateral = g.hip_width + 2.0 * g.reach;
    if p.max_reach > lateral {
        return fail(
            "max_reach",
            format!(
                "{:.3} m is beyond the legs' reach (hip width {:.3} m + 2 × {:.3} m = {:.3} m)",
                p.max_reach, g.hip_width, g.reach, lateral
            ),
        );
    }
    if p.alpha_x > 2.0 * g.reach {
        return fail(
            "alpha_x",
            format!("{:.3} m is beyond the legs' forward reach 2 × {:.3} m", p.alpha_x, g.reach),
        );
    }
    for (key, v) in [("alpha_x", p.alpha_x), ("alpha_y", p.alpha_y)] {
        if v > p.max_reach {
            return fail(key, format!("{v:.3} m is more than max_reach {:.3} m", p.max_reach));
        }
    }
    let apart = p.sole_width + p.sole_margin;
    for (key, v) in [
        ("recovery_feet_distance", p.recovery_feet_distance),
        ("turn_width", p.turn_width),
        ("alpha_y", p.alpha_y),
    ] {
        if v < apart {
            return fail(
                key,
                format!(
                    "{v:.3} m puts the soles ({:.3} m wide) closer than {:.3} m",
                    p.sole_width, p.sole_margin
                ),
            );
        }
        if v > lateral {
            return fail(key, format!("{v:.3} m is beyond the legs' reach {lateral:.3} m"));
        }
    }
    // The safe circle must stay within the stance: sideways inside the soles' outer edges,
    // forward within a sole length (the IK holds the CoM over the centre, so the head may
    // lean past the toes by half a sole; farther and a step starts from a lean the robot
    // cannot hold while it straightens up).
    let room = p.sole_length.min((p.recovery_feet_distance + p.sole_width) / 2.0);
    if p.safe_radius > room {
        return fail(
            "safe_radius",
            format!(
                "{:.3} m does not fit in the stance (at most {:.3} m: a sole length, half the \
                 stance width)",
                p.safe_radius, room
            ),
        );
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hrp2c_legs_measure_as_its_urdf_says() {
        let robot = wbik::builtin::hrp2c().unwrap();
        let g = LegGeometry::of(&robot).unwrap();
        eprintln!("{g:?}");
        // models/hrp2c: hips 0.19 m apart (y = ±0.095), thigh and shin 0.30 m, ankle to sole
        // 0.105 m; hip yaw −45°..30°.
        assert!((g.hip_width - 0.19).abs() < 1e-9, "{g:?}");
        assert!((g.leg_length - 0.705).abs() < 1e-9, "{g:?}");
        assert!((g.hip_yaw_range - 30f64.to_radians()).abs() < 1e-9, "{g:?}");
        let h = 0.3 * 26f64.to_radians().cos() + 0.3 * 24f64.to_radians().cos() + 0.105;
        assert!((g.hip_height - h).abs() < 1e-6, "{g:?} vs {h}");
        // The built-in parameters fit.
        let p = StepperParams::from_toml_str(&robot.config.source).unwrap();
        check_stepping(&robot, &p, &robot.config.source).unwrap();
    }

    #[test]
    fn parameters_beyond_the_robot_are_refused_by_key_and_line() {
        let robot = wbik::builtin::hrp2c().unwrap();
        let text = &robot.config.source;
        let p = StepperParams::from_toml_str(text).unwrap();
        let err = |p: StepperParams| check_stepping(&robot, &p, text).unwrap_err().to_string();
        let e = err(StepperParams { max_step_yaw: 61f64.to_radians(), ..p.clone() });
        assert!(e.contains("max_step_yaw_deg (the default)") && e.contains("at most 60.0°"), "{e}");
        let e = err(StepperParams { max_reach: 0.8, ..p.clone() });
        let line = text.lines().position(|l| l.starts_with("max_reach")).unwrap() + 1;
        assert!(e.contains(&format!("max_reach (line {line})")), "{e}");
        // hrp2c's stance: (0.20 + 0.14) / 2 = 0.17 m sideways, a 0.23 m sole.
        check_stepping(&robot, &StepperParams { safe_radius: 0.12, ..p.clone() }, text).unwrap();
        let e = err(StepperParams { safe_radius: 0.171, ..p.clone() });
        assert!(e.contains("safe_radius") && e.contains("at most 0.170"), "{e}");
        let e = err(StepperParams { recovery_feet_distance: 0.1, ..p.clone() });
        assert!(e.contains("recovery_feet_distance") && e.contains("closer"), "{e}");
        let e = err(StepperParams { alpha_x: 0.33, ..p.clone() });
        assert!(e.contains("alpha_x") && e.contains("max_reach"), "{e}");
    }
}
