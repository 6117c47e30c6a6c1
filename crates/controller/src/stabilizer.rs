//! The feedback between the controller and the robot's joints: foot force and ankle
//! compliance from the measured ground forces, as HRP-2's own stabiliser sits between its
//! walking pattern and its position-controlled joints.
//!
//! The controller is kinematic: it plans the CoM, the ZMP and the feet and sends joint
//! positions. On stiff position-controlled legs that is not enough: a landing foot that
//! meets the floor a millimetre early takes most of the weight at once and rolls the robot
//! over the edge of the other foot, and the robot then rocks from edge to edge. Two laws
//! computed from the feet's force sensors (after Kajita et al., "Biped walking stabilization
//! based on linear inverted pendulum tracking", IROS 2010: damping control and foot force
//! difference control) move each sole a little relative to the body:
//!
//! - **ankle damping**: each loaded sole turns (roll, pitch) at a rate proportional to the
//!   error between the measured torque about its centre and the torque the reference ZMP
//!   asks of it, `θ̇ = (τ − τ_ref) / D − θ / T`: a foot landing on an edge, or rolling onto
//!   one, gives way and lies flat;
//! - **foot force difference**: the height difference of the two soles follows the error of
//!   the left–right normal force difference against the reference split (the ZMP's position
//!   between the feet), `ż = K (Δf − Δf_ref) − z / T`: an early contact is lifted, an
//!   unloaded foot pressed back down.
//!
//! The sole offsets become joint offsets of the two legs through their Jacobians at the
//! commanded configuration (a 6 × 6 solve per leg). Both offsets decay to zero with their
//! time constants, so the robot returns to the controller's configuration.

use nalgebra::{Matrix6, Matrix6xX, Rotation3, Vector2, Vector3, Vector6};
use wbik::{Data, FrameId, Model};
use zmp_preview::{Foot, FootPose, SupportPhase};

use crate::controller::Controller;
use crate::error::ControllerError;
use crate::state::State;

/// Gains and limits of the [`Stabilizer`]; defaults tuned on the built-in robot in the
/// Rapier world (see `docs/rapier.md`).
#[derive(Debug, Clone, PartialEq)]
pub struct StabilizerSettings {
    /// Whether the feedback runs at all (off: the controller's joints go to the robot
    /// unchanged, open loop).
    pub enabled: bool,
    /// Ankle damping `D`, N·m·s/rad: a torque error of `D` N·m turns the sole at 1 rad/s.
    /// Default 300.
    pub ankle_damping: f64,
    /// Return time constant of the sole rotations, s. Default 0.2.
    pub ankle_time_constant: f64,
    /// Largest sole rotation, rad (each of roll and pitch). Default 0.15.
    pub ankle_limit: f64,
    /// Foot force difference gain `K`, m/(N·s). Default 1e-4.
    pub force_gain: f64,
    /// Return time constant of the sole height difference, s. Default 0.5.
    pub force_time_constant: f64,
    /// Largest sole height difference, m. Default 0.03.
    pub height_limit: f64,
    /// A foot carrying less than this is not ankle-controlled (its CoP means little), N.
    /// Default 20.
    pub min_force: f64,
}

impl Default for StabilizerSettings {
    fn default() -> StabilizerSettings {
        StabilizerSettings {
            enabled: true,
            ankle_damping: 300.0,
            ankle_time_constant: 0.2,
            ankle_limit: 0.15,
            force_gain: 1e-4,
            force_time_constant: 0.5,
            height_limit: 0.03,
            min_force: 20.0,
        }
    }
}

impl StabilizerSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> StabilizerSettingsBuilder {
        StabilizerSettingsBuilder { settings: StabilizerSettings::default() }
    }

    /// No feedback: the controller's joints go to the robot as they are.
    pub fn open_loop() -> StabilizerSettings {
        StabilizerSettings { enabled: false, ..StabilizerSettings::default() }
    }

    /// Checks every field: damping and time constants positive, limits, gain and minimum
    /// force finite and non-negative.
    pub fn validate(&self) -> Result<(), ControllerError> {
        let positive = [
            ("ankle_damping", self.ankle_damping),
            ("ankle_time_constant", self.ankle_time_constant),
            ("force_time_constant", self.force_time_constant),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControllerError::Settings(format!(
                    "stabilizer {name} = {v} must be positive"
                )));
            }
        }
        let non_negative = [
            ("ankle_limit", self.ankle_limit),
            ("force_gain", self.force_gain),
            ("height_limit", self.height_limit),
            ("min_force", self.min_force),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ControllerError::Settings(format!(
                    "stabilizer {name} = {v} must be finite and >= 0"
                )));
            }
        }
        Ok(())
    }
}

