//! The paper's scenarios as input scripts, and the measurements a run is judged by.
//!
//! A script is a text file of timed 6D commands, as a user would produce with the mouse: one
//! row per key time, `t, x, y, z, roll, pitch, yaw` (s, then axes in [−1, 1]); the command
//! between two rows is interpolated linearly and sampled every control period. `#` starts a
//! comment; the first comment line is the scenario's description.

use serde::Serialize;
use stepper::Phase;
use zmp_preview::{SupportPhase, wrap_angle};

use crate::command::Command;
use crate::controller::{Controller, State};
use crate::error::ControllerError;

/// A named input script.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name (file stem).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Key rows: time (s) and the six axes.
    pub keys: Vec<(f64, [f64; 6])>,
}

const BUILTIN: [(&str, &str); 3] = [
    ("turn-on-spot", include_str!("../scenarios/turn-on-spot.csv")),
    ("find-hidden-object", include_str!("../scenarios/find-hidden-object.csv")),
    ("look-under-table", include_str!("../scenarios/look-under-table.csv")),
];

impl Scenario {
    /// The names of the built-in scenarios (the paper's three).
    pub fn names() -> impl Iterator<Item = &'static str> {
        BUILTIN.iter().map(|(n, _)| *n)
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Result<Scenario, ControllerError> {
        let (_, text) = BUILTIN.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            let known: Vec<&str> = Scenario::names().collect();
            ControllerError::Scenario(format!(
                "unknown scenario '{name}' (known: {})",
                known.join(", ")
            ))
        })?;
        Scenario::parse(name, text)
    }

    /// Parses a script.
    pub fn parse(name: &str, text: &str) -> Result<Scenario, ControllerError> {
        let bad = |line: usize, what: String| {
            ControllerError::Scenario(format!("{name}, line {line}: {what}"))
        };
        let mut description = String::new();
        let mut keys: Vec<(f64, [f64; 6])> = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let (data, comment) = raw.split_once('#').unwrap_or((raw, ""));
            if description.is_empty() && !comment.trim().is_empty() && data.trim().is_empty() {
                description = comment.trim().to_string();
            }
            let data = data.trim();
            if data.is_empty() {
                continue;
            }
            let fields: Vec<&str> = data.split(',').map(str::trim).collect();
            if fields.len() != 7 {
                return Err(bad(line, format!("expected 7 fields, found {}", fields.len())));
            }
            let mut v = [0.0; 7];
            for (k, f) in fields.iter().enumerate() {
                v[k] = f.parse::<f64>().map_err(|_| bad(line, format!("'{f}' is not a number")))?;
                if !v[k].is_finite() {
                    return Err(bad(line, format!("'{f}' is not finite")));
                }
            }
            let mut axes = [0.0; 6];
            axes.copy_from_slice(&v[1..]);
            Command::new(axes).validate().map_err(|e| bad(line, e.to_string()))?;
            if let Some((t_prev, _)) = keys.last()
                && v[0] <= *t_prev
            {
                return Err(bad(line, "times must increase".into()));
            }
            if v[0] < 0.0 || v[0] > 3600.0 {
                return Err(bad(line, format!("time {} s is outside [0, 3600]", v[0])));
            }
            keys.push((v[0], axes));
        }
        if keys.len() < 2 {
            return Err(ControllerError::Scenario(format!("{name}: needs at least two rows")));
        }
        Ok(Scenario { name: name.to_string(), description, keys })
    }

    /// Duration (s): the last key's time.
    pub fn duration(&self) -> f64 {
        self.keys.last().map_or(0.0, |k| k.0)
    }

    /// The command at time `t` (linear between keys, held outside them).
    pub fn at(&self, t: f64) -> Command {
        let k = &self.keys;
        if t <= k[0].0 {
            return Command::new(k[0].1);
        }
        for w in k.windows(2) {
            let ((t0, a0), (t1, a1)) = (w[0], w[1]);
            if t <= t1 {
                let s = (t - t0) / (t1 - t0);
                let mut axes = [0.0; 6];
                for i in 0..6 {
                    axes[i] = a0[i] + s * (a1[i] - a0[i]);
                }
                return Command::new(axes);
            }
        }
        Command::new(k[k.len() - 1].1)
    }

    /// The commands of every control tick (period `dt`), from `dt` to the duration.
    pub fn commands(&self, dt: f64) -> Vec<Command> {
        let n = (self.duration() / dt).round() as usize;
        (1..=n).map(|i| self.at(i as f64 * dt)).collect()
    }
}

