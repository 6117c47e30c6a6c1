//! The world: the robot, the ground and the props, stepped one control period at a time.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Point3, Vector3, Vector6};
use rapier3d::dynamics::{IntegrationParameters, JointAxesMask, JointAxis, SpringCoefficients};
use rapier3d::geometry::{ColliderBuilder, ColliderHandle, Ray};
use rapier3d::math::Vector;
use rapier3d::pipeline::{PhysicsWorld, QueryFilter};
use rapier3d::prelude::RigidBodyBuilder;
use rapier3d::utils::OrthonormalBasis;

use crate::camera::{self, CameraSettings, Image};
use crate::convert::{to_iso, to_na, to_pose, to_vec};
use crate::error::SimError;
use crate::gains::joint_gains;
use crate::measurement::{Fall, FallReason, FootContact, Measurement};
use crate::robot::{self, JointHandle, RobotDesc, RobotHandles, TAG_GROUND, TAG_LINK, TAG_PROP};
use crate::scene::Scene;
use crate::settings::{Gains, SimSettings};

/// How a collider is coloured in the camera image.
#[derive(Debug, Clone, Copy)]
enum Paint {
    /// The ground's 1 m checkerboard.
    Ground,
    /// One colour.
    Solid(camera::Rgb),
}

/// One collider of a [`CameraSnapshot`].
#[derive(Clone)]
struct SnapCollider {
    shape: rapier3d::geometry::SharedShape,
    pose: rapier3d::math::Pose,
    aabb: rapier3d::geometry::Aabb,
    paint: Paint,
}

/// What a camera on a link sees, frozen at one instant ([`World::camera_snapshot`]): renders
/// the same image as [`World::render_link`] at that instant, on any thread.
#[derive(Clone)]
pub struct CameraSnapshot {
    colliders: Vec<SnapCollider>,
    camera: Isometry3<f64>,
    time: f64,
}

impl std::fmt::Debug for CameraSnapshot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CameraSnapshot")
            .field("colliders", &self.colliders.len())
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

impl CameraSnapshot {
    /// Simulated time of the snapshot, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The camera's pose (x forward, y left, z up).
    pub fn camera(&self) -> &Isometry3<f64> {
        &self.camera
    }

    /// Renders the view into `image`: each ray against every collider whose box it crosses
    /// (a few dozen colliders: no acceleration structure needed).
    pub fn render(&self, settings: &CameraSettings, image: &mut Image) -> Result<(), SimError> {
        use rapier3d::parry::query::RayCast;
        trace(&self.camera, settings, image, |ray, range| {
            let mut best: Option<(f32, Vector, Paint)> = None;
            for c in &self.colliders {
                let limit = best.map_or(range, |b| b.0);
                if c.aabb.cast_local_ray(ray, limit, true).is_none() {
                    continue;
                }
                if let Some(hit) = c.shape.cast_ray_and_get_normal(&c.pose, ray, limit, true)
                    && best.is_none_or(|b| hit.time_of_impact < b.0)
                {
                    best = Some((hit.time_of_impact, hit.normal, c.paint));
                }
            }
            best
        })
    }
}

/// Fills `image` with the view of a pinhole camera at `camera` (x forward, y left, z up):
/// one ray a pixel, in row order; `cast` gives the nearest hit within a range (time of
/// impact, world normal, paint).
fn trace(
    camera: &Isometry3<f64>,
    settings: &CameraSettings,
    image: &mut Image,
    mut cast: impl FnMut(&Ray, f32) -> Option<(f32, Vector, Paint)>,
) -> Result<(), SimError> {
    settings.validate()?;
    let t = camera.translation.vector;
    let r = camera.rotation.coords;
    if !t.iter().chain(r.iter()).all(|v| v.is_finite()) {
        return Err(SimError::NonFinite("camera pose".into()));
    }
    image.resize(settings.width, settings.height);
    let (fx, fy, cx, cy) = settings.intrinsics();
    let rot = camera.rotation.to_rotation_matrix();
    let origin = to_vec(&t);
    let range = settings.range as f32;
    let w = settings.width as usize;
    for v in 0..settings.height as usize {
        // Optical y (down) is the camera's −z; optical x (right) its −y.
        let b = -((v as f64 + 0.5 - cy) / fy);
        for u in 0..w {
            let a = -((u as f64 + 0.5 - cx) / fx);
            let dir = (rot * Vector3::new(1.0, a, b)).normalize();
            let ray = Ray::new(origin, to_vec(&dir));
            let k = v * w + u;
            let (colour, depth) = match cast(&ray, range) {
                Some((toi, normal, paint)) => {
                    let base = match paint {
                        Paint::Solid(c) => c,
                        Paint::Ground => {
                            let p = t + dir * f64::from(toi);
                            let parity = (p.x.floor() as i64 + p.y.floor() as i64).rem_euclid(2);
                            camera::GROUND[parity as usize]
                        }
                    };
                    let n = to_na(normal);
                    (camera::shade(base, [n.x, n.y, n.z]), toi)
                }
                None => (camera::SKY, f32::INFINITY),
            };
            image.rgb[3 * k..3 * k + 3].copy_from_slice(&colour);
            image.depth[k] = depth;
        }
    }
    Ok(())
}

