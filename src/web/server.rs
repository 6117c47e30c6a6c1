//! The Foxglove WebSocket server of a live run (the official Foxglove SDK).
//!
//! It carries the run log's channels with the log's own bytes ([`FoxgloveTap`], a
//! [`runlog::Tap`]): Foxglove, Lichtblick and the cockpit page draw the robot live exactly as
//! they draw a log. Sim time is broadcast (`time` capability). Clients may publish
//! (`clientPublish`), but only the cockpit's input channel is read, and only messages that
//! carry the run's token are taken ([`InputListener`]); everything else is refused, counted
//! and reported once per client on stderr.
//!
//! Nothing here runs in the 5 ms tick but [`LiveServer::drain`] (a non-blocking receive) and
//! [`LiveServer::publish_health`] (a few hundred bytes every 10 ticks): the tap runs on the
//! log's own thread, and the SDK queues messages per client (a slow client loses its oldest
//! ones, never blocks the sender).

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex};

use foxglove::websocket::{Capability, Client, ClientChannel, ServerListener};
use foxglove::{
    ChannelBuilder, Context, PartialMetadata, RawChannel, Schema, WebSocketServer,
    WebSocketServerHandle,
};
use serde::{Deserialize, Serialize};

use crate::live::InputSample;
use crate::live::clock::monotonic_ns;

use super::{WebError, token_matches};

/// The topic the cockpit page publishes its 6D command on.
pub const INPUT_TOPIC: &str = "/cockpit/input";
/// The topic the cockpit page publishes playback requests on (`headsteer view`).
pub const PLAYBACK_TOPIC: &str = "/cockpit/playback";
/// The live run's health, 20 Hz.
pub const HEALTH_TOPIC: &str = "/live/health";
/// Page samples waiting for the next tick (0.64 s at 100 Hz): a full queue drops the newest.
const INPUT_QUEUE: usize = 64;

/// What the cockpit page publishes on [`INPUT_TOPIC`] (JSON).
#[derive(Debug, Clone, Deserialize)]
pub struct CockpitInput {
    /// The run's token, from the printed URL.
    pub token: String,
    /// Increases by one with every message.
    pub sequence: u64,
    /// `[x, y, z, roll, pitch, yaw]` in [−1, 1] (as [`controller::Command`]).
    pub axes: [f64; 6],
    /// Button flags.
    #[serde(default)]
    pub buttons: u32,
}

/// What the cockpit page publishes on [`PLAYBACK_TOPIC`] (JSON).
#[derive(Debug, Clone, Deserialize)]
pub struct PlaybackRequest {
    /// The run's token.
    pub token: String,
    /// `play`, `pause`, `seek` or `speed`.
    pub op: String,
    /// For `seek`: the time to go to (s, from the start of the log).
    #[serde(default)]
    pub time: f64,
    /// For `speed`: the playback speed (1: real time).
    #[serde(default)]
    pub speed: f64,
}

/// Counts of what the server refused.
#[derive(Debug, Default)]
pub struct ServerCounters {
    /// Messages refused for a missing or wrong token (or on a channel nobody reads).
    pub refused_messages: AtomicU64,
    /// Distinct clients that had a message refused.
    pub refused_clients: AtomicU64,
    /// Messages that were not the expected JSON.
    pub malformed: AtomicU64,
    /// Accepted page samples dropped because the tick had not taken the previous ones.
    pub dropped: AtomicU64,
}

/// A message from a page that proved it is the cockpit of this run.
#[derive(Debug, Clone)]
pub enum PageMessage {
    /// A 6D command, stamped with the receiver's monotonic clock on arrival.
    Input(InputSample),
    /// A playback request (`headsteer view`).
    Playback(PlaybackRequest),
}

/// Reads the cockpit's channels: checks the token and hands the messages to the live loop.
struct InputListener {
    token: String,
    tx: SyncSender<PageMessage>,
    counters: Arc<ServerCounters>,
    /// Clients already reported (ids), so a flood of bad messages prints one line.
    reported: Mutex<Vec<u32>>,
}

impl InputListener {
    fn refuse(&self, client: &Client, why: &str) {
        self.counters.refused_messages.fetch_add(1, Ordering::Relaxed);
        let id = u32::from(client.id());
        let mut reported = self.reported.lock().unwrap_or_else(|e| e.into_inner());
        if !reported.contains(&id) {
            reported.push(id);
            self.counters.refused_clients.fetch_add(1, Ordering::Relaxed);
            eprintln!("headsteer live: refused client {id}: {why}; it may watch, not steer");
        }
    }

