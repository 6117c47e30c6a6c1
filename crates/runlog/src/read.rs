//! Reading a run log back: the run metadata and the project's own channels, checked against
//! what this version writes. Bad files give a [`LogError`], never a panic.

use std::collections::BTreeMap;
use std::path::Path;

use serde::de::DeserializeOwned;
use wbik::{Robot, RobotConfig};

use super::msg::{ControllerStateMsg, FootstepsMsg, InputMsg, LogMsg, SimMeasuredMsg};
use super::{FORMAT, LogError, META_NAME, schema, topics};
use controller::Config;

/// The run metadata record ([`META_NAME`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RunMeta {
    /// headsteer version that wrote the file.
    pub headsteer_version: String,
    /// Scenario name.
    pub scenario: String,
    /// Scenario description.
    pub description: String,
    /// `kinematic` or `rapier`.
    pub world: String,
    /// Robot name.
    pub robot: String,
    /// The robot config TOML text.
    pub robot_toml: String,
    /// The URDF text.
    pub robot_urdf: String,
    /// Joint names, model order (the order of `q`).
    pub joint_names: Vec<String>,
    /// The Rapier world's scene by name (key `scene`); `None` when the file does not record
    /// one (the kinematic world, and Rapier logs of older versions: their scenario's scene).
    pub scene: Option<String>,
}

impl RunMeta {
    fn from_map(mut m: BTreeMap<String, String>) -> Result<RunMeta, LogError> {
        let scene = m.remove("scene");
        let mut take = |key: &str| {
            m.remove(key).ok_or_else(|| LogError::Format(format!("run metadata lacks '{key}'")))
        };
        let format = take("format")?;
        if format != FORMAT {
            return Err(LogError::Format(format!(
                "format '{format}' is not the '{FORMAT}' this version reads"
            )));
        }
        let joints = take("joint_names")?;
        let joint_names: Vec<String> = serde_json::from_str(&joints)
            .map_err(|e| LogError::Format(format!("run metadata joint_names: {e}")))?;
        Ok(RunMeta {
            headsteer_version: take("headsteer_version")?,
            scenario: take("scenario")?,
            description: take("description")?,
            world: take("world")?,
            robot: take("robot")?,
            robot_toml: take("robot_toml")?,
            robot_urdf: take("robot_urdf")?,
            joint_names,
            scene,
        })
    }

    /// The robot stored in the file.
    pub fn robot(&self) -> Result<Robot, LogError> {
        let config = RobotConfig::from_toml_str(&self.robot_toml, None)
            .map_err(controller::ControllerError::from)?;
        Ok(Robot::from_parts(&self.robot_urdf, config)
            .map_err(controller::ControllerError::from)?)
    }

    /// The controller configuration stored in the file (as [`Config::from_robot`] builds it
    /// from the robot's TOML).
    pub fn config(&self) -> Result<Config, LogError> {
        Ok(Config::from_robot(self.robot()?)?)
    }
}

/// A run log read back.
#[derive(Debug, Clone, PartialEq)]
pub struct LogFile {
    /// What the run was.
    pub meta: RunMeta,
    /// `/input/raw`, one per tick from tick 1.
    pub raw: Vec<InputMsg>,
    /// `/input/filtered`, one per tick from tick 1.
    pub filtered: Vec<InputMsg>,
    /// `/controller/state`, one per tick from tick 0 (the initial state).
    pub states: Vec<ControllerStateMsg>,
    /// `/controller/footsteps`: at tick 0 and on every change.
    pub footsteps: Vec<FootstepsMsg>,
    /// `/log`.
    pub logs: Vec<LogMsg>,
    /// `/sim/measured` (empty in the kinematic world).
    pub sim: Vec<SimMeasuredMsg>,
    /// Every channel: topic, schema name, message count.
    pub channels: Vec<(String, String, u64)>,
}

/// Largest record (or decompressed chunk) a log may hold: this version writes 1 MiB chunks.
const MAX_RECORD: usize = 64 << 20;

/// What a channel must be: topic, schema name, required.
const EXPECTED: [(&str, &str, bool); 6] = [
    (topics::INPUT_RAW, schema::names::INPUT, true),
    (topics::INPUT_FILTERED, schema::names::INPUT, true),
    (topics::CONTROLLER_STATE, schema::names::CONTROLLER_STATE, true),
    (topics::CONTROLLER_FOOTSTEPS, schema::names::FOOTSTEPS, true),
    (topics::LOG, schema::names::LOG, false),
    (topics::SIM_MEASURED, schema::names::SIM_MEASURED, false),
];

fn parse<T: DeserializeOwned>(
    topic: &str,
    index: usize,
    data: &[u8],
    out: &mut Vec<T>,
) -> Result<(), LogError> {
    let v = serde_json::from_slice(data).map_err(|e| LogError::Message {
        topic: topic.to_string(),
        index,
        reason: e.to_string(),
    })?;
    out.push(v);
    Ok(())
}

