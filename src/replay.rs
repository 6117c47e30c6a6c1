//! Deterministic replay: re-run the controller (and, for a run recorded in the Rapier world,
//! the simulation) from a log's `/input/raw` and the config stored in the log, and check that
//! every state it produces is bit-identical to the logged one.
//!
//! Compared, tick by tick: `/controller/state` (including tick 0, which checks that the stored
//! config rebuilds the same robot), `/input/filtered`, `/controller/footsteps` and, in the
//! Rapier world, `/sim/measured`. A Rapier run's world is rebuilt from the stored robot config
//! (its `[simulation]` section, [`SimulationSettings::for_config`]) and the stored scene (the
//! metadata's `scene`; logs without one get their scenario's, [`scenario_scene_name`]). Floats
//! are compared by their bits (the log stores them with shortest round-trip formatting). The
//! visual channels (`/tf`, `/scene`) derive from these and are not compared.

use std::fmt;
use std::path::Path;

use serde::Serialize;
use serde_json::Value;

use crate::words::count;

use controller::{Controller, KINEMATIC, Kinematic, Plant, Runner};
use runlog::{
    ControllerStateMsg, FootstepMsg, FootstepsMsg, InputMsg, LogError, LogFile, SimMeasuredMsg,
    Time, nanos, topics,
};
use simulation::{Simulation, SimulationError, SimulationSettings, scenario_scene_name};

/// A successful replay.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayReport {
    /// Scenario name.
    pub scenario: String,
    /// World the run was recorded in (and replayed in).
    pub world: String,
    /// The Rapier world's scene the run was replayed in; `None` in the kinematic world.
    pub scene: Option<String>,
    /// Control ticks replayed.
    pub ticks: usize,
    /// Simulated duration (s).
    pub duration_s: f64,
    /// Steps executed.
    pub steps: u64,
}

impl fmt::Display for ReplayReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let scene = self.scene.as_ref().map_or(String::new(), |s| format!(", scene {s}"));
        let what = if self.scene.is_some() { "state and measurement" } else { "state" };
        write!(
            f,
            "replay OK: {} ({} world{scene}), {}, {:.3} s, {}: every {what} identical to the log",
            self.scenario,
            self.world,
            count(self.ticks as u64, "tick"),
            self.duration_s,
            count(self.steps, "step")
        )
    }
}

/// Why a replay failed. One line each.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReplayError {
    /// The log could not be read, or its config does not build a controller.
    #[error(transparent)]
    Log(#[from] LogError),
    /// The stored config or scene does not build the Rapier world, or the world failed.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// The log was recorded in a world this version cannot replay.
    #[error(
        "cannot replay a run of the '{0}' world (this version replays the kinematic and rapier worlds)"
    )]
    Unsupported(String),
    /// The log does not start at the start of a run (its tick 0 is later than t = 0).
    #[error(
        "the log starts at t = {0:.3} s, not at the start of a run: replay needs a run logged from its start"
    )]
    NotFromStart(f64),
    /// The replay produced another value than the log.
    #[error(
        "replay differs at tick {tick} (t = {time:.3} s): {topic} {field} is {logged} in the log, {replayed} in the replay"
    )]
    Differs {
        /// First differing tick.
        tick: u64,
        /// Its simulated time (s).
        time: f64,
        /// The channel.
        topic: String,
        /// The field (JSON path).
        field: String,
        /// The logged value (JSON).
        logged: String,
        /// The replayed value (JSON).
        replayed: String,
    },
}

impl From<controller::ControllerError> for ReplayError {
    fn from(e: controller::ControllerError) -> Self {
        ReplayError::Log(LogError::Controller(e))
    }
}

/// Replays a log file.
pub fn replay_file(path: impl AsRef<Path>) -> Result<ReplayReport, ReplayError> {
    replay(&LogFile::read(path)?)
}

