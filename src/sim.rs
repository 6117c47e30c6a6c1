//! The controller in the loop: the Rapier world ([`sim_rapier`]) driven by the controller.
//!
//! Every 5 ms tick, [`Simulation::tick`] runs the controller on the user's command, sends
//! its joint positions to the world **by name** (the name map is built once, at
//! construction), and steps the world one control period; the measured state comes back:
//! joints, an IMU-like base pose, the ground forces and centres of pressure of the feet, and
//! falls. From it the runner derives what the scenarios are judged by: the support polygon of
//! the feet actually in contact (their measured sole poses), the measured CoP's margin inside
//! it, and whether the scenario's object is in the head camera's view.
//!
//! Frames and units: world z up, x forward, SI, radians; the ground is z = 0.
//!
//! Between the controller and the joints sits a small [stabilizer](StabilizerSettings) (ankle
//! damping and foot force difference control from the feet's force sensors), as on HRP-2:
//! the controller itself stays kinematic and open loop. [`run_rapier`] runs a scenario and
//! judges it like [`crate::run_kinematic`], from measured quantities; [`soak`] runs seeded
//! random steering sessions.

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{Isometry3, Vector2, Vector3};
use sim_rapier::{LEFT, Measurement, RIGHT, Scene, SimError, SimSettings, Urdf, World};
use stepper::Phase;
use zmp_preview::{ConvexPolygon, Foot, FootPose, SupportPhase, support_polygon};

pub mod soak;
mod stabilizer;

pub use stabilizer::StabilizerSettings;
use stabilizer::{FootReading, Stabilizer};

use crate::command::Command;
use crate::config::Config;
use crate::controller::{Controller, State};
use crate::error::ControllerError;
use crate::log::{LogError, LogSettings, Logger, RunInfo, SimSample};
use crate::scenario::{Recorder, Scenario, Summary};

/// The name of this world in summaries and logs.
pub const WORLD: &str = "rapier";

/// Errors of building or running a [`Simulation`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The controller (its config, model or a tick).
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// The Rapier world.
    #[error("world: {0}")]
    World(#[from] SimError),
    /// The settings of the loop itself.
    #[error("simulation settings: {0}")]
    Settings(String),
    /// Writing the run's log.
    #[error(transparent)]
    Log(#[from] LogError),
}

/// The head camera for the visibility check: a pinhole with a rectangular view frustum,
/// looking along the x axis of its frame (y left, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// The link the camera sits on; `None`: the robot config's `frames.head_camera`.
    pub frame: Option<String>,
    /// Full horizontal opening angle, rad. Default 60°.
    pub h_fov: f64,
    /// Full vertical opening angle, rad. Default 45°.
    pub v_fov: f64,
    /// Farthest distance at which the object counts as seen, m. Default 6 m.
    pub range: f64,
}

impl Default for Camera {
    /// HRP-2's head cameras see about 60° × 45° (a 4:3 sensor behind a short lens); 6 m is
    /// more than the size of the scenarios' rooms.
    fn default() -> Camera {
        Camera { frame: None, h_fov: 60f64.to_radians(), v_fov: 45f64.to_radians(), range: 6.0 }
    }
}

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
}

impl SimulationSettings {
    /// Defaults for a robot config: the world's settings from its `[simulation]` section
    /// (over [`SimSettings::default`]), the default camera, the scene's `"object"`.
    pub fn for_config(config: &Config) -> Result<SimulationSettings, SimulationError> {
        Ok(SimulationSettings {
            world: SimSettings::from_toml_str(&config.robot.config.source)?,
            camera: Camera::default(),
            target: None,
            stabilizer: StabilizerSettings::default(),
        })
    }

    /// With `camera`.
    pub fn camera(mut self, camera: Camera) -> Self {
        self.camera = camera;
        self
    }

    /// Tracking the visibility of prop `target`.
    pub fn target(mut self, target: &str) -> Self {
        self.target = Some(target.to_string());
        self
    }

    /// With the stabilizer's `settings` ([`StabilizerSettings::open_loop`]: none).
    pub fn stabilizer(mut self, settings: StabilizerSettings) -> Self {
        self.stabilizer = settings;
        self
    }

    /// With the world's `settings`.
    pub fn world(mut self, settings: SimSettings) -> Self {
        self.world = settings;
        self
    }
}

