//! Deterministic samples of a solid and a uniform grid for ball queries over points.
//!
//! Surface samples are the vertices and points on rows parallel to each triangle's longest
//! edge, rows and points `spacing` apart (and on the short edges of thin triangles), so
//! every surface point is within [`COVER`] × spacing of a sample, long
//! thin triangles get no more samples than their length needs, and no random numbers are
//! involved. Interior samples are a cubic lattice clipped by the exact signed distance.

use crate::decompose::distance::Distance;
use crate::decompose::mesh::TriMesh;
use glam::DVec3;
use rayon::prelude::*;

/// Every surface point lies within this many spacings of a surface sample (half the
/// diagonal of a spacing × spacing cell, with a margin for the rows' taper).
pub const COVER: f64 = 0.75;

/// Points on the surface, rows and points `spacing` apart, with the outward normal of
/// their triangle.
pub fn surface_samples(mesh: &TriMesh, spacing: f64) -> (Vec<DVec3>, Vec<DVec3>) {
    // Every vertex once, with its area-weighted normal.
    let mut points = mesh.vertices.clone();
    let mut normals = vec![DVec3::ZERO; points.len()];
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        let n = (b - a).cross(c - a);
        t.iter().for_each(|&i| normals[i as usize] += n);
    }
    normals.iter_mut().for_each(|n| *n = n.normalize_or_zero());
    let sin_thin = 20f64.to_radians().sin();
    for t in 0..mesh.triangles.len() {
        let [p, q, r] = mesh.corners(t);
        let (pq, qr, rp) = (p.distance(q), q.distance(r), r.distance(p));
        // a → b is the longest edge, c the apex.
        let (a, b, c) = if pq >= qr && pq >= rp { (p, q, r) } else if qr >= rp { (q, r, p) } else { (r, p, q) };
        let n = (q - p).cross(r - p).normalize_or_zero();
        let height = (c - a).reject_from((b - a).normalize_or_zero()).length();
        // Near a sharp corner of a thin triangle the rows start far from the vertex: such
        // triangles get their two shorter edges (through the sharp corners) sampled too.
        if height < sin_thin * a.distance(c).max(b.distance(c)) {
            for (e0, e1) in [(a, c), (b, c)] {
                let count = ((e0.distance(e1) / spacing).ceil() as usize).clamp(1, 1 << 20);
                for i in 0..count {
                    points.push(e0.lerp(e1, (i as f64 + 0.5) / count as f64));
                    normals.push(n);
                }
            }
        }
        let rows = ((height / spacing).ceil() as usize).clamp(1, 4096);
        for j in 0..rows {
            let v = (j as f64 + 0.5) / rows as f64;
            let (s0, s1) = (a.lerp(c, v), b.lerp(c, v));
            let count = ((s0.distance(s1) / spacing).ceil() as usize).clamp(1, 1 << 20);
            for i in 0..count {
                points.push(s0.lerp(s1, (i as f64 + 0.5) / count as f64));
                normals.push(n);
            }
        }
    }
    (points, normals)
}

/// Lattice points (spacing `h`, offset by h/2 from the box corner) strictly inside the
/// solid, with their exact depth below the surface.
pub fn interior_samples(dist: &Distance, lo: DVec3, hi: DVec3, h: f64) -> (Vec<DVec3>, Vec<f64>) {
    let n = ((hi - lo) / h).ceil().max(DVec3::ONE);
    let (nx, ny, nz) = (n.x as usize, n.y as usize, n.z as usize);
    let rows: Vec<(Vec<DVec3>, Vec<f64>)> = (0..nz * ny)
        .into_par_iter()
        .map(|row| {
            let (k, j) = (row / ny, row % ny);
            let mut pts = Vec::new();
            let mut depth = Vec::new();
            let mut bound = f64::INFINITY;
            for i in 0..nx {
                let p = lo + DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * h;
                let (d, _) = dist.signed_within(p, bound);
                bound = d.abs() + h;
                if d < 0.0 {
                    pts.push(p);
                    depth.push(-d);
                }
            }
            (pts, depth)
        })
        .collect();
    let mut points = Vec::new();
    let mut depths = Vec::new();
    for (p, d) in rows {
        points.extend(p);
        depths.extend(d);
    }
    (points, depths)
}

