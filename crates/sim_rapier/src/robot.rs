//! URDF → one Rapier reduced-coordinate multibody with a free base.
//!
//! Our own loader over urdf-rs rather than rapier3d-urdf, because we need what that crate
//! leaves out: effort limits (the motors' force bounds) and joint dynamics, fixed joints merged
//! into their parent body (HRP-2-style files hang sole, camera, gripper and battery links on
//! fixed joints; each extra multibody link costs mass-matrix time every solver sub-step), and
//! every link kept addressable by name for contacts and falls.

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use rapier3d::dynamics::{
    GenericJointBuilder, ImpulseJointHandle, JointAxesMask, JointAxis, MotorModel, MultibodyIndex,
    RigidBodyBuilder, RigidBodyHandle,
};
use rapier3d::geometry::{
    ColliderBuilder, Group, InteractionGroups, InteractionTestMode, SharedShape,
};
use rapier3d::math::Matrix as Mat3f;
use rapier3d::pipeline::PhysicsWorld;
use rapier3d::prelude::MassProperties;

use crate::convert::{to_iso, to_na, to_pose, to_vec};
use crate::error::SimError;
use crate::settings::{Gains, SimSettings};

/// Mass given to a moving body whose links carry none (kg), so the mass matrix stays
/// invertible; its inertia is `TINY_MASS · (1 cm)²`.
const TINY_MASS: f64 = 1e-3;

/// `user_data` tags of colliders: robot link, ground, prop (index in the low 64 bits).
pub(crate) const TAG_LINK: u128 = 1 << 64;
pub(crate) const TAG_GROUND: u128 = 2 << 64;
pub(crate) const TAG_PROP: u128 = 3 << 64;

/// A movable joint.
#[derive(Debug, Clone)]
pub(crate) struct JointDesc {
    pub name: String,
    /// Rapier axis of its degree of freedom (`AngX` revolute, `LinX` prismatic).
    pub axis: JointAxis,
    pub parent_body: usize,
    pub child_body: usize,
    /// Joint frame in the parent body's frame (URDF origin, then X turned onto the axis).
    pub frame1: Isometry3<f64>,
    /// Joint frame in the child body's frame.
    pub frame2: Isometry3<f64>,
    pub limits: Option<[f64; 2]>,
    /// Effort bound (N·m or N); infinite when the URDF gives none.
    pub effort: f64,
    /// URDF `<dynamics>`: viscous damping and dry friction.
    pub damping: f64,
    pub friction: f64,
}

/// A collision shape of a link, in its body's frame.
#[derive(Debug, Clone)]
pub(crate) struct ShapeDesc {
    pub link: usize,
    pub kind: ShapeKind,
    pub pose: Isometry3<f64>,
}

#[derive(Debug, Clone)]
pub(crate) enum ShapeKind {
    Cuboid(Vector3<f64>),
    Ball(f64),
    /// Half height along the shape's z, radius.
    Cylinder(f64, f64),
    Capsule(f64, f64),
    /// A mesh's convex hull or decomposition ([`crate::mesh_shape`]), in the collision's
    /// frame.
    Mesh(SharedShape, Vec<crate::mesh_shape::ConvexPart>),
}

/// One collision shape of the robot as the world holds it ([`crate::World::collision_shapes`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionShape {
    /// The URDF link it belongs to.
    pub link: String,
    /// The shape's frame in the link's frame: the URDF collision origin (for cylinders and
    /// capsules then turned so Rapier's y axis is the URDF's z).
    pub pose_in_link: Isometry3<f64>,
    /// `box`, `sphere`, `cylinder`, `capsule` or `mesh`.
    pub kind: &'static str,
    /// For a mesh: its convex hull (one part) or decomposition, in the shape's frame; empty
    /// for the primitives.
    pub convex_parts: Vec<crate::mesh_shape::ConvexPart>,
    /// Volume, m³ (parry's integration of the shape; f32).
    pub volume: f64,
}