/// What the runner derives from one tick's measurement.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Simulated time, s.
    pub time: f64,
    /// Which feet carry weight (measured contact), `[LEFT, RIGHT]`.
    pub contact: [bool; 2],
    /// Measured sole poses on the ground (position and yaw), left and right.
    pub soles: [FootPose; 2],
    /// The support polygon of the feet in contact; `None` with no foot on the ground.
    pub support_polygon: Option<ConvexPolygon>,
    /// Measured combined centre of pressure on the ground, m; `None` with no contact.
    pub cop: Option<Vector2<f64>>,
    /// Signed distance of the measured CoP inside the support polygon, m (negative outside;
    /// `-inf` with no contact).
    pub cop_margin: f64,
    /// The target prop is in the head camera's view; `None` without a target.
    pub visible: Option<bool>,
    /// The world has detected a fall (at this tick or before).
    pub fell: bool,
}

/// The controller driving the Rapier world, one control tick at a time. Deterministic: the
/// same config, scene and commands give bit-identical trajectories.
#[derive(Debug)]
pub struct Simulation {
    controller: Controller,
    world: World,
    /// World joint index of each controller joint (controller order).
    to_world: Vec<usize>,
    /// The world command, world order.
    command: Vec<f64>,
    camera: Camera,
    camera_frame: String,
    sole_frames: [String; 2],
    sole_size: (f64, f64),
    target: Option<String>,
    stabilizer: Stabilizer,
    observation: Observation,
}

fn yaw_of(p: &Isometry3<f64>) -> f64 {
    let x = p.rotation * Vector3::x();
    x.y.atan2(x.x)
}