/// A uniform grid over points for "all points within r of c" queries.
pub struct PointGrid {
    lo: DVec3,
    cell: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl PointGrid {
    /// `cell` is the cell edge; the grid is capped at about 2²¹ cells.
    pub fn new(points: &[DVec3], cell: f64) -> PointGrid {
        let (lo, hi) = points.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let (lo, hi) = if points.is_empty() { (DVec3::ZERO, DVec3::ONE) } else { (lo, hi) };
        let ext = (hi - lo).max(DVec3::splat(1e-12));
        let cell = cell.max((ext.x * ext.y * ext.z / 2.0e6).cbrt()).max(1e-12);
        let dims = [0, 1, 2].map(|a| ((ext[a] / cell).floor() as usize + 1).max(1));
        let index = |p: DVec3| -> usize {
            let c = [0, 1, 2].map(|a| (((p[a] - lo[a]) / cell) as usize).min(dims[a] - 1));
            (c[2] * dims[1] + c[1]) * dims[0] + c[0]
        };
        let mut count = vec![0u32; dims[0] * dims[1] * dims[2] + 1];
        for p in points {
            count[index(*p) + 1] += 1;
        }
        for i in 1..count.len() {
            count[i] += count[i - 1];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; points.len()];
        for (k, p) in points.iter().enumerate() {
            let c = index(*p);
            items[fill[c] as usize] = k as u32;
            fill[c] += 1;
        }
        PointGrid { lo, cell, dims, start: count, items }
    }

    /// Calls `f(index)` for every point within the box around the ball (c, r); callers test
    /// the distance themselves.
    pub fn near(&self, c: DVec3, r: f64, mut f: impl FnMut(usize)) {
        let range = |a: usize| -> Option<(usize, usize)> {
            let lo = ((c[a] - r - self.lo[a]) / self.cell).floor();
            let hi = ((c[a] + r - self.lo[a]) / self.cell).floor();
            if hi < 0.0 || lo >= self.dims[a] as f64 {
                return None;
            }
            Some((lo.max(0.0) as usize, (hi as usize).min(self.dims[a] - 1)))
        };
        let (Some((x0, x1)), Some((y0, y1)), Some((z0, z1))) = (range(0), range(1), range(2)) else { return };
        for z in z0..=z1 {
            for y in y0..=y1 {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let (s, e) = (self.start[row + x0] as usize, self.start[row + x1 + 1] as usize);
                for &i in &self.items[s..e] {
                    f(i as usize);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decompose::mesh::unit_cube;

    #[test]
    fn surface_samples_spread_by_area_and_grid_queries_find_exactly_the_ball() {
        let cube = unit_cube();
        let (p, n) = surface_samples(&cube, 0.1);
        // The 8 vertices, and on each face 2 right triangles with rows 0.1 apart across the
        // hypotenuse's height.
        assert!(p.len() >= 6 * 100 && p.len() <= 6 * 200, "{}", p.len());
        // Every surface point is within COVER × spacing of a sample.
        for i in 0..=20 {
            for j in 0..=20 {
                let x = DVec3::new(i as f64 / 20.0, j as f64 / 20.0, 1.0);
                let near = p.iter().map(|s| s.distance(x)).fold(f64::INFINITY, f64::min);
                assert!(near <= COVER * 0.1, "{x:?} is {near} from the nearest sample");
            }
        }
        assert!(p[8..].iter().zip(&n[8..]).all(|(p, n)| (p.dot(*n) - n.max_element().max(0.0)).abs() < 1e-12));
        let g = PointGrid::new(&p, 0.07);
        let (c, r) = (DVec3::new(0.3, 0.9, 0.5), 0.25);
        let mut found = Vec::new();
        g.near(c, r, |i| {
            if p[i].distance(c) <= r {
                found.push(i)
            }
        });
        found.sort_unstable();
        let brute: Vec<usize> = (0..p.len()).filter(|&i| p[i].distance(c) <= r).collect();
        assert_eq!(found, brute);
        assert!(!found.is_empty());
    }
}
