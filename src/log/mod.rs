//! Run logs: one MCAP file per run, readable by Foxglove (or Lichtblick) and the official
//! `mcap` Python package, and complete enough to replay the run ([`crate::replay`]).
//!
//! The file is chunked and zstd-compressed, with a summary section and message indexes. All
//! channels are JSON with a JSON Schema; where Foxglove publishes a schema, its name and fields
//! are used, so the viewer draws the channel without plugins:
//!
//! | topic | schema | rate |
//! |---|---|---|
//! | `/input/raw` | `headsteer.Input` | every tick |
//! | `/input/filtered` | `headsteer.Input` | every tick |
//! | `/controller/state` | `headsteer.ControllerState` | every tick, and tick 0 |
//! | `/controller/footsteps` | `headsteer.Footsteps` | tick 0 and on change |
//! | `/tf` | `foxglove.FrameTransforms` | every `visual_period` ticks |
//! | `/scene` | `foxglove.SceneUpdate` | every `visual_period` ticks |
//! | `/scene/footprints` | `foxglove.SceneUpdate` | tick 0 and on change |
//! | `/robot_description` | `std_msgs/String` | once (the URDF) |
//! | `/log` | `foxglove.Log` | on events |
//! | `/sim/measured` | `headsteer.SimMeasured` | every tick with a [`SimSample`] |
//!
//! Log and publish times are the simulated time in nanoseconds, nothing reads a clock and
//! compression is single-threaded, so the same run gives a byte-identical file. A metadata
//! record [`META_NAME`] stores what a replay needs: the robot's TOML and URDF texts, the
//! scenario, the world and (in the Rapier world) the scene.

mod msg;
mod read;
pub mod schema;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use serde::Serialize;
use stepper::Phase;
use wbik::{Data, Model};
use zmp_preview::FootPose;

use crate::command::Command;
use crate::controller::Controller;
use crate::error::ControllerError;

pub use msg::{
    ContactMsg, ControllerStateMsg, FeetMsg, FootMsg, FootName, FootstepMsg, FootstepsMsg,
    InputMsg, Level, LogMsg, Pose, Quaternion, SimMeasuredMsg, StringMsg, Time, Vector2, Vector3,
    nanos, phase_name,
};
pub use read::{LogFile, RunMeta};

use msg::{
    Color, Duration, Entity, FrameTransform, FrameTransforms, FxPose, Line, Q4, SceneUpdate,
    Sphere, V3,
};

/// Topic names.
pub mod topics {
    /// The command as given.
    pub const INPUT_RAW: &str = "/input/raw";
    /// The command after the minimum-jerk filter.
    pub const INPUT_FILTERED: &str = "/input/filtered";
    /// The controller's state.
    pub const CONTROLLER_STATE: &str = "/controller/state";
    /// Planned and executed footsteps.
    pub const CONTROLLER_FOOTSTEPS: &str = "/controller/footsteps";
    /// Every link's pose.
    pub const TF: &str = "/tf";
    /// Support polygon, safe circle, CoM, ZMP, head projection (and CoP).
    pub const SCENE: &str = "/scene";
    /// Planned and executed footprints.
    pub const SCENE_FOOTPRINTS: &str = "/scene/footprints";
    /// The URDF.
    pub const ROBOT_DESCRIPTION: &str = "/robot_description";
    /// Phase changes, steps, refused commands, failures.
    pub const LOG: &str = "/log";
    /// What the simulated world measured.
    pub const SIM_MEASURED: &str = "/sim/measured";
}

/// Name of the metadata record that describes the run.
pub const META_NAME: &str = "headsteer.run";
/// Format of the logs this version writes (metadata key `format`).
pub const FORMAT: &str = "headsteer-log-1";
/// The frame every pose is given in.
pub const WORLD_FRAME: &str = "world";

