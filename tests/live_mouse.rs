//! The input devices of `headsteer mouse`: the spacenavd protocol against a fake spacenavd
//! socket server, evdev parsing on synthetic `struct input_event` bytes, scaling, dead zone and
//! signs, the keyboard mapping, and the config file.

use std::io::Write;
use std::os::unix::net::UnixListener;

use headsteer::mouse::config::{DEFAULT_DEAD_ZONE, DEFAULT_FULL_SCALE};
use headsteer::mouse::evdev::{
    self, BTN_0, EV_ABS, EV_KEY, EV_REL, EV_SYN, EvdevDecoder, EvdevState, InputEvent, SYN_DROPPED,
    SYN_REPORT,
};
use headsteer::mouse::keyboard::{Key, KeyParser, KeyboardState, action};
use headsteer::mouse::spnav::{self, SpnavDecoder, SpnavEvent, SpnavState};
use headsteer::mouse::{AxisMap, DeviceAxis, Mapping, MouseConfig};

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("headsteer-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// spacenavd's wire format written by hand: eight native-endian i32.
fn words(w: [i32; 8]) -> Vec<u8> {
    w.iter().flat_map(|v| v.to_ne_bytes()).collect()
}

#[test]
fn spacenavd_events_decode_from_the_documented_words() {
    let motion = words([0, 10, -20, 30, -40, 50, -60, 8]);
    let press = words([1, 3, 0, 0, 0, 0, 0, 0]);
    let release = words([2, 3, 0, 0, 0, 0, 0, 0]);
    let other = words([5, 1, 2, 3, 4, 5, 6, 7]);
    let mut stream = [motion.clone(), press, release, other].concat();
    // An event split over reads, one byte at a time at the end.
    stream.extend_from_slice(&motion);
    let mut dec = SpnavDecoder::default();
    let mut got = Vec::new();
    let (head, tail) = stream.split_at(stream.len() - 20);
    dec.feed(&head[..45], |e| got.push(e));
    dec.feed(&head[45..], |e| got.push(e));
    for b in tail {
        dec.feed(std::slice::from_ref(b), |e| got.push(e));
    }
    let m = SpnavEvent::Motion { axes: [10, -20, 30, -40, 50, -60], period: 8 };
    assert_eq!(
        got,
        vec![
            m,
            SpnavEvent::Button { index: 3, pressed: true },
            SpnavEvent::Button { index: 3, pressed: false },
            SpnavEvent::Other(5),
            m
        ]
    );
    // The encoder writes the same words.
    assert_eq!(spnav::encode_event(&m).to_vec(), motion);
}

#[test]
fn spacenavd_state_tracks_motion_and_buttons() {
    let mut s = SpnavState::default();
    s.apply(&SpnavEvent::Motion { axes: [1, 2, 3, 4, 5, 6], period: 16 });
    s.apply(&SpnavEvent::Button { index: 0, pressed: true });
    s.apply(&SpnavEvent::Button { index: 1, pressed: true });
    s.apply(&SpnavEvent::Button { index: 0, pressed: false });
    s.apply(&SpnavEvent::Button { index: 40, pressed: true }); // out of range: ignored
    assert_eq!(s.axes, [1, 2, 3, 4, 5, 6]);
    assert_eq!(s.buttons, 0b10);
}

/// A fake spacenavd: listens on a Unix socket, sends the protocol-0 stream in pieces, closes.
#[test]
fn the_client_reads_a_fake_spacenavd_over_its_socket() {
    let dir = temp_dir("spnav-lib");
    let path = dir.join("spnav.sock");
    let _ = std::fs::remove_file(&path);
    let listener = UnixListener::bind(&path).unwrap();
    let events = [
        SpnavEvent::Motion { axes: [0, 0, 350, 0, 0, 0], period: 8 },
        SpnavEvent::Button { index: 1, pressed: true },
        SpnavEvent::Motion { axes: [-175, 20, 0, 0, 300, -10], period: 8 },
    ];
    let server = std::thread::spawn(move || {
        let (mut conn, _) = listener.accept().unwrap();
        let bytes: Vec<u8> = events.iter().flat_map(spnav::encode_event).collect();
        // Odd-sized writes, so events straddle reads.
        for chunk in bytes.chunks(13) {
            conn.write_all(chunk).unwrap();
            conn.flush().unwrap();
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    });
    let stream = spnav::connect(&path).unwrap();
    let mut got = Vec::new();
    spnav::read_events(stream, |e| {
        got.push(e);
        true
    })
    .unwrap();
    server.join().unwrap();
    assert_eq!(got, events.to_vec());
    let mut state = SpnavState::default();
    for e in &got {
        state.apply(e);
    }
    // The default spacenavd map: forward ← tz, left ← −tx, up ← ty, roll ← rz, pitch ← −rx,
    // yaw ← ry; 350 counts full scale, 10 % dead zone.
    let axes = Mapping::spacenavd().apply(&state.axes);
    // tx −175 → y (0.5 − 0.1) / 0.9; ty 20 and rz −10 are inside the dead zone (35 counts).
    let expect = [0.0, (0.5 - 0.1) / 0.9, 0.0, 0.0, 0.0, (300.0 / 350.0 - 0.1) / 0.9];
    for k in 0..6 {
        assert!((axes[k] - expect[k]).abs() < 1e-12, "axis {k}: {} vs {}", axes[k], expect[k]);
    }
    assert_eq!(state.buttons, 0b10);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn connecting_to_no_spacenavd_is_a_one_line_error() {
    let e = spnav::connect(std::path::Path::new("/nonexistent/spnav.sock")).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("spacenavd") && text.contains("--keyboard"), "{text}");
    assert_eq!(text.lines().count(), 1);
}

fn ev(kind: u16, code: u16, value: i32) -> InputEvent {
    InputEvent { kind, code, value }
}

/// `struct input_event` as the kernel writes it on 64-bit Linux, built field by field.
fn input_event_bytes(sec: i64, usec: i64, kind: u16, code: u16, value: i32) -> Vec<u8> {
    let mut b = Vec::new();
    b.extend_from_slice(&sec.to_ne_bytes());
    b.extend_from_slice(&usec.to_ne_bytes());
    b.extend_from_slice(&kind.to_ne_bytes());
    b.extend_from_slice(&code.to_ne_bytes());
    b.extend_from_slice(&value.to_ne_bytes());
    b
}

#[cfg(target_pointer_width = "64")]
#[test]
fn evdev_parses_struct_input_event_bytes() {
    assert_eq!(evdev::EVENT_BYTES, 24);
    let mut bytes = Vec::new();
    bytes.extend(input_event_bytes(1_700_000_000, 123_456, EV_REL, 2, -42));
    bytes.extend(input_event_bytes(1_700_000_000, 123_456, EV_ABS, 5, 350));
    bytes.extend(input_event_bytes(1_700_000_000, 123_456, EV_KEY, BTN_0 + 1, 1));
    bytes.extend(input_event_bytes(1_700_000_000, 123_456, EV_SYN, SYN_REPORT, 0));
    let mut dec = EvdevDecoder::default();
    let mut got = Vec::new();
    // Split in awkward places.
    dec.feed(&bytes[..7], |e| got.push(e));
    dec.feed(&bytes[7..50], |e| got.push(e));
    dec.feed(&bytes[50..], |e| got.push(e));
    assert_eq!(
        got,
        vec![
            ev(EV_REL, 2, -42),
            ev(EV_ABS, 5, 350),
            ev(EV_KEY, BTN_0 + 1, 1),
            ev(EV_SYN, SYN_REPORT, 0)
        ]
    );
    assert_eq!(evdev::encode_event(&got[0]).len(), 24);
    assert_eq!(evdev::parse_event(&evdev::encode_event(&got[1])), got[1]);
}

#[test]
fn evdev_frames_apply_at_syn_report_and_relative_axes_expire() {
    const MS: u64 = 1_000_000;
    let mut s = EvdevState::new(60 * MS);
    s.apply(&ev(EV_REL, 0, 100), 0);
    s.apply(&ev(EV_ABS, 4, -200), 0);
    s.apply(&ev(EV_KEY, BTN_0, 1), 0);
    assert_eq!(s.axes(0), [0; 6], "nothing before SYN_REPORT");
    assert_eq!(s.buttons(), 0);
    s.apply(&ev(EV_SYN, SYN_REPORT, 0), 10 * MS);
    assert_eq!(s.axes(10 * MS), [100, 0, 0, 0, -200, 0]);
    assert_eq!(s.buttons(), 1);
    // The relative axis holds for 60 ms after its report, then reads zero (the kernel sends
    // no zero-valued EV_REL); the absolute one holds.
    assert_eq!(s.axes(70 * MS), [100, 0, 0, 0, -200, 0]);
    assert_eq!(s.axes(71 * MS), [0, 0, 0, 0, -200, 0]);
    // A dropped frame is discarded up to the next report.
    s.apply(&ev(EV_SYN, SYN_DROPPED, 0), 80 * MS);
    s.apply(&ev(EV_ABS, 4, 999), 80 * MS);
    s.apply(&ev(EV_KEY, BTN_0, 0), 80 * MS);
    s.apply(&ev(EV_SYN, SYN_REPORT, 0), 80 * MS);
    assert_eq!(s.axes(80 * MS)[4], -200);
    assert_eq!(s.buttons(), 1);
    s.apply(&ev(EV_ABS, 4, 0), 90 * MS);
    s.apply(&ev(EV_KEY, BTN_0, 0), 90 * MS);
    s.apply(&ev(EV_SYN, SYN_REPORT, 0), 90 * MS);
    assert_eq!(s.axes(90 * MS), [0; 6]);
    assert_eq!(s.buttons(), 0);
}

#[test]
fn scaling_dead_zone_and_signs() {
    let m = AxisMap {
        source: DeviceAxis::Tx,
        sign: 1.0,
        gain: 1.0,
        full_scale: DEFAULT_FULL_SCALE,
        dead_zone: DEFAULT_DEAD_ZONE,
    };
    assert_eq!((DEFAULT_FULL_SCALE, DEFAULT_DEAD_ZONE), (350.0, 0.1));
    // Inside the dead zone (10 % of 350 = 35 counts): zero.
    assert_eq!(m.apply(35.0), 0.0);
    assert_eq!(m.apply(-35.0), 0.0);
    // Just outside: starts from zero, no jump.
    assert!((m.apply(36.0) - (36.0 / 350.0 - 0.1) / 0.9).abs() < 1e-15);
    assert!(m.apply(36.0) < 0.004);
    // Linear to 1 at full scale, then clamped.
    assert!((m.apply(-192.5) + 0.5).abs() < 1e-12);
    assert_eq!(m.apply(350.0), 1.0);
    assert_eq!(m.apply(1e6), 1.0);
    assert_eq!(m.apply(f64::NAN), 0.0);
    let flipped = AxisMap { sign: -1.0, ..m };
    assert!((flipped.apply(-192.5) - 0.5).abs() < 1e-12);
    let half = AxisMap { gain: 0.5, ..m };
    assert_eq!(half.apply(350.0), 0.5);
    let none = Mapping { axes: [AxisMap { source: DeviceAxis::None, ..m }; 6] };
    assert_eq!(none.apply(&[350; 6]), [0.0; 6]);
}

#[test]
fn default_maps_turn_each_device_axis_into_its_head_axis() {
    // Full deflection on one device axis at a time; the head axis it drives and the sign.
    let cases_spnav =
        [(2, 0, 1.0), (0, 1, -1.0), (1, 2, 1.0), (5, 3, 1.0), (3, 4, -1.0), (4, 5, 1.0)];
    let cases_evdev =
        [(1, 0, -1.0), (0, 1, -1.0), (2, 2, -1.0), (4, 3, -1.0), (3, 4, -1.0), (5, 5, -1.0)];
    for (map, cases) in [(Mapping::spacenavd(), cases_spnav), (Mapping::evdev(), cases_evdev)] {
        for (dev, head, sign) in cases {
            let mut raw = [0; 6];
            raw[dev] = 350;
            let mut expect = [0.0; 6];
            expect[head] = sign;
            assert_eq!(map.apply(&raw), expect, "device axis {dev}");
        }
    }
}

#[test]
fn keys_parse_from_terminal_bytes() {
    let mut p = KeyParser::default();
    let mut keys = Vec::new();
    p.feed(b"wW \x1b[A\x1b[B\x1bOC\x1b[D\x03\x04", |k| keys.push(k));
    assert_eq!(
        keys,
        vec![
            Key::Char('w'),
            Key::Char('w'),
            Key::Char(' '),
            Key::Up,
            Key::Down,
            Key::Right,
            Key::Left,
            Key::CtrlC,
            Key::CtrlD
        ]
    );
    // An arrow split across reads; a lone Escape.
    keys.clear();
    p.feed(b"\x1b[", |k| keys.push(k));
    assert!(keys.is_empty());
    p.feed(b"D", |k| keys.push(k));
    p.feed(b"\x1b", |k| keys.push(k));
    assert_eq!(keys, vec![Key::Left, Key::Esc]);
}

#[test]
fn keys_step_their_axes() {
    let mut s = KeyboardState::default();
    let press = |s: &mut KeyboardState, k: Key, n: usize| {
        for _ in 0..n {
            assert!(s.apply(action(k)));
        }
    };
    press(&mut s, Key::Char('w'), 5); // five steps of 0.25: clamped at 1
    press(&mut s, Key::Char('s'), 1);
    press(&mut s, Key::Char('a'), 2);
    press(&mut s, Key::Char('d'), 3);
    press(&mut s, Key::Char('r'), 1);
    press(&mut s, Key::Char('f'), 2);
    press(&mut s, Key::Char('e'), 1);
    press(&mut s, Key::Down, 2);
    press(&mut s, Key::Left, 3);
    assert_eq!(s.axes, [0.75, -0.25, -0.25, 0.25, 0.5, 0.75]);
    press(&mut s, Key::Up, 4);
    press(&mut s, Key::Right, 1);
    press(&mut s, Key::Char('q'), 1);
    assert_eq!(s.axes, [0.75, -0.25, -0.25, 0.0, -0.5, 0.5]);
    press(&mut s, Key::Char('x'), 1); // not mapped
    press(&mut s, Key::Char(' '), 1);
    assert_eq!(s.axes, [0.0; 6]);
    for k in [Key::CtrlC, Key::Esc, Key::CtrlD] {
        assert!(!s.apply(action(k)), "{k:?} quits");
    }
}

#[test]
fn the_config_overrides_defaults_and_refuses_bad_entries() {
    let c = MouseConfig::from_toml_str(
        r#"
        rate_hz = 50
        [spacenavd]
        socket = "/tmp/other.sock"
        dead_zone = 0.2
        yaw = { source = "rz", sign = -1, gain = 0.5 }
        [evdev]
        device = "/dev/input/event7"
        rel_hold_ms = 30
        full_scale = 512
        x = { source = "none" }
        "#,
    )
    .unwrap();
    assert_eq!(c.rate_hz, 50.0);
    assert_eq!(c.spacenavd_socket, std::path::PathBuf::from("/tmp/other.sock"));
    let yaw = c.spacenavd.axes[5];
    assert_eq!((yaw.source, yaw.sign, yaw.gain, yaw.dead_zone), (DeviceAxis::Rz, -1.0, 0.5, 0.2));
    assert_eq!(c.spacenavd.axes[0].dead_zone, 0.2);
    assert_eq!(c.evdev_device, Some(std::path::PathBuf::from("/dev/input/event7")));
    assert_eq!(c.rel_hold_ms, 30.0);
    assert_eq!(c.evdev.axes[0].source, DeviceAxis::None);
    assert_eq!(c.evdev.axes[1].full_scale, 512.0);
    // Defaults without a file.
    let d = MouseConfig::default();
    assert_eq!(d.rate_hz, 100.0);
    assert_eq!(d.spacenavd_socket, std::path::PathBuf::from("/var/run/spnav.sock"));
    assert_eq!(d.spacenavd, Mapping::spacenavd());

    for (text, needle) in [
        ("rate_hz = 5", "rate_hz"),
        ("[spacenavd]\nx = { source = \"tw\" }", "x.source"),
        ("[evdev]\nroll = { sign = 2 }", "roll.sign"),
        ("[evdev]\ndead_zone = 1.0", "dead_zone"),
        ("[spacenavd]\nfull_scale = -3", "full_scale"),
        ("[evdev]\nrel_hold_ms = 0", "rel_hold_ms"),
        ("colour = 3", "colour"),
        ("[spacenavd]\ndevice = \"/dev/input/event3\"", "[spacenavd] has no `device`"),
        ("[spacenavd]\nrel_hold_ms = 30", "[spacenavd] has no `rel_hold_ms`"),
        ("[evdev]\nsocket = \"/tmp/s.sock\"", "[evdev] has no `socket`"),
    ] {
        let e = MouseConfig::from_toml_str(text).unwrap_err().to_string();
        assert!(e.contains(needle), "'{text}': {e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}