fn foot_pose(p: &Isometry3<f64>) -> FootPose {
    FootPose { position: Vector3::new(p.translation.x, p.translation.y, 0.0), yaw: yaw_of(p) }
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

    /// Like [`Simulation::new`], with the world built from its own URDF text (`None`: the
    /// controller's): the "real robot" may list its joints in another order, or differ from
    /// the controller's model. Every controller joint must exist in it, by name.
    pub fn with_world_urdf(
        config: Config,
        settings: SimulationSettings,
        scene: &Scene,
        world_urdf: Option<&str>,
    ) -> Result<Simulation, SimulationError> {
        let cam = &settings.camera;
        let angle_ok = |a: f64| a > 0.0 && a < std::f64::consts::PI;
        if !(angle_ok(cam.h_fov) && angle_ok(cam.v_fov) && cam.range > 0.0 && cam.range.is_finite())
        {
            return Err(SimulationError::Settings(format!(
                "camera fields of view must be in (0, 180°) and the range positive, got {cam:?}"
            )));
        }
        settings.stabilizer.validate().map_err(SimulationError::Settings)?;
        let controller = Controller::new(config)?;
        let robot = &controller.config().robot;
        let state = controller.state();
        let names: Vec<String> = robot.model.joint_names().map(str::to_string).collect();
        let initial: BTreeMap<String, f64> =
            names.iter().cloned().zip(state.q.iter().copied()).collect();
        let urdf = world_urdf.unwrap_or(&robot.urdf);
        let world = World::new(Urdf::Text(urdf), settings.world, &initial, &state.base, scene)?;
        let to_world =
            names.iter().map(|n| world.joint_index(n)).collect::<Result<Vec<usize>, _>>()?;
        let frames = &robot.config.frames;
        let camera_frame = cam.frame.clone().unwrap_or_else(|| frames.head_camera.clone());
        let sole_frames = [frames.left_sole.clone(), frames.right_sole.clone()];
        for f in sole_frames.iter().chain([&camera_frame]) {
            world.link_pose(f)?;
        }
        let target = match settings.target {
            Some(t) => {
                if scene.prop(&t).is_none() {
                    return Err(SimError::UnknownProp(t).into());
                }
                Some(t)
            }
            None => scene.prop("object").map(|p| p.name.clone()),
        };
        let feet = robot.config.feet;
        let command = world.command().to_vec();
        let (left, right) = robot.config.sole_ids(&robot.model).map_err(ControllerError::from)?;
        let head = robot.model.frame_id(&frames.head).map_err(ControllerError::from)?;
        let stabilizer = Stabilizer::new(
            &robot.model,
            settings.stabilizer,
            [left, right],
            head,
            (feet.length, feet.width),
            controller.config().controller.dt,
        );
        let mut sim = Simulation {
            controller,
            world,
            to_world,
            command,
            camera: settings.camera,
            camera_frame,
            sole_frames,
            sole_size: (feet.length, feet.width),
            target,
            stabilizer,
            observation: Observation {
                time: 0.0,
                contact: [true; 2],
                soles: [FootPose::new(0.0, 0.0, 0.0); 2],
                support_polygon: None,
                cop: None,
                cop_margin: f64::NEG_INFINITY,
                visible: None,
                fell: false,
            },
        };
        sim.observe()?;
        // Before the first step there are no contact forces yet: the robot stands on both
        // soles, its CoP where its CoM projects.
        sim.observation.contact = [true; 2];
        let com = sim.controller.state().com.xy();
        sim.observation.cop = Some(com);
        let poly = sim.polygon([true; 2]);
        sim.observation.cop_margin = poly.signed_distance(com);
        sim.observation.support_polygon = Some(poly);
        Ok(sim)
    }

    /// One control tick: the controller on `command`, its joint positions to the world by
    /// name, one control period of physics, then the observation. A command the controller
    /// refuses is treated as no input (see [`Controller::tick`]); the robot keeps standing.
    pub fn tick(&mut self, command: &Command) -> Result<&Observation, SimulationError> {
        self.controller.tick(command);
        let s = self.controller.state();
        let m = self.world.measurement();
        let feet = [LEFT, RIGHT].map(|k| FootReading {
            force: m.feet[k].force.z,
            cop: m.feet[k].cop.map(|c| c.xy()),
            sole: self.observation.soles[k],
        });
        let dq = self.stabilizer.update(&self.controller.config().robot.model, s, &feet);
        for (k, &w) in self.to_world.iter().enumerate() {
            self.command[w] = s.q[k] + dq[k];
        }
        self.world.step(&self.command)?;
        self.observe()?;
        Ok(&self.observation)
    }

    fn polygon(&self, contact: [bool; 2]) -> ConvexPolygon {
        let [l, r] = &self.observation.soles;
        let phase = match contact {
            [true, false] => SupportPhase::SingleSupport { support: Foot::Left },
            [false, true] => SupportPhase::SingleSupport { support: Foot::Right },
            _ => SupportPhase::DoubleSupport,
        };
        support_polygon(l, r, phase, self.sole_size.0, self.sole_size.1)
    }

    fn observe(&mut self) -> Result<(), SimulationError> {
        let m = self.world.measurement();
        let contact = [m.feet[LEFT].in_contact, m.feet[RIGHT].in_contact];
        let cop = m.cop.map(|c| c.xy());
        let fell = m.fall.is_some();
        let time = m.time;
        for k in 0..2 {
            self.observation.soles[k] = foot_pose(&self.world.link_pose(&self.sole_frames[k])?);
        }
        let poly = (contact[0] || contact[1]).then(|| self.polygon(contact));
        let cop_margin = match (&poly, cop) {
            (Some(p), Some(c)) => p.signed_distance(c),
            _ => f64::NEG_INFINITY,
        };
        let visible = match &self.target {
            Some(t) => {
                let cam = self.world.link_pose(&self.camera_frame)?;
                let c = &self.camera;
                Some(self.world.is_visible(&cam, c.h_fov, c.v_fov, c.range, t)?)
            }
            None => None,
        };
        let o = &mut self.observation;
        o.time = time;
        o.contact = contact;
        o.support_polygon = poly;
        o.cop = cop;
        o.cop_margin = cop_margin;
        o.visible = visible;
        o.fell = fell;
        Ok(())
    }

    /// The observation of the last tick (at construction: the initial state).
    pub fn observation(&self) -> &Observation {
        &self.observation
    }

    /// The world's measurement of the last tick.
    pub fn measurement(&self) -> &Measurement {
        self.world.measurement()
    }

    /// The controller's state after the last tick.
    pub fn state(&self) -> &State {
        self.controller.state()
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The world (read-only: ground truth, props, visibility queries).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world, for disturbances (pushes with [`World::set_base_force`]).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The joint command sent to the world at the last tick, world order, rad.
    pub fn command(&self) -> &[f64] {
        &self.command
    }

    /// The stabilizer's sole offsets of the last tick: roll and pitch of each sole `[LEFT,
    /// RIGHT]` (rad, about the sole's own x and y) and the height of the left sole over the
    /// right one (m).
    pub fn sole_offsets(&self) -> ([Vector2<f64>; 2], f64) {
        self.stabilizer.sole_offsets()
    }

    /// The stabilizer's joint offsets of the last tick (controller order, rad).
    pub fn joint_offsets(&self) -> &[f64] {
        self.stabilizer.offsets()
    }

    /// The target prop whose visibility is tracked.
    pub fn target(&self) -> Option<&str> {
        self.target.as_deref()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.world.time()
    }

    /// World joint index of each controller joint (controller order).
    pub fn joint_map(&self) -> &[usize] {
        &self.to_world
    }

    /// Measured joint positions in the controller's order, rad.
    pub fn measured_q(&self) -> Vec<f64> {
        let m = self.world.measurement();
        self.to_world.iter().map(|&w| m.q[w]).collect()
    }

    /// The controller's last state with what the world measured in place of the plan: the
    /// base pose (as an IMU and motion capture give it), the centre of mass (from the
    /// simulator's bodies) and the sole poses. The joint positions, ZMP, support and support
    /// polygon stay the controller's. This is what [`run_rapier`] judges a run by.
    pub fn measured_state(&self) -> State {
        let mut s = self.controller.state().clone();
        let m = self.world.measurement();
        s.base = m.base_pose;
        s.com = self.world.com();
        for (k, foot) in [&mut s.feet.left, &mut s.feet.right].into_iter().enumerate() {
            let mut pose = self.observation.soles[k];
            if let Ok(p) = self.world.link_pose(&self.sole_frames[k]) {
                pose.position.z = p.translation.z;
            }
            *foot = pose;
        }
        s
    }

    /// What the logger records of the world at this tick.
    pub fn sim_sample(&self) -> SimSample {
        let m = self.world.measurement();
        SimSample {
            q: self.measured_q(),
            base: m.base_pose,
            force: [m.feet[LEFT].force, m.feet[RIGHT].force],
            cop: [m.feet[LEFT].cop.map(|c| c.xy()), m.feet[RIGHT].cop.map(|c| c.xy())],
            cop_combined: m.cop.map(|c| c.xy()),
            fell: m.fall.is_some(),
        }
    }

    /// Runs `commands` (one per control tick) and returns what happened at every tick, as
    /// columns (see [`Trajectory`]). Stops early at the first error.
    pub fn run(&mut self, commands: &[Command]) -> Result<Trajectory, SimulationError> {
        let mut t = Trajectory::for_run(self, commands.len());
        for c in commands {
            self.tick(c)?;
            t.push(self, c);
        }
        Ok(t)
    }
}

/// What a [`Simulation::run`] recorded, one row per control tick, as flat row-major columns
/// ready for numpy (`shape` in the field docs; `n` ticks, `nq` controller joints, in the
/// controller's joint order). World frame, SI, radians; NaN where there is nothing to measure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Number of ticks `n`.
    pub ticks: usize,
    /// Number of joints `nq`.
    pub joints: usize,
    /// Simulated time at the end of each tick, s; `(n,)`.
    pub time: Vec<f64>,
    /// The 6D command of each tick (x, y, z, roll, pitch, yaw); `(n, 6)`.
    pub command: Vec<f64>,
    /// Joint positions sent to the world (controller plus stabilizer), rad; `(n, nq)`.
    pub q_command: Vec<f64>,
    /// Measured joint positions, rad; `(n, nq)`.
    pub q: Vec<f64>,
    /// Measured base position, m; `(n, 3)`.
    pub base_position: Vec<f64>,
    /// Measured base orientation, unit quaternion `x, y, z, w`; `(n, 4)`.
    pub base_orientation: Vec<f64>,
    /// Centre of mass of the simulated robot, m; `(n, 3)`.
    pub com: Vec<f64>,
    /// The controller's planned centre of mass, m; `(n, 3)`.
    pub com_planned: Vec<f64>,
    /// The controller's ZMP (cart-table model of its CoM motion), m; `(n, 2)`.
    pub zmp_planned: Vec<f64>,
    /// Measured centre of pressure of both feet, m; `(n, 2)`, NaN with no foot down.
    pub cop: Vec<f64>,
    /// Measured centre of pressure of each foot, left then right, m; `(n, 2, 2)`, NaN off
    /// the ground.
    pub cop_feet: Vec<f64>,
    /// Ground reaction force on each foot, left then right, N; `(n, 2, 3)`.
    pub force: Vec<f64>,
    /// Which feet are on the ground, left then right; `(n, 2)`.
    pub contact: Vec<bool>,
    /// Signed distance of the measured CoP inside the support polygon of the feet on the
    /// ground, m (negative outside, `-inf` with no contact); `(n,)`.
    pub cop_margin: Vec<f64>,
    /// The target prop is in the head camera's view (false without a target); `(n,)`.
    pub visible: Vec<bool>,
    /// The world has detected a fall (at this tick or before); `(n,)`.
    pub fell: Vec<bool>,
    /// Steps executed so far; `(n,)`.
    pub steps: Vec<usize>,
    /// The stepping phase; `(n,)`.
    pub phase: Vec<Phase>,
}