/// A rigid body of the multibody: a link moved by a joint (or the root) and the links
/// fixed to it.
#[derive(Debug, Clone)]
pub(crate) struct BodyDesc {
    /// Mass (kg), centre of mass and inertia about it, in the body frame.
    pub mass: f64,
    pub com: Vector3<f64>,
    pub inertia: Matrix3<f64>,
}

/// The robot as parsed and checked, before anything is put in a world.
#[derive(Debug, Clone)]
pub(crate) struct RobotDesc {
    /// URDF link names; `link_body[i]` and `link_in_body[i]` place link `i`.
    pub link_names: Vec<String>,
    pub link_body: Vec<usize>,
    pub link_in_body: Vec<Isometry3<f64>>,
    /// Bodies, parents before children; body 0 is the root (the floating base).
    pub bodies: Vec<BodyDesc>,
    /// Movable joints in the URDF's order (the world's joint order).
    pub joints: Vec<JointDesc>,
    /// Joint indices in build order (parents first).
    pub build_order: Vec<usize>,
    pub shapes: Vec<ShapeDesc>,
    /// Movable mimic joints locked at their reference (fixed joints here).
    pub locked_mimic: Vec<urdf_load::LockedMimic>,
    /// Links whose non-physical inertia was repaired (`urdf_load::inertia`'s rule).
    pub inertia_repairs: Vec<urdf_load::InertiaIssue>,
}

fn urdf_pose(p: &urdf_rs::Pose, what: &str) -> Result<Isometry3<f64>, SimError> {
    let (xyz, rpy) = (p.xyz.0, p.rpy.0);
    if !xyz.iter().chain(rpy.iter()).all(|v| v.is_finite()) {
        return Err(SimError::Urdf(format!("{what}: non-finite origin")));
    }
    // URDF rpy is R = Rz(yaw) Ry(pitch) Rx(roll): nalgebra's euler-angle convention.
    Ok(Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    ))
}