/// Errors of writing or reading a log. Every message is one line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LogError {
    /// A file could not be created, read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// The bytes do not start like an MCAP file.
    #[error("not an MCAP file (no MCAP magic at the start)")]
    NotMcap,
    /// The file ends early.
    #[error("truncated MCAP file ({0})")]
    Truncated(String),
    /// The MCAP structure is broken.
    #[error("damaged MCAP file: {0}")]
    Damaged(String),
    /// A required channel is missing.
    #[error("no channel {0} in the log")]
    MissingChannel(String),
    /// A channel has another schema or encoding than this version writes.
    #[error("channel {topic} has {found}, expected {expected}")]
    Schema {
        /// The topic.
        topic: String,
        /// What this version writes.
        expected: String,
        /// What the file has.
        found: String,
    },
    /// A message does not parse as its schema.
    #[error("message {index} on {topic} does not match its schema: {reason}")]
    Message {
        /// The topic.
        topic: String,
        /// Index of the message on its topic (0-based).
        index: usize,
        /// The parse error.
        reason: String,
    },
    /// The run metadata is missing or incomplete, or the messages are out of order.
    #[error("log: {0}")]
    Format(String),
    /// Writing failed.
    #[error("writing the log: {0}")]
    Write(String),
    /// The stored config does not build a controller, or the run failed.
    #[error(transparent)]
    Controller(#[from] ControllerError),
}

impl From<mcap::McapError> for LogError {
    fn from(e: mcap::McapError) -> Self {
        LogError::Write(e.to_string())
    }
}

impl From<std::io::Error> for LogError {
    fn from(e: std::io::Error) -> Self {
        LogError::Write(e.to_string())
    }
}

/// What a run is, for the metadata record.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// Scenario name.
    pub scenario: String,
    /// Scenario description.
    pub description: String,
    /// `kinematic` or `rapier`.
    pub world: String,
    /// The Rapier world's scene, by a name [`crate::scene_by_name`] knows (metadata key
    /// `scene`); `None`: not recorded (the kinematic world, or logs of older versions), and a
    /// replay takes the scenario's scene ([`crate::sim::scenario_scene`]).
    pub scene: Option<String>,
}

impl RunInfo {
    /// A run of `scenario` (name, description) in `world`, without a scene.
    pub fn new(scenario: &str, description: &str, world: &str) -> RunInfo {
        RunInfo {
            scenario: scenario.to_string(),
            description: description.to_string(),
            world: world.to_string(),
            scene: None,
        }
    }

    /// In the scene called `name` (see the field `scene`).
    pub fn scene(mut self, name: &str) -> RunInfo {
        self.scene = Some(name.to_string());
        self
    }
}

/// Logger settings.
#[derive(Debug, Clone, PartialEq)]
pub struct LogSettings {
    /// `/tf` and `/scene` are written every this many ticks (and at tick 0); default 4
    /// (50 Hz at the paper's 5 ms). The controller's own channels are written every tick.
    pub visual_period: u64,
    /// zstd level; default 1 (measured: as small as level 3 on these logs, and faster).
    pub zstd_level: u32,
}

impl Default for LogSettings {
    fn default() -> Self {
        LogSettings { visual_period: 4, zstd_level: 1 }
    }
}

impl LogSettings {
    /// Sets [`LogSettings::visual_period`] (at least 1).
    pub fn visual_period(mut self, ticks: u64) -> Self {
        self.visual_period = ticks.max(1);
        self
    }

    /// Sets [`LogSettings::zstd_level`] (1 to 19).
    pub fn zstd_level(mut self, level: u32) -> Self {
        self.zstd_level = level.clamp(1, 19);
        self
    }
}

/// What the simulated world measured in one tick, logged on `/sim/measured` (and the CoPs on
/// `/scene`). World frame, SI units, joint order of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSample {
    /// Measured joint positions (rad).
    pub q: Vec<f64>,
    /// Measured base pose.
    pub base: wbik::Pose,
    /// Total contact force on the left and right sole (N).
    pub force: [nalgebra::Vector3<f64>; 2],
    /// Centre of pressure under the left and right sole (m); `None` without contact.
    pub cop: [Option<nalgebra::Vector2<f64>>; 2],
    /// Combined centre of pressure (m); `None` without contact.
    pub cop_combined: Option<nalgebra::Vector2<f64>>,
    /// Whether the robot has fallen.
    pub fell: bool,
}

struct Channels {
    raw: u16,
    filtered: u16,
    state: u16,
    footsteps: u16,
    tf: u16,
    scene: u16,
    footprints: u16,
    log: u16,
    sim: Option<u16>,
}

/// Writes JSON messages into an MCAP writer, reusing one buffer.
struct Sink<W: Write + Seek> {
    writer: mcap::Writer<W>,
    buf: Vec<u8>,
    sequence: u32,
}

