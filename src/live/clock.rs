//! The real-time clock of the live loop: `CLOCK_MONOTONIC`, and a ticker that sleeps to
//! absolute deadlines `start + k·period`, so that a late wake-up delays one tick and never the
//! ones after it (no drift accumulates).

use rustix::io::Errno;
use rustix::thread::clock_nanosleep_absolute;
use rustix::time::{ClockId, Timespec, clock_gettime};

/// Now on `CLOCK_MONOTONIC`, ns: the clock every process of the machine shares (Python's
/// `time.monotonic_ns()`), the time base of [`super::InputSample::timestamp_ns`].
pub fn monotonic_ns() -> u64 {
    let t = clock_gettime(ClockId::Monotonic);
    (t.tv_sec as u64).wrapping_mul(1_000_000_000).wrapping_add(t.tv_nsec as u64)
}

fn timespec(ns: u64) -> Timespec {
    Timespec { tv_sec: (ns / 1_000_000_000) as _, tv_nsec: (ns % 1_000_000_000) as _ }
}

/// Sleeps until `CLOCK_MONOTONIC` reaches `deadline_ns`; returns early (false) when a signal
/// interrupts the sleep, so the caller can look at a termination request.
pub fn sleep_until(deadline_ns: u64) -> bool {
    match clock_nanosleep_absolute(ClockId::Monotonic, &timespec(deadline_ns)) {
        Ok(()) => true,
        Err(Errno::INTR) => false,
        // Only a bad timespec fails otherwise; ours is always valid. Treat as "reached".
        Err(_) => true,
    }
}

/// Timing statistics of a [`Ticker`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TickStats {
    /// Ticks started.
    pub ticks: u64,
    /// Ticks that started more than the threshold after their deadline.
    pub late: u64,
    /// Worst start lateness, ns.
    pub worst_lateness_ns: u64,
    /// Deadlines skipped because a tick overran by more than one period.
    pub missed: u64,
    /// Longest time from a tick's start to the next call of [`Ticker::wait`], ns (the work
    /// of one tick).
    pub worst_work_ns: u64,
}

/// A periodic schedule on absolute deadlines.
#[derive(Debug, Clone)]
pub struct Ticker {
    start_ns: u64,
    period_ns: u64,
    late_threshold_ns: u64,
    /// Index of the next deadline.
    next: u64,
    last_start_ns: Option<u64>,
    stats: TickStats,
}

/// When one tick started.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TickStart {
    /// `CLOCK_MONOTONIC` at wake-up, ns.
    pub now_ns: u64,
    /// Wake-up minus deadline, ns.
    pub lateness_ns: u64,
    /// Whether the lateness exceeded the threshold.
    pub late: bool,
}

impl Ticker {
    /// A ticker whose first deadline is now; a tick is late when it starts more than
    /// `late_threshold_ns` after its deadline.
    pub fn new(period_ns: u64, late_threshold_ns: u64) -> Ticker {
        Ticker {
            start_ns: monotonic_ns(),
            period_ns: period_ns.max(1),
            late_threshold_ns,
            next: 0,
            last_start_ns: None,
            stats: TickStats::default(),
        }
    }

    /// The next deadline, ns.
    pub fn deadline_ns(&self) -> u64 {
        self.start_ns + self.next * self.period_ns
    }

    /// Sleeps to the next deadline and starts a tick; `None` when a signal interrupted the
    /// sleep and `stop()` says to stop (the tick is then not started).
    pub fn wait(&mut self, mut stop: impl FnMut() -> bool) -> Option<TickStart> {
        if let Some(s) = self.last_start_ns {
            let work = monotonic_ns().saturating_sub(s);
            self.stats.worst_work_ns = self.stats.worst_work_ns.max(work);
        }
        let deadline = self.deadline_ns();
        while !sleep_until(deadline) {
            if stop() {
                return None;
            }
        }
        let now = monotonic_ns();
        let lateness = now.saturating_sub(deadline);
        // More than a period behind: skip to the next deadline still ahead (the schedule
        // stays on the grid `start + k·period`).
        let behind = lateness / self.period_ns;
        self.next += 1 + behind;
        self.stats.missed += behind;
        self.stats.ticks += 1;
        let late = lateness > self.late_threshold_ns;
        self.stats.late += u64::from(late);
        self.stats.worst_lateness_ns = self.stats.worst_lateness_ns.max(lateness);
        self.last_start_ns = Some(now);
        Some(TickStart { now_ns: now, lateness_ns: lateness, late })
    }

    /// The statistics so far.
    pub fn stats(&self) -> &TickStats {
        &self.stats
    }

    /// The period, ns.
    pub fn period_ns(&self) -> u64 {
        self.period_ns
    }
}