impl Trajectory {
    /// An empty trajectory for `sim`, with room for `n` ticks.
    pub fn for_run(sim: &Simulation, n: usize) -> Trajectory {
        let nq = sim.to_world.len();
        Trajectory {
            ticks: 0,
            joints: nq,
            time: Vec::with_capacity(n),
            command: Vec::with_capacity(6 * n),
            q_command: Vec::with_capacity(nq * n),
            q: Vec::with_capacity(nq * n),
            base_position: Vec::with_capacity(3 * n),
            base_orientation: Vec::with_capacity(4 * n),
            com: Vec::with_capacity(3 * n),
            com_planned: Vec::with_capacity(3 * n),
            zmp_planned: Vec::with_capacity(2 * n),
            cop: Vec::with_capacity(2 * n),
            cop_feet: Vec::with_capacity(4 * n),
            force: Vec::with_capacity(6 * n),
            contact: Vec::with_capacity(2 * n),
            cop_margin: Vec::with_capacity(n),
            visible: Vec::with_capacity(n),
            fell: Vec::with_capacity(n),
            steps: Vec::with_capacity(n),
            phase: Vec::with_capacity(n),
        }
    }

    /// Appends the tick `sim` has just run on `command` (what [`Simulation::run`] does after
    /// each [`Simulation::tick`]).
    pub fn push(&mut self, sim: &Simulation, command: &Command) {
        let m = sim.measurement();
        let o = sim.observation();
        let s = sim.state();
        let xy = |p: Option<Vector2<f64>>| p.map_or([f64::NAN; 2], |p| [p.x, p.y]);
        self.ticks += 1;
        self.time.push(o.time);
        self.command.extend_from_slice(&command.axes);
        self.q_command.extend(sim.to_world.iter().map(|&w| sim.command[w]));
        self.q.extend(sim.to_world.iter().map(|&w| m.q[w]));
        self.base_position.extend_from_slice(m.base_pose.translation.vector.as_slice());
        self.base_orientation.extend_from_slice(m.base_pose.rotation.coords.as_slice());
        self.com.extend_from_slice(sim.world.com().as_slice());
        self.com_planned.extend_from_slice(s.com.as_slice());
        self.zmp_planned.extend_from_slice(s.zmp.as_slice());
        self.cop.extend_from_slice(&xy(o.cop));
        for k in [LEFT, RIGHT] {
            self.cop_feet.extend_from_slice(&xy(m.feet[k].cop.map(|c| c.xy())));
            self.force.extend_from_slice(m.feet[k].force.as_slice());
        }
        self.contact.extend_from_slice(&o.contact);
        self.cop_margin.push(o.cop_margin);
        self.visible.push(o.visible.unwrap_or(false));
        self.fell.push(o.fell);
        self.steps.push(s.steps);
        self.phase.push(s.phase);
    }
}

