//! The mouse config: which device axis drives which head axis, with what sign, scale and dead
//! zone. A TOML file; every entry is optional, the defaults are documented here and in
//! `docs/live.md`.
//!
//! ```toml
//! rate_hz = 100.0                  # publish rate (20 to 1000 Hz)
//!
//! [spacenavd]
//! socket = "/var/run/spnav.sock"
//! full_scale = 350.0               # device counts at full deflection (all axes)
//! dead_zone = 0.1                  # fraction of full scale that reads as zero (all axes)
//! x = { source = "tz", sign = 1 }  # per head axis: source, sign, gain, full_scale, dead_zone
//!
//! [evdev]
//! device = "/dev/input/event5"
//! rel_hold_ms = 60.0               # EV_REL axes not reported for this long read zero
//! yaw = { source = "rz", sign = -1, gain = 0.5 }
//! ```
//!
//! Head axes: `x` forward, `y` left, `z` up, `roll`, `pitch` (nose down), `yaw` (to the left).
//! Device axes: `tx ty tz rx ry rz` (translations, then rotations), or `none`.
//!
//! Default maps. spacenavd reports x right, y up, z away from the user (rotations about
//! those): `x ← tz`, `y ← −tx`, `z ← ty`, `roll ← rz`, `pitch ← −rx`, `yaw ← ry`. An evdev
//! node reports the device's own frame, x right, y towards the user, z down: `x ← −ty`,
//! `y ← −tx`, `z ← −tz`, `roll ← −ry`, `pitch ← −rx`, `yaw ← −rz`. Flip a `sign` where an axis
//! feels reversed on your device.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::live::LiveError;

/// A device axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeviceAxis {
    /// Translation x.
    Tx,
    /// Translation y.
    Ty,
    /// Translation z.
    Tz,
    /// Rotation about x.
    Rx,
    /// Rotation about y.
    Ry,
    /// Rotation about z.
    Rz,
    /// Nothing: the head axis stays zero.
    None,
}

impl DeviceAxis {
    /// Index into the device's six values, `None` for [`DeviceAxis::None`].
    pub fn index(self) -> Option<usize> {
        match self {
            DeviceAxis::Tx => Some(0),
            DeviceAxis::Ty => Some(1),
            DeviceAxis::Tz => Some(2),
            DeviceAxis::Rx => Some(3),
            DeviceAxis::Ry => Some(4),
            DeviceAxis::Rz => Some(5),
            DeviceAxis::None => None,
        }
    }

    fn parse(s: &str) -> Option<DeviceAxis> {
        Some(match s {
            "tx" => DeviceAxis::Tx,
            "ty" => DeviceAxis::Ty,
            "tz" => DeviceAxis::Tz,
            "rx" => DeviceAxis::Rx,
            "ry" => DeviceAxis::Ry,
            "rz" => DeviceAxis::Rz,
            "none" => DeviceAxis::None,
            _ => return None,
        })
    }
}

/// How one head axis is made from the device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisMap {
    /// The device axis read.
    pub source: DeviceAxis,
    /// +1 or −1.
    pub sign: f64,
    /// Multiplies the shaped value (then clamped to [−1, 1]); default 1.
    pub gain: f64,
    /// Device counts at full deflection; default 350 (3Dconnexion devices report ±350).
    pub full_scale: f64,
    /// Fraction of full scale that reads as zero; default 0.1. Outside it the value rises
    /// linearly from 0 to 1 at full scale (no jump at the edge).
    pub dead_zone: f64,
}

impl AxisMap {
    /// `raw` device counts to the head axis, in [−1, 1].
    pub fn apply(&self, raw: f64) -> f64 {
        let v = raw / self.full_scale;
        if !v.is_finite() {
            return 0.0;
        }
        let a = v.abs();
        if a <= self.dead_zone {
            return 0.0;
        }
        let shaped = (a - self.dead_zone) / (1.0 - self.dead_zone);
        (self.sign * self.gain * shaped.copysign(v)).clamp(-1.0, 1.0)
    }
}

