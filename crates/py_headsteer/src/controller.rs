//! `Controller` and the scenarios: the `controller` crate's composed controller, run by its
//! one loop in the kinematic world.

use controller::{
    Command, Config, Controller as RsController, ControllerError, Event, Kinematic, Runner,
    Scenario, State,
};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use runlog::{LogError, Logger, RunInfo};
use stepper::Phase;
use zmp_preview::{Foot, Footstep};

use crate::convert;
use crate::errors;
use crate::overrides;

/// Names of the stepping phases, indexed by the codes of ``Controller.run``'s ``phase``.
pub fn phase_names() -> Vec<&'static str> {
    Phase::ALL.map(Phase::name).to_vec()
}

pub fn phase_code(p: Phase) -> usize {
    p.code() as usize
}

/// The robot config from optional paths: none → the built-in robot; `config` only → its
/// `urdf` entry; both → `model` replaces it.
pub fn load_config(model: Option<&str>, config: Option<&str>) -> PyResult<Config> {
    let r = match (model, config) {
        (None, None) => Config::builtin(),
        (None, Some(c)) => Config::load(c),
        (Some(m), Some(c)) => Config::load_with_urdf(m, c),
        (Some(m), None) => return guessed_config(m),
    };
    r.map_err(errors::controller)
}

/// The config `headsteer robot init` guesses for the URDF at `model` (its meshes looked up
/// from its folder and `ROS_PACKAGE_PATH`).
fn guessed_config(model: &str) -> PyResult<Config> {
    use controller::robot_init::{InitError, load_guessed};
    match load_guessed(std::path::Path::new(model), &[]) {
        Ok((config, _)) => Ok(config),
        Err(InitError::Model(e)) => Err(errors::model(e)),
        Err(e) => Err(errors::config_message(&format!("{model}: {e}"))),
    }
}

/// As [`load_config`], with `overrides` (a dict of config sections) merged in and checked
/// (see [`crate::overrides`]); `build`: also build a controller to check it.
pub fn load_config_with(
    model: Option<&str>,
    config: Option<&str>,
    overrides: Option<&Bound<'_, PyAny>>,
    build: bool,
) -> PyResult<Config> {
    let table = overrides::from_py(overrides)?;
    overrides::apply(load_config(model, config)?, &table, build)
}

fn footsteps<'py>(py: Python<'py>, steps: &[Footstep]) -> Bound<'py, PyArray2<f64>> {
    convert::array2(py, steps.len(), 4, |i, j| {
        let s = &steps[i];
        match j {
            0 => f64::from(u8::from(s.foot == Foot::Right)),
            1 => s.position.x,
            2 => s.position.y,
            _ => s.yaw,
        }
    })
}

/// A (6,) array of axes; non-finite or out-of-range values pass: the controller refuses them
/// itself and reports it (``refused``), keeping the robot standing.
fn command_of(obj: &Bound<'_, PyAny>) -> PyResult<Command> {
    let v = convert::vector(obj, "command", 6)?;
    let mut axes = [0.0; 6];
    axes.copy_from_slice(&v);
    Ok(Command::new(axes))
}

/// The tick's events as a list of ``{"kind": name, "message": one line}`` dicts.
fn events<'py>(py: Python<'py>, events: &[Event]) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for e in events {
        list.append(event_dict(py, e, None)?)?;
    }
    Ok(list)
}

/// One event as ``{"kind", "message"}``, with ``"tick"`` (index in the run) and ``"t"`` (s)
/// when `at` gives them.
pub fn event_dict<'py>(
    py: Python<'py>,
    e: &Event,
    at: Option<(usize, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    if let Some((tick, t)) = at {
        d.set_item("tick", tick)?;
        d.set_item("t", t)?;
    }
    d.set_item("kind", e.name())?;
    d.set_item("message", e.to_string())?;
    Ok(d)
}

