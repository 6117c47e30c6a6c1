//! The controller in the loop of the Rapier world ([`sim_rapier`]): the robot a scenario, a
//! soak or the Python module runs against.
//!
//! Every 5 ms tick the one loop of the `controller` crate ([`controller::Runner`]) runs the
//! controller on the user's command, a small stabilizer (ankle damping and foot force
//! difference control from the feet's force sensors, as on HRP-2) offsets the leg joints,
//! the joint positions go to the world **by name** ([`RapierPlant`]), and the world steps
//! one control period; the measured state comes back as a [`controller::Observation`]:
//! joints, an IMU-like base pose, the ground forces and centres of pressure of the feet, the
//! support polygon of the feet actually in contact, the measured CoP's margin inside it,
//! falls, and whether the scenario's object is in the head camera's view.
//!
//! - [`Simulation`]: that loop with the accessors a test or a notebook wants.
//! - [`Trajectory`]: a measured run as columns (an observer).
//! - [`scene_by_name`], [`scenario_scene`]: the scenarios' preset scenes.
//! - [`soak`]: seeded random steering sessions with shoves.
//! - [`session`]: one such session as one flat record, for parameter sweeps.
//!
//! Frames and units: world z up, x forward, SI, radians; the ground is z = 0. Deterministic:
//! the same config, scene and commands give bit-identical trajectories.

mod plant;
mod scenes;
pub mod session;
mod simulation;
pub mod soak;
mod trajectory;

pub use plant::{Camera, ImageSettings, RapierPlant, SimulationError, WORLD};
pub use scenes::{
    check_scene_name, scenario_scene, scenario_scene_name, scene_by_name, scene_scale,
};
pub use simulation::{Simulation, SimulationSettings, SimulationSettingsBuilder};
pub use trajectory::Trajectory;

pub use controller;
pub use sim_rapier;
