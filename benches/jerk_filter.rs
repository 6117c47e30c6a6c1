//! Cost of the minimum-jerk filter: one 6-axis tick per discretisation and a 1000-tick run.

use criterion::{Criterion, criterion_group, criterion_main};
use jerk_filter::{Discretization, FilterSettings, Horizon, MinJerkFilter};
use std::hint::black_box;

/// A full-scale mouse command that changes every tick (constant horizon).
fn smooth_command(k: usize) -> [f64; 6] {
    let t = k as f64 * 0.005;
    std::array::from_fn(|i| (3.0 * t + i as f64).sin())
}

/// Targets that jump every 60 ticks, each axis at another phase: every tick every axis is at a
/// different time-to-go, so the receding exact form computes six exponentials (its worst case).
fn jumping_command(k: usize) -> [f64; 6] {
    std::array::from_fn(|i| if ((k + 7 * i) / 60).is_multiple_of(2) { 1.0 } else { -1.0 })
}

fn filter(discretization: Discretization, horizon: Horizon) -> MinJerkFilter {
    let settings = FilterSettings { discretization, horizon, ..Default::default() };
    MinJerkFilter::new(settings).expect("default settings are valid")
}

fn bench(c: &mut Criterion) {
    let cases = [
        ("step6/constant/paper", Discretization::Paper, Horizon::Constant),
        ("step6/constant/exact", Discretization::Exact, Horizon::Constant),
        ("step6/receding/paper", Discretization::Paper, Horizon::Receding),
        ("step6/receding/exact", Discretization::Exact, Horizon::Receding),
    ];
    for (name, discretization, horizon) in cases {
        // Precomputed, so that only the filter is timed.
        let commands: Vec<[f64; 6]> = match horizon {
            Horizon::Constant => (0..1000).map(smooth_command).collect(),
            Horizon::Receding => (0..1200).map(jumping_command).collect(),
        };
        let mut f = filter(discretization, horizon);
        let mut k = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % commands.len();
                black_box(f.step(black_box(&commands[k])).expect("finite")[0])
            })
        });
    }
    let commands: Vec<[f64; 6]> = (0..1000).map(smooth_command).collect();
    for (name, discretization) in [
        ("run1000/constant/paper", Discretization::Paper),
        ("run1000/constant/exact", Discretization::Exact),
    ] {
        let mut f = filter(discretization, Horizon::Constant);
        c.bench_function(name, |b| {
            b.iter(|| {
                let mut sum = 0.0;
                for u in &commands {
                    sum += f.step(black_box(u)).expect("finite")[0];
                }
                black_box(sum)
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
