//! One seeded random-steering session as one flat record: what a parameter sweep compares.
//!
//! The session is the soak's ([`crate::soak`]): the random user of [`controller::random`] at
//! the mouse for a fixed simulated time, with the soak's shoves in the Rapier world, or the
//! same user in the kinematic world (no physics, no shoves: a fast stand-in). The record adds
//! to the soak's figures the pass marks of [`Recorder`] (planned ZMP margin, step timing) and
//! how well the head followed the command. Deterministic: a record depends only on the config,
//! the seed, the duration and the world.

use controller::{
    Config, Controller, Event, Kinematic, Observation, Observer, Recorder, Runner, State, Tick,
};
use nalgebra::{Vector2, Vector3};
use sim_rapier::Scene;
use stepper::Phase;
use zmp_preview::Foot;

use crate::plant::SimulationError;
use crate::simulation::{Simulation, SimulationSettings};
use crate::soak::{RandomUser, robot_pushes};

/// Which world a session runs in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SessionWorld {
    /// The Rapier world, with the stabilizer and the soak's shoves.
    Rapier,
    /// The kinematic world: the robot is the plan (no shoves, nothing measured).
    Kinematic,
}

impl SessionWorld {
    /// `"rapier"` or `"kinematic"`.
    pub const fn name(self) -> &'static str {
        match self {
            SessionWorld::Rapier => crate::plant::WORLD,
            SessionWorld::Kinematic => controller::KINEMATIC,
        }
    }

    /// The world of a name (`"rapier"`, `"kinematic"`).
    pub fn from_name(name: &str) -> Result<SessionWorld, SimulationError> {
        match name {
            "rapier" => Ok(SessionWorld::Rapier),
            "kinematic" => Ok(SessionWorld::Kinematic),
            other => Err(SimulationError::Settings(format!(
                "unknown world '{other}' (expected 'rapier' or 'kinematic')"
            ))),
        }
    }
}

/// A deflection below this on every axis counts as the mouse let go.
const ACTIVE_COMMAND: f64 = 0.05;

/// The result of one session. Units SI, angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionRecord {
    /// The session's seed.
    pub seed: u64,
    /// `"rapier"` or `"kinematic"`.
    pub world: &'static str,
    /// Simulated time asked for, s.
    pub duration_s: f64,
    /// Simulated time run (shorter after a fall), s.
    pub simulated_s: f64,
    /// Control ticks run.
    pub ticks: u64,
    /// Whether the robot fell (Rapier: the world detected it; kinematic: the planned ZMP left
    /// the support polygon).
    pub fell: bool,
    /// When, s.
    pub fall_time_s: Option<f64>,
    /// What the fall was, in words.
    pub fall_reason: Option<String>,
    /// Steps executed.
    pub steps: usize,
    /// Times the stepper overruled the user and recovered to half-sitting.
    pub recoveries: usize,
    /// Candidate steps that failed their checks (each retried shorter or recovered).
    pub step_rejections: usize,
    /// Times no safe step existed.
    pub no_safe_steps: usize,
    /// Commands the controller refused.
    pub refused_commands: u64,
    /// Ticks whose IK or stepper failed (configuration kept).
    pub failures: u64,
    /// Shoves on the base survived (0 in the kinematic world).
    pub pushes: usize,
    /// Of the ticks with the mouse deflected, the fraction in which the head target did not
    /// follow it: held by the stepper (stopping, straightening, stepping, recovering) or on
    /// its linear leash to the controller's head.
    pub head_held_fraction: f64,
    /// How much of the commanded head translation the controller's head made: the sum over
    /// ticks of its displacement along the commanded one (at most the commanded length), over
    /// the sum of the commanded lengths (1: followed fully; 0: never moved).
    pub head_follow_ratio: f64,
    /// Mean distance between the head target and the achieved head (measured in the Rapier
    /// world, planned in the kinematic one) over the steering ticks, m.
    pub head_tracking_error_m: f64,
    /// Largest such distance, m.
    pub head_tracking_error_max_m: f64,
    /// Smallest margin of the measured CoP inside the support polygon, m; `None` in the
    /// kinematic world.
    pub min_cop_margin_m: Option<f64>,
    /// Smallest margin of the planned ZMP inside the support polygon, m.
    pub min_zmp_margin_m: f64,
    /// Largest tilt of the base from the vertical, rad.
    pub max_tilt_rad: f64,
    /// Mean length of a step (the swing foot's horizontal displacement), m; NaN without steps.
    pub mean_step_length_m: f64,
    /// Mean duration of a step (from its plan or the previous touch-down to its touch-down), s;
    /// NaN without steps.
    pub mean_step_duration_s: f64,
    /// Distance of the base from its start at the end, m.
    pub distance_m: f64,
    /// Waist yaw turned, unwrapped, rad.
    pub turned_rad: f64,
}

