//! The Python exception hierarchy and the mapping of the Rust error enums onto it.
//!
//! ```text
//! HeadsteerError (Exception)
//!  ├─ ModelError     wbik::ModelError (URDF, frames, joints, vector lengths, non-finite input)
//!  ├─ ConfigError    robot config (TOML) problems, ModelError::Config, invalid IK settings
//!  ├─ SolverError    wbik::ik::IkError (QP failure, non-finite solution, invalid task)
//!  ├─ FilterError    jerk_filter::FilterError
//!  ├─ PreviewError   zmp_preview::PreviewError
//!  ├─ ScenarioError  an unknown scenario or a bad script
//!  └─ SimulationError the Rapier world refused a step (sim_rapier::SimError at run time)
//! ```
//!
//! Wrong array types and shapes are refused before Rust sees them, with `TypeError` and
//! `ValueError` (see `convert`).

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    headsteer,
    HeadsteerError,
    PyException,
    "Base class of every error raised by headsteer's Rust code."
);
create_exception!(
    headsteer,
    ModelError,
    HeadsteerError,
    "The robot model refused something: unreadable or invalid URDF, unknown frame or joint, \
     a vector of the wrong length or with NaN/inf entries."
);
create_exception!(
    headsteer,
    ConfigError,
    HeadsteerError,
    "A robot config (TOML) is missing, unreadable or does not fit the URDF, or settings are \
     invalid (e.g. IK settings)."
);
create_exception!(
    headsteer,
    SolverError,
    HeadsteerError,
    "The whole-body IK could not solve a tick; the configuration was left unchanged."
);
create_exception!(
    headsteer,
    FilterError,
    HeadsteerError,
    "The minimum-jerk filter refused its settings or an input; the filter is unchanged."
);
create_exception!(
    headsteer,
    PreviewError,
    HeadsteerError,
    "ZMP preview control refused its settings, a reference or a footstep."
);

create_exception!(
    headsteer,
    ScenarioError,
    HeadsteerError,
    "An unknown scenario, or a script that is not rows of `t, x, y, z, roll, pitch, yaw`."
);

create_exception!(
    headsteer,
    SimulationError,
    HeadsteerError,
    "The Rapier world refused a step (e.g. a non-finite joint command); the world was left as \
     it was before that step."
);

/// Registers the exception classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HeadsteerError", py.get_type::<HeadsteerError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    m.add("FilterError", py.get_type::<FilterError>())?;
    m.add("PreviewError", py.get_type::<PreviewError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    Ok(())
}

/// A model error; its `Config` variant is a [`ConfigError`].
pub fn model(e: wbik::ModelError) -> PyErr {
    use wbik::ModelError as E;
    // Whatever file and place it was found at.
    let config = matches!(e.inner(), E::Config(_));
    if config { ConfigError::new_err(e.to_string()) } else { ModelError::new_err(e.to_string()) }
}

/// Any error met while reading or checking a robot config.
pub fn config(e: wbik::ModelError) -> PyErr {
    ConfigError::new_err(e.to_string())
}

/// An IK error.
pub fn ik(e: wbik::ik::IkError) -> PyErr {
    use wbik::ik::IkError;
    match e {
        IkError::Model(m) => model(m),
        IkError::Settings(_) | IkError::Damping(_) => ConfigError::new_err(e.to_string()),
        IkError::Task(_)
        | IkError::WrongKind { .. }
        | IkError::Size { .. }
        | IkError::UnknownLevel { .. }
        | IkError::UnknownTask { .. }
        | IkError::NonFinite(_)
        | IkError::Solver { .. } => SolverError::new_err(e.to_string()),
    }
}

/// A filter error.
pub fn filter(e: jerk_filter::FilterError) -> PyErr {
    FilterError::new_err(e.to_string())
}

/// A problem without a more specific class (e.g. an unreadable log file).
pub fn headsteer_error(msg: String) -> PyErr {
    HeadsteerError::new_err(msg)
}

/// A model problem described in words.
pub fn model_message(msg: &str) -> PyErr {
    ModelError::new_err(msg.to_string())
}

/// A run-time error of the simulated world.
pub fn simulation(msg: String) -> PyErr {
    SimulationError::new_err(msg)
}

/// A config problem described in words.
pub fn config_message(msg: &str) -> PyErr {
    ConfigError::new_err(msg.to_string())
}

/// An error of the composed controller or of a scenario.
pub fn controller(e: controller::ControllerError) -> PyErr {
    use controller::ControllerError as E;
    match e {
        E::Model(m) => model(m),
        E::Ik(i) => ik(i),
        E::Filter(f) => filter(f),
        E::Preview(p) => preview(p),
        E::Stepper(_) | E::Config(_) | E::Settings(_) | E::InFile { .. } => {
            ConfigError::new_err(e.to_string())
        }
        E::Command(_) => pyo3::exceptions::PyValueError::new_err(e.to_string()),
        E::Scenario(_) => ScenarioError::new_err(e.to_string()),
    }
}

/// A preview-control error.
pub fn preview(e: zmp_preview::PreviewError) -> PyErr {
    PreviewError::new_err(e.to_string())
}
