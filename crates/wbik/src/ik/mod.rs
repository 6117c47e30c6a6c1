//! Strict-priority (lexicographic) whole-body IK at the velocity level.
//!
//! Level `k` (0 = highest) is the problem
//!
//! ```text
//! v_k = argmin ‖W_k (A_k v − b_k)‖² + μ_k² ‖v − v_{k−1}‖²
//!       s.t.  A_i v = A_i v_i  for every higher level i < k,
//!             lb ≤ v ≤ ub      (joint position and velocity limits),
//! ```
//!
//! with `v_{−1} = 0`. The equality constraints keep every higher level at the optimum it reached
//! (Kanoun, Lamiraux and Wieber 2011), the least-squares objective acts as the slack that keeps
//! an unreachable level solvable, and the small damping `μ_k` makes each optimum unique and
//! well-conditioned near singularities. One tick integrates the last level's `v` over `dt`.
//!
//! Two solution paths give the same answer (tests check it):
//! - [`Method::NullSpace`] (default): each level is solved in the null space of the levels above
//!   (orthonormal basis peeled by column-pivoted Householder QR). When a level's solution lies
//!   within the bounds it is the exact constrained optimum (the bounds are inactive); when not,
//!   the level is re-solved by Clarabel as a QP over that null space with the bound rows that
//!   matter, adding violated rows for a few rounds, then all of them.
//! - [`Method::Clarabel`]: every level is one Clarabel QP over all variables with the higher
//!   levels as equality constraints and every bound row: the textbook formulation, slower.

mod dense;
mod qp;
mod stack;
mod task;

use std::sync::Arc;

use nalgebra::{Matrix3xX, Matrix6xX, Vector3};

pub use qp::QpSettings;
pub use stack::{PaperStack, StackSettings};
pub use task::{ComAxes, Task, TaskKind};

use crate::error::ModelError;
use crate::kinematics::Data;
use crate::model::{Model, Pose};
use dense::{Buf, apply_reflectors_right, cholesky, cholesky_solve, dot, householder_rank};
use qp::{DenseQp, QpCache};

/// How the hierarchy is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Null-space projection, with Clarabel only for levels whose bounds are active.
    NullSpace,
    /// Clarabel on every level (reference formulation).
    Clarabel,
}

/// IK settings. Defaults are documented per field.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Control period (s); default 0.005.
    pub dt: f64,
    /// Fraction of the distance to a position limit one tick may close (0, 1]; default 0.5.
    pub limit_gain: f64,
    /// Fraction of each URDF velocity limit the IK may use (0, 1]; default 1.0.
    pub velocity_scale: f64,
    /// Relative tolerance below which a direction counts as outside a level's rank; default 1e-9.
    pub rank_tolerance: f64,
    /// Solution path; default [`Method::NullSpace`].
    pub method: Method,
    /// Rounds of adding violated bound rows before using all of them; default 3.
    pub bound_rounds: usize,
    /// Clarabel settings.
    pub qp: QpSettings,
    /// Number of top levels re-projected after integrating (default 0). Each tick then ends
    /// with a dead-beat solve of those levels alone at the new configuration (and, if more
    /// than one, of the top level once more), which removes the linearisation error of the
    /// step from them: the feet stay put to ~1e-9 m even while the rest of the body moves at
    /// its velocity limits.
    pub correction_levels: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            dt: 0.005,
            limit_gain: 0.5,
            velocity_scale: 1.0,
            rank_tolerance: 1e-9,
            method: Method::NullSpace,
            bound_rounds: 3,
            qp: QpSettings::default(),
            correction_levels: 0,
        }
    }
}

