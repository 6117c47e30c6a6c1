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
