//! Physical validity of rotational inertias, and the repair rule.
//!
//! A rigid body's inertia about its centre of mass is physical when its principal moments
//! `λ1 ≤ λ2 ≤ λ3` are all ≥ 0 (positive semi-definite) and satisfy the triangle inequality
//! `λ3 ≤ λ1 + λ2` (each moment is a sum of two non-negative second moments of the mass). Both
//! are checked to a relative tolerance of 1e-9 of the largest moment, so a matrix written
//! with rounded digits passes.
//!
//! **Repair rule** ([`nearest_valid`]): keep the principal axes, replace the principal
//! moments by the nearest triple (Euclidean distance, so also the nearest matrix in the
//! Frobenius norm among those with these axes) that satisfies the triangle inequalities
//! `λi ≤ λj + λk` (which imply `λ ≥ 0`), then, if the smallest moment is below
//! `max(1e-3 · λmax, m · (1 mm)²)`, raise all three by the same amount to that floor (which
//! keeps the triangle inequalities): a simulator reads a zero moment as an infinite one.

use std::fmt;

use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen, Vector3};

use crate::places::{Place, Places};

/// Relative tolerance of the checks.
const TOLERANCE: f64 = 1e-9;

/// What is wrong with an inertia.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InertiaFault {
    /// A principal moment is negative.
    NotPositive,
    /// The largest principal moment exceeds the sum of the other two.
    Triangle,
}

impl fmt::Display for InertiaFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            InertiaFault::NotPositive => "not positive semi-definite",
            InertiaFault::Triangle => "violates the triangle inequality",
        })
    }
}

/// The principal moments of a symmetric matrix, ascending.
pub fn principal_moments(inertia: &Matrix3<f64>) -> [f64; 3] {
    let mut l: [f64; 3] = inertia.symmetric_eigenvalues().into();
    l.sort_by(f64::total_cmp);
    l
}

/// What is wrong with `inertia` (symmetric, finite), if anything.
pub fn fault(inertia: &Matrix3<f64>) -> Option<InertiaFault> {
    moments_fault(principal_moments(inertia))
}

fn moments_fault(l: [f64; 3]) -> Option<InertiaFault> {
    let tol = TOLERANCE * l[0].abs().max(l[2].abs());
    if l[0] < -tol {
        Some(InertiaFault::NotPositive)
    } else if l[2] > l[0] + l[1] + tol {
        Some(InertiaFault::Triangle)
    } else {
        None
    }
}

/// The triple nearest to `l` (Euclidean) with `l_i ≤ l_j + l_k` for every `i`.
///
/// The set is a polyhedral cone with three faces; the projection lies on the relative
/// interior of one of its 8 faces (interior, 3 facets, 3 edges, apex), so it is the nearest
/// of the feasible projections onto their spans.
pub fn project_moments(l: [f64; 3]) -> [f64; 3] {
    let v = Vector3::from(l);
    let normal = |k: usize| {
        let mut n = Vector3::repeat(1.0);
        n[k] = -1.0;
        n
    };
    let scale = l.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mut best = (f64::INFINITY, Vector3::zeros());
    for mask in 0u8..8 {
        let active: Vec<Vector3<f64>> = (0..3).filter(|k| mask >> k & 1 == 1).map(normal).collect();
        let x = if active.is_empty() {
            v
        } else {
            // x = v − Nᵀ (N Nᵀ)⁻¹ N v: the projection onto {n·x = 0 for n in N}.
            let k = active.len();
            let gram = DMatrix::from_fn(k, k, |a, b| active[a].dot(&active[b]));
            let rhs = DVector::from_fn(k, |a, _| active[a].dot(&v));
            let Some(mu) = gram.lu().solve(&rhs) else { continue };
            active.iter().zip(mu.iter()).fold(v, |x, (n, m)| x - n * *m)
        };
        let feasible = (0..3).all(|k| normal(k).dot(&x) >= -1e-12 * scale);
        let d = (x - v).norm_squared();
        if feasible && d < best.0 {
            best = (d, x);
        }
    }
    best.1.into()
}