impl IkSettings {
    /// Sets the control period (s).
    pub fn dt(mut self, dt: f64) -> Self {
        self.dt = dt;
        self
    }
    /// Sets the solution path.
    pub fn method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }
    /// Sets the limit gain.
    pub fn limit_gain(mut self, g: f64) -> Self {
        self.limit_gain = g;
        self
    }
    /// Sets the number of re-projected top levels.
    pub fn correction_levels(mut self, n: usize) -> Self {
        self.correction_levels = n;
        self
    }
    /// Sets the velocity-limit scale.
    pub fn velocity_scale(mut self, s: f64) -> Self {
        self.velocity_scale = s;
        self
    }

    fn validate(&self) -> Result<(), IkError> {
        let ok = self.dt.is_finite()
            && self.dt > 0.0
            && self.limit_gain > 0.0
            && self.limit_gain <= 1.0
            && self.velocity_scale > 0.0
            && self.velocity_scale <= 1.0
            && self.rank_tolerance > 0.0
            && self.rank_tolerance < 1e-2;
        if ok { Ok(()) } else { Err(IkError::Settings(format!("{self:?}"))) }
    }
}

fn model_limits(model: &Model) -> Vec<(f64, f64)> {
    model.joints().iter().map(|j| (j.limits.lower, j.limits.upper)).collect()
}

/// Errors of the IK.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// A model-level error (bad configuration vector, unknown frame).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Invalid settings.
    #[error("invalid IK settings: {0}")]
    Settings(String),
    /// A task that does not fit the model.
    #[error("invalid task: {0}")]
    Task(String),
    /// A non-finite target, gain or weight.
    #[error("non-finite number in task {0}")]
    NonFinite(usize),
    /// The QP solver failed; the configuration was left unchanged.
    #[error("QP solver failed at level {level}: {reason}")]
    Solver {
        /// Level index.
        level: usize,
        /// Clarabel's status or error.
        reason: String,
    },
}

/// Handle of a level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LevelId(pub usize);

/// Handle of a task.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaskId(pub usize);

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

#[derive(Debug, Clone)]
struct Level {
    damping: f64,
    tasks: Vec<usize>,
    rows: usize,
}

#[derive(Debug, Clone)]
struct Workspace {
    n: usize,
    m_max: usize,
    /// The level's weighted rows, one per buffer column (row `i` of A is `a.col(i, n)`).
    a: Buf,
    b: Vec<f64>,
    z: Buf,
    v: Vec<f64>,
    cand: Vec<f64>,
    /// `M = A Z` by rows: row `i` of M (length d) is `mt.col(i, d)`; i.e. `Mᵀ`, column-major,
    /// which is also the matrix the rank-revealing QR factors.
    mt: Buf,
    g: Buf,
    r: Vec<f64>,
    w: Vec<f64>,
    y: Vec<f64>,
    tau: Vec<f64>,
    norms: Vec<f64>,
    tmp: Vec<f64>,
    lb: Vec<f64>,
    ub: Vec<f64>,
    active: Vec<bool>,
    q_new: Vec<f64>,
    /// Velocity already spent this tick (the main step, during the correction).
    spent: Vec<f64>,
    total: Vec<f64>,
    jac6: Matrix6xX<f64>,
    jcom: Matrix3xX<f64>,
    /// Rows of the levels solved so far (row-major, weighted) and their achieved values.
    fixed_a: Vec<f64>,
    fixed_c: Vec<f64>,
}

impl Workspace {
    fn new(n: usize, m_max: usize) -> Workspace {
        let m = m_max.max(1);
        let sq = m.max(n);
        Workspace {
            n,
            m_max: m,
            a: Buf::new(n, m),
            b: vec![0.0; m],
            z: Buf::new(n, n),
            v: vec![0.0; n],
            cand: vec![0.0; n],
            mt: Buf::new(n, m),
            g: Buf::new(sq, sq),
            r: vec![0.0; m],
            w: vec![0.0; sq],
            y: vec![0.0; n],
            tau: vec![0.0; m],
            norms: vec![0.0; m],
            tmp: vec![0.0; n],
            lb: vec![0.0; n],
            ub: vec![0.0; n],
            active: vec![false; n],
            q_new: vec![0.0; n - 6],
            spent: vec![0.0; n],
            total: vec![0.0; n],
            jac6: Matrix6xX::zeros(n),
            jcom: Matrix3xX::zeros(n),
            fixed_a: Vec::new(),
            fixed_c: Vec::new(),
        }
    }
}

