//! Live steering: the controller in real time, fed over zero-copy shared memory (iceoryx2).
//!
//! `headsteer live` ([`run`]) runs the controller every 5 ms on absolute deadlines
//! ([`clock::Ticker`]), reads every sample waiting on `<prefix>/input`, passes it through
//! validation and the watchdog ([`guard::InputGuard`]), ticks the world ([`LiveWorld`]), logs
//! the command it actually used (so `headsteer replay` reproduces a live run bit for bit), and
//! publishes a [`StateSample`] on `<prefix>/state`. It stops on SIGINT (Ctrl-C), SIGTERM or
//! after a set duration, finishes the MCAP log, and reports late ticks. `docs/live.md` is the
//! user's guide.

pub mod clock;
pub mod guard;
pub mod ipc;
pub mod payload;
mod world;

use std::fmt;
use std::path::PathBuf;

use serde::Serialize;

use crate::command::Command;
use crate::config::Config;
use crate::error::ControllerError;
use crate::log::{LogError, LogSettings, Logger, RunInfo};
use crate::sim::SimulationError;

pub use guard::{GuardSettings, InputGuard, Refusal};
pub use payload::{
    HealthCounters, INPUT_TYPE_NAME, InputSample, MAX_JOINTS, PoseSample, STATE_TYPE_NAME,
    StateSample, health, phase,
};
pub use world::{LiveWorld, WorldKind};

/// Errors of the live processes. Every message is one line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LiveError {
    /// The controller (config, model).
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// The Rapier world.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// The MCAP log.
    #[error(transparent)]
    Log(#[from] LogError),
    /// iceoryx2: creating a node, a service or a port; sending or receiving.
    #[error("iceoryx2: {0}")]
    Ipc(String),
    /// Bad settings or a robot the payload cannot carry.
    #[error("{0}")]
    Settings(String),
    /// An input device: spacenavd, evdev, the terminal.
    #[error("{0}")]
    Device(String),
}

/// Settings of [`run`].
#[derive(Debug, Clone, PartialEq)]
pub struct LiveSettings {
    /// Service prefix: `<prefix>/input`, `<prefix>/state`. Default `headsteer`.
    pub prefix: String,
    /// The world. Default kinematic.
    pub world: WorldKind,
    /// Stop after this many seconds of controller time; `None` (default): run until SIGINT
    /// or SIGTERM.
    pub duration: Option<f64>,
    /// Record the run into this MCAP file.
    pub log: Option<PathBuf>,
    /// Validation and watchdog.
    pub guard: GuardSettings,
    /// A tick that starts more than this after its deadline counts as late. Default 1 ms
    /// (a fifth of the period).
    pub late_threshold_ns: u64,
}

impl Default for LiveSettings {
    fn default() -> LiveSettings {
        LiveSettings {
            prefix: ipc::DEFAULT_PREFIX.to_string(),
            world: WorldKind::Kinematic,
            duration: None,
            log: None,
            guard: GuardSettings::default(),
            late_threshold_ns: 1_000_000,
        }
    }
}

impl LiveSettings {
    /// Sets [`LiveSettings::prefix`].
    pub fn prefix(mut self, prefix: impl Into<String>) -> Self {
        self.prefix = prefix.into();
        self
    }

    /// Sets [`LiveSettings::world`].
    pub fn world(mut self, world: WorldKind) -> Self {
        self.world = world;
        self
    }

    /// Sets [`LiveSettings::duration`] (s).
    pub fn duration(mut self, seconds: Option<f64>) -> Self {
        self.duration = seconds;
        self
    }

    /// Sets [`LiveSettings::log`].
    pub fn log(mut self, path: Option<PathBuf>) -> Self {
        self.log = path;
        self
    }

    /// Sets [`LiveSettings::guard`].
    pub fn guard(mut self, guard: GuardSettings) -> Self {
        self.guard = guard;
        self
    }
}

/// Why a live run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StopReason {
    /// SIGINT or SIGTERM.
    Signal,
    /// The set duration passed.
    Duration,
}

