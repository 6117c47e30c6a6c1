//! Helpers of the process tests of `headsteer live` and `headsteer mouse`: spawning the
//! processes on a private service prefix, and watching `<prefix>/state` from the test.
#![allow(dead_code)]

use std::io::Write;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::time::{Duration, Instant};

use headsteer::live::ipc::{self, StateSubscriber};
use headsteer::live::{StateSample, health};

pub const BIN: &str = env!("CARGO_BIN_EXE_headsteer");

/// A service prefix of this test alone.
pub fn prefix(tag: &str) -> String {
    format!("hs-test-{tag}-{}", std::process::id())
}

pub fn temp_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("headsteer-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `headsteer live --prefix <prefix> --no-foxglove <args>`, stdout and stderr captured (the
/// servers have tests of their own, tests/web.rs: here no ports are taken).
pub fn spawn_live(prefix: &str, args: &[&str]) -> Child {
    Command::new(BIN)
        .args(["live", "--prefix", prefix, "--no-foxglove"])
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// `headsteer mouse --keyboard --prefix <prefix>`, keys written to its standard input.
pub struct Keyboard {
    pub child: Child,
    stdin: Option<ChildStdin>,
}

impl Keyboard {
    pub fn spawn(prefix: &str) -> Keyboard {
        let mut child = Command::new(BIN)
            .args(["mouse", "--keyboard", "--prefix", prefix])
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let stdin = child.stdin.take();
        Keyboard { child, stdin }
    }

    pub fn press(&mut self, keys: &[u8]) {
        let s = self.stdin.as_mut().expect("stdin open");
        s.write_all(keys).unwrap();
        s.flush().unwrap();
    }

    /// Closes its standard input: it sends a last zero sample and exits.
    pub fn close(mut self) -> std::process::Output {
        self.stdin.take();
        self.child.wait_with_output().unwrap()
    }

    /// SIGKILL: gone without a word.
    pub fn kill(mut self) {
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }
}

/// Sends a signal by name (`INT`, `TERM`, `KILL`) with kill(1).
pub fn signal(child: &Child, sig: &str) {
    let ok =
        Command::new("kill").args(["-s", sig, &child.id().to_string()]).status().unwrap().success();
    assert!(ok, "kill -s {sig}");
}

/// Watches `<prefix>/state` from the test process.
pub struct StateWatch {
    // The node owns the subscriber's resources: keep it alive with the subscriber.
    _node: iceoryx2::node::Node<iceoryx2::service::ipc::Service>,
    sub: StateSubscriber,
    pub seen: Vec<StateSample>,
}

impl StateWatch {
    pub fn new(prefix: &str) -> StateWatch {
        let node = ipc::node("headsteer-test-watch").unwrap();
        let sub = ipc::state_subscriber(&node, prefix).unwrap();
        StateWatch { _node: node, sub, seen: Vec::new() }
    }

    /// Collects states until `pred` holds for one (returned) or `timeout` passes (panics).
    pub fn until(
        &mut self,
        what: &str,
        timeout: Duration,
        mut pred: impl FnMut(&StateSample) -> bool,
    ) -> StateSample {
        let t0 = Instant::now();
        loop {
            let mut hit = None;
            ipc::drain(&self.sub, |s| {
                self.seen.push(*s);
                if hit.is_none() && pred(s) {
                    hit = Some(*s);
                }
            })
            .unwrap();
            if let Some(s) = hit {
                return s;
            }
            assert!(
                t0.elapsed() < timeout,
                "timed out waiting for {what}; last state: {:?}",
                self.seen.last()
            );
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Collects states for `d`.
    pub fn for_a_while(&mut self, d: Duration) -> &[StateSample] {
        let start = self.seen.len();
        let t0 = Instant::now();
        while t0.elapsed() < d {
            ipc::drain(&self.sub, |s| self.seen.push(*s)).unwrap();
            std::thread::sleep(Duration::from_millis(2));
        }
        &self.seen[start..]
    }
}

pub fn fresh(s: &StateSample) -> bool {
    s.health & health::INPUT_FRESH != 0
}

pub fn watchdog(s: &StateSample) -> bool {
    s.health & health::WATCHDOG != 0
}

/// Head yaw from its quaternion (x, y, z, w), rad.
pub fn head_yaw(s: &StateSample) -> f64 {
    let [x, y, z, w] = s.head.orientation;
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}

/// Waits for a child with a deadline; kills it past the deadline (and panics).
pub fn wait_output(mut child: Child, timeout: Duration) -> std::process::Output {
    let t0 = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if t0.elapsed() > timeout {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!(
                "process did not exit in {timeout:?}; stderr: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The JSON report `headsteer live --json` prints (the last line of its standard output).
pub fn report(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "live failed: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(text.trim().lines().last().unwrap_or(""))
        .unwrap_or_else(|e| panic!("not one JSON object ({e}): {text}"))
}
