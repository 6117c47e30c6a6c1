//! The simulated world of headsteer: a humanoid in Rapier, driven like a real robot.
//!
//! [`World`] loads a URDF into one Rapier reduced-coordinate multibody with a free base
//! (fixed joints merged into their parent bodies), stands it on a ground plane among static
//! [`Scene`] props, and talks only by joint names and measured state: every
//! [`World::step`] takes commanded joint positions, tracked by a PD motor per joint as on
//! HRP-2 (force-based, bounded by the URDF effort limit), advances one control period and
//! returns a [`Measurement`]: joint positions, velocities and estimated torques, base pose
//! and twist, each foot's ground force and centre of pressure, the combined centre of
//! pressure, and the first fall with its time.
//!
//! The URDF is read by `urdf_load`, as the model (`wbik`) reads it: visual-only elements
//! ignored, movable mimic joints locked at their reference ([`World::locked_mimic_joints`]),
//! and every link whose inertia is not physical given the nearest valid one (principal axes
//! kept), printed in one warning on stderr and listed by [`World::inertia_repairs`].
//! Collision meshes (STL, OBJ, COLLADA; `package://` looked up in
//! [`SimSettings::package_path`], then `ROS_PACKAGE_PATH`, then the URDF's ancestors) become
//! convex hulls, or V-HACD decompositions where a closed mesh's hull holds more than twice
//! its volume; [`World::collision_shapes`] lists every shape with its triangles.
//!
//! Frames and units: world z up, x forward, y left; the ground is the plane z = 0 (a 100 m
//! square); SI units, angles in radians; poses are nalgebra `Isometry3<f64>` (Rapier's f32
//! glam types stay inside this crate, so values carry f32 precision, ~1e-7 relative).
//! Forces are the ground's reaction on the robot (z up), centres of pressure lie on the
//! ground. Runs are deterministic: Rapier's `enhanced-determinism` and no wall clock,
//! threads or hash order in the loop, so the same inputs give bit-identical measurements.
//!
//! ```
//! use std::collections::BTreeMap;
//! use nalgebra::Isometry3;
//! use sim_rapier::{Foot, Scene, SimSettings, Urdf, World};
//!
//! let urdf = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/hrp2c/hrp2c.urdf"));
//! // Half-sitting (rad by joint name; others 0) and the base pose that puts the soles on z = 0.
//! let deg = [("RLEG_JOINT2", -26.0), ("RLEG_JOINT3", 50.0), ("RLEG_JOINT4", -24.0),
//!            ("LLEG_JOINT2", -26.0), ("LLEG_JOINT3", 50.0), ("LLEG_JOINT4", -24.0)];
//! let q: BTreeMap<String, f64> = deg.iter().map(|(n, d)| (n.to_string(), f64::to_radians(*d))).collect();
//! let base = Isometry3::translation(0.0, 0.0, 0.6487);
//! let mut world = World::new(Urdf::File(urdf), SimSettings::default(), &q, &base, &Scene::under_table())?;
//!
//! // Every 5 ms: joint position targets in `world.joint_names()` order (here: hold still).
//! let mut target = BTreeMap::new();
//! target.insert("HEAD_JOINT1".to_string(), 0.2); // look down a little
//! let command = world.command_from_names(&target)?;
//! for _ in 0..100 {
//!     let m = world.step(&command)?;
//!     assert!(m.fall.is_none());
//! }
//! let m = world.measurement();
//! assert!(m.feet[Foot::Left].in_contact && m.cop.is_some());
//! let camera = world.link_pose("head_camera")?;
//! let seen = world.is_visible(&camera, 1.0, 0.8, 5.0, "object")?;
//! assert!(!seen); // hidden under the table top
//! # Ok::<(), sim_rapier::SimError>(())
//! ```

pub mod camera;
mod convert;
mod error;
mod gains;
mod hull;
mod measurement;
mod mesh_shape;
mod robot;
mod scene;
mod settings;
mod world;

pub use camera::{CameraSettings, CameraSettingsBuilder, Image};
pub use error::SimError;
pub use gains::{DerivedGains, JointLoad};
pub use measurement::{Fall, FallReason, FootContact, Measurement};
pub use mesh_shape::{ConvexPart, mesh_hull};
pub use robot::CollisionShape;
pub use scene::{Prop, PropKind, Scene, SceneBuilder, SceneScale};
pub use settings::{GainRule, Gains, SimSettings, SimSettingsBuilder, Sole};
/// What loading reports about a URDF: inertias repaired ([`World::inertia_repairs`]), mimic
/// joints locked ([`World::locked_mimic_joints`]).
pub use urdf_load::{InertiaIssue, LockedMimic};
pub use world::{CameraSnapshot, Urdf, World, look_at};
/// The feet of [`Measurement::feet`], the project's one foot type.
pub use zmp_preview::Foot;
