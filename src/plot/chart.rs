//! Drawing a [`Chart`]: series of polylines or dots with a legend, on axes that fit the data.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::{FONT, SIZE};

#[derive(Clone, Copy, PartialEq)]
pub(super) enum Stroke {
    Solid,
    Dashed,
    Dots,
}

/// One legend entry: one or more polylines (or dots) in one style.
pub(super) struct Series {
    pub(super) label: String,
    pub(super) color: RGBColor,
    pub(super) width: u32,
    pub(super) stroke: Stroke,
    pub(super) paths: Vec<Vec<(f64, f64)>>,
}

impl Series {
    pub(super) fn line(label: &str, color: RGBColor, points: Vec<(f64, f64)>) -> Series {
        Series { label: label.into(), color, width: 3, stroke: Stroke::Solid, paths: vec![points] }
    }

    pub(super) fn stroke(mut self, stroke: Stroke, width: u32) -> Series {
        self.stroke = stroke;
        self.width = width;
        self
    }
}

/// A figure: title, axes, series; `equal` keeps 1 m = 1 m on both axes (top views);
/// `min_y_span` is the smallest y range shown (data units, time plots), so that a curve that
/// barely moves is drawn nearly flat instead of being stretched over the whole height.
pub(super) struct Chart {
    pub(super) title: String,
    pub(super) x_label: String,
    pub(super) y_label: String,
    pub(super) series: Vec<Series>,
    pub(super) equal: bool,
    pub(super) legend: SeriesLabelPosition,
    pub(super) min_y_span: f64,
}

pub(super) const C_BLUE: RGBColor = RGBColor(31, 119, 180);
pub(super) const C_ORANGE: RGBColor = RGBColor(255, 127, 14);
pub(super) const C_GREEN: RGBColor = RGBColor(44, 160, 44);
pub(super) const C_RED: RGBColor = RGBColor(214, 39, 40);
pub(super) const C_PURPLE: RGBColor = RGBColor(148, 103, 189);
pub(super) const C_BROWN: RGBColor = RGBColor(140, 86, 75);
pub(super) const C_GREY: RGBColor = RGBColor(110, 110, 110);
pub(super) const C_LIGHT: RGBColor = RGBColor(175, 175, 175);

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
    if !chart.equal && y1 - y0 < chart.min_y_span {
        let mid = (y0 + y1) / 2.0;
        (y0, y1) = (mid - chart.min_y_span / 2.0, mid + chart.min_y_span / 2.0);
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

/// A point in backend pixels (legend swatches).
type Px = (i32, i32);

pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<(), String> {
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
        // The legend's swatch is drawn as the series is: dots as a dot of the same size,
        // dashes as dashes, lines as a line.
        let (color, stroke, width) = (s.color, s.stroke, s.width);
        anno.label(s.label.as_str()).legend(move |(x, y)| {
            let line = color.stroke_width(3);
            let (dot, first, second): (u32, Vec<Px>, Vec<Px>) = match stroke {
                Stroke::Dots => (width, vec![], vec![]),
                Stroke::Dashed => (0, vec![(0, 0), (9, 0)], vec![(15, 0), (24, 0)]),
                Stroke::Solid => (0, vec![(0, 0), (24, 0)], vec![]),
            };
            let dot_style = if dot > 0 { color.filled() } else { color.mix(0.0).filled() };
            EmptyElement::at((x, y))
                + Circle::new((12, 0), dot, dot_style)
                + PathElement::new(first, line)
                + PathElement::new(second, line)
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
