//! Cameras and PNG output for Python (drawing itself is in render.rs).

use crate::convert::{array, f64_data};
use crate::errors::{arg_err, IntoPy};
use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use spherebody_core::io::png_out::{encode_png, save_png};
use spherebody_core::raster::camera::{Camera, Projection};
use std::path::PathBuf;

/// A pinhole (perspective) or orthographic camera with its picture size: `look_at`, or
/// `from_matrices` (K, R, t), or registered from 2D–3D points (`register`).
#[pyclass(name = "Camera", module = "spherebody._core", frozen)]
#[derive(Clone)]
pub struct PyCamera {
    pub camera: Camera,
}

#[pymethods]
impl PyCamera {
    /// From `eye` looking at `target` (`up` up): perspective with `fov_deg` vertical field of
    /// view, or orthographic showing `ortho_height_m` metres from top to bottom.
    #[staticmethod]
    #[pyo3(signature = (eye, target, *, up = [0.0, 0.0, 1.0], width = 640, height = 480, fov_deg = None, ortho_height_m = None))]
    fn look_at(eye: [f64; 3], target: [f64; 3], up: [f64; 3], width: usize, height: usize, fov_deg: Option<f64>, ortho_height_m: Option<f64>) -> PyResult<Self> {
        let fov = match (fov_deg, ortho_height_m) {
            (None, None) => Some(40f64.to_radians()),
            (f, _) => f.map(f64::to_radians),
        };
        let camera = Camera::look_at(glam::DVec3::from_array(eye), glam::DVec3::from_array(target), glam::DVec3::from_array(up), width, height, fov, ortho_height_m).py_err()?;
        Ok(PyCamera { camera })
    }

    /// From a calibration: intrinsics `K` (3×3, or fx, fy, cx, cy), extrinsics `R` (3×3
    /// camera_from_world rotation, camera x right, y down, z forward) and `t`; or
    /// orthographic with `ortho_scale` pixels per metre (then K gives only cx, cy).
    #[staticmethod]
    #[pyo3(signature = (k, r, t, *, width, height, ortho_scale = None))]
    fn from_matrices<'py>(k: PyArrayLikeDyn<'py, f64, AllowTypeChange>, r: [[f64; 3]; 3], t: [f64; 3], width: usize, height: usize, ortho_scale: Option<f64>) -> PyResult<Self> {
        let want: &[Option<usize>] = if k.shape().len() == 2 { &[Some(3), Some(3)] } else { &[Some(4)] };
        let (kd, shape) = f64_data(&k, "k", want)?;
        let intr = if shape.len() == 2 { [kd[0], kd[4], kd[2], kd[5]] } else { [kd[0], kd[1], kd[2], kd[3]] };
        Ok(PyCamera { camera: Camera::from_matrices(width, height, intr, r, t, ortho_scale).py_err()? })
    }

    /// Registers a perspective camera from six or more known points: world positions
    /// (N, 3) and the pixels they appear at (N, 2), by the direct linear transform. Returns
    /// the camera and a report: intrinsics [fx, fy, cx, cy], rotation, translation, the skew
    /// dropped, and the reprojection errors (rms_px, max_px).
    #[staticmethod]
    #[pyo3(signature = (world, pixels, *, width, height))]
    fn register<'py>(
        py: Python<'py>,
        world: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        pixels: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        width: usize,
        height: usize,
    ) -> PyResult<(Self, Bound<'py, pyo3::types::PyDict>)> {
        let (w, _) = f64_data(&world, "world", &[None, Some(3)])?;
        let (p, _) = f64_data(&pixels, "pixels", &[None, Some(2)])?;
        let w: Vec<glam::DVec3> = w.chunks_exact(3).map(|c| glam::DVec3::new(c[0], c[1], c[2])).collect();
        let p: Vec<glam::DVec2> = p.chunks_exact(2).map(|c| glam::DVec2::new(c[0], c[1])).collect();
        let r = spherebody_core::raster::register::register_dlt(&w, &p, width, height).py_err()?;
        let d = pyo3::types::PyDict::new(py);
        d.set_item("intrinsics", r.intrinsics.to_vec())?;
        d.set_item("rotation", r.rotation.iter().map(|row| row.to_vec()).collect::<Vec<_>>())?;
        d.set_item("translation", r.translation.to_vec())?;
        d.set_item("skew", r.skew)?;
        d.set_item("rms_px", r.rms_px)?;
        d.set_item("max_px", r.max_px)?;
        Ok((PyCamera { camera: r.camera }, d))
    }

    /// Pixel coordinates (N, 2) of world points (N, 3); NaN behind a perspective camera.
    fn project<'py>(&self, py: Python<'py>, points: PyArrayLikeDyn<'py, f64, AllowTypeChange>) -> PyResult<Bound<'py, PyAny>> {
        let (d, shape) = f64_data(&points, "points", &[None, Some(3)])?;
        let cam = self.camera;
        let out: Vec<f64> = d
            .chunks_exact(3)
            .flat_map(|p| {
                let c = cam.camera_from_world.transform_point3(glam::DVec3::new(p[0], p[1], p[2]));
                let behind = matches!(cam.projection, Projection::Perspective { .. }) && c.z <= 0.0;
                let q = if behind { glam::DVec2::NAN } else { cam.project(c) };
                [q.x, q.y]
            })
            .collect();
        array(py, out, &[shape[0], 2])
    }

    #[getter]
    fn perspective(&self) -> bool {
        matches!(self.camera.projection, Projection::Perspective { .. })
    }

    fn __repr__(&self) -> String {
        let kind = match self.camera.projection {
            Projection::Perspective { fx, .. } => format!("perspective fx={fx:.1}"),
            Projection::Orthographic { scale } => format!("orthographic {scale:.1} px/m"),
        };
        format!("Camera({}x{}, {kind})", self.camera.width, self.camera.height)
    }

    #[getter]
    fn width(&self) -> usize {
        self.camera.width
    }
    #[getter]
    fn height(&self) -> usize {
        self.camera.height
    }
}

/// Writes an (H, W, 4) uint8 image as PNG (fast encoder), atomically; returns the bytes
/// written when `path` is None.
#[pyfunction]
#[pyo3(signature = (image, path = None))]
pub fn write_png<'py>(py: Python<'py>, image: PyArrayLikeDyn<'py, u8>, path: Option<PathBuf>) -> PyResult<Option<Py<PyAny>>> {
    let shape = image.shape().to_vec();
    if shape.len() != 3 || shape[2] != 4 {
        return Err(arg_err(format!("image has shape {shape:?}; expected (height, width, 4) uint8")));
    }
    let data: Vec<u8> = image.as_array().iter().copied().collect();
    match path {
        Some(p) => {
            save_png(&data, shape[1], shape[0], &p).py_err()?;
            Ok(None)
        }
        None => Ok(Some(pyo3::types::PyBytes::new(py, &encode_png(&data, shape[1], shape[0]).py_err()?).into_any().unbind())),
    }
}
