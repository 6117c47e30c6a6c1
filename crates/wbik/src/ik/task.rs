//! Tasks as plain data: what to track, how hard (gain), how the rows of a task weigh against
//! each other inside its level, and a target that may change every tick.
//!
//! Each kind lives here once: its row count ([`TaskKind::rows`]), its checks against the model
//! (`TaskKind::check`, run by `add_task`) and its rows, Jacobian and error, at a configuration
//! (`TaskKind::emit_rows`, run by every tick).

use nalgebra::{Matrix3xX, Matrix6xX, Unit, UnitQuaternion, Vector3};

use super::IkError;
use crate::kinematics::Data;
use crate::model::{FrameId, Model, Pose};

/// Which components of the centre of mass a [`TaskKind::Com`] task controls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ComAxes {
    /// Ground projection only (x, y).
    Xy,
    /// Height only.
    Z,
    /// All three.
    Xyz,
}

impl ComAxes {
    pub(crate) fn rows(self) -> &'static [usize] {
        match self {
            ComAxes::Xy => &[0, 1],
            ComAxes::Z => &[2],
            ComAxes::Xyz => &[0, 1, 2],
        }
    }
}

/// What a task tracks. Targets are in world coordinates (m, rad).
#[derive(Debug, Clone, PartialEq)]
pub enum TaskKind {
    /// Position and orientation of a frame (6 rows: linear then angular, world axes).
    FramePose {
        /// The frame.
        frame: FrameId,
        /// Target pose in the world.
        target: Pose,
    },
    /// Position of a frame's origin (3 rows).
    FramePosition {
        /// The frame.
        frame: FrameId,
        /// Target position in the world (m).
        target: Vector3<f64>,
    },
    /// Orientation of a frame (3 rows, world axes).
    FrameOrientation {
        /// The frame.
        frame: FrameId,
        /// Target orientation in the world.
        target: UnitQuaternion<f64>,
    },
    /// Point an axis of a frame along a world direction (2 rows: the rotation about the axis
    /// itself is left free). A gaze task when the frame is a camera.
    Gaze {
        /// The frame.
        frame: FrameId,
        /// The axis, in the frame's coordinates.
        axis: Unit<Vector3<f64>>,
        /// The wanted world direction of that axis.
        direction: Unit<Vector3<f64>>,
    },
    /// The centre of mass (1 to 3 rows).
    Com {
        /// Which components.
        axes: ComAxes,
        /// Target CoM in the world (m); unused components are ignored.
        target: Vector3<f64>,
    },
    /// Joint positions towards a reference (one row per joint).
    Posture {
        /// Reference joint positions, q order (rad or m).
        target: Vec<f64>,
    },
}