fn damaged(e: mcap::McapError) -> LogError {
    match e {
        mcap::McapError::UnexpectedEof | mcap::McapError::BadMagic | mcap::McapError::BadFooter => {
            LogError::Truncated(e.to_string())
        }
        other => LogError::Damaged(other.to_string().replace('\n', " ")),
    }
}

/// Hands every message of the log `bytes` to `f`, in file order.
fn each_message(
    bytes: &[u8],
    mut f: impl FnMut(&mcap::Message<'_>) -> Result<(), LogError>,
) -> Result<(), LogError> {
    // The sans-io reader with a record length limit: a corrupt length inside a chunk must
    // give an error, not a huge allocation (mcap's MessageStream sets no limit there), and
    // chunk CRCs are checked before any of a chunk's records are used.
    let options = mcap::sans_io::LinearReaderOptions::default()
        .with_record_length_limit(MAX_RECORD)
        .with_validate_chunk_crcs(true)
        .with_prevalidate_chunk_crcs(true);
    let mut reader = mcap::sans_io::MessageReader::new_with_options(options);
    let mut rest = bytes;
    while let Some(event) = reader.next_event() {
        match event.map_err(damaged)? {
            mcap::sans_io::MessageReadEvent::ReadRequest(need) => {
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
            }
            mcap::sans_io::MessageReadEvent::Message(m) => f(&m)?,
        }
    }
    Ok(())
}

/// A channel of a [`Recording`].
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedChannel {
    /// The MCAP channel id.
    pub id: u16,
    /// Its topic.
    pub topic: String,
    /// Its schema's name (JSON Schema).
    pub schema_name: String,
    /// Its schema (JSON Schema bytes).
    pub schema: Vec<u8>,
    /// Its metadata.
    pub metadata: BTreeMap<String, String>,
}

/// A run log's every channel and message, as written, in log-time order: what
/// `headsteer view` plays back to the cockpit page and Foxglove.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The log, read and checked.
    pub log: LogFile,
    /// Every channel.
    pub channels: Vec<RecordedChannel>,
    /// Every message: channel id, log time (ns), the JSON bytes; sorted by time (stable).
    pub messages: Vec<(u16, u64, Vec<u8>)>,
}

impl Recording {
    /// Reads a log file completely.
    pub fn read(path: impl AsRef<Path>) -> Result<Recording, LogError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| LogError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        let log = LogFile::from_bytes(&bytes)?;
        let mut channels: BTreeMap<u16, RecordedChannel> = BTreeMap::new();
        let mut messages = Vec::new();
        each_message(&bytes, |m| {
            let c = &m.channel;
            channels.entry(c.id).or_insert_with(|| RecordedChannel {
                id: c.id,
                topic: c.topic.clone(),
                schema_name: c.schema.as_ref().map_or(String::new(), |s| s.name.clone()),
                schema: c.schema.as_ref().map_or(Vec::new(), |s| s.data.to_vec()),
                metadata: c.metadata.clone(),
            });
            messages.push((c.id, m.log_time, m.data.to_vec()));
            Ok(())
        })?;
        messages.sort_by_key(|(_, t, _)| *t);
        Ok(Recording { log, channels: channels.into_values().collect(), messages })
    }
}