/// Where the robot's URDF comes from.
#[derive(Debug, Clone, Copy)]
pub enum Urdf<'a> {
    /// URDF XML text.
    Text(&'a str),
    /// A URDF file.
    File(&'a Path),
    /// URDF text already read from this file: meshes are found and errors named as for
    /// [`Urdf::File`].
    TextFrom(&'a str, &'a Path),
}

/// A URDF error prefixed with its file.
fn in_file(r: Result<RobotDesc, SimError>, path: &Path) -> Result<RobotDesc, SimError> {
    r.map_err(|e| match e {
        SimError::Urdf(m) => SimError::Urdf(format!("{}: {m}", path.display())),
        e => e,
    })
}

/// Half size of the ground box, m (its top face is the plane z = 0).
const GROUND_HALF: f32 = 50.0;
const TAG_MASK: u128 = !((1u128 << 64) - 1);

/// The simulated robot in its world. Joints are known by name; commands and measurements are
/// in [`World::joint_names`] order. See the crate docs for frames and units.
pub struct World {
    physics: PhysicsWorld,
    settings: SimSettings,
    desc: RobotDesc,
    robot: RobotHandles,
    joint_names: Vec<String>,
    joint_index: HashMap<String, usize>,
    command: Vec<f64>,
    gains: Vec<Gains>,
    /// Body index of each foot, `[left, right]` (the order of `zmp_preview::Foot::index`).
    foot_body: [usize; 2],
    /// Frames added by [`World::add_frame`]: name, body, placement on the body.
    frames: Vec<(String, usize, Isometry3<f64>)>,
    ground: ColliderHandle,
    scene: Scene,
    props: Vec<ColliderHandle>,
    steps: u64,
    fall: Option<Fall>,
    measurement: Measurement,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("joints", &self.joint_names.len())
            .field("time", &self.measurement.time)
            .field("fall", &self.fall)
            .finish_non_exhaustive()
    }
}

impl World {
    /// Builds the world: the URDF's robot standing at `base_pose` (pose of the root link)
    /// with joints at `initial_q` (rad by joint name; joints not listed are at 0), its motors
    /// holding that configuration, on a ground plane z = 0 with the scene's props.
    ///
    /// The caller chooses `base_pose` so that the soles are on the ground: the robot starts
    /// exactly there, at rest (e.g. hrp2c in half-sitting: base at (0, 0, 0.6487), identity).
    pub fn new(
        urdf: Urdf<'_>,
        settings: SimSettings,
        initial_q: &BTreeMap<String, f64>,
        base_pose: &Isometry3<f64>,
        scene: &Scene,
    ) -> Result<World, SimError> {
        settings.validate()?;
        scene.validate()?;
        let search = |dir: Option<&Path>| {
            urdf_load::MeshSearch::new(dir, &settings.package_path).with_ros_package_path()
        };
        let mut desc = match urdf {
            Urdf::Text(t) => RobotDesc::from_text(t, &search(None)),
            Urdf::TextFrom(t, p) => in_file(RobotDesc::from_text(t, &search(p.parent())), p),
            Urdf::File(p) => {
                let text = std::fs::read_to_string(p)
                    .map_err(|e| SimError::Io { path: p.to_path_buf(), reason: e.to_string() })?;
                in_file(RobotDesc::from_text(&text, &search(p.parent())), p)
            }
        }?;
        if !desc.inertia_repairs.is_empty() {
            // Never silently: the simulated robot differs from its URDF here.
            eprintln!(
                "sim_rapier: warning: {}; each replaced by the nearest valid inertia with the \
                 same principal axes",
                urdf_load::inertia::report(&desc.inertia_repairs)
            );
        }

        let joint_names: Vec<String> = desc.joints.iter().map(|j| j.name.clone()).collect();
        let joint_index: HashMap<String, usize> =
            joint_names.iter().enumerate().map(|(i, n)| (n.clone(), i)).collect();
        let mut q = vec![0.0; joint_names.len()];
        for (name, &v) in initial_q {
            let i = *joint_index.get(name).ok_or_else(|| SimError::UnknownJoint(name.clone()))?;
            if !v.is_finite() {
                return Err(SimError::NonFinite(format!("initial position of '{name}'")));
            }
            q[i] = v;
        }
        let t = base_pose.translation.vector;
        let r = base_pose.rotation.coords;
        if !t.iter().chain(r.iter()).all(|v| v.is_finite()) {
            return Err(SimError::NonFinite("base pose".into()));
        }
        let mut foot_body = [0; 2];
        for (k, name) in settings.feet.iter().enumerate() {
            let link = desc
                .link_names
                .iter()
                .position(|l| l == name)
                .ok_or_else(|| SimError::UnknownLink(name.clone()))?;
            foot_body[k] = desc.link_body[link];
        }
        if foot_body[0] == foot_body[1] {
            return Err(SimError::Settings("both feet are on the same rigid body".into()));
        }
        if let (true, Some(soles)) = (settings.flat_soles, &settings.soles) {
            desc.add_sole_plates(soles)?;
        }

        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -9.81);
        physics.integration_parameters = integration_parameters(&settings);

