//! Forward kinematics, centre of mass and Jacobians, evaluated into a reusable [`Data`].
//!
//! Jacobian convention (6 × (6 + n)): rows are the linear velocity of the frame origin, then
//! the frame's angular velocity, both in world axes; columns are the base's linear velocity (of
//! the base origin) and angular velocity in world axes, then the joint velocities in q order.

use nalgebra::{Matrix3xX, Matrix6xX, Point3, Translation3, UnitQuaternion, Vector3};

use crate::error::ModelError;
use crate::model::{FrameId, JointKind, Model, Pose};

/// Per-evaluation scratch of a [`Model`]: world poses, axes, centre of mass.
///
/// Allocated once by [`Data::new`]; [`Model::forward_kinematics`] and the Jacobian functions
/// then run without allocating.
#[derive(Debug, Clone)]
pub struct Data {
    base: Pose,
    body_pose: Vec<Pose>,
    joint_axis: Vec<Vector3<f64>>,
    frame_pose: Vec<Pose>,
    /// Subtree mass-weighted centre-of-mass sums, world (kg·m).
    subtree_mc: Vec<Vector3<f64>>,
    com: Vector3<f64>,
    valid: bool,
}

impl Data {
    /// Scratch sized for `model`.
    pub fn new(model: &Model) -> Data {
        Data {
            base: Pose::identity(),
            body_pose: vec![Pose::identity(); model.bodies().len()],
            joint_axis: vec![Vector3::zeros(); model.nq()],
            frame_pose: vec![Pose::identity(); model.frames().len()],
            subtree_mc: vec![Vector3::zeros(); model.bodies().len()],
            com: Vector3::zeros(),
            valid: false,
        }
    }

    /// World pose of a frame, as of the last [`Model::forward_kinematics`].
    pub fn frame_pose(&self, frame: FrameId) -> &Pose {
        &self.frame_pose[frame.0]
    }

    /// World pose of a body frame.
    pub fn body_pose(&self, body: usize) -> &Pose {
        &self.body_pose[body]
    }

    /// World poses of every frame, in model frame order.
    pub fn frame_poses(&self) -> &[Pose] {
        &self.frame_pose
    }

    /// Centre of mass in world coordinates (m).
    pub fn com(&self) -> Vector3<f64> {
        self.com
    }

    /// The base pose used by the last evaluation.
    pub fn base(&self) -> &Pose {
        &self.base
    }

    /// World axis of joint `i` (unit vector).
    pub fn joint_axis(&self, i: usize) -> &Vector3<f64> {
        &self.joint_axis[i]
    }
}

fn skew_cross_columns(out: &mut Matrix6xX<f64>, p: &Vector3<f64>) {
    // Base angular velocity ω moves a point at offset p by ω × p: columns are e_k × p.
    let cols =
        [Vector3::new(0.0, -p.z, p.y), Vector3::new(p.z, 0.0, -p.x), Vector3::new(-p.y, p.x, 0.0)];
    for (k, c) in cols.iter().enumerate() {
        out.fixed_view_mut::<3, 1>(0, 3 + k).copy_from(c);
    }
}

