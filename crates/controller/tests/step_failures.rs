//! A step the IK cannot make is a counted failure that triggers a recovery, never a silent
//! jump (issue 16, item 5): here the hip yaw joints are held to ±4° by `[ik_limits]` set
//! after the load check (as a program editing the config could), so the rotation steps of
//! the turn cannot turn the feet, and the landings miss their footsteps' yaw.

use controller::{Command, Config, Controller, ControllerError, Event, Scenario, StepFailure};
use stepper::{PlanKind, Trigger};
use wbik::IkLimitDeg;

fn hrp2c_config(ik_limits: &str) -> Result<Config, ControllerError> {
    let text =
        wbik::builtin::HRP2C_CONFIG.replace("[ik_limits]", &format!("[ik_limits]\n{ik_limits}"));
    let mut config = wbik::RobotConfig::from_toml_str(&text, None)?;
    config.urdf = wbik::builtin::hrp2c()?.config.urdf;
    Config::from_robot(wbik::Robot::from_parts(wbik::builtin::HRP2C_URDF, config)?)
}

const HIP_YAW_4: &str = "LLEG_JOINT0 = { lower = -4.0, upper = 4.0 }\n\
                         RLEG_JOINT0 = { lower = -4.0, upper = 4.0 }\n";

/// Every event of the turn-on-spot scenario with the tick it came on, and the ticks where the
/// CoM moved more than 5 mm (1 m/s).
fn turn(config: Config) -> (Vec<(u64, Event)>, Vec<u64>, Controller) {
    let mut ctl = Controller::new(config).unwrap();
    let commands: Vec<Command> =
        Scenario::builtin("turn-on-spot").unwrap().commands(ctl.config().controller.dt);
    let (mut events, mut jumps) = (Vec::new(), Vec::new());
    let mut last_com = ctl.state().com;
    for c in &commands {
        let s = ctl.tick(c);
        events.extend(s.events.iter().map(|e| (s.tick, e.clone())));
        if (s.com - last_com).norm() > 5e-3 {
            jumps.push(s.tick);
        }
        last_com = s.com;
    }
    (events, jumps, ctl)
}

#[test]
fn the_load_check_reads_the_ik_limits_of_the_hip_yaw() {
    let e = hrp2c_config(HIP_YAW_4).unwrap_err().to_string();
    assert!(e.contains("max_step_yaw_deg") && e.contains("±4.0°"), "{e}");
    // 20° each way allows the default 40° steps.
    hrp2c_config("LLEG_JOINT0 = { lower = -20.0, upper = 20.0 }\n").unwrap();
}

#[test]
fn a_turn_whose_feet_cannot_turn_fails_its_steps_and_recovers() {
    let mut config = hrp2c_config("").unwrap();
    for joint in ["LLEG_JOINT0", "RLEG_JOINT0"] {
        let limit = IkLimitDeg { lower: Some(-4.0), upper: Some(4.0) };
        config.robot.config.ik_limits_deg.insert(joint.into(), limit);
    }
    let (events, jumps, ctl) = turn(config);
    let failed: Vec<(u64, StepFailure)> = events
        .iter()
        .filter_map(|(t, e)| match e {
            Event::StepFailed(f) => Some((*t, *f)),
            _ => None,
        })
        .collect();
    assert!(!failed.is_empty(), "no step failed");
    let first = failed[0].0;
    // The IK turns the swing foot with the other leg joints and the body: its planned motion
    // leaves the support polygon, then the feet slide. Each is reported, before any jump.
    assert!(
        failed
            .iter()
            .any(|(_, f)| matches!(f, StepFailure::ZmpOutside { margin_m } if *margin_m < 0.0))
    );
    assert!(failed.iter().any(
        |(_, f)| matches!(f, StepFailure::SupportSlipped { distance_m, .. } if *distance_m > 0.005)
    ));
    assert!(!jumps.is_empty() && jumps[0] > first, "a jump before any failure: {jumps:?}");
    assert_eq!(ctl.state().failures, failed.len() as u64, "each failure counted");
    // The recovery comes after it: triggered by the failure, walked as a recovery plan.
    let after = |pred: &dyn Fn(&Event) -> bool| events.iter().find(|(t, e)| *t >= first && pred(e));
    let trigger =
        after(&|e| matches!(e, Event::StepTriggered(Trigger::Failure))).expect("no trigger");
    let recovery = after(&|e| matches!(e, Event::StepPlanned { kind: PlanKind::Recovery, .. }))
        .expect("no recovery plan");
    assert!(trigger.0 < recovery.0);
    // No rotation step is planned between the failure and the recovery.
    let rotations = events
        .iter()
        .filter(|(t, e)| *t > first && *t < recovery.0 && matches!(e, Event::StepPlanned { .. }));
    assert_eq!(rotations.count(), 0);
    // The robot ends standing: feet down, its state finite.
    let s = ctl.state();
    assert!(s.q.iter().all(|q| q.is_finite()) && s.com.iter().all(|c| c.is_finite()));
    assert!(s.feet.left.position.z.abs() < 1e-6 && s.feet.right.position.z.abs() < 1e-6);
}

#[test]
fn the_same_turn_with_the_hips_free_fails_nothing() {
    let (events, jumps, ctl) = turn(hrp2c_config("").unwrap());
    assert!(jumps.is_empty(), "{jumps:?}");
    assert!(!events.iter().any(|(_, e)| matches!(e, Event::StepFailed(_))));
    assert!(!events.iter().any(|(_, e)| matches!(e, Event::StepTriggered(Trigger::Failure))));
    assert_eq!(ctl.state().failures, 0);
    assert!(ctl.state().steps >= 8, "it turned: {} steps", ctl.state().steps);
}
