//! Run logs: one MCAP file per run, readable by Foxglove (or Lichtblick) and the official
//! `mcap` Python package, and complete enough to replay the run.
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
//! | `/scene` | `foxglove.SceneUpdate` | every `visual_period` ticks (with the props) |
//! | `/scene/footprints` | `foxglove.SceneUpdate` | tick 0 and on change |
//! | `/scene/robot` | `foxglove.SceneUpdate` | once, when the robot has mesh visuals |
//! | `/robot_description` | `std_msgs/String` | once (the URDF) |
//! | `/log` | `foxglove.Log` | on events |
//! | `/sim/measured` | `headsteer.SimMeasured` | every tick of a measured world |
//!
//! A [`Tap`] given to [`Logger::tapped`] receives every channel and message as well, byte for
//! byte (the live server publishes them to Foxglove and the cockpit page); a tapped logger
//! may have no file at all.
//!
//! [`Logger`] writes a run as an observer of the controller's loop ([`controller::Observer`]);
//! [`LogFile`] reads one back. Log and publish times are the simulated time in nanoseconds,
//! nothing reads a clock and compression is single-threaded, so the same run gives a
//! byte-identical file. A metadata record [`META_NAME`] stores what a replay needs: the
//! robot's TOML and URDF texts, the scenario, the world and (in the Rapier world) the scene.

pub mod meshes;
mod msg;
mod read;
pub mod schema;
mod writer;

use controller::ControllerError;

pub use msg::{CameraCalibrationMsg, RawImageMsg, base64_decode, base64_into};
pub use msg::{
    ContactMsg, ControllerStateMsg, FeetMsg, FootMsg, FootName, FootstepMsg, FootstepsMsg,
    InputMsg, Level, LogMsg, Pose, Quaternion, SimMeasuredMsg, StringMsg, Time, Vector2, Vector3,
    nanos, phase_name,
};
pub use read::{LogFile, RecordedChannel, Recording, RunMeta};
pub use writer::{Logger, Tap};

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
    /// The robot's mesh visuals as triangles, each locked to its link's frame of `/tf`.
    pub const SCENE_ROBOT: &str = "/scene/robot";
    /// The URDF.
    pub const ROBOT_DESCRIPTION: &str = "/robot_description";
    /// Phase changes, steps, refused commands, failures.
    pub const LOG: &str = "/log";
    /// What the simulated world measured.
    pub const SIM_MEASURED: &str = "/sim/measured";
    /// The head camera's image (only when the plant renders one).
    pub const CAMERA_IMAGE: &str = "/camera/head/image";
    /// The head camera's pinhole calibration, with each image.
    pub const CAMERA_CALIBRATION: &str = "/camera/head/calibration";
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
    /// Logger settings out of range.
    #[error("log settings: {0}")]
    Settings(String),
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
    /// The world's props, drawn as the entity `props` of every `/scene` update (none: the
    /// entity is left out, and the file is the same as before props were logged).
    pub props: Vec<PropBox>,
    /// The robot's mesh visuals, drawn once on `/scene/robot` locked to their links' frames
    /// (none: the channel is left out). A Foxglove viewer cannot fetch a URDF's
    /// `package://` meshes itself; the primitives it draws from `/robot_description`.
    pub robot_meshes: Vec<LinkMesh>,
}

/// One mesh visual of a link as triangles (plain data: the logger reads no mesh file).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkMesh {
    /// The link (a frame of `/tf`).
    pub link: String,
    /// The visual's origin in the link frame (m).
    pub position: [f64; 3],
    /// Its orientation in the link frame, `[x, y, z, w]`.
    pub orientation: [f64; 4],
    /// Vertices in the visual's frame, scaled (m).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles, counter-clockwise seen from outside, indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
    /// Colour, linear RGBA in [0, 1].
    pub rgba: [f32; 4],
}

/// A static box of the scene, as `/scene` draws it (plain data: the logger knows no
/// simulator).
#[derive(Debug, Clone, PartialEq)]
pub struct PropBox {
    /// The prop's name.
    pub name: String,
    /// Full sizes along the box's own x, y, z (m).
    pub size: [f64; 3],
    /// Centre in the world (m).
    pub position: [f64; 3],
    /// Orientation in the world, unit quaternion `[x, y, z, w]`.
    pub orientation: [f64; 4],
    /// Colour, RGBA in 0..=1.
    pub rgba: [f32; 4],
}

impl PropBox {
    /// A box of half sizes `half_extents` at `pose` (its centre, world frame), opaque `rgb`.
    pub fn new(
        name: &str,
        half_extents: &nalgebra::Vector3<f64>,
        pose: &nalgebra::Isometry3<f64>,
        rgb: [u8; 3],
    ) -> PropBox {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion();
        PropBox {
            name: name.to_string(),
            size: [2.0 * half_extents.x, 2.0 * half_extents.y, 2.0 * half_extents.z],
            position: [t.x, t.y, t.z],
            orientation: [q.i, q.j, q.k, q.w],
            rgba: [rgb[0] as f32 / 255.0, rgb[1] as f32 / 255.0, rgb[2] as f32 / 255.0, 1.0],
        }
    }
}

impl RunInfo {
    /// A run of `scenario` (name, description) in `world`, without a scene.
    pub fn new(scenario: &str, description: &str, world: &str) -> RunInfo {
        RunInfo {
            scenario: scenario.to_string(),
            description: description.to_string(),
            world: world.to_string(),
            scene: None,
            props: Vec::new(),
            robot_meshes: Vec::new(),
        }
    }

    /// In the scene called `name` (see the field `scene`).
    pub fn scene(mut self, name: &str) -> RunInfo {
        self.scene = Some(name.to_string());
        self
    }

    /// With these props on `/scene`.
    pub fn props(mut self, props: Vec<PropBox>) -> RunInfo {
        self.props = props;
        self
    }

    /// With the robot's mesh visuals on `/scene/robot`.
    pub fn robot_meshes(mut self, meshes: Vec<LinkMesh>) -> RunInfo {
        self.robot_meshes = meshes;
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
    /// A builder starting from the defaults.
    pub fn builder() -> LogSettingsBuilder {
        LogSettingsBuilder { settings: LogSettings::default() }
    }

    /// Checks the fields: `visual_period` at least 1, `zstd_level` in 1..=19.
    pub fn validate(&self) -> Result<(), LogError> {
        if self.visual_period == 0 {
            return Err(LogError::Settings("visual_period must be at least 1 tick".into()));
        }
        if !(1..=19).contains(&self.zstd_level) {
            return Err(LogError::Settings(format!(
                "zstd_level {} is outside 1..=19",
                self.zstd_level
            )));
        }
        Ok(())
    }
}

/// Builds [`LogSettings`]; [`LogSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct LogSettingsBuilder {
    settings: LogSettings,
}

impl LogSettingsBuilder {
    /// Sets [`LogSettings::visual_period`] (ticks).
    pub fn visual_period(mut self, ticks: u64) -> Self {
        self.settings.visual_period = ticks;
        self
    }

    /// Sets [`LogSettings::zstd_level`].
    pub fn zstd_level(mut self, level: u32) -> Self {
        self.settings.zstd_level = level;
        self
    }

    /// The settings, validated.
    pub fn build(self) -> Result<LogSettings, LogError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}
