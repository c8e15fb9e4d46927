//! `spherebody.Score`: a Labanotation score read from MAE XML or LabanotationSuite JSON,
//! listed, and written in either format.

use crate::body::PyBody;
use crate::convert::array;
use crate::errors::IntoPy;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spherebody_core::error::Error;
use spherebody_core::io::files::write_atomic;
use crate::anatomy::{rotations_arg, translations_arg};
use crate::convert::f64_data;
use glam::DVec3;
use numpy::{AllowTypeChange, PyArrayLikeDyn};
use spherebody_core::laban::perform::{perform, PerformOptions};
use spherebody_core::laban::staff_svg::staff_svg;
use spherebody_core::laban::transcribe::{agreement, transcribe as transcribe_motion, TranscribeOptions};
use spherebody_core::laban::concepts::{direction_vector as concept_vector, Piece};
use spherebody_core::laban::observe::{nearest, Parts, Poser};
use spherebody_core::laban::score::{Horizontal, Level, Side, Symbol};
use spherebody_core::laban::{self, Format, Score};
use std::path::PathBuf;

fn format_named(name: &str) -> PyResult<Format> {
    match name {
        "laban" | "xml" | "mae" => Ok(Format::MaeXml),
        "json" | "labanotationsuite" => Ok(Format::MsJson),
        other => Err(Error::Value(format!("format '{other}': expected 'laban' (MAE XML) or 'json' (LabanotationSuite)"))).py_err(),
    }
}

/// A Labanotation score: staff, columns and symbols, read and written as MAE XML or
/// LabanotationSuite JSON; performed by a body (`perform`), drawn (`svg`), compared.
#[pyclass(name = "Score", module = "spherebody._core", frozen)]
pub struct PyScore {
    pub score: Score,
    warnings: Vec<String>,
}

