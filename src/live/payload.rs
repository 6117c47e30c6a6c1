//! The payloads of the live services, in one place.
//!
//! Both are `#[repr(C)]` structs of `f64`, `u64` and `u32` fields with explicit padding, so
//! every byte is a field and any language can match them (`docs/live.md` lists the offsets,
//! `tests/live_layout.rs` checks them, `examples/live_publisher.py` mirrors them with
//! `ctypes`). iceoryx2 matches publishers and subscribers by the type name, size and alignment;
//! the names are [`INPUT_TYPE_NAME`] and [`STATE_TYPE_NAME`].
//!
//! Frames and units: world frame (z up, x forward), SI, radians; quaternions `(x, y, z, w)`.

use iceoryx2::prelude::ZeroCopySend;
use stepper::Phase;

use crate::{Command, State};

/// iceoryx2 type name of [`InputSample`].
pub const INPUT_TYPE_NAME: &str = "headsteer::InputSample";
/// iceoryx2 type name of [`StateSample`].
pub const STATE_TYPE_NAME: &str = "headsteer::StateSample";
/// Joint positions a [`StateSample`] can carry; a robot with more joints is refused by
/// `headsteer live`.
pub const MAX_JOINTS: usize = 64;

/// One reading of the 6D input device, as a publisher sends it on `<prefix>/input`.
///
/// Layout (size 72, alignment 8): `x` 0, `y` 8, `z` 16, `roll` 24, `pitch` 32, `yaw` 40,
/// `sequence` 48, `timestamp_ns` 56, `buttons` 64, `reserved` 68.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("headsteer::InputSample")]
pub struct InputSample {
    /// Forward, in the head's own frame, in [−1, 1].
    pub x: f64,
    /// Left, in [−1, 1].
    pub y: f64,
    /// Up, in [−1, 1].
    pub z: f64,
    /// About the head's forward axis, in [−1, 1].
    pub roll: f64,
    /// About the head's left axis (positive: nose down), in [−1, 1].
    pub pitch: f64,
    /// About the head's up axis (positive: to the left), in [−1, 1].
    pub yaw: f64,
    /// Increases by at least one with every sample a publisher sends (first: any value).
    pub sequence: u64,
    /// When the sender read the device: `CLOCK_MONOTONIC` in ns (Python:
    /// `time.monotonic_ns()`), the clock every process of the machine shares.
    pub timestamp_ns: u64,
    /// Button flags (bit k: button k pressed).
    pub buttons: u32,
    /// Zero (explicit padding).
    pub reserved: u32,
}

impl InputSample {
    /// A sample of `command` with a sequence number and timestamp.
    pub fn new(command: &Command, sequence: u64, timestamp_ns: u64) -> InputSample {
        let [x, y, z, roll, pitch, yaw] = command.axes;
        InputSample {
            x,
            y,
            z,
            roll,
            pitch,
            yaw,
            sequence,
            timestamp_ns,
            buttons: command.buttons,
            reserved: 0,
        }
    }

    /// The six axes, in [`crate::AXES`] order.
    pub fn axes(&self) -> [f64; 6] {
        [self.x, self.y, self.z, self.roll, self.pitch, self.yaw]
    }

    /// The command it carries (not yet validated).
    pub fn command(&self) -> Command {
        Command { axes: self.axes(), buttons: self.buttons }
    }
}

/// A pose: position and unit quaternion `(x, y, z, w)`. Size 56, alignment 8.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("headsteer::PoseSample")]
pub struct PoseSample {
    /// Position, m.
    pub position: [f64; 3],
    /// Orientation `(x, y, z, w)`.
    pub orientation: [f64; 4],
}

impl From<&wbik::Pose> for PoseSample {
    fn from(p: &wbik::Pose) -> PoseSample {
        let v = &p.translation.vector;
        let q = p.rotation.quaternion();
        PoseSample { position: [v.x, v.y, v.z], orientation: [q.i, q.j, q.k, q.w] }
    }
}

/// `StateSample::phase`: the stepper's phase.
pub mod phase {
    use stepper::Phase;

    /// The user steers.
    pub const STEERING: u32 = Phase::Steering.code();
    /// The head is being stopped before a step.
    pub const STOPPING: u32 = Phase::Stopping.code();
    /// Chest and waist return to vertical.
    pub const STRAIGHTENING: u32 = Phase::Straightening.code();
    /// Walking a footstep plan.
    pub const STEPPING: u32 = Phase::Stepping.code();
    /// Stepping back to half-sitting (no safe step existed).
    pub const RECOVERING: u32 = Phase::Recovering.code();
}

/// The wire code of a phase (see [`phase`]; [`Phase::code`]).
pub fn phase_code(p: Phase) -> u32 {
    p.code()
}

/// `StateSample::health` flags.
pub mod health {
    /// A valid input arrived within the watchdog window; the command is the user's.
    pub const INPUT_FRESH: u32 = 1 << 0;
    /// No fresh input for the watchdog time (or never any): the command is zero.
    pub const WATCHDOG: u32 = 1 << 1;
    /// At least one input sample was refused during this tick.
    pub const REFUSED: u32 = 1 << 2;
    /// This tick started later than the lateness threshold after its deadline.
    pub const LATE: u32 = 1 << 3;
    /// The controller has failed a tick at least once (IK or stepper; the configuration was
    /// kept each time).
    pub const CONTROLLER_FAILURE: u32 = 1 << 4;
    /// The simulated robot has fallen (Rapier world).
    pub const FELL: u32 = 1 << 5;
    /// A centre of pressure is measured (`cop` is valid; Rapier world with a foot in contact).
    pub const COP_MEASURED: u32 = 1 << 6;
}