/// The whole-body IK: a model, a stack of levels of tasks, and a reusable workspace.
///
/// ```no_run
/// use wbik::ik::{ComAxes, IkSettings, Task, WholeBodyIk};
/// let robot = wbik::builtin::hrp2c().unwrap();
/// let (mut base, mut q) = robot.config.half_sitting(&robot.model).unwrap();
/// let model = std::sync::Arc::new(robot.model.clone());
/// let mut ik = WholeBodyIk::new(model.clone(), IkSettings::default()).unwrap();
/// let feet = ik.add_level(1e-6);
/// let head = ik.add_level(1e-2);
/// let head_frame = model.frame_id("HEAD_LINK1").unwrap();
/// let mut target = wbik::Pose::identity();
/// let id = ik.add_task(head, Task::frame_pose(head_frame, target)).unwrap();
/// ik.tick(&mut base, &mut q).unwrap();
/// ```
#[derive(Debug)]
pub struct WholeBodyIk {
    model: Arc<Model>,
    data: Data,
    settings: IkSettings,
    levels: Vec<Level>,
    tasks: Vec<Task>,
    task_level: Vec<usize>,
    ws: Workspace,
    qp: QpCache,
    problem: DenseQp,
    reports: Vec<LevelReport>,
    /// `1/sqrt(w)` per generalised velocity: the levels are solved in `u = v / scale`, where
    /// the weighted norm `Σ w v²` of the damping terms becomes the plain norm.
    scale: Vec<f64>,
    /// Position limits (lower, upper) per joint the IK keeps: the model's, or tighter ones
    /// from [`WholeBodyIk::set_position_limits`].
    limits: Vec<(f64, f64)>,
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
            task_level: Vec::new(),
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

    /// Appends a level below the existing ones, with damping `μ` (task units; ≥ 0).
    pub fn add_level(&mut self, damping: f64) -> LevelId {
        let damping = if damping.is_finite() && damping >= 0.0 { damping } else { 0.0 };
        self.levels.push(Level { damping, tasks: Vec::new(), rows: 0 });
        self.reports.push(LevelReport::default());
        LevelId(self.levels.len() - 1)
    }

    /// Adds a task to a level.
    pub fn add_task(&mut self, level: LevelId, task: Task) -> Result<TaskId, IkError> {
        let nlev = self.levels.len();
        let lev = self
            .levels
            .get_mut(level.0)
            .ok_or_else(|| IkError::Task(format!("level {} of {nlev} does not exist", level.0)))?;
        let rows = task.rows();
        if task.weights.len() != rows || task.feedforward.len() != rows {
            return Err(IkError::Task(format!(
                "weights and feedforward must have {rows} entries, got {} and {}",
                task.weights.len(),
                task.feedforward.len()
            )));
        }
        if task.weights.iter().any(|w| *w < 0.0) || task.gain < 0.0 {
            return Err(IkError::Task("weights and gain must be non-negative".into()));
        }
        let check_frame = |f: crate::FrameId| {
            if f.0 < self.model.frames().len() {
                Ok(())
            } else {
                Err(IkError::Task(format!("frame #{} does not exist", f.0)))
            }
        };
        match &task.kind {
            TaskKind::FramePose { frame, .. }
            | TaskKind::FramePosition { frame, .. }
            | TaskKind::FrameOrientation { frame, .. }
            | TaskKind::Gaze { frame, .. } => check_frame(*frame)?,
            TaskKind::Posture { target } if target.len() != self.model.nq() => {
                return Err(IkError::Task(format!(
                    "posture target has {} entries, the model {}",
                    target.len(),
                    self.model.nq()
                )));
            }
            _ => {}
        }
        lev.tasks.push(self.tasks.len());
        lev.rows += rows;
        self.tasks.push(task);
        self.task_level.push(level.0);
        let m_max = self.levels.iter().map(|l| l.rows).max().unwrap_or(1);
        if m_max > self.ws.m_max {
            self.ws = Workspace::new(self.model.nv(), m_max);
        }
        Ok(TaskId(self.tasks.len() - 1))
    }

