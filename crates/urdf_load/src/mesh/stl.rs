//! STL, binary and ASCII.
//!
//! Binary: an 80-byte header, a little-endian `u32` triangle count, then 50 bytes a
//! triangle (normal, three vertices as `f32`, a 2-byte attribute). A file is binary when its
//! length is exactly what its count says, whatever its header (some binary files start with
//! `solid`); else ASCII if it starts with `solid`; else a truncated or padded binary file.
//! The stored normals are ignored (the winding is what counts).

type Soup = Vec<[[f64; 3]; 3]>;

pub(crate) fn read(bytes: &[u8]) -> Result<Soup, String> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            return Ok(binary(&bytes[84..], n));
        }
    }
    let head = bytes.iter().skip_while(|b| b.is_ascii_whitespace()).take(5).copied();
    if head.eq(*b"solid") {
        let text =
            std::str::from_utf8(bytes).map_err(|e| format!("ASCII STL that is not text: {e}"))?;
        return ascii(text);
    }
    if bytes.len() < 84 {
        return Err(format!("{} bytes: shorter than a binary STL header (84)", bytes.len()));
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    Err(format!(
        "binary STL of {n} triangles needs {} bytes, the file has {} (truncated?)",
        84 + 50 * n,
        bytes.len()
    ))
}

fn binary(body: &[u8], n: usize) -> Soup {
    let f = |b: &[u8], k: usize| {
        f64::from(f32::from_le_bytes([b[4 * k], b[4 * k + 1], b[4 * k + 2], b[4 * k + 3]]))
    };
    body.chunks_exact(50)
        .take(n)
        .map(|t| {
            let v = |i: usize| [f(t, 3 + 3 * i), f(t, 4 + 3 * i), f(t, 5 + 3 * i)];
            [v(0), v(1), v(2)]
        })
        .collect()
}

/// `solid [name]`, then `facet normal nx ny nz / outer loop / vertex x y z ×3 / endloop /
/// endfacet` blocks, then `endsolid`: keywords checked in order, so a cut file is an error.
fn ascii(text: &str) -> Result<Soup, String> {
    let mut lines =
        text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty());
    let mut soup = Vec::new();
    lines.next(); // `solid name`
    let expect = |lines: &mut dyn Iterator<Item = (usize, &str)>, word: &str| {
        let (n, l) =
            lines.next().ok_or_else(|| format!("ASCII STL ends where '{word}' is expected"))?;
        let mut parts = l.split_whitespace();
        if parts.next() != Some(word) {
            return Err(format!("ASCII STL line {n}: expected '{word}', found '{l}'"));
        }
        Ok((n, parts.map(str::to_string).collect::<Vec<_>>()))
    };
    loop {
        let (n, l) = lines.next().ok_or("ASCII STL ends without 'endsolid'")?;
        if l.starts_with("endsolid") {
            break;
        }
        if !l.starts_with("facet") {
            return Err(format!("ASCII STL line {n}: expected 'facet', found '{l}'"));
        }
        expect(&mut lines, "outer")?;
        let mut tri = [[0.0; 3]; 3];
        for v in &mut tri {
            let (n, xyz) = expect(&mut lines, "vertex")?;
            if xyz.len() != 3 {
                return Err(format!("ASCII STL line {n}: a vertex needs 3 numbers"));
            }
            for (c, s) in v.iter_mut().zip(&xyz) {
                *c = s.parse().map_err(|_| format!("ASCII STL line {n}: '{s}' is not a number"))?;
            }
        }
        expect(&mut lines, "endloop")?;
        expect(&mut lines, "endfacet")?;
        soup.push(tri);
    }
    Ok(soup)
}
