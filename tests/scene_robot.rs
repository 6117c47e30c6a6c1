//! Foxglove draws a third-party robot's meshes (issue 16, item 3): the log's `/scene/robot`
//! holds every mesh visual of the URDF as its convex hull, locked to its link's `/tf` frame,
//! and the hulls span the same box as the mesh files read on their own.

mod log_support;
#[path = "../crates/urdf_load/tests/support/robot_data.rs"]
mod robot_data;

use headsteer::{Config, Scenario, World, run_scenario};
use log_support::messages;

/// A 0.1 s run standing still, logged; the file's bytes.
fn logged(config: Config, name: &str) -> Vec<u8> {
    let still = Scenario::parse("still", "0, 0,0,0, 0,0,0\n0.1, 0,0,0, 0,0,0\n").unwrap();
    let path = std::env::temp_dir().join(format!("headsteer-scene-robot-{name}.mcap"));
    run_scenario(config, &still, World::Kinematic, Some(&path), |_| {}).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    bytes
}

fn bounds(points: impl Iterator<Item = [f64; 3]>) -> ([f64; 3], [f64; 3]) {
    points.fold(([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), |(lo, hi), p| {
        (std::array::from_fn(|i| lo[i].min(p[i])), std::array::from_fn(|i| hi[i].max(p[i])))
    })
}

#[test]
fn the_log_draws_g1s_meshes_on_its_links() {
    let (path, _) = robot_data::urdf(robot_data::G1);
    let config = headsteer::robot_init::load_guessed(&path, &[]).unwrap().0;
    let bytes = logged(config, "g1");
    let scene = messages(&bytes, "/scene/robot");
    assert_eq!(scene.len(), 1, "once");
    assert_eq!(scene[0].0, 0, "at the start");
    let entities = scene[0].1["entities"].as_array().unwrap();

    // The URDF, read on its own: every visual is a mesh file.
    let urdf = urdf_rs::read_file(&path).unwrap();
    let visuals: Vec<(&str, &urdf_rs::Visual)> = urdf
        .links
        .iter()
        .flat_map(|l| l.visual.iter().map(move |v| (l.name.as_str(), v)))
        .filter(|(_, v)| matches!(v.geometry, urdf_rs::Geometry::Mesh { .. }))
        .collect();
    assert!(visuals.len() > 20, "{}", visuals.len());
    assert_eq!(entities.len(), visuals.len(), "one entity a mesh visual");

    let tf = messages(&bytes, "/tf");
    let frames: Vec<&str> = tf[0].1["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["child_frame_id"].as_str().unwrap())
        .collect();
    let search = urdf_load::MeshSearch::new(path.parent(), &[]);
    for (e, (link, visual)) in entities.iter().zip(&visuals) {
        assert_eq!(e["frame_id"], *link);
        assert!(frames.contains(link), "{link} is not a /tf frame");
        assert_eq!(e["frame_locked"], true);
        let tri = &e["triangles"][0];
        let points: Vec<[f64; 3]> = tri["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap(), p["z"].as_f64().unwrap()])
            .collect();
        let indices: Vec<u64> =
            tri["indices"].as_array().unwrap().iter().map(|i| i.as_u64().unwrap()).collect();
        assert!(points.len() >= 4 && indices.len().is_multiple_of(3) && indices.len() >= 12);
        assert!(indices.iter().all(|&i| (i as usize) < points.len()));
        // A convex hull spans the box of the mesh it wraps.
        let urdf_rs::Geometry::Mesh { filename, scale } = &visual.geometry else { unreachable!() };
        let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
        let mesh = urdf_load::mesh::load(filename, scale, &search, None).unwrap();
        let (lo, hi) = bounds(mesh.vertices.iter().copied());
        let (hlo, hhi) = bounds(points.iter().copied());
        for i in 0..3 {
            assert!((lo[i] - hlo[i]).abs() < 1e-6 && (hi[i] - hhi[i]).abs() < 1e-6, "{link}");
        }
        let o = &tri["pose"]["position"];
        let xyz = visual.origin.xyz.0;
        assert!((o["x"].as_f64().unwrap() - xyz[0]).abs() < 1e-6, "{link}: the visual's origin");
        assert!((o["z"].as_f64().unwrap() - xyz[2]).abs() < 1e-6, "{link}: the visual's origin");
    }
}

#[test]
fn a_robot_of_primitives_writes_no_robot_scene() {
    // hrp2c's visuals are boxes and cylinders, which Foxglove draws from /robot_description:
    // its logs stay as they were.
    let bytes = logged(Config::builtin().unwrap(), "hrp2c");
    assert!(messages(&bytes, "/scene/robot").is_empty());
    assert!(!messages(&bytes, "/robot_description").is_empty());
}
