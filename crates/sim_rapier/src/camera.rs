//! The head camera's image: a pinhole camera rendered by one Rapier ray cast per pixel
//! against the world's colliders (robot links, props, ground), flat-shaded by the hit
//! normal and the collider's colour.
//!
//! Pinhole model (the one `foxglove.CameraCalibration` carries): pixel `(u, v)` (column,
//! row from the top-left; its centre at `(u + ½, v + ½)`) sees along the optical-frame
//! direction `((u + ½ − cx)/fx, (v + ½ − cy)/fy, 1)` (x right, y down, z forward), with
//! `cx = width/2`, `cy = height/2`, `fx = cx / tan(fov_x/2)`, `fy = cy / tan(fov_y/2)`.
//! The camera pose given to [`crate::World::render`] is in the project's camera convention
//! (x forward, y left, z up, as [`crate::World::is_visible`] and [`crate::look_at`]).
//!
//! Deterministic: rays are cast one after another in row order, on the calling thread,
//! with Rapier's `enhanced-determinism`: the same world and pose give bit-identical images.

use crate::error::SimError;
use crate::scene::PropKind;

/// An RGB colour, 8 bits a channel.
pub type Rgb = [u8; 3];

/// Colour of the sky (rays that hit nothing within range).
pub const SKY: Rgb = [150, 190, 230];
/// Base colours of the ground's 1 m checkerboard squares.
pub const GROUND: [Rgb; 2] = [[120, 120, 112], [150, 150, 140]];
/// Base colour of the robot's links.
pub const ROBOT: Rgb = [190, 190, 200];
/// Fraction of a colour that a face turned away from the light still shows.
pub const AMBIENT: f64 = 0.35;
/// Direction towards the light (world frame, unit): from above, ahead and to the left.
pub const LIGHT: [f64; 3] = [0.3, 0.4, 0.866_025_403_784_438_6];

/// Base colour of each kind of prop. The target's magenta is used by nothing else, so the
/// object can be found in an image by colour ([`is_target_colour`]).
pub fn prop_colour(kind: PropKind) -> Rgb {
    match kind {
        PropKind::Screen => [70, 140, 120],
        PropKind::Table => [150, 105, 60],
        PropKind::Target => [230, 40, 200],
        PropKind::Obstacle => [100, 100, 130],
    }
}

/// Whether a rendered pixel shows a [`PropKind::Target`] prop: its green is less than a
/// third of its red and of its blue (true of the target's magenta at any shading, of no
/// other colour of the palette).
pub fn is_target_colour(c: Rgb) -> bool {
    let g = 3 * u32::from(c[1]);
    g < u32::from(c[0]) && g < u32::from(c[2])
}

/// `base` lit by a face of unit normal `normal` (world frame): ambient plus Lambert.
pub fn shade(base: Rgb, normal: [f64; 3]) -> Rgb {
    let lambert = (normal[0] * LIGHT[0] + normal[1] * LIGHT[1] + normal[2] * LIGHT[2]).max(0.0);
    let s = AMBIENT + (1.0 - AMBIENT) * lambert.min(1.0);
    base.map(|c| (f64::from(c) * s).round().clamp(0.0, 255.0) as u8)
}

/// The camera's resolution, fields of view and range. Defaults: 160 × 120 pixels, 60° × 45°
/// (the head camera of [`crate::World::is_visible`]'s users), 6 m.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraSettings {
    /// Image width, pixels (1 to 4096).
    pub width: u32,
    /// Image height, pixels (1 to 4096).
    pub height: u32,
    /// Full horizontal opening angle, rad, in (0, π).
    pub fov_x: f64,
    /// Full vertical opening angle, rad, in (0, π).
    pub fov_y: f64,
    /// Farthest distance a ray sees, m; beyond it is sky.
    pub range: f64,
}

impl Default for CameraSettings {
    fn default() -> CameraSettings {
        CameraSettings {
            width: 160,
            height: 120,
            fov_x: 60f64.to_radians(),
            fov_y: 45f64.to_radians(),
            range: 6.0,
        }
    }
}

/// Largest width or height accepted, pixels.
pub const MAX_SIDE: u32 = 4096;

