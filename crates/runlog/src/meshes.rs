//! The robot's mesh visuals as their convex hulls, as the viewers draw them: the cockpit page
//! (`/cockpit.json`) and the log's `/scene/robot` for Foxglove. Meshes are found as the Rapier
//! world finds them (`[simulation] package_path`, `ROS_PACKAGE_PATH`, the URDF's folders); a
//! hull is a few hundred triangles where the file may hold 100 000, the solid the world
//! collides with when the mesh is a collision mesh of one hull.

use controller::Config;
use urdf_load::MeshSearch;

use crate::LinkMesh;

/// The robot's URDF as urdf-rs reads it, visuals included; a URDF whose visual elements it
/// refuses (an empty texture: the model reads it without them, `urdf_load`) comes without
/// its visuals, and the viewers draw its collisions.
pub fn read_urdf(config: &Config) -> Result<urdf_rs::Robot, String> {
    match urdf_rs::read_from_string(&config.robot.urdf) {
        Ok(r) => Ok(r),
        Err(_) => urdf_load::read(&config.robot.urdf)
            .map(|r| r.robot)
            .map_err(|e| format!("the robot's URDF: {e}")),
    }
}

/// Where the robot's meshes are looked for.
fn mesh_search(config: &Config) -> MeshSearch {
    let cfg = &config.robot.config;
    MeshSearch::new(cfg.urdf.parent(), &cfg.package_path).with_ros_package_path()
}

/// The convex hull of a mesh file (`scale` applied): vertices (m) and counter-clockwise
/// triangles.
fn mesh_hull(
    filename: &str,
    scale: [f64; 3],
    search: &MeshSearch,
) -> Result<sim_rapier::ConvexPart, String> {
    let mesh = urdf_load::mesh::load(filename, scale, search, None).map_err(|e| e.to_string())?;
    sim_rapier::mesh_hull(&mesh).map_err(|e| e.to_string())
}

/// A visual's colour: its own, else its named material's, else a light grey.
pub fn colour(m: Option<&urdf_rs::Material>, materials: &[urdf_rs::Material]) -> [f64; 4] {
    let named =
        |name: &str| materials.iter().find(|g| g.name == name).and_then(|g| g.color.clone());
    m.and_then(|m| m.color.clone().or_else(|| named(&m.name)))
        .map(|c| c.rgba.0)
        .unwrap_or([0.75, 0.76, 0.78, 1.0])
}

/// Every mesh visual of the robot (a link without visuals: its mesh collisions, grey) as
/// its hull, for `/scene/robot`. Foxglove draws the URDF's primitives from
/// `/robot_description` itself; it cannot fetch `package://` meshes. A mesh that cannot be
/// found or read is left out with a warning on stderr.
pub fn robot_meshes(config: &Config) -> Vec<LinkMesh> {
    let Ok(robot) = read_urdf(config) else { return Vec::new() };
    let search = mesh_search(config);
    let mut out = Vec::new();
    for link in &robot.links {
        let shapes: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry, [f64; 4])> = if link.visual.is_empty()
        {
            let grey = colour(None, &[]);
            link.collision.iter().map(|c| (&c.origin, &c.geometry, grey)).collect()
        } else {
            link.visual
                .iter()
                .map(|v| (&v.origin, &v.geometry, colour(v.material.as_ref(), &robot.materials)))
                .collect()
        };
        for (origin, geometry, rgba) in shapes {
            let urdf_rs::Geometry::Mesh { filename, scale } = geometry else { continue };
            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
            match mesh_hull(filename, scale, &search) {
                Ok(sim_rapier::ConvexPart { vertices, triangles }) => {
                    let [r, p, y] = origin.rpy.0;
                    let q = nalgebra::UnitQuaternion::from_euler_angles(r, p, y);
                    let q = q.quaternion();
                    out.push(LinkMesh {
                        link: link.name.clone(),
                        position: origin.xyz.0,
                        orientation: [q.i, q.j, q.k, q.w],
                        vertices,
                        triangles,
                        rgba: rgba.map(|c| c as f32),
                    });
                }
                Err(e) => eprintln!("warning: /scene/robot: mesh left out: {e}"),
            }
        }
    }
    out
}
