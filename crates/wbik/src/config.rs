//! The robot config (TOML) that tells a controller which frames matter, the half-sitting
//! posture and the sole size. Sections this crate does not own (e.g. `[stepping]`) are kept as
//! text for the crates that do.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use zmp_preview::Foot;

use crate::error::{ModelError, toml_message, toml_place};
use crate::kinematics::Data;
use crate::model::{FrameId, Model, Pose};

/// Names of the frames a head-steering controller needs: URDF links, or frames the config
/// adds to a link (see [`FrameOffset`]), which are then named by their key (`left_sole`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FrameNames {
    /// The floating base link (the URDF root).
    pub base: String,
    /// Waist (pelvis) link.
    pub waist: String,
    /// Chest link.
    pub chest: String,
    /// Head link: the frame the user steers.
    pub head: String,
    /// Head camera frame (x forward, z up).
    pub head_camera: String,
    /// Left sole frame: on the sole plane, x forward, z up.
    pub left_sole: String,
    /// Right sole frame.
    pub right_sole: String,
}

/// A `[frames]` entry that is not a link of the URDF but a frame fixed to one:
/// `left_sole = { link = "left_ankle_roll_link", xyz = [0.04, 0, -0.037], rpy = [0, 0, 0] }`.
/// `xyz` (m) and `rpy` (rad, the URDF's roll-pitch-yaw) place it in the link's frame; both
/// default to zero. The frame is named by its key unless `name` is given (when the URDF
/// already has a link of the key's name).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameOffset {
    /// The URDF link the frame is fixed to.
    pub link: String,
    /// The frame's name; `None`: its `[frames]` key.
    #[serde(default)]
    pub name: Option<String>,
    /// Position in the link's frame, m.
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Orientation in the link's frame: roll, pitch, yaw (rad), `Rz(yaw) Ry(pitch) Rx(roll)`.
    #[serde(default)]
    pub rpy: [f64; 3],
}

impl FrameOffset {
    /// The frame in its link's frame.
    pub fn pose(&self) -> Pose {
        let [x, y, z] = self.xyz;
        let [r, p, w] = self.rpy;
        Pose::from_parts(
            nalgebra::Translation3::new(x, y, z),
            nalgebra::UnitQuaternion::from_euler_angles(r, p, w),
        )
    }
}

/// One `[frames]` value: a link name or a [`FrameOffset`] table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged, expecting = "a link name or a table { link, xyz, rpy }")]
enum FrameEntry {
    Link(String),
    Offset(FrameOffset),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFrames {
    base: FrameEntry,
    waist: FrameEntry,
    chest: FrameEntry,
    head: FrameEntry,
    head_camera: FrameEntry,
    left_sole: FrameEntry,
    right_sole: FrameEntry,
}

impl RawFrames {
    /// The names, and the added frames by key.
    fn resolve(self) -> (FrameNames, BTreeMap<String, (String, FrameOffset)>) {
        let mut added = BTreeMap::new();
        let mut name = |key: &str, e: FrameEntry| match e {
            FrameEntry::Link(l) => l,
            FrameEntry::Offset(o) => {
                let name = o.name.clone().unwrap_or_else(|| key.to_string());
                added.insert(name.clone(), (key.to_string(), o));
                name
            }
        };
        let names = FrameNames {
            base: name("base", self.base),
            waist: name("waist", self.waist),
            chest: name("chest", self.chest),
            head: name("head", self.head),
            head_camera: name("head_camera", self.head_camera),
            left_sole: name("left_sole", self.left_sole),
            right_sole: name("right_sole", self.right_sole),
        };
        (names, added)
    }
}

/// Sole rectangle, centred on the sole frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeetConfig {
    /// Length along the sole's x (m).
    pub length: f64,
    /// Width along the sole's y (m).
    pub width: f64,
}

/// One entry of the `[ik_limits]` table: `JOINT = { lower = 10.0 }` (degrees); a side not
/// given keeps the URDF's limit.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IkLimitDeg {
    /// Lowest angle the IK allows, degrees.
    pub lower: Option<f64>,
    /// Highest angle the IK allows, degrees.
    pub upper: Option<f64>,
}

