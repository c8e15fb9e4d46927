//! `spherebody.Capture`: a motion capture file's skeleton and channel values as arrays
//! (BVH now), with forward kinematics of the file's own skeleton.

use crate::convert::array;
use crate::errors::IntoPy;
use pyo3::prelude::*;
use spherebody_core::capture::bvh::{load_bvh, parse_bvh, write_bvh, BvhOptions};
use spherebody_core::capture::Capture;
use spherebody_core::capture::animation::Animation;
use spherebody_core::io::files::{read_text_lossy, write_atomic};
use std::path::PathBuf;

/// A BVH file as it is: the skeleton's joints, offsets and channels, and every frame's channel
/// values in the file's own units; written back exactly (`to_bvh`), or made an `Animation`.
#[pyclass(name = "Capture", module = "spherebody._core", frozen)]
pub struct PyCapture {
    pub capture: Capture,
}

#[pymethods]
impl PyCapture {
    /// Reads a BVH file. A `Frames:` count that disagrees with the data is an error unless
    /// `frames_mismatch_ok` (then a warning in `warnings`).
    #[staticmethod]
    #[pyo3(signature = (path, *, frames_mismatch_ok = false))]
    fn load_bvh(py: Python<'_>, path: PathBuf, frames_mismatch_ok: bool) -> PyResult<Self> {
        let capture = py.detach(|| load_bvh(&path, BvhOptions { frames_mismatch_ok })).py_err()?;
        Ok(PyCapture { capture })
    }

    /// Parses BVH text; `origin` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, *, origin = "<text>", frames_mismatch_ok = false))]
    fn from_bvh_text(text: &str, origin: &str, frames_mismatch_ok: bool) -> PyResult<Self> {
        Ok(PyCapture { capture: parse_bvh(text, origin, BvhOptions { frames_mismatch_ok }).py_err()? })
    }

    /// This capture in the common joint-tree form; `metres_per_unit` None guesses from the
    /// skeleton's size.
    #[pyo3(signature = (metres_per_unit = None))]
    fn to_animation(&self, metres_per_unit: Option<f64>) -> PyAnimation {
        let scale = metres_per_unit.unwrap_or_else(|| self.capture.guess_units().0);
        PyAnimation { anim: Animation::from_capture(&self.capture, scale) }
    }

    /// BVH text of this capture (reads back to the same skeleton and values).
    fn to_bvh(&self) -> String {
        write_bvh(&self.capture)
    }

