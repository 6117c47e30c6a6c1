//! The five figures, built from a run's series.

use plotters::prelude::*;
use zmp_preview::FootPose;

use super::chart::{
    C_BLUE, C_BROWN, C_GREEN, C_GREY, C_LIGHT, C_ORANGE, C_PURPLE, C_RED, Chart, Series, Stroke,
};
use super::{FIGURES, RunData};
use crate::log::{FootstepsMsg, LogFile};
use crate::words::count;

/// A figure to draw, or why it is not drawn (its data is constant).
pub(super) type Figure = Result<Chart, String>;

fn title(chart: &str, log: &LogFile) -> String {
    format!("{chart} - {}", log.meta.scenario)
}

/// Largest minus smallest of the finite values (0 for none). A figure whose data spans
/// (nearly) nothing is skipped: its axis would be ten labels of the same number.
fn span(values: impl IntoIterator<Item = f64>) -> f64 {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo <= hi { hi - lo } else { 0.0 }
}

pub(super) fn fig3a(d: &RunData, log: &LogFile) -> Figure {
    let raw = log
        .raw
        .iter()
        .zip(&d.t[1..])
        .filter_map(|(m, &t)| m.axes[5].map(|y| (t, y)))
        .collect::<Vec<_>>();
    let filtered = log
        .filtered
        .iter()
        .zip(&d.t[1..])
        .filter_map(|(m, &t)| m.axes[5].map(|y| (t, y)))
        .collect::<Vec<_>>();
    let all = raw.iter().chain(&filtered).map(|p: &(f64, f64)| p.1);
    if span(all.clone()) <= 1e-9 {
        let v = all.clone().next().unwrap_or(0.0);
        return Err(format!("the yaw command is {v:.3} throughout: no yaw to show"));
    }
    Ok(Chart {
        title: title(FIGURES[0].1, log),
        x_label: "time (s)".into(),
        y_label: "yaw command (normalised, -1 to 1)".into(),
        series: vec![
            Series::line("input (6D mouse)", C_BLUE, raw).stroke(Stroke::Solid, 2),
            Series::line("minimum-jerk filter output", C_ORANGE, filtered),
        ],
        equal: false,
        legend: SeriesLabelPosition::UpperRight,
        // A tenth of full deflection at least: a tiny command is drawn as tiny.
        min_y_span: 0.1,
    })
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
            label: format!("footprints (start and {})", count(executed as u64, "step")),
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
                label: format!("footprints ({})", count(steps.len() as u64, "step")),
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

/// Why a top view of the head's path is not drawn: its ground projection stayed within 5 mm
/// (a dot at the scale of the feet; `look-under-table` moves it about a millimetre).
fn still_head(head: &[(f64, f64)]) -> Option<String> {
    let moved = span(head.iter().map(|p| p.0)).max(span(head.iter().map(|p| p.1)));
    (moved < 0.005).then(|| {
        format!("the head's ground projection stayed within {:.1} mm: no path to show", moved * 1e3)
    })
}

pub(super) fn fig3bc(d: &RunData, log: &LogFile) -> Figure {
    // The first two steps, as in the paper's snapshots.
    let end = first_steps(log, 2, 0.5);
    if let Some(why) = still_head(&d.head[..end]) {
        return Err(why);
    }
    let mut series = footprints(d, log, end - 1, false);
    let r = d.safe_radius;
    let triggers: Vec<usize> = d.triggers.iter().copied().filter(|&k| k < end).collect();
    let mut circles = vec![circle(feet_centre(&log.states[0]), r)];
    circles.extend(triggers.iter().map(|&k| circle(feet_centre(&log.states[k]), r)));
    let at = if triggers.is_empty() { "at the start" } else { "at the start and at each trigger" };
    series.push(Series {
        label: format!("safe circle (r = {r:.2} m) {at}"),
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
    Ok(Chart {
        title: title(FIGURES[1].1, log),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        series,
        equal: true,
        legend: SeriesLabelPosition::UpperRight,
        min_y_span: 0.0,
    })
}

pub(super) fn fig4b(d: &RunData, log: &LogFile) -> Figure {
    // The first steps: up to one second after the fourth touchdown (or the whole run).
    let end = first_steps(log, 4, 1.0);
    if d.yaws.iter().all(|y| span(y[..end].iter().copied()) <= 1e-6) {
        return Err("no yaw of head, chest, waist or feet changed: nothing turned".into());
    }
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
        // At least 10°: a turn of a fraction of a degree is drawn as one.
        min_y_span: 10.0,
    })
}

pub(super) fn fig5b(d: &RunData, log: &LogFile) -> Figure {
    if let Some(why) = still_head(&d.head) {
        return Err(why);
    }
    let mut series = footprints(d, log, log.states.len() - 1, true);
    series.push(Series::line("head ground projection", C_BLUE, d.head.clone()));
    series.push(Series::line("CoM ground projection", C_RED, d.com.clone()));
    Ok(Chart {
        title: title(FIGURES[3].1, log),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        series,
        equal: true,
        legend: SeriesLabelPosition::UpperRight,
        min_y_span: 0.0,
    })
}

pub(super) fn fig6b(d: &RunData, log: &LogFile) -> Figure {
    let z0 = d.com_z[0];
    let t_end = *d.t.last().unwrap_or(&0.0);
    if span(d.com_z.iter().copied()) <= 1e-9 {
        return Err(format!("the CoM height is {z0:.4} m throughout: nothing to show"));
    }
    Ok(Chart {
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
        // At least 5 cm: millimetres of sway while stepping are drawn as millimetres.
        min_y_span: 0.05,
    })
}
