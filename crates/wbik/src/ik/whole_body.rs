//! The whole-body IK: levels of tasks on a model, one tick = solve the hierarchy at the
//! current configuration, integrate over `dt`, re-project the top levels.

use std::sync::Arc;

use nalgebra::{Unit, Vector3};

use super::qp::{DenseQp, QpCache};
use super::workspace::Workspace;
use super::{IkError, IkSettings, Method, Task};
use crate::kinematics::Data;
use crate::model::{Model, Pose};

/// Handle of a level, from [`WholeBodyIk::add_level`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LevelId(pub(super) usize);

impl LevelId {
    /// The level's index, 0 = highest priority.
    pub fn index(self) -> usize {
        self.0
    }
}

/// Handle of a task, from [`WholeBodyIk::add_task`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaskId(pub(super) usize);

impl TaskId {
    /// The task's index, in the order tasks were added (as in [`IkError::NonFinite`]).
    pub fn index(self) -> usize {
        self.0
    }
}

/// What one level did in the last tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LevelReport {
    /// Weighted task residual `‖W (A v − b)‖` after solving (task-velocity units).
    pub residual: f64,
    /// Rank the level removed from the free space.
    pub rank: usize,
    /// Whether bounds were active (Clarabel used).
    pub constrained: bool,
    /// Clarabel iterations spent on the level.
    pub qp_iterations: u32,
    /// Whether the level's answer is a verified optimum: unconstrained (bounds inactive), or a
    /// QP whose active set was confirmed by an exact KKT solve. False means Clarabel's answer
    /// to its tolerance.
    pub exact: bool,
}

/// One level: its damping `μ` (task units) and its tasks, by index into `WholeBodyIk::tasks`.
#[derive(Debug, Clone)]
pub(super) struct Level {
    pub(super) damping: f64,
    pub(super) tasks: Vec<usize>,
    /// Rows of all its tasks (switched-off rows included): sizes the workspace.
    pub(super) rows: usize,
}

/// The whole-body IK: a model, a stack of levels of tasks, and a reusable workspace.
///
/// ```no_run
/// use wbik::ik::{ComAxes, IkSettings, Task, WholeBodyIk};
/// let robot = wbik::builtin::hrp2c().unwrap();
/// let (mut base, mut q) = robot.config.half_sitting(&robot.model).unwrap();
/// let model = std::sync::Arc::new(robot.model.clone());
/// let mut ik = WholeBodyIk::new(model.clone(), IkSettings::default()).unwrap();
/// let feet = ik.add_level(1e-6).unwrap();
/// let head = ik.add_level(1e-2).unwrap();
/// let head_frame = model.frame_id("HEAD_LINK1").unwrap();
/// let mut target = wbik::Pose::identity();
/// let id = ik.add_task(head, Task::frame_pose(head_frame, target)).unwrap();
/// ik.tick(&mut base, &mut q).unwrap();
/// ```
#[derive(Debug)]
pub struct WholeBodyIk {
    pub(super) model: Arc<Model>,
    pub(super) data: Data,
    pub(super) settings: IkSettings,
    pub(super) levels: Vec<Level>,
    pub(super) tasks: Vec<Task>,
    pub(super) ws: Workspace,
    pub(super) qp: QpCache,
    pub(super) problem: DenseQp,
    pub(super) reports: Vec<LevelReport>,
    /// `1/sqrt(w)` per generalised velocity: the levels are solved in `u = v / scale`, where
    /// the weighted norm `Σ w v²` of the damping terms becomes the plain norm.
    pub(super) scale: Vec<f64>,
    /// Position limits (lower, upper) per joint the IK keeps: the model's, or tighter ones
    /// from [`WholeBodyIk::set_position_limits`].
    pub(super) limits: Vec<(f64, f64)>,
}

impl WholeBodyIk {
    /// An IK for `model` with no levels yet.
    pub fn new(model: Arc<Model>, settings: IkSettings) -> Result<WholeBodyIk, IkError> {
        settings.validate()?;
        let qp = QpCache::new(&settings.qp);
        let n = model.nv();
        Ok(WholeBodyIk {
            data: Data::new(&model),
            ws: Workspace::new(n, 1),
            settings,
            levels: Vec::new(),
            tasks: Vec::new(),
            qp,
            problem: DenseQp::default(),
            reports: Vec::new(),
            scale: vec![1.0; n],
            limits: model_limits(&model),
            model,
        })
    }

    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The settings.
    pub fn settings(&self) -> &IkSettings {
        &self.settings
    }

    /// Replaces the solution method (e.g. to compare paths).
    pub fn set_method(&mut self, method: Method) {
        self.settings.method = method;
    }

