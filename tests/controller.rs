//! The composed controller: determinism, refused input, the head-frame mapping.

use headsteer::{Command, Config, Controller, Scenario, State};

fn states(commands: &[Command]) -> Vec<State> {
    let mut ctl = Controller::new(Config::builtin().unwrap()).unwrap();
    commands.iter().map(|c| ctl.tick(c).clone()).collect()
}

#[test]
fn same_commands_give_bit_identical_states() {
    let scenario = Scenario::builtin("turn-on-spot").unwrap();
    let commands = scenario.commands(0.005);
    let a = states(&commands);
    let b = states(&commands);
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        // PartialEq on f64 fields: bit-identical up to the sign of zero; compare bits too.
        assert_eq!(x, y, "tick {k} differs");
        for (p, r) in x.q.iter().zip(&y.q) {
            assert_eq!(p.to_bits(), r.to_bits(), "tick {k}");
        }
    }
    assert!(a.iter().any(|s| s.steps > 0), "the run included a step");
}

#[test]
fn bad_commands_are_refused_and_the_robot_keeps_standing() {
    let mut ctl = Controller::new(Config::builtin().unwrap()).unwrap();
    let start = ctl.state().clone();
    let bad = [
        Command::new([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]),
        Command::new([0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0]),
        Command::new([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]),
        Command::new([0.0, 0.0, 0.0, 0.0, 0.0, -1e300]),
    ];
    for (k, c) in bad.iter().cycle().take(400).enumerate() {
        let s = ctl.tick(c);
        assert!(s.refused, "tick {k}");
        assert!(s.q.iter().all(|x| x.is_finite()));
    }
    let s = ctl.state();
    assert_eq!(s.refused_total, 400);
    assert_eq!(s.failures, 0);
    // Zero input for 2 s: the robot stands where it started.
    assert!((s.head.translation.vector - start.head.translation.vector).norm() < 1e-3);
    assert!((s.com - start.com).xy().norm() < 2e-3);
    assert_eq!(s.steps, 0);
    // And it still obeys good commands afterwards.
    let z0 = s.head.translation.z;
    for _ in 0..400 {
        ctl.tick(&Command::new([0.0, 0.0, -1.0, 0.0, 0.0, 0.0]));
    }
    assert!(ctl.state().head.translation.z < z0 - 0.05, "the head went down");
}

#[test]
fn the_user_sits_inside_the_head() {
    // Pitch the head down, then push forward: the head moves forward and down.
    let mut ctl = Controller::new(Config::builtin().unwrap()).unwrap();
    let p0 = ctl.state().head.translation.vector;
    for _ in 0..300 {
        ctl.tick(&Command::new([0.0, 0.0, 0.0, 0.0, 0.8, 0.0]));
    }
    let p1 = ctl.state().head.translation.vector;
    for _ in 0..300 {
        ctl.tick(&Command::new([0.6, 0.0, 0.0, 0.0, 0.0, 0.0]));
    }
    let p2 = ctl.state().head.translation.vector;
    let d = p2 - p1;
    assert!(d.x > 0.01, "forward: {d}");
    assert!(d.z < -0.2 * d.x, "and down: {d}");
    assert!((p1 - p0).norm() < 0.05);
    // Yaw left turns the head to +yaw (counter-clockwise seen from above).
    let mut ctl = Controller::new(Config::builtin().unwrap()).unwrap();
    for _ in 0..200 {
        ctl.tick(&Command::new([0.0, 0.0, 0.0, 0.0, 0.0, 0.5]));
    }
    let x = ctl.state().head.rotation * nalgebra::Vector3::x();
    assert!(x.y > 0.05, "head turned left: {x}");
}

#[test]
fn the_filter_lags_the_command() {
    // A step on the yaw axis: the filtered value lags by the minimum-jerk filter's ~0.5 s.
    let mut ctl = Controller::new(Config::builtin().unwrap()).unwrap();
    let mut half_time = None;
    for k in 1..=400 {
        let s = ctl.tick(&Command::new([0.0, 0.0, 0.0, 0.0, 0.0, 1.0]));
        if half_time.is_none() && s.filtered[5] >= 0.5 {
            half_time = Some(k as f64 * 0.005);
        }
    }
    let t = half_time.expect("filtered yaw reached half");
    assert!(t > 0.3 && t < 0.7, "half rise at {t} s");
}

/// The built-in robot whose steps are allowed no further than 0.25 m and never shortened:
/// the paper's forward step (αx 0.15, αy 0.20, plus βx·Δx_head) is just out of reach.
fn no_safe_step_config() -> Config {
    let mut config = Config::builtin().unwrap();
    config.stepping.min_step_scale = 1.0;
    config.stepping.max_reach = 0.25;
    config
}

#[test]
fn with_no_safe_step_the_robot_recovers_to_half_sitting_facing_the_head() {
    use headsteer::stepper::Phase;
    let config = no_safe_step_config();
    let (distance, limit) = (config.stepping.recovery_feet_distance, config.stepping.lean_limit);
    let mut ctl = Controller::new(config).unwrap();
    let start = ctl.state().clone();
    // Look 30° to the left and push forward until the stepper gives up on stepping.
    let mut recovering = None;
    for k in 0..4000 {
        let c = if recovering.is_some() {
            Command::ZERO
        } else if k < 300 {
            Command::new([0.0, 0.0, 0.0, 0.0, 0.0, 0.4])
        } else {
            Command::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        };
        let s = ctl.tick(&c);
        assert_eq!(s.failures, 0);
        if s.phase == Phase::Recovering && recovering.is_none() {
            recovering = Some((k, s.head.rotation.euler_angles().2));
        }
        if recovering.is_some() && s.phase == Phase::Steering {
            break;
        }
    }
    let (k, head_yaw) = recovering.expect("the stepper found no safe step and recovered");
    let s = ctl.state();
    println!(
        "recovering from tick {k}, back at {:.2} s after {} steps; feet {:?}",
        s.time, s.steps, s.feet
    );
    assert_eq!(s.phase, Phase::Steering, "the recovery was walked to its end");
    assert!(s.steps > start.steps, "it stepped");
    // Feet parallel, `recovery_feet_distance` apart, facing where the head looked.
    let (l, r) = (s.feet.left, s.feet.right);
    let apart = (l.position - r.position).xy().norm();
    assert!((apart - distance).abs() < 0.01, "feet {apart} m apart");
    assert!((l.yaw - r.yaw).abs() < 1e-6, "parallel: {} {}", l.yaw, r.yaw);
    let facing = headsteer::zmp_preview::wrap_angle(l.yaw - head_yaw);
    assert!(facing.abs() < 0.1, "facing {} rad off the head", facing);
    assert!(head_yaw > 0.2, "the head had turned left ({head_yaw})");
    // Back in half-sitting: the torso and legs as at the start, up to the turn of the waist.
    assert!((s.com.z - start.com.z).abs() < 0.01, "CoM height {} vs {}", s.com.z, start.com.z);
    let tilt = (s.base.rotation * nalgebra::Vector3::z()).z.acos();
    assert!(tilt < limit / 4.0, "waist upright ({tilt} rad)");
}
