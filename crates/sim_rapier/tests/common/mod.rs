//! Shared set-up of the integration tests: the built-in hrp2c in half-sitting.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::PathBuf;

use nalgebra::{Isometry3, Vector3};
use sim_rapier::{Measurement, Scene, SimSettings, Urdf, World};

/// The built-in model's URDF file (`models/hrp2c/hrp2c.urdf`).
pub fn urdf_path() -> PathBuf {
    wbik::builtin::hrp2c().expect("built-in model").config.urdf
}

/// Half-sitting joint angles (rad, by name) and the base pose that puts the soles on z = 0,
/// both from wbik (its own URDF loader and forward kinematics: an independent source).
pub fn half_sitting() -> (BTreeMap<String, f64>, Isometry3<f64>) {
    let robot = wbik::builtin::hrp2c().expect("built-in model");
    let (base, _q) = robot.config.half_sitting(&robot.model).expect("half-sitting");
    let q =
        robot.config.half_sitting_deg.iter().map(|(k, v)| (k.clone(), v.to_radians())).collect();
    (q, base)
}

/// The hrp2c standing in half-sitting.
pub fn world(settings: SimSettings, scene: &Scene) -> World {
    let (q, base) = half_sitting();
    World::new(Urdf::File(&urdf_path()), settings, &q, &base, scene).expect("world builds")
}

/// Minimum-jerk blend from 0 to 1 over `t` in [0, 1].
pub fn blend(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
}

/// Tilt of the base's z axis from the vertical, rad.
pub fn tilt(m: &Measurement) -> f64 {
    (m.base_pose.rotation * Vector3::z()).z.clamp(-1.0, 1.0).acos()
}

/// Phases of the scripted weight shift onto the left foot and lift of the right one, s.
pub const SHIFT: f64 = 1.5;
pub const SETTLE: f64 = 0.5;
pub const LIFT: f64 = 0.4;
pub const HOLD: f64 = 0.8;

/// Leg length, hip to ankle in half-sitting (0.3 cos 26° + 0.3 cos 24°), m.
const LEG: f64 = 0.543_745;

/// The scripted command at time `t`: shift the pelvis `shift` m to the left with hip and ankle
/// roll on both legs (a parallelogram: the feet stay flat and the torso upright), then raise
/// the right foot `lift` m by bending its knee (hip and ankle pitch take half each, so the
/// foot stays flat), hold, and so on.
pub fn shift_and_lift(world: &World, q0: &[f64], t: f64, shift: f64, lift: f64) -> Vec<f64> {
    let mut c = q0.to_vec();
    let j = |n: &str| world.joint_index(n).expect("joint");
    let roll = (shift / LEG).asin() * blend(t / SHIFT);
    for side in ["RLEG", "LLEG"] {
        c[j(&format!("{side}_JOINT1"))] -= roll;
        c[j(&format!("{side}_JOINT5"))] += roll;
    }
    let knee0 = q0[j("RLEG_JOINT3")];
    // Hip–ankle distance 0.6 cos(knee/2) for equal thigh and shin.
    let knee1 = 2.0 * ((LEG - lift) / 0.6).acos();
    let s = blend((t - SHIFT - SETTLE) / LIFT);
    let dk = (knee1 - knee0) * s;
    c[j("RLEG_JOINT2")] -= dk / 2.0;
    c[j("RLEG_JOINT3")] += dk;
    c[j("RLEG_JOINT4")] -= dk / 2.0;
    c
}
