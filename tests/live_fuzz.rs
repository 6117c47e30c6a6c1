//! Hostile input streams through the input guard, for over a million ticks: no panic, no NaN,
//! nothing the guard should refuse ever passed on, and, behind it, no joint outside its limits.
//!
//! Two tests, each on two threads with different seeds (the machine has two cores):
//!
//! - `a_million_hostile_ticks_through_the_guard_and_the_filter`: `HEADSTEER_FUZZ_TICKS`
//!   (default 1 000 000) ticks of the input path the live loop runs before the IK: the guard,
//!   checked sample by sample against the validation rules written out independently here
//!   (an oracle), then the controller's minimum-jerk filter (same settings, with random stops
//!   as the stepper requests them), whose output must stay finite and bounded.
//! - `hostile_ticks_through_the_whole_controller`: `HEADSTEER_FUZZ_CONTROLLER_TICKS` (default
//!   100 000, 500 s of steering) ticks of the same streams into the whole controller (filter,
//!   stepper, IK): no NaN in the state or the published payload, no joint outside its limits,
//!   steps taken. Set it to 1 000 000 for a full-length run (a minute or two, optimised).
//!
//! The streams mix, in random episodes: smooth
//! valid steering, full deflection held (stepping), bang-bang reversals every tick, NaN /
//! infinite / huge / just-out-of-range axes, repeated, decreasing and wrapping sequence
//! numbers, timestamps far in the past or future, bursts of many samples a tick, replays of
//! old samples, and silences longer than the watchdog.

use headsteer::jerk_filter::{FilterSettings, MinJerkFilter};
use headsteer::live::{GuardSettings, InputGuard, InputSample, Refusal, StateSample};
use headsteer::{Command, Config, Controller};

/// SplitMix64: a small deterministic generator (the same seed gives the same stream).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }

    /// Uniform in [−1, 1].
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / ((1u64 << 53) as f64) < p
    }
}

const NASTY: [f64; 12] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    1.0 + 1e-6,
    -1.0 - 1e-6,
    2.0,
    f64::MAX,
    f64::MIN_POSITIVE / 2.0,
    -0.0,
    1.0,
];

#[derive(Debug, Clone, Copy)]
enum Episode {
    Smooth,
    FullDeflection([f64; 6]),
    BangBang,
    Garbage,
    SequenceAttack,
    TimestampAttack,
    Silence,
    Burst,
    Replay,
}

struct Stream {
    rng: Rng,
    episode: Episode,
    left: u64,
    sequence: u64,
    axes: [f64; 6],
    history: Vec<InputSample>,
    /// Samples sent so far.
    sent: u64,
}

impl Stream {
    fn new(seed: u64) -> Stream {
        Stream {
            rng: Rng(seed),
            episode: Episode::Smooth,
            left: 0,
            sequence: 0,
            axes: [0.0; 6],
            history: Vec::new(),
            sent: 0,
        }
    }

    fn valid(&mut self, now: u64) -> InputSample {
        self.sequence = self.sequence.wrapping_add(1 + self.rng.below(3));
        let s = InputSample::new(
            &Command::new(self.axes),
            self.sequence,
            now - self.rng.below(2_000_000),
        );
        if self.history.len() < 64 {
            self.history.push(s);
        } else {
            let k = self.rng.below(64) as usize;
            self.history[k] = s;
        }
        s
    }