/// What a run is judged by. Units SI; the `--json` output of `headsteer run`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// `kinematic` or `rapier`.
    pub world: String,
    /// Simulated duration (s).
    pub duration_s: f64,
    /// Steps executed.
    pub steps: usize,
    /// Time between successive touch-downs (the first from the start) (s).
    pub step_durations_s: Vec<f64>,
    /// Waist yaw turned, unwrapped (rad).
    pub turned_rad: f64,
    /// Horizontal distance of the waist from its start (m).
    pub base_displacement_m: f64,
    /// CoM height at the start (m).
    pub com_height_start_m: f64,
    /// Lowest CoM height (m).
    pub com_height_min_m: f64,
    /// `com_height_start_m − com_height_min_m` (m).
    pub com_height_drop_m: f64,
    /// Smallest distance of the ZMP inside the support polygon over the run (m; negative if
    /// it ever left it).
    pub min_zmp_margin_m: f64,
    /// When the smallest ZMP margin occurred (s).
    pub min_zmp_margin_time_s: f64,
    /// Ticks at which some joint was outside its limits.
    pub joint_limit_violations: usize,
    /// Ticks at which the two soles overlapped.
    pub feet_collisions: usize,
    /// Largest displacement of a supporting foot between two ticks (m).
    pub max_support_slip_m: f64,
    /// Whether the robot fell (kinematic world: the ZMP left the support polygon; Rapier
    /// world: the world detected a fall).
    pub fell: bool,
    /// When the world detected the fall (s); `None` without a fall or in the kinematic world.
    pub fall_time_s: Option<f64>,
    /// Smallest distance of the measured centre of pressure inside the support polygon of the
    /// feet in contact over the run, at every control tick (m; negative if it ever left it,
    /// or no foot was on the ground). `None` in the kinematic world (nothing is measured).
    pub min_cop_margin_m: Option<f64>,
    /// When the smallest CoP margin occurred (s); `None` in the kinematic world.
    pub min_cop_margin_time_s: Option<f64>,
    /// Whether the scenario's object became visible to the head camera at some tick (Rapier
    /// world, in a scene with an object); `None` otherwise.
    pub object_visible: Option<bool>,
    /// Whether the object was already visible at the start; `None` as for `object_visible`.
    pub object_visible_at_start: Option<bool>,
    /// When the object was first seen (s); `None` if never (or not tracked).
    pub object_first_seen_s: Option<f64>,
    /// Refused commands.
    pub refused_commands: u64,
    /// Ticks whose IK or stepper failed (configuration kept).
    pub failures: u64,
}

/// Accumulates a [`Summary`] from the states of a run.
#[derive(Debug, Clone)]
pub struct Recorder {
    summary: Summary,
    last: Option<State>,
    last_touchdown: f64,
    limits: Vec<(f64, f64)>,
    sole: (f64, f64),
    start_base: nalgebra::Vector2<f64>,
    /// Kinematic world: a fall is the ZMP leaving the support polygon. Otherwise the world
    /// reports falls through [`Recorder::visit_measured`].
    kinematic: bool,
}

impl Recorder {
    /// A recorder for a run of `scenario` by `controller` in `world`.
    pub fn new(controller: &Controller, scenario: &str, world: &str) -> Recorder {
        let s = controller.state();
        let model = &controller.config().robot.model;
        let feet = controller.config().robot.config.feet;
        Recorder {
            summary: Summary {
                scenario: scenario.to_string(),
                world: world.to_string(),
                duration_s: 0.0,
                steps: 0,
                step_durations_s: Vec::new(),
                turned_rad: 0.0,
                base_displacement_m: 0.0,
                com_height_start_m: s.com.z,
                com_height_min_m: s.com.z,
                com_height_drop_m: 0.0,
                min_zmp_margin_m: f64::INFINITY,
                min_zmp_margin_time_s: 0.0,
                joint_limit_violations: 0,
                feet_collisions: 0,
                max_support_slip_m: 0.0,
                fell: false,
                fall_time_s: None,
                min_cop_margin_m: None,
                min_cop_margin_time_s: None,
                object_visible: None,
                object_visible_at_start: None,
                object_first_seen_s: None,
                refused_commands: 0,
                failures: 0,
            },
            last: Some(s.clone()),
            last_touchdown: 0.0,
            limits: model.joints().iter().map(|j| (j.limits.lower, j.limits.upper)).collect(),
            sole: (feet.length, feet.width),
            start_base: s.base.translation.vector.xy(),
            kinematic: world == "kinematic",
        }
    }

