//! One tick of the paper's strict stack (feet > CoM > head > posture, joint limits in every
//! level) on the built-in model, the head target moving every tick. Two regimes: steering
//! inside the reach (bounds inactive: the null-space path alone) and the head pushed past its
//! reach and joint limits (bounds active: Clarabel on the bounded levels). After criterion's
//! estimate, a plain loop prints the median and p99 of single ticks.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use wbik::ik::{IkSettings, PaperStack, StackSettings};
use wbik::{Data, Pose, builtin};

struct Bench {
    stack: PaperStack,
    base: Pose,
    q: Vec<f64>,
    head0: Pose,
    k: u64,
    amp: f64,
}

impl Bench {
    fn new(amp: f64) -> Bench {
        let robot = builtin::hrp2c().expect("built-in model");
        let (base, q) = robot.config.half_sitting(&robot.model).expect("half-sitting");
        let mut data = Data::new(&robot.model);
        robot.model.forward_kinematics(&mut data, &base, &q).expect("fk");
        let head0 = *data.frame_pose(robot.model.frame_id("HEAD_LINK1").expect("head"));
        let stack =
            PaperStack::new(&robot, &base, &q, IkSettings::default(), &StackSettings::default())
                .expect("stack");
        let mut b = Bench { stack, base, q, head0, k: 0, amp };
        for _ in 0..400 {
            b.tick();
        }
        b
    }

    fn tick(&mut self) {
        self.k += 1;
        let t = self.k as f64 * 0.005;
        let a = self.amp;
        let target = Pose::from_parts(
            Translation3::from(
                self.head0.translation.vector
                    + Vector3::new(
                        a * (0.7 * t).sin(),
                        0.6 * a * (0.5 * t).sin(),
                        -0.3 * a * (0.3 * t).sin().abs(),
                    ),
            ),
            UnitQuaternion::from_euler_angles(0.0, a * (0.4 * t).sin(), 2.0 * a * (0.6 * t).sin())
                * self.head0.rotation,
        );
        self.stack.set_head_target(target);
        self.stack.tick(&mut self.base, &mut self.q).expect("tick");
        black_box(&self.q);
    }
}

fn percentiles(name: &str, b: &mut Bench) {
    let mut times: Vec<f64> = (0..5000)
        .map(|_| {
            let t0 = Instant::now();
            b.tick();
            t0.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let bounded = b.stack.ik().reports().iter().filter(|r| r.constrained).count();
    println!(
        "{name}: median {:.1} µs, p99 {:.1} µs, max {:.1} µs over 5000 ticks (last tick: {bounded} bounded levels)",
        times[2500], times[4950], times[4999]
    );
}

fn ik_tick(c: &mut Criterion) {
    for (name, amp) in [("ik_tick/steering", 0.05), ("ik_tick/limits", 0.6)] {
        let mut b = Bench::new(amp);
        c.bench_function(name, |bench| bench.iter(|| b.tick()));
        percentiles(name, &mut b);
    }
}

criterion_group!(benches, ik_tick);
criterion_main!(benches);
