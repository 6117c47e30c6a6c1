//! `headsteer view FILE.mcap`: a recorded run played back to the cockpit page (and Foxglove)
//! through the same servers as a live run, with play, pause, speed and seek from the page.
//!
//! The log's own channels and bytes are published as they were recorded, paced by the wall
//! clock times the speed (a viewer, not the control loop: the clock is allowed here). A seek
//! publishes, for every channel, its last message at or before the new time, so the page
//! shows the state there at once (the footsteps and the footprints included).

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use runlog::{Recording, Tap};
use serde::Serialize;

use super::server::{PageMessage, PlaybackRequest, publish};
use super::{CockpitInfo, LiveServer, Mode, PageServer, WebError, cockpit_json, new_token};

/// Status of the playback, on `/view/status` at 10 Hz.
pub const STATUS_TOPIC: &str = "/view/status";
/// Playback speeds the page may ask for.
pub const SPEEDS: std::ops::RangeInclusive<f64> = 0.05..=16.0;

/// Settings of [`serve`].
#[derive(Debug, Clone, PartialEq)]
pub struct ViewSettings {
    /// The Foxglove server's address (port 0: any free port).
    pub foxglove: SocketAddr,
    /// The page's address (port 0: any free port).
    pub page: SocketAddr,
    /// Stop after this much wall time (s); `None`: until the process is stopped.
    pub duration: Option<f64>,
}

/// What `view` says once it serves.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewReady {
    /// The page's URL, with the token.
    pub page_url: String,
    /// The Foxglove server.
    pub foxglove_url: String,
    /// The log's span (s).
    pub span: (f64, f64),
}

/// `/view/status`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ViewStatus {
    /// The playback time (s).
    pub time: f64,
    /// Playing or paused.
    pub playing: bool,
    /// Speed (1: real time).
    pub speed: f64,
    /// First time of the log (s).
    pub start: f64,
    /// Last time of the log (s).
    pub end: f64,
}

/// The playback position: which messages are out, and the clock that moves it.
struct Player<'a> {
    rec: &'a Recording,
    /// The next message to publish.
    next: usize,
    time_ns: u64,
    status: ViewStatus,
}

impl Player<'_> {
    fn end_ns(&self) -> u64 {
        self.rec.messages.last().map_or(0, |m| m.1)
    }

    /// Publishes every message up to `time_ns` (inclusive).
    fn advance(&mut self, tap: &mut dyn Tap, time_ns: u64) {
        let msgs = &self.rec.messages;
        while self.next < msgs.len() && msgs[self.next].1 <= time_ns {
            let (id, t, data) = &msgs[self.next];
            tap.message(*id, *t, data);
            self.next += 1;
        }
        self.time_ns = time_ns;
    }

    /// Jumps to `time_ns`: each channel's last message at or before it, then on from there.
    fn seek(&mut self, tap: &mut dyn Tap, time_ns: u64) {
        let msgs = &self.rec.messages;
        let next = msgs.partition_point(|m| m.1 <= time_ns);
        for c in &self.rec.channels {
            if let Some((id, _, data)) = msgs[..next].iter().rev().find(|m| m.0 == c.id) {
                tap.message(*id, time_ns, data);
            }
        }
        self.next = next;
        self.time_ns = time_ns;
    }

    fn apply(&mut self, tap: &mut dyn Tap, r: &PlaybackRequest) {
        match r.op.as_str() {
            "play" => {
                if self.time_ns >= self.end_ns() {
                    self.seek(tap, 0);
                }
                self.status.playing = true;
            }
            "pause" => self.status.playing = false,
            "seek" if r.time.is_finite() => {
                let t = (r.time.max(0.0) * 1e9).round() as u64;
                self.seek(tap, t.min(self.end_ns()));
            }
            "speed" if SPEEDS.contains(&r.speed) => self.status.speed = r.speed,
            // Anything else (a NaN, an unknown op) is ignored: the page is only a viewer here.
            _ => {}
        }
    }
}

/// Serves `rec` until `settings.duration` (or forever); `ready` is called once it serves.
pub fn serve(
    rec: &Recording,
    info: CockpitInfo<'_>,
    settings: &ViewSettings,
    mut ready: impl FnMut(&ViewReady),
) -> Result<(), WebError> {
    let token = new_token()?;
    let server = LiveServer::start(settings.foxglove, &token, "headsteer view")?;
    let mut tap = server.tap();
    let end_s = rec.log.duration();
    let info =
        CockpitInfo { websocket: &server.url(), mode: Mode::View { start_s: 0.0, end_s }, ..info };
    let page = PageServer::start(settings.page, cockpit_json(&info)?)?;
    for c in &rec.channels {
        tap.channel(c.id, &c.topic, &c.schema_name, &c.schema, &c.metadata);
    }
    let status_channel = server.channel(
        STATUS_TOPIC,
        "headsteer.ViewStatus",
        serde_json::json!({
            "title": "headsteer.ViewStatus",
            "description": "Playback of a run log (headsteer view)",
            "type": "object",
            "properties": {
                "time": {"type": "number"}, "playing": {"type": "boolean"},
                "speed": {"type": "number"}, "start": {"type": "number"}, "end": {"type": "number"},
            }
        }),
    )?;
    ready(&ViewReady {
        page_url: page.url(&token),
        foxglove_url: server.url(),
        span: (0.0, end_s),
    });

    let mut player = Player {
        rec,
        next: 0,
        time_ns: 0,
        status: ViewStatus { time: 0.0, playing: true, speed: 1.0, start: 0.0, end: end_s },
    };
    player.advance(&mut tap, 0);
    let started = Instant::now();
    let mut last = Instant::now();
    let mut last_status: Option<Instant> = None;
    let mut buf = Vec::new();
    let mut requests = Vec::new();
    loop {
        if settings.duration.is_some_and(|d| started.elapsed().as_secs_f64() >= d) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
        let now = Instant::now();
        let wall = now.duration_since(last);
        last = now;
        server.drain(|m| {
            if let PageMessage::Playback(r) = m {
                requests.push(r);
            }
        });
        for r in requests.drain(..) {
            player.apply(&mut tap, &r);
        }
        if player.status.playing {
            let step = (wall.as_secs_f64() * player.status.speed * 1e9) as u64;
            let t = (player.time_ns + step).min(player.end_ns());
            player.advance(&mut tap, t);
            if t >= player.end_ns() {
                player.status.playing = false;
            }
        }
        server.broadcast_time(player.time_ns);
        if last_status.is_none_or(|l| now.duration_since(l) >= Duration::from_millis(100)) {
            player.status.time = player.time_ns as f64 / 1e9;
            publish(&status_channel, &mut buf, &player.status, player.time_ns);
            last_status = Some(now);
        }
    }
    drop(page);
    drop(status_channel);
    drop(tap);
    server.stop();
    Ok(())
}
