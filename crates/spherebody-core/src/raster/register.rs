//! Camera registration from known points (the seed's registration with high-speed
//! photography): the direct linear transform from six or more 2D–3D correspondences.
//!
//! Both point sets are normalised (Hartley: centroid at the origin, mean distance √3 in the
//! world and √2 in the image); the 3×4 projection P is the eigenvector of AᵀA with the
//! smallest eigenvalue (cyclic Jacobi on the symmetric 12×12 matrix); P = K [R | t] is then
//! split by an RQ decomposition (Gram–Schmidt on M's rows from the last), with K's diagonal
//! positive and det R = +1. The camera model has no skew: the skew DLT finds is reported and
//! dropped, and the camera (fx, fy, cx, cy, rotation, translation) is then refined by
//! Levenberg–Marquardt on the reprojection error, since the DLT minimises an algebraic error
//! that weighs points unevenly. The errors reported are those of the camera returned.

use crate::error::{Error, Result};
use crate::raster::camera::Camera;
use glam::{DMat3, DVec2, DVec3};

#[derive(Debug, Clone, PartialEq)]
pub struct Registration {
    pub camera: Camera,
    /// [fx, fy, cx, cy] in pixels.
    pub intrinsics: [f64; 4],
    /// camera_from_world rotation (rows) and translation.
    pub rotation: [[f64; 3]; 3],
    pub translation: [f64; 3],
    /// K\[0\]\[1\] / K\[2\]\[2\], dropped from the camera.
    pub skew: f64,
    pub rms_px: f64,
    pub max_px: f64,
}

/// Similarity normalising points: (scale, centroid).
fn normaliser<const N: usize>(points: &[[f64; N]]) -> (f64, [f64; N]) {
    let n = points.len() as f64;
    let mut c = [0.0; N];
    for p in points {
        for k in 0..N {
            c[k] += p[k] / n;
        }
    }
    let mean = points.iter().map(|p| (0..N).map(|k| (p[k] - c[k]).powi(2)).sum::<f64>().sqrt()).sum::<f64>() / n;
    ((N as f64).sqrt() / mean.max(f64::MIN_POSITIVE), c)
}

