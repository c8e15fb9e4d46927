//! `spherebody.Pose`: joint rotations (any form in, unit quaternions inside), frames,
//! free-joint translations, twists, and the reference segment with its placement.

use crate::convert::{array, f64_data, tuple4};
use crate::errors::{arg_err, IntoPy};
use numpy::{AllowTypeChange, PyArrayLikeDyn};
use pyo3::prelude::*;
use spherebody_core::io::pose_json;
use spherebody_core::model::BodyModel;
use spherebody_core::rotation::{quat_from_forms, quat_from_wxyz, quat_to_wxyz};
use spherebody_core::{JointFrame, Pose};
use glam::{DQuat, DVec3};
use std::path::PathBuf;
use std::sync::Arc;

/// One posture of a body: a rotation per joint (parent-relative, or against any frame), the
/// reference segment and where it is placed, free-joint translations and segment twists.
/// Set joints by anatomical angles (`set("l_knee", flexion_deg=60)`) or rotations.
#[pyclass(name = "Pose", module = "spherebody._core")]
#[derive(Clone)]
pub struct PyPose {
    pub model: Arc<BodyModel>,
    pub pose: Pose,
}

impl PyPose {
    pub fn rest(model: Arc<BodyModel>) -> PyPose {
        let pose = Pose::rest(&model);
        PyPose { model, pose }
    }
}

#[pymethods]
impl PyPose {
    #[new]
    fn new(body: &Bound<'_, crate::body::PyBody>) -> Self {
        PyPose::rest(body.get().model.clone())
    }

