//! The walking pattern: the preview controller run on the cart-table model against the
//! reference of a footstep plan, streaming ([`PreviewWalker`]) or in one go ([`generate`]).
//!
//! # Starting and changing the plan without a jolt
//! The gains come from an incremental system (see [`gains`](crate::gains)): the optimal law is
//! `Δu(k) = −Gi e(k) − Gx Δx(k) − Σ Gp(j) Δp_ref(k+j)`. Summed up it is the absolute law
//! `u(k) = −Gi (S₀ + Σe) − Gx x(k) − Σ Gp(j) p_ref(k+j)`, where the constant `S₀` carries the
//! past. Taking `S₀ = 0` would mean the whole previewed reference appeared out of nothing at
//! time 0, and the controller answers such a jump with a jerk spike (for a first step from
//! rest the ZMP shoots ~0.9 m sideways). So `S₀` is set at the first sample as if the robot had
//! stood still (zero jerk before time 0) while already knowing the plan:
//! `S₀ = −(Gx·x(−1) + Σ_{j=1..N} Gp(j) p_ref(j−1)) / Gi` with `x(−1) = A⁻¹ x(0)`. For the same
//! reason a push never changes the reference the controller has already previewed: after the
//! first tick, a new step's double support starts no earlier than N samples (the preview time)
//! after the push.
//!
//! Positions inside the controller are relative to the initial ZMP, which keeps the numbers
//! small wherever the world origin is.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::error::PreviewError;
use crate::footsteps::{Feet, FootPose, Footstep, GaitSettings, SupportPhase};
use crate::gains::{PreviewGains, PreviewSettings};
use crate::reference::{RefSample, Timeline};

/// Horizontal CoM state (world frame; m, m/s, m/s²). The CoM height is the constant z_c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComState {
    /// CoM position projected on the ground (m).
    pub position: Vector2<f64>,
    /// CoM velocity (m/s).
    pub velocity: Vector2<f64>,
    /// CoM acceleration (m/s²).
    pub acceleration: Vector2<f64>,
}

impl ComState {
    /// The CoM at rest above `position` (m).
    pub fn at_rest(position: Vector2<f64>) -> Self {
        Self { position, velocity: Vector2::zeros(), acceleration: Vector2::zeros() }
    }

    fn is_finite(&self) -> bool {
        self.position
            .iter()
            .chain(self.velocity.iter())
            .chain(self.acceleration.iter())
            .all(|v| v.is_finite())
    }
}

/// One sample of the walking pattern, at `time`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatternSample {
    /// Time since the start (s): sample index × Δt.
    pub time: f64,
    /// CoM state (the CoM height is z_c).
    pub com: ComState,
    /// ZMP of the cart-table model, `c − (z_c/g) c̈` (m).
    pub zmp: Vector2<f64>,
    /// ZMP reference the controller tracks (m).
    pub zmp_ref: Vector2<f64>,
    /// Left sole pose.
    pub left_foot: FootPose,
    /// Right sole pose.
    pub right_foot: FootPose,
    /// Support phase.
    pub phase: SupportPhase,
    /// Steps whose touch-down has happened: in the single support of step `i` (0-based, counting
    /// every step pushed) and the double support before it, this is `i`.
    pub step_index: usize,
}

/// A whole walking pattern from [`generate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Pattern {
    /// Sampling period Δt (s).
    pub dt: f64,
    /// Samples from time 0 until the CoM settled after the last step.
    pub samples: Vec<PatternSample>,
    /// False when the CoM had not settled [`SETTLE_TIMEOUT`] s after the plan's end (the
    /// samples then stop there).
    pub settled: bool,
}

/// Longest time (s) [`generate`] runs past the end of the plan waiting for the CoM to settle.
pub const SETTLE_TIMEOUT: f64 = 10.0;

