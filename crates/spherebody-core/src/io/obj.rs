//! Wavefront OBJ, the part both environments and meshes need: `v`, `f` (1-based or negative
//! indices, `i/t/n` forms), `g`, `o`, `usemtl`; other statements are ignored. Errors name
//! `file:line`.

use crate::error::{Error, Result};
use glam::DVec3;

#[derive(Debug, Clone, PartialEq)]
pub struct ObjFace {
    /// 0-based vertex indices.
    pub indices: Vec<usize>,
    /// The face's group (`g`), else object (`o`), else material (`usemtl`).
    pub name: Option<String>,
    /// 1-based line, for errors.
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Obj {
    pub vertices: Vec<DVec3>,
    pub faces: Vec<ObjFace>,
}

pub fn parse_obj(text: &str, origin: &str) -> Result<Obj> {
    let mut obj = Obj::default();
    let (mut group, mut object, mut material) = (None::<String>, None::<String>, None::<String>);
    for (n, raw) in text.lines().enumerate() {
        let at = || format!("{origin}:{}", n + 1);
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let xyz: Vec<f64> = words.take(3).map(|w| w.parse::<f64>()).collect::<std::result::Result<_, _>>().map_err(|_| Error::Parse { location: at(), message: format!("expected 'v x y z', got '{line}'") })?;
                if xyz.len() != 3 || xyz.iter().any(|v| !v.is_finite()) {
                    return Err(Error::Parse { location: at(), message: format!("expected 'v x y z' with finite numbers, got '{line}'") });
                }
                obj.vertices.push(DVec3::new(xyz[0], xyz[1], xyz[2]));
            }
            Some("f") => {
                let mut indices = Vec::new();
                for w in words {
                    let idx = w.split('/').next().unwrap_or("");
                    let i: i64 = idx.parse().map_err(|_| Error::Parse { location: at(), message: format!("bad vertex index '{w}'") })?;
                    let k = if i > 0 { i - 1 } else { obj.vertices.len() as i64 + i };
                    let k = usize::try_from(k).ok().filter(|&k| k < obj.vertices.len()).ok_or_else(|| Error::Parse {
                        location: at(),
                        message: format!("vertex index {i} is out of range (1..={} defined so far)", obj.vertices.len()),
                    })?;
                    indices.push(k);
                }
                let name = group.clone().or_else(|| object.clone()).or_else(|| material.clone());
                obj.faces.push(ObjFace { indices, name, line: n + 1 });
            }
            Some("g") => group = Some(words.collect::<Vec<_>>().join(" ")).filter(|s| !s.is_empty()),
            Some("o") => object = Some(words.collect::<Vec<_>>().join(" ")).filter(|s| !s.is_empty()),
            Some("usemtl") => material = Some(words.collect::<Vec<_>>().join(" ")).filter(|s| !s.is_empty()),
            _ => {}
        }
    }
    if obj.faces.is_empty() {
        return Err(Error::Parse { location: origin.to_string(), message: "no faces".into() });
    }
    Ok(obj)
}