/// The name of a built-in scenario's preset scene: `find-hidden-object` → `hidden-object`,
/// `look-under-table` → `under-table`, anything else → `empty` (see [`scene_by_name`]).
pub fn scenario_scene_name(scenario: &str) -> &'static str {
    match scenario {
        "find-hidden-object" => "hidden-object",
        "look-under-table" => "under-table",
        _ => "empty",
    }
}

/// The preset scenes by name.
fn preset_scene(name: &str) -> Option<Scene> {
    match name {
        "empty" => Some(Scene::empty()),
        "hidden-object" => Some(Scene::hidden_object()),
        "under-table" => Some(Scene::under_table()),
        _ => None,
    }
}

/// The scene of a built-in scenario: `find-hidden-object` → [`Scene::hidden_object`],
/// `look-under-table` → [`Scene::under_table`], anything else → [`Scene::empty`].
pub fn scenario_scene(scenario: &str) -> Scene {
    preset_scene(scenario_scene_name(scenario)).unwrap_or_default()
}

/// A preset scene by name: `empty`, `hidden-object`, `under-table`, or a built-in scenario's
/// name (its scene, see [`scenario_scene`]).
pub fn scene_by_name(name: &str) -> Result<Scene, SimulationError> {
    match preset_scene(name) {
        Some(scene) => Ok(scene),
        None if Scenario::names().any(|n| n == name) => Ok(scenario_scene(name)),
        None => Err(SimulationError::Settings(format!(
            "unknown scene '{name}' (known: empty, hidden-object, under-table, or a scenario name)"
        ))),
    }
}