impl<W: Write + Seek> Sink<W> {
    fn put(&mut self, channel: u16, time_ns: u64, msg: &impl Serialize) -> Result<(), LogError> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg).map_err(|e| LogError::Write(e.to_string()))?;
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: time_ns,
            publish_time: time_ns,
        };
        self.writer.write_to_known_channel(&header, &self.buf)?;
        Ok(())
    }

    fn channel(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: serde_json::Value,
        metadata: BTreeMap<String, String>,
    ) -> Result<u16, LogError> {
        let data = serde_json::to_vec(&schema).map_err(|e| LogError::Write(e.to_string()))?;
        let id = self.writer.add_schema(schema_name, "jsonschema", &data)?;
        Ok(self.writer.add_channel(id, topic, "json", &metadata)?)
    }
}

/// What changed since the last tick, for `/log` and the on-change channels.
#[derive(Debug, Clone, Copy)]
struct Seen {
    phase: Phase,
    planned: usize,
    executed: usize,
    failures: u64,
}

/// Records a run into an MCAP file: create it with the controller before the first tick,
/// call [`Logger::log_tick`] after every tick, and [`Logger::finish`] at the end.
pub struct Logger<W: Write + Seek> {
    sink: Sink<W>,
    ch: Channels,
    model: Model,
    data: Data,
    sole: (f64, f64),
    safe_radius: f64,
    settings: LogSettings,
    tick: u64,
    seen: Seen,
    tf: Vec<(V3, Q4)>,
    points: Vec<V3>,
}

impl Logger<BufWriter<File>> {
    /// Creates `path` and records the initial state of `controller` (tick 0).
    pub fn create(
        path: impl AsRef<Path>,
        controller: &Controller,
        run: &RunInfo,
        settings: LogSettings,
    ) -> Result<Self, LogError> {
        let path = path.as_ref();
        let io = |e: std::io::Error| LogError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let file = File::create(path).map_err(io)?;
        Logger::new(BufWriter::new(file), controller, run, settings)
    }
}