#[pymethods]
impl PyScore {
    /// Reads a score: `.laban` / `.xml` as MAE Labanotation XML, `.json` as a
    /// LabanotationSuite gesture. What the reader skipped is in `warnings`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let (score, warnings) = py.detach(|| laban::load(&path)).py_err()?;
        Ok(PyScore { score, warnings })
    }

    /// Parses score text in `format` ('laban' or 'json'); `origin` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, *, format, origin = "<text>"))]
    fn from_text(text: &str, format: &str, origin: &str) -> PyResult<Self> {
        let (score, warnings) = laban::parse(text, origin, format_named(format)?).py_err()?;
        Ok(PyScore { score, warnings })
    }

    /// The score as text in `format` ('laban' or 'json'): (text, what the format could
    /// not hold).
    fn to_text(&self, format: &str) -> PyResult<(String, Vec<String>)> {
        laban::write(&self.score, format_named(format)?).py_err()
    }

    /// Writes the score atomically, the format from the file name; returns what the format
    /// could not hold.
    fn save(&self, path: PathBuf) -> PyResult<Vec<String>> {
        let (text, lost) = laban::write(&self.score, Format::of_path(&path).py_err()?).py_err()?;
        write_atomic(&path, &text).py_err()?;
        Ok(lost)
    }

    /// One line per symbol, in time order.
    fn text(&self) -> String {
        self.score.text()
    }

    #[getter]
    fn title(&self) -> String {
        self.score.title.clone()
    }
    #[getter]
    fn authors(&self) -> Vec<String> {
        self.score.authors.clone()
    }
    #[getter]
    fn measures(&self) -> u32 {
        self.score.measures
    }
    #[getter]
    fn beats_per_measure(&self) -> u32 {
        self.score.beats_per_measure
    }
    #[getter]
    fn beat_duration_s(&self) -> f64 {
        self.score.beat_duration_s
    }
    /// The staff's length: the starting position and every measure, in seconds.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.score.duration_s()
    }
    /// What the reader skipped (keyframes the LabanotationSuite player never reaches).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// The column definitions: index, part, side (None for the head and other areas).
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.score
            .columns
            .iter()
            .map(|c| {
                let d = PyDict::new(py);
                d.set_item("index", c.index)?;
                d.set_item("part", c.part.part.name())?;
                d.set_item("side", c.part.side.map(|s| s.name()))?;
                Ok(d)
            })
            .collect()
    }

    /// The symbols in file order: column, part, side, measure, beat, duration_beats,
    /// start_s, end_s, hold, symbol ('direction' with horizontal and level, or 'turn' with
    /// clockwise and degrees).
    fn movements<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let s = &self.score;
        s.movements
            .iter()
            .map(|m| {
                let d = PyDict::new(py);
                let part = s.column_part(m.column);
                d.set_item("column", m.column)?;
                d.set_item("part", part.map(|p| p.part.name()))?;
                d.set_item("side", part.and_then(|p| p.side).map(|s| s.name()))?;
                d.set_item("measure", m.measure)?;
                d.set_item("beat", m.beat)?;
                d.set_item("duration_beats", m.duration)?;
                let (t0, t1) = s.start_end_s(m);
                d.set_item("start_s", t0)?;
                d.set_item("end_s", t1)?;
                d.set_item("hold", m.hold)?;
                match m.symbol {
                    Symbol::Direction { horizontal, level } => {
                        d.set_item("symbol", "direction")?;
                        d.set_item("horizontal", horizontal.name())?;
                        d.set_item("level", level.name())?;
                    }
                    Symbol::Turn { clockwise, degrees } => {
                        d.set_item("symbol", "turn")?;
                        d.set_item("clockwise", clockwise)?;
                        d.set_item("degrees", degrees)?;
                    }
                }
                Ok(d)
            })
            .collect()
    }

    /// The score performed by `body` (the paper's pipeline: primitive movement concepts,
    /// a processor per limb and the head, and the monitor that schedules them, keeps the
    /// joints in their ranges and the body out of itself). Returns a dict: rotations_wxyz
    /// (N, J, 4) parent-relative, translations (N, J, 3), frame_time_s, checks (per
    /// direction symbol: movement, part, side, time_s, frame, nominal, achieved (body-frame
    /// unit vectors), error_deg), clamped_frames, untangled_frames, held_frames (parts held
    /// back where they met), notes.
    #[pyo3(signature = (body, *, fps = 30.0, untangle = true, level = "full"))]
    fn perform<'py>(&self, py: Python<'py>, body: &PyBody, fps: f64, untangle: bool, level: &str) -> PyResult<Bound<'py, PyDict>> {
        let opts = PerformOptions { fps, untangle, level: body.level(level)? };
        let model = body.model.clone();
        let p = py.detach(|| perform(&self.score, &model, &opts)).py_err()?;
        let nj = model.n_joints();
        let d = PyDict::new(py);
        let q: Vec<f64> = p.rotations.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect();
        d.set_item("rotations_wxyz", array(py, q, &[p.n_frames, nj, 4])?)?;
        let t: Vec<f64> = p.translations.iter().flat_map(|t| [t.x, t.y, t.z]).collect();
        d.set_item("translations", array(py, t, &[p.n_frames, nj, 3])?)?;
        d.set_item("frame_time_s", p.frame_time_s)?;
        let checks = p
            .checks
            .iter()
            .map(|c| {
                let e = PyDict::new(py);
                e.set_item("movement", c.movement)?;
                e.set_item("part", c.piece.name())?;
                e.set_item("side", c.side.map(|s| s.name()))?;
                e.set_item("time_s", c.time_s)?;
                e.set_item("frame", c.frame)?;
                e.set_item("nominal", (c.nominal.x, c.nominal.y, c.nominal.z))?;
                e.set_item("achieved", (c.achieved.x, c.achieved.y, c.achieved.z))?;
                e.set_item("error_deg", c.error_deg)?;
                Ok(e)
            })
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("checks", checks)?;
        d.set_item("clamped_frames", p.clamped_frames)?;
        d.set_item("untangled_frames", p.untangled_frames)?;
        d.set_item("held_frames", p.held_frames)?;
        d.set_item("notes", p.notes)?;
        Ok(d)
    }

    /// The score drawn as a notator writes it: an SVG document (staff, bar lines, columns
    /// named at their foot, direction symbols shaded by level, lengths by duration).
    fn svg(&self) -> String {
        staff_svg(&self.score)
    }

    /// How far `other` agrees with this score: per body part its symbols in order (a
    /// repeat of a part's last symbol is a hold, not counted), matched when the same
    /// symbol ends within `beat_tolerance` beats. Returns {symbols, matched, missing,
    /// extra} (missing: this score's symbols `other` lacks; extra: the reverse).
    #[pyo3(signature = (other, *, beat_tolerance = 1.0))]
    fn agreement<'py>(&self, py: Python<'py>, other: &PyScore, beat_tolerance: f64) -> PyResult<Bound<'py, PyDict>> {
        let a = agreement(&self.score, &other.score, beat_tolerance);
        let d = PyDict::new(py);
        d.set_item("symbols", a.symbols)?;
        d.set_item("matched", a.matched)?;
        d.set_item("missing", a.missing)?;
        d.set_item("extra", a.extra)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("<Score '{}': {} symbols, {:.2} s>", self.score.title, self.score.movements.len(), self.score.duration_s())
    }
}

