//! The paper's stack: feet > centre of mass > head > posture, built from a robot config.

use std::sync::Arc;

use nalgebra::{UnitQuaternion, Vector3};

use super::{ComAxes, IkError, IkSettings, Task, TaskId, WholeBodyIk};
use crate::config::Robot;
use crate::model::Pose;

/// Gains (1/s) and dampings of the paper's stack. Defaults are documented per field.
#[derive(Debug, Clone, PartialEq)]
pub struct StackSettings {
    /// Sole pose gain (default 100: half the error closed each 5 ms tick).
    pub feet_gain: f64,
    /// CoM gain (default 100).
    pub com_gain: f64,
    /// Head pose gain (default 100).
    pub head_gain: f64,
    /// Posture and waist-orientation gain (default 2: a slow return to half-sitting).
    pub posture_gain: f64,
    /// Damping of the feet and CoM levels (default 1e-3: corrections shrink by μ²/σ² ~ 1e-6).
    pub hard_damping: f64,
    /// Damping of the head level (default 0.02, limits speed at the edge of the reach).
    pub head_damping: f64,
    /// Damping of the posture level (default 1e-3).
    pub posture_damping: f64,
    /// Weight of the waist's orientation against one joint in the posture level (default
    /// 100): held firmly, so head motions do not slowly yaw the waist (which would trigger
    /// rotation steps while the user only looks around).
    pub waist_weight: f64,
    /// Velocity weight of the joints that move neither a sole nor the head, i.e. the arms
    /// (default 100): the upper levels then balance with the legs and torso, and the arms
    /// stay near their posture instead of swinging to keep the CoM.
    pub arm_weight: f64,
    /// Posture weight of the torso joints (those that move the head but no sole) against a
    /// leg joint's 1 (default 10).
    pub torso_posture_weight: f64,
}

impl Default for StackSettings {
    fn default() -> Self {
        StackSettings {
            feet_gain: 100.0,
            com_gain: 100.0,
            head_gain: 100.0,
            posture_gain: 2.0,
            hard_damping: 1e-3,
            head_damping: 0.02,
            posture_damping: 1e-3,
            waist_weight: 100.0,
            arm_weight: 100.0,
            torso_posture_weight: 10.0,
        }
    }
}

/// The paper's four-level stack and the handles of its tasks.
///
/// 1. both soles hold their poses;
/// 2. the CoM's ground projection (and, if its weight is set, its height);
/// 3. the head frame's pose;
/// 4. the joints towards half-sitting and the waist upright.
///
/// Targets start at the given configuration; move them with the setters.
#[derive(Debug)]
pub struct PaperStack {
    /// The IK.
    pub ik: WholeBodyIk,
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

impl PaperStack {
    /// Builds the stack for `robot` at the configuration `(base, q)`: feet held where they
    /// are, CoM over the midpoint of the soles, head where it is, posture half-sitting.
    /// The feet and CoM levels are re-projected after every step (`correction_levels = 2`).
    pub fn new(
        robot: &Robot,
        base: &Pose,
        q: &[f64],
        settings: IkSettings,
        gains: &StackSettings,
    ) -> Result<PaperStack, IkError> {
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
        let feet = ik.add_level(gains.hard_damping);
        let com_level = ik.add_level(gains.hard_damping);
        let head_level = ik.add_level(gains.head_damping);
        let posture_level = ik.add_level(gains.posture_damping);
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
        Ok(PaperStack {
            ik,
            left_sole,
            right_sole,
            left_swing,
            right_swing,
            com_xy,
            com_z,
            head,
            posture,
            waist,
        })
    }

    /// Sets the head target pose (world).
    pub fn set_head_target(&mut self, pose: Pose) {
        self.ik.task_mut(self.head).set_pose_target(pose);
    }

    /// Sets the CoM ground target (world x, y).
    pub fn set_com_xy(&mut self, x: f64, y: f64) {
        self.ik.task_mut(self.com_xy).set_com_target(Vector3::new(x, y, 0.0));
    }

    /// Sets the CoM ground velocity fed forward (m/s, world x, y), e.g. from the preview
    /// controller's CoM trajectory.
    pub fn set_com_velocity(&mut self, vx: f64, vy: f64) {
        let t = self.ik.task_mut(self.com_xy);
        t.feedforward[0] = vx;
        t.feedforward[1] = vy;
    }

    /// Activates the CoM height task with a target height (m); `None` releases it.
    pub fn set_com_height(&mut self, z: Option<f64>) {
        let t = self.ik.task_mut(self.com_z);
        match z {
            Some(z) => {
                t.set_com_target(Vector3::new(0.0, 0.0, z));
                t.weights[0] = 1.0;
            }
            None => t.weights[0] = 0.0,
        }
    }

    /// Sets a sole's target pose (world); `left` selects the foot.
    pub fn set_sole_target(&mut self, left: bool, pose: Pose) {
        let (fixed, swing) = if left {
            (self.left_sole, self.left_swing)
        } else {
            (self.right_sole, self.right_swing)
        };
        self.ik.task_mut(fixed).set_pose_target(pose);
        self.ik.task_mut(swing).set_pose_target(pose);
    }

    /// Which foot swings: `None` keeps both soles in the top level (standing, double
    /// support); `Some(left)` moves that sole down to the CoM level for a single support, so
    /// the supporting foot is strictly above it and never gives way when the swing leg meets
    /// a joint limit.
    pub fn set_swing(&mut self, swing: Option<bool>) {
        let w = |on: bool| if on { 1.0 } else { 0.0 };
        let (l, r) = (swing == Some(true), swing == Some(false));
        self.ik.task_mut(self.left_sole).weights.fill(w(!l));
        self.ik.task_mut(self.right_sole).weights.fill(w(!r));
        self.ik.task_mut(self.left_swing).weights.fill(w(l));
        self.ik.task_mut(self.right_swing).weights.fill(w(r));
    }

    /// Sets the waist's target yaw (rad, world z); the waist is kept upright.
    pub fn set_waist_yaw(&mut self, yaw: f64) {
        let rot = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
        self.ik.task_mut(self.waist).set_pose_target(Pose::from_parts(Default::default(), rot));
    }

    /// Sets the posture reference (q order).
    pub fn set_posture(&mut self, q: &[f64]) {
        self.ik.task_mut(self.posture).set_posture_target(q);
    }
}

/// The orientation with the same heading as `r` and no tilt.
fn upright(r: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let x = r * Vector3::x();
    UnitQuaternion::from_euler_angles(0.0, 0.0, x.y.atan2(x.x))
}