fn state_dict<'py>(py: Python<'py>, s: &State) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", s.time)?;
    d.set_item("q", convert::array1(py, &s.q))?;
    d.set_item("base", convert::pose_array(py, &s.base))?;
    d.set_item("head", convert::pose_array(py, &s.head))?;
    d.set_item("com", convert::array1(py, s.com.as_slice()))?;
    d.set_item("zmp", convert::array1(py, s.zmp.as_slice()))?;
    d.set_item("phase", s.phase.name())?;
    d.set_item("steps", s.steps)?;
    d.set_item("filtered", convert::array1(py, &s.filtered))?;
    d.set_item("refused", s.refused)?;
    d.set_item("events", events(py, &s.events)?)?;
    Ok(d)
}

/// The paper's controller (root package ``headsteer::Controller``): every 5 ms the 6D command
/// goes through the minimum-jerk filter, the stepper decides whether to stop and step, the
/// head target is integrated in the head's own frame, and the strict whole-body IK moves the
/// robot; steps come from ZMP preview control. Deterministic: the same commands give the
/// same states, bit for bit.
///
/// ``model`` is a URDF path and ``config`` a robot TOML path; neither → the built-in
/// HRP-2-class robot, ``config`` alone → the URDF it names. The robot starts in half-sitting.
/// ``overrides``: a dict of config sections (``stepping``, ``controller``, ``ik_limits``,
/// ``simulation``) merged into the config, e.g. ``{"stepping": {"safe_radius": 0.05}}``,
/// checked as the TOML file is (an unknown key, a wrong type or an out-of-range value raises
/// ``ConfigError`` naming the key).
///
/// A command is 6 numbers in [-1, 1]: x, y, z (forward, left, up) and roll, pitch, yaw
/// (about those axes, pitch positive nose down, yaw positive left), in the head's own frame.
/// A command that is not finite or out of range is refused (counted, treated as no input):
/// the robot keeps standing.
#[pyclass(module = "headsteer", unsendable)]
pub struct Controller {
    inner: Runner<Kinematic>,
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (model = None, config = None, overrides = None))]
    fn new(
        model: Option<&str>,
        config: Option<&str>,
        overrides: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Controller> {
        let config = load_config_with(model, config, overrides, false)?;
        let inner = RsController::new(config).map_err(errors::controller)?;
        Ok(Controller { inner: Runner::new(inner, Kinematic) })
    }

    /// The joint names, in the order of ``q``.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.controller().config().robot.model.joint_names().map(str::to_string).collect()
    }

    /// Control period (s) of one ``tick``: 0.005 unless the config says otherwise.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.controller().config().controller.dt
    }

    /// One 5 ms tick. Returns a new dict: ``t`` (s), ``q`` (nq,) rad, ``base`` and ``head``
    /// (4, 4) world poses, ``com`` (3,) m, ``zmp`` (2,) m (cart-table ZMP of the CoM motion),
    /// ``phase`` (str), ``steps`` (int), ``filtered`` (6,) the filtered command, ``refused``
    /// (bool, this command refused), ``events`` (list of ``{"kind", "message"}`` dicts: what
    /// happened this tick, e.g. ``"touchdown"``, ``"step_rejected"``, ``"command_refused"``).
    fn tick<'py>(
        &mut self,
        py: Python<'py>,
        command: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let cmd = command_of(command)?;
        let s = self.inner.tick(&cmd).map_err(errors::controller)?.state;
        state_dict(py, s)
    }

    /// Runs a (T, 6) array of commands (one per tick). Returns a new dict of arrays: ``t``
    /// (T,), ``q`` (T, nq), ``base`` and ``head`` (T, 4, 4), ``com`` (T, 3), ``zmp`` (T, 2),
    /// ``phase`` (T,) int codes into ``phase_names``, ``steps`` (T,), ``refused`` (T,) bool,
    /// and ``footsteps`` (K, 4) the steps executed so far, rows ``[foot, x, y, yaw]`` (foot
    /// 0 left, 1 right; m, rad), ``planned_footsteps`` likewise, and ``events``: every event
    /// of the run as a ``{"tick", "t", "kind", "message"}`` dict. With ``log`` (a path), the
    /// run is also recorded as an MCAP file (see ``read_log``; ``name`` labels it). Releases
    /// the GIL.
    #[pyo3(signature = (commands, log = None, name = "python"))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        commands: &Bound<'py, PyAny>,
        log: Option<&str>,
        name: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (t, flat) = convert::rows(commands, "commands", 6)?;
        let inner = &mut self.inner;
        let states = py
            .detach(|| -> Result<Vec<State>, LogError> {
                let config = inner.controller().config().clone();
                let mut info = RunInfo::new(name, "run from Python", controller::KINEMATIC);
                if log.is_some() {
                    info = info.robot_meshes(runlog::meshes::robot_meshes(&config));
                }
                let mut logger = log
                    .map(|p| Logger::create(p, &config, &inner.view(), &info, Default::default()))
                    .transpose()?;
                let mut states = Vec::with_capacity(t);
                for k in 0..t {
                    let mut axes = [0.0; 6];
                    axes.copy_from_slice(&flat[k * 6..k * 6 + 6]);
                    let tick = inner.tick(&Command::new(axes))?;
                    states.push(tick.state.clone());
                    if let Some(l) = logger.as_mut() {
                        l.log_tick(&tick)?;
                    }
                }
                if let Some(l) = logger {
                    l.finish()?;
                }
                Ok(states)
            })
            .map_err(|e| errors::headsteer_error(e.to_string()))?;
        let nq = self.inner.controller().config().robot.model.nq();
        let d = PyDict::new(py);
        d.set_item("t", PyArray1::from_iter(py, states.iter().map(|s| s.time)))?;
        d.set_item("q", convert::array2(py, t, nq, |i, j| states[i].q[j]))?;
        let poses = |f: &dyn Fn(&State) -> wbik::Pose| -> Bound<'py, PyArray3<f64>> {
            let h: Vec<_> = states.iter().map(|s| f(s).to_homogeneous()).collect();
            PyArray3::from_owned_array(
                py,
                numpy::ndarray::Array3::from_shape_fn((t, 4, 4), |(i, r, c)| h[i][(r, c)]),
            )
        };
        d.set_item("base", poses(&|s| s.base))?;
        d.set_item("head", poses(&|s| s.head))?;
        d.set_item("com", convert::array2(py, t, 3, |i, j| states[i].com[j]))?;
        d.set_item("zmp", convert::array2(py, t, 2, |i, j| states[i].zmp[j]))?;
        d.set_item(
            "phase",
            PyArray1::from_iter(py, states.iter().map(|s| phase_code(s.phase) as i64)),
        )?;
        d.set_item("phase_names", phase_names())?;
        d.set_item("steps", PyArray1::from_iter(py, states.iter().map(|s| s.steps as i64)))?;
        d.set_item("refused", PyArray1::from_iter(py, states.iter().map(|s| s.refused)))?;
        let ctl = self.inner.controller();
        d.set_item("footsteps", footsteps(py, ctl.executed_footsteps()))?;
        d.set_item("planned_footsteps", footsteps(py, ctl.planned_footsteps()))?;
        let all = PyList::empty(py);
        for (k, s) in states.iter().enumerate() {
            for e in &s.events {
                all.append(event_dict(py, e, Some((k, s.time)))?)?;
            }
        }
        d.set_item("events", all)?;
        Ok(d)
    }

    /// The state after the last tick, as ``tick`` returns it.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        state_dict(py, self.inner.state())
    }
}

/// The commands of a built-in scenario (``"turn-on-spot"``, ``"find-hidden-object"``,
/// ``"look-under-table"``) or of a script file, one (6,) row per 5 ms tick: shape (T, 6).
#[pyfunction]
pub fn scenario<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let s = if Scenario::names().any(|n| n == name) {
        Scenario::builtin(name)
    } else if std::path::Path::new(name).exists() {
        std::fs::read_to_string(name)
            .map_err(|e| ControllerError::Scenario(format!("{name}: {e}")))
            .and_then(|text| Scenario::parse(name, &text))
    } else {
        Scenario::builtin(name)
    }
    .map_err(errors::controller)?;
    let cmds = s.commands(0.005);
    Ok(convert::array2(py, cmds.len(), 6, |i, j| cmds[i].axes[j]))
}

/// The names of the built-in scenarios.
#[pyfunction]
pub fn scenarios() -> Vec<&'static str> {
    Scenario::names().collect()
}
