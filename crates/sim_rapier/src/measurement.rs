//! What the robot's sensors report after each control period: plain data.

use nalgebra::{Isometry3, Vector3, Vector6};

/// One foot's contact with the ground, as a 6-axis force sensor and pressure map would give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootContact {
    /// Ground reaction force on the foot, world frame, N (z up: weight on the foot is +z).
    pub force: Vector3<f64>,
    /// Centre of pressure on the ground (world frame, z = ground height), m; `None` when the
    /// foot is not in contact.
    pub cop: Option<Vector3<f64>>,
    /// The normal force exceeds [`crate::SimSettings::contact_force_threshold`].
    pub in_contact: bool,
}

impl FootContact {
    /// No contact.
    pub const NONE: FootContact =
        FootContact { force: Vector3::new(0.0, 0.0, 0.0), cop: None, in_contact: false };
}

/// Why the robot is considered fallen.
#[derive(Debug, Clone, PartialEq)]
pub enum FallReason {
    /// The base origin went below [`crate::SimSettings::fall_base_height`].
    BaseTooLow {
        /// Base height when it was detected, m.
        height: f64,
    },
    /// The base's z axis tilted beyond [`crate::SimSettings::fall_tilt`].
    Tilted {
        /// Tilt from the vertical when it was detected, rad.
        angle: f64,
    },
    /// A link other than the feet touched the ground.
    LinkTouchedGround {
        /// The URDF link name.
        link: String,
    },
}

/// A detected fall: the first one only; later ones are not reported.
#[derive(Debug, Clone, PartialEq)]
pub struct Fall {
    /// Simulated time of the physics step where it was detected, s.
    pub time: f64,
    /// What happened.
    pub reason: FallReason,
}

/// The robot's state after a control period, in the world's joint order
/// ([`crate::World::joint_names`]). World frame: z up, x forward; SI units, radians.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Simulated time, s (an integer number of physics steps times `dt`).
    pub time: f64,
    /// Joint positions, rad (m for prismatic joints).
    pub q: Vec<f64>,
    /// Joint velocities, rad/s (m/s).
    pub qdot: Vec<f64>,
    /// Joint torques estimated from the PD law `k (q_cmd − q) − d q̇`, clamped to the effort
    /// limit, N·m (N): Rapier does not report multibody motor impulses.
    pub tau: Vec<f64>,
    /// Pose of the base link (the URDF root), as an IMU and a motion-capture system give it.
    pub base_pose: Isometry3<f64>,
    /// Base twist `[v; ω]`: linear velocity of the base origin and angular velocity, both in
    /// world axes (wbik's convention), m/s and rad/s.
    pub base_twist: Vector6<f64>,
    /// Ground contact of each foot, indexed by [`Foot`](crate::Foot) (`feet[Foot::Left]`).
    pub feet: [FootContact; 2],
    /// Centre of pressure of both feet together (world frame, on the ground); `None` with no
    /// foot in contact.
    pub cop: Option<Vector3<f64>>,
    /// Sum of the normal ground forces on the feet, N.
    pub total_normal_force: f64,
    /// The first fall, once one happened; it stays set.
    pub fall: Option<Fall>,
}