#[derive(Deserialize)]
struct RawConfig {
    name: String,
    urdf: PathBuf,
    frames: RawFrames,
    #[serde(default)]
    half_sitting: BTreeMap<String, f64>,
    #[serde(default)]
    ik_limits: BTreeMap<String, IkLimitDeg>,
    feet: FeetConfig,
}

/// A robot's controller-facing description, read from TOML.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotConfig {
    /// Robot name.
    pub name: String,
    /// The URDF path, resolved against the config file's folder.
    pub urdf: PathBuf,
    /// The frames the controller uses.
    pub frames: FrameNames,
    /// The frames the config adds to links, by frame name: the `[frames]` key it came from
    /// and where it is.
    pub added_frames: BTreeMap<String, (String, FrameOffset)>,
    /// Half-sitting joint angles by joint name, degrees (joints not listed are 0).
    pub half_sitting_deg: BTreeMap<String, f64>,
    /// Joint position limits the IK keeps, tighter than the URDF's, by joint name:
    /// degrees (the `[ik_limits]` table; joints not listed keep the URDF's).
    pub ik_limits_deg: BTreeMap<String, IkLimitDeg>,
    /// Sole size.
    pub feet: FeetConfig,
    /// Package search folders for the URDF's collision meshes, for the simulated world
    /// (`package://PKG/…` is `<dir>/PKG/…`; the command line's `--package-path`). Not read
    /// from the TOML: empty after parsing.
    pub package_path: Vec<PathBuf>,
    /// The whole TOML text, for the sections other crates own.
    pub source: String,
}

impl RobotConfig {
    /// Parses config text; a relative `urdf` path is resolved against `base_dir`.
    pub fn from_toml_str(text: &str, base_dir: Option<&Path>) -> Result<RobotConfig, ModelError> {
        let raw: RawConfig =
            toml::from_str(text).map_err(|e| ModelError::Config(toml_message(&e, text)))?;
        let urdf = match base_dir {
            Some(d) if raw.urdf.is_relative() => d.join(&raw.urdf),
            _ => raw.urdf,
        };
        let (frames, added_frames) = raw.frames.resolve();
        if let Some((k, _)) =
            added_frames.values().find(|(_, o)| !o.xyz.iter().chain(&o.rpy).all(|v| v.is_finite()))
        {
            return Err(ModelError::Config(format!("frames.{k}: xyz and rpy must be finite"))
                .at(toml_place(text, &["frames", k])));
        }
        let f = raw.feet;
        if !(f.length.is_finite() && f.width.is_finite() && f.length > 0.0 && f.width > 0.0) {
            return Err(ModelError::Config("feet length and width must be positive".into())
                .at(toml_place(text, &["feet"])));
        }
        if let Some((k, _)) = raw.half_sitting.iter().find(|(_, v)| !v.is_finite()) {
            return Err(ModelError::Config(format!("half_sitting.{k} is not a finite number"))
                .at(toml_place(text, &["half_sitting", k])));
        }
        if let Some((k, _)) = raw.ik_limits.iter().find(|(_, l)| {
            !(l.lower.is_none_or(f64::is_finite)
                && l.upper.is_none_or(f64::is_finite)
                && l.lower.zip(l.upper).is_none_or(|(lo, hi)| lo < hi))
        }) {
            return Err(ModelError::Config(format!(
                "ik_limits.{k}: lower and upper must be finite degrees with lower < upper"
            ))
            .at(toml_place(text, &["ik_limits", k])));
        }
        Ok(RobotConfig {
            name: raw.name,
            urdf,
            frames,
            added_frames,
            half_sitting_deg: raw.half_sitting,
            ik_limits_deg: raw.ik_limits,
            feet: raw.feet,
            package_path: Vec::new(),
            source: text.to_string(),
        })
    }

