//! The robot matrix (issue 16): hrp2c, TALOS and Unitree G1 (example-robot-data 6.0.0,
//! unmodified URDFs) with the configs `headsteer robot init` guesses, no hand edits; the three
//! scenarios played by the closed-loop operator in both worlds, and a short random-steering
//! soak in Rapier. What every robot must do: no fall, the scenario done (turned, walked, looked:
//! the pass marks of each scenario), in Rapier the object seen and the measured CoP inside the
//! support polygon at every tick. The numbers are printed for the README's table; the marks a
//! robot does not meet yet are listed in the README and checked here as they stand: hrp2c
//! and TALOS meet every pass mark in both worlds; G1 does not yet (README, issue 16).

#[path = "../crates/urdf_load/tests/support/robot_data.rs"]
mod robot_data;

use headsteer::sim::soak::{self, SoakSettings};
use headsteer::{
    Config, Controller, Kinematic, Operator, Runner, Simulation, SimulationSettings, Summary,
    scenario_scene,
};

use controller::marks::{LANDING_ERROR_M, SUPPORT_SLIP_M};

fn guessed(relative: &str) -> Config {
    let (path, _) = robot_data::urdf(relative);
    headsteer::robot_init::load_guessed(&path, &[]).unwrap().0
}

fn robots() -> Vec<(&'static str, Config)> {
    vec![
        ("hrp2c", Config::builtin().unwrap()),
        ("TALOS", guessed(robot_data::TALOS)),
        ("G1", guessed(robot_data::G1)),
    ]
}

/// The robots that meet every pass mark of every scenario, in both worlds.
const PASSING: [&str; 2] = ["hrp2c", "TALOS"];

const SCENARIOS: [&str; 3] = ["turn-on-spot", "find-hidden-object", "look-under-table"];
const MAX_TIME: f64 = headsteer::OPERATOR_MAX_TIME;

fn kinematic(config: &Config, scenario: &str) -> Summary {
    let mut runner = Runner::new(Controller::new(config.clone()).unwrap(), Kinematic);
    let mut op = Operator::for_scenario(scenario).unwrap();
    runner.run_operator(scenario, &mut op, MAX_TIME, &mut []).unwrap()
}

fn rapier(config: &Config, scenario: &str) -> Summary {
    let settings = SimulationSettings::for_config(config).unwrap();
    let scene = scenario_scene(scenario, &config.robot).unwrap();
    let mut sim = Simulation::new(config.clone(), settings, &scene).unwrap();
    let mut op = Operator::for_scenario(scenario).unwrap();
    sim.runner_mut().run_operator(scenario, &mut op, MAX_TIME, &mut []).unwrap()
}

fn mark(s: &Summary, name: &str) -> bool {
    s.pass_marks.iter().find(|m| m.name == name).is_some_and(|m| m.passed)
}

fn line(robot: &str, s: &Summary) -> String {
    let failed: Vec<String> = s
        .pass_marks
        .iter()
        .filter(|m| !m.passed)
        .map(|m| format!("{} {:.3}", m.name, m.value))
        .collect();
    format!(
        "{robot:6} {:8} {:20} {:6.1} s {:3} steps turned {:6.1}° walked {:5.2} m drop {:5.3} m \
         CoP {:>7} mm no-contact {:3} seen {:?} passed {} {failed:?}",
        s.world,
        s.scenario,
        s.duration_s,
        s.steps,
        s.turned_rad.to_degrees(),
        s.base_displacement_m,
        s.com_height_drop_m,
        s.min_cop_margin_m.map_or("-".into(), |m| format!("{:.1}", m * 1e3)),
        s.no_contact_ticks,
        s.object_visible,
        s.passed
    )
}

/// What every robot does in every scenario, in either world.
fn common(robot: &str, s: &Summary) {
    assert!(!s.fell, "{robot} {}: fell at {:?} s: {:?}", s.scenario, s.fall_time_s, s.fall_reason);
    // The controller's own steps never fail; in Rapier a failure is a measured miss (a
    // landing off its plan, a sliding support foot), and every such miss was reported.
    let missed = s.max_landing_error_m.is_some_and(|m| m > LANDING_ERROR_M)
        || s.max_support_slip_m > SUPPORT_SLIP_M;
    assert_eq!(s.failures > 0, missed, "{robot} {}: {} failures", s.scenario, s.failures);
    assert!(s.min_zmp_margin_m > 0.0, "{robot} {}: planned ZMP left the polygon", s.scenario);
    match s.scenario.as_str() {
        "turn-on-spot" => assert!(mark(s, "turned_deg"), "{robot}: {}", line(robot, s)),
        "find-hidden-object" => assert!(mark(s, "walked_m"), "{robot}: {}", line(robot, s)),
        _ => {}
    }
    if s.world == "rapier" {
        // The measured CoP inside the support polygon at every tick with a foot down.
        assert!(s.min_cop_margin_m.unwrap() > 0.0, "{robot}: {}", line(robot, s));
        if s.scenario != "turn-on-spot" {
            assert_eq!(s.object_visible, Some(true), "{robot}: {}", line(robot, s));
        }
    }
}

