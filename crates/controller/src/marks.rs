//! The pass marks a run is judged by, from its [`crate::Summary`]: the paper's three
//! scenarios' goals (Sreenivasa et al. 2009, Sec. VI) and, for every run, standing.
//!
//! Lengths scale with the robot: a mark of `x` m for the paper's HRP-2 class (the built-in
//! hrp2c, CoM 0.816 m up in half-sitting) is `x · com_height / 0.816` for another robot. A
//! mark is never met by a robot that fell.

use serde::Serialize;
use zmp_preview::{Feet, Foot, FootPose, Footstep, SupportPhase, wrap_angle};

/// hrp2c's CoM height in half-sitting, m: the scale of the length marks (tested against the
/// built-in model).
pub const HRP2C_COM_HEIGHT_M: f64 = 0.816_447_942_754_567_7;

/// The smallest margin of the measured centre of pressure inside the support polygon, m.
pub const COP_MARGIN_M: f64 = 0.01;

/// One mark: what was measured, the goal in words, and whether it was met.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassMark {
    /// Short name: `no_fall`, `cop_margin_m`, `feet_on_ground`, `landing_error_m`,
    /// `support_slip_m`, `turned_deg`, `steps`, `walked_m`, `object_seen`, `com_drop_m`.
    pub name: &'static str,
    /// The run's value (booleans as 0 or 1).
    pub value: f64,
    /// The goal, e.g. `360 ± 10`, `>= 1.5`.
    pub goal: String,
    /// Met (and the robot did not fall).
    pub passed: bool,
}

/// What the marks are computed from (fields of [`crate::Summary`]).
pub(crate) struct Judged<'a> {
    pub scenario: &'a str,
    pub measured: bool,
    pub fell: bool,
    pub com_height_start_m: f64,
    pub steps: usize,
    pub turned_deg: f64,
    pub walked_m: f64,
    pub com_drop_m: f64,
    pub min_cop_margin_m: Option<f64>,
    pub no_contact_ticks: u64,
    pub max_landing_error_m: Option<f64>,
    pub max_support_slip_m: f64,
    pub object_visible: Option<bool>,
}

/// The largest miss of a landing sole from its planned step, m (measured worlds).
pub const LANDING_ERROR_M: f64 = 0.02;
/// The largest slip of a supporting sole between two ticks, m (measured worlds).
pub const SUPPORT_SLIP_M: f64 = 0.005;

/// How far a landed sole is from its planned step, measured from the support sole (so that
/// a measured robot's slow drift from the controller's frame is no miss): the horizontal
/// distance (m) and the yaw error (rad, wrapped) of `soles`' `step.foot` relative to the
/// other sole, against `step` relative to `planned_support`, the controller's support sole.
pub fn landing_error(soles: &Feet, planned_support: &FootPose, step: &Footstep) -> (f64, f64) {
    let support = soles.get(step.foot.other());
    let landed = soles.get(step.foot);
    let off = (landed.position - support.position) - (step.position - planned_support.position);
    let yaw = (landed.yaw - support.yaw) - (step.yaw - planned_support.yaw);
    (off.xy().norm(), wrap_angle(yaw))
}

/// How far each supporting sole moved between two readings (m; 0 for a foot that does not
/// support): both in double support, the stance foot in single support (of either reading).
pub fn support_slip(
    now: &Feet,
    before: &Feet,
    support: SupportPhase,
    was: SupportPhase,
) -> [f64; 2] {
    let moved = |f: Foot| (now.get(f).position - before.get(f).position).norm();
    match (support, was) {
        (SupportPhase::DoubleSupport, SupportPhase::DoubleSupport) => Foot::ALL.map(moved),
        (SupportPhase::SingleSupport { support: f }, _)
        | (_, SupportPhase::SingleSupport { support: f }) => {
            Foot::ALL.map(|g| if g == f { moved(g) } else { 0.0 })
        }
    }
}

/// The marks of a run of scenario `j.scenario` (the generic ones only for a scenario that is
/// not one of the paper's).
pub(crate) fn pass_marks(j: &Judged<'_>) -> Vec<PassMark> {
    let scale = j.com_height_start_m / HRP2C_COM_HEIGHT_M;
    let mut marks = Vec::new();
    let mut mark = |name, value: f64, goal: String, ok: bool| {
        marks.push(PassMark { name, value, goal, passed: ok && !j.fell });
    };
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    mark("no_fall", flag(!j.fell), "1".into(), true);
    if j.measured {
        let cop = j.min_cop_margin_m.unwrap_or(f64::NEG_INFINITY);
        mark("cop_margin_m", cop, format!(">= {COP_MARGIN_M}"), cop >= COP_MARGIN_M);
        let n = j.no_contact_ticks as f64;
        mark("feet_on_ground", n, "0 ticks without a foot down".into(), j.no_contact_ticks == 0);
        // The plan was walked: steps landed where planned, supporting feet did not slide.
        let miss = j.max_landing_error_m.unwrap_or(0.0);
        mark("landing_error_m", miss, format!("<= {LANDING_ERROR_M}"), miss <= LANDING_ERROR_M);
        let slip = j.max_support_slip_m;
        mark("support_slip_m", slip, format!("<= {SUPPORT_SLIP_M}"), slip <= SUPPORT_SLIP_M);
    }
    let seen = |mark: &mut dyn FnMut(&'static str, f64, String, bool)| {
        if j.measured {
            let v = j.object_visible == Some(true);
            mark("object_seen", flag(v), "1".into(), v);
        }
    };
    match j.scenario {
        "turn-on-spot" => {
            let t = j.turned_deg;
            mark("turned_deg", t, "360 ± 10".into(), (t - 360.0).abs() <= 10.0);
            mark("steps", j.steps as f64, "<= 11 (HRP-2 needed 11)".into(), j.steps <= 11);
        }
        "find-hidden-object" => {
            let goal = 1.5 * scale;
            mark("walked_m", j.walked_m, format!(">= {goal:.3}"), j.walked_m >= goal);
            let t = j.turned_deg;
            mark("turned_deg", t, "180 ± 20".into(), (t - 180.0).abs() <= 20.0);
            seen(&mut mark);
        }
        "look-under-table" => {
            let goal = 0.12 * scale;
            mark("com_drop_m", j.com_drop_m, format!(">= {goal:.3}"), j.com_drop_m >= goal);
            seen(&mut mark);
        }
        _ => {}
    }
    marks
}