    /// Reads a config file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<RobotConfig, ModelError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ModelError::Io { path: path.to_path_buf(), reason: e.to_string() })?;
        RobotConfig::from_toml_str(&text, path.parent()).map_err(|e| e.in_file(path))
    }

    /// Where the key at `path` is in the config text (for errors).
    fn place(&self, path: &[&str]) -> Option<crate::Place> {
        toml_place(&self.source, path)
    }

    /// Adds the config's own frames ([`RobotConfig::added_frames`]) to `model`. Errors name
    /// the key's line: an unknown link, or a name a link already has.
    pub fn add_frames(&self, model: &mut Model) -> Result<(), ModelError> {
        for (name, (key, o)) in &self.added_frames {
            let at = || self.place(&["frames", key]);
            let on = model.frame_id(&o.link).map_err(|_| {
                ModelError::Config(format!("frames.{key}: '{}' is not a link of the URDF", o.link))
                    .at(at())
            })?;
            model.add_frame(name, on, o.pose()).map_err(|_| {
                ModelError::Config(format!(
                    "frames.{key}: the URDF already has a link '{name}': name that link instead, \
                     or give the frame another name (`name = \"...\"`)"
                ))
                .at(at())
            })?;
        }
        Ok(())
    }

    /// Where frame `name` is on the URDF: its link and its pose in that link's frame
    /// (identity for a link). For worlds that know links only.
    pub fn frame_on_link(&self, name: &str) -> (String, Pose) {
        match self.added_frames.get(name) {
            Some((_, o)) => (o.link.clone(), o.pose()),
            None => (name.to_string(), Pose::identity()),
        }
    }

    /// Checks the config against a model (with [`RobotConfig::add_frames`] applied): frames
    /// exist, the base frame is the root, and the half-sitting joints exist and lie within
    /// their limits. Errors name the key's line.
    pub fn validate(&self, model: &Model) -> Result<(), ModelError> {
        let f = &self.frames;
        for (key, name) in [
            ("base", &f.base),
            ("waist", &f.waist),
            ("chest", &f.chest),
            ("head", &f.head),
            ("head_camera", &f.head_camera),
            ("left_sole", &f.left_sole),
            ("right_sole", &f.right_sole),
        ] {
            model.frame_id(name).map_err(|_| {
                ModelError::Config(format!("frame '{name}' is not a link of the URDF"))
                    .at(self.place(&["frames", key]))
            })?;
        }
        if model.frames()[model.frame_id(&f.base)?.0].body != 0 {
            return Err(ModelError::Config(format!(
                "base frame '{}' is not the URDF root '{}'",
                f.base,
                model.bodies()[0].name
            ))
            .at(self.place(&["frames", "base"])));
        }
        self.ik_limits(model)?;
        self.half_sitting_q(model).map(|_| ())
    }

    /// The `[ik_limits]` as `(joint index, lower, upper)` in radians, checked: each joint
    /// exists, its interval lies within the URDF limits and contains its half-sitting angle.
    pub fn ik_limits(&self, model: &Model) -> Result<Vec<(usize, f64, f64)>, ModelError> {
        let mut out = Vec::with_capacity(self.ik_limits_deg.len());
        for (name, lim) in &self.ik_limits_deg {
            let at = || self.place(&["ik_limits", name]);
            let i = model.joint_index(name).map_err(|_| {
                ModelError::Config(format!("ik_limits names unknown joint '{name}'")).at(at())
            })?;
            let l = model.joints()[i].limits;
            let lo = lim.lower.map_or(l.lower, f64::to_radians);
            let hi = lim.upper.map_or(l.upper, f64::to_radians);
            // A URDF limit written again in degrees may round just outside it: 1 nrad of slack.
            let outside = lo < l.lower - 1e-9 || hi > l.upper + 1e-9;
            let (lo, hi) = (lo.max(l.lower), hi.min(l.upper));
            if outside || lo >= hi {
                return Err(ModelError::Config(format!(
                    "ik_limits.{name} is empty or leaves the URDF limits [{:.1}°, {:.1}°]",
                    l.lower.to_degrees(),
                    l.upper.to_degrees()
                ))
                .at(at()));
            }
            let hs = self.half_sitting_deg.get(name).copied().unwrap_or(0.0).to_radians();
            if !(hs >= lo && hs <= hi) {
                return Err(ModelError::Config(format!(
                    "ik_limits.{name} does not contain the half-sitting angle"
                ))
                .at(at()));
            }
            out.push((i, lo, hi));
        }
        Ok(out)
    }

    /// Half-sitting joint positions (rad), in q order.
    pub fn half_sitting_q(&self, model: &Model) -> Result<Vec<f64>, ModelError> {
        let mut q = vec![0.0; model.nq()];
        for (name, deg) in &self.half_sitting_deg {
            let at = || self.place(&["half_sitting", name]);
            let i = model.joint_index(name).map_err(|_| {
                ModelError::Config(format!("half_sitting names unknown joint '{name}'")).at(at())
            })?;
            let v = deg.to_radians();
            let l = model.joints()[i].limits;
            if v < l.lower || v > l.upper {
                return Err(ModelError::Config(format!(
                    "half_sitting.{name} = {deg}° is outside the joint limits"
                ))
                .at(at()));
            }
            q[i] = v;
        }
        Ok(q)
    }

    /// The half-sitting configuration: joint positions and the base pose that puts the soles on
    /// the ground (z = 0) with their midpoint at the world origin, the base not rotated.
    pub fn half_sitting(&self, model: &Model) -> Result<(Pose, Vec<f64>), ModelError> {
        let q = self.half_sitting_q(model)?;
        let mut data = Data::new(model);
        model.forward_kinematics(&mut data, &Pose::identity(), &q)?;
        let (l, r) = self.sole_ids(model)?;
        let mid =
            (data.frame_pose(l).translation.vector + data.frame_pose(r).translation.vector) / 2.0;
        Ok((Pose::translation(-mid.x, -mid.y, -mid.z), q))
    }

    /// Frame ids of the left and right soles.
    pub fn sole_ids(&self, model: &Model) -> Result<(FrameId, FrameId), ModelError> {
        Ok((self.sole_id(model, Foot::Left)?, self.sole_id(model, Foot::Right)?))
    }

    /// Frame id of one sole.
    pub fn sole_id(&self, model: &Model, foot: Foot) -> Result<FrameId, ModelError> {
        model.frame_id(match foot {
            Foot::Left => &self.frames.left_sole,
            Foot::Right => &self.frames.right_sole,
        })
    }
}

