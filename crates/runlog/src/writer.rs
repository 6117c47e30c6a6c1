//! [`Logger`]: writes a run into an MCAP file, tick by tick.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use controller::{Config, ControllerError, Event, Observation, Observer, ObserverError, Tick};
use serde::Serialize;
use wbik::{Data, Model};
use zmp_preview::FootPose;

use crate::msg::{
    CameraCalibrationMsg, Color, ControllerStateMsg, Duration, Entity, FootstepMsg, FootstepsMsg,
    FrameTransform, FrameTransforms, FxPose, InputMsg, Level, Line, LogMsg, Primitive, Q4,
    RawImageMsg, SceneUpdate, SimMeasuredMsg, StringMsg, Time, Triangles, V3, nanos, phase_name,
};
use crate::{
    FORMAT, LinkMesh, LogError, LogSettings, META_NAME, PropBox, RunInfo, WORLD_FRAME, schema,
    topics,
};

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
    /// `/camera/head/image` and `/camera/head/calibration`, added with the first image (a
    /// log without images has neither, byte for byte as before).
    camera: Option<(u16, u16)>,
}

/// A second destination for everything a [`Logger`] writes: every channel, then every
/// message, with the bytes that go into the MCAP file. The live server is one: it publishes
/// them over the Foxglove WebSocket protocol. Called on the logger's thread; it must not
/// block (a live logger runs behind a queue, and a stalled tap would fill it).
pub trait Tap: Send {
    /// Channel `id` (the MCAP channel id, when there is a file) is `topic`, JSON with the
    /// JSON Schema `schema` called `schema_name`. Called before the channel's first message.
    fn channel(
        &mut self,
        id: u16,
        topic: &str,
        schema_name: &str,
        schema: &[u8],
        metadata: &BTreeMap<String, String>,
    );

    /// A message on channel `id`, logged at `log_time_ns` (simulated time).
    fn message(&mut self, id: u16, log_time_ns: u64, data: &[u8]);
}

/// Writes JSON messages into an MCAP writer and/or a tap, reusing one buffer.
struct Sink<W: Write + Seek> {
    writer: Option<mcap::Writer<W>>,
    tap: Option<Box<dyn Tap>>,
    buf: Vec<u8>,
    sequence: u32,
    /// Channel ids when there is no file.
    next_channel: u16,
}

impl<W: Write + Seek> Sink<W> {
    fn put(&mut self, channel: u16, time_ns: u64, msg: &impl Serialize) -> Result<(), LogError> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg).map_err(|e| LogError::Write(e.to_string()))?;
        self.sequence = self.sequence.wrapping_add(1);
        if let Some(writer) = &mut self.writer {
            let header = mcap::records::MessageHeader {
                channel_id: channel,
                sequence: self.sequence,
                log_time: time_ns,
                publish_time: time_ns,
            };
            writer.write_to_known_channel(&header, &self.buf)?;
        }
        if let Some(tap) = &mut self.tap {
            tap.message(channel, time_ns, &self.buf);
        }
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
        let id = match &mut self.writer {
            Some(writer) => {
                let schema_id = writer.add_schema(schema_name, "jsonschema", &data)?;
                writer.add_channel(schema_id, topic, "json", &metadata)?
            }
            None => {
                self.next_channel += 1;
                self.next_channel
            }
        };
        if let Some(tap) = &mut self.tap {
            tap.channel(id, topic, schema_name, &data, &metadata);
        }
        Ok(id)
    }
}

/// Records a run into an MCAP file: create it from the start of the run (tick 0), hand it
/// every tick ([`Logger::log_tick`], or as an [`Observer`]), and [`Logger::finish`] at the
/// end.
pub struct Logger<W: Write + Seek> {
    sink: Sink<W>,
    ch: Channels,
    model: Model,
    data: Data,
    sole: (f64, f64),
    safe_radius: f64,
    settings: LogSettings,
    tick: u64,
    tf: Vec<(V3, Q4)>,
    points: Vec<V3>,
    props: Vec<Primitive>,
}

