//! Small convex polygons in the ground plane: sole rectangles and support polygons.
//!
//! Stored inline (no heap), so the controller can build a support polygon every tick without
//! allocating. Vertices are counter-clockwise seen from above (world z up).

use nalgebra::{Rotation2, Vector2};

use crate::error::PreviewError;
use crate::footsteps::{FootPose, SupportPhase};

/// Most vertices a [`ConvexPolygon`] holds (and most points [`ConvexPolygon::hull`] accepts).
pub const MAX_VERTICES: usize = 16;

/// A convex polygon in the ground plane (x, y in m), vertices counter-clockwise.
///
/// A hull of collinear or coincident points is kept as a degenerate polygon of 2 or 1 vertices;
/// it has no interior, so every point is outside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvexPolygon {
    vertices: [Vector2<f64>; MAX_VERTICES],
    len: usize,
}

impl ConvexPolygon {
    /// The rectangle `length` (along the local x) by `width` (local y), centred at `center`,
    /// rotated by `yaw` (rad, about world z).
    pub fn rectangle(center: Vector2<f64>, yaw: f64, length: f64, width: f64) -> Self {
        let rot = Rotation2::new(yaw);
        let (hl, hw) = (length / 2.0, width / 2.0);
        let corners = [
            Vector2::new(-hl, -hw),
            Vector2::new(hl, -hw),
            Vector2::new(hl, hw),
            Vector2::new(-hl, hw),
        ];
        let mut vertices = [Vector2::zeros(); MAX_VERTICES];
        for (v, c) in vertices.iter_mut().zip(corners) {
            *v = center + rot * c;
        }
        Self { vertices, len: 4 }
    }

    /// Convex hull of up to [`MAX_VERTICES`] points (Andrew's monotone chain); collinear
    /// points on the boundary are dropped. Errors on more points or a non-finite coordinate.
    pub fn hull(points: &[Vector2<f64>]) -> Result<Self, PreviewError> {
        if points.len() > MAX_VERTICES {
            return Err(PreviewError::TooManyPoints { count: points.len(), max: MAX_VERTICES });
        }
        if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(PreviewError::NonFinite { what: "polygon points" });
        }
        let mut sorted = [Vector2::zeros(); MAX_VERTICES];
        let n = points.len();
        sorted[..n].copy_from_slice(points);
        let sorted = &mut sorted[..n];
        sorted.sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        let mut out = Self { vertices: [Vector2::zeros(); MAX_VERTICES], len: 0 };
        if n == 0 {
            return Ok(out);
        }
        // Lower then upper chain in one buffer of at most 2n points.
        let mut chain = [Vector2::zeros(); 2 * MAX_VERTICES];
        let mut k = 0;
        for &p in sorted.iter() {
            while k >= 2 && cross(chain[k - 2], chain[k - 1], p) <= 0.0 {
                k -= 1;
            }
            chain[k] = p;
            k += 1;
        }
        let lower = k + 1;
        for &p in sorted.iter().rev().skip(1) {
            while k >= lower && cross(chain[k - 2], chain[k - 1], p) <= 0.0 {
                k -= 1;
            }
            chain[k] = p;
            k += 1;
        }
        // The last point repeats the first (except for a single point).
        let len = if k > 1 { k - 1 } else { k };
        let len = if len == 2 && chain[0] == chain[1] { 1 } else { len };
        out.vertices[..len].copy_from_slice(&chain[..len]);
        out.len = len;
        Ok(out)
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Vector2<f64>] {
        &self.vertices[..self.len]
    }

    /// Area (m²); 0 for a degenerate polygon.
    pub fn area(&self) -> f64 {
        let v = self.vertices();
        let mut twice = 0.0;
        for i in 0..v.len() {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            twice += a.x * b.y - a.y * b.x;
        }
        twice / 2.0
    }

    /// Signed distance (m) of `point` to the boundary: **positive inside** (the stability
    /// margin of a ZMP), negative outside (minus the Euclidean distance to the polygon).
    pub fn signed_distance(&self, point: Vector2<f64>) -> f64 {
        let v = self.vertices();
        if v.is_empty() {
            return f64::NEG_INFINITY;
        }
        if v.len() >= 3 {
            let mut inside = f64::INFINITY;
            for i in 0..v.len() {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                let d = b - a;
                let outward = Vector2::new(d.y, -d.x) / d.norm();
                inside = inside.min(-outward.dot(&(point - a)));
            }
            if inside >= 0.0 {
                return inside;
            }
        }
        -self.edges().map(|(a, b)| segment_distance(point, a, b)).fold(f64::INFINITY, f64::min)
    }

    /// True when `point` is inside with at least `margin` (m) to every edge.
    pub fn contains(&self, point: Vector2<f64>, margin: f64) -> bool {
        self.signed_distance(point) >= margin
    }

    /// True when the polygons share at least one point (touching counts), by separating axes:
    /// edge normals and edge directions of both (the directions cover degenerate polygons).
    pub fn intersects(&self, other: &ConvexPolygon) -> bool {
        if self.len == 0 || other.len == 0 {
            return false;
        }
        let between = other.vertices[0] - self.vertices[0];
        !self
            .axes()
            .chain(other.axes())
            .chain(std::iter::once(between))
            .filter(|axis| axis.norm_squared() > 0.0)
            .any(|axis| {
                let (a_min, a_max) = self.project(axis);
                let (b_min, b_max) = other.project(axis);
                a_max < b_min || b_max < a_min
            })
    }

    /// Euclidean distance (m) between the polygons, 0 when they intersect.
    pub fn distance_to(&self, other: &ConvexPolygon) -> f64 {
        if self.intersects(other) {
            return 0.0;
        }
        let one_way = |a: &ConvexPolygon, b: &ConvexPolygon| {
            a.vertices()
                .iter()
                .flat_map(|&p| b.edges().map(move |(s, e)| segment_distance(p, s, e)))
                .fold(f64::INFINITY, f64::min)
        };
        one_way(self, other).min(one_way(other, self))
    }

    /// Edges as (start, end); a single vertex gives one zero-length edge.
    fn edges(&self) -> impl Iterator<Item = (Vector2<f64>, Vector2<f64>)> + '_ {
        let v = self.vertices();
        (0..v.len()).map(move |i| (v[i], v[(i + 1) % v.len()]))
    }

    /// Candidate separating axes: each edge's normal and direction.
    fn axes(&self) -> impl Iterator<Item = Vector2<f64>> + '_ {
        self.edges().flat_map(|(a, b)| {
            let d = b - a;
            [Vector2::new(d.y, -d.x), d]
        })
    }

    /// Interval of the vertices projected on `axis`.
    fn project(&self, axis: Vector2<f64>) -> (f64, f64) {
        self.vertices()
            .iter()
            .map(|p| axis.dot(p))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)))
    }
}

