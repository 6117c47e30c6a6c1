//! `WholeBodyIk`: the paper's strict-priority stack, `wbik::ik::PaperStack`.

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wbik::ik::{
    IkSettings, IkSettingsBuilder, Method, PaperStack, StackSettings, StackSettingsBuilder,
};
use wbik::{Foot, Pose};

use crate::convert;
use crate::errors;
use crate::model::RobotModel;

/// Names of the stack's levels, highest priority first.
const LEVELS: [&str; 4] = ["feet", "com", "head", "posture"];

/// The paper's whole-body IK: four strict-priority levels, 1. both soles hold their poses,
/// 2. the CoM's ground projection (and its height once ``set_com_height`` is given),
/// 3. the head frame's pose, 4. joints towards half-sitting and the waist upright.
///
/// Built for ``model`` (which needs a config) at the configuration ``(q, base)`` (default:
/// half-sitting): the feet are held where they are, the CoM over the midpoint of the soles,
/// the head where it is. Move the targets with the setters, then call ``tick``.
///
/// The IK holds targets, not the configuration: ``tick(q, base)`` takes the configuration
/// and returns the next one as new arrays (inputs are never modified).
///
/// Keywords (unset ones keep the defaults of ``wbik``'s ``IkSettings`` and ``StackSettings``):
/// ``dt`` control period (s, 0.005); ``method`` ``"null_space"`` (default) or ``"clarabel"``;
/// ``limit_gain`` fraction of the distance to a joint limit one tick may close;
/// ``velocity_scale`` fraction of the URDF velocity limits used; gains (1/s) ``feet_gain``,
/// ``com_gain``, ``head_gain``, ``posture_gain``; dampings ``hard_damping`` (feet and CoM
/// levels), ``head_damping``, ``posture_damping``; weights ``waist_weight`` (waist orientation
/// against one joint in the posture level), ``arm_weight`` (velocity weight of the arm joints),
/// ``torso_posture_weight`` (posture weight of the torso joints). Gains, dampings and weights
/// must be finite and >= 0, ``arm_weight`` > 0.
///
/// Raises ``ConfigError`` without a config or for invalid settings.
#[pyclass(module = "headsteer")]
pub struct WholeBodyIk {
    stack: PaperStack,
    nq: usize,
}

impl WholeBodyIk {
    fn config_in(
        &self,
        q: &Bound<'_, PyAny>,
        base: &Bound<'_, PyAny>,
    ) -> PyResult<(Vec<f64>, Pose)> {
        Ok((convert::vector(q, "q", self.nq)?, convert::pose(base, "base")?))
    }
}

