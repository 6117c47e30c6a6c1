//! headsteer: steer a humanoid robot by its head (Sreenivasa, Souères, Laumond, Berthoz,
//! "Steering a humanoid robot by its head", IROS 2009).
//!
//! The root package is the application: the command line and the demo (`src/main.rs`), live
//! steering over iceoryx2 ([`live`], [`mouse`]), deterministic replay ([`replay`]) and the
//! paper's figures ([`plot`]). The deterministic core lives in the `controller` crate (the
//! controller, its one loop, scenarios and pass marks), the Rapier loop in `simulation`, the
//! run logs in `runlog`; everything they export is re-exported here, so
//! `headsteer::Controller`, `headsteer::Simulation` or `headsteer::log::LogFile` keep working.

pub mod live;
pub use runlog::meshes;
pub mod mouse;
pub mod offload;
pub mod plot;
pub mod replay;
mod run;
pub mod web;
pub mod words;

pub use run::{
    OPERATOR_MAX_TIME, RunFailure, RunOptions, World, prop_boxes, run_scenario, run_scenario_camera,
};

pub use controller::{
    AXES, Command, CommandError, Config, Controller, ControllerError, ControllerSettings, Event,
    Fall, FnObserver, Goal, KINEMATIC, Kinematic, Observation, Observer, ObserverError, Operator,
    PassMark, Plant, Recorder, RunError, Runner, Scenario, Stabilizer, StabilizerSettings, State,
    Summary, Tick, random, run_kinematic,
};
pub use runlog::{LogError, LogSettings, Logger, RunInfo};
pub use simulation::{
    Camera, ImageSettings, RapierPlant, Simulation, SimulationError, SimulationSettings,
    Trajectory, scenario_scene, scenario_scene_name, scene_by_name,
};

/// The run logs (the `runlog` crate).
pub use runlog as log;
/// The Rapier loop, its scenes and the soak (the `simulation` crate).
pub use simulation as sim;

pub use controller::robot_init;
pub use jerk_filter;
pub use sim_rapier;
pub use stepper;
pub use urdf_load;
pub use wbik;
pub use zmp_preview;
