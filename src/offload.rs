//! [`Offload`]: an observer run on a thread of its own behind a bounded queue, so a slow one
//! (a log writer serialising JSON and compressing, a network sink) never delays a real-time
//! tick. A full queue loses the tick for that observer and counts it; nothing blocks.

use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;

use controller::{Command, Observation, Observer, ObserverError, State, Tick};
use zmp_preview::Footstep;

/// A tick, owned, on its way to the observer's thread.
struct Record {
    world: &'static str,
    command: Command,
    state: State,
    /// Footsteps planned since the last record that went through.
    planned_tail: Vec<Footstep>,
    executed: usize,
    q_command: Vec<f64>,
    observation: Option<Observation>,
}

/// An observer on its own thread: [`Observer::observe`] hands the tick over and returns at
/// once; [`Offload::finish`] drains the queue and gives the observer back.
pub struct Offload<O: Observer + Send + 'static> {
    tx: Option<SyncSender<Record>>,
    worker: Option<JoinHandle<Result<O, ObserverError>>>,
    /// Planned footsteps that reached the queue so far.
    sent_planned: usize,
    dropped: u64,
}

impl<O: Observer + Send + 'static> Offload<O> {
    /// Runs `observer` on a new thread behind a queue of `capacity` ticks (at least 1).
    pub fn new(observer: O, capacity: usize, planned_so_far: usize) -> Offload<O> {
        let (tx, rx) = sync_channel::<Record>(capacity.max(1));
        let worker = std::thread::spawn(move || work(observer, rx));
        Offload { tx: Some(tx), worker: Some(worker), sent_planned: planned_so_far, dropped: 0 }
    }

    /// Ticks lost because the queue was full (or the observer had failed).
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Waits for the queued ticks to be observed and returns the observer, or its first
    /// error.
    pub fn finish(mut self) -> Result<O, ObserverError> {
        drop(self.tx.take());
        match self.worker.take().map(JoinHandle::join) {
            Some(Ok(r)) => r,
            _ => Err(ObserverError::new(OffloadError("the observer's thread panicked"))),
        }
    }
}

#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct OffloadError(&'static str);

fn work<O: Observer>(mut observer: O, rx: Receiver<Record>) -> Result<O, ObserverError> {
    let mut planned: Vec<Footstep> = Vec::new();
    for r in rx {
        planned.extend_from_slice(&r.planned_tail);
        let tick = Tick {
            world: r.world,
            command: &r.command,
            state: &r.state,
            planned: &planned,
            executed: r.executed,
            q_command: &r.q_command,
            observation: r.observation.as_ref(),
        };
        observer.observe(&tick)?;
    }
    Ok(observer)
}

impl<O: Observer + Send + 'static> Observer for Offload<O> {
    fn observe(&mut self, tick: &Tick<'_>) -> Result<(), ObserverError> {
        let Some(tx) = &self.tx else {
            self.dropped += 1;
            return Ok(());
        };
        let record = Record {
            world: tick.world,
            command: *tick.command,
            state: tick.state.clone(),
            planned_tail: tick.planned[self.sent_planned.min(tick.planned.len())..].to_vec(),
            executed: tick.executed,
            q_command: tick.q_command.to_vec(),
            observation: tick.observation.cloned(),
        };
        match tx.try_send(record) {
            Ok(()) => self.sent_planned = tick.planned.len(),
            Err(TrySendError::Full(_)) => self.dropped += 1,
            // The observer failed and its thread ended: `finish` reports why.
            Err(TrySendError::Disconnected(_)) => {
                self.dropped += 1;
                self.tx = None;
            }
        }
        Ok(())
    }
}