    /// Sets a joint's rotation. One form: `quat_wxyz`; `euler_deg` or `euler_rad` with
    /// `order` ("XYZ" intrinsic, "xyz" extrinsic); `rotvec_rad`; `matrix` — the orientation
    /// of the joint's child segment relative to `frame` ("parent", "world" or a segment
    /// name). Or anatomical angles by name, the unit in the keyword: `flexion_deg=60`,
    /// `internal_rotation_rad=0.3` (`Body.joint_angles(joint)` lists a joint's names); the
    /// joint's other angles keep their values, and the frame is the parent. Returns the
    /// pose, for chaining.
    #[pyo3(signature = (joint, *, quat_wxyz = None, euler_deg = None, euler_rad = None, order = None, rotvec_rad = None, matrix = None, frame = "parent", **angles))]
    #[allow(clippy::too_many_arguments)]
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        joint: &str,
        quat_wxyz: Option<[f64; 4]>,
        euler_deg: Option<[f64; 3]>,
        euler_rad: Option<[f64; 3]>,
        order: Option<&str>,
        rotvec_rad: Option<[f64; 3]>,
        matrix: Option<[[f64; 3]; 3]>,
        frame: &str,
        angles: Option<&Bound<'py, pyo3::types::PyDict>>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let j = slf.model.joint_index(joint).py_err()?;
        let named = crate::pose_angles::named(&slf.model, j, angles)?;
        if let Some(named) = named {
            let forms = [quat_wxyz.is_some(), euler_deg.is_some(), euler_rad.is_some(), rotvec_rad.is_some(), matrix.is_some()];
            if forms.iter().any(|f| *f) || frame != "parent" {
                return Err(arg_err("anatomical angles are parent-relative and take no other rotation form or frame"));
            }
            let a = slf.model.joint_angles[j].as_ref().expect("named() checked the joint has angles");
            let start = if slf.pose.frame[j] == JointFrame::Parent { a.angles(slf.pose.rotation[j]) } else { [0.0; 3] };
            let t = a.set(start, &named).map_err(|e| arg_err(format!("joint '{joint}': {e}")))?;
            slf.pose.rotation[j] = a.rotation(t);
            slf.pose.frame[j] = JointFrame::Parent;
            return Ok(slf);
        }
        if euler_deg.is_some() && euler_rad.is_some() {
            return Err(arg_err("give euler_deg or euler_rad, not both"));
        }
        let euler = euler_deg.or(euler_rad);
        let q = quat_from_forms(quat_wxyz, euler, order, euler_deg.is_some(), rotvec_rad, matrix)
            .map_err(|e| arg_err(e.to_string().replace("euler (with order)", "euler_deg or euler_rad (with order)").replace("rotvec", "rotvec_rad").replace("'euler'", "'euler_deg' / 'euler_rad'")))?;
        let f = JointFrame::from_name(&slf.model, frame).py_err()?;
        slf.pose.rotation[j] = q;
        slf.pose.frame[j] = f;
        Ok(slf)
    }

    /// A joint's rotation as given, `[w, x, y, z]`.
    fn quat(&self, joint: &str) -> PyResult<(f64, f64, f64, f64)> {
        Ok(tuple4(quat_to_wxyz(self.pose.rotation[self.model.joint_index(joint).py_err()?])))
    }

    /// The frame a joint's rotation is given in.
    fn frame(&self, joint: &str) -> PyResult<String> {
        Ok(self.pose.frame[self.model.joint_index(joint).py_err()?].name(&self.model))
    }

    /// Translation of a free joint (metres, in its parent frame).
    fn set_translation<'py>(mut slf: PyRefMut<'py, Self>, joint: &str, xyz: [f64; 3]) -> PyResult<PyRefMut<'py, Self>> {
        let j = slf.model.joint_index(joint).py_err()?;
        slf.pose.translation[j] = DVec3::from_array(xyz);
        if let Err(e) = slf.pose.validate(&slf.model) {
            slf.pose.translation[j] = DVec3::ZERO;
            return Err(crate::errors::to_py(e));
        }
        Ok(slf)
    }

    /// Twist angle (radians) of a twisting segment.
    fn set_twist<'py>(mut slf: PyRefMut<'py, Self>, segment: &str, angle_rad: f64) -> PyResult<PyRefMut<'py, Self>> {
        let s = slf.model.segment_index(segment).py_err()?;
        let old = slf.pose.twist_rad[s];
        slf.pose.twist_rad[s] = angle_rad;
        if let Err(e) = slf.pose.validate(&slf.model) {
            slf.pose.twist_rad[s] = old;
            return Err(crate::errors::to_py(e));
        }
        Ok(slf)
    }

    /// Makes `segment` the reference, placed in the world at `position` with rotation
    /// `quat_wxyz` (or a 3×3 `matrix`).
    #[pyo3(signature = (segment, *, position = [0.0, 0.0, 0.0], quat_wxyz = None, matrix = None))]
    fn set_reference<'py>(
        mut slf: PyRefMut<'py, Self>,
        segment: &str,
        position: [f64; 3],
        quat_wxyz: Option<[f64; 4]>,
        matrix: Option<[[f64; 3]; 3]>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let s = slf.model.segment_index(segment).py_err()?;
        let q = match (quat_wxyz, matrix) {
            (None, None) => DQuat::IDENTITY,
            (q, m) => quat_from_forms(q, None, None, false, None, m).py_err()?,
        };
        if !DVec3::from_array(position).is_finite() {
            return Err(arg_err("position must be finite"));
        }
        slf.pose.reference = s;
        slf.pose.placement_rotation = q;
        slf.pose.placement_translation = DVec3::from_array(position);
        Ok(slf)
    }

    #[getter]
    fn reference(&self) -> String {
        self.model.segment_names[self.pose.reference].clone()
    }

    /// world_from_reference as a 4×4 matrix.
    #[getter]
    fn placement<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m = glam::DMat4::from(self.pose.placement());
        array(py, m.transpose().to_cols_array().to_vec(), &[4, 4])
    }

    /// (J, 4) joint rotations `[w, x, y, z]` as given (each in its joint's frame).
    #[getter]
    fn get_rotations_wxyz<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.pose.rotation.iter().flat_map(|q| quat_to_wxyz(*q)).collect(), &[self.model.n_joints(), 4])
    }

    #[setter]
    fn set_rotations_wxyz(&mut self, value: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<()> {
        let nj = self.model.n_joints();
        let (data, _) = f64_data(&value, "rotations_wxyz", &[Some(nj), Some(4)])?;
        let mut q = Vec::with_capacity(nj);
        for j in 0..nj {
            let r = &data[4 * j..4 * j + 4];
            q.push(quat_from_wxyz([r[0], r[1], r[2], r[3]]).map_err(|e| arg_err(format!("joint '{}': {e}", self.model.joint_names[j])))?);
        }
        self.pose.rotation = q;
        Ok(())
    }

    /// (J, 3) free-joint translations.
    #[getter]
    fn translations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.pose.translation.iter().flat_map(|t| t.to_array()).collect(), &[self.model.n_joints(), 3])
    }

    /// (S,) twist angles.
    #[getter]
    fn twist_rad<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.pose.twist_rad.clone(), &[self.model.n_segments()])
    }

    fn copy(&self) -> PyPose {
        self.clone()
    }

    fn to_json(&self) -> String {
        pose_json::pose_to_json(&self.pose, &self.model)
    }

    /// Writes the pose atomically.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        pose_json::save_pose(&self.pose, &self.model, &path).py_err()
    }

    #[staticmethod]
    fn load(body: &Bound<'_, crate::body::PyBody>, path: PathBuf) -> PyResult<PyPose> {
        let model = body.get().model.clone();
        let pose = pose_json::load_pose(&path, &model).py_err()?;
        Ok(PyPose { model, pose })
    }

    #[staticmethod]
    #[pyo3(signature = (body, text, *, origin = "<string>"))]
    fn from_json(body: &Bound<'_, crate::body::PyBody>, text: &str, origin: &str) -> PyResult<PyPose> {
        let model = body.get().model.clone();
        let pose = pose_json::pose_from_json(text, origin, &model).py_err()?;
        Ok(PyPose { model, pose })
    }

    fn __eq__(&self, other: &PyPose) -> bool {
        Arc::ptr_eq(&self.model, &other.model) && self.pose == other.pose
    }

    fn __repr__(&self) -> String {
        let set = self.pose.rotation.iter().filter(|q| **q != DQuat::IDENTITY).count();
        format!("<spherebody.Pose: {set} of {} joints rotated, reference '{}'>", self.model.n_joints(), self.reference())
    }
}
