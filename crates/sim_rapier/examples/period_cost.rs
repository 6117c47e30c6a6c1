//! Time per 5 ms control period of the built-in hrp2c standing in half-sitting, for the MuJoCo
//! comparison (`benches/mujoco_reference.py`) and instruction counts under callgrind:
//!
//! ```sh
//! cargo run --release -p sim_rapier --example period_cost -- [PERIODS]
//! ```
//!
//! Prints one line: `rapier_ms_per_period <median ms> periods <n>`.

use std::collections::BTreeMap;
use std::time::Instant;

use sim_rapier::{Scene, SimSettings, Urdf, World};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let periods: usize = std::env::args().nth(1).map(|a| a.parse()).transpose()?.unwrap_or(1000);
    let robot = wbik::builtin::hrp2c()?;
    let (base, _) = robot.config.half_sitting(&robot.model)?;
    let q: BTreeMap<String, f64> =
        robot.config.half_sitting_deg.iter().map(|(k, v)| (k.clone(), v.to_radians())).collect();
    let mut settings = SimSettings::from_toml_str(&robot.config.source)?;
    let extra: Vec<String> = std::env::args().skip(2).collect();
    if !extra.is_empty() {
        settings = SimSettings::from_toml_str(&format!("[simulation]\n{}\n", extra.join("\n")))?;
    }
    let mut world = World::new(Urdf::Text(&robot.urdf), settings, &q, &base, &Scene::empty())?;
    let command = world.command().to_vec();
    // Past the start-up transient, as in a running session.
    for _ in 0..200 {
        world.step(&command)?;
    }
    let mut times = Vec::with_capacity(periods);
    for _ in 0..periods {
        let t = Instant::now();
        world.step(&command)?;
        times.push(t.elapsed().as_secs_f64());
    }
    if world.measurement().fall.is_some() {
        return Err("the robot fell".into());
    }
    times.sort_by(f64::total_cmp);
    let median = times.get(periods / 2).copied().unwrap_or(f64::NAN);
    println!("rapier_ms_per_period {:.4} periods {periods}", median * 1e3);
    Ok(())
}