impl CameraSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> CameraSettingsBuilder {
        CameraSettingsBuilder { settings: CameraSettings::default() }
    }

    /// Checks sizes (1 to [`MAX_SIDE`]), fields of view (in (0, π)) and range (finite,
    /// positive).
    pub fn validate(&self) -> Result<(), SimError> {
        let angle_ok = |a: f64| a > 0.0 && a < std::f64::consts::PI;
        let side_ok = |s: u32| (1..=MAX_SIDE).contains(&s);
        if !side_ok(self.width) || !side_ok(self.height) {
            return Err(SimError::Settings(format!(
                "camera image must be 1 to {MAX_SIDE} pixels a side, got {} × {}",
                self.width, self.height
            )));
        }
        if !angle_ok(self.fov_x) || !angle_ok(self.fov_y) {
            return Err(SimError::Settings(format!(
                "camera fields of view must be in (0, π) rad, got {} × {}",
                self.fov_x, self.fov_y
            )));
        }
        if !(self.range > 0.0 && self.range.is_finite()) {
            return Err(SimError::Settings(format!(
                "camera range must be finite and positive, got {} m",
                self.range
            )));
        }
        Ok(())
    }

    /// The pinhole intrinsics `(fx, fy, cx, cy)`, pixels (see the module docs).
    pub fn intrinsics(&self) -> (f64, f64, f64, f64) {
        let cx = f64::from(self.width) / 2.0;
        let cy = f64::from(self.height) / 2.0;
        (cx / (self.fov_x / 2.0).tan(), cy / (self.fov_y / 2.0).tan(), cx, cy)
    }

    /// Row-major 3 × 3 camera matrix K = [fx 0 cx; 0 fy cy; 0 0 1].
    pub fn k(&self) -> [f64; 9] {
        let (fx, fy, cx, cy) = self.intrinsics();
        [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
    }
}

/// Builder of [`CameraSettings`]; [`CameraSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct CameraSettingsBuilder {
    settings: CameraSettings,
}

impl CameraSettingsBuilder {
    /// Image size, pixels.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.settings.width = width;
        self.settings.height = height;
        self
    }
    /// Full opening angles, rad.
    pub fn fov(mut self, fov_x: f64, fov_y: f64) -> Self {
        self.settings.fov_x = fov_x;
        self.settings.fov_y = fov_y;
        self
    }
    /// Farthest distance seen, m.
    pub fn range(mut self, range: f64) -> Self {
        self.settings.range = range;
        self
    }
    /// The validated settings.
    pub fn build(self) -> Result<CameraSettings, SimError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// A rendered image: RGB8, rows from the top, 3 bytes a pixel, no padding; and each pixel's
/// distance along its ray to what it sees (m, `f32::INFINITY` for sky).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Image {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `width × height × 3` bytes, row-major from the top-left, R, G, B.
    pub rgb: Vec<u8>,
    /// `width × height` distances, m (`INFINITY`: nothing within range).
    pub depth: Vec<f32>,
}

impl Image {
    /// An empty image (render into it; it is resized to the settings on the first render
    /// and not reallocated after).
    pub fn new() -> Image {
        Image::default()
    }

    /// The colour of pixel `(u, v)` (column, row); `None` outside the image.
    pub fn pixel(&self, u: u32, v: u32) -> Option<Rgb> {
        if u >= self.width || v >= self.height {
            return None;
        }
        let i = 3 * (v as usize * self.width as usize + u as usize);
        Some([self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]])
    }

    /// The distance seen by pixel `(u, v)`, m; `None` outside the image.
    pub fn depth_at(&self, u: u32, v: u32) -> Option<f32> {
        if u >= self.width || v >= self.height {
            return None;
        }
        Some(self.depth[v as usize * self.width as usize + u as usize])
    }

    /// Row length, bytes (`3 × width`).
    pub fn step(&self) -> u32 {
        3 * self.width
    }

    pub(crate) fn resize(&mut self, width: u32, height: u32) {
        let n = width as usize * height as usize;
        self.width = width;
        self.height = height;
        self.rgb.resize(3 * n, 0);
        self.depth.resize(n, f32::INFINITY);
    }
}