/// Replays a log read back.
pub fn replay(log: &LogFile) -> Result<ReplayReport, ReplayError> {
    let config = log.meta.config()?;
    match log.meta.world.as_str() {
        KINEMATIC => {
            let ctl = Controller::new(config).map_err(LogError::from)?;
            replay_on(&mut Runner::new(ctl, Kinematic), log, None)
        }
        simulation::WORLD => {
            if log.sim.len() != log.ticks() {
                return Err(LogError::MissingChannel(topics::SIM_MEASURED.into()).into());
            }
            let name = match &log.meta.scene {
                Some(s) => s.clone(),
                None => scenario_scene_name(&log.meta.scenario).to_string(),
            };
            let settings = SimulationSettings::for_config(&config)?;
            let scene = simulation::scene_by_name(&name, &config.robot)?;
            let mut sim = Simulation::new(config, settings, &scene)?;
            replay_on(sim.runner_mut(), log, Some(name))
        }
        other => Err(ReplayError::Unsupported(other.to_string())),
    }
}

/// Re-runs `log` on `runner` (just built from the log's config) and compares every tick.
fn replay_on<P: Plant>(
    runner: &mut Runner<P>,
    log: &LogFile,
    scene: Option<String>,
) -> Result<ReplayReport, ReplayError>
where
    ReplayError: From<P::Error>,
{
    if log.states[0].time != 0.0 {
        return Err(ReplayError::NotFromStart(log.states[0].time));
    }
    let names = &log.meta.joint_names;
    let dt = runner.controller().config().controller.dt;

    let ctl = runner.controller();
    compare(0, 0.0, topics::CONTROLLER_STATE, &log.states[0], &state_msg(0, ctl), names)?;
    let mut footsteps = log.footsteps.iter().peekable();
    let mut seen = (ctl.planned_footsteps().len(), ctl.executed_footsteps().len());
    footstep_check(0, 0.0, Some(footsteps_msg(0, 0, ctl)), &mut footsteps)?;

    for (k, raw) in log.raw.iter().enumerate() {
        let tick = k as u64 + 1;
        let time = log.states[k + 1].time;
        runner.tick(&raw.command())?;
        let ctl = runner.controller();
        let s = ctl.state();
        compare(
            tick,
            time,
            topics::CONTROLLER_STATE,
            &log.states[k + 1],
            &state_msg(tick, ctl),
            names,
        )?;
        let filtered = InputMsg::new(tick, s.time, &s.filtered, 0);
        compare(tick, time, topics::INPUT_FILTERED, &log.filtered[k], &filtered, names)?;
        let now = (ctl.planned_footsteps().len(), ctl.executed_footsteps().len());
        let emitted = (now != seen).then(|| footsteps_msg(tick, nanos(s.time), ctl));
        seen = now;
        footstep_check(tick, time, emitted, &mut footsteps)?;
        if let Some(o) = runner.plant().observation() {
            let measured = SimMeasuredMsg::new(tick, nanos(s.time), o);
            compare(tick, time, topics::SIM_MEASURED, &log.sim[k], &measured, names)?;
        }
    }
    if let Some(extra) = footsteps.next() {
        return Err(differs(
            extra.tick,
            extra.tick as f64 * dt,
            topics::CONTROLLER_FOOTSTEPS,
            "(message)".into(),
            "present".into(),
            "absent".into(),
        ));
    }
    Ok(ReplayReport {
        scenario: log.meta.scenario.clone(),
        world: log.meta.world.clone(),
        scene,
        ticks: log.ticks(),
        duration_s: log.duration(),
        steps: log.states.last().map_or(0, |s| s.steps),
    })
}

fn state_msg(tick: u64, ctl: &Controller) -> ControllerStateMsg {
    ControllerStateMsg::new(tick, ctl.state())
}

fn footsteps_msg(tick: u64, t: u64, ctl: &Controller) -> FootstepsMsg {
    FootstepsMsg {
        timestamp: Time::from_nanos(t),
        tick,
        planned: ctl.planned_footsteps().iter().map(FootstepMsg::from).collect(),
        executed: ctl.executed_footsteps().len() as u64,
    }
}

