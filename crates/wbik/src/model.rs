//! The static robot model: a tree of rigid bodies joined by 1-DoF joints on a floating base.
//!
//! Built once from a URDF and never changed; every per-evaluation quantity lives in
//! [`crate::Data`]. Fixed joints are merged into their parent body (masses and inertias
//! combined), but every URDF link stays addressable as a [`Frame`].

use std::cmp::Reverse;
use std::collections::{BTreeMap, BinaryHeap};
use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use urdf_load::{InertiaIssue, LockedMimic, Places};

use crate::error::ModelError;

/// A rigid transform (rotation + translation), metres.
pub type Pose = Isometry3<f64>;

/// The kinds of actuated joint. Each has one degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, with position limits (rad).
    Revolute,
    /// Rotation about the axis, unlimited (rad).
    Continuous,
    /// Translation along the axis (m).
    Prismatic,
}

/// Joint limits from the URDF `<limit>` element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position (rad or m); `-inf` for continuous joints.
    pub lower: f64,
    /// Highest position (rad or m); `+inf` for continuous joints.
    pub upper: f64,
    /// Largest speed (rad/s or m/s); `+inf` when the URDF gives none.
    pub velocity: f64,
    /// Largest effort (N·m or N); `+inf` when the URDF gives none.
    pub effort: f64,
}

/// An actuated joint. Joint `i` moves body `i + 1`.
#[derive(Debug, Clone)]
pub struct Joint {
    /// URDF joint name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// Index of the parent body (0 is the floating base).
    pub parent: usize,
    /// The joint frame in the parent body's frame at zero position.
    pub placement: Pose,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Position, velocity and effort limits.
    pub limits: JointLimits,
}

/// A rigid body: one moving link and every link fixed to it, merged.
#[derive(Debug, Clone)]
pub struct Body {
    /// Name of the body's own URDF link.
    pub name: String,
    /// Mass (kg) of the merged links.
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// A named frame: every URDF link is one (and frames added by [`Model::add_frame`]), placed
/// rigidly on a body.
#[derive(Debug, Clone)]
pub struct Frame {
    /// URDF link name (or the added frame's name).
    pub name: String,
    /// Body the frame is attached to.
    pub body: usize,
    /// The frame in the body's frame.
    pub placement: Pose,
}

/// Index of a frame in a [`Model`], obtained once by [`Model::frame_id`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(pub usize);

/// The robot: bodies, actuated joints and frames on a free-floating base.
///
/// Generalised velocity layout (everywhere in this crate): `6 + nv` entries, first the base's
/// linear velocity (of the base origin) and angular velocity, both in world axes, then the joint
/// velocities in model order. Configuration: a base [`Pose`] plus `nq` joint positions
/// (`nq == nv`, one per actuated joint).
#[derive(Debug, Clone)]
pub struct Model {
    /// Robot name from the URDF.
    pub name: String,
    bodies: Vec<Body>,
    joints: Vec<Joint>,
    frames: Vec<Frame>,
    frame_lookup: BTreeMap<String, usize>,
    joint_lookup: BTreeMap<String, usize>,
    /// For each body, the joints from the root to it (inclusive), in root-to-leaf order.
    pub(crate) supports: Vec<Vec<usize>>,
    /// Total mass of each body's subtree.
    pub(crate) subtree_mass: Vec<f64>,
    total_mass: f64,
    locked_mimic: Vec<LockedMimic>,
    inertia_issues: Vec<InertiaIssue>,
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn urdf_pose(p: &urdf_rs::Pose, what: impl FnOnce() -> String) -> Result<Pose, ModelError> {
    if !finite3(&p.xyz.0) || !finite3(&p.rpy.0) {
        return Err(ModelError::NonFinite(what()));
    }
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll), which is nalgebra's euler-angle convention.
    Ok(Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    ))
}

