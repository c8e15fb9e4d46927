//! Triangle meshes from OBJ, STL (ASCII or binary) and PLY (ASCII, binary little or big
//! endian). Polygons are fanned into triangles; the mesh is returned as read (the fit
//! repairs it and says what it changed). Errors name the file and the line (text formats)
//! or the byte offset (binary).

use crate::decompose::TriMesh;
use crate::error::{Error, Result};
use crate::io::obj::parse_obj;
use glam::DVec3;
use std::path::Path;
pub use crate::limits::MAX_MESH_ELEMENTS;

/// Reads a mesh by its extension (`.obj`, `.stl`, `.ply`, any case), or lofts the outlines
/// of a sections file (`.json`, [`crate::io::sections_json`]).
pub fn load_mesh(path: &Path) -> Result<TriMesh> {
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| Error::Io { path: origin.clone(), message: format!("cannot read: {e}") })?;
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
    match ext.as_str() {
        "obj" => mesh_from_obj(&String::from_utf8_lossy(&bytes), &origin),
        "stl" => mesh_from_stl(&bytes, &origin),
        "ply" => mesh_from_ply(&bytes, &origin),
        "json" => crate::io::sections_json::sections_from_json(&String::from_utf8_lossy(&bytes), &origin),
        other => Err(Error::Parse { location: origin, message: format!("unknown mesh extension '.{other}'; expected .obj, .stl, .ply or a sections .json") }),
    }
}

fn fan(face: &[usize], out: &mut Vec<[u32; 3]>) {
    for k in 1..face.len().saturating_sub(1) {
        out.push([face[0] as u32, face[k] as u32, face[k + 1] as u32]);
    }
}

pub fn mesh_from_obj(text: &str, origin: &str) -> Result<TriMesh> {
    let obj = parse_obj(text, origin)?;
    let mut triangles = Vec::new();
    for f in &obj.faces {
        if f.indices.len() < 3 {
            return Err(Error::Parse { location: format!("{origin}:{}", f.line), message: "a face needs at least 3 vertices".into() });
        }
        fan(&f.indices, &mut triangles);
    }
    TriMesh::new(obj.vertices, triangles, origin)
}

pub fn mesh_from_stl(bytes: &[u8], origin: &str) -> Result<TriMesh> {
    // Binary when the size matches the triangle count (ASCII files may start with "solid"
    // too, and some binary headers do as well).
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * n {
            let mut vertices = Vec::with_capacity(3 * n);
            for t in 0..n {
                let base = 84 + 50 * t + 12;
                for k in 0..3 {
                    let f = |i: usize| {
                        let o = base + 12 * k + 4 * i;
                        f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64
                    };
                    vertices.push(DVec3::new(f(0), f(1), f(2)));
                }
            }
            let triangles = (0..n as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
            return TriMesh::new(vertices, triangles, origin);
        }
    }
    let text = String::from_utf8_lossy(bytes);
    if !text.trim_start().starts_with("solid") {
        return Err(Error::Parse { location: origin.to_string(), message: format!("neither ASCII STL (no 'solid') nor binary STL (size {} does not match its triangle count)", bytes.len()) });
    }
    let mut vertices = Vec::new();
    let mut in_facet = 0;
    for (n, line) in text.lines().enumerate() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("vertex") => {
                let xyz: Vec<f64> = w.map(|x| x.parse::<f64>()).collect::<std::result::Result<_, _>>().unwrap_or_default();
                if xyz.len() != 3 || xyz.iter().any(|v| !v.is_finite()) {
                    return Err(Error::Parse { location: format!("{origin}:{}", n + 1), message: format!("expected 'vertex x y z', got '{}'", line.trim()) });
                }
                vertices.push(DVec3::new(xyz[0], xyz[1], xyz[2]));
                in_facet += 1;
            }
            Some("endloop") => {
                if in_facet != 3 {
                    return Err(Error::Parse { location: format!("{origin}:{}", n + 1), message: format!("a facet has {in_facet} vertices; expected 3") });
                }
                in_facet = 0;
            }
            _ => {}
        }
    }
    let triangles = (0..(vertices.len() / 3) as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    TriMesh::new(vertices, triangles, origin)
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
    fn read(self, b: &[u8], big: bool) -> f64 {
        macro_rules! get {
            ($t:ty, $n:expr) => {{
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                (if big { <$t>::from_be_bytes(a) } else { <$t>::from_le_bytes(a) }) as f64
            }};
        }
        match self {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => get!(i16, 2),
            Scalar::U16 => get!(u16, 2),
            Scalar::I32 => get!(i32, 4),
            Scalar::U32 => get!(u32, 4),
            Scalar::F32 => get!(f32, 4),
            Scalar::F64 => get!(f64, 8),
        }
    }
}