/// The six head axes' maps, in [`crate::AXES`] order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mapping {
    /// x, y, z, roll, pitch, yaw.
    pub axes: [AxisMap; 6],
}

impl Mapping {
    fn from_signed(map: [(DeviceAxis, f64); 6]) -> Mapping {
        Mapping {
            axes: map.map(|(source, sign)| AxisMap {
                source,
                sign,
                gain: 1.0,
                full_scale: DEFAULT_FULL_SCALE,
                dead_zone: DEFAULT_DEAD_ZONE,
            }),
        }
    }

    /// The default map for spacenavd's frame (x right, y up, z away from the user).
    pub fn spacenavd() -> Mapping {
        use DeviceAxis::*;
        Mapping::from_signed([(Tz, 1.0), (Tx, -1.0), (Ty, 1.0), (Rz, 1.0), (Rx, -1.0), (Ry, 1.0)])
    }

    /// The default map for an evdev node (the device's frame: x right, y towards the user,
    /// z down).
    pub fn evdev() -> Mapping {
        use DeviceAxis::*;
        Mapping::from_signed([
            (Ty, -1.0),
            (Tx, -1.0),
            (Tz, -1.0),
            (Ry, -1.0),
            (Rx, -1.0),
            (Rz, -1.0),
        ])
    }

    /// The head axes from the device's six values.
    pub fn apply(&self, raw: &[i32; 6]) -> [f64; 6] {
        self.axes.map(|m| m.source.index().map_or(0.0, |i| m.apply(f64::from(raw[i]))))
    }
}

/// Default device counts at full deflection.
pub const DEFAULT_FULL_SCALE: f64 = 350.0;
/// Default dead zone (fraction of full scale).
pub const DEFAULT_DEAD_ZONE: f64 = 0.1;
/// Default publish rate, Hz.
pub const DEFAULT_RATE_HZ: f64 = 100.0;
/// spacenavd's socket.
pub const SPNAV_SOCKET: &str = "/var/run/spnav.sock";
/// Default hold of an EV_REL axis, ms.
pub const DEFAULT_REL_HOLD_MS: f64 = 60.0;

/// The resolved mouse config.
#[derive(Debug, Clone, PartialEq)]
pub struct MouseConfig {
    /// Publish rate, Hz.
    pub rate_hz: f64,
    /// spacenavd's socket.
    pub spacenavd_socket: PathBuf,
    /// Axis map for spacenavd.
    pub spacenavd: Mapping,
    /// The evdev node, if the config names one.
    pub evdev_device: Option<PathBuf>,
    /// Axis map for evdev.
    pub evdev: Mapping,
    /// How long an EV_REL axis holds its last value, ms.
    pub rel_hold_ms: f64,
}