/// Mass, centre of mass (in the link frame) and inertia about it (link axes) of one URDF link.
fn link_inertial(link: &urdf_rs::Link) -> Result<(f64, Vector3<f64>, Matrix3<f64>), ModelError> {
    let ine = &link.inertial;
    let m = ine.mass.value;
    let bad = |reason: &str| ModelError::InvalidInertial {
        link: link.name.clone(),
        reason: reason.to_string(),
    };
    if !m.is_finite() {
        return Err(bad("non-finite mass"));
    }
    if m < 0.0 {
        return Err(bad("negative mass"));
    }
    let i = &ine.inertia;
    let vals = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if vals.iter().any(|v| !v.is_finite()) {
        return Err(bad("non-finite inertia"));
    }
    // Not checked for physical validity: the kinematics use masses and centres of mass only
    // (`Model::inertia_issues` lists the links whose inertia is not physical).
    let local = urdf_load::inertia::matrix(i);
    let frame = urdf_pose(&ine.origin, || format!("inertial origin of link '{}'", link.name))?;
    let r = frame.rotation.to_rotation_matrix();
    let rotated = r.matrix() * local * r.matrix().transpose();
    Ok((m, frame.translation.vector, rotated))
}

/// Accumulates merged link inertials of one body (all expressed in the body frame).
#[derive(Default, Clone)]
struct InertialSum {
    parts: Vec<(f64, Vector3<f64>, Matrix3<f64>)>,
}

impl InertialSum {
    fn add(&mut self, placement: &Pose, m: f64, c: Vector3<f64>, inertia: Matrix3<f64>) {
        let r = placement.rotation.to_rotation_matrix();
        let c_body = placement * nalgebra::Point3::from(c);
        self.parts.push((m, c_body.coords, r.matrix() * inertia * r.matrix().transpose()));
    }

    fn total(&self) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let m: f64 = self.parts.iter().map(|p| p.0).sum();
        if m <= 0.0 {
            return (0.0, Vector3::zeros(), Matrix3::zeros());
        }
        let com = self.parts.iter().fold(Vector3::zeros(), |acc, p| acc + p.1 * p.0) / m;
        let mut inertia = Matrix3::zeros();
        for (mk, ck, ik) in &self.parts {
            let d = ck - com;
            // Parallel-axis theorem.
            inertia += ik + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * *mk;
        }
        (m, com, inertia)
    }
}

