//! The Rapier world as the controller's plant: joint positions go to the world **by name**
//! (the name map is built once), the world steps one control period, and what it measured
//! comes back as an [`Observation`]: joints, an IMU-like base pose, the ground forces and
//! centres of pressure of the feet, the support polygon of the feet actually in contact,
//! the measured CoP's margin inside it, falls, and whether the target prop is in the head
//! camera's view.

use std::collections::BTreeMap;

use controller::{CameraImage, ControllerError, Fall, Observation, Plant};
use nalgebra::{Isometry3, Vector2, Vector3};
use sim_rapier::{CameraSettings, Image, Measurement, Scene, SimError, SimSettings, Urdf, World};
use wbik::{Pose, Robot};
use zmp_preview::{ConvexPolygon, Foot, FootPose, SupportPhase, support_polygon};

/// The name of this world in summaries and logs.
pub const WORLD: &str = "rapier";

/// Errors of building or running a simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The controller (its config, model or a tick).
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// The Rapier world.
    #[error("world: {0}")]
    World(#[from] SimError),
    /// The settings of the loop itself.
    #[error("simulation settings: {0}")]
    Settings(String),
}

/// The head camera for the visibility check: a pinhole with a rectangular view frustum,
/// looking along the x axis of its frame (y left, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// The link the camera sits on; `None`: the robot config's `frames.head_camera`.
    pub frame: Option<String>,
    /// Full horizontal opening angle, rad. Default 60°.
    pub h_fov: f64,
    /// Full vertical opening angle, rad. Default 45°.
    pub v_fov: f64,
    /// Farthest distance at which the object counts as seen, m. Default 6 m.
    pub range: f64,
}

impl Default for Camera {
    /// HRP-2's head cameras see about 60° × 45° (a 4:3 sensor behind a short lens); 6 m is
    /// more than the size of the scenarios' rooms.
    fn default() -> Camera {
        Camera { frame: None, h_fov: 60f64.to_radians(), v_fov: 45f64.to_radians(), range: 6.0 }
    }
}

impl Camera {
    /// Checks the fields of view (in (0, 180°)) and the range (positive).
    pub fn validate(&self) -> Result<(), SimulationError> {
        let angle_ok = |a: f64| a > 0.0 && a < std::f64::consts::PI;
        if angle_ok(self.h_fov)
            && angle_ok(self.v_fov)
            && self.range > 0.0
            && self.range.is_finite()
        {
            Ok(())
        } else {
            Err(SimulationError::Settings(format!(
                "camera fields of view must be in (0, 180°) and the range positive, got {self:?}"
            )))
        }
    }
}

/// The head camera's image in the observations: its size and how often it is rendered.
/// The fields of view and the range are the [`Camera`]'s; the optical frame is the camera
/// frame's name with `_optical` appended (x right, y down, z forward).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ImageSettings {
    /// Width, pixels. Default 160.
    pub width: u32,
    /// Height, pixels. Default 120.
    pub height: u32,
    /// An image every this many control ticks (and at the start). Default 20: 10 Hz at 5 ms.
    pub period: u64,
}

impl Default for ImageSettings {
    fn default() -> ImageSettings {
        ImageSettings { width: 160, height: 120, period: 20 }
    }
}

impl ImageSettings {
    /// The renderer's settings with `camera`'s fields of view and range (validated).
    pub fn camera_settings(&self, camera: &Camera) -> Result<CameraSettings, SimulationError> {
        if self.period == 0 {
            return Err(SimulationError::Settings(
                "camera image period must be at least 1 tick".into(),
            ));
        }
        Ok(CameraSettings::builder()
            .size(self.width, self.height)
            .fov(camera.h_fov, camera.v_fov)
            .range(camera.range)
            .build()?)
    }
}

