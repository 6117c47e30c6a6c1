//! Input validation and the watchdog (`headsteer::live::guard`), deterministically: the tests
//! pass the receiver's time.

use headsteer::live::{GuardSettings, InputGuard, InputSample, Refusal};
use headsteer::{Command, Config, Controller};

const MS: u64 = 1_000_000;
const T0: u64 = 50_000 * MS;

fn sample(axes: [f64; 6], sequence: u64, timestamp_ns: u64) -> InputSample {
    InputSample::new(&Command::new(axes), sequence, timestamp_ns)
}

fn guard() -> InputGuard {
    InputGuard::new(GuardSettings::default())
}

#[test]
fn valid_samples_become_the_command() {
    let mut g = guard();
    assert_eq!(g.command(T0), Command::ZERO, "nothing seen yet");
    assert!(!g.is_fresh());
    let a = [0.5, -0.5, 0.25, 0.0, 1.0, -1.0];
    g.offer(&sample(a, 1, T0), T0).unwrap();
    assert_eq!(g.command(T0).axes, a);
    assert!(g.is_fresh());
    // Held between samples while fresh.
    assert_eq!(g.command(T0 + 99 * MS).axes, a);
    assert_eq!(g.counters().accepted, 1);
    assert_eq!(g.counters().last_sequence, 1);
}

#[test]
fn bad_values_are_refused_and_counted_and_change_nothing() {
    let mut g = guard();
    let good = [0.1, 0.0, 0.0, 0.0, 0.0, 0.2];
    g.offer(&sample(good, 10, T0), T0).unwrap();
    let cases: [([f64; 6], Refusal); 6] = [
        ([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0], Refusal::NonFinite),
        ([0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0], Refusal::NonFinite),
        ([0.0, 0.0, f64::NEG_INFINITY, 0.0, 0.0, 0.0], Refusal::NonFinite),
        ([0.0, 0.0, 0.0, 1.5, 0.0, 0.0], Refusal::OutOfRange),
        ([0.0, 0.0, 0.0, 0.0, -1.0 - 1e-6, 0.0], Refusal::OutOfRange),
        ([0.0, 0.0, 0.0, 0.0, 0.0, 1e300], Refusal::OutOfRange),
    ];
    for (k, (axes, why)) in cases.iter().enumerate() {
        let t = T0 + k as u64 * MS;
        assert_eq!(g.offer(&sample(*axes, 11 + k as u64, t), t), Err(*why), "case {k}");
        assert_eq!(g.command(t).axes, good, "case {k}: the last good command stays");
    }
    let c = g.counters();
    assert_eq!((c.refused_non_finite, c.refused_out_of_range, c.accepted), (3, 3, 1));
    // The sequence number of a refused sample was not taken: 11 is still fresh.
    g.offer(&sample([0.0; 6], 11, T0 + 10 * MS), T0 + 10 * MS).unwrap();
}

#[test]
fn stale_and_repeated_sequence_numbers_are_refused() {
    let mut g = guard();
    g.offer(&sample([0.3; 6], 5, T0), T0).unwrap();
    let t = T0 + MS;
    assert_eq!(
        g.offer(&sample([0.9; 6], 5, t), t),
        Err(Refusal::Sequence { got: 5, last: 5 }),
        "repeated"
    );
    assert_eq!(g.offer(&sample([0.9; 6], 4, t), t), Err(Refusal::Sequence { got: 4, last: 5 }));
    assert_eq!(g.command(t).axes, [0.3; 6]);
    // Gaps are fine (a publisher may skip numbers).
    g.offer(&sample([0.4; 6], 9, t), t).unwrap();
    assert_eq!(g.counters().refused_sequence, 2);
}

#[test]
fn old_and_future_timestamps_are_refused() {
    let mut g = guard();
    let s = GuardSettings::default();
    assert_eq!((s.max_age_ns, s.max_lead_ns), (100 * MS, 5 * MS));
    let now = T0;
    assert!(matches!(
        g.offer(&sample([0.1; 6], 1, now - 100 * MS - 1), now),
        Err(Refusal::Timestamp { .. })
    ));
    assert!(matches!(
        g.offer(&sample([0.1; 6], 2, now + 5 * MS + 1), now),
        Err(Refusal::Timestamp { .. })
    ));
    assert!(matches!(g.offer(&sample([0.1; 6], 3, 0), now), Err(Refusal::Timestamp { .. })));
    assert!(matches!(g.offer(&sample([0.1; 6], 4, u64::MAX), now), Err(Refusal::Timestamp { .. })));
    assert_eq!(g.counters().refused_timestamp, 4);
    // The edges are accepted.
    g.offer(&sample([0.1; 6], 5, now - 100 * MS), now).unwrap();
    g.offer(&sample([0.1; 6], 6, now + 5 * MS), now).unwrap();
}