struct Property {
    name: String,
    /// `Some(count type)` for a list.
    list: Option<Scalar>,
    kind: Scalar,
}

struct Element {
    name: String,
    count: usize,
    props: Vec<Property>,
}

/// Values of one element instance, read from text words or bytes.
enum Source<'a> {
    Text(std::iter::Peekable<std::vec::IntoIter<(usize, &'a str)>>),
    Binary { bytes: &'a [u8], at: usize, big: bool },
}

impl Source<'_> {
    /// Where the next value comes from: `file:line` for text, `file: byte N` for binary.
    fn place(&mut self, origin: &str) -> String {
        match self {
            Source::Text(words) => words.peek().map(|(line, _)| format!("{origin}:{line}")).unwrap_or_else(|| origin.to_string()),
            Source::Binary { at, .. } => format!("{origin}: byte {at}"),
        }
    }

    /// Whether `count` instances of `e` can fit in what is left of the file (each takes at
    /// least one word of text, or its fixed-size scalars and list counts in binary).
    fn room_for(&self, e: &Element) -> bool {
        let (left, least) = match self {
            Source::Text(words) => (words.len(), e.props.len()),
            Source::Binary { bytes, at, .. } => (bytes.len().saturating_sub(*at), e.props.iter().map(|p| p.list.unwrap_or(p.kind).size()).sum()),
        };
        (e.count as u128) * (least as u128) <= left as u128
    }

    fn next(&mut self, kind: Scalar, origin: &str) -> Result<f64> {
        match self {
            Source::Text(words) => {
                let (line, w) = words.next().ok_or_else(|| Error::Parse { location: origin.to_string(), message: "the file ends before the data the header declares".into() })?;
                w.parse::<f64>().map_err(|_| Error::Parse { location: format!("{origin}:{line}"), message: format!("expected a number, got '{w}'") })
            }
            Source::Binary { bytes, at, big } => {
                let n = kind.size();
                if *at + n > bytes.len() {
                    return Err(Error::Parse { location: format!("{origin}: byte {at}"), message: "the file ends before the data the header declares".into() });
                }
                let v = kind.read(&bytes[*at..], *big);
                *at += n;
                Ok(v)
            }
        }
    }
}

pub fn mesh_from_ply(bytes: &[u8], origin: &str) -> Result<TriMesh> {
    let header_end = bytes.windows(10).position(|w| w == b"end_header").ok_or_else(|| Error::Parse { location: origin.to_string(), message: "no 'end_header': not a PLY file".into() })?;
    let header = String::from_utf8_lossy(&bytes[..header_end]);
    let mut body = header_end + 10;
    while body < bytes.len() && (bytes[body] == b'\r' || bytes[body] == b' ') {
        body += 1;
    }
    if body < bytes.len() && bytes[body] == b'\n' {
        body += 1;
    }
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    for (n, line) in header.lines().enumerate() {
        let at = || format!("{origin}:{}", n + 1);
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.as_slice() {
            ["ply"] | [] => {}
            ["comment", ..] | ["obj_info", ..] => {}
            ["format", f, _] => format = Some(f.to_string()),
            ["element", name, count] => elements.push(Element { name: name.to_string(), count: count.parse().map_err(|_| Error::Parse { location: at(), message: format!("bad element count '{count}'") })?, props: Vec::new() }),
            ["property", "list", c, k, name] => {
                let (Some(c), Some(k)) = (Scalar::parse(c), Scalar::parse(k)) else { return Err(Error::Parse { location: at(), message: format!("unknown property type in '{line}'") }) };
                elements.last_mut().ok_or_else(|| Error::Parse { location: at(), message: "a property before any element".into() })?.props.push(Property { name: name.to_string(), list: Some(c), kind: k });
            }
            ["property", k, name] => {
                let Some(k) = Scalar::parse(k) else { return Err(Error::Parse { location: at(), message: format!("unknown property type in '{line}'") }) };
                elements.last_mut().ok_or_else(|| Error::Parse { location: at(), message: "a property before any element".into() })?.props.push(Property { name: name.to_string(), list: None, kind: k });
            }
            _ => return Err(Error::Parse { location: at(), message: format!("unexpected header line '{line}'") }),
        }
    }
    let text_words;
    let mut src = match format.as_deref() {
        Some("ascii") => {
            let text = std::str::from_utf8(&bytes[body..]).map_err(|_| Error::Parse { location: origin.to_string(), message: "ASCII PLY data is not text".into() })?;
            let first_line = header.lines().count() + 1;
            text_words = text.lines().enumerate().flat_map(|(i, l)| l.split_whitespace().map(move |w| (first_line + i, w))).collect::<Vec<_>>();
            Source::Text(text_words.into_iter().peekable())
        }
        Some("binary_little_endian") => Source::Binary { bytes, at: body, big: false },
        Some("binary_big_endian") => Source::Binary { bytes, at: body, big: true },
        other => return Err(Error::Parse { location: origin.to_string(), message: format!("PLY format {other:?}: expected ascii, binary_little_endian or binary_big_endian") }),
    };
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for e in &elements {
        // An element without properties takes no room whatever its count: nothing to read.
        if e.props.is_empty() {
            continue;
        }
        if !src.room_for(e) {
            return Err(Error::Parse { location: src.place(origin), message: format!("element '{}' declares {} instances, more than the rest of the file can hold", e.name, e.count) });
        }
        if (e.name == "vertex" || e.name == "face") && e.count > MAX_MESH_ELEMENTS {
            return Err(Error::Parse { location: origin.to_string(), message: format!("element '{}' has {} instances; at most {MAX_MESH_ELEMENTS} are accepted", e.name, e.count) });
        }
        let xyz: Vec<Option<usize>> = ["x", "y", "z"].iter().map(|c| e.props.iter().position(|p| p.name == *c && p.list.is_none())).collect();
        let faces = e.props.iter().position(|p| p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index"));
        let mut values = vec![0.0; e.props.len()];
        let mut face = Vec::new();
        for _ in 0..e.count {
            for (k, p) in e.props.iter().enumerate() {
                match p.list {
                    None => values[k] = src.next(p.kind, origin)?,
                    Some(c) => {
                        let n = src.next(c, origin)?;
                        if !(0.0..=1e6).contains(&n) {
                            return Err(Error::Parse { location: origin.to_string(), message: format!("element '{}': list length {n} is not plausible", e.name) });
                        }
                        face.clear();
                        let place = src.place(origin);
                        for _ in 0..n as usize {
                            face.push(src.next(p.kind, origin)?);
                        }
                        if Some(k) == faces {
                            if face.len() < 3 {
                                return Err(Error::Parse { location: place, message: format!("face {}: expected at least 3 vertex indices, got {}", triangles.len(), face.len()) });
                            }
                            if let Some(bad) = face.iter().find(|&&i| !(i >= 0.0 && i.fract() == 0.0 && i < u32::MAX as f64)) {
                                return Err(Error::Parse { location: place, message: format!("face {}: vertex index {bad} is not a whole number from 0", triangles.len()) });
                            }
                            let idx: Vec<usize> = face.iter().map(|&i| i as usize).collect();
                            fan(&idx, &mut triangles);
                        }
                    }
                }
            }
            if e.name == "vertex" {
                let get = |a: usize| xyz[a].map(|k| values[k]).unwrap_or(0.0);
                if xyz.iter().any(|x| x.is_none()) {
                    return Err(Error::Parse { location: origin.to_string(), message: "the vertex element needs x, y and z properties".into() });
                }
                vertices.push(DVec3::new(get(0), get(1), get(2)));
            }
        }
    }
    TriMesh::new(vertices, triangles, origin)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TETRA: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    const FACES: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

    fn volume(m: &TriMesh) -> f64 {
        m.repaired("t").unwrap().0.volume()
    }

    #[test]
    fn the_same_tetrahedron_from_every_format() {
        let mut obj = String::new();
        TETRA.iter().for_each(|v| obj += &format!("v {} {} {}\n", v[0], v[1], v[2]));
        FACES.iter().for_each(|f| obj += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
        let mut stl_text = String::from("solid t\n");
        let mut stl_bin = vec![0u8; 80];
        stl_bin.extend(4u32.to_le_bytes());
        for f in FACES {
            stl_text += "facet normal 0 0 0\nouter loop\n";
            stl_bin.extend([0u8; 12]);
            for i in f {
                let v = TETRA[i as usize];
                stl_text += &format!("vertex {} {} {}\n", v[0], v[1], v[2]);
                v.iter().for_each(|c| stl_bin.extend((*c as f32).to_le_bytes()));
            }
            stl_text += "endloop\nendfacet\n";
            stl_bin.extend([0u8; 2]);
        }
        stl_text += "endsolid t\n";
        let header = |fmt: &str| format!("ply\nformat {fmt} 1.0\ncomment t\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n");
        let mut ply_text = header("ascii");
        TETRA.iter().for_each(|v| ply_text += &format!("{} {} {} 255\n", v[0], v[1], v[2]));
        FACES.iter().for_each(|f| ply_text += &format!("3 {} {} {}\n", f[0], f[1], f[2]));
        let mut ply_be = header("binary_big_endian").into_bytes();
        for v in TETRA {
            v.iter().for_each(|c| ply_be.extend((*c as f32).to_be_bytes()));
            ply_be.push(255);
        }
        for f in FACES {
            ply_be.push(3);
            f.iter().for_each(|i| ply_be.extend((*i as i32).to_be_bytes()));
        }
        let meshes = [
            mesh_from_obj(&obj, "t.obj").unwrap(),
            mesh_from_stl(stl_text.as_bytes(), "t.stl").unwrap(),
            mesh_from_stl(&stl_bin, "t.stl").unwrap(),
            mesh_from_ply(ply_text.as_bytes(), "t.ply").unwrap(),
            mesh_from_ply(&ply_be, "t.ply").unwrap(),
        ];
        for m in &meshes {
            assert!((volume(m) - 1.0 / 6.0).abs() < 1e-7, "{}", volume(m));
        }
    }

    #[test]
    fn truncated_and_malformed_files_are_named() {
        let e = mesh_from_ply(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0\n", "cut.ply").unwrap_err().to_string();
        assert!(e.starts_with("cut.ply:7") && e.contains("more than the rest of the file"), "{e}");
        let e = mesh_from_ply(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 1 0 0 0 1 0\n3 0 1\n", "cut.ply").unwrap_err().to_string();
        assert!(e.starts_with("cut.ply") && e.contains("ends before"), "{e}");
        let e = mesh_from_stl(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n", "bad.stl").unwrap_err().to_string();
        assert!(e.starts_with("bad.stl:4"), "{e}");
        let e = mesh_from_stl(b"\x00\x01garbage", "junk.stl").unwrap_err().to_string();
        assert!(e.contains("neither ASCII"), "{e}");
        let e = mesh_from_obj("v 0 0 0\nv 1 0 0\nf 1 2\n", "two.obj").unwrap_err().to_string();
        assert!(e.starts_with("two.obj:3"), "{e}");
    }
}
