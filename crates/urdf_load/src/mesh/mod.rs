//! Collision meshes: where a URDF's `<mesh filename>` is, and its triangles.
//!
//! - [`MeshSearch::resolve`]: `package://PKG/rest` is looked up as `<dir>/PKG/rest` in each
//!   search folder in order (the caller's, then `ROS_PACKAGE_PATH`'s when added with
//!   [`MeshSearch::with_ros_package_path`]; a search folder that is itself named `PKG` also
//!   gives `<dir>/rest`), last in the URDF's own ancestor folders named `PKG` (a package
//!   installed as one tree, like `example-robot-data`). `file://` paths and plain paths are
//!   absolute or relative to the URDF's folder.
//! - [`read_mesh`]: STL (binary and ASCII), Wavefront OBJ (`v` and `f` lines; faces fanned
//!   into triangles), COLLADA `.dae` (see [`dae`] for the subset), chosen by the file's
//!   extension (any case). Vertices are welded (bit-identical positions merged) so a mesh's
//!   closedness can be checked, and scaled by the URDF `scale`.
//!
//! Bad files (truncated, non-finite numbers, no triangles, indices out of range) are
//! [`MeshError`]s, never panics.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

pub mod dae;
mod obj;
mod stl;

/// A triangle mesh, in the mesh file's units times the URDF scale (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertex positions, each distinct.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices, in the file's winding.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Welds a triangle soup (bit-identical positions become one vertex, in order of first
    /// use), so that shared edges are shared indices. Checks finiteness and emptiness.
    pub(crate) fn from_soup(soup: &[[[f64; 3]; 3]]) -> Result<Mesh, String> {
        if soup.is_empty() {
            return Err("no triangles".into());
        }
        let mut index: BTreeMap<[u64; 3], u32> = BTreeMap::new();
        let mut vertices = Vec::new();
        let mut triangles = Vec::with_capacity(soup.len());
        for tri in soup {
            let mut t = [0u32; 3];
            for (k, v) in tri.iter().enumerate() {
                if !v.iter().all(|x| x.is_finite()) {
                    return Err(format!("non-finite vertex {v:?}"));
                }
                // −0 and +0 are the same point.
                let key = v.map(|x| if x == 0.0 { 0 } else { x.to_bits() });
                t[k] = *index.entry(key).or_insert_with(|| {
                    vertices.push(*v);
                    (vertices.len() - 1) as u32
                });
            }
            triangles.push(t);
        }
        Ok(Mesh { vertices, triangles })
    }

    /// The mesh with every vertex multiplied component-wise by `scale`. A scale with an odd
    /// number of negative components mirrors the mesh, so the triangles' winding is flipped
    /// to keep outward normals outward.
    pub fn scaled(&self, scale: [f64; 3]) -> Mesh {
        let vertices =
            self.vertices.iter().map(|v| [v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]]);
        let mirror = scale.iter().filter(|s| **s < 0.0).count() % 2 == 1;
        let triangles = self.triangles.iter().map(|t| if mirror { [t[0], t[2], t[1]] } else { *t });
        Mesh { vertices: vertices.collect(), triangles: triangles.collect() }
    }

    /// Whether every edge is shared by exactly two triangles, once in each direction: a
    /// closed, consistently wound surface, whose [`Mesh::volume`] means something.
    pub fn is_closed(&self) -> bool {
        // Per undirected edge: uses as (low → high), uses as (high → low).
        let mut edges: BTreeMap<(u32, u32), [u32; 2]> = BTreeMap::new();
        for t in &self.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if a == b {
                    return false;
                }
                let e = edges.entry((a.min(b), a.max(b))).or_insert([0, 0]);
                e[usize::from(a > b)] += 1;
            }
        }
        edges.values().all(|n| *n == [1, 1])
    }

    /// Enclosed volume (m³) by the divergence theorem, positive for outward normals. Only
    /// meaningful for a closed mesh ([`Mesh::is_closed`]).
    pub fn volume(&self) -> f64 {
        let v = |i: u32| nalgebra::Vector3::from(self.vertices[i as usize]);
        self.triangles.iter().map(|t| v(t[0]).dot(&v(t[1]).cross(&v(t[2])))).sum::<f64>() / 6.0
    }
}

/// Why a mesh cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// No file at any of the places the URI can mean.
    #[error("mesh '{uri}' not found; tried {}", tried_list(.tried))]
    NotFound {
        /// The URI as written in the URDF.
        uri: String,
        /// Every path looked at, in order.
        tried: Vec<PathBuf>,
    },
    /// A URI scheme or form this reader does not know.
    #[error("mesh URI '{uri}': {reason}")]
    BadUri {
        /// The URI as written.
        uri: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The file exists but cannot be read.
    #[error("cannot read mesh {path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// The file is read but is not a usable mesh.
    #[error("bad mesh {path}: {reason}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong, one line.
        reason: String,
    },
}

fn tried_list(tried: &[PathBuf]) -> String {
    if tried.is_empty() {
        return "nothing (give a package search folder: --package-path or ROS_PACKAGE_PATH)".into();
    }
    tried.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
}

/// Where mesh URIs are looked up.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MeshSearch {
    /// The URDF's folder: relative paths are relative to it, and its ancestors are the last
    /// resort for `package://` URIs. `None` (URDF given as text): the current folder, and no
    /// ancestor search.
    pub urdf_dir: Option<PathBuf>,
    /// Package search folders, in order: `package://PKG/rest` is `<dir>/PKG/rest`.
    pub package_path: Vec<PathBuf>,
}

