//! The paper's control loop, one 5 ms tick at a time:
//! filter → stepper decision → head target → strict whole-body IK → configuration.

use std::sync::Arc;

use jerk_filter::{FilterSettings, MinJerkFilter};
use nalgebra::{Translation3, UnitQuaternion, Vector2, Vector3};
use stepper::{Phase, Stepper, StepperEvent, StepperInput, StepperOutput};
use wbik::ik::PaperStack;
use wbik::{Data, FrameId, Pose};
use zmp_preview::{
    ComState, Feet, FootPose, Footstep, GaitSettings, PreviewGains, PreviewSettings, PreviewWalker,
    SupportPhase, support_polygon,
};

use crate::command::Command;
use crate::config::Config;
use crate::error::ControllerError;
use crate::marks::{LANDING_ERROR_M, SUPPORT_SLIP_M};
use crate::state::{Event, State, StepFailure};
use crate::time::tick_time;

/// The composed controller. Deterministic: the same config and commands give bit-identical
/// states; nothing inside reads a clock.
#[derive(Debug)]
pub struct Controller {
    config: Config,
    stack: PaperStack,
    filter: MinJerkFilter,
    stepper: Stepper,
    gait: GaitSettings,
    walker: Option<PreviewWalker>,
    /// Support feet while standing, and the walker's feet while stepping.
    feet: Feet,
    head_target: Pose,
    base: Pose,
    q: Vec<f64>,
    half_sitting: Vec<f64>,
    posture: Vec<f64>,
    chest_joints: Vec<usize>,
    chest_from: Vec<f64>,
    /// How far the head can yaw from the waist (rad): the reach of the torso and neck yaw
    /// joints, less a margin. The head target is kept within it.
    head_yaw_reach: f64,
    /// How far the head target may roll from the vertical (rad): the reach of the torso and
    /// neck roll joints, plus a small lean of the whole body.
    head_roll_reach: f64,
    data: Data,
    ids: Frames,
    last: StepperOutput,
    walk_com_height: f64,
    /// Gravity of the preview model (m/s²), for the cart-table ZMP of the state.
    gravity: f64,
    /// CoM target while standing: position and velocity of a critically damped second-order
    /// follower of the support centre, so the target never jumps (the IK tracks the CoM
    /// dead-beat, and a jump would show as a ZMP spike).
    com_target: (Vector2<f64>, Vector2<f64>),
    com_history: [Vector3<f64>; 2],
    planned: Vec<Footstep>,
    executed: Vec<Footstep>,
    /// The sole targets given to the IK this tick (left, right).
    sole_targets: [FootPose; 2],
    /// Failures still present (reported once each until they clear): a sliding support
    /// sole (left, right) and a planned ZMP outside the polygon.
    slipping: [bool; 2],
    zmp_outside: bool,
    /// A landing of the plan under way missed: its end stance is where the soles are.
    landing_missed: bool,
    state: State,
}

/// The largest yaw of a landing sole from its footstep, rad (5.7°).
pub const LANDING_YAW_ERROR_RAD: f64 = 0.1;

#[derive(Debug, Clone, Copy)]
struct Frames {
    left: FrameId,
    right: FrameId,
    head: FrameId,
    waist: FrameId,
}

fn yaw_of(r: &UnitQuaternion<f64>) -> f64 {
    let x = r * Vector3::x();
    x.y.atan2(x.x)
}

fn foot_pose(p: &Pose) -> FootPose {
    FootPose { position: p.translation.vector, yaw: yaw_of(&p.rotation) }
}

fn sole_pose(f: &FootPose) -> Pose {
    Pose::from_parts(
        Translation3::from(f.position),
        UnitQuaternion::from_euler_angles(0.0, 0.0, f.yaw),
    )
}

