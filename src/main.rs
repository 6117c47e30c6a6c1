//! `headsteer`: the demo and the command line.
//!
//! - `headsteer` (no arguments) or `headsteer demo [--out DIR] [--world rapier|kinematic]`: the
//!   demo: the paper's three scenarios in the Rapier world, a summary table; their MCAP logs
//!   and figures go to `out/` (or DIR).
//! - `headsteer run --scenario NAME [--world kinematic|rapier] [--model URDF --config TOML]
//!   [--json] [--log FILE.mcap]`
//! - `headsteer soak [--sessions N] [--duration S] [--seed K] [--threads T] [--no-pushes]
//!   [--paper-steps]`:
//!   seeded random steering sessions in the Rapier world; falls, worst CoP margin, time.
//! - `headsteer replay FILE.mcap`: re-runs a logged run (kinematic or Rapier world) and checks
//!   every state bit for bit.
//! - `headsteer plot FILE.mcap [--out DIR]`: the paper's figures of a logged run, PNG and SVG
//!   (default folder: `FILE.figures/` next to the log).
//! - `headsteer scenarios`: the built-in scenarios.
//! - `headsteer model [--model URDF --config TOML]`: the robot's summary.
//! - `headsteer live [--world kinematic|rapier] [--model URDF --config TOML] [--log FILE.mcap]
//!   [--duration S] [--prefix NAME] [--json]`: steer live over iceoryx2 (docs/live.md).
//! - `headsteer mouse [--keyboard | --evdev [DEVICE] | --spacenavd [SOCKET]] [--config TOML]
//!   [--prefix NAME]`: publish a 3D mouse or the keyboard to `headsteer live`.
//!
//! Errors print one line on stderr and exit with status 1; a command line clap cannot parse
//! prints its usage and exits with 2.

use std::io::IsTerminal;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use headsteer::sim::soak;
use headsteer::words::{count, count_w};
use headsteer::{
    Config, ControllerError, FnObserver, ImageSettings, Observer, RunOptions, Scenario,
    SimulationSettings, Summary, Tick, World, plot, replay, run_scenario_camera, scene_by_name,
};
use headsteer::{live, mouse, web};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

#[derive(Parser)]
#[command(name = "headsteer", version, about = "Steer a humanoid robot by its head")]
struct Cli {
    #[command(subcommand)]
    command: Option<Cmd>,
}

#[derive(clap::Args, Clone)]
struct RobotArgs {
    /// A robot URDF; without --config, its config is guessed (`headsteer robot init`);
    /// default: the built-in HRP-2-class humanoid.
    #[arg(long)]
    model: Option<PathBuf>,
    /// The robot config TOML (its `urdf` entry is used unless --model is given).
    #[arg(long)]
    config: Option<PathBuf>,
    /// A folder holding ROS packages, for `package://PKG/…` collision meshes (repeatable;
    /// searched in order, then `ROS_PACKAGE_PATH`, then the URDF's own ancestors named PKG).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
}

