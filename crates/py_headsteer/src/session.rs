//! Seeded random-steering sessions from Python: one call a session, one flat record (the
//! `simulation` crate's `session`), the GIL released while it runs; and the config check a
//! parameter sweep makes before it starts anything.

use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use simulation::SimulationSettings;
use simulation::session::{SessionWorld, run_session_record};
use simulation::soak::{random_pushes as rs_random_pushes, random_session};

use crate::controller::load_config_with;
use crate::convert;
use crate::simulation::sim_error;

fn duration_ok(duration: f64) -> PyResult<f64> {
    if duration > 0.0 && duration <= 3600.0 {
        Ok(duration)
    } else {
        Err(pyo3::exceptions::PyValueError::new_err(format!(
            "duration {duration} s must be in (0, 3600]"
        )))
    }
}

/// One session of the soak's random user (seed ``seed``, ``duration`` s of simulated time,
/// at most 3600) in ``world`` (``"rapier"``: the Rapier world with the stabilizer, and the
/// soak's shoves unless ``pushes`` is false; ``"kinematic"``: the robot is the plan, no
/// shoves). ``model``/``config``/``overrides`` as for ``Simulation``. Returns a flat dict
/// (SI units, radians): ``seed``, ``world``, ``duration_s``, ``simulated_s``, ``ticks``,
/// ``fell``, ``fall_time_s`` and ``fall_reason`` (``None`` without a fall), ``steps``,
/// ``recoveries``, ``step_rejections``, ``no_safe_steps``, ``refused_commands``,
/// ``failures``, ``pushes``, ``head_held_fraction``, ``head_follow_ratio``,
/// ``head_tracking_error_m``, ``head_tracking_error_max_m``, ``min_cop_margin_m`` (``None``
/// in the kinematic world), ``min_zmp_margin_m``, ``max_tilt_rad``, ``mean_step_length_m``,
/// ``mean_step_duration_s`` (NaN without steps), ``distance_m``, ``turned_rad``.
/// Deterministic: the same arguments give the same dict. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (seed, duration, *, world = "rapier", pushes = true, model = None, config = None, overrides = None))]
#[allow(clippy::too_many_arguments)]
pub fn run_session<'py>(
    py: Python<'py>,
    seed: u64,
    duration: f64,
    world: &str,
    pushes: bool,
    model: Option<&str>,
    config: Option<&str>,
    overrides: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let duration = duration_ok(duration)?;
    let world = SessionWorld::from_name(world)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    let config = load_config_with(model, config, overrides, false)?;
    let settings = SimulationSettings::for_config(&config).map_err(sim_error)?;
    let r = py
        .detach(|| run_session_record(config, settings, seed, duration, world, pushes))
        .map_err(sim_error)?;
    let d = PyDict::new(py);
    d.set_item("seed", r.seed)?;
    d.set_item("world", r.world)?;
    d.set_item("duration_s", r.duration_s)?;
    d.set_item("simulated_s", r.simulated_s)?;
    d.set_item("ticks", r.ticks)?;
    d.set_item("fell", r.fell)?;
    d.set_item("fall_time_s", r.fall_time_s)?;
    d.set_item("fall_reason", r.fall_reason)?;
    d.set_item("steps", r.steps)?;
    d.set_item("recoveries", r.recoveries)?;
    d.set_item("step_rejections", r.step_rejections)?;
    d.set_item("no_safe_steps", r.no_safe_steps)?;
    d.set_item("refused_commands", r.refused_commands)?;
    d.set_item("failures", r.failures)?;
    d.set_item("pushes", r.pushes)?;
    d.set_item("head_held_fraction", r.head_held_fraction)?;
    d.set_item("head_follow_ratio", r.head_follow_ratio)?;
    d.set_item("head_tracking_error_m", r.head_tracking_error_m)?;
    d.set_item("head_tracking_error_max_m", r.head_tracking_error_max_m)?;
    d.set_item("min_cop_margin_m", r.min_cop_margin_m)?;
    d.set_item("min_zmp_margin_m", r.min_zmp_margin_m)?;
    d.set_item("max_tilt_rad", r.max_tilt_rad)?;
    d.set_item("mean_step_length_m", r.mean_step_length_m)?;
    d.set_item("mean_step_duration_s", r.mean_step_duration_s)?;
    d.set_item("distance_m", r.distance_m)?;
    d.set_item("turned_rad", r.turned_rad)?;
    Ok(d)
}

/// Checks a robot config with ``overrides`` as ``Controller`` and ``Simulation`` would (every
/// parser of the file, then a controller built from it) without running anything; raises
/// ``ConfigError`` naming the bad key. Returns the robot's name.
#[pyfunction]
#[pyo3(signature = (model = None, config = None, overrides = None))]
pub fn check_config(
    model: Option<&str>,
    config: Option<&str>,
    overrides: Option<&Bound<'_, PyAny>>,
) -> PyResult<String> {
    let c = load_config_with(model, config, overrides, true)?;
    Ok(c.robot.config.name.clone())
}

/// The random user's intentions of seed ``seed`` over ``duration`` s, one (6,) row per 5 ms
/// tick: shape (T, 6), axes in [-1, 1]. ``run_session`` limits them by what it sees (the
/// head's height, pitch and roll), so a run of these rows open loop is not the session.
#[pyfunction]
pub fn random_steering<'py>(
    py: Python<'py>,
    seed: u64,
    duration: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let duration = duration_ok(duration)?;
    let cmds = random_session(seed, duration).commands(0.005);
    Ok(convert::array2(py, cmds.len(), 6, |i, j| cmds[i].axes[j]))
}

/// The soak's shoves of seed ``seed`` over ``duration`` s: a list of ``{"start": s,
/// "duration": s, "force": (3,) N}`` dicts (world frame, horizontal).
#[pyfunction]
pub fn random_pushes<'py>(
    py: Python<'py>,
    seed: u64,
    duration: f64,
) -> PyResult<Bound<'py, PyList>> {
    let duration = duration_ok(duration)?;
    let list = PyList::empty(py);
    for p in rs_random_pushes(seed, duration) {
        let d = PyDict::new(py);
        d.set_item("start", p.start)?;
        d.set_item("duration", p.duration)?;
        d.set_item("force", convert::array1(py, p.force.as_slice()))?;
        list.append(d)?;
    }
    Ok(list)
}