impl Logger<BufWriter<File>> {
    /// Creates `path` and records the `start` of a run of the robot of `config` (tick 0).
    pub fn create(
        path: impl AsRef<Path>,
        config: &Config,
        start: &Tick<'_>,
        run: &RunInfo,
        settings: LogSettings,
    ) -> Result<Self, LogError> {
        Logger::new(create_file(path.as_ref())?, config, start, run, settings)
    }

    /// [`Logger::tapped`], into the file `path` when there is one.
    pub fn create_tapped(
        path: Option<&Path>,
        tap: Box<dyn Tap>,
        config: &Config,
        start: &Tick<'_>,
        run: &RunInfo,
        settings: LogSettings,
    ) -> Result<Self, LogError> {
        let file = path.map(create_file).transpose()?;
        Logger::tapped(file, tap, config, start, run, settings)
    }
}

/// Creates the file `path` (and its folder).
fn create_file(path: &Path) -> Result<BufWriter<File>, LogError> {
    let io = |e: std::io::Error| LogError::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    Ok(BufWriter::new(File::create(path).map_err(io)?))
}

impl<W: Write + Seek> Logger<W> {
    /// Starts a log on `w` and records the `start` of a run of the robot of `config` (tick 0).
    pub fn new(
        w: W,
        config: &Config,
        start: &Tick<'_>,
        run: &RunInfo,
        settings: LogSettings,
    ) -> Result<Self, LogError> {
        Logger::open(Some(w), None, config, start, run, settings)
    }

    /// A logger that hands every channel and message to `tap` as well, and writes them on `w`
    /// when there is one (a live run without `--log` has none).
    pub fn tapped(
        w: Option<W>,
        tap: Box<dyn Tap>,
        config: &Config,
        start: &Tick<'_>,
        run: &RunInfo,
        settings: LogSettings,
    ) -> Result<Self, LogError> {
        Logger::open(w, Some(tap), config, start, run, settings)
    }

    fn open(
        w: Option<W>,
        tap: Option<Box<dyn Tap>>,
        config: &Config,
        start: &Tick<'_>,
        run: &RunInfo,
        settings: LogSettings,
    ) -> Result<Self, LogError> {
        settings.validate()?;
        let options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(settings.zstd_level)
            // One thread: the compressed bytes must not depend on the machine.
            .compression_threads(0)
            .profile("")
            .library(format!("headsteer {}", env!("CARGO_PKG_VERSION")));
        let writer = match w {
            Some(w) => Some(options.create(w)?),
            None => None,
        };
        let mut sink =
            Sink { writer, tap, buf: Vec::with_capacity(16 * 1024), sequence: 0, next_channel: 0 };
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
        if let Some(writer) = &mut sink.writer {
            writer.write_metadata(&mcap::records::Metadata {
                name: META_NAME.to_string(),
                metadata: meta,
            })?;
        }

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
            camera: None,
        };
        let robot = sink.channel(
            topics::ROBOT_DESCRIPTION,
            schema::names::STRING,
            schema::string_msg(),
            none(),
        )?;
        sink.put(robot, 0, &StringMsg { data: config.robot.urdf.clone() })?;
        if !run.robot_meshes.is_empty() {
            let ch = sink.channel(
                topics::SCENE_ROBOT,
                schema::names::SCENE_UPDATE,
                schema::scene_update(),
                none(),
            )?;
            let shapes: Vec<(String, [Triangles; 1])> = run
                .robot_meshes
                .iter()
                .enumerate()
                .map(|(i, m)| (format!("robot/{}/{i}", m.link), [triangles(m)]))
                .collect();
            let entities: Vec<Entity> = run
                .robot_meshes
                .iter()
                .zip(&shapes)
                .map(|(m, (id, tri))| Entity {
                    frame_id: &m.link,
                    frame_locked: true,
                    triangles: tri,
                    ..entity(Time::from_nanos(0), id, &[], &[])
                })
                .collect();
            sink.put(ch, 0, &SceneUpdate { deletions: [], entities: &entities })?;
        }

