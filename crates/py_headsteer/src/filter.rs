//! `MinJerkFilter`: `jerk_filter::MinJerkFilter`.

use jerk_filter::{Discretization, FilterSettings, Horizon};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors;

/// A bank of independent discrete minimum-jerk filters (Flash & Hogan), one per axis: the
/// smoothing of the 6D mouse input in Sreenivasa et al. 2009.
///
/// ``duration`` D (s) is the constant horizon, or the length of a receding-horizon move;
/// ``dt`` the tick (s); ``discretization`` ``"exact"`` (zero-order hold, stable for any
/// dt/D, the Rust default) or ``"paper"`` (the matrices printed in the paper, stable for
/// dt/D < 11/54); ``horizon`` ``"constant"`` (a third-order low-pass with lag 0.6·D − dt/2,
/// exact form) or ``"receding"`` (each target change starts a quintic move lasting D);
/// ``stop_time`` (s) the length of ``stop()``. Values keep the unit of the input (x), the
/// state holds x, its rate (x/s) and second rate (x/s²).
///
/// Raises ``FilterError`` for invalid settings.
#[pyclass(module = "headsteer")]
pub struct MinJerkFilter {
    inner: jerk_filter::MinJerkFilter,
}

fn discretization_name(d: Discretization) -> &'static str {
    match d {
        Discretization::Paper => "paper",
        Discretization::Exact => "exact",
    }
}

fn horizon_name(h: Horizon) -> &'static str {
    match h {
        Horizon::Constant => "constant",
        Horizon::Receding => "receding",
    }
}

impl MinJerkFilter {
    fn axes(&self) -> usize {
        self.inner.settings().axes
    }
}

#[pymethods]
impl MinJerkFilter {
    #[new]
    #[pyo3(signature = (duration, dt = 0.005, axes = 6, discretization = "exact", horizon = "constant", stop_time = 0.25))]
    fn py_new(
        duration: f64,
        dt: f64,
        axes: usize,
        discretization: &str,
        horizon: &str,
        stop_time: f64,
    ) -> PyResult<MinJerkFilter> {
        let discretization = match discretization {
            "paper" => Discretization::Paper,
            "exact" => Discretization::Exact,
            other => {
                return Err(PyValueError::new_err(format!(
                    "discretization must be \"paper\" or \"exact\", got {other:?}"
                )));
            }
        };
        let horizon = match horizon {
            "constant" => Horizon::Constant,
            "receding" => Horizon::Receding,
            other => {
                return Err(PyValueError::new_err(format!(
                    "horizon must be \"constant\" or \"receding\", got {other:?}"
                )));
            }
        };
        let settings = FilterSettings::builder()
            .duration(duration)
            .dt(dt)
            .axes(axes)
            .discretization(discretization)
            .horizon(horizon)
            .stop_time(stop_time)
            .build()
            .map_err(errors::filter)?;
        let inner = jerk_filter::MinJerkFilter::new(settings).map_err(errors::filter)?;
        Ok(MinJerkFilter { inner })
    }

    /// Advances every axis one tick towards ``target`` (shape ``(axes,)``) and returns the
    /// filtered values, a new ``(axes,)`` array. During a stop the target is checked but
    /// ignored. Raises ``FilterError`` for NaN/inf entries (the filter is then unchanged).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let target = convert::vector(target, "target", self.axes())?;
        let x = self.inner.step(&target).map_err(errors::filter)?;
        Ok(convert::array1(py, x))
    }

    /// Steps once per row of ``targets`` (shape ``(T, axes)``) and returns the filtered values,
    /// a new ``(T, axes)`` array; the same numbers as ``T`` calls of ``step``. Releases the
    /// GIL. If a row is refused (``FilterError`` naming the row), the filter is unchanged.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        targets: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let axes = self.axes();
        // The input is copied (Python may write to it while the GIL is released); the output
        // is written straight into a new array no Python code can see yet.
        let (t, data) = convert::rows(targets, "targets", axes)?;
        let out = PyArray2::<f64>::zeros(py, [t, axes], false);
        let mut guard = out.readwrite();
        let buffer = guard.as_slice_mut()?;
        let mut f = self.inner.clone();
        let result = py.detach(|| {
            for (k, (row, o)) in
                data.chunks_exact(axes).zip(buffer.chunks_exact_mut(axes)).enumerate()
            {
                match f.step(row) {
                    Ok(x) => o.copy_from_slice(x),
                    Err(e) => return Err((k, e)),
                }
            }
            Ok(())
        });
        drop(guard);
        match result {
            Ok(()) => {
                self.inner = f;
                Ok(out)
            }
            Err((k, e)) => Err(errors::FilterError::new_err(format!("targets row {k}: {e}"))),
        }
    }

    /// Starts the paper's stop: every axis goes to 0 in ``stop_time`` seconds by a quintic
    /// from its current state; targets are ignored until the output is 0 and a non-zero
    /// target arrives.
    fn stop(&mut self) {
        self.inner.stop();
    }

    /// Puts every axis at rest at ``position`` (shape ``(axes,)``) and cancels any stop or
    /// move. Raises ``FilterError`` for NaN/inf entries.
    fn reset(&mut self, position: &Bound<'_, PyAny>) -> PyResult<()> {
        let position = convert::vector(position, "position", self.axes())?;
        self.inner.reset(&position).map_err(errors::filter)
    }

    /// True when a stop was requested and every axis has reached 0 with zero rate.
    #[getter]
    fn is_stopped(&self) -> bool {
        self.inner.is_stopped()
    }

    /// The state of every axis, a new ``(axes, 3)`` array of rows ``[x, x', x'']`` (input
    /// unit, per s, per s²).
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s = self.inner.state();
        convert::array2(py, s.len(), 3, |i, j| s[i][j])
    }

    /// The filtered value of every axis as last returned by ``step``, shape ``(axes,)``.
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, self.inner.position())
    }

    /// Duration D (s): the constant horizon, or the length of a receding-horizon move.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.settings().duration
    }

    /// The tick dt (s): one call of ``step`` advances the filter by dt.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.settings().dt
    }

    /// Number of independent axes (length of a target).
    #[getter]
    fn get_axes(&self) -> usize {
        self.axes()
    }

    /// The discretisation: ``"paper"`` (printed matrices) or ``"exact"`` (zero-order hold).
    #[getter]
    fn discretization(&self) -> &'static str {
        discretization_name(self.inner.settings().discretization)
    }

    /// The horizon mode: ``"constant"`` (low-pass) or ``"receding"`` (quintic moves).
    #[getter]
    fn horizon(&self) -> &'static str {
        horizon_name(self.inner.settings().horizon)
    }

    /// Time from ``stop()`` to zero output (s).
    #[getter]
    fn stop_time(&self) -> f64 {
        self.inner.settings().stop_time
    }

    /// Steady lag of the ramp response in constant-horizon mode (s): 0.6·D − dt/2 (exact),
    /// 0.6·D − dt (paper).
    #[getter]
    fn lag(&self) -> f64 {
        self.inner.settings().lag()
    }

    fn __repr__(&self) -> String {
        let s = self.inner.settings();
        format!(
            "MinJerkFilter(duration={}, dt={}, axes={}, discretization={:?}, horizon={:?}, stop_time={})",
            s.duration,
            s.dt,
            s.axes,
            discretization_name(s.discretization),
            horizon_name(s.horizon),
            s.stop_time
        )
    }
}
