//! Time to build a robot's Rapier world, collision meshes included (their hulls and
//! decompositions are most of it):
//!
//! ```sh
//! cargo run --release -p sim_rapier --example mesh_world -- ROBOT.urdf LEFT_FOOT RIGHT_FOOT [PACKAGE_DIR..]
//! ```
//!
//! Prints `build_s <seconds> shapes <n> meshes <n> decomposed <n> parts <n>`.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use nalgebra::Isometry3;
use sim_rapier::{Scene, SimSettings, Urdf, World};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [urdf, left, right, packages @ ..] = args.as_slice() else {
        return Err("usage: mesh_world ROBOT.urdf LEFT_FOOT RIGHT_FOOT [PACKAGE_DIR..]".into());
    };
    let packages: Vec<PathBuf> = packages.iter().map(PathBuf::from).collect();
    let settings = SimSettings::builder().feet(left, right).package_path(&packages).build()?;
    let path = PathBuf::from(urdf);
    let base = Isometry3::translation(0.0, 0.0, 1.5);
    let start = Instant::now();
    let world = World::new(Urdf::File(&path), settings, &BTreeMap::new(), &base, &Scene::empty())?;
    let seconds = start.elapsed().as_secs_f64();
    let shapes = world.collision_shapes();
    let meshes: Vec<_> = shapes.iter().filter(|s| s.kind == "mesh").collect();
    let decomposed = meshes.iter().filter(|s| s.convex_parts.len() > 1).count();
    let parts: usize = meshes.iter().map(|s| s.convex_parts.len()).sum();
    println!(
        "build_s {seconds:.3} shapes {} meshes {} decomposed {decomposed} parts {parts}",
        shapes.len(),
        meshes.len()
    );
    Ok(())
}