/// Eigenvalues and eigenvectors (columns of `v`) of a symmetric matrix, by cyclic Jacobi.
fn jacobi<const N: usize>(mut a: [[f64; N]; N]) -> ([f64; N], [[f64; N]; N]) {
    let mut v = [[0.0; N]; N];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _ in 0..100 {
        let off: f64 = (0..N).flat_map(|i| (0..N).filter(move |&j| j != i).map(move |j| (i, j))).map(|(i, j)| a[i][j] * a[i][j]).sum();
        let scale: f64 = (0..N).map(|i| a[i][i] * a[i][i]).sum::<f64>().max(f64::MIN_POSITIVE);
        if off <= 1e-30 * scale {
            break;
        }
        for p in 0..N {
            for q in p + 1..N {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let (c, s) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
                for k in 0..N {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..N {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut() {
                    let (vkp, vkq) = (row[p], row[q]);
                    row[p] = c * vkp - s * vkq;
                    row[q] = s * vkp + c * vkq;
                }
            }
        }
    }
    (std::array::from_fn(|i| a[i][i]), v)
}

/// Registers a perspective camera of `width`×`height` pixels from world points and the pixels
/// they appear at (pixel centres at +0.5, y down).
pub fn register_dlt(world: &[DVec3], pixels: &[DVec2], width: usize, height: usize) -> Result<Registration> {
    let n = world.len();
    if n != pixels.len() {
        return Err(Error::value(format!("registration: {n} world points but {} pixels", pixels.len())));
    }
    if n < 6 {
        return Err(Error::value(format!("registration: {n} correspondences; the DLT needs at least 6")));
    }
    if world.iter().any(|p| !p.is_finite()) || pixels.iter().any(|p| !p.is_finite()) {
        return Err(Error::value("registration: points must be finite"));
    }
    let w: Vec<[f64; 3]> = world.iter().map(|p| p.to_array()).collect();
    let u: Vec<[f64; 2]> = pixels.iter().map(|p| p.to_array()).collect();
    let (sw, cw) = normaliser(&w);
    let (su, cu) = normaliser(&u);
    let mut ata = [[0.0; 12]; 12];
    for (p, q) in w.iter().zip(&u) {
        let x = [(p[0] - cw[0]) * sw, (p[1] - cw[1]) * sw, (p[2] - cw[2]) * sw, 1.0];
        let (a, b) = ((q[0] - cu[0]) * su, (q[1] - cu[1]) * su);
        let mut r1 = [0.0; 12];
        let mut r2 = [0.0; 12];
        for k in 0..4 {
            r1[k] = x[k];
            r1[8 + k] = -a * x[k];
            r2[4 + k] = x[k];
            r2[8 + k] = -b * x[k];
        }
        for i in 0..12 {
            for j in 0..12 {
                ata[i][j] += r1[i] * r1[j] + r2[i] * r2[j];
            }
        }
    }
    let (values, vectors) = jacobi(ata);
    let mut order: Vec<usize> = (0..12).collect();
    order.sort_by(|a, b| values[*a].total_cmp(&values[*b]));
    let (smallest, next) = (values[order[0]], values[order[1]]);
    if next <= 1e-9 * values[order[11]].max(f64::MIN_POSITIVE) || smallest > 0.5 * next {
        return Err(Error::value("registration: the points do not fix a camera (all on one plane or line, or too few distinct)"));
    }
    let h: [f64; 12] = std::array::from_fn(|i| vectors[i][order[0]]);
    // Undo the normalisations: P = Tu⁻¹ · Ĥ · Tw.
    let mut p = [[0.0; 4]; 3];
    for r in 0..3 {
        for c in 0..4 {
            p[r][c] = h[4 * r + c];
        }
    }
    let tw = [[sw, 0.0, 0.0, -sw * cw[0]], [0.0, sw, 0.0, -sw * cw[1]], [0.0, 0.0, sw, -sw * cw[2]], [0.0, 0.0, 0.0, 1.0]];
    let tu_inv = [[1.0 / su, 0.0, cu[0]], [0.0, 1.0 / su, cu[1]], [0.0, 0.0, 1.0]];
    let mut ph = [[0.0; 4]; 3];
    for r in 0..3 {
        for c in 0..4 {
            ph[r][c] = (0..4).map(|k| p[r][k] * tw[k][c]).sum();
        }
    }
    let mut full = [[0.0; 4]; 3];
    for r in 0..3 {
        for c in 0..4 {
            full[r][c] = (0..3).map(|k| tu_inv[r][k] * ph[k][c]).sum();
        }
    }
    let m = DMat3::from_cols_array_2d(&[[full[0][0], full[1][0], full[2][0]], [full[0][1], full[1][1], full[2][1]], [full[0][2], full[1][2], full[2][2]]]);
    let sign = if m.determinant() < 0.0 { -1.0 } else { 1.0 };
    let row = |r: usize| DVec3::new(full[r][0], full[r][1], full[r][2]) * sign;
    let p4 = DVec3::new(full[0][3], full[1][3], full[2][3]) * sign;
    // RQ by Gram–Schmidt from the last row.
    let (m1, m2, m3) = (row(0), row(1), row(2));
    let k33 = m3.length();
    let r3 = m3 / k33;
    let k23 = m2.dot(r3);
    let q2 = m2 - r3 * k23;
    let k22 = q2.length();
    let r2 = q2 / k22;
    let (k13, k12) = (m1.dot(r3), m1.dot(r2));
    let q1 = m1 - r2 * k12 - r3 * k13;
    let k11 = q1.length();
    let r1 = q1 / k11;
    let k = DMat3::from_cols(DVec3::new(k11, 0.0, 0.0), DVec3::new(k12, k22, 0.0), DVec3::new(k13, k23, k33));
    let t = k.inverse() * p4;
    let rot = DMat3::from_cols(r1, r2, r3).transpose();
    let start = [k11 / k33, k22 / k33, k13 / k33, k23 / k33, 0.0, 0.0, 0.0, t.x, t.y, t.z];
    let x = refine(start, rot, world, pixels);
    let delta = glam::DQuat::from_scaled_axis(DVec3::new(x[4], x[5], x[6]));
    let rot = DMat3::from_quat(delta) * rot;
    let intrinsics = [x[0], x[1], x[2], x[3]];
    let rotation = [rot.row(0).to_array(), rot.row(1).to_array(), rot.row(2).to_array()];
    let translation = [x[7], x[8], x[9]];
    let camera = Camera::from_matrices(width, height, intrinsics, rotation, translation, None)?;
    let errors: Vec<f64> = world.iter().zip(pixels).map(|(p, q)| {
        let c = camera.camera_from_world.transform_point3(*p);
        if c.z <= 0.0 {
            f64::INFINITY
        } else {
            camera.project(c).distance(*q)
        }
    }).collect();
    if errors.iter().any(|e| !e.is_finite()) {
        return Err(Error::value("registration: some points fall behind the registered camera; check the correspondences"));
    }
    let rms_px = (errors.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
    let max_px = errors.iter().copied().fold(0.0, f64::max);
    Ok(Registration { camera, intrinsics, rotation, translation, skew: k12 / k33, rms_px, max_px })
}

/// Reprojection residuals of parameters (fx, fy, cx, cy, rotation vector applied before
/// `rot`, translation).
fn residuals(x: &[f64; 10], rot: DMat3, world: &[DVec3], pixels: &[DVec2], out: &mut Vec<f64>) {
    out.clear();
    let r = DMat3::from_quat(glam::DQuat::from_scaled_axis(DVec3::new(x[4], x[5], x[6]))) * rot;
    let t = DVec3::new(x[7], x[8], x[9]);
    for (p, q) in world.iter().zip(pixels) {
        let c = r * *p + t;
        let z = if c.z.abs() < 1e-12 { 1e-12 } else { c.z };
        out.push(x[0] * c.x / z + x[2] - q.x);
        out.push(x[1] * c.y / z + x[3] - q.y);
    }
}

/// Levenberg–Marquardt with a forward-difference Jacobian; keeps `x` if nothing improves.
fn refine(mut x: [f64; 10], rot: DMat3, world: &[DVec3], pixels: &[DVec2]) -> [f64; 10] {
    let (mut r, mut trial) = (Vec::new(), Vec::new());
    residuals(&x, rot, world, pixels, &mut r);
    let mut cost: f64 = r.iter().map(|v| v * v).sum();
    let mut lambda = 1e-3;
    let mut cols = vec![Vec::new(); 10];
    for _ in 0..50 {
        for (k, col) in cols.iter_mut().enumerate() {
            let h = 1e-7 * x[k].abs().max(1e-3);
            let mut y = x;
            y[k] += h;
            residuals(&y, rot, world, pixels, col);
            col.iter_mut().zip(&r).for_each(|(c, r0)| *c = (*c - r0) / h);
        }
        let mut jtj = [[0.0; 10]; 10];
        let mut jtr = [0.0; 10];
        for i in 0..10 {
            jtr[i] = cols[i].iter().zip(&r).map(|(a, b)| a * b).sum();
            for j in 0..10 {
                jtj[i][j] = cols[i].iter().zip(&cols[j]).map(|(a, b)| a * b).sum();
            }
        }
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj;
            for (i, row) in a.iter_mut().enumerate() {
                row[i] *= 1.0 + lambda;
            }
            let Some(step) = crate::linalg::solve(a, jtr.map(|v| -v)) else { break };
            let y: [f64; 10] = std::array::from_fn(|k| x[k] + step[k]);
            residuals(&y, rot, world, pixels, &mut trial);
            let c: f64 = trial.iter().map(|v| v * v).sum();
            if c < cost {
                let done = cost - c < 1e-12 * cost.max(1e-300);
                x = y;
                cost = c;
                std::mem::swap(&mut r, &mut trial);
                lambda = (lambda * 0.3).max(1e-12);
                improved = !done;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_camera_is_recovered_from_its_own_projections() {
        let truth = Camera::from_matrices(640, 480, [800.0, 780.0, 330.0, 235.0], [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]], [0.1, 0.9, 3.0], None).unwrap();
        // A non-planar set: the corners of a 1 × 0.6 × 1.8 m box and its centre's offsets.
        let world: Vec<DVec3> = (0..8).map(|i| DVec3::new((i & 1) as f64, 0.6 * ((i >> 1) & 1) as f64 - 0.3, 1.8 * ((i >> 2) & 1) as f64)).chain([DVec3::new(0.4, 0.1, 0.9), DVec3::new(0.2, -0.2, 1.3)]).collect();
        let pixels: Vec<DVec2> = world.iter().map(|p| truth.project(truth.camera_from_world.transform_point3(*p))).collect();
        let r = register_dlt(&world, &pixels, 640, 480).unwrap();
        for (a, b) in r.intrinsics.iter().zip([800.0, 780.0, 330.0, 235.0]) {
            assert!((a - b).abs() < 1e-6, "{:?}", r.intrinsics);
        }
        assert!(r.skew.abs() < 1e-6 && r.rms_px < 1e-6, "{r:?}");
        let t = truth.camera_from_world.translation;
        assert!((DVec3::from_array(r.translation) - t).length() < 1e-7);
    }

    #[test]
    fn degenerate_and_short_inputs_are_refused() {
        let flat: Vec<DVec3> = (0..9).map(|i| DVec3::new((i % 3) as f64, (i / 3) as f64, 0.0)).collect();
        let px: Vec<DVec2> = flat.iter().map(|p| DVec2::new(100.0 + 50.0 * p.x, 100.0 + 40.0 * p.y)).collect();
        let e = register_dlt(&flat, &px, 640, 480).unwrap_err().to_string();
        assert!(e.contains("do not fix a camera"), "{e}");
        let e = register_dlt(&flat[..5], &px[..5], 640, 480).unwrap_err().to_string();
        assert!(e.contains("at least 6"), "{e}");
    }
}