#[cfg(test)]
mod tests {
    use super::*;

    fn judged(scenario: &str) -> Judged<'_> {
        Judged {
            scenario,
            measured: true,
            fell: false,
            com_height_start_m: HRP2C_COM_HEIGHT_M,
            steps: 11,
            turned_deg: if scenario == "find-hidden-object" { 170.0 } else { 365.0 },
            walked_m: 1.6,
            com_drop_m: 0.13,
            min_cop_margin_m: Some(0.02),
            no_contact_ticks: 0,
            max_landing_error_m: Some(0.01),
            max_support_slip_m: 0.001,
            object_visible: Some(true),
        }
    }

    fn names(m: &[PassMark]) -> Vec<&str> {
        m.iter().map(|k| k.name).collect()
    }

    #[test]
    fn the_scale_is_the_built_in_robots_com_height() {
        let c = crate::Config::builtin().unwrap();
        let (base, q) = c.robot.config.half_sitting(&c.robot.model).unwrap();
        let mut data = wbik::Data::new(&c.robot.model);
        c.robot.model.forward_kinematics(&mut data, &base, &q).unwrap();
        assert!((data.com().z - HRP2C_COM_HEIGHT_M).abs() < 1e-12, "{}", data.com().z);
    }

    #[test]
    fn each_scenario_has_its_marks_and_a_fall_fails_them_all() {
        let m = pass_marks(&judged("turn-on-spot"));
        assert_eq!(
            names(&m),
            [
                "no_fall",
                "cop_margin_m",
                "feet_on_ground",
                "landing_error_m",
                "support_slip_m",
                "turned_deg",
                "steps"
            ]
        );
        assert!(m.iter().all(|k| k.passed));
        let m = pass_marks(&judged("find-hidden-object"));
        assert_eq!(names(&m)[5..], ["walked_m", "turned_deg", "object_seen"]);
        let m = pass_marks(&Judged { fell: true, ..judged("look-under-table") });
        assert_eq!(names(&m)[5..], ["com_drop_m", "object_seen"]);
        assert!(m.iter().all(|k| !k.passed), "a fall meets no mark: {m:?}");
        // The kinematic world measures no CoP and sees nothing.
        let m = pass_marks(&Judged { measured: false, ..judged("look-under-table") });
        assert_eq!(names(&m), ["no_fall", "com_drop_m"]);
        assert_eq!(
            names(&pass_marks(&judged("my-script"))),
            ["no_fall", "cop_margin_m", "feet_on_ground", "landing_error_m", "support_slip_m"]
        );
    }

    #[test]
    fn marks_fail_at_their_bounds() {
        let fails = |j: Judged<'_>, name: &str| {
            let m = pass_marks(&j);
            let k = m.iter().find(|k| k.name == name).unwrap();
            !k.passed && m.iter().filter(|k| !k.passed).count() == 1
        };
        assert!(fails(Judged { steps: 12, ..judged("turn-on-spot") }, "steps"));
        assert!(fails(Judged { turned_deg: 349.9, ..judged("turn-on-spot") }, "turned_deg"));
        assert!(fails(Judged { turned_deg: 201.0, ..judged("find-hidden-object") }, "turned_deg"));
        assert!(fails(Judged { walked_m: 1.49, ..judged("find-hidden-object") }, "walked_m"));
        assert!(fails(
            Judged { object_visible: Some(false), ..judged("find-hidden-object") },
            "object_seen"
        ));
        assert!(fails(Judged { com_drop_m: 0.119, ..judged("look-under-table") }, "com_drop_m"));
        assert!(fails(Judged { min_cop_margin_m: Some(0.0099), ..judged("x") }, "cop_margin_m"));
        assert!(fails(Judged { min_cop_margin_m: None, ..judged("x") }, "cop_margin_m"));
        assert!(fails(Judged { no_contact_ticks: 1, ..judged("x") }, "feet_on_ground"));
        assert!(fails(
            Judged { max_landing_error_m: Some(0.021), ..judged("x") },
            "landing_error_m"
        ));
        assert!(fails(Judged { max_support_slip_m: 0.0051, ..judged("x") }, "support_slip_m"));
        // Lengths scale with the robot: a robot half as tall needs half the crouch.
        let small = Judged {
            com_height_start_m: HRP2C_COM_HEIGHT_M / 2.0,
            com_drop_m: 0.061,
            ..judged("look-under-table")
        };
        assert!(pass_marks(&small).iter().all(|k| k.passed));
        assert!(fails(Judged { com_drop_m: 0.059, ..small }, "com_drop_m"));
    }
}
