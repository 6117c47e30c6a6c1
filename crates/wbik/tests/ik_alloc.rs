//! After the first ticks (which size the workspace and build the QP solvers for the shapes
//! met), the IK's own code does not allocate. The one exception is inside Clarabel: each of
//! its solves (only levels with active bounds) resets its internal timers, which allocates
//! one small block; the test counts those exactly.

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use wbik::Data;
use wbik::ik::{IkSettings, PaperStack, StackSettings};

#[test]
fn steady_ticks_do_not_allocate() {
    let robot = wbik::builtin::hrp2c().unwrap();
    let (mut base, mut q) = robot.config.half_sitting(&robot.model).unwrap();
    let mut stack =
        PaperStack::new(&robot, &base, &q, IkSettings::default(), &StackSettings::default())
            .unwrap();
    let mut data = Data::new(&robot.model);
    robot.model.forward_kinematics(&mut data, &base, &q).unwrap();
    let h0 = *data.frame_pose(robot.model.frame_id("HEAD_LINK1").unwrap());
    let target = |t: f64, amp: f64| {
        wbik::Pose::from_parts(
            Translation3::from(h0.translation.vector + Vector3::new(amp * t.sin(), 0.0, 0.0)),
            UnitQuaternion::from_euler_angles(0.0, 0.0, amp * t) * h0.rotation,
        )
    };
    for (amp, expect_bounds) in [(0.02, None), (1.5, Some(true))] {
        // Warm-up: the same motion, so every QP shape it needs exists.
        let mut bounded = false;
        for k in 0..200 {
            stack.set_head_target(target(k as f64 * 0.005, amp));
            stack.tick(&mut base, &mut q).unwrap();
        }
        let (b0, q0) = (base, q.clone());
        for k in 0..200 {
            stack.set_head_target(target(k as f64 * 0.005, amp));
            stack.tick(&mut base, &mut q).unwrap();
            bounded |= stack.ik().reports().iter().any(|r| r.constrained);
        }
        let (mut b, mut qq) = (b0, q0);
        let solves0 = stack.ik().qp_solves();
        let info = allocation_counter::measure(|| {
            for k in 0..200 {
                stack.set_head_target(target(k as f64 * 0.005, amp));
                stack.tick(&mut b, &mut qq).unwrap();
            }
        });
        if let Some(expect) = expect_bounds {
            assert_eq!(bounded, expect, "amplitude {amp}: bounds active as intended");
        }
        let solves = stack.ik().qp_solves() - solves0;
        println!("amplitude {amp}: {solves} Clarabel solves, {} allocations", info.count_total);
        assert_eq!(info.count_total, solves, "amplitude {amp}: allocations beyond Clarabel's");
        assert_eq!(info.count_current, 0, "nothing kept");
    }
}
