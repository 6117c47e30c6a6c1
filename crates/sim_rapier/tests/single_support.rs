//! Weight shift onto the left foot, then the right foot lifted and held in the air: the PD
//! gains and contacts hold the robot in single support, as the stepping controller needs.

mod common;

use common::{HOLD, LIFT, SETTLE, SHIFT, shift_and_lift, tilt, world};
use sim_rapier::{Foot, Scene, SimSettings};

fn shift_then_lift(settings: SimSettings) {
    let mut w = world(settings.clone(), &Scene::empty());
    let q0 = w.measurement().q.clone();
    let dt = settings.control_period();
    let mg = w.total_mass() * 9.81;
    let robot = wbik::builtin::hrp2c().unwrap();
    let (half_length, half_width) = (robot.config.feet.length / 2.0, robot.config.feet.width / 2.0);
    let (shift, lift) = (0.10, 0.04);
    let (mut airborne, mut longest, mut max_tilt, mut max_lift) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let end = SHIFT + SETTLE + LIFT + HOLD;
    for k in 0..(end / dt).round() as usize {
        let t = k as f64 * dt;
        let command = shift_and_lift(&w, &q0, t, shift, lift);
        let m = w.step(&command).unwrap().clone();
        assert!(m.fall.is_none(), "fell at {t:.3} s: {:?}", m.fall);
        max_tilt = max_tilt.max(tilt(&m));
        if t > SHIFT + SETTLE / 2.0 && t < SHIFT + SETTLE {
            // Shifted, both feet down: most of the weight on the left foot.
            assert!(
                m.feet[Foot::Left].force.z > 0.6 * mg,
                "t {t:.3}: left carries {}",
                m.feet[Foot::Left].force.z
            );
        }
        if m.feet[Foot::Right].in_contact {
            airborne = 0.0;
        } else {
            airborne += dt;
            longest = longest.max(airborne);
            // Single support: the whole weight on the left foot, its CoP inside the sole.
            let f = &m.feet[Foot::Left];
            assert!(
                (m.total_normal_force - mg).abs() < 0.05 * mg,
                "t {t:.3}: {}",
                m.total_normal_force
            );
            let cop =
                w.link_pose("l_sole").unwrap().inverse_transform_point(&f.cop.unwrap().into());
            assert!(cop.x.abs() < half_length && cop.y.abs() < half_width, "t {t:.3}: CoP {cop:?}");
            max_lift = max_lift.max(w.link_pose("r_sole").unwrap().translation.z);
        }
    }
    eprintln!(
        "single support: right foot up {:.3} s, {:.1} mm high, max tilt {:.2} deg",
        longest,
        max_lift * 1e3,
        max_tilt.to_degrees()
    );
    assert!(longest >= 0.5 + LIFT / 2.0, "right foot up only {longest} s");
    assert!(max_lift > 0.75 * lift, "right sole only {max_lift} m up");
    assert!(max_tilt < 2f64.to_radians(), "base tilted {max_tilt} rad");
}

#[test]
fn shifts_weight_and_holds_a_foot_up() {
    shift_then_lift(SimSettings::default());
}

#[test]
fn one_millisecond_steps_hold_a_foot_up_too() {
    shift_then_lift(
        SimSettings::builder().dt(0.001).substeps(5).solver_iterations(1).build().unwrap(),
    );
}
