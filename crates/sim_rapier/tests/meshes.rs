//! Collision meshes in the world: hand-made cubes in STL, OBJ and COLLADA give the closed-form
//! hull volume; a concave mesh is decomposed; TALOS's and G1's worlds hold every collision,
//! and each hull bounds its mesh's vertices (read here by the test's own STL reader and
//! placed by the test's own reading of the URDF); a missing mesh names file, line and paths.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use sim_rapier::{CollisionShape, Scene, SimError, SimSettings, SimSettingsBuilder, Urdf, World};

#[path = "../../urdf_load/tests/support/robot_data.rs"]
mod data;

/// A fresh folder for one test's files.
fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("headsteer-meshes-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The 12 outward-wound triangles of the cube [lo, hi]³.
fn cube(lo: f64, hi: f64) -> Vec<[[f64; 3]; 3]> {
    let c = |i: usize| {
        [
            if i & 1 == 0 { lo } else { hi },
            if i & 2 == 0 { lo } else { hi },
            if i & 4 == 0 { lo } else { hi },
        ]
    };
    // Faces as corner quads, counter-clockwise seen from outside.
    let quads =
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    quads.iter().flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]]).collect()
}

fn binary_stl(tris: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend((tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend([0u8; 12]);
        for v in t {
            for x in v {
                b.extend((*x as f32).to_le_bytes());
            }
        }
        b.extend([0u8; 2]);
    }
    b
}

fn ascii_stl(tris: &[[[f64; 3]; 3]]) -> String {
    let mut s = String::from("solid cube\n");
    for t in tris {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for v in t {
            s += &format!("      vertex {} {} {}\n", v[0], v[1], v[2]);
        }
        s += "    endloop\n  endfacet\n";
    }
    s + "endsolid cube\n"
}

fn obj(tris: &[[[f64; 3]; 3]]) -> String {
    let mut s = String::from("# cube\n");
    for t in tris {
        for v in t {
            s += &format!("v {} {} {}\n", v[0], v[1], v[2]);
        }
    }
    for k in 0..tris.len() {
        s += &format!("f {} {} {}\n", 3 * k + 1, 3 * k + 2, 3 * k + 3);
    }
    s
}

/// COLLADA in centimetres, the cube's corners given in a node moved by a translation.
fn dae(tris: &[[[f64; 3]; 3]], shift_cm: [f64; 3]) -> String {
    let pos: Vec<String> =
        tris.iter().flatten().flat_map(|v| v.iter().map(|x| format!("{}", x * 100.0))).collect();
    let idx: Vec<String> = (0..3 * tris.len()).map(|i| i.to_string()).collect();
    format!(
        r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.01" name="centimeter"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="{n}">{pos}</float_array>
      <technique_common><accessor source="#pa" count="{m}" stride="3"/></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="{t}"><input semantic="VERTEX" source="#v" offset="0"/><p>{idx}</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node><translate>{sx} {sy} {sz}</translate>
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##,
        n = pos.len(),
        m = pos.len() / 3,
        t = tris.len(),
        pos = pos.join(" "),
        idx = idx.join(" "),
        sx = shift_cm[0],
        sy = shift_cm[1],
        sz = shift_cm[2],
    )
}

/// A base with a box and two feet; `collisions` are extra `<collision>` elements of the base.
fn urdf_with(collisions: &str) -> String {
    let inertial = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
    format!(
        r#"<robot name="m">
  <link name="base">{inertial}
{collisions}
  </link>
  <link name="lf">{inertial}<collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="rf">{inertial}<collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="lj" type="revolute"><parent link="base"/><child link="lf"/><origin xyz="0 0.1 -0.2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="50" velocity="1"/></joint>
  <joint name="rj" type="revolute"><parent link="base"/><child link="rf"/><origin xyz="0 -0.1 -0.2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="50" velocity="1"/></joint>
</robot>"#
    )
}

fn mesh_collision(uri: &str, scale: &str, xyz: &str) -> String {
    format!(
        r#"    <collision><origin xyz="{xyz}" rpy="0.1 0.2 0.3"/><geometry><mesh filename="{uri}" scale="{scale}"/></geometry></collision>"#
    )
}

fn build(path: &Path, package_path: &[PathBuf]) -> Result<World, SimError> {
    let settings = SimSettings::builder().feet("lf", "rf").package_path(package_path).build()?;
    let base = Isometry3::translation(0.0, 0.0, 2.0);
    World::new(Urdf::File(path), settings, &BTreeMap::new(), &base, &Scene::empty())
}

/// Volume of a closed convex part by the divergence theorem (f64), independent of parry's.
fn part_volume(p: &sim_rapier::ConvexPart) -> f64 {
    let v = |i: u32| Vector3::from(p.vertices[i as usize]);
    p.triangles.iter().map(|t| v(t[0]).dot(&v(t[1]).cross(&v(t[2])))).sum::<f64>() / 6.0
}

#[test]
fn a_unit_cube_in_every_format_gives_the_closed_form_hull_volume() {
    let d = temp_dir("cube");
    let unit = cube(-0.5, 0.5);
    std::fs::write(d.join("cube_bin.stl"), binary_stl(&unit)).unwrap();
    std::fs::write(d.join("cube_ascii.STL"), ascii_stl(&unit)).unwrap();
    std::fs::write(d.join("cube.obj"), obj(&unit)).unwrap();
    // The corners 1 m apart after the unit (cm → m), moved by 30 cm: the hull is the same cube.
    std::fs::write(d.join("cube.dae"), dae(&unit, [30.0, 0.0, 0.0])).unwrap();
    let pkg = d.join("share/mypkg/meshes");
    std::fs::create_dir_all(&pkg).unwrap();
    std::fs::write(pkg.join("cube.stl"), binary_stl(&unit)).unwrap();
    let scale = [0.2, 0.3, 0.1];
    let s = "0.2 0.3 0.1";
    let collisions = [
        mesh_collision("cube_bin.stl", s, "0 0 0"),
        mesh_collision("cube_ascii.STL", s, "0.1 0 0"),
        mesh_collision(&format!("file://{}", d.join("cube.obj").display()), s, "0 0.1 0"),
        mesh_collision("cube.dae", s, "0 0 0.1"),
        mesh_collision("package://mypkg/meshes/cube.stl", s, "0.1 0.1 0"),
        mesh_collision("cube_bin.stl", "0.2 -0.3 0.1", "0 0 0"), // mirrored
    ]
    .join("\n");
    let path = d.join("robot.urdf");
    std::fs::write(&path, urdf_with(&collisions)).unwrap();
    let w = build(&path, &[d.join("share")]).unwrap_or_else(|e| panic!("{e}"));
    let meshes: Vec<CollisionShape> =
        w.collision_shapes().into_iter().filter(|s| s.kind == "mesh").collect();
    assert_eq!(meshes.len(), 6);
    let exact = scale.iter().product::<f64>(); // 1 m³ · scale³ components
    for (k, m) in meshes.iter().enumerate() {
        assert_eq!(m.convex_parts.len(), 1, "mesh {k}: a cube is one hull");
        let v = part_volume(&m.convex_parts[0]);
        assert!((v - exact).abs() < 1e-6 * exact, "mesh {k}: hull volume {v} vs {exact}");
        assert!((m.volume - exact).abs() < 1e-5 * exact, "mesh {k}: parry volume {}", m.volume);
        // The hull's extent is the scaled cube's (the DAE's too: its node shift is inside
        // the mesh, hence in the shape's own frame, 0.3 m · 0.2 along x).
        let shift = if k == 3 { 0.3 * scale[0] } else { 0.0 };
        for axis in 0..3 {
            let c: Vec<f64> = m.convex_parts[0].vertices.iter().map(|p| p[axis]).collect();
            let (lo, hi) = c.iter().fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
            let half = scale[axis].abs() / 2.0;
            let s = if axis == 0 { shift } else { 0.0 };
            assert!((lo - (s - half)).abs() < 1e-7 && (hi - (s + half)).abs() < 1e-7);
        }
    }
    // The collision origin is the shape's pose (rpy 0.1 0.2 0.3, xyz as written).
    let r = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let p = &meshes[1].pose_in_link;
    assert!((p.translation.vector - Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-12);
    assert!(p.rotation.angle_to(&r) < 1e-12);
    let _ = std::fs::remove_dir_all(&d);
}

/// An L-shaped prism (arms 3 m long, 0.4 m wide, 1 m tall): its hull is 2.5 times its volume,
/// so it is decomposed.
fn l_prism() -> Vec<[[f64; 3]; 3]> {
    let poly = [[0.0, 0.0], [3.0, 0.0], [3.0, 0.4], [0.4, 0.4], [0.4, 3.0], [0.0, 3.0]];
    let at = |i: usize, z: f64| [poly[i][0], poly[i][1], z];
    let mut t = Vec::new();
    // Fans from the corner (0, 0), from which the L is star-shaped.
    for k in 1..5 {
        t.push([at(0, 0.0), at(k + 1, 0.0), at(k, 0.0)]);
        t.push([at(0, 1.0), at(k, 1.0), at(k + 1, 1.0)]);
    }
    for k in 0..6 {
        let n = (k + 1) % 6;
        t.push([at(k, 0.0), at(n, 0.0), at(n, 1.0)]);
        t.push([at(k, 0.0), at(n, 1.0), at(k, 1.0)]);
    }
    t
}

#[test]
fn a_concave_mesh_is_decomposed_into_tighter_parts() {
    let d = temp_dir("concave");
    std::fs::write(d.join("l.stl"), binary_stl(&l_prism())).unwrap();
    let path = d.join("robot.urdf");
    std::fs::write(&path, urdf_with(&mesh_collision("l.stl", "0.1 0.1 0.1", "0 0 0"))).unwrap();
    let w = build(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    let m = w.collision_shapes().into_iter().find(|s| s.kind == "mesh").unwrap();
    // Closed forms, scaled by 0.1³: the L's area 3·0.4 + 2.6·0.4 = 2.24 m², its hull's
    // 9 − 2.6²/2 = 5.62 m², both 1 m tall.
    let (solid, hull) = (2.24e-3, 5.62e-3);
    assert!(m.convex_parts.len() > 1, "{} parts", m.convex_parts.len());
    let total: f64 = m.convex_parts.iter().map(part_volume).sum();
    assert!(total < 0.8 * hull, "parts {total} m³, hull {hull} m³");
    assert!(total > 0.9 * solid, "parts {total} m³ cover less than the solid {solid} m³");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_missing_mesh_names_the_urdf_the_line_and_the_paths_tried() {
    let d = temp_dir("missing");
    let path = d.join("robot.urdf");
    std::fs::write(&path, urdf_with(&mesh_collision("package://nopkg/m/x.stl", "1 1 1", "0 0 0")))
        .unwrap();
    let e = build(&path, &[d.join("a"), d.join("b")]).unwrap_err().to_string();
    // The <mesh> is on line 3 (counted in `urdf_with`), column 76.
    for part in [
        path.display().to_string(),
        "line 3".into(),
        r#"<mesh> in <link name="base">"#.into(),
        "package://nopkg/m/x.stl".into(),
        d.join("a/nopkg/m/x.stl").display().to_string(),
        d.join("b/nopkg/m/x.stl").display().to_string(),
    ] {
        assert!(e.contains(&part), "'{part}' missing from: {e}");
    }
    // Bad files are errors too, never panics.
    for (name, bytes) in [
        ("cut.stl", binary_stl(&cube(0.0, 1.0))[..500].to_vec()),
        ("nan.stl", ascii_stl(&cube(0.0, 1.0)).replacen("vertex 0", "vertex nan", 1).into_bytes()),
        ("empty.obj", b"# nothing\n".to_vec()),
        ("flat.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec()),
    ] {
        std::fs::write(d.join(name), bytes).unwrap();
        std::fs::write(&path, urdf_with(&mesh_collision(name, "1 1 1", "0 0 0"))).unwrap();
        let e = build(&path, &[]).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains("line 3"), "{e}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// The test's own reading of one `<collision>`: link, origin, mesh file and scale.
struct Collision {
    link: String,
    origin: Isometry3<f64>,
    mesh: Option<(String, [f64; 3])>,
}

fn collisions(text: &str) -> Vec<Collision> {
    use xml::reader::{EventReader, XmlEvent};
    let nums = |s: &str| -> Vec<f64> { s.split_whitespace().map(|x| x.parse().unwrap()).collect() };
    let mut out: Vec<Collision> = Vec::new();
    let (mut link, mut path) = (String::new(), Vec::<String>::new());
    for e in EventReader::new(text.as_bytes()) {
        match e.unwrap() {
            XmlEvent::StartElement { name, attributes, .. } => {
                let get = |k: &str| {
                    attributes.iter().find(|a| a.name.local_name == k).map(|a| a.value.clone())
                };
                let n = name.local_name;
                path.push(n.clone());
                let p: Vec<&str> = path.iter().map(String::as_str).collect();
                match p[1..] {
                    ["link"] => link = get("name").unwrap(),
                    ["link", "collision"] => out.push(Collision {
                        link: link.clone(),
                        origin: Isometry3::identity(),
                        mesh: None,
                    }),
                    ["link", "collision", "origin"] => {
                        let xyz = get("xyz").map_or(vec![0.0; 3], |s| nums(&s));
                        let rpy = get("rpy").map_or(vec![0.0; 3], |s| nums(&s));
                        out.last_mut().unwrap().origin = Isometry3::from_parts(
                            Translation3::new(xyz[0], xyz[1], xyz[2]),
                            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                        );
                    }
                    ["link", "collision", "geometry", "mesh"] => {
                        let s = get("scale").map_or(vec![1.0; 3], |s| nums(&s));
                        out.last_mut().unwrap().mesh =
                            Some((get("filename").unwrap(), [s[0], s[1], s[2]]));
                    }
                    _ => {}
                }
            }
            XmlEvent::EndElement { .. } => {
                path.pop();
            }
            _ => {}
        }
    }
    out
}

/// The vertices of an STL file (binary, or ASCII `vertex` lines), as f32 values.
fn stl_vertices(bytes: &[u8]) -> Vec<[f32; 3]> {
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    if bytes.len() == 84 + 50 * n {
        let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
        return (0..n)
            .flat_map(|t| (0..3).map(move |v| 84 + 50 * t + 12 + 12 * v))
            .map(|o| [f(o), f(o + 4), f(o + 8)])
            .collect();
    }
    std::str::from_utf8(bytes)
        .unwrap()
        .lines()
        .filter_map(|l| l.trim().strip_prefix("vertex "))
        .map(|l| {
            let v: Vec<f32> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// The outward face planes (unit normal, offset) of a convex part placed by `pose`.
fn planes(part: &sim_rapier::ConvexPart, pose: &Isometry3<f64>) -> Vec<(Vector3<f64>, f64)> {
    let v = |i: u32| pose * Point3::from(part.vertices[i as usize]);
    part.triangles
        .iter()
        .filter_map(|t| {
            let (a, b, c) = (v(t[0]), v(t[1]), v(t[2]));
            let n = (b - a).cross(&(c - a));
            (n.norm() > 1e-18).then(|| {
                let n = n.normalize();
                (n, n.dot(&a.coords))
            })
        })
        .collect()
}

/// How far `p` is outside the convex part given by its planes (≤ 0 inside).
fn outside(planes: &[(Vector3<f64>, f64)], p: &Point3<f64>) -> f64 {
    planes.iter().map(|(n, d)| n.dot(&p.coords) - d).fold(f64::MIN, f64::max)
}

/// Builds `relative`'s world and checks every collision against the test's own reading.
/// The world of one of example-robot-data's URDFs with `settings` (feet and the package
/// folder set here), standing 1.5 m up.
fn package_world(relative: &str, feet: [&str; 2], settings: SimSettingsBuilder) -> World {
    let (path, _) = data::urdf(relative);
    // `package://example-robot-data/…` is the folder `share/example-robot-data`.
    let share = data::robots_dir().join("../..");
    let settings =
        settings.feet(feet[0], feet[1]).package_path(std::slice::from_ref(&share)).build().unwrap();
    let base = Isometry3::translation(0.0, 0.0, 1.5);
    World::new(Urdf::File(&path), settings, &BTreeMap::new(), &base, &Scene::empty())
        .unwrap_or_else(|e| panic!("{e}"))
}

fn third_party(relative: &str, feet: [&str; 2]) -> (usize, usize, f64) {
    let (_, text) = data::urdf(relative);
    let share = data::robots_dir().join("../..");
    let shapes = package_world(relative, feet, SimSettings::builder()).collision_shapes();
    let mine = collisions(&text);
    assert_eq!(shapes.len(), mine.len(), "one shape per <collision>");
    let (mut meshes, mut decomposed, mut worst) = (0, 0, f64::MIN);
    for (s, c) in shapes.iter().zip(&mine) {
        assert_eq!(s.link, c.link);
        let Some((uri, scale)) = &c.mesh else {
            assert_ne!(s.kind, "mesh");
            continue;
        };
        assert_eq!(s.kind, "mesh");
        meshes += 1;
        // The shape's pose in its link is the collision origin (fixed links merged into
        // their body change nothing here).
        let d = s.pose_in_link.inverse() * c.origin;
        assert!(d.translation.vector.norm() < 1e-12 && d.rotation.angle() < 1e-12);
        let file = share.join(uri.strip_prefix("package://").unwrap());
        let bytes = std::fs::read(&file).unwrap();
        // Scaled as the world does, then rounded to f32 (Rapier's precision), then placed.
        let mut corners = stl_vertices(&bytes);
        corners.sort_by(|a, b| a.partial_cmp(b).unwrap());
        corners.dedup();
        let points: Vec<Point3<f64>> = corners
            .iter()
            .map(|v| {
                let sv = [0, 1, 2].map(|k| f64::from((f64::from(v[k]) * scale[k]) as f32));
                c.origin * Point3::from(sv)
            })
            .collect();
        let parts: Vec<_> = s.convex_parts.iter().map(|p| planes(p, &s.pose_in_link)).collect();
        let out = points
            .iter()
            .map(|p| parts.iter().map(|part| outside(part, p)).fold(f64::MAX, f64::min))
            .fold(f64::MIN, f64::max);
        // Every vertex inside the hull, or inside one of the decomposition's parts, to 0.1 µm
        // (an f64 hull of the f32 points; thin faces leave up to 15 nm on G1, 5e-17 m on TALOS;
        // parry's own f32 hull left 0.4 µm).
        assert!(
            out <= 1e-7,
            "{uri}: a vertex {out:.2e} m outside ({} parts)",
            s.convex_parts.len()
        );
        worst = worst.max(out);
        if s.convex_parts.len() > 1 {
            decomposed += 1;
            let total: f64 = s.convex_parts.iter().map(part_volume).sum();
            eprintln!("{uri}: {} parts, {total:.3e} m³ in all", s.convex_parts.len());
        }
    }
    (meshes, decomposed, worst)
}

#[test]
fn talos_world_holds_every_collision_and_its_hulls_bound_the_meshes() {
    let (meshes, decomposed, worst) =
        third_party(data::TALOS, ["leg_left_6_link", "leg_right_6_link"]);
    eprintln!(
        "TALOS: {meshes} meshes, {decomposed} decomposed, worst vertex {worst:.2e} m outside its hull"
    );
    assert_eq!(meshes, 47);
}

#[test]
fn g1_world_holds_every_collision_and_its_hulls_bound_the_meshes() {
    let (meshes, decomposed, worst) =
        third_party(data::G1, ["left_ankle_roll_link", "right_ankle_roll_link"]);
    eprintln!(
        "G1: {meshes} meshes, {decomposed} decomposed, worst vertex {worst:.2e} m outside its hull"
    );
    assert_eq!(meshes, 24);
}

/// A world of `relative` with sole rectangles on `feet` (at `z` in each link, 0.2 × 0.1 m).
fn with_soles(relative: &str, feet: [&str; 2], z: f64, flat: bool) -> Vec<CollisionShape> {
    let sole = |link: &str| sim_rapier::Sole {
        link: link.into(),
        pose: Isometry3::translation(0.01, 0.0, z),
        length: 0.2,
        width: 0.1,
    };
    let settings = SimSettings::builder().soles([sole(feet[0]), sole(feet[1])]).flat_soles(flat);
    package_world(relative, feet, settings).collision_shapes()
}

#[test]
fn mesh_feet_get_a_flat_plate_of_their_sole_and_primitive_feet_do_not() {
    // TALOS's foot: the underside of its collision mesh, read from the file here.
    let share = data::robots_dir().join("../..");
    let stl = share.join("example-robot-data/robots/talos_data/meshes/v2/ankle_X_collision.stl");
    let v = stl_vertices(&std::fs::read(stl).unwrap());
    let z = v.iter().map(|p| f64::from(p[2])).fold(f64::INFINITY, f64::min);
    let feet = ["leg_left_6_link", "leg_right_6_link"];
    let plain = with_soles(data::TALOS, feet, z, false);
    let flat = with_soles(data::TALOS, feet, z, true);
    assert_eq!(flat.len(), plain.len() + 2, "one plate a foot");
    for (plate, link) in flat[plain.len()..].iter().zip(feet) {
        assert_eq!((plate.kind, plate.link.as_str()), ("box", link));
        // 1 cm thick, its underside on the sole plane, centred on the sole.
        let underside = plate.pose_in_link * Point3::new(0.0, 0.0, -0.005);
        assert!((underside - Point3::new(0.01, 0.0, z)).norm() < 1e-12, "{underside}");
        assert!(plate.pose_in_link.rotation.angle() < 1e-12);
        assert!((plate.volume - 0.2 * 0.1 * 0.01).abs() < 1e-9, "{}", plate.volume);
    }
    // G1's feet are four spheres each: taken as modelled.
    let g1 = ["left_ankle_roll_link", "right_ankle_roll_link"];
    let spheres = with_soles(data::G1, g1, -0.035, true);
    assert!(!spheres.iter().any(|s| s.kind == "box" && g1.contains(&s.link.as_str())));
}
