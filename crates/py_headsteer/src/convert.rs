//! numpy ⇄ Rust conversion at the boundary, and the argument checks that go with it.
//!
//! Inputs: a numpy array must have dtype float64 (any memory order or strides; no silent
//! casts, a different dtype is a `TypeError`); a list or tuple is converted with
//! `numpy.asarray(x, dtype=float64)`. A wrong shape is a `ValueError` that names the expected
//! shape. Outputs are new C-ordered float64 arrays, never views of Rust memory.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use numpy::ndarray::Array2;
use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use wbik::Pose;

/// A configuration as returned to Python: joint positions `(nq,)` and base pose `(4, 4)`.
pub type Configuration<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// Tolerance on `RᵀR = I` and on the last row of a 4×4 pose.
const RIGID_TOLERANCE: f64 = 1e-6;

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// `obj` as a read-only float64 array; `expected` describes the wanted shape for messages.
pub fn f64_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    expected: &str,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let py = obj.py();
    if let Ok(arr) = obj.cast::<PyUntypedArray>() {
        let dtype = arr.dtype();
        if !dtype.is_equiv_to(&numpy::dtype::<f64>(py)) {
            return Err(PyTypeError::new_err(format!(
                "{name} must be a float64 array of shape {expected}, got dtype {dtype}"
            )));
        }
        return Ok(obj.cast::<PyArrayDyn<f64>>()?.readonly());
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let np = py.import("numpy")?;
        let converted =
            np.getattr("asarray")?.call1((obj, np.getattr("float64")?)).map_err(|e| {
                PyValueError::new_err(format!(
                    "{name} must be a float64 array of shape {expected}: {}",
                    e.value(py)
                ))
            })?;
        return Ok(converted.cast_into::<PyArrayDyn<f64>>()?.readonly());
    }
    Err(PyTypeError::new_err(format!(
        "{name} must be a float64 numpy array of shape {expected}, got {}",
        obj.get_type().name()?
    )))
}

/// The entries in row-major (logical) order: a plain copy when the array is C-contiguous,
/// an element-wise walk otherwise.
fn to_vec(view: &numpy::ndarray::ArrayViewD<'_, f64>) -> Vec<f64> {
    match view.as_slice() {
        Some(s) => s.to_vec(),
        None => view.iter().copied().collect(),
    }
}

/// A vector of exactly `n` entries.
pub fn vector(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    let expected = format!("({n},)");
    let arr = f64_array(obj, name, &expected)?;
    let view = arr.as_array();
    if view.shape() != [n] {
        return Err(PyValueError::new_err(format!(
            "{name} must have shape {expected}, got {}",
            shape_text(view.shape())
        )));
    }
    Ok(to_vec(&view))
}

/// A matrix of `cols` columns and any number of rows (at least one), row-major.
pub fn rows(obj: &Bound<'_, PyAny>, name: &str, cols: usize) -> PyResult<(usize, Vec<f64>)> {
    let expected = format!("(T, {cols})");
    let arr = f64_array(obj, name, &expected)?;
    let view = arr.as_array();
    match view.shape() {
        [t, c] if *c == cols && *t > 0 => Ok((*t, to_vec(&view))),
        s => Err(PyValueError::new_err(format!(
            "{name} must have shape {expected} with T >= 1, got {}",
            shape_text(s)
        ))),
    }
}

/// A time series of `(T,)` or `(T, 2)` samples (T ≥ 1): the values per axis, and whether the
/// input was one-dimensional.
pub fn series(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<Vec<f64>>, bool)> {
    let expected = "(T,) or (T, 2)";
    let arr = f64_array(obj, name, expected)?;
    let view = arr.as_array();
    match view.shape() {
        [t] if *t > 0 => Ok((vec![to_vec(&view)], true)),
        [t, 2] if *t > 0 => {
            let flat = to_vec(&view);
            let axis = |i: usize| flat.iter().skip(i).step_by(2).copied().collect();
            Ok((vec![axis(0), axis(1)], false))
        }
        s => Err(PyValueError::new_err(format!(
            "{name} must have shape {expected} with T >= 1, got {}",
            shape_text(s)
        ))),
    }
}

/// A rigid transform given as a 4×4 homogeneous matrix (rotation orthonormal with det +1 and
/// last row `[0, 0, 0, 1]`, to 1e-6).
pub fn pose(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Pose> {
    let arr = f64_array(obj, name, "(4, 4)")?;
    let view = arr.as_array();
    if view.shape() != [4, 4] {
        return Err(PyValueError::new_err(format!(
            "{name} must have shape (4, 4), got {}",
            shape_text(view.shape())
        )));
    }
    let m = |i: usize, j: usize| view[[i, j]];
    if view.iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!("{name} contains NaN or infinity")));
    }
    let r = Matrix3::from_fn(m);
    let orth = (r.transpose() * r - Matrix3::identity()).amax();
    let last =
        [m(3, 0), m(3, 1), m(3, 2), m(3, 3) - 1.0].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    if orth > RIGID_TOLERANCE || r.determinant() < 0.0 || last > RIGID_TOLERANCE {
        return Err(PyValueError::new_err(format!(
            "{name} must be a rigid transform: a 4x4 matrix [[R, p], [0, 0, 0, 1]] with R a \
             rotation (orthonormal, det +1)"
        )));
    }
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Isometry3::from_parts(Translation3::new(m(0, 3), m(1, 3), m(2, 3)), rotation))
}

/// The base pose argument: identity when `None`.
pub fn base(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Pose> {
    match obj {
        Some(o) if !o.is_none() => pose(o, "base"),
        _ => Ok(Pose::identity()),
    }
}

/// A finite float argument.
pub fn finite(value: f64, name: &str) -> PyResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PyValueError::new_err(format!("{name} must be finite, got {value}")))
    }
}

/// A new `(rows, cols)` array filled by `f(i, j)`.
pub fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    f: impl Fn(usize, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    PyArray2::from_owned_array(py, Array2::from_shape_fn((rows, cols), |(i, j)| f(i, j)))
}

/// A pose as a new 4×4 homogeneous matrix.
pub fn pose_array<'py>(py: Python<'py>, p: &Pose) -> Bound<'py, PyArray2<f64>> {
    let h = p.to_homogeneous();
    array2(py, 4, 4, |i, j| h[(i, j)])
}

/// A new 1-D array.
pub fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}
