//! A closed-loop operator: what the paper's user did by watching the robot, for the three
//! scenarios' goals, on any robot. It reads the robot's state every tick (the waist's and the
//! head's yaw, how far the waist walked, the CoM height, and in a measured world whether the
//! head camera sees the object) and pushes the 6D mouse's axes until the goal is met, then
//! lets go and waits for the robot to settle. In a measured world it watches the measured
//! robot, as a person does: the waist is the measured base, and the head's yaw is the
//! measured base's plus the head's yaw relative to the waist (the joints follow their
//! commands; the feet may slip in yaw, and the person turns on until the robot, not the plan,
//! faces the goal). Deterministic: it reads no clock.
//!
//! - `turn-on-spot`: yaw the head left, slowing down (proportional to what is left) as it
//!   nears a full turn, until the head faces where it started; then wait for the last steps.
//! - `find-hidden-object`: push forward until the waist has walked the goal plus 15%, wait,
//!   yaw back by 180° (as for the turn), then look right and left until the object is seen.
//! - `look-under-table`: push the head down until the CoM has dropped the goal plus 25% or the
//!   robot starts a step (at most 12 s), then pitch the head down until the object is seen (a measured world) or for
//!   0.75 s; hold.
//!
//! Goals are the pass marks' ([`crate::marks`]), lengths scaled by the robot's CoM height.

use zmp_preview::wrap_angle;

use crate::command::Command;
use crate::marks::HRP2C_COM_HEIGHT_M;
use crate::runner::Tick;
use stepper::Phase;
use wbik::Pose;

/// The scenario an [`Operator`] plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Goal {
    /// Turn 360° on the spot.
    TurnOnSpot,
    /// Walk, turn back and find the object behind the screen.
    FindHiddenObject,
    /// Crouch and look under the table.
    LookUnderTable,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    Settle,
    Walk,
    Pause,
    Turn,
    ScanRight,
    ScanLeft,
    Lower,
    Pitch,
    Hold,
    Done,
}

/// A person at the mouse who steers until the goal is met ([module docs](self)).
#[derive(Debug, Clone)]
pub struct Operator {
    goal: Goal,
    stage: Stage,
    /// When the stage began, s.
    since: f64,
    started: bool,
    start_xy: nalgebra::Vector2<f64>,
    com0: f64,
    /// Head yaw (world) turned since the start, unwrapped, rad.
    head_turned: f64,
    last_head_yaw: f64,
    /// Last time the robot was stepping (or the stage began), s.
    last_busy: f64,
    seen: bool,
}

/// Largest push of an axis (of 1).
const PUSH: f64 = 0.8;
/// Yaw push per radian still to turn (the user slows as the robot nears the goal).
const YAW_GAIN: f64 = 1.5;

fn yaw(p: &Pose) -> f64 {
    let x = p.rotation * nalgebra::Vector3::x();
    x.y.atan2(x.x)
}

impl Operator {
    /// The operator of a built-in scenario, `None` for another name.
    pub fn for_scenario(name: &str) -> Option<Operator> {
        let goal = match name {
            "turn-on-spot" => Goal::TurnOnSpot,
            "find-hidden-object" => Goal::FindHiddenObject,
            "look-under-table" => Goal::LookUnderTable,
            _ => return None,
        };
        Some(Operator {
            goal,
            stage: Stage::Settle,
            since: 0.0,
            started: false,
            start_xy: nalgebra::Vector2::zeros(),
            com0: 0.0,
            head_turned: 0.0,
            last_head_yaw: 0.0,
            last_busy: 0.0,
            seen: false,
        })
    }

    /// The goal it plays.
    pub fn goal(&self) -> Goal {
        self.goal
    }

    /// Whether the goal is met and the robot has settled.
    pub fn done(&self) -> bool {
        self.stage == Stage::Done
    }

    fn next(&mut self, stage: Stage, t: f64) {
        self.stage = stage;
        self.since = t;
        self.last_busy = t;
    }