/// Streaming pattern generator: push footsteps (also while walking), call [`tick`] once per
/// control period.
///
/// The reference of the next N samples sits in a ring buffer filled at construction, so
/// [`tick`] does not allocate; [`push_footstep`] may. The reference the controller has already
/// previewed is never changed: steps pushed before the first tick, or at least N samples (the
/// preview time) before the planned start of their double support, give exactly the pattern
/// [`generate`] gives for the whole plan. A step pushed later (or after the robot has stopped)
/// has its double support start N samples after the push, from wherever the final double
/// support has brought the reference, with the initial double-support duration. After the plan
/// the last reference holds.
///
/// [`tick`]: PreviewWalker::tick
/// [`push_footstep`]: PreviewWalker::push_footstep
#[derive(Debug, Clone)]
pub struct PreviewWalker {
    gains: Arc<PreviewGains>,
    core: Core,
    timeline: Timeline,
    /// Reference for samples k..=k+N; slot of sample k is `head`.
    ring: Vec<RefSample>,
    /// The same ZMP references relative to the origin.
    ring_rel: Vec<Vector2<f64>>,
    head: usize,
}

impl PreviewWalker {
    /// A walker standing with its CoM in `com` and its feet at `feet`, no steps planned. The
    /// ZMP reference starts at the ZMP of `com` and moves to the centre between the feet during
    /// the final double support; the settings are those of `gains`.
    pub fn new(
        gains: Arc<PreviewGains>,
        gait: &GaitSettings,
        com: ComState,
        feet: Feet,
    ) -> Result<Self, PreviewError> {
        let core = Core::new(&gains, com)?;
        let timeline = Timeline::new(gait, gains.settings().dt, core.origin_zmp(), &feet)?;
        let n = gains.settings().preview_steps;
        let ring: Vec<RefSample> = (0..=n as u64).map(|j| timeline.eval(j)).collect();
        let ring_rel = ring.iter().map(|r| r.zmp_ref - core.origin).collect();
        Ok(Self { gains, core, timeline, ring, ring_rel, head: 0 })
    }

    /// Appends a step to the plan: `step.foot` swings from its planned pose (after the steps
    /// pushed so far) to `step`, while the other foot supports. On error the walker is
    /// unchanged. Rules, relative to the support foot, with the limits of [`GaitSettings`]:
    /// finite position and yaw ([`StepFault::NonFinite`](crate::StepFault::NonFinite));
    /// horizontal distance ≤ `max_step_length` (`TooLong`); |yaw difference| ≤
    /// `max_relative_yaw` (`YawTooLarge`); |height difference| ≤ `max_step_rise`
    /// (`RiseTooLarge`); landing on the swing foot's own side, left foot left of the right one
    /// (`Crossing`); the swing sole neither intersecting nor closer than `min_sole_gap` to the
    /// support sole, at touch-down and at 16 points along the swing (`SoleOverlap`). The same
    /// foot may step twice in a row (the support stays on the other foot).
    pub fn push_footstep(&mut self, step: Footstep) -> Result<(), PreviewError> {
        let k = self.core.k;
        // Tick k−1 previewed up to sample k−1+N; before the first tick nothing is previewed.
        let frozen = if k == 0 { 0 } else { k + self.ring.len() as u64 - 1 };
        let first = self.timeline.push(&step, frozen)?.max(k);
        let n = self.ring.len() as u64;
        for j in first..k + n {
            let slot = (self.head + (j - k) as usize) % self.ring.len();
            self.ring[slot] = self.timeline.eval(j);
            self.ring_rel[slot] = self.ring[slot].zmp_ref - self.core.origin;
        }
        Ok(())
    }

