//! The deterministic core of headsteer: the controller of Sreenivasa, Souères, Laumond and
//! Berthoz, "Steering a humanoid robot by its head" (IROS 2009), and the loop that runs it.
//!
//! - [`Controller`]: every 5 ms the 6D command ([`Command`]) goes through the minimum-jerk
//!   filter ([`jerk_filter`]), the stepper decides whether to stop and step ([`stepper`]),
//!   the head target is integrated in the head's own frame, the strict whole-body IK
//!   ([`wbik`]) moves the robot, and steps come from ZMP preview control ([`zmp_preview`]).
//!   Each tick leaves a [`State`] with its typed [`Event`]s.
//! - [`Runner`]: the one loop. It ticks the controller, the [stabilizer](Stabilizer) and a
//!   [`Plant`] (the [`Kinematic`] world here; the Rapier world in the `simulation` crate) and
//!   hands every [`Tick`] to [`Observer`]s: the pass marks ([`Recorder`]), run logs, live
//!   publishers.
//! - [`Scenario`]: the paper's scenarios as input scripts; [`random`]: the soak's random user.
//!
//! Nothing here reads a clock, starts a thread or does I/O: the same config and commands give
//! bit-identical states. Frames: world z up, x forward; SI units, radians.

mod command;
mod config;
mod controller;
mod error;
pub mod fit;
pub mod marks;
pub mod operator;
mod plant;
pub mod random;
mod recorder;
pub mod robot_init;
mod runner;
mod scenario;
mod stabilizer;
mod state;
mod time;

pub use command::{AXES, Command, CommandError};
pub use config::{Config, ControllerSettings, ControllerSettingsBuilder};
pub use controller::Controller;
pub use error::ControllerError;
pub use marks::PassMark;
pub use operator::{Goal, Operator};
pub use plant::{CameraImage, Fall, KINEMATIC, Kinematic, Observation, Plant};
pub use recorder::{Recorder, Summary};
pub use runner::{FnObserver, Observer, ObserverError, RunError, Runner, Tick};
pub use scenario::Scenario;
pub use stabilizer::{Stabilizer, StabilizerSettings, StabilizerSettingsBuilder};
pub use state::{Event, State, StepFailure};
pub use time::tick_time;

pub use jerk_filter;
pub use stepper;
pub use wbik;
pub use zmp_preview;

/// Runs `scenario` with the robot of `config` in the kinematic world (the robot follows the
/// controller exactly) and returns its pass marks.
pub fn run_kinematic(config: Config, scenario: &Scenario) -> Result<Summary, ControllerError> {
    let mut runner = Runner::new(Controller::new(config)?, Kinematic);
    runner.run_scenario(scenario, &mut []).map_err(|e| match e {
        RunError::Plant(e) => e,
        RunError::Observer(e) => ControllerError::Scenario(e.to_string()),
    })
}
