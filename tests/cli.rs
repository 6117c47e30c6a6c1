//! The command line: JSON output, errors as one line and a non-zero exit.

use std::process::Command;

fn headsteer(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_headsteer")).args(args).output().unwrap()
}

#[test]
fn run_prints_one_json_object() {
    let out = headsteer(&["run", "--scenario", "look-under-table", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    for key in [
        "scenario",
        "world",
        "duration_s",
        "steps",
        "step_durations_s",
        "turned_rad",
        "base_displacement_m",
        "com_height_start_m",
        "com_height_min_m",
        "com_height_drop_m",
        "min_zmp_margin_m",
        "joint_limit_violations",
        "fell",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["scenario"], "look-under-table");
    assert_tick_exact(&text, &v);
    // The scenario's length, from its script (scenarios/look-under-table.csv ends at 9.5 s).
    assert_eq!(v["ticks"].as_u64(), Some(1900), "9.5 s at 5 ms");
    assert_eq!(v["world"], "kinematic");
    assert!(v["com_height_drop_m"].as_f64().unwrap() >= 0.12);
}

/// The numbers printed after `"key":` in JSON text (a number or an array of numbers).
fn printed_numbers<'a>(text: &'a str, key: &str) -> Vec<&'a str> {
    let at = text.find(&format!("\"{key}\":")).unwrap_or_else(|| panic!("no {key} in {text}"));
    let rest = &text[at + key.len() + 3..];
    let end = if rest.starts_with('[') {
        rest.find(']').unwrap() + 1
    } else {
        rest.find([',', '}']).unwrap()
    };
    rest[..end].trim_matches(['[', ']']).split(',').filter(|n| !n.is_empty()).collect()
}

/// Times are whole ticks of 5 ms: `t · 200` is an integer (the tick count for the duration),
/// and the printed decimal has at most three places (no float noise).
fn assert_tick_exact(text: &str, v: &serde_json::Value) {
    let ticks = v["ticks"].as_u64().expect("ticks");
    let d = v["duration_s"].as_f64().unwrap();
    assert_eq!(d * 200.0, ticks as f64, "duration_s {d} is not {ticks} ticks");
    let steps: Vec<f64> =
        v["step_durations_s"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let mut sum_ticks = 0.0;
    for s in &steps {
        assert_eq!((s * 200.0).fract(), 0.0, "step duration {s} is not whole ticks");
        sum_ticks += s * 200.0;
    }
    assert!(sum_ticks <= ticks as f64);
    let mut printed = printed_numbers(text, "duration_s");
    printed.extend(printed_numbers(text, "step_durations_s"));
    assert_eq!(printed.len(), steps.len() + 1, "{text}");
    for n in printed {
        let decimals = n.split_once('.').map_or(0, |(_, f)| f.len());
        assert!(decimals <= 3, "float noise in {n}: {text}");
    }
}

#[test]
fn run_events_prints_one_line_per_event_beside_the_json() {
    let out = headsteer(&["run", "--scenario", "turn-on-spot", "--json", "--events"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert!(v["steps"].as_u64().unwrap() >= 2);
    assert_tick_exact(&text, &v);
    let events = String::from_utf8(out.stderr).unwrap();
    let touchdowns: Vec<&str> = events.lines().filter(|l| l.contains(" touchdown ")).collect();
    // A second route: the recorder's step count.
    assert_eq!(touchdowns.len() as u64, v["steps"].as_u64().unwrap(), "{events}");
    assert!(touchdowns[0].contains("step 1: "), "{}", touchdowns[0]);
    let first_time: f64 = touchdowns[0].split_whitespace().next().unwrap().parse().unwrap();
    assert!(first_time > 0.0 && first_time < v["duration_s"].as_f64().unwrap());
}

#[test]
fn scenarios_lists_the_three() {
    let out = headsteer(&["scenarios"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for name in ["turn-on-spot", "find-hidden-object", "look-under-table"] {
        assert!(text.contains(name));
    }
}

fn fails_with_one_line(args: &[&str], needle: &str) {
    let out = headsteer(args);
    assert!(!out.status.success(), "{args:?} should fail");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(err.contains(needle), "'{err}' should mention '{needle}'");
}

#[test]
fn bad_input_is_one_line_and_non_zero() {
    let dir = std::env::temp_dir().join(format!("headsteer-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    fails_with_one_line(&["run", "--scenario", "no-such-scenario"], "unknown scenario");
    let script = dir.join("bad.csv");
    std::fs::write(&script, "0, 0, 0, 0, 0, 0, 0\n1, 0, 0, nan, 0, 0, 0\n").unwrap();
    fails_with_one_line(&["run", "--scenario", script.to_str().unwrap()], "line 2");
    std::fs::write(&script, "0, 0, 0, 0, 0, 0, 0\n1, 0, 0, 3, 0, 0, 0\n").unwrap();
    fails_with_one_line(&["run", "--scenario", script.to_str().unwrap()], "outside [-1, 1]");
    let cfg = dir.join("robot.toml");
    std::fs::write(&cfg, "name = \"x\"\n").unwrap();
    fails_with_one_line(
        &["run", "--scenario", "turn-on-spot", "--config", cfg.to_str().unwrap()],
        "config",
    );
    let good =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/hrp2c/hrp2c.toml"))
            .unwrap();
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/models/hrp2c/hrp2c.urdf");
    std::fs::write(&cfg, format!("{good}\n[controller]\nmax_linear_speed = -1.0\n")).unwrap();
    fails_with_one_line(
        &["run", "--scenario", "turn-on-spot", "--model", urdf, "--config", cfg.to_str().unwrap()],
        "max_linear_speed",
    );
    let knee = "RLEG_JOINT3 = { lower = 15.0 }";
    assert!(good.contains(knee));
    std::fs::write(&cfg, good.replace(knee, "RLEG_JOINT3 = { lower = 60.0 }")).unwrap();
    fails_with_one_line(
        &["run", "--scenario", "turn-on-spot", "--model", urdf, "--config", cfg.to_str().unwrap()],
        "ik_limits.RLEG_JOINT3",
    );
    fails_with_one_line(&["soak", "--sessions", "0"], "--sessions");
    fails_with_one_line(&["soak", "--duration", "nan"], "--duration");
    let bad_urdf = dir.join("bad.urdf");
    std::fs::write(&bad_urdf, "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    std::fs::write(&cfg, &good).unwrap();
    fails_with_one_line(
        &[
            "run",
            "--scenario",
            "turn-on-spot",
            "--model",
            bad_urdf.to_str().unwrap(),
            "--config",
            cfg.to_str().unwrap(),
        ],
        "URDF",
    );
}

#[test]
fn soak_reports_its_sessions() {
    let out = headsteer(&[
        "soak",
        "--sessions",
        "2",
        "--duration",
        "0.5",
        "--seed",
        "5",
        "--threads",
        "1",
        "--paper-steps",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("one step size"), "{text}");
    assert!(text.contains("seed      5:") && text.contains("seed      6:"), "{text}");
    assert!(text.contains("2 sessions, 1 s simulated: 0 falls"), "{text}");
}
