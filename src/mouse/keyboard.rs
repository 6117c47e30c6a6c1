//! The keyboard fallback: a terminal steers like a 6D mouse.
//!
//! A terminal reports key presses, not releases, so each press moves its axis one step
//! (0.25) and the axis stays there (holding a key repeats it); the opposite key steps back;
//! Space centres every axis.
//!
//! | keys | axis |
//! |---|---|
//! | `W` / `S` | forward / back (x) |
//! | `A` / `D` | left / right (y) |
//! | `R` / `F` | up / down (z) |
//! | `←` / `→` | turn left / right (yaw) |
//! | `↑` / `↓` | look up / down (pitch) |
//! | `Q` / `E` | tilt left / right (roll) |
//! | Space | all axes to zero |
//! | Ctrl-C, Esc, Ctrl-D | quit |

/// One step of an axis per key press.
pub const STEP: f64 = 0.25;

/// The help text.
pub const HELP: &str = "keys: W/S forward/back, A/D left/right, R/F up/down, arrows left/right turn, \
arrows up/down look up/down, Q/E tilt; each press steps 0.25, Space stops, Ctrl-C or Esc quits";

/// A key as the terminal sends it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    /// A printable character (lower-cased).
    Char(char),
    /// Arrow up.
    Up,
    /// Arrow down.
    Down,
    /// Arrow left.
    Left,
    /// Arrow right.
    Right,
    /// Escape on its own.
    Esc,
    /// Ctrl-C.
    CtrlC,
    /// Ctrl-D.
    CtrlD,
}

/// What a key does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KeyAction {
    /// Step axis `axis` (index in [`crate::AXES`]) by `delta`.
    Step {
        /// The axis.
        axis: usize,
        /// The step.
        delta: f64,
    },
    /// All axes to zero.
    Stop,
    /// Quit.
    Quit,
    /// Nothing.
    Ignore,
}

/// What `key` does.
pub fn action(key: Key) -> KeyAction {
    let step = |axis, sign: f64| KeyAction::Step { axis, delta: sign * STEP };
    match key {
        Key::Char('w') => step(0, 1.0),
        Key::Char('s') => step(0, -1.0),
        Key::Char('a') => step(1, 1.0),
        Key::Char('d') => step(1, -1.0),
        Key::Char('r') => step(2, 1.0),
        Key::Char('f') => step(2, -1.0),
        // Roll about the forward axis: positive lowers the right side (tilt right).
        Key::Char('q') => step(3, -1.0),
        Key::Char('e') => step(3, 1.0),
        // Pitch: positive is nose down.
        Key::Up => step(4, -1.0),
        Key::Down => step(4, 1.0),
        // Yaw: positive is to the left.
        Key::Left => step(5, 1.0),
        Key::Right => step(5, -1.0),
        Key::Char(' ') => KeyAction::Stop,
        Key::Esc | Key::CtrlC | Key::CtrlD => KeyAction::Quit,
        Key::Char(_) => KeyAction::Ignore,
    }
}

/// Splits terminal input into keys. Arrows come as `ESC [ A..D` (or `ESC O A..D` in
/// application mode); an `ESC` that ends a read on its own is the Escape key.
#[derive(Debug, Default, Clone)]
pub struct KeyParser {
    pending: Vec<u8>,
}

impl KeyParser {
    /// Feeds one read's bytes; keys go to `out`.
    pub fn feed(&mut self, bytes: &[u8], mut out: impl FnMut(Key)) {
        self.pending.extend_from_slice(bytes);
        let mut i = 0;
        let p = &self.pending;
        while i < p.len() {
            let b = p[i];
            match b {
                0x1b => {
                    if i + 1 >= p.len() {
                        out(Key::Esc);
                        i += 1;
                    } else if p[i + 1] == b'[' || p[i + 1] == b'O' {
                        if i + 2 >= p.len() {
                            break; // the rest of the sequence comes with the next read
                        }
                        match p[i + 2] {
                            b'A' => out(Key::Up),
                            b'B' => out(Key::Down),
                            b'C' => out(Key::Right),
                            b'D' => out(Key::Left),
                            _ => {}
                        }
                        i += 3;
                    } else {
                        out(Key::Esc);
                        i += 1;
                    }
                }
                0x03 => {
                    out(Key::CtrlC);
                    i += 1;
                }
                0x04 => {
                    out(Key::CtrlD);
                    i += 1;
                }
                b if b.is_ascii_graphic() || b == b' ' => {
                    out(Key::Char(b.to_ascii_lowercase() as char));
                    i += 1;
                }
                _ => i += 1,
            }
        }
        self.pending.drain(..i);
    }
}

/// The axes the keys have set.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
pub struct KeyboardState {
    /// x, y, z, roll, pitch, yaw in [−1, 1].
    pub axes: [f64; 6],
}

impl KeyboardState {
    /// Applies an action; returns false for [`KeyAction::Quit`].
    pub fn apply(&mut self, a: KeyAction) -> bool {
        match a {
            KeyAction::Step { axis, delta } => {
                // Round to the step grid so repeated presses land exactly on ±1 and 0.
                let v = ((self.axes[axis] + delta) / STEP).round() * STEP;
                self.axes[axis] = v.clamp(-1.0, 1.0);
            }
            KeyAction::Stop => self.axes = [0.0; 6],
            KeyAction::Quit => return false,
            KeyAction::Ignore => {}
        }
        true
    }

    /// One status line.
    pub fn status(&self) -> String {
        let a = self.axes;
        format!(
            "x {:+.2}  y {:+.2}  z {:+.2}  roll {:+.2}  pitch {:+.2}  yaw {:+.2}",
            a[0], a[1], a[2], a[3], a[4], a[5]
        )
    }
}