/// The repaired inertia of a body of mass `mass` (kg): the module's rule (principal axes
/// kept, nearest valid moments, a floor). `inertia` must be symmetric and finite.
pub fn nearest_valid(inertia: &Matrix3<f64>, mass: f64) -> Matrix3<f64> {
    let eig = SymmetricEigen::new(*inertia);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let sorted = order.map(|i| eig.eigenvalues[i]);
    let repaired = floored(project_moments(sorted), mass);
    let mut d = Vector3::zeros();
    for (k, &i) in order.iter().enumerate() {
        d[i] = repaired[k];
    }
    let v = eig.eigenvectors;
    let out = v * Matrix3::from_diagonal(&d) * v.transpose();
    // Exactly symmetric, as a URDF inertia is.
    (out + out.transpose()) / 2.0
}

fn floored(l: [f64; 3], mass: f64) -> [f64; 3] {
    let max = l.iter().fold(0.0f64, |a, &x| a.max(x));
    let floor = (1e-3 * max).max(mass.max(0.0) * 1e-6);
    let raise = (floor - l.iter().fold(f64::INFINITY, |a, &x| a.min(x))).max(0.0);
    l.map(|x| x + raise)
}

/// A link whose inertia is not physical.
#[derive(Debug, Clone, PartialEq)]
pub struct InertiaIssue {
    /// The link.
    pub link: String,
    /// Its `<inertia>` element, when the text was indexed.
    pub place: Option<Place>,
    /// What is wrong.
    pub fault: InertiaFault,
    /// Mass (kg).
    pub mass: f64,
    /// The URDF's principal moments, ascending (kg·m²).
    pub moments: [f64; 3],
    /// The principal moments after [`nearest_valid`], in the same order (kg·m²).
    pub repaired: [f64; 3],
}

impl fmt::Display for InertiaIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = |l: &[f64; 3]| format!("{:.4e}, {:.4e}, {:.4e}", l[0], l[1], l[2]);
        write!(f, "link '{}'", self.link)?;
        if let Some(p) = &self.place {
            write!(f, " (line {})", p.line)?;
        }
        write!(
            f,
            " {}: principal moments {} kg·m², nearest valid {}",
            self.fault,
            m(&self.moments),
            m(&self.repaired)
        )
    }
}

/// Every link of `robot` whose inertia is not physical, in URDF order. Links with
/// non-finite numbers are skipped (they are an error for the callers, not a repair).
pub fn inertia_issues(robot: &urdf_rs::Robot, places: Option<&Places>) -> Vec<InertiaIssue> {
    let mut out = Vec::new();
    for link in &robot.links {
        let i = &link.inertial.inertia;
        let mass = link.inertial.mass.value;
        let vals = [mass, i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
        if !vals.iter().all(|v| v.is_finite()) {
            continue;
        }
        let m = matrix(i);
        let moments = principal_moments(&m);
        if let Some(fault) = moments_fault(moments) {
            out.push(InertiaIssue {
                link: link.name.clone(),
                place: places.and_then(|p| p.inside("link", &link.name, "inertial/inertia", 0)),
                fault,
                mass,
                moments,
                repaired: principal_moments(&nearest_valid(&m, mass)),
            });
        }
    }
    out
}

/// The symmetric matrix of a URDF `<inertia>`.
pub fn matrix(i: &urdf_rs::Inertia) -> Matrix3<f64> {
    Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz)
}

/// One line naming every issue: `N link(s) with a non-physical inertia: ...; ...`.
pub fn report(issues: &[InertiaIssue]) -> String {
    let list: Vec<String> = issues.iter().map(ToString::to_string).collect();
    let n = issues.len();
    format!(
        "{n} link{} with a non-physical inertia: {}",
        if n == 1 { "" } else { "s" },
        list.join("; ")
    )
}