fn footstep_check<'a>(
    tick: u64,
    time: f64,
    emitted: Option<FootstepsMsg>,
    logged: &mut std::iter::Peekable<impl Iterator<Item = &'a FootstepsMsg>>,
) -> Result<(), ReplayError> {
    let here = logged.next_if(|m| m.tick <= tick);
    match (here, emitted) {
        (None, None) => Ok(()),
        (Some(l), Some(e)) => compare(tick, time, topics::CONTROLLER_FOOTSTEPS, l, &e, &[]),
        (l, e) => Err(differs(
            tick,
            time,
            topics::CONTROLLER_FOOTSTEPS,
            "(message)".into(),
            if l.is_some() { "present" } else { "absent" }.into(),
            if e.is_some() { "present" } else { "absent" }.into(),
        )),
    }
}

fn differs(
    tick: u64,
    time: f64,
    topic: &str,
    field: String,
    logged: String,
    replayed: String,
) -> ReplayError {
    ReplayError::Differs { tick, time, topic: topic.to_string(), field, logged, replayed }
}

fn compare<T: Serialize>(
    tick: u64,
    time: f64,
    topic: &str,
    logged: &T,
    replayed: &T,
    joint_names: &[String],
) -> Result<(), ReplayError> {
    let to_value = |v: &T| serde_json::to_value(v).unwrap_or(Value::Null);
    let (a, b) = (to_value(logged), to_value(replayed));
    let mut path = String::new();
    match first_difference(&a, &b, &mut path) {
        None => Ok(()),
        Some((x, y)) => {
            // Name the joint of a differing joint position.
            if let Some(rest) = path.strip_prefix("q[")
                && let Some(name) = rest
                    .trim_end_matches(']')
                    .parse::<usize>()
                    .ok()
                    .and_then(|i| joint_names.get(i))
            {
                path = format!("{path} ({name})");
            }
            Err(differs(tick, time, topic, path, x.to_string(), y.to_string()))
        }
    }
}

/// The first place where `a` and `b` differ (numbers by their bits), with its path.
fn first_difference(a: &Value, b: &Value, path: &mut String) -> Option<(Value, Value)> {
    let len = path.len();
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter().find_map(|k| {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
                let null = Value::Null;
                let d =
                    first_difference(x.get(k).unwrap_or(&null), y.get(k).unwrap_or(&null), path);
                if d.is_none() {
                    path.truncate(len);
                }
                d
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).enumerate().find_map(|(i, (u, v))| {
                path.push_str(&format!("[{i}]"));
                let d = first_difference(u, v, path);
                if d.is_none() {
                    path.truncate(len);
                }
                d
            })
        }
        (Value::Number(x), Value::Number(y)) => {
            let same = match (x.as_u64(), y.as_u64(), x.as_i64(), y.as_i64()) {
                (Some(p), Some(q), _, _) => p == q,
                (_, _, Some(p), Some(q)) => p == q,
                _ => x.as_f64().map(f64::to_bits) == y.as_f64().map(f64::to_bits),
            };
            (!same).then(|| (a.clone(), b.clone()))
        }
        _ => (a != b).then(|| (a.clone(), b.clone())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_are_found_by_bits_with_their_path() {
        let a: Value = serde_json::json!({ "q": [0.1, 0.2], "com": { "x": 1.0 }, "n": 3 });
        let mut b = a.clone();
        assert_eq!(first_difference(&a, &b, &mut String::new()), None);
        b["q"][1] = serde_json::json!(f64::from_bits(0.2f64.to_bits() + 1));
        let mut path = String::new();
        assert!(first_difference(&a, &b, &mut path).is_some());
        assert_eq!(path, "q[1]");
        let mut c = a.clone();
        c["com"]["x"] = serde_json::json!(-1.0);
        let mut path = String::new();
        assert!(first_difference(&a, &c, &mut path).is_some());
        assert_eq!(path, "com.x");
        // 0.0 and -0.0 are equal as numbers, not as bits.
        let (z, nz) = (serde_json::json!([0.0]), serde_json::json!([-0.0]));
        assert!(first_difference(&z, &nz, &mut String::new()).is_some());
    }
}
