//! A collision mesh → a Rapier shape: its convex hull, or a convex decomposition where one
//! hull is a poor fit.
//!
//! The rule: a closed mesh ([`urdf_load::Mesh::is_closed`]) whose hull has more than
//! [`POOR_FIT`] times its own volume is decomposed by parry's V-HACD with the bounded
//! parameters of [`decomposition_parameters`] (at most [`MAX_PARTS`] parts); any other mesh
//! is one hull (an open mesh has no volume to compare with). Both are deterministic.

use rapier3d::geometry::SharedShape;
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::transformation::vhacd::{VHACD, VHACDParameters};

/// Hull volume over mesh volume above which the mesh is decomposed (a hull half empty).
pub(crate) const POOR_FIT: f64 = 2.0;
/// Most convex parts a decomposition may give (V-HACD splits one level deeper than the
/// requested count, half of this, and does not merge back).
pub(crate) const MAX_PARTS: u32 = 8;

/// One convex piece of a mesh shape, as a closed triangle mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPart {
    /// Vertices in the shape's frame, m (f32 values, as Rapier holds them).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices, wound counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// The shape of one mesh: the collider's shape and its convex parts as triangle lists (the
/// hull computation's own triangles, which are also what is drawn).
#[derive(Debug, Clone)]
pub(crate) struct MeshShape {
    pub shape: SharedShape,
    pub parts: Vec<ConvexPart>,
}

/// V-HACD at a modest voxel resolution: the cost grows with its cube.
pub(crate) fn decomposition_parameters() -> VHACDParameters {
    VHACDParameters {
        resolution: 32,
        concavity: 0.01,
        max_convex_hulls: MAX_PARTS / 2,
        ..VHACDParameters::default()
    }
}

/// Volume of a shape (m³), as parry integrates it.
pub(crate) fn volume(shape: &SharedShape) -> f64 {
    f64::from(shape.mass_properties(1.0).mass())
}

/// The hull of `points` (f32 values) as a part and its collider shape.
fn hull_of(points: &[[f64; 3]]) -> Result<(SharedShape, ConvexPart), String> {
    let (vertices, triangles) = crate::hull::convex_hull(points)?;
    // The hull's vertices are input points, f32 values: parry's polyhedron is the same solid.
    let v32: Vec<Vector> =
        vertices.iter().map(|v| Vector::new(v[0] as f32, v[1] as f32, v[2] as f32)).collect();
    let shape = SharedShape::convex_mesh(v32, &triangles)
        .ok_or("parry refused the hull as a convex polyhedron")?;
    Ok((shape, ConvexPart { vertices, triangles }))
}

/// How far `p` is outside `part` (≤ 0: inside), by its face planes.
fn outside(part: &ConvexPart, p: &[f64; 3]) -> f64 {
    let v = |i: u32| nalgebra::Vector3::from(part.vertices[i as usize]);
    let p = nalgebra::Vector3::from(*p);
    part.triangles
        .iter()
        .filter_map(|t| {
            let (a, b, c) = (v(t[0]), v(t[1]), v(t[2]));
            let n = (b - a).cross(&(c - a));
            (n.norm() > 0.0).then(|| n.normalize().dot(&(p - a)))
        })
        .fold(f64::MIN, f64::max)
}

/// A vertex farther than this outside every part (m) is added to the nearest part.
const COVER_TOLERANCE: f64 = 1e-9;

/// The hull or decomposition of `mesh` (already scaled, in the collision's frame).
pub(crate) fn mesh_shape(mesh: &urdf_load::Mesh) -> Result<MeshShape, String> {
    // Rounded to f32 once, as Rapier holds them: the hull is exact for these.
    let points: Vec<[f64; 3]> =
        mesh.vertices.iter().map(|v| v.map(|x| f64::from(x as f32))).collect();
    let flat = |e: String| format!("mesh ({mesh}) has no convex hull: {e}");
    let (hull, hull_part) = hull_of(&points).map_err(flat)?;
    let hull_volume = volume(&hull);
    let mesh_volume = mesh.volume().abs();
    if !(mesh.is_closed() && hull_volume > POOR_FIT * mesh_volume) {
        return Ok(MeshShape { shape: hull, parts: vec![hull_part] });
    }
    let p32: Vec<Vector> =
        points.iter().map(|v| Vector::new(v[0] as f32, v[1] as f32, v[2] as f32)).collect();
    let decomposition = VHACD::decompose(&decomposition_parameters(), &p32, &mesh.triangles, true);
    // Only the parts' point sets are taken from V-HACD; their hulls are ours.
    let mut sets: Vec<Vec<[f64; 3]>> = decomposition
        .compute_exact_convex_hulls(&p32, &mesh.triangles)
        .into_iter()
        .map(|(v, _)| v.iter().map(|q| [q.x, q.y, q.z].map(f64::from)).collect())
        .collect();
    let Ok(mut parts) = sets.iter().map(|s| hull_of(s).map(|h| h.1)).collect::<Result<Vec<_>, _>>()
    else {
        return Ok(MeshShape { shape: hull, parts: vec![hull_part] });
    };
    if parts.len() < 2 {
        return Ok(MeshShape { shape: hull, parts: vec![hull_part] });
    }
    // V-HACD works on voxels: a vertex can fall outside every part (by 1.9 cm on G1's knee).
    // Each such vertex joins the part it is nearest to, whose hull is then redone, so the
    // parts together bound every vertex, as the single hull does.
    let mut grown = vec![false; parts.len()];
    for q in &points {
        let (k, dk) = parts
            .iter()
            .map(|part| outside(part, q))
            .enumerate()
            .fold((0, f64::MAX), |b, (k, x)| if x < b.1 { (k, x) } else { b });
        if dk > COVER_TOLERANCE {
            sets[k].push(*q);
            grown[k] = true;
        }
    }
    let mut shapes = Vec::with_capacity(parts.len());
    for (k, set) in sets.iter().enumerate() {
        let (s, p) = hull_of(set).map_err(flat)?;
        if grown[k] {
            parts[k] = p;
        }
        shapes.push((Pose::IDENTITY, s));
    }
    Ok(MeshShape { shape: SharedShape::compound(shapes), parts })
}

/// The convex hull of a mesh (vertices rounded to f32, as the world holds them): what the
/// world collides with when one hull fits, and what the cockpit draws for a mesh.
pub fn mesh_hull(mesh: &urdf_load::Mesh) -> Result<ConvexPart, crate::SimError> {
    let points: Vec<[f64; 3]> =
        mesh.vertices.iter().map(|v| v.map(|x| f64::from(x as f32))).collect();
    let (vertices, triangles) = crate::hull::convex_hull(&points)
        .map_err(|e| crate::SimError::Urdf(format!("mesh ({mesh}) has no convex hull: {e}")))?;
    Ok(ConvexPart { vertices, triangles })
}
