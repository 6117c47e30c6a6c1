//! Tasks as plain data: what to track, how hard (gain), how the rows of a task weigh against
//! each other inside its level, and a target that may change every tick.

use nalgebra::{Unit, UnitQuaternion, Vector3};

use crate::model::{FrameId, Pose};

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

/// A task: a kind with its target, a gain and per-row weights.
///
/// Each tick the task asks for the velocity `gain · error + feedforward` in task space.
/// With `gain = 1/dt` a reachable error is corrected in one tick.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// What is tracked.
    pub kind: TaskKind,
    /// Error gain (1/s).
    pub gain: f64,
    /// Weight of each row inside the task's level (cost is `Σ wᵢ rᵢ²`); length = rows.
    pub weights: Vec<f64>,
    /// Feed-forward task velocity (same rows as the task: m/s, rad/s), zero by default.
    pub feedforward: Vec<f64>,
}

impl Task {
    fn new(kind: TaskKind, rows: usize) -> Task {
        Task { kind, gain: 100.0, weights: vec![1.0; rows], feedforward: vec![0.0; rows] }
    }

    /// A 6D pose task.
    pub fn frame_pose(frame: FrameId, target: Pose) -> Task {
        Task::new(TaskKind::FramePose { frame, target }, 6)
    }

    /// A position task.
    pub fn frame_position(frame: FrameId, target: Vector3<f64>) -> Task {
        Task::new(TaskKind::FramePosition { frame, target }, 3)
    }

    /// An orientation task.
    pub fn frame_orientation(frame: FrameId, target: UnitQuaternion<f64>) -> Task {
        Task::new(TaskKind::FrameOrientation { frame, target }, 3)
    }

    /// A gaze (axis-alignment) task.
    pub fn gaze(frame: FrameId, axis: Unit<Vector3<f64>>, direction: Unit<Vector3<f64>>) -> Task {
        Task::new(TaskKind::Gaze { frame, axis, direction }, 2)
    }

    /// A centre-of-mass task.
    pub fn com(axes: ComAxes, target: Vector3<f64>) -> Task {
        Task::new(TaskKind::Com { axes, target }, axes.rows().len())
    }

    /// A posture task over all joints.
    pub fn posture(target: Vec<f64>) -> Task {
        let n = target.len();
        Task::new(TaskKind::Posture { target }, n)
    }

    /// Sets the gain (1/s).
    pub fn with_gain(mut self, gain: f64) -> Task {
        self.gain = gain;
        self
    }

    /// Sets the per-row weights.
    pub fn with_weights(mut self, weights: &[f64]) -> Task {
        self.weights = weights.to_vec();
        self
    }

    /// Number of rows the task contributes.
    pub fn rows(&self) -> usize {
        match &self.kind {
            TaskKind::FramePose { .. } => 6,
            TaskKind::FramePosition { .. } | TaskKind::FrameOrientation { .. } => 3,
            TaskKind::Gaze { .. } => 2,
            TaskKind::Com { axes, .. } => axes.rows().len(),
            TaskKind::Posture { target } => target.len(),
        }
    }

    /// Replaces the target pose of a pose task (other kinds: position or orientation part).
    pub fn set_pose_target(&mut self, pose: Pose) {
        match &mut self.kind {
            TaskKind::FramePose { target, .. } => *target = pose,
            TaskKind::FramePosition { target, .. } => *target = pose.translation.vector,
            TaskKind::FrameOrientation { target, .. } => *target = pose.rotation,
            _ => {}
        }
    }

    /// Replaces the target of a CoM task.
    pub fn set_com_target(&mut self, com: Vector3<f64>) {
        if let TaskKind::Com { target, .. } = &mut self.kind {
            *target = com;
        }
    }

    /// Replaces the direction of a gaze task.
    pub fn set_gaze_direction(&mut self, dir: Unit<Vector3<f64>>) {
        if let TaskKind::Gaze { direction, .. } = &mut self.kind {
            *direction = dir;
        }
    }

    /// Replaces the reference of a posture task (same length).
    pub fn set_posture_target(&mut self, q: &[f64]) {
        if let TaskKind::Posture { target } = &mut self.kind
            && target.len() == q.len()
        {
            target.copy_from_slice(q);
        }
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