impl TaskKind {
    /// The kind's name in messages: "frame pose", "frame position", "frame orientation",
    /// "gaze", "CoM", "posture".
    pub fn name(&self) -> &'static str {
        match self {
            TaskKind::FramePose { .. } => "frame pose",
            TaskKind::FramePosition { .. } => "frame position",
            TaskKind::FrameOrientation { .. } => "frame orientation",
            TaskKind::Gaze { .. } => "gaze",
            TaskKind::Com { .. } => "CoM",
            TaskKind::Posture { .. } => "posture",
        }
    }

    /// Number of rows: 6 for a pose, 3 for a position or orientation, 2 for a gaze, 1 to 3 for
    /// the CoM, one a joint for a posture.
    pub fn rows(&self) -> usize {
        match self {
            TaskKind::FramePose { .. } => 6,
            TaskKind::FramePosition { .. } | TaskKind::FrameOrientation { .. } => 3,
            TaskKind::Gaze { .. } => 2,
            TaskKind::Com { axes, .. } => axes.rows().len(),
            TaskKind::Posture { target } => target.len(),
        }
    }

    /// Checks the kind against `model`: the frame exists, a posture has one entry a joint.
    pub(crate) fn check(&self, model: &Model) -> Result<(), IkError> {
        let check_frame = |f: FrameId| {
            if f.0 < model.frames().len() {
                Ok(())
            } else {
                Err(IkError::Task(format!("frame #{} does not exist", f.0)))
            }
        };
        match self {
            TaskKind::FramePose { frame, .. }
            | TaskKind::FramePosition { frame, .. }
            | TaskKind::FrameOrientation { frame, .. }
            | TaskKind::Gaze { frame, .. } => check_frame(*frame)?,
            TaskKind::Posture { target } if target.len() != model.nq() => {
                return Err(IkError::Task(format!(
                    "posture target has {} entries, the model {}",
                    target.len(),
                    model.nq()
                )));
            }
            _ => {}
        }
        Ok(())
    }

    /// Evaluates the rows at `data` (the kinematics of the joint positions `q`): for each row
    /// `r`, `put(r, coeff, error)`, where `coeff(c)` is the row's Jacobian entry for velocity
    /// `c` (world axes) and `error` the target minus the current value (m, rad; a rotation
    /// error is the axis-angle vector of target · current⁻¹). `jac6` and `jcom` are scratch.
    pub(crate) fn emit_rows<F>(
        &self,
        model: &Model,
        data: &Data,
        q: &[f64],
        jac6: &mut Matrix6xX<f64>,
        jcom: &mut Matrix3xX<f64>,
        put: &mut F,
    ) -> Result<(), IkError>
    where
        F: FnMut(usize, &dyn Fn(usize) -> f64, f64),
    {
        match self {
            TaskKind::FramePose { frame, target } => {
                model.frame_jacobian(data, *frame, jac6)?;
                let cur = data.frame_pose(*frame);
                let lin = target.translation.vector - cur.translation.vector;
                let ang = (target.rotation * cur.rotation.inverse()).scaled_axis();
                for r in 0..6 {
                    let e = if r < 3 { lin[r] } else { ang[r - 3] };
                    put(r, &|c| jac6[(r, c)], e);
                }
            }
            TaskKind::FramePosition { frame, target } => {
                model.frame_jacobian(data, *frame, jac6)?;
                let lin = target - data.frame_pose(*frame).translation.vector;
                for r in 0..3 {
                    put(r, &|c| jac6[(r, c)], lin[r]);
                }
            }
            TaskKind::FrameOrientation { frame, target } => {
                model.frame_jacobian(data, *frame, jac6)?;
                let ang = (target * data.frame_pose(*frame).rotation.inverse()).scaled_axis();
                for r in 0..3 {
                    put(r, &|c| jac6[(3 + r, c)], ang[r]);
                }
            }
            TaskKind::Gaze { frame, axis, direction } => {
                model.frame_jacobian(data, *frame, jac6)?;
                let aw = data.frame_pose(*frame).rotation * axis.into_inner();
                let d = direction.into_inner();
                let cross = aw.cross(&d);
                let angle = cross.norm().atan2(aw.dot(&d));
                // Two directions orthogonal to the axis: rotations that move it.
                let helper = if aw.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
                let u1 = aw.cross(&helper).normalize();
                let u2 = aw.cross(&u1);
                let err = if cross.norm() > 1e-12 {
                    cross.normalize() * angle
                } else if angle > 1.0 {
                    u1 * angle
                } else {
                    Vector3::zeros()
                };
                for (r, u) in [u1, u2].iter().enumerate() {
                    put(
                        r,
                        &|c| u.x * jac6[(3, c)] + u.y * jac6[(4, c)] + u.z * jac6[(5, c)],
                        u.dot(&err),
                    );
                }
            }
            TaskKind::Com { axes, target } => {
                model.com_jacobian(data, jcom)?;
                let e = target - data.com();
                for (r, &ax) in axes.rows().iter().enumerate() {
                    put(r, &|c| jcom[(ax, c)], e[ax]);
                }
            }
            TaskKind::Posture { target } => {
                for (j, (qt, qj)) in target.iter().zip(q).enumerate() {
                    put(j, &|c| if c == 6 + j { 1.0 } else { 0.0 }, qt - qj);
                }
            }
        }
        Ok(())
    }
}

