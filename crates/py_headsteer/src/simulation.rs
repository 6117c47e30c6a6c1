//! `Simulation`: the controller driving the Rapier world (the `simulation` crate).

use controller::{Command, Event};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use numpy::ndarray::{Array2, Array3};
use numpy::{PyArray1, PyArray2, PyArray3, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use runlog::{LogError, Logger, RunInfo};
use sim_rapier::{FallReason, SimError};
use simulation::{
    ImageSettings, Simulation as RsSimulation, SimulationError, SimulationSettings, Trajectory,
    scene_by_name,
};

use crate::controller::{event_dict, load_config_with, phase_code, phase_names};
use crate::convert;
use crate::errors;

fn fall_text(r: &FallReason) -> String {
    match r {
        FallReason::BaseTooLow { height } => format!("base too low ({height:.3} m)"),
        FallReason::Tilted { angle } => format!("base tilted ({angle:.3} rad)"),
        FallReason::LinkTouchedGround { link } => format!("link '{link}' touched the ground"),
    }
}

/// Why a run from Python stopped.
enum RunFailed {
    Sim(SimulationError),
    Log(LogError),
}

impl From<SimulationError> for RunFailed {
    fn from(e: SimulationError) -> Self {
        RunFailed::Sim(e)
    }
}

impl From<LogError> for RunFailed {
    fn from(e: LogError) -> Self {
        RunFailed::Log(e)
    }
}

/// Every tick of a run: the trajectory, and the controller's `refused` flag of each tick
/// (not a column of [`Trajectory`]).
struct Run {
    traj: Trajectory,
    refused: Vec<bool>,
    /// (tick index in this run, time, event).
    events: Vec<(usize, f64, Event)>,
}

/// A prop as the log's `/scene` draws it (the head camera's colours, as `headsteer run`).
fn prop_box(p: &sim_rapier::Prop) -> runlog::PropBox {
    let rgb = sim_rapier::camera::prop_colour(p.kind);
    runlog::PropBox::new(&p.name, &p.half_extents, &p.pose, rgb)
}

fn run_ticks(
    sim: &mut RsSimulation,
    t: usize,
    flat: &[f64],
    log: Option<(&str, &str, &str)>,
) -> Result<Run, RunFailed> {
    let runner = sim.runner_mut();
    let mut logger = match log {
        Some((path, name, scene)) => {
            // The scene's name goes into the metadata: `headsteer replay` rebuilds the world.
            let props = scene_by_name(scene, &runner.controller().config().robot)
                .map(|s| s.props().iter().map(prop_box).collect())
                .unwrap_or_default();
            let config = runner.controller().config().clone();
            let info = RunInfo::new(name, "run from Python", simulation::WORLD)
                .scene(scene)
                .props(props)
                .robot_meshes(runlog::meshes::robot_meshes(&config));
            Some(Logger::create(path, &config, &runner.view(), &info, Default::default())?)
        }
        None => None,
    };
    let nq = runner.state().q.len();
    let mut run = Run {
        traj: Trajectory::with_capacity(nq, t),
        refused: Vec::with_capacity(t),
        events: Vec::new(),
    };
    for k in 0..t {
        let mut axes = [0.0; 6];
        axes.copy_from_slice(&flat[k * 6..k * 6 + 6]);
        // Tick by tick, so that each tick's `refused` and the log see the state of that tick.
        let tick = runner.tick(&Command::new(axes))?;
        run.traj.push(&tick);
        run.refused.push(tick.state.refused);
        run.events.extend(tick.state.events.iter().map(|e| (k, tick.state.time, e.clone())));
        if let Some(l) = logger.as_mut() {
            l.log_tick(&tick)?;
        }
    }
    if let Some(l) = logger {
        l.finish()?;
    }
    Ok(run)
}

/// A simulation error as a Python exception: the controller's through its own mapping, bad
/// world or loop settings as ``ConfigError``, an unreadable world URDF as ``ModelError``,
/// everything else the world refused as ``SimulationError``.
pub fn sim_error(e: SimulationError) -> PyErr {
    match e {
        SimulationError::Controller(c) => errors::controller(c),
        SimulationError::Settings(_) => errors::config_message(&e.to_string()),
        SimulationError::World(
            SimError::Settings(_)
            | SimError::Scene(_)
            | SimError::UnknownProp(_)
            | SimError::UnknownLink(_)
            | SimError::UnknownJoint(_),
        ) => errors::config_message(&e.to_string()),
        SimulationError::World(SimError::Io { .. } | SimError::Urdf(_)) => {
            errors::model_message(&e.to_string())
        }
        SimulationError::World(_) => errors::simulation(e.to_string()),
    }
}

fn run_error(e: RunFailed) -> PyErr {
    match e {
        RunFailed::Sim(e) => sim_error(e),
        RunFailed::Log(e) => errors::headsteer_error(e.to_string()),
    }
}

fn bools<'py>(py: Python<'py>, rows: usize, cols: usize, v: &[bool]) -> Bound<'py, PyArray2<bool>> {
    PyArray2::from_owned_array(py, Array2::from_shape_fn((rows, cols), |(i, j)| v[i * cols + j]))
}

