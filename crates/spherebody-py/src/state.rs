//! `spherebody.State`: computed transforms and world spheres in reused buffers, with
//! incremental updates; point naming.

use crate::convert::array;
use crate::errors::{arg_err, IntoPy};
use crate::pose::PyPose;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spherebody_core::model::BodyModel;
use spherebody_core::naming::name_point;
use spherebody_core::rotation::quat_to_wxyz;
use spherebody_core::tree::window_mask;
use spherebody_core::{JointFrame, State};
use std::sync::Arc;

/// A posed body: every segment's world transform and every sphere in the world, updated
/// incrementally from a Pose (`update`). Names points, lists stop violations; in a notebook
/// it shows as a picture (`_repr_png_`).
#[pyclass(name = "State", module = "spherebody._core")]
pub struct PyState {
    model: Arc<BodyModel>,
    state: State,
}

impl PyState {
    pub fn core(&self) -> &State {
        &self.state
    }
    pub fn model(&self) -> &BodyModel {
        &self.model
    }
    pub fn model_arc(&self) -> Arc<BodyModel> {
        self.model.clone()
    }

    pub fn create(model: Arc<BodyModel>, level: usize) -> PyResult<PyState> {
        let state = State::new(&model, level).py_err()?;
        Ok(PyState { model, state })
    }

    pub fn update_with(&mut self, pose: &PyPose, window: Option<Vec<String>>, full: bool) -> PyResult<()> {
        if !Arc::ptr_eq(&self.model, &pose.model) && *self.model != *pose.model {
            return Err(arg_err("the pose belongs to another body model"));
        }
        let mask = match &window {
            None => None,
            Some(names) => Some(window_mask(&self.model, &names.iter().map(String::as_str).collect::<Vec<_>>()).py_err()?),
        };
        self.state.update(&self.model, &pose.pose, mask.as_deref(), full).py_err()
    }
}

#[pymethods]
impl PyState {
    fn __repr__(&self) -> String {
        let level = &self.model.levels[self.state.level()].name;
        format!("<spherebody.State of '{}': {} segments, {} spheres ({level})>", self.model.name, self.model.n_segments(), self.state.spheres.len())
    }

    /// The posed body drawn (notebooks show it): `spherebody._reprs.state_png`.
    fn _repr_png_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py().import("spherebody._reprs")?.call_method1("state_png", (slf,))
    }

    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py().import("spherebody._reprs")?.call_method1("state_html", (slf,))
    }

    /// Updates for `pose` (restricted to a logical window of segment names if given).
    /// Only what changed since the previous update is recomputed unless `full`.
    #[pyo3(signature = (pose, *, window = None, full = false))]
    fn update<'py>(mut slf: PyRefMut<'py, Self>, pose: PyRef<'py, PyPose>, window: Option<Vec<String>>, full: bool) -> PyResult<PyRefMut<'py, Self>> {
        slf.update_with(&pose, window, full)?;
        Ok(slf)
    }

    /// (S, 4, 4) world_from_segment; NaN outside the logical window.
    #[getter]
    fn world_from_segment<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let retained = self.state.retained();
        let data: Vec<f64> = self
            .state
            .world_from_segment
            .iter()
            .zip(retained)
            .flat_map(|(m, keep)| if *keep { glam::DMat4::from(*m).transpose().to_cols_array() } else { [f64::NAN; 16] })
            .collect();
        array(py, data, &[self.model.n_segments(), 4, 4])
    }

    /// (K, 4) world spheres: centre x, y, z and radius; NaN outside the logical window.
    #[getter]
    fn spheres<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.state.spheres.iter().flatten().copied().collect(), &[self.state.spheres.len(), 4])
    }

    /// (K,) segment index of each sphere.
    #[getter]
    fn sphere_segment<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let l = &self.model.levels[self.state.level()];
        array(py, l.segment.iter().map(|&s| s as i64).collect(), &[l.len()])
    }

    /// (S,) whether each segment was computed (in the window or on the path to it).
    #[getter]
    fn retained<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.state.retained().to_vec(), &[self.model.n_segments()])
    }

    #[getter]
    fn level(&self) -> String {
        self.model.levels[self.state.level()].name.clone()
    }

    /// How many segment transforms the last update recomputed.
    #[getter]
    fn last_recomputed(&self) -> usize {
        self.state.last_recomputed
    }

    /// world_from_segment of one segment, (4, 4).
    fn transform<'py>(&self, py: Python<'py>, segment: &str) -> PyResult<Bound<'py, PyAny>> {
        let s = self.model.segment_index(segment).py_err()?;
        array(py, glam::DMat4::from(self.state.world_from_segment[s]).transpose().to_cols_array().to_vec(), &[4, 4])
    }

    /// The orientation `[w, x, y, z]` of `joint`'s child segment relative to `frame`
    /// ("parent", "world" or a segment): what `Pose.set(joint, ..., frame=frame)` would take
    /// to reproduce this state.
    #[pyo3(signature = (joint, frame = "parent"))]
    fn orientation(&self, joint: &str, frame: &str) -> PyResult<(f64, f64, f64, f64)> {
        let j = self.model.joint_index(joint).py_err()?;
        let f = JointFrame::from_name(&self.model, frame).py_err()?;
        Ok(crate::convert::tuple4(quat_to_wxyz(self.state.orientation_in(&self.model, j, f).py_err()?)))
    }

    /// Joints past their stops in the last update: dicts joint, part ("angle" for anatomical
    /// ranges, "swing" or "twist" for cones), direction (the anatomical direction past its
    /// range, "hyperextension" say; None for cones), excess_rad, why (what set the bound,
    /// for coupled stops) and text ("right knee hyperextended by 12.0°").
    fn stop_violations<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        crate::anatomy::violations(py, &self.model, self.state.joint_rotations())
    }

    /// The whole body's centre of mass in the world (metres): the segments' centres (their
    /// frames' origins) weighted by their masses; segments outside a logical window are
    /// left out.
    #[getter]
    fn center_of_mass_m(&self) -> (f64, f64, f64) {
        let (mut sum, mut mass) = (glam::DVec3::ZERO, 0.0);
        for (s, w) in self.state.world_from_segment.iter().enumerate() {
            let m = self.model.segment_mass_kg[s];
            if m > 0.0 && w.translation.is_finite() {
                sum += w.translation * m;
                mass += m;
            }
        }
        let c = if mass > 0.0 { sum / mass } else { glam::DVec3::NAN };
        (c.x, c.y, c.z)
    }

    /// (J, 3) anatomical angles of every joint in the last update (radians, each in its
    /// positive direction; `Body.angle_names` names them), NaN for joints without any.
    #[getter]
    fn angles_rad<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::anatomy::angles_array(py, &self.model, self.state.joint_rotations(), 1, true)
    }

    /// Names a world point on `segment`: subpart (or None), local directions (best first),
    /// nearest sphere and signed distance to it.
    fn name_point<'py>(&self, py: Python<'py>, segment: &str, point: [f64; 3]) -> PyResult<Bound<'py, PyDict>> {
        let s = self.model.segment_index(segment).py_err()?;
        let n = name_point(&self.model, &self.state, s, glam::DVec3::from_array(point)).py_err()?;
        let d = PyDict::new(py);
        d.set_item("segment", &self.model.segment_names[s])?;
        d.set_item("subpart", n.subpart)?;
        d.set_item("directions", n.directions.iter().map(|(d, _)| d.name()).collect::<Vec<_>>())?;
        d.set_item("sphere", if n.sphere == usize::MAX { None } else { Some(n.sphere) })?;
        d.set_item("distance_m", n.distance_m)?;
        Ok(d)
    }
}
