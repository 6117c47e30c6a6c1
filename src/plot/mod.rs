//! The paper's figures from a run log, as PNG and SVG (plotters).
//!
//! [`plot_log`] draws five figures for any run (the paper shows each for one scenario, named
//! in [`FIGURES`]):
//!
//! - `fig3a_yaw_filter`: yaw command as given and after the minimum-jerk filter (Fig. 3a);
//! - `fig3bc_top_view`: head ground projection, safe circles where steps were triggered, and
//!   the footprints, seen from above (Fig. 3b–c);
//! - `fig4b_yaw_angles`: yaw of head, chest, waist and both feet during the first steps
//!   (Fig. 4b);
//! - `fig5b_paths`: head and CoM ground paths (Fig. 5b);
//! - `fig6b_com_height`: CoM height over time (Fig. 6b).
//!
//! Text needs a TrueType font, located at run time: `HEADSTEER_FONT` if set, else DejaVu Sans
//! or Liberation Sans in the usual system folders (Debian: `apt-get install fonts-dejavu-core`).
//! The figures are built in `figures` from the log's series, and drawn by `chart`.

mod chart;
mod figures;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use stepper::Phase;
use wbik::{Data, Pose as WbikPose};
use zmp_preview::wrap_angle;

use crate::log::{LogError, LogFile};
use chart::draw;
use figures::{fig3a, fig3bc, fig4b, fig5b, fig6b};

/// The figures: file stem, title, the paper's scenario for it.
pub const FIGURES: [(&str, &str, &str); 5] = [
    ("fig3a_yaw_filter", "Yaw input and minimum-jerk output (Fig. 3a)", "turn-on-spot"),
    (
        "fig3bc_top_view",
        "Head projection, safe circle, first footprints (Fig. 3b-c)",
        "turn-on-spot",
    ),
    (
        "fig4b_yaw_angles",
        "Yaw of head, chest, waist and feet, first steps (Fig. 4b)",
        "turn-on-spot",
    ),
    ("fig5b_paths", "Head and CoM ground paths (Fig. 5b)", "find-hidden-object"),
    ("fig6b_com_height", "CoM height (Fig. 6b)", "look-under-table"),
];

/// Figure size (px; the SVG has the same size in user units).
const SIZE: (u32, u32) = (1200, 800);
const FONT: &str = "sans-serif";

/// Errors of drawing figures. One line each.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// The log could not be read.
    #[error(transparent)]
    Log(#[from] LogError),
    /// No usable font.
    #[error("{0}")]
    Font(String),
    /// The output folder could not be made.
    #[error("{path}: {reason}")]
    Io {
        /// The folder or file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// Drawing failed.
    #[error("drawing {figure}: {reason}")]
    Draw {
        /// The figure.
        figure: String,
        /// What went wrong.
        reason: String,
    },
}

/// Where fonts are looked for, in order, after `HEADSTEER_FONT`.
const FONT_CANDIDATES: [&str; 7] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
    "/Library/Fonts/Arial Unicode.ttf",
];

/// The font file the figures use.
pub fn font_path() -> Result<PathBuf, PlotError> {
    if let Some(p) = std::env::var_os("HEADSTEER_FONT") {
        let p = PathBuf::from(p);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(PlotError::Font(format!("HEADSTEER_FONT={} is not a file", p.display())))
        };
    }
    FONT_CANDIDATES.iter().map(PathBuf::from).find(|p| p.is_file()).ok_or_else(|| {
        PlotError::Font(
            "no TrueType font for the figures: install one (Debian: apt-get install \
             fonts-dejavu-core) or set HEADSTEER_FONT to a .ttf file"
                .into(),
        )
    })
}

/// Loads the font once per process.
fn ensure_font() -> Result<(), PlotError> {
    static FONT_STATE: OnceLock<Result<(), PlotError>> = OnceLock::new();
    FONT_STATE
        .get_or_init(|| {
            let path = font_path()?;
            let bytes = std::fs::read(&path).map_err(|e| PlotError::Io {
                path: path.display().to_string(),
                reason: e.to_string(),
            })?;
            // plotters keeps fonts for the whole process: leak the one copy on purpose.
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            register_font(FONT, FontStyle::Normal, bytes).map_err(|_| {
                PlotError::Font(format!("{} is not a usable TrueType font", path.display()))
            })
        })
        .clone()
}

/// The folder `headsteer plot` draws into without `--out`: `FILE.figures/` next to the log
/// (`runs/a.mcap` → `runs/a.figures`).
pub fn default_out(log: &Path) -> PathBuf {
    let stem = log.file_stem().map_or_else(|| "run".into(), |s| s.to_string_lossy().into_owned());
    log.with_file_name(format!("{stem}.figures"))
}

/// What [`plot_log`] did: the files written and the figures it skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct Plotted {
    /// The files written: PNG and SVG of each figure drawn.
    pub files: Vec<PathBuf>,
    /// The figures not drawn because their data is constant (a flat line means nothing, e.g.
    /// the yaw command of a run without yaw): file stem and why, in words.
    pub skipped: Vec<(&'static str, String)>,
}

/// Draws every figure of `log` into `out_dir` (created if needed).
pub fn plot_file(log: impl AsRef<Path>, out_dir: impl AsRef<Path>) -> Result<Plotted, PlotError> {
    plot_log(&LogFile::read(log)?, out_dir.as_ref())
}