    /// Takes what a simulated world measured at one control tick (after [`Recorder::visit`]
    /// of the same tick, or at the start): the signed distance of the measured CoP inside the
    /// support polygon of the feet in contact (m), and the time of the world's fall, if any.
    pub fn visit_measured(&mut self, time: f64, cop_margin: f64, fall_time: Option<f64>) {
        let m = &mut self.summary;
        if m.min_cop_margin_m.is_none_or(|worst| cop_margin < worst) {
            m.min_cop_margin_m = Some(cop_margin);
            m.min_cop_margin_time_s = Some(time);
        }
        if let Some(t) = fall_time {
            m.fell = true;
            m.fall_time_s.get_or_insert(t);
        }
    }

    /// Takes whether the scenario's object is in the head camera's view at one control tick
    /// (the first call is the start).
    pub fn visit_visibility(&mut self, time: f64, visible: bool) {
        let m = &mut self.summary;
        m.object_visible_at_start.get_or_insert(visible);
        m.object_visible = Some(m.object_visible.unwrap_or(false) || visible);
        if visible && m.object_first_seen_s.is_none() {
            m.object_first_seen_s = Some(time);
        }
    }

    /// Takes one state.
    pub fn visit(&mut self, s: &State) {
        let m = &mut self.summary;
        m.duration_s = s.time;
        if let Some(prev) = &self.last {
            let yaw = |p: &wbik::Pose| {
                let x = p.rotation * nalgebra::Vector3::x();
                x.y.atan2(x.x)
            };
            m.turned_rad += wrap_angle(yaw(&s.base) - yaw(&prev.base));
            if s.steps > prev.steps {
                m.step_durations_s.push(s.time - self.last_touchdown);
                self.last_touchdown = s.time;
            }
            // A supporting foot must not move: both in double support, the stance foot else.
            let moved = |a: &zmp_preview::FootPose, b: &zmp_preview::FootPose| {
                (a.position - b.position).norm()
            };
            let (dl, dr) =
                (moved(&s.feet.left, &prev.feet.left), moved(&s.feet.right, &prev.feet.right));
            let slip = match (s.support, prev.support) {
                (SupportPhase::DoubleSupport, SupportPhase::DoubleSupport) => dl.max(dr),
                (SupportPhase::SingleSupport { support }, _)
                | (_, SupportPhase::SingleSupport { support }) => match support {
                    zmp_preview::Foot::Left => dl,
                    zmp_preview::Foot::Right => dr,
                },
            };
            m.max_support_slip_m = m.max_support_slip_m.max(slip);
        }
        m.steps = s.steps;
        m.com_height_min_m = m.com_height_min_m.min(s.com.z);
        m.com_height_drop_m = m.com_height_start_m - m.com_height_min_m;
        m.base_displacement_m = (s.base.translation.vector.xy() - self.start_base).norm();
        let margin = s.support_polygon.signed_distance(s.zmp);
        if margin < m.min_zmp_margin_m {
            m.min_zmp_margin_m = margin;
            m.min_zmp_margin_time_s = s.time;
        }
        if self.kinematic {
            m.fell |= margin < 0.0;
        }
        if s.q.iter().zip(&self.limits).any(|(q, (lo, hi))| q < lo || q > hi) {
            m.joint_limit_violations += 1;
        }
        let (l, w) = self.sole;
        if s.feet.left.sole(l, w).intersects(&s.feet.right.sole(l, w)) {
            m.feet_collisions += 1;
        }
        m.refused_commands = s.refused_total;
        m.failures = s.failures;
        self.last = Some(s.clone());
    }

    /// The summary so far.
    pub fn summary(&self) -> &Summary {
        &self.summary
    }
}

/// Whether the controller is standing still in steering (for scripts that wait).
pub fn is_idle(s: &State) -> bool {
    s.phase == Phase::Steering
}