    /// The samples received during the tick at `now` (ns).
    fn tick(&mut self, now: u64, out: &mut Vec<InputSample>) {
        out.clear();
        if self.left == 0 {
            self.left = 1 + self.rng.below(400);
            self.episode = match self.rng.below(9) {
                0 => Episode::Smooth,
                1 => {
                    let mut a = [0.0; 6];
                    for v in &mut a {
                        *v = [-1.0, 0.0, 1.0][self.rng.below(3) as usize];
                    }
                    Episode::FullDeflection(a)
                }
                2 => Episode::BangBang,
                3 => Episode::Garbage,
                4 => Episode::SequenceAttack,
                5 => Episode::TimestampAttack,
                6 => Episode::Silence,
                7 => Episode::Burst,
                _ => Episode::Replay,
            };
        }
        self.left -= 1;
        match self.episode {
            Episode::Smooth => {
                for v in &mut self.axes {
                    *v = (*v + 0.05 * self.rng.unit()).clamp(-1.0, 1.0);
                }
                if self.rng.chance(0.5) {
                    let s = self.valid(now);
                    out.push(s);
                }
            }
            Episode::FullDeflection(a) => {
                self.axes = a;
                let s = self.valid(now);
                out.push(s);
            }
            Episode::BangBang => {
                for v in &mut self.axes {
                    *v = if self.rng.chance(0.5) { 1.0 } else { -1.0 };
                }
                let s = self.valid(now);
                out.push(s);
            }
            Episode::Garbage => {
                let mut s = self.valid(now);
                let mut a = s.axes();
                for v in &mut a {
                    if self.rng.chance(0.4) {
                        *v = NASTY[self.rng.below(NASTY.len() as u64) as usize];
                    }
                }
                [s.x, s.y, s.z, s.roll, s.pitch, s.yaw] = a;
                out.push(s);
            }
            Episode::SequenceAttack => {
                let mut s = self.valid(now);
                s.sequence = match self.rng.below(4) {
                    0 => s.sequence.saturating_sub(1 + self.rng.below(5)),
                    1 => s.sequence - 1,
                    2 => u64::MAX - self.rng.below(3),
                    _ => 0,
                };
                if s.sequence > u64::MAX - 10 {
                    // The publisher wraps around: its next samples start low again.
                    self.sequence = 0;
                }
                out.push(s);
                out.push(s); // and the same sample twice
            }
            Episode::TimestampAttack => {
                let mut s = self.valid(now);
                s.timestamp_ns = match self.rng.below(5) {
                    0 => now.saturating_sub(1_000_000_000),
                    1 => now + 1_000_000_000,
                    2 => 0,
                    3 => u64::MAX,
                    _ => now - 100_000_001,
                };
                out.push(s);
            }
            Episode::Silence => {}
            Episode::Burst => {
                for _ in 0..self.rng.below(20) {
                    for v in &mut self.axes {
                        *v = self.rng.unit();
                    }
                    let s = self.valid(now);
                    out.push(s);
                }
            }
            Episode::Replay => {
                if !self.history.is_empty() {
                    let k = self.rng.below(self.history.len() as u64) as usize;
                    let mut s = self.history[k];
                    if self.rng.chance(0.5) {
                        s.timestamp_ns = now; // a fresh stamp on an old sequence number
                    }
                    out.push(s);
                }
            }
        }
        self.sent += out.len() as u64;
    }
}

/// The validation rules of `headsteer::live::guard`, written out again from its documentation
/// (not from its code), to judge every decision of the guard.
struct Oracle {
    settings: GuardSettings,
    /// Sequence number and receiver time of the last accepted sample.
    last: Option<(u64, u64)>,
    /// The axes of the last accepted sample.
    command: [f64; 6],
}

impl Oracle {
    fn new(settings: GuardSettings) -> Oracle {
        Oracle { settings, last: None, command: [0.0; 6] }
    }

    /// Whether the watchdog has expired at `now`: no sample accepted for over the watchdog
    /// time (or never one).
    fn expired(&self, now: u64) -> bool {
        match self.last {
            None => true,
            Some((_, t)) => now - t > self.settings.watchdog_ns,
        }
    }

    /// The expected decision on `s` at `now` (the rules in their documented order).
    fn judge(&self, s: &InputSample, now: u64) -> Result<(), &'static str> {
        let a = s.axes();
        if a.iter().any(|v| v.is_nan() || v.is_infinite()) {
            return Err("non-finite");
        }
        if a.iter().any(|v| *v < -1.0 || *v > 1.0) {
            return Err("out of range");
        }
        if let Some((seq, _)) = self.last
            && s.sequence <= seq
            && !self.expired(now)
        {
            return Err("sequence");
        }
        let too_old = s.timestamp_ns < now && now - s.timestamp_ns > self.settings.max_age_ns;
        let ahead = s.timestamp_ns > now && s.timestamp_ns - now > self.settings.max_lead_ns;
        if too_old || ahead {
            return Err("timestamp");
        }
        Ok(())
    }

    fn accept(&mut self, s: &InputSample, now: u64) {
        self.last = Some((s.sequence, now));
        self.command = s.axes();
    }
}

