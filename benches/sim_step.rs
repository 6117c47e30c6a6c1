//! One 5 ms control period of the built-in humanoid standing in half-sitting in the Rapier
//! world (all physics steps and solver sub-steps, contacts, measurement). Real-time factor =
//! 5 ms / median. `sim_step` uses the default settings; the others are the alternatives
//! compared in crates/sim_rapier/README.md.

use std::collections::BTreeMap;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sim_rapier::{Scene, SimSettings, Urdf, World};

fn standing_world(settings: SimSettings) -> (World, Vec<f64>) {
    let robot = wbik::builtin::hrp2c().expect("built-in model");
    let (base, _) = robot.config.half_sitting(&robot.model).expect("half-sitting");
    let q: BTreeMap<String, f64> =
        robot.config.half_sitting_deg.iter().map(|(k, v)| (k.clone(), v.to_radians())).collect();
    let mut world = World::new(Urdf::Text(&robot.urdf), settings, &q, &base, &Scene::empty())
        .expect("world builds");
    let command = world.command().to_vec();
    // Past the start-up transient, as in a running session.
    for _ in 0..200 {
        world.step(&command).expect("step");
    }
    (world, command)
}

fn bench(c: &mut Criterion, name: &str, settings: SimSettings) {
    let (mut world, command) = standing_world(settings);
    c.bench_function(name, |b| {
        b.iter(|| {
            let m = world.step(black_box(&command)).expect("step");
            black_box(m.total_normal_force);
        })
    });
    assert!(world.measurement().fall.is_none(), "{name}: the robot fell during the bench");
}

fn sim_step(c: &mut Criterion) {
    bench(c, "sim_step", SimSettings::default());
    let alt = |dt, substeps, iterations| {
        SimSettings::builder()
            .dt(dt)
            .substeps(substeps)
            .solver_iterations(iterations)
            .build()
            .expect("settings")
    };
    bench(c, "sim_step_1ms_steps", alt(0.001, 5, 1));
    bench(c, "sim_step_1ms_4iter", alt(0.001, 5, 4));
}

criterion_group!(benches, sim_step);
criterion_main!(benches);
