//! Labanotation (seed §6, the paper's first application): scores read and written in the
//! two formats in use, MAE's XML and Microsoft's LabanotationSuite JSON, through one score
//! model ([`score::Score`]); performed by a body as the paper planned (`concepts`: the
//! primitive movement concepts, `processors`: one per part, `perform`: the monitor);
//! movement read back as a score (`transcribe`, with `observe` the shared reading of where
//! parts point); the staff drawn (`staff_svg`).
//!
//! **Direction convention.** A part's direction is its extremity from its base (upper arm
//! shoulder→elbow, forearm elbow→wrist, whole arm shoulder→wrist; legs alike; the head where
//! the face points) in the *standard cross of axes*: up the vertical, forward where the
//! pelvis faces; eight horizontal directions 45° apart, levels ±45°, place high/low straight
//! up/down. It is Hutchinson Guest's standard system, the one MAE and the LabanotationSuite
//! use, so their scores mean what they meant to their writers. The pelvis (not the chest) is
//! the front because arm gestures turn the chest and must not turn their own reference.

pub mod concepts;
pub mod mae_xml;
pub mod observe;
pub mod ms_json;
pub mod perform;
pub mod processors;
pub mod score;
pub mod staff_svg;
pub mod transcribe;

pub use score::Score;

use crate::error::{Error, Result};
use std::path::Path;

/// A score's file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// MAE Labanotation XML (`.laban`, `.xml`).
    MaeXml,
    /// Microsoft LabanotationSuite gesture JSON (`.json`).
    MsJson,
}

impl Format {
    /// The format a file name says: `.json` is LabanotationSuite JSON, `.laban` and `.xml`
    /// MAE XML.
    pub fn of_path(path: &Path) -> Result<Format> {
        match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
            Some("json") => Ok(Format::MsJson),
            Some("laban") | Some("xml") => Ok(Format::MaeXml),
            _ => Err(Error::Value(format!(
                "{}: a score file is .laban or .xml (MAE Labanotation XML) or .json (LabanotationSuite)",
                path.display()
            ))),
        }
    }
}

/// Reads a score in `format`; returns it with the reader's warnings.
pub fn parse(text: &str, origin: &str, format: Format) -> Result<(Score, Vec<String>)> {
    let (score, warnings) = match format {
        Format::MaeXml => (mae_xml::parse_mae_xml(text, origin)?, Vec::new()),
        Format::MsJson => ms_json::parse_ms_json(text, origin)?,
    };
    score.validate(origin)?;
    Ok((score, warnings))
}

/// Writes a score in `format`; returns the text with what the format could not hold.
pub fn write(score: &Score, format: Format) -> Result<(String, Vec<String>)> {
    score.validate(if score.title.is_empty() { "score" } else { &score.title })?;
    Ok(match format {
        Format::MaeXml => (mae_xml::write_mae_xml(score), Vec::new()),
        Format::MsJson => ms_json::write_ms_json(score),
    })
}

/// Reads a score file (the format from its name).
pub fn load(path: &Path) -> Result<(Score, Vec<String>)> {
    let format = Format::of_path(path)?;
    let text = crate::io::files::read_text(path)?;
    parse(&text, &path.display().to_string(), format)
}