        let ground_body = physics.bodies.insert(RigidBodyBuilder::fixed().build());
        let ground = physics.colliders.insert_with_parent(
            ColliderBuilder::cuboid(GROUND_HALF, GROUND_HALF, 0.5)
                .translation(Vector::new(0.0, 0.0, -0.5))
                .friction(settings.friction as f32)
                .restitution(0.0)
                .user_data(TAG_GROUND)
                .build(),
            ground_body,
            &mut physics.bodies,
        );
        let scene_body = physics.bodies.insert(RigidBodyBuilder::fixed().build());
        let mut props = Vec::with_capacity(scene.props().len());
        for (i, p) in scene.props().iter().enumerate() {
            let h = p.half_extents;
            let c = ColliderBuilder::cuboid(h.x as f32, h.y as f32, h.z as f32)
                .position(to_pose(&p.pose))
                .friction(settings.friction as f32)
                .restitution(0.0)
                .user_data(TAG_PROP | i as u128)
                .build();
            props.push(physics.colliders.insert_with_parent(c, scene_body, &mut physics.bodies));
        }

        let gains = joint_gains(&desc, &settings, &q, base_pose, &foot_body);
        let robot = desc.build(&mut physics, &settings, &gains, &q, base_pose)?;
        // A step of zero length registers the bodies, and computes the contacts and the
        // scene-query tree of the initial state; no time passes, nothing moves.
        physics.integration_parameters.dt = 0.0;
        physics.step();
        physics.integration_parameters.dt = settings.dt as f32;