#[test]
fn the_watchdog_zeroes_the_command_after_100_ms_and_input_resumes() {
    let mut g = guard();
    g.offer(&sample([0.7; 6], 100, T0), T0).unwrap();
    assert_eq!(g.command(T0 + 100 * MS).axes, [0.7; 6], "100 ms is still fresh");
    assert_eq!(g.command(T0 + 100 * MS + 1), Command::ZERO);
    assert!(!g.is_fresh());
    assert_eq!(g.command(T0 + 500 * MS), Command::ZERO);
    assert_eq!(g.counters().watchdog_trips, 1, "one trip, counted once");
    // A restarted publisher counts from 1 again: accepted, because the old stream is dead.
    let t = T0 + 600 * MS;
    g.offer(&sample([-0.2; 6], 1, t), t).unwrap();
    assert_eq!(g.command(t).axes, [-0.2; 6]);
    assert!(g.is_fresh());
    // ...and from then on its numbers must increase.
    assert!(g.offer(&sample([0.0; 6], 1, t + MS), t + MS).is_err());
    // A second silence is a second trip.
    assert_eq!(g.command(t + 200 * MS), Command::ZERO);
    assert_eq!(g.counters().watchdog_trips, 2);
}

#[test]
fn refused_samples_do_not_feed_the_watchdog() {
    let mut g = guard();
    g.offer(&sample([0.5; 6], 1, T0), T0).unwrap();
    for k in 1..=40 {
        let t = T0 + k * 5 * MS;
        let _ = g.offer(&sample([f64::NAN; 6], 1 + k, t), t);
    }
    assert_eq!(g.command(T0 + 200 * MS), Command::ZERO, "only refused input for 200 ms");
}

/// The controller behind the guard: steering, then the publisher dies (no more samples),
/// the head comes to rest smoothly through the filter and the robot keeps standing; then a
/// new publisher steers again.
#[test]
fn the_head_stops_smoothly_when_the_publisher_dies_and_resumes_after() {
    let mut ctl = Controller::new(Config::builtin().unwrap()).unwrap();
    let mut g = guard();
    let dt = 5 * MS;
    let mut now = T0;
    let yaw = [0.0, 0.0, 0.0, 0.0, 0.0, 0.4];
    let mut seq = 0;
    let mut restarted = false;
    let mut head_yaw = Vec::new();
    let mut filtered = Vec::new();
    let com_z0 = ctl.state().com.z;
    // 1.5 s of turning at 100 Hz, then 2 s of silence, then 1.5 s of turning again.
    for tick in 0..1000u64 {
        now += dt;
        let t = tick as f64 * 0.005;
        let publishing = !(1.5..3.5).contains(&t);
        if t >= 3.5 && !restarted {
            // The new publisher counts from 1 again.
            seq = 0;
            restarted = true;
        }
        if publishing && tick % 2 == 0 {
            seq += 1;
            g.offer(&sample(yaw, seq, now), now).unwrap();
        }
        let s = ctl.tick(&g.command(now));
        let (_, _, y) = s.head.rotation.euler_angles();
        head_yaw.push(y);
        filtered.push(s.filtered[5]);
        assert!((s.com.z - com_z0).abs() < 0.01, "tick {tick}: the robot keeps standing");
    }
    assert_eq!(g.counters().watchdog_trips, 1);
    // Steering: the head turned to the left.
    assert!(head_yaw[299] > head_yaw[0] + 0.05, "{} -> {}", head_yaw[0], head_yaw[299]);
    // The command went to zero 100 ms after the last sample (t = 1.49 s), and the filtered
    // command came down smoothly: no step larger than the filter's slope allows.
    let slope_limit = 0.4 * 1.875 / (5.0 / 6.0) * 0.005 * 1.01;
    for k in 1..filtered.len() {
        let d = (filtered[k] - filtered[k - 1]).abs();
        assert!(d <= slope_limit, "tick {k}: filtered yaw jumped by {d}");
    }
    // After ~1.4 s of silence the head is at rest (filter D = 5/6 s).
    let rest = (head_yaw[680] - head_yaw[600]).abs();
    assert!(rest < 1e-3, "head still turning: {rest} rad in 0.4 s");
    // (The receding-horizon filter decays asymptotically: below 1 % of the command.)
    assert!(filtered[690].abs() < 0.004, "filtered yaw {}", filtered[690]);
    // Resumed: the head turns again.
    assert!(head_yaw[999] > head_yaw[700] + 0.05, "{} -> {}", head_yaw[700], head_yaw[999]);
}

#[test]
fn live_and_guard_settings_are_built_and_validated() {
    use headsteer::live::{LiveError, LiveSettings};
    assert_eq!(GuardSettings::builder().build().unwrap(), GuardSettings::default());
    let g = GuardSettings::builder().watchdog_ns(50_000_000).max_lead_ns(1).build().unwrap();
    assert_eq!((g.watchdog_ns, g.max_lead_ns), (50_000_000, 1));
    assert!(matches!(GuardSettings::builder().watchdog_ns(0).build(), Err(LiveError::Settings(_))));
    assert_eq!(LiveSettings::builder().build().unwrap(), LiveSettings::default());
    let bad = [
        LiveSettings::builder().duration(Some(f64::NAN)).build(),
        LiveSettings::builder().duration(Some(-1.0)).build(),
        LiveSettings::builder().prefix("a b/../c").build(),
        LiveSettings::builder().late_threshold_ns(0).build(),
        LiveSettings::builder().guard(GuardSettings { watchdog_ns: 0, ..g }).build(),
    ];
    for b in bad {
        assert!(b.is_err(), "{b:?}");
    }
}