/// Builds [`StabilizerSettings`]; [`StabilizerSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct StabilizerSettingsBuilder {
    settings: StabilizerSettings,
}

impl StabilizerSettingsBuilder {
    /// Sets [`StabilizerSettings::enabled`].
    pub fn enabled(mut self, on: bool) -> Self {
        self.settings.enabled = on;
        self
    }
    /// Sets the ankle damping law: [`StabilizerSettings::ankle_damping`] (N·m·s/rad), its
    /// return time constant (s) and its limit (rad).
    pub fn ankle(mut self, damping: f64, time_constant: f64, limit: f64) -> Self {
        self.settings.ankle_damping = damping;
        self.settings.ankle_time_constant = time_constant;
        self.settings.ankle_limit = limit;
        self
    }
    /// Sets the foot force difference law: [`StabilizerSettings::force_gain`] (m/(N·s)), its
    /// return time constant (s) and its limit (m).
    pub fn force_difference(mut self, gain: f64, time_constant: f64, limit: f64) -> Self {
        self.settings.force_gain = gain;
        self.settings.force_time_constant = time_constant;
        self.settings.height_limit = limit;
        self
    }
    /// Sets [`StabilizerSettings::min_force`] (N).
    pub fn min_force(mut self, force: f64) -> Self {
        self.settings.min_force = force;
        self
    }
    /// The settings, validated.
    pub fn build(self) -> Result<StabilizerSettings, ControllerError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// What the stabilizer reads from the robot at one tick: per foot `[left, right]` (index with `Foot`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FootReading {
    /// Normal force, N.
    pub force: f64,
    /// Centre of pressure on the ground, world frame; `None` without contact.
    pub cop: Option<Vector2<f64>>,
    /// Measured sole pose on the ground.
    pub sole: FootPose,
}

/// The feedback and its state: the sole offsets it currently applies.
#[derive(Debug, Clone)]
pub struct Stabilizer {
    settings: StabilizerSettings,
    dt: f64,
    soles: [FrameId; 2],
    /// Joints of each leg (model order): the joints that move a sole but not the head.
    legs: [Vec<usize>; 2],
    half_sole: Vector2<f64>,
    data: Data,
    jacobian: Matrix6xX<f64>,
    /// Sole roll and pitch offsets (about the sole's own x and y), rad, `[left, right]`.
    tilt: [Vector2<f64>; 2],
    /// Height of the left sole above the right one added by the force law, m.
    height: f64,
    /// Joint offsets of the last tick, model order, rad.
    dq: Vec<f64>,
}

impl Stabilizer {
    /// The feedback for `controller`'s robot (its soles, head and control period).
    pub fn new(
        controller: &Controller,
        settings: StabilizerSettings,
    ) -> Result<Stabilizer, ControllerError> {
        settings.validate()?;
        let config = controller.config();
        let robot = &config.robot;
        let model = &robot.model;
        let (left, right) = robot.config.sole_ids(model)?;
        let head = model.frame_id(&robot.config.frames.head)?;
        let feet = robot.config.feet;
        Ok(Stabilizer::for_model(
            model,
            settings,
            [left, right],
            head,
            (feet.length, feet.width),
            config.controller.dt,
        ))
    }

    fn for_model(
        model: &Model,
        settings: StabilizerSettings,
        soles: [FrameId; 2],
        head: FrameId,
        sole_size: (f64, f64),
        dt: f64,
    ) -> Stabilizer {
        let leg = |sole: FrameId| -> Vec<usize> {
            model
                .support(sole)
                .iter()
                .copied()
                .filter(|j| !model.support(head).contains(j))
                .collect()
        };
        Stabilizer {
            settings,
            dt,
            legs: [leg(soles[0]), leg(soles[1])],
            soles,
            half_sole: Vector2::new(sole_size.0 / 2.0, sole_size.1 / 2.0),
            data: Data::new(model),
            jacobian: Matrix6xX::zeros(model.nv()),
            tilt: [Vector2::zeros(); 2],
            height: 0.0,
            dq: vec![0.0; model.nq()],
        }
    }

    /// The joint offsets of the last tick (model order, rad).
    pub fn offsets(&self) -> &[f64] {
        &self.dq
    }

    /// Sole roll/pitch offsets (rad) and the height difference (m) currently applied.
    pub fn sole_offsets(&self) -> ([Vector2<f64>; 2], f64) {
        (self.tilt, self.height)
    }

