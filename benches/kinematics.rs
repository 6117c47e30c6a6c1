//! One control tick's kinematics on the built-in model: forward kinematics of every frame, the
//! centre of mass and its Jacobian, and the Jacobians of both soles and the head.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Matrix3xX, Matrix6xX};
use std::hint::black_box;
use wbik::{Data, builtin};

fn kinematics(c: &mut Criterion) {
    let robot = builtin::hrp2c().expect("built-in model");
    let model = &robot.model;
    let (base, mut q) = robot.config.half_sitting(model).expect("half-sitting");
    let (l, r) = robot.config.sole_ids(model).expect("soles");
    let head = model.frame_id(&robot.config.frames.head).expect("head");
    let mut data = Data::new(model);
    let mut jl = Matrix6xX::zeros(model.nv());
    let mut jr = Matrix6xX::zeros(model.nv());
    let mut jh = Matrix6xX::zeros(model.nv());
    let mut jc = Matrix3xX::zeros(model.nv());
    let mut k = 0u32;
    c.bench_function("kinematics", |b| {
        b.iter(|| {
            // A slightly different configuration each tick, as in the control loop.
            k = k.wrapping_add(1);
            q[13] = 1e-4 * f64::from(k % 100);
            model.forward_kinematics(&mut data, black_box(&base), black_box(&q)).unwrap();
            model.com_jacobian(&data, &mut jc).unwrap();
            model.frame_jacobian(&data, l, &mut jl).unwrap();
            model.frame_jacobian(&data, r, &mut jr).unwrap();
            model.frame_jacobian(&data, head, &mut jh).unwrap();
            black_box((&jl, &jr, &jh, &jc, data.com()));
        })
    });
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