/// Draws every figure of a log read back into `out_dir`, except those whose data is
/// constant ([`Plotted::skipped`]).
pub fn plot_log(log: &LogFile, out_dir: &Path) -> Result<Plotted, PlotError> {
    ensure_font()?;
    std::fs::create_dir_all(out_dir).map_err(|e| PlotError::Io {
        path: out_dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let data = RunData::new(log)?;
    let charts = [
        fig3a(&data, log),
        fig3bc(&data, log),
        fig4b(&data, log),
        fig5b(&data, log),
        fig6b(&data, log),
    ];
    let mut written = Vec::new();
    let mut skipped = Vec::new();
    for ((stem, _, _), chart) in FIGURES.iter().zip(&charts) {
        let chart = match chart {
            Ok(c) => c,
            Err(why) => {
                skipped.push((*stem, why.clone()));
                continue;
            }
        };
        let png = out_dir.join(format!("{stem}.png"));
        let svg = out_dir.join(format!("{stem}.svg"));
        let fail = |reason: String| PlotError::Draw { figure: stem.to_string(), reason };
        {
            let root = BitMapBackend::new(&png, SIZE).into_drawing_area();
            draw(&root, chart).map_err(fail)?;
            root.present().map_err(|e| fail(e.to_string()))?;
        }
        {
            let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
            draw(&root, chart).map_err(fail)?;
            root.present().map_err(|e| fail(e.to_string()))?;
        }
        written.push(png);
        written.push(svg);
    }
    Ok(Plotted { files: written, skipped })
}

/// The time series a figure needs, taken once from the log.
struct RunData {
    /// Time of each state (s).
    pub(super) t: Vec<f64>,
    pub(super) head: Vec<(f64, f64)>,
    pub(super) com: Vec<(f64, f64)>,
    pub(super) com_z: Vec<f64>,
    /// Unwrapped yaws (deg): head, chest, waist, left foot, right foot.
    pub(super) yaws: [Vec<f64>; 5],
    /// States at which a step was triggered (steering → stopping).
    pub(super) triggers: Vec<usize>,
    pub(super) sole: (f64, f64),
    pub(super) safe_radius: f64,
}

fn unwrap_deg(yaws: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    let mut acc = 0.0;
    let mut prev: Option<f64> = None;
    for y in yaws {
        acc = match prev {
            None => y,
            Some(p) => acc + wrap_angle(y - p),
        };
        prev = Some(y);
        out.push(acc.to_degrees());
    }
    out
}

impl RunData {
    fn new(log: &LogFile) -> Result<RunData, PlotError> {
        let robot = log.meta.robot()?;
        let stepping = stepper::StepperParams::from_toml_str(&robot.config.source)
            .map_err(|e| LogError::Controller(e.into()))?;
        let model = &robot.model;
        let chest = model
            .frame_id(&robot.config.frames.chest)
            .map_err(|e| LogError::Controller(e.into()))?;
        let mut fk = Data::new(model);
        let mut chest_yaw = Vec::with_capacity(log.states.len());
        for s in &log.states {
            let p = &s.base.position;
            let o = &s.base.orientation;
            let base = WbikPose::from_parts(
                nalgebra::Translation3::new(p.x, p.y, p.z),
                nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    o.w, o.x, o.y, o.z,
                )),
            );
            model
                .forward_kinematics(&mut fk, &base, &s.q)
                .map_err(|e| LogError::Controller(e.into()))?;
            let r = fk.frame_pose(chest).rotation * nalgebra::Vector3::x();
            chest_yaw.push(r.y.atan2(r.x));
        }
        let st = &log.states;
        let triggers = (1..st.len())
            .filter(|&k| {
                st[k].phase == Phase::Stopping.name() && st[k - 1].phase == Phase::Steering.name()
            })
            .collect();
        Ok(RunData {
            t: st.iter().map(|s| s.time).collect(),
            head: st.iter().map(|s| (s.head.position.x, s.head.position.y)).collect(),
            com: st.iter().map(|s| (s.com.x, s.com.y)).collect(),
            com_z: st.iter().map(|s| s.com.z).collect(),
            yaws: [
                unwrap_deg(st.iter().map(|s| s.head.yaw())),
                unwrap_deg(chest_yaw.into_iter()),
                unwrap_deg(st.iter().map(|s| s.base.yaw())),
                unwrap_deg(st.iter().map(|s| s.feet.left.yaw)),
                unwrap_deg(st.iter().map(|s| s.feet.right.yaw)),
            ],
            triggers,
            sole: (robot.config.feet.length, robot.config.feet.width),
            safe_radius: stepping.safe_radius,
        })
    }
}

/// Writes an RGB8 image (`width × height × 3` bytes, rows from the top, e.g. the head
/// camera's) as a PNG at `path`, each pixel drawn as a `scale × scale` square.
pub fn write_rgb_png(
    path: &Path,
    width: u32,
    height: u32,
    rgb: &[u8],
    scale: u32,
) -> Result<(), PlotError> {
    let fail = |reason: String| PlotError::Draw { figure: path.display().to_string(), reason };
    let scale = scale.max(1);
    if rgb.len() != width as usize * height as usize * 3 {
        return Err(fail(format!("{} bytes for a {width} × {height} RGB image", rgb.len())));
    }
    let root = BitMapBackend::new(path, (width * scale, height * scale)).into_drawing_area();
    for (i, p) in rgb.chunks_exact(3).enumerate() {
        let (u, v) = ((i as u32 % width) as i32, (i as u32 / width) as i32);
        let s = scale as i32;
        let c = RGBColor(p[0], p[1], p[2]);
        root.draw(&Rectangle::new([(u * s, v * s), (u * s + s, v * s + s)], c.filled()))
            .map_err(|e| fail(e.to_string()))?;
    }
    root.present().map_err(|e| fail(e.to_string()))
}