/// The reach of the head relative to the waist about world axis `axis` (0 = x, roll; 2 = z,
/// yaw), rad: the joints that move the head but no sole and turn about that axis in the
/// initial configuration, each to the nearer of its limits.
fn head_reach(
    model: &wbik::Model,
    data: &Data,
    head: FrameId,
    left: FrameId,
    right: FrameId,
    axis: usize,
) -> f64 {
    let legs = |j: &usize| model.support(left).contains(j) || model.support(right).contains(j);
    model
        .support(head)
        .iter()
        .filter(|j| !legs(j) && data.joint_axis(**j)[axis].abs() > 0.9)
        .map(|&j| {
            let l = model.joints()[j].limits;
            l.upper.abs().min(l.lower.abs())
        })
        .sum()
}

fn mean_yaw(feet: &Feet) -> f64 {
    let (a, b) = (feet.left.yaw, feet.right.yaw);
    a + zmp_preview::wrap_angle(b - a) / 2.0
}

impl Controller {
    /// A controller for the robot of `config`, standing in half-sitting.
    pub fn new(config: Config) -> Result<Controller, ControllerError> {
        let robot = &config.robot;
        let model = &robot.model;
        let (base, q) = robot.config.half_sitting(model)?;
        let half_sitting = q.clone();
        let stack = PaperStack::new(robot, &base, &q, config.ik.clone(), &config.stack)?;
        let c = &config.controller;
        let filter = MinJerkFilter::new(
            FilterSettings::builder().dt(c.dt).duration(c.filter_duration).axes(6).build()?,
        )?;
        let stepper = Stepper::new(config.stepping.clone())?;
        let gait = config.gait()?;
        config.stepping.check_gait(&gait)?;
        let (left, right) = robot.config.sole_ids(model)?;
        let ids = Frames {
            left,
            right,
            head: model.frame_id(&robot.config.frames.head)?,
            waist: model.frame_id(&robot.config.frames.waist)?,
        };
        let chest = model.frame_id(&robot.config.frames.chest)?;
        let chest_joints: Vec<usize> = model
            .support(chest)
            .iter()
            .copied()
            .filter(|j| !model.support(left).contains(j) && !model.support(right).contains(j))
            .collect();
        let mut data = Data::new(model);
        model.forward_kinematics(&mut data, &base, &q)?;
        let head_yaw_reach = head_reach(model, &data, ids.head, left, right, 2) - 0.1;
        let head_roll_reach = head_reach(model, &data, ids.head, left, right, 0) + 0.1;
        let feet = Feet {
            left: foot_pose(data.frame_pose(left)),
            right: foot_pose(data.frame_pose(right)),
        };
        let head = *data.frame_pose(ids.head);
        let com = data.com();
        let last = StepperOutput {
            phase: Phase::Steering,
            lock_position_input: false,
            stop_head: false,
            straighten: 0.0,
            face_yaw: None,
            plan: None,
            support_centre: feet.center(),
            events: Vec::new(),
        };
        let gait_len = (gait.sole_length, gait.sole_width);
        let state = State {
            time: 0.0,
            tick: 0,
            phase: Phase::Steering,
            q: q.clone(),
            base,
            head,
            head_target: head,
            com,
            zmp: com.xy(),
            support: SupportPhase::DoubleSupport,
            support_polygon: support_polygon(
                &feet.left,
                &feet.right,
                SupportPhase::DoubleSupport,
                gait_len.0,
                gait_len.1,
            ),
            feet,
            steps: 0,
            input: [0.0; 6],
            filtered: [0.0; 6],
            refused: false,
            refused_total: 0,
            failures: 0,
            events: Vec::new(),
        };
        let mut ctl = Controller {
            stack,
            filter,
            stepper,
            gait,
            walker: None,
            feet,
            head_target: head,
            base,
            posture: half_sitting.clone(),
            chest_from: vec![0.0; chest_joints.len()],
            chest_joints,
            head_yaw_reach,
            head_roll_reach,
            half_sitting,
            q,
            data,
            ids,
            last,
            walk_com_height: com.z,
            gravity: PreviewSettings::default().gravity,
            com_target: (com.xy(), Vector2::zeros()),
            com_history: [com, com],
            planned: Vec::new(),
            executed: Vec::new(),
            sole_targets: [feet.left, feet.right],
            slipping: [false; 2],
            zmp_outside: false,
            landing_missed: false,
            state,
            config,
        };
        ctl.stand_targets();
        Ok(ctl)
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The state after the last tick (or the initial one).
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The whole-body IK stack (read-only: reports, velocities).
    pub fn stack(&self) -> &PaperStack {
        &self.stack
    }

    /// Every footstep planned so far, in order.
    pub fn planned_footsteps(&self) -> &[Footstep] {
        &self.planned
    }

    /// Every footstep executed (touched down) so far, in order.
    pub fn executed_footsteps(&self) -> &[Footstep] {
        &self.executed
    }

    /// Targets while standing: feet where they are, CoM over their midpoint, full head pose.
    fn stand_targets(&mut self) {
        let feet = self.feet;
        self.stack.set_sole_target(zmp_preview::Foot::Left, sole_pose(&feet.left));
        self.stack.set_sole_target(zmp_preview::Foot::Right, sole_pose(&feet.right));
        self.sole_targets = [feet.left, feet.right];
        self.stack.set_swing(None);
        // ω = 4 rad/s: a 1 mm offset is absorbed in ~1 s with a peak acceleration of 16 mm/s².
        let (omega, dt) = (4.0, self.config.controller.dt);
        let (p, v) = self.com_target;
        let acc = (feet.center() - p) * (omega * omega) - v * (2.0 * omega);
        let v = v + acc * dt;
        let p = p + v * dt;
        self.com_target = (p, v);
        self.stack.set_com_xy(p.x, p.y);
        self.stack.set_com_velocity(v.x, v.y);
        self.stack.set_com_height(None);
        self.stack.set_waist_yaw(mean_yaw(&feet));
        self.set_head_weights(true);
    }

    fn set_head_weights(&mut self, position: bool) {
        self.stack.set_head_position_tracked(position);
    }

    /// One control tick. A command that is not finite or lies outside [−1, 1] is refused
    /// (counted in the state, [`Event::CommandRefused`]) and treated as no input; a tick that
    /// fails keeps the configuration ([`Event::Failed`]). The robot keeps standing.
    pub fn tick(&mut self, command: &Command) -> &State {
        self.state.events.clear();
        let (cmd, refusal) = match command.validate() {
            Ok(()) => (*command, None),
            Err(e) => (Command::ZERO, Some(e)),
        };
        if let Err(e) = self.step(&cmd) {
            self.state.failures += 1;
            self.state.events.push(Event::Failed(e));
        }
        if let Some(e) = refusal {
            self.state.events.push(Event::CommandRefused(e));
        }
        self.state.tick += 1;
        // Also on a failed tick (step() sets it on success).
        self.state.time = tick_time(self.state.tick, self.config.controller.dt);
        self.state.input = cmd.axes;
        self.state.refused = refusal.is_some();
        self.state.refused_total += u64::from(refusal.is_some());
        &self.state
    }

    /// Runs a sequence of commands, calling `visit` after each tick.
    pub fn run(&mut self, commands: &[Command], mut visit: impl FnMut(&State)) {
        for c in commands {
            let s = self.tick(c);
            visit(s);
        }
    }

    fn step(&mut self, cmd: &Command) -> Result<(), ControllerError> {
        let c = self.config.controller.clone();
        let dt = c.dt;
        // From the count, not a running sum of dt: reported times are exact (tick_time).
        let time = tick_time(self.state.tick + 1, dt);
        let model = self.stack.model().clone();
        model.forward_kinematics(&mut self.data, &self.base, &self.q)?;
        let head = *self.data.frame_pose(self.ids.head);
        let waist = *self.data.frame_pose(self.ids.waist);

        // 1. Filter. Outside steering the position axes (and roll) are locked out; head yaw
        // and pitch still follow the user.
        let locked = self.last.lock_position_input;
        let mut target = cmd.axes;
        if locked {
            target[..4].fill(0.0);
        }
        if self.last.stop_head {
            self.filter.stop();
        }
        let f = self.filter.step(&target)?;
        let mut filtered = [0.0; 6];
        filtered.copy_from_slice(f);

        // 2. Stepper.
        let head_motion =
            (self.head_target.rotation * Vector3::new(filtered[0], filtered[1], filtered[2])).xy();
        let walking_done = self.walker.as_ref().is_none_or(|w| w.is_done());
        let waist_tilt = (waist.rotation * Vector3::z()).z.clamp(-1.0, 1.0).acos();
        let feet_now = self.walker.as_ref().map_or(self.feet, |w| *w.planned_feet());
        let out = self.stepper.update(&StepperInput {
            time,
            head_ground: head.translation.vector.xy(),
            head_yaw: yaw_of(&head.rotation),
            waist_yaw: yaw_of(&waist.rotation),
            waist_tilt,
            head_motion,
            feet: feet_now,
            walking_done,
            head_stopped: self.filter.is_stopped(),
        })?;
        let mut planned_as = (stepper::PlanKind::Translation, 1.0);
        for e in &out.events {
            let event = match *e {
                StepperEvent::Triggered(t) => Event::StepTriggered(t),
                StepperEvent::HeadStopped { timed_out } => Event::HeadStopped { timed_out },
                StepperEvent::Straightened => Event::Straightened,
                StepperEvent::StepRejected { foot, scale, reason } => {
                    Event::StepRejected { foot, scale, reason }
                }
                StepperEvent::NoSafeStep => Event::NoSafeStep,
                StepperEvent::RecoveryImpossible { reason } => Event::RecoveryImpossible { reason },
                StepperEvent::PlanCompleted { kind } => Event::PlanCompleted { kind },
                // Reported as `StepPlanned` once the walker has taken the plan.
                StepperEvent::PlanEmitted { kind, scale, .. } => {
                    planned_as = (kind, scale);
                    continue;
                }
            };
            self.state.events.push(event);
        }
        let entering = |p: Phase| out.phase == p && self.last.phase != p;
        if entering(Phase::Straightening) {
            for (k, &j) in self.chest_joints.iter().enumerate() {
                self.chest_from[k] = self.q[j];
            }
        }
        if let Some(plan) = &out.plan {
            self.start_walk(plan)?;
            let (kind, scale) = planned_as;
            self.state.events.push(Event::StepPlanned { kind, scale, footsteps: plan.clone() });
        }
        // A plan finished (back to steering, or on to a recovery after a failed step): stand
        // on the new feet, head target from where the head is.
        let standing_again = matches!(out.phase, Phase::Steering | Phase::Stopping);
        if standing_again && self.walker.as_ref().is_some_and(|w| w.is_done()) {
            if let Some(w) = self.walker.take() {
                self.feet = if std::mem::take(&mut self.landing_missed) {
                    self.state.feet
                } else {
                    *w.planned_feet()
                };
            }
            self.head_target = head;
        } else if out.phase == Phase::Steering && self.last.phase != Phase::Steering {
            self.head_target = head;
        }

        // 3. Head target by rate control in the head's own frame, on a leash to the head.
        let w = c.max_angular_speed * dt;
        let dr = UnitQuaternion::from_scaled_axis(Vector3::new(
            filtered[3] * w,
            filtered[4] * w,
            filtered[5] * w,
        ));
        let rot = self.head_target.rotation * dr;
        let lin =
            rot * Vector3::new(filtered[0], filtered[1], filtered[2]) * (c.max_linear_speed * dt);
        let mut p = self.head_target.translation.vector + lin;
        let gap = p - head.translation.vector;
        if gap.norm() > c.leash_linear {
            p = head.translation.vector + gap * (c.leash_linear / gap.norm());
        }
        let mut r = rot;
        let angle = head.rotation.angle_to(&r);
        if angle > c.leash_angular {
            r = head.rotation.slerp(&r, c.leash_angular / angle);
        }
        // Beyond the yaw reach of torso and neck the IK would turn the head by tilting the
        // whole body (which a real robot does not survive): keep the target within it. The
        // same for roll: without a roll joint in the neck, a rolled head (also the result of
        // yawing a pitched head in its own frame) leans the body over one leg and stretches
        // the legs into their singularity.
        let rel = zmp_preview::wrap_angle(yaw_of(&r) - yaw_of(&waist.rotation));
        if rel.abs() > self.head_yaw_reach {
            let excess = rel - self.head_yaw_reach.copysign(rel);
            r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -excess) * r;
        }
        let (roll, pitch, yaw) = r.euler_angles();
        if roll.abs() > self.head_roll_reach {
            let roll = roll.clamp(-self.head_roll_reach, self.head_roll_reach);
            r = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
        }
        // A lean past the stepper's `lean_limit`: the head has dragged the body over (a head
        // pushed or turned beyond what legs, torso and neck reach upright). The stepper steps
        // if the head is driven; here the head target stops where the head is, so the lean
        // grows no further and the posture level can take it back.
        if waist_tilt > self.config.stepping.lean_limit {
            p = head.translation.vector;
            r = head.rotation;
        }
        let standing = out.phase == Phase::Steering || out.phase == Phase::Stopping;
        if !standing {
            // Position follows the body; only the orientation is steered (yaw and pitch).
            p = head.translation.vector;
        }
        self.head_target = Pose::from_parts(Translation3::from(p), r);
        self.stack.set_head_target(self.head_target);

        // 4. Whole-body targets for the phase.
        let mut support = SupportPhase::DoubleSupport;
        if standing {
            self.stand_targets();
        } else {
            self.set_head_weights(false);
            if let Some(walker) = self.walker.as_mut() {
                let s = walker.tick();
                support = s.phase;
                let step_index = s.step_index;
                self.stack.set_sole_target(zmp_preview::Foot::Left, sole_pose(&s.left_foot));
                self.stack.set_sole_target(zmp_preview::Foot::Right, sole_pose(&s.right_foot));
                self.sole_targets = [s.left_foot, s.right_foot];
                // The supporting foot stays strictly on top; the swing foot joins the CoM level.
                self.stack.set_swing(match s.phase {
                    SupportPhase::SingleSupport { support } => Some(support.other()),
                    SupportPhase::DoubleSupport => None,
                });
                self.stack.set_com_xy(s.com.position.x, s.com.position.y);
                self.stack.set_com_velocity(s.com.velocity.x, s.com.velocity.y);
                self.com_target = (s.com.position, s.com.velocity);
                self.stack.set_com_height(Some(self.walk_com_height));
                let feet = Feet { left: s.left_foot, right: s.right_foot };
                let heading = out.face_yaw.unwrap_or_else(|| mean_yaw(&feet));
                self.stack.set_waist_yaw(heading);
                let done = self.planned.len() - walker.steps_planned() + step_index;
                while self.executed.len() < done {
                    let footstep = self.planned[self.executed.len()];
                    self.executed.push(footstep);
                    let step = self.executed.len();
                    self.state.events.push(Event::Touchdown { step, footstep });
                }
            }
        }
        // Chest back to vertical while straightening (and held there while stepping).
        let s = out.straighten.clamp(0.0, 1.0);
        self.posture.copy_from_slice(&self.half_sitting);
        if !standing {
            for (k, &j) in self.chest_joints.iter().enumerate() {
                self.posture[j] = (1.0 - s) * self.chest_from[k] + s * self.half_sitting[j];
            }
        }
        self.stack.set_posture(&self.posture)?;

        // 5. Whole-body IK (on error the configuration stays as it was).
        self.stack.tick(&mut self.base, &mut self.q)?;

        // 6. State.
        model.forward_kinematics(&mut self.data, &self.base, &self.q)?;
        let com = self.data.com();
        let acc = (com - self.com_history[0] * 2.0 + self.com_history[1]) / (dt * dt);
        // The ground is the plane z = 0.
        let zmp = com.xy() - acc.xy() * (com.z / self.gravity);
        self.com_history = [com, self.com_history[0]];
        let feet = Feet {
            left: foot_pose(self.data.frame_pose(self.ids.left)),
            right: foot_pose(self.data.frame_pose(self.ids.right)),
        };
        let st = &mut self.state;
        if st.phase != out.phase {
            st.events.insert(0, Event::PhaseChanged { from: st.phase, to: out.phase });
        }
        st.time = time;
        st.phase = out.phase;
        st.q.copy_from_slice(&self.q);
        st.base = self.base;
        st.head = *self.data.frame_pose(self.ids.head);
        st.head_target = self.head_target;
        st.com = com;
        st.zmp = zmp;
        st.support = support;
        st.support_polygon = support_polygon(
            &feet.left,
            &feet.right,
            support,
            self.gait.sole_length,
            self.gait.sole_width,
        );
        st.feet = feet;
        let touched = self.executed.len() - st.steps;
        st.steps = self.executed.len();
        st.filtered = filtered;
        self.last = out;
        self.check_steps(touched);
        Ok(())
    }

