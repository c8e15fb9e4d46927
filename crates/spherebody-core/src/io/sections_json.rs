//! Cross-sectional outlines as JSON (`spherebody.sections`, version 1; docs/formats.md):
//! the input of a fit from sections, as digitised from x-rays or a survey (files are read
//! through [`crate::io::mesh_files::load_mesh`], by their `.json` extension).
//!
//! ```json
//! {"format": "spherebody.sections", "version": 1, "closed": false,
//!  "outlines": [[[x, y, z], ...], ...]}
//! ```

use crate::decompose::loft::loft_outlines;
use crate::decompose::TriMesh;
use crate::error::{Error, Result};
use crate::io::model_json::parse_json;
use glam::DVec3;
use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SectionsFile {
    format: String,
    version: u32,
    #[serde(default)]
    closed: bool,
    outlines: Vec<Vec<[f64; 3]>>,
}

/// The solid lofted from a sections file's outlines.
pub fn sections_from_json(text: &str, origin: &str) -> Result<TriMesh> {
    let f: SectionsFile = parse_json(text, origin)?;
    if f.format != "spherebody.sections" || f.version != 1 {
        return Err(Error::Parse { location: format!("{origin}: format"), message: "expected format \"spherebody.sections\" version 1".into() });
    }
    let outlines: Vec<Vec<DVec3>> = f.outlines.iter().map(|o| o.iter().map(|p| DVec3::from_array(*p)).collect()).collect();
    loft_outlines(&outlines, f.closed, origin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_prism_from_two_outlines_and_errors_with_paths() {
        let text = r#"{"format": "spherebody.sections", "version": 1,
            "outlines": [[[0,0,0],[1,0,0],[1,1,0],[0,1,0]], [[0,0,2],[1,0,2],[1,1,2],[0,1,2]]]}"#;
        let m = sections_from_json(text, "s.json").unwrap();
        assert!((m.volume() - 2.0).abs() < 1e-9, "{}", m.volume());
        let e = sections_from_json(r#"{"format": "spherebody.sections", "version": 1, "outlines": [[[0,0]]]}"#, "s.json").unwrap_err().to_string();
        assert!(e.contains("s.json:") && e.contains("outlines[0][0]"), "{e}");
        let e = sections_from_json(r#"{"format": "spherebody.sections", "version": 1, "outlines": [[[0,0,0]], [[1,1,1]]]}"#, "s.json").unwrap_err().to_string();
        assert!(e.contains("outlines"), "{e}");
    }
}
