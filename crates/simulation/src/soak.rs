//! The soak: long sessions of seeded random steering in the Rapier world, counting falls.
//!
//! A session is the random user of [`controller::random`] at the mouse for a fixed simulated
//! time, with random shoves on the base. Every random number comes from a
//! [`SplitMix64`] stream seeded by the session's seed, so a session is the same on every
//! machine and run; sessions run in parallel on std threads (the world is `Send`), each
//! depending only on its seed, so the report does not depend on the thread count.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use controller::Config;
pub use controller::random::{
    MAX_CROUCH, MAX_PITCH_DOWN, MAX_PITCH_UP, MAX_PUSH, MAX_RAISE, MAX_ROLL, Push, RandomUser,
    SplitMix64, random_pushes, random_session,
};
use sim_rapier::Scene;
use stepper::Phase;

use crate::plant::SimulationError;
use crate::simulation::{Simulation, SimulationSettings};

/// The result of one session.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionReport {
    /// The session's seed.
    pub seed: u64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Steps executed.
    pub steps: usize,
    /// Times the stepper overruled the user and recovered.
    pub recoveries: usize,
    /// Shoves on the base survived.
    pub pushes: usize,
    /// When the world detected a fall, s; `None` without a fall.
    pub fall_time_s: Option<f64>,
    /// What the fall was, in words.
    pub fall: Option<String>,
    /// Smallest margin of the measured CoP inside the support polygon over the session, m.
    pub min_cop_margin_m: f64,
    /// When it occurred, s.
    pub min_cop_margin_time_s: f64,
    /// Largest tilt of the measured base from the vertical, rad.
    pub max_tilt_rad: f64,
    /// Ticks with no foot on the ground (a hop: no support polygon, so no CoP margin).
    pub airborne_ticks: usize,
    /// Distance of the base from its start at the end, m.
    pub distance_m: f64,
    /// Ticks whose IK or stepper failed.
    pub failures: u64,
}

/// The shoves of a session on `robot`: [`random_pushes`] (sized for the 58 kg hrp2c) scaled by
/// the robot's mass over hrp2c's, so that a shove changes every robot's velocity alike
/// (hrp2c's are unchanged exactly).
pub fn robot_pushes(
    seed: u64,
    duration: f64,
    robot: &wbik::Robot,
) -> Vec<controller::random::Push> {
    static HRP2C_MASS: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    let reference = *HRP2C_MASS.get_or_init(|| {
        wbik::builtin::hrp2c().map_or(robot.model.total_mass(), |r| r.model.total_mass())
    });
    let k = robot.model.total_mass() / reference;
    let mut pushes = random_pushes(seed, duration);
    for p in &mut pushes {
        p.force *= k;
    }
    pushes
}

/// Runs one session of `duration` s with the seed `seed`.
pub fn run_session(
    config: Config,
    settings: SimulationSettings,
    seed: u64,
    duration: f64,
    with_pushes: bool,
) -> Result<SessionReport, SimulationError> {
    let dt = config.controller.dt;
    let pushes = if with_pushes { robot_pushes(seed, duration, &config.robot) } else { Vec::new() };
    let mut sim = Simulation::new(config, settings, &Scene::empty())?;
    let user = RandomUser::new(seed, duration, sim.state());
    let ticks = (duration / dt).round() as usize;
    let start = sim.measurement().base_pose.translation.vector.xy();
    let mut report = SessionReport {
        seed,
        duration_s: 0.0,
        steps: 0,
        recoveries: 0,
        pushes: 0,
        fall_time_s: None,
        fall: None,
        min_cop_margin_m: f64::INFINITY,
        min_cop_margin_time_s: 0.0,
        max_tilt_rad: 0.0,
        airborne_ticks: 0,
        distance_m: 0.0,
        failures: 0,
    };
    let mut phase = sim.state().phase;
    for k in 1..=ticks {
        // The force acts during the physics of this tick, from (k − 1)·dt to k·dt.
        let t = (k - 1) as f64 * dt;
        sim.world_mut().set_base_force(&controller::random::Push::force_at(&pushes, t))?;
        let command = user.command(k as f64 * dt, sim.state());
        let o = sim.tick(&command)?;
        report.airborne_ticks += usize::from(!o.contact[0] && !o.contact[1]);
        // A tick with no foot down has no polygon: counted above, not a margin.
        if o.cop_margin.is_finite() && o.cop_margin < report.min_cop_margin_m {
            report.min_cop_margin_m = o.cop_margin;
            report.min_cop_margin_time_s = o.time;
        }
        let s = sim.state();
        if s.phase == Phase::Recovering && phase != Phase::Recovering {
            report.recoveries += 1;
        }
        phase = s.phase;
        let m = sim.measurement();
        let up = m.base_pose.rotation * nalgebra::Vector3::z();
        report.max_tilt_rad = report.max_tilt_rad.max(up.z.clamp(-1.0, 1.0).acos());
        if let Some(f) = &sim.observation().fall {
            report.fall_time_s = Some(f.time);
            report.fall = Some(f.reason.clone());
            break;
        }
    }
    let m = sim.measurement();
    report.duration_s = m.time;
    report.pushes = pushes.iter().filter(|p| p.start + p.duration <= m.time).count();
    report.steps = sim.state().steps;
    report.failures = sim.state().failures;
    report.distance_m = (m.base_pose.translation.vector.xy() - start).norm();
    Ok(report)
}

