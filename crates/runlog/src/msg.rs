//! The messages of a run log, as serde structs (JSON on the wire).
//!
//! Floats of the project's own channels are written as `f64` with serde_json's shortest
//! round-trip formatting, so a parsed value is bit-identical to the logged one; the visual
//! channels (`/tf`, `/scene`) use `f32`, which is plenty for a viewer and halves their size.

use serde::{Deserialize, Serialize};
use stepper::Phase;
use zmp_preview::{Foot, FootPose, Footstep, SupportPhase};

use controller::{Command, Observation, State};

/// A time stamp: seconds and nanoseconds (Foxglove's `time`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds, 0 to 999 999 999.
    pub nsec: u32,
}

impl Time {
    /// From nanoseconds.
    pub fn from_nanos(ns: u64) -> Time {
        Time { sec: (ns / 1_000_000_000) as u32, nsec: (ns % 1_000_000_000) as u32 }
    }

    /// In nanoseconds.
    pub fn nanos(&self) -> u64 {
        u64::from(self.sec) * 1_000_000_000 + u64::from(self.nsec)
    }
}

/// Log time of a simulated time (s): nanoseconds, rounded.
pub fn nanos(time_s: f64) -> u64 {
    if time_s.is_finite() && time_s > 0.0 { (time_s * 1e9).round() as u64 } else { 0 }
}

/// A 3D vector or point (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl From<&nalgebra::Vector3<f64>> for Vector3 {
    fn from(v: &nalgebra::Vector3<f64>) -> Self {
        Vector3 { x: v.x, y: v.y, z: v.z }
    }
}

/// A ground point (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vector2 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
}

impl From<&nalgebra::Vector2<f64>> for Vector2 {
    fn from(v: &nalgebra::Vector2<f64>) -> Self {
        Vector2 { x: v.x, y: v.y }
    }
}

/// A unit quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x (i).
    pub x: f64,
    /// y (j).
    pub y: f64,
    /// z (k).
    pub z: f64,
    /// w (real part).
    pub w: f64,
}

/// A pose (Foxglove's `Pose`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position (m).
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

impl From<&wbik::Pose> for Pose {
    fn from(p: &wbik::Pose) -> Self {
        let q = p.rotation.quaternion();
        Pose {
            position: Vector3::from(&p.translation.vector),
            orientation: Quaternion { x: q.i, y: q.j, z: q.k, w: q.w },
        }
    }
}

impl Pose {
    /// Yaw about world z of the pose's x axis (rad).
    pub fn yaw(&self) -> f64 {
        let Quaternion { x, y, z, w } = self.orientation;
        // x axis of the rotation matrix: (1 − 2(y² + z²), 2(xy + wz), 2(xz − wy)).
        let (ax, ay) = (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z));
        ay.atan2(ax)
    }
}

/// `/input/raw` and `/input/filtered`: `headsteer.Input`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputMsg {
    /// Simulated time.
    pub timestamp: Time,
    /// Control tick (1 is the first command).
    pub tick: u64,
    /// x, y, z, roll, pitch, yaw; `None` (JSON null) where the given value was not finite.
    pub axes: [Option<f64>; 6],
    /// Button flags.
    pub buttons: u32,
}

impl InputMsg {
    /// The message of a command.
    pub fn new(tick: u64, time_s: f64, axes: &[f64; 6], buttons: u32) -> InputMsg {
        InputMsg {
            timestamp: Time::from_nanos(nanos(time_s)),
            tick,
            axes: axes.map(|a| a.is_finite().then_some(a)),
            buttons,
        }
    }

    /// The command back (null axes become NaN, which the controller refuses like any
    /// non-finite value).
    pub fn command(&self) -> Command {
        Command { axes: self.axes.map(|a| a.unwrap_or(f64::NAN)), buttons: self.buttons }
    }
}

/// A sole pose on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootMsg {
    /// Sole centre (m).
    pub position: Vector3,
    /// Yaw (rad).
    pub yaw: f64,
}

impl From<&FootPose> for FootMsg {
    fn from(f: &FootPose) -> Self {
        FootMsg { position: Vector3::from(&f.position), yaw: f.yaw }
    }
}