    /// A task, to read.
    pub fn task(&self, id: TaskId) -> &Task {
        &self.tasks[id.0]
    }

    /// A task, to change its target, gain or weights between ticks (not its kind's size).
    pub fn task_mut(&mut self, id: TaskId) -> &mut Task {
        &mut self.tasks[id.0]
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
            match &t.kind {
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
        }
        Ok(row)
    }

    fn within_bounds(ws: &Workspace, x: &[f64], tol: f64) -> bool {
        (6..ws.n).all(|i| x[i] >= ws.lb[i] - tol && x[i] <= ws.ub[i] + tol)
    }

    /// Level `k` by null-space projection (Clarabel if bounds bind). `m` rows in `ws.a`/`ws.b`.
    fn level_null_space(
        &mut self,
        k: usize,
        m: usize,
        z_start: &mut usize,
        last: bool,
    ) -> Result<LevelReport, IkError> {
        let mu2 = self.levels[k].damping.powi(2);
        let ws = &mut self.ws;
        let n = ws.n;
        let s = *z_start;
        let d = n - s;
        let mut rep = LevelReport { exact: true, ..LevelReport::default() };
        if m == 0 || d == 0 {
            rep.residual = residual(ws, m);
            return Ok(rep);
        }
        // r = b − A v;  M = A Z  (m × d), stored by rows.
        for i in 0..m {
            ws.r[i] = ws.b[i] - dot(ws.a.col(i, n), &ws.v);
        }
        for i in 0..m {
            if s == 0 {
                // The top level's free space is everything: Z = I.
                let (src, dst) = (i * ws.a.ld, i * ws.mt.ld);
                let row: &[f64] = &ws.a.data[src..src + n];
                ws.mt.data[dst..dst + n].copy_from_slice(row);
            } else {
                // Rows are sparse (a foot moves through 12 of 36 velocities, a posture row
                // through one): accumulate over the non-zeros, a row of Z each.
                let (ld, zld) = (ws.mt.ld, ws.z.ld);
                let out = &mut ws.mt.data[i * ld..i * ld + d];
                out.fill(0.0);
                for (j, &aij) in ws.a.col(i, n).iter().enumerate() {
                    if aij != 0.0 {
                        let zrow = ws.z.data[(s * zld + j)..].iter().step_by(zld);
                        for (o, zj) in out.iter_mut().zip(zrow) {
                            *o += aij * zj;
                        }
                    }
                }
            }
        }
        // Damped least squares in the reduced space, through the smaller normal matrix.
        let ok = if m <= d {
            for i in 0..m {
                for j in 0..=i {
                    let v = dot(ws.mt.col(i, d), ws.mt.col(j, d)) + if i == j { mu2 } else { 0.0 };
                    ws.g.set(i, j, v);
                }
            }
            let ok = cholesky(&mut ws.g, m);
            if ok {
                ws.w[..m].copy_from_slice(&ws.r[..m]);
                cholesky_solve(&ws.g, m, &mut ws.w[..m]);
                ws.y[..d].fill(0.0);
                for i in 0..m {
                    let wi = ws.w[i];
                    for (y, mi) in ws.y[..d].iter_mut().zip(ws.mt.col(i, d)) {
                        *y += wi * mi;
                    }
                }
            }
            ok
        } else {
            for a in 0..d {
                for b in 0..=a {
                    ws.g.set(a, b, if a == b { mu2 } else { 0.0 });
                }
            }
            ws.y[..d].fill(0.0);
            for i in 0..m {
                let ri = ws.r[i];
                let row = ws.mt.col(i, d);
                for a in 0..d {
                    let ra = row[a];
                    if ra == 0.0 {
                        continue;
                    }
                    ws.y[a] += ri * ra;
                    // Lower triangle, row a: G[a, b] for b ≤ a lives at column b, row a.
                    for (b, rb) in row.iter().enumerate().take(a + 1) {
                        let idx = b * ws.g.ld + a;
                        ws.g.data[idx] += ra * rb;
                    }
                }
            }
            let ok = cholesky(&mut ws.g, d);
            if ok {
                cholesky_solve(&ws.g, d, &mut ws.y[..d]);
            }
            ok
        };
        if !ok {
            return Err(IkError::Solver {
                level: k,
                reason: "singular level (no damping); give the level a damping > 0".into(),
            });
        }
        ws.cand.copy_from_slice(&ws.v);
        add_zy(ws, s, d);
        if Self::within_bounds(ws, &ws.cand, 1e-12) {
            // Clip rounding-level excursions so the next level starts strictly feasible.
            for i in 6..n {
                ws.cand[i] = ws.cand[i].clamp(ws.lb[i], ws.ub[i]);
            }
            std::mem::swap(&mut ws.v, &mut ws.cand);
        } else {
            rep.constrained = true;
            rep.qp_iterations = self.reduced_qp(k, m, s, mu2)?;
            rep.exact = self.qp.exact;
        }
        let ws = &mut self.ws;
        rep.residual = residual(ws, m);
        if !last {
            // Peel the level's row space off the free space: Z ← (Z Q)[:, rank..].
            let rank = householder_rank(
                &mut ws.mt,
                d,
                m,
                &mut ws.tau,
                &mut ws.norms,
                self.settings.rank_tolerance,
            );
            apply_reflectors_right(&mut ws.z, n, s, &ws.mt, d, rank, &ws.tau, &mut ws.tmp);
            *z_start += rank;
            rep.rank = rank;
        }
        Ok(rep)
    }