/// What a soak runs: sessions `first_seed`, `first_seed + 1`, ... of `duration` s each.
#[derive(Debug, Clone, PartialEq)]
pub struct SoakSettings {
    /// Seed of the first session. Default 1.
    pub first_seed: u64,
    /// Number of sessions. Default 20 (the test suite's).
    pub sessions: usize,
    /// Simulated time of each session, s. Default 60.
    pub duration: f64,
    /// Shove the base ([`random_pushes`]). Default true.
    pub pushes: bool,
    /// Worker threads. Default 2.
    pub threads: usize,
}

impl Default for SoakSettings {
    fn default() -> SoakSettings {
        SoakSettings { first_seed: 1, sessions: 20, duration: 60.0, pushes: true, threads: 2 }
    }
}

impl SoakSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> SoakSettingsBuilder {
        SoakSettingsBuilder { settings: SoakSettings::default() }
    }

    /// Checks the fields: at least one thread, a duration in (0, 3600] s.
    pub fn validate(&self) -> Result<(), SimulationError> {
        let d = self.duration;
        if !(d > 0.0 && d <= 3600.0) {
            return Err(SimulationError::Settings(format!(
                "soak duration {d} s must be in (0, 3600]"
            )));
        }
        if self.threads == 0 {
            return Err(SimulationError::Settings("a soak needs at least one thread".into()));
        }
        Ok(())
    }
}

/// Builds [`SoakSettings`]; [`SoakSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct SoakSettingsBuilder {
    settings: SoakSettings,
}

impl SoakSettingsBuilder {
    /// Starting at seed `seed`.
    pub fn first_seed(mut self, seed: u64) -> Self {
        self.settings.first_seed = seed;
        self
    }
    /// `n` sessions.
    pub fn sessions(mut self, n: usize) -> Self {
        self.settings.sessions = n;
        self
    }
    /// Sessions of `seconds` simulated time.
    pub fn duration(mut self, seconds: f64) -> Self {
        self.settings.duration = seconds;
        self
    }
    /// With or without shoves.
    pub fn pushes(mut self, on: bool) -> Self {
        self.settings.pushes = on;
        self
    }
    /// On `n` threads.
    pub fn threads(mut self, n: usize) -> Self {
        self.settings.threads = n;
        self
    }
    /// The settings, validated.
    pub fn build(self) -> Result<SoakSettings, SimulationError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// Runs the sessions of `soak` on its threads, calling `done` after each (from the worker
/// threads, in completion order). The reports come back in seed order, whatever the threads
/// did.
pub fn run_soak(
    config: &Config,
    settings: &SimulationSettings,
    soak: &SoakSettings,
    done: impl Fn(&SessionReport) + Sync,
) -> Result<Vec<SessionReport>, SimulationError> {
    soak.validate()?;
    let SoakSettings { first_seed, sessions, duration, pushes: with_pushes, threads } = *soak;
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<SessionReport, SimulationError>>>> =
        Mutex::new(vec![None; sessions]);
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, sessions.max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= sessions {
                        break;
                    }
                    let r = run_session(
                        config.clone(),
                        settings.clone(),
                        first_seed.wrapping_add(i as u64),
                        duration,
                        with_pushes,
                    );
                    if let Ok(report) = &r {
                        done(report);
                    }
                    if let Ok(mut all) = results.lock() {
                        all[i] = Some(r);
                    }
                }
            });
        }
    });
    let all = results
        .into_inner()
        .map_err(|_| SimulationError::Settings("a soak worker thread panicked".into()))?;
    all.into_iter()
        .map(|r| {
            r.unwrap_or_else(|| Err(SimulationError::Settings("a session did not run".into())))
        })
        .collect()
}

/// Totals of a soak.
#[derive(Debug, Clone, PartialEq)]
pub struct SoakSummary {
    /// Sessions run.
    pub sessions: usize,
    /// Sessions that ended in a fall.
    pub falls: usize,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Steps over all sessions.
    pub steps: usize,
    /// Recoveries over all sessions.
    pub recoveries: usize,
    /// Shoves on the base over all sessions.
    pub pushes: usize,
    /// Smallest measured CoP margin of all sessions, m, and the seed it came from.
    pub worst_cop_margin: (f64, u64),
    /// Largest measured base tilt, rad.
    pub max_tilt_rad: f64,
    /// Ticks with no foot on the ground, over all sessions.
    pub airborne_ticks: usize,
}

impl SoakSummary {
    /// Totals of `reports`.
    pub fn of(reports: &[SessionReport]) -> SoakSummary {
        let mut s = SoakSummary {
            sessions: reports.len(),
            falls: 0,
            simulated_s: 0.0,
            steps: 0,
            recoveries: 0,
            pushes: 0,
            worst_cop_margin: (f64::INFINITY, 0),
            max_tilt_rad: 0.0,
            airborne_ticks: 0,
        };
        for r in reports {
            s.falls += usize::from(r.fall_time_s.is_some());
            s.simulated_s += r.duration_s;
            s.steps += r.steps;
            s.recoveries += r.recoveries;
            s.pushes += r.pushes;
            if r.min_cop_margin_m < s.worst_cop_margin.0 {
                s.worst_cop_margin = (r.min_cop_margin_m, r.seed);
            }
            s.max_tilt_rad = s.max_tilt_rad.max(r.max_tilt_rad);
            s.airborne_ticks += r.airborne_ticks;
        }
        s
    }
}
