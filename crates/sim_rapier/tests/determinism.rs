//! The same run twice gives bit-identical measurements.

mod common;

use common::{shift_and_lift, world};
use nalgebra::Vector3;
use sim_rapier::{Measurement, Scene, SimSettings};

/// A busy run: weight shift and foot lift, a push, contacts changing, the under-table props.
fn run() -> Vec<Measurement> {
    let settings = SimSettings::default();
    let mut w = world(settings.clone(), &Scene::under_table());
    let q0 = w.measurement().q.clone();
    let mut out = Vec::new();
    for k in 0..(3.5 / settings.control_period()).round() as usize {
        let t = k as f64 * settings.control_period();
        if k == 100 {
            w.set_base_force(&Vector3::new(15.0, 5.0, 0.0)).unwrap();
        }
        let command = shift_and_lift(&w, &q0, t, 0.1, 0.04);
        out.push(w.step(&command).unwrap().clone());
    }
    out
}

#[test]
fn two_runs_are_bit_identical() {
    let (a, b) = (run(), run());
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        // Exact f64 equality, field by field (`Measurement: PartialEq`).
        assert!(x == y, "measurements differ at step {i}: {x:?} vs {y:?}");
    }
    // The run did something: the robot moved and a foot left the ground.
    let first = &a[0];
    let last = a.last().unwrap();
    assert!((last.base_pose.translation.vector - first.base_pose.translation.vector).norm() > 0.01);
    assert!(a.iter().any(|m| !m.feet[sim_rapier::Foot::Right].in_contact));
}

#[test]
fn worlds_can_move_between_threads() {
    fn send<T: Send>() {}
    send::<sim_rapier::World>();
    // Two worlds on two threads at once give the same result as one alone.
    let handles: Vec<_> = (0..2).map(|_| std::thread::spawn(run)).collect();
    let results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert!(results[0] == results[1]);
}