    /// Reports a step failure found outside the controller, in a measured world (a sole that
    /// landed off its plan, a supporting sole sliding on the ground), during this tick: it is
    /// counted and reported ([`Event::StepFailed`] in this tick's state) but asks for no
    /// recovery. A recovery is planned in the controller's own frame, where the step did not
    /// fail, and cannot put a slid foot back: on TALOS in `find-hidden-object` (Rapier) one
    /// after each measured miss made it fall at 177 s where it otherwise walks the scenario.
    pub fn report_step_failure(&mut self, failure: StepFailure) {
        self.state.failures += 1;
        self.state.events.push(Event::StepFailed(failure));
    }

    /// Step failures of this tick's IK result (`touched`: touchdowns this tick), each once
    /// while it lasts: counted, reported and answered by a recovery.
    fn check_steps(&mut self, touched: usize) {
        let st = &mut self.state;
        let mut failed = Vec::new();
        for step in &self.executed[self.executed.len() - touched..] {
            let sole = st.feet.get(step.foot);
            let distance_m = (sole.position - step.position).xy().norm();
            let yaw_error_rad = zmp_preview::wrap_angle(sole.yaw - step.yaw);
            if distance_m > LANDING_ERROR_M || yaw_error_rad.abs() > LANDING_YAW_ERROR_RAD {
                self.landing_missed = true;
                failed.push(StepFailure::LandingMissed {
                    foot: step.foot,
                    distance_m,
                    yaw_error_rad,
                });
            }
        }
        for (k, foot) in zmp_preview::Foot::ALL.into_iter().enumerate() {
            let supporting = match st.support {
                SupportPhase::DoubleSupport => true,
                SupportPhase::SingleSupport { support } => support == foot,
            };
            let distance_m = (st.feet.get(foot).position - self.sole_targets[k].position).norm();
            let slipping = supporting && distance_m > SUPPORT_SLIP_M;
            if slipping && !self.slipping[k] {
                failed.push(StepFailure::SupportSlipped { foot, distance_m });
            }
            self.slipping[k] = slipping;
        }
        let margin_m = st.support_polygon.signed_distance(st.zmp);
        if margin_m < 0.0 && !self.zmp_outside {
            failed.push(StepFailure::ZmpOutside { margin_m });
        }
        self.zmp_outside = margin_m < 0.0;
        if !failed.is_empty() {
            self.stepper.request_recovery();
        }
        st.failures += failed.len() as u64;
        st.events.extend(failed.into_iter().map(Event::StepFailed));
    }

    fn start_walk(&mut self, plan: &[Footstep]) -> Result<(), ControllerError> {
        let com = self.data.com();
        self.walk_com_height = com.z;
        let gains = Arc::new(PreviewGains::compute(&self.config.preview(com.z)?)?);
        let feet = self.walker.as_ref().map_or(self.feet, |w| *w.planned_feet());
        let mut walker = PreviewWalker::new(gains, &self.gait, ComState::at_rest(com.xy()), feet)?;
        for step in plan {
            walker.push_footstep(*step)?;
        }
        self.planned.extend_from_slice(plan);
        if let Some(old) = self.walker.take() {
            self.feet = *old.planned_feet();
        }
        self.walker = Some(walker);
        Ok(())
    }
}