/// The support polygon (convex hull of the soles in contact) for the given foot poses and
/// phase: both soles in double support, the support sole in single support. Soles are
/// `sole_length` × `sole_width` rectangles (both positive) centred on the foot positions.
pub fn support_polygon(
    left: &FootPose,
    right: &FootPose,
    phase: SupportPhase,
    sole_length: f64,
    sole_width: f64,
) -> ConvexPolygon {
    let sole =
        |f: &FootPose| ConvexPolygon::rectangle(f.position.xy(), f.yaw, sole_length, sole_width);
    match phase {
        SupportPhase::SingleSupport { support } => match support {
            crate::Foot::Left => sole(left),
            crate::Foot::Right => sole(right),
        },
        SupportPhase::DoubleSupport => {
            let (l, r) = (sole(left), sole(right));
            let mut pts = [Vector2::zeros(); 8];
            pts[..4].copy_from_slice(l.vertices());
            pts[4..].copy_from_slice(r.vertices());
            // Eight finite points always fit; a non-finite pose gives an empty polygon.
            ConvexPolygon::hull(&pts)
                .unwrap_or(ConvexPolygon { vertices: [Vector2::zeros(); MAX_VERTICES], len: 0 })
        }
    }
}

/// z component of (b − a) × (c − a): positive when a → b → c turns left.
fn cross(a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

fn segment_distance(p: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 { ((p - a).dot(&d) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + d * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn rectangle_signed_distance_is_exact() {
        let r = ConvexPolygon::rectangle(v(1.0, 2.0), 0.0, 0.2, 0.1);
        assert!((r.area() - 0.02).abs() < 1e-15);
        assert!((r.signed_distance(v(1.0, 2.0)) - 0.05).abs() < 1e-15);
        assert!((r.signed_distance(v(1.15, 2.0)) + 0.05).abs() < 1e-12);
        // Outside a corner: Euclidean distance to the corner.
        let d = r.signed_distance(v(1.13, 2.09));
        assert!((d + (0.03f64.hypot(0.04))).abs() < 1e-12, "{d}");
        assert!(r.contains(v(1.09, 2.0), 0.0) && !r.contains(v(1.09, 2.0), 0.02));
    }

    #[test]
    fn hull_drops_interior_and_collinear_points() {
        let pts = [v(0.0, 0.0), v(1.0, 0.0), v(0.5, 0.0), v(1.0, 1.0), v(0.0, 1.0), v(0.5, 0.5)];
        let h = ConvexPolygon::hull(&pts).unwrap();
        assert_eq!(h.vertices(), &[v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)]);
        assert!((h.area() - 1.0).abs() < 1e-15);
        let seg = ConvexPolygon::hull(&[v(0.0, 0.0), v(2.0, 0.0), v(1.0, 0.0)]).unwrap();
        assert_eq!(seg.vertices().len(), 2);
        assert!((seg.signed_distance(v(1.0, 0.5)) + 0.5).abs() < 1e-15);
        let one = ConvexPolygon::hull(&[v(3.0, 3.0), v(3.0, 3.0)]).unwrap();
        assert_eq!(one.vertices(), &[v(3.0, 3.0)]);
        assert!(ConvexPolygon::hull(&[v(0.0, 0.0); 17]).is_err());
        assert!(ConvexPolygon::hull(&[v(f64::NAN, 0.0)]).is_err());
    }

    #[test]
    fn rotated_rectangles_overlap_and_distance() {
        let a = ConvexPolygon::rectangle(v(0.0, 0.0), 0.0, 0.2, 0.2);
        // A square turned 45° whose corner pokes into `a` although the centres are 0.23 apart.
        let b = ConvexPolygon::rectangle(v(0.23, 0.0), std::f64::consts::FRAC_PI_4, 0.2, 0.2);
        assert!(a.intersects(&b) && b.intersects(&a));
        assert_eq!(a.distance_to(&b), 0.0);
        let c = ConvexPolygon::rectangle(v(0.3, 0.0), std::f64::consts::FRAC_PI_4, 0.2, 0.2);
        let expected = 0.3 - 0.1 * 2f64.sqrt() - 0.1;
        assert!(!a.intersects(&c));
        assert!((a.distance_to(&c) - expected).abs() < 1e-12);
        // Touching edges count as intersecting.
        let d = ConvexPolygon::rectangle(v(0.2, 0.0), 0.0, 0.2, 0.2);
        assert!(a.intersects(&d) && a.distance_to(&d) == 0.0);
    }

    #[test]
    fn degenerate_polygons_intersect_correctly() {
        let sq = ConvexPolygon::rectangle(v(0.0, 0.0), 0.0, 1.0, 1.0);
        let inside = ConvexPolygon::hull(&[v(0.1, 0.2)]).unwrap();
        let outside = ConvexPolygon::hull(&[v(0.8, 0.2)]).unwrap();
        assert!(sq.intersects(&inside) && inside.intersects(&sq));
        assert!(!sq.intersects(&outside));
        assert!((sq.distance_to(&outside) - 0.3).abs() < 1e-12);
        let other = ConvexPolygon::hull(&[v(0.1, 0.2)]).unwrap();
        assert!(inside.intersects(&other) && !inside.intersects(&outside));
        // Collinear segments: overlapping and apart.
        let s1 = ConvexPolygon::hull(&[v(0.0, 1.0), v(1.0, 1.0)]).unwrap();
        let s2 = ConvexPolygon::hull(&[v(0.5, 1.0), v(2.0, 1.0)]).unwrap();
        let s3 = ConvexPolygon::hull(&[v(1.5, 1.0), v(2.0, 1.0)]).unwrap();
        assert!(s1.intersects(&s2) && !s1.intersects(&s3));
        // Crossing segments.
        let s4 = ConvexPolygon::hull(&[v(0.5, 0.0), v(0.5, 2.0)]).unwrap();
        assert!(s1.intersects(&s4));
    }
}
