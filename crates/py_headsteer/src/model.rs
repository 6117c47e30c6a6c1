//! `RobotModel`: `wbik::Model` (+ optional `RobotConfig`) with per-call kinematics.

use std::path::PathBuf;
use std::sync::Mutex;

use nalgebra::{Matrix3xX, Matrix6xX};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wbik::{Data, Model, Pose, Robot, RobotConfig};

use crate::convert;
use crate::errors;

/// Per-evaluation scratch, reused so a call allocates only its output array.
struct Scratch {
    data: Data,
    jac6: Matrix6xX<f64>,
    jcom: Matrix3xX<f64>,
}

/// A robot: kinematic tree on a floating base (from URDF), plus, when loaded with one, the
/// robot config (TOML) that names the controller's frames and the half-sitting posture.
///
/// Units: m, kg, rad. World frame z up, x forward. ``q`` is the joint vector of shape
/// ``(nq,)`` in ``joint_names`` order; ``base`` the floating base's pose in the world as a
/// 4×4 homogeneous matrix (identity when omitted). Jacobians have ``6 + nq`` columns: base
/// linear velocity (of the base origin, world axes), base angular velocity (world axes), then
/// the joint velocities.
#[pyclass(module = "headsteer", frozen)]
pub struct RobotModel {
    pub(crate) model: Model,
    pub(crate) config: Option<RobotConfig>,
    urdf: String,
    scratch: Mutex<Scratch>,
}

impl RobotModel {
    fn new(model: Model, config: Option<RobotConfig>, urdf: String) -> RobotModel {
        let scratch = Scratch {
            data: Data::new(&model),
            jac6: Matrix6xX::zeros(model.nv()),
            jcom: Matrix3xX::zeros(model.nv()),
        };
        RobotModel { model, config, urdf, scratch: Mutex::new(scratch) }
    }

    /// The config, or a `ConfigError` naming `what` needed it.
    fn config(&self, what: &str) -> PyResult<&RobotConfig> {
        self.config.as_ref().ok_or_else(|| {
            errors::ConfigError::new_err(format!(
                "{what} needs a robot config: use RobotModel.builtin() or \
                 RobotModel.from_urdf(path, config=...)"
            ))
        })
    }

    /// The model and config as a `wbik::Robot`, or a `ConfigError` without a config.
    pub(crate) fn robot(&self, what: &str) -> PyResult<Robot> {
        let config = self.config(what)?.clone();
        Ok(Robot { model: self.model.clone(), config, urdf: self.urdf.clone() })
    }

    /// Runs forward kinematics at `(base, q)` on the scratch, then `f` on it.
    fn eval<T>(
        &self,
        q: &Bound<'_, PyAny>,
        base: Option<&Bound<'_, PyAny>>,
        f: impl FnOnce(&Model, &mut Scratch) -> Result<T, wbik::ModelError>,
    ) -> PyResult<T> {
        let q = convert::vector(q, "q", self.model.nq())?;
        let base = convert::base(base)?;
        let mut s = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        self.model.forward_kinematics(&mut s.data, &base, &q).map_err(errors::model)?;
        f(&self.model, &mut s).map_err(errors::model)
    }
}

#[pymethods]
impl RobotModel {
    /// The project's built-in HRP-2-class humanoid (``hrp2c``: 30 joints, 58 kg), with its
    /// config.
    #[staticmethod]
    fn builtin() -> PyResult<RobotModel> {
        let robot = wbik::builtin::hrp2c().map_err(errors::model)?;
        Ok(RobotModel::new(robot.model, Some(robot.config), robot.urdf))
    }

    /// Loads a URDF file. With ``config`` (path to a robot TOML such as
    /// ``models/hrp2c/hrp2c.toml``; its own ``urdf`` entry is replaced by ``path``) the model
    /// also knows the controller's frames and half-sitting posture; without it only the
    /// kinematics work and ``half_sitting()`` and ``WholeBodyIk`` raise ``ConfigError``.
    ///
    /// Raises ``ModelError`` for URDF problems, ``ConfigError`` for config problems.
    #[staticmethod]
    #[pyo3(signature = (path, config = None))]
    fn from_urdf(path: PathBuf, config: Option<PathBuf>) -> PyResult<RobotModel> {
        let config = match config {
            Some(c) => {
                let mut cfg = RobotConfig::from_file(&c).map_err(errors::config)?;
                cfg.urdf = path.clone();
                Some(cfg)
            }
            None => None,
        };
        let urdf = std::fs::read_to_string(&path).map_err(|e| {
            errors::model(wbik::ModelError::Io { path: path.clone(), reason: e.to_string() })
        })?;
        let mut model = Model::from_urdf_str(&urdf).map_err(errors::model)?;
        if let Some(cfg) = &config {
            cfg.add_frames(&mut model).map_err(errors::config)?;
            cfg.validate(&model).map_err(errors::config)?;
        }
        Ok(RobotModel::new(model, config, urdf))
    }

    /// Robot name, from the URDF ``<robot name=...>``.
    #[getter]
    fn name(&self) -> String {
        self.model.name.clone()
    }