impl LogFile {
    /// Reads a log file.
    pub fn read(path: impl AsRef<Path>) -> Result<LogFile, LogError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| LogError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        LogFile::from_bytes(&bytes)
    }

    /// Reads a log from its bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<LogFile, LogError> {
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(LogError::NotMcap);
        }
        if !bytes.ends_with(mcap::MAGIC) || bytes.len() < 2 * mcap::MAGIC.len() + 29 {
            return Err(LogError::Truncated("it does not end with the MCAP magic".into()));
        }
        let summary = mcap::Summary::read(bytes)
            .map_err(damaged)?
            .ok_or_else(|| LogError::Damaged("no summary section".into()))?;

        // Run metadata.
        let index =
            summary.metadata_indexes.iter().find(|m| m.name == META_NAME).ok_or_else(|| {
                LogError::Format(format!("no '{META_NAME}' metadata (not a headsteer run log?)"))
            })?;
        let meta = mcap::read::metadata(bytes, index).map_err(damaged)?;
        let meta = RunMeta::from_map(meta.metadata)?;

        // Channels: the required ones exist, and every known one has the schema we write.
        let mut channels: Vec<(String, String, u64)> = summary
            .channels
            .values()
            .map(|c| {
                let schema = c.schema.as_ref().map_or(String::new(), |s| s.name.clone());
                let count = summary
                    .stats
                    .as_ref()
                    .and_then(|s| s.channel_message_counts.get(&c.id).copied())
                    .unwrap_or(0);
                (c.topic.clone(), schema, count)
            })
            .collect();
        channels.sort();
        for (topic, schema_name, required) in EXPECTED {
            let found: Vec<_> = summary.channels.values().filter(|c| c.topic == topic).collect();
            if found.is_empty() && required {
                return Err(LogError::MissingChannel(topic.to_string()));
            }
            for c in found {
                let schema = c.schema.as_ref();
                let ok = c.message_encoding == "json"
                    && schema.is_some_and(|s| s.name == schema_name && s.encoding == "jsonschema");
                if !ok {
                    return Err(LogError::Schema {
                        topic: topic.to_string(),
                        expected: format!("schema {schema_name} (jsonschema), json messages"),
                        found: format!(
                            "schema {} ({}), {} messages",
                            schema.map_or("none", |s| s.name.as_str()),
                            schema.map_or("-", |s| s.encoding.as_str()),
                            c.message_encoding
                        ),
                    });
                }
            }
        }

        let mut log = LogFile {
            meta,
            raw: Vec::new(),
            filtered: Vec::new(),
            states: Vec::new(),
            footsteps: Vec::new(),
            logs: Vec::new(),
            sim: Vec::new(),
            channels,
        };
        each_message(bytes, |m| {
            let data = &m.data[..];
            match m.channel.topic.as_str() {
                topics::INPUT_RAW => parse(topics::INPUT_RAW, log.raw.len(), data, &mut log.raw),
                topics::INPUT_FILTERED => {
                    parse(topics::INPUT_FILTERED, log.filtered.len(), data, &mut log.filtered)
                }
                topics::CONTROLLER_STATE => {
                    parse(topics::CONTROLLER_STATE, log.states.len(), data, &mut log.states)
                }
                topics::CONTROLLER_FOOTSTEPS => parse(
                    topics::CONTROLLER_FOOTSTEPS,
                    log.footsteps.len(),
                    data,
                    &mut log.footsteps,
                ),
                topics::LOG => parse(topics::LOG, log.logs.len(), data, &mut log.logs),
                topics::SIM_MEASURED => {
                    parse(topics::SIM_MEASURED, log.sim.len(), data, &mut log.sim)
                }
                _ => Ok(()),
            }
        })?;
        log.check()?;
        Ok(log)
    }

    /// The ticks are in order: states from 0, inputs (and measurements, if any) from 1, one
    /// of each per tick.
    fn check(&self) -> Result<(), LogError> {
        let order = |what: &str, k: usize, tick: u64| {
            LogError::Format(format!("{what} message {k} is for tick {tick}, expected {k}"))
        };
        for (k, s) in self.states.iter().enumerate() {
            if s.tick != k as u64 {
                return Err(order(topics::CONTROLLER_STATE, k, s.tick));
            }
        }
        for (name, list) in
            [(topics::INPUT_RAW, &self.raw), (topics::INPUT_FILTERED, &self.filtered)]
        {
            for (k, m) in list.iter().enumerate() {
                if m.tick != k as u64 + 1 {
                    return Err(LogError::Format(format!(
                        "{name} message {k} is for tick {}, expected {}",
                        m.tick,
                        k + 1
                    )));
                }
            }
        }
        if self.states.is_empty() {
            return Err(LogError::Format("no controller state (not even tick 0)".into()));
        }
        let ticks = self.states.len() - 1;
        if self.raw.len() != ticks || self.filtered.len() != ticks {
            return Err(LogError::Format(format!(
                "{ticks} ticks of state but {} raw and {} filtered inputs",
                self.raw.len(),
                self.filtered.len()
            )));
        }
        if !self.sim.is_empty() {
            if let Some((k, m)) = self.sim.iter().enumerate().find(|(k, m)| m.tick != *k as u64 + 1)
            {
                return Err(LogError::Format(format!(
                    "{} message {k} is for tick {}, expected {}",
                    topics::SIM_MEASURED,
                    m.tick,
                    k + 1
                )));
            }
            if self.sim.len() != ticks {
                return Err(LogError::Format(format!(
                    "{ticks} ticks of state but {} measurements",
                    self.sim.len()
                )));
            }
        }
        let nq = self.meta.joint_names.len();
        if let Some(s) = self.states.iter().find(|s| s.q.len() != nq) {
            return Err(LogError::Format(format!(
                "tick {}: {} joint positions for {nq} joints",
                s.tick,
                s.q.len()
            )));
        }
        Ok(())
    }

    /// Number of control ticks (states after the initial one).
    pub fn ticks(&self) -> usize {
        self.states.len().saturating_sub(1)
    }

    /// Duration (s): the time of the last state.
    pub fn duration(&self) -> f64 {
        self.states.last().map_or(0.0, |s| s.time)
    }
}