/// Feeds one tick (or the start) of `sim` to `rec`: the measured state, the CoP margin, the
/// fall and the target's visibility.
fn record(rec: &mut Recorder, sim: &Simulation, start: bool) {
    let o = sim.observation();
    if !start {
        rec.visit(&sim.measured_state());
        let fall = sim.measurement().fall.as_ref().map(|f| f.time);
        rec.visit_measured(o.time, o.cop_margin, fall);
    }
    if let Some(v) = o.visible {
        rec.visit_visibility(o.time, v);
    }
}

/// Runs `scenario` in the Rapier world in its scene ([`scenario_scene`]) with the default
/// settings of the config ([`SimulationSettings::for_config`]), calling `progress` with the
/// fraction done. The summary is judged from measured quantities (see
/// [`Simulation::measured_state`]) and carries the measured CoP margin, the fall and the
/// object's visibility.
pub fn run_rapier(
    config: Config,
    scenario: &Scenario,
    progress: impl FnMut(f64),
) -> Result<(Summary, Simulation), SimulationError> {
    let settings = SimulationSettings::for_config(&config)?;
    run_rapier_with(config, settings, &scenario_scene(&scenario.name), scenario, progress)
}

/// [`run_rapier`] with explicit settings and scene.
pub fn run_rapier_with(
    config: Config,
    settings: SimulationSettings,
    scene: &Scene,
    scenario: &Scenario,
    progress: impl FnMut(f64),
) -> Result<(Summary, Simulation), SimulationError> {
    run_rapier_inner(config, settings, scene, scenario, None, progress)
}

/// [`run_rapier`], recording the run into the MCAP file `log` (with the world's measurements
/// on `/sim/measured`, and the scene's name in the run metadata, so that
/// [`crate::replay`] rebuilds the same world); the file is complete when this returns `Ok`.
pub fn run_rapier_logged(
    config: Config,
    scenario: &Scenario,
    log: &Path,
    log_settings: LogSettings,
    progress: impl FnMut(f64),
) -> Result<(Summary, Simulation), SimulationError> {
    let settings = SimulationSettings::for_config(&config)?;
    let scene_name = scenario_scene_name(&scenario.name);
    let scene = scenario_scene(&scenario.name);
    let run = RunInfo::new(&scenario.name, &scenario.description, WORLD).scene(scene_name);
    run_rapier_inner(config, settings, &scene, scenario, Some((log, log_settings, run)), progress)
}

fn run_rapier_inner(
    config: Config,
    settings: SimulationSettings,
    scene: &Scene,
    scenario: &Scenario,
    log: Option<(&Path, LogSettings, RunInfo)>,
    mut progress: impl FnMut(f64),
) -> Result<(Summary, Simulation), SimulationError> {
    let mut sim = Simulation::new(config, settings, scene)?;
    let commands = scenario.commands(sim.controller().config().controller.dt);
    let mut rec = Recorder::new(sim.controller(), &scenario.name, WORLD);
    record(&mut rec, &sim, true);
    let mut logger = match log {
        Some((path, s, run)) => Some(Logger::create(path, sim.controller(), &run, s)?),
        None => None,
    };
    let n = commands.len().max(1);
    for (i, c) in commands.iter().enumerate() {
        sim.tick(c)?;
        record(&mut rec, &sim, false);
        if let Some(l) = logger.as_mut() {
            l.log_tick(c, sim.controller(), Some(&sim.sim_sample()))?;
        }
        if i % 200 == 0 {
            progress(i as f64 / n as f64);
        }
    }
    if let Some(l) = logger {
        l.finish()?;
    }
    progress(1.0);
    Ok((rec.summary().clone(), sim))
}