fn same_refusal(got: &Refusal, expected: &str) -> bool {
    matches!(
        (got, expected),
        (Refusal::NonFinite, "non-finite")
            | (Refusal::OutOfRange, "out of range")
            | (Refusal::Sequence { .. }, "sequence")
            | (Refusal::Timestamp { .. }, "timestamp")
    )
}

/// Receiver clock: starts at 10 s, 5 ms a tick.
const T_START: u64 = 10_000_000_000;
const DT_NS: u64 = 5_000_000;

#[derive(Debug, Default)]
struct Outcome {
    ticks: u64,
    refused: u64,
    accepted: u64,
    trips: u64,
    stops: u64,
    steps: usize,
    failures: u64,
}

/// The guard (judged by the oracle) and then the minimum-jerk filter, for `ticks` ticks.
fn fuzz_guard_and_filter(seed: u64, ticks: u64) -> Outcome {
    let config = Config::builtin().unwrap();
    let c = &config.controller;
    let settings =
        FilterSettings::builder().dt(c.dt).duration(c.filter_duration).axes(6).build().unwrap();
    let mut filter = MinJerkFilter::new(settings).unwrap();
    let mut guard = InputGuard::new(GuardSettings::default());
    let mut oracle = Oracle::new(GuardSettings::default());
    let mut stream = Stream::new(seed);
    let mut control = Rng(seed ^ 0xF11E_F11E);
    let mut samples = Vec::new();
    let mut now = T_START;
    let mut stops = 0;
    let mut peak: f64 = 0.0;
    for tick in 1..=ticks {
        now += DT_NS;
        stream.tick(now, &mut samples);
        for s in &samples {
            let expected = oracle.judge(s, now);
            let got = guard.offer(s, now);
            match (&got, expected) {
                (Ok(()), Ok(())) => oracle.accept(s, now),
                (Err(r), Err(why)) if same_refusal(r, why) => {}
                _ => panic!("seed {seed} tick {tick}: {s:?}: guard {got:?}, rules {expected:?}"),
            }
        }
        let cmd = guard.command(now);
        let expected = if oracle.expired(now) { [0.0; 6] } else { oracle.command };
        assert_eq!(cmd.axes, expected, "seed {seed} tick {tick}: not the last accepted axes");
        assert!(cmd.validate().is_ok(), "seed {seed} tick {tick}: the guard passed {cmd:?}");
        assert_eq!(guard.is_fresh(), !oracle.expired(now), "seed {seed} tick {tick}");
        // The stepper stops the head now and then (a step, the yaw limit).
        if control.chance(0.002) {
            filter.stop();
            stops += 1;
        }
        let out = filter.step(&cmd.axes).expect("a validated command is a valid target");
        for &x in out {
            assert!(x.is_finite(), "seed {seed} tick {tick}: filter output {out:?}");
            peak = peak.max(x.abs());
        }
        // The filter's documented bound over full-scale bang-bang input with stops is 1.02.
        assert!(peak <= 1.05, "seed {seed} tick {tick}: filter output {out:?}");
    }
    let c = guard.counters();
    assert_eq!(c.accepted + c.refused(), stream.sent, "seed {seed}: every sample counted once");
    Outcome {
        ticks,
        refused: c.refused(),
        accepted: c.accepted,
        trips: c.watchdog_trips,
        stops,
        ..Outcome::default()
    }
}

