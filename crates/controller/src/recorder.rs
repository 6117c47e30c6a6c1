//! The pass marks: what a run is judged by ([`Summary`]) and the observer that measures it
//! ([`Recorder`]).

use nalgebra::{Vector2, Vector3};
use serde::Serialize;
use wbik::Pose;
use zmp_preview::{Feet, SupportPhase, wrap_angle};

use crate::config::Config;
use crate::marks::{Judged, PassMark, landing_error, pass_marks, support_slip};
use crate::plant::Observation;
use crate::runner::{Observer, ObserverError, Tick};
use crate::state::State;
use crate::time::tick_time;

/// What a run is judged by. Units SI; the `--json` output of `headsteer run`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// `kinematic` or `rapier`.
    pub world: String,
    /// Control ticks run.
    pub ticks: u64,
    /// Simulated duration (s): `ticks` control periods ([`crate::tick_time`]: at 5 ms the
    /// double nearest `ticks / 200`, printed without float noise).
    pub duration_s: f64,
    /// Steps executed.
    pub steps: usize,
    /// Time between successive touch-downs (the first from the start) (s), a whole number of
    /// ticks each.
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
    /// What the world saw fall, in words (e.g. `link 'CHEST_LINK1' touched the ground`);
    /// `None` without a fall. In the kinematic world: the ZMP leaving the support polygon.
    pub fall_reason: Option<String>,
    /// Smallest distance of the measured centre of pressure inside the support polygon of the
    /// feet in contact over the run, at the control ticks with a foot on the ground (m;
    /// negative if it ever left it). `None` in the kinematic world (nothing is measured).
    pub min_cop_margin_m: Option<f64>,
    /// When the smallest CoP margin occurred (s); `None` in the kinematic world.
    pub min_cop_margin_time_s: Option<f64>,
    /// Measured ticks at which no foot was on the ground (no support polygon, no CoP margin).
    pub no_contact_ticks: u64,
    /// Largest horizontal miss of a landed sole (measured, at touch-down, from the support
    /// sole) against its planned footstep (from the controller's support sole), m; `None` in
    /// the kinematic world or without a step.
    pub max_landing_error_m: Option<f64>,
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
    /// The scenario's pass marks ([`crate::marks`]), judged at the end of the run.
    pub pass_marks: Vec<PassMark>,
    /// Every pass mark met (never by a robot that fell).
    pub passed: bool,
}

/// What the recorder keeps of the previous tick.
#[derive(Debug, Clone, Copy)]
struct Previous {
    base: Pose,
    steps: usize,
    feet: Feet,
    support: SupportPhase,
}

/// Accumulates a [`Summary`] from the ticks of a run: an [`Observer`]. In a measured world
/// the run is judged by what was measured ([`Observation::measured_state`]).
#[derive(Debug, Clone)]
pub struct Recorder {
    summary: Summary,
    last: Previous,
    /// Tick of the last touch-down (or the start).
    last_touchdown: u64,
    /// Control period (s).
    dt: f64,
    limits: Vec<(f64, f64)>,
    sole: (f64, f64),
    start_base: Vector2<f64>,
    /// Nothing measured: a fall is the ZMP leaving the support polygon. Otherwise the world
    /// reports falls.
    kinematic: bool,
}

fn yaw(p: &Pose) -> f64 {
    let x = p.rotation * Vector3::x();
    x.y.atan2(x.x)
}

impl Recorder {
    /// A recorder of a run of `scenario` by the robot of `config`, from its `start` (the
    /// controller's initial state; in a measured world, the object's visibility then).
    pub fn new(start: &Tick<'_>, config: &Config, scenario: &str) -> Recorder {
        let s = start.state;
        let model = &config.robot.model;
        let feet = config.robot.config.feet;
        let mut rec = Recorder {
            summary: Summary {
                scenario: scenario.to_string(),
                world: start.world.to_string(),
                ticks: s.tick,
                duration_s: s.time,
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
                fall_reason: None,
                min_cop_margin_m: None,
                min_cop_margin_time_s: None,
                no_contact_ticks: 0,
                max_landing_error_m: None,
                object_visible: None,
                object_visible_at_start: None,
                object_first_seen_s: None,
                refused_commands: 0,
                failures: 0,
                pass_marks: Vec::new(),
                passed: false,
            },
            last: Previous { base: s.base, steps: s.steps, feet: s.feet, support: s.support },
            last_touchdown: s.tick,
            dt: config.controller.dt,
            limits: model.joints().iter().map(|j| (j.limits.lower, j.limits.upper)).collect(),
            sole: (feet.length, feet.width),
            start_base: s.base.translation.vector.xy(),
            kinematic: start.observation.is_none(),
        };
        if let Some(o) = start.observation {
            rec.visit_visibility(o.time, o.visible);
        }
        rec
    }

    /// The summary so far (its pass marks not yet judged: [`Recorder::finish`]).
    pub fn summary(&self) -> &Summary {
        &self.summary
    }