        let feet = config.robot.config.feet;
        let state = start.state;
        let mut logger = Logger {
            sink,
            ch,
            data: Data::new(&model),
            model,
            sole: (feet.length, feet.width),
            safe_radius: config.stepping.safe_radius,
            settings,
            tick: 0,
            tf: Vec::new(),
            points: Vec::new(),
            props: run.props.iter().map(prop_cube).collect(),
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
        logger.footsteps(start, 0)?;
        logger.visuals(start, None, 0)?;
        if let Some(o) = start.observation {
            logger.camera(o, 0)?;
        }
        Ok(logger)
    }

    /// Records one tick (the command as given, before any refusal; the state; what the
    /// plant measured).
    pub fn log_tick(&mut self, tick: &Tick<'_>) -> Result<(), LogError> {
        self.tick += 1;
        let index = self.tick;
        let s = tick.state;
        let command = tick.command;
        let t = nanos(s.time);
        let ch = &self.ch;
        self.sink.put(ch.raw, t, &InputMsg::new(index, s.time, &command.axes, command.buttons))?;
        self.sink.put(ch.filtered, t, &InputMsg::new(index, s.time, &s.filtered, 0))?;
        self.sink.put(ch.state, t, &ControllerStateMsg::new(index, s))?;

        let mut footsteps_changed = false;
        for e in &s.events {
            footsteps_changed |= match e {
                Event::StepPlanned { footsteps, .. } => !footsteps.is_empty(),
                Event::Touchdown { .. } => true,
                _ => false,
            };
            let (level, text) = match e {
                Event::PhaseChanged { from, to } => (
                    Level::Info,
                    format!(
                        "phase {} -> {} (step {})",
                        phase_name(*from),
                        phase_name(*to),
                        s.steps
                    ),
                ),
                Event::StepPlanned { footsteps, .. } if !footsteps.is_empty() => (
                    Level::Info,
                    format!(
                        "planned {} {}, {} in all",
                        footsteps.len(),
                        if footsteps.len() == 1 { "step" } else { "steps" },
                        tick.planned.len()
                    ),
                ),
                Event::Touchdown { step, footstep: f } => (
                    Level::Info,
                    format!(
                        "step {step}: {} foot down at ({:.3}, {:.3}) m, yaw {:.1} deg",
                        f.foot.name(),
                        f.position.x,
                        f.position.y,
                        f.yaw.to_degrees()
                    ),
                ),
                Event::CommandRefused(why) => {
                    (Level::Warning, ControllerError::Command(*why).to_string())
                }
                Event::StepFailed(why) => (Level::Warning, format!("step failed: {why}")),
                Event::Failed(_) => (
                    Level::Error,
                    format!(
                        "tick {index} failed (IK or stepper); configuration kept ({} so far)",
                        s.failures
                    ),
                ),
                _ => continue,
            };
            self.event(t, level, text)?;
        }
        if footsteps_changed {
            self.footsteps(tick, t)?;
        }
        if let Some(o) = tick.observation {
            self.sim(&SimMeasuredMsg::new(index, t, o), t)?;
            self.camera(o, t)?;
        }
        if index.is_multiple_of(self.settings.visual_period) {
            self.visuals(tick, tick.observation, t)?;
        }
        Ok(())
    }

    /// Writes the summary and index and returns the underlying writer (flushed); an error
    /// for a tapped logger without a file ([`Logger::close`]).
    pub fn finish(self) -> Result<W, LogError> {
        self.close()?.ok_or_else(|| LogError::Settings("this logger has no file".into()))
    }