/// The run's columns as a dict of new numpy arrays (see `Simulation.run`).
fn run_dict<'py>(py: Python<'py>, sim: &RsSimulation, run: &Run) -> PyResult<Bound<'py, PyDict>> {
    let tr = &run.traj;
    let (t, nq) = (tr.ticks, tr.joints);
    let col = |v: &[f64], c: usize| convert::array2(py, t, c, |i, j| v[i * c + j]);
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_slice(py, &tr.time))?;
    d.set_item("command", col(&tr.command, 6))?;
    d.set_item("q", col(&tr.q, nq))?;
    d.set_item("q_command", col(&tr.q_command, nq))?;
    let base: Vec<_> = (0..t)
        .map(|i| {
            let p = &tr.base_position[3 * i..3 * i + 3];
            let o = &tr.base_orientation[4 * i..4 * i + 4];
            let r = UnitQuaternion::new_unchecked(Quaternion::new(o[3], o[0], o[1], o[2]));
            Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), r).to_homogeneous()
        })
        .collect();
    d.set_item(
        "base",
        PyArray3::from_owned_array(
            py,
            Array3::from_shape_fn((t, 4, 4), |(i, r, c)| base[i][(r, c)]),
        ),
    )?;
    d.set_item("com", col(&tr.com, 3))?;
    d.set_item("com_planned", col(&tr.com_planned, 3))?;
    d.set_item("zmp_planned", col(&tr.zmp_planned, 2))?;
    d.set_item("cop", col(&tr.cop, 2))?;
    d.set_item("cop_left", convert::array2(py, t, 2, |i, j| tr.cop_feet[4 * i + j]))?;
    d.set_item("cop_right", convert::array2(py, t, 2, |i, j| tr.cop_feet[4 * i + 2 + j]))?;
    d.set_item("force_left", convert::array2(py, t, 3, |i, j| tr.force[6 * i + j]))?;
    d.set_item("force_right", convert::array2(py, t, 3, |i, j| tr.force[6 * i + 3 + j]))?;
    d.set_item("contact", bools(py, t, 2, &tr.contact))?;
    d.set_item("cop_margin", PyArray1::from_slice(py, &tr.cop_margin))?;
    if sim.target().is_some() {
        d.set_item("object_visible", PyArray1::from_slice(py, &tr.visible))?;
    }
    d.set_item("fallen", PyArray1::from_slice(py, &tr.fell))?;
    d.set_item("steps", PyArray1::from_iter(py, tr.steps.iter().map(|&s| s as i64)))?;
    d.set_item("phase", PyArray1::from_iter(py, tr.phase.iter().map(|&p| phase_code(p) as i64)))?;
    d.set_item("phase_names", phase_names())?;
    d.set_item("refused", PyArray1::from_slice(py, &run.refused))?;
    let fall = sim.measurement().fall.as_ref();
    d.set_item("fell", fall.is_some())?;
    d.set_item("fall_time", fall.map(|f| f.time))?;
    d.set_item("fall_reason", fall.map(|f| fall_text(&f.reason)))?;
    let events = PyList::empty(py);
    for (k, time, e) in &run.events {
        events.append(event_dict(py, e, Some((*k, *time)))?)?;
    }
    d.set_item("events", events)?;
    Ok(d)
}