    /// Writes BVH atomically.
    fn save_bvh(&self, path: PathBuf) -> PyResult<()> {
        write_atomic(&path, &write_bvh(&self.capture)).py_err()
    }

    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.capture.skeleton.names.clone()
    }
    /// Parent index of each joint, −1 for a root.
    #[getter]
    fn parents(&self) -> Vec<i64> {
        self.capture.skeleton.parent.iter().map(|p| p.map_or(-1, |p| p as i64)).collect()
    }
    /// (J, 3) rest offsets, file units.
    #[getter]
    fn offsets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let sk = &self.capture.skeleton;
        array(py, sk.offset.iter().flat_map(|o| o.to_array()).collect(), &[sk.n_joints(), 3])
    }
    /// Channel names per joint, in file order.
    #[getter]
    fn channels(&self) -> Vec<Vec<&'static str>> {
        self.capture.skeleton.channels.iter().map(|c| c.iter().map(|c| c.name()).collect()).collect()
    }
    /// Column of each joint's first channel in `values`.
    #[getter]
    fn channel_start(&self) -> Vec<usize> {
        self.capture.skeleton.channel_start.clone()
    }
    /// End sites as (joint index, (3,) offset).
    #[getter]
    fn end_sites(&self) -> Vec<(usize, [f64; 3])> {
        self.capture.skeleton.end_sites.iter().map(|(j, o)| (*j, o.to_array())).collect()
    }
    #[getter]
    fn frame_time_s(&self) -> f64 {
        self.capture.frame_time_s
    }
    #[getter]
    fn n_frames(&self) -> usize {
        self.capture.n_frames
    }
    #[getter]
    fn n_joints(&self) -> usize {
        self.capture.skeleton.n_joints()
    }
    /// (N, C) channel values: degrees for rotations, file units for positions.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.capture.values.clone(), &[self.capture.n_frames, self.capture.skeleton.n_channels()])
    }
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.capture.warnings.clone()
    }

    /// Metres per file unit guessed from the skeleton's span (bone lengths, whatever the rest
    /// pose), and the unit's name.
    fn guess_units(&self) -> (f64, &'static str) {
        self.capture.guess_units()
    }

    /// The units guess in full: `metres_per_unit`, `unit`, `span` (the longest path between
    /// two ends along the bones, file units) and `margin` (how much nearer 1.9 m the chosen
    /// unit puts the span than the next best, as a ratio; near 1 is unsure).
    fn units_guess<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let (scale, name, margin) = self.capture.guess_units_with_margin();
        let d = pyo3::types::PyDict::new(py);
        d.set_item("metres_per_unit", scale)?;
        d.set_item("unit", name)?;
        d.set_item("span", self.capture.span())?;
        d.set_item("margin", margin)?;
        Ok(d)
    }

    /// (N, J, 3) joint world positions by the file skeleton's own forward kinematics
    /// (translation = offset + position channels; rotations composed in listed order), times
    /// `scale`.
    #[pyo3(signature = (scale = 1.0))]
    fn positions<'py>(&self, py: Python<'py>, scale: f64) -> PyResult<Bound<'py, PyAny>> {
        let c = &self.capture;
        let data = py.detach(|| c.positions(scale));
        array(py, data, &[c.n_frames, c.skeleton.n_joints(), 3])
    }

    fn __repr__(&self) -> String {
        let c = &self.capture;
        format!("Capture({} joints, {} channels, {} frames at {:.6} s)", c.skeleton.n_joints(), c.skeleton.n_channels(), c.n_frames, c.frame_time_s)
    }
}

/// `spherebody.Animation`: any importer's result in one form — a joint tree with rest
/// offsets and per-frame local rotations and translations.
#[pyclass(name = "Animation", module = "spherebody._core", frozen)]
pub struct PyAnimation {
    pub anim: Animation,
}

#[pymethods]
impl PyAnimation {
    /// A BVH file; `metres_per_unit` None guesses from the skeleton's size.
    #[staticmethod]
    #[pyo3(signature = (path, *, metres_per_unit = None, frames_mismatch_ok = false))]
    fn load_bvh(py: Python<'_>, path: PathBuf, metres_per_unit: Option<f64>, frames_mismatch_ok: bool) -> PyResult<Self> {
        let c = py.detach(|| load_bvh(&path, BvhOptions { frames_mismatch_ok })).py_err()?;
        Ok(PyCapture { capture: c }.to_animation(metres_per_unit))
    }

    /// An ASF skeleton and an AMC motion on it; AMC stores no rate (CMU captures at 120 Hz).
    #[staticmethod]
    #[pyo3(signature = (asf, amc, *, fps = 120.0))]
    fn load_asf_amc(py: Python<'_>, asf: PathBuf, amc: PathBuf, fps: f64) -> PyResult<Self> {
        if !(fps.is_finite() && fps > 0.0) {
            return Err(crate::errors::arg_err(format!("fps {fps}: expected > 0")));
        }
        let (asf_text, amc_text) = (read_text_lossy(&asf).py_err()?, read_text_lossy(&amc).py_err()?);
        let anim = py
            .detach(|| {
                let sk = spherebody_core::capture::asf::parse_asf(&asf_text, &asf.display().to_string())?;
                spherebody_core::capture::asf::parse_amc(&sk, &amc_text, &amc.display().to_string(), 1.0 / fps)
            })
            .py_err()?;
        Ok(PyAnimation { anim })
    }

