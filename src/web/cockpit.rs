//! `/cockpit.json`: everything static the page draws, as plain data (the page parses no URDF
//! and no mesh format): the robot's visual shapes per link (a mesh as the triangles of its
//! convex hull, the same hulls the log's `/scene/robot` carries), the props, the head camera's optics, the sole size, the safe radius, and
//! where the WebSocket server is.
//! `web/README.md` documents the format.

use serde_json::{Value, json};

use controller::Config;
use runlog::{LinkMesh, PropBox};
use simulation::Camera;

use super::WebError;
use super::server::{INPUT_TOPIC, PLAYBACK_TOPIC};

/// What the page is for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// `headsteer live`: steer.
    Live,
    /// `headsteer view`: play a log back from `start_s` to `end_s` (s).
    View {
        /// First time of the log (s).
        start_s: f64,
        /// Last time of the log (s).
        end_s: f64,
    },
}

/// The static facts of a run that the page needs.
pub struct CockpitInfo<'a> {
    /// The robot and its URDF.
    pub config: &'a Config,
    /// The robot's mesh visuals as their hulls ([`runlog::meshes::robot_meshes`]), computed
    /// once for the page and the log.
    pub meshes: &'a [LinkMesh],
    /// `kinematic` or `rapier`.
    pub world: &'a str,
    /// The world's props.
    pub props: &'a [PropBox],
    /// The head camera (link and fields of view).
    pub camera: &'a Camera,
    /// `ws://…` of the Foxglove server.
    pub websocket: &'a str,
    /// The input watchdog (ms).
    pub watchdog_ms: f64,
    /// Live or view.
    pub mode: Mode,
}

/// The body of `/cockpit.json`.
pub fn cockpit_json(info: &CockpitInfo<'_>) -> Result<String, WebError> {
    let config = info.config;
    let robot = crate::meshes::read_urdf(config).map_err(WebError::Channel)?;
    let links: Vec<Value> = robot
        .links
        .iter()
        .map(|l| {
            let mut shapes: Vec<Value> = if l.visual.is_empty() {
                l.collision.iter().flat_map(collision_shapes).collect()
            } else {
                l.visual.iter().flat_map(|v| visual_shapes(v, &robot.materials)).collect()
            };
            shapes.extend(info.meshes.iter().filter(|m| m.link == l.name).map(mesh_shape));
            json!({"name": l.name, "shapes": shapes})
        })
        .filter(|l| l["shapes"].as_array().is_some_and(|s| !s.is_empty()))
        .collect();
    let props: Vec<Value> = info
        .props
        .iter()
        .map(|p| {
            json!({
                "name": p.name, "type": "box", "size": p.size,
                "xyz": p.position, "quat": p.orientation, "rgba": p.rgba,
            })
        })
        .collect();
    let frame = info.camera.frame.clone().unwrap_or(config.robot.config.frames.head_camera.clone());
    let feet = config.robot.config.feet;
    let mut page = json!({
        "mode": match info.mode { Mode::Live => "live", Mode::View { .. } => "view" },
        "robot": config.robot.config.name,
        "world": info.world,
        "websocket": info.websocket,
        "input_topic": INPUT_TOPIC,
        "publish_hz": 100,
        "watchdog_ms": info.watchdog_ms,
        "camera": {
            "frame": frame, "fov_x": info.camera.h_fov, "fov_y": info.camera.v_fov,
            "near": 0.02, "far": 40.0,
        },
        "sole": {"length": feet.length, "width": feet.width},
        "safe_radius": config.stepping.safe_radius,
        "links": links,
        "props": props,
    });
    if let Mode::View { start_s, end_s } = info.mode {
        page["playback_topic"] = json!(PLAYBACK_TOPIC);
        page["view"] = json!({"start_s": start_s, "end_s": end_s});
    }
    serde_json::to_string(&page).map_err(|e| WebError::Channel(e.to_string()))
}

/// A mesh visual as its convex hull's triangles (`positions`, `indices`; scaled, f32 values):
/// a few hundred to a few thousand triangles where the file may hold 100 000, the solid the
/// world collides with when it is a collision mesh of one hull. A mesh that cannot be found
/// or read is not among the meshes (left out with a warning; the page still steers).
fn mesh_shape(m: &LinkMesh) -> Value {
    let positions: Vec<f32> = m.vertices.iter().flatten().map(|x| *x as f32).collect();
    let indices: Vec<u32> = m.triangles.iter().flatten().copied().collect();
    json!({
        "type": "mesh", "positions": positions, "indices": indices,
        "xyz": m.position, "quat": m.orientation, "rgba": m.rgba,
    })
}

