//! One 5 ms control period of the built-in humanoid in the Rapier world (all physics steps and
//! solver sub-steps, contacts, measurement); real-time factor = 5 ms / median.
//!
//! - `sim_step/standing`: standing in half-sitting, the hrp2c config's settings.
//! - `sim_step/stepping`: the world commands of a closed-loop run of `turn-on-spot`
//!   (controller and stabilizer against this world), recorded once and replayed into a fresh
//!   world over the ticks the robot spends stepping; the replay reproduces the recorded run
//!   bit for bit (checked), so only the world's time is measured.
//! - `sim_step/standing_before`, `sim_step/stepping_before`: the same with the world as it was
//!   before issue 17 (one multibody, every limit in the solver, 1 ms sub-steps, one solver
//!   iteration each), for a before/after ratio measured in the same run.
//! - `sim_step/head_camera_160x120`: one head camera image (160 × 120 ray casts, 60° × 45°,
//!   6 m) from `head_camera` in half-sitting in the `hidden-object` scene.

use std::collections::BTreeMap;
use std::hint::black_box;
use std::ops::Range;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use headsteer::sim_rapier::{Measurement, Scene, SimSettings, Urdf, World};
use headsteer::stepper::Phase;
use headsteer::{Command, Config, Scenario, Simulation, SimulationSettings};

/// The world as it was before issue 17, on the hrp2c config's other settings.
fn before(s: &SimSettings) -> SimSettings {
    SimSettings {
        solver_iterations: 5,
        pgs_iterations: 1,
        split_joints: Vec::new(),
        limit_margin: f64::INFINITY,
        ..s.clone()
    }
}

/// The initial joint positions (by name) and base pose of a [`Simulation`] of `config`.
fn initial(config: &Config) -> (BTreeMap<String, f64>, nalgebra::Isometry3<f64>) {
    let ctl = headsteer::Controller::new(config.clone()).expect("controller");
    let model = &config.robot.model;
    let q = model.joint_names().map(str::to_string).zip(ctl.state().q.iter().copied()).collect();
    (q, ctl.state().base)
}

fn fresh_world(config: &Config, settings: &SimSettings) -> World {
    let (q, base) = initial(config);
    World::new(Urdf::Text(&config.robot.urdf), settings.clone(), &q, &base, &Scene::empty())
        .expect("world builds")
}

/// A recorded closed-loop run: the command of every tick, the ticks spent stepping (the
/// first 6 s of them), and the measurement at the end of that window.
struct Recording {
    commands: Vec<Vec<f64>>,
    window: Range<usize>,
    last: Measurement,
}

fn record(config: &Config, settings: &SimSettings) -> Recording {
    let sim_settings = SimulationSettings::for_config(config)
        .expect("settings")
        .into_builder()
        .world(settings.clone())
        .build()
        .expect("settings");
    let mut sim = Simulation::new(config.clone(), sim_settings, &Scene::empty()).expect("sim");
    let scenario = Scenario::builtin("turn-on-spot").expect("scenario");
    let commands: Vec<Command> = scenario.commands(0.005);
    let mut out = Vec::new();
    let mut start = None;
    for (k, c) in commands.iter().enumerate() {
        sim.tick(c).expect("tick");
        out.push(sim.command().to_vec());
        if start.is_none() && sim.state().phase == Phase::Stepping {
            start = Some(k);
        }
        if start.is_some_and(|s| k + 1 - s == 1200) {
            break;
        }
    }
    assert!(!sim.observation().fell(), "the recorded run fell");
    let start = start.expect("turn-on-spot steps");
    assert!(sim.state().steps >= 1, "the window holds a step");
    Recording { window: start..out.len(), commands: out, last: sim.measurement().clone() }
}

/// A world replayed up to the start of the recording's stepping window.
fn at_window_start(config: &Config, settings: &SimSettings, rec: &Recording) -> World {
    let mut w = fresh_world(config, settings);
    for c in &rec.commands[..rec.window.start] {
        w.step(c).expect("step");
    }
    w
}

fn standing(c: &mut Criterion, name: &str, config: &Config, settings: &SimSettings) {
    let mut world = fresh_world(config, settings);
    let command = world.command().to_vec();
    // Past the start-up transient, as in a running session.
    for _ in 0..200 {
        world.step(&command).expect("step");
    }
    c.bench_function(name, |b| {
        b.iter(|| {
            let m = world.step(black_box(&command)).expect("step");
            black_box(m.total_normal_force);
        })
    });
    assert!(world.measurement().fall.is_none(), "{name}: the robot fell during the bench");
}

fn stepping(c: &mut Criterion, name: &str, config: &Config, settings: &SimSettings) {
    let rec = record(config, settings);
    // The replay is the recorded run, bit for bit.
    let mut check = at_window_start(config, settings, &rec);
    for cmd in &rec.commands[rec.window.clone()] {
        check.step(cmd).expect("step");
    }
    assert!(check.measurement() == &rec.last, "{name}: the replay differs from the recording");
    let mut world = at_window_start(config, settings, &rec);
    let mut next = rec.window.start;
    c.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                if next == rec.window.end {
                    world = at_window_start(config, settings, &rec);
                    next = rec.window.start;
                }
                let t = Instant::now();
                black_box(world.step(black_box(&rec.commands[next])).expect("step"));
                total += t.elapsed();
                next += 1;
            }
            total
        })
    });
    assert!(world.measurement().fall.is_none(), "{name}: the robot fell during the bench");
}

fn head_camera(c: &mut Criterion, config: &Config, settings: &SimSettings) {
    let (q, base) = initial(config);
    let world = World::new(
        Urdf::Text(&config.robot.urdf),
        settings.clone(),
        &q,
        &base,
        &Scene::hidden_object(),
    )
    .expect("world builds");
    let camera = headsteer::sim_rapier::CameraSettings::default();
    let mut image = headsteer::sim_rapier::Image::new();
    c.bench_function("sim_step/head_camera_160x120", |b| {
        b.iter(|| {
            world.render_link("head_camera", &camera, &mut image).expect("render");
            black_box(&image.rgb);
        })
    });
}

fn sim_step(c: &mut Criterion) {
    let config = Config::builtin().expect("config");
    let settings = SimulationSettings::for_config(&config).expect("settings").world;
    head_camera(c, &config, &settings);
    standing(c, "sim_step/standing", &config, &settings);
    stepping(c, "sim_step/stepping", &config, &settings);
    standing(c, "sim_step/standing_before", &config, &before(&settings));
    stepping(c, "sim_step/stepping_before", &config, &before(&settings));
}

criterion_group!(benches, sim_step);
criterion_main!(benches);