/// What `headsteer live` reports when it exits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LiveReport {
    /// `kinematic` or `rapier`.
    pub world: String,
    /// Why it stopped.
    pub stopped_by: StopReason,
    /// Control ticks run.
    pub ticks: u64,
    /// Controller time at the end, s.
    pub duration_s: f64,
    /// Ticks that started more than `late_threshold_ms` after their deadline.
    pub late_ticks: u64,
    /// The lateness threshold, ms.
    pub late_threshold_ms: f64,
    /// Worst start lateness, ms.
    pub worst_lateness_ms: f64,
    /// Deadlines skipped after an overrun of more than a period.
    pub missed_deadlines: u64,
    /// Longest work of one tick (input, controller, world, log, publish), ms.
    pub worst_tick_ms: f64,
    /// Input samples accepted.
    pub inputs_accepted: u64,
    /// Input samples refused, all reasons.
    pub inputs_refused: u64,
    /// Refused: NaN or infinite axis.
    pub refused_non_finite: u64,
    /// Refused: axis outside [−1, 1].
    pub refused_out_of_range: u64,
    /// Refused: stale or repeated sequence number.
    pub refused_sequence: u64,
    /// Refused: timestamp too old or ahead.
    pub refused_timestamp: u64,
    /// Times the watchdog zeroed the command.
    pub watchdog_trips: u64,
    /// Steps executed.
    pub steps: u64,
    /// Controller failures (IK or stepper; each kept the configuration).
    pub controller_failures: u64,
    /// The robot fell (Rapier world).
    pub fell: bool,
    /// The MCAP log written, if any.
    pub log: Option<String>,
}

impl fmt::Display for LiveReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let by = match self.stopped_by {
            StopReason::Signal => "signal",
            StopReason::Duration => "duration",
        };
        writeln!(
            f,
            "live: {} world, stopped by {by} after {} ticks ({:.3} s), {} steps{}",
            self.world,
            self.ticks,
            self.duration_s,
            self.steps,
            if self.fell { ", FELL" } else { "" }
        )?;
        writeln!(
            f,
            "timing: {} late ticks (> {:.1} ms), worst lateness {:.3} ms, {} missed deadlines, worst tick {:.3} ms",
            self.late_ticks,
            self.late_threshold_ms,
            self.worst_lateness_ms,
            self.missed_deadlines,
            self.worst_tick_ms
        )?;
        write!(
            f,
            "input: {} accepted, {} refused (non-finite {}, out of range {}, sequence {}, timestamp {}), {} watchdog trips, {} controller failures",
            self.inputs_accepted,
            self.inputs_refused,
            self.refused_non_finite,
            self.refused_out_of_range,
            self.refused_sequence,
            self.refused_timestamp,
            self.watchdog_trips,
            self.controller_failures
        )?;
        if let Some(log) = &self.log {
            write!(f, "\nlog: {log}")?;
        }
        Ok(())
    }
}

/// The controller time step in ns.
fn period_ns(config: &Config) -> Result<u64, LiveError> {
    let dt = config.controller.dt;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(LiveError::Settings(format!("controller dt {dt} s is not positive")));
    }
    Ok((dt * 1e9).round() as u64)
}

