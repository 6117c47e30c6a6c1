//! An observer behind a bounded queue on its own thread (the live loop's log writer): it sees
//! every tick in order and writes the same bytes as in the loop's thread; a full queue loses
//! ticks without blocking and counts them.

use std::io::Cursor;
use std::sync::mpsc;

use headsteer::offload::Offload;
use headsteer::{
    Config, Controller, Kinematic, LogSettings, Logger, Observer, ObserverError, RunInfo, Runner,
    Scenario, Tick,
};

fn runner() -> Runner<Kinematic> {
    Runner::new(Controller::new(Config::builtin().unwrap()).unwrap(), Kinematic)
}

/// A turn: steps, so footsteps are planned on the way.
fn commands() -> Vec<headsteer::Command> {
    let script = "# yaw left\n0, 0,0,0, 0,0,0\n0.2, 0,0,0, 0,0,1\n6, 0,0,0, 0,0,1\n";
    Scenario::parse("turn", script).unwrap().commands(0.005)
}

#[test]
fn an_offloaded_log_is_byte_identical_to_one_written_in_the_loop() {
    let config = Config::builtin().unwrap();
    let run = RunInfo::new("turn", "yaw left", "kinematic");
    let new_log = |r: &Runner<Kinematic>| {
        Logger::new(Cursor::new(Vec::new()), &config, &r.view(), &run, LogSettings::default())
            .unwrap()
    };

    let mut inline = runner();
    let mut log = new_log(&inline);
    inline.run(commands(), &mut [&mut log]).unwrap();
    let a = log.finish().unwrap().into_inner();

    let mut offloaded = runner();
    let mut queue = Offload::new(new_log(&offloaded), 100_000, 0);
    offloaded.run(commands(), &mut [&mut queue]).unwrap();
    assert_eq!(queue.dropped(), 0);
    let b = queue.finish().unwrap().finish().unwrap().into_inner();
    assert!(inline.state().steps >= 1, "the turn should step");
    assert!(a.len() > 10_000 && a == b, "the offloaded log differs");
}

/// Counts the ticks it sees, each only after the test lets it go.
struct Gate {
    release: mpsc::Receiver<()>,
    seen: Vec<u64>,
    planned: usize,
}

impl Observer for Gate {
    fn observe(&mut self, tick: &Tick<'_>) -> Result<(), ObserverError> {
        let _ = self.release.recv();
        self.seen.push(tick.state.tick);
        self.planned = tick.planned.len();
        Ok(())
    }
}

#[test]
fn a_full_queue_drops_and_counts_without_blocking() {
    let (go, release) = mpsc::channel();
    let mut r = runner();
    let mut queue = Offload::new(Gate { release, seen: Vec::new(), planned: 0 }, 3, 0);
    let commands = commands();
    let n = commands.len();
    // The gate holds the worker: the loop must still run every tick at once.
    r.run(commands, &mut [&mut queue]).unwrap();
    let dropped = queue.dropped();
    assert!(dropped as usize >= n - 5, "{dropped} of {n} dropped");
    for _ in 0..n {
        go.send(()).unwrap();
    }
    let gate = queue.finish().unwrap();
    assert_eq!(gate.seen.len() as u64 + dropped, n as u64);
    assert!(gate.seen.windows(2).all(|w| w[0] < w[1]), "in order: {:?}", gate.seen);
}

#[test]
fn footsteps_planned_on_ticks_that_did_not_go_through_arrive_with_the_next_one() {
    // Only every tenth tick reaches the queue (the others as if dropped): the observer still
    // ends with the whole footstep list.
    let (go, release) = mpsc::channel();
    let commands = commands();
    for _ in 0..commands.len() {
        go.send(()).unwrap();
    }
    let mut r = runner();
    let mut queue = Offload::new(Gate { release, seen: Vec::new(), planned: 0 }, 10_000, 0);
    let mut planned_on_skipped_tick = false;
    for c in commands {
        let before = r.controller().planned_footsteps().len();
        r.tick(&c).unwrap();
        let tick = r.view();
        if tick.state.tick.is_multiple_of(10) {
            queue.observe(&tick).unwrap();
        } else {
            planned_on_skipped_tick |= tick.planned.len() > before;
        }
    }
    let last = r.view();
    queue.observe(&last).unwrap();
    let gate = queue.finish().unwrap();
    assert!(planned_on_skipped_tick, "the test needs a plan on a skipped tick");
    assert_eq!(gate.planned, r.controller().planned_footsteps().len());
}