/// Rotation taking +x onto `axis` (unit), the frame in which Rapier's joint axis is x.
fn x_onto(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // axis = −x: half a turn about z.
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

impl RobotDesc {
    /// Reads URDF text (visual-only elements ignored; errors with their line and element)
    /// and builds the description; collision meshes are looked up with `search`.
    pub fn from_text(text: &str, search: &urdf_load::MeshSearch) -> Result<RobotDesc, SimError> {
        let parsed = urdf_load::read(text).map_err(|e| SimError::Urdf(e.to_string()))?;
        RobotDesc::from_urdf(parsed.robot, Some(&parsed.places), search)
    }

    /// Checks the whole tree: mimic joints locked ([`urdf_load::lock_mimic_joints`]),
    /// non-physical inertias repaired ([`urdf_load::inertia`]). Nothing here touches a world.
    pub fn from_urdf(
        mut robot: urdf_rs::Robot,
        places: Option<&urdf_load::Places>,
        search: &urdf_load::MeshSearch,
    ) -> Result<RobotDesc, SimError> {
        let urdf = |m: String| SimError::Urdf(m);
        let locked_mimic = urdf_load::lock_mimic_joints(&mut robot, places)
            .map_err(|e| SimError::Urdf(e.to_string()))?;
        let robot = &robot;
        if robot.links.is_empty() {
            return Err(urdf("no links".into()));
        }
        let mut link_index = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_index.insert(l.name.as_str(), i).is_some() {
                return Err(urdf(format!("duplicate link name '{}'", l.name)));
            }
        }
        let mut joint_names = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (j, jt) in robot.joints.iter().enumerate() {
            if joint_names.insert(jt.name.as_str(), j).is_some() {
                return Err(urdf(format!("duplicate joint name '{}'", jt.name)));
            }
            let find = |name: &str, role: &str| {
                link_index.get(name).copied().ok_or_else(|| {
                    urdf(format!(
                        "joint '{}' names {role} link '{name}', which does not exist",
                        jt.name
                    ))
                })
            };
            let p = find(&jt.parent.link, "parent")?;
            let c = find(&jt.child.link, "child")?;
            if parent_joint[c].replace(j).is_some() {
                return Err(urdf(format!("link '{}' is the child of two joints", jt.child.link)));
            }
            children[p].push(j);
        }
        let roots: Vec<usize> =
            (0..robot.links.len()).filter(|&i| parent_joint[i].is_none()).collect();
        if roots.len() != 1 {
            let names: Vec<&str> = roots.iter().map(|&i| robot.links[i].name.as_str()).collect();
            return Err(urdf(format!(
                "need exactly one root link (the floating base), found {names:?}"
            )));
        }

        let n_links = robot.links.len();
        let mut link_body = vec![usize::MAX; n_links];
        let mut link_in_body = vec![Isometry3::identity(); n_links];
        let mut body_links: Vec<Vec<usize>> = vec![vec![roots[0]]];
        // Movable joints keep the file's order: that is the world's joint order.
        let mut movable_index = vec![usize::MAX; robot.joints.len()];
        let mut n_movable = 0;
        for (j, jt) in robot.joints.iter().enumerate() {
            if !matches!(jt.joint_type, urdf_rs::JointType::Fixed) {
                movable_index[j] = n_movable;
                n_movable += 1;
            }
        }
        let mut joint_desc: Vec<Option<JointDesc>> = vec![None; n_movable];
        let mut build_order = Vec::new();
        link_body[roots[0]] = 0;
        // Depth-first from the root, children in file order, so bodies come parents first.
        let mut stack: Vec<usize> = children[roots[0]].iter().rev().copied().collect();
        while let Some(j) = stack.pop() {
            let jt = &robot.joints[j];
            let (p, c) = (link_index[jt.parent.link.as_str()], link_index[jt.child.link.as_str()]);
            let origin = urdf_pose(&jt.origin, &format!("joint '{}'", jt.name))?;
            let parent_body = link_body[p];
            let in_parent = link_in_body[p] * origin;
            use urdf_rs::JointType as T;
            match jt.joint_type {
                T::Fixed => {
                    link_body[c] = parent_body;
                    link_in_body[c] = in_parent;
                    body_links[parent_body].push(c);
                }
                T::Revolute | T::Continuous | T::Prismatic => {
                    let a = Vector3::from(jt.axis.xyz.0);
                    if !a.iter().all(|v| v.is_finite()) || a.norm() < 1e-9 {
                        return Err(urdf(format!(
                            "joint '{}' has a zero or non-finite axis",
                            jt.name
                        )));
                    }
                    let r = x_onto(&a.normalize());
                    let l = &jt.limit;
                    let limits = match jt.joint_type {
                        T::Continuous => None,
                        _ => {
                            if !(l.lower.is_finite() && l.upper.is_finite() && l.lower <= l.upper) {
                                return Err(urdf(format!(
                                    "joint '{}' limits [{}, {}] are not an interval",
                                    jt.name, l.lower, l.upper
                                )));
                            }
                            Some([l.lower, l.upper])
                        }
                    };
                    if !(l.effort.is_finite() && l.effort >= 0.0) {
                        return Err(urdf(format!(
                            "joint '{}' effort {} is not >= 0",
                            jt.name, l.effort
                        )));
                    }
                    let (damping, friction) =
                        jt.dynamics.as_ref().map_or((0.0, 0.0), |d| (d.damping, d.friction));
                    if !(damping.is_finite()
                        && damping >= 0.0
                        && friction.is_finite()
                        && friction >= 0.0)
                    {
                        return Err(urdf(format!(
                            "joint '{}' dynamics must be finite and >= 0",
                            jt.name
                        )));
                    }
                    let child_body = body_links.len();
                    body_links.push(vec![c]);
                    link_body[c] = child_body;
                    link_in_body[c] = Isometry3::identity();
                    joint_desc[movable_index[j]] = Some(JointDesc {
                        name: jt.name.clone(),
                        axis: if matches!(jt.joint_type, T::Prismatic) {
                            JointAxis::LinX
                        } else {
                            JointAxis::AngX
                        },
                        parent_body,
                        child_body,
                        frame1: in_parent * r,
                        frame2: Isometry3::from_parts(Translation3::identity(), r),
                        limits,
                        // Effort 0 (or absent) in a URDF means "not given": no bound.
                        effort: if l.effort > 0.0 { l.effort } else { f64::INFINITY },
                        damping,
                        friction,
                    });
                    build_order.push(movable_index[j]);
                }
                T::Floating | T::Planar | T::Spherical => {
                    return Err(urdf(format!(
                        "joint '{}' has unsupported type {:?} (supported: revolute, continuous, prismatic, fixed)",
                        jt.name, jt.joint_type
                    )));
                }
            }
            stack.extend(children[c].iter().rev());
        }
        if let Some(i) = (0..n_links).find(|&i| link_body[i] == usize::MAX) {
            return Err(urdf(format!(
                "link '{}' is not reachable from the root (cycle)",
                robot.links[i].name
            )));
        }

        let inertia_repairs = urdf_load::inertia_issues(robot, places);
        let bodies = body_links
            .iter()
            .map(|links| body_mass(robot, links, &link_in_body))
            .collect::<Result<Vec<_>, _>>()?;

        let mut shapes = Vec::new();
        for (i, l) in robot.links.iter().enumerate() {
            let mut n_mesh = 0;
            for (k, c) in l.collision.iter().enumerate() {
                let what = format!("link '{}' collision {k}", l.name);
                let pose = link_in_body[i] * urdf_pose(&c.origin, &what)?;
                let positive = |v: &[f64]| v.iter().all(|x| x.is_finite() && *x > 0.0);
                let bad = || urdf(format!("{what}: sizes must be finite and positive"));
                use urdf_rs::Geometry as G;
                let (kind, pose) = match &c.geometry {
                    G::Box { size } => {
                        if !positive(&size.0) {
                            return Err(bad());
                        }
                        (ShapeKind::Cuboid(Vector3::from(size.0) / 2.0), pose)
                    }
                    G::Sphere { radius } => {
                        if !positive(&[*radius]) {
                            return Err(bad());
                        }
                        (ShapeKind::Ball(*radius), pose)
                    }
                    G::Cylinder { radius, length } | G::Capsule { radius, length } => {
                        if !positive(&[*radius, *length]) {
                            return Err(bad());
                        }
                        // URDF cylinders and capsules run along z; Rapier's along y: turn y onto z.
                        let y_to_z = UnitQuaternion::from_axis_angle(
                            &Vector3::x_axis(),
                            std::f64::consts::FRAC_PI_2,
                        );
                        let kind = if matches!(c.geometry, G::Cylinder { .. }) {
                            ShapeKind::Cylinder(length / 2.0, *radius)
                        } else {
                            ShapeKind::Capsule(length / 2.0, *radius)
                        };
                        (kind, pose * y_to_z)
                    }
                    G::Mesh { filename, scale } => {
                        let place = places.and_then(|p| {
                            p.inside("link", &l.name, "collision/geometry/mesh", n_mesh)
                        });
                        n_mesh += 1;
                        let scale = scale.map_or([1.0; 3], |s| s.0);
                        let mesh = urdf_load::mesh::load(filename, scale, search, place.clone())
                            .map_err(|e| SimError::Urdf(e.to_string()))?;
                        let m = crate::mesh_shape::mesh_shape(&mesh).map_err(|e| {
                            let at = place.map(|p| format!("{p}: ")).unwrap_or_default();
                            urdf(format!("{at}{what}: '{filename}': {e}"))
                        })?;
                        (ShapeKind::Mesh(m.shape, m.parts), pose)
                    }
                };
                shapes.push(ShapeDesc { link: i, kind, pose });
            }
        }

        Ok(RobotDesc {
            link_names: robot.links.iter().map(|l| l.name.clone()).collect(),
            link_body,
            link_in_body,
            bodies,
            joints: joint_desc.into_iter().flatten().collect(),
            build_order,
            shapes,
            locked_mimic,
            inertia_repairs,
        })
    }
}

