//! The paper's three scenarios in the kinematic world (the robot follows the controller's
//! configuration exactly), judged by the pass marks of issue 6.

use headsteer::{Config, Scenario, Summary, run_kinematic};

fn run(name: &str) -> Summary {
    let scenario = Scenario::builtin(name).unwrap();
    let summary = run_kinematic(Config::builtin().unwrap(), &scenario).unwrap();
    println!("{summary:#?}");
    summary
}

/// Checks every scenario must pass: balance, limits, feet.
fn common(s: &Summary) {
    // The ZMP of the CoM motion stays inside the support polygon with a margin (HRP-2's soles
    // are 0.14 m wide: 2 cm is well inside).
    assert!(
        s.min_zmp_margin_m > 0.02,
        "ZMP margin {} at {} s",
        s.min_zmp_margin_m,
        s.min_zmp_margin_time_s
    );
    assert!(!s.fell);
    assert_eq!(s.joint_limit_violations, 0);
    assert_eq!(s.feet_collisions, 0);
    assert!(s.max_support_slip_m < 1e-6, "a supporting foot slid {} m", s.max_support_slip_m);
    assert_eq!(s.failures, 0);
    assert_eq!(s.refused_commands, 0);
    // The run judged itself by the same marks (controller::marks).
    assert!(s.passed, "{:#?}", s.pass_marks);
    assert!(s.pass_marks.len() >= 2 && s.fall_reason.is_none() && s.no_contact_ticks == 0);
}

#[test]
fn turn_on_spot() {
    let s = run("turn-on-spot");
    common(&s);
    let turned = s.turned_rad.to_degrees();
    assert!((turned - 360.0).abs() <= 10.0, "turned {turned}°");
    assert!(s.steps <= 11, "{} steps (HRP-2 needed 11)", s.steps);
    assert!(s.base_displacement_m < 0.25, "on the spot: moved {} m", s.base_displacement_m);
}

#[test]
fn find_hidden_object() {
    let s = run("find-hidden-object");
    common(&s);
    assert!(s.base_displacement_m >= 1.5, "walked {} m", s.base_displacement_m);
    let turned = s.turned_rad.to_degrees();
    assert!((turned - 180.0).abs() <= 20.0, "turned {turned}°");
}

#[test]
fn look_under_table() {
    let s = run("look-under-table");
    common(&s);
    assert!(s.com_height_drop_m >= 0.12, "CoM dropped {} m", s.com_height_drop_m);
}
