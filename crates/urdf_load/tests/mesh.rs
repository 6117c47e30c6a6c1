//! Mesh files and URIs: a unit cube in every format against its closed-form volume, cut and
//! random bytes refused without a panic, URIs looked up in the documented order, and every
//! mesh file that example-robot-data ships read (777: 410 STL, 286 COLLADA, 81 OBJ).

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use urdf_load::mesh::{MeshSearch, parse_dae, parse_obj, parse_stl, read_mesh};
use urdf_load::{Mesh, MeshError};

#[path = "support/robot_data.rs"]
mod data;

/// The 12 outward-wound triangles of the unit cube [0, 1]³.
fn cube() -> Vec<[[f64; 3]; 3]> {
    let c = |i: usize| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
    let quads =
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    quads.iter().flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]]).collect()
}

fn binary_stl(tris: &[[[f64; 3]; 3]]) -> Vec<u8> {
    // A header starting with "solid", as some exporters write: still binary by its length.
    let mut b = b"solid but binary".to_vec();
    b.resize(80, b' ');
    b.extend((tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend([0u8; 12]);
        t.iter().flatten().for_each(|x| b.extend((*x as f32).to_le_bytes()));
        b.extend([0u8; 2]);
    }
    b
}

fn ascii_stl(tris: &[[[f64; 3]; 3]]) -> String {
    let mut s = String::from("solid cube\n");
    for t in tris {
        s += "facet normal 0 0 1\n  outer loop\n";
        for v in t {
            s += &format!("    vertex {:e} {:e} {:e}\n", v[0], v[1], v[2]);
        }
        s += "  endloop\nendfacet\n";
    }
    s + "endsolid cube\n"
}

fn check_unit_cube(m: &Mesh, what: &str) {
    assert_eq!((m.vertices.len(), m.triangles.len()), (8, 12), "{what}: welded cube");
    assert!(m.is_closed(), "{what}");
    assert!((m.volume() - 1.0).abs() < 1e-12, "{what}: volume {}", m.volume());
}

#[test]
fn a_unit_cube_reads_the_same_in_every_format() {
    check_unit_cube(&parse_stl(&binary_stl(&cube())).unwrap(), "binary STL");
    check_unit_cube(&parse_stl(ascii_stl(&cube()).as_bytes()).unwrap(), "ASCII STL");
    // OBJ: 8 vertices, quads with texture and normal indices, some negative.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\nvn 0 0 1\n\
               f 1/1/1 3/1/1 4/1/1 2/1/1\nf 5//1 6//1 8//1 7//1\nf 1 2 6 5\nf 3 7 8 4\nf -8 -4 -2 -6\nf 2 4 8 6\n";
    check_unit_cube(&parse_obj(obj).unwrap(), "OBJ");
    // COLLADA: a <polylist> of quads in millimetres, an interleaved NORMAL input, and a node
    // that turns it a quarter about z then shifts it: the volume is unchanged, the corners
    // move as composed.
    let pos = [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1]
        .map(|x| (x * 1000).to_string())
        .join(" ");
    let quads =
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let p: Vec<String> = quads.iter().flatten().map(|i| format!("{i} 0")).collect();
    let dae = format!(
        r##"<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit meter="0.001"/></asset>
<library_geometries><geometry id="box"><mesh>
<source id="pos"><float_array id="pos-a" count="24">{pos}</float_array><technique_common><accessor source="#pos-a" count="8" stride="3"/></technique_common></source>
<source id="nrm"><float_array id="nrm-a" count="3">0 0 1</float_array></source>
<vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
<polylist count="6"><input semantic="VERTEX" source="#verts" offset="0"/><input semantic="NORMAL" source="#nrm" offset="1"/>
<vcount>4 4 4 4 4 4</vcount><p>{p}</p></polylist>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node><translate>2000 0 0</translate><rotate>0 0 1 90</rotate>
<node><instance_geometry url="#box"/></node></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene></COLLADA>"##,
        p = p.join(" ")
    );
    let m = parse_dae(&dae).unwrap();
    check_unit_cube(&m, "DAE");
    // Corner (1000, 0, 0) mm: turned to (0, 1000, 0), shifted to (2000, 1000, 0) mm = (2, 1, 0)
    // m; corner (0, 0, 1000) mm ends at (2, 0, 1) m.
    let has = |p: [f64; 3]| m.vertices.iter().any(|v| (0..3).all(|k| (v[k] - p[k]).abs() < 1e-12));
    assert!(has([2.0, 1.0, 0.0]) && has([2.0, 0.0, 1.0]), "{:?}", m.vertices);
}

#[test]
fn scale_mirrors_keep_the_volume_positive() {
    let m = parse_stl(&binary_stl(&cube())).unwrap().scaled([2.0, -3.0, 0.5]);
    assert!(m.is_closed());
    assert!((m.volume() - 3.0).abs() < 1e-12, "{}", m.volume());
}

#[test]
fn bad_files_are_errors() {
    let cases: Vec<(&str, Result<Mesh, String>)> = vec![
        ("empty", parse_stl(b"")),
        ("no triangles", parse_stl(&binary_stl(&[]))),
        ("cut header", parse_stl(&binary_stl(&cube())[..60])),
        ("NaN", parse_stl(ascii_stl(&cube()).replacen("vertex 0e0", "vertex NaN", 1).as_bytes())),
        ("inf", parse_obj("v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")),
        ("index 0", parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")),
        ("forward index", parse_obj("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n")),
        ("two-vertex face", parse_obj("v 0 0 0\nv 1 0 0\nf 1 2\n")),
        ("no faces", parse_obj("v 0 0 0\n")),
        ("not COLLADA", parse_dae("<robot/>")),
        ("bad XML", parse_dae("<COLLADA><library_geometries>")),
        ("dae index", parse_dae(&dae_with("0 1 9"))),
        ("dae cut <p>", parse_dae(&dae_with("0 1"))),
    ];
    for (what, r) in cases {
        assert!(r.is_err(), "{what}: {r:?}");
    }
}

fn dae_with(p: &str) -> String {
    format!(
        r##"<COLLADA><library_geometries><geometry id="g"><mesh>
<source id="s"><float_array count="9">0 0 0 1 0 0 0 1 0</float_array></source>
<vertices id="v"><input semantic="POSITION" source="#s"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>{p}</p></triangles>
</mesh></geometry></library_geometries></COLLADA>"##
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// Every cut of a binary STL is refused (its length no longer matches its count).
    #[test]
    fn a_cut_binary_stl_is_refused(cut in 0usize..684) {
        let b = binary_stl(&cube());
        prop_assert!(cut < b.len());
        prop_assert!(parse_stl(&b[..cut]).is_err());
    }

    /// Every cut of an ASCII STL before its `endsolid` is refused.
    #[test]
    fn a_cut_ascii_stl_is_refused(frac in 0.0f64..1.0) {
        let s = ascii_stl(&cube());
        let end = s.find("endsolid").unwrap();
        let cut = (frac * end as f64) as usize;
        prop_assert!(parse_stl(&s.as_bytes()[..cut]).is_err());
    }

    /// Arbitrary bytes, and a valid file with bytes flipped, never panic any reader.
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..800), at in 0usize..684, x in any::<u8>()) {
        let _ = parse_stl(&bytes);
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_obj(&text);
        let _ = parse_dae(&text);
        let mut b = binary_stl(&cube());
        b[at] ^= x;
        if let Ok(m) = parse_stl(&b) {
            prop_assert!(m.vertices.iter().flatten().all(|v| v.is_finite()));
        }
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("urdf-load-mesh-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn touch(p: &Path) {
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(p, b"").unwrap();
}

#[test]
fn uris_are_looked_up_in_the_documented_order() {
    let d = temp_dir("resolve");
    let urdf_dir = d.join("share/pkg/robots");
    touch(&d.join("second/pkg/m/a.stl"));
    touch(&d.join("third/pkg/m/a.stl"));
    touch(&d.join("share/pkg/m/b.stl"));
    touch(&d.join("pkg/m/c.stl"));
    touch(&urdf_dir.join("rel/d.obj"));
    let search = MeshSearch::new(
        Some(&urdf_dir),
        &[d.join("first"), d.join("second"), d.join("third"), d.join("pkg")],
    );
    // The first search folder that has it.
    assert_eq!(search.resolve("package://pkg/m/a.stl").unwrap(), d.join("second/pkg/m/a.stl"));
    // A search folder named like the package is the package.
    assert_eq!(search.resolve("package://pkg/m/c.stl").unwrap(), d.join("pkg/m/c.stl"));
    // Last, an ancestor of the URDF named like the package.
    assert_eq!(search.resolve("package://pkg/m/b.stl").unwrap(), d.join("share/pkg/m/b.stl"));
    assert_eq!(search.resolve("rel/d.obj").unwrap(), urdf_dir.join("rel/d.obj"));
    let abs = urdf_dir.join("rel/d.obj");
    assert_eq!(search.resolve(&format!("file://{}", abs.display())).unwrap(), abs);
    assert_eq!(search.resolve(&abs.display().to_string()).unwrap(), abs);
    // Not found: every path tried, in order.
    match search.resolve("package://pkg/m/none.stl") {
        Err(MeshError::NotFound { tried, .. }) => assert_eq!(
            tried,
            [
                d.join("first/pkg/m/none.stl"),
                d.join("second/pkg/m/none.stl"),
                d.join("third/pkg/m/none.stl"),
                d.join("pkg/pkg/m/none.stl"),
                d.join("pkg/m/none.stl"),
                d.join("share/pkg/m/none.stl"),
            ]
        ),
        other => panic!("{other:?}"),
    }
    for bad in ["package://", "package://pkg", "http://x/y.stl", ""] {
        assert!(matches!(search.resolve(bad), Err(MeshError::BadUri { .. })), "{bad}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn every_mesh_file_of_example_robot_data_reads() {
    let root = data::robots_dir();
    let mut files = Vec::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        let mut entries: Vec<PathBuf> =
            std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                stack.push(p);
            } else if p
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| ["stl", "obj", "dae"].contains(&e.to_ascii_lowercase().as_str()))
            {
                files.push(p);
            }
        }
    }
    let mut failed = Vec::new();
    for f in &files {
        match read_mesh(f) {
            Ok(m) => assert!(m.vertices.iter().flatten().all(|x| x.is_finite())),
            Err(e) => failed.push(e.to_string()),
        }
    }
    eprintln!("{} mesh files read, {} refused", files.len() - failed.len(), failed.len());
    assert!(files.len() > 100, "{} files", files.len());
    assert!(failed.is_empty(), "{failed:#?}");
}