    /// Emits the sample at the current time and advances one period. Does not allocate.
    pub fn tick(&mut self) -> PatternSample {
        let len = self.ring.len();
        if self.core.k == 0 {
            // p_ref(j − 1) for j = 1..N: slots 0..N−1 (head is 0).
            self.core.start(&self.gains, self.ring_rel[..len - 1].iter().copied());
        }
        let current = self.ring[self.head];
        let current_rel = self.ring_rel[self.head];
        // Σ_{j=1..N} Gp(j) p_ref(k+j), in increasing j, over the two halves of the ring.
        let mut preview = Vector2::zeros();
        let (before, after) = self.ring_rel.split_at(self.head + 1);
        for (r, g) in after.iter().chain(&before[..self.head]).zip(&self.gains.gp) {
            preview += r * *g;
        }
        let sample =
            self.core.step(&self.gains, &current, current_rel, preview, self.timeline.gait());
        let next = self.core.k + len as u64 - 1;
        self.ring[self.head] = self.timeline.eval(next);
        self.ring_rel[self.head] = self.ring[self.head].zmp_ref - self.core.origin;
        self.head = (self.head + 1) % len;
        self.timeline.prune(self.core.k);
        sample
    }

    /// True once the last sample emitted by [`tick`](Self::tick) had every planned step done,
    /// the reference holding still, and the CoM settled on it (within the gait's settle
    /// tolerances).
    pub fn is_done(&self) -> bool {
        self.core.done(self.timeline.steps(), self.timeline.end())
    }

    /// Planned steps not yet finished (touch-down not yet reached), the current one included.
    pub fn remaining_steps(&self) -> usize {
        self.timeline.steps() - self.ring[self.head].step_index
    }

    /// Steps pushed so far.
    pub fn steps_planned(&self) -> usize {
        self.timeline.steps()
    }

    /// Feet after the last planned step: where the next step is taken from.
    pub fn planned_feet(&self) -> &Feet {
        self.timeline.planned_feet()
    }

    /// Time of the next sample (s).
    pub fn time(&self) -> f64 {
        self.core.k as f64 * self.gains.settings().dt
    }

    /// CoM state of the next sample.
    pub fn com(&self) -> ComState {
        self.core.com()
    }

    /// The gains in use.
    pub fn gains(&self) -> &Arc<PreviewGains> {
        &self.gains
    }

    /// The gait settings in use.
    pub fn gait(&self) -> &GaitSettings {
        self.timeline.gait()
    }
}

/// Computes the gains for `settings`, then [`generate_with_gains`].
pub fn generate(
    settings: &PreviewSettings,
    gait: &GaitSettings,
    initial_com: ComState,
    initial_feet: Feet,
    steps: &[Footstep],
) -> Result<Pattern, PreviewError> {
    let gains = PreviewGains::compute(settings)?;
    generate_with_gains(&gains, gait, initial_com, initial_feet, steps)
}

/// The whole pattern for a plan known in advance: from time 0 until the CoM has settled after
/// the last step (or [`SETTLE_TIMEOUT`] past the plan). The same as pushing every step into a
/// new [`PreviewWalker`] and ticking until [`PreviewWalker::is_done`].
pub fn generate_with_gains(
    gains: &PreviewGains,
    gait: &GaitSettings,
    initial_com: ComState,
    initial_feet: Feet,
    steps: &[Footstep],
) -> Result<Pattern, PreviewError> {
    let mut core = Core::new(gains, initial_com)?;
    let mut timeline = Timeline::new(gait, gains.settings().dt, core.origin_zmp(), &initial_feet)?;
    for step in steps {
        timeline.push(step, 0)?;
    }
    // After `end` the reference holds, so the series is clamped there.
    let end = timeline.end();
    let refs: Vec<RefSample> = (0..=end).map(|j| timeline.eval(j)).collect();
    let rel: Vec<Vector2<f64>> = refs.iter().map(|r| r.zmp_ref - core.origin).collect();
    let at = |j: u64| j.min(end) as usize;
    let dt = gains.settings().dt;
    let limit = end + (SETTLE_TIMEOUT / dt).ceil() as u64;
    let mut samples = Vec::with_capacity(end as usize + 1);
    core.start(gains, (0..gains.gp.len() as u64).map(|j| rel[at(j)]));
    let settled = loop {
        let k = core.k;
        let mut preview = Vector2::zeros();
        for (j, g) in gains.gp.iter().enumerate() {
            preview += rel[at(k + 1 + j as u64)] * *g;
        }
        samples.push(core.step(gains, &refs[at(k)], rel[at(k)], preview, gait));
        if core.done(steps.len(), end) {
            break true;
        }
        if k >= limit {
            break false;
        }
    };
    Ok(Pattern { dt, samples, settled })
}