/// A task: a kind with its target, a gain and per-row weights.
///
/// Each tick the task asks for the velocity `gain · error + feedforward` in task space.
/// With `gain = 1/dt` a reachable error is corrected in one tick.
///
/// Plain data: build one with the constructors and `with_*`, and hand it to
/// [`super::WholeBodyIk::add_task`], which checks it against the model. After that the IK owns
/// it and changes it only through its validated setters (by [`super::TaskId`]), so the sizes
/// stay those of the kind. The setters refuse a wrong kind or size at once; a non-finite target
/// or feed-forward (which arrive every tick, from outside) is refused by the next tick
/// ([`IkError::NonFinite`]), which then leaves the configuration unchanged.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// What is tracked.
    pub kind: TaskKind,
    /// Error gain (1/s), finite and ≥ 0.
    pub gain: f64,
    /// Weight of each row inside the task's level (cost is `Σ wᵢ rᵢ²`), finite and ≥ 0;
    /// length = rows. A zero weight switches its row off.
    pub weights: Vec<f64>,
    /// Feed-forward task velocity (same rows as the task: m/s, rad/s), zero by default.
    pub feedforward: Vec<f64>,
}

impl Task {
    fn new(kind: TaskKind) -> Task {
        let rows = kind.rows();
        Task { kind, gain: 100.0, weights: vec![1.0; rows], feedforward: vec![0.0; rows] }
    }

    /// A 6D pose task.
    pub fn frame_pose(frame: FrameId, target: Pose) -> Task {
        Task::new(TaskKind::FramePose { frame, target })
    }

    /// A position task.
    pub fn frame_position(frame: FrameId, target: Vector3<f64>) -> Task {
        Task::new(TaskKind::FramePosition { frame, target })
    }

    /// An orientation task.
    pub fn frame_orientation(frame: FrameId, target: UnitQuaternion<f64>) -> Task {
        Task::new(TaskKind::FrameOrientation { frame, target })
    }

    /// A gaze (axis-alignment) task.
    pub fn gaze(frame: FrameId, axis: Unit<Vector3<f64>>, direction: Unit<Vector3<f64>>) -> Task {
        Task::new(TaskKind::Gaze { frame, axis, direction })
    }

    /// A centre-of-mass task.
    pub fn com(axes: ComAxes, target: Vector3<f64>) -> Task {
        Task::new(TaskKind::Com { axes, target })
    }

    /// A posture task over all joints.
    pub fn posture(target: Vec<f64>) -> Task {
        Task::new(TaskKind::Posture { target })
    }

    /// Sets the gain (1/s); checked by `add_task`.
    pub fn with_gain(mut self, gain: f64) -> Task {
        self.gain = gain;
        self
    }

    /// Sets the per-row weights; checked by `add_task`.
    pub fn with_weights(mut self, weights: &[f64]) -> Task {
        self.weights = weights.to_vec();
        self
    }

    /// Number of rows the task contributes.
    pub fn rows(&self) -> usize {
        self.kind.rows()
    }

    /// Checks the task against `model`: the sizes of weights and feed-forward, the signs of
    /// gain and weights, and the kind (see [`TaskKind::check`]).
    pub(crate) fn check(&self, model: &Model) -> Result<(), IkError> {
        let rows = self.rows();
        size("weights", rows, self.weights.len())?;
        size("feedforward", rows, self.feedforward.len())?;
        check_gain(self.gain)?;
        check_weights(&self.weights)?;
        self.kind.check(model)
    }

    /// Replaces the target of a pose task; of a position task, with the pose's translation;
    /// of an orientation task, with its rotation (world). Other kinds: [`IkError::WrongKind`].
    pub fn set_pose_target(&mut self, pose: Pose) -> Result<(), IkError> {
        match &mut self.kind {
            TaskKind::FramePose { target, .. } => *target = pose,
            TaskKind::FramePosition { target, .. } => *target = pose.translation.vector,
            TaskKind::FrameOrientation { target, .. } => *target = pose.rotation,
            other => return Err(wrong_kind("a pose target", other)),
        }
        Ok(())
    }