    fn send(&self, msg: PageMessage) {
        if let Err(TrySendError::Full(_)) = self.tx.try_send(msg) {
            self.counters.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }
}

impl ServerListener for InputListener {
    fn on_message_data(&self, client: Client, channel: &ClientChannel, payload: &[u8]) {
        let topic = channel.topic.as_str();
        if topic != INPUT_TOPIC && topic != PLAYBACK_TOPIC {
            return self.refuse(&client, &format!("published on {topic}, which nobody reads"));
        }
        // The token is checked before anything else is believed.
        #[derive(Deserialize)]
        struct Token {
            token: Option<String>,
        }
        let token = serde_json::from_slice::<Token>(payload).ok().and_then(|t| t.token);
        match token {
            Some(t) if token_matches(&t, &self.token) => {}
            Some(_) => return self.refuse(&client, "wrong token"),
            None => return self.refuse(&client, "no token"),
        }
        if topic == INPUT_TOPIC {
            match serde_json::from_slice::<CockpitInput>(payload) {
                Ok(m) => {
                    let [x, y, z, roll, pitch, yaw] = m.axes;
                    self.send(PageMessage::Input(InputSample {
                        x,
                        y,
                        z,
                        roll,
                        pitch,
                        yaw,
                        sequence: m.sequence,
                        timestamp_ns: monotonic_ns(),
                        buttons: m.buttons,
                        reserved: 0,
                    }));
                }
                Err(_) => {
                    self.counters.malformed.fetch_add(1, Ordering::Relaxed);
                }
            }
        } else {
            match serde_json::from_slice::<PlaybackRequest>(payload) {
                Ok(m) => self.send(PageMessage::Playback(m)),
                Err(_) => {
                    self.counters.malformed.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
    }
}

/// The running server.
pub struct LiveServer {
    handle: Arc<WebSocketServerHandle>,
    context: Arc<Context>,
    addr: SocketAddr,
    messages: Receiver<PageMessage>,
    counters: Arc<ServerCounters>,
    health: Arc<RawChannel>,
    buf: Vec<u8>,
}

impl LiveServer {
    /// Starts the server on `addr` (port 0: any free port); page messages must carry `token`.
    pub fn start(addr: SocketAddr, token: &str, name: &str) -> Result<LiveServer, WebError> {
        let context = Context::new();
        let (tx, messages) = sync_channel(INPUT_QUEUE);
        let counters = Arc::new(ServerCounters::default());
        let listener = InputListener {
            token: token.to_string(),
            tx,
            counters: counters.clone(),
            reported: Mutex::new(Vec::new()),
        };
        let health = json_channel(&context, HEALTH_TOPIC, "headsteer.LiveHealth", health_schema())?;
        let handle = WebSocketServer::new()
            .name(name)
            .bind(addr.ip().to_string(), addr.port())
            .capabilities([Capability::ClientPublish, Capability::Time])
            .supported_encodings(["json"])
            .listener(Arc::new(listener))
            .context(&context)
            .start_blocking()
            .map_err(|e| WebError::Bind {
                what: "Foxglove WebSocket server",
                addr,
                reason: e.to_string(),
            })?;
        let addr = SocketAddr::new(addr.ip(), handle.port());
        Ok(LiveServer {
            handle: Arc::new(handle),
            context,
            addr,
            messages,
            counters,
            health,
            buf: Vec::with_capacity(512),
        })
    }

    /// The address it listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// `ws://ADDR`.
    pub fn url(&self) -> String {
        format!("ws://{}", self.addr)
    }

    /// A tap for the run's logger: the log's channels and messages, to every client.
    pub fn tap(&self) -> FoxgloveTap {
        FoxgloveTap {
            context: self.context.clone(),
            handle: self.handle.clone(),
            channels: BTreeMap::new(),
            last_time_ns: None,
        }
    }

    /// Another live-only channel on this server (JSON with a JSON Schema).
    pub fn channel(
        &self,
        topic: &str,
        schema_name: &str,
        schema: serde_json::Value,
    ) -> Result<Arc<RawChannel>, WebError> {
        json_channel(&self.context, topic, schema_name, schema)
    }

    /// Hands every page message received since the last call to `f` (never waits).
    pub fn drain(&self, mut f: impl FnMut(PageMessage)) {
        while let Ok(m) = self.messages.try_recv() {
            f(m);
        }
    }

    /// What was refused so far.
    pub fn counters(&self) -> &ServerCounters {
        &self.counters
    }

    /// Clients connected now (viewers and pages).
    pub fn viewers(&self) -> usize {
        self.handle.client_count()
    }

    /// Publishes `health` on [`HEALTH_TOPIC`] at simulated time `time_ns`.
    pub fn publish_health(&mut self, health: &Health, time_ns: u64) {
        publish(&self.health, &mut self.buf, health, time_ns);
    }

    /// Broadcasts the simulated time (the tap also does, as the log's time advances).
    pub fn broadcast_time(&self, time_ns: u64) {
        self.handle.broadcast_time(time_ns);
    }

    /// Stops the server (clients are closed). Taps still alive keep publishing to nobody.
    pub fn stop(self) {
        drop(self.health);
        if let Ok(handle) = Arc::try_unwrap(self.handle) {
            handle.stop().wait_blocking();
        }
    }
}

/// Serialises `msg` into `buf` and logs it on `channel` (never blocks).
pub fn publish(channel: &RawChannel, buf: &mut Vec<u8>, msg: &impl Serialize, time_ns: u64) {
    buf.clear();
    if serde_json::to_writer(&mut *buf, msg).is_ok() {
        channel.log_with_meta(buf, PartialMetadata::with_log_time(time_ns));
    }
}

fn json_channel(
    context: &Arc<Context>,
    topic: &str,
    schema_name: &str,
    schema: serde_json::Value,
) -> Result<Arc<RawChannel>, WebError> {
    let data = serde_json::to_vec(&schema).map_err(|e| WebError::Channel(e.to_string()))?;
    raw_json_channel(context, topic, schema_name, data, BTreeMap::new())
}

/// A JSON channel with its JSON Schema given as bytes (the log's own, for the tap).
fn raw_json_channel(
    context: &Arc<Context>,
    topic: &str,
    schema_name: &str,
    schema: Vec<u8>,
    metadata: BTreeMap<String, String>,
) -> Result<Arc<RawChannel>, WebError> {
    ChannelBuilder::new(topic)
        .context(context)
        .message_encoding("json")
        .schema(Schema::new(schema_name, "jsonschema", schema))
        .metadata(metadata)
        .build_raw()
        .map_err(|e| WebError::Channel(format!("{topic}: {e}")))
}

/// The run log's channels on the server: the same topics, schemas and bytes.
pub struct FoxgloveTap {
    context: Arc<Context>,
    handle: Arc<WebSocketServerHandle>,
    channels: BTreeMap<u16, Arc<RawChannel>>,
    last_time_ns: Option<u64>,
}

/// Sim time is broadcast at most this often (ns): 50 Hz, the rate of `/tf`.
const TIME_PERIOD_NS: u64 = 20_000_000;

impl runlog::Tap for FoxgloveTap {
    fn channel(
        &mut self,
        id: u16,
        topic: &str,
        schema_name: &str,
        schema: &[u8],
        metadata: &BTreeMap<String, String>,
    ) {
        let built =
            raw_json_channel(&self.context, topic, schema_name, schema.to_vec(), metadata.clone());
        match built {
            Ok(c) => {
                self.channels.insert(id, c);
            }
            Err(e) => eprintln!("headsteer live: {e}: not served"),
        }
    }

    fn message(&mut self, id: u16, log_time_ns: u64, data: &[u8]) {
        if let Some(c) = self.channels.get(&id) {
            c.log_with_meta(data, PartialMetadata::with_log_time(log_time_ns));
        }
        let due = self.last_time_ns.is_none_or(|t| log_time_ns >= t + TIME_PERIOD_NS);
        if due {
            self.handle.broadcast_time(log_time_ns);
            self.last_time_ns = Some(log_time_ns);
        }
    }
}

/// The live run's health, as the cockpit's HUD shows it ([`HEALTH_TOPIC`]).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Health {
    /// Control tick.
    pub tick: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Whether the command in use is a fresh one (not the watchdog's zero).
    pub input_fresh: bool,
    /// Who steers: `page`, `iceoryx2` or `none`.
    pub source: &'static str,
    /// Watchdog trips (both sources).
    pub watchdog_trips: u64,
    /// Samples refused by the input guards (both sources).
    pub refused: u64,
    /// Clients refused by the server (no or wrong token).
    pub refused_clients: u64,
    /// Ticks that started late.
    pub late_ticks: u64,
    /// The longest tick so far (ms).
    pub worst_tick_ms: f64,
    /// The robot fell (Rapier world).
    pub fell: bool,
    /// Clients connected to the WebSocket server.
    pub viewers: u64,
    /// Whether the head camera sees the scene's object (the world's visibility check; `None`:
    /// no object, or the kinematic world).
    pub object_visible: Option<bool>,
}

fn health_schema() -> serde_json::Value {
    let int = serde_json::json!({"type": "integer"});
    let num = serde_json::json!({"type": "number"});
    let boolean = serde_json::json!({"type": "boolean"});
    serde_json::json!({
        "title": "headsteer.LiveHealth",
        "description": "The live run's health (headsteer live)",
        "type": "object",
        "properties": {
            "tick": int, "time": num, "input_fresh": boolean,
            "source": {"type": "string", "enum": ["page", "iceoryx2", "none"]},
            "watchdog_trips": int, "refused": int, "refused_clients": int, "late_ticks": int,
            "worst_tick_ms": num, "fell": boolean, "viewers": int,
            "object_visible": {"type": ["boolean", "null"]},
        }
    })
}