/// Controller state shared by the streaming and batch generators, so both do the same
/// arithmetic in the same order.
/// One sample of [`track`]: the CoM state and the cart-table ZMP at `time`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSample {
    /// Time of the sample (s), `k·dt`.
    pub time: f64,
    /// CoM state (m, m/s, m/s²).
    pub com: ComState,
    /// ZMP of the cart-table model (m).
    pub zmp: Vector2<f64>,
}

/// Preview control of an arbitrary ZMP reference (one sample per `dt`, world frame) from the
/// CoM state `initial`: the same law, start (the integral's `S₀`, as if the robot had stood
/// still knowing the reference) and arithmetic as [`PreviewWalker`]. Past its end the
/// reference holds its last value. Returns one sample per reference sample.
pub fn track(
    gains: &PreviewGains,
    initial: ComState,
    zmp_ref: &[Vector2<f64>],
) -> Result<Vec<TrackSample>, PreviewError> {
    let Some(last) = zmp_ref.last() else {
        return Err(PreviewError::NonFinite { what: "empty ZMP reference" });
    };
    if zmp_ref.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(PreviewError::NonFinite { what: "ZMP reference" });
    }
    let mut core = Core::new(gains, initial)?;
    let origin = core.origin;
    let n = gains.gp.len();
    let rel = |k: usize| zmp_ref.get(k).unwrap_or(last) - origin;
    core.start(gains, (0..n).map(rel));
    let mut out = Vec::with_capacity(zmp_ref.len());
    for k in 0..zmp_ref.len() {
        let zmp_rel = core.zmp_rel();
        out.push(TrackSample { time: k as f64 * core.dt, com: core.com(), zmp: origin + zmp_rel });
        let mut preview = Vector2::zeros();
        for (j, g) in gains.gp.iter().enumerate() {
            preview += rel(k + j + 1) * *g;
        }
        core.advance(gains, zmp_rel, rel(k), preview);
    }
    Ok(out)
}

#[derive(Debug, Clone)]
struct Core {
    a: Matrix3<f64>,
    b: Vector3<f64>,
    zmp_gain: f64,
    dt: f64,
    /// Initial ZMP (m): states and references are relative to it.
    origin: Vector2<f64>,
    /// Per axis (x, y): `[c − origin, ċ, c̈]`.
    x: [Vector3<f64>; 2],
    /// Σ of the ZMP errors so far.
    error_sum: Vector2<f64>,
    /// Index of the next sample.
    k: u64,
    /// Of the last emitted sample: index, steps done, CoM settled on its reference.
    last: Option<(u64, usize, bool)>,
}

impl Core {
    fn new(gains: &PreviewGains, com: ComState) -> Result<Self, PreviewError> {
        if !com.is_finite() {
            return Err(PreviewError::NonFinite { what: "initial CoM state" });
        }
        let model = gains.settings().cart_table();
        let zmp_gain = model.com_height / model.gravity;
        let origin = com.position - com.acceleration * zmp_gain;
        let axis = |i: usize| {
            Vector3::new(com.position[i] - origin[i], com.velocity[i], com.acceleration[i])
        };
        Ok(Self {
            a: model.a(),
            b: model.b(),
            zmp_gain,
            dt: model.dt,
            origin,
            x: [axis(0), axis(1)],
            error_sum: Vector2::zeros(),
            k: 0,
            last: None,
        })
    }

