//! Convex hull of a point set in f64 (quickhull with face-adjacent visibility search).
//!
//! Our own rather than parry's f32 hull: parry's rounds its inside tests to f32 (vertices up
//! to 0.4 µm outside on TALOS and G1) and on G1's right knee returned a folded triangle,
//! which its own polyhedron builder then refused with a panic. Here a point within
//! `1e-10 ×` the point set's extent of a face counts as on it; the result is a closed
//! surface of outward-wound triangles (checked), deterministic (no hash order). Quickhull
//! hands a removed face's points to the new faces only, so near-coplanar faces can leave a
//! point slightly outside, and a thin face's plane is uncertain: measured at most 5e-17 m on
//! TALOS, 15 nm on G1 (`tests/meshes.rs`).

use std::collections::BTreeMap;

use nalgebra::Vector3;

type V = Vector3<f64>;

/// Hull vertices and triangles.
pub(crate) type Hull = (Vec<[f64; 3]>, Vec<[u32; 3]>);

struct Face {
    v: [u32; 3],
    n: V,
    /// `n · a` for a point `a` of the face.
    d: f64,
    outside: Vec<u32>,
    alive: bool,
}

/// Hull vertices (a subset of `points`, in order of first use) and triangles wound
/// counter-clockwise seen from outside.
pub(crate) fn convex_hull(points: &[[f64; 3]]) -> Result<Hull, String> {
    let p: Vec<V> = points.iter().map(|q| V::from(*q)).collect();
    let (vertices, triangles) = quickhull(&p)?;
    Ok((vertices.iter().map(|v| [v.x, v.y, v.z]).collect(), triangles))
}

fn quickhull(p: &[V]) -> Result<(Vec<V>, Vec<[u32; 3]>), String> {
    if p.len() < 4 {
        return Err(format!("{} points have no volume", p.len()));
    }
    let (mut lo, mut hi) = (p[0], p[0]);
    for q in p {
        lo = lo.inf(q);
        hi = hi.sup(q);
    }
    let extent = (hi - lo).amax();
    let eps = 1e-10 * extent;
    if !(extent > 0.0 && extent.is_finite()) {
        return Err("the points are all one point".into());
    }
    // Initial tetrahedron: the extremes of the longest axis, the point farthest from their
    // line, the point farthest from their plane.
    let axis = (hi - lo).imax();
    let i0 = (0..p.len()).min_by(|&a, &b| p[a][axis].total_cmp(&p[b][axis])).unwrap_or(0);
    let i1 = (0..p.len()).max_by(|&a, &b| p[a][axis].total_cmp(&p[b][axis])).unwrap_or(0);
    let line = (p[i1] - p[i0]).normalize();
    let off_line = |q: &V| {
        let r = q - p[i0];
        (r - line * r.dot(&line)).norm()
    };
    let i2 = (0..p.len()).max_by(|&a, &b| off_line(&p[a]).total_cmp(&off_line(&p[b]))).unwrap_or(0);
    if off_line(&p[i2]) <= eps {
        return Err("the points are on one line".into());
    }
    let n012 = (p[i1] - p[i0]).cross(&(p[i2] - p[i0])).normalize();
    let off_plane = |q: &V| n012.dot(&(q - p[i0])).abs();
    let i3 =
        (0..p.len()).max_by(|&a, &b| off_plane(&p[a]).total_cmp(&off_plane(&p[b]))).unwrap_or(0);
    if off_plane(&p[i3]) <= eps {
        return Err("the points are in one plane".into());
    }
    let inside = (p[i0] + p[i1] + p[i2] + p[i3]) / 4.0;
    let mut faces: Vec<Face> = Vec::new();
    let mut edges: BTreeMap<(u32, u32), usize> = BTreeMap::new();
    let new_face = |v: [u32; 3], faces: &mut Vec<Face>, edges: &mut BTreeMap<(u32, u32), usize>| {
        let (a, b, c) = (p[v[0] as usize], p[v[1] as usize], p[v[2] as usize]);
        let n = (b - a).cross(&(c - a));
        let area2 = n.norm();
        if area2.is_nan() || area2 == 0.0 {
            return Err("a hull face of no area".to_string());
        }
        let n = n / area2;
        let k = faces.len();
        for e in 0..3 {
            if edges.insert((v[e], v[(e + 1) % 3]), k).is_some() {
                return Err("the hull surface folded (an edge used twice)".to_string());
            }
        }
        faces.push(Face { v, n, d: n.dot(&a), outside: Vec::new(), alive: true });
        Ok(k)
    };
    let [a, b, c, d] = [i0, i1, i2, i3].map(|i| i as u32);
    for t in [[a, b, c], [a, c, d], [a, d, b], [b, d, c]] {
        let (x, y, z) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
        let outward = (y - x).cross(&(z - x)).dot(&(inside - x)) < 0.0;
        new_face(if outward { t } else { [t[0], t[2], t[1]] }, &mut faces, &mut edges)?;
    }
    let dist = |f: &Face, q: u32| f.n.dot(&p[q as usize]) - f.d;
    for q in 0..p.len() as u32 {
        if let Some(f) = faces.iter_mut().find(|f| dist(f, q) > eps) {
            f.outside.push(q);
        }
    }
    let mut k = 0;
    while k < faces.len() {
        if !faces[k].alive || faces[k].outside.is_empty() {
            k += 1;
            continue;
        }
        let f = &faces[k];
        let apex = *f
            .outside
            .iter()
            .max_by(|&&x, &&y| dist(f, x).total_cmp(&dist(f, y)).then(y.cmp(&x)))
            .expect("not empty");
        // The faces the apex sees, grown from face k across edges; their rim is the horizon.
        let mut visible = vec![k];
        let mut seen = BTreeMap::from([(k, true)]);
        let mut horizon = Vec::new();
        let mut i = 0;
        while i < visible.len() {
            let v = faces[visible[i]].v;
            for e in 0..3 {
                let (s, t) = (v[e], v[(e + 1) % 3]);
                let g = *edges.get(&(t, s)).ok_or("the hull surface is open")?;
                let sees = *seen.entry(g).or_insert_with(|| dist(&faces[g], apex) > eps);
                if sees {
                    if !visible.contains(&g) {
                        visible.push(g);
                    }
                } else {
                    horizon.push((s, t));
                }
            }
            i += 1;
        }
        let mut orphans = Vec::new();
        for &g in &visible {
            let f = &mut faces[g];
            f.alive = false;
            orphans.append(&mut f.outside);
            for e in 0..3 {
                edges.remove(&(f.v[e], f.v[(e + 1) % 3]));
            }
        }
        let first = faces.len();
        for (s, t) in horizon {
            new_face([s, t, apex], &mut faces, &mut edges)?;
        }
        for q in orphans.into_iter().filter(|&q| q != apex) {
            if let Some(f) = faces[first..].iter_mut().find(|f| dist(f, q) > eps) {
                f.outside.push(q);
            }
        }
        k += 1;
    }
    // Closed: every directed edge of a live face has its reverse.
    if edges.keys().any(|&(s, t)| !edges.contains_key(&(t, s))) {
        return Err("the hull surface is open".into());
    }
    let mut index: BTreeMap<u32, u32> = BTreeMap::new();
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for f in faces.iter().filter(|f| f.alive) {
        triangles.push(f.v.map(|v| {
            *index.entry(v).or_insert_with(|| {
                vertices.push(p[v as usize]);
                (vertices.len() - 1) as u32
            })
        }));
    }
    Ok((vertices, triangles))
}