impl MeshSearch {
    /// Search folders `package_path` (in order) for a URDF in `urdf_dir`.
    pub fn new(urdf_dir: Option<&Path>, package_path: &[PathBuf]) -> MeshSearch {
        MeshSearch {
            urdf_dir: urdf_dir.map(Path::to_path_buf),
            package_path: package_path.to_vec(),
        }
    }

    /// Appends the entries of the `ROS_PACKAGE_PATH` environment variable (`:`-separated,
    /// empty entries skipped) after the folders already given.
    pub fn with_ros_package_path(mut self) -> MeshSearch {
        if let Some(v) = std::env::var_os("ROS_PACKAGE_PATH") {
            self.package_path
                .extend(std::env::split_paths(&v).filter(|p| !p.as_os_str().is_empty()));
        }
        self
    }

    /// The file a mesh URI names (see the module docs for the order).
    pub fn resolve(&self, uri: &str) -> Result<PathBuf, MeshError> {
        let bad = |reason: &str| MeshError::BadUri { uri: uri.into(), reason: reason.into() };
        let mut tried = Vec::new();
        let mut check = |p: PathBuf| {
            let ok = p.is_file();
            tried.push(p.clone());
            ok.then_some(p)
        };
        if let Some(rest) = uri.strip_prefix("package://") {
            let (pkg, rel) =
                rest.split_once('/').ok_or_else(|| bad("no path after the package name"))?;
            if pkg.is_empty() || rel.is_empty() {
                return Err(bad("empty package name or path"));
            }
            for dir in &self.package_path {
                if let Some(p) = check(dir.join(pkg).join(rel)) {
                    return Ok(p);
                }
                if dir.file_name().is_some_and(|n| n == pkg)
                    && let Some(p) = check(dir.join(rel))
                {
                    return Ok(p);
                }
            }
            if let Some(dir) = &self.urdf_dir {
                for a in dir.ancestors().filter(|a| a.file_name().is_some_and(|n| n == pkg)) {
                    if let Some(p) = check(a.join(rel)) {
                        return Ok(p);
                    }
                }
            }
        } else {
            let path = match uri.strip_prefix("file://") {
                Some(p) => p,
                None if uri.contains("://") => {
                    return Err(bad("only package://, file:// and plain paths are supported"));
                }
                None => uri,
            };
            if path.is_empty() {
                return Err(bad("empty path"));
            }
            let p = Path::new(path);
            let p = match (&self.urdf_dir, p.is_absolute()) {
                (Some(d), false) => d.join(p),
                _ => p.to_path_buf(),
            };
            if let Some(p) = check(p) {
                return Ok(p);
            }
        }
        Err(MeshError::NotFound { uri: uri.into(), tried })
    }
}

/// Reads the mesh file at `path` (format by extension), unscaled.
pub fn read_mesh(path: &Path) -> Result<Mesh, MeshError> {
    let format = |reason: String| MeshError::Format { path: path.to_path_buf(), reason };
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let bytes = std::fs::read(path)
        .map_err(|e| MeshError::Io { path: path.to_path_buf(), reason: e.to_string() })?;
    let soup = match ext.as_str() {
        "stl" => stl::read(&bytes),
        "obj" => text(&bytes).and_then(|t| obj::read(&t)),
        "dae" => text(&bytes).and_then(|t| dae::read(&t)),
        _ => Err(format!("unknown mesh format '.{ext}' (supported: .stl, .obj, .dae)")),
    }
    .map_err(format)?;
    Mesh::from_soup(&soup).map_err(format)
}

/// Reads STL bytes (binary or ASCII) into a welded mesh, unscaled: for tests and callers that
/// hold the bytes.
pub fn parse_stl(bytes: &[u8]) -> Result<Mesh, String> {
    Mesh::from_soup(&stl::read(bytes)?)
}

/// Reads OBJ text into a welded mesh, unscaled.
pub fn parse_obj(text: &str) -> Result<Mesh, String> {
    Mesh::from_soup(&obj::read(text)?)
}

/// Reads COLLADA text into a welded mesh (node transforms and `<unit meter>` applied),
/// unscaled by the URDF.
pub fn parse_dae(text: &str) -> Result<Mesh, String> {
    Mesh::from_soup(&dae::read(text)?)
}

fn text(bytes: &[u8]) -> Result<String, String> {
    String::from_utf8(bytes.to_vec()).map_err(|e| format!("not UTF-8 text: {e}"))
}

/// A `<mesh>` of a URDF collision, resolved, read and scaled. The error names the mesh's
/// place in the URDF (`place`, e.g. from [`crate::Places::inside`]) and the paths tried.
pub fn load(
    uri: &str,
    scale: [f64; 3],
    search: &MeshSearch,
    place: Option<crate::Place>,
) -> Result<Mesh, crate::UrdfError> {
    let fail = |message: String| crate::UrdfError::Invalid { place: place.clone(), message };
    if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
        return Err(fail(format!("mesh '{uri}': scale {scale:?} must be finite and non-zero")));
    }
    let path = search.resolve(uri).map_err(|e| fail(e.to_string()))?;
    let mesh = read_mesh(&path).map_err(|e| fail(e.to_string()))?;
    Ok(mesh.scaled(scale))
}

impl fmt::Display for Mesh {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} vertices, {} triangles", self.vertices.len(), self.triangles.len())
    }
}