impl Model {
    /// Loads a model from a URDF file; errors name the file (and the line, see
    /// [`Model::from_urdf_str`]).
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ModelError::Io { path: path.to_path_buf(), reason: e.to_string() })?;
        Model::from_urdf_str(&text).map_err(|e| e.in_file(path))
    }

    /// Loads a model from URDF text.
    ///
    /// The root link becomes the floating base. Actuated joints keep the file's order whenever it
    /// lists parents before children (as almost every URDF does); otherwise the order is the
    /// parent-before-child order closest to the file's. Visual-only elements are not read,
    /// `<mimic>` on fixed joints is ignored and movable mimic joints are locked at their
    /// reference ([`urdf_load::lock_mimic_joints`]; [`Model::locked_mimic_joints`] lists
    /// them). Errors about an element name its line, column and element
    /// ([`ModelError::At`]).
    pub fn from_urdf_str(text: &str) -> Result<Model, ModelError> {
        let parsed = urdf_load::read(text)?;
        Model::build(parsed.robot, Some(&parsed.places))
    }

    /// Builds a model from an already parsed URDF (as [`Model::from_urdf_str`], without
    /// places in errors).
    pub fn from_urdf(robot: &urdf_rs::Robot) -> Result<Model, ModelError> {
        Model::build(robot.clone(), None)
    }

    fn build(mut robot: urdf_rs::Robot, places: Option<&Places>) -> Result<Model, ModelError> {
        let locked_mimic = urdf_load::lock_mimic_joints(&mut robot, places)?;
        let robot = &robot;
        let at_robot = || places.and_then(Places::robot);
        let at_link = |name: &str| places.and_then(|p| p.element("link", name));
        let in_joint =
            |name: &str, path: &str| places.and_then(|p| p.inside("joint", name, path, 0));
        let in_link = |name: &str, path: &str| places.and_then(|p| p.inside("link", name, path, 0));
        if robot.links.is_empty() {
            return Err(ModelError::Empty.at(at_robot()));
        }
        let mut link_ix: BTreeMap<&str, usize> = BTreeMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_ix.insert(l.name.as_str(), i).is_some() {
                return Err(ModelError::DuplicateName { kind: "link", name: l.name.clone() }
                    .at(places.and_then(|p| p.nth("link", &l.name, 1))));
            }
        }
        let mut joint_names: BTreeMap<&str, usize> = BTreeMap::new();
        let mut parent_of: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (ji, j) in robot.joints.iter().enumerate() {
            if joint_names.insert(j.name.as_str(), ji).is_some() {
                return Err(ModelError::DuplicateName { kind: "joint", name: j.name.clone() }
                    .at(places.and_then(|p| p.nth("joint", &j.name, 1))));
            }
            let find = |role: &'static str, link: &str| {
                link_ix.get(link).copied().ok_or_else(|| {
                    ModelError::MissingLink { joint: j.name.clone(), role, link: link.to_string() }
                        .at(in_joint(&j.name, role))
                })
            };
            let p = find("parent", &j.parent.link)?;
            let c = find("child", &j.child.link)?;
            if parent_of[c].is_some() {
                return Err(ModelError::MultipleParents(j.child.link.clone())
                    .at(in_joint(&j.name, "child")));
            }
            parent_of[c] = Some(ji);
            children[p].push(ji);
            match j.joint_type {
                urdf_rs::JointType::Revolute
                | urdf_rs::JointType::Continuous
                | urdf_rs::JointType::Prismatic
                | urdf_rs::JointType::Fixed => {}
                ref other => {
                    return Err(ModelError::UnsupportedJoint {
                        joint: j.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    }
                    .at(places.and_then(|p| p.element("joint", &j.name))));
                }
            }
        }
        let roots: Vec<usize> =
            (0..robot.links.len()).filter(|&l| parent_of[l].is_none()).collect();
        if roots.len() != 1 {
            let names: Vec<&str> = roots.iter().map(|&l| robot.links[l].name.as_str()).collect();
            let desc = if names.is_empty() {
                "none".to_string()
            } else {
                format!("{} ({})", names.len(), names.join(", "))
            };
            return Err(ModelError::Roots(desc).at(at_robot()));
        }
        let root = roots[0];

        // Topological order, smallest file index first: equals file order when that is valid.
        let mut body_of_link: Vec<Option<(usize, Pose)>> = vec![None; robot.links.len()];
        body_of_link[root] = Some((0, Pose::identity()));
        let mut bodies = vec![robot.links[root].name.clone()];
        let mut inertials = vec![InertialSum::default()];
        let mut joints: Vec<Joint> = Vec::new();
        let mut heap: BinaryHeap<Reverse<usize>> =
            children[root].iter().map(|&j| Reverse(j)).collect();
        while let Some(Reverse(ji)) = heap.pop() {
            let j = &robot.joints[ji];
            let p = link_ix[j.parent.link.as_str()];
            let c = link_ix[j.child.link.as_str()];
            let (pbody, pplace) = body_of_link[p].expect("parent placed before child");
            let origin = urdf_pose(&j.origin, || format!("origin of joint '{}'", j.name))
                .map_err(|e| e.at(in_joint(&j.name, "origin")))?;
            let placement = pplace * origin;
            if j.joint_type == urdf_rs::JointType::Fixed {
                body_of_link[c] = Some((pbody, placement));
            } else {
                let axis = Vector3::from(j.axis.xyz.0);
                if !finite3(&j.axis.xyz.0) || axis.norm() < 1e-9 {
                    return Err(ModelError::ZeroAxis(j.name.clone()).at(in_joint(&j.name, "axis")));
                }
                let kind = match j.joint_type {
                    urdf_rs::JointType::Revolute => JointKind::Revolute,
                    urdf_rs::JointType::Continuous => JointKind::Continuous,
                    _ => JointKind::Prismatic,
                };
                let limits = joint_limits(j, kind).map_err(|e| e.at(in_joint(&j.name, "limit")))?;
                joints.push(Joint {
                    name: j.name.clone(),
                    kind,
                    parent: pbody,
                    placement,
                    axis: Unit::new_normalize(axis),
                    limits,
                });
                bodies.push(robot.links[c].name.clone());
                inertials.push(InertialSum::default());
                body_of_link[c] = Some((bodies.len() - 1, Pose::identity()));
            }
            heap.extend(children[c].iter().map(|&j| Reverse(j)));
        }
        if let Some(l) = body_of_link.iter().position(|b| b.is_none()) {
            return Err(
                ModelError::Cycle(robot.links[l].name.clone()).at(at_link(&robot.links[l].name))
            );
        }

        let mut frames = Vec::with_capacity(robot.links.len());
        let mut frame_lookup = BTreeMap::new();
        for (li, link) in robot.links.iter().enumerate() {
            let (body, placement) = body_of_link[li].expect("all links placed");
            let (m, c, i) =
                link_inertial(link).map_err(|e| e.at(in_link(&link.name, "inertial")))?;
            inertials[body].add(&placement, m, c, i);
            frame_lookup.insert(link.name.clone(), frames.len());
            frames.push(Frame { name: link.name.clone(), body, placement });
        }
        let bodies: Vec<Body> = bodies
            .into_iter()
            .zip(&inertials)
            .map(|(name, s)| {
                let (mass, com, inertia) = s.total();
                Body { name, mass, com, inertia }
            })
            .collect();
        let total_mass: f64 = bodies.iter().map(|b| b.mass).sum();
        if total_mass <= 0.0 {
            return Err(ModelError::ZeroMass.at(at_robot()));
        }
        let mut supports: Vec<Vec<usize>> = vec![Vec::new()];
        for (ji, j) in joints.iter().enumerate() {
            let mut s = supports[j.parent].clone();
            s.push(ji);
            supports.push(s);
        }
        let mut subtree_mass: Vec<f64> = bodies.iter().map(|b| b.mass).collect();
        for ji in (0..joints.len()).rev() {
            subtree_mass[joints[ji].parent] += subtree_mass[ji + 1];
        }
        let joint_lookup = joints.iter().enumerate().map(|(i, j)| (j.name.clone(), i)).collect();
        Ok(Model {
            name: robot.name.clone(),
            bodies,
            joints,
            frames,
            frame_lookup,
            joint_lookup,
            supports,
            subtree_mass,
            total_mass,
            locked_mimic,
            inertia_issues: urdf_load::inertia_issues(robot, places),
        })
    }

    /// The movable mimic joints of the URDF, locked at their reference (now fixed joints,
    /// not in `q`), in URDF order.
    pub fn locked_mimic_joints(&self) -> &[LockedMimic] {
        &self.locked_mimic
    }

    /// The links whose inertia is not physical (not positive semi-definite, or principal
    /// moments breaking the triangle inequality), all of them, in URDF order. The model keeps
    /// them as written, as Pinocchio does: kinematics, Jacobians and the centre of mass use
    /// only masses and centres of mass. A simulator must repair them (`sim_rapier` does,
    /// by [`urdf_load::inertia`]'s rule); [`urdf_load::inertia::report`] words the list.
    pub fn inertia_issues(&self) -> &[InertiaIssue] {
        &self.inertia_issues
    }

    /// Number of joint positions (one per actuated joint).
    pub fn nq(&self) -> usize {
        self.joints.len()
    }

    /// Number of generalised velocities: 6 for the base plus one per joint.
    pub fn nv(&self) -> usize {
        6 + self.joints.len()
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// The actuated joints in model (q) order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The rigid bodies; body 0 is the floating base, body `i + 1` is moved by joint `i`.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Every frame: one per URDF link in URDF order, then the added ones.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Looks a frame up by link name.
    pub fn frame_id(&self, name: &str) -> Result<FrameId, ModelError> {
        self.frame_lookup
            .get(name)
            .map(|&i| FrameId(i))
            .ok_or_else(|| ModelError::UnknownFrame(name.to_string()))
    }

    /// Adds frame `name` fixed to frame `on` at `placement` (in `on`'s frame), as Pinocchio's
    /// `addFrame`: the sole, head or camera frame a URDF lacks, without editing the URDF.
    pub fn add_frame(
        &mut self,
        name: &str,
        on: FrameId,
        placement: Pose,
    ) -> Result<FrameId, ModelError> {
        if self.frame_lookup.contains_key(name) {
            return Err(ModelError::Config(format!("a frame named '{name}' already exists")));
        }
        let parent = self
            .frames
            .get(on.0)
            .ok_or_else(|| ModelError::UnknownFrame(format!("frame #{}", on.0)))?;
        if !(placement.translation.vector.iter().all(|v| v.is_finite())
            && placement.rotation.coords.iter().all(|v| v.is_finite()))
        {
            return Err(ModelError::NonFinite(format!("placement of frame '{name}'")));
        }
        let frame = Frame {
            name: name.to_string(),
            body: parent.body,
            placement: parent.placement * placement,
        };
        self.frame_lookup.insert(name.to_string(), self.frames.len());
        self.frames.push(frame);
        Ok(FrameId(self.frames.len() - 1))
    }

    /// Looks an actuated joint up by name; returns its index in q.
    pub fn joint_index(&self, name: &str) -> Result<usize, ModelError> {
        self.joint_lookup
            .get(name)
            .copied()
            .ok_or_else(|| ModelError::UnknownJoint(name.to_string()))
    }

    /// Names of the actuated joints in q order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.joints.iter().map(|j| j.name.as_str())
    }

    /// The joints that move a frame (root to leaf).
    pub fn support(&self, frame: FrameId) -> &[usize] {
        &self.supports[self.frames[frame.0].body]
    }

    /// Checks a joint vector's length and finiteness.
    pub fn check_q(&self, q: &[f64]) -> Result<(), ModelError> {
        if q.len() != self.nq() {
            return Err(ModelError::Dimension { what: "q", expected: self.nq(), got: q.len() });
        }
        if q.iter().any(|x| !x.is_finite()) {
            return Err(ModelError::NonFinite("joint positions q".into()));
        }
        Ok(())
    }

    /// Integrates a generalised velocity `v` (layout as in [`Model`]) over `dt` seconds.
    ///
    /// The base moves on SE(3): its origin by `v_lin·dt`, its orientation by the exponential of
    /// `ω·dt` applied on the left (world axes). Joints move by `q̇·dt`.
    pub fn integrate(
        &self,
        base: &mut Pose,
        q: &mut [f64],
        v: &[f64],
        dt: f64,
    ) -> Result<(), ModelError> {
        if v.len() != self.nv() {
            return Err(ModelError::Dimension { what: "v", expected: self.nv(), got: v.len() });
        }
        if q.len() != self.nq() {
            return Err(ModelError::Dimension { what: "q", expected: self.nq(), got: q.len() });
        }
        if !dt.is_finite() || v.iter().any(|x| !x.is_finite()) {
            return Err(ModelError::NonFinite("velocity".into()));
        }
        base.translation.vector += Vector3::new(v[0], v[1], v[2]) * dt;
        let dr = UnitQuaternion::from_scaled_axis(Vector3::new(v[3], v[4], v[5]) * dt);
        base.rotation = UnitQuaternion::new_normalize((dr * base.rotation).into_inner());
        for (qi, vi) in q.iter_mut().zip(&v[6..]) {
            *qi += vi * dt;
        }
        Ok(())
    }
}

fn joint_limits(j: &urdf_rs::Joint, kind: JointKind) -> Result<JointLimits, ModelError> {
    let l = &j.limit;
    let vals = [l.lower, l.upper, l.velocity, l.effort];
    if vals.iter().any(|v| v.is_nan()) {
        return Err(ModelError::NonFinite(format!("limits of joint '{}'", j.name)));
    }
    let pos_inf = |x: f64| if x > 0.0 { x } else { f64::INFINITY };
    let (lower, upper) = match kind {
        JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ => (l.lower, l.upper),
    };
    if lower > upper {
        return Err(ModelError::InvalidLimits {
            joint: j.name.clone(),
            reason: format!("lower limit {lower} is above upper limit {upper}"),
        });
    }
    if l.velocity < 0.0 || l.effort < 0.0 {
        return Err(ModelError::InvalidLimits {
            joint: j.name.clone(),
            reason: "negative velocity or effort limit".into(),
        });
    }
    // URDF uses 0 for "not given"; a zero speed limit would freeze the joint, so read it as none.
    Ok(JointLimits { lower, upper, velocity: pos_inf(l.velocity), effort: pos_inf(l.effort) })
}