impl Default for MouseConfig {
    fn default() -> MouseConfig {
        MouseConfig {
            rate_hz: DEFAULT_RATE_HZ,
            spacenavd_socket: PathBuf::from(SPNAV_SOCKET),
            spacenavd: Mapping::spacenavd(),
            evdev_device: None,
            evdev: Mapping::evdev(),
            rel_hold_ms: DEFAULT_REL_HOLD_MS,
        }
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileAxis {
    source: Option<String>,
    sign: Option<f64>,
    gain: Option<f64>,
    full_scale: Option<f64>,
    dead_zone: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSource {
    socket: Option<PathBuf>,
    device: Option<PathBuf>,
    full_scale: Option<f64>,
    dead_zone: Option<f64>,
    rel_hold_ms: Option<f64>,
    x: Option<FileAxis>,
    y: Option<FileAxis>,
    z: Option<FileAxis>,
    roll: Option<FileAxis>,
    pitch: Option<FileAxis>,
    yaw: Option<FileAxis>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileConfig {
    rate_hz: Option<f64>,
    spacenavd: Option<FileSource>,
    evdev: Option<FileSource>,
}

fn bad(msg: String) -> LiveError {
    LiveError::Settings(format!("mouse config: {msg}"))
}

fn resolve(section: &str, mut map: Mapping, src: &FileSource) -> Result<Mapping, LiveError> {
    let axes = [&src.x, &src.y, &src.z, &src.roll, &src.pitch, &src.yaw];
    for (k, (name, entry)) in crate::AXES.iter().zip(axes).enumerate() {
        let m = &mut map.axes[k];
        if let Some(fs) = src.full_scale {
            m.full_scale = fs;
        }
        if let Some(dz) = src.dead_zone {
            m.dead_zone = dz;
        }
        if let Some(e) = entry {
            if let Some(s) = &e.source {
                m.source = DeviceAxis::parse(s).ok_or_else(|| {
                    bad(format!(
                        "[{section}] {name}.source = \"{s}\": expected tx, ty, tz, rx, ry, rz or none"
                    ))
                })?;
            }
            if let Some(v) = e.sign {
                m.sign = v;
            }
            if let Some(v) = e.gain {
                m.gain = v;
            }
            if let Some(v) = e.full_scale {
                m.full_scale = v;
            }
            if let Some(v) = e.dead_zone {
                m.dead_zone = v;
            }
        }
        if m.sign != 1.0 && m.sign != -1.0 {
            return Err(bad(format!("[{section}] {name}.sign = {}: expected 1 or -1", m.sign)));
        }
        if !(m.gain.is_finite() && (0.0..=100.0).contains(&m.gain)) {
            return Err(bad(format!("[{section}] {name}.gain = {}: expected 0 to 100", m.gain)));
        }
        if !(m.full_scale.is_finite() && m.full_scale > 0.0) {
            return Err(bad(format!(
                "[{section}] {name}.full_scale = {}: expected a positive number",
                m.full_scale
            )));
        }
        if !(m.dead_zone.is_finite() && (0.0..1.0).contains(&m.dead_zone)) {
            return Err(bad(format!(
                "[{section}] {name}.dead_zone = {}: expected 0 <= dead_zone < 1",
                m.dead_zone
            )));
        }
    }
    Ok(map)
}

impl MouseConfig {
    /// Parses a config text (see the module documentation).
    pub fn from_toml_str(text: &str) -> Result<MouseConfig, LiveError> {
        let file: FileConfig =
            toml::from_str(text).map_err(|e| bad(wbik::toml_message(&e, text)))?;
        let mut c = MouseConfig::default();
        if let Some(r) = file.rate_hz {
            if !(r.is_finite() && (20.0..=1000.0).contains(&r)) {
                return Err(bad(format!("rate_hz = {r}: expected 20 to 1000")));
            }
            c.rate_hz = r;
        }
        let empty = FileSource::default();
        let s = file.spacenavd.as_ref().unwrap_or(&empty);
        let e = file.evdev.as_ref().unwrap_or(&empty);
        // The two sections share one shape; refuse the keys of the other one.
        for (section, key, given) in [
            ("spacenavd", "device", s.device.is_some()),
            ("spacenavd", "rel_hold_ms", s.rel_hold_ms.is_some()),
            ("evdev", "socket", e.socket.is_some()),
        ] {
            if given {
                return Err(bad(format!("[{section}] has no `{key}`")));
            }
        }
        if let Some(p) = &s.socket {
            c.spacenavd_socket = p.clone();
        }
        c.spacenavd = resolve("spacenavd", c.spacenavd, s)?;
        c.evdev_device = e.device.clone();
        if let Some(h) = e.rel_hold_ms {
            if !(h.is_finite() && (1.0..=1000.0).contains(&h)) {
                return Err(bad(format!("[evdev] rel_hold_ms = {h}: expected 1 to 1000")));
            }
            c.rel_hold_ms = h;
        }
        c.evdev = resolve("evdev", c.evdev, e)?;
        Ok(c)
    }

    /// Reads a config file.
    pub fn load(path: &Path) -> Result<MouseConfig, LiveError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| bad(format!("{}: {e}", path.display())))?;
        MouseConfig::from_toml_str(&text).map_err(|e| match e {
            LiveError::Settings(m) => LiveError::Settings(format!("{}: {m}", path.display())),
            e => e,
        })
    }
}
