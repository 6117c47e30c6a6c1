//! [`Simulation`]: the controller in the loop of the Rapier world, the one [`Runner`] with a
//! [`RapierPlant`] and the stabilizer.

use controller::{Command, Config, Controller, Observation, Runner, StabilizerSettings, State};
use nalgebra::Vector2;
use sim_rapier::{Measurement, Scene, SimSettings, World};

use crate::plant::{Camera, ImageSettings, RapierPlant, SimulationError};
use crate::scenes::scenario_scene;
use crate::trajectory::Trajectory;

/// Settings of a [`Simulation`]. [`SimulationSettings::for_config`] takes the world's
/// settings from the robot config's `[simulation]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    /// The world's settings (time step, gains, contacts, fall thresholds).
    pub world: SimSettings,
    /// The head camera.
    pub camera: Camera,
    /// The prop whose visibility is tracked; `None`: `"object"` if the scene has one.
    pub target: Option<String>,
    /// The feedback between the controller's joints and the robot's.
    pub stabilizer: StabilizerSettings,
    /// Render the head camera's image into the observations; `None` (the default): no image.
    pub image: Option<ImageSettings>,
}

impl Default for SimulationSettings {
    /// The world's defaults ([`SimSettings::default`], measured on hrp2c), the default camera,
    /// the scene's `"object"`, the default stabilizer.
    fn default() -> SimulationSettings {
        SimulationSettings {
            world: SimSettings::default(),
            camera: Camera::default(),
            target: None,
            stabilizer: StabilizerSettings::default(),
            image: None,
        }
    }
}

impl SimulationSettings {
    /// The defaults for a robot config: the world's settings from its `[simulation]` section
    /// over [`SimSettings::for_robot`] (the feet are the links carrying the config's sole
    /// frames; gains the section does not give are derived from the robot) with the config's
    /// mesh search folders (`package_path`), the rest as [`SimulationSettings::default`].
    pub fn for_config(config: &Config) -> Result<SimulationSettings, SimulationError> {
        let c = &config.robot.config;
        let left = c.frame_on_link(&c.frames.left_sole);
        let right = c.frame_on_link(&c.frames.right_sole);
        let mut world = SimSettings::from_robot_toml(&c.source, [&left.0, &right.0])?;
        world.package_path = c.package_path.clone();
        // The soles the controller plans with, for feet modelled by meshes.
        world.soles = Some([left, right].map(|(link, pose)| sim_rapier::Sole {
            link,
            pose,
            length: c.feet.length,
            width: c.feet.width,
        }));
        world.validate()?;
        Ok(SimulationSettings { world, ..SimulationSettings::default() })
    }

    /// A builder starting from the defaults.
    pub fn builder() -> SimulationSettingsBuilder {
        SimulationSettings::default().into_builder()
    }

    /// A builder starting from these settings.
    pub fn into_builder(self) -> SimulationSettingsBuilder {
        SimulationSettingsBuilder { settings: self }
    }

    /// Checks the camera, the stabilizer and the world's settings.
    pub fn validate(&self) -> Result<(), SimulationError> {
        self.camera.validate()?;
        if let Some(i) = &self.image {
            i.camera_settings(&self.camera)?;
        }
        // The loop's own settings are the simulation's: reported as such.
        self.stabilizer.validate().map_err(|e| match e {
            controller::ControllerError::Settings(m) => SimulationError::Settings(m),
            other => other.into(),
        })?;
        Ok(self.world.validate()?)
    }
}

/// Builds [`SimulationSettings`]; [`SimulationSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct SimulationSettingsBuilder {
    settings: SimulationSettings,
}

impl SimulationSettingsBuilder {
    /// With the head `camera`.
    pub fn camera(mut self, camera: Camera) -> Self {
        self.settings.camera = camera;
        self
    }

    /// Tracking the visibility of prop `target`.
    pub fn target(mut self, target: &str) -> Self {
        self.settings.target = Some(target.to_string());
        self
    }

    /// With the stabilizer's `settings` ([`StabilizerSettings::open_loop`]: none).
    pub fn stabilizer(mut self, settings: StabilizerSettings) -> Self {
        self.settings.stabilizer = settings;
        self
    }

    /// Rendering the head camera's image (its fields of view and range those of
    /// [`SimulationSettings::camera`]) into the observations.
    pub fn image(mut self, image: ImageSettings) -> Self {
        self.settings.image = Some(image);
        self
    }

    /// With the world's `settings`.
    pub fn world(mut self, settings: SimSettings) -> Self {
        self.settings.world = settings;
        self
    }

    /// The settings, validated.
    pub fn build(self) -> Result<SimulationSettings, SimulationError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// The controller driving the Rapier world, one control tick at a time. Deterministic: the
/// same config, scene and commands give bit-identical trajectories.
#[derive(Debug)]
pub struct Simulation {
    runner: Runner<RapierPlant>,
}

impl Simulation {
    /// The controller of `config` standing in half-sitting in a world with `scene`: the world
    /// loads the same URDF and starts in exactly the controller's initial configuration (the
    /// soles on the ground, at rest).
    pub fn new(
        config: Config,
        settings: SimulationSettings,
        scene: &Scene,
    ) -> Result<Simulation, SimulationError> {
        Simulation::with_world_urdf(config, settings, scene, None)
    }

