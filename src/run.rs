//! A scenario run from the command line: the one loop in the chosen world, with the pass
//! marks, an optional MCAP log and a progress callback.

use std::path::Path;

use controller::{
    Config, Controller, FnObserver, Kinematic, Observer, Operator, Plant, RunError, Runner,
    Scenario, Summary, Tick,
};
use runlog::{LogError, LogSettings, Logger, PropBox, RunInfo};
use sim_rapier::Scene;
use simulation::{
    ImageSettings, Simulation, SimulationError, SimulationSettings, scenario_scene,
    scenario_scene_name,
};

/// The world a run drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum World {
    /// The robot follows the controller's configuration exactly.
    Kinematic,
    /// A Rapier multibody driven by joint names, with the stabilizer (crates/sim_rapier).
    Rapier,
}

impl World {
    /// `kinematic` or `rapier` (the name in logs and reports).
    pub fn name(self) -> &'static str {
        match self {
            World::Kinematic => controller::KINEMATIC,
            World::Rapier => simulation::WORLD,
        }
    }
}

/// Why a scenario run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunFailure {
    /// The controller, the world or their settings.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// Writing the log.
    #[error(transparent)]
    Log(#[from] LogError),
}

impl From<controller::ControllerError> for RunFailure {
    fn from(e: controller::ControllerError) -> Self {
        RunFailure::Simulation(e.into())
    }
}

/// Runs `scenario` with the robot of `config` in `world` (the Rapier world in the scenario's
/// scene), judged by its pass marks; records it into the MCAP file `log` if given (complete
/// when this returns `Ok`); calls `progress` with the fraction done.
pub fn run_scenario(
    config: Config,
    scenario: &Scenario,
    world: World,
    log: Option<&Path>,
    progress: impl FnMut(f64),
) -> Result<Summary, RunFailure> {
    let options = RunOptions { log, ..RunOptions::default() };
    run_scenario_camera(config, scenario, world, &options, progress, &mut [])
}

/// How [`run_scenario_camera`] runs a scenario.
#[derive(Debug, Clone, Default)]
pub struct RunOptions<'a> {
    /// Record the run into this MCAP file.
    pub log: Option<&'a Path>,
    /// Render the head camera's image into the observations (and the log).
    pub camera: Option<ImageSettings>,
    /// Played by the closed-loop [`Operator`] (its goal, not the script), for at most
    /// [`OPERATOR_MAX_TIME`].
    pub operator: bool,
}

/// The longest an operator run goes on, s.
pub const OPERATOR_MAX_TIME: f64 = 240.0;

/// [`run_scenario`], with more observers of every tick (after the recorder and the log), and
/// with the head camera's image rendered into the observations
/// (and so into the log) when `camera` is given: Rapier world only (the kinematic world has
/// nothing to see).
pub fn run_scenario_camera(
    config: Config,
    scenario: &Scenario,
    world: World,
    options: &RunOptions<'_>,
    progress: impl FnMut(f64),
    extra: &mut [&mut dyn Observer],
) -> Result<Summary, RunFailure> {
    let (log, camera) = (options.log, options.camera);
    let operator = if options.operator {
        Some(Operator::for_scenario(&scenario.name).ok_or_else(|| {
            SimulationError::Settings(format!(
                "no operator plays '{}' (only the built-in scenarios have goals)",
                scenario.name
            ))
        })?)
    } else {
        None
    };
    match world {
        World::Kinematic => {
            if camera.is_some() {
                return Err(SimulationError::Settings(
                    "the head camera image needs the rapier world (--world rapier)".into(),
                )
                .into());
            }
            let mut runner = Runner::new(Controller::new(config)?, Kinematic);
            run_on(&mut runner, scenario, operator, log, None, progress, extra)
        }
        World::Rapier => {
            let mut settings = SimulationSettings::for_config(&config)?;
            settings.image = camera;
            let scene = scenario_scene(&scenario.name, &config.robot)?;
            let mut sim = Simulation::new(config, settings, &scene)?;
            let scene = (scenario_scene_name(&scenario.name), prop_boxes(&scene));
            run_on(sim.runner_mut(), scenario, operator, log, Some(scene), progress, extra)
        }
    }
}

/// The props of `scene` as the log's `/scene` draws them (the head camera's colours).
pub fn prop_boxes(scene: &Scene) -> Vec<PropBox> {
    let colour = sim_rapier::camera::prop_colour;
    scene
        .props()
        .iter()
        .map(|p| PropBox::new(&p.name, &p.half_extents, &p.pose, colour(p.kind)))
        .collect()
}

fn run_on<P: Plant>(
    runner: &mut Runner<P>,
    scenario: &Scenario,
    operator: Option<Operator>,
    log: Option<&Path>,
    scene: Option<(&str, Vec<PropBox>)>,
    mut progress: impl FnMut(f64),
    extra: &mut [&mut dyn Observer],
) -> Result<Summary, RunFailure>
where
    RunFailure: From<P::Error>,
{
    let config = runner.controller().config().clone();
    let n = match operator {
        Some(_) => (OPERATOR_MAX_TIME / config.controller.dt) as usize,
        None => scenario.commands(config.controller.dt).len().max(1),
    };
    let start = runner.view();
    let mut logger = match log {
        Some(path) => {
            let mut run = RunInfo::new(&scenario.name, &scenario.description, start.world)
                .robot_meshes(crate::meshes::robot_meshes(&config));
            if let Some((name, props)) = scene {
                run = run.scene(name).props(props);
            }
            Some(Logger::create(path, &config, &start, &run, LogSettings::default())?)
        }
        None => None,
    };
    let mut bar = FnObserver(|t: &Tick<'_>| {
        if (t.state.tick - 1).is_multiple_of(200) {
            progress((t.state.tick - 1) as f64 / n as f64);
        }
    });
    let mut observers: Vec<&mut dyn Observer> = vec![&mut bar];
    if let Some(l) = logger.as_mut() {
        observers.push(l);
    }
    for o in extra.iter_mut() {
        observers.push(&mut **o);
    }
    let result = match operator {
        Some(mut op) => {
            runner.run_operator(&scenario.name, &mut op, OPERATOR_MAX_TIME, &mut observers)
        }
        None => runner.run_scenario(scenario, &mut observers),
    };
    let summary = match result {
        Ok(s) => s,
        Err(RunError::Plant(e)) => return Err(e.into()),
        Err(RunError::Observer(e)) => {
            return Err(match e.downcast_ref::<LogError>() {
                Some(l) => l.clone().into(),
                None => LogError::Write(e.to_string()).into(),
            });
        }
    };
    drop(observers);
    if let Some(l) = logger {
        l.finish()?;
    }
    progress(1.0);
    Ok(summary)
}