/// A visual's primitive shapes: boxes, cylinders and spheres as they are; a capsule as a
/// cylinder and two spheres; nothing for a mesh ([`mesh_shape`]).
fn visual_shapes(v: &urdf_rs::Visual, materials: &[urdf_rs::Material]) -> Vec<Value> {
    use urdf_rs::Geometry as G;
    let rgba = crate::meshes::colour(v.material.as_ref(), materials);
    let (xyz, rpy) = (v.origin.xyz.0, v.origin.rpy.0);
    let rotation = nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    let q = rotation.quaternion();
    let quat = [q.i, q.j, q.k, q.w];
    let shape = |mut s: Value, offset: [f64; 3]| {
        let o = rotation * nalgebra::Vector3::from(offset);
        s["xyz"] = json!([xyz[0] + o.x, xyz[1] + o.y, xyz[2] + o.z]);
        s["quat"] = json!(quat);
        s["rgba"] = json!(rgba);
        s
    };
    match &v.geometry {
        G::Box { size } => vec![shape(json!({"type": "box", "size": size.0}), [0.0; 3])],
        G::Cylinder { radius, length } => {
            vec![shape(json!({"type": "cylinder", "radius": radius, "length": length}), [0.0; 3])]
        }
        G::Sphere { radius } => vec![shape(json!({"type": "sphere", "radius": radius}), [0.0; 3])],
        G::Capsule { radius, length } => vec![
            shape(json!({"type": "cylinder", "radius": radius, "length": length}), [0.0; 3]),
            shape(json!({"type": "sphere", "radius": radius}), [0.0, 0.0, length / 2.0]),
            shape(json!({"type": "sphere", "radius": radius}), [0.0, 0.0, -length / 2.0]),
        ],
        G::Mesh { .. } => Vec::new(),
    }
}

/// A collision's shapes, drawn in the default grey (a link without visuals).
fn collision_shapes(c: &urdf_rs::Collision) -> Vec<Value> {
    let visual = urdf_rs::Visual {
        name: None,
        origin: c.origin.clone(),
        geometry: c.geometry.clone(),
        material: None,
    };
    visual_shapes(&visual, &[])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn page(config: &Config) -> Value {
        let meshes = crate::meshes::robot_meshes(config);
        let info = CockpitInfo {
            config,
            meshes: &meshes,
            world: "kinematic",
            props: &[],
            camera: &Camera::default(),
            websocket: "ws://127.0.0.1:1",
            watchdog_ms: 100.0,
            mode: Mode::Live,
        };
        serde_json::from_str(&cockpit_json(&info).unwrap()).unwrap()
    }

    fn shapes(page: &Value) -> Vec<&Value> {
        page["links"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|l| l["shapes"].as_array().unwrap())
            .collect()
    }

    #[test]
    fn every_visual_is_sent_and_collisions_stand_in_when_visuals_cannot_be_read() {
        let mut config = Config::builtin().unwrap();
        let urdf = config.robot.urdf.clone();
        let p = page(&config);
        // Counted in the text: one shape a visual (hrp2c has no capsules or meshes).
        assert_eq!(shapes(&p).len(), urdf.matches("<visual>").count());
        assert_eq!(p["camera"]["fov_x"], json!(Camera::default().h_fov));
        let body = &p["links"][0];
        assert_eq!(body["name"], "BODY");
        assert_eq!(body["shapes"][0]["size"], json!([0.18, 0.25, 0.215]));
        assert_eq!(body["shapes"][0]["xyz"], json!([0.0, 0.0, 0.1825]));
        // An empty <texture/> (urdf-rs refuses the file; the model reads it without visuals):
        // the page draws the collisions instead.
        config.robot.urdf = urdf.replacen("<color rgba=", "<texture/><color rgba=", 1);
        assert!(urdf_rs::read_from_string(&config.robot.urdf).is_err());
        let p = page(&config);
        assert_eq!(shapes(&p).len(), urdf.matches("<collision>").count());
        assert!(shapes(&p).iter().all(|s| s["rgba"] == json!([0.75, 0.76, 0.78, 1.0])));
    }

    #[test]
    fn a_mesh_visual_is_sent_as_its_hull_triangles() {
        let dir = std::env::temp_dir().join(format!("headsteer-cockpit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A unit cube centred on the origin, as OBJ quads.
        let cube = "v -.5 -.5 -.5\nv .5 -.5 -.5\nv -.5 .5 -.5\nv .5 .5 -.5\nv -.5 -.5 .5\n\
                    v .5 -.5 .5\nv -.5 .5 .5\nv .5 .5 .5\nf 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\n\
                    f 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
        std::fs::write(dir.join("cube.obj"), cube).unwrap();
        let mut config = Config::builtin().unwrap();
        let body_visual = r#"<geometry><box size="0.18 0.25 0.215"/></geometry>"#;
        assert!(config.robot.urdf.contains(body_visual));
        config.robot.urdf = config.robot.urdf.replacen(
            body_visual,
            r#"<geometry><mesh filename="cube.obj" scale="0.18 0.25 0.215"/></geometry>"#,
            1,
        );
        config.robot.config.urdf = dir.join("robot.urdf");
        let p = page(&config);
        let mesh = &p["links"][0]["shapes"][0];
        assert_eq!(mesh["type"], "mesh");
        let v: Vec<f64> =
            mesh["positions"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let t: Vec<usize> = mesh["indices"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap() as usize)
            .collect();
        assert_eq!((v.len(), t.len()), (8 * 3, 12 * 3), "the 8 corners, 12 triangles");
        // Volume by the divergence theorem: the box's, 0.18 · 0.25 · 0.215 m³ (f32 corners).
        let p3 = |i: usize| nalgebra::Vector3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        let vol: f64 =
            t.chunks(3).map(|c| p3(c[0]).dot(&p3(c[1]).cross(&p3(c[2])))).sum::<f64>() / 6.0;
        assert!((vol - 0.18 * 0.25 * 0.215).abs() < 1e-8, "{vol}");
        assert_eq!(mesh["xyz"], json!([0.0, 0.0, 0.1825]));
        // Not found: left out, the rest still sent.
        config.robot.config.urdf = dir.join("elsewhere/robot.urdf");
        let q = page(&config);
        assert_eq!(shapes(&q).len(), shapes(&p).len() - 1);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
