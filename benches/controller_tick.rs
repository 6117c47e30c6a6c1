//! One 5 ms tick of the whole controller (filter + stepper + IK + preview) on the built-in
//! model. Criterion times steering in place (the head moving, no step); a plain loop then
//! times every tick of the paper's scenarios and prints the median and p99 per phase
//! (steering, stepping, ...), next to the paper's 5 ms budget.

use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use headsteer::{Command, Config, Controller, Scenario};

fn steering(c: &mut Criterion) {
    let mut ctl = Controller::new(Config::builtin().expect("config")).expect("controller");
    let mut k = 0u64;
    c.bench_function("controller_tick/steering", |b| {
        b.iter(|| {
            k += 1;
            let t = k as f64 * 0.005;
            // Look around and bob the head: within the safe circle, so no step.
            let cmd = Command::new([
                0.0,
                0.0,
                0.2 * (0.5 * t).cos(),
                0.0,
                0.2 * (0.7 * t).cos(),
                0.3 * (0.3 * t).cos(),
            ]);
            black_box(ctl.tick(&cmd));
        })
    });
    assert_eq!(ctl.state().steps, 0, "the steering bench must not step");
}

fn per_phase() {
    let mut times: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for name in ["turn-on-spot", "find-hidden-object"] {
        let scenario = Scenario::builtin(name).expect("scenario");
        let mut ctl = Controller::new(Config::builtin().expect("config")).expect("controller");
        for cmd in scenario.commands(0.005) {
            let t0 = Instant::now();
            let phase = format!("{:?}", black_box(ctl.tick(&cmd)).phase);
            times.entry(phase).or_default().push(t0.elapsed().as_secs_f64() * 1e6);
        }
    }
    println!("controller tick per phase (turn-on-spot + find-hidden-object), budget 5000 µs:");
    for (phase, mut v) in times {
        v.sort_by(f64::total_cmp);
        let at = |p: f64| v[((v.len() - 1) as f64 * p) as usize];
        println!(
            "  {phase:<14} ticks {:>6}  median {:>7.1} µs  p99 {:>7.1} µs  max {:>8.1} µs",
            v.len(),
            at(0.5),
            at(0.99),
            v[v.len() - 1]
        );
    }
}

fn benches(c: &mut Criterion) {
    steering(c);
    per_phase();
}

criterion_group!(group, benches);
criterion_main!(group);
