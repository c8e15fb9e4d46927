//! `spherebody.Motion`: per-frame joint rotations (and translations, twists) with a frame
//! time, read and written as the project's motion JSON.

use crate::body::PyBody;
use crate::convert::{array, f64_data};
use crate::errors::{arg_err, IntoPy};
use crate::pose::PyPose;
use numpy::{AllowTypeChange, PyArrayLikeDyn};
use pyo3::prelude::*;
use spherebody_core::io::motion_json::{load_motion, save_motion, Motion};
use spherebody_core::model::BodyModel;
use spherebody_core::rotation::quat_is_valid;
use spherebody_core::Pose;
use std::path::PathBuf;
use std::sync::Arc;

/// A take on a body: per frame, joint rotations (and translations, twists) and the frame
/// time; read and written as the project's motion JSON.
#[pyclass(name = "Motion", module = "spherebody._core", frozen)]
pub struct PyMotion {
    model: Arc<BodyModel>,
    motion: Motion,
}

#[pymethods]
impl PyMotion {
    fn __repr__(&self) -> String {
        let m = &self.motion;
        format!("<spherebody.Motion on '{}': {} frames at {:.4} s ({:.2} s)>", self.model.name, m.n_frames, m.frame_time_s, m.n_frames as f64 * m.frame_time_s)
    }

    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py().import("spherebody._reprs")?.call_method1("motion_html", (slf,))
    }

    /// A motion from arrays: `rotations_wxyz` (N, J, 4) parent-relative, optional
    /// `translations` (N, J, 3) and `twist_rad` (N, S); `template` gives the reference and
    /// its placement.
    #[new]
    #[pyo3(signature = (body, rotations_wxyz, *, frame_time_s, translations = None, twist_rad = None, template = None))]
    fn new(
        body: PyRef<'_, PyBody>,
        rotations_wxyz: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
        frame_time_s: f64,
        translations: Option<PyArrayLikeDyn<'_, f64, AllowTypeChange>>,
        twist_rad: Option<PyArrayLikeDyn<'_, f64, AllowTypeChange>>,
        template: Option<PyRef<'_, PyPose>>,
    ) -> PyResult<Self> {
        let model = body.model.clone();
        let (nj, ns) = (model.n_joints(), model.n_segments());
        let (rot, shape) = f64_data(&rotations_wxyz, "rotations_wxyz", &[None, Some(nj), Some(4)])?;
        let n = shape[0];
        if let Some((i, _)) = rot.chunks_exact(4).enumerate().find(|(_, q)| !quat_is_valid([q[0], q[1], q[2], q[3]])) {
            return Err(arg_err(format!("frame {}: joint '{}': quaternion is not a rotation", i / nj, model.joint_names[i % nj])));
        }
        if !(frame_time_s.is_finite() && frame_time_s > 0.0) {
            return Err(arg_err("frame_time_s must be positive"));
        }
        let translations = translations.as_ref().map(|a| f64_data(a, "translations", &[Some(n), Some(nj), Some(3)]).map(|(d, _)| d.into_owned())).transpose()?;
        let twist_rad = twist_rad.as_ref().map(|a| f64_data(a, "twist_rad", &[Some(n), Some(ns)]).map(|(d, _)| d.into_owned())).transpose()?;
        let template = template.map_or_else(|| Pose::rest(&model), |p| p.pose.clone());
        let motion = Motion { frame_time_s, n_frames: n, rotations_wxyz: rot.into_owned(), translations, twist_rad, template };
        Ok(PyMotion { model, motion })
    }

    #[staticmethod]
    fn load(body: PyRef<'_, PyBody>, path: PathBuf) -> PyResult<Self> {
        let model = body.model.clone();
        let motion = load_motion(&path, &model).py_err()?;
        Ok(PyMotion { model, motion })
    }

    /// Writes the motion atomically.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        save_motion(&self.motion, &self.model, &path).py_err()
    }

    #[getter]
    fn n_frames(&self) -> usize {
        self.motion.n_frames
    }
    #[getter]
    fn frame_time_s(&self) -> f64 {
        self.motion.frame_time_s
    }
    #[getter]
    fn rotations_wxyz<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.motion.rotations_wxyz.clone(), &[self.motion.n_frames, self.model.n_joints(), 4])
    }
    #[getter]
    fn translations<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.motion.translations.as_ref().map(|t| array(py, t.clone(), &[self.motion.n_frames, self.model.n_joints(), 3])).transpose()
    }
    #[getter]
    fn twist_rad<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.motion.twist_rad.as_ref().map(|t| array(py, t.clone(), &[self.motion.n_frames, self.model.n_segments()])).transpose()
    }
    /// The reference segment and placement, as a pose at rest.
    #[getter]
    fn template(&self) -> PyPose {
        PyPose { model: self.model.clone(), pose: self.motion.template.clone() }
    }
}
