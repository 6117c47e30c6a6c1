//! The soak: seeded random steering on all six axes (pushes of the head far beyond the safe
//! circle that force steps, turns, looking around, lowering the head) and shoves on the base,
//! 20 sessions of 60 s simulated time in the Rapier world, spread over the cores, with no
//! fall; seed 96 of the long soak, which once straightened a knee and fell; and sessions with
//! the paper's single step size, in which shoves force recoveries. `headsteer soak --sessions
//! 200` is the long version (results in docs/rapier.md).

use headsteer::sim::soak::{
    self, MAX_CROUCH, MAX_PUSH, RandomUser, SessionReport, SoakSettings, SoakSummary, SplitMix64,
};
use headsteer::{Config, Controller, SimulationSettings};

/// Sessions in the test suite, and their simulated length (s).
const SESSIONS: usize = 20;
const DURATION: f64 = 60.0;

/// No fall, the whole `DURATION`, no IK or stepper failure.
fn assert_stood_the_whole_session(r: &SessionReport) {
    assert!(r.fall_time_s.is_none(), "seed {} fell at {:?}: {:?}", r.seed, r.fall_time_s, r.fall);
    assert!((r.duration_s - DURATION).abs() < 1e-9, "seed {} ran {} s", r.seed, r.duration_s);
    assert_eq!(r.failures, 0, "seed {}: IK or stepper failures", r.seed);
}

#[test]
fn twenty_random_minutes_without_a_fall() {
    let config = Config::builtin().unwrap();
    let settings = SimulationSettings::for_config(&config).unwrap();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(2, 4);
    // Timing is printed, never asserted (DEVELOPERS.md).
    let start = std::time::Instant::now();
    let plan = SoakSettings::builder()
        .sessions(SESSIONS)
        .duration(DURATION)
        .threads(threads)
        .build()
        .unwrap();
    let reports = soak::run_soak(&config, &settings, &plan, |r| println!("{r:?}")).unwrap();
    let wall = start.elapsed().as_secs_f64();
    let s = SoakSummary::of(&reports);
    println!(
        "{s:#?}\nwall {wall:.1} s on {threads} threads ({:.2}x real time)",
        s.simulated_s / wall
    );
    assert_eq!(reports.len(), SESSIONS);
    for (k, r) in reports.iter().enumerate() {
        assert_eq!(r.seed, 1 + k as u64, "reports in seed order");
        assert_stood_the_whole_session(r);
        // Both feet stay on the ground or one foot carries the robot: the measured CoP is
        // never on an edge for long enough to matter (a fall would be reported).
        assert!(r.min_cop_margin_m.is_finite() || r.min_cop_margin_m == f64::NEG_INFINITY);
    }
    assert_eq!(s.falls, 0);
    // The sessions really walked and were really shoved.
    assert!(s.steps >= 5 * SESSIONS, "{} steps in {SESSIONS} sessions", s.steps);
    assert!(s.pushes >= 4 * SESSIONS, "{} shoves", s.pushes);
    assert!(reports.iter().all(|r| r.steps > 0), "every session stepped");
}

fn summary_of(reports: &[SessionReport]) -> Vec<(u64, usize, u64)> {
    reports.iter().map(|r| (r.seed, r.steps, r.min_cop_margin_m.to_bits())).collect()
}

#[test]
fn sessions_do_not_depend_on_threads() {
    let config = Config::builtin().unwrap();
    let settings = SimulationSettings::for_config(&config).unwrap();
    let plan = SoakSettings::builder().first_seed(7).sessions(3).duration(4.0).build().unwrap();
    let on = |threads| SoakSettings { threads, ..plan.clone() };
    let one = soak::run_soak(&config, &settings, &on(1), |_| {}).unwrap();
    let three = soak::run_soak(&config, &settings, &on(3), |_| {}).unwrap();
    assert_eq!(one, three);
    assert_eq!(summary_of(&one), summary_of(&three));
    // Different seeds are different sessions.
    assert_ne!(one[0].min_cop_margin_m.to_bits(), one[1].min_cop_margin_m.to_bits());
}

#[test]
fn the_random_user_is_seeded_smooth_and_uses_every_axis() {
    // SplitMix64's published first outputs for seed 0 (Vigna's reference implementation).
    let mut rng = SplitMix64::new(0);
    assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
    assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    let mut rng = SplitMix64::new(42);
    for _ in 0..1000 {
        let u = rng.uniform();
        assert!((0.0..1.0).contains(&u));
    }

    let config = Config::builtin().unwrap();
    let dt = config.controller.dt;
    let mut peak = [0.0f64; 6];
    let mut max_jump = 0.0f64;
    for seed in 1..=SESSIONS as u64 {
        let a = soak::random_session(seed, DURATION);
        let b = soak::random_session(seed, DURATION);
        assert_eq!(a, b, "seeded");
        assert_ne!(a, soak::random_session(seed + 1000, DURATION));
        assert!((a.duration() - DURATION).abs() < 1e-9);
        let commands = a.commands(dt);
        for w in commands.windows(2) {
            for (k, p) in peak.iter_mut().enumerate() {
                assert!(w[1].axes[k].abs() <= 1.0);
                max_jump = max_jump.max((w[1].axes[k] - w[0].axes[k]).abs());
                *p = p.max(w[1].axes[k].abs());
            }
        }
        let pushes = soak::random_pushes(seed, DURATION);
        assert!(pushes.len() >= 5, "seed {seed}: {} shoves", pushes.len());
        for p in &pushes {
            assert!(p.force.norm() <= MAX_PUSH && p.force.norm() >= 20.0 && p.force.z == 0.0);
        }
    }
    // Continuous: blends of at least 0.3 s between gestures of at most 2 units.
    assert!(max_jump <= 2.0 * dt / 0.3 + 1e-9, "a command jumped by {max_jump} in one tick");
    for (k, p) in peak.iter().enumerate() {
        assert!(*p >= 0.5, "axis {k} peaks at {p}");
    }
    assert!(peak[0] >= 0.9 && peak[1] >= 0.9, "full-deflection pushes: {peak:?}");

    // The user lets go before the head goes lower than MAX_CROUCH (the world's fall
    // detection reads a base below 0.35 m as a fall; the controller's deepest squat is lower).
    let mut lowest = 0.0f64;
    for seed in 1..=5 {
        let mut ctl = Controller::new(config.clone()).unwrap();
        let user = RandomUser::new(seed, DURATION, ctl.state());
        let z0 = ctl.state().head.translation.z;
        for k in 1..=(DURATION / dt) as usize {
            let c = user.command(k as f64 * dt, ctl.state());
            lowest = lowest.min(ctl.tick(&c).head.translation.z - z0);
        }
        assert!(ctl.state().steps > 0);
    }
    assert!(lowest > -(MAX_CROUCH + 0.05), "head lowered by {lowest} m");
}

