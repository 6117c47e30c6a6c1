//! The paper's stack: feet > centre of mass > head > posture, built from a robot config.
//!
//! [`PaperStack`] owns its [`WholeBodyIk`] and hands out only read access to it: the task
//! kinds, sizes and the row weights that switch tasks on and off are the stack's invariants,
//! changed only through its own setters.

use std::sync::Arc;

use nalgebra::{UnitQuaternion, Vector3};
use zmp_preview::Foot;

use super::{
    ComAxes, IkError, IkSettings, LevelReport, Method, StackSettings, Task, TaskId, TaskKind,
    WholeBodyIk,
};
use crate::config::Robot;
use crate::model::{Model, Pose};

/// The handles of the paper stack's tasks, to read the tasks through [`PaperStack::ik`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StackTasks {
    /// Left sole pose task (level 1).
    pub left_sole: TaskId,
    /// Right sole pose task (level 1).
    pub right_sole: TaskId,
    /// Left sole as a swing foot (level 2, beside the CoM), weight 0 until
    /// [`PaperStack::set_swing`] selects it.
    pub left_swing: TaskId,
    /// Right sole as a swing foot (level 2).
    pub right_swing: TaskId,
    /// CoM ground-projection task (level 2).
    pub com_xy: TaskId,
    /// CoM height task (level 2), weight 0 (inactive) until [`PaperStack::set_com_height`].
    pub com_z: TaskId,
    /// Head pose task (level 3).
    pub head: TaskId,
    /// Joint posture task (level 4).
    pub posture: TaskId,
    /// Waist orientation task (level 4).
    pub waist: TaskId,
}

impl StackTasks {
    /// A sole's pose task in the top level.
    pub fn sole(&self, foot: Foot) -> TaskId {
        match foot {
            Foot::Left => self.left_sole,
            Foot::Right => self.right_sole,
        }
    }

    /// A sole's swing-foot task in the CoM level.
    pub fn swing(&self, foot: Foot) -> TaskId {
        match foot {
            Foot::Left => self.left_swing,
            Foot::Right => self.right_swing,
        }
    }
}

/// The paper's four-level stack.
///
/// 1. both soles hold their poses;
/// 2. the CoM's ground projection (and, if its weight is set, its height);
/// 3. the head frame's pose;
/// 4. the joints towards half-sitting and the waist upright.
///
/// Targets start at the given configuration; move them with the setters. The setters of
/// targets the stack built itself cannot fail; [`PaperStack::set_posture`] checks its length.
#[derive(Debug)]
pub struct PaperStack {
    ik: WholeBodyIk,
    tasks: StackTasks,
}

/// A setter on one of the stack's own tasks, whose kind and size `PaperStack::new` fixed.
fn own(result: Result<(), IkError>) {
    debug_assert!(result.is_ok(), "a stack task refused its own setter: {result:?}");
}