#[test]
fn every_robot_plays_the_scenarios_in_the_kinematic_world() {
    for (robot, config) in robots() {
        for scenario in SCENARIOS {
            let s = kinematic(&config, scenario);
            println!("{}", line(robot, &s));
            common(robot, &s);
            if PASSING.contains(&robot) {
                assert!(s.passed, "{}", line(robot, &s));
            }
        }
    }
}

#[test]
fn every_robot_plays_the_scenarios_in_the_rapier_world() {
    // One thread a robot: three robots on the machine's cores.
    let results: Vec<Vec<(String, Summary)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = robots()
            .into_iter()
            .map(|(robot, config)| {
                scope.spawn(move || {
                    SCENARIOS.iter().map(|s| (robot.to_string(), rapier(&config, s))).collect()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (robot, s) in results.iter().flatten() {
        println!("{}", line(robot, s));
    }
    for (robot, s) in results.iter().flatten() {
        common(robot, s);
        if PASSING.contains(&robot.as_str()) {
            assert!(s.passed, "{}", line(robot, s));
        }
    }
}

#[test]
fn every_robot_survives_random_steering_in_rapier() {
    for (robot, config) in robots().into_iter().skip(1) {
        let settings = SimulationSettings::for_config(&config).unwrap();
        let plan = SoakSettings::builder().sessions(2).duration(20.0).threads(2).build().unwrap();
        let reports = soak::run_soak(&config, &settings, &plan, |_| {}).unwrap();
        for r in &reports {
            println!(
                "{robot} soak seed {}: {} steps, fall {:?}, CoP margin {:.1} mm",
                r.seed,
                r.steps,
                r.fall_time_s,
                r.min_cop_margin_m * 1e3
            );
            assert!(r.fall_time_s.is_none(), "{robot} seed {} fell: {:?}", r.seed, r.fall);
            assert!(r.steps > 0, "{robot} seed {}: never stepped", r.seed);
        }
    }
}

/// The session of the humanoid sweep where a measured CoP was metres off the feet: TALOS,
/// seed 4, safe radius 0.09 m, αx 0.14 m, αy 0.1789 m, β 0, the knee model guessed before it
/// was measured. On one tick a solver contact's anchors of the right foot's mesh hull put its
/// CoP at (3.2, 3.2) m, 4.5 m outside the support polygon; the world now takes such a
/// contact's tracked point on the foot. Every foot CoP lies on its sole's foot, every margin
/// within a few centimetres of the polygon. Run with the mesh feet alone (`flat_soles` off),
/// as then: the sole plates change the contacts.
#[test]
fn talos_cop_stays_under_its_feet_in_the_session_that_found_the_stray_contact() {
    let mut config = guessed(robot_data::TALOS);
    let p = &mut config.stepping;
    (p.safe_radius, p.alpha_x, p.alpha_y, p.beta_x, p.beta_y) = (0.09, 0.14, 0.1789, 0.0, 0.0);
    (p.knee_forward, p.knee_radius) = (0.1383, 0.0691);
    let (seed, duration) = (4, 30.0);
    let dt = config.controller.dt;
    let shoves = soak::robot_pushes(seed, duration, &config.robot);
    let mut settings = SimulationSettings::for_config(&config).unwrap();
    // The feet as they were then: the mesh hulls alone, without the sole plates.
    settings.world.flat_soles = false;
    let mut sim =
        Simulation::new(config, settings, &headsteer::sim_rapier::Scene::empty()).unwrap();
    let user = controller::random::RandomUser::new(seed, duration, sim.state());
    let mut worst = f64::INFINITY;
    for k in 1..=(duration / dt) as usize {
        let t = (k - 1) as f64 * dt;
        sim.world_mut().set_base_force(&controller::random::Push::force_at(&shoves, t)).unwrap();
        let command = user.command(k as f64 * dt, sim.state());
        let o = sim.tick(&command).unwrap();
        for (f, cop) in o.cop_feet.iter().enumerate() {
            if let Some(c) = cop {
                let d = (c - o.soles[f].position.xy()).norm();
                assert!(d < 0.2, "t = {:.3} s: foot {f}'s CoP {d:.3} m from its sole", o.time);
            }
        }
        if o.cop_margin.is_finite() {
            worst = worst.min(o.cop_margin);
        }
        assert!(o.fall.is_none(), "fell at {:.3} s", o.time);
    }
    assert!(worst > -0.05, "worst CoP margin {worst} m");
}