    /// Ends the log: the file's summary and index when there is a file (returned, flushed).
    pub fn close(mut self) -> Result<Option<W>, LogError> {
        let Some(mut writer) = self.sink.writer.take() else {
            return Ok(None);
        };
        writer.finish()?;
        let mut w = writer.into_inner();
        w.flush()?;
        Ok(Some(w))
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

    fn footsteps(&mut self, tick: &Tick<'_>, t: u64) -> Result<(), LogError> {
        let (planned, executed) = (tick.planned, tick.executed);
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

    /// The head camera's image and calibration, when the observation has a new one.
    fn camera(&mut self, o: &Observation, t: u64) -> Result<(), LogError> {
        let Some(img) = o.camera.as_ref().filter(|c| c.time == o.time) else {
            return Ok(());
        };
        let (image, calibration) = match self.ch.camera {
            Some(ids) => ids,
            None => {
                let image = self.sink.channel(
                    topics::CAMERA_IMAGE,
                    schema::names::RAW_IMAGE,
                    schema::raw_image(),
                    BTreeMap::new(),
                )?;
                let calibration = self.sink.channel(
                    topics::CAMERA_CALIBRATION,
                    schema::names::CAMERA_CALIBRATION,
                    schema::camera_calibration(),
                    BTreeMap::new(),
                )?;
                self.ch.camera = Some((image, calibration));
                (image, calibration)
            }
        };
        let ts = Time::from_nanos(t);
        let msg = RawImageMsg::of(img, ts);
        self.sink.put(image, t, &msg)?;
        self.sink.put(calibration, t, &CameraCalibrationMsg::of(img, ts))
    }

    fn sim(&mut self, msg: &SimMeasuredMsg, t: u64) -> Result<(), LogError> {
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
        self.sink.put(id, t, msg)
    }

    /// `/tf` and `/scene`.
    fn visuals(
        &mut self,
        tick: &Tick<'_>,
        sim: Option<&Observation>,
        t: u64,
    ) -> Result<(), LogError> {
        let s = tick.state;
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
        let dot = |x: f64, y: f64, color| Primitive {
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
            for p in sim.cop_feet.iter().flatten() {
                cops.push(dot(p.x, p.y, YELLOW));
            }
            if let Some(p) = sim.cop {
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
        if !self.props.is_empty() {
            let mut props = entity(ts, "props", &[], &[]);
            props.cubes = &self.props;
            entities.push(props);
        }
        self.sink.put(self.ch.scene, t, &SceneUpdate { deletions: [], entities: &entities })
    }
}

/// A pose from a position (m) and an `[x, y, z, w]` quaternion.
fn fx_pose(position: [f64; 3], orientation: [f64; 4]) -> FxPose {
    let [x, y, z, w] = orientation;
    FxPose {
        position: V3::new(position[0], position[1], position[2]),
        orientation: Q4 { x: x as f32, y: y as f32, z: z as f32, w: w as f32 },
    }
}

/// A mesh visual as a triangle list (one entity a visual, `robot/LINK/INDEX`).
fn triangles(m: &LinkMesh) -> Triangles {
    let [r, g, b, a] = m.rgba;
    Triangles {
        pose: fx_pose(m.position, m.orientation),
        points: m.vertices.iter().map(|v| V3::new(v[0], v[1], v[2])).collect(),
        color: Color::rgba(r, g, b, a),
        colors: [],
        indices: m.triangles.iter().flatten().copied().collect(),
    }
}

fn prop_cube(p: &PropBox) -> Primitive {
    let [r, g, b, a] = p.rgba;
    Primitive {
        pose: fx_pose(p.position, p.orientation),
        size: V3::new(p.size[0], p.size[1], p.size[2]),
        color: Color::rgba(r, g, b, a),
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

fn entity<'a>(
    ts: Time,
    id: &'a str,
    spheres: &'a [Primitive],
    lines: &'a [Line<'a>],
) -> Entity<'a> {
    Entity {
        timestamp: ts,
        frame_id: WORLD_FRAME,
        id,
        lifetime: Duration { sec: 0, nsec: 0 },
        frame_locked: false,
        metadata: [],
        arrows: [],
        cubes: &[],
        spheres,
        cylinders: [],
        lines,
        triangles: &[],
        texts: [],
        models: [],
    }
}

impl<W: Write + Seek> Observer for Logger<W> {
    fn observe(&mut self, tick: &Tick<'_>) -> Result<(), ObserverError> {
        self.log_tick(tick).map_err(ObserverError::new)
    }
}
