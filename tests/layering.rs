//! The house's layering, checked on the dependency graph itself (`cargo tree`, offline from
//! Cargo.lock): the deterministic core and the Python module link nothing that does terminal
//! I/O, IPC or plotting, and the core depends only on our math crates and a few plain ones.

use std::process::Command;

/// Crates of the application's I/O: live IPC, the terminal, the CLI, progress bars, figures,
/// the live servers (the Foxglove SDK and its async runtime).
const APPLICATION_ONLY: [&str; 7] =
    ["iceoryx2", "plotters", "clap", "indicatif", "rustix", "foxglove", "tokio"];

/// The names of the crates `package` depends on (normal dependencies), to `depth` levels
/// (`None`: all).
fn dependencies(package: &str, depth: Option<u32>) -> Vec<String> {
    let mut cmd = Command::new(env!("CARGO"));
    cmd.args(["tree", "--offline", "--locked", "-p", package, "-e", "normal", "--prefix", "none"]);
    cmd.args(["--format", "{p}"]);
    if let Some(d) = depth {
        cmd.args(["--depth", &d.to_string()]);
    }
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    let out = cmd.output().expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree -p {package}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut names: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect();
    names.sort();
    names.dedup();
    names
}

#[test]
fn the_core_and_the_python_module_link_no_application_io() {
    for package in ["controller", "simulation", "runlog", "py_headsteer"] {
        let deps = dependencies(package, None);
        assert!(deps.iter().any(|d| d == package), "{package} is in its own tree: {deps:?}");
        for forbidden in APPLICATION_ONLY {
            assert!(
                !deps.iter().any(|d| d == forbidden),
                "{package} depends on {forbidden} (application I/O): {deps:?}"
            );
        }
    }
    // The root package is the application: it does link them (so the check can fail).
    let app = dependencies("headsteer", None);
    for needed in APPLICATION_ONLY {
        assert!(app.iter().any(|d| d == needed), "headsteer links {needed}");
    }
}

#[test]
fn the_controller_depends_only_on_the_math_crates_and_plain_ones() {
    let direct = dependencies("controller", Some(1));
    let allowed = [
        "controller",
        "jerk_filter",
        "zmp_preview",
        "wbik",
        // The URDF reader under wbik: `robot_init` reads collision shapes and meshes.
        "urdf_load",
        "urdf-rs",
        "stepper",
        "nalgebra",
        "serde",
        "toml",
        "thiserror",
    ];
    for d in &direct {
        assert!(allowed.contains(&d.as_str()), "controller depends on {d}: {direct:?}");
    }
    // Neither the world nor the logs: those are plants and observers of other crates.
    let all = dependencies("controller", None);
    for d in ["rapier3d", "sim_rapier", "mcap", "runlog", "simulation"] {
        assert!(!all.iter().any(|x| x == d), "controller depends on {d}");
    }
}