/// A motion of `body` read back as a score: parent-relative `rotations_wxyz` (N, J, 4), the
/// root's `translations` (N, J, 3) or none, frames `frame_time_s` apart. The staff is
/// `like`'s (its timing, its columns, keyframes or not) or, without one, a
/// LabanotationSuite gesture's (head, upper arms and forearms, keyframes). Returns the
/// score and, per symbol, the angle (degrees) between the part and the direction written.
#[pyfunction]
#[pyo3(signature = (body, rotations_wxyz, *, translations = None, frame_time_s, like = None, title = "take", keyframes = None))]
#[allow(clippy::too_many_arguments)]
pub fn transcribe<'py>(
    py: Python<'py>,
    body: &PyBody,
    rotations_wxyz: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    translations: Option<PyArrayLikeDyn<'py, f64, AllowTypeChange>>,
    frame_time_s: f64,
    like: Option<&PyScore>,
    title: &str,
    keyframes: Option<bool>,
) -> PyResult<(PyScore, Vec<f64>)> {
    let model = body.model.clone();
    let (q, n, _) = rotations_arg(&model, &rotations_wxyz)?;
    let t = translations_arg(&model, translations.as_ref(), n)?;
    let mut opts = like.map_or_else(|| TranscribeOptions::gesture(title), |s| TranscribeOptions::like(&s.score));
    opts.title = title.to_string();
    if let Some(k) = keyframes {
        opts.keyframes = k;
    }
    let tr = py.detach(|| transcribe_motion(&model, &q, &t, n, frame_time_s, &opts)).py_err()?;
    Ok((PyScore { score: tr.score, warnings: Vec::new() }, tr.class_angle_deg))
}

fn piece_named(name: &str) -> PyResult<Piece> {
    [Piece::Arm, Piece::UpperArm, Piece::LowerArm, Piece::Leg, Piece::Thigh, Piece::LowerLeg, Piece::Head]
        .into_iter()
        .find(|p| p.name() == name)
        .ok_or_else(|| Error::Value(format!("part '{name}': expected arm, upper_arm, lower_arm, leg, thigh, lower_leg or head")))
        .py_err()
}

/// Where the parts point over a motion, as the notation reads them: (N, P, 3) unit vectors
/// in the body frame of the standard cross (x forward where the pelvis faces, y left, z up),
/// for `parts` as (part, side) pairs — part one of arm, upper_arm, lower_arm, leg, thigh,
/// lower_leg (side 'left' or 'right') or head (side None).
#[pyfunction]
#[pyo3(signature = (body, rotations_wxyz, *, translations = None, parts))]
pub fn part_directions<'py>(
    py: Python<'py>,
    body: &PyBody,
    rotations_wxyz: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    translations: Option<PyArrayLikeDyn<'py, f64, AllowTypeChange>>,
    parts: Vec<(String, Option<String>)>,
) -> PyResult<Bound<'py, PyAny>> {
    let model = body.model.clone();
    let (q, n, _) = rotations_arg(&model, &rotations_wxyz)?;
    let nj = model.n_joints();
    let t = translations_arg(&model, translations.as_ref(), n)?;
    let mut wanted = Vec::new();
    for (part, side) in &parts {
        let piece = piece_named(part)?;
        let side = match side.as_deref() {
            None => None,
            Some("left") => Some(Side::Left),
            Some("right") => Some(Side::Right),
            Some(o) => return Err(Error::Value(format!("side '{o}': expected 'left' or 'right'"))).py_err(),
        };
        if (piece == Piece::Head) != side.is_none() {
            return Err(Error::Value(format!("part '{part}': the head has no side, every other part needs one"))).py_err();
        }
        wanted.push((piece, side));
    }
    let observed = Parts::new(&model).py_err()?;
    let mut poser = Poser::new(&model).py_err()?;
    let out: Vec<f64> = py
        .detach(|| -> spherebody_core::error::Result<Vec<f64>> {
            let mut out = Vec::with_capacity(n * wanted.len() * 3);
            for f in 0..n {
                let posed = poser.pose(&model, &q[f * nj..(f + 1) * nj], if t.is_empty() { DVec3::ZERO } else { t[f * nj] })?;
                out.extend(wanted.iter().flat_map(|&(p, s)| observed.direction(&model, &posed, p, s).to_array()));
            }
            Ok(out)
        })
        .py_err()?;
    array(py, out, &[n, wanted.len(), 3])
}

/// The unit vector (body frame: x forward, y left, z up) of a direction symbol, e.g.
/// `direction_vector("right-forward", "high")`.
#[pyfunction]
pub fn direction_vector(horizontal: &str, level: &str) -> PyResult<(f64, f64, f64)> {
    let h = Horizontal::parse(horizontal).ok_or_else(|| Error::Value(format!("direction '{horizontal}': expected place, forward, right-forward, right, … left-forward"))).py_err()?;
    let l = Level::parse(level).ok_or_else(|| Error::Value(format!("level '{level}': expected low, middle or high"))).py_err()?;
    let v = concept_vector(h, l);
    Ok((v.x, v.y, v.z))
}

/// The nearest of the 26 directions to each of `vectors` (M, 3) in the body frame:
/// (horizontal, level, angle in degrees) per vector.
#[pyfunction]
pub fn nearest_direction(vectors: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<Vec<(String, String, f64)>> {
    let (data, _) = f64_data(&vectors, "vectors", &[None, Some(3)])?;
    Ok(data
        .chunks_exact(3)
        .map(|c| {
            let ((h, l), a) = nearest(DVec3::new(c[0], c[1], c[2]).normalize_or_zero());
            (h.name().to_string(), l.name().to_string(), a)
        })
        .collect())
}