    /// Re-solves a level whose unconstrained optimum leaves the bounds: a QP in the reduced
    /// coordinates `y` (`v = v_prev + Z y`) with the bound rows of the joints that matter.
    fn reduced_qp(&mut self, k: usize, m: usize, s: usize, mu2: f64) -> Result<u32, IkError> {
        let n = self.ws.n;
        let d = n - s;
        // Start with the joints the unconstrained step violates or that sit on a bound.
        for i in 6..n {
            let (x, v) = (self.ws.cand[i], self.ws.v[i]);
            let (lo, hi) = (self.ws.lb[i], self.ws.ub[i]);
            self.ws.active[i] = x < lo || x > hi || v <= lo + 1e-9 || v >= hi - 1e-9;
        }
        let mut iterations = 0;
        let rounds = self.settings.bound_rounds;
        for round in 0..=rounds {
            if round == rounds {
                for i in 6..n {
                    self.ws.active[i] = true;
                }
            }
            let ws = &self.ws;
            let p = &mut self.problem;
            if round == 0 {
                // The objective is the same every round: P = 2(MᵀM + μ²I), q = −2Mᵀr, built
                // from M's rows by rank-one updates over contiguous memory.
                p.reset(d);
                for i in 0..d {
                    p.p[i * d + i] = 2.0 * mu2;
                }
                for rr in 0..m {
                    let row = ws.mt.col(rr, d);
                    let rhs = ws.r[rr];
                    for (a, &ra) in row.iter().enumerate() {
                        if ra == 0.0 {
                            continue;
                        }
                        p.q[a] -= 2.0 * ra * rhs;
                        for (pa, rb) in p.p[a * d..a * d + d].iter_mut().zip(row) {
                            *pa += 2.0 * ra * rb;
                        }
                    }
                }
            } else {
                p.clear_rows();
            }
            for i in 6..n {
                if !ws.active[i] {
                    continue;
                }
                // A joint the higher levels already fix cannot be moved here: no row.
                let zrow_norm: f64 = (0..d).map(|c| ws.z.at(i, s + c).powi(2)).sum();
                if zrow_norm < 1e-18 {
                    continue;
                }
                if ws.ub[i].is_finite() {
                    p.g.extend((0..d).map(|c| ws.z.at(i, s + c)));
                    p.h.push((ws.ub[i] - ws.v[i]).max(0.0));
                }
                if ws.lb[i].is_finite() {
                    p.g.extend((0..d).map(|c| -ws.z.at(i, s + c)));
                    p.h.push((ws.v[i] - ws.lb[i]).max(0.0));
                }
            }
            let ws = &mut self.ws;
            iterations += self
                .qp
                .solve(&self.problem, &mut ws.y)
                .map_err(|e| IkError::Solver { level: k, reason: format!("{e:?}") })?;
            ws.cand.copy_from_slice(&ws.v);
            add_zy(ws, s, d);
            let mut violated = false;
            for i in 6..n {
                if ws.cand[i] < ws.lb[i] - 1e-9 || ws.cand[i] > ws.ub[i] + 1e-9 {
                    violated |= !ws.active[i];
                    ws.active[i] = true;
                }
            }
            if !violated {
                // Interior-point solutions sit within tolerance of the bounds: clip the rest.
                for i in 6..n {
                    ws.cand[i] = ws.cand[i].clamp(ws.lb[i], ws.ub[i]);
                }
                std::mem::swap(&mut ws.v, &mut ws.cand);
                return Ok(iterations);
            }
        }
        Err(IkError::Solver { level: k, reason: "bounds could not be met".into() })
    }

