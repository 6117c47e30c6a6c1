//! nalgebra (f64, the crate's boundary) ↔ glam (f32, Rapier's types).

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Rotation, Vector};

/// World pose (f64) to a Rapier pose (f32).
pub(crate) fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.coords; // (i, j, k, w)
    let t = iso.translation.vector;
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32).normalize(),
    )
}

/// Rapier pose (f32) to a world pose (f64).
pub(crate) fn to_iso(pose: &Pose) -> Isometry3<f64> {
    let r = pose.rotation;
    let q = Quaternion::new(f64::from(r.w), f64::from(r.x), f64::from(r.y), f64::from(r.z));
    Isometry3::from_parts(
        Translation3::from(to_na(pose.translation)),
        UnitQuaternion::from_quaternion(q),
    )
}

/// Rapier vector to f64.
pub(crate) fn to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// f64 vector to Rapier.
pub(crate) fn to_vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}
