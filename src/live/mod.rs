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
use std::net::SocketAddr;
use std::path::PathBuf;

use serde::Serialize;

use controller::{
    Command, Config, Controller, ControllerError, Kinematic, Observer, Plant, Runner,
};
use runlog::{LogError, LogSettings, Logger, PropBox, RunInfo};
use sim_rapier::CameraSnapshot;
use sim_rapier::Scene;
use simulation::{Camera, Simulation, SimulationError, SimulationSettings, scene_by_name};
use simulation::{ImageSettings, RapierPlant};

use crate::World;
use crate::offload::Offload;
use crate::web::camera::CameraWorker;
use crate::web::{self, CockpitInfo, Health, LiveServer, PageMessage, PageServer, WebError};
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
    /// The Foxglove server or the cockpit page.
    #[error(transparent)]
    Web(#[from] WebError),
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
    /// The Foxglove WebSocket server's address; `None`: no server (and no page). Default
    /// 127.0.0.1:8765; port 0 takes any free port.
    pub foxglove: Option<SocketAddr>,
    /// The cockpit page's address; `None`: no page. Default 127.0.0.1:8080.
    pub page: Option<SocketAddr>,
    /// The Rapier world's scene, by name (`hidden-object`, `under-table`; default empty).
    pub scene: Option<String>,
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
            foxglove: web::DEFAULT_FOXGLOVE.parse().ok(),
            page: web::DEFAULT_PAGE.parse().ok(),
            scene: None,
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
        if self.page.is_some() && self.foxglove.is_none() {
            return Err(LiveError::Settings(
                "the cockpit page needs the Foxglove server (it is the page's data)".into(),
            ));
        }
        if let Some(name) = &self.scene {
            if self.world != World::Rapier {
                return Err(LiveError::Settings(format!(
                    "scene '{name}' needs the rapier world (--world rapier)"
                )));
            }
            simulation::check_scene_name(name)?;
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

    /// Sets [`LiveSettings::foxglove`].
    pub fn foxglove(mut self, addr: Option<SocketAddr>) -> Self {
        self.settings.foxglove = addr;
        self
    }

    /// Sets [`LiveSettings::page`].
    pub fn page(mut self, addr: Option<SocketAddr>) -> Self {
        self.settings.page = addr;
        self
    }

    /// Sets [`LiveSettings::scene`].
    pub fn scene(mut self, name: Option<String>) -> Self {
        self.settings.scene = name;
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
    /// Input samples from the cockpit page accepted (included in `inputs_accepted`).
    pub page_inputs_accepted: u64,
    /// Clients of the Foxglove server that had messages refused (no or wrong token).
    pub clients_refused: u64,
    /// Messages those clients sent (all refused; none moved the robot).
    pub messages_refused: u64,
    /// Most clients connected at once (viewers and pages).
    pub max_viewers: u64,
    /// Head camera images published (Rapier world, with the server).
    pub camera_images: u64,
    /// Camera snapshots dropped because the worker was still rendering.
    pub camera_dropped: u64,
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
        if self.max_viewers > 0 || self.clients_refused > 0 {
            write!(
                f,
                "\nviewers: at most {} at once; {} accepted from the page; {} refused ({})",
                self.max_viewers,
                count(self.page_inputs_accepted, "sample"),
                count(self.clients_refused, "client"),
                count(self.messages_refused, "message")
            )?;
        }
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

/// What a live run says once its services are open, before the first tick.
#[derive(Debug, Clone, PartialEq)]
pub struct Ready {
    /// One line: the world, the services, the period.
    pub description: String,
    /// The cockpit page's URL, with the run's token (`http://…/?token=…`).
    pub page_url: Option<String>,
    /// The Foxglove server (`ws://…`).
    pub foxglove_url: Option<String>,
}

/// Runs the live loop until SIGINT/SIGTERM or the set duration; `ready` is called once the
/// services are open, before the first tick.
pub fn run(
    config: Config,
    settings: &LiveSettings,
    ready: impl FnMut(&Ready),
) -> Result<LiveReport, LiveError> {
    settings.validate()?;
    let n = config.robot.model.nq();
    if n > MAX_JOINTS {
        return Err(LiveError::Settings(format!(
            "the robot has {n} joints; the state payload carries at most {MAX_JOINTS}"
        )));
    }
    period_ns(&config)?;
    // The head camera's optics for the page, from the config's [simulation] (the kinematic
    // world takes the defaults when that section does not read).
    let sim_settings = SimulationSettings::for_config(&config);
    let camera = sim_settings.as_ref().map(|s| s.camera.clone()).unwrap_or_default();
    match settings.world {
        World::Kinematic => {
            let runner = Runner::new(Controller::new(config)?, Kinematic);
            live_loop(runner, settings, &[], &camera, ready)
        }
        World::Rapier => {
            let sim_settings = sim_settings?;
            let scene = match &settings.scene {
                Some(name) => scene_by_name(name, &config.robot)?,
                None => Scene::empty(),
            };
            let sim = Simulation::new(config, sim_settings, &scene)?;
            let props = crate::prop_boxes(&scene);
            live_loop(sim.into_runner(), settings, &props, &camera, ready)
        }
    }
}

/// Who steers when several inputs are fresh at once: the one that moved last. Each source has
/// its own guard (sequence numbers, timestamps, watchdog); a source that sends zeros never
/// takes the head from one that is moving it, and when the mover goes quiet or stale the
/// other takes over.
struct Inputs {
    ipc: InputGuard,
    page: InputGuard,
    /// When each last had an accepted sample with a deflected axis (receiver clock, ns).
    ipc_moved_ns: u64,
    page_moved_ns: u64,
}

impl Inputs {
    fn new(settings: GuardSettings) -> Inputs {
        Inputs {
            ipc: InputGuard::new(settings),
            page: InputGuard::new(settings),
            ipc_moved_ns: 0,
            page_moved_ns: 0,
        }
    }

    fn offer(&mut self, page: bool, s: &InputSample, now_ns: u64) -> bool {
        let (guard, moved) = match page {
            false => (&mut self.ipc, &mut self.ipc_moved_ns),
            true => (&mut self.page, &mut self.page_moved_ns),
        };
        let ok = guard.offer(s, now_ns).is_ok();
        if ok && s.command().axes.iter().any(|a| *a != 0.0) {
            *moved = now_ns;
        }
        ok
    }

    /// The command of the tick at `now_ns` and who gave it.
    fn command(&mut self, now_ns: u64) -> (Command, &'static str) {
        let ipc = self.ipc.command(now_ns);
        let page = self.page.command(now_ns);
        match (self.ipc.is_fresh(), self.page.is_fresh()) {
            (true, true) if self.page_moved_ns > self.ipc_moved_ns => (page, "page"),
            (true, _) => (ipc, "iceoryx2"),
            (false, true) => (page, "page"),
            (false, false) => (Command::ZERO, "none"),
        }
    }

    fn counters(&self) -> HealthCounters {
        let (a, b) = (self.ipc.counters(), self.page.counters());
        HealthCounters {
            accepted: a.accepted + b.accepted,
            refused_non_finite: a.refused_non_finite + b.refused_non_finite,
            refused_out_of_range: a.refused_out_of_range + b.refused_out_of_range,
            refused_sequence: a.refused_sequence + b.refused_sequence,
            refused_timestamp: a.refused_timestamp + b.refused_timestamp,
            watchdog_trips: a.watchdog_trips + b.watchdog_trips,
            ..*a
        }
    }
}

/// The servers of a live run, when asked for.
struct Servers {
    foxglove: LiveServer,
    page: Option<PageServer>,
    /// The head camera's worker and its link (the Rapier world).
    camera: Option<(CameraWorker, String)>,
    max_viewers: u64,
}

/// A world a live run drives: the Rapier world also has a head camera to look through.
pub trait LivePlant: Plant {
    /// The colliders a camera on `link` sees now, if this world has any.
    fn camera_snapshot(&self, link: &str) -> Option<CameraSnapshot>;
}

impl LivePlant for Kinematic {
    fn camera_snapshot(&self, _link: &str) -> Option<CameraSnapshot> {
        None
    }
}

impl LivePlant for RapierPlant {
    fn camera_snapshot(&self, link: &str) -> Option<CameraSnapshot> {
        self.world().camera_snapshot(link).ok()
    }
}

fn live_loop<P: LivePlant>(
    mut runner: Runner<P>,
    settings: &LiveSettings,
    props: &[PropBox],
    camera: &Camera,
    mut ready: impl FnMut(&Ready),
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
    let token = web::new_token()?;
    // The mesh hulls, once: for the cockpit page and the log's /scene/robot.
    let meshes = crate::meshes::robot_meshes(config);
    let mut servers = match settings.foxglove {
        Some(addr) => {
            let foxglove = LiveServer::start(addr, &token, "headsteer live")?;
            let page = match settings.page {
                Some(addr) => {
                    let info = CockpitInfo {
                        config,
                        meshes: &meshes,
                        world,
                        props,
                        camera,
                        websocket: &foxglove.url(),
                        watchdog_ms: settings.guard.watchdog_ns as f64 / 1e6,
                        mode: web::Mode::Live,
                    };
                    Some(PageServer::start(addr, web::cockpit_json(&info)?)?)
                }
                None => None,
            };
            let link =
                camera.frame.clone().unwrap_or(config.robot.config.frames.head_camera.clone());
            let camera = match runner.plant().camera_snapshot(&link) {
                Some(_) => {
                    let settings = ImageSettings::default().camera_settings(camera)?;
                    let worker =
                        CameraWorker::start(&foxglove, settings, format!("{link}_optical"))?;
                    Some((worker, link))
                }
                None => None,
            };
            Some(Servers { foxglove, page, camera, max_viewers: 0 })
        }
        None => None,
    };
    let mut logger = {
        let run = RunInfo::new("live", "live steering over iceoryx2", world)
            .props(props.to_vec())
            .robot_meshes(meshes);
        let start = runner.view();
        let log_settings = LogSettings::default();
        let tap = servers.as_ref().map(|s| Box::new(s.foxglove.tap()) as Box<dyn runlog::Tap>);
        let log = match (&settings.log, tap) {
            (None, None) => None,
            (Some(path), None) => Some(Logger::create(path, config, &start, &run, log_settings)?),
            (path, Some(tap)) => Some(Logger::create_tapped(
                path.as_deref(),
                tap,
                config,
                &start,
                &run,
                log_settings,
            )?),
        };
        log.map(|l| Offload::new(l, LOG_QUEUE_TICKS, start.planned.len()))
    };

    let mut inputs = Inputs::new(settings.guard);
    let mut sample = StateSample::default();
    sample.fill(0, &published_state(&runner));
    sample.health = health::WATCHDOG;
    ipc::send(&state_pub, sample)?;
    let leftovers = match removed {
        0 => String::new(),
        n => format!(" (removed the leftovers of {})", count(n as u64, "dead iceoryx2 node")),
    };
    ready(&Ready {
        description: format!(
            "headsteer live: {world} world, reading {}, publishing {} every {:.1} ms{leftovers}",
            ipc::input_service(&settings.prefix),
            ipc::state_service(&settings.prefix),
            period as f64 / 1e6
        ),
        page_url: servers.as_ref().and_then(|s| s.page.as_ref()).map(|p| p.url(&token)),
        foxglove_url: servers.as_ref().map(|s| s.foxglove.url()),
    });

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
        let sinks = LiveSinks {
            state: &state_pub,
            log: logger.as_mut().map(|l| l as _),
            servers: servers.as_mut(),
        };
        match live_tick(
            &mut runner,
            &mut inputs,
            &input,
            sinks,
            &mut sample,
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
    let (log, log_dropped) = match logger {
        Some(l) => {
            let dropped = l.dropped();
            let finished = l.finish().map_err(|e| LiveError::Settings(format!("log: {e}")))?;
            finished.close()?;
            (settings.log.as_ref().map(|p| p.display().to_string()), dropped)
        }
        None => (None, 0),
    };
    let (clients_refused, messages_refused, max_viewers, camera_images, camera_dropped) =
        match servers {
            Some(s) => {
                let c = s.foxglove.counters();
                let (images, dropped) = s.camera.as_ref().map_or((0, 0), |(w, _)| w.counts());
                let counts = (
                    c.refused_clients.load(std::sync::atomic::Ordering::Relaxed),
                    c.refused_messages.load(std::sync::atomic::Ordering::Relaxed),
                    s.max_viewers,
                    images,
                    dropped,
                );
                drop(s.camera);
                drop(s.page);
                s.foxglove.stop();
                counts
            }
            None => (0, 0, 0, 0, 0),
        };
    if let Some(e) = failure {
        return Err(e);
    }
    let stats = ticker.stats();
    let c = inputs.counters();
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
        page_inputs_accepted: inputs.page.counters().accepted,
        clients_refused,
        messages_refused,
        max_viewers,
        camera_images,
        camera_dropped,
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

/// Where a live tick goes: the state service, the log's queue (which feeds the Foxglove
/// server too), and the servers' health channel.
struct LiveSinks<'a> {
    state: &'a ipc::StatePublisher,
    log: Option<&'a mut dyn Observer>,
    servers: Option<&'a mut Servers>,
}

/// `/live/health` every this many ticks (20 Hz at 5 ms).
const HEALTH_PERIOD: u64 = 10;
/// A head camera snapshot every this many ticks (10 Hz at 5 ms; rendered on a worker).
const IMAGE_PERIOD: u64 = 20;

/// One tick of the live loop: input, the loop's tick, the log's queue, the state.
fn live_tick<P: LivePlant>(
    runner: &mut Runner<P>,
    inputs: &mut Inputs,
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
    ipc::drain(input, |s| refused |= !inputs.offer(false, s, start.now_ns))?;
    if let Some(servers) = &sinks.servers {
        servers.foxglove.drain(|m| {
            if let PageMessage::Input(s) = m {
                // Stamped on arrival by this process's clock: one that arrived after this
                // tick began is not "from the future".
                let now = start.now_ns.max(s.timestamp_ns);
                refused |= !inputs.offer(true, &s, now);
            }
        });
    }
    let (command, source) = inputs.command(start.now_ns);
    runner.tick(&command)?;
    if let Some(log) = sinks.log {
        log.observe(&runner.view()).map_err(|e| LiveError::Settings(format!("log: {e}")))?;
    }
    let state = published_state(runner);
    let tick = state.tick;
    sample.fill(tick, &state);
    let fresh = source != "none";
    let mut flags = if fresh { health::INPUT_FRESH } else { health::WATCHDOG };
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
    let fell = observation.is_some_and(|o| o.fell());
    if fell {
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
    let mut counters = inputs.counters();
    counters.late_ticks = stats.late;
    counters.worst_lateness_ns = stats.worst_lateness_ns;
    counters.missed_deadlines = stats.missed;
    sample.counters = counters;
    if let Some(servers) = &sinks.servers
        && let Some((worker, link)) = &servers.camera
        && tick.is_multiple_of(IMAGE_PERIOD)
        && let Some(snapshot) = runner.plant().camera_snapshot(link)
    {
        worker.offer(snapshot);
    }
    if let Some(servers) = sinks.servers
        && tick.is_multiple_of(HEALTH_PERIOD)
    {
        let viewers = servers.foxglove.viewers() as u64;
        servers.max_viewers = servers.max_viewers.max(viewers);
        let refused_clients =
            servers.foxglove.counters().refused_clients.load(std::sync::atomic::Ordering::Relaxed);
        let h = Health {
            tick,
            time: state.time,
            input_fresh: fresh,
            source,
            watchdog_trips: counters.watchdog_trips,
            refused: counters.refused(),
            refused_clients,
            late_ticks: stats.late,
            worst_tick_ms: stats.worst_work_ns as f64 / 1e6,
            fell,
            viewers,
            object_visible: observation.and_then(|o| o.visible),
        };
        servers.foxglove.publish_health(&h, runlog::nanos(state.time));
    }
    ipc::send(sinks.state, *sample)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(x: f64, sequence: u64, t: u64) -> InputSample {
        InputSample::new(&Command::new([x, 0.0, 0.0, 0.0, 0.0, 0.0]), sequence, t)
    }

    const MS: u64 = 1_000_000;

    #[test]
    fn the_source_that_moved_last_steers_and_zeros_never_take_over() {
        let mut inputs = Inputs::new(GuardSettings::default());
        assert_eq!(inputs.command(0).1, "none");
        // The 3D mouse moves; the page then sends zeros: the mouse keeps the head.
        assert!(inputs.offer(false, &sample(0.5, 1, 10 * MS), 10 * MS));
        assert!(inputs.offer(true, &sample(0.0, 1, 11 * MS), 11 * MS));
        let (c, who) = inputs.command(12 * MS);
        assert_eq!((c.axes[0], who), (0.5, "iceoryx2"));
        // The page moves: it takes the head.
        assert!(inputs.offer(true, &sample(-0.25, 2, 20 * MS), 20 * MS));
        let (c, who) = inputs.command(21 * MS);
        assert_eq!((c.axes[0], who), (-0.25, "page"));
        // The page goes stale: the mouse (still fresh) has it back.
        assert!(inputs.offer(false, &sample(0.5, 2, 150 * MS), 150 * MS));
        let (c, who) = inputs.command(160 * MS);
        assert_eq!((c.axes[0], who), (0.5, "iceoryx2"));
        // Both stale: the watchdog's zero.
        let (c, who) = inputs.command(400 * MS);
        assert_eq!((c, who), (Command::ZERO, "none"));
        // Each source checks its own sequence numbers; refusals are counted together.
        assert!(!inputs.offer(true, &sample(f64::NAN, 9, 401 * MS), 401 * MS));
        assert!(!inputs.offer(false, &sample(3.0, 9, 401 * MS), 401 * MS));
        let c = inputs.counters();
        assert_eq!((c.accepted, c.refused_non_finite, c.refused_out_of_range), (4, 1, 1));
    }
}