/// Mass, CoM and inertia (about the CoM) of the links `links` of one body, in its frame.
fn body_mass(
    robot: &urdf_rs::Robot,
    links: &[usize],
    link_in_body: &[Isometry3<f64>],
) -> Result<BodyDesc, SimError> {
    let mut parts = Vec::new();
    for &i in links {
        let l = &robot.links[i];
        let inl = &l.inertial;
        let m = inl.mass.value;
        let t = &inl.inertia;
        let vals = [m, t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
        if !vals.iter().all(|v| v.is_finite()) || m < 0.0 {
            return Err(SimError::Urdf(format!(
                "link '{}': mass and inertia must be finite, mass >= 0",
                l.name
            )));
        }
        let mut inertia = urdf_load::inertia::matrix(t);
        // A non-physical inertia would make the solver gain energy: the nearest valid one
        // (the same links `RobotDesc::inertia_repairs` lists).
        if urdf_load::inertia::fault(&inertia).is_some() {
            inertia = urdf_load::inertia::nearest_valid(&inertia, m);
        }
        if m == 0.0 {
            continue;
        }
        let frame =
            link_in_body[i] * urdf_pose(&inl.origin, &format!("link '{}' inertial", l.name))?;
        let rot = frame.rotation.to_rotation_matrix();
        parts.push((m, frame.translation.vector, rot * inertia * rot.transpose()));
    }
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if mass <= 0.0 {
        let i = TINY_MASS * 1e-4;
        return Ok(BodyDesc {
            mass: TINY_MASS,
            com: Vector3::zeros(),
            inertia: Matrix3::from_diagonal_element(i),
        });
    }
    let com = parts.iter().map(|p| p.1 * p.0).sum::<Vector3<f64>>() / mass;
    let mut inertia = Matrix3::zeros();
    for (m, c, i) in &parts {
        // Parallel-axis theorem about the body's CoM.
        let d = c - com;
        inertia += i + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * *m;
    }
    Ok(BodyDesc { mass, com, inertia })
}

/// How a movable joint exists in the world.
#[derive(Debug, Clone, Copy)]
pub(crate) enum JointHandle {
    /// A joint of a multibody: the multibody, the link it moves and the index of its degree
    /// of freedom in the multibody's generalised velocity.
    Multibody { multibody: MultibodyIndex, link: usize, dof: usize },
    /// A split joint ([`SimSettings::split_joints`]): an impulse joint between the last link
    /// of one multibody and the root of another.
    Impulse(ImpulseJointHandle),
}

/// The robot as built in a world.
#[derive(Debug, Clone)]
pub(crate) struct RobotHandles {
    /// The multibodies, the one holding the root (the floating base) first.
    pub multibodies: Vec<MultibodyIndex>,
    pub bodies: Vec<RigidBodyHandle>,
    /// Per joint, world order.
    pub joints: Vec<JointHandle>,
}

/// Robot colliders are in this group and collide with everything but it: no self-collision,
/// also between the robot's separate multibodies (non-adjacent humanoid links in contact make
/// the solver blow up, STACK.md); the ground and props keep Rapier's default groups.
fn robot_groups() -> InteractionGroups {
    InteractionGroups::new(Group::GROUP_1, Group::ALL - Group::GROUP_1, InteractionTestMode::And)
}

/// The motion of joint `jd` at coordinate `q`, in its frame (Rapier's convention: the child's
/// joint frame is the parent's joint frame moved by this).
fn joint_motion(jd: &JointDesc, q: f64) -> Isometry3<f64> {
    if jd.axis == JointAxis::LinX {
        Isometry3::translation(q, 0.0, 0.0)
    } else {
        Isometry3::rotation(Vector3::x() * q)
    }
}

/// Thickness of a sole plate ([`SimSettings::flat_soles`]), m: inside the foot, above the
/// sole plane.
const SOLE_PLATE_THICKNESS: f64 = 0.01;

impl RobotDesc {
    /// Gives each foot whose body carries a mesh collision a flat plate of its sole rectangle
    /// ([`SimSettings::flat_soles`]), a box on the sole's link after the URDF's shapes.
    pub fn add_sole_plates(&mut self, soles: &[crate::Sole; 2]) -> Result<(), SimError> {
        for sole in soles {
            let link = self
                .link_names
                .iter()
                .position(|l| *l == sole.link)
                .ok_or_else(|| SimError::UnknownLink(sole.link.clone()))?;
            let body = self.link_body[link];
            let mesh_foot = self
                .shapes
                .iter()
                .any(|s| self.link_body[s.link] == body && matches!(s.kind, ShapeKind::Mesh(..)));
            if !mesh_foot {
                continue;
            }
            let h = SOLE_PLATE_THICKNESS / 2.0;
            let half = Vector3::new(sole.length / 2.0, sole.width / 2.0, h);
            let pose = self.link_in_body[link] * sole.pose * Isometry3::translation(0.0, 0.0, h);
            self.shapes.push(ShapeDesc { link, kind: ShapeKind::Cuboid(half), pose });
        }
        Ok(())
    }

    /// Every collision shape, in the URDF's order of links and collisions.
    pub fn collision_shapes(&self) -> Vec<CollisionShape> {
        self.shapes
            .iter()
            .map(|s| {
                let mut parts = Vec::new();
                let (kind, shape) = match &s.kind {
                    ShapeKind::Cuboid(h) => {
                        ("box", SharedShape::cuboid(h.x as f32, h.y as f32, h.z as f32))
                    }
                    ShapeKind::Ball(r) => ("sphere", SharedShape::ball(*r as f32)),
                    ShapeKind::Cylinder(hh, r) => {
                        ("cylinder", SharedShape::cylinder(*hh as f32, *r as f32))
                    }
                    ShapeKind::Capsule(hh, r) => {
                        ("capsule", SharedShape::capsule_y(*hh as f32, *r as f32))
                    }
                    ShapeKind::Mesh(m, p) => {
                        parts = p.clone();
                        ("mesh", m.clone())
                    }
                };
                CollisionShape {
                    link: self.link_names[s.link].clone(),
                    pose_in_link: self.link_in_body[s.link].inverse() * s.pose,
                    kind,
                    convex_parts: parts,
                    volume: crate::mesh_shape::volume(&shape),
                }
            })
            .collect()
    }

    /// Pose of every body with the joints at `q` (world order) and the root at `base`.
    pub fn body_poses(&self, q: &[f64], base: &Isometry3<f64>) -> Vec<Isometry3<f64>> {
        let mut body_pose = vec![*base; self.bodies.len()];
        for &j in &self.build_order {
            let jd = &self.joints[j];
            body_pose[jd.child_body] = body_pose[jd.parent_body]
                * jd.frame1
                * joint_motion(jd, q[j])
                * jd.frame2.inverse();
        }
        body_pose
    }

    /// Puts the robot in `world`: joints at `q` (world order, checked by the caller), base at
    /// `base`, motors holding `q` with the settings' gains, limits as [`limit_active`] says
    /// for a robot at rest. The joints named in `settings.split_joints` become impulse joints
    /// between separate multibodies.
    pub fn build(
        &self,
        world: &mut PhysicsWorld,
        settings: &SimSettings,
        gains: &[Gains],
        q: &[f64],
        base: &Isometry3<f64>,
    ) -> Result<RobotHandles, SimError> {
        let internal = |m: &str| SimError::Urdf(format!("Rapier refused the robot: {m}"));
        let split: Vec<bool> =
            self.joints.iter().map(|jd| settings.split_joints.contains(&jd.name)).collect();
        for (jd, _) in self.joints.iter().zip(&split).filter(|(_, s)| **s) {
            if jd.axis != JointAxis::AngX {
                return Err(SimError::Settings(format!(
                    "split joint '{}' must be revolute or continuous",
                    jd.name
                )));
            }
        }
        // Every body where the initial configuration puts it: the root of a split-off
        // multibody takes its pose from its rigid body.
        let body_pose = self.body_poses(q, base);
        let mut handles = Vec::with_capacity(self.bodies.len());
        for (b, pose) in self.bodies.iter().zip(&body_pose) {
            let i = b.inertia;
            let inertia = Mat3f::from_cols_array(&[
                i[(0, 0)] as f32,
                i[(1, 0)] as f32,
                i[(2, 0)] as f32,
                i[(0, 1)] as f32,
                i[(1, 1)] as f32,
                i[(2, 1)] as f32,
                i[(0, 2)] as f32,
                i[(1, 2)] as f32,
                i[(2, 2)] as f32,
            ]);
            let mprops =
                MassProperties::with_inertia_matrix(to_vec(&b.com), b.mass as f32, inertia);
            let rb = RigidBodyBuilder::dynamic()
                .pose(to_pose(pose))
                .can_sleep(false)
                .additional_mass_properties(mprops)
                .build();
            handles.push(world.bodies.insert(rb));
        }
        for s in &self.shapes {
            let builder = match &s.kind {
                ShapeKind::Cuboid(h) => ColliderBuilder::cuboid(h.x as f32, h.y as f32, h.z as f32),
                ShapeKind::Ball(r) => ColliderBuilder::ball(*r as f32),
                ShapeKind::Cylinder(hh, r) => ColliderBuilder::cylinder(*hh as f32, *r as f32),
                ShapeKind::Capsule(hh, r) => ColliderBuilder::capsule_y(*hh as f32, *r as f32),
                ShapeKind::Mesh(shape, _) => ColliderBuilder::new(shape.clone()),
            };
            let collider = builder
                .position(to_pose(&s.pose))
                .density(0.0)
                .friction(settings.friction as f32)
                .restitution(0.0)
                .collision_groups(robot_groups())
                .user_data(TAG_LINK | s.link as u128)
                .build();
            let body = handles[self.link_body[s.link]];
            world.colliders.insert_with_parent(collider, body, &mut world.bodies);
        }
        let mut impulse = vec![None; self.joints.len()];
        for &j in &self.build_order {
            let jd = &self.joints[j];
            let g = gains[j];
            let mut b = GenericJointBuilder::new(if jd.axis == JointAxis::LinX {
                JointAxesMask::LOCKED_PRISMATIC_AXES
            } else {
                JointAxesMask::LOCKED_REVOLUTE_AXES
            })
            .local_frame1(to_pose(&jd.frame1))
            .local_frame2(to_pose(&jd.frame2))
            .contacts_enabled(false)
            .motor_model(jd.axis, MotorModel::ForceBased)
            .motor_position(jd.axis, q[j] as f32, g.stiffness as f32, g.damping as f32)
            .motor_max_force(jd.axis, motor_force_bound(g, jd.effort));
            if let Some([lo, hi]) = jd.limits
                && limit_active([lo, hi], q[j], 0.0, settings.limit_margin)
            {
                b = b.limits(jd.axis, [lo as f32, hi as f32]);
            }
            let (p, c) = (handles[jd.parent_body], handles[jd.child_body]);
            if split[j] {
                impulse[j] = Some(world.impulse_joints.insert(p, c, b.build(), true));
            } else {
                world
                    .multibody_joints
                    .insert(p, c, b.build(), true)
                    .ok_or_else(|| internal(&format!("joint '{}'", jd.name)))?;
            }
        }

        // The multibodies in body order (the root's first), each once.
        let mut multibodies: Vec<MultibodyIndex> = Vec::new();
        for &h in &handles {
            if let Some(l) = world.multibody_joints.rigid_body_link(h)
                && !multibodies.contains(&l.multibody)
            {
                multibodies.push(l.multibody);
            }
        }
        for &mb_index in &multibodies {
            let mb = world
                .multibody_joints
                .get_multibody_mut(mb_index)
                .ok_or_else(|| internal("no multibody"))?;
            // Self-collisions off (the collision groups already filter them; this also keeps
            // Rapier from testing the pairs).
            mb.set_self_contacts_enabled(false);
            // Viscous damping from the URDF only: Rapier's default (0.1 on every angular
            // dof, a free root's included) would be a drag that no real robot has.
            mb.damping_mut().fill(0.0);
        }
        let mut joints = Vec::with_capacity(self.joints.len());
        for (j, jd) in self.joints.iter().enumerate() {
            if let Some(h) = impulse[j] {
                joints.push(JointHandle::Impulse(h));
                continue;
            }
            let l = *world
                .multibody_joints
                .rigid_body_link(handles[jd.child_body])
                .ok_or_else(|| internal(&jd.name))?;
            let mb = world
                .multibody_joints
                .get_multibody_mut(l.multibody)
                .ok_or_else(|| internal("no multibody"))?;
            let link = mb.link_mut(l.id).ok_or_else(|| internal(&jd.name))?;
            let dof = link.assembly_id();
            // Coordinates start at 0; this sets q exactly.
            link.joint.apply_displacement(&[q[j] as f32]);
            mb.damping_mut()[dof] = jd.damping as f32;
            mb.frictions_mut()[dof] = jd.friction as f32;
            joints.push(JointHandle::Multibody { multibody: l.multibody, link: l.id, dof });
        }
        for &mb_index in &multibodies {
            if let Some(mb) = world.multibody_joints.get_multibody_mut(mb_index) {
                mb.forward_kinematics(&world.bodies, true);
                mb.update_rigid_bodies(&mut world.bodies, true);
            }
        }
        if multibodies.is_empty() {
            return Err(internal("no multibody"));
        }
        Ok(RobotHandles { multibodies, bodies: handles, joints })
    }
}

/// Whether a joint at `q` moving at `qdot` (per s) needs its limit constraint in the next
/// control period of `period` s: within `margin` of a limit plus twice the distance it
/// would travel. Farther away Rapier's limit constraint has zero impulse bounds, so leaving
/// it out changes nothing but the cost.
pub(crate) fn limit_active(limits: [f64; 2], q: f64, travel: f64, margin: f64) -> bool {
    let reach = margin + 2.0 * travel.abs();
    q - limits[0] <= reach || limits[1] - q <= reach
}

/// The motor's force bound: the effort limit, or 0 for a limp joint. (Rapier reads zero gains
/// as a rigid velocity lock, not as no motor.)
pub(crate) fn motor_force_bound(g: Gains, effort: f64) -> f32 {
    if g.stiffness > 0.0 || g.damping > 0.0 { effort.min(f64::from(f32::MAX)) as f32 } else { 0.0 }
}

/// Centre of mass of the whole robot, world frame.
pub(crate) fn com(world: &PhysicsWorld, bodies: &[RigidBodyHandle]) -> (f64, Vector3<f64>) {
    let mut m = 0.0;
    let mut c = Vector3::zeros();
    for &h in bodies {
        let rb = &world.bodies[h];
        let mi = f64::from(rb.mass());
        m += mi;
        c += to_na(rb.center_of_mass()) * mi;
    }
    (m, c / m)
}

/// Inertia of `bodies` about the point `c`, world axes (parallel-axis theorem).
pub(crate) fn inertia_about(
    world: &PhysicsWorld,
    bodies: &[RigidBodyHandle],
    c: &Vector3<f64>,
) -> Matrix3<f64> {
    let mut total = Matrix3::zeros();
    for &h in bodies {
        let rb = &world.bodies[h];
        let mp = &rb.mass_properties().local_mprops;
        let local = mp.reconstruct_inertia_matrix();
        let local = Matrix3::from_fn(|r, k| f64::from(local.col(k)[r]));
        let rot = to_iso(rb.position()).rotation.to_rotation_matrix();
        let d = to_na(rb.center_of_mass()) - c;
        let m = f64::from(rb.mass());
        total += rot * local * rot.transpose()
            + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m;
    }
    total
}
