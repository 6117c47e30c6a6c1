//! The ZMP reference and foot trajectories of a footstep plan, as a timeline of phases.
//!
//! Per step: a double support in which the ZMP reference moves (minimum-jerk blend) from the
//! previous support sole centre to the coming support sole centre, then a single support with
//! the reference fixed on the support sole centre while the other foot swings. The plan always
//! ends with a final double support that moves the reference to the centre between the feet,
//! after which everything holds. Time is counted in samples of the preview period.

use std::collections::VecDeque;

use nalgebra::Vector2;

use crate::error::PreviewError;
use crate::footsteps::{
    Feet, Foot, Footstep, GaitSamples, GaitSettings, SupportPhase, SwingTrajectory, min_jerk,
};

/// Everything the plan prescribes at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RefSample {
    pub zmp_ref: Vector2<f64>,
    pub feet: Feet,
    pub phase: SupportPhase,
    /// Steps whose touch-down has happened.
    pub step_index: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Double,
    Single { swing: Foot, trajectory: SwingTrajectory },
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    /// First sample.
    start: u64,
    /// Samples covered before the next segment (the last one covers all later samples).
    len: u64,
    /// Samples of the blend (double support) or of the swing (single support).
    blend: u64,
    zmp_from: Vector2<f64>,
    zmp_to: Vector2<f64>,
    /// Feet at the segment's start.
    feet: Feet,
    kind: Kind,
    steps_done: usize,
}

impl Segment {
    fn eval(&self, sample: u64) -> RefSample {
        let i = sample.saturating_sub(self.start).min(self.blend);
        let tau = i as f64 / self.blend as f64;
        match self.kind {
            Kind::Double => {
                let zmp_ref = if i >= self.blend {
                    self.zmp_to
                } else {
                    self.zmp_from + (self.zmp_to - self.zmp_from) * min_jerk(tau)
                };
                RefSample {
                    zmp_ref,
                    feet: self.feet,
                    phase: SupportPhase::DoubleSupport,
                    step_index: self.steps_done,
                }
            }
            Kind::Single { swing, trajectory } => {
                let mut feet = self.feet;
                *feet.get_mut(swing) = trajectory.pose_at_fraction(tau);
                RefSample {
                    zmp_ref: self.zmp_to,
                    feet,
                    phase: SupportPhase::SingleSupport { support: swing.other() },
                    step_index: self.steps_done,
                }
            }
        }
    }
}

/// The plan: segments in time order, then the final double support.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Timeline {
    gait: GaitSettings,
    samples: GaitSamples,
    dt: f64,
    /// Segments before the final double support, contiguous.
    body: VecDeque<Segment>,
    /// The final double support; it covers every sample from its start on.
    tail: Segment,
    /// Feet after the last planned step.
    planned: Feet,
    /// Steps planned so far.
    steps: usize,
}

impl Timeline {
    /// A plan with no steps yet: from `initial_zmp` the reference moves to the centre between
    /// `feet` during the final double support.
    pub fn new(
        gait: &GaitSettings,
        dt: f64,
        initial_zmp: Vector2<f64>,
        feet: &Feet,
    ) -> Result<Self, PreviewError> {
        let samples = gait.samples(dt)?;
        gait.check_stance(feet)?;
        let tail = Segment {
            start: 0,
            len: samples.final_,
            blend: samples.final_,
            zmp_from: initial_zmp,
            zmp_to: feet.center(),
            feet: *feet,
            kind: Kind::Double,
            steps_done: 0,
        };
        Ok(Self { gait: *gait, samples, dt, body: VecDeque::new(), tail, planned: *feet, steps: 0 })
    }

    /// Appends `step`. Samples before `frozen` are never changed (the walker freezes what the
    /// controller has already previewed). Returns the first sample whose reference may have
    /// changed. On error nothing changes.
    ///
    /// If the final double support starts at or after `frozen`, it is replaced by the step's
    /// double support (the initial duration for the first step, the normal one after a step),
    /// exactly as if the step had been planned from the start. Otherwise the robot has begun to
    /// stop: the final double support is cut at `frozen` and the step starts there, from the
    /// reference reached, with the initial double-support duration.
    pub fn push(&mut self, step: &Footstep, frozen: u64) -> Result<u64, PreviewError> {
        let swing_time = self.samples.single as f64 * self.dt;
        let trajectory = self.gait.check_step(&self.planned, step, self.steps, swing_time)?;
        let tail = self.tail;
        let (ds_start, ds_from, ds_len) = if tail.start >= frozen {
            let len = if self.steps > 0 { self.samples.double } else { self.samples.initial };
            (tail.start, tail.zmp_from, len)
        } else {
            self.body.push_back(Segment { len: frozen - tail.start, ..tail });
            (frozen, tail.eval(frozen - 1).zmp_ref, self.samples.initial)
        };
        let support = self.planned.get(step.foot.other()).position.xy();
        self.body.push_back(Segment {
            start: ds_start,
            len: ds_len,
            blend: ds_len,
            zmp_from: ds_from,
            zmp_to: support,
            feet: self.planned,
            kind: Kind::Double,
            steps_done: self.steps,
        });
        let ss_start = ds_start + ds_len;
        self.body.push_back(Segment {
            start: ss_start,
            len: self.samples.single,
            blend: self.samples.single,
            zmp_from: support,
            zmp_to: support,
            feet: self.planned,
            kind: Kind::Single { swing: step.foot, trajectory },
            steps_done: self.steps,
        });
        *self.planned.get_mut(step.foot) = trajectory.to;
        self.steps += 1;
        self.tail = Segment {
            start: ss_start + self.samples.single,
            len: self.samples.final_,
            blend: self.samples.final_,
            zmp_from: support,
            zmp_to: self.planned.center(),
            feet: self.planned,
            kind: Kind::Double,
            steps_done: self.steps,
        };
        Ok(ds_start)
    }

    /// The plan at `sample`; after the plan's end, the final values hold.
    pub fn eval(&self, sample: u64) -> RefSample {
        if sample >= self.tail.start {
            return self.tail.eval(sample);
        }
        let i = self.body.partition_point(|s| s.start <= sample).saturating_sub(1);
        self.body.get(i).unwrap_or(&self.tail).eval(sample)
    }

    /// Drops segments that end at or before `now`: samples before `now` are never asked again.
    pub fn prune(&mut self, now: u64) {
        while let Some(front) = self.body.front() {
            if front.start + front.len > now {
                break;
            }
            self.body.pop_front();
        }
    }

    /// First sample from which the plan holds still (end of the final blend).
    pub fn end(&self) -> u64 {
        self.tail.start + self.tail.blend
    }

    /// Steps planned so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Feet after the last planned step.
    pub fn planned_feet(&self) -> &Feet {
        &self.planned
    }

    /// The gait settings.
    pub fn gait(&self) -> &GaitSettings {
        &self.gait
    }
}
