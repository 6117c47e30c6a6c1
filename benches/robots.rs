//! Each robot of the matrix (hrp2c; TALOS and Unitree G1 from example-robot-data 6.0.0, with
//! the configs `headsteer robot init` guesses): one controller tick (filter, stepper, IK,
//! preview) while steering in place, and one whole 5 ms tick in the Rapier world (controller,
//! stabilizer, the world's period) standing with the head steered the same way.
//! `cargo bench --bench robots`.

#[path = "../crates/urdf_load/tests/support/robot_data.rs"]
mod robot_data;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use headsteer::{Command, Config, Controller, Simulation, SimulationSettings};

fn guessed(relative: &str) -> Config {
    let (path, _) = robot_data::urdf(relative);
    headsteer::robot_init::load_guessed(&path, &[]).expect("guessed config").0
}

/// Looking around and bobbing the head, inside the safe circle (no step).
fn look_around(k: u64) -> Command {
    let t = k as f64 * 0.005;
    Command::new([
        0.0,
        0.0,
        0.2 * (0.5 * t).cos(),
        0.0,
        0.2 * (0.7 * t).cos(),
        0.3 * (0.3 * t).cos(),
    ])
}

fn robots(c: &mut Criterion) {
    let mut group = c.benchmark_group("robots");
    group.measurement_time(Duration::from_secs(4)).sample_size(30);
    for (name, config) in [
        ("hrp2c", Config::builtin().expect("config")),
        ("talos", guessed(robot_data::TALOS)),
        ("g1", guessed(robot_data::G1)),
    ] {
        let mut ctl = Controller::new(config.clone()).expect("controller");
        let mut k = 0u64;
        group.bench_function(format!("{name}/controller_tick"), |b| {
            b.iter(|| {
                k += 1;
                black_box(ctl.tick(&look_around(k)));
            })
        });
        let settings = SimulationSettings::for_config(&config).expect("settings");
        let mut sim = Simulation::new(config, settings, &Default::default()).expect("world");
        let mut k = 0u64;
        group.bench_function(format!("{name}/rapier_tick"), |b| {
            b.iter(|| {
                k += 1;
                black_box(sim.tick(&look_around(k)).expect("tick"));
            })
        });
        assert!(sim.observation().fall.is_none(), "{name} fell in the bench");
    }
    group.finish();
}

criterion_group!(benches, robots);
criterion_main!(benches);