    /// A sphere body made from this skeleton itself (a segment per joint, spheres along the
    /// bones), which `rotations_wxyz` and `translations` pose directly: for files no joint map
    /// fits.
    #[pyo3(signature = (*, mass_kg = 70.0))]
    fn skeleton_body(&self, mass_kg: f64) -> PyResult<crate::body::PyBody> {
        let model = spherebody_core::capture::skeleton_body::skeleton_body(&self.anim, mass_kg).py_err()?;
        Ok(crate::body::PyBody { model: std::sync::Arc::new(model) })
    }

    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.anim.names.clone()
    }
    #[getter]
    fn parents(&self) -> Vec<i64> {
        self.anim.parent.iter().map(|p| p.map_or(-1, |p| p as i64)).collect()
    }
    /// (J, 3) rest offsets from the parent, metres.
    #[getter]
    fn offsets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = self.anim.metres_per_unit;
        array(py, self.anim.offset.iter().flat_map(|o| (*o * s).to_array()).collect(), &[self.anim.n_joints(), 3])
    }
    /// End sites as (joint index, (3,) offset in metres); their positions follow the joints'.
    #[getter]
    fn end_sites(&self) -> Vec<(usize, [f64; 3])> {
        self.anim.end_sites.iter().map(|(j, o)| (*j, (*o * self.anim.metres_per_unit).to_array())).collect()
    }
    #[getter]
    fn metres_per_unit(&self) -> f64 {
        self.anim.metres_per_unit
    }
    /// What the importer changed to read the file (position channels below the root, root
    /// motion moved to the root), one line each.
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.anim.notes.clone()
    }
    #[getter]
    fn frame_time_s(&self) -> f64 {
        self.anim.frame_time_s
    }
    #[getter]
    fn n_frames(&self) -> usize {
        self.anim.n_frames
    }
    #[getter]
    fn n_joints(&self) -> usize {
        self.anim.n_joints()
    }
    /// (N, J, 4) local rotations, scalar first.
    #[getter]
    fn rotations_wxyz<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = self.anim.rotations.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect();
        array(py, d, &[self.anim.n_frames, self.anim.n_joints(), 4])
    }
    /// (N, J, 3) local translations (offset plus any position channels), metres.
    #[getter]
    fn translations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = self.anim.metres_per_unit;
        array(py, self.anim.translations.iter().flat_map(|t| (*t * s).to_array()).collect(), &[self.anim.n_frames, self.anim.n_joints(), 3])
    }
    /// (N, J + E, 3) world positions in metres: the joints, then the end sites.
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let a = &self.anim;
        let d = py.detach(|| a.positions());
        array(py, d, &[a.n_frames, a.n_joints() + a.end_sites.len(), 3])
    }

    /// (N, J, 4) world rotations of the joints, scalar first.
    fn world_rotations_wxyz<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let a = &self.anim;
        let q = py.detach(|| a.world_rotations());
        array(py, q.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect(), &[a.n_frames, a.n_joints(), 4])
    }

    fn __repr__(&self) -> String {
        format!("Animation({} joints, {} frames at {:.6} s, {} m per unit)", self.anim.n_joints(), self.anim.n_frames, self.anim.frame_time_s, self.anim.metres_per_unit)
    }
}

/// Checks a C3D file's header and parameter section before a reader trusts them (see
/// `spherebody_core::capture::c3d_check`): a dict of processor, points, frames_declared,
/// frames_present, rate_hz, parameters, or a `ParseError` naming the byte.
#[pyfunction]
#[pyo3(signature = (data, origin = "<c3d>"))]
pub fn check_c3d<'py>(py: Python<'py>, data: &[u8], origin: &str) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let s = spherebody_core::capture::c3d_check::check_c3d(data, origin).py_err()?;
    let d = pyo3::types::PyDict::new(py);
    d.set_item("processor", s.processor)?;
    d.set_item("points", s.points)?;
    d.set_item("frames_declared", s.frames_declared)?;
    d.set_item("frames_present", s.frames_present)?;
    d.set_item("rate_hz", s.rate_hz)?;
    d.set_item("parameters", s.parameters)?;
    Ok(d)
}
