//! `PreviewController`: `zmp_preview` gains, tracking of a ZMP reference, footstep patterns.

use std::sync::Arc;

use nalgebra::Vector2;
use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use zmp_preview::{
    ComState, Feet, Foot, FootPose, Footstep, GaitSettings, Pattern, PreviewError, PreviewGains,
    PreviewSettings, SupportPhase,
};

use crate::convert;
use crate::errors;

/// Kajita's ZMP preview controller on the cart-table model (ICRA 2003), for one set of
/// settings: CoM height ``com_height`` z_c (m), period ``dt`` (s), preview horizon
/// ``preview_steps`` N (samples, N·dt seconds), weights ``q`` on the squared ZMP error and
/// ``r`` on the squared jerk increment, ``gravity`` (m/s²). Defaults are HRP-2's.
/// The gains are computed once, at construction.
///
/// Raises ``PreviewError`` for invalid settings.
#[pyclass(module = "headsteer", frozen)]
pub struct PreviewController {
    gains: Arc<PreviewGains>,
}

/// One axis of [`track`]: the cart-table model from rest above `refs[0]`, with the summed ZMP
/// error starting at zero and the reference holding its last value past the end. Positions
/// are relative to `refs[0]` inside the loop (the robot has stood there since ever).
///
/// Glue over `CartTable::step` and the gains, here until `zmp_preview` offers the tracking of
/// an arbitrary reference itself.
fn foot_name(f: &str) -> PyResult<Foot> {
    match f {
        "left" => Ok(Foot::Left),
        "right" => Ok(Foot::Right),
        other => {
            Err(PyValueError::new_err(format!("foot must be \"left\" or \"right\", got {other:?}")))
        }
    }
}

fn foot_pose(obj: Option<&Bound<'_, PyAny>>, name: &str, default: FootPose) -> PyResult<FootPose> {
    match obj {
        Some(o) if !o.is_none() => {
            let v = convert::vector(o, name, 3)?;
            Ok(FootPose::new(v[0], v[1], v[2]))
        }
        _ => Ok(default),
    }
}

fn gait_settings(gait: Option<&Bound<'_, PyDict>>) -> PyResult<GaitSettings> {
    let mut g = GaitSettings::default();
    let Some(d) = gait else { return Ok(g) };
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let v: f64 = v.extract()?;
        let field = match key.as_str() {
            "single_support" => &mut g.single_support,
            "double_support" => &mut g.double_support,
            "initial_double_support" => &mut g.initial_double_support,
            "final_double_support" => &mut g.final_double_support,
            "step_height" => &mut g.step_height,
            "sole_length" => &mut g.sole_length,
            "sole_width" => &mut g.sole_width,
            "max_step_length" => &mut g.max_step_length,
            "max_relative_yaw" => &mut g.max_relative_yaw,
            "max_step_rise" => &mut g.max_step_rise,
            "min_sole_gap" => &mut g.min_sole_gap,
            "settle_position_tolerance" => &mut g.settle_position_tolerance,
            "settle_velocity_tolerance" => &mut g.settle_velocity_tolerance,
            other => {
                return Err(PyValueError::new_err(format!(
                    "unknown gait setting {other:?}; known: single_support, double_support, \
                     initial_double_support, final_double_support, step_height, sole_length, \
                     sole_width, max_step_length, max_relative_yaw, max_step_rise, min_sole_gap, \
                     settle_position_tolerance, settle_velocity_tolerance"
                )));
            }
        };
        *field = v;
    }
    Ok(g)
}

fn pattern_dict<'py>(py: Python<'py>, p: &Pattern) -> PyResult<Bound<'py, PyDict>> {
    let s = &p.samples;
    let n = s.len();
    let d = PyDict::new(py);
    let xy = |f: &dyn Fn(usize) -> Vector2<f64>| convert::array2(py, n, 2, |i, j| f(i)[j]);
    let foot = |f: &dyn Fn(usize) -> FootPose| {
        convert::array2(py, n, 4, |i, j| {
            let pose = f(i);
            if j < 3 { pose.position[j] } else { pose.yaw }
        })
    };
    d.set_item("time", convert::array1(py, &s.iter().map(|x| x.time).collect::<Vec<_>>()))?;
    d.set_item("com", xy(&|i| s[i].com.position))?;
    d.set_item("com_velocity", xy(&|i| s[i].com.velocity))?;
    d.set_item("com_acceleration", xy(&|i| s[i].com.acceleration))?;
    d.set_item("zmp", xy(&|i| s[i].zmp))?;
    d.set_item("zmp_ref", xy(&|i| s[i].zmp_ref))?;
    d.set_item("left_foot", foot(&|i| s[i].left_foot))?;
    d.set_item("right_foot", foot(&|i| s[i].right_foot))?;
    let support: Vec<i64> = s
        .iter()
        .map(|x| match x.phase {
            SupportPhase::DoubleSupport => 0,
            SupportPhase::SingleSupport { support: Foot::Left } => 1,
            SupportPhase::SingleSupport { support: Foot::Right } => 2,
        })
        .collect();
    d.set_item("support", PyArray1::from_vec(py, support))?;
    let steps: Vec<i64> = s.iter().map(|x| x.step_index as i64).collect();
    d.set_item("step_index", PyArray1::from_vec(py, steps))?;
    d.set_item("settled", p.settled)?;
    d.set_item("dt", p.dt)?;
    Ok(d)
}