/// Accumulates the head and step figures of a session, tick by tick.
struct Meter {
    recorder: Recorder,
    leash: f64,
    head: wbik::FrameId,
    data: wbik::Data,
    prev_head: Vector3<f64>,
    prev_target: Vector3<f64>,
    prev_phase: Phase,
    active_ticks: usize,
    held_ticks: usize,
    commanded: f64,
    followed: f64,
    tracking_sum: f64,
    tracking_max: f64,
    tracking_ticks: usize,
    recoveries: usize,
    rejections: usize,
    no_safe: usize,
    last_touch: [Vector2<f64>; 2],
    /// Tick of the current step's start (its plan or the previous touch-down).
    step_start: u64,
    dt: f64,
    step_lengths: Vec<f64>,
    step_durations: Vec<f64>,
    max_tilt: f64,
}

impl Meter {
    fn new(start: &Tick<'_>, config: &Config) -> Result<Meter, SimulationError> {
        let s = start.state;
        let model = &config.robot.model;
        let head = model
            .frame_id(&config.robot.config.frames.head)
            .map_err(controller::ControllerError::from)?;
        Ok(Meter {
            recorder: Recorder::new(start, config, "session"),
            leash: config.controller.leash_linear,
            head,
            data: wbik::Data::new(model),
            prev_head: s.head.translation.vector,
            prev_target: s.head_target.translation.vector,
            prev_phase: s.phase,
            active_ticks: 0,
            held_ticks: 0,
            commanded: 0.0,
            followed: 0.0,
            tracking_sum: 0.0,
            tracking_max: 0.0,
            tracking_ticks: 0,
            recoveries: 0,
            rejections: 0,
            no_safe: 0,
            last_touch: [s.feet.left.position.xy(), s.feet.right.position.xy()],
            step_start: s.tick,
            dt: config.controller.dt,
            step_lengths: Vec::new(),
            step_durations: Vec::new(),
            max_tilt: 0.0,
        })
    }

    /// The achieved head position: measured (forward kinematics of the measured base and
    /// joints) when the world measures, else the plan.
    fn achieved_head(
        &mut self,
        config: &Config,
        s: &State,
        o: Option<&Observation>,
    ) -> Vector3<f64> {
        match o {
            Some(o) => {
                let model = &config.robot.model;
                match model.forward_kinematics(&mut self.data, &o.base, &o.q) {
                    Ok(()) => self.data.frame_pose(self.head).translation.vector,
                    Err(_) => s.head.translation.vector,
                }
            }
            None => s.head.translation.vector,
        }
    }

    fn observe(&mut self, tick: &Tick<'_>, config: &Config) -> Result<(), SimulationError> {
        self.recorder
            .observe(tick)
            .map_err(|e| SimulationError::Settings(format!("session recorder: {e}")))?;
        let s = tick.state;
        let c = &config.controller;
        // The controller's own head (what its leash and the user's motion act on) and the
        // achieved one (measured in the Rapier world) for the tracking error.
        let planned = s.head.translation.vector;
        let head = self.achieved_head(config, s, tick.observation);
        let base = tick.observation.map_or(&s.base, |o| &o.base);
        let up = base.rotation * Vector3::z();
        self.max_tilt = self.max_tilt.max(up.z.clamp(-1.0, 1.0).acos());

        // What the user asked the head to do this tick, in the world (the head's frame at
        // the target's orientation, as the controller integrates it).
        let f = s.filtered;
        let active = s.input.iter().any(|a| a.abs() > ACTIVE_COMMAND);
        let wanted =
            s.head_target.rotation * Vector3::new(f[0], f[1], f[2]) * (c.max_linear_speed * c.dt);
        let steering = s.phase == Phase::Steering;
        if active {
            self.active_ticks += 1;
            // On the leash: the target would have led the head by more than the leash.
            let leashed = (self.prev_target + wanted - self.prev_head).norm() > self.leash;
            if !steering || leashed {
                self.held_ticks += 1;
            }
        }
        let n = wanted.norm();
        if n > 0.0 {
            self.commanded += n;
            // Capped at the commanded length: the body carrying the head further (a turn of
            // the neck, a step) is not the head following.
            self.followed += ((planned - self.prev_head).dot(&wanted) / n).min(n);
        }
        if steering {
            let e = (s.head_target.translation.vector - head).norm();
            self.tracking_sum += e;
            self.tracking_max = self.tracking_max.max(e);
            self.tracking_ticks += 1;
        }
        if s.phase == Phase::Recovering && self.prev_phase != Phase::Recovering {
            self.recoveries += 1;
        }
        for e in &s.events {
            match e {
                Event::StepRejected { .. } => self.rejections += 1,
                Event::NoSafeStep => self.no_safe += 1,
                Event::StepPlanned { .. } => self.step_start = s.tick,
                Event::Touchdown { footstep, .. } => {
                    let i = usize::from(footstep.foot == Foot::Right);
                    self.step_lengths.push((footstep.position.xy() - self.last_touch[i]).norm());
                    self.last_touch[i] = footstep.position.xy();
                    self.step_durations
                        .push(controller::tick_time(s.tick - self.step_start, self.dt));
                    self.step_start = s.tick;
                }
                _ => {}
            }
        }
        self.prev_head = planned;
        self.prev_target = s.head_target.translation.vector;
        self.prev_phase = s.phase;
        Ok(())
    }