    /// The axes for the next tick, from the last one (`tick`: the start or the tick before).
    pub fn command(&mut self, tick: &Tick<'_>) -> Command {
        let s = tick.state;
        let t = s.time;
        let base = tick.observation.map_or(s.base, |o| o.base);
        let com_z = tick.observation.map_or(s.com.z, |o| o.com.z);
        // Measured: the base as measured, the neck and torso as commanded.
        let head_yaw = match tick.observation {
            Some(o) => yaw(&o.base) + wrap_angle(yaw(&s.head) - yaw(&s.base)),
            None => yaw(&s.head),
        };
        if !self.started {
            self.started = true;
            self.start_xy = base.translation.vector.xy();
            self.com0 = com_z;
            self.last_head_yaw = head_yaw;
        }
        self.head_turned += wrap_angle(head_yaw - self.last_head_yaw);
        self.last_head_yaw = head_yaw;
        if tick.observation.and_then(|o| o.visible) == Some(true) {
            self.seen = true;
        }
        let measured = tick.observation.is_some_and(|o| o.visible.is_some());
        if s.phase != Phase::Steering {
            self.last_busy = t;
        }
        let settled = |me: &Operator, quiet: f64| t - me.last_busy >= quiet;
        let scale = self.com0 / HRP2C_COM_HEIGHT_M;
        let in_stage = t - self.since;
        let mut axes = [0.0; 6];
        let turn_to =
            |me: &Operator, angle: f64| (YAW_GAIN * (angle - me.head_turned)).clamp(-PUSH, PUSH);
        match (self.goal, self.stage) {
            (_, Stage::Done) => {}
            (_, Stage::Settle) => {
                if in_stage >= 1.0 {
                    let first = match self.goal {
                        Goal::TurnOnSpot => Stage::Turn,
                        Goal::FindHiddenObject => Stage::Walk,
                        Goal::LookUnderTable => Stage::Lower,
                    };
                    self.next(first, t);
                }
            }
            (Goal::TurnOnSpot, Stage::Turn) | (Goal::FindHiddenObject, Stage::Turn) => {
                let angle = if self.goal == Goal::TurnOnSpot {
                    std::f64::consts::TAU
                } else {
                    std::f64::consts::PI
                };
                if (angle - self.head_turned).abs() < 2f64.to_radians() {
                    let then =
                        if self.goal == Goal::TurnOnSpot { Stage::Hold } else { Stage::ScanRight };
                    self.next(then, t);
                } else {
                    axes[5] = turn_to(self, angle);
                }
            }
            (Goal::FindHiddenObject, Stage::Walk) => {
                let walked = (base.translation.vector.xy() - self.start_xy).norm();
                if walked >= 1.5 * scale * 1.15 {
                    self.next(Stage::Pause, t);
                } else {
                    axes[0] = PUSH;
                }
            }
            (_, Stage::Pause) => {
                if in_stage >= 1.0 && settled(self, 1.0) {
                    self.next(Stage::Turn, t);
                }
            }
            (_, Stage::ScanRight) => {
                // Look about 25° right of straight back, then as far left, stopping on sight.
                if self.seen || !measured {
                    self.next(Stage::Hold, t);
                } else if in_stage >= 1.0 {
                    self.next(Stage::ScanLeft, t);
                } else {
                    axes[5] = -0.5;
                }
            }
            (_, Stage::ScanLeft) => {
                if self.seen || in_stage >= 2.0 {
                    self.next(Stage::Hold, t);
                } else {
                    axes[5] = 0.5;
                }
            }
            (_, Stage::Lower) => {
                let dropped = self.com0 - com_z;
                // Down until deep enough, or until the robot starts a step (the head has left
                // the safe circle: a person lets go then), at most 12 s.
                if dropped >= 0.12 * scale * 1.25 || s.phase != Phase::Steering || in_stage >= 12.0
                {
                    self.next(Stage::Pitch, t);
                } else {
                    axes[2] = -PUSH;
                }
            }
            (_, Stage::Pitch) => {
                let enough = if measured { self.seen } else { in_stage >= 0.75 };
                if enough || in_stage >= 3.0 {
                    self.next(Stage::Hold, t);
                } else {
                    axes[4] = 0.4;
                }
            }
            (_, Stage::Hold) => {
                if in_stage >= 3.0 && settled(self, 2.0) {
                    self.next(Stage::Done, t);
                }
            }
            (_, Stage::Walk | Stage::Turn) => self.next(Stage::Hold, t),
        }
        Command::new(axes)
    }
}