#[test]
fn the_head_does_not_drag_the_waist_past_the_lean_limit() {
    // The sessions whose plans leaned the most (0.33-0.61 rad) before the lean trigger and
    // hold existed; seeds 24 and 44 then toppled the simulated robot. Kinematic world: the
    // lean is the controller's own plan.
    let config = Config::builtin().unwrap();
    let limit = config.stepping.lean_limit;
    let dt = config.controller.dt;
    for seed in [3, 14, 20, 24, 44] {
        let mut ctl = Controller::new(config.clone()).unwrap();
        let user = RandomUser::new(seed, DURATION, ctl.state());
        let mut worst = 0.0f64;
        for k in 1..=(DURATION / dt) as usize {
            let c = user.command(k as f64 * dt, ctl.state());
            let s = ctl.tick(&c);
            worst = worst.max((s.base.rotation * nalgebra::Vector3::z()).z.clamp(-1.0, 1.0).acos());
        }
        // The lean overshoots the limit by what one tick of motion adds, a few mrad.
        assert!(worst < limit + 0.02, "seed {seed}: waist leaned {worst} rad (limit {limit})");
        assert!(ctl.state().steps > 0, "seed {seed} still steps");
    }
}

#[test]
fn seed_96_keeps_its_knees_bent_and_stands() {
    // Seed 96 fell in the 200-session soak at 11.06 s, before its first step: the head, back
    // at its start height, was rolled, pitched and pushed back-left at once; the IK
    // straightened the right knee to its URDF limit (the singular leg) with the left one bent,
    // and the robot rolled off its right sole. hrp2c's `[ik_limits]` keep the knees at 15° or
    // more. Kinematic world first: the controller's own plan, with and without the bound.
    let config = Config::builtin().unwrap();
    let dt = config.controller.dt;
    let knees: Vec<usize> = ["RLEG_JOINT3", "LLEG_JOINT3"]
        .iter()
        .map(|k| config.robot.model.joint_index(k).unwrap())
        .collect();
    let lowest_knee = |config: &Config| {
        let mut ctl = Controller::new(config.clone()).unwrap();
        let user = RandomUser::new(96, DURATION, ctl.state());
        let mut lowest = f64::INFINITY;
        for k in 1..=(12.0 / dt) as usize {
            let c = user.command(k as f64 * dt, ctl.state());
            let s = ctl.tick(&c);
            lowest = knees.iter().fold(lowest, |m, &j| m.min(s.q[j]));
        }
        lowest
    };
    let bound = 15f64.to_radians();
    let with = lowest_knee(&config);
    assert!(with >= bound - 1e-9, "a knee bent only {with} rad (IK limit {bound})");
    let mut robot = config.robot.clone();
    robot.config.ik_limits_deg.clear();
    let without = lowest_knee(&Config::from_robot(robot).unwrap());
    println!("lowest knee: {with} rad with the bound, {without} rad without");
    assert!(without < 0.0, "without the bound the knee still bent {without} rad");

    // Rapier: the whole session, with its shoves, no fall.
    let settings = SimulationSettings::for_config(&config).unwrap();
    let r = soak::run_session(config, settings, 96, DURATION, true).unwrap();
    assert_stood_the_whole_session(&r);
    assert!(r.steps > 0);
}

#[test]
fn with_the_papers_single_step_size_shoves_force_recoveries_and_none_falls() {
    // hrp2c shortens a step that fails its checks (down to a quarter of it) before giving up,
    // so the soak above hardly ever recovers. With one step size, as in the paper
    // (`min_step_scale = 1`), random steering and shoves leave the stepper without a safe step
    // now and then: the robot returns to half-sitting (feet 20 cm apart, facing the head) and
    // must not fall doing it.
    let mut config = Config::builtin().unwrap();
    config.stepping.min_step_scale = 1.0;
    let settings = SimulationSettings::for_config(&config).unwrap();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(2, 4);
    let plan =
        SoakSettings::builder().sessions(4).duration(DURATION).threads(threads).build().unwrap();
    let reports = soak::run_soak(&config, &settings, &plan, |r| println!("{r:?}")).unwrap();
    let s = SoakSummary::of(&reports);
    println!("{s:#?}");
    for r in &reports {
        assert_stood_the_whole_session(r);
    }
    assert!(s.recoveries >= 2, "{} recoveries in {} sessions", s.recoveries, s.sessions);
}
