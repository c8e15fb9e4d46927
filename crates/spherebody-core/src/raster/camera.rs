//! Cameras: orthographic or perspective, placed by look-at or by intrinsics and extrinsics.
//! The camera frame is x right, y down, z forward (the photogrammetry convention), so a
//! point (x, y, z) in it lands on pixel (fx·x/z + cx, fy·y/z + cy), pixel centres at +0.5.

use crate::error::{Error, Result};
use glam::{DAffine3, DMat3, DVec2, DVec3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Pixels per metre.
    Orthographic { scale: f64 },
    /// Focal lengths in pixels.
    Perspective { fx: f64, fy: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub width: usize,
    pub height: usize,
    pub camera_from_world: DAffine3,
    pub projection: Projection,
    /// Principal point (pixels).
    pub cx: f64,
    pub cy: f64,
}

/// A picture's size inside [`crate::limits`]: 1 to `MAX_IMAGE_SIDE` pixels each way and at
/// most `MAX_IMAGE_PIXELS` in all.
fn check_size(width: usize, height: usize) -> Result<()> {
    use crate::limits::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
    if width == 0 || height == 0 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE || width * height > MAX_IMAGE_PIXELS {
        return Err(Error::value(format!("image size {width}×{height}: expected 1 to {MAX_IMAGE_SIDE} pixels each way and at most {MAX_IMAGE_PIXELS} in all")));
    }
    Ok(())
}

impl Camera {
    /// Looking from `eye` at `target`, `up` up in the image. Perspective with a vertical
    /// field of view, or orthographic showing `ortho_height_m` metres top to bottom.
    pub fn look_at(eye: DVec3, target: DVec3, up: DVec3, width: usize, height: usize, fov_y_rad: Option<f64>, ortho_height_m: Option<f64>) -> Result<Camera> {
        check_size(width, height)?;
        let forward = (target - eye).normalize_or_zero();
        let right = forward.cross(up).normalize_or_zero();
        if forward == DVec3::ZERO || right == DVec3::ZERO || !eye.is_finite() || !target.is_finite() {
            return Err(Error::value("camera: eye and target must differ, and up must not be along the view direction"));
        }
        let down = forward.cross(right);
        // Rows of camera_from_world's rotation are the camera axes in world coordinates.
        let r = DMat3::from_cols(right, down, forward).transpose();
        let camera_from_world = DAffine3 { matrix3: r, translation: -(r * eye) };
        let projection = match (fov_y_rad, ortho_height_m) {
            (Some(f), None) if f.is_finite() && f > 0.0 && f < std::f64::consts::PI => {
                let fy = 0.5 * height as f64 / (0.5 * f).tan();
                Projection::Perspective { fx: fy, fy }
            }
            (None, Some(h)) if h.is_finite() && h > 0.0 => Projection::Orthographic { scale: height as f64 / h },
            _ => return Err(Error::value("camera: give a field of view in (0, π) or an orthographic height > 0, not both")),
        };
        Ok(Camera { width, height, camera_from_world, projection, cx: 0.5 * width as f64, cy: 0.5 * height as f64 })
    }

    /// From intrinsics (focal lengths and principal point, pixels) and extrinsics (the
    /// rotation rows and translation of camera_from_world): the form a calibration gives.
    /// `fx = fy = 0` with `ortho_scale` set makes an orthographic camera (pixels per metre).
    pub fn from_matrices(width: usize, height: usize, intrinsics: [f64; 4], rotation: [[f64; 3]; 3], translation: [f64; 3], ortho_scale: Option<f64>) -> Result<Camera> {
        check_size(width, height)?;
        let r = DMat3::from_cols_array_2d(&rotation).transpose();
        let orthonormal = (r * r.transpose() - DMat3::IDENTITY).to_cols_array().iter().all(|v| v.abs() < 1e-6) && (r.determinant() - 1.0).abs() < 1e-6;
        if !orthonormal {
            return Err(Error::value("camera rotation: expected a proper rotation matrix (orthonormal rows, determinant 1)"));
        }
        let [fx, fy, cx, cy] = intrinsics;
        if !intrinsics.iter().chain(translation.iter()).all(|v| v.is_finite()) {
            return Err(Error::value("camera: intrinsics and translation must be finite"));
        }
        let projection = match ortho_scale {
            Some(s) if s.is_finite() && s > 0.0 => Projection::Orthographic { scale: s },
            Some(s) => return Err(Error::value(format!("camera: orthographic scale {s}: expected > 0 pixels per metre"))),
            None if fx > 0.0 && fy > 0.0 => Projection::Perspective { fx, fy },
            None => return Err(Error::value(format!("camera: focal lengths ({fx}, {fy}): expected > 0 pixels"))),
        };
        Ok(Camera { width, height, camera_from_world: DAffine3 { matrix3: r, translation: DVec3::from_array(translation) }, projection, cx, cy })
    }

    /// Pixel position of a camera-frame point.
    #[inline]
    pub fn project(&self, p: DVec3) -> DVec2 {
        match self.projection {
            Projection::Orthographic { scale } => DVec2::new(p.x * scale + self.cx, p.y * scale + self.cy),
            Projection::Perspective { fx, fy } => DVec2::new(fx * p.x / p.z + self.cx, fy * p.y / p.z + self.cy),
        }
    }
}