#[derive(Subcommand)]
enum RobotCmd {
    /// Guess a commented config (frames, half-sitting, feet, knees, stepping scaled from the
    /// paper's HRP-2) from an unmodified URDF and print it; notes go to stderr.
    Init {
        /// The robot's URDF.
        urdf: PathBuf,
        /// A folder holding ROS packages, for `package://PKG/…` meshes (repeatable).
        #[arg(long = "package-path", value_name = "DIR")]
        package_path: Vec<PathBuf>,
    },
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
        /// Print the controller's events as they happen, one line each (time, kind, what):
        /// on stdout, or on stderr with --json.
        #[arg(long)]
        events: bool,
        /// Record the run into this MCAP file (opens in Foxglove; `headsteer replay` checks it).
        #[arg(long, value_name = "FILE.mcap")]
        log: Option<PathBuf>,
        /// Exit with status 1 when a pass mark is not met or the robot fell (the report is
        /// printed either way; the failed marks are named on stderr).
        #[arg(long)]
        check: bool,
        /// Play the scenario's goal with the closed-loop operator (steers by watching the
        /// robot until the goal is met, any robot) instead of its script (timed for hrp2c).
        #[arg(long)]
        operator: bool,
        /// Also record the head camera's image (160 × 120 at 10 Hz of sim time, ray cast in
        /// the Rapier world) as `/camera/head/image` and `/camera/head/calibration`.
        #[arg(long, requires = "log")]
        camera: bool,
    },
    /// The demo (also the default): the three scenarios, their logs and figures.
    Demo {
        /// Output folder for the logs and figures.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
        /// The world the controller drives.
        #[arg(long, value_enum, default_value = "rapier")]
        world: World,
        /// Also record the head camera's image into the logs (Rapier world; `headsteer view`
        /// or Foxglove shows it).
        #[arg(long)]
        camera: bool,
    },
    /// Seeded random steering sessions in the Rapier world, counting falls.
    Soak {
        /// Number of sessions (seeds `seed`, `seed + 1`, ...).
        #[arg(long, default_value_t = 200)]
        sessions: usize,
        /// Simulated time of a session (s).
        #[arg(long, default_value_t = 60.0)]
        duration: f64,
        /// Seed of the first session.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Worker threads (default: the number of cores).
        #[arg(long)]
        threads: Option<usize>,
        /// No shoves on the base (steering only).
        #[arg(long)]
        no_pushes: bool,
        /// One step size, as in the paper (`min_step_scale = 1`): a step that fails its
        /// checks is not shortened, so the robot recovers to half-sitting instead.
        #[arg(long)]
        paper_steps: bool,
        #[command(flatten)]
        robot: RobotArgs,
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
        /// Output folder (default: FILE.figures/ next to the log).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Watch a logged run in the cockpit page (and Foxglove): play, pause, speed, seek.
    View {
        /// The MCAP log.
        #[arg(value_name = "FILE.mcap")]
        file: PathBuf,
        /// The cockpit page's address.
        #[arg(long, value_name = "ADDR", default_value = web::DEFAULT_PAGE)]
        web: SocketAddr,
        /// The Foxglove WebSocket server's address (port 0: any free port).
        #[arg(long, value_name = "ADDR", default_value = web::DEFAULT_FOXGLOVE)]
        foxglove: SocketAddr,
        /// Stop serving after this many seconds (default: until Ctrl-C).
        #[arg(long, value_name = "S")]
        duration: Option<f64>,
    },
    /// List the built-in scenarios.
    Scenarios,
    /// Print the robot's summary.
    Model {
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Robot configs: `headsteer robot init ROBOT.urdf > robot.toml`.
    Robot {
        #[command(subcommand)]
        cmd: RobotCmd,
    },
    /// Steer live: the controller every 5 ms in real time, input on <prefix>/input (from
    /// `headsteer mouse` or any iceoryx2 publisher), state on <prefix>/state. Stops on Ctrl-C,
    /// SIGTERM or after --duration and reports late ticks (docs/live.md).
    Live {
        /// The world the controller drives.
        #[arg(long, value_enum, default_value = "kinematic")]
        world: World,
        #[command(flatten)]
        robot: RobotArgs,
        /// Record the run into this MCAP file (`headsteer replay` checks a kinematic one).
        #[arg(long, value_name = "FILE.mcap")]
        log: Option<PathBuf>,
        /// Stop after this many seconds (default: run until Ctrl-C or SIGTERM).
        #[arg(long, value_name = "S")]
        duration: Option<f64>,
        /// Service prefix: <prefix>/input and <prefix>/state.
        #[arg(long, value_name = "NAME", default_value = live::ipc::DEFAULT_PREFIX)]
        prefix: String,
        /// Print the exit report as one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// The Rapier world's props: hidden-object or under-table (default: none).
        #[arg(long, value_name = "NAME")]
        scene: Option<String>,
        /// The cockpit page's address (another than 127.0.0.1 must be asked for here).
        #[arg(long, value_name = "ADDR", default_value = web::DEFAULT_PAGE)]
        web: SocketAddr,
        /// No cockpit page.
        #[arg(long)]
        no_web: bool,
        /// The Foxglove WebSocket server's address (port 0: any free port).
        #[arg(long, value_name = "ADDR", default_value = web::DEFAULT_FOXGLOVE)]
        foxglove: SocketAddr,
        /// No Foxglove server (and so no page): iceoryx2 only.
        #[arg(long)]
        no_foxglove: bool,
    },
    /// Publish a 3D mouse on <prefix>/input: spacenavd (default), an evdev node, or the
    /// keyboard.
    Mouse {
        /// Steer from the terminal: W/S A/D R/F, arrows, Q/E, Space stops (docs/live.md).
        #[arg(long, conflicts_with_all = ["evdev", "spacenavd"])]
        keyboard: bool,
        /// Read this evdev node (without a value: the config's `[evdev] device`).
        #[arg(long, value_name = "DEVICE", num_args = 0..=1, conflicts_with = "spacenavd")]
        evdev: Option<Option<PathBuf>>,
        /// spacenavd's socket (default: the config's, else /var/run/spnav.sock).
        #[arg(long, value_name = "SOCKET")]
        spacenavd: Option<PathBuf>,
        /// Axis map, scaling, dead zone and signs (TOML; docs/live.md lists the defaults).
        #[arg(long, value_name = "TOML")]
        config: Option<PathBuf>,
        /// Service prefix: publishes on <prefix>/input.
        #[arg(long, value_name = "NAME", default_value = live::ipc::DEFAULT_PREFIX)]
        prefix: String,
    },
}

/// The config `headsteer robot init` guesses for `urdf`, loaded, and its notes.
fn guessed_config(
    urdf: &Path,
    package_path: &[PathBuf],
) -> CliResult<(Config, headsteer::robot_init::Guess)> {
    headsteer::robot_init::load_guessed(urdf, package_path)
        .map_err(|e| format!("{}: {e}", urdf.display()).into())
}

/// The robot config of `--model`/`--config`, every section checked now, whichever world
/// runs it: the Rapier world's `[simulation]` too.
fn load_config(robot: &RobotArgs) -> CliResult<Config> {
    let config = match (&robot.model, &robot.config) {
        (Some(urdf), Some(cfg)) => Config::load_with_urdf(urdf, cfg)?,
        (None, Some(cfg)) => Config::load(cfg)?,
        (Some(urdf), None) => {
            let (config, guess) = guessed_config(urdf, &robot.package_path)?;
            let notes = guess.notes;
            eprintln!(
                "headsteer: no --config: using the config guessed from {} (`headsteer robot \
                 init` prints it){}",
                urdf.display(),
                if notes.is_empty() { String::new() } else { format!("; {}", notes.join("; ")) }
            );
            config
        }
        (None, None) => Config::builtin()?,
    };
    let mut config = config;
    config.robot.config.package_path = robot.package_path.clone();
    if let Err(e) = SimulationSettings::for_config(&config) {
        return Err(match &robot.config {
            Some(cfg) => format!("{}: {e}", cfg.display()),
            None => e.to_string(),
        }
        .into());
    }
    Ok(config)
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

fn run_one(
    config: Config,
    scenario: &Scenario,
    world: World,
    options: &RunOptions<'_>,
    bar: ProgressBar,
    extra: &mut [&mut dyn Observer],
) -> CliResult<Summary> {
    let progress = |f: f64| bar.set_position((f * 1000.0) as u64);
    let summary = run_scenario_camera(config, scenario, world, options, progress, extra)?;
    bar.finish_and_clear();
    Ok(summary)
}

fn robot_init(urdf: &Path, package_path: &[PathBuf]) -> CliResult<()> {
    // The guess must load as it is written (the same checks as any config).
    let (_, guess) = guessed_config(urdf, package_path)?;
    for n in &guess.notes {
        eprintln!("headsteer: note: {n}");
    }
    print!("{}", guess.toml);
    Ok(())
}

fn table(rows: &[Summary]) {
    println!(
        "{:<20} {:>7} {:>6} {:>9} {:>9} {:>9} {:>11} {:>11} {:>6} {:>5} {:>7} {:>6}",
        "scenario",
        "time s",
        "steps",
        "turned °",
        "walked m",
        "CoM drop",
        "ZMP margin",
        "CoP margin",
        "limits",
        "fell",
        "object",
        "passed"
    );
    for s in rows {
        let cop = s.min_cop_margin_m.map_or("-".to_string(), |m| format!("{m:.3}"));
        let object = match s.object_visible {
            Some(true) => "seen",
            Some(false) => "hidden",
            None => "-",
        };
        println!(
            "{:<20} {:>7.1} {:>6} {:>9.1} {:>9.3} {:>9.3} {:>11.3} {:>11} {:>6} {:>5} {:>7} {:>6}",
            s.scenario,
            s.duration_s,
            s.steps,
            s.turned_rad.to_degrees(),
            s.base_displacement_m,
            s.com_height_drop_m,
            s.min_zmp_margin_m,
            cop,
            s.joint_limit_violations,
            if s.fell { "yes" } else { "no" },
            object,
            if s.passed { "yes" } else { "NO" }
        );
    }
}

fn demo(out: &Path, world: World, camera: bool) -> CliResult<()> {
    if camera && world == World::Kinematic {
        return Err(
            "--camera needs the rapier world (the kinematic world has nothing to see)".into()
        );
    }
    let name = match world {
        World::Kinematic => "kinematic world",
        World::Rapier => "Rapier world",
    };
    println!("headsteer demo: the three scenarios of Sreenivasa et al. (IROS 2009), {name}");
    println!("(a few minutes on 2 cores; a line on stderr as each scenario finishes)\n");
    let mut logs = Vec::new();
    let mut jobs = Vec::new();
    for name in Scenario::names() {
        let log = out.join(format!("{name}.mcap"));
        jobs.push((Scenario::builtin(name)?, Config::builtin()?, log.clone()));
        logs.push((name, log));
    }
    // The scenarios are independent: one thread each (the cores share them). In a terminal
    // a bar each; either way a line when a scenario is done (wall time is measured around the
    // runs, never inside the control loop).
    let bars = MultiProgress::new();
    let total = jobs.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let start = std::time::Instant::now();
    let rows: Vec<Result<Summary, String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = jobs
            .into_iter()
            .map(|(scenario, config, log)| {
                let bar = match progress_bar(&scenario.name) {
                    b if b.is_hidden() => b,
                    b => bars.add(b),
                };
                let (bars, done) = (&bars, &done);
                scope.spawn(move || {
                    let in_terminal = !bar.is_hidden();
                    let camera = camera.then(ImageSettings::default);
                    let result = run_one(
                        config,
                        &scenario,
                        world,
                        &RunOptions { log: Some(&log), camera, operator: false },
                        bar,
                        &mut [],
                    )
                    .map_err(|e| e.to_string());
                    let n = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
                    let line = match &result {
                        Ok(s) => format!(
                            "[{n}/{total}] {} done: {:.1} s simulated, {}, in {:.0} s",
                            scenario.name,
                            s.duration_s,
                            count(s.steps as u64, "step"),
                            start.elapsed().as_secs_f64()
                        ),
                        Err(e) => format!("[{n}/{total}] {} failed: {e}", scenario.name),
                    };
                    if in_terminal {
                        let _ = bars.println(line);
                    } else {
                        eprintln!("{line}");
                    }
                    result
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|_| Err("a demo thread panicked".to_string())))
            .collect()
    });
    let rows = rows.into_iter().collect::<Result<Vec<Summary>, String>>()?;
    table(&rows);
    println!(
        "\npass marks: turn 360° ± 10° in ≤ 11 steps; walk ≥ 1.5 m and turn 180° ± 20°; CoM drop ≥ 0.12 m"
    );
    if world == World::Rapier {
        println!(
            "Rapier world: no fall, measured CoP ≥ 1 cm inside the support polygon at every tick; \
             the objects behind the screen and under the table seen by the head camera"
        );
    }
    let figures = out.join("figures");
    let mut drawn = 0;
    let mut skipped = Vec::new();
    for (name, log) in &logs {
        match plot::plot_file(log, figures.join(name)) {
            Ok(plotted) => {
                drawn += plotted.files.len();
                skipped.extend(
                    plotted.skipped.into_iter().map(|(f, why)| format!("{name}/{f}: {why}")),
                );
            }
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
        println!(
            "figures ({}, PNG and SVG): {}/<scenario>/",
            count(drawn as u64, "file"),
            figures.display()
        );
    }
    for s in skipped {
        println!("  not drawn (constant data): {s}");
    }
    Ok(())
}

fn soak_command(
    config: Config,
    sessions: usize,
    duration: f64,
    first_seed: u64,
    threads: Option<usize>,
    pushes: bool,
) -> CliResult<()> {
    if sessions == 0 || !(duration > 0.0 && duration <= 3600.0) {
        return Err("soak needs --sessions >= 1 and --duration in (0, 3600] s".into());
    }
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(2, |n| n.get()))
        .max(1);
    let settings = SimulationSettings::for_config(&config)?;
    println!(
        "headsteer soak: {sessions} sessions of {duration} s of random steering{} in the Rapier world{}, {threads} threads",
        if pushes { " and shoves" } else { "" },
        if config.stepping.min_step_scale >= 1.0 { ", one step size" } else { "" }
    );
    // Wall time is measured around the sessions, never inside the control loop.
    let start = std::time::Instant::now();
    let plan = soak::SoakSettings::builder()
        .first_seed(first_seed)
        .sessions(sessions)
        .duration(duration)
        .pushes(pushes)
        .threads(threads)
        .build()?;
    let reports = soak::run_soak(&config, &settings, &plan, |r| {
        let outcome = match (&r.fall_time_s, &r.fall) {
            (Some(t), Some(why)) => format!("FELL at {t:.3} s: {why}"),
            _ => "no fall".to_string(),
        };
        println!(
            "seed {:>6}: {:5.1} s, {}, {}, {}, min CoP margin {:6.3} m at {:5.1} s, max tilt {:4.1}°, {outcome}",
            r.seed,
            r.duration_s,
            count_w(r.steps as u64, 3, "step"),
            count_w(r.pushes as u64, 2, "shove"),
            count(r.recoveries as u64, "recovery"),
            r.min_cop_margin_m,
            r.min_cop_margin_time_s,
            r.max_tilt_rad.to_degrees()
        );
    })?;
    let wall = start.elapsed().as_secs_f64();
    let s = soak::SoakSummary::of(&reports);
    println!(
        "\n{}, {:.0} s simulated: {}; worst CoP margin {:.4} m (seed {}); {}, {}, {}; max tilt {:.1}°; {} with no foot down",
        count(s.sessions as u64, "session"),
        s.simulated_s,
        count(s.falls as u64, "fall"),
        s.worst_cop_margin.0,
        s.worst_cop_margin.1,
        count(s.steps as u64, "step"),
        count(s.pushes as u64, "shove"),
        count(s.recoveries as u64, "recovery"),
        s.max_tilt_rad.to_degrees(),
        count(s.airborne_ticks as u64, "tick")
    );
    println!(
        "wall time {wall:.1} s on {threads} threads: {:.2}x real time in all, {:.2}x per thread",
        s.simulated_s / wall,
        s.simulated_s / wall / threads as f64
    );
    if s.falls > 0 {
        return Err(format!("{} of {} fell", s.falls, count(s.sessions as u64, "session")).into());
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
    let locked = m.locked_mimic_joints();
    if !locked.is_empty() {
        let names: Vec<String> =
            locked.iter().map(|l| format!("{} ({})", l.joint, l.leader)).collect();
        println!(
            "mimic joints     {} locked at their reference: {}",
            locked.len(),
            names.join(", ")
        );
    }
    let issues = m.inertia_issues();
    if !issues.is_empty() {
        // Not used by the kinematics; the Rapier world repairs them and warns again.
        eprintln!(
            "headsteer: warning: {} (the kinematics use only masses and centres of mass; the \
             Rapier world replaces each by the nearest valid inertia)",
            wbik::inertia::report(issues)
        );
    }
    Ok(())
}

/// The live run's servers and scene, from the command line.
struct LiveServers {
    page: Option<SocketAddr>,
    foxglove: Option<SocketAddr>,
    scene: Option<String>,
}

fn run_live(
    world: World,
    robot: &RobotArgs,
    log: Option<PathBuf>,
    duration: Option<f64>,
    prefix: String,
    json: bool,
    servers: LiveServers,
) -> CliResult<()> {
    let config = load_config(robot)?;
    let settings = live::LiveSettings::builder()
        .prefix(prefix)
        .world(world)
        .duration(duration)
        .log(log)
        .foxglove(servers.foxglove)
        .page(servers.page)
        .scene(servers.scene)
        .build()?;
    let report = live::run(config, &settings, |ready| {
        // The URLs on stdout (the page's is the first line there with `http://`), flushed at
        // once so a script or a test can read them while the run goes on.
        if let Some(url) = &ready.page_url {
            println!("cockpit: {url}");
        }
        if let Some(url) = &ready.foxglove_url {
            println!(
                "foxglove: {url} (Foxglove or Lichtblick: open connection, Foxglove WebSocket)"
            );
        }
        let _ = std::io::Write::flush(&mut std::io::stdout());
        eprintln!("{}; stop with Ctrl-C", ready.description);
    })?;
    if json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!("{report}");
    }
    Ok(())
}

/// `headsteer view`: the log's robot, world and props, served until Ctrl-C.
fn view(
    file: &Path,
    page: SocketAddr,
    foxglove: SocketAddr,
    duration: Option<f64>,
) -> CliResult<()> {
    if let Some(d) = duration
        && !(d.is_finite() && d >= 0.0)
    {
        return Err(format!("--duration {d} s must be a non-negative number").into());
    }
    let rec =
        headsteer::log::Recording::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let config = rec.log.meta.config()?;
    let props = match &rec.log.meta.scene {
        Some(name) => headsteer::prop_boxes(&scene_by_name(name, &config.robot)?),
        None => Vec::new(),
    };
    let camera = SimulationSettings::for_config(&config).map(|s| s.camera).unwrap_or_default();
    let meshes = headsteer::meshes::robot_meshes(&config);
    let info = web::CockpitInfo {
        config: &config,
        meshes: &meshes,
        world: &rec.log.meta.world,
        props: &props,
        camera: &camera,
        websocket: "",
        watchdog_ms: 0.0,
        mode: web::Mode::Live,
    };
    let settings = web::view::ViewSettings { foxglove, page, duration };
    web::view::serve(&rec, info, &settings, |ready| {
        println!("cockpit: {}", ready.page_url);
        println!("foxglove: {}", ready.foxglove_url);
        let _ = std::io::Write::flush(&mut std::io::stdout());
        eprintln!(
            "headsteer view: {} ({:.1} s of {} in the {} world); stop with Ctrl-C",
            file.display(),
            ready.span.1,
            rec.log.meta.scenario,
            rec.log.meta.world
        );
    })?;
    Ok(())
}

/// What `headsteer mouse` says on stderr while it publishes.
struct MouseStatus {
    from: String,
    input: String,
    rate_hz: f64,
    keyboard: bool,
    tty: bool,
}

impl MouseStatus {
    /// A line of its own (after the status line, in a terminal).
    fn say(&self, line: &str) {
        if self.tty {
            eprint!("\r\x1b[K");
        }
        eprintln!("{line}");
    }
}

impl mouse::MouseEvents for MouseStatus {
    fn ready(&mut self) {
        eprintln!(
            "headsteer mouse: {} -> {} at {} Hz; stop with Ctrl-C",
            self.from, self.input, self.rate_hz
        );
        if self.keyboard {
            eprintln!("{}", mouse::keyboard::HELP);
        }
    }

    fn changed(&mut self, c: &headsteer::Command) {
        let a = c.axes;
        let line = format!(
            "x {:+.2}  y {:+.2}  z {:+.2}  roll {:+.2}  pitch {:+.2}  yaw {:+.2}  buttons {:#x}",
            a[0], a[1], a[2], a[3], a[4], a[5], c.buttons
        );
        if self.tty {
            eprint!("\r\x1b[K{line}");
        } else {
            eprintln!("{line}");
        }
    }

    fn listeners(&mut self, n: usize) {
        if n == 0 {
            self.say(&format!(
                "headsteer mouse: warning: nothing subscribes to {}: no `headsteer live` is \
                 listening (start one, or check --prefix); publishing anyway",
                self.input
            ));
        } else {
            self.say(&format!(
                "headsteer mouse: {} listening on {}",
                count(n as u64, "subscriber"),
                self.input
            ));
        }
    }
}

fn run_mouse(
    keyboard: bool,
    evdev: Option<Option<PathBuf>>,
    spacenavd: Option<PathBuf>,
    config: Option<PathBuf>,
    prefix: String,
) -> CliResult<()> {
    let config = match &config {
        Some(path) => mouse::MouseConfig::load(path)?,
        None => mouse::MouseConfig::default(),
    };
    let source = match (keyboard, evdev, spacenavd) {
        (true, _, _) => mouse::Source::Keyboard,
        (_, Some(Some(device)), _) => mouse::Source::Evdev(device),
        (_, Some(None), _) => mouse::Source::Evdev(
            config
                .evdev_device
                .clone()
                .ok_or("--evdev needs a device (or `[evdev] device` in the --config file)")?,
        ),
        (_, None, Some(socket)) => mouse::Source::Spacenavd(socket),
        (_, None, None) => mouse::Source::Spacenavd(config.spacenavd_socket.clone()),
    };
    let tty = std::io::stderr().is_terminal();
    let from = match &source {
        mouse::Source::Keyboard => "the keyboard".to_string(),
        mouse::Source::Evdev(p) => format!("evdev {}", p.display()),
        mouse::Source::Spacenavd(p) => format!("spacenavd {}", p.display()),
    };
    let keyboard = source == mouse::Source::Keyboard;
    let input = live::ipc::input_service(&prefix);
    let mut events = MouseStatus { from, input, rate_hz: config.rate_hz, keyboard, tty };
    let report = mouse::run(&source, &config, &prefix, &mut events);
    if tty {
        eprintln!();
    }
    let report = report?;
    eprintln!("headsteer mouse: {} published", count(report.published, "sample"));
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: CliResult<()> = match cli.command {
        None => demo(Path::new("out"), World::Rapier, false),
        Some(Cmd::Demo { out, world, camera }) => demo(&out, world, camera),
        Some(Cmd::Soak { sessions, duration, seed, threads, no_pushes, paper_steps, robot }) => {
            load_config(&robot).and_then(|mut c| {
                if paper_steps {
                    c.stepping.min_step_scale = 1.0;
                }
                soak_command(c, sessions, duration, seed, threads, !no_pushes)
            })
        }
        Some(Cmd::Replay { file }) => {
            replay::replay_file(&file).map(|r| println!("{r}")).map_err(Into::into)
        }
        Some(Cmd::View { file, web, foxglove, duration }) => view(&file, web, foxglove, duration),
        Some(Cmd::Plot { file, out }) => {
            let out = out.unwrap_or_else(|| plot::default_out(&file));
            plot::plot_file(&file, out)
                .map(|plotted| {
                    for f in &plotted.files {
                        println!("{}", f.display());
                    }
                    for (figure, why) in &plotted.skipped {
                        eprintln!("headsteer: {figure} not drawn: {why}");
                    }
                })
                .map_err(Into::into)
        }
        Some(Cmd::Scenarios) => {
            for name in Scenario::names() {
                match Scenario::builtin(name) {
                    Ok(s) => println!("{name:<20} {:>5.1} s  {}", s.duration(), s.description),
                    Err(e) => println!("{name:<20} (broken: {e})"),
                }
            }
            Ok(())
        }
        Some(Cmd::Live {
            world,
            robot,
            log,
            duration,
            prefix,
            json,
            scene,
            web,
            no_web,
            foxglove,
            no_foxglove,
        }) => {
            let servers = LiveServers {
                page: (!no_web && !no_foxglove).then_some(web),
                foxglove: (!no_foxglove).then_some(foxglove),
                scene,
            };
            run_live(world, &robot, log, duration, prefix, json, servers)
        }
        Some(Cmd::Mouse { keyboard, evdev, spacenavd, config, prefix }) => {
            run_mouse(keyboard, evdev, spacenavd, config, prefix)
        }
        Some(Cmd::Robot { cmd: RobotCmd::Init { urdf, package_path } }) => {
            robot_init(&urdf, &package_path)
        }
        Some(Cmd::Model { robot }) => {
            load_config(&robot).and_then(|c| model_summary(&c).map_err(Into::into))
        }
        Some(Cmd::Run { scenario, world, robot, json, events, log, check, operator, camera }) => {
            load_config(&robot).and_then(|config| {
                let scenario = load_scenario(&scenario)?;
                let bar = progress_bar(&scenario.name);
                let camera = camera.then(ImageSettings::default);
                let options = RunOptions { log: log.as_deref(), camera, operator };
                let summary = if events {
                    let printer = bar.clone();
                    let mut print = FnObserver(move |t: &Tick<'_>| {
                        for e in &t.state.events {
                            let line = format!("{:9.3} s  {:<19} {e}", t.state.time, e.name());
                            printer.suspend(|| {
                                if json { eprintln!("{line}") } else { println!("{line}") }
                            });
                        }
                    });
                    run_one(config, &scenario, world, &options, bar, &mut [&mut print])?
                } else {
                    run_one(config, &scenario, world, &options, bar, &mut [])?
                };
                if json {
                    let text = serde_json::to_string(&summary)
                        .map_err(|e| ControllerError::Scenario(e.to_string()))?;
                    println!("{text}");
                } else {
                    table(std::slice::from_ref(&summary));
                }
                if check && !summary.passed {
                    let failed: Vec<String> = summary
                        .pass_marks
                        .iter()
                        .filter(|m| !m.passed)
                        .map(|m| format!("{} = {} (goal {})", m.name, m.value, m.goal))
                        .collect();
                    let fall = summary.fall_reason.as_deref().map_or(String::new(), |r| {
                        format!(
                            "; fell at {:.3} s: {r}",
                            summary.fall_time_s.unwrap_or(summary.duration_s)
                        )
                    });
                    return Err(format!(
                        "{}: pass marks not met: {}{fall}",
                        summary.scenario,
                        if failed.is_empty() { "-".to_string() } else { failed.join(", ") }
                    )
                    .into());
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