/// The paper's controller in the loop with a simulated robot (root package
/// ``headsteer::Simulation``): every 5 ms tick the controller runs on the command, its joint
/// positions (plus a small ankle stabilizer fed by the feet's force sensors, as on HRP-2) go
/// by joint name to a Rapier multibody humanoid built from the same URDF, and the world
/// steps one control period. What comes back is measured: joint positions, the base pose (as
/// an IMU gives it), the ground forces and centres of pressure of the feet, and falls.
/// Deterministic: the same commands give bit-identical arrays.
///
/// ``model`` and ``config`` as in ``Controller`` (a URDF path and a robot TOML path; neither:
/// the built-in HRP-2-class robot; the world's settings come from the config's
/// ``[simulation]`` section). ``scene``: the props around the robot, by name: ``None`` or
/// ``"empty"`` (just the ground), ``"hidden-object"`` (a screen hiding an object, the paper's
/// find-the-object scenario), ``"under-table"`` (an object under a high table), or a
/// built-in scenario's name (its scene: ``"find-hidden-object"`` → ``"hidden-object"``,
/// ``"look-under-table"`` → ``"under-table"``, ``"turn-on-spot"`` → ``"empty"``). When the
/// scene has a prop ``"object"``, its visibility to the head camera is tracked.
/// ``overrides``: config sections merged into the config, as for ``Controller``.
///
/// The robot starts standing in half-sitting at the origin, at rest. Units SI (m, N, s,
/// rad); world frame z up, x forward, the ground z = 0.
#[pyclass(module = "headsteer")]
pub struct Simulation {
    inner: RsSimulation,
    scene: String,
}

