//! Live steering: the controller in real time, fed over zero-copy shared memory (iceoryx2).
//!
//! `headsteer live` ([`run`]) runs the controller every 5 ms on absolute deadlines
//! ([`clock::Ticker`]): it reads every sample waiting on `<prefix>/input`, passes it through
//! validation and the watchdog ([`guard::InputGuard`]), ticks the one loop
//! ([`controller::Runner`], in the kinematic or the Rapier world), and publishes a
//! [`StateSample`] on `<prefix>/state` (a zero-copy hand-off of 896 bytes). The MCAP log of the
//! command it actually used (so `headsteer replay` reproduces a live run bit for bit) is
//! written on a thread of its own behind a bounded queue ([`crate::offload::Offload`]): JSON
//! and zstd never run inside the 5 ms tick. It stops on SIGINT (Ctrl-C), SIGTERM or after a
//! set duration, finishes the log, and reports late ticks and anything the queue dropped.
//! `docs/live.md` is the user's guide.

pub mod clock;
pub mod guard;
pub mod ipc;
pub mod payload;

use std::fmt;
use std::path::PathBuf;

use serde::Serialize;

use controller::{
    Command, Config, Controller, ControllerError, Kinematic, Observer, Plant, Runner,
};
use runlog::{LogError, LogSettings, Logger, RunInfo};
use sim_rapier::Scene;
use simulation::{Simulation, SimulationError, SimulationSettings};

use crate::World;
use crate::offload::Offload;
use crate::words::count;

pub use guard::{GuardSettings, GuardSettingsBuilder, InputGuard, Refusal};
pub use payload::{
    HealthCounters, INPUT_TYPE_NAME, InputSample, MAX_JOINTS, PoseSample, STATE_TYPE_NAME,
    StateSample, health, phase,
};

/// Ticks of the log writer's queue: 5 s at 5 ms (the writer keeps up on average; the queue
/// absorbs its stalls).
pub const LOG_QUEUE_TICKS: usize = 1000;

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
    /// Another controller already runs on the service prefix (named with its process).
    #[error("{0}")]
    Busy(String),
}

/// Settings of [`run`].
#[derive(Debug, Clone, PartialEq)]
pub struct LiveSettings {
    /// Service prefix: `<prefix>/input`, `<prefix>/state`. Default `headsteer`.
    pub prefix: String,
    /// The world. Default kinematic.
    pub world: World,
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
            world: World::Kinematic,
            duration: None,
            log: None,
            guard: GuardSettings::default(),
            late_threshold_ns: 1_000_000,
        }
    }
}

impl LiveSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> LiveSettingsBuilder {
        LiveSettingsBuilder { settings: LiveSettings::default() }
    }

    /// Checks the fields: a valid service prefix, a non-negative duration, the guard's
    /// settings, a positive lateness threshold.
    pub fn validate(&self) -> Result<(), LiveError> {
        ipc::check_prefix(&self.prefix)?;
        if let Some(d) = self.duration
            && !(d.is_finite() && d >= 0.0)
        {
            return Err(LiveError::Settings(format!(
                "duration {d} s must be a non-negative number"
            )));
        }
        if self.late_threshold_ns == 0 {
            return Err(LiveError::Settings("the lateness threshold must be positive".into()));
        }
        self.guard.validate()
    }
}

/// Builds [`LiveSettings`]; [`LiveSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct LiveSettingsBuilder {
    settings: LiveSettings,
}

impl LiveSettingsBuilder {
    /// Sets [`LiveSettings::prefix`].
    pub fn prefix(mut self, prefix: impl Into<String>) -> Self {
        self.settings.prefix = prefix.into();
        self
    }

    /// Sets [`LiveSettings::world`].
    pub fn world(mut self, world: World) -> Self {
        self.settings.world = world;
        self
    }

