//! `<mimic>` joints: dropped on fixed joints, locked on movable ones.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::JointType;

use crate::error::UrdfError;
use crate::places::Places;

/// A movable mimic joint turned into a fixed one.
#[derive(Debug, Clone, PartialEq)]
pub struct LockedMimic {
    /// The follower (the joint with the `<mimic>`).
    pub joint: String,
    /// The joint it mimics.
    pub leader: String,
    /// Where it is locked (rad, or m for a prismatic joint): its `offset`, the follower's
    /// position with the leader at its zero.
    pub position: f64,
    /// Whether `offset` lay outside the follower's limits and `position` is the nearest limit.
    pub clamped: bool,
}

/// Resolves the `<mimic>` elements of `robot` in place, so that no joint has one left.
///
/// - On a fixed joint a mimic means nothing: it is dropped.
/// - A movable follower (revolute, continuous, prismatic) is **locked at its reference**:
///   it becomes a fixed joint at `multiplier · 0 + offset`, its position when its leader is
///   at zero (the URDF's reference configuration), clamped into its limits. Its leader stays
///   an ordinary joint. Humanoid URDFs put mimics on fingers and gripper jaws, which the head
///   steering never moves; locking keeps the model, the IK and the simulator on one plain
///   tree with every joint independent. The joints locked are returned.
///
/// Errors (with the joint's place when `places` is given): a mimic naming no joint of the
/// robot, a non-finite multiplier or offset, a zero axis on a follower.
pub fn lock_mimic_joints(
    robot: &mut urdf_rs::Robot,
    places: Option<&Places>,
) -> Result<Vec<LockedMimic>, UrdfError> {
    let names: Vec<String> = robot.joints.iter().map(|j| j.name.clone()).collect();
    let mut locked = Vec::new();
    for j in &mut robot.joints {
        let Some(m) = j.mimic.take() else { continue };
        if !matches!(
            j.joint_type,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        ) {
            continue;
        }
        let bad = |message: String| UrdfError::Invalid {
            place: places.and_then(|p| p.inside("joint", &j.name, "mimic", 0)),
            message,
        };
        if !names.contains(&m.joint) {
            return Err(bad(format!(
                "joint '{}' mimics joint '{}', which does not exist",
                j.name, m.joint
            )));
        }
        let (multiplier, offset) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
        if !(multiplier.is_finite() && offset.is_finite()) {
            return Err(bad(format!("joint '{}': non-finite mimic multiplier or offset", j.name)));
        }
        let axis = Vector3::from(j.axis.xyz.0);
        if !(axis.iter().all(|v| v.is_finite()) && axis.norm() > 1e-9) {
            return Err(bad(format!("joint '{}' has a zero or non-finite axis", j.name)));
        }
        let (lo, hi) = (j.limit.lower, j.limit.upper);
        let mut position = offset;
        let mut clamped = false;
        if j.joint_type != JointType::Continuous && lo <= hi && !(lo..=hi).contains(&offset) {
            position = offset.clamp(lo, hi);
            clamped = true;
        }
        // Zero is the common case: the origin stays bit-exact.
        if position != 0.0 {
            let o = &j.origin;
            let origin = Isometry3::from_parts(
                Translation3::from(Vector3::from(o.xyz.0)),
                UnitQuaternion::from_euler_angles(o.rpy.0[0], o.rpy.0[1], o.rpy.0[2]),
            );
            let axis = Unit::new_normalize(axis);
            if j.joint_type == JointType::Prismatic {
                // A slide does not turn: the rotation stays as written.
                let moved =
                    origin.translation.vector + origin.rotation * (axis.into_inner() * position);
                j.origin.xyz.0 = moved.into();
            } else {
                let p = origin * UnitQuaternion::from_axis_angle(&axis, position);
                let (r, pi, y) = p.rotation.euler_angles();
                j.origin.xyz.0 = p.translation.vector.into();
                j.origin.rpy.0 = [r, pi, y];
            }
        }
        j.joint_type = JointType::Fixed;
        locked.push(LockedMimic { joint: j.name.clone(), leader: m.joint, position, clamped });
    }
    Ok(locked)
}
