//! `headsteer mouse`: reads a 3D mouse (or the keyboard) and publishes it on
//! `<prefix>/input`.
//!
//! Sources: spacenavd's Unix socket ([`spnav`]), the device's evdev node ([`evdev`]), or the
//! terminal ([`keyboard`]). A reader thread turns the source into events; the main loop applies
//! them, maps the device axes to head axes ([`config::Mapping`]: source axis, sign, gain,
//! full scale, dead zone) and publishes an [`InputSample`] at a fixed rate (100 Hz by default)
//! with an increasing sequence number and a `CLOCK_MONOTONIC` timestamp, also while the
//! device is still, so the controller's watchdog sees the publisher alive. When the source
//! ends or on SIGINT/SIGTERM a last zero sample is sent.

pub mod config;
pub mod evdev;
pub mod keyboard;
pub mod spnav;

use std::io::Read;
use std::os::fd::AsFd;
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

use crate::Command;
use crate::live::clock::monotonic_ns;
use crate::live::{InputSample, LiveError, ipc};

pub use config::{AxisMap, DeviceAxis, Mapping, MouseConfig};

/// Where the input comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// spacenavd's Unix socket.
    Spacenavd(PathBuf),
    /// An evdev node.
    Evdev(PathBuf),
    /// The terminal (standard input; raw mode when it is a terminal).
    Keyboard,
}

/// What [`run`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MouseReport {
    /// Samples published.
    pub published: u64,
}

enum Reading {
    Spnav(spnav::SpnavEvent),
    Evdev(evdev::InputEvent),
    Bytes(Vec<u8>),
    End(Result<(), LiveError>),
}

fn spawn_reader(source: &Source, tx: mpsc::Sender<Reading>) -> Result<(), LiveError> {
    match source {
        Source::Spacenavd(path) => {
            let stream = spnav::connect(path)?;
            std::thread::spawn(move || {
                let mut open = true;
                let r = spnav::read_events(stream, |e| {
                    open = tx.send(Reading::Spnav(e)).is_ok();
                    open
                });
                // spacenavd going away ends the run with an error (our receiver gone: not).
                let r = r.and_then(|()| {
                    if open {
                        Err(LiveError::Device("spacenavd closed the connection".into()))
                    } else {
                        Ok(())
                    }
                });
                let _ = tx.send(Reading::End(r));
            });
        }
        Source::Evdev(path) => {
            let file = std::fs::File::open(path).map_err(|e| {
                LiveError::Device(format!(
                    "evdev: cannot open {} ({e}); is it readable by you and not grabbed by spacenavd?",
                    path.display()
                ))
            })?;
            std::thread::spawn(move || {
                let r = evdev::read_events(file, |e| tx.send(Reading::Evdev(e)).is_ok());
                let _ = tx.send(Reading::End(r));
            });
        }
        Source::Keyboard => {
            std::thread::spawn(move || {
                let mut stdin = std::io::stdin();
                let mut buf = [0u8; 256];
                let r = loop {
                    match stdin.read(&mut buf) {
                        Ok(0) => break Ok(()),
                        Ok(n) => {
                            if tx.send(Reading::Bytes(buf[..n].to_vec())).is_err() {
                                break Ok(());
                            }
                        }
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                        Err(e) => break Err(LiveError::Device(format!("keyboard: {e}"))),
                    }
                };
                let _ = tx.send(Reading::End(r));
            });
        }
    }
    Ok(())
}

/// Puts the terminal into a key-at-a-time mode without echo while it lives (no line
/// buffering, Ctrl-C arrives as a key); restores it on drop.
struct RawTerminal {
    saved: Option<rustix::termios::Termios>,
}

impl RawTerminal {
    fn new() -> RawTerminal {
        use rustix::termios::{
            InputModes, LocalModes, OptionalActions, SpecialCodeIndex, isatty, tcgetattr, tcsetattr,
        };
        let stdin = std::io::stdin();
        let fd = stdin.as_fd();
        if !isatty(fd) {
            return RawTerminal { saved: None };
        }
        let Ok(saved) = tcgetattr(fd) else { return RawTerminal { saved: None } };
        let mut t = saved.clone();
        t.local_modes.remove(LocalModes::ICANON | LocalModes::ECHO | LocalModes::ISIG);
        t.input_modes.remove(InputModes::IXON | InputModes::ICRNL);
        t.special_codes[SpecialCodeIndex::VMIN] = 1;
        t.special_codes[SpecialCodeIndex::VTIME] = 0;
        match tcsetattr(fd, OptionalActions::Now, &t) {
            Ok(()) => RawTerminal { saved: Some(saved) },
            Err(_) => RawTerminal { saved: None },
        }
    }
}

impl Drop for RawTerminal {
    fn drop(&mut self) {
        if let Some(t) = &self.saved {
            let stdin = std::io::stdin();
            let _ =
                rustix::termios::tcsetattr(stdin.as_fd(), rustix::termios::OptionalActions::Now, t);
        }
    }
}