/// The Rapier world driven by joint names: a [`Plant`].
#[derive(Debug)]
pub struct RapierPlant {
    world: World,
    /// World joint index of each controller joint (controller order).
    to_world: Vec<usize>,
    /// The world command, world order.
    command: Vec<f64>,
    camera: Camera,
    camera_frame: String,
    sole_frames: [String; 2],
    sole_size: (f64, f64),
    target: Option<String>,
    /// The image's settings and period, and the render buffer.
    image: Option<(CameraSettings, u64, Image)>,
    ticks: u64,
    observation: Observation,
}

fn yaw_of(p: &Isometry3<f64>) -> f64 {
    let x = p.rotation * Vector3::x();
    x.y.atan2(x.x)
}

impl RapierPlant {
    /// The world of `urdf` (the robot's own when `None`) with `scene`, the robot standing
    /// exactly in `(base, q)` (controller order), at rest; its CoM `com` gives the CoP before
    /// the first step.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        robot: &Robot,
        world_urdf: Option<&str>,
        settings: SimSettings,
        camera: Camera,
        image: Option<ImageSettings>,
        target: Option<String>,
        scene: &Scene,
        (base, q, com): (&Pose, &[f64], Vector2<f64>),
    ) -> Result<RapierPlant, SimulationError> {
        let names: Vec<String> = robot.model.joint_names().map(str::to_string).collect();
        let initial: BTreeMap<String, f64> = names.iter().cloned().zip(q.iter().copied()).collect();
        // The robot's own URDF: its meshes are relative to its file.
        let urdf = match world_urdf {
            Some(text) => Urdf::Text(text),
            None => Urdf::TextFrom(&robot.urdf, &robot.config.urdf),
        };
        let mut world = World::new(urdf, settings, &initial, base, scene)?;
        for (name, (_, offset)) in &robot.config.added_frames {
            world.add_frame(name, &offset.link, offset.pose())?;
        }
        let to_world =
            names.iter().map(|n| world.joint_index(n)).collect::<Result<Vec<usize>, _>>()?;
        let frames = &robot.config.frames;
        let camera_frame = camera.frame.clone().unwrap_or_else(|| frames.head_camera.clone());
        let sole_frames = [frames.left_sole.clone(), frames.right_sole.clone()];
        for f in sole_frames.iter().chain([&camera_frame]) {
            world.link_pose(f)?;
        }
        let target = match target {
            Some(t) => {
                if scene.prop(&t).is_none() {
                    return Err(SimError::UnknownProp(t).into());
                }
                Some(t)
            }
            None => scene.prop("object").map(|p| p.name.clone()),
        };
        let image = match image {
            Some(i) => Some((i.camera_settings(&camera)?, i.period, Image::new())),
            None => None,
        };
        let feet = robot.config.feet;
        let command = world.command().to_vec();
        let mut plant = RapierPlant {
            world,
            to_world,
            command,
            camera,
            camera_frame,
            sole_frames,
            sole_size: (feet.length, feet.width),
            target,
            image,
            ticks: 0,
            observation: Observation {
                time: 0.0,
                q: q.to_vec(),
                base: *base,
                com: Vector3::zeros(),
                soles: [FootPose::new(0.0, 0.0, 0.0); 2],
                force: [Vector3::zeros(); 2],
                cop_feet: [None; 2],
                cop: None,
                contact: [true; 2],
                support_polygon: None,
                cop_margin: f64::NEG_INFINITY,
                visible: None,
                fall: None,
                camera: None,
            },
        };
        plant.observe()?;
        // Before the first step there are no contact forces yet: the robot stands on both
        // soles, its CoP where its CoM projects.
        let o = &mut plant.observation;
        o.contact = [true; 2];
        o.cop = Some(com);
        let poly = polygon(&o.soles, [true; 2], plant.sole_size);
        o.cop_margin = poly.signed_distance(com);
        o.support_polygon = Some(poly);
        Ok(plant)
    }

    fn observe(&mut self) -> Result<(), SimulationError> {
        let m = self.world.measurement();
        let contact = [m.feet[Foot::Left].in_contact, m.feet[Foot::Right].in_contact];
        let cop = m.cop.map(|c| c.xy());
        let o = &mut self.observation;
        for (k, frame) in self.sole_frames.iter().enumerate() {
            let p = self.world.link_pose(frame)?;
            o.soles[k] = FootPose { position: p.translation.vector, yaw: yaw_of(&p) };
        }
        let poly = (contact[0] || contact[1]).then(|| polygon(&o.soles, contact, self.sole_size));
        o.cop_margin = match (&poly, cop) {
            (Some(p), Some(c)) => p.signed_distance(c),
            _ => f64::NEG_INFINITY,
        };
        o.visible = match &self.target {
            Some(t) => {
                let cam = self.world.link_pose(&self.camera_frame)?;
                let c = &self.camera;
                Some(self.world.is_visible(&cam, c.h_fov, c.v_fov, c.range, t)?)
            }
            None => None,
        };
        for (q, &w) in o.q.iter_mut().zip(&self.to_world) {
            *q = m.q[w];
        }
        o.time = m.time;
        o.base = m.base_pose;
        o.com = self.world.com();
        o.force = [m.feet[Foot::Left].force, m.feet[Foot::Right].force];
        o.cop_feet =
            [m.feet[Foot::Left].cop.map(|c| c.xy()), m.feet[Foot::Right].cop.map(|c| c.xy())];
        o.contact = contact;
        o.support_polygon = poly;
        o.cop = cop;
        if o.fall.is_none() {
            o.fall =
                m.fall.as_ref().map(|f| Fall { time: f.time, reason: format!("{:?}", f.reason) });
        }
        if let Some((settings, period, img)) = &mut self.image
            && self.ticks.is_multiple_of(*period)
        {
            self.world.render_link(&self.camera_frame, settings, img)?;
            let frame = &self.camera_frame;
            let c = o.camera.get_or_insert_with(|| CameraImage {
                time: 0.0,
                frame: format!("{frame}_optical"),
                width: settings.width,
                height: settings.height,
                k: settings.k(),
                rgb: Vec::new(),
            });
            c.time = m.time;
            c.rgb.clear();
            c.rgb.extend_from_slice(&img.rgb);
        }
        Ok(())
    }

    /// The world (read-only: ground truth, props, visibility queries).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world, for disturbances (pushes with [`World::set_base_force`]).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The world's raw measurement of the last step.
    pub fn measurement(&self) -> &Measurement {
        self.world.measurement()
    }

    /// The joint command sent to the world at the last step, world order, rad.
    pub fn command(&self) -> &[f64] {
        &self.command
    }

    /// World joint index of each controller joint (controller order).
    pub fn joint_map(&self) -> &[usize] {
        &self.to_world
    }

    /// The observation of the last step (at construction: the initial state).
    pub fn observed(&self) -> &Observation {
        &self.observation
    }

    /// The last rendered head camera image (with the renderer's depth), when images are on.
    pub fn image(&self) -> Option<&Image> {
        self.image.as_ref().map(|(_, _, i)| i)
    }

    /// The target prop whose visibility is tracked.
    pub fn target(&self) -> Option<&str> {
        self.target.as_deref()
    }
}

/// The support polygon of the feet in `contact` at their measured `soles`.
fn polygon(soles: &[FootPose; 2], contact: [bool; 2], (l, w): (f64, f64)) -> ConvexPolygon {
    let phase = match contact {
        [true, false] => SupportPhase::SingleSupport { support: Foot::Left },
        [false, true] => SupportPhase::SingleSupport { support: Foot::Right },
        _ => SupportPhase::DoubleSupport,
    };
    support_polygon(&soles[0], &soles[1], phase, l, w)
}

impl Plant for RapierPlant {
    type Error = SimulationError;

    fn world(&self) -> &'static str {
        WORLD
    }

    fn step(&mut self, q: &[f64]) -> Result<(), SimulationError> {
        for (&w, &v) in self.to_world.iter().zip(q) {
            self.command[w] = v;
        }
        self.world.step(&self.command)?;
        self.ticks += 1;
        self.observe()
    }

    fn observation(&self) -> Option<&Observation> {
        Some(&self.observation)
    }
}