/// Both soles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeetMsg {
    /// Left sole.
    pub left: FootMsg,
    /// Right sole.
    pub right: FootMsg,
}

/// `/controller/state`: `headsteer.ControllerState`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerStateMsg {
    /// Simulated time.
    pub timestamp: Time,
    /// Control tick (0 is the initial state).
    pub tick: u64,
    /// Simulated time (s), as the controller counts it.
    pub time: f64,
    /// `steering`, `stopping`, `straightening`, `stepping` or `recovering`.
    pub phase: String,
    /// `double`, `left` or `right`.
    pub support: String,
    /// Steps executed so far.
    pub steps: u64,
    /// Centre of mass (m).
    pub com: Vector3,
    /// ZMP (m).
    pub zmp: Vector2,
    /// Base (waist) pose.
    pub base: Pose,
    /// Head pose.
    pub head: Pose,
    /// Head target pose.
    pub head_target: Pose,
    /// Sole poses.
    pub feet: FeetMsg,
    /// Support polygon vertices (m).
    pub support_polygon: Vec<Vector2>,
    /// Joint positions (rad), model order.
    pub q: Vec<f64>,
    /// Whether this tick's command was refused.
    pub refused: bool,
    /// Commands refused so far.
    pub refused_total: u64,
    /// Failed ticks so far.
    pub failures: u64,
}

/// The log name of a phase ([`Phase::name`]).
pub fn phase_name(p: Phase) -> &'static str {
    p.name()
}

impl ControllerStateMsg {
    /// The message of a state.
    pub fn new(tick: u64, s: &State) -> ControllerStateMsg {
        ControllerStateMsg {
            timestamp: Time::from_nanos(nanos(s.time)),
            tick,
            time: s.time,
            phase: phase_name(s.phase).to_string(),
            support: match s.support {
                SupportPhase::DoubleSupport => "double",
                SupportPhase::SingleSupport { support } => support.name(),
            }
            .to_string(),
            steps: s.steps as u64,
            com: Vector3::from(&s.com),
            zmp: Vector2::from(&s.zmp),
            base: Pose::from(&s.base),
            head: Pose::from(&s.head),
            head_target: Pose::from(&s.head_target),
            feet: FeetMsg {
                left: FootMsg::from(&s.feet.left),
                right: FootMsg::from(&s.feet.right),
            },
            support_polygon: s.support_polygon.vertices().iter().map(Vector2::from).collect(),
            q: s.q.clone(),
            refused: s.refused,
            refused_total: s.refused_total,
            failures: s.failures,
        }
    }
}

/// One footstep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootstepMsg {
    /// `left` or `right`: the swing foot.
    pub foot: FootName,
    /// Landing sole centre (m).
    pub position: Vector3,
    /// Landing yaw (rad).
    pub yaw: f64,
}

/// A foot, as the log names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FootName {
    /// The left foot.
    Left,
    /// The right foot.
    Right,
}

impl From<Foot> for FootName {
    fn from(f: Foot) -> Self {
        match f {
            Foot::Left => FootName::Left,
            Foot::Right => FootName::Right,
        }
    }
}

impl From<&Footstep> for FootstepMsg {
    fn from(f: &Footstep) -> Self {
        FootstepMsg { foot: f.foot.into(), position: Vector3::from(&f.position), yaw: f.yaw }
    }
}

/// `/controller/footsteps`: `headsteer.Footsteps` (written at the start and on every change).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FootstepsMsg {
    /// Simulated time.
    pub timestamp: Time,
    /// Control tick.
    pub tick: u64,
    /// Every footstep planned so far.
    pub planned: Vec<FootstepMsg>,
    /// How many of them have touched down.
    pub executed: u64,
}

/// Foxglove log levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Level {
    /// Informational.
    Info = 2,
    /// Something the user should know (a refused command).
    Warning = 3,
    /// A failed tick.
    Error = 4,
}

/// `/log`: `foxglove.Log`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogMsg {
    /// Simulated time.
    pub timestamp: Time,
    /// Level (2 info, 3 warning, 4 error).
    pub level: u8,
    /// The text.
    pub message: String,
    /// Who says it (`controller`).
    pub name: String,
    /// Source file (empty).
    pub file: String,
    /// Source line (0).
    pub line: u32,
}