    /// The run of a scenario: its scene ([`scenario_scene`]) and the config's default
    /// settings ([`SimulationSettings::for_config`]).
    pub fn for_scenario(config: Config, scenario: &str) -> Result<Simulation, SimulationError> {
        let settings = SimulationSettings::for_config(&config)?;
        let scene = scenario_scene(scenario, &config.robot)?;
        Simulation::new(config, settings, &scene)
    }

    /// Like [`Simulation::new`], with the world built from its own URDF text (`None`: the
    /// controller's): the "real robot" may list its joints in another order, or differ from
    /// the controller's model. Every controller joint must exist in it, by name.
    pub fn with_world_urdf(
        config: Config,
        settings: SimulationSettings,
        scene: &Scene,
        world_urdf: Option<&str>,
    ) -> Result<Simulation, SimulationError> {
        settings.validate()?;
        let controller = Controller::new(config)?;
        let state = controller.state();
        let plant = RapierPlant::new(
            &controller.config().robot,
            world_urdf,
            settings.world,
            settings.camera,
            settings.image,
            settings.target,
            scene,
            (&state.base, &state.q, state.com.xy()),
        )?;
        let runner = Runner::new(controller, plant).with_stabilizer(settings.stabilizer)?;
        Ok(Simulation { runner })
    }

    /// One control tick: the controller on `command`, its joint positions (with the
    /// stabilizer's offsets) to the world by name, one control period of physics, then the
    /// observation. A command the controller refuses is treated as no input (see
    /// [`Controller::tick`]); the robot keeps standing.
    pub fn tick(&mut self, command: &Command) -> Result<&Observation, SimulationError> {
        self.runner.tick(command)?;
        Ok(self.observation())
    }

    /// The loop itself: for observers ([`Runner::run`], [`Runner::view`]).
    pub fn runner(&self) -> &Runner<RapierPlant> {
        &self.runner
    }

    /// The loop itself, to run it with observers.
    pub fn runner_mut(&mut self) -> &mut Runner<RapierPlant> {
        &mut self.runner
    }

    /// The loop, to run it elsewhere (a live loop, a replay).
    pub fn into_runner(self) -> Runner<RapierPlant> {
        self.runner
    }

    /// The observation of the last tick (at construction: the initial state).
    pub fn observation(&self) -> &Observation {
        self.runner.plant().observed()
    }

    /// The world's measurement of the last tick.
    pub fn measurement(&self) -> &Measurement {
        self.runner.plant().measurement()
    }

    /// The controller's state after the last tick.
    pub fn state(&self) -> &State {
        self.runner.state()
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        self.runner.controller()
    }

    /// The world (read-only: ground truth, props, visibility queries).
    pub fn world(&self) -> &World {
        self.runner.plant().world()
    }

    /// The world, for disturbances (pushes with [`World::set_base_force`]).
    pub fn world_mut(&mut self) -> &mut World {
        self.runner.plant_mut().world_mut()
    }

    /// The joint command sent to the world at the last tick, world order, rad.
    pub fn command(&self) -> &[f64] {
        self.runner.plant().command()
    }

    /// The stabilizer's sole offsets of the last tick: roll and pitch of each sole (left,
    /// right; rad, about the sole's own x and y) and the height of the left sole over the
    /// right one (m).
    pub fn sole_offsets(&self) -> ([Vector2<f64>; 2], f64) {
        self.runner.stabilizer().map_or(([Vector2::zeros(); 2], 0.0), |s| s.sole_offsets())
    }

    /// The stabilizer's joint offsets of the last tick (controller order, rad).
    pub fn joint_offsets(&self) -> &[f64] {
        self.runner.stabilizer().map_or(&[], |s| s.offsets())
    }

    /// The target prop whose visibility is tracked.
    pub fn target(&self) -> Option<&str> {
        self.runner.plant().target()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.world().time()
    }

    /// World joint index of each controller joint (controller order).
    pub fn joint_map(&self) -> &[usize] {
        self.runner.plant().joint_map()
    }

    /// Measured joint positions in the controller's order, rad.
    pub fn measured_q(&self) -> Vec<f64> {
        self.observation().q.clone()
    }

    /// The controller's last state with what the world measured in place of the plan (see
    /// [`Observation::measured_state`]): what a run in this world is judged by.
    pub fn measured_state(&self) -> State {
        self.observation().measured_state(self.state())
    }

    /// Runs `commands` (one per control tick) and returns what happened at every tick, as
    /// columns (see [`Trajectory`]). Stops early at the first error.
    pub fn run(&mut self, commands: &[Command]) -> Result<Trajectory, SimulationError> {
        let mut t = Trajectory::with_capacity(self.state().q.len(), commands.len());
        for c in commands {
            self.runner.tick(c)?;
            t.push(&self.runner.view());
        }
        Ok(t)
    }
}