    /// Names of the actuated joints, in ``q`` order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joint_names().map(str::to_string).collect()
    }

    /// Names of every frame (one per URDF link), in URDF order.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// Number of actuated joints (length of ``q``).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Number of generalised velocities, ``6 + nq`` (columns of a Jacobian).
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Total mass of all links (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Joint limits in ``q`` order: a dict of ``(nq,)`` arrays ``lower``, ``upper`` (rad or m;
    /// ±inf for continuous joints), ``velocity`` (rad/s or m/s) and ``effort`` (N·m or N;
    /// inf when the URDF gives none).
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let limits: Vec<_> = self.model.joints().iter().map(|j| j.limits).collect();
        d.set_item(
            "lower",
            convert::array1(py, &limits.iter().map(|l| l.lower).collect::<Vec<_>>()),
        )?;
        d.set_item(
            "upper",
            convert::array1(py, &limits.iter().map(|l| l.upper).collect::<Vec<_>>()),
        )?;
        d.set_item(
            "velocity",
            convert::array1(py, &limits.iter().map(|l| l.velocity).collect::<Vec<_>>()),
        )?;
        d.set_item(
            "effort",
            convert::array1(py, &limits.iter().map(|l| l.effort).collect::<Vec<_>>()),
        )?;
        Ok(d)
    }

    /// Whether the model was loaded with a robot config.
    #[getter]
    fn has_config(&self) -> bool {
        self.config.is_some()
    }

    /// The config's frame names (keys ``base``, ``waist``, ``chest``, ``head``,
    /// ``head_camera``, ``left_sole``, ``right_sole``), or ``None`` without a config.
    #[getter]
    fn config_frames<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(cfg) = &self.config else { return Ok(None) };
        let f = &cfg.frames;
        let d = PyDict::new(py);
        for (k, v) in [
            ("base", &f.base),
            ("waist", &f.waist),
            ("chest", &f.chest),
            ("head", &f.head),
            ("head_camera", &f.head_camera),
            ("left_sole", &f.left_sole),
            ("right_sole", &f.right_sole),
        ] {
            d.set_item(k, v)?;
        }
        Ok(Some(d))
    }

    /// World pose of ``frame`` (a link name) at joint positions ``q`` (``(nq,)``) and base
    /// pose ``base`` (4×4, identity if ``None``): a new 4×4 homogeneous matrix (m).
    #[pyo3(signature = (frame, q, base = None))]
    fn frame_pose<'py>(
        &self,
        py: Python<'py>,
        frame: &str,
        q: &Bound<'py, PyAny>,
        base: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let id = self.model.frame_id(frame).map_err(errors::model)?;
        let p = self.eval(q, base, |_, s| Ok(*s.data.frame_pose(id)))?;
        Ok(convert::pose_array(py, &p))
    }

    /// Centre of mass in the world (m), shape ``(3,)``.
    #[pyo3(signature = (q, base = None))]
    fn com<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        base: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let c = self.eval(q, base, |_, s| Ok(s.data.com()))?;
        Ok(convert::array1(py, c.as_slice()))
    }

    /// Jacobian of ``frame``, shape ``(6, 6 + nq)``: rows are the linear velocity of the
    /// frame origin (m/s) then the angular velocity (rad/s), world axes; columns base linear,
    /// base angular (world axes), joints.
    #[pyo3(signature = (frame, q, base = None))]
    fn frame_jacobian<'py>(
        &self,
        py: Python<'py>,
        frame: &str,
        q: &Bound<'py, PyAny>,
        base: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let id = self.model.frame_id(frame).map_err(errors::model)?;
        let nv = self.model.nv();
        self.eval(q, base, |m, s| {
            m.frame_jacobian(&s.data, id, &mut s.jac6)?;
            Ok(convert::array2(py, 6, nv, |i, j| s.jac6[(i, j)]))
        })
    }

    /// Jacobian of the centre of mass, shape ``(3, 6 + nq)`` (m/s per unit velocity; same
    /// column layout as ``frame_jacobian``).
    #[pyo3(signature = (q, base = None))]
    fn com_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        base: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let nv = self.model.nv();
        self.eval(q, base, |m, s| {
            m.com_jacobian(&s.data, &mut s.jcom)?;
            Ok(convert::array2(py, 3, nv, |i, j| s.jcom[(i, j)]))
        })
    }

    /// Integrates the generalised velocity ``v`` (``(6 + nq,)``, layout as the Jacobian
    /// columns) over ``dt`` seconds from ``(q, base)``: the base moves on SE(3) (rotation
    /// ``exp(ω·dt)`` applied on the left, world axes), joints by ``v·dt``. Returns new
    /// ``(q, base)``.
    fn integrate<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        base: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<convert::Configuration<'py>> {
        let mut q = convert::vector(q, "q", self.model.nq())?;
        let mut b = convert::pose(base, "base")?;
        let v = convert::vector(v, "v", self.model.nv())?;
        self.model.integrate(&mut b, &mut q, &v, dt).map_err(errors::model)?;
        Ok((convert::array1(py, &q), convert::pose_array(py, &b)))
    }

    /// The half-sitting configuration ``(q, base)``: joint angles from the config (rad) and the
    /// base pose that puts both soles on the ground (z = 0), their midpoint at the world origin.
    /// Raises ``ConfigError`` when the model has no config.
    fn half_sitting<'py>(&self, py: Python<'py>) -> PyResult<convert::Configuration<'py>> {
        let (base, q): (Pose, Vec<f64>) =
            self.config("half_sitting()")?.half_sitting(&self.model).map_err(errors::model)?;
        Ok((convert::array1(py, &q), convert::pose_array(py, &base)))
    }

    fn __repr__(&self) -> String {
        format!(
            "RobotModel(name={:?}, nq={}, frames={}, total_mass={:.2} kg, config={})",
            self.model.name,
            self.model.nq(),
            self.model.frames().len(),
            self.model.total_mass(),
            if self.config.is_some() { "yes" } else { "no" }
        )
    }
}