/// `/robot_description`: `std_msgs/String`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StringMsg {
    /// The URDF text.
    pub data: String,
}

/// Contact of one sole, as measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactMsg {
    /// Which foot.
    pub foot: FootName,
    /// Total contact force on the sole (N, world frame).
    pub force: Vector3,
    /// Centre of pressure (m); `None` without contact.
    pub cop: Option<Vector2>,
}

/// `/sim/measured`: `headsteer.SimMeasured`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimMeasuredMsg {
    /// Simulated time.
    pub timestamp: Time,
    /// Control tick.
    pub tick: u64,
    /// Measured joint positions (rad), model order.
    pub q: Vec<f64>,
    /// Measured base pose.
    pub base: Pose,
    /// Left, then right.
    pub feet: [ContactMsg; 2],
    /// Combined centre of pressure (m).
    pub cop: Option<Vector2>,
    /// Whether the robot has fallen.
    pub fell: bool,
}

impl SimMeasuredMsg {
    /// The message of what was measured (`o`), at tick `tick` and simulated time `t_ns` (ns).
    pub fn new(tick: u64, t_ns: u64, o: &Observation) -> SimMeasuredMsg {
        let contact = |foot: Foot| ContactMsg {
            foot: foot.into(),
            force: Vector3::from(&o.force[foot]),
            cop: o.cop_feet[foot].as_ref().map(Vector2::from),
        };
        SimMeasuredMsg {
            timestamp: Time::from_nanos(t_ns),
            tick,
            q: o.q.clone(),
            base: Pose::from(&o.base),
            feet: Foot::ALL.map(contact),
            cop: o.cop.as_ref().map(Vector2::from),
            fell: o.fell(),
        }
    }
}

// Visual channels: write-only, borrowed, f32.

/// Foxglove `Vector3`/`Point3` in f32.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct V3 {
    pub x: f32,
    pub y: f32,
    pub z: f32,
}

impl V3 {
    pub fn new(x: f64, y: f64, z: f64) -> V3 {
        V3 { x: x as f32, y: y as f32, z: z as f32 }
    }
}

#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct Q4 {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub w: f32,
}

impl Q4 {
    pub const IDENTITY: Q4 = Q4 { x: 0.0, y: 0.0, z: 0.0, w: 1.0 };

    pub fn of(r: &nalgebra::UnitQuaternion<f64>) -> Q4 {
        let q = r.quaternion();
        Q4 { x: q.i as f32, y: q.j as f32, z: q.k as f32, w: q.w as f32 }
    }
}

#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct FxPose {
    pub position: V3,
    pub orientation: Q4,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct Color {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

impl Color {
    pub const fn rgba(r: f32, g: f32, b: f32, a: f32) -> Color {
        Color { r, g, b, a }
    }
}

#[derive(Debug, Serialize)]
pub(crate) struct FrameTransform<'a> {
    pub timestamp: Time,
    pub parent_frame_id: &'a str,
    pub child_frame_id: &'a str,
    pub translation: V3,
    pub rotation: Q4,
}

#[derive(Debug, Serialize)]
pub(crate) struct FrameTransforms<'a> {
    pub transforms: &'a [FrameTransform<'a>],
}

/// A Foxglove sphere or cube primitive (the two have the same fields).
#[derive(Debug, Serialize)]
pub(crate) struct Primitive {
    pub pose: FxPose,
    pub size: V3,
    pub color: Color,
}

#[derive(Debug, Serialize)]
pub(crate) struct Line<'a> {
    #[serde(rename = "type")]
    pub kind: u8,
    pub pose: FxPose,
    pub thickness: f32,
    pub scale_invariant: bool,
    pub points: &'a [V3],
    pub color: Color,
    pub colors: [Color; 0],
    pub indices: &'a [u32],
}

/// `foxglove.TriangleListPrimitive`.
#[derive(Debug, Serialize)]
pub(crate) struct Triangles {
    pub pose: FxPose,
    pub points: Vec<V3>,
    pub color: Color,
    pub colors: [Color; 0],
    pub indices: Vec<u32>,
}

#[derive(Debug, Serialize)]
pub(crate) struct Duration {
    pub sec: i32,
    pub nsec: u32,
}