    /// Level `k` as one Clarabel QP over all variables (the reference formulation).
    fn level_clarabel(&mut self, k: usize, m: usize) -> Result<LevelReport, IkError> {
        let mu2 = self.levels[k].damping.powi(2);
        let ws = &mut self.ws;
        let n = ws.n;
        let p = &mut self.problem;
        p.reset(n);
        for i in 0..n {
            for j in 0..n {
                let mut acc = if i == j { mu2 } else { 0.0 };
                for rr in 0..m {
                    acc += ws.a.at(i, rr) * ws.a.at(j, rr);
                }
                p.p[j * n + i] = 2.0 * acc;
            }
            let atb: f64 = (0..m).map(|rr| ws.a.at(i, rr) * ws.b[rr]).sum();
            p.q[i] = -2.0 * (atb + mu2 * ws.v[i]);
        }
        p.eq.extend_from_slice(&ws.fixed_a);
        p.e.extend_from_slice(&ws.fixed_c);
        for i in 6..n {
            if ws.ub[i].is_finite() {
                p.g.extend((0..n).map(|c| if c == i { 1.0 } else { 0.0 }));
                p.h.push(ws.ub[i]);
            }
            if ws.lb[i].is_finite() {
                p.g.extend((0..n).map(|c| if c == i { -1.0 } else { 0.0 }));
                p.h.push(-ws.lb[i]);
            }
        }
        let its = self
            .qp
            .solve(&self.problem, &mut ws.cand)
            .map_err(|e| IkError::Solver { level: k, reason: format!("{e:?}") })?;

        for i in 6..n {
            ws.cand[i] = ws.cand[i].clamp(ws.lb[i], ws.ub[i]);
        }
        std::mem::swap(&mut ws.v, &mut ws.cand);
        for rr in 0..m {
            let row: Vec<f64> = ws.a.col(rr, n).to_vec();
            let val = dot(&row, &ws.v);
            ws.fixed_a.extend_from_slice(&row);
            ws.fixed_c.push(val);
        }
        let active = !Self::within_bounds(ws, &ws.v, -1e-9);
        Ok(LevelReport {
            residual: residual(ws, m),
            rank: m,
            constrained: active,
            qp_iterations: its,
            exact: self.qp.exact,
        })
    }
}

/// `cand += Z[:, s..s+d] y`.
fn add_zy(ws: &mut Workspace, s: usize, d: usize) {
    let n = ws.n;
    for c in 0..d {
        let yc = ws.y[c];
        if yc != 0.0 {
            let zc = ws.z.col(s + c, n);
            for (x, z) in ws.cand.iter_mut().zip(zc) {
                *x += z * yc;
            }
        }
    }
}

/// `‖A v − b‖` over the level's `m` weighted rows.
fn residual(ws: &Workspace, m: usize) -> f64 {
    (0..m)
        .map(|i| {
            let av = dot(ws.a.col(i, ws.n), &ws.v);
            (av - ws.b[i]).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}