impl PaperStack {
    /// Builds the stack for `robot` at the configuration `(base, q)`: feet held where they
    /// are, CoM over the midpoint of the soles, head where it is, posture half-sitting.
    /// The feet and CoM levels are re-projected after every step: `settings.correction_levels`
    /// is replaced by 2. Both settings are checked.
    pub fn new(
        robot: &Robot,
        base: &Pose,
        q: &[f64],
        settings: IkSettings,
        gains: &StackSettings,
    ) -> Result<PaperStack, IkError> {
        gains.validate()?;
        let model = Arc::new(robot.model.clone());
        let mut data = crate::Data::new(&model);
        model.forward_kinematics(&mut data, base, q)?;
        let (l, r) = robot.config.sole_ids(&model)?;
        let head_id = model.frame_id(&robot.config.frames.head)?;
        let waist_id = model.frame_id(&robot.config.frames.waist)?;
        let (pl, pr) = (*data.frame_pose(l), *data.frame_pose(r));
        let centre = (pl.translation.vector + pr.translation.vector) / 2.0;
        let com = data.com();
        let half_sitting = robot.config.half_sitting_q(&model)?;
        let waist_rot = data.frame_pose(waist_id).rotation;
        // Re-project feet and CoM (then the feet once more, see `correction_levels`).
        let settings = IkSettings { correction_levels: 2, ..settings };
        let mut ik = WholeBodyIk::new(model.clone(), settings)?;
        for (j, lo, hi) in robot.config.ik_limits(&model)? {
            ik.set_position_limits(j, lo, hi)?;
        }
        let mut weights = vec![1.0; model.nv()];
        for (j, w) in weights[6..].iter_mut().enumerate() {
            let moves = |f| model.support(f).contains(&j);
            if !(moves(l) || moves(r) || moves(head_id)) {
                *w = gains.arm_weight;
            }
        }
        ik.set_velocity_weights(&weights)?;
        let feet = ik.add_level(gains.hard_damping)?;
        let com_level = ik.add_level(gains.hard_damping)?;
        let head_level = ik.add_level(gains.head_damping)?;
        let posture_level = ik.add_level(gains.posture_damping)?;
        let left_sole = ik.add_task(feet, Task::frame_pose(l, pl).with_gain(gains.feet_gain))?;
        let right_sole = ik.add_task(feet, Task::frame_pose(r, pr).with_gain(gains.feet_gain))?;
        let com_xy = ik.add_task(
            com_level,
            Task::com(ComAxes::Xy, Vector3::new(centre.x, centre.y, com.z))
                .with_gain(gains.com_gain),
        )?;
        let com_z = ik.add_task(
            com_level,
            Task::com(ComAxes::Z, com).with_gain(gains.com_gain).with_weights(&[0.0]),
        )?;
        let left_swing = ik.add_task(
            com_level,
            Task::frame_pose(l, pl).with_gain(gains.feet_gain).with_weights(&[0.0; 6]),
        )?;
        let right_swing = ik.add_task(
            com_level,
            Task::frame_pose(r, pr).with_gain(gains.feet_gain).with_weights(&[0.0; 6]),
        )?;
        let head = ik.add_task(
            head_level,
            Task::frame_pose(head_id, *data.frame_pose(head_id)).with_gain(gains.head_gain),
        )?;
        // Arms hold their posture firmly: otherwise the least-squares posture level trades arm
        // swings (which shift the CoM) for smaller leg and torso errors.
        // The torso (joints that move the head but no sole) is held more firmly than the legs.
        let posture_weights: Vec<f64> = (0..model.nq())
            .map(|j| {
                let moves = |f| model.support(f).contains(&j);
                if weights[6 + j] > 1.0 {
                    weights[6 + j]
                } else if moves(head_id) && !moves(l) && !moves(r) {
                    gains.torso_posture_weight
                } else {
                    1.0
                }
            })
            .collect();
        let posture = ik.add_task(
            posture_level,
            Task::posture(half_sitting)
                .with_gain(gains.posture_gain)
                .with_weights(&posture_weights),
        )?;
        let waist = ik.add_task(
            posture_level,
            Task::frame_orientation(waist_id, upright(&waist_rot))
                .with_gain(gains.posture_gain)
                .with_weights(&[gains.waist_weight; 3]),
        )?;
        let tasks = StackTasks {
            left_sole,
            right_sole,
            left_swing,
            right_swing,
            com_xy,
            com_z,
            head,
            posture,
            waist,
        };
        Ok(PaperStack { ik, tasks })
    }

    /// The IK, to read: reports, velocity, model, settings, tasks (by [`PaperStack::tasks`]).
    pub fn ik(&self) -> &WholeBodyIk {
        &self.ik
    }

