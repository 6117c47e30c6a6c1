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

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use wbik::{Data, Pose as WbikPose};
use zmp_preview::{FootPose, wrap_angle};

use crate::log::{FootstepsMsg, LogError, LogFile};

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

#[derive(Clone, Copy, PartialEq)]
enum Stroke {
    Solid,
    Dashed,
    Dots,
}

/// One legend entry: one or more polylines (or dots) in one style.
struct Series {
    label: String,
    color: RGBColor,
    width: u32,
    stroke: Stroke,
    paths: Vec<Vec<(f64, f64)>>,
}

impl Series {
    fn line(label: &str, color: RGBColor, points: Vec<(f64, f64)>) -> Series {
        Series { label: label.into(), color, width: 3, stroke: Stroke::Solid, paths: vec![points] }
    }

    fn stroke(mut self, stroke: Stroke, width: u32) -> Series {
        self.stroke = stroke;
        self.width = width;
        self
    }
}

/// A figure: title, axes, series; `equal` keeps 1 m = 1 m on both axes (top views).
struct Chart {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    equal: bool,
    legend: SeriesLabelPosition,
}

const C_BLUE: RGBColor = RGBColor(31, 119, 180);
const C_ORANGE: RGBColor = RGBColor(255, 127, 14);
const C_GREEN: RGBColor = RGBColor(44, 160, 44);
const C_RED: RGBColor = RGBColor(214, 39, 40);
const C_PURPLE: RGBColor = RGBColor(148, 103, 189);
const C_BROWN: RGBColor = RGBColor(140, 86, 75);
const C_GREY: RGBColor = RGBColor(110, 110, 110);
const C_LIGHT: RGBColor = RGBColor(175, 175, 175);

/// Draws every figure of `log` into `out_dir` (created if needed); returns the files written.
pub fn plot_file(
    log: impl AsRef<Path>,
    out_dir: impl AsRef<Path>,
) -> Result<Vec<PathBuf>, PlotError> {
    plot_log(&LogFile::read(log)?, out_dir.as_ref())
}

