//! `read_log`: a run's MCAP file as dicts of numpy arrays (`runlog::LogFile`).

use numpy::{PyArray1, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use runlog::{LogError, LogFile};

use crate::convert;
use crate::errors;

fn pose_matrix(p: &runlog::Pose) -> nalgebra::Matrix4<f64> {
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        p.orientation.w,
        p.orientation.x,
        p.orientation.y,
        p.orientation.z,
    ));
    let t = nalgebra::Translation3::new(p.position.x, p.position.y, p.position.z);
    nalgebra::Isometry3::from_parts(t, q).to_homogeneous()
}

fn poses<'py>(py: Python<'py>, m: &[nalgebra::Matrix4<f64>]) -> Bound<'py, PyArray3<f64>> {
    PyArray3::from_owned_array(
        py,
        numpy::ndarray::Array3::from_shape_fn((m.len(), 4, 4), |(i, r, c)| m[i][(r, c)]),
    )
}

fn inputs<'py>(
    py: Python<'py>,
    msgs: &[runlog::InputMsg],
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_iter(py, msgs.iter().map(|m| m.tick as f64 * dt)))?;
    d.set_item(
        "axes",
        convert::array2(py, msgs.len(), 6, |i, j| msgs[i].axes[j].unwrap_or(f64::NAN)),
    )?;
    d.set_item("buttons", PyArray1::from_iter(py, msgs.iter().map(|m| i64::from(m.buttons))))?;
    Ok(d)
}

/// Reads a run log (``headsteer run --log``, the demo's ``out/*.mcap``) into dicts of new numpy
/// arrays, one per channel, for plotting:
///
/// - ``meta``: ``scenario``, ``description``, ``world``, ``scene`` (the Rapier world's scene by
///   name, ``None`` when not recorded), ``robot``, ``dt`` (s), ``joint_names``;
/// - ``input_raw``, ``input_filtered``: ``t`` (T,) s, ``axes`` (T, 6) (x y z roll pitch yaw; NaN
///   where the raw value was not finite), ``buttons`` (T,);
/// - ``state``: ``t`` (T+1,) s from the initial state, ``phase`` (list of str), ``steps``,
///   ``com`` (T+1, 3) m, ``zmp`` (T+1, 2) m, ``q`` (T+1, nq) rad, ``base``, ``head``,
///   ``head_target`` (T+1, 4, 4), ``refused`` (T+1,) bool;
/// - ``footsteps``: ``planned`` (K, 4) rows ``[foot (0 left, 1 right), x, y, yaw]`` and
///   ``executed`` (int), as of the last change;
/// - ``log``: list of ``(t, level, message)``;
/// - ``sim`` (Rapier runs only, else empty): ``t``, ``q``, ``cop`` (T, 2) (NaN when no foot
///   is down), ``fell`` (T,) bool.
///
/// Raises ``HeadsteerError`` with a one-line reason for a missing, truncated or damaged file,
/// or one that is not a headsteer log.
#[pyfunction]
pub fn read_log<'py>(py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyDict>> {
    let path = path.to_string();
    let file: LogFile = py.detach(move || LogFile::read(&path)).map_err(log_error)?;
    // The control period of the run, from the config stored in the file.
    let dt = file.meta.config().map_err(log_error)?.controller.dt;
    let out = PyDict::new(py);

    let meta = PyDict::new(py);
    meta.set_item("scenario", &file.meta.scenario)?;
    meta.set_item("description", &file.meta.description)?;
    meta.set_item("world", &file.meta.world)?;
    meta.set_item("scene", file.meta.scene.as_deref())?;
    meta.set_item("robot", &file.meta.robot)?;
    meta.set_item("dt", dt)?;
    meta.set_item("joint_names", file.meta.joint_names.clone())?;
    out.set_item("meta", meta)?;
    out.set_item("input_raw", inputs(py, &file.raw, dt)?)?;
    out.set_item("input_filtered", inputs(py, &file.filtered, dt)?)?;

    let st = &file.states;
    let n = st.len();
    let nq = file.meta.joint_names.len();
    let state = PyDict::new(py);
    state.set_item("t", PyArray1::from_iter(py, st.iter().map(|s| s.time)))?;
    state.set_item("phase", st.iter().map(|s| s.phase.clone()).collect::<Vec<_>>())?;
    state.set_item("steps", PyArray1::from_iter(py, st.iter().map(|s| s.steps as i64)))?;
    state.set_item(
        "com",
        convert::array2(py, n, 3, |i, j| [st[i].com.x, st[i].com.y, st[i].com.z][j]),
    )?;
    state.set_item("zmp", convert::array2(py, n, 2, |i, j| [st[i].zmp.x, st[i].zmp.y][j]))?;
    state.set_item("q", convert::array2(py, n, nq, |i, j| st[i].q[j]))?;
    let m = |f: &dyn Fn(&runlog::ControllerStateMsg) -> &runlog::Pose| {
        st.iter().map(|s| pose_matrix(f(s))).collect::<Vec<_>>()
    };
    state.set_item("base", poses(py, &m(&|s| &s.base)))?;
    state.set_item("head", poses(py, &m(&|s| &s.head)))?;
    state.set_item("head_target", poses(py, &m(&|s| &s.head_target)))?;
    state.set_item("refused", PyArray1::from_iter(py, st.iter().map(|s| s.refused)))?;
    out.set_item("state", state)?;

    let steps = PyDict::new(py);
    let last = file.footsteps.last();
    let planned = last.map_or(&[][..], |f| &f.planned[..]);
    steps.set_item(
        "planned",
        convert::array2(py, planned.len(), 4, |i, j| {
            let s = &planned[i];
            let right = matches!(s.foot, runlog::FootName::Right);
            [f64::from(u8::from(right)), s.position.x, s.position.y, s.yaw][j]
        }),
    )?;
    steps.set_item("executed", last.map_or(0, |f| f.executed))?;
    out.set_item("footsteps", steps)?;

    let logs = PyList::empty(py);
    for l in &file.logs {
        let t = f64::from(l.timestamp.sec) + f64::from(l.timestamp.nsec) * 1e-9;
        logs.append((t, l.level, l.message.clone()))?;
    }
    out.set_item("log", logs)?;

    let sim = PyDict::new(py);
    let sm = &file.sim;
    if !sm.is_empty() {
        let ns = sm.len();
        let nqs = sm[0].q.len();
        sim.set_item("t", PyArray1::from_iter(py, sm.iter().map(|s| s.tick as f64 * dt)))?;
        sim.set_item(
            "q",
            convert::array2(py, ns, nqs, |i, j| sm[i].q.get(j).copied().unwrap_or(f64::NAN)),
        )?;
        sim.set_item(
            "cop",
            convert::array2(py, ns, 2, |i, j| {
                sm[i].cop.as_ref().map_or(f64::NAN, |c| [c.x, c.y][j])
            }),
        )?;
        sim.set_item("fell", PyArray1::from_iter(py, sm.iter().map(|s| s.fell)))?;
    }
    out.set_item("sim", sim)?;
    Ok(out)
}

fn log_error(e: LogError) -> PyErr {
    errors::headsteer_error(e.to_string())
}
