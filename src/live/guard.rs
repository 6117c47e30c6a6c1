//! Input validation and the watchdog, between the IPC and the controller.
//!
//! Every received [`InputSample`] is checked before anything of it reaches the filter:
//!
//! 1. every axis finite (else refused as *non-finite*);
//! 2. every axis within [−1, 1] (the controller's own rule, [`Command::validate`]; else
//!    *out of range*);
//! 3. the sequence number above the last accepted one (else *sequence*: stale or repeated);
//!    after the watchdog has expired, the next valid sample starts a new stream with any
//!    sequence number, so a restarted publisher is accepted;
//! 4. the sender's timestamp at most `max_age` old and at most `max_lead` ahead of the
//!    receiver's clock (else *timestamp*).
//!
//! A refused sample changes nothing but a counter. The command given to the controller is the
//! last accepted one while it is fresh; once no sample has been accepted for the watchdog time
//! (100 ms), it is zero, and the minimum-jerk filter brings the head to rest smoothly.
//!
//! The guard reads no clock: the caller passes the time, so it is tested and fuzzed
//! deterministically.

use super::LiveError;
use crate::Command;

use super::payload::{HealthCounters, InputSample};

/// Why a sample was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum Refusal {
    /// An axis is NaN or infinite.
    #[error("an axis is not finite")]
    NonFinite,
    /// An axis lies outside [−1, 1].
    #[error("an axis is outside [-1, 1]")]
    OutOfRange,
    /// The sequence number is not above the last accepted one.
    #[error("sequence number {got} is not above {last}")]
    Sequence {
        /// The sample's.
        got: u64,
        /// The last accepted.
        last: u64,
    },
    /// The sender's timestamp is too old or in the future.
    #[error("timestamp is {age_ns} ns old (negative: ahead)")]
    Timestamp {
        /// Receiver time minus sender time, ns.
        age_ns: i128,
    },
}

/// Settings of the [`InputGuard`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GuardSettings {
    /// Without a fresh accepted sample for this long, the command is zero. Default 100 ms.
    pub watchdog_ns: u64,
    /// Oldest accepted sample (receiver time minus sender time). Default 100 ms.
    pub max_age_ns: u64,
    /// Furthest a sample's timestamp may be ahead of the receiver's clock (the sender read
    /// the clock after the receiver did). Default 5 ms.
    pub max_lead_ns: u64,
}

impl Default for GuardSettings {
    fn default() -> GuardSettings {
        GuardSettings { watchdog_ns: 100_000_000, max_age_ns: 100_000_000, max_lead_ns: 5_000_000 }
    }
}

impl GuardSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> GuardSettingsBuilder {
        GuardSettingsBuilder { settings: GuardSettings::default() }
    }

    /// Checks the fields: a watchdog of at least 1 ns.
    pub fn validate(&self) -> Result<(), LiveError> {
        if self.watchdog_ns == 0 {
            return Err(LiveError::Settings("the watchdog time must be positive".into()));
        }
        Ok(())
    }
}

/// Builds [`GuardSettings`]; [`GuardSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct GuardSettingsBuilder {
    settings: GuardSettings,
}

impl GuardSettingsBuilder {
    /// Sets [`GuardSettings::watchdog_ns`].
    pub fn watchdog_ns(mut self, ns: u64) -> Self {
        self.settings.watchdog_ns = ns;
        self
    }

    /// Sets [`GuardSettings::max_age_ns`].
    pub fn max_age_ns(mut self, ns: u64) -> Self {
        self.settings.max_age_ns = ns;
        self
    }

    /// Sets [`GuardSettings::max_lead_ns`].
    pub fn max_lead_ns(mut self, ns: u64) -> Self {
        self.settings.max_lead_ns = ns;
        self
    }

    /// The settings, validated.
    pub fn build(self) -> Result<GuardSettings, LiveError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// Validates input samples and keeps the watchdog. See the module documentation.
#[derive(Debug, Clone)]
pub struct InputGuard {
    settings: GuardSettings,
    command: Command,
    last_sequence: Option<u64>,
    /// Receiver time of the last accepted sample.
    last_fresh_ns: Option<u64>,
    fresh: bool,
    counters: HealthCounters,
}

impl InputGuard {
    /// A guard that has seen nothing yet (the command is zero).
    pub fn new(settings: GuardSettings) -> InputGuard {
        InputGuard {
            settings,
            command: Command::ZERO,
            last_sequence: None,
            last_fresh_ns: None,
            fresh: false,
            counters: HealthCounters::default(),
        }
    }

    /// The settings.
    pub fn settings(&self) -> &GuardSettings {
        &self.settings
    }

    fn expired(&self, now_ns: u64) -> bool {
        self.last_fresh_ns.is_none_or(|t| now_ns.saturating_sub(t) > self.settings.watchdog_ns)
    }

    /// Checks `sample`, received at `now_ns` (receiver's `CLOCK_MONOTONIC`); accepted, it
    /// becomes the command.
    pub fn offer(&mut self, sample: &InputSample, now_ns: u64) -> Result<(), Refusal> {
        let result = self.check(sample, now_ns);
        let c = &mut self.counters;
        match result {
            Ok(()) => {
                c.accepted += 1;
                c.last_sequence = sample.sequence;
                self.command = sample.command();
                self.last_sequence = Some(sample.sequence);
                self.last_fresh_ns = Some(now_ns);
                self.fresh = true;
            }
            Err(Refusal::NonFinite) => c.refused_non_finite += 1,
            Err(Refusal::OutOfRange) => c.refused_out_of_range += 1,
            Err(Refusal::Sequence { .. }) => c.refused_sequence += 1,
            Err(Refusal::Timestamp { .. }) => c.refused_timestamp += 1,
        }
        result
    }

    fn check(&self, sample: &InputSample, now_ns: u64) -> Result<(), Refusal> {
        let cmd = sample.command();
        if cmd.axes.iter().any(|a| !a.is_finite()) {
            return Err(Refusal::NonFinite);
        }
        if cmd.validate().is_err() {
            return Err(Refusal::OutOfRange);
        }
        if let Some(last) = self.last_sequence
            && sample.sequence <= last
            && !self.expired(now_ns)
        {
            return Err(Refusal::Sequence { got: sample.sequence, last });
        }
        let age = i128::from(now_ns) - i128::from(sample.timestamp_ns);
        if age > i128::from(self.settings.max_age_ns)
            || -age > i128::from(self.settings.max_lead_ns)
        {
            return Err(Refusal::Timestamp { age_ns: age });
        }
        Ok(())
    }

    /// The command for a tick at `now_ns`: the last accepted one while fresh, else zero (and
    /// the watchdog trip is counted once).
    pub fn command(&mut self, now_ns: u64) -> Command {
        if self.expired(now_ns) {
            if self.fresh {
                self.fresh = false;
                self.counters.watchdog_trips += 1;
            }
            self.command = Command::ZERO;
        }
        self.command
    }

    /// Whether the last [`InputGuard::command`] was the user's (not the watchdog's zero).
    pub fn is_fresh(&self) -> bool {
        self.fresh
    }

    /// The counters (the timing ones stay zero here; the live loop fills them).
    pub fn counters(&self) -> &HealthCounters {
        &self.counters
    }
}