/// A loaded robot: model, config and the URDF text they came from.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Kinematic and inertial model.
    pub model: Model,
    /// Controller-facing config, validated against the model.
    pub config: RobotConfig,
    /// The URDF text (for simulators and log viewers).
    pub urdf: String,
}

impl Robot {
    /// Loads a robot from its config file; the URDF path is taken from the config.
    pub fn load(config_path: impl AsRef<Path>) -> Result<Robot, ModelError> {
        let config = RobotConfig::from_file(&config_path)?;
        let urdf = std::fs::read_to_string(&config.urdf)
            .map_err(|e| ModelError::Io { path: config.urdf.clone(), reason: e.to_string() })?;
        let urdf_path = config.urdf.clone();
        Robot::from_files(&urdf, &urdf_path, config, config_path.as_ref())
    }

    /// Loads a robot from a URDF file and a config file (the config's own `urdf` entry is
    /// replaced by `urdf_path`).
    pub fn load_with_urdf(
        urdf_path: impl AsRef<Path>,
        config_path: impl AsRef<Path>,
    ) -> Result<Robot, ModelError> {
        let mut config = RobotConfig::from_file(&config_path)?;
        let path = urdf_path.as_ref();
        let urdf = std::fs::read_to_string(path)
            .map_err(|e| ModelError::Io { path: path.to_path_buf(), reason: e.to_string() })?;
        config.urdf = path.to_path_buf();
        Robot::from_files(&urdf, path, config, config_path.as_ref())
    }

    /// As [`Robot::from_parts`], errors named by the file they are in: the URDF's (parse
    /// errors with their line and column) or the config's (frames, limits).
    fn from_files(
        urdf: &str,
        urdf_path: &Path,
        config: RobotConfig,
        config_path: &Path,
    ) -> Result<Robot, ModelError> {
        let mut model = Model::from_urdf_str(urdf).map_err(|e| e.in_file(urdf_path))?;
        config.add_frames(&mut model).map_err(|e| e.in_file(config_path))?;
        config.validate(&model).map_err(|e| e.in_file(config_path))?;
        Ok(Robot { model, config, urdf: urdf.to_string() })
    }

    /// Builds a robot from URDF text and a parsed config.
    pub fn from_parts(urdf: &str, config: RobotConfig) -> Result<Robot, ModelError> {
        let mut model = Model::from_urdf_str(urdf)?;
        config.add_frames(&mut model)?;
        config.validate(&model)?;
        Ok(Robot { model, config, urdf: urdf.to_string() })
    }
}
