//! `headsteer`: the demo and the command line.
//!
//! - `headsteer` (no arguments): the demo: the paper's three scenarios, a summary table.
//! - `headsteer run --scenario NAME [--world kinematic] [--model URDF --config TOML] [--json]`
//! - `headsteer scenarios`: the built-in scenarios.
//! - `headsteer model [--model URDF --config TOML]`: the robot's summary.
//!
//! Errors print one line on stderr and exit with status 1.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use headsteer::{Config, ControllerError, Scenario, Summary, run_kinematic};
use indicatif::{ProgressBar, ProgressStyle};

#[derive(Parser)]
#[command(name = "headsteer", version, about = "Steer a humanoid robot by its head")]
struct Cli {
    #[command(subcommand)]
    command: Option<Cmd>,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum World {
    /// The robot follows the controller's configuration exactly.
    Kinematic,
}

#[derive(clap::Args, Clone)]
struct RobotArgs {
    /// A robot URDF (with --config); default: the built-in HRP-2-class humanoid.
    #[arg(long, requires = "config")]
    model: Option<PathBuf>,
    /// The robot config TOML (its `urdf` entry is used unless --model is given).
    #[arg(long)]
    config: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a scenario.
    Run {
        /// Scenario name (see `headsteer scenarios`) or a path to a script file.
        #[arg(long)]
        scenario: String,
        /// The world the controller drives.
        #[arg(long, value_enum, default_value = "kinematic")]
        world: World,
        #[command(flatten)]
        robot: RobotArgs,
        /// Print one JSON object with the run's measurements on stdout.
        #[arg(long)]
        json: bool,
    },
    /// List the built-in scenarios.
    Scenarios,
    /// Print the robot's summary.
    Model {
        #[command(flatten)]
        robot: RobotArgs,
    },
}

fn load_config(robot: &RobotArgs) -> Result<Config, ControllerError> {
    match (&robot.model, &robot.config) {
        (Some(urdf), Some(cfg)) => Config::load_with_urdf(urdf, cfg),
        (None, Some(cfg)) => Config::load(cfg),
        _ => Config::builtin(),
    }
}

fn load_scenario(name: &str) -> Result<Scenario, ControllerError> {
    if Scenario::names().any(|n| n == name) {
        return Scenario::builtin(name);
    }
    let path = PathBuf::from(name);
    if path.exists() {
        let text = std::fs::read_to_string(&path)
            .map_err(|e| ControllerError::Scenario(format!("{}: {e}", path.display())))?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("script");
        return Scenario::parse(stem, &text);
    }
    Scenario::builtin(name)
}

fn progress_bar(label: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{prefix:>20} [{bar:30}] {percent:>3}%")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix(label.to_string());
    bar
}

fn run_one(config: Config, scenario: &Scenario) -> Result<Summary, ControllerError> {
    let bar = progress_bar(&scenario.name);
    let (summary, _) = run_kinematic(config, scenario, |f| bar.set_position((f * 1000.0) as u64))?;
    bar.finish_and_clear();
    Ok(summary)
}

fn table(rows: &[Summary]) {
    println!(
        "{:<20} {:>7} {:>6} {:>9} {:>9} {:>9} {:>11} {:>6} {:>5}",
        "scenario",
        "time s",
        "steps",
        "turned °",
        "walked m",
        "CoM drop",
        "ZMP margin",
        "limits",
        "fell"
    );
    for s in rows {
        println!(
            "{:<20} {:>7.1} {:>6} {:>9.1} {:>9.3} {:>9.3} {:>11.3} {:>6} {:>5}",
            s.scenario,
            s.duration_s,
            s.steps,
            s.turned_rad.to_degrees(),
            s.base_displacement_m,
            s.com_height_drop_m,
            s.min_zmp_margin_m,
            s.joint_limit_violations,
            if s.fell { "yes" } else { "no" }
        );
    }
}

fn demo() -> Result<(), ControllerError> {
    println!(
        "headsteer demo: the three scenarios of Sreenivasa et al. (IROS 2009), kinematic world\n"
    );
    let mut rows = Vec::new();
    for name in Scenario::names() {
        let scenario = Scenario::builtin(name)?;
        rows.push(run_one(Config::builtin()?, &scenario)?);
    }
    table(&rows);
    println!(
        "\npass marks: turn 360° ± 10° in ≤ 11 steps; walk ≥ 1.5 m and turn 180° ± 20°; CoM drop ≥ 0.12 m"
    );
    Ok(())
}

fn model_summary(config: &Config) -> Result<(), ControllerError> {
    let robot = &config.robot;
    let m = &robot.model;
    let (base, q) = robot.config.half_sitting(m)?;
    let mut data = wbik::Data::new(m);
    m.forward_kinematics(&mut data, &base, &q)?;
    let (l, r) = robot.config.sole_ids(m)?;
    let com = data.com();
    let spacing =
        (data.frame_pose(l).translation.vector - data.frame_pose(r).translation.vector).norm();
    println!("robot            {}", robot.config.name);
    println!("actuated joints  {}", m.nq());
    println!("frames           {}", m.frames().len());
    println!("total mass       {:.2} kg", m.total_mass());
    println!(
        "half-sitting     waist {:.4} m, CoM height {:.4} m, feet {spacing:.3} m apart",
        base.translation.z, com.z
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => demo(),
        Some(Cmd::Scenarios) => {
            for name in Scenario::names() {
                match Scenario::builtin(name) {
                    Ok(s) => println!("{name:<20} {:>5.1} s  {}", s.duration(), s.description),
                    Err(e) => println!("{name:<20} (broken: {e})"),
                }
            }
            Ok(())
        }
        Some(Cmd::Model { robot }) => load_config(&robot).and_then(|c| model_summary(&c)),
        Some(Cmd::Run { scenario, world: World::Kinematic, robot, json }) => load_config(&robot)
            .and_then(|config| {
                let scenario = load_scenario(&scenario)?;
                let summary = run_one(config, &scenario)?;
                if json {
                    let text = serde_json::to_string(&summary)
                        .map_err(|e| ControllerError::Scenario(e.to_string()))?;
                    println!("{text}");
                } else {
                    table(&[summary]);
                }
                Ok(())
            }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("headsteer: {e}");
            ExitCode::FAILURE
        }
    }
}
