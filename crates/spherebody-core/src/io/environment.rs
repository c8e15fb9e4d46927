//! Environments: named planar polygons in world coordinates, from the project's JSON
//! (`spherebody.environment`, version 1) or from Wavefront OBJ, where each face is a polygon
//! named by its group (`g`), else its object (`o`), else its material (`usemtl`).

use crate::collide::Polygon;
use crate::error::{Error, Result};
use crate::io::files::read_text;
use crate::io::model_json::parse_json;
use crate::io::obj::parse_obj;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct EnvironmentFile {
    format: String,
    version: u32,
    polygons: Vec<PolygonRecord>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PolygonRecord {
    name: String,
    vertices: Vec<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    color: Option<[f64; 3]>,
}

pub fn environment_from_json(text: &str, origin: &str) -> Result<Vec<Polygon>> {
    let file: EnvironmentFile = parse_json(text, origin)?;
    if file.format != "spherebody.environment" || file.version != 1 {
        return Err(Error::Parse { location: format!("{origin}: format"), message: "expected format \"spherebody.environment\" version 1".into() });
    }
    file.polygons
        .iter()
        .enumerate()
        .map(|(i, p)| {
            Polygon::new(&p.name, p.vertices.iter().map(|v| DVec3::from_array(*v)).collect(), p.color)
                .map_err(|e| Error::Parse { location: format!("{origin}: polygons[{i}]"), message: e.to_string() })
        })
        .collect()
}

pub fn environment_to_json(polygons: &[Polygon]) -> String {
    let file = EnvironmentFile {
        format: "spherebody.environment".into(),
        version: 1,
        polygons: polygons.iter().map(|p| PolygonRecord { name: p.name.clone(), vertices: p.vertices.iter().map(|v| v.to_array()).collect(), color: p.color }).collect(),
    };
    serde_json::to_string_pretty(&file).expect("environments serialise") + "\n"
}

/// Wavefront OBJ ([`parse_obj`]): each face a polygon named by its group, object or
/// material, else "face N".
pub fn environment_from_obj(text: &str, origin: &str) -> Result<Vec<Polygon>> {
    let obj = parse_obj(text, origin)?;
    let mut polygons = Vec::with_capacity(obj.faces.len());
    for (k, f) in obj.faces.iter().enumerate() {
        let name = f.name.clone().unwrap_or_else(|| format!("face {}", k + 1));
        let corners: Vec<DVec3> = f.indices.iter().map(|&i| obj.vertices[i]).collect();
        let at = |e: Error| Error::Parse { location: format!("{origin}:{}", f.line), message: e.to_string() };
        match Polygon::new(&name, corners.clone(), None) {
            Ok(p) => polygons.push(p),
            // A mesh's face that is not flat is drawn as the triangles of its fan.
            Err(_) if corners.len() > 3 => {
                for t in 1..corners.len() - 1 {
                    polygons.push(Polygon::new(&name, vec![corners[0], corners[t], corners[t + 1]], None).map_err(at)?);
                }
            }
            Err(e) => return Err(at(e)),
        }
    }
    Ok(polygons)
}

/// Reads an environment: `.obj` as OBJ, anything else as the JSON format.
pub fn load_environment(path: &Path) -> Result<Vec<Polygon>> {
    let text = read_text(path)?;
    let origin = path.display().to_string();
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) {
        environment_from_obj(&text, &origin)
    } else {
        environment_from_json(&text, &origin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_groups_name_faces_and_errors_name_the_line() {
        let obj = "# a seat\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\ng seat cushion\nf 1 2 3 4\nusemtl red\nf -4/1/1 -3/2/2 -2/3/3\n";
        let p = environment_from_obj(obj, "s.obj").unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].name, "seat cushion");
        assert_eq!(p[1].name, "seat cushion", "the group still applies");
        let e = environment_from_obj("v 0 0 0\nf 1 2 3\n", "bad.obj").unwrap_err().to_string();
        assert!(e.starts_with("bad.obj:2: ") && e.contains("out of range"), "{e}");
    }

    #[test]
    fn json_round_trip() {
        let p = environment_from_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\no floor\nf 1 2 3\n", "x.obj").unwrap();
        let back = environment_from_json(&environment_to_json(&p), "x.json").unwrap();
        assert_eq!(back, p);
    }
}