/// Draws every figure of a log read back into `out_dir`; returns the files written (PNG and SVG
/// of each figure).
pub fn plot_log(log: &LogFile, out_dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    ensure_font()?;
    std::fs::create_dir_all(out_dir).map_err(|e| PlotError::Io {
        path: out_dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let data = RunData::new(log)?;
    let charts = [
        fig3a(&data, log),
        fig3bc(&data, log),
        fig4b(&data, log)?,
        fig5b(&data, log),
        fig6b(&data, log),
    ];
    let mut written = Vec::new();
    for ((stem, _, _), chart) in FIGURES.iter().zip(&charts) {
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
    Ok(written)
}

/// The time series a figure needs, taken once from the log.
struct RunData {
    /// Time of each state (s).
    t: Vec<f64>,
    head: Vec<(f64, f64)>,
    com: Vec<(f64, f64)>,
    com_z: Vec<f64>,
    /// Unwrapped yaws (deg): head, chest, waist, left foot, right foot.
    yaws: [Vec<f64>; 5],
    /// States at which a step was triggered (steering → stopping).
    triggers: Vec<usize>,
    sole: (f64, f64),
    safe_radius: f64,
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
            .filter(|&k| st[k].phase == "stopping" && st[k - 1].phase == "steering")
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

fn title(chart: &str, log: &LogFile) -> String {
    format!("{chart} - {}", log.meta.scenario)
}

fn fig3a(d: &RunData, log: &LogFile) -> Chart {
    let raw =
        log.raw.iter().zip(&d.t[1..]).filter_map(|(m, &t)| m.axes[5].map(|y| (t, y))).collect();
    let filtered = log
        .filtered
        .iter()
        .zip(&d.t[1..])
        .filter_map(|(m, &t)| m.axes[5].map(|y| (t, y)))
        .collect();
    Chart {
        title: title(FIGURES[0].1, log),
        x_label: "time (s)".into(),
        y_label: "yaw command (normalised, -1 to 1)".into(),
        series: vec![
            Series::line("input (6D mouse)", C_BLUE, raw).stroke(Stroke::Solid, 2),
            Series::line("minimum-jerk filter output", C_ORANGE, filtered),
        ],
        equal: false,
        legend: SeriesLabelPosition::UpperRight,
    }
}

fn rectangle(position: (f64, f64), yaw: f64, sole: (f64, f64)) -> Vec<(f64, f64)> {
    let f = FootPose::new(position.0, position.1, yaw);
    let poly = f.sole(sole.0, sole.1);
    let v = poly.vertices();
    v.iter().chain(v.first()).map(|p| (p.x, p.y)).collect()
}

fn circle(c: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    (0..=64)
        .map(|k| {
            let a = std::f64::consts::TAU * f64::from(k) / 64.0;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// Footprints as the controller had them at state `upto`: the feet at the start, the executed
/// steps and (dashed) the planned ones not yet executed. `grey` draws all in one light colour
/// under one legend entry (a background for paths).
fn footprints(d: &RunData, log: &LogFile, upto: usize, grey: bool) -> Vec<Series> {
    let s0 = &log.states[0];
    let mut done = Vec::new();
    for f in [&s0.feet.left, &s0.feet.right] {
        done.push(rectangle((f.position.x, f.position.y), f.yaw, d.sole));
    }
    let tick = log.states[upto.min(log.states.len() - 1)].tick;
    let current: Option<&FootstepsMsg> = log.footsteps.iter().rev().find(|m| m.tick <= tick);
    let mut pending = Vec::new();
    let mut executed = 0;
    if let Some(m) = current {
        executed = m.executed as usize;
        for (i, f) in m.planned.iter().enumerate() {
            let r = rectangle((f.position.x, f.position.y), f.yaw, d.sole);
            if i < executed { done.push(r) } else { pending.push(r) }
        }
    }
    let (start_colour, step_colour) = if grey { (C_LIGHT, C_LIGHT) } else { (C_GREY, C_GREEN) };
    let mut out = Vec::new();
    if grey {
        out.push(Series {
            label: format!("footprints (start and {executed} steps)"),
            color: C_LIGHT,
            width: 2,
            stroke: Stroke::Solid,
            paths: done,
        });
    } else {
        let steps = done.split_off(2);
        out.push(Series {
            label: "feet at the start".into(),
            color: start_colour,
            width: 3,
            stroke: Stroke::Solid,
            paths: done,
        });
        if !steps.is_empty() {
            out.push(Series {
                label: format!("footprints ({} steps)", steps.len()),
                color: step_colour,
                width: 2,
                stroke: Stroke::Solid,
                paths: steps,
            });
        }
    }
    if !pending.is_empty() {
        out.push(Series {
            label: "planned, not yet executed".into(),
            color: step_colour,
            width: 2,
            stroke: Stroke::Dashed,
            paths: pending,
        });
    }
    out
}

fn feet_centre(s: &crate::log::ControllerStateMsg) -> (f64, f64) {
    let (l, r) = (&s.feet.left.position, &s.feet.right.position);
    ((l.x + r.x) / 2.0, (l.y + r.y) / 2.0)
}

/// The states of the first steps: up to `after` s past the `n`-th touchdown (or all).
fn first_steps(log: &LogFile, n: u64, after: f64) -> usize {
    let st = &log.states;
    st.iter().position(|s| s.steps >= n).map_or(st.len(), |k| {
        let t_end = st[k].time + after;
        st.iter().position(|s| s.time > t_end).unwrap_or(st.len())
    })
}

fn fig3bc(d: &RunData, log: &LogFile) -> Chart {
    // The first two steps, as in the paper's snapshots.
    let end = first_steps(log, 2, 0.5);
    let mut series = footprints(d, log, end - 1, false);
    let r = d.safe_radius;
    let triggers: Vec<usize> = d.triggers.iter().copied().filter(|&k| k < end).collect();
    let mut circles = vec![circle(feet_centre(&log.states[0]), r)];
    circles.extend(triggers.iter().map(|&k| circle(feet_centre(&log.states[k]), r)));
    series.push(Series {
        label: format!("safe circle (r = {r:.2} m) at the start and at each trigger"),
        color: C_ORANGE,
        width: 2,
        stroke: Stroke::Dashed,
        paths: circles,
    });
    series.push(Series::line("head ground projection", C_BLUE, d.head[..end].to_vec()));
    if !triggers.is_empty() {
        series.push(Series {
            label: "step triggered".into(),
            color: C_RED,
            width: 6,
            stroke: Stroke::Dots,
            paths: vec![triggers.iter().map(|&k| d.head[k]).collect()],
        });
    }
    Chart {
        title: title(FIGURES[1].1, log),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        series,
        equal: true,
        legend: SeriesLabelPosition::UpperRight,
    }
}

fn fig4b(d: &RunData, log: &LogFile) -> Result<Chart, PlotError> {
    // The first steps: up to one second after the fourth touchdown (or the whole run).
    let end = first_steps(log, 4, 1.0);
    let names = ["head", "chest", "waist", "left foot", "right foot"];
    let colors = [C_BLUE, C_ORANGE, C_GREEN, C_RED, C_PURPLE];
    let series = names
        .iter()
        .zip(colors)
        .zip(&d.yaws)
        .map(|((name, color), y)| {
            Series::line(
                name,
                color,
                d.t[..end].iter().copied().zip(y[..end].iter().copied()).collect(),
            )
        })
        .collect();
    Ok(Chart {
        title: title(FIGURES[2].1, log),
        x_label: "time (s)".into(),
        y_label: "yaw, world frame (deg)".into(),
        series,
        equal: false,
        legend: SeriesLabelPosition::UpperLeft,
    })
}

fn fig5b(d: &RunData, log: &LogFile) -> Chart {
    let mut series = footprints(d, log, log.states.len() - 1, true);
    series.push(Series::line("head ground projection", C_BLUE, d.head.clone()));
    series.push(Series::line("CoM ground projection", C_RED, d.com.clone()));
    Chart {
        title: title(FIGURES[3].1, log),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        series,
        equal: true,
        legend: SeriesLabelPosition::UpperRight,
    }
}

fn fig6b(d: &RunData, log: &LogFile) -> Chart {
    let z0 = d.com_z[0];
    let t_end = *d.t.last().unwrap_or(&0.0);
    Chart {
        title: title(FIGURES[4].1, log),
        x_label: "time (s)".into(),
        y_label: "CoM height (m)".into(),
        series: vec![
            Series::line("half-sitting CoM height", C_GREY, vec![(0.0, z0), (t_end, z0)])
                .stroke(Stroke::Dashed, 2),
            Series::line(
                "CoM height",
                C_BROWN,
                d.t.iter().copied().zip(d.com_z.iter().copied()).collect(),
            ),
        ],
        equal: false,
        legend: SeriesLabelPosition::UpperRight,
    }
}

/// Data range of a chart, padded; equal scales if asked (plot area `w` × `h` px).
fn ranges(chart: &Chart, w: f64, h: f64) -> (Range<f64>, Range<f64>) {
    let pts = chart.series.iter().flat_map(|s| s.paths.iter().flatten());
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in pts.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && y0.is_finite()) {
        return (0.0..1.0, 0.0..1.0);
    }
    let pad = |a: f64, b: f64, frac: f64| {
        let span = (b - a).max(1e-3 * a.abs().max(b.abs())).max(1e-6);
        (a - frac * span, b + frac * span)
    };
    let (x0, x1) = if chart.equal { pad(x0, x1, 0.05) } else { (x0, x1 + 1e-9) };
    // Room above the data for the legend.
    let (y0, y1) = pad(y0, y1, if chart.equal { 0.05 } else { 0.08 });
    let (y0, y1) = if chart.equal { (y0, y1) } else { (y0, y1 + 0.25 * (y1 - y0)) };
    if !chart.equal {
        return (x0..x1, y0..y1);
    }
    // Same metres per pixel on both axes, centred; extra room above for the legend.
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let scale = ((x1 - x0) / w).max((y1 - y0) * 1.35 / h);
    let (hw, hh) = (scale * w / 2.0, scale * h / 2.0);
    let lift = hh - (y1 - y0) / 2.0;
    (cx - hw..cx + hw, cy - hh + lift.min(hh * 0.35)..cy + hh + lift.min(hh * 0.35))
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, chart: &Chart) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (margin, x_area, y_area, caption) = (24u32, 70u32, 100u32, 50u32);
    let w = f64::from(SIZE.0 - 2 * margin - y_area);
    let h = f64::from(SIZE.1 - 2 * margin - x_area - caption);
    let (xr, yr) = ranges(chart, w, h);
    let mut cc = ChartBuilder::on(root)
        .caption(&chart.title, (FONT, 30))
        .margin(margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(xr, yr)
        .map_err(e)?;
    let (xd, yd) = (decimals(&cc.x_range()), decimals(&cc.y_range()));
    cc.configure_mesh()
        .x_label_formatter(&|v| tick_label(*v, xd))
        .y_label_formatter(&|v| tick_label(*v, yd))
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .label_style((FONT, 20))
        .axis_desc_style((FONT, 24))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()
        .map_err(e)?;
    // Thick polylines with many sub-pixel segments render ragged: keep one point per pixel.
    let px =
        ((cc.x_range().end - cc.x_range().start) / w, (cc.y_range().end - cc.y_range().start) / h);
    let thin = |p: &Vec<(f64, f64)>| decimate(p, px);
    for s in &chart.series {
        let style = ShapeStyle::from(&s.color).stroke_width(s.width);
        let anno = match s.stroke {
            Stroke::Solid => {
                cc.draw_series(s.paths.iter().map(|p| PathElement::new(thin(p), style)))
            }
            Stroke::Dashed => cc
                .draw_series(s.paths.iter().map(|p| DashedPathElement::new(thin(p), 10, 6, style))),
            Stroke::Dots => cc.draw_series(
                s.paths.iter().flatten().map(|&p| Circle::new(p, s.width, style.filled())),
            ),
        }
        .map_err(e)?;
        let (color, dots) = (s.color, s.stroke == Stroke::Dots);
        anno.label(s.label.as_str()).legend(move |(x, y)| {
            if dots {
                PathElement::new(vec![(x + 8, y), (x + 16, y)], color.stroke_width(8))
            } else {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
            }
        });
    }
    cc.configure_series_labels()
        .position(chart.legend.clone())
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(160, 160, 160))
        .label_font((FONT, 20))
        .margin(12)
        .draw()
        .map_err(e)?;
    Ok(())
}

/// Drops points closer than a pixel (`px`: data units per pixel on x and y) to the last kept
/// one; the last point is always kept.
fn decimate(points: &[(f64, f64)], px: (f64, f64)) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len().min(4096));
    for (i, &p) in points.iter().enumerate() {
        let keep = match out.last() {
            None => true,
            Some(&(x, y)) => {
                (p.0 - x).abs() >= px.0 || (p.1 - y).abs() >= px.1 || i + 1 == points.len()
            }
        };
        if keep {
            out.push(p);
        }
    }
    out
}

/// Decimals for tick labels of an axis range (about ten ticks).
fn decimals(r: &Range<f64>) -> usize {
    let step = (r.end - r.start).abs() / 10.0;
    if step > 0.0 && step.is_finite() { (-step.log10()).ceil().clamp(0.0, 6.0) as usize } else { 1 }
}

fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    // No "-0.0".
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}