#[derive(Debug, Serialize)]
pub(crate) struct Entity<'a> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    pub id: &'a str,
    pub lifetime: Duration,
    pub frame_locked: bool,
    pub metadata: [(); 0],
    pub arrows: [(); 0],
    pub cubes: &'a [Primitive],
    pub spheres: &'a [Primitive],
    pub cylinders: [(); 0],
    pub lines: &'a [Line<'a>],
    pub triangles: &'a [Triangles],
    pub texts: [(); 0],
    pub models: [(); 0],
}

#[derive(Debug, Serialize)]
pub(crate) struct SceneUpdate<'a> {
    pub deletions: [(); 0],
    pub entities: &'a [Entity<'a>],
}

/// `foxglove.RawImage` (JSON: `data` in base64).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RawImageMsg {
    /// Time of the image.
    pub timestamp: Time,
    /// The optical frame.
    pub frame_id: String,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `rgb8`.
    pub encoding: String,
    /// Bytes a row.
    pub step: u32,
    /// The pixels, base64 (RFC 4648, with padding).
    pub data: String,
}

impl RawImageMsg {
    /// The message of `image`, stamped `ts`.
    pub fn of(image: &controller::CameraImage, ts: Time) -> RawImageMsg {
        let mut data = String::new();
        base64_into(&image.rgb, &mut data);
        RawImageMsg {
            timestamp: ts,
            frame_id: image.frame.clone(),
            width: image.width,
            height: image.height,
            encoding: "rgb8".into(),
            step: 3 * image.width,
            data,
        }
    }
}

/// `foxglove.CameraCalibration` of a distortion-free pinhole.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraCalibrationMsg {
    /// Time of the image it goes with.
    pub timestamp: Time,
    /// The optical frame.
    pub frame_id: String,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `plumb_bob` (with all coefficients 0: no distortion).
    pub distortion_model: String,
    /// Distortion coefficients (k1, k2, p1, p2, k3), all 0.
    #[serde(rename = "D")]
    pub d: Vec<f64>,
    /// Camera matrix, row-major 3 × 3.
    #[serde(rename = "K")]
    pub k: [f64; 9],
    /// Rectification, the identity.
    #[serde(rename = "R")]
    pub r: [f64; 9],
    /// Projection, row-major 3 × 4: [K | 0].
    #[serde(rename = "P")]
    pub p: [f64; 12],
}

impl CameraCalibrationMsg {
    /// The calibration of `image`, stamped `ts`.
    pub fn of(image: &controller::CameraImage, ts: Time) -> CameraCalibrationMsg {
        let k = image.k;
        CameraCalibrationMsg {
            timestamp: ts,
            frame_id: image.frame.clone(),
            width: image.width,
            height: image.height,
            distortion_model: "plumb_bob".into(),
            d: vec![0.0; 5],
            k,
            r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            p: [k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0],
        }
    }
}

const BASE64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 (RFC 4648 §4, `=` padding) of `bytes`, appended to `out`.
pub fn base64_into(bytes: &[u8], out: &mut String) {
    out.reserve(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(BASE64[((n >> (18 - 6 * i)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
}

/// Decodes standard base64 (with or without padding); `None` on a character outside the
/// alphabet or a bad length.
pub fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let s = text.trim_end_matches('=').as_bytes();
    if s.len() % 4 == 1 {
        return None;
    }
    let value = |c: u8| BASE64.iter().position(|&x| x == c).map(|p| p as u32);
    let mut out = Vec::with_capacity(s.len() * 3 / 4);
    for chunk in s.chunks(4) {
        let mut n = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            n |= value(c)? << (18 - 6 * i);
        }
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..chunk.len() - 1]);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_test_vectors() {
        // RFC 4648 §10.
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            let mut s = String::new();
            base64_into(plain.as_bytes(), &mut s);
            assert_eq!(s, coded);
            assert_eq!(base64_decode(coded).unwrap(), plain.as_bytes());
        }
        let all: Vec<u8> = (0..=255).collect();
        let mut s = String::new();
        base64_into(&all, &mut s);
        assert_eq!(base64_decode(&s).unwrap(), all);
        assert!(base64_decode("Zm9v!").is_none());
        assert!(base64_decode("Z").is_none());
    }
}
