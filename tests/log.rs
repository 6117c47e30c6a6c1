//! MCAP run logs: structure, Foxglove schemas, contents checked against the controller and
//! forward kinematics, and byte-identical files for identical runs.

mod log_support;

use std::collections::BTreeMap;
use std::io::Cursor;

use headsteer::log::{ControllerStateMsg, LogFile, schema, topics};
use headsteer::{
    Command, Config, Controller, Kinematic, LogSettings, Logger, Observation, RunInfo, Runner,
    State, Tick,
};
use log_support::messages;
use serde_json::Value;

/// Yaw to the left at full deflection (the robot steps after about two seconds), with a
/// non-finite and an out-of-range command early on.
fn commands(ticks: usize) -> Vec<Command> {
    (0..ticks)
        .map(|i| match i {
            20 => Command::new([f64::NAN, 0.0, 0.0, 0.0, 0.0, 1.0]),
            30 => Command::new([2.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
            _ => Command::new([0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
        })
        .collect()
}

fn record(commands: &[Command], settings: LogSettings) -> (Vec<u8>, Vec<State>, Controller) {
    let config = Config::builtin().unwrap();
    let mut runner = Runner::new(Controller::new(config.clone()).unwrap(), Kinematic);
    let run = RunInfo::new("test-turn", "yaw left", "kinematic");
    let cursor = Cursor::new(Vec::new());
    let mut logger = Logger::new(cursor, &config, &runner.view(), &run, settings).unwrap();
    let mut states = vec![runner.state().clone()];
    for c in commands {
        let tick = runner.tick(c).unwrap();
        logger.log_tick(&tick).unwrap();
        states.push(runner.state().clone());
    }
    (logger.finish().unwrap().into_inner(), states, runner.into_parts().0)
}

const TICKS: usize = 1000;

#[test]
fn the_same_run_gives_a_byte_identical_file() {
    let c = commands(TICKS);
    let (a, _, _) = record(&c, LogSettings::default());
    let (b, _, _) = record(&c, LogSettings::default());
    assert!(a.len() > 10_000);
    assert!(a == b, "two recordings of the same run differ");
    // And the comparison can fail: one different command changes the file.
    let mut other = c.clone();
    other[500].axes[5] = 0.5;
    let (d, _, _) = record(&other, LogSettings::default());
    assert!(a != d);
}

#[test]
fn the_file_is_chunked_compressed_indexed_with_every_channel() {
    let (bytes, _, _) = record(&commands(TICKS), LogSettings::default());
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    assert!(!summary.chunk_indexes.is_empty());
    assert!(summary.chunk_indexes.iter().all(|c| c.compression == "zstd"));
    assert!(summary.chunk_indexes.iter().all(|c| !c.message_index_offsets.is_empty()));
    let stats = summary.stats.as_ref().expect("statistics");
    let mut by_topic: BTreeMap<&str, (&str, &str, u64)> = BTreeMap::new();
    for c in summary.channels.values() {
        let s = c.schema.as_ref().expect("every channel has a schema");
        assert_eq!(c.message_encoding, "json");
        assert_eq!(s.encoding, "jsonschema");
        // The schema is a JSON Schema object describing an object.
        let js: Value = serde_json::from_slice(&s.data).unwrap();
        assert_eq!(js["type"], "object", "{}", s.name);
        assert_eq!(js["title"], s.name.as_str());
        let count = stats.channel_message_counts.get(&c.id).copied().unwrap_or(0);
        by_topic.insert(c.topic.as_str(), (s.name.as_str(), c.message_encoding.as_str(), count));
    }
    let n = TICKS as u64;
    let expect = [
        (topics::INPUT_RAW, schema::names::INPUT, Some(n)),
        (topics::INPUT_FILTERED, schema::names::INPUT, Some(n)),
        (topics::CONTROLLER_STATE, schema::names::CONTROLLER_STATE, Some(n + 1)),
        (topics::TF, "foxglove.FrameTransforms", Some(n / 4 + 1)),
        (topics::SCENE, "foxglove.SceneUpdate", Some(n / 4 + 1)),
        (topics::SCENE_FOOTPRINTS, "foxglove.SceneUpdate", None),
        (topics::CONTROLLER_FOOTSTEPS, schema::names::FOOTSTEPS, None),
        (topics::ROBOT_DESCRIPTION, "std_msgs/String", Some(1)),
        (topics::LOG, "foxglove.Log", None),
    ];
    for (topic, name, count) in expect {
        let (s, _, c) = by_topic.get(topic).unwrap_or_else(|| panic!("no channel {topic}"));
        assert_eq!(*s, name, "{topic}");
        if let Some(count) = count {
            assert_eq!(*c, count, "{topic}");
        }
    }
    assert!(!by_topic.contains_key(topics::SIM_MEASURED), "no simulation in this run");
    // The run's config is stored.
    let meta = summary.metadata_indexes.iter().find(|m| m.name == "headsteer.run").unwrap();
    let meta = mcap::read::metadata(&bytes, meta).unwrap().metadata;
    assert_eq!(meta["robot_toml"], wbik::builtin::HRP2C_CONFIG);
    assert_eq!(meta["robot_urdf"], wbik::builtin::HRP2C_URDF);
    assert_eq!(meta["scenario"], "test-turn");
    assert_eq!(meta["world"], "kinematic");
    // Log times are the simulated time.
    let states = messages(&bytes, topics::CONTROLLER_STATE);
    for (k, (t, v)) in states.iter().enumerate() {
        assert_eq!(*t, (k as u64) * 5_000_000);
        assert_eq!(
            v["timestamp"]["sec"].as_u64().unwrap() * 1_000_000_000
                + v["timestamp"]["nsec"].as_u64().unwrap(),
            *t
        );
    }
}

#[test]
fn logged_states_read_back_bit_for_bit() {
    let (bytes, states, ctl) = record(&commands(TICKS), LogSettings::default());
    let log = LogFile::from_bytes(&bytes).unwrap();
    assert_eq!(log.states.len(), states.len());
    for (k, (logged, s)) in log.states.iter().zip(&states).enumerate() {
        let expect = ControllerStateMsg::new(k as u64, s);
        assert_eq!(logged, &expect, "tick {k}");
        for (a, b) in logged.q.iter().zip(&s.q) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert_eq!(logged.com.z.to_bits(), s.com.z.to_bits());
    }
    // Inputs as given: the NaN command is null on /input/raw, the state's input is zeroed.
    assert_eq!(log.raw[20].axes[0], None);
    assert_eq!(log.raw[30].axes[0], Some(2.0));
    assert!(log.states[21].refused && log.states[31].refused);
    assert_eq!(log.states.last().unwrap().refused_total, 2);
    for (m, s) in log.filtered.iter().zip(&states[1..]) {
        assert_eq!(m.axes.map(|a| a.unwrap().to_bits()), s.filtered.map(f64::to_bits));
    }
    // The footsteps as the controller has them.
    let last = log.footsteps.last().unwrap();
    assert!(!ctl.executed_footsteps().is_empty(), "the turn should have stepped");
    assert_eq!(last.executed as usize, ctl.executed_footsteps().len());
    assert_eq!(last.planned.len(), ctl.planned_footsteps().len());
    for (m, f) in last.planned.iter().zip(ctl.planned_footsteps()) {
        assert_eq!((m.position.x, m.position.y, m.yaw), (f.position.x, f.position.y, f.yaw));
    }
    assert_eq!(log.meta.joint_names.len(), 30);
}

#[test]
fn tf_gives_every_link_as_forward_kinematics_places_it() {
    let (bytes, states, ctl) = record(&commands(400), LogSettings::default());
    let model = &ctl.config().robot.model;
    let head = &ctl.config().robot.config.frames.head;
    let tf = messages(&bytes, topics::TF);
    assert_eq!(tf.len(), 101);
    for (t, msg) in &tf {
        let k = (*t / 5_000_000) as usize;
        let list = msg["transforms"].as_array().unwrap();
        // Every URDF link, child of `world`.
        let names: Vec<&str> = list.iter().map(|x| x["child_frame_id"].as_str().unwrap()).collect();
        let links: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, links);
        assert!(list.iter().all(|x| x["parent_frame_id"] == "world"));
        // The head link where the controller says the head is (an independent path: the
        // controller's own FK, the logger's FK from q and the base).
        let h = list.iter().find(|x| x["child_frame_id"] == head.as_str()).unwrap();
        let p = states[k].head.translation.vector;
        let q = states[k].head.rotation.quaternion();
        let tr = &h["translation"];
        let ro = &h["rotation"];
        for (got, want) in [
            (&tr["x"], p.x),
            (&tr["y"], p.y),
            (&tr["z"], p.z),
            (&ro["x"], q.i),
            (&ro["y"], q.j),
            (&ro["z"], q.k),
            (&ro["w"], q.w),
        ] {
            assert!((got.as_f64().unwrap() - want).abs() < 1e-6, "tick {k}: {got} vs {want}");
        }
    }
}

#[test]
fn the_scene_shows_support_polygon_safe_circle_com_and_zmp() {
    let (bytes, states, ctl) = record(&commands(TICKS), LogSettings::default());
    let r = ctl.config().stepping.safe_radius;
    let scene = messages(&bytes, topics::SCENE);
    assert!(!scene.is_empty());
    for (t, msg) in scene.iter().step_by(10) {
        let s = &states[(*t / 5_000_000) as usize];
        let entity = |id: &str| {
            msg["entities"].as_array().unwrap().iter().find(|e| e["id"] == id).unwrap().clone()
        };
        let centre = s.feet.center();
        let circle = entity("safe_circle");
        let points = circle["lines"][0]["points"].as_array().unwrap();
        assert!(points.len() > 16);
        for p in points {
            let d = ((p["x"].as_f64().unwrap() - centre.x).powi(2)
                + (p["y"].as_f64().unwrap() - centre.y).powi(2))
            .sqrt();
            assert!((d - r).abs() < 1e-5, "safe circle point at {d} m, radius {r}");
        }
        let poly = entity("support_polygon");
        let pts = poly["lines"][0]["points"].as_array().unwrap();
        let verts = s.support_polygon.vertices();
        assert_eq!(pts.len(), verts.len() + 1, "a closed line strip");
        assert_eq!(poly["lines"][0]["type"], 0);
        for (p, v) in pts.iter().zip(verts) {
            assert!((p["x"].as_f64().unwrap() - v.x).abs() < 1e-6);
            assert!((p["y"].as_f64().unwrap() - v.y).abs() < 1e-6);
        }
        let com = entity("com");
        assert!(
            (com["spheres"][0]["pose"]["position"]["x"].as_f64().unwrap() - s.com.x).abs() < 1e-6
        );
        let zmp = entity("zmp");
        assert!(
            (zmp["spheres"][0]["pose"]["position"]["y"].as_f64().unwrap() - s.zmp.y).abs() < 1e-6
        );
    }
    // Footprints: one rectangle (4 corners, 8 indices) per executed step, the sole's size.
    let prints = messages(&bytes, topics::SCENE_FOOTPRINTS);
    let (_, last) = prints.last().unwrap();
    let executed = last["entities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == "footprints/executed")
        .unwrap();
    let line = &executed["lines"][0];
    let n = ctl.executed_footsteps().len();
    assert!(n >= 1);
    assert_eq!(line["points"].as_array().unwrap().len(), 4 * n);
    assert_eq!(line["indices"].as_array().unwrap().len(), 8 * n);
    let feet = ctl.config().robot.config.feet;
    let p = |i: usize| {
        let v = &line["points"][i];
        (v["x"].as_f64().unwrap(), v["y"].as_f64().unwrap())
    };
    let side = |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
    let (s1, s2) = (side(p(0), p(1)), side(p(1), p(2)));
    let (lo, hi) = (s1.min(s2), s1.max(s2));
    assert!((hi - feet.length).abs() < 1e-5 && (lo - feet.width).abs() < 1e-5, "{s1} x {s2}");
}

#[test]
fn phase_changes_steps_and_refused_commands_are_log_messages() {
    let (bytes, states, _) = record(&commands(TICKS), LogSettings::default());
    let logs = messages(&bytes, topics::LOG);
    let text = |level: u64| -> Vec<String> {
        logs.iter()
            .filter(|(_, m)| m["level"] == level)
            .map(|(_, m)| m["message"].as_str().unwrap().to_string())
            .collect()
    };
    let warnings = text(3);
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings[0].contains("refused") && warnings[0].contains("NaN"), "{warnings:?}");
    assert!(warnings[1].contains("outside"), "{warnings:?}");
    // One INFO line per phase change, at the tick it happened.
    let changes: Vec<u64> = (1..states.len())
        .filter(|&k| states[k].phase != states[k - 1].phase)
        .map(|k| k as u64 * 5_000_000)
        .collect();
    assert!(changes.len() >= 3, "the turn should stop, straighten and step");
    let logged: Vec<u64> = logs
        .iter()
        .filter(|(_, m)| m["message"].as_str().unwrap().starts_with("phase "))
        .map(|(t, _)| *t)
        .collect();
    assert_eq!(logged, changes);
    assert!(text(2).iter().any(|m| m.starts_with("step 1:")));
}

#[test]
fn a_simulation_sample_adds_the_measured_channel() {
    // A measured plant's observation, made by hand: what a world's sensors would give.
    let config = Config::builtin().unwrap();
    let mut ctl = Controller::new(config.clone()).unwrap();
    let run = RunInfo::new("sim", "", "rapier");
    let view =
        |ctl: &Controller, c: &Command, o: Option<&Observation>, f: &mut dyn FnMut(&Tick)| {
            let s = ctl.state();
            f(&Tick {
                world: "rapier",
                command: c,
                state: s,
                planned: ctl.planned_footsteps(),
                executed: ctl.executed_footsteps().len(),
                q_command: &s.q,
                observation: o,
            })
        };
    let mut logger = None;
    view(&ctl, &Command::ZERO, None, &mut |t| {
        logger = Some(
            Logger::new(Cursor::new(Vec::new()), &config, t, &run, LogSettings::default()).unwrap(),
        );
    });
    let mut logger = logger.unwrap();
    for _ in 0..8 {
        let c = Command::ZERO;
        ctl.tick(&c);
        let s = ctl.state();
        let o = Observation {
            camera: None,
            time: s.time,
            q: s.q.clone(),
            base: s.base,
            com: s.com,
            soles: [s.feet.left, s.feet.right],
            force: [
                nalgebra::Vector3::new(0.0, 0.0, 284.0),
                nalgebra::Vector3::new(0.0, 0.0, 285.0),
            ],
            cop_feet: [Some(s.feet.left.position.xy()), None],
            cop: Some(s.com.xy()),
            contact: [true, false],
            support_polygon: None,
            cop_margin: 0.0,
            visible: None,
            fall: None,
        };
        view(&ctl, &c, Some(&o), &mut |t| logger.log_tick(t).unwrap());
    }
    let bytes = logger.finish().unwrap().into_inner();
    let log = LogFile::from_bytes(&bytes).unwrap();
    assert_eq!(log.sim.len(), 8);
    assert_eq!(log.sim[0].feet[0].force.z, 284.0);
    assert_eq!(log.sim[0].feet[1].cop, None);
    assert_eq!(log.meta.world, "rapier");
    let scene = messages(&bytes, topics::SCENE);
    let (_, last) = scene.last().unwrap();
    let cop = last["entities"].as_array().unwrap().iter().find(|e| e["id"] == "cop").unwrap();
    assert_eq!(cop["spheres"].as_array().unwrap().len(), 2);
}

#[test]
fn log_settings_are_built_and_validated_not_clamped() {
    assert_eq!(LogSettings::builder().build().unwrap(), LogSettings::default());
    let s = LogSettings::builder().visual_period(10).zstd_level(19).build().unwrap();
    assert_eq!((s.visual_period, s.zstd_level), (10, 19));
    for bad in [
        LogSettings::builder().visual_period(0).build(),
        LogSettings::builder().zstd_level(0).build(),
        LogSettings::builder().zstd_level(20).build(),
    ] {
        assert!(matches!(bad, Err(headsteer::LogError::Settings(_))), "{bad:?}");
    }
    // A struct literal that bypasses the builder is refused by the logger itself.
    let config = Config::builtin().unwrap();
    let runner = Runner::new(Controller::new(config.clone()).unwrap(), Kinematic);
    let run = RunInfo::new("bad", "", "kinematic");
    let bad = LogSettings { visual_period: 0, ..LogSettings::default() };
    let r = Logger::new(Cursor::new(Vec::new()), &config, &runner.view(), &run, bad);
    assert!(matches!(r, Err(headsteer::LogError::Settings(_))));
}

/// What a tap was given: channels (topic, schema name, schema) and messages, in order.
type Tapped = (BTreeMap<u16, (String, String, Vec<u8>)>, Vec<(u16, u64, Vec<u8>)>);

/// Collects what a tap is given.
#[derive(Default)]
struct Collect {
    log: std::sync::Arc<std::sync::Mutex<Tapped>>,
}

impl headsteer::log::Tap for Collect {
    fn channel(
        &mut self,
        id: u16,
        topic: &str,
        schema_name: &str,
        schema: &[u8],
        _metadata: &BTreeMap<String, String>,
    ) {
        let mut l = self.log.lock().unwrap();
        l.0.insert(id, (topic.to_string(), schema_name.to_string(), schema.to_vec()));
    }

    fn message(&mut self, id: u16, log_time_ns: u64, data: &[u8]) {
        let mut l = self.log.lock().unwrap();
        assert!(l.0.contains_key(&id), "message on channel {id} before the channel");
        l.1.push((id, log_time_ns, data.to_vec()));
    }
}

#[test]
fn a_tap_gets_the_files_channels_and_bytes_and_a_tapped_file_is_unchanged() {
    let c = commands(400);
    let (plain, _, _) = record(&c, LogSettings::default());
    let config = Config::builtin().unwrap();
    let mut runner = Runner::new(Controller::new(config.clone()).unwrap(), Kinematic);
    let run = RunInfo::new("test-turn", "yaw left", "kinematic");
    let tap = Collect::default();
    let seen = tap.log.clone();
    let mut logger = Logger::tapped(
        Some(Cursor::new(Vec::new())),
        Box::new(tap),
        &config,
        &runner.view(),
        &run,
        LogSettings::default(),
    )
    .unwrap();
    for cmd in &c {
        let tick = runner.tick(cmd).unwrap();
        logger.log_tick(&tick).unwrap();
    }
    let tapped = logger.finish().unwrap().into_inner();
    assert!(tapped == plain, "a tap changed the file");

    // Every message of the file, in file order, is what the tap got, byte for byte.
    let (channels, got) = std::mem::take(&mut *seen.lock().unwrap());
    let file: Vec<_> = mcap::MessageStream::new(&tapped)
        .unwrap()
        .map(|m| m.unwrap())
        .map(|m| {
            let schema = m.channel.schema.as_ref().unwrap();
            let (topic, name, data) = &channels[&m.channel.id];
            assert_eq!((topic, name), (&m.channel.topic, &schema.name));
            assert!(*data == schema.data.to_vec(), "schema of {topic}");
            (m.channel.id, m.log_time, m.data.to_vec())
        })
        .collect();
    assert!(file.len() > 1000, "{}", file.len());
    assert_eq!(file.len(), got.len());
    assert!(file == got, "the tap's messages differ from the file's");

    // Without a file the tap gets the same messages.
    let mut runner = Runner::new(Controller::new(config.clone()).unwrap(), Kinematic);
    let tap = Collect::default();
    let seen = tap.log.clone();
    let mut logger = Logger::<Cursor<Vec<u8>>>::tapped(
        None,
        Box::new(tap),
        &config,
        &runner.view(),
        &run,
        LogSettings::default(),
    )
    .unwrap();
    for cmd in &c {
        logger.log_tick(&runner.tick(cmd).unwrap()).unwrap();
    }
    assert!(logger.finish().is_err(), "finish of a logger without a file");
    let fileless = std::mem::take(&mut seen.lock().unwrap().1);
    assert!(fileless == got, "a logger without a file tapped other messages");
}

#[test]
fn props_are_cubes_of_every_scene_update_and_absent_without_props() {
    let config = Config::builtin().unwrap();
    let hrp2c = headsteer::wbik::builtin::hrp2c().unwrap();
    let scene = headsteer::sim::scene_by_name("hidden-object", &hrp2c).unwrap();
    let props = headsteer::prop_boxes(&scene);
    assert_eq!(props.len(), scene.props().len());
    let mut runner = Runner::new(Controller::new(config.clone()).unwrap(), Kinematic);
    let run = RunInfo::new("t", "props", "kinematic").props(props.clone());
    let mut logger =
        Logger::new(Cursor::new(Vec::new()), &config, &runner.view(), &run, LogSettings::default())
            .unwrap();
    for _ in 0..8 {
        logger.log_tick(&runner.tick(&Command::ZERO).unwrap()).unwrap();
    }
    let bytes = logger.finish().unwrap().into_inner();
    let updates = messages(&bytes, topics::SCENE);
    assert_eq!(updates.len(), 3, "ticks 0, 4, 8");
    for (_, u) in &updates {
        let e = u["entities"].as_array().unwrap().iter().find(|e| e["id"] == "props").unwrap();
        let cubes = e["cubes"].as_array().unwrap();
        assert_eq!(cubes.len(), props.len());
        for (cube, prop) in cubes.iter().zip(scene.props()) {
            let p = &cube["pose"]["position"];
            let t = prop.pose.translation.vector;
            for (k, v) in [t.x, t.y, t.z].into_iter().enumerate() {
                let got = p[["x", "y", "z"][k]].as_f64().unwrap();
                assert!((got - v).abs() < 1e-6, "{}: {got} vs {v}", prop.name);
            }
            let size = cube["size"]["x"].as_f64().unwrap();
            assert!((size - 2.0 * prop.half_extents.x).abs() < 1e-6);
        }
    }
    let (plain, _, _) = record(&commands(8), LogSettings::default());
    for (_, u) in messages(&plain, topics::SCENE) {
        assert!(u["entities"].as_array().unwrap().iter().all(|e| e["id"] != "props"));
    }
}