    fn record(
        &self,
        seed: u64,
        world: SessionWorld,
        duration: f64,
        pushes: usize,
    ) -> SessionRecord {
        let m = self.recorder.summary();
        let mean = |v: &[f64]| {
            if v.is_empty() { f64::NAN } else { v.iter().sum::<f64>() / v.len() as f64 }
        };
        let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::NAN };
        SessionRecord {
            seed,
            world: world.name(),
            duration_s: duration,
            simulated_s: m.duration_s,
            ticks: m.ticks,
            fell: m.fell,
            fall_time_s: m.fall_time_s,
            fall_reason: None,
            steps: m.steps,
            recoveries: self.recoveries,
            step_rejections: self.rejections,
            no_safe_steps: self.no_safe,
            refused_commands: m.refused_commands,
            failures: m.failures,
            pushes,
            head_held_fraction: ratio(self.held_ticks as f64, self.active_ticks as f64),
            head_follow_ratio: ratio(self.followed, self.commanded),
            head_tracking_error_m: ratio(self.tracking_sum, self.tracking_ticks as f64),
            head_tracking_error_max_m: self.tracking_max,
            min_cop_margin_m: m.min_cop_margin_m,
            min_zmp_margin_m: m.min_zmp_margin_m,
            max_tilt_rad: self.max_tilt,
            mean_step_length_m: mean(&self.step_lengths),
            mean_step_duration_s: mean(&self.step_durations),
            distance_m: m.base_displacement_m,
            turned_rad: m.turned_rad,
        }
    }
}

/// Runs one session of `duration` s (in (0, 3600]) with seed `seed` in `world`; `pushes`
/// shoves the base as the soak does (Rapier world only). The Rapier world takes its settings
/// from `settings`; the kinematic world ignores them.
pub fn run_session_record(
    config: Config,
    settings: SimulationSettings,
    seed: u64,
    duration: f64,
    world: SessionWorld,
    pushes: bool,
) -> Result<SessionRecord, SimulationError> {
    if !(duration > 0.0 && duration <= 3600.0) {
        return Err(SimulationError::Settings(format!(
            "session duration {duration} s must be in (0, 3600]"
        )));
    }
    let dt = config.controller.dt;
    let ticks = (duration / dt).round() as usize;
    match world {
        SessionWorld::Kinematic => {
            let mut runner = Runner::new(Controller::new(config.clone())?, Kinematic);
            let user = RandomUser::new(seed, duration, runner.state());
            let mut meter = Meter::new(&runner.view(), &config)?;
            let mut fall_time = None;
            for k in 1..=ticks {
                let command = user.command(k as f64 * dt, runner.state());
                let tick = runner.tick(&command)?;
                meter.observe(&tick, &config)?;
                // Nothing measures a fall here: the planned ZMP leaving the support polygon is one.
                if meter.recorder.summary().fell {
                    fall_time = Some(runner.state().time);
                    break;
                }
            }
            let mut record = meter.record(seed, world, duration, 0);
            if fall_time.is_some() {
                record.fall_time_s = fall_time;
                record.fall_reason = Some("planned ZMP left the support polygon".into());
            }
            Ok(record)
        }
        SessionWorld::Rapier => {
            let mut sim = Simulation::new(config.clone(), settings, &Scene::empty())?;
            let user = RandomUser::new(seed, duration, sim.state());
            let shoves =
                if pushes { robot_pushes(seed, duration, &config.robot) } else { Vec::new() };
            let mut meter = Meter::new(&sim.runner().view(), &config)?;
            let mut fall = None;
            for k in 1..=ticks {
                // The force acts during the physics of this tick, as in the soak.
                let t = (k - 1) as f64 * dt;
                sim.world_mut().set_base_force(&controller::random::Push::force_at(&shoves, t))?;
                let command = user.command(k as f64 * dt, sim.state());
                sim.tick(&command)?;
                meter.observe(&sim.runner().view(), &config)?;
                if let Some(f) = &sim.observation().fall {
                    fall = Some(f.reason.clone());
                    break;
                }
            }
            let time = sim.measurement().time;
            let survived = shoves.iter().filter(|p| p.start + p.duration <= time).count();
            let mut record = meter.record(seed, world, duration, survived);
            record.fall_reason = fall;
            Ok(record)
        }
    }
}
