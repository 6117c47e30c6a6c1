//! The third-party humanoid URDFs the tests load: PyPI `example-robot-data==6.0.0` (BSD-3),
//! installed into `.venv` by `./scripts/test` (from requirements-dev.txt) and never vendored.
//! Shared by the tests of urdf_load, wbik and sim_rapier (`#[path]`).

#![allow(dead_code)]

use std::path::PathBuf;

/// TALOS (PAL Robotics): `<mimic>` on fixed gripper joints.
pub const TALOS: &str = "talos_data/robots/talos_reduced.urdf";
/// Unitree G1, 29 joints.
pub const G1: &str = "g1_description/urdf/g1_29dof_rev_1_0.urdf";
/// Romeo (Aldebaran) with hands: 22 finger joints mimic their hand joint.
pub const ROMEO: &str = "romeo_description/urdf/romeo.urdf";
/// Romeo, LAAS's reduced file: empty `<texture/>` elements and 5 non-physical inertias.
pub const ROMEO_LAAS_SMALL: &str = "romeo_description/urdf/romeo_laas_small.urdf";

/// The package's `robots/` folder: `$EXAMPLE_ROBOT_DATA`, else the one in the workspace's
/// `.venv`. Panics with what to do when it is missing: these tests must not skip.
pub fn robots_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("EXAMPLE_ROBOT_DATA") {
        return PathBuf::from(d);
    }
    // The workspace's `.venv`: above a crate's folder, or in the root package's own.
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let lib = manifest
        .ancestors()
        .map(|d| d.join(".venv/lib"))
        .find(|d| d.is_dir())
        .unwrap_or_else(|| manifest.join("../../.venv/lib"));
    let found = std::fs::read_dir(&lib).ok().and_then(|dir| {
        dir.flatten()
            .map(|e| e.path().join("site-packages/cmeel.prefix/share/example-robot-data/robots"))
            .find(|p| p.is_dir())
    });
    found.unwrap_or_else(|| {
        panic!(
            "example-robot-data 6.0.0 is not installed in {}: run ./scripts/test, or \
             `.venv/bin/pip install -r requirements-dev.txt` (or set EXAMPLE_ROBOT_DATA to \
             its robots/ folder)",
            lib.display()
        )
    })
}

/// The path and text of one of the package's URDFs.
pub fn urdf(relative: &str) -> (PathBuf, String) {
    let path = robots_dir().join(relative);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (example-robot-data 6.0.0 expected)", path.display()));
    (path, text)
}

/// Total mass summed straight from the XML (every `<link><inertial><mass value>`), read with
/// xml-rs events: a route independent of urdf-rs and of any model building.
pub fn xml_total_mass(text: &str) -> f64 {
    use xml::reader::{EventReader, XmlEvent};
    let mut path: Vec<String> = Vec::new();
    let mut total = 0.0;
    for e in EventReader::new(text.as_bytes()) {
        match e.expect("well-formed XML") {
            XmlEvent::StartElement { name, attributes, .. } => {
                path.push(name.local_name);
                let p: Vec<&str> = path.iter().map(String::as_str).collect();
                if p.len() == 4 && p[1..] == ["link", "inertial", "mass"] {
                    let v = attributes.iter().find(|a| a.name.local_name == "value").unwrap();
                    total += v.value.trim().parse::<f64>().unwrap();
                }
            }
            XmlEvent::EndElement { .. } => {
                path.pop();
            }
            _ => {}
        }
    }
    total
}
