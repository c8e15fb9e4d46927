//! Planar polygons (named surfaces of the environment) and the sphere–polygon distance.
//!
//! The seed's test, in its order: sphere to plane distance; if the sphere reaches the plane,
//! the circle it cuts is tested against the polygon's enclosing circle, then against the
//! edges, then inside/outside. Here the same steps give the exact distance: the centre's
//! distance to the planar region (plane distance if its projection is inside, else the
//! distance to the nearest edge), minus the radius. Convex and concave polygons alike (the
//! inside test is a crossing count).

use crate::error::{Error, Result};
use glam::{DVec2, DVec3};

#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    pub name: String,
    /// Vertices in the world frame, in order, (nearly) coplanar.
    pub vertices: Vec<DVec3>,
    /// Unit normal (Newell's method; right-handed with the vertex order).
    pub normal: DVec3,
    /// Plane: normal · x = offset.
    pub offset: f64,
    origin: DVec3,
    u: DVec3,
    v: DVec3,
    flat: Vec<DVec2>,
    /// An enclosing circle in the plane (centre in plane coordinates, radius).
    circle: (DVec2, f64),
    /// RGB in 0..1, for display.
    pub color: Option<[f64; 3]>,
}

/// Where a sphere stands relative to a polygon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolygonDistance {
    /// Centre-to-region distance minus the radius (negative: overlap).
    pub distance_m: f64,
    /// Closest point of the polygon to the sphere centre (world).
    pub point: DVec3,
}

/// How far a vertex may lie off its polygon's plane: this, or this fraction of the polygon's
/// enclosing radius where that is more (meshes exported in single precision).
pub const PLANAR_TOLERANCE_M: f64 = 1e-3;
pub const PLANAR_TOLERANCE_OF_SIZE: f64 = 0.005;