impl Simulation {
    fn run_rows<'py>(
        &mut self,
        py: Python<'py>,
        t: usize,
        flat: Vec<f64>,
        log: Option<&str>,
        name: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (inner, scene) = (&mut self.inner, self.scene.as_str());
        let log = log.map(|p| (p, name, scene));
        let run = py.detach(|| run_ticks(inner, t, &flat, log)).map_err(run_error)?;
        run_dict(py, &self.inner, &run)
    }
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (model = None, config = None, scene = None, camera = false, overrides = None))]
    fn new(
        py: Python<'_>,
        model: Option<&str>,
        config: Option<&str>,
        scene: Option<&str>,
        camera: bool,
        overrides: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Simulation> {
        let name = scene.unwrap_or("empty").to_string();
        let config = load_config_with(model, config, overrides, false)?;
        let the_scene = scene_by_name(&name, &config.robot).map_err(sim_error)?;
        let mut settings = SimulationSettings::for_config(&config).map_err(sim_error)?;
        // The head camera's image in every observation and so in logs (10 Hz of sim time).
        settings.image = camera.then(ImageSettings::default);
        // Building the multibody and settling the contacts takes a moment.
        let inner =
            py.detach(|| RsSimulation::new(config, settings, &the_scene)).map_err(sim_error)?;
        Ok(Simulation { inner, scene: name })
    }

    /// The controller's joint names, in the order of the columns of ``q`` and ``q_command``.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.controller().config().robot.model.joint_names().map(str::to_string).collect()
    }

    /// Control period (s) of one tick: 0.005 unless the config says otherwise.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.controller().config().controller.dt
    }

    /// The scene's name as given (``"empty"`` for ``None``).
    #[getter]
    fn scene(&self) -> String {
        self.scene.clone()
    }

    /// The names of the scene's props (static boxes), in the order they were added.
    #[getter]
    fn props(&self) -> Vec<String> {
        self.inner.world().scene().props().iter().map(|p| p.name.clone()).collect()
    }

    /// The prop whose visibility to the head camera is tracked (``"object"``), or ``None``.
    #[getter]
    fn target(&self) -> Option<String> {
        self.inner.target().map(str::to_string)
    }

    /// Simulated time since the start, s.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// Total mass of the simulated robot, kg (summed over Rapier's bodies).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.world().total_mass()
    }

    /// What the head camera sees now: a ``(height, width, 3)`` uint8 RGB array, rendered by
    /// one ray cast a pixel against the world's colliders (the config's fields of view; the
    /// head itself not drawn). Deterministic: the same state gives the same image.
    #[pyo3(signature = (width = 160, height = 120))]
    fn camera_image<'py>(
        &self,
        py: Python<'py>,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let config = self.inner.controller().config();
        let camera = SimulationSettings::for_config(config).map_err(sim_error)?.camera;
        let frame = camera.frame.clone().unwrap_or(config.robot.config.frames.head_camera.clone());
        let settings = ImageSettings { width, height, period: 1 }
            .camera_settings(&camera)
            .map_err(sim_error)?;
        let world = self.inner.world();
        let mut image = sim_rapier::Image::new();
        py.detach(|| world.render_link(&frame, &settings, &mut image))
            .map_err(|e| sim_error(e.into()))?;
        let (w, h) = (width as usize, height as usize);
        let array = Array3::from_shape_vec((h, w, 3), image.rgb)
            .map_err(|e| errors::config_message(&e.to_string()))?;
        Ok(PyArray3::from_owned_array(py, array))
    }

    /// The first fall the world detected, ``(time s, reason)``, or ``None``. A fall stays.
    #[getter]
    fn fall(&self) -> Option<(f64, String)> {
        self.inner.measurement().fall.as_ref().map(|f| (f.time, fall_text(&f.reason)))
    }

    /// Runs a (T, 6) float64 array of commands, one per 5 ms tick (x, y, z, roll, pitch, yaw
    /// in [-1, 1], in the head's frame, as for ``Controller``; a non-finite or out-of-range
    /// row is refused by the controller, flagged in ``refused`` and treated as no input).
    /// Continues from where the last call left off. Returns a new dict (T rows, values at
    /// the end of each tick, world frame; "measured" is the simulated robot's, "planned"
    /// the controller's):
    ///
    /// - ``t`` (T,) s; ``command`` (T, 6);
    /// - ``q`` (T, nq) measured joint positions, rad; ``q_command`` (T, nq) sent to the world;
    /// - ``base`` (T, 4, 4) measured base pose; ``com`` (T, 3) measured CoM, m;
    ///   ``com_planned`` (T, 3) and ``zmp_planned`` (T, 2) the controller's CoM and ZMP, m;
    /// - ``cop`` (T, 2) measured centre of pressure of both feet on the ground, m, and
    ///   ``cop_left``/``cop_right`` (T, 2) of each foot (NaN off the ground);
    /// - ``force_left``/``force_right`` (T, 3) ground reaction force on each foot, N (z up);
    ///   ``contact`` (T, 2) bool, left then right;
    /// - ``cop_margin`` (T,) signed distance of ``cop`` inside the support polygon of the
    ///   feet in contact, m (negative outside, ``-inf`` with no contact);
    /// - ``object_visible`` (T,) bool, only when the scene has an ``"object"``;
    /// - ``steps`` (T,) steps so far; ``phase`` (T,) codes into ``phase_names``;
    ///   ``refused`` (T,) bool; ``fallen`` (T,) bool, a fall detected at or before the tick;
    /// - ``fell`` (bool), ``fall_time`` (s or ``None``), ``fall_reason`` (str or ``None``):
    ///   the first fall, in this run or an earlier one.
    ///
    /// With ``log`` (a path), the run is also recorded as an MCAP file with the world's
    /// measurements (``read_log(...)["sim"]``; ``name`` labels it) and the scene's name;
    /// ``headsteer replay`` re-runs the log of a ``Simulation``'s first run (a later call's
    /// log starts mid-run, which replay refuses). Releases the GIL.
    #[pyo3(signature = (commands, log = None, name = "python"))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        commands: &Bound<'py, PyAny>,
        log: Option<&str>,
        name: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (t, flat) = convert::rows(commands, "commands", 6)?;
        self.run_rows(py, t, flat, log, name)
    }

    /// One 5 ms tick on a (6,) command: the dict of ``run`` for that tick alone, each (T, ...)
    /// array without its first axis (so ``q`` is (nq,), ``t`` a scalar). Releases the GIL.
    fn tick<'py>(
        &mut self,
        py: Python<'py>,
        command: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let flat = convert::vector(command, "command", 6)?;
        let d = self.run_rows(py, 1, flat, None, "python")?;
        let out = PyDict::new(py);
        for (k, v) in d.iter() {
            let row = match v.cast::<PyUntypedArray>() {
                Ok(a) if a.ndim() >= 1 => a.get_item(0)?,
                _ => v,
            };
            out.set_item(k, row)?;
        }
        Ok(out)
    }
}