    /// The handles of the stack's tasks.
    pub fn tasks(&self) -> StackTasks {
        self.tasks
    }

    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        self.ik.model()
    }

    /// One IK tick at `(base, q)`, integrated over `dt` (see [`WholeBodyIk::tick`]); on error
    /// `base` and `q` are left unchanged.
    pub fn tick(&mut self, base: &mut Pose, q: &mut [f64]) -> Result<&[LevelReport], IkError> {
        self.ik.tick(base, q)
    }

    /// Solves the hierarchy at `(base, q)` without integrating (see [`WholeBodyIk::solve`]).
    pub fn solve(&mut self, base: &Pose, q: &[f64]) -> Result<(), IkError> {
        self.ik.solve(base, q)
    }

    /// Replaces the solution method (e.g. to compare paths).
    pub fn set_method(&mut self, method: Method) {
        self.ik.set_method(method);
    }

    /// Narrows joint `joint`'s position limits for the IK (see
    /// [`WholeBodyIk::set_position_limits`]).
    pub fn set_position_limits(
        &mut self,
        joint: usize,
        lower: f64,
        upper: f64,
    ) -> Result<(), IkError> {
        self.ik.set_position_limits(joint, lower, upper)
    }

    /// Sets the head target pose (world).
    pub fn set_head_target(&mut self, pose: Pose) {
        own(self.ik.set_pose_target(self.tasks.head, pose));
    }

    /// The head target pose (world).
    pub fn head_target(&self) -> Pose {
        match &self.ik.tasks[self.tasks.head.0].kind {
            TaskKind::FramePose { target, .. } => *target,
            // `new` made the head a pose task, and nothing changes a task's kind.
            other => unreachable!("the head task is a {} task", other.name()),
        }
    }

    /// Tracks (`true`, the default) or releases the head's position: rows 0..3 of the head
    /// pose task weighted 1 or 0. Its orientation is always tracked. The controller releases
    /// the position while stepping, when only head yaw and pitch follow the user.
    pub fn set_head_position_tracked(&mut self, on: bool) {
        let w = if on { 1.0 } else { 0.0 };
        for r in 0..3 {
            own(self.ik.set_row_weight(self.tasks.head, r, w));
        }
    }

    /// Sets the CoM ground target (world x, y; m).
    pub fn set_com_xy(&mut self, x: f64, y: f64) {
        own(self.ik.set_com_target(self.tasks.com_xy, Vector3::new(x, y, 0.0)));
    }

    /// Sets the CoM ground velocity fed forward (m/s, world x, y), e.g. from the preview
    /// controller's CoM trajectory.
    pub fn set_com_velocity(&mut self, vx: f64, vy: f64) {
        own(self.ik.set_feedforward(self.tasks.com_xy, &[vx, vy]));
    }

    /// Activates the CoM height task with a target height (m, world z); `None` releases it.
    pub fn set_com_height(&mut self, z: Option<f64>) {
        let id = self.tasks.com_z;
        match z {
            Some(z) => {
                own(self.ik.set_com_target(id, Vector3::new(0.0, 0.0, z)));
                own(self.ik.set_weights(id, &[1.0]));
            }
            None => own(self.ik.set_weights(id, &[0.0])),
        }
    }

    /// Sets a sole's target pose (world), in both its tasks (held and swing).
    pub fn set_sole_target(&mut self, foot: Foot, pose: Pose) {
        own(self.ik.set_pose_target(self.tasks.sole(foot), pose));
        own(self.ik.set_pose_target(self.tasks.swing(foot), pose));
    }

    /// Which foot swings: `None` keeps both soles in the top level (standing, double
    /// support); `Some(foot)` moves that sole down to the CoM level for a single support on
    /// the other, so the supporting foot is strictly above it and never gives way when the
    /// swing leg meets a joint limit.
    pub fn set_swing(&mut self, swing: Option<Foot>) {
        let w = |on: bool| if on { [1.0; 6] } else { [0.0; 6] };
        for foot in [Foot::Left, Foot::Right] {
            let swings = swing == Some(foot);
            own(self.ik.set_weights(self.tasks.sole(foot), &w(!swings)));
            own(self.ik.set_weights(self.tasks.swing(foot), &w(swings)));
        }
    }

    /// Sets the waist's target yaw (rad, world z); the waist is kept upright.
    pub fn set_waist_yaw(&mut self, yaw: f64) {
        let rot = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
        own(self.ik.set_pose_target(self.tasks.waist, Pose::from_parts(Default::default(), rot)));
    }

    /// Sets the posture reference (q order, `nq` entries; else [`IkError::Size`]).
    pub fn set_posture(&mut self, q: &[f64]) -> Result<(), IkError> {
        self.ik.set_posture_target(self.tasks.posture, q)
    }
}

/// The orientation with the same heading as `r` and no tilt.
fn upright(r: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let x = r * Vector3::x();
    UnitQuaternion::from_euler_angles(0.0, 0.0, x.y.atan2(x.x))
}