/// The device state of one source, mapped to head axes.
enum DeviceState {
    Spnav(spnav::SpnavState, Mapping),
    Evdev(evdev::EvdevState, Mapping),
    Keyboard(keyboard::KeyParser, keyboard::KeyboardState),
}

impl DeviceState {
    /// Applies a reading; false to quit.
    fn apply(&mut self, r: Reading, now_ns: u64) -> bool {
        match (self, r) {
            (DeviceState::Spnav(s, _), Reading::Spnav(e)) => s.apply(&e),
            (DeviceState::Evdev(s, _), Reading::Evdev(e)) => s.apply(&e, now_ns),
            (DeviceState::Keyboard(p, s), Reading::Bytes(b)) => {
                let mut go = true;
                p.feed(&b, |k| go &= s.apply(keyboard::action(k)));
                return go;
            }
            _ => {}
        }
        true
    }

    fn command(&self, now_ns: u64) -> Command {
        match self {
            DeviceState::Spnav(s, m) => Command { axes: m.apply(&s.axes), buttons: s.buttons },
            DeviceState::Evdev(s, m) => {
                Command { axes: m.apply(&s.axes(now_ns)), buttons: s.buttons() }
            }
            DeviceState::Keyboard(_, s) => Command::new(s.axes),
        }
    }
}

/// What [`run`] tells its caller while it publishes.
pub trait MouseEvents {
    /// The source and the service are open: publishing starts.
    fn ready(&mut self);
    /// A new command (for a status line).
    fn changed(&mut self, command: &Command);
    /// The number of subscribers to `<prefix>/input` went from zero to some (`n > 0`) or back
    /// to zero (`n == 0`; also at the start when nobody listens): with no subscriber, nothing
    /// steers.
    fn listeners(&mut self, n: usize);
}

/// How often the subscriber count is looked at (ns).
const LISTENER_CHECK_NS: u64 = 500_000_000;

/// Reads `source` and publishes it on `<prefix>/input` at `config.rate_hz` until the source
/// ends, a quit key, or SIGINT/SIGTERM, telling `events` what happens.
pub fn run(
    source: &Source,
    config: &MouseConfig,
    prefix: &str,
    events: &mut impl MouseEvents,
) -> Result<MouseReport, LiveError> {
    ipc::check_prefix(prefix)?;
    ipc::remove_dead_nodes()?;
    let node = ipc::node("headsteer-mouse")?;
    let publisher = ipc::input_publisher(&node, prefix)?;
    let service = ipc::input_service_port(&node, prefix)?;
    let (tx, rx) = mpsc::channel();
    let _terminal = match source {
        Source::Keyboard => Some(RawTerminal::new()),
        _ => None,
    };
    spawn_reader(source, tx)?;
    let mut device = match source {
        Source::Spacenavd(_) => DeviceState::Spnav(spnav::SpnavState::default(), config.spacenavd),
        Source::Evdev(_) => DeviceState::Evdev(
            evdev::EvdevState::new((config.rel_hold_ms * 1e6) as u64),
            config.evdev,
        ),
        Source::Keyboard => DeviceState::Keyboard(
            keyboard::KeyParser::default(),
            keyboard::KeyboardState::default(),
        ),
    };
    events.ready();
    let period = (1e9 / config.rate_hz).round() as u64;
    let mut next = monotonic_ns();
    let mut sequence = 0u64;
    let mut last = Command::ZERO;
    events.changed(&last);
    // `None`: not looked at yet; then whether anybody listened at the last look.
    let mut listened: Option<bool> = None;
    let mut next_check = next;
    let mut end: Result<(), LiveError> = Ok(());
    loop {
        let now = monotonic_ns();
        if now >= next_check {
            let n = ipc::subscribers(&service);
            if listened != Some(n > 0) {
                events.listeners(n);
                listened = Some(n > 0);
            }
            next_check = now + LISTENER_CHECK_NS;
        }
        if now >= next {
            let cmd = device.command(now);
            if cmd != last {
                events.changed(&cmd);
                last = cmd;
            }
            sequence += 1;
            ipc::send(&publisher, InputSample::new(&cmd, sequence, monotonic_ns()))?;
            // The next deadline on the grid; after a stall, the next one ahead.
            next += period;
            if next <= now {
                next = now + period;
            }
        }
        if ipc::termination_requested(&node) {
            break;
        }
        let wait = next.saturating_sub(monotonic_ns()).min(10_000_000);
        match rx.recv_timeout(Duration::from_nanos(wait)) {
            Ok(Reading::End(r)) => {
                end = r;
                break;
            }
            Ok(r) => {
                if !device.apply(r, monotonic_ns()) {
                    break;
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    // A last zero: the head stops at once rather than after the watchdog time.
    sequence += 1;
    ipc::send(&publisher, InputSample::new(&Command::ZERO, sequence, monotonic_ns()))?;
    events.changed(&Command::ZERO);
    end.map(|()| MouseReport { published: sequence })
}