/// The guard and then the whole controller, for `ticks` ticks.
fn fuzz_controller(seed: u64, ticks: u64) -> Outcome {
    let mut ctl = Controller::new(Config::builtin().unwrap()).unwrap();
    let limits: Vec<(f64, f64)> = ctl
        .config()
        .robot
        .model
        .joints()
        .iter()
        .map(|j| (j.limits.lower, j.limits.upper))
        .collect();
    let mut guard = InputGuard::new(GuardSettings::default());
    let mut stream = Stream::new(seed);
    let mut samples = Vec::new();
    let mut state_sample = StateSample::default();
    let mut now = T_START;
    let mut trips_seen = 0;
    for tick in 1..=ticks {
        now += DT_NS;
        stream.tick(now, &mut samples);
        for s in &samples {
            let _ = guard.offer(s, now);
        }
        let cmd = guard.command(now);
        assert!(cmd.validate().is_ok(), "seed {seed} tick {tick}: the guard passed {cmd:?}");
        let s = ctl.tick(&cmd);
        assert!(!s.refused, "seed {seed} tick {tick}: the controller saw a bad command");
        let finite = s.q.iter().all(|v| v.is_finite())
            && s.base.translation.vector.iter().all(|v| v.is_finite())
            && s.base.rotation.coords.iter().all(|v| v.is_finite())
            && s.head.translation.vector.iter().all(|v| v.is_finite())
            && s.head.rotation.coords.iter().all(|v| v.is_finite())
            && s.com.iter().all(|v| v.is_finite())
            && s.zmp.iter().all(|v| v.is_finite())
            && s.filtered.iter().all(|v| v.is_finite())
            && s.input.iter().all(|v| v.is_finite());
        assert!(finite, "seed {seed} tick {tick}: non-finite state {s:?}");
        for (k, (&q, &(lo, hi))) in s.q.iter().zip(&limits).enumerate() {
            assert!(
                q >= lo - 1e-9 && q <= hi + 1e-9,
                "seed {seed} tick {tick}: joint {k} at {q} outside [{lo}, {hi}]"
            );
        }
        if tick % 64 == 0 {
            // The published payload carries no NaN either (CoP aside: not measured here).
            state_sample.fill(tick, s);
            let p = &state_sample;
            let poses = [&p.head, &p.base];
            let flat = poses
                .iter()
                .flat_map(|x| x.position.iter().chain(&x.orientation))
                .chain([&p.time])
                .chain(&p.com)
                .chain(&p.zmp)
                .chain(&p.command)
                .chain(&p.filtered)
                .chain(p.joints());
            assert!(flat.clone().all(|v| v.is_finite()), "seed {seed} tick {tick}: {p:?}");
        }
        let trips = guard.counters().watchdog_trips;
        assert!(trips >= trips_seen);
        trips_seen = trips;
    }
    let s = ctl.state();
    let c = guard.counters();
    Outcome {
        ticks,
        refused: c.refused(),
        accepted: c.accepted,
        trips: c.watchdog_trips,
        stops: 0,
        steps: s.steps,
        failures: s.failures,
    }
}

fn ticks_from_env(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Runs `f` on two threads with two seeds, `total` ticks shared; returns the outcomes.
fn on_two_threads(total: u64, f: fn(u64, u64) -> Outcome) -> Vec<(u64, Outcome)> {
    let seeds = [0x5EED_0001_u64, 0x5EED_0002];
    let per = total.div_ceil(seeds.len() as u64);
    let handles: Vec<_> =
        seeds.iter().map(|&seed| std::thread::spawn(move || (seed, f(seed, per)))).collect();
    let out: Vec<_> =
        handles.into_iter().map(|h| h.join().expect("a fuzz thread panicked")).collect();
    for (seed, o) in &out {
        eprintln!("seed {seed:#x}: {o:?}");
        // The streams did exercise every path.
        assert!(o.refused > 0 && o.accepted > 0 && o.trips > 0, "seed {seed:#x}: {o:?}");
    }
    assert!(out.iter().map(|(_, o)| o.ticks).sum::<u64>() >= total);
    out
}

#[test]
fn a_million_hostile_ticks_through_the_guard_and_the_filter() {
    let total = ticks_from_env("HEADSTEER_FUZZ_TICKS", 1_000_000);
    for (seed, o) in on_two_threads(total, fuzz_guard_and_filter) {
        assert!(o.stops > 0, "seed {seed:#x}: {o:?}");
    }
}

#[test]
fn hostile_ticks_through_the_whole_controller() {
    let total = ticks_from_env("HEADSTEER_FUZZ_CONTROLLER_TICKS", 100_000);
    for (seed, o) in on_two_threads(total, fuzz_controller) {
        assert!(o.steps > 0, "seed {seed:#x}: the robot never stepped: {o:?}");
        assert_eq!(o.failures, 0, "seed {seed:#x}: the IK or the stepper failed: {o:?}");
    }
}
