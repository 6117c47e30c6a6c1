//! Replay: a recorded run (kinematic or Rapier world) replays bit for bit; a tampered log is
//! caught at the tampered tick; bad files give one line and a non-zero exit, never a panic.

mod log_support;

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command as Process, Output};
use std::sync::{Arc, OnceLock};

use headsteer::log::{LogError, LogFile, topics};
use headsteer::replay::{ReplayError, replay_file};
use headsteer::{Config, LogSettings, Scenario, World, run_scenario};
use log_support::messages;
use serde_json::{Value, json};

fn headsteer(args: &[&str]) -> Output {
    Process::new(env!("CARGO_BIN_EXE_headsteer")).args(args).output().unwrap()
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("headsteer-replay-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Yaw left for 5 s: the robot stops its head, straightens and steps.
const SCRIPT: &str = "# yaw left\n0, 0,0,0, 0,0,0\n0.2, 0,0,0, 0,0,1\n5, 0,0,0, 0,0,1\n";

fn recorded(name: &str) -> (PathBuf, Vec<u8>) {
    let path = dir(name).join("run.mcap");
    let scenario = Scenario::parse("short-turn", SCRIPT).unwrap();
    let summary =
        run_scenario(Config::builtin().unwrap(), &scenario, World::Kinematic, Some(&path), |_| {})
            .unwrap();
    assert!(summary.steps >= 1, "the script should make the robot step");
    let bytes = std::fs::read(&path).unwrap();
    (path, bytes)
}

/// Rewrites a log with the mcap writer: `edit` may change a message's channel (schema) and
/// data, or drop it (`None`); `metadata` copies the run metadata.
fn rewrite(
    bytes: &[u8],
    metadata: bool,
    edit: impl FnMut(usize, mcap::Message<'static>) -> Option<mcap::Message<'static>>,
) -> Vec<u8> {
    rewrite_with(bytes, |m| metadata.then_some(m), edit)
}

/// [`rewrite`], with `meta` editing (or dropping) each metadata record.
fn rewrite_with(
    bytes: &[u8],
    mut meta: impl FnMut(mcap::records::Metadata) -> Option<mcap::records::Metadata>,
    mut edit: impl FnMut(usize, mcap::Message<'static>) -> Option<mcap::Message<'static>>,
) -> Vec<u8> {
    let mut out = mcap::Writer::new(std::io::Cursor::new(Vec::new())).unwrap();
    let summary = mcap::Summary::read(bytes).unwrap().unwrap();
    for index in &summary.metadata_indexes {
        if let Some(m) = meta(mcap::read::metadata(bytes, index).unwrap()) {
            out.write_metadata(&m).unwrap();
        }
    }
    let mut counts = std::collections::BTreeMap::<String, usize>::new();
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        let n = counts.entry(m.channel.topic.clone()).or_default();
        let index = *n;
        *n += 1;
        if let Some(m) = edit(index, m) {
            out.write(&m).unwrap();
        }
    }
    out.finish().unwrap();
    out.into_inner().into_inner()
}

fn with_json(m: mcap::Message<'static>, f: impl FnOnce(&mut Value)) -> mcap::Message<'static> {
    let mut v: Value = serde_json::from_slice(&m.data).unwrap();
    f(&mut v);
    mcap::Message { data: Cow::Owned(serde_json::to_vec(&v).unwrap()), ..m }
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// The CLI fails with one line naming `needle`, exit status 1 (not a panic's 101).
fn cli_fails(path: &Path, needle: &str) -> String {
    let out = headsteer(&["replay", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(err.contains(needle), "'{err}' should mention '{needle}'");
    err
}

#[test]
fn a_recorded_run_replays_identically() {
    let (path, _) = recorded("ok");
    let report = replay_file(&path).unwrap();
    assert_eq!(report.ticks, 1000);
    assert_eq!(report.scenario, "short-turn");
    assert!(report.steps >= 1);
    let out = headsteer(&["replay", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1);
    assert!(text.starts_with("replay OK: short-turn"), "{text}");
}

#[test]
fn the_cli_records_with_log_and_replays() {
    let d = dir("cli");
    let script = write(&d, "turn.csv", SCRIPT.as_bytes());
    let log = d.join("sub/turn.mcap");
    let out = headsteer(&[
        "run",
        "--scenario",
        script.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["scenario"], "turn");
    let out = headsteer(&["replay", log.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_tampered_joint_angle_is_caught_at_its_tick() {
    let (_, bytes) = recorded("tamper-q");
    let tampered = rewrite(&bytes, true, |i, m| {
        if m.channel.topic == topics::CONTROLLER_STATE && i == 150 {
            Some(with_json(m, |v| {
                let q = v["q"][3].as_f64().unwrap();
                v["q"][3] = json!(f64::from_bits(q.to_bits() + 1));
            }))
        } else {
            Some(m)
        }
    });
    // Without the edit, the rewritten file still replays (the rewrite itself is faithful).
    let d = dir("tamper-q");
    let faithful = rewrite(&bytes, true, |_, m| Some(m));
    assert!(replay_file(write(&d, "same.mcap", &faithful)).is_ok());
    let path = write(&d, "tampered.mcap", &tampered);
    match replay_file(&path) {
        Err(ReplayError::Differs { tick, topic, field, .. }) => {
            assert_eq!(tick, 150);
            assert_eq!(topic, topics::CONTROLLER_STATE);
            assert_eq!(field, "q[3] (RLEG_JOINT3)");
        }
        other => panic!("expected a difference at tick 150, got {other:?}"),
    }
    let err = cli_fails(&path, "tick 150");
    assert!(err.contains("q[3]"), "{err}");
}

#[test]
fn a_tampered_input_is_caught_at_its_tick() {
    let (_, bytes) = recorded("tamper-input");
    let tampered = rewrite(&bytes, true, |i, m| {
        if m.channel.topic == topics::INPUT_RAW && i == 399 {
            Some(with_json(m, |v| v["axes"][5] = json!(0.9)))
        } else {
            Some(m)
        }
    });
    match replay_file(write(&dir("tamper-input"), "t.mcap", &tampered)) {
        Err(ReplayError::Differs { tick, .. }) => assert_eq!(tick, 400),
        other => panic!("expected a difference at tick 400, got {other:?}"),
    }
}

#[test]
fn truncated_files_are_one_line_errors() {
    let (_, bytes) = recorded("truncated");
    let d = dir("truncated");
    for cut in [bytes.len() - 1, bytes.len() / 2, 100, 8, 3] {
        let path = write(&d, &format!("cut{cut}.mcap"), &bytes[..cut]);
        let e = replay_file(&path).unwrap_err();
        assert!(
            matches!(e, ReplayError::Log(LogError::Truncated(_) | LogError::NotMcap)),
            "cut at {cut}: {e}"
        );
        cli_fails(&path, if cut < 8 { "not an MCAP file" } else { "truncated" });
    }
}

#[test]
fn files_that_are_not_mcap_are_one_line_errors() {
    let d = dir("not-mcap");
    let text = write(&d, "text.mcap", b"t, x, y, z\n0, 0, 0, 0\n");
    assert_eq!(replay_file(&text).unwrap_err(), ReplayError::Log(LogError::NotMcap));
    cli_fails(&text, "not an MCAP file");
    let empty = write(&d, "empty.mcap", b"");
    cli_fails(&empty, "not an MCAP file");
    cli_fails(&d.join("no-such-file.mcap"), "no-such-file.mcap");
}

#[test]
fn a_missing_channel_is_a_one_line_error() {
    let (_, bytes) = recorded("missing");
    let d = dir("missing");
    let no_raw = rewrite(&bytes, true, |_, m| (m.channel.topic != topics::INPUT_RAW).then_some(m));
    let path = write(&d, "no-raw.mcap", &no_raw);
    assert_eq!(
        replay_file(&path).unwrap_err(),
        ReplayError::Log(LogError::MissingChannel(topics::INPUT_RAW.into()))
    );
    cli_fails(&path, "no channel /input/raw");
    let no_meta = rewrite(&bytes, false, |_, m| Some(m));
    cli_fails(&write(&d, "no-meta.mcap", &no_meta), "headsteer.run");
}

#[test]
fn a_wrong_schema_is_a_one_line_error() {
    let (_, bytes) = recorded("schema");
    let d = dir("schema");
    // The channel declares another schema.
    let renamed = rewrite(&bytes, true, |_, m| {
        if m.channel.topic != topics::CONTROLLER_STATE {
            return Some(m);
        }
        let mut ch = (*m.channel).clone();
        let mut schema = (**ch.schema.as_ref().unwrap()).clone();
        schema.name = "foxglove.Log".into();
        ch.schema = Some(Arc::new(schema));
        Some(mcap::Message { channel: Arc::new(ch), ..m })
    });
    let path = write(&d, "renamed.mcap", &renamed);
    assert!(matches!(replay_file(&path), Err(ReplayError::Log(LogError::Schema { .. }))));
    cli_fails(&path, "foxglove.Log");
    // The schema name is right but a message does not follow it.
    let garbled = rewrite(&bytes, true, |i, m| {
        if m.channel.topic == topics::CONTROLLER_STATE && i == 7 {
            Some(with_json(m, |v| *v = json!({ "tick": 7, "q": "not a list" })))
        } else {
            Some(m)
        }
    });
    let path = write(&d, "garbled.mcap", &garbled);
    match replay_file(&path) {
        Err(ReplayError::Log(LogError::Message { topic, index, .. })) => {
            assert_eq!((topic.as_str(), index), (topics::CONTROLLER_STATE, 7));
        }
        other => panic!("expected a schema error, got {other:?}"),
    }
    cli_fails(&path, "message 7 on /controller/state");
}

#[test]
fn damaged_bytes_never_panic() {
    let (_, bytes) = recorded("flips");
    let d = dir("flips");
    // Flip one byte at 160 places spread over the file (chunks, metadata, summary, footer):
    // every outcome is a value, not a panic or an abort (CRCs catch most; a flip in the
    // metadata may still replay, or differ).
    let (mut ok, mut failed) = (0, 0);
    for k in 1..=160 {
        let mut b = bytes.clone();
        let at = k * (b.len() - 1) / 161;
        b[at] ^= 0x5a;
        let path = write(&d, "flip.mcap", &b);
        match replay_file(&path) {
            Ok(_) => ok += 1,
            Err(e) => {
                failed += 1;
                assert!(!e.to_string().contains('\n'), "one line: {e}");
            }
        }
    }
    assert!(failed > ok, "{failed} flips caught, {ok} replayed");
}

/// A run of the Rapier world, recorded once for the tests below (the world is slower than
/// the kinematic one): [`SCRIPT`], with one step.
fn rapier_recorded() -> &'static (PathBuf, Vec<u8>) {
    static LOG: OnceLock<(PathBuf, Vec<u8>)> = OnceLock::new();
    LOG.get_or_init(|| {
        let path = dir("rapier").join("run.mcap");
        let scenario = Scenario::parse("short-turn", SCRIPT).unwrap();
        let config = Config::builtin().unwrap();
        let summary = run_scenario(config, &scenario, World::Rapier, Some(&path), |_| {}).unwrap();
        assert!(summary.steps >= 1, "the script should make the robot step");
        assert!(!summary.fell);
        let bytes = std::fs::read(&path).unwrap();
        (path, bytes)
    })
}

/// The run metadata record with `f` applied to its key-value map.
fn edit_meta(
    f: impl Fn(&mut BTreeMap<String, String>),
) -> impl FnMut(mcap::records::Metadata) -> Option<mcap::records::Metadata> {
    move |mut m| {
        if m.name == headsteer::log::META_NAME {
            f(&mut m.metadata);
        }
        Some(m)
    }
}

#[test]
fn a_rapier_run_replays_identically_with_its_scene() {
    let (path, _) = rapier_recorded();
    let log = LogFile::read(path).unwrap();
    assert_eq!(log.meta.scene.as_deref(), Some("empty"));
    assert_eq!(log.sim.len(), 1000);
    let report = replay_file(path).unwrap();
    assert_eq!(report.world, "rapier");
    assert_eq!(report.scene.as_deref(), Some("empty"));
    assert_eq!(report.ticks, 1000);
    assert!(report.steps >= 1);
    let out = headsteer(&["replay", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1);
    assert!(
        text.starts_with("replay OK: short-turn (rapier world, scene empty), 1000 ticks"),
        "{text}"
    );
}

#[test]
fn a_scenario_with_props_records_its_scene_and_replays_in_it() {
    // The first second of find-hidden-object, beside the screen.
    let mut scenario = Scenario::builtin("find-hidden-object").unwrap();
    let end = scenario.at(1.0).axes;
    scenario.keys.retain(|(t, _)| *t < 1.0);
    scenario.keys.push((1.0, end));
    let path = dir("rapier-props").join("hidden.mcap");
    let config = Config::builtin().unwrap();
    run_scenario(config, &scenario, World::Rapier, Some(&path), |_| {}).unwrap();
    assert_eq!(LogFile::read(&path).unwrap().meta.scene.as_deref(), Some("hidden-object"));
    let report = replay_file(&path).unwrap();
    assert_eq!(report.scene.as_deref(), Some("hidden-object"));
    assert_eq!(report.ticks, 200);
}

#[test]
fn a_tampered_measurement_is_caught_at_its_tick() {
    let (_, bytes) = rapier_recorded();
    let tampered = rewrite(bytes, true, |i, m| {
        if m.channel.topic == topics::SIM_MEASURED && i == 300 {
            Some(with_json(m, |v| {
                let f = v["feet"][0]["force"]["z"].as_f64().unwrap();
                v["feet"][0]["force"]["z"] = json!(f64::from_bits(f.to_bits() + 1));
            }))
        } else {
            Some(m)
        }
    });
    let path = write(&dir("tamper-sim"), "t.mcap", &tampered);
    match replay_file(&path) {
        Err(ReplayError::Differs { tick, topic, field, .. }) => {
            assert_eq!(tick, 301);
            assert_eq!(topic, topics::SIM_MEASURED);
            assert_eq!(field, "feet[0].force.z");
        }
        other => panic!("expected a difference at tick 301, got {other:?}"),
    }
    let err = cli_fails(&path, "tick 301");
    assert!(err.contains("/sim/measured feet[0].force.z"), "{err}");
}

#[test]
fn a_tampered_input_changes_the_rapier_replay() {
    let (_, bytes) = rapier_recorded();
    let tampered = rewrite(bytes, true, |i, m| {
        if m.channel.topic == topics::INPUT_RAW && i == 399 {
            Some(with_json(m, |v| v["axes"][5] = json!(0.9)))
        } else {
            Some(m)
        }
    });
    match replay_file(write(&dir("tamper-rapier-input"), "t.mcap", &tampered)) {
        Err(ReplayError::Differs { tick, .. }) => assert_eq!(tick, 400),
        other => panic!("expected a difference at tick 400, got {other:?}"),
    }
}

#[test]
fn a_rapier_log_without_a_scene_replays_in_its_scenarios_scene() {
    // Logs of earlier versions do not record the scene: the scenario's is taken.
    let (_, bytes) = rapier_recorded();
    let d = dir("rapier-scene");
    let old = rewrite_with(bytes, edit_meta(|m| drop(m.remove("scene"))), |_, m| Some(m));
    let path = write(&d, "old.mcap", &old);
    assert_eq!(LogFile::read(&path).unwrap().meta.scene, None);
    assert_eq!(replay_file(&path).unwrap().scene.as_deref(), Some("empty"));
    // A scene this version does not know is a one-line error.
    let unknown = rewrite_with(
        bytes,
        edit_meta(|m| drop(m.insert("scene".into(), "moon-base".into()))),
        |_, m| Some(m),
    );
    let path = write(&d, "unknown.mcap", &unknown);
    assert!(matches!(replay_file(&path), Err(ReplayError::Simulation(_))));
    cli_fails(&path, "unknown scene 'moon-base'");
}

#[test]
fn a_rapier_log_without_measurements_or_of_another_world_is_refused_clearly() {
    let (_, bytes) = rapier_recorded();
    let d = dir("rapier-refused");
    let no_sim =
        rewrite(bytes, true, |_, m| (m.channel.topic != topics::SIM_MEASURED).then_some(m));
    let path = write(&d, "no-sim.mcap", &no_sim);
    assert_eq!(
        replay_file(&path).unwrap_err(),
        ReplayError::Log(LogError::MissingChannel(topics::SIM_MEASURED.into()))
    );
    cli_fails(&path, "no channel /sim/measured");
    let other = rewrite_with(
        bytes,
        edit_meta(|m| drop(m.insert("world".into(), "mujoco".into()))),
        |_, m| Some(m),
    );
    let path = write(&d, "mujoco.mcap", &other);
    assert_eq!(replay_file(&path).unwrap_err(), ReplayError::Unsupported("mujoco".into()));
    cli_fails(&path, "'mujoco' world");
}

#[test]
fn the_cli_records_a_rapier_run_and_replays_it() {
    let d = dir("cli-rapier");
    let script = write(&d, "nod.csv", b"0, 0,0,0, 0,0,0\n0.2, 0,0,0, 0,0.5,0\n2, 0,0,0, 0,0.5,0\n");
    let log = d.join("nod.mcap");
    let (s, l) = (script.to_str().unwrap(), log.to_str().unwrap());
    let out = headsteer(&["run", "--scenario", s, "--world", "rapier", "--log", l, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = headsteer(&["replay", l]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("replay OK: nod (rapier world, scene empty), 400 ticks"), "{text}");
}

#[test]
fn a_log_that_starts_mid_run_is_refused() {
    // A second `run(log=...)` of the same Python object logs from where the first left off.
    let config = Config::builtin().unwrap();
    let ctl = headsteer::Controller::new(config.clone()).unwrap();
    let mut runner = headsteer::Runner::new(ctl, headsteer::Kinematic);
    for _ in 0..3 {
        runner.tick(&headsteer::Command::ZERO).unwrap();
    }
    let run = headsteer::RunInfo::new("later", "", "kinematic");
    let cursor = std::io::Cursor::new(Vec::new());
    let mut logger =
        headsteer::Logger::new(cursor, &config, &runner.view(), &run, LogSettings::default())
            .unwrap();
    let tick = runner.tick(&headsteer::Command::ZERO).unwrap();
    logger.log_tick(&tick).unwrap();
    let bytes = logger.finish().unwrap().into_inner();
    let path = write(&dir("mid-run"), "m.mcap", &bytes);
    assert!(matches!(replay_file(&path), Err(ReplayError::NotFromStart(t)) if t == 0.015));
    cli_fails(&path, "not at the start of a run");
}

#[test]
fn a_run_with_the_head_camera_logs_decodable_images_and_replays() {
    // The first second of find-hidden-object with the head camera on (as `--camera`), twice.
    let d = dir("camera");
    let mut paths = Vec::new();
    for k in 0..2 {
        let path = d.join(format!("camera-{k}.mcap"));
        let mut s = Scenario::builtin("find-hidden-object").unwrap();
        let end = s.at(1.0).axes;
        s.keys.retain(|(t, _)| *t < 1.0);
        s.keys.push((1.0, end));
        headsteer::run_scenario_camera(
            Config::builtin().unwrap(),
            &s,
            World::Rapier,
            &headsteer::RunOptions {
                log: Some(&path),
                camera: Some(headsteer::ImageSettings::default()),
                operator: false,
            },
            |_| {},
            &mut [],
        )
        .unwrap();
        paths.push(path);
    }
    let a = std::fs::read(&paths[0]).unwrap();
    let b = std::fs::read(&paths[1]).unwrap();
    assert!(a == b, "two camera runs differ");
    let images = messages(&a, topics::CAMERA_IMAGE);
    let calibrations = messages(&a, topics::CAMERA_CALIBRATION);
    // At tick 0 and every 20 ticks (10 Hz of sim time) of 200.
    assert_eq!(images.len(), 11);
    assert_eq!(calibrations.len(), 11);
    for (k, ((t, img), (tc, cal))) in images.iter().zip(&calibrations).enumerate() {
        assert_eq!(*t, k as u64 * 100_000_000, "image {k} at {t} ns");
        assert_eq!(t, tc);
        assert_eq!(img["frame_id"], "head_camera_optical");
        assert_eq!(img["encoding"], "rgb8");
        assert_eq!((img["width"].as_u64(), img["height"].as_u64()), (Some(160), Some(120)));
        assert_eq!(img["step"].as_u64(), Some(480));
        let bytes = headsteer::log::base64_decode(img["data"].as_str().unwrap()).unwrap();
        assert_eq!(bytes.len(), 160 * 120 * 3);
        // K from the fields of view: 80 px is tan(30°)·fx across, 60 px tan(22.5°)·fy down.
        let kk: Vec<f64> =
            cal["K"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let fx = 80.0 / 30f64.to_radians().tan();
        let fy = 60.0 / 22.5f64.to_radians().tan();
        let want = [fx, 0.0, 80.0, 0.0, fy, 60.0, 0.0, 0.0, 1.0];
        for (g, w) in kk.iter().zip(want) {
            assert!((g - w).abs() < 1e-9, "K {kk:?}");
        }
        assert_eq!(cal["P"][0].as_f64(), Some(kk[0]));
        assert_eq!(cal["frame_id"], "head_camera_optical");
    }
    // The optical frame is in /tf (from the URDF: z forward, y down of head_camera).
    let tf = messages(&a, topics::TF);
    let (_, first) = &tf[0];
    let frames = first["transforms"].as_array().unwrap();
    assert!(frames.iter().any(|f| f["child_frame_id"] == "head_camera_optical"));
    // And replay accepts the log (it ignores the camera channels).
    let report = replay_file(&paths[0]).unwrap();
    assert_eq!(report.ticks, 200);
}