    /// Sets the metric of every level's damping term, `μ² Σ wᵢ (vᵢ − v_prevᵢ)²` (one positive
    /// weight per generalised velocity, default 1). With tiny damping this is the tie-break
    /// between the many velocities that meet a level: a joint with a large weight is used only
    /// when others cannot do the job (the paper's stack keeps the arms quiet this way).
    pub fn set_velocity_weights(&mut self, weights: &[f64]) -> Result<(), IkError> {
        if weights.len() != self.model.nv() || weights.iter().any(|w| !(w.is_finite() && *w > 0.0))
        {
            return Err(IkError::Task(format!(
                "velocity weights: {} positive finite numbers expected",
                self.model.nv()
            )));
        }
        for (s, w) in self.scale.iter_mut().zip(weights) {
            *s = 1.0 / w.sqrt();
        }
        Ok(())
    }

    /// Narrows joint `joint`'s position limits for the IK to `[lower, upper]` (rad or m),
    /// which must lie within the model's limits: a controller keeps joints away from a
    /// singularity the hardware allows (a straight knee) this way. The model is unchanged.
    pub fn set_position_limits(
        &mut self,
        joint: usize,
        lower: f64,
        upper: f64,
    ) -> Result<(), IkError> {
        let Some(j) = self.model.joints().get(joint) else {
            return Err(IkError::Task(format!("position limits: no joint {joint}")));
        };
        let l = j.limits;
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(IkError::Task(format!(
                "position limits of '{}': [{lower}, {upper}] is not an interval",
                j.name
            )));
        }
        if lower < l.lower || upper > l.upper {
            return Err(IkError::Task(format!(
                "position limits of '{}': [{lower}, {upper}] leaves the model's [{}, {}]",
                j.name, l.lower, l.upper
            )));
        }
        self.limits[joint] = (lower, upper);
        Ok(())
    }

    /// The position limits the IK keeps for each joint, `(lower, upper)`.
    pub fn position_limits(&self) -> &[(f64, f64)] {
        &self.limits
    }

    /// Sets how many rounds of adding violated bound rows precede using them all.
    pub fn set_bound_rounds(&mut self, rounds: usize) {
        self.settings.bound_rounds = rounds;
    }

    /// Appends a level below the existing ones, with damping `μ` (task units; finite, ≥ 0).
    /// A level without damping must have full row rank in its free space, or its solve fails.
    pub fn add_level(&mut self, damping: f64) -> Result<LevelId, IkError> {
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(IkError::Damping(damping));
        }
        self.levels.push(Level { damping, tasks: Vec::new(), rows: 0 });
        self.reports.push(LevelReport::default());
        Ok(LevelId(self.levels.len() - 1))
    }

    /// Number of levels.
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Adds a task to a level, after checking it against the model ([`Task`]).
    pub fn add_task(&mut self, level: LevelId, task: Task) -> Result<TaskId, IkError> {
        let count = self.levels.len();
        let lev =
            self.levels.get_mut(level.0).ok_or(IkError::UnknownLevel { level: level.0, count })?;
        task.check(&self.model)?;
        lev.tasks.push(self.tasks.len());
        lev.rows += task.rows();
        self.tasks.push(task);
        let m_max = self.levels.iter().map(|l| l.rows).max().unwrap_or(1);
        if m_max > self.ws.m_max {
            self.ws = Workspace::new(self.model.nv(), m_max);
        }
        Ok(TaskId(self.tasks.len() - 1))
    }

    /// A task, to read.
    pub fn task(&self, id: TaskId) -> Result<&Task, IkError> {
        let count = self.tasks.len();
        self.tasks.get(id.0).ok_or(IkError::UnknownTask { task: id.0, count })
    }

    /// Number of tasks.
    pub fn task_count(&self) -> usize {
        self.tasks.len()
    }

    /// The task `id`, to change it through one of its validated setters.
    fn task_slot(&mut self, id: TaskId) -> Result<&mut Task, IkError> {
        let count = self.tasks.len();
        self.tasks.get_mut(id.0).ok_or(IkError::UnknownTask { task: id.0, count })
    }

    /// Replaces a task's target pose (world; see [`Task::set_pose_target`]).
    pub fn set_pose_target(&mut self, id: TaskId, pose: Pose) -> Result<(), IkError> {
        self.task_slot(id)?.set_pose_target(pose)
    }

    /// Replaces a CoM task's target (world, m).
    pub fn set_com_target(&mut self, id: TaskId, com: Vector3<f64>) -> Result<(), IkError> {
        self.task_slot(id)?.set_com_target(com)
    }

    /// Replaces a gaze task's world direction.
    pub fn set_gaze_direction(
        &mut self,
        id: TaskId,
        direction: Unit<Vector3<f64>>,
    ) -> Result<(), IkError> {
        self.task_slot(id)?.set_gaze_direction(direction)
    }

    /// Replaces a posture task's reference (q order, `nq` entries).
    pub fn set_posture_target(&mut self, id: TaskId, q: &[f64]) -> Result<(), IkError> {
        self.task_slot(id)?.set_posture_target(q)
    }

    /// Replaces a task's gain (1/s).
    pub fn set_gain(&mut self, id: TaskId, gain: f64) -> Result<(), IkError> {
        self.task_slot(id)?.set_gain(gain)
    }

    /// Replaces a task's row weights (one per row; 0 switches a row off).
    pub fn set_weights(&mut self, id: TaskId, weights: &[f64]) -> Result<(), IkError> {
        self.task_slot(id)?.set_weights(weights)
    }

    /// Replaces the weight of one row of a task.
    pub fn set_row_weight(&mut self, id: TaskId, row: usize, weight: f64) -> Result<(), IkError> {
        self.task_slot(id)?.set_row_weight(row, weight)
    }

    /// Replaces a task's feed-forward velocity (one per row: m/s, rad/s).
    pub fn set_feedforward(&mut self, id: TaskId, feedforward: &[f64]) -> Result<(), IkError> {
        self.task_slot(id)?.set_feedforward(feedforward)
    }

    /// Clarabel solves since construction (levels whose bounds were active).
    pub fn qp_solves(&self) -> u64 {
        self.qp.solves
    }

    /// Per-level reports of the last tick.
    pub fn reports(&self) -> &[LevelReport] {
        &self.reports
    }

    /// The generalised velocity of the last tick or solve (`6 + nq`, layout as in [`Model`]),
    /// correction included.
    pub fn velocity(&self) -> &[f64] {
        &self.ws.total
    }

    /// Kinematics data of the configuration the last tick started from.
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// One IK tick: solves the hierarchy at `(base, q)` and integrates the result over `dt`.
    ///
    /// On error `base` and `q` are left unchanged.
    pub fn tick(&mut self, base: &mut Pose, q: &mut [f64]) -> Result<&[LevelReport], IkError> {
        self.solve(base, q)?;
        let dt = self.settings.dt;
        let mut b = *base;
        let ws = &mut self.ws;
        ws.q_new.copy_from_slice(q);
        self.model.integrate(&mut b, &mut ws.q_new, &ws.v, dt)?;
        ws.total.copy_from_slice(&ws.v);
        // Corrections: the requested top levels, then the top level alone again, since the
        // first correction's own step (dead-beat on several levels) can be large enough to
        // leave a linearisation error on the top level.
        let hard = self.settings.correction_levels.min(self.levels.len());
        let passes: &[usize] = match hard {
            0 => &[],
            1 => &[1],
            _ => &[hard, 1],
        };
        for (pass, &count) in passes.iter().enumerate() {
            // The second re-projection only matters if the first moved enough to leave a
            // linearisation error of its own (~ (|v|·dt)², negligible below 1e-5 per tick).
            if pass > 0 && self.ws.v.iter().all(|v| v.abs() * dt < 1e-5) {
                break;
            }
            let q1 = std::mem::take(&mut self.ws.q_new);
            let ws = &mut self.ws;
            ws.spent.copy_from_slice(&ws.total);
            let r = self.solve_levels(&b, &q1, count, true);
            self.ws.q_new = q1;
            r?;
            let ws = &mut self.ws;
            self.model.integrate(&mut b, &mut ws.q_new, &ws.v, dt)?;
            for (t, c) in ws.total.iter_mut().zip(&ws.v) {
                *t += c;
            }
        }
        let ws = &mut self.ws;
        if ws.q_new.iter().any(|x| !x.is_finite()) {
            return Err(IkError::Solver { level: 0, reason: "non-finite configuration".into() });
        }
        *base = b;
        q.copy_from_slice(&ws.q_new);
        Ok(&self.reports)
    }

    /// Solves the hierarchy at `(base, q)` without integrating; see [`WholeBodyIk::velocity`].
    pub fn solve(&mut self, base: &Pose, q: &[f64]) -> Result<(), IkError> {
        self.ws.spent.fill(0.0);
        self.solve_levels(base, q, self.levels.len(), false)?;
        self.ws.total.copy_from_slice(&self.ws.v);
        Ok(())
    }

    /// Solves the first `count` levels; `correction` makes every task dead-beat (gain 1/dt,
    /// no feedforward) and leaves the reports of the main solve in place.
    fn solve_levels(
        &mut self,
        base: &Pose,
        q: &[f64],
        count: usize,
        correction: bool,
    ) -> Result<(), IkError> {
        if let Some(i) = self.tasks.iter().position(|t| !t.is_finite()) {
            return Err(IkError::NonFinite(i));
        }
        self.model.forward_kinematics(&mut self.data, base, q)?;
        self.bounds(q);
        let ws = &mut self.ws;
        ws.v.fill(0.0);
        ws.z.data.fill(0.0);
        for i in 0..ws.n {
            ws.z.set(i, i, 1.0);
        }
        ws.fixed_a.clear();
        ws.fixed_c.clear();
        let mut z_start = 0;
        for k in 0..count {
            let m = self.build_rows(k, q, correction)?;
            let last = k + 1 == count;
            let rep = match self.settings.method {
                Method::NullSpace => self.level_null_space(k, m, &mut z_start, last)?,
                Method::Clarabel => self.level_clarabel(k, m)?,
            };
            if !correction {
                self.reports[k] = rep;
            }
        }
        // Back from the weighted coordinates u to velocities v.
        for (v, s) in self.ws.v.iter_mut().zip(&self.scale) {
            *v *= s;
        }
        if self.ws.v.iter().any(|x| !x.is_finite()) {
            return Err(IkError::Solver { level: count, reason: "non-finite velocity".into() });
        }
        Ok(())
    }

    /// Bounds of the generalised velocity at joint positions `q`, in the weighted coordinates
    /// `u = v / scale`: per joint the velocity limit (`velocity_scale` of the URDF's) less what
    /// this tick already spent, and `limit_gain` of the distance to each position limit per
    /// `dt`; a joint outside its limits is driven back in. The base is free.
    fn bounds(&mut self, q: &[f64]) {
        let (dt, xi, vs) =
            (self.settings.dt, self.settings.limit_gain, self.settings.velocity_scale);
        let ws = &mut self.ws;
        for i in 0..6 {
            ws.lb[i] = f64::NEG_INFINITY;
            ws.ub[i] = f64::INFINITY;
        }
        for (j, joint) in self.model.joints().iter().enumerate() {
            let (lower, upper) = self.limits[j];
            let vmax = joint.limits.velocity * vs;
            let spent = ws.spent[6 + j];
            let mut lo = (-vmax - spent).max(xi * (lower - q[j]) / dt);
            let mut hi = (vmax - spent).min(xi * (upper - q[j]) / dt);
            if lo > hi {
                // Outside the limits: move back inside as fast as allowed.
                if q[j] < lower {
                    lo = lo.min(vmax - spent).max(0.0);
                    hi = lo;
                } else {
                    hi = hi.max(-vmax - spent).min(0.0);
                    lo = hi;
                }
            }
            let s = self.scale[6 + j];
            ws.lb[6 + j] = lo / s;
            ws.ub[6 + j] = hi / s;
        }
    }

    /// Writes level `k`'s weighted rows into `ws.a`, `ws.b`; returns the row count.
    fn build_rows(&mut self, k: usize, q: &[f64], correction: bool) -> Result<usize, IkError> {
        let model = &*self.model;
        let dead_beat = 1.0 / self.settings.dt;
        let data = &self.data;
        let scale = &self.scale;
        let Workspace { a, b, jac6, jcom, n, .. } = &mut self.ws;
        let n = *n;
        let mut row = 0;
        for &ti in &self.levels[k].tasks {
            let t = &self.tasks[ti];
            if t.weights.iter().all(|w| *w == 0.0) {
                continue; // switched off: no Jacobian to evaluate
            }
            let mut put = |r: usize, coeff: &dyn Fn(usize) -> f64, error: f64| {
                // A zero weight switches a row off: it is not emitted at all.
                if t.weights[r] == 0.0 {
                    return;
                }
                let sw = t.weights[r].sqrt();
                for (c, (dst, sc)) in a.col_mut(row, n).iter_mut().zip(scale).enumerate() {
                    *dst = sw * coeff(c) * sc;
                }
                b[row] = if correction {
                    sw * dead_beat * error
                } else {
                    sw * (t.gain * error + t.feedforward[r])
                };
                row += 1;
            };
            t.kind.emit_rows(model, data, q, jac6, jcom, &mut put)?;
        }
        Ok(row)
    }
}

fn model_limits(model: &Model) -> Vec<(f64, f64)> {
    model.joints().iter().map(|j| (j.limits.lower, j.limits.upper)).collect()
}
