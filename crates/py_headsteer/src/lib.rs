//! `headsteer._headsteer`, the Python extension module of headsteer (re-exported by the
//! `headsteer` package, see `python/headsteer/`).
//!
//! A thin layer: every number comes from the Rust crates (`wbik`, `jerk_filter`,
//! `zmp_preview`, and the root package's controller and Rapier simulation); this crate
//! converts numpy arrays, maps the Rust error enums onto a Python exception hierarchy and
//! releases the GIL around the long calls.

mod controller;
mod convert;
mod errors;
mod filter;
mod ik;
mod log;
mod model;
mod overrides;
mod preview;
mod session;
mod simulation;

use pyo3::prelude::*;

/// headsteer's Rust core: robot model and kinematics, minimum-jerk filter, ZMP preview
/// control, whole-body IK, the composed controller and its Rapier simulation. Units SI (m, kg,
/// s, rad); world z up, x forward.
#[pymodule]
fn _headsteer(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<model::RobotModel>()?;
    m.add_class::<filter::MinJerkFilter>()?;
    m.add_class::<preview::PreviewController>()?;
    m.add_class::<ik::WholeBodyIk>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_function(wrap_pyfunction!(controller::scenario, m)?)?;
    m.add_function(wrap_pyfunction!(controller::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(log::read_log, m)?)?;
    m.add_function(wrap_pyfunction!(session::run_session, m)?)?;
    m.add_function(wrap_pyfunction!(session::check_config, m)?)?;
    m.add_function(wrap_pyfunction!(session::random_steering, m)?)?;
    m.add_function(wrap_pyfunction!(session::random_pushes, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
