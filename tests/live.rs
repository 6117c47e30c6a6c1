//! `headsteer live` with real processes over iceoryx2: the keyboard steers it, killing the
//! publisher trips the watchdog and a new one resumes, Ctrl-C and SIGTERM leave a report and
//! a complete MCAP log that `headsteer replay` reproduces, a fake spacenavd and an evdev FIFO
//! drive `headsteer mouse`, and the Rapier world runs live.

mod live_support;

use std::io::Write;
use std::os::unix::net::UnixListener;
use std::process::Command;
use std::time::Duration;

use headsteer::live::{health, phase};
use headsteer::log::LogFile;
use headsteer::mouse::evdev::{self, EV_ABS, EV_SYN, InputEvent, SYN_REPORT};
use headsteer::mouse::spnav::{self, SpnavEvent};
use live_support::*;

const S: Duration = Duration::from_secs(1);

#[test]
fn the_keyboard_steers_live_and_the_log_replays_bit_for_bit() {
    let p = prefix("keys");
    let dir = temp_dir("live-keys");
    let log = dir.join("live.mcap");
    let live = spawn_live(&p, &["--duration", "5", "--json", "--log", log.to_str().unwrap()]);
    let mut watch = StateWatch::new(&p);
    let first = watch.until("the first state", 20 * S, |_| true);
    assert!(watchdog(&first), "no input yet: the watchdog holds the command at zero");

    let mut keys = Keyboard::spawn(&p);
    keys.press(b"ww\x1b[D\x1b[D"); // forward 0.5, turn left 0.5
    let steering = watch.until("the keys' command", 10 * S, |s| {
        fresh(s) && s.command[0] == 0.5 && s.command[5] == 0.5
    });
    let later = watch.until("the head to move", 10 * S, |s| s.tick > steering.tick + 200);
    // The head went forward and turned left (1 s of 0.05 m/s and 0.25 rad/s, less the lag).
    assert!(later.head.position[0] > steering.head.position[0] + 0.005, "{later:?}");
    assert!(head_yaw(&later) > head_yaw(&steering) + 0.05, "{later:?}");
    let out = keys.close();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    let r = report(&wait_output(live, 30 * S));
    assert_eq!(r["stopped_by"], "duration");
    assert_eq!(r["ticks"], 1000);
    assert!(r["inputs_accepted"].as_u64().unwrap() > 50);
    assert_eq!(r["inputs_refused"], 0);
    assert_eq!(r["controller_failures"], 0);

    // The log holds the commands the controller used: zeros before the keys, the keys' after.
    let file = LogFile::read(&log).unwrap();
    assert_eq!(file.raw.len(), 1000);
    let used: Vec<[f64; 6]> = file.raw.iter().map(|m| m.command().axes).collect();
    assert_eq!(used[0], [0.0; 6]);
    assert!(used.contains(&[0.5, 0.0, 0.0, 0.0, 0.0, 0.5]));
    let replay = Command::new(BIN).arg("replay").arg(&log).output().unwrap();
    let text = String::from_utf8_lossy(&replay.stdout);
    assert!(replay.status.success(), "{}", String::from_utf8_lossy(&replay.stderr));
    assert!(text.contains("replay OK") && text.contains("1000 ticks"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn killing_the_publisher_trips_the_watchdog_and_a_new_one_resumes() {
    let p = prefix("watchdog");
    let live = spawn_live(&p, &["--json"]);
    let mut watch = StateWatch::new(&p);
    let start = watch.until("the first state", 20 * S, |_| true);

    let mut keys = Keyboard::spawn(&p);
    keys.press(b"\x1b[D"); // turn left 0.25
    let before = watch.until("steering", 10 * S, |s| fresh(s) && s.command[5] == 0.25);
    watch.until("the head to turn", 10 * S, |s| s.tick > before.tick + 100);
    let steering: Vec<_> = watch.seen.iter().filter(|s| s.tick >= before.tick).collect();
    assert!(steering.iter().all(|s| fresh(s)), "no trip while the publisher runs");
    keys.kill(); // SIGKILL: no goodbye sample

    let tripped = watch.until("the watchdog", 10 * S, watchdog);
    assert_eq!(tripped.command, [0.0; 6], "the command is zero under the watchdog");
    assert_eq!(tripped.counters.watchdog_trips, 1);
    // The last fresh tick came at most the watchdog time (plus a tick) before the trip.
    let last_fresh = watch.seen.iter().rev().find(|s| fresh(s)).unwrap().time;
    assert!(tripped.time - last_fresh <= 0.1 + 0.005 + 1e-9, "{last_fresh} -> {}", tripped.time);
    // The head comes to rest smoothly: the filtered command decays without jumps, then the
    // head no longer turns; the robot keeps standing where it was.
    let after = watch.until("the head at rest", 20 * S, |s| s.tick > tripped.tick + 400);
    let window: Vec<_> = watch.seen.iter().filter(|s| s.tick >= tripped.tick).collect();
    for w in window.windows(2) {
        let steps = (w[1].tick - w[0].tick) as f64;
        let d = (w[1].filtered[5] - w[0].filtered[5]).abs();
        // The quintic's steepest slope: 1.875 / D per second of a unit step (D = 5/6 s).
        let limit = 0.25 * 1.875 / (5.0 / 6.0) * 0.005 * 1.01 * steps;
        assert!(d <= limit, "filtered yaw jumped by {d} at tick {}", w[1].tick);
    }
    let rest: Vec<_> = watch.seen.iter().filter(|s| s.tick + 80 >= after.tick).collect();
    let turn = (head_yaw(rest.last().unwrap()) - head_yaw(rest[0])).abs();
    assert!(turn < 2e-3, "the head still turns: {turn} rad in the last 0.4 s");
    assert!(after.filtered[5].abs() < 0.01);
    assert!((after.com[2] - start.com[2]).abs() < 0.01, "the robot keeps standing");
    assert_eq!(after.failures, 0);
    assert!(watchdog(&after));

    // A new publisher (its sequence starts again at 1) steers again.
    let mut keys = Keyboard::spawn(&p);
    keys.press(b"\x1b[D\x1b[D");
    let resumed = watch.until("steering again", 10 * S, |s| fresh(s) && s.command[5] == 0.5);
    let later = watch.until("the head to turn again", 10 * S, |s| s.tick > resumed.tick + 200);
    assert!(head_yaw(&later) > head_yaw(&resumed) + 0.05);
    keys.kill();
    watch.until("the second trip", 10 * S, |s| s.counters.watchdog_trips == 2);

    signal(&live, "TERM");
    let r = report(&wait_output(live, 30 * S));
    assert_eq!(r["stopped_by"], "signal");
    assert_eq!(r["watchdog_trips"], 2);
    assert_eq!(r["inputs_refused"], 0);
}

#[test]
fn ctrl_c_and_sigterm_stop_live_with_a_report_and_a_complete_log() {
    for sig in ["INT", "TERM"] {
        let p = prefix(&format!("sig{sig}"));
        let dir = temp_dir(&format!("live-sig{sig}"));
        let log = dir.join("live.mcap");
        let live = spawn_live(&p, &["--json", "--log", log.to_str().unwrap()]);
        let mut watch = StateWatch::new(&p);
        watch.until("some ticks", 20 * S, |s| s.tick >= 50);
        signal(&live, sig);
        let out = wait_output(live, 30 * S);
        let r = report(&out);
        assert_eq!(r["stopped_by"], "signal", "SIG{sig}");
        let ticks = r["ticks"].as_u64().unwrap();
        assert!(ticks >= 50);
        for key in ["late_ticks", "worst_lateness_ms", "missed_deadlines", "worst_tick_ms"] {
            assert!(r[key].is_number(), "{key} in {r}");
        }
        // The log is complete (summary and index written) and replays.
        let file = LogFile::read(&log).unwrap();
        assert_eq!(file.raw.len() as u64, ticks);
        let replay = Command::new(BIN).arg("replay").arg(&log).output().unwrap();
        assert!(replay.status.success(), "SIG{sig}: {}", String::from_utf8_lossy(&replay.stderr));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The user's story with a 3D mouse: a (fake) spacenavd → `headsteer mouse` → `headsteer
/// live`. The fake daemon speaks protocol 0 on a Unix socket: pushing the puck away from the
/// user (tz) is forward, twisting it (ry) turns.
#[test]
fn a_spacenavd_mouse_steers_live() {
    let p = prefix("spnav");
    let dir = temp_dir("live-spnav");
    let sock = dir.join("spnav.sock");
    let _ = std::fs::remove_file(&sock);
    let listener = UnixListener::bind(&sock).unwrap();
    let live = spawn_live(&p, &["--json"]);
    let mut watch = StateWatch::new(&p);
    watch.until("the first state", 20 * S, |_| true);

    let mouse = Command::new(BIN)
        .args(["mouse", "--prefix", &p, "--spacenavd", sock.to_str().unwrap()])
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let (mut conn, _) = listener.accept().unwrap();
    // Half deflection forward (tz 192.5 → (0.55 − 0.1)/0.9 = 0.5) and full twist left.
    let motion = SpnavEvent::Motion { axes: [0, 0, 193, 0, 350, 0], period: 8 };
    conn.write_all(&spnav::encode_event(&motion)).unwrap();
    conn.write_all(&spnav::encode_event(&SpnavEvent::Button { index: 0, pressed: true })).unwrap();
    let s = watch.until("the mouse's command", 10 * S, |s| fresh(s) && s.command[5] == 1.0);
    let x = (193.0 / 350.0 - 0.1) / 0.9;
    assert!((s.command[0] - x).abs() < 1e-12, "{:?}", s.command);
    assert_eq!(s.command[1..5], [0.0; 4]);
    // spacenavd goes away: the mouse process exits with a one-line error after a zero sample.
    drop(conn);
    let out = wait_output(mouse, 10 * S);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.trim().lines().last().unwrap().contains("spacenavd closed the connection"),
        "{err}"
    );
    let stopped = watch.until("the zero sample", 10 * S, |s| fresh(s) && s.command == [0.0; 6]);
    assert!(stopped.counters.accepted > 1);
    signal(&live, "TERM");
    report(&wait_output(live, 30 * S));
    let _ = std::fs::remove_dir_all(&dir);
}

/// An evdev node is a character device; a FIFO carries the same `struct input_event` bytes.
#[test]
fn an_evdev_node_is_read_and_published() {
    let p = prefix("evdev");
    let dir = temp_dir("live-evdev");
    let fifo = dir.join("event0");
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let live = spawn_live(&p, &["--json"]);
    let mut watch = StateWatch::new(&p);
    watch.until("the first state", 20 * S, |_| true);
    let mouse = Command::new(BIN)
        .args(["mouse", "--prefix", &p, "--evdev", fifo.to_str().unwrap()])
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut dev = std::fs::OpenOptions::new().write(true).open(&fifo).unwrap();
    // The device frame: y towards the user, so −350 on ABS_Y is a full push forward; ABS_RZ
    // +350 twists clockwise seen from above: yaw to the right (−1).
    for e in [
        InputEvent { kind: EV_ABS, code: 1, value: -350 },
        InputEvent { kind: EV_ABS, code: 5, value: 350 },
        InputEvent { kind: EV_SYN, code: SYN_REPORT, value: 0 },
    ] {
        dev.write_all(&evdev::encode_event(&e)).unwrap();
    }
    dev.flush().unwrap();
    let s = watch.until("the device's command", 10 * S, |s| fresh(s) && s.command[0] == 1.0);
    assert_eq!(s.command, [1.0, 0.0, 0.0, 0.0, 0.0, -1.0]);
    drop(dev);
    let out = wait_output(mouse, 10 * S);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    signal(&live, "TERM");
    report(&wait_output(live, 30 * S));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn live_runs_the_rapier_world() {
    let p = prefix("rapier");
    let live = spawn_live(&p, &["--world", "rapier", "--duration", "1.5", "--json"]);
    let mut watch = StateWatch::new(&p);
    let s = watch.until("a measured CoP", 60 * S, |s| s.health & health::COP_MEASURED != 0);
    assert!(s.cop.iter().all(|c| c.is_finite()));
    // The CoP lies under the robot, near its CoM's ground projection.
    assert!(((s.cop[0] - s.com[0]).powi(2) + (s.cop[1] - s.com[1]).powi(2)).sqrt() < 0.05);
    assert_eq!(s.phase, phase::STEERING);
    let r = report(&wait_output(live, 120 * S));
    assert_eq!(r["world"], "rapier");
    assert_eq!(r["ticks"], 300);
    assert_eq!(r["fell"], false);
}

#[test]
fn bad_arguments_fail_with_one_line() {
    let dir = temp_dir("live-bad");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[spacenavd]\nx = { sign = 3 }\n").unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["live", "--duration=-1"], "duration"),
        (&["live", "--prefix", ""], "service prefix"),
        (&["mouse", "--keyboard", "--prefix", "a b"], "service prefix"),
        (&["mouse", "--spacenavd", "/nonexistent/spnav.sock"], "cannot connect"),
        (&["mouse", "--config", bad.to_str().unwrap()], "x.sign"),
        (&["mouse", "--evdev", "/nonexistent/event0"], "cannot open"),
    ];
    for (args, needle) in cases {
        let out = Command::new(BIN).args(args).output().unwrap();
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: one line: {err}");
        assert!(err.starts_with("headsteer: ") && err.contains(needle), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_second_controller_on_one_prefix_is_refused_naming_the_first() {
    let p = prefix("second");
    let dir = temp_dir("live-second");
    let first = spawn_live(&p, &["--json"]);
    let mut watch = StateWatch::new(&p);
    watch.until("the first controller's state", 20 * S, |_| true);

    // The second: refused at once with one line naming the first's process; its log is not
    // even created.
    let log = dir.join("second.mcap");
    let second = spawn_live(&p, &["--duration", "5", "--log", log.to_str().unwrap()]);
    let out = wait_output(second, 20 * S);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(err.contains(&format!("pid {}", first.id())), "names the first: {err}");
    assert!(err.contains(&format!("{p}/state")) && err.contains("--prefix"), "{err}");
    assert!(!log.exists());
    // The first kept running meanwhile.
    let before = watch.until("a state after the refusal", 10 * S, |_| true).tick;
    watch.until("the first to go on", 10 * S, |s| s.tick > before + 20);

    // Another prefix is free.
    let other = spawn_live(&format!("{p}-b"), &["--duration", "0.2", "--json"]);
    assert_eq!(report(&wait_output(other, 30 * S))["ticks"], 40);

    // A first controller killed without cleaning up blocks nothing: its node is dead.
    let mut first = first;
    first.kill().unwrap();
    first.wait().unwrap();
    let third = spawn_live(&p, &["--duration", "0.2", "--json"]);
    assert_eq!(report(&wait_output(third, 30 * S))["ticks"], 40);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_keyboard_warns_when_no_controller_listens() {
    let p = prefix("nolisten");
    let keys = Keyboard::spawn(&p);
    std::thread::sleep(Duration::from_millis(700));
    let out = keys.close();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("warning: nothing subscribes to {p}/input"))
            && err.contains("headsteer live"),
        "{err}"
    );

    // With a controller listening: no warning, the subscriber is announced.
    let live = spawn_live(&p, &["--duration", "30", "--json"]);
    let mut watch = StateWatch::new(&p);
    watch.until("the controller's state", 20 * S, |_| true);
    let keys = Keyboard::spawn(&p);
    std::thread::sleep(Duration::from_millis(300));
    let out = keys.close();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("warning"), "{err}");
    assert!(err.contains(&format!("1 subscriber listening on {p}/input")), "{err}");
    signal(&live, "TERM");
    assert_eq!(report(&wait_output(live, 30 * S))["stopped_by"], "signal");
}
