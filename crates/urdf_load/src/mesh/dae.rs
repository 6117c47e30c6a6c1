//! COLLADA (`.dae`), the common subset that CAD exporters and robot packages write:
//!
//! - geometry: `<mesh>` with `<triangles>`, `<polylist>` (`<vcount>`) and `<polygons>`
//!   (one `<p>` a polygon, no `<ph>` holes), each with its `VERTEX` input (through
//!   `<vertices>`' `POSITION` input, or straight to a `<source>`) and `<p>` index lists
//!   interleaved by the inputs' offsets; positions from the `<source>`'s `<float_array>`
//!   with its accessor's stride. Polygons are fanned into triangles.
//! - placement: the `<visual_scene>` that `<scene>` instantiates (else the first), its
//!   `<node>` tree with `<matrix>`, `<translate>`, `<rotate>` (degrees) and `<scale>`
//!   composed in document order, and `<instance_geometry>`; without a visual scene, every
//!   geometry once, unmoved. `<asset><unit meter>` scales the result to metres.
//! - not read: `<up_axis>` (taken as written: ROS files are Z_UP), `<instance_node>`,
//!   `<lookat>`, `<skew>`, `<trifans>`, `<tristrips>`, `<lines>`, splines, controllers.

use nalgebra::{Matrix4, Vector3, Vector4};
use rustyxml::{Element, Xml};

type Soup = Vec<[[f64; 3]; 3]>;

fn kids<'a>(e: &'a Element, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
    e.children.iter().filter_map(move |c| match c {
        Xml::ElementNode(k) if k.name == name => Some(k),
        _ => None,
    })
}

fn kid<'a>(e: &'a Element, name: &'a str) -> Option<&'a Element> {
    kids(e, name).next()
}

fn attr<'a>(e: &'a Element, name: &str) -> Option<&'a str> {
    e.attributes.iter().find(|((n, _), _)| n == name).map(|(_, v)| v.as_str())
}

fn numbers<T: std::str::FromStr>(e: &Element, what: &str) -> Result<Vec<T>, String> {
    e.content_str()
        .split_whitespace()
        .map(|s| s.parse().map_err(|_| format!("COLLADA <{what}>: '{s}' is not a number")))
        .collect()
}

/// `#id` → `id`.
fn local_ref(url: &str) -> &str {
    url.strip_prefix('#').unwrap_or(url)
}

pub(crate) fn read(text: &str) -> Result<Soup, String> {
    let root: Element = text.parse().map_err(|e: rustyxml::BuilderError| {
        format!("COLLADA XML: {}", e.to_string().split_whitespace().collect::<Vec<_>>().join(" "))
    })?;
    if root.name != "COLLADA" {
        return Err(format!("root element is <{}>, not <COLLADA>", root.name));
    }
    let meter = match kid(&root, "asset")
        .and_then(|a| kid(a, "unit"))
        .and_then(|u| attr(u, "meter"))
    {
        Some(m) => m.trim().parse::<f64>().map_err(|_| format!("COLLADA <unit meter=\"{m}\">"))?,
        None => 1.0,
    };
    if !(meter.is_finite() && meter > 0.0) {
        return Err(format!("COLLADA <unit meter=\"{meter}\"> must be positive"));
    }
    let geometries: Vec<&Element> =
        kids(&root, "library_geometries").flat_map(|l| kids(l, "geometry")).collect();
    let scenes: Vec<&Element> =
        kids(&root, "library_visual_scenes").flat_map(|l| kids(l, "visual_scene")).collect();
    let wanted = kid(&root, "scene")
        .and_then(|s| kid(s, "instance_visual_scene"))
        .and_then(|i| attr(i, "url"))
        .map(local_ref);
    let scene = match wanted {
        Some(id) => scenes.iter().find(|s| attr(s, "id") == Some(id)).copied(),
        None => scenes.first().copied(),
    };
    let unit = Matrix4::new_scaling(meter);
    let mut soup = Vec::new();
    match scene {
        Some(s) => {
            for n in kids(s, "node") {
                place_node(n, &unit, &geometries, &mut soup, 0)?;
            }
        }
        None => {
            for g in &geometries {
                geometry(g, &unit, &mut soup)?;
            }
        }
    }
    Ok(soup)
}

fn place_node(
    node: &Element,
    parent: &Matrix4<f64>,
    geometries: &[&Element],
    soup: &mut Soup,
    depth: usize,
) -> Result<(), String> {
    if depth > 64 {
        return Err("COLLADA <node>s nested more than 64 deep".into());
    }
    let mut m = *parent;
    for c in &node.children {
        let Xml::ElementNode(t) = c else { continue };
        let f = || numbers::<f64>(t, &t.name);
        let need = |v: &Vec<f64>, n: usize| {
            if v.len() == n && v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(format!("COLLADA <{}> needs {n} finite numbers", t.name))
            }
        };
        match t.name.as_str() {
            "matrix" => {
                let v = f()?;
                need(&v, 16)?;
                m *= Matrix4::from_row_slice(&v);
            }
            "translate" => {
                let v = f()?;
                need(&v, 3)?;
                m *= Matrix4::new_translation(&Vector3::new(v[0], v[1], v[2]));
            }
            "rotate" => {
                let v = f()?;
                need(&v, 4)?;
                let axis = Vector3::new(v[0], v[1], v[2]);
                if axis.norm() > 0.0 {
                    m *= Matrix4::new_rotation(axis.normalize() * v[3].to_radians());
                }
            }
            "scale" => {
                let v = f()?;
                need(&v, 3)?;
                m *= Matrix4::new_nonuniform_scaling(&Vector3::new(v[0], v[1], v[2]));
            }
            _ => {}
        }
    }
    for c in &node.children {
        let Xml::ElementNode(e) = c else { continue };
        match e.name.as_str() {
            "instance_geometry" => {
                let id = attr(e, "url").map(local_ref).unwrap_or("");
                let g = geometries.iter().find(|g| attr(g, "id") == Some(id)).ok_or_else(|| {
                    format!("COLLADA <instance_geometry url=\"#{id}\">: no such geometry")
                })?;
                geometry(g, &m, soup)?;
            }
            "node" => place_node(e, &m, geometries, soup, depth + 1)?,
            _ => {}
        }
    }
    Ok(())
}

