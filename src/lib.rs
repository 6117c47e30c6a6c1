//! headsteer: steer a humanoid robot by its head (Sreenivasa, Souères, Laumond, Berthoz,
//! "Steering a humanoid robot by its head", IROS 2009).
//!
//! The root package composes the workspace crates into one deterministic [`Controller`]:
//! every 5 ms, the 6D command goes through the minimum-jerk filter ([`jerk_filter`]), the
//! stepper decides whether to stop and step ([`stepper`]), the head target is integrated in
//! the head's own frame, and the strict whole-body IK ([`wbik`]) moves the robot; steps come
//! from ZMP preview control ([`zmp_preview`]).

mod command;
mod config;
mod controller;
mod error;
pub mod live;
pub mod log;
pub mod mouse;
pub mod plot;
pub mod replay;
pub mod scenario;
pub mod sim;

pub use command::{AXES, Command};
pub use config::{Config, ControllerSettings};
pub use controller::{Controller, State};
pub use error::ControllerError;
pub use log::{LogError, LogSettings, Logger, RunInfo, SimSample};
pub use scenario::{Recorder, Scenario, Summary};
pub use sim::{
    Camera, Observation, Simulation, SimulationError, SimulationSettings, StabilizerSettings,
    Trajectory, run_rapier, run_rapier_logged, run_rapier_with, scenario_scene,
    scenario_scene_name, scene_by_name,
};

pub use jerk_filter;
pub use sim_rapier;
pub use stepper;
pub use wbik;
pub use zmp_preview;

/// Runs a scenario in the kinematic world (the robot follows the controller exactly),
/// calling `progress` with the fraction done.
pub fn run_kinematic(
    config: Config,
    scenario: &Scenario,
    mut progress: impl FnMut(f64),
) -> Result<(Summary, Controller), ControllerError> {
    let mut ctl = Controller::new(config)?;
    let commands = scenario.commands(ctl.config().controller.dt);
    let mut rec = Recorder::new(&ctl, &scenario.name, "kinematic");
    let n = commands.len().max(1);
    for (i, c) in commands.iter().enumerate() {
        rec.visit(ctl.tick(c));
        if i % 200 == 0 {
            progress(i as f64 / n as f64);
        }
    }
    progress(1.0);
    Ok((rec.summary().clone(), ctl))
}

/// Runs a scenario in the kinematic world like [`run_kinematic`], recording it into the MCAP
/// file `log` (see [`log`]); the file is complete when this returns `Ok`.
pub fn run_kinematic_logged(
    config: Config,
    scenario: &Scenario,
    log: &std::path::Path,
    settings: LogSettings,
    mut progress: impl FnMut(f64),
) -> Result<(Summary, Controller), LogError> {
    let mut ctl = Controller::new(config)?;
    let commands = scenario.commands(ctl.config().controller.dt);
    let mut rec = Recorder::new(&ctl, &scenario.name, "kinematic");
    let run = RunInfo::new(&scenario.name, &scenario.description, "kinematic");
    let mut logger = Logger::create(log, &ctl, &run, settings)?;
    let n = commands.len().max(1);
    for (i, c) in commands.iter().enumerate() {
        rec.visit(ctl.tick(c));
        logger.log_tick(c, &ctl, None)?;
        if i % 200 == 0 {
            progress(i as f64 / n as f64);
        }
    }
    logger.finish()?;
    progress(1.0);
    Ok((rec.summary().clone(), ctl))
}