    /// Sets [`LiveSettings::duration`] (s).
    pub fn duration(mut self, seconds: Option<f64>) -> Self {
        self.settings.duration = seconds;
        self
    }

    /// Sets [`LiveSettings::log`].
    pub fn log(mut self, path: Option<PathBuf>) -> Self {
        self.settings.log = path;
        self
    }

    /// Sets [`LiveSettings::guard`].
    pub fn guard(mut self, guard: GuardSettings) -> Self {
        self.settings.guard = guard;
        self
    }

    /// Sets [`LiveSettings::late_threshold_ns`].
    pub fn late_threshold_ns(mut self, ns: u64) -> Self {
        self.settings.late_threshold_ns = ns;
        self
    }

    /// The settings, validated.
    pub fn build(self) -> Result<LiveSettings, LiveError> {
        self.settings.validate()?;
        Ok(self.settings)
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
    /// Ticks the log writer's queue dropped (0: the log is complete).
    pub log_dropped: u64,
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
            "live: {} world, stopped by {by} after {} ({:.3} s), {}{}",
            self.world,
            count(self.ticks, "tick"),
            self.duration_s,
            count(self.steps, "step"),
            if self.fell { ", FELL" } else { "" }
        )?;
        writeln!(
            f,
            "timing: {} (> {:.1} ms), worst lateness {:.3} ms, {}, worst tick {:.3} ms",
            count(self.late_ticks, "late tick"),
            self.late_threshold_ms,
            self.worst_lateness_ms,
            count(self.missed_deadlines, "missed deadline"),
            self.worst_tick_ms
        )?;
        write!(
            f,
            "input: {} accepted, {} refused (non-finite {}, out of range {}, sequence {}, timestamp {}), {}, {}",
            self.inputs_accepted,
            self.inputs_refused,
            self.refused_non_finite,
            self.refused_out_of_range,
            self.refused_sequence,
            self.refused_timestamp,
            count(self.watchdog_trips, "watchdog trip"),
            count(self.controller_failures, "controller failure")
        )?;
        if let Some(log) = &self.log {
            match self.log_dropped {
                0 => write!(f, "\nlog: {log}")?,
                n => write!(
                    f,
                    "\nlog: {log} (INCOMPLETE: {} dropped by the writer queue)",
                    count(n, "tick")
                )?,
            }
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
    ready: impl FnMut(&str),
) -> Result<LiveReport, LiveError> {
    settings.validate()?;
    let n = config.robot.model.nq();
    if n > MAX_JOINTS {
        return Err(LiveError::Settings(format!(
            "the robot has {n} joints; the state payload carries at most {MAX_JOINTS}"
        )));
    }
    period_ns(&config)?;
    match settings.world {
        World::Kinematic => {
            live_loop(Runner::new(Controller::new(config)?, Kinematic), settings, ready)
        }
        World::Rapier => {
            let sim_settings = SimulationSettings::for_config(&config)?;
            let sim = Simulation::new(config, sim_settings, &Scene::empty())?;
            live_loop(sim.into_runner(), settings, ready)
        }
    }
}

fn live_loop<P: Plant>(
    mut runner: Runner<P>,
    settings: &LiveSettings,
    mut ready: impl FnMut(&str),
) -> Result<LiveReport, LiveError>
where
    LiveError: From<P::Error>,
{
    let config = runner.controller().config();
    let period = period_ns(config)?;
    let dt = config.controller.dt;
    let max_ticks = settings.duration.map(|d| (d / dt).round() as u64);
    let world = runner.view().world;

    let removed = ipc::remove_dead_nodes()?;
    let node = ipc::node("headsteer-live")?;
    let input = ipc::input_subscriber(&node, &settings.prefix)?;
    let state_pub = ipc::state_publisher(&node, &settings.prefix)?;
    // One controller per prefix: checked with our publisher in place, so of two started at
    // once at least one sees the other (never both run).
    if let Some(other) = ipc::other_state_publisher(&node, &settings.prefix)? {
        return Err(LiveError::Busy(format!(
            "another controller already publishes {}: pid {} ({}, iceoryx2 node {}); stop it, \
             or steer on another --prefix",
            ipc::state_service(&settings.prefix),
            other.pid,
            other.executable,
            other.node
        )));
    }
    let mut logger = match &settings.log {
        Some(path) => {
            let run = RunInfo::new("live", "live steering over iceoryx2", world);
            let start = runner.view();
            let log = Logger::create(path, config, &start, &run, LogSettings::default())?;
            Some(Offload::new(log, LOG_QUEUE_TICKS, start.planned.len()))
        }
        None => None,
    };

    let mut guard = InputGuard::new(settings.guard);
    let mut sample = StateSample::default();
    sample.fill(0, &published_state(&runner));
    sample.health = health::WATCHDOG;
    ipc::send(&state_pub, sample)?;
    let leftovers = match removed {
        0 => String::new(),
        n => format!(" (removed the leftovers of {})", count(n as u64, "dead iceoryx2 node")),
    };
    ready(&format!(
        "headsteer live: {world} world, reading {}, publishing {} every {:.1} ms{leftovers}",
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
        let sinks = LiveSinks { state: &state_pub, log: logger.as_mut().map(|l| l as _) };
        match live_tick(&mut runner, &mut guard, &input, sinks, &mut sample, &start, ticker.stats())
        {
            Ok(()) => tick += 1,
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
    }
    let (log, log_dropped) = match logger {
        Some(l) => {
            let dropped = l.dropped();
            let finished = l.finish().map_err(|e| LiveError::Settings(format!("log: {e}")))?;
            finished.finish()?;
            (settings.log.as_ref().map(|p| p.display().to_string()), dropped)
        }
        None => (None, 0),
    };
    if let Some(e) = failure {
        return Err(e);
    }
    let stats = ticker.stats();
    let c = guard.counters();
    let state = runner.state();
    Ok(LiveReport {
        world: world.to_string(),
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
        fell: runner.plant().observation().is_some_and(|o| o.fell()),
        log_dropped,
        log,
    })
}

/// The state to publish: the controller's, with the measured base pose, centre of mass and
/// soles in place of the plan where the world measures them (what a real robot's sensors
/// give).
fn published_state<P: Plant>(runner: &Runner<P>) -> std::borrow::Cow<'_, controller::State> {
    match runner.plant().observation() {
        None => std::borrow::Cow::Borrowed(runner.state()),
        Some(o) => std::borrow::Cow::Owned(o.measured_state(runner.state())),
    }
}

/// Where a live tick goes: the state service, and the log's queue.
struct LiveSinks<'a> {
    state: &'a ipc::StatePublisher,
    log: Option<&'a mut dyn Observer>,
}

/// One tick of the live loop: input, the loop's tick, the log's queue, the state.
fn live_tick<P: Plant>(
    runner: &mut Runner<P>,
    guard: &mut InputGuard,
    input: &ipc::InputSubscriber,
    sinks: LiveSinks<'_>,
    sample: &mut StateSample,
    start: &clock::TickStart,
    stats: &clock::TickStats,
) -> Result<(), LiveError>
where
    LiveError: From<P::Error>,
{
    let mut refused = false;
    ipc::drain(input, |s| refused |= guard.offer(s, start.now_ns).is_err())?;
    let command: Command = guard.command(start.now_ns);
    runner.tick(&command)?;
    if let Some(log) = sinks.log {
        log.observe(&runner.view()).map_err(|e| LiveError::Settings(format!("log: {e}")))?;
    }
    let state = published_state(runner);
    let tick = state.tick;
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
    let observation = runner.plant().observation();
    if observation.is_some_and(|o| o.fell()) {
        flags |= health::FELL;
    }
    match observation.and_then(|o| o.cop) {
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
    ipc::send(sinks.state, *sample)
}