/// The triangles of one `<geometry>`, moved by `m`.
fn geometry(g: &Element, m: &Matrix4<f64>, soup: &mut Soup) -> Result<(), String> {
    let Some(mesh) = kid(g, "mesh") else { return Ok(()) };
    let id = attr(g, "id").unwrap_or("?");
    let positions = |source_id: &str| -> Result<Vec<[f64; 3]>, String> {
        // A VERTEX input names <vertices>, whose POSITION input names the <source>.
        let sid = kids(mesh, "vertices")
            .find(|v| attr(v, "id") == Some(source_id))
            .and_then(|v| kids(v, "input").find(|i| attr(i, "semantic") == Some("POSITION")))
            .and_then(|i| attr(i, "source"))
            .map_or(source_id, local_ref);
        let src = kids(mesh, "source")
            .find(|s| attr(s, "id") == Some(sid))
            .ok_or_else(|| format!("COLLADA geometry '{id}': no source '{sid}'"))?;
        let arr = kid(src, "float_array")
            .ok_or_else(|| format!("COLLADA source '{sid}' has no <float_array>"))?;
        let vals = numbers::<f64>(arr, "float_array")?;
        let stride = kid(src, "technique_common")
            .and_then(|t| kid(t, "accessor"))
            .and_then(|a| attr(a, "stride"))
            .map_or(Ok(3), |s| s.trim().parse::<usize>())
            .map_err(|_| format!("COLLADA source '{sid}': bad accessor stride"))?;
        if stride < 3 {
            return Err(format!("COLLADA source '{sid}': stride {stride} < 3"));
        }
        Ok(vals
            .chunks_exact(stride)
            .map(|c| {
                let p = m * Vector4::new(c[0], c[1], c[2], 1.0);
                [p.x, p.y, p.z]
            })
            .collect())
    };
    for prim in &mesh.children {
        let Xml::ElementNode(p) = prim else { continue };
        let kind = p.name.as_str();
        if !matches!(kind, "triangles" | "polylist" | "polygons") {
            continue;
        }
        let inputs: Vec<&Element> = kids(p, "input").collect();
        let offset = |i: &Element| {
            attr(i, "offset").and_then(|o| o.trim().parse::<usize>().ok()).unwrap_or(0)
        };
        let vertex = inputs
            .iter()
            .find(|i| attr(i, "semantic") == Some("VERTEX"))
            .ok_or_else(|| format!("COLLADA geometry '{id}': <{kind}> without a VERTEX input"))?;
        let stride = inputs.iter().map(|i| offset(i)).max().unwrap_or(0) + 1;
        let (voff, pos) =
            (offset(vertex), positions(attr(vertex, "source").map_or("", local_ref))?);
        let corner = |idx: &[usize], k: usize| -> Result<[f64; 3], String> {
            idx.get(k * stride + voff)
                .and_then(|&v| pos.get(v).copied())
                .ok_or_else(|| format!("COLLADA geometry '{id}': index out of range in <{kind}>"))
        };
        let mut fan = |idx: &[usize], start: usize, n: usize| -> Result<(), String> {
            if n < 3 {
                return Err(format!("COLLADA geometry '{id}': a polygon of {n} vertices"));
            }
            let first = corner(idx, start)?;
            for k in 1..n - 1 {
                soup.push([first, corner(idx, start + k)?, corner(idx, start + k + 1)?]);
            }
            Ok(())
        };
        match kind {
            "triangles" => {
                let idx: Vec<usize> = match kid(p, "p") {
                    Some(e) => numbers(e, "p")?,
                    None => Vec::new(),
                };
                if !idx.len().is_multiple_of(3 * stride) {
                    return Err(format!("COLLADA geometry '{id}': <p> of <triangles> cut short"));
                }
                for t in 0..idx.len() / (3 * stride) {
                    fan(&idx, 3 * t, 3)?;
                }
            }
            "polylist" => {
                let counts: Vec<usize> = match kid(p, "vcount") {
                    Some(e) => numbers(e, "vcount")?,
                    None => Vec::new(),
                };
                let idx: Vec<usize> = match kid(p, "p") {
                    Some(e) => numbers(e, "p")?,
                    None => Vec::new(),
                };
                let mut start = 0;
                for n in counts {
                    fan(&idx, start, n)?;
                    start += n;
                }
            }
            _ => {
                for e in kids(p, "p") {
                    let idx: Vec<usize> = numbers(e, "p")?;
                    fan(&idx, 0, idx.len() / stride)?;
                }
            }
        }
    }
    Ok(())
}
