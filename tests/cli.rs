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

/// Times are whole ticks of 5 ms: each is exactly `n / 200` for a whole `n` (the tick count
/// for the duration), and the printed decimal has at most three places (no float noise).
fn assert_tick_exact(text: &str, v: &serde_json::Value) {
    let ticks = v["ticks"].as_u64().expect("ticks");
    let d = v["duration_s"].as_f64().unwrap();
    assert_eq!(d.to_bits(), (ticks as f64 / 200.0).to_bits(), "duration_s {d}: not {ticks} ticks");
    let steps: Vec<f64> =
        v["step_durations_s"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let mut sum_ticks = 0;
    for s in &steps {
        let n = (s * 200.0).round();
        assert_eq!(s.to_bits(), (n / 200.0).to_bits(), "step duration {s}: not whole ticks");
        sum_ticks += n as u64;
    }
    assert!(sum_ticks <= ticks);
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

/// The exit code and the one stderr line of a failing command.
fn failure(args: &[&str]) -> (Option<i32>, String) {
    let out = headsteer(args);
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: one line: {err}");
    (out.status.code(), err.trim().to_string())
}

#[test]
fn parse_errors_name_the_file_and_the_line_and_column() {
    let dir = std::env::temp_dir().join(format!("headsteer-cli-where-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/models/hrp2c");
    let urdf = format!("{models}/hrp2c.urdf");
    let good = std::fs::read_to_string(format!("{models}/hrp2c.toml"))
        .unwrap()
        .replace("urdf = \"hrp2c.urdf\"", &format!("urdf = {urdf:?}"));
    let run = |cfg: &std::path::Path, extra: &[&str]| {
        let mut args = vec!["run", "--scenario", "turn-on-spot", "--config", cfg.to_str().unwrap()];
        args.extend(extra);
        failure(&args)
    };

    // TOML syntax: the file, then line:column of the unclosed table (line 1, after `[stepping`).
    let cfg = dir.join("syntax.toml");
    std::fs::write(&cfg, format!("[stepping\n{good}")).unwrap();
    let (code, err) = run(&cfg, &[]);
    assert_eq!(code, Some(1));
    assert!(err.starts_with(&format!("headsteer: {}: ", cfg.display())), "{err}");
    assert!(err.contains("line 1, column 10") && err.contains("unclosed table"), "{err}");

    // An unknown key in [simulation] is caught at load in the kinematic world too (the
    // default of `run`), on one line, with its place: the line after the section header.
    let header = good.lines().position(|l| l.starts_with("[simulation]")).unwrap() + 1;
    let cfg = dir.join("sim-key.toml");
    std::fs::write(&cfg, good.replacen("[simulation]", "[simulation]\nbogus_key = 1", 1)).unwrap();
    for world in ["kinematic", "rapier"] {
        let (code, err) = run(&cfg, &["--world", world]);
        assert_eq!(code, Some(1), "{world}");
        assert!(err.contains(&cfg.display().to_string()), "{err}");
        assert!(err.contains(&format!("line {}, column 1", header + 1)), "{world}: {err}");
        assert!(err.contains("bogus_key"), "{err}");
    }
    // The same for `model`, which runs no world at all.
    let (code, err) = failure(&["model", "--config", cfg.to_str().unwrap()]);
    assert_eq!(code, Some(1));
    assert!(err.contains("bogus_key"), "{err}");

    // A frame that is not a link of the URDF: the config's file, the key's line and name.
    let cfg = dir.join("frame.toml");
    let bad = good.replacen("left_sole = \"l_sole\"", "left_sole = \"left_sole\"", 1);
    std::fs::write(&cfg, &bad).unwrap();
    let line = bad.lines().position(|l| l.starts_with("left_sole = \"left_sole\"")).unwrap() + 1;
    let (code, err) = failure(&["model", "--config", cfg.to_str().unwrap()]);
    assert_eq!(code, Some(1));
    assert_eq!(
        err,
        format!(
            "headsteer: {}: line {line}, column 1, frames.left_sole: config: frame 'left_sole' \
             is not a link of the URDF",
            cfg.display()
        )
    );

    // An unknown key in [controller]: its file and place.
    let cfg = dir.join("ctl-key.toml");
    std::fs::write(&cfg, format!("{good}\n[controller]\ndt = 0.005\nbogus = 2\n")).unwrap();
    let line = good.lines().count() + 4;
    let (code, err) = run(&cfg, &[]);
    assert_eq!(code, Some(1));
    assert!(err.contains(&cfg.display().to_string()), "{err}");
    assert!(err.contains(&format!("line {line}, column 1: unknown field `bogus`")), "{err}");

    // URDF: the file, then the XML error's line and column.
    let cfg = dir.join("good.toml");
    std::fs::write(&cfg, &good).unwrap();
    for (name, text, place) in [
        ("empty.urdf", "", "line 1, column 1"),
        ("unclosed.urdf", "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n", "line 3, column "),
    ] {
        let bad = dir.join(name);
        std::fs::write(&bad, text).unwrap();
        let (code, err) = run(&cfg, &["--model", bad.to_str().unwrap()]);
        assert_eq!(code, Some(1), "{name}");
        assert!(err.starts_with(&format!("headsteer: {}: invalid URDF: ", bad.display())), "{err}");
        assert!(err.contains(place), "{name}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn model_without_config_uses_the_guess_and_usage_errors_exit_2() {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/models/hrp2c/hrp2c.urdf");
    let out = headsteer(&["model", "--model", urdf]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("using the config guessed from") && err.contains("robot init"), "{err}");
    // `robot init` prints the same guess as a config file that loads.
    let out = headsteer(&["robot", "init", urdf]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let toml = String::from_utf8(out.stdout).unwrap();
    assert!(toml.contains("[frames]") && toml.contains("left_sole = { link = \"LLEG_LINK5\""));
    // A URDF with no biped in it: one line, exit 1, for every command that loads a robot.
    let dir = std::env::temp_dir().join(format!("headsteer-arm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let arm = dir.join("arm.urdf");
    std::fs::write(
        &arm,
        r#"<robot name="arm"><link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"#,
    )
    .unwrap();
    let arm = arm.to_str().unwrap();
    for cmd in [
        &["run", "--scenario", "turn-on-spot", "--model", arm][..],
        &["model", "--model", arm],
        &["robot", "init", arm],
        &["live", "--duration", "0.1", "--model", arm],
    ] {
        let (code, err) = failure(cmd);
        assert_eq!(code, Some(1), "{cmd:?}");
        assert!(err.contains("arm.urdf") && err.contains("no humanoid found"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    // A command line clap cannot parse (unknown flag, missing value): its usage, exit 2.
    for args in [&["run", "--no-such-flag"][..], &["run"], &["plot"]] {
        let out = headsteer(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("Usage:"), "{args:?}");
    }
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
    // Counts agree with their nouns: never "1 steps", "1 shoves", "1 recoveries".
    for word in ["steps", "shoves", "recoveries", "sessions", "falls", "ticks"] {
        for line in text.lines() {
            let bad = format!(" 1 {word}");
            assert!(!line.contains(&bad), "'{bad}' in {line}");
        }
    }
    assert!(text.contains("0 recoveries"), "{text}");
}

#[test]
fn view_and_live_servers_report_bad_input_in_one_line() {
    let dir = std::env::temp_dir().join(format!("headsteer-cli-view-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A missing log and a file that is not MCAP: one line naming the file, exit 1.
    let missing = dir.join("missing.mcap");
    let (code, err) = failure(&["view", missing.to_str().unwrap()]);
    assert_eq!(code, Some(1));
    assert!(err.contains("missing.mcap"), "{err}");
    let junk = dir.join("junk.mcap");
    std::fs::write(&junk, b"not a log").unwrap();
    let (code, err) = failure(&["view", junk.to_str().unwrap()]);
    assert_eq!(code, Some(1));
    assert!(err.contains("junk.mcap") && err.contains("MCAP"), "{err}");
    // A port that is taken: the server says which one and where, exit 1, before any tick.
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap().to_string();
    let prefix = format!("hs-cli-port-{}", std::process::id());
    for (flag, what) in
        [("--web", "cockpit page server"), ("--foxglove", "Foxglove WebSocket server")]
    {
        let mut args = vec!["live", "--duration", "0.1", "--prefix", &prefix];
        let other = if flag == "--web" { "--foxglove" } else { "--web" };
        args.extend([flag, addr.as_str(), other, "127.0.0.1:0"]);
        let (code, err) = failure(&args);
        assert_eq!(code, Some(1), "{err}");
        assert!(err.contains(what) && err.contains(&addr), "{err}");
    }
    // A scene without the Rapier world is a settings error.
    let (code, err) = failure(&["live", "--scene", "hidden-object", "--no-foxglove"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("rapier"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_check_exits_1_when_a_pass_mark_fails() {
    // The built-in scenario passes: exit 0, `passed` and its marks in the JSON.
    let out = headsteer(&["run", "--scenario", "look-under-table", "--json", "--check"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["passed"], true);
    let marks = v["pass_marks"].as_array().unwrap();
    assert!(marks.iter().any(|m| m["name"] == "com_drop_m" && m["passed"] == true), "{marks:?}");
    assert!(v["fall_reason"].is_null());
    // A script named like the turn that never turns: judged by the turn's marks, it fails.
    let dir = std::env::temp_dir().join(format!("headsteer-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let script = dir.join("turn-on-spot.csv");
    std::fs::write(&script, "0.0, 0, 0, 0, 0, 0, 0\n2.0, 0, 0, 0, 0, 0, 0\n").unwrap();
    let path = script.to_str().unwrap();
    let out = headsteer(&["run", "--scenario", path, "--json", "--check"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("pass marks not met: turned_deg = 0"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    // The report is printed all the same; without --check the exit is 0.
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["passed"], false);
    assert!(headsteer(&["run", "--scenario", path]).status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A unit cube centred on the origin, binary STL.
fn unit_cube_stl() -> Vec<u8> {
    let c = |i: usize| [i & 1, (i >> 1) & 1, (i >> 2) & 1].map(|b| b as f32 - 0.5);
    let quads =
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let mut b = vec![0u8; 80];
    b.extend(12u32.to_le_bytes());
    for q in quads {
        for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            b.extend([0u8; 12]);
            t.iter().flat_map(|&i| c(i)).for_each(|x| b.extend(x.to_le_bytes()));
            b.extend([0u8; 2]);
        }
    }
    b
}

#[test]
fn package_path_finds_collision_meshes_for_the_rapier_world() {
    let dir = std::env::temp_dir().join(format!("headsteer-cli-mesh-{}", std::process::id()));
    let pkg = dir.join("share/cubepkg/meshes");
    std::fs::create_dir_all(&pkg).unwrap();
    std::fs::write(pkg.join("cube.stl"), unit_cube_stl()).unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let urdf = std::fs::read_to_string(format!("{root}/models/hrp2c/hrp2c.urdf")).unwrap();
    // The head's collision box, 0.2 × 0.18 × 0.21 m, becomes the unit cube mesh so scaled:
    // the same solid. (Its visual, the same box, comes first in the file.)
    let head = urdf.find(r#"<link name="HEAD_LINK1">"#).unwrap();
    let boxed = r#"<collision>
      <origin xyz="0.01 0 0.11" rpy="0 0 0"/>
      <geometry><box size="0.2 0.18 0.21"/></geometry>"#;
    let at = head + urdf[head..].find(boxed).unwrap();
    let meshed = boxed.replace(
        r#"<box size="0.2 0.18 0.21"/>"#,
        r#"<mesh filename="package://cubepkg/meshes/cube.stl" scale="0.2 0.18 0.21"/>"#,
    );
    let text = format!("{}{meshed}{}", &urdf[..at], &urdf[at + boxed.len()..]);
    let model = dir.join("hrp2c_mesh.urdf");
    std::fs::write(&model, text).unwrap();
    let config = format!("{root}/models/hrp2c/hrp2c.toml");
    let run = |extra: &[&str]| {
        let mut args = vec!["run", "--scenario", "look-under-table", "--world", "rapier", "--json"];
        args.extend(["--config", &config, "--model", model.to_str().unwrap()]);
        args.extend(extra);
        Command::new(env!("CARGO_BIN_EXE_headsteer"))
            .args(&args)
            .env_remove("ROS_PACKAGE_PATH")
            .output()
            .unwrap()
    };
    // Not found: one line naming the URDF, the <mesh>'s line and the folders to give.
    let out = run(&[]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    for part in ["hrp2c_mesh.urdf", "<mesh> in <link name=\"HEAD_LINK1\">", "--package-path"] {
        assert!(err.contains(part), "'{part}' missing from: {err}");
    }
    // Found through --package-path: the head never touches anything, so the run is the
    // built-in box's to the last bit.
    let share = dir.join("share");
    let meshed = run(&[
        "--package-path",
        dir.join("elsewhere").to_str().unwrap(),
        "--package-path",
        share.to_str().unwrap(),
    ]);
    assert!(meshed.status.success(), "{}", String::from_utf8_lossy(&meshed.stderr));
    let boxed =
        headsteer(&["run", "--scenario", "look-under-table", "--world", "rapier", "--json"]);
    assert!(boxed.status.success());
    assert_eq!(String::from_utf8(meshed.stdout).unwrap(), String::from_utf8(boxed.stdout).unwrap());
    let _ = std::fs::remove_dir_all(&dir);
}
