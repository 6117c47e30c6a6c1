//! A client of spacenavd, the Linux driver daemon of 3Dconnexion devices, over its Unix
//! socket (`/var/run/spnav.sock`).
//!
//! The protocol a client gets when it sends nothing (protocol 0, which every spacenavd speaks)
//! is a stream of events of eight native-endian 32-bit integers each:
//!
//! | word 0 (type) | words 1–6 | word 7 |
//! |---|---|---|
//! | 0: motion | x, y, z, rx, ry, rz | period (ms since the previous motion) |
//! | 1: button press | button number, unused | unused |
//! | 2: button release | button number, unused | unused |
//!
//! spacenavd's frame: x right, y up, z away from the user; rotations about those axes.

use std::io::Read;
use std::os::unix::net::UnixStream;
use std::path::Path;

use crate::live::LiveError;

/// Bytes of one event.
pub const EVENT_BYTES: usize = 32;

/// One spacenavd event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpnavEvent {
    /// The puck's deflection: translations x, y, z then rotations, device counts.
    Motion {
        /// tx, ty, tz, rx, ry, rz.
        axes: [i32; 6],
        /// Milliseconds since the previous motion event.
        period: i32,
    },
    /// A button went down or up.
    Button {
        /// Button number (0-based).
        index: i32,
        /// Down (true) or up.
        pressed: bool,
    },
    /// Another event type (later protocol versions); ignored.
    Other(i32),
}

/// Decodes one event.
pub fn parse_event(bytes: &[u8; EVENT_BYTES]) -> SpnavEvent {
    let mut w = [0i32; 8];
    for (k, c) in bytes.chunks_exact(4).enumerate() {
        w[k] = i32::from_ne_bytes([c[0], c[1], c[2], c[3]]);
    }
    match w[0] {
        0 => SpnavEvent::Motion { axes: [w[1], w[2], w[3], w[4], w[5], w[6]], period: w[7] },
        1 => SpnavEvent::Button { index: w[1], pressed: true },
        2 => SpnavEvent::Button { index: w[1], pressed: false },
        t => SpnavEvent::Other(t),
    }
}

/// Encodes one event (for tests and fake servers).
pub fn encode_event(e: &SpnavEvent) -> [u8; EVENT_BYTES] {
    let w: [i32; 8] = match *e {
        SpnavEvent::Motion { axes, period } => {
            [0, axes[0], axes[1], axes[2], axes[3], axes[4], axes[5], period]
        }
        SpnavEvent::Button { index, pressed } => {
            [if pressed { 1 } else { 2 }, index, 0, 0, 0, 0, 0, 0]
        }
        SpnavEvent::Other(t) => [t, 0, 0, 0, 0, 0, 0, 0],
    };
    let mut out = [0u8; EVENT_BYTES];
    for (k, v) in w.iter().enumerate() {
        out[4 * k..4 * k + 4].copy_from_slice(&v.to_ne_bytes());
    }
    out
}

/// Reassembles events from a byte stream that may split them anywhere.
#[derive(Debug, Default, Clone)]
pub struct SpnavDecoder {
    partial: Vec<u8>,
}

impl SpnavDecoder {
    /// Feeds bytes; every completed event goes to `out`.
    pub fn feed(&mut self, mut bytes: &[u8], mut out: impl FnMut(SpnavEvent)) {
        if !self.partial.is_empty() {
            let need = EVENT_BYTES - self.partial.len();
            let take = need.min(bytes.len());
            self.partial.extend_from_slice(&bytes[..take]);
            bytes = &bytes[take..];
            if self.partial.len() < EVENT_BYTES {
                return;
            }
            let mut ev = [0u8; EVENT_BYTES];
            ev.copy_from_slice(&self.partial);
            self.partial.clear();
            out(parse_event(&ev));
        }
        let mut chunks = bytes.chunks_exact(EVENT_BYTES);
        for c in &mut chunks {
            let mut ev = [0u8; EVENT_BYTES];
            ev.copy_from_slice(c);
            out(parse_event(&ev));
        }
        self.partial.extend_from_slice(chunks.remainder());
    }
}

/// The state spacenavd's events describe: the last motion and the buttons held.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct SpnavState {
    /// Last motion: tx, ty, tz, rx, ry, rz.
    pub axes: [i32; 6],
    /// Bit k: button k down (buttons 0 to 31).
    pub buttons: u32,
}

impl SpnavState {
    /// Applies one event.
    pub fn apply(&mut self, e: &SpnavEvent) {
        match *e {
            SpnavEvent::Motion { axes, .. } => self.axes = axes,
            SpnavEvent::Button { index, pressed } => {
                if (0..32).contains(&index) {
                    let bit = 1u32 << index;
                    if pressed {
                        self.buttons |= bit;
                    } else {
                        self.buttons &= !bit;
                    }
                }
            }
            SpnavEvent::Other(_) => {}
        }
    }
}

/// Connects to spacenavd at `path` and returns the stream for reading.
pub fn connect(path: &Path) -> Result<UnixStream, LiveError> {
    UnixStream::connect(path).map_err(|e| {
        LiveError::Device(format!(
            "spacenavd: cannot connect to {} ({e}); is spacenavd running? (try --keyboard)",
            path.display()
        ))
    })
}

/// Reads events from `stream` until it closes, sending each to `out`; returns when spacenavd
/// closes the connection (or `out` returns false).
pub fn read_events(
    mut stream: impl Read,
    mut out: impl FnMut(SpnavEvent) -> bool,
) -> Result<(), LiveError> {
    let mut decoder = SpnavDecoder::default();
    let mut buf = [0u8; 32 * EVENT_BYTES];
    loop {
        let n = match stream.read(&mut buf) {
            Ok(0) => return Ok(()),
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(LiveError::Device(format!("spacenavd: {e}"))),
        };
        let mut go = true;
        decoder.feed(&buf[..n], |e| go &= out(e));
        if !go {
            return Ok(());
        }
    }
}
