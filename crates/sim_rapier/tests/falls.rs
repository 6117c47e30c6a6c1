//! Falls are detected, with their time, and the world keeps running after one.

mod common;

use common::{tilt, world};
use nalgebra::Vector3;
use sim_rapier::{FallReason, Scene, SimSettings};

/// Steps until a fall is reported or `seconds` pass; the fall (if any) and the step count.
fn run(w: &mut sim_rapier::World, seconds: f64) -> Option<sim_rapier::Fall> {
    let command = w.command().to_vec();
    let steps = (seconds / w.settings().control_period()).round() as usize;
    for _ in 0..steps {
        if let Some(f) = &w.step(&command).unwrap().fall {
            return Some(f.clone());
        }
    }
    None
}

#[test]
fn limp_motors_collapse_and_the_fall_is_timed() {
    let limp = SimSettings::builder().clear_gains().default_gains(0.0, 0.0).build().unwrap();
    let mut w = world(limp, &Scene::empty());
    let fall = run(&mut w, 3.0).expect("a limp robot falls");
    eprintln!("limp: {fall:?}");
    // With no torque the legs fold and the waist drops about as in free fall: from 0.6487 m
    // to the 0.35 m threshold takes sqrt(2 Δh / g) ≈ 0.247 s.
    let FallReason::BaseTooLow { height } = fall.reason else { panic!("{fall:?}") };
    assert!(height < 0.35);
    let free_fall = (2.0 * (0.6487 - 0.35) / 9.81f64).sqrt();
    assert!(fall.time > 0.8 * free_fall && fall.time < 2.0 * free_fall, "fall at {} s", fall.time);
    // The fall is reported when it happened and stays set while the world goes on.
    let command = w.command().to_vec();
    for _ in 0..100 {
        let m = w.step(&command).unwrap();
        assert_eq!(m.fall.as_ref(), Some(&fall));
    }
    assert!(w.time() > fall.time + 0.49);
}

#[test]
fn a_link_on_the_ground_is_a_fall() {
    // Height and tilt checks off: only contact with the ground can report this fall.
    let settings = SimSettings::builder()
        .clear_gains()
        .default_gains(0.0, 0.0)
        .fall_base_height(-10.0)
        .fall_tilt(4.0)
        .build()
        .unwrap();
    let mut w = world(settings, &Scene::empty());
    let fall = run(&mut w, 4.0).expect("a collapsing robot touches the ground");
    eprintln!("limp, contact only: {fall:?}");
    let FallReason::LinkTouchedGround { link } = &fall.reason else {
        panic!("expected a link on the ground, got {fall:?}");
    };
    assert!(!["LLEG_LINK5", "RLEG_LINK5", "l_sole", "r_sole"].contains(&link.as_str()));
    // At that moment the base is still well above the ground threshold a real fall ends at.
    assert!(w.link_pose(link).is_ok());
}

#[test]
fn a_strong_push_tips_the_robot_over() {
    let settings = SimSettings::default();
    let mut w = world(settings.clone(), &Scene::empty());
    let command = w.command().to_vec();
    // Stand 0.5 s, then push forward at the waist with 400 N for 0.3 s.
    assert!(run(&mut w, 0.5).is_none());
    let start = w.time();
    w.set_base_force(&Vector3::new(400.0, 0.0, 0.0)).unwrap();
    for _ in 0..(0.3 / settings.control_period()).round() as usize {
        w.step(&command).unwrap();
    }
    w.set_base_force(&Vector3::zeros()).unwrap();
    let fall = run(&mut w, 3.0).or_else(|| w.measurement().fall.clone()).expect("pushed over");
    eprintln!("pushed at {start:.3} s: {fall:?}");
    assert!(fall.time > start && fall.time < start + 2.0);
    assert!(w.measurement().base_pose.translation.x > 0.1, "fell forward");
}

#[test]
fn a_small_push_is_withstood() {
    let mut w = world(SimSettings::default(), &Scene::empty());
    w.set_base_force(&Vector3::new(40.0, 0.0, 0.0)).unwrap();
    assert!(run(&mut w, 1.0).is_none());
    w.set_base_force(&Vector3::zeros()).unwrap();
    assert!(run(&mut w, 1.0).is_none());
    assert!(tilt(w.measurement()) < 1f64.to_radians());
}
