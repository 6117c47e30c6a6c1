//! The paper's figures: every figure is written as a PNG that decodes and an SVG that parses,
//! with the labels and the data of the run.

use std::path::{Path, PathBuf};
use std::process::Command as Process;

use headsteer::log::LogFile;
use headsteer::plot::{FIGURES, PlotError, plot_file};
use headsteer::{Config, Scenario, World, run_scenario};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("headsteer-plot-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Yaw left, then push forward: steps, a turn and a walk in 7 s.
const SCRIPT: &str = "# yaw then walk\n0, 0,0,0, 0,0,0\n0.2, 0,0,0, 0,0,1\n3, 0,0,0, 0,0,1\n3.5, 1,0,-0.3, 0,0,0\n7, 1,0,-0.3, 0,0,0\n";

fn recorded(name: &str) -> PathBuf {
    recorded_script(name, SCRIPT)
}

fn recorded_script(name: &str, script: &str) -> PathBuf {
    let path = dir(name).join("run.mcap");
    let scenario = Scenario::parse("yaw-walk", script).unwrap();
    run_scenario(Config::builtin().unwrap(), &scenario, World::Kinematic, Some(&path), |_| {})
        .unwrap();
    path
}

fn check_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{} is not a PNG", path.display());
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1200, 800), "{}", path.display());
    let px = info.color_type.samples();
    let pixels: Vec<&[u8]> = buf[..info.buffer_size()].chunks(px).collect();
    let ink = pixels.iter().filter(|p| p[..3] != [255, 255, 255]).count();
    let share = ink as f64 / pixels.len() as f64;
    assert!(share > 0.01 && share < 0.6, "{}: {share} of the pixels are ink", path.display());
    let mut colours: Vec<[u8; 3]> = pixels.iter().map(|p| [p[0], p[1], p[2]]).collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 20, "{}: only {} colours", path.display(), colours.len());
}

/// Parses the SVG as XML; returns its texts and the point count of its longest polyline.
fn check_svg(path: &Path) -> (Vec<String>, usize) {
    use quick_xml::events::Event;
    let text = std::fs::read_to_string(path).unwrap();
    let mut reader = quick_xml::Reader::from_str(&text);
    let (mut texts, mut longest, mut root) = (Vec::new(), 0, None);
    loop {
        match reader.read_event() {
            Ok(Event::Eof) => break,
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).to_string();
                let attr = |key: &str| {
                    e.try_get_attribute(key)
                        .unwrap()
                        .map(|a| String::from_utf8_lossy(&a.value).to_string())
                };
                if root.is_none() {
                    root = Some((name.clone(), attr("width"), attr("height")));
                }
                if name == "polyline" {
                    let n = attr("points").unwrap_or_default().split_whitespace().count();
                    longest = longest.max(n);
                }
            }
            Ok(Event::Text(t)) => texts.push(String::from_utf8_lossy(&t).trim().to_string()),
            Ok(_) => {}
            Err(e) => panic!("{} is not XML: {e}", path.display()),
        }
    }
    let root = root.expect("an element");
    assert_eq!(root.0, "svg");
    assert_eq!((root.1.as_deref(), root.2.as_deref()), (Some("1200"), Some("800")));
    (texts, longest)
}

#[test]
fn every_figure_is_a_valid_png_and_svg_with_labels_and_data() {
    let log_path = recorded("all");
    let out = dir("all").join("figures");
    let plotted = plot_file(&log_path, &out).unwrap();
    assert_eq!(plotted.skipped, vec![]);
    let files = plotted.files;
    assert_eq!(files.len(), 2 * FIGURES.len());
    let log = LogFile::read(&log_path).unwrap();
    for (stem, title, _) in FIGURES {
        let png = out.join(format!("{stem}.png"));
        let svg = out.join(format!("{stem}.svg"));
        assert!(files.contains(&png) && files.contains(&svg));
        check_png(&png);
        let (texts, longest) = check_svg(&svg);
        let all = texts.join("|");
        assert!(all.contains(title), "{stem}: no title in {all}");
        let (x, y, legend) = match stem {
            "fig3a_yaw_filter" => ("time (s)", "yaw command", "minimum-jerk filter output"),
            "fig3bc_top_view" => ("x (m)", "y (m)", "safe circle (r = 0.07 m)"),
            "fig4b_yaw_angles" => ("time (s)", "yaw, world frame (deg)", "chest"),
            "fig5b_paths" => ("x (m)", "y (m)", "CoM ground projection"),
            _ => ("time (s)", "CoM height (m)", "CoM height"),
        };
        for needle in [x, y, legend] {
            assert!(all.contains(needle), "{stem}: no '{needle}' in {all}");
        }
        // The time series are drawn from the samples (thinned to one point per pixel): a
        // curve of hundreds of points, never more than the ticks.
        if stem == "fig6b_com_height" || stem == "fig3a_yaw_filter" {
            assert!(longest >= 300 && longest <= log.states.len(), "{stem}: {longest} points");
        }
    }
}

