//! Reading a 3D mouse from its evdev node (`/dev/input/event*`), parsing Linux's
//! `struct input_event` bytes ourselves.
//!
//! `struct input_event` is `struct timeval time; __u16 type; __u16 code; __s32 value;`:
//! 24 bytes on 64-bit Linux (two 64-bit time fields), 16 on 32-bit, native endian. Events come
//! in frames closed by `EV_SYN`/`SYN_REPORT`; a frame is applied whole. 3Dconnexion devices
//! report their six axes as `EV_REL` (older) or `EV_ABS` (newer) codes 0 to 5 (`X Y Z RX RY
//! RZ`), and buttons as `EV_KEY` from `BTN_0` (0x100). The kernel does not deliver `EV_REL`
//! events of value 0, so a relative axis that is not reported for `rel_hold` reads zero.

use std::io::Read;

use crate::live::LiveError;

/// Bytes of one `struct input_event` on this machine.
pub const EVENT_BYTES: usize = if cfg!(target_pointer_width = "64") { 24 } else { 16 };
const TIME_BYTES: usize = EVENT_BYTES - 8;

/// `EV_SYN`.
pub const EV_SYN: u16 = 0x00;
/// `EV_KEY`.
pub const EV_KEY: u16 = 0x01;
/// `EV_REL`.
pub const EV_REL: u16 = 0x02;
/// `EV_ABS`.
pub const EV_ABS: u16 = 0x03;
/// `SYN_REPORT`.
pub const SYN_REPORT: u16 = 0;
/// `SYN_DROPPED`: the kernel's buffer overran; events up to the next report are lost.
pub const SYN_DROPPED: u16 = 3;
/// `BTN_0`, the first button of a 3D mouse.
pub const BTN_0: u16 = 0x100;

/// One `struct input_event` (the time stamp is not used).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InputEvent {
    /// `type`.
    pub kind: u16,
    /// `code`.
    pub code: u16,
    /// `value`.
    pub value: i32,
}

/// Decodes one event from its bytes.
pub fn parse_event(b: &[u8; EVENT_BYTES]) -> InputEvent {
    let t = TIME_BYTES;
    InputEvent {
        kind: u16::from_ne_bytes([b[t], b[t + 1]]),
        code: u16::from_ne_bytes([b[t + 2], b[t + 3]]),
        value: i32::from_ne_bytes([b[t + 4], b[t + 5], b[t + 6], b[t + 7]]),
    }
}

/// Encodes an event (time zero), as the kernel would write it (for tests).
pub fn encode_event(e: &InputEvent) -> [u8; EVENT_BYTES] {
    let mut b = [0u8; EVENT_BYTES];
    let t = TIME_BYTES;
    b[t..t + 2].copy_from_slice(&e.kind.to_ne_bytes());
    b[t + 2..t + 4].copy_from_slice(&e.code.to_ne_bytes());
    b[t + 4..t + 8].copy_from_slice(&e.value.to_ne_bytes());
    b
}

/// Reassembles events from reads of any length.
#[derive(Debug, Default, Clone)]
pub struct EvdevDecoder {
    partial: Vec<u8>,
}

impl EvdevDecoder {
    /// Feeds bytes; every completed event goes to `out`.
    pub fn feed(&mut self, bytes: &[u8], mut out: impl FnMut(InputEvent)) {
        self.partial.extend_from_slice(bytes);
        let mut chunks = self.partial.chunks_exact(EVENT_BYTES);
        for c in &mut chunks {
            let mut ev = [0u8; EVENT_BYTES];
            ev.copy_from_slice(c);
            out(parse_event(&ev));
        }
        let rest = chunks.remainder().len();
        let done = self.partial.len() - rest;
        self.partial.drain(..done);
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
enum AxisKind {
    #[default]
    Unseen,
    Rel,
    Abs,
}

/// The device state the events describe, frame by frame.
#[derive(Debug, Clone)]
pub struct EvdevState {
    axes: [i32; 6],
    kind: [AxisKind; 6],
    /// When each relative axis was last reported, ns (caller's clock).
    reported_ns: [u64; 6],
    buttons: u32,
    pending_axes: [Option<(AxisKind, i32)>; 6],
    pending_buttons: u32,
    dropping: bool,
    rel_hold_ns: u64,
}

impl EvdevState {
    /// A device at rest; relative axes hold their last value for `rel_hold_ns`.
    pub fn new(rel_hold_ns: u64) -> EvdevState {
        EvdevState {
            axes: [0; 6],
            kind: [AxisKind::Unseen; 6],
            reported_ns: [0; 6],
            buttons: 0,
            pending_axes: [None; 6],
            pending_buttons: 0,
            dropping: false,
            rel_hold_ns,
        }
    }

    /// Applies one event read at `now_ns`.
    pub fn apply(&mut self, e: &InputEvent, now_ns: u64) {
        match (e.kind, e.code) {
            (EV_SYN, SYN_DROPPED) => {
                self.dropping = true;
                self.pending_axes = [None; 6];
            }
            (EV_SYN, SYN_REPORT) => {
                if self.dropping {
                    // The frame after a drop is incomplete: discard it, resynchronise.
                    self.dropping = false;
                    self.pending_axes = [None; 6];
                    self.pending_buttons = self.buttons;
                    return;
                }
                for k in 0..6 {
                    if let Some((kind, v)) = self.pending_axes[k].take() {
                        self.axes[k] = v;
                        self.kind[k] = kind;
                        self.reported_ns[k] = now_ns;
                    }
                }
                self.buttons = self.pending_buttons;
            }
            _ if self.dropping => {}
            (EV_REL, c) if c < 6 => self.pending_axes[c as usize] = Some((AxisKind::Rel, e.value)),
            (EV_ABS, c) if c < 6 => self.pending_axes[c as usize] = Some((AxisKind::Abs, e.value)),
            (EV_KEY, c) if (BTN_0..BTN_0 + 32).contains(&c) => {
                let bit = 1u32 << (c - BTN_0);
                if e.value != 0 {
                    self.pending_buttons |= bit;
                } else {
                    self.pending_buttons &= !bit;
                }
            }
            _ => {}
        }
    }

    /// The six axes at `now_ns` (tx, ty, tz, rx, ry, rz): absolute axes as last reported,
    /// relative axes zero once not reported for the hold time.
    pub fn axes(&self, now_ns: u64) -> [i32; 6] {
        let mut out = self.axes;
        for (k, v) in out.iter_mut().enumerate() {
            if self.kind[k] == AxisKind::Rel
                && now_ns.saturating_sub(self.reported_ns[k]) > self.rel_hold_ns
            {
                *v = 0;
            }
        }
        out
    }

    /// Buttons held (bit k: `BTN_0 + k`).
    pub fn buttons(&self) -> u32 {
        self.buttons
    }
}

/// Reads raw bytes from an evdev node until it closes, decoding events into `out`.
pub fn read_events(
    mut device: impl Read,
    mut out: impl FnMut(InputEvent) -> bool,
) -> Result<(), LiveError> {
    let mut decoder = EvdevDecoder::default();
    let mut buf = [0u8; 64 * EVENT_BYTES];
    loop {
        let n = match device.read(&mut buf) {
            Ok(0) => return Ok(()),
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(LiveError::Device(format!("evdev: {e}"))),
        };
        let mut go = true;
        decoder.feed(&buf[..n], |e| go &= out(e));
        if !go {
            return Ok(());
        }
    }
}
