//! Benchmarks of `zmp_preview`: gain computation (Riccati + N = 320 preview gains) and one
//! streaming tick of the walker while walking.
//!
//! Run: `cargo bench --bench zmp_preview`.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use zmp_preview::{
    ComState, Feet, Foot, Footstep, GaitSettings, PreviewGains, PreviewSettings, PreviewWalker,
};

fn gains(c: &mut Criterion) {
    let settings = PreviewSettings::default();
    c.bench_function("zmp_preview/gains_n320", |b| {
        b.iter(|| PreviewGains::compute(black_box(&settings)).unwrap())
    });
}

fn tick(c: &mut Criterion) {
    let gains = Arc::new(PreviewGains::compute(&PreviewSettings::default()).unwrap());
    let feet = Feet::side_by_side(Vector2::zeros(), 0.0, 0.19);
    let gait = GaitSettings::default();
    let new_walker = || {
        PreviewWalker::new(gains.clone(), &gait, ComState::at_rest(Vector2::zeros()), feet).unwrap()
    };
    let mut walker = new_walker();
    let mut steps = 0usize;
    c.bench_function("zmp_preview/tick_walking", |b| {
        b.iter(|| {
            // Keep three steps ahead (as a stepper would), so every tick is mid-walk; the
            // occasional push is part of the measured loop but rare (one per 180 ticks).
            if walker.remaining_steps() < 3 {
                steps += 1;
                let x = 0.2 * steps as f64;
                let (foot, y) =
                    if steps % 2 == 1 { (Foot::Right, -0.095) } else { (Foot::Left, 0.095) };
                walker.push_footstep(Footstep::new(foot, x, y, 0.0)).unwrap();
            }
            black_box(walker.tick())
        })
    });
}

criterion_group!(benches, gains, tick);
criterion_main!(benches);