/// Runs the live loop until SIGINT/SIGTERM or the set duration; `ready` is called once the
/// services are open (with a one-line description), before the first tick.
pub fn run(
    config: Config,
    settings: &LiveSettings,
    mut ready: impl FnMut(&str),
) -> Result<LiveReport, LiveError> {
    ipc::check_prefix(&settings.prefix)?;
    let n = config.robot.model.nq();
    if n > MAX_JOINTS {
        return Err(LiveError::Settings(format!(
            "the robot has {n} joints; the state payload carries at most {MAX_JOINTS}"
        )));
    }
    if let Some(d) = settings.duration
        && !(d.is_finite() && d >= 0.0)
    {
        return Err(LiveError::Settings(format!("duration {d} s must be a non-negative number")));
    }
    let period = period_ns(&config)?;
    let dt = config.controller.dt;
    let max_ticks = settings.duration.map(|d| (d / dt).round() as u64);

    let mut world = LiveWorld::new(settings.world, config)?;
    let removed = ipc::remove_dead_nodes()?;
    let node = ipc::node("headsteer-live")?;
    let input = ipc::input_subscriber(&node, &settings.prefix)?;
    let state_pub = ipc::state_publisher(&node, &settings.prefix)?;
    let mut logger = match &settings.log {
        Some(path) => {
            let run = RunInfo::new("live", "live steering over iceoryx2", world.kind().name());
            Some(Logger::create(path, world.controller(), &run, LogSettings::default())?)
        }
        None => None,
    };

    let mut guard = InputGuard::new(settings.guard);
    let mut sample = StateSample::default();
    sample.fill(0, &world.published_state());
    sample.health = health::WATCHDOG;
    ipc::send(&state_pub, sample)?;
    let leftovers = match removed {
        0 => String::new(),
        n => format!(" (removed the leftovers of {n} dead iceoryx2 node(s))"),
    };
    ready(&format!(
        "headsteer live: {} world, reading {}, publishing {} every {:.1} ms{leftovers}",
        world.kind().name(),
        ipc::input_service(&settings.prefix),
        ipc::state_service(&settings.prefix),
        period as f64 / 1e6
    ));

    let mut ticker = clock::Ticker::new(period, settings.late_threshold_ns);
    let mut tick = 0u64;
    let mut stopped_by = StopReason::Duration;
    let mut failure: Option<LiveError> = None;
    loop {
        if max_ticks.is_some_and(|m| tick >= m) {
            break;
        }
        let Some(start) = ticker.wait(|| ipc::termination_requested(&node)) else {
            stopped_by = StopReason::Signal;
            break;
        };
        if ipc::termination_requested(&node) {
            stopped_by = StopReason::Signal;
            break;
        }
        match live_tick(
            &mut world,
            &mut guard,
            &input,
            &state_pub,
            logger.as_mut(),
            &mut sample,
            tick + 1,
            &start,
            ticker.stats(),
        ) {
            Ok(()) => tick += 1,
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
    }
    let log = match logger {
        Some(l) => {
            l.finish()?;
            settings.log.as_ref().map(|p| p.display().to_string())
        }
        None => None,
    };
    if let Some(e) = failure {
        return Err(e);
    }
    let stats = ticker.stats();
    let c = guard.counters();
    let state = world.controller().state();
    Ok(LiveReport {
        world: world.kind().name().to_string(),
        stopped_by,
        ticks: tick,
        duration_s: state.time,
        late_ticks: stats.late,
        late_threshold_ms: settings.late_threshold_ns as f64 / 1e6,
        worst_lateness_ms: stats.worst_lateness_ns as f64 / 1e6,
        missed_deadlines: stats.missed,
        worst_tick_ms: stats.worst_work_ns as f64 / 1e6,
        inputs_accepted: c.accepted,
        inputs_refused: c.refused(),
        refused_non_finite: c.refused_non_finite,
        refused_out_of_range: c.refused_out_of_range,
        refused_sequence: c.refused_sequence,
        refused_timestamp: c.refused_timestamp,
        watchdog_trips: c.watchdog_trips,
        steps: state.steps as u64,
        controller_failures: state.failures,
        fell: world.fell(),
        log,
    })
}

/// One tick of the live loop: input, controller and world, log, state.
#[allow(clippy::too_many_arguments)]
fn live_tick(
    world: &mut LiveWorld,
    guard: &mut InputGuard,
    input: &ipc::InputSubscriber,
    state_pub: &ipc::StatePublisher,
    logger: Option<&mut Logger<std::io::BufWriter<std::fs::File>>>,
    sample: &mut StateSample,
    tick: u64,
    start: &clock::TickStart,
    stats: &clock::TickStats,
) -> Result<(), LiveError> {
    let mut refused = false;
    ipc::drain(input, |s| refused |= guard.offer(s, start.now_ns).is_err())?;
    let command: Command = guard.command(start.now_ns);
    world.tick(&command)?;
    let sim = world.sim_sample();
    if let Some(l) = logger {
        l.log_tick(&command, world.controller(), sim.as_ref())?;
    }
    let state = world.published_state();
    sample.fill(tick, &state);
    let mut flags = if guard.is_fresh() { health::INPUT_FRESH } else { health::WATCHDOG };
    if refused {
        flags |= health::REFUSED;
    }
    if start.late {
        flags |= health::LATE;
    }
    if state.failures > 0 {
        flags |= health::CONTROLLER_FAILURE;
    }
    if world.fell() {
        flags |= health::FELL;
    }
    match world.cop() {
        Some(c) => {
            sample.cop = [c.x, c.y];
            flags |= health::COP_MEASURED;
        }
        None => sample.cop = [f64::NAN; 2],
    }
    sample.health = flags;
    let mut counters = *guard.counters();
    counters.late_ticks = stats.late;
    counters.worst_lateness_ns = stats.worst_lateness_ns;
    counters.missed_deadlines = stats.missed;
    sample.counters = counters;
    ipc::send(state_pub, *sample)
}
