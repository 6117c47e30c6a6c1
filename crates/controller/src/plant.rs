//! What the controller drives: a [`Plant`] takes joint positions, advances one control period
//! and says what its sensors measured ([`Observation`]), as a real robot's interface does.
//!
//! [`Kinematic`] is the plant that is the plan: the robot follows the controller exactly and
//! measures nothing. The Rapier world is a plant of the `simulation` crate; a real robot would
//! be one more.

use nalgebra::{Vector2, Vector3};
use wbik::Pose;
use zmp_preview::{ConvexPolygon, FootPose};

use crate::error::ControllerError;
use crate::state::State;

/// A fall detected by the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Fall {
    /// When, s (simulated time).
    pub time: f64,
    /// What happened, in words.
    pub reason: String,
}

/// What a measured robot's sensors give after one control period, and what follows from it
/// directly (the support polygon of the feet in contact, the CoP's margin inside it).
/// World frame (z up, the ground z = 0), SI units, radians. Per-foot arrays are indexed by
/// [`zmp_preview::Foot`] (left, right).
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Simulated time, s.
    pub time: f64,
    /// Measured joint positions, the controller's joint order, rad.
    pub q: Vec<f64>,
    /// Measured base pose (as an IMU and motion capture give it).
    pub base: Pose,
    /// Centre of mass of the robot's bodies, m.
    pub com: Vector3<f64>,
    /// Measured sole poses: position of the sole frame (z its height above the ground) and
    /// yaw.
    pub soles: [FootPose; 2],
    /// Ground reaction force on each sole, N.
    pub force: [Vector3<f64>; 2],
    /// Centre of pressure under each sole, m; `None` off the ground.
    pub cop_feet: [Option<Vector2<f64>>; 2],
    /// Combined centre of pressure of both feet, m; `None` with no foot down.
    pub cop: Option<Vector2<f64>>,
    /// Which feet carry weight.
    pub contact: [bool; 2],
    /// Support polygon of the feet in contact; `None` with no foot on the ground.
    pub support_polygon: Option<ConvexPolygon>,
    /// Signed distance of the measured CoP inside the support polygon, m (negative outside;
    /// `-inf` with no contact).
    pub cop_margin: f64,
    /// The target prop is in the head camera's view; `None` without a target.
    pub visible: Option<bool>,
    /// The first fall the world detected (at this tick or before).
    pub fall: Option<Fall>,
    /// The head camera's last image, when the plant renders one; it is new at this tick
    /// when its `time` is the observation's.
    pub camera: Option<CameraImage>,
}

/// An image from the robot's head camera, as a camera driver gives it: RGB8 pixels and the
/// pinhole calibration, in the optical frame `frame` (x right, y down, z forward).
#[derive(Debug, Clone, PartialEq)]
pub struct CameraImage {
    /// Simulated time of the image, s.
    pub time: f64,
    /// The optical frame's name (e.g. `head_camera_optical`).
    pub frame: String,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Row-major 3 × 3 camera matrix K = [fx 0 cx; 0 fy cy; 0 0 1], pixels.
    pub k: [f64; 9],
    /// `width × height × 3` bytes, rows from the top, R, G, B.
    pub rgb: Vec<u8>,
}

impl Observation {
    /// Whether the world has detected a fall.
    pub fn fell(&self) -> bool {
        self.fall.is_some()
    }

    /// The controller's `planned` state with what was measured in its place: the base pose,
    /// the centre of mass and the sole poses. The joint positions, ZMP, support and support
    /// polygon stay the controller's. Runs in a measured world are judged by this.
    pub fn measured_state(&self, planned: &State) -> State {
        let mut s = planned.clone();
        self.measure_into(&mut s);
        s
    }

    /// [`Observation::measured_state`] into an existing state (no allocation).
    pub fn measure_into(&self, s: &mut State) {
        s.base = self.base;
        s.com = self.com;
        s.feet.left = self.soles[0];
        s.feet.right = self.soles[1];
    }
}

/// A robot the controller drives: joint positions in, measurements out.
pub trait Plant {
    /// What can go wrong in a step.
    type Error: std::error::Error + From<ControllerError> + 'static;

    /// The world's name in summaries and logs (`kinematic`, `rapier`).
    fn world(&self) -> &'static str;

    /// Sends the joint positions `q` (the controller's joint order, rad) and advances one
    /// control period.
    fn step(&mut self, q: &[f64]) -> Result<(), Self::Error>;

    /// What the sensors measured after the last step (or at the start); `None` for a plant
    /// that measures nothing.
    fn observation(&self) -> Option<&Observation>;
}

/// The kinematic world: the robot is exactly where the controller puts it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Kinematic;

/// The name of the kinematic world.
pub const KINEMATIC: &str = "kinematic";

impl Plant for Kinematic {
    type Error = ControllerError;

    fn world(&self) -> &'static str {
        KINEMATIC
    }

    fn step(&mut self, _q: &[f64]) -> Result<(), ControllerError> {
        Ok(())
    }

    fn observation(&self) -> Option<&Observation> {
        None
    }
}