impl Polygon {
    /// A named planar polygon: at least three finite vertices enclosing an area, each within
    /// 1 mm (or 0.5 % of the polygon's size, if more) of their common plane.
    pub fn new(name: &str, vertices: Vec<DVec3>, color: Option<[f64; 3]>) -> Result<Polygon> {
        if vertices.len() < 3 || vertices.iter().any(|v| !v.is_finite()) {
            return Err(Error::value(format!("polygon '{name}': expected at least 3 finite vertices")));
        }
        let mut n = DVec3::ZERO;
        for (i, a) in vertices.iter().enumerate() {
            let b = vertices[(i + 1) % vertices.len()];
            n += DVec3::new((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
        }
        if n.length() < 1e-12 {
            return Err(Error::value(format!("polygon '{name}': its vertices enclose no area")));
        }
        let normal = n.normalize();
        let origin = vertices[0];
        let u = (vertices.iter().map(|v| *v - origin).max_by(|a, b| a.length().total_cmp(&b.length())).expect("vertices"))
            .reject_from_normalized(normal)
            .normalize();
        let v = normal.cross(u);
        let flat: Vec<DVec2> = vertices.iter().map(|p| DVec2::new((*p - origin).dot(u), (*p - origin).dot(v))).collect();
        let (lo, hi) = flat.iter().fold((DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let c = 0.5 * (lo + hi);
        let radius = flat.iter().map(|p| (*p - c).length()).fold(0.0, f64::max);
        let tolerance = PLANAR_TOLERANCE_M.max(PLANAR_TOLERANCE_OF_SIZE * radius);
        if let Some((k, off)) = vertices.iter().map(|p| (*p - origin).dot(normal).abs()).enumerate().find(|(_, d)| *d > tolerance) {
            return Err(Error::value(format!("polygon '{name}': vertex {k} is {off:.4} m off the plane of the others (at most {tolerance:.4} m); polygons are planar: split it")));
        }
        Ok(Polygon { name: name.to_string(), offset: normal.dot(origin), normal, origin, u, v, flat, circle: (c, radius), vertices, color })
    }

    /// Centre of the enclosing circle, in the world.
    pub fn center(&self) -> DVec3 {
        self.to_world(self.circle.0)
    }

    /// Radius of the enclosing circle (a bounding sphere of the polygon with [`Self::center`]).
    pub fn bounding_radius(&self) -> f64 {
        self.circle.1
    }

    fn to_world(&self, p: DVec2) -> DVec3 {
        self.origin + self.u * p.x + self.v * p.y
    }

    /// Whether a world point's projection onto the plane lies inside the polygon.
    pub fn contains(&self, point: DVec3) -> bool {
        let rel = point - self.origin;
        self.contains_flat(DVec2::new(rel.dot(self.u), rel.dot(self.v)))
    }

    /// Crossing-number test in plane coordinates.
    fn contains_flat(&self, p: DVec2) -> bool {
        let mut inside = false;
        let n = self.flat.len();
        for i in 0..n {
            let (a, b) = (self.flat[i], self.flat[(i + 1) % n]);
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
                inside = !inside;
            }
        }
        inside
    }

    /// The sphere's signed distance to the polygon, or None when it is further than `margin`
    /// (culled by the plane and the enclosing circle, as the seed does).
    pub fn sphere_distance(&self, center: DVec3, radius: f64, margin: f64) -> Option<PolygonDistance> {
        let s = self.normal.dot(center) - self.offset;
        let reach = radius + margin;
        if s.abs() > reach {
            return None;
        }
        let rel = center - self.origin;
        let p = DVec2::new(rel.dot(self.u), rel.dot(self.v));
        let cut = (reach * reach - s * s).max(0.0).sqrt();
        if (p - self.circle.0).length() > self.circle.1 + cut {
            return None;
        }
        let (dist, point) = if self.contains_flat(p) {
            (s.abs(), center - self.normal * s)
        } else {
            let n = self.flat.len();
            let mut best = (f64::INFINITY, DVec2::ZERO);
            for i in 0..n {
                let (a, b) = (self.flat[i], self.flat[(i + 1) % n]);
                let ab = b - a;
                let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
                let q = a + ab * t;
                let d = (p - q).length_squared();
                if d < best.0 {
                    best = (d, q);
                }
            }
            ((s * s + best.0).sqrt(), self.to_world(best.1))
        };
        let distance_m = dist - radius;
        (distance_m <= margin).then_some(PolygonDistance { distance_m, point })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L-shaped (concave) floor tile: the notch is the square [1, 2] × [1, 2].
    fn ell() -> Polygon {
        let v = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)];
        Polygon::new("ell", v.iter().map(|(x, y)| DVec3::new(*x, *y, 0.0)).collect(), None).unwrap()
    }

    fn d(p: &Polygon, c: [f64; 3], r: f64) -> Option<f64> {
        p.sphere_distance(DVec3::from_array(c), r, 1.0).map(|x| x.distance_m)
    }

    #[test]
    fn inside_the_face() {
        assert!((d(&ell(), [0.5, 0.5, 0.08], 0.1).unwrap() - (-0.02)).abs() < 1e-15);
        assert!((d(&ell(), [0.5, 0.5, -0.3], 0.1).unwrap() - 0.2).abs() < 1e-15, "below the plane too");
    }

    #[test]
    fn crossing_an_edge() {
        // Centre 0.05 beyond the edge x = 0, 0.05 above the plane: distance √(0.05² + 0.05²) − r.
        let want = (0.05f64.powi(2) * 2.0).sqrt() - 0.1;
        assert!((d(&ell(), [-0.05, 0.5, 0.05], 0.1).unwrap() - want).abs() < 1e-15);
    }

    #[test]
    fn beyond_a_vertex() {
        let want = (0.03f64 * 0.03 + 0.04 * 0.04).sqrt() - 0.02;
        assert!((d(&ell(), [2.03, -0.04, 0.0], 0.02).unwrap() - want).abs() < 1e-15);
    }

    #[test]
    fn touching_the_concave_notch() {
        // In the notch (outside the polygon), 0.1 from both inner edges: a sphere of radius 0.1
        // touches them (D = 0); one of 0.12 overlaps by 0.02; the corner is further (√2·0.1).
        assert!(d(&ell(), [1.1, 1.1, 0.0], 0.1).unwrap().abs() < 1e-15);
        assert!((d(&ell(), [1.1, 1.1, 0.0], 0.12).unwrap() + 0.02).abs() < 1e-15);
        assert!((d(&ell(), [1.1, 1.1, 0.05], 0.1).unwrap() - ((0.01f64 + 0.0025).sqrt() - 0.1)).abs() < 1e-15);
        assert!(!ell().contains(DVec3::new(1.5, 1.5, 0.3)));
        assert!(ell().contains(DVec3::new(0.5, 1.5, -0.2)));
    }

    #[test]
    fn parallel_to_the_plane_and_far() {
        assert_eq!(d(&ell(), [0.5, 0.5, 3.0], 0.1), None);
        assert_eq!(d(&ell(), [5.0, 5.0, 0.0], 0.1), None, "in the plane but far outside the enclosing circle");
    }

    #[test]
    fn degenerate_polygons_are_refused() {
        assert!(Polygon::new("line", vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0], None).is_err());
    }
}