    /// Replaces the target of a CoM task (world, m; components the task does not control are
    /// ignored).
    pub fn set_com_target(&mut self, com: Vector3<f64>) -> Result<(), IkError> {
        match &mut self.kind {
            TaskKind::Com { target, .. } => *target = com,
            other => return Err(wrong_kind("a CoM target", other)),
        }
        Ok(())
    }

    /// Replaces the world direction of a gaze task.
    pub fn set_gaze_direction(&mut self, dir: Unit<Vector3<f64>>) -> Result<(), IkError> {
        match &mut self.kind {
            TaskKind::Gaze { direction, .. } => *direction = dir,
            other => return Err(wrong_kind("a gaze direction", other)),
        }
        Ok(())
    }

    /// Replaces the reference of a posture task (q order, same length).
    pub fn set_posture_target(&mut self, q: &[f64]) -> Result<(), IkError> {
        match &mut self.kind {
            TaskKind::Posture { target } => {
                size("posture target", target.len(), q.len())?;
                target.copy_from_slice(q);
            }
            other => return Err(wrong_kind("a posture target", other)),
        }
        Ok(())
    }

    /// Replaces the gain (1/s; finite, ≥ 0).
    pub fn set_gain(&mut self, gain: f64) -> Result<(), IkError> {
        check_gain(gain)?;
        self.gain = gain;
        Ok(())
    }

    /// Replaces the row weights (one per row; finite, ≥ 0; 0 switches a row off).
    pub fn set_weights(&mut self, weights: &[f64]) -> Result<(), IkError> {
        size("weights", self.weights.len(), weights.len())?;
        check_weights(weights)?;
        self.weights.copy_from_slice(weights);
        Ok(())
    }

    /// Replaces the weight of row `row` (finite, ≥ 0; 0 switches the row off).
    pub fn set_row_weight(&mut self, row: usize, weight: f64) -> Result<(), IkError> {
        let rows = self.weights.len();
        if row >= rows {
            return Err(IkError::Task(format!("row {row} of a task with {rows} rows")));
        }
        check_weights(&[weight])?;
        self.weights[row] = weight;
        Ok(())
    }

    /// Replaces the feed-forward task velocity (one per row: m/s, rad/s).
    pub fn set_feedforward(&mut self, feedforward: &[f64]) -> Result<(), IkError> {
        size("feedforward", self.feedforward.len(), feedforward.len())?;
        self.feedforward.copy_from_slice(feedforward);
        Ok(())
    }

    /// Whether every number in the task is finite.
    pub(crate) fn is_finite(&self) -> bool {
        let fin = |s: &[f64]| s.iter().all(|x| x.is_finite());
        let kind_ok = match &self.kind {
            TaskKind::FramePose { target, .. } => {
                fin(target.translation.vector.as_slice()) && fin(target.rotation.coords.as_slice())
            }
            TaskKind::FramePosition { target, .. } => fin(target.as_slice()),
            TaskKind::FrameOrientation { target, .. } => fin(target.coords.as_slice()),
            TaskKind::Gaze { axis, direction, .. } => {
                fin(axis.as_slice()) && fin(direction.as_slice())
            }
            TaskKind::Com { target, .. } => fin(target.as_slice()),
            TaskKind::Posture { target } => fin(target),
        };
        kind_ok && self.gain.is_finite() && fin(&self.weights) && fin(&self.feedforward)
    }
}

fn wrong_kind(setter: &'static str, kind: &TaskKind) -> IkError {
    IkError::WrongKind { setter, kind: kind.name() }
}

fn size(what: &'static str, expected: usize, got: usize) -> Result<(), IkError> {
    if expected == got { Ok(()) } else { Err(IkError::Size { what, expected, got }) }
}

fn check_gain(gain: f64) -> Result<(), IkError> {
    if gain.is_finite() && gain >= 0.0 {
        Ok(())
    } else {
        Err(IkError::Task(format!("gain {gain} must be finite and >= 0")))
    }
}

fn check_weights(weights: &[f64]) -> Result<(), IkError> {
    match weights.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
        None => Ok(()),
        Some(w) => Err(IkError::Task(format!("weight {w} must be finite and >= 0"))),
    }
}