    /// One tick: updates the sole offsets from the feet's readings against the controller's
    /// reference `state`, and returns the joint offsets to add to its configuration.
    pub(crate) fn update(
        &mut self,
        model: &Model,
        state: &State,
        feet: &[FootReading; 2],
    ) -> &[f64] {
        if !self.settings.enabled {
            return &self.dq;
        }
        let s = &self.settings;
        let dt = self.dt;
        let planned = [state.feet.left, state.feet.right];
        let (share, target_cop) = reference_split(state, &planned, self.half_sole);

        // Ankle damping, each sole in its own frame.
        for k in 0..2 {
            let f = &feet[k];
            let mut rate = -self.tilt[k] / s.ankle_time_constant;
            if let (true, Some(cop)) = (f.force > s.min_force, f.cop) {
                let e = local(&f.sole, cop) - target_cop[k];
                // Torque of the ground about the sole centre beyond the reference one:
                // r × F with r = (e_x, e_y, 0), F = (0, 0, f).
                let torque = Vector2::new(e.y, -e.x) * f.force;
                rate += torque / s.ankle_damping;
            }
            self.tilt[k] += rate * dt;
            self.tilt[k] = self.tilt[k].map(|v| v.clamp(-s.ankle_limit, s.ankle_limit));
        }

        // Foot force difference.
        let total = feet[0].force + feet[1].force;
        let mut rate = -self.height / s.force_time_constant;
        if total > s.min_force {
            let error = (feet[0].force - feet[1].force) - (share[0] - share[1]) * total;
            rate += s.force_gain * error;
        }
        self.height = (self.height + rate * dt).clamp(-s.height_limit, s.height_limit);

        // Sole offsets to leg joint offsets at the commanded configuration.
        self.dq.fill(0.0);
        if model.forward_kinematics(&mut self.data, &state.base, &state.q).is_err() {
            return &self.dq;
        }
        for k in 0..2 {
            let sign = if k == 0 { 0.5 } else { -0.5 };
            let sole = self.data.frame_pose(self.soles[k]);
            let w = sole.rotation * Vector3::new(self.tilt[k].x, self.tilt[k].y, 0.0);
            let twist = Vector6::new(0.0, 0.0, sign * self.height, w.x, w.y, w.z);
            if model.frame_jacobian(&self.data, self.soles[k], &mut self.jacobian).is_err() {
                continue;
            }
            let leg = &self.legs[k];
            if leg.len() != 6 {
                continue;
            }
            let mut j = Matrix6::zeros();
            for (c, &joint) in leg.iter().enumerate() {
                j.set_column(c, &self.jacobian.column(6 + joint));
            }
            if let Some(x) = j.lu().solve(&twist) {
                for (c, &joint) in leg.iter().enumerate() {
                    self.dq[joint] = x[c];
                }
            }
        }
        &self.dq
    }
}

/// Position of `point` (world, on the ground) in the frame of the sole `sole`.
fn local(sole: &FootPose, point: Vector2<f64>) -> Vector2<f64> {
    let r = Rotation3::from_euler_angles(0.0, 0.0, sole.yaw);
    let d = point - sole.position.xy();
    let l = r.inverse() * Vector3::new(d.x, d.y, 0.0);
    l.xy()
}

/// The reference ZMP split over the feet: each foot's share of the weight and its target
/// CoP in its own sole frame. In single support the stance foot takes it all, its CoP at the
/// ZMP (inside the sole). In double support the lateral split follows the ZMP's position
/// between the sole centres, and the forward offset of the ZMP from their midpoint is
/// shared by both soles (ankle pitch torques).
fn reference_split(
    state: &State,
    planned: &[FootPose; 2],
    half_sole: Vector2<f64>,
) -> ([f64; 2], [Vector2<f64>; 2]) {
    let zmp = state.zmp;
    let inside = |p: Vector2<f64>| {
        let m = 0.8;
        Vector2::new(
            p.x.clamp(-m * half_sole.x, m * half_sole.x),
            p.y.clamp(-m * half_sole.y, m * half_sole.y),
        )
    };
    match state.support {
        SupportPhase::SingleSupport { support } => {
            let k = if support == Foot::Left { 0 } else { 1 };
            let mut share = [0.0; 2];
            share[k] = 1.0;
            let mut cop = [Vector2::zeros(); 2];
            cop[k] = inside(local(&planned[k], zmp));
            (share, cop)
        }
        SupportPhase::DoubleSupport => {
            let (l, r) = (planned[0].position.xy(), planned[1].position.xy());
            let d = l - r;
            let alpha = if d.norm_squared() > 1e-9 {
                ((zmp - r).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
            } else {
                0.5
            };
            let mid = (l + r) / 2.0;
            let cop = [0, 1].map(|k| {
                let forward = local(&planned[k], zmp).x - local(&planned[k], mid).x;
                inside(Vector2::new(forward, 0.0))
            });
            ([alpha, 1.0 - alpha], cop)
        }
    }
}
