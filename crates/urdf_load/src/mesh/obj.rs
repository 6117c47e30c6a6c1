//! Wavefront OBJ: `v x y z [w]` and `f a b c ...` lines (`a`, `a/t`, `a/t/n`, `a//n`;
//! negative indices count back from the last vertex); polygons are fanned into triangles
//! from their first vertex. Every other line (normals, texture coordinates, groups,
//! materials) is ignored.

type Soup = Vec<[[f64; 3]; 3]>;

pub(crate) fn read(text: &str) -> Result<Soup, String> {
    let mut vertices: Vec<[f64; 3]> = Vec::new();
    let mut soup = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let mut parts = line.split_whitespace();
        match parts.next() {
            Some("v") => {
                let xyz: Vec<&str> = parts.collect();
                if xyz.len() < 3 {
                    return Err(format!("OBJ line {n}: a vertex needs 3 numbers"));
                }
                let mut v = [0.0; 3];
                for (c, s) in v.iter_mut().zip(&xyz) {
                    *c = s.parse().map_err(|_| format!("OBJ line {n}: '{s}' is not a number"))?;
                }
                vertices.push(v);
            }
            Some("f") => {
                let idx = parts
                    .map(|p| {
                        let s = p.split('/').next().unwrap_or("");
                        let k: i64 =
                            s.parse().map_err(|_| format!("OBJ line {n}: bad face index '{p}'"))?;
                        let len = vertices.len() as i64;
                        let k = if k < 0 { len + k } else { k - 1 };
                        if (0..len).contains(&k) {
                            Ok(vertices[k as usize])
                        } else {
                            Err(format!("OBJ line {n}: face index {p} names no vertex so far"))
                        }
                    })
                    .collect::<Result<Vec<_>, String>>()?;
                if idx.len() < 3 {
                    return Err(format!("OBJ line {n}: a face needs 3 vertices"));
                }
                for k in 1..idx.len() - 1 {
                    soup.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Ok(soup)
}