    /// The summary with its pass marks judged.
    pub fn finish(mut self) -> Summary {
        let m = &self.summary;
        let marks = pass_marks(&Judged {
            scenario: &m.scenario,
            measured: !self.kinematic,
            fell: m.fell,
            com_height_start_m: m.com_height_start_m,
            steps: m.steps,
            turned_deg: m.turned_rad.to_degrees(),
            walked_m: m.base_displacement_m,
            com_drop_m: m.com_height_drop_m,
            min_cop_margin_m: m.min_cop_margin_m,
            no_contact_ticks: m.no_contact_ticks,
            max_landing_error_m: m.max_landing_error_m,
            max_support_slip_m: m.max_support_slip_m,
            object_visible: m.object_visible,
        });
        self.summary.passed = marks.iter().all(|k| k.passed);
        self.summary.pass_marks = marks;
        self.summary
    }

    fn visit_measured(&mut self, o: &Observation) {
        let m = &mut self.summary;
        if o.support_polygon.is_none() || !o.cop_margin.is_finite() {
            m.no_contact_ticks += 1;
        } else if m.min_cop_margin_m.is_none_or(|worst| o.cop_margin < worst) {
            m.min_cop_margin_m = Some(o.cop_margin);
            m.min_cop_margin_time_s = Some(o.time);
        }
        if let Some(f) = &o.fall {
            m.fell = true;
            m.fall_time_s.get_or_insert(f.time);
            m.fall_reason.get_or_insert_with(|| f.reason.clone());
        }
    }

    fn visit_visibility(&mut self, time: f64, visible: Option<bool>) {
        let Some(visible) = visible else { return };
        let m = &mut self.summary;
        m.object_visible_at_start.get_or_insert(visible);
        m.object_visible = Some(m.object_visible.unwrap_or(false) || visible);
        if visible && m.object_first_seen_s.is_none() {
            m.object_first_seen_s = Some(time);
        }
    }

    /// One state, with the base, CoM and feet that the run is judged by.
    fn visit(&mut self, s: &State, base: &Pose, com: &Vector3<f64>, feet: &Feet) {
        let m = &mut self.summary;
        let prev = &self.last;
        m.ticks = s.tick;
        m.duration_s = s.time;
        m.turned_rad += wrap_angle(yaw(base) - yaw(&prev.base));
        if s.steps > prev.steps {
            m.step_durations_s.push(tick_time(s.tick - self.last_touchdown, self.dt));
            self.last_touchdown = s.tick;
        }
        // A supporting foot must not move: both in double support, the stance foot else.
        let [dl, dr] = support_slip(feet, &prev.feet, s.support, prev.support);
        m.max_support_slip_m = m.max_support_slip_m.max(dl).max(dr);
        m.steps = s.steps;
        m.com_height_min_m = m.com_height_min_m.min(com.z);
        m.com_height_drop_m = m.com_height_start_m - m.com_height_min_m;
        m.base_displacement_m = (base.translation.vector.xy() - self.start_base).norm();
        let margin = s.support_polygon.signed_distance(s.zmp);
        if margin < m.min_zmp_margin_m {
            m.min_zmp_margin_m = margin;
            m.min_zmp_margin_time_s = s.time;
        }
        if self.kinematic && margin < 0.0 && !m.fell {
            m.fell = true;
            m.fall_reason = Some(format!("the ZMP left the support polygon at {:.3} s", s.time));
        }
        if s.q.iter().zip(&self.limits).any(|(q, (lo, hi))| q < lo || q > hi) {
            m.joint_limit_violations += 1;
        }
        let (l, w) = self.sole;
        if feet.left.sole(l, w).intersects(&feet.right.sole(l, w)) {
            m.feet_collisions += 1;
        }
        m.refused_commands = s.refused_total;
        m.failures = s.failures;
        self.last = Previous { base: *base, steps: s.steps, feet: *feet, support: s.support };
    }
}

impl Observer for Recorder {
    fn observe(&mut self, tick: &Tick<'_>) -> Result<(), ObserverError> {
        let s = tick.state;
        match tick.observation {
            None => self.visit(s, &s.base, &s.com, &s.feet),
            Some(o) => {
                // A touch-down: where the sole landed from the support sole, measured, against
                // the planned step from the controller's support sole (relative, so that the
                // measured robot's slow drift from the controller's frame is no miss).
                if s.steps > self.last.steps
                    && let Some(step) =
                        tick.executed.checked_sub(1).and_then(|i| tick.planned.get(i))
                {
                    let soles = Feet { left: o.soles[0], right: o.soles[1] };
                    let (miss, _) = landing_error(&soles, s.feet.get(step.foot.other()), step);
                    let worst = self.summary.max_landing_error_m.get_or_insert(0.0);
                    *worst = worst.max(miss);
                }
                let feet = Feet { left: o.soles[0], right: o.soles[1] };
                self.visit(s, &o.base, &o.com, &feet);
                self.visit_measured(o);
                self.visit_visibility(o.time, o.visible);
            }
        }
        Ok(())
    }
}