/// Counters of the input guard and the real-time loop since `headsteer live` started.
/// Size 80, alignment 8.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("headsteer::HealthCounters")]
pub struct HealthCounters {
    /// Input samples accepted.
    pub accepted: u64,
    /// Refused: an axis NaN or infinite.
    pub refused_non_finite: u64,
    /// Refused: an axis outside [−1, 1].
    pub refused_out_of_range: u64,
    /// Refused: sequence number not above the last accepted one (stale or repeated).
    pub refused_sequence: u64,
    /// Refused: sender timestamp too old or in the future.
    pub refused_timestamp: u64,
    /// Times the watchdog zeroed the command after fresh input stopped.
    pub watchdog_trips: u64,
    /// Ticks that started later than the lateness threshold.
    pub late_ticks: u64,
    /// Worst lateness of a tick's start after its deadline, ns.
    pub worst_lateness_ns: u64,
    /// Deadlines skipped because a tick overran by more than a period.
    pub missed_deadlines: u64,
    /// Sequence number of the last accepted sample.
    pub last_sequence: u64,
}

impl HealthCounters {
    /// All refused samples.
    pub fn refused(&self) -> u64 {
        self.refused_non_finite
            + self.refused_out_of_range
            + self.refused_sequence
            + self.refused_timestamp
    }
}

/// What `headsteer live` publishes on `<prefix>/state` after every tick.
///
/// Layout (size 896, alignment 8): `time` 0, `tick` 8, `steps` 16, `phase` 24, `health` 28,
/// `head` 32, `base` 88, `com` 144, `zmp` 168, `cop` 184, `n_joints` 200, `failures` 204,
/// `command` 208, `filtered` 256, `counters` 304, `q` 384.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("headsteer::StateSample")]
pub struct StateSample {
    /// Controller time since start, s (ticks × 5 ms).
    pub time: f64,
    /// Control ticks since start.
    pub tick: u64,
    /// Steps executed so far.
    pub steps: u64,
    /// Stepping phase (see [`phase`]).
    pub phase: u32,
    /// Health flags (see [`health`]).
    pub health: u32,
    /// Head frame pose (the controller's).
    pub head: PoseSample,
    /// Base (waist) pose; measured in the Rapier world (as an IMU and motion capture give it).
    pub base: PoseSample,
    /// Centre of mass, m; measured in the Rapier world (from the simulated bodies).
    pub com: [f64; 3],
    /// ZMP of the cart-table model, m.
    pub zmp: [f64; 2],
    /// Measured centre of pressure, m; NaN when not measured (kinematic world, no contact),
    /// see [`health::COP_MEASURED`].
    pub cop: [f64; 2],
    /// Joint positions in `q` (the rest are zero).
    pub n_joints: u32,
    /// Controller failures so far (saturating).
    pub failures: u32,
    /// The command the controller used this tick (validated; zero under the watchdog),
    /// [`crate::AXES`] order.
    pub command: [f64; 6],
    /// The command after the minimum-jerk filter.
    pub filtered: [f64; 6],
    /// Input and timing counters.
    pub counters: HealthCounters,
    /// Joint positions, rad, model order (`headsteer model` lists it); `n_joints` used.
    pub q: [f64; MAX_JOINTS],
}

impl Default for StateSample {
    fn default() -> StateSample {
        StateSample {
            time: 0.0,
            tick: 0,
            steps: 0,
            phase: phase::STEERING,
            health: 0,
            head: PoseSample::default(),
            base: PoseSample::default(),
            com: [0.0; 3],
            zmp: [0.0; 2],
            cop: [f64::NAN; 2],
            n_joints: 0,
            failures: 0,
            command: [0.0; 6],
            filtered: [0.0; 6],
            counters: HealthCounters::default(),
            q: [0.0; MAX_JOINTS],
        }
    }
}

impl StateSample {
    /// Fills the controller's part from `state` (tick, time, phase, poses, CoM, ZMP, joints,
    /// command, filtered command, failures). Joints past [`MAX_JOINTS`] are left out.
    pub fn fill(&mut self, tick: u64, state: &State) {
        self.time = state.time;
        self.tick = tick;
        self.steps = state.steps as u64;
        self.phase = phase_code(state.phase);
        self.head = PoseSample::from(&state.head);
        self.base = PoseSample::from(&state.base);
        self.com = [state.com.x, state.com.y, state.com.z];
        self.zmp = [state.zmp.x, state.zmp.y];
        let n = state.q.len().min(MAX_JOINTS);
        self.n_joints = n as u32;
        self.q[..n].copy_from_slice(&state.q[..n]);
        self.q[n..].fill(0.0);
        self.failures = u32::try_from(state.failures).unwrap_or(u32::MAX);
        self.command = state.input;
        self.filtered = state.filtered;
    }

    /// The joint positions carried.
    pub fn joints(&self) -> &[f64] {
        &self.q[..(self.n_joints as usize).min(MAX_JOINTS)]
    }
}
