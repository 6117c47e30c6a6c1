//! `headsteer`: the demo and the command line.
//!
//! - `headsteer` (no arguments) or `headsteer demo [--out DIR]`: the demo: the paper's three
//!   scenarios, a summary table; their MCAP logs and figures go to `out/` (or DIR).
//! - `headsteer run --scenario NAME [--world kinematic] [--model URDF --config TOML] [--json]
//!   [--log FILE.mcap]`
//! - `headsteer replay FILE.mcap`: re-runs a logged run and checks every state bit for bit.
//! - `headsteer plot FILE.mcap --out DIR`: the paper's figures of a logged run, PNG and SVG.
//! - `headsteer scenarios`: the built-in scenarios.
//! - `headsteer model [--model URDF --config TOML]`: the robot's summary.
//!
//! Errors print one line on stderr and exit with status 1.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use headsteer::{
    Config, ControllerError, LogSettings, Scenario, Summary, plot, replay, run_kinematic,
    run_kinematic_logged,
};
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
        /// Record the run into this MCAP file (opens in Foxglove; `headsteer replay` checks it).
        #[arg(long, value_name = "FILE.mcap")]
        log: Option<PathBuf>,
    },
    /// The demo (also the default): the three scenarios, their logs and figures.
    Demo {
        /// Output folder for the logs and figures.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
    },
    /// Re-run a logged run from its inputs and stored config; check every state bit for bit.
    Replay {
        /// The MCAP log.
        #[arg(value_name = "FILE.mcap")]
        file: PathBuf,
    },
    /// Draw the paper's figures of a logged run (PNG and SVG).
    Plot {
        /// The MCAP log.
        #[arg(value_name = "FILE.mcap")]
        file: PathBuf,
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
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

type CliResult<T> = Result<T, Box<dyn std::error::Error>>;

fn run_one(config: Config, scenario: &Scenario, log: Option<&Path>) -> CliResult<Summary> {
    let bar = progress_bar(&scenario.name);
    let set = |f: f64| bar.set_position((f * 1000.0) as u64);
    let (summary, _) = match log {
        None => run_kinematic(config, scenario, set)?,
        Some(path) => run_kinematic_logged(config, scenario, path, LogSettings::default(), set)?,
    };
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

fn demo(out: &Path) -> CliResult<()> {
    println!(
        "headsteer demo: the three scenarios of Sreenivasa et al. (IROS 2009), kinematic world\n"
    );
    let mut rows = Vec::new();
    let mut logs = Vec::new();
    for name in Scenario::names() {
        let scenario = Scenario::builtin(name)?;
        let log = out.join(format!("{name}.mcap"));
        rows.push(run_one(Config::builtin()?, &scenario, Some(&log))?);
        logs.push((name, log));
    }
    table(&rows);
    println!(
        "\npass marks: turn 360° ± 10° in ≤ 11 steps; walk ≥ 1.5 m and turn 180° ± 20°; CoM drop ≥ 0.12 m"
    );
    let figures = out.join("figures");
    let mut drawn = 0;
    for (name, log) in &logs {
        match plot::plot_file(log, figures.join(name)) {
            Ok(files) => drawn += files.len(),
            // Figures need a system font; the logs are written either way.
            Err(e) => {
                eprintln!("headsteer: figures skipped: {e}");
                break;
            }
        }
    }
    let files: Vec<String> = logs.iter().map(|(_, l)| l.display().to_string()).collect();
    println!("\nlogs (open in Foxglove; check with `headsteer replay FILE`): {}", files.join(", "));
    if drawn > 0 {
        println!("figures ({drawn} files, PNG and SVG): {}/<scenario>/", figures.display());
    }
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
    let result: CliResult<()> = match cli.command {
        None => demo(Path::new("out")),
        Some(Cmd::Demo { out }) => demo(&out),
        Some(Cmd::Replay { file }) => {
            replay::replay_file(&file).map(|r| println!("{r}")).map_err(Into::into)
        }
        Some(Cmd::Plot { file, out }) => plot::plot_file(&file, &out)
            .map(|files| {
                for f in files {
                    println!("{}", f.display());
                }
            })
            .map_err(Into::into),
        Some(Cmd::Scenarios) => {
            for name in Scenario::names() {
                match Scenario::builtin(name) {
                    Ok(s) => println!("{name:<20} {:>5.1} s  {}", s.duration(), s.description),
                    Err(e) => println!("{name:<20} (broken: {e})"),
                }
            }
            Ok(())
        }
        Some(Cmd::Model { robot }) => {
            load_config(&robot).and_then(|c| model_summary(&c)).map_err(Into::into)
        }
        Some(Cmd::Run { scenario, world: World::Kinematic, robot, json, log }) => {
            load_config(&robot).map_err(Into::into).and_then(|config| {
                let scenario = load_scenario(&scenario)?;
                let summary = run_one(config, &scenario, log.as_deref())?;
                if json {
                    let text = serde_json::to_string(&summary)
                        .map_err(|e| ControllerError::Scenario(e.to_string()))?;
                    println!("{text}");
                } else {
                    table(&[summary]);
                }
                Ok(())
            })
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("headsteer: {e}");
            ExitCode::FAILURE
        }
    }
}
