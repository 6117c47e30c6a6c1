//! `headsteer` command line. Until the controller lands, the demo prints the built-in robot's
//! summary and times its per-tick kinematics.

use std::process::ExitCode;
use std::time::Instant;

use nalgebra::{Matrix3xX, Matrix6xX};
use wbik::{Data, Robot, builtin};

fn summary(robot: &Robot) -> Result<(), wbik::ModelError> {
    let m = &robot.model;
    let (base, q) = robot.config.half_sitting(m)?;
    let mut data = Data::new(m);
    m.forward_kinematics(&mut data, &base, &q)?;
    let (l, r) = robot.config.sole_ids(m)?;
    let head = m.frame_id(&robot.config.frames.head)?;
    let (pl, pr) = (data.frame_pose(l).translation.vector, data.frame_pose(r).translation.vector);
    let com = data.com();
    println!("robot            {}", robot.config.name);
    println!("actuated joints  {}", m.nq());
    println!("frames           {}", m.frames().len());
    println!("total mass       {:.2} kg", m.total_mass());
    println!(
        "half-sitting     waist {:.4} m, CoM ({:.4}, {:.4}, {:.4}) m",
        base.translation.z, com.x, com.y, com.z
    );
    println!(
        "                 head {:.4} m, feet {:.4} m apart",
        data.frame_pose(head).translation.z,
        (pl - pr).norm()
    );

    let (mut jl, mut jr, mut jh) =
        (Matrix6xX::zeros(m.nv()), Matrix6xX::zeros(m.nv()), Matrix6xX::zeros(m.nv()));
    let mut jc = Matrix3xX::zeros(m.nv());
    let n = 200_000;
    let t0 = Instant::now();
    for _ in 0..n {
        m.forward_kinematics(&mut data, &base, &q)?;
        m.com_jacobian(&data, &mut jc)?;
        m.frame_jacobian(&data, l, &mut jl)?;
        m.frame_jacobian(&data, r, &mut jr)?;
        m.frame_jacobian(&data, head, &mut jh)?;
    }
    let per = t0.elapsed().as_secs_f64() / f64::from(n) * 1e6;
    println!(
        "kinematics tick  {per:.2} µs (FK of all frames, CoM + Jacobian, 3 frame Jacobians; mean of {n})"
    );
    Ok(())
}

fn main() -> ExitCode {
    let robot = match builtin::hrp2c() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("headsteer: {e}");
            return ExitCode::FAILURE;
        }
    };
    match summary(&robot) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("headsteer: {e}");
            ExitCode::FAILURE
        }
    }
}