#[test]
fn the_cli_plots_into_a_folder() {
    let log = recorded("cli");
    let out = dir("cli").join("figs");
    let o = Process::new(env!("CARGO_BIN_EXE_headsteer"))
        .args(["plot", log.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let listed = String::from_utf8(o.stdout).unwrap();
    assert_eq!(listed.lines().count(), 10);
    for line in listed.lines() {
        assert!(Path::new(line).is_file(), "{line}");
    }
}

/// Forward and down, never a yaw: the yaw command of Fig. 3a is 0 throughout.
const NO_YAW: &str = "0, 0,0,0, 0,0,0\n0.2, 0.6,0,-0.5, 0,0,0\n3, 0.6,0,-0.5, 0,0,0\n";

#[test]
fn a_figure_of_constant_data_is_skipped_and_said_so() {
    let log = recorded_script("no-yaw", NO_YAW);
    let out = dir("no-yaw").join("figs");
    let plotted = plot_file(&log, &out).unwrap();
    // Only Fig. 3a: the other figures have data that moves (head path, CoM height, yaws of
    // a walking body).
    let skipped: Vec<&str> = plotted.skipped.iter().map(|(f, _)| *f).collect();
    assert_eq!(skipped, ["fig3a_yaw_filter"], "{:?}", plotted.skipped);
    assert!(plotted.skipped[0].1.contains("yaw command is 0.000"), "{:?}", plotted.skipped);
    assert!(!out.join("fig3a_yaw_filter.png").exists());
    assert!(!out.join("fig3a_yaw_filter.svg").exists());
    assert_eq!(plotted.files.len(), 2 * (FIGURES.len() - 1));
    for f in &plotted.files {
        check_png_or_svg(f);
    }
    // The command line lists the files on stdout and says what it skipped, on stderr.
    let o = Process::new(env!("CARGO_BIN_EXE_headsteer"))
        .args(["plot", log.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_eq!(String::from_utf8(o.stdout).unwrap().lines().count(), 8);
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("fig3a_yaw_filter not drawn: the yaw command is 0.000"), "{err}");
}

#[test]
fn a_robot_that_stands_still_has_no_paths_to_draw() {
    let log = recorded_script("still", "0, 0,0,0, 0,0,0\n2, 0,0,0, 0,0,0\n");
    let plotted = plot_file(&log, dir("still").join("figs")).unwrap();
    let skipped: Vec<&str> = plotted.skipped.iter().map(|(f, _)| *f).collect();
    for stem in ["fig3a_yaw_filter", "fig3bc_top_view", "fig5b_paths"] {
        assert!(skipped.contains(&stem), "{stem} drawn: {:?}", plotted.skipped);
    }
    let (_, why) = plotted.skipped.iter().find(|(f, _)| *f == "fig5b_paths").unwrap();
    assert!(why.contains("stayed within 0.0 mm"), "{why}");
    // Whatever is skipped is not on disk; whatever is drawn is.
    for (stem, _, _) in FIGURES {
        let png = dir("still").join("figs").join(format!("{stem}.png"));
        assert_eq!(png.exists(), !skipped.contains(&stem), "{stem}");
    }
}

fn check_png_or_svg(f: &Path) {
    if f.extension().is_some_and(|e| e == "png") {
        check_png(f);
    } else {
        check_svg(f);
    }
}

#[test]
fn without_out_the_figures_go_next_to_the_log() {
    let log = recorded("default-out");
    let expected = log.with_file_name("run.figures");
    assert!(!expected.exists());
    let o = Process::new(env!("CARGO_BIN_EXE_headsteer"))
        .args(["plot", log.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let listed = String::from_utf8(o.stdout).unwrap();
    let files: Vec<&Path> = listed
        .lines()
        .filter(|l| l.ends_with(".png") || l.ends_with(".svg"))
        .map(Path::new)
        .collect();
    assert!(!files.is_empty(), "{listed}");
    for f in files {
        assert_eq!(f.parent(), Some(expected.as_path()), "{listed}");
        assert!(f.is_file(), "{}", f.display());
    }
}

#[test]
fn a_missing_font_or_a_bad_log_is_a_one_line_error() {
    let log = recorded("errors");
    let out = dir("errors").join("figs");
    let o = Process::new(env!("CARGO_BIN_EXE_headsteer"))
        .args(["plot", log.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .env("HEADSTEER_FONT", "/no/such/font.ttf")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("HEADSTEER_FONT"), "{err}");
    let bad = dir("errors").join("bad.mcap");
    std::fs::write(&bad, b"not a log").unwrap();
    assert!(matches!(plot_file(&bad, &out), Err(PlotError::Log(_))));
}