#[pymethods]
impl WholeBodyIk {
    #[new]
    #[pyo3(signature = (
        model, q = None, base = None, *, dt = None, method = "null_space", limit_gain = None,
        velocity_scale = None, feet_gain = None, com_gain = None, head_gain = None,
        posture_gain = None, hard_damping = None, head_damping = None, posture_damping = None,
        waist_weight = None, arm_weight = None, torso_posture_weight = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        model: PyRef<'_, RobotModel>,
        q: Option<&Bound<'_, PyAny>>,
        base: Option<&Bound<'_, PyAny>>,
        dt: Option<f64>,
        method: &str,
        limit_gain: Option<f64>,
        velocity_scale: Option<f64>,
        feet_gain: Option<f64>,
        com_gain: Option<f64>,
        head_gain: Option<f64>,
        posture_gain: Option<f64>,
        hard_damping: Option<f64>,
        head_damping: Option<f64>,
        posture_damping: Option<f64>,
        waist_weight: Option<f64>,
        arm_weight: Option<f64>,
        torso_posture_weight: Option<f64>,
    ) -> PyResult<WholeBodyIk> {
        let robot = model.robot("WholeBodyIk")?;
        let method = match method {
            "null_space" => Method::NullSpace,
            "clarabel" => Method::Clarabel,
            other => {
                return Err(PyValueError::new_err(format!(
                    "method must be \"null_space\" or \"clarabel\", got {other:?}"
                )));
            }
        };
        let nq = robot.model.nq();
        let (q, base) = match q {
            Some(q) if !q.is_none() => (convert::vector(q, "q", nq)?, convert::base(base)?),
            _ => {
                let (b, q) = robot.config.half_sitting(&robot.model).map_err(errors::model)?;
                let b = match base {
                    Some(o) if !o.is_none() => convert::pose(o, "base")?,
                    _ => b,
                };
                (q, b)
            }
        };
        // Unset keywords keep wbik's defaults; the builders check every value (ConfigError).
        type SetIk = fn(IkSettingsBuilder, f64) -> IkSettingsBuilder;
        let mut settings = IkSettings::builder().method(method);
        for (value, set) in [
            (dt, IkSettingsBuilder::dt as SetIk),
            (limit_gain, IkSettingsBuilder::limit_gain),
            (velocity_scale, IkSettingsBuilder::velocity_scale),
        ] {
            if let Some(v) = value {
                settings = set(settings, v);
            }
        }
        let settings = settings.build().map_err(errors::ik)?;
        type SetStack = fn(StackSettingsBuilder, f64) -> StackSettingsBuilder;
        let mut gains = StackSettings::builder();
        for (value, set) in [
            (feet_gain, StackSettingsBuilder::feet_gain as SetStack),
            (com_gain, StackSettingsBuilder::com_gain),
            (head_gain, StackSettingsBuilder::head_gain),
            (posture_gain, StackSettingsBuilder::posture_gain),
            (hard_damping, StackSettingsBuilder::hard_damping),
            (head_damping, StackSettingsBuilder::head_damping),
            (posture_damping, StackSettingsBuilder::posture_damping),
            (waist_weight, StackSettingsBuilder::waist_weight),
            (arm_weight, StackSettingsBuilder::arm_weight),
            (torso_posture_weight, StackSettingsBuilder::torso_posture_weight),
        ] {
            if let Some(v) = value {
                gains = set(gains, v);
            }
        }
        let gains = gains.build().map_err(errors::ik)?;
        let stack = PaperStack::new(&robot, &base, &q, settings, &gains).map_err(|e| match e {
            // At construction a refused task comes from the settings.
            wbik::ik::IkError::Task(_) => errors::ConfigError::new_err(e.to_string()),
            e => errors::ik(e),
        })?;
        Ok(WholeBodyIk { stack, nq })
    }

    /// Sets the head frame's target pose (4×4, world; m).
    fn set_head_target(&mut self, pose: &Bound<'_, PyAny>) -> PyResult<()> {
        self.stack.set_head_target(convert::pose(pose, "pose")?);
        Ok(())
    }

    /// The head frame's target pose, a new 4×4 array (world; m).
    #[getter]
    fn head_target<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::pose_array(py, &self.stack.head_target())
    }

    /// Sets the CoM's ground-projection target (world x, y; m).
    fn set_com_xy(&mut self, x: f64, y: f64) -> PyResult<()> {
        self.stack.set_com_xy(convert::finite(x, "x")?, convert::finite(y, "y")?);
        Ok(())
    }

    /// Activates the CoM height task with target ``z`` (m, world), e.g. to lower the body;
    /// ``None`` releases it.
    #[pyo3(signature = (z))]
    fn set_com_height(&mut self, z: Option<f64>) -> PyResult<()> {
        let z = z.map(|z| convert::finite(z, "z")).transpose()?;
        self.stack.set_com_height(z);
        Ok(())
    }

    /// Sets a sole's target pose (4×4, world; m): the left sole if ``left`` is true, else the
    /// right one.
    fn set_sole_target(&mut self, left: bool, pose: &Bound<'_, PyAny>) -> PyResult<()> {
        let foot = if left { Foot::Left } else { Foot::Right };
        self.stack.set_sole_target(foot, convert::pose(pose, "pose")?);
        Ok(())
    }

    /// Sets the waist's target yaw (rad, about world z); the waist is kept upright.
    fn set_waist_yaw(&mut self, yaw: f64) -> PyResult<()> {
        self.stack.set_waist_yaw(convert::finite(yaw, "yaw")?);
        Ok(())
    }

    /// Sets the posture reference, shape ``(nq,)`` (rad or m, ``q`` order).
    fn set_posture(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let q = convert::vector(q, "q", self.nq)?;
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!("q[{i}] is not finite")));
        }
        self.stack.set_posture(&q).map_err(errors::ik)
    }

    /// Narrows the position limits the IK keeps for joint ``name`` to ``[lower, upper]`` (rad
    /// or m), which must lie within the URDF's. The robot config's ``[ik_limits]`` are applied
    /// at construction (``hrp2c`` keeps its knees at 15° or more). Raises ``ModelError`` for
    /// an unknown joint, ``ValueError`` for an interval that is empty, not finite or outside
    /// the URDF limits; the limits are then unchanged.
    fn set_position_limits(&mut self, name: &str, lower: f64, upper: f64) -> PyResult<()> {
        let j = self.stack.model().joint_index(name).map_err(errors::model)?;
        self.stack
            .set_position_limits(j, lower, upper)
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The position limits the IK keeps, in ``q`` order: a dict of ``(nq,)`` arrays ``lower``
    /// and ``upper`` (rad or m), the URDF's narrowed by ``[ik_limits]`` and
    /// ``set_position_limits``.
    #[getter]
    fn position_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let limits = self.stack.ik().position_limits();
        let d = PyDict::new(py);
        d.set_item("lower", convert::array1(py, &limits.iter().map(|l| l.0).collect::<Vec<_>>()))?;
        d.set_item("upper", convert::array1(py, &limits.iter().map(|l| l.1).collect::<Vec<_>>()))?;
        Ok(d)
    }

    /// Runs ``ticks`` IK ticks (each solves the hierarchy at the current configuration and
    /// integrates over ``dt``) from ``(q, base)`` with the current targets, and returns the new
    /// ``(q, base)`` as new arrays. Releases the GIL. On error (``SolverError``,
    /// ``ModelError``) nothing is returned and the inputs are untouched.
    #[pyo3(signature = (q, base, ticks = 1))]
    fn tick<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        base: &Bound<'py, PyAny>,
        ticks: usize,
    ) -> PyResult<convert::Configuration<'py>> {
        let (mut q, mut base) = self.config_in(q, base)?;
        let stack = &mut self.stack;
        let (q, base) = py
            .detach(move || {
                for _ in 0..ticks {
                    stack.tick(&mut base, &mut q)?;
                }
                Ok((q, base))
            })
            .map_err(errors::ik)?;
        Ok((convert::array1(py, &q), convert::pose_array(py, &base)))
    }

    /// Solves the hierarchy at ``(q, base)`` without integrating and returns the generalised
    /// velocity, a new ``(6 + nq,)`` array (base linear m/s, base angular rad/s, world axes;
    /// joints).
    fn solve<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        base: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, base) = self.config_in(q, base)?;
        self.stack.solve(&base, &q).map_err(errors::ik)?;
        Ok(convert::array1(py, self.stack.ik().velocity()))
    }

    /// Generalised velocity of the last tick or solve, a new ``(6 + nq,)`` array.
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, self.stack.ik().velocity())
    }

    /// What each level did in the last tick, highest priority first: a list of dicts with
    /// ``level`` (``"feet"``, ``"com"``, ``"head"``, ``"posture"``), ``residual`` (weighted
    /// task residual, task-velocity units), ``rank`` (directions the level used),
    /// ``constrained`` (joint bounds were active) and ``qp_iterations``.
    #[getter]
    fn reports<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.stack
            .ik()
            .reports()
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let d = PyDict::new(py);
                d.set_item("level", LEVELS.get(i).copied().unwrap_or("extra"))?;
                d.set_item("residual", r.residual)?;
                d.set_item("rank", r.rank)?;
                d.set_item("constrained", r.constrained)?;
                d.set_item("qp_iterations", r.qp_iterations)?;
                Ok(d)
            })
            .collect()
    }

    /// Control period dt (s): each tick integrates the velocity over dt.
    #[getter]
    fn dt(&self) -> f64 {
        self.stack.ik().settings().dt
    }

    fn __repr__(&self) -> String {
        format!(
            "WholeBodyIk(nq={}, dt={}, levels={:?})",
            self.nq,
            self.stack.ik().settings().dt,
            LEVELS
        )
    }
}