        let n = joint_names.len();
        let mut world = World {
            physics,
            settings,
            desc,
            robot,
            joint_names,
            joint_index,
            command: q,
            gains,
            foot_body,
            frames: Vec::new(),
            ground,
            scene: scene.clone(),
            props,
            steps: 0,
            fall: None,
            measurement: Measurement {
                time: 0.0,
                q: vec![0.0; n],
                qdot: vec![0.0; n],
                tau: vec![0.0; n],
                base_pose: *base_pose,
                base_twist: Vector6::zeros(),
                feet: [FootContact::NONE; 2],
                cop: None,
                total_normal_force: 0.0,
                fall: None,
            },
        };
        world.measure();
        Ok(world)
    }

    /// Every collision shape of the robot, in the URDF's order of links and collisions
    /// (one per `<collision>`): what the world collides with, meshes as their convex hulls
    /// or decompositions.
    pub fn collision_shapes(&self) -> Vec<crate::CollisionShape> {
        self.desc.collision_shapes()
    }

    /// Joint names in the world's order (the URDF's order of movable joints): the order of
    /// commands and of [`Measurement::q`].
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Index of joint `name` in the world's order.
    pub fn joint_index(&self, name: &str) -> Result<usize, SimError> {
        self.joint_index.get(name).copied().ok_or_else(|| SimError::UnknownJoint(name.into()))
    }

    /// A full command from positions by name (rad): the last command with the named joints
    /// replaced.
    pub fn command_from_names(
        &self,
        positions: &BTreeMap<String, f64>,
    ) -> Result<Vec<f64>, SimError> {
        let mut c = self.command.clone();
        for (name, &v) in positions {
            c[self.joint_index(name)?] = v;
        }
        Ok(c)
    }

    /// The last command (the motors' targets), world order, rad.
    pub fn command(&self) -> &[f64] {
        &self.command
    }

    /// The settings the world was built with.
    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }

    /// The scene's props.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Simulated time, s: the physics steps over the step rate when `dt` is the period of a
    /// whole rate (1 ms: 1000 Hz; one rounding, so the time prints without float noise),
    /// else steps × `dt`.
    pub fn time(&self) -> f64 {
        let dt = self.settings.dt;
        let rate = (1.0 / dt).round();
        if rate >= 1.0 && rate.is_finite() && (1.0 / rate - dt).abs() <= 4.0 * f64::EPSILON * dt {
            self.steps as f64 / rate
        } else {
            self.steps as f64 * dt
        }
    }

    /// The measurement of the last control period (at construction: the initial state, with
    /// no contact forces yet).
    pub fn measurement(&self) -> &Measurement {
        &self.measurement
    }

    /// Advances one control period (`dt · substeps`) with the motors tracking `command`
    /// (joint positions in [`World::joint_names`] order, rad), and returns the measurement.
    /// A command of the wrong length or with a non-finite value is refused and nothing moves.
    /// A fallen robot keeps being simulated; [`Measurement::fall`] stays set.
    pub fn step(&mut self, command: &[f64]) -> Result<&Measurement, SimError> {
        if command.len() != self.joint_names.len() {
            return Err(SimError::CommandLength {
                expected: self.joint_names.len(),
                got: command.len(),
            });
        }
        if let Some(i) = command.iter().position(|v| !v.is_finite()) {
            return Err(SimError::NonFinite(format!("command for '{}'", self.joint_names[i])));
        }
        self.command.copy_from_slice(command);
        self.apply_motor_targets();
        for _ in 0..self.settings.substeps {
            self.physics.step();
            self.steps += 1;
            self.detect_fall();
        }
        self.measure();
        Ok(&self.measurement)
    }

    /// Sets one joint's PD gains from the next step on (zero gains make it limp).
    pub fn set_joint_gains(
        &mut self,
        joint: &str,
        stiffness: f64,
        damping: f64,
    ) -> Result<(), SimError> {
        let i = self.joint_index(joint)?;
        let g = Gains::new(stiffness, damping);
        if !(g.stiffness.is_finite()
            && g.damping.is_finite()
            && g.stiffness >= 0.0
            && g.damping >= 0.0)
        {
            return Err(SimError::Settings(format!("gains of '{joint}' must be finite and >= 0")));
        }
        self.gains[i] = g;
        Ok(())
    }

    /// An external force on the base (at its centre of mass), world frame, N, applied at every
    /// physics step until changed; zero removes it. For pushes and disturbance tests.
    pub fn set_base_force(&mut self, force: &Vector3<f64>) -> Result<(), SimError> {
        if !force.iter().all(|v| v.is_finite()) {
            return Err(SimError::NonFinite("base force".into()));
        }
        let rb = &mut self.physics.bodies[self.robot.bodies[0]];
        rb.reset_forces(true);
        rb.add_force(to_vec(force), true);
        Ok(())
    }

    /// The links whose URDF inertia is not physical and which this world gives the nearest
    /// valid one instead (principal axes kept; the rule is `urdf_load::inertia`'s), all of
    /// them, in URDF order; `World::new` prints them as one warning on stderr.
    pub fn inertia_repairs(&self) -> &[urdf_load::InertiaIssue] {
        &self.desc.inertia_repairs
    }

    /// The URDF's movable mimic joints, locked at their reference: fixed here, not in
    /// [`World::joint_names`].
    pub fn locked_mimic_joints(&self) -> &[urdf_load::LockedMimic] {
        &self.desc.locked_mimic
    }

    /// Total mass of the robot, kg (from Rapier's bodies).
    pub fn total_mass(&self) -> f64 {
        robot::com(&self.physics, &self.robot.bodies).0
    }

    /// Centre of mass of the robot, world frame, m (ground truth from Rapier's bodies; not a
    /// sensor reading).
    pub fn com(&self) -> Vector3<f64> {
        robot::com(&self.physics, &self.robot.bodies).1
    }

    /// Rotational inertia of the whole robot about its centre of mass, world axes, kg·m²
    /// (ground truth from Rapier's bodies).
    pub fn inertia_about_com(&self) -> Matrix3<f64> {
        robot::inertia_about(&self.physics, &self.robot.bodies, &self.com())
    }

    /// The degrees of freedom of each of the robot's multibodies, the one carrying the
    /// floating base first (hrp2c with its arms split off: 22, 12, 12).
    pub fn multibody_dofs(&self) -> Vec<usize> {
        self.robot
            .multibodies
            .iter()
            .filter_map(|&i| self.physics.multibody_joints.get_multibody(i))
            .map(|mb| mb.ndofs())
            .collect()
    }

    /// Pose of link `name` (any URDF link, fixed ones included, or a frame added by
    /// [`World::add_frame`]), world frame.
    pub fn link_pose(&self, name: &str) -> Result<Isometry3<f64>, SimError> {
        let (body, placement) = self.locate(name)?;
        Ok(to_iso(self.physics.bodies[self.robot.bodies[body]].position()) * placement)
    }

    /// Adds frame `name` fixed to link `link` at `placement` (in the link's frame): the sole
    /// or camera frame a config defines on a URDF that lacks it. Known to
    /// [`World::link_pose`], [`World::render_link`] and [`World::camera_snapshot`].
    pub fn add_frame(
        &mut self,
        name: &str,
        link: &str,
        placement: Isometry3<f64>,
    ) -> Result<(), SimError> {
        if self.locate(name).is_ok() {
            return Err(SimError::Settings(format!("a link or frame '{name}' already exists")));
        }
        let (body, on) = self.locate(link)?;
        self.frames.push((name.to_string(), body, on * placement));
        Ok(())
    }

    /// The body carrying link or frame `name`, and its placement on that body.
    fn locate(&self, name: &str) -> Result<(usize, Isometry3<f64>), SimError> {
        if let Some(i) = self.desc.link_names.iter().position(|l| l == name) {
            return Ok((self.desc.link_body[i], self.desc.link_in_body[i]));
        }
        self.frames
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, b, p)| (*b, *p))
            .ok_or_else(|| SimError::UnknownLink(name.into()))
    }

    /// Each joint's PD gains (world order), as [`SimSettings`] gave or derived them.
    pub fn joint_gains(&self) -> &[Gains] {
        &self.gains
    }

    /// Whether prop `prop` would be seen by a camera at `camera` (x forward, y left, z up):
    /// one of its sample points (its centre and its 8 corners pulled 10% towards the centre)
    /// lies inside the view frustum (`h_fov`, `v_fov`: full opening angles, rad; within
    /// `max_range`, m) with the ray from the camera to it blocked by no other prop. The
    /// robot's own colliders and the ground are not obstacles.
    pub fn is_visible(
        &self,
        camera: &Isometry3<f64>,
        h_fov: f64,
        v_fov: f64,
        max_range: f64,
        prop: &str,
    ) -> Result<bool, SimError> {
        let target = self
            .scene
            .props()
            .iter()
            .position(|p| p.name == prop)
            .ok_or_else(|| SimError::UnknownProp(prop.into()))?;
        let nums = [h_fov, v_fov, max_range];
        if !nums.iter().all(|v| v.is_finite())
            || camera.translation.vector.iter().any(|v| !v.is_finite())
        {
            return Err(SimError::NonFinite("camera or field of view".into()));
        }
        let p = &self.scene.props()[target];
        let mut samples = vec![Point3::origin()];
        for k in 0..8 {
            let s = |bit: i32| if k & bit == 0 { -0.9 } else { 0.9 };
            let h = p.half_extents;
            samples.push(Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z));
        }
        let target_handle = self.props[target];
        let is_obstacle = |h: ColliderHandle, c: &rapier3d::geometry::Collider| {
            h != target_handle && (c.user_data & TAG_MASK) == TAG_PROP
        };
        let query =
            self.physics.query_pipeline_with_filter(QueryFilter::default().predicate(&is_obstacle));
        let origin = camera.translation.vector;
        for s in &samples {
            let w = p.pose * s;
            let local = camera.inverse_transform_point(&w);
            let dist = local.coords.norm();
            if local.x <= 0.0
                || dist > max_range
                || local.y.atan2(local.x).abs() > h_fov / 2.0
                || local.z.atan2(local.x).abs() > v_fov / 2.0
            {
                continue;
            }
            let dir = (w.coords - origin) / dist;
            let ray = Ray::new(to_vec(&origin), to_vec(&dir));
            if query.cast_ray(&ray, dist as f32, true).is_none() {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Renders what a pinhole camera at `camera` (x forward, y left, z up; see
    /// [`crate::camera`]) sees into `image` (resized to the settings): one ray a pixel
    /// against every collider (robot links, props, ground), flat-shaded.
    pub fn render(
        &self,
        camera: &Isometry3<f64>,
        settings: &CameraSettings,
        image: &mut Image,
    ) -> Result<(), SimError> {
        self.render_excluding(camera, settings, None, image)
    }

    /// Renders the view of a camera on link `link` (e.g. `head_camera`), its pose that of
    /// the link: as [`World::render`], but the rigid body carrying the link (the head the
    /// camera looks out of) is not drawn.
    pub fn render_link(
        &self,
        link: &str,
        settings: &CameraSettings,
        image: &mut Image,
    ) -> Result<(), SimError> {
        let body = self.robot.bodies[self.locate(link)?.0];
        let pose = self.link_pose(link)?;
        self.render_excluding(&pose, settings, Some(body), image)
    }

    fn render_excluding(
        &self,
        camera: &Isometry3<f64>,
        settings: &CameraSettings,
        exclude: Option<rapier3d::dynamics::RigidBodyHandle>,
        image: &mut Image,
    ) -> Result<(), SimError> {
        let mut filter = QueryFilter::default();
        if let Some(b) = exclude {
            filter = filter.exclude_rigid_body(b);
        }
        let query = self.physics.query_pipeline_with_filter(filter);
        trace(camera, settings, image, |ray, range| {
            query.cast_ray_and_get_normal(ray, range, true).map(|(h, hit)| {
                let tag = self.physics.colliders.get(h).map_or(0, |c| c.user_data);
                (hit.time_of_impact, hit.normal, self.paint(tag))
            })
        })
    }

    /// How a collider tagged `tag` is coloured.
    fn paint(&self, tag: u128) -> Paint {
        match tag & TAG_MASK {
            TAG_GROUND => Paint::Ground,
            TAG_PROP => {
                let i = (tag & !TAG_MASK) as usize;
                Paint::Solid(
                    self.scene
                        .props()
                        .get(i)
                        .map_or(camera::ROBOT, |pr| camera::prop_colour(pr.kind)),
                )
            }
            _ => Paint::Solid(camera::ROBOT),
        }
    }

    /// The colliders a camera on link `link` sees, frozen now (the link's own body left out,
    /// as [`World::render_link`]): a [`CameraSnapshot`] renders on another thread while the
    /// world steps on. Cheap: the shapes are shared, not copied.
    pub fn camera_snapshot(&self, link: &str) -> Result<CameraSnapshot, SimError> {
        let own = self.robot.bodies[self.locate(link)?.0];
        let colliders = self
            .physics
            .colliders
            .iter()
            .filter(|(_, c)| c.parent() != Some(own))
            .map(|(_, c)| SnapCollider {
                shape: c.shared_shape().clone(),
                pose: *c.position(),
                aabb: c.compute_aabb(),
                paint: self.paint(c.user_data),
            })
            .collect();
        Ok(CameraSnapshot { colliders, camera: self.link_pose(link)?, time: self.time() })
    }

    /// The motors' targets and gains for the next control period, and which joint limits
    /// Rapier needs to see in it (from the last measured joint positions and velocities).
    fn apply_motor_targets(&mut self) {
        let period = self.settings.control_period();
        let sub_dt = self.settings.dt / self.settings.solver_iterations as f64;
        let margin = self.settings.limit_margin;
        for (j, jd) in self.desc.joints.iter().enumerate() {
            let g = self.gains[j];
            let target = self.motor_target(j);
            let limits = jd.limits.filter(|&l| {
                let (q, qd) = (self.measurement.q[j], self.measurement.qdot[j]);
                robot::limit_active(l, q, qd * period, margin)
            });
            let data = match self.robot.joints[j] {
                JointHandle::Multibody { multibody, link, .. } => self
                    .physics
                    .multibody_joints
                    .get_multibody_mut(multibody)
                    .and_then(|mb| mb.link_mut(link))
                    .map(|l| &mut l.joint.data),
                JointHandle::Impulse(h) => {
                    self.physics.impulse_joints.get_mut(h, false).map(|ij| &mut ij.data)
                }
            };
            let Some(data) = data else { continue };
            let (k, d) = match self.robot.joints[j] {
                JointHandle::Multibody { .. } => (g.stiffness, g.damping),
                JointHandle::Impulse(_) => {
                    impulse_motor_gains(g, self.measurement.q[j], target, sub_dt)
                }
            };
            data.set_motor_position(jd.axis, target as f32, k as f32, d as f32)
                .set_motor_max_force(jd.axis, robot::motor_force_bound(g, jd.effort));
            match limits {
                Some([lo, hi]) => {
                    data.set_limits(jd.axis, [lo as f32, hi as f32]);
                }
                None => data.limit_axes.remove(JointAxesMask::from(jd.axis)),
            }
        }
    }

    /// Falls, checked after every physics step so the reported time is exact to `dt`.
    fn detect_fall(&mut self) {
        if self.fall.is_some() {
            return;
        }
        let time = self.time();
        let base = self.physics.bodies[self.robot.bodies[0]].position();
        let height = f64::from(base.translation.z);
        let up = base.rotation * Vector::Z;
        let tilt = f64::from(up.z.clamp(-1.0, 1.0)).acos();
        let reason = if height < self.settings.fall_base_height {
            Some(FallReason::BaseTooLow { height })
        } else if tilt > self.settings.fall_tilt {
            Some(FallReason::Tilted { angle: tilt })
        } else {
            self.link_on_ground().map(|link| FallReason::LinkTouchedGround { link })
        };
        if let Some(reason) = reason {
            self.fall = Some(Fall { time, reason });
        }
    }

    /// The first link other than the feet that pushes on the ground.
    fn link_on_ground(&self) -> Option<String> {
        for pair in self.physics.narrow_phase.contact_pairs_with(self.ground) {
            let other = if pair.collider1 == self.ground { pair.collider2 } else { pair.collider1 };
            let Some(link) = self.robot_link(other) else { continue };
            if self.foot_body.contains(&self.desc.link_body[link]) {
                continue;
            }
            let pushes = pair.solver_manifolds().iter().any(|m| {
                m.data.solver_contacts.iter().any(|sc| {
                    let id = sc.contact_indices()[0] as usize;
                    m.points.get(id).is_some_and(|p| p.data.impulse > 0.0)
                })
            });
            if pushes {
                return Some(self.desc.link_names[link].clone());
            }
        }
        None
    }

    fn robot_link(&self, collider: ColliderHandle) -> Option<usize> {
        let ud = self.physics.colliders.get(collider)?.user_data;
        ((ud & TAG_MASK) == TAG_LINK).then_some((ud & !TAG_MASK) as usize)
    }

    /// The position motor `j` tracks: the command, held within the joint's limits as a servo
    /// controller would (a target beyond a limit would only press the joint into it at full
    /// effort).
    fn motor_target(&self, j: usize) -> f64 {
        match self.desc.joints[j].limits {
            Some([lo, hi]) => self.command[j].clamp(lo, hi),
            None => self.command[j],
        }
    }

    /// Position and velocity of joint `j` (rad and rad/s, or m and m/s).
    fn joint_state(&self, j: usize) -> Option<(f64, f64)> {
        let jd = &self.desc.joints[j];
        match self.robot.joints[j] {
            JointHandle::Multibody { multibody, link, dof } => {
                let mb = self.physics.multibody_joints.get_multibody(multibody)?;
                let coord = if jd.axis == JointAxis::LinX { 0 } else { 3 };
                let q = f64::from(mb.link(link)?.joint.coords()[coord]);
                Some((q, f64::from(mb.generalized_velocity()[dof])))
            }
            JointHandle::Impulse(_) => {
                // From the two bodies' poses: the child's joint frame in the parent's is the
                // joint's motion, a turn about x (split joints are revolute).
                let b1 = &self.physics.bodies[self.robot.bodies[jd.parent_body]];
                let b2 = &self.physics.bodies[self.robot.bodies[jd.child_body]];
                let f1 = to_iso(b1.position()) * jd.frame1;
                let f2 = to_iso(b2.position()) * jd.frame2;
                let r = (f1.inverse() * f2).rotation.into_inner();
                let (w, x) = if r.w < 0.0 { (-r.w, -r.i) } else { (r.w, r.i) };
                let q = 2.0 * x.atan2(w);
                let axis = f1.rotation * Vector3::x();
                let qd = axis.dot(&(to_na(b2.angvel()) - to_na(b1.angvel())));
                Some((q, qd))
            }
        }
    }

    /// Fills the measurement from the state after the last physics step.
    fn measure(&mut self) {
        self.measurement.time = self.time();
        for j in 0..self.desc.joints.len() {
            let Some((q, qd)) = self.joint_state(j) else { continue };
            let (g, effort) = (self.gains[j], self.desc.joints[j].effort);
            let tau = g.stiffness * (self.motor_target(j) - q) - g.damping * qd;
            let m = &mut self.measurement;
            m.q[j] = q;
            m.qdot[j] = qd;
            m.tau[j] = tau.clamp(-effort, effort);
        }
        let m = &mut self.measurement;
        let root = &self.physics.bodies[self.robot.bodies[0]];
        m.base_pose = to_iso(root.position());
        let w = to_na(root.angvel());
        // Rapier's linear velocity is the centre of mass's; the base origin moves with
        // v_com + ω × (origin − com).
        let r = m.base_pose.translation.vector - to_na(root.center_of_mass());
        let v = to_na(root.linvel()) + w.cross(&r);
        m.base_twist = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);

        let (feet, cop, total) = self.foot_contacts();
        let m = &mut self.measurement;
        m.feet = feet;
        m.cop = cop;
        m.total_normal_force = total;
        m.fall = self.fall.clone();
    }

    /// Ground reaction on the feet from the solver's contact impulses of the last physics
    /// step: per foot, then the combined centre of pressure and total normal force.
    fn foot_contacts(&self) -> ([FootContact; 2], Option<Vector3<f64>>, f64) {
        let dt = f64::from(self.physics.integration_parameters.dt);
        let mut force = [Vector3::zeros(); 2];
        let mut normal = [0.0; 2];
        let mut moment = [Vector3::zeros(); 2]; // Σ normal force × point
        for pair in self.physics.narrow_phase.contact_pairs_with(self.ground) {
            let ground_first = pair.collider1 == self.ground;
            let other = if ground_first { pair.collider2 } else { pair.collider1 };
            let Some(link) = self.robot_link(other) else { continue };
            let body = self.desc.link_body[link];
            let Some(foot) = self.foot_body.iter().position(|&b| b == body) else { continue };
            for manifold in pair.solver_manifolds() {
                // The solver pushes collider 1 along −normal, with friction in the tangent
                // basis it derives from that direction (Rapier's own construction).
                let dir1 = -manifold.data.normal;
                let t1 = dir1.orthonormal_vector();
                let t2 = dir1.cross(t1);
                for sc in &manifold.data.solver_contacts {
                    let Some(pt) = manifold.points.get(sc.contact_indices()[0] as usize) else {
                        continue;
                    };
                    let d = &pt.data;
                    if d.impulse <= 0.0 {
                        continue;
                    }
                    let on1 =
                        dir1 * d.impulse + t1 * d.tangent_impulse.x + t2 * d.tangent_impulse.y;
                    let f = to_na(if ground_first { -on1 } else { on1 }) / dt;
                    let (p1, p2) =
                        manifold.data.solver_contact_world_points(sc, &self.physics.bodies);
                    let mut on_ground = to_na(if ground_first { p1 } else { p2 });
                    // On rare ticks a solver contact's anchors are far off its tracked point
                    // (seen on TALOS's mesh-hull feet: a foot's CoP 4.5 m away); then the
                    // point on the foot's collider is the contact.
                    let foot_collider = &self.physics.colliders[other];
                    let local = if ground_first { pt.local_p2 } else { pt.local_p1 };
                    let tracked = to_na(foot_collider.position() * local);
                    if (on_ground - tracked).norm() > 0.01 {
                        on_ground = tracked;
                    }
                    let fn_ = f64::from(d.impulse) / dt;
                    force[foot] += f;
                    normal[foot] += fn_;
                    moment[foot] += on_ground * fn_;
                }
            }
        }
        let threshold = self.settings.contact_force_threshold;
        let feet = [0, 1].map(|k| {
            let in_contact = normal[k] > threshold;
            FootContact {
                force: force[k],
                cop: in_contact.then(|| moment[k] / normal[k]),
                in_contact,
            }
        });
        let total = normal[0] + normal[1];
        let cop = (total > threshold).then(|| (moment[0] + moment[1]) / total);
        (feet, cop, total)
    }
}

/// The stiffness and damping to give Rapier for an impulse-joint (split) revolute motor so
/// that it acts like the multibody motor with gains `g`: torque k·(target − q) − d·q̇.
///
/// Rapier's impulse-joint angular motor measures its position error as sin(q/2) −
/// sin(target/2), about half the angle error, where the multibody motor uses the angle
/// difference. Scaling the stiffness by the secant ratio r = (q − target) / (sin(q/2) −
/// sin(target/2)) (2 for small angles) restores the torque at the period's start; the implicit
/// damping Rapier adds (dt·k per sub-step `dt`) is kept the multibody motor's by taking
/// dt·k·(r − 1) off the damping.
fn impulse_motor_gains(g: Gains, q: f64, target: f64, dt: f64) -> (f64, f64) {
    let (sq, st) = ((q / 2.0).sin(), (target / 2.0).sin());
    let r = if (sq - st).abs() > 1e-9 {
        (q - target) / (sq - st)
    } else {
        2.0 / (0.5 * (q + target) / 2.0).cos()
    };
    // Near a half turn the ratio grows without bound; the robots' split joints stay far
    // from it (hrp2c's shoulders hang near 15°).
    let r = if r.is_finite() { r.clamp(2.0, 20.0) } else { 2.0 };
    let k = g.stiffness * r;
    let d = (g.damping - dt * g.stiffness * (r - 1.0)).max(0.0);
    (k, d)
}

/// Rapier's integration parameters for the settings (STACK.md, measured on a standing
/// humanoid): stiff contacts, friction in the bias pass, contact recycling.
fn integration_parameters(s: &SimSettings) -> IntegrationParameters {
    let softness =
        SpringCoefficients::new(s.contact_frequency as f32, s.contact_damping_ratio as f32);
    IntegrationParameters {
        dt: s.dt as f32,
        num_solver_iterations: s.solver_iterations,
        num_internal_pgs_iterations: s.pgs_iterations,
        // Without friction in the bias pass the feet creep ~1.5 mm/s.
        friction_in_bias_pass: true,
        // The default (30–60 Hz) softness lets the robot tip over in single support.
        contact_softness: softness,
        static_contact_softness: softness,
        contact_recycling: true,
        ..IntegrationParameters::default()
    }
}

/// The pose of a camera at `eye` looking at `target`, in the convention of
/// [`World::is_visible`]: x along the line of sight, y left (horizontal), z up. Looking
/// straight up or down, y is the world's y axis.
pub fn look_at(eye: Point3<f64>, target: Point3<f64>) -> Isometry3<f64> {
    let x = (target - eye).try_normalize(1e-12).unwrap_or_else(Vector3::x);
    let y = Vector3::z().cross(&x).try_normalize(1e-9).unwrap_or_else(Vector3::y);
    let z = x.cross(&y);
    let r = nalgebra::Rotation3::from_basis_unchecked(&[x, y, z]);
    Isometry3::from_parts(eye.coords.into(), nalgebra::UnitQuaternion::from_rotation_matrix(&r))
}