#[pymethods]
impl PreviewController {
    #[new]
    #[pyo3(signature = (com_height = 0.814, dt = 0.005, preview_steps = 320, q = 1.0, r = 1e-6, gravity = 9.81))]
    fn py_new(
        py: Python<'_>,
        com_height: f64,
        dt: f64,
        preview_steps: usize,
        q: f64,
        r: f64,
        gravity: f64,
    ) -> PyResult<PreviewController> {
        let settings = PreviewSettings::builder()
            .com_height(com_height)
            .dt(dt)
            .preview_steps(preview_steps)
            .q(q)
            .r(r)
            .gravity(gravity)
            .build()
            .map_err(errors::preview)?;
        // Long horizons (up to 100 000 samples) take a while: release the GIL.
        let gains = py.detach(move || PreviewGains::compute(&settings)).map_err(errors::preview)?;
        Ok(PreviewController { gains: Arc::new(gains) })
    }

    /// The preview law ``u(k) = −gi Σe − gx·x(k) − Σ_j gp[j−1] p_ref(k+j)`` as a new dict:
    /// ``gi`` (float), ``gx`` (``(3,)``, on ``[c, c', c'']``), ``gp`` (``(N,)``), and ``p``,
    /// the 4×4 solution of the augmented Riccati equation.
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let g = &self.gains;
        let d = PyDict::new(py);
        d.set_item("gi", g.gi)?;
        d.set_item("gx", convert::array1(py, &g.gx))?;
        d.set_item("gp", convert::array1(py, &g.gp))?;
        d.set_item("p", convert::array2(py, 4, 4, |i, j| g.p[(i, j)]))?;
        Ok(d)
    }

    /// CoM height z_c of the cart-table model, above the ground (m).
    #[getter]
    fn com_height(&self) -> f64 {
        self.gains.settings().com_height
    }

    /// Sampling period dt of the controller and of references (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.gains.settings().dt
    }

    /// Preview horizon N (samples; N·dt seconds of future reference).
    #[getter]
    fn preview_steps(&self) -> usize {
        self.gains.settings().preview_steps
    }

    /// Weight Q of the squared ZMP error in the cost (1/m²).
    #[getter]
    fn q(&self) -> f64 {
        self.gains.settings().q
    }

    /// Weight R of the squared jerk increment in the cost (s⁶/m²).
    #[getter]
    fn r(&self) -> f64 {
        self.gains.settings().r
    }

    /// Gravitational acceleration g of the cart-table model (m/s²).
    #[getter]
    fn gravity(&self) -> f64 {
        self.gains.settings().gravity
    }

    /// Relative residual of the Riccati equation at the computed P.
    #[getter]
    fn riccati_residual(&self) -> f64 {
        self.gains.residual()
    }

    /// Tracks a ZMP reference ``zmp_ref`` (m) sampled every ``dt``, shape ``(T,)`` (one axis)
    /// or ``(T, 2)`` (x and y, independent). The CoM starts at rest above ``zmp_ref[0]``, the
    /// summed error at 0; past the end the reference holds its last value. Returns a new dict
    /// with ``com`` and ``zmp`` (the cart-table ZMP), arrays of the shape of ``zmp_ref``,
    /// sample k before the jerk of tick k is applied, and ``time`` (``(T,)``, s). Releases the
    /// GIL. Raises ``PreviewError`` for NaN/inf in the reference.
    fn track<'py>(
        &self,
        py: Python<'py>,
        zmp_ref: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (axes, one_d) = convert::series(zmp_ref, "zmp_ref")?;
        if axes.iter().flatten().any(|x| !x.is_finite()) {
            return Err(errors::preview(PreviewError::NonFinite { what: "zmp_ref" }));
        }
        let gains = self.gains.clone();
        let t = axes[0].len();
        let (com, zmp) = py
            .detach(move || -> Result<_, PreviewError> {
                let refs: Vec<Vector2<f64>> = (0..t)
                    .map(|k| Vector2::new(axes[0][k], axes.get(1).map_or(0.0, |y| y[k])))
                    .collect();
                let start = ComState::at_rest(refs.first().copied().unwrap_or_else(Vector2::zeros));
                let samples = zmp_preview::track(&gains, start, &refs)?;
                let pick =
                    |f: &dyn Fn(&zmp_preview::TrackSample) -> Vector2<f64>| -> Vec<Vec<f64>> {
                        (0..axes.len()).map(|i| samples.iter().map(|s| f(s)[i]).collect()).collect()
                    };
                Ok((pick(&|s| s.com.position), pick(&|s| s.zmp)))
            })
            .map_err(errors::preview)?;
        let d = PyDict::new(py);
        let out = |v: &Vec<Vec<f64>>| -> Bound<'py, PyAny> {
            if one_d {
                convert::array1(py, &v[0]).into_any()
            } else {
                convert::array2(py, t, 2, |k, i| v[i][k]).into_any()
            }
        };
        d.set_item("com", out(&com))?;
        d.set_item("zmp", out(&zmp))?;
        let dt = self.gains.settings().dt;
        d.set_item(
            "time",
            convert::array1(py, &(0..t).map(|k| k as f64 * dt).collect::<Vec<_>>()),
        )?;
        Ok(d)
    }

    /// The walking pattern of a footstep plan (``zmp_preview::generate``): ``steps`` is a
    /// sequence of ``(foot, x, y, yaw)`` with foot ``"left"`` or ``"right"`` (landing sole
    /// centre, m; yaw about world z, rad). ``left``/``right`` are the initial sole poses
    /// ``(x, y, yaw)`` (default side by side 0.19 m apart around the origin), ``com`` the
    /// initial CoM ground position ``(2,)`` at rest (default: between the feet), ``gait`` a dict
    /// of ``GaitSettings`` fields (s, m, rad; e.g. ``single_support``, ``double_support``,
    /// ``step_height``). Runs until the CoM has settled after the last step.
    ///
    /// Returns a new dict of per-sample arrays: ``time`` ``(T,)``; ``com``, ``com_velocity``,
    /// ``com_acceleration``, ``zmp``, ``zmp_ref`` ``(T, 2)``; ``left_foot``, ``right_foot``
    /// ``(T, 4)`` rows ``[x, y, z, yaw]``; ``support`` ``(T,)`` int (0 double support, 1 left
    /// foot supports, 2 right foot supports); ``step_index`` ``(T,)`` int; and ``settled``
    /// (bool), ``dt``. Releases the GIL. Raises ``PreviewError`` for a rejected step.
    #[pyo3(signature = (steps, left = None, right = None, com = None, gait = None))]
    fn generate_walk<'py>(
        &self,
        py: Python<'py>,
        steps: &Bound<'py, PyAny>,
        left: Option<&Bound<'py, PyAny>>,
        right: Option<&Bound<'py, PyAny>>,
        com: Option<&Bound<'py, PyAny>>,
        gait: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let stance = Feet::side_by_side(Vector2::zeros(), 0.0, 0.19);
        let feet = Feet {
            left: foot_pose(left, "left", stance.left)?,
            right: foot_pose(right, "right", stance.right)?,
        };
        let com = match com {
            Some(c) if !c.is_none() => {
                let v = convert::vector(c, "com", 2)?;
                Vector2::new(v[0], v[1])
            }
            _ => feet.center(),
        };
        let mut plan = Vec::new();
        for item in steps.try_iter()? {
            let item = item?;
            let (foot, x, y, yaw): (String, f64, f64, f64) = item.extract().map_err(|_| {
                PyTypeError::new_err(
                    "each step must be a tuple (foot, x, y, yaw) with foot \"left\" or \"right\"",
                )
            })?;
            plan.push(Footstep::new(foot_name(&foot)?, x, y, yaw));
        }
        let gait = gait_settings(gait)?;
        let gains = self.gains.clone();
        let pattern = py
            .detach(move || {
                zmp_preview::generate_with_gains(&gains, &gait, ComState::at_rest(com), feet, &plan)
            })
            .map_err(errors::preview)?;
        pattern_dict(py, &pattern)
    }

    fn __repr__(&self) -> String {
        let s = self.gains.settings();
        format!(
            "PreviewController(com_height={}, dt={}, preview_steps={}, q={}, r={}, gravity={})",
            s.com_height, s.dt, s.preview_steps, s.q, s.r, s.gravity
        )
    }
}
