//! Analytic solids for tests and benchmarks, each as sparse cross-sections (the seed's kind of
//! input) and as a fine mesh, with its exact volume and signed distance.

use crate::decompose::loft::loft_rings;
use crate::decompose::mesh::TriMesh;
use crate::error::{Error, Result};
use glam::DVec3;
use std::f64::consts::{PI, TAU};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Radius.
    Sphere(f64),
    /// Radius and the length of the cylinder between the caps (axis z).
    Capsule(f64, f64),
    /// Semi-axes along x, y, z.
    Ellipsoid(f64, f64, f64),
    /// Edge lengths along x, y, z.
    Box(f64, f64, f64),
    /// Ring radius (centre to tube axis) and tube radius (axis z).
    Torus(f64, f64),
}

impl Shape {
    /// "sphere", "capsule", "ellipsoid", "box", "torus" with the benchmark's sizes (metres,
    /// about a body segment's).
    pub fn named(name: &str) -> Result<Shape> {
        Ok(match name {
            "sphere" => Shape::Sphere(0.1),
            "capsule" => Shape::Capsule(0.05, 0.3),
            "ellipsoid" => Shape::Ellipsoid(0.2, 0.1, 0.06),
            "box" => Shape::Box(0.3, 0.2, 0.1),
            "torus" => Shape::Torus(0.12, 0.04),
            other => {
                let valid = ["sphere", "capsule", "ellipsoid", "box", "torus"].map(String::from);
                return Err(Error::unknown("analytic shape", other, &valid));
            }
        })
    }

    pub fn volume(&self) -> f64 {
        match *self {
            Shape::Sphere(r) => 4.0 / 3.0 * PI * r.powi(3),
            Shape::Capsule(r, l) => PI * r * r * l + 4.0 / 3.0 * PI * r.powi(3),
            Shape::Ellipsoid(a, b, c) => 4.0 / 3.0 * PI * a * b * c,
            Shape::Box(a, b, c) => a * b * c,
            Shape::Torus(big, r) => 2.0 * PI * PI * big * r * r,
        }
    }