    /// Sets the integral's initial value `S₀` (module docs) from `p_ref(j − 1)`, j = 1..N,
    /// relative to the origin.
    fn start(&mut self, gains: &PreviewGains, previous: impl Iterator<Item = Vector2<f64>>) {
        let mut preview = Vector2::zeros();
        for (r, g) in previous.zip(&gains.gp) {
            preview += r * *g;
        }
        let t = self.dt;
        let a_inv = Matrix3::new(1.0, -t, t * t / 2.0, 0.0, 1.0, -t, 0.0, 0.0, 1.0);
        for axis in 0..2 {
            let before = a_inv * self.x[axis];
            let gx = gains.gx[0] * before[0] + gains.gx[1] * before[1] + gains.gx[2] * before[2];
            self.error_sum[axis] = -(gx + preview[axis]) / gains.gi;
        }
    }

    /// Initial ZMP in world coordinates.
    fn origin_zmp(&self) -> Vector2<f64> {
        self.origin
    }

    fn zmp_rel(&self) -> Vector2<f64> {
        Vector2::new(
            self.x[0][0] - self.zmp_gain * self.x[0][2],
            self.x[1][0] - self.zmp_gain * self.x[1][2],
        )
    }

    fn com(&self) -> ComState {
        ComState {
            position: self.origin + Vector2::new(self.x[0][0], self.x[1][0]),
            velocity: Vector2::new(self.x[0][1], self.x[1][1]),
            acceleration: Vector2::new(self.x[0][2], self.x[1][2]),
        }
    }

    /// Emits sample k for reference `current` (its ZMP `current_rel` relative to the origin) and
    /// the preview sum, then applies `u(k) = −Gi Σe − Gx x − Σ Gp p_ref` for one period.
    fn step(
        &mut self,
        gains: &PreviewGains,
        current: &RefSample,
        current_rel: Vector2<f64>,
        preview: Vector2<f64>,
        gait: &GaitSettings,
    ) -> PatternSample {
        let zmp_rel = self.zmp_rel();
        self.last = Some((self.k, current.step_index, self.settled(&current_rel, gait)));
        let sample = PatternSample {
            time: self.k as f64 * self.dt,
            com: self.com(),
            zmp: self.origin + zmp_rel,
            zmp_ref: current.zmp_ref,
            left_foot: current.feet.left,
            right_foot: current.feet.right,
            phase: current.phase,
            step_index: current.step_index,
        };
        self.advance(gains, zmp_rel, current_rel, preview);
        sample
    }

    /// Applies `u(k) = −Gi Σe − Gx x − Σ Gp p_ref` for one period, the ZMP error of sample k
    /// being `zmp_rel − current_rel`.
    fn advance(
        &mut self,
        gains: &PreviewGains,
        zmp_rel: Vector2<f64>,
        current_rel: Vector2<f64>,
        preview: Vector2<f64>,
    ) {
        self.error_sum += zmp_rel - current_rel;
        for axis in 0..2 {
            let x = &self.x[axis];
            let u = -gains.gi * self.error_sum[axis]
                - (gains.gx[0] * x[0] + gains.gx[1] * x[1] + gains.gx[2] * x[2])
                - preview[axis];
            self.x[axis] = self.a * x + self.b * u;
        }
        self.k += 1;
    }

    /// The last emitted sample had all `steps` done, was at or after the plan's `end` and had
    /// the CoM settled.
    fn done(&self, steps: usize, end: u64) -> bool {
        self.last.is_some_and(|(k, done, settled)| done == steps && k >= end && settled)
    }

    /// CoM and ZMP within the position tolerance of `target_rel`, speed within its tolerance.
    fn settled(&self, target_rel: &Vector2<f64>, gait: &GaitSettings) -> bool {
        let zmp = self.zmp_rel();
        (0..2).all(|i| {
            (self.x[i][0] - target_rel[i]).abs() <= gait.settle_position_tolerance
                && (zmp[i] - target_rel[i]).abs() <= gait.settle_position_tolerance
                && self.x[i][1].abs() <= gait.settle_velocity_tolerance
        })
    }
}