impl<W: Write + Seek> Logger<W> {
    /// Starts a log on `w` and records the initial state of `controller` (tick 0).
    pub fn new(
        w: W,
        controller: &Controller,
        run: &RunInfo,
        settings: LogSettings,
    ) -> Result<Self, LogError> {
        let options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(settings.zstd_level)
            // One thread: the compressed bytes must not depend on the machine.
            .compression_threads(0)
            .profile("")
            .library(format!("headsteer {}", env!("CARGO_PKG_VERSION")));
        let writer = options.create(w)?;
        let mut sink = Sink { writer, buf: Vec::with_capacity(16 * 1024), sequence: 0 };
        let config = controller.config();
        let model = config.robot.model.clone();
        let joint_names: Vec<&str> = model.joint_names().collect();
        let joints_json =
            serde_json::to_string(&joint_names).map_err(|e| LogError::Write(e.to_string()))?;

        let mut meta: BTreeMap<String, String> = [
            ("format", FORMAT.to_string()),
            ("headsteer_version", env!("CARGO_PKG_VERSION").to_string()),
            ("scenario", run.scenario.clone()),
            ("description", run.description.clone()),
            ("world", run.world.clone()),
            ("robot", config.robot.config.name.clone()),
            ("robot_toml", config.robot.config.source.clone()),
            ("robot_urdf", config.robot.urdf.clone()),
            ("joint_names", joints_json.clone()),
            ("dt", config.controller.dt.to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
        // Only when recorded: a run without a scene writes the same file as before.
        if let Some(scene) = &run.scene {
            meta.insert("scene".to_string(), scene.clone());
        }
        sink.writer.write_metadata(&mcap::records::Metadata {
            name: META_NAME.to_string(),
            metadata: meta,
        })?;

        let none = BTreeMap::new;
        let joints = BTreeMap::from([("joint_names".to_string(), joints_json)]);
        let ch = Channels {
            raw: sink.channel(topics::INPUT_RAW, schema::names::INPUT, schema::input(), none())?,
            filtered: sink.channel(
                topics::INPUT_FILTERED,
                schema::names::INPUT,
                schema::input(),
                none(),
            )?,
            state: sink.channel(
                topics::CONTROLLER_STATE,
                schema::names::CONTROLLER_STATE,
                schema::controller_state(),
                joints,
            )?,
            footsteps: sink.channel(
                topics::CONTROLLER_FOOTSTEPS,
                schema::names::FOOTSTEPS,
                schema::footsteps(),
                none(),
            )?,
            tf: sink.channel(
                topics::TF,
                schema::names::FRAME_TRANSFORMS,
                schema::frame_transforms(),
                none(),
            )?,
            scene: sink.channel(
                topics::SCENE,
                schema::names::SCENE_UPDATE,
                schema::scene_update(),
                none(),
            )?,
            footprints: sink.channel(
                topics::SCENE_FOOTPRINTS,
                schema::names::SCENE_UPDATE,
                schema::scene_update(),
                none(),
            )?,
            log: sink.channel(topics::LOG, schema::names::LOG, schema::log(), none())?,
            sim: None,
        };
        let robot = sink.channel(
            topics::ROBOT_DESCRIPTION,
            schema::names::STRING,
            schema::string_msg(),
            none(),
        )?;
        sink.put(robot, 0, &StringMsg { data: config.robot.urdf.clone() })?;

        let feet = config.robot.config.feet;
        let state = controller.state();
        let mut logger = Logger {
            sink,
            ch,
            data: Data::new(&model),
            model,
            sole: (feet.length, feet.width),
            safe_radius: config.stepping.safe_radius,
            settings,
            tick: 0,
            seen: Seen {
                phase: state.phase,
                planned: controller.planned_footsteps().len(),
                executed: controller.executed_footsteps().len(),
                failures: state.failures,
            },
            tf: Vec::new(),
            points: Vec::new(),
        };
        logger.event(
            0,
            Level::Info,
            format!(
                "run: scenario {} in the {} world, robot {}, headsteer {}",
                run.scenario,
                run.world,
                config.robot.config.name,
                env!("CARGO_PKG_VERSION")
            ),
        )?;
        logger.sink.put(logger.ch.state, 0, &ControllerStateMsg::new(0, state))?;
        logger.footsteps(controller, 0)?;
        logger.visuals(controller, None, 0)?;
        Ok(logger)
    }

    /// Records one tick: `command` is what was given to [`Controller::tick`] (before any
    /// refusal), `controller` the controller after the tick, `sim` what the world measured.
    pub fn log_tick(
        &mut self,
        command: &Command,
        controller: &Controller,
        sim: Option<&SimSample>,
    ) -> Result<(), LogError> {
        self.tick += 1;
        let tick = self.tick;
        let s = controller.state();
        let t = nanos(s.time);
        let ch = &self.ch;
        self.sink.put(ch.raw, t, &InputMsg::new(tick, s.time, &command.axes, command.buttons))?;
        self.sink.put(ch.filtered, t, &InputMsg::new(tick, s.time, &s.filtered, 0))?;
        self.sink.put(ch.state, t, &ControllerStateMsg::new(tick, s))?;

        // Events.
        if s.phase != self.seen.phase {
            let text = format!(
                "phase {} -> {} (step {})",
                phase_name(self.seen.phase),
                phase_name(s.phase),
                s.steps
            );
            self.event(t, Level::Info, text)?;
        }
        let planned = controller.planned_footsteps();
        if planned.len() > self.seen.planned {
            let n = planned.len() - self.seen.planned;
            self.event(t, Level::Info, format!("planned {n} step(s), {} in all", planned.len()))?;
        }
        for (i, f) in controller.executed_footsteps().iter().enumerate().skip(self.seen.executed) {
            let foot = match FootName::from(f.foot) {
                FootName::Left => "left",
                FootName::Right => "right",
            };
            let text = format!(
                "step {}: {foot} foot down at ({:.3}, {:.3}) m, yaw {:.1} deg",
                i + 1,
                f.position.x,
                f.position.y,
                f.yaw.to_degrees()
            );
            self.event(t, Level::Info, text)?;
        }
        if s.refused {
            let why = match command.validate() {
                Err(e) => e.to_string(),
                Ok(()) => "command refused".to_string(),
            };
            self.event(t, Level::Warning, why)?;
        }
        if s.failures > self.seen.failures {
            let text = format!(
                "tick {tick} failed (IK or stepper); configuration kept ({} so far)",
                s.failures
            );
            self.event(t, Level::Error, text)?;
        }

        let changed = planned.len() != self.seen.planned
            || controller.executed_footsteps().len() != self.seen.executed;
        if changed {
            self.footsteps(controller, t)?;
        }
        self.seen = Seen {
            phase: s.phase,
            planned: planned.len(),
            executed: controller.executed_footsteps().len(),
            failures: s.failures,
        };

        if let Some(sim) = sim {
            self.sim(sim, tick, t)?;
        }
        if tick.is_multiple_of(self.settings.visual_period) {
            self.visuals(controller, sim, t)?;
        }
        Ok(())
    }

    /// Writes the summary and index and returns the underlying writer (flushed).
    pub fn finish(mut self) -> Result<W, LogError> {
        self.sink.writer.finish()?;
        let mut w = self.sink.writer.into_inner();
        w.flush()?;
        Ok(w)
    }

    /// Ticks recorded so far.
    pub fn ticks(&self) -> u64 {
        self.tick
    }

    fn event(&mut self, t: u64, level: Level, message: String) -> Result<(), LogError> {
        let msg = LogMsg {
            timestamp: Time::from_nanos(t),
            level: level as u8,
            message,
            name: "controller".to_string(),
            file: String::new(),
            line: 0,
        };
        self.sink.put(self.ch.log, t, &msg)
    }

    fn footsteps(&mut self, controller: &Controller, t: u64) -> Result<(), LogError> {
        let planned = controller.planned_footsteps();
        let executed = controller.executed_footsteps().len();
        let msg = FootstepsMsg {
            timestamp: Time::from_nanos(t),
            tick: self.tick,
            planned: planned.iter().map(FootstepMsg::from).collect(),
            executed: executed as u64,
        };
        self.sink.put(self.ch.footsteps, t, &msg)?;

        // Footprints: executed in grey, still planned in green (sole rectangles as line lists).
        let (l, w) = self.sole;
        let ts = Time::from_nanos(t);
        let rects = |steps: &[zmp_preview::Footstep]| {
            let mut points = Vec::with_capacity(4 * steps.len());
            let mut indices = Vec::with_capacity(8 * steps.len());
            for f in steps {
                let sole = FootPose { position: f.position, yaw: f.yaw }.sole(l, w);
                let base = points.len() as u32;
                for v in sole.vertices() {
                    points.push(V3::new(v.x, v.y, f.position.z + 0.002));
                }
                let n = sole.vertices().len() as u32;
                for k in 0..n {
                    indices.push(base + k);
                    indices.push(base + (k + 1) % n);
                }
            }
            (points, indices)
        };
        let (pe, ie) = rects(&planned[..executed.min(planned.len())]);
        let (pp, ip) = rects(&planned[executed.min(planned.len())..]);
        let executed_lines = [line(LINE_LIST, 0.006, &pe, &ie, GREY)];
        let planned_lines = [line(LINE_LIST, 0.006, &pp, &ip, GREEN)];
        let entities = [
            entity(ts, "footprints/executed", &[], &executed_lines),
            entity(ts, "footprints/planned", &[], &planned_lines),
        ];
        self.sink.put(self.ch.footprints, t, &SceneUpdate { deletions: [], entities: &entities })
    }

    fn sim(&mut self, sim: &SimSample, tick: u64, t: u64) -> Result<(), LogError> {
        let id = match self.ch.sim {
            Some(id) => id,
            None => {
                let id = self.sink.channel(
                    topics::SIM_MEASURED,
                    schema::names::SIM_MEASURED,
                    schema::sim_measured(),
                    BTreeMap::new(),
                )?;
                self.ch.sim = Some(id);
                id
            }
        };
        self.sink.put(id, t, &SimMeasuredMsg::new(tick, t, sim))
    }

    /// `/tf` and `/scene`.
    fn visuals(
        &mut self,
        controller: &Controller,
        sim: Option<&SimSample>,
        t: u64,
    ) -> Result<(), LogError> {
        let s = controller.state();
        let ts = Time::from_nanos(t);
        self.model
            .forward_kinematics(&mut self.data, &s.base, &s.q)
            .map_err(ControllerError::from)?;
        self.tf.clear();
        for p in self.data.frame_poses() {
            let v = &p.translation.vector;
            self.tf.push((V3::new(v.x, v.y, v.z), Q4::of(&p.rotation)));
        }
        let transforms: Vec<FrameTransform> = self
            .model
            .frames()
            .iter()
            .zip(&self.tf)
            .map(|(f, (tr, rot))| FrameTransform {
                timestamp: ts,
                parent_frame_id: WORLD_FRAME,
                child_frame_id: &f.name,
                translation: *tr,
                rotation: *rot,
            })
            .collect();
        self.sink.put(self.ch.tf, t, &FrameTransforms { transforms: &transforms })?;

        // Support polygon (closed line strip) and safe circle around the support centre.
        const Z: f64 = 0.001;
        self.points.clear();
        let poly = s.support_polygon.vertices();
        for v in poly.iter().chain(poly.first()) {
            self.points.push(V3::new(v.x, v.y, Z));
        }
        let n_poly = self.points.len();
        let c = s.feet.center();
        const SEGMENTS: usize = 48;
        for k in 0..=SEGMENTS {
            let a = std::f64::consts::TAU * k as f64 / SEGMENTS as f64;
            let r = self.safe_radius;
            self.points.push(V3::new(c.x + r * a.cos(), c.y + r * a.sin(), Z));
        }
        let polygon_lines = [line(LINE_STRIP, 0.004, &self.points[..n_poly], &[], BLUE)];
        let circle_lines = [line(LINE_STRIP, 0.004, &self.points[n_poly..], &[], ORANGE)];
        let dot = |x: f64, y: f64, color| Sphere {
            pose: FxPose { position: V3::new(x, y, Z), orientation: Q4::IDENTITY },
            size: V3::new(0.03, 0.03, 0.03),
            color,
        };
        let head = s.head.translation.vector;
        let com = [dot(s.com.x, s.com.y, RED)];
        let zmp = [dot(s.zmp.x, s.zmp.y, PURPLE)];
        let head_ground = [dot(head.x, head.y, CYAN)];
        let mut cops = Vec::new();
        if let Some(sim) = sim {
            for p in sim.cop.iter().flatten() {
                cops.push(dot(p.x, p.y, YELLOW));
            }
            if let Some(p) = sim.cop_combined {
                cops.push(dot(p.x, p.y, BLACK));
            }
        }
        let mut entities = vec![
            entity(ts, "support_polygon", &[], &polygon_lines),
            entity(ts, "safe_circle", &[], &circle_lines),
            entity(ts, "com", &com, &[]),
            entity(ts, "zmp", &zmp, &[]),
            entity(ts, "head_projection", &head_ground, &[]),
        ];
        if sim.is_some() {
            entities.push(entity(ts, "cop", &cops, &[]));
        }
        self.sink.put(self.ch.scene, t, &SceneUpdate { deletions: [], entities: &entities })
    }
}

const IDENTITY_POSE: FxPose =
    FxPose { position: V3 { x: 0.0, y: 0.0, z: 0.0 }, orientation: Q4::IDENTITY };
const GREY: Color = Color::rgba(0.45, 0.45, 0.45, 1.0);
const GREEN: Color = Color::rgba(0.1, 0.7, 0.2, 1.0);
const BLUE: Color = Color::rgba(0.15, 0.35, 0.9, 1.0);
const ORANGE: Color = Color::rgba(1.0, 0.55, 0.0, 1.0);
const RED: Color = Color::rgba(0.9, 0.1, 0.1, 1.0);
const PURPLE: Color = Color::rgba(0.6, 0.2, 0.8, 1.0);
const CYAN: Color = Color::rgba(0.0, 0.75, 0.85, 1.0);
const YELLOW: Color = Color::rgba(0.95, 0.8, 0.0, 1.0);
const BLACK: Color = Color::rgba(0.0, 0.0, 0.0, 1.0);

const LINE_STRIP: u8 = 0;
const LINE_LIST: u8 = 2;

fn line<'a>(
    kind: u8,
    thickness: f32,
    points: &'a [V3],
    indices: &'a [u32],
    color: Color,
) -> Line<'a> {
    Line {
        kind,
        pose: IDENTITY_POSE,
        thickness,
        scale_invariant: false,
        points,
        color,
        colors: [],
        indices,
    }
}

fn entity<'a>(ts: Time, id: &'a str, spheres: &'a [Sphere], lines: &'a [Line<'a>]) -> Entity<'a> {
    Entity {
        timestamp: ts,
        frame_id: WORLD_FRAME,
        id,
        lifetime: Duration { sec: 0, nsec: 0 },
        frame_locked: false,
        metadata: [],
        arrows: [],
        cubes: [],
        spheres,
        cylinders: [],
        lines,
        triangles: [],
        texts: [],
        models: [],
    }
}