    /// Exact signed distance (negative inside); for the ellipsoid a bound that is exact on
    /// the surface and at the centre.
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        match *self {
            Shape::Sphere(r) => p.length() - r,
            Shape::Capsule(r, l) => (p - DVec3::new(0.0, 0.0, p.z.clamp(-l / 2.0, l / 2.0))).length() - r,
            Shape::Ellipsoid(a, b, c) => {
                let k = (p / DVec3::new(a, b, c)).length();
                (k - 1.0) * a.min(b).min(c)
            }
            Shape::Box(a, b, c) => {
                let q = p.abs() - DVec3::new(a, b, c) / 2.0;
                q.max(DVec3::ZERO).length() + q.max_element().min(0.0)
            }
            Shape::Torus(big, r) => (glam::DVec2::new(p.truncate().length() - big, p.z)).length() - r,
        }
    }

    /// A handful of cross-sections: parallel slices, except the torus's meridians (a closed
    /// ring of non-parallel sections). Returns the outlines and whether the ring is closed.
    pub fn sections(&self, count: usize) -> (Vec<Vec<DVec3>>, bool) {
        let n = count.max(3);
        let ellipse = |z: f64, a: f64, b: f64| -> Vec<DVec3> {
            if a <= 0.0 || b <= 0.0 {
                return vec![DVec3::new(0.0, 0.0, z)];
            }
            (0..64).map(|i| {
                let t = TAU * i as f64 / 64.0;
                DVec3::new(a * t.cos(), b * t.sin(), z)
            }).collect()
        };
        match *self {
            Shape::Sphere(r) => (Self::profile(n, r, 0.0).iter().map(|&(z, k)| ellipse(z, k * r, k * r)).collect(), false),
            Shape::Ellipsoid(a, b, c) => (Self::profile(n, c, 0.0).iter().map(|&(z, k)| ellipse(z, k * a, k * b)).collect(), false),
            Shape::Capsule(r, l) => (Self::profile(n, r, l).iter().map(|&(z, k)| ellipse(z, k * r, k * r)).collect(), false),
            Shape::Box(a, b, c) => {
                let rect = |z: f64| vec![DVec3::new(-a / 2.0, -b / 2.0, z), DVec3::new(a / 2.0, -b / 2.0, z), DVec3::new(a / 2.0, b / 2.0, z), DVec3::new(-a / 2.0, b / 2.0, z)];
                (vec![rect(-c / 2.0), rect(c / 2.0)], false)
            }
            Shape::Torus(big, r) => ((0..n.max(8)).map(|k| meridian(big, r, TAU * k as f64 / n.max(8) as f64, 64)).collect(), true),
        }
    }

    /// Heights and scale factors of the slices of a round-ended shape: `n` slices per cap
    /// (cosine-spaced, ending in the pole points) around a cylinder of length `l`.
    fn profile(n: usize, c: f64, l: f64) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for i in 0..=n {
            let t = PI / 2.0 * (1.0 - i as f64 / n as f64);
            out.push((-l / 2.0 - c * t.sin(), t.cos()));
        }
        for i in 0..=n {
            let t = PI / 2.0 * i as f64 / n as f64;
            out.push((l / 2.0 + c * t.sin(), t.cos()));
        }
        if l == 0.0 {
            out.remove(n + 1);
        }
        out
    }

    /// A fine closed mesh (`m` points around, about m/2 rings).
    pub fn mesh(&self, m: usize) -> TriMesh {
        let m = m.max(8);
        let rings: Vec<Vec<DVec3>> = match *self {
            Shape::Box(..) => return self.box_mesh(),
            Shape::Torus(big, r) => {
                let mut rings: Vec<Vec<DVec3>> = (0..=m).map(|k| meridian(big, r, TAU * k as f64 / m as f64, m / 2)).collect();
                rings[m] = rings[0].clone();
                return loft_rings(&rings, true, "torus").expect("a torus lofts");
            }
            _ => {
                let (sections, _) = self.sections(m / 4);
                sections.iter().map(|o| if o.len() == 1 { o.clone() } else { resample_ellipse(o, m) }).collect()
            }
        };
        loft_rings(&rings, false, "shape").expect("an analytic shape lofts")
    }

    fn box_mesh(&self) -> TriMesh {
        let Shape::Box(a, b, c) = *self else { unreachable!("box only") };
        let half = DVec3::new(a, b, c) / 2.0;
        // Each face split into a 4×4 grid so the mesh is not all long thin triangles.
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let base = vertices.len() as u32;
                for i in 0..=4 {
                    for j in 0..=4 {
                        let mut p = DVec3::ZERO;
                        p[axis] = sign * half[axis];
                        p[u] = half[u] * (i as f64 / 2.0 - 1.0);
                        p[v] = half[v] * (j as f64 / 2.0 - 1.0);
                        vertices.push(p);
                    }
                }
                for i in 0..4u32 {
                    for j in 0..4u32 {
                        let (p00, p10, p01, p11) = (base + i * 5 + j, base + (i + 1) * 5 + j, base + i * 5 + j + 1, base + (i + 1) * 5 + j + 1);
                        if sign > 0.0 {
                            triangles.push([p00, p10, p11]);
                            triangles.push([p00, p11, p01]);
                        } else {
                            triangles.push([p00, p11, p10]);
                            triangles.push([p00, p01, p11]);
                        }
                    }
                }
            }
        }
        let (mesh, _) = TriMesh::new(vertices, triangles, "box").and_then(|m| m.repaired("box")).expect("a box meshes");
        mesh
    }
}

/// The torus's meridian circle at azimuth `phi`, `n` points.
fn meridian(big: f64, r: f64, phi: f64, n: usize) -> Vec<DVec3> {
    (0..n).map(|i| {
        let t = TAU * i as f64 / n as f64;
        let rho = big + r * t.cos();
        DVec3::new(rho * phi.cos(), rho * phi.sin(), r * t.sin())
    }).collect()
}

/// An ellipse outline of 64 points resampled to `m` points at even parameter angles.
fn resample_ellipse(o: &[DVec3], m: usize) -> Vec<DVec3> {
    let (a, b, z) = (o[0].x, o[16].y, o[0].z);
    (0..m).map(|i| {
        let t = TAU * i as f64 / m as f64;
        DVec3::new(a * t.cos(), b * t.sin(), z)
    }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decompose::loft::loft_outlines;

    #[test]
    fn meshes_and_sections_enclose_the_analytic_volumes() {
        for name in ["sphere", "capsule", "ellipsoid", "box", "torus"] {
            let s = Shape::named(name).unwrap();
            let m = s.mesh(128);
            let rel = (m.volume() - s.volume()).abs() / s.volume();
            assert!(rel < 3e-3, "{name} mesh volume off by {rel}");
            let (outlines, closed) = s.sections(24);
            let l = loft_outlines(&outlines, closed, name).unwrap();
            let rel = (l.volume() - s.volume()).abs() / s.volume();
            assert!(rel < 2e-2, "{name} lofted volume off by {rel}");
        }
    }
}