impl Model {
    /// Evaluates every body and frame pose and the centre of mass for a base pose and joint
    /// positions `q` (length [`Model::nq`]).
    pub fn forward_kinematics(
        &self,
        data: &mut Data,
        base: &Pose,
        q: &[f64],
    ) -> Result<(), ModelError> {
        self.check_q(q)?;
        let t = base.translation.vector;
        if !t.iter().all(|x| x.is_finite()) || !base.rotation.coords.iter().all(|x| x.is_finite()) {
            data.valid = false;
            return Err(ModelError::NonFinite("base pose".into()));
        }
        data.base = *base;
        data.body_pose[0] = *base;
        let bodies = self.bodies();
        for (i, j) in self.joints().iter().enumerate() {
            let placed = data.body_pose[j.parent] * j.placement;
            let pose = match j.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    placed * UnitQuaternion::from_axis_angle(&j.axis, q[i])
                }
                JointKind::Prismatic => placed * Translation3::from(j.axis.into_inner() * q[i]),
            };
            data.joint_axis[i] = pose.rotation * j.axis.into_inner();
            data.body_pose[i + 1] = pose;
        }
        for (f, frame) in self.frames().iter().enumerate() {
            data.frame_pose[f] = data.body_pose[frame.body] * frame.placement;
        }
        for (b, body) in bodies.iter().enumerate() {
            data.subtree_mc[b] = (data.body_pose[b] * Point3::from(body.com)).coords * body.mass;
        }
        for (i, j) in self.joints().iter().enumerate().rev() {
            let child = data.subtree_mc[i + 1];
            data.subtree_mc[j.parent] += child;
        }
        data.com = data.subtree_mc[0] / self.total_mass();
        data.valid = true;
        Ok(())
    }

    fn check_jacobian(&self, data: &Data, cols: usize) -> Result<(), ModelError> {
        self.check_data(data)?;
        if cols != self.nv() {
            return Err(ModelError::Dimension {
                what: "jacobian columns",
                expected: self.nv(),
                got: cols,
            });
        }
        Ok(())
    }

    fn check_data(&self, data: &Data) -> Result<(), ModelError> {
        if !data.valid || data.body_pose.len() != self.bodies().len() {
            return Err(ModelError::Config(
                "kinematics data is not evaluated for this model (call forward_kinematics first)"
                    .into(),
            ));
        }
        Ok(())
    }

    /// Jacobian of a frame (6 × (6 + nq), see the module docs) from the last evaluation.
    pub fn frame_jacobian(
        &self,
        data: &Data,
        frame: FrameId,
        out: &mut Matrix6xX<f64>,
    ) -> Result<(), ModelError> {
        self.check_jacobian(data, out.ncols())?;
        let f = self
            .frames()
            .get(frame.0)
            .ok_or_else(|| ModelError::UnknownFrame(format!("#{}", frame.0)))?;
        out.fill(0.0);
        let p = data.frame_pose[frame.0].translation.vector;
        for k in 0..3 {
            out[(k, k)] = 1.0;
            out[(3 + k, 3 + k)] = 1.0;
        }
        skew_cross_columns(out, &(p - data.base.translation.vector));
        for &ji in &self.supports[f.body] {
            let a = data.joint_axis[ji];
            let col = 6 + ji;
            match self.joints()[ji].kind {
                JointKind::Prismatic => {
                    out.fixed_view_mut::<3, 1>(0, col).copy_from(&a);
                }
                _ => {
                    let o = data.body_pose[ji + 1].translation.vector;
                    out.fixed_view_mut::<3, 1>(0, col).copy_from(&a.cross(&(p - o)));
                    out.fixed_view_mut::<3, 1>(3, col).copy_from(&a);
                }
            }
        }
        Ok(())
    }

    /// Jacobian of the centre of mass (3 × (6 + nq)) from the last evaluation.
    pub fn com_jacobian(&self, data: &Data, out: &mut Matrix3xX<f64>) -> Result<(), ModelError> {
        self.check_jacobian(data, out.ncols())?;
        let m = self.total_mass();
        let c = data.com - data.base.translation.vector;
        out.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
        let cols = [
            Vector3::new(0.0, -c.z, c.y),
            Vector3::new(c.z, 0.0, -c.x),
            Vector3::new(-c.y, c.x, 0.0),
        ];
        for (k, col) in cols.iter().enumerate() {
            out.fixed_view_mut::<3, 1>(0, 3 + k).copy_from(col);
        }
        for (ji, j) in self.joints().iter().enumerate() {
            let ms = self.subtree_mass[ji + 1];
            let a = data.joint_axis[ji];
            let col = if ms == 0.0 {
                Vector3::zeros()
            } else {
                match j.kind {
                    JointKind::Prismatic => a * (ms / m),
                    _ => {
                        let csub = data.subtree_mc[ji + 1] / ms;
                        let o = data.body_pose[ji + 1].translation.vector;
                        a.cross(&(csub - o)) * (ms / m)
                    }
                }
            };
            out.fixed_view_mut::<3, 1>(0, 6 + ji).copy_from(&col);
        }
        Ok(())
    }
}
