//! Closed triangle meshes: the solid every fit works on (sections are lofted into one).
//!
//! [`TriMesh::repaired`] makes a mesh from a file usable and says what it changed: it welds
//! coincident vertices, drops degenerate and duplicate triangles, orients every shell
//! consistently and outward, and closes open boundary loops with a fan around the loop's
//! centroid. What it cannot fix (an edge shared by more than two triangles, a one-sided
//! surface) is an error naming the edge.

use crate::error::{Error, Result};
use glam::DVec3;
use std::collections::{BTreeMap, HashMap, VecDeque};

#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    pub vertices: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Checks indices and finiteness; `origin` names the source in errors.
    pub fn new(vertices: Vec<DVec3>, triangles: Vec<[u32; 3]>, origin: &str) -> Result<TriMesh> {
        let most = crate::io::mesh_files::MAX_MESH_ELEMENTS;
        if vertices.len() > most || triangles.len() > most {
            return Err(Error::Parse { location: origin.to_string(), message: format!("{} vertices and {} triangles; at most {most} of each are accepted", vertices.len(), triangles.len()) });
        }
        if let Some(i) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(Error::Parse { location: format!("{origin}: vertex {i}"), message: "expected finite coordinates".into() });
        }
        if let Some((t, _)) = triangles.iter().enumerate().find(|(_, t)| t.iter().any(|&i| i as usize >= vertices.len())) {
            return Err(Error::Parse {
                location: format!("{origin}: triangle {t}"),
                message: format!("vertex index out of range (the mesh has {} vertices)", vertices.len()),
            });
        }
        if triangles.is_empty() {
            return Err(Error::Parse { location: origin.to_string(), message: "the mesh has no triangles".into() });
        }
        Ok(TriMesh { vertices, triangles })
    }

    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[t];
        [self.vertices[a as usize], self.vertices[b as usize], self.vertices[c as usize]]
    }

    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.vertices.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), v| (lo.min(*v), hi.max(*v)))
    }

    /// Enclosed volume (divergence theorem; positive for an outward closed mesh).
    pub fn volume(&self) -> f64 {
        (0..self.triangles.len()).map(|t| {
            let [a, b, c] = self.corners(t);
            a.dot(b.cross(c))
        }).sum::<f64>() / 6.0
    }

    pub fn area(&self) -> f64 {
        (0..self.triangles.len()).map(|t| {
            let [a, b, c] = self.corners(t);
            0.5 * (b - a).cross(c - a).length()
        }).sum()
    }

    /// The repaired mesh and one line per kind of change made (empty when none was needed).
    pub fn repaired(&self, origin: &str) -> Result<(TriMesh, Vec<String>)> {
        let mut notes = Vec::new();
        let (lo, hi) = self.bounds();
        let scale = (hi - lo).length().max(f64::MIN_POSITIVE);
        let (vertices, remap) = weld(&self.vertices, 1e-9 * scale);
        if vertices.len() < self.vertices.len() {
            notes.push(format!("welded {} coincident vertices", self.vertices.len() - vertices.len()));
        }
        let mut tris = Vec::with_capacity(self.triangles.len());
        let mut seen = std::collections::HashSet::new();
        let (mut degenerate, mut duplicate) = (0, 0);
        for t in &self.triangles {
            let t = [remap[t[0] as usize], remap[t[1] as usize], remap[t[2] as usize]];
            let [a, b, c] = [vertices[t[0] as usize], vertices[t[1] as usize], vertices[t[2] as usize]];
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || (b - a).cross(c - a).length() <= 1e-14 * scale * scale {
                degenerate += 1;
                continue;
            }
            let mut key = t;
            key.sort_unstable();
            if !seen.insert(key) {
                duplicate += 1;
                continue;
            }
            tris.push(t);
        }
        if degenerate > 0 {
            notes.push(format!("dropped {degenerate} degenerate triangles"));
        }
        if duplicate > 0 {
            notes.push(format!("dropped {duplicate} duplicate triangles"));
        }
        if tris.is_empty() {
            return Err(Error::Parse { location: origin.to_string(), message: "no triangle of the mesh encloses any area".into() });
        }
        let mut mesh = TriMesh { vertices, triangles: tris };
        let flipped = mesh.orient(origin)?;
        if flipped > 0 {
            notes.push(format!("flipped {flipped} triangles to a consistent orientation"));
        }
        let holes = mesh.fill_holes(origin)?;
        if holes > 0 {
            notes.push(format!("the mesh was open: closed {holes} boundary loops with fans"));
        }
        if mesh.outward() {
            notes.push("turned the mesh inside out (its normals pointed inward)".into());
        }
        if mesh.volume() <= 0.0 {
            return Err(Error::Parse { location: origin.to_string(), message: "the mesh encloses no volume".into() });
        }
        Ok((mesh, notes))
    }

    /// Undirected edge → the triangles using it, with the edge's direction in each.
    fn edge_uses(&self) -> BTreeMap<(u32, u32), Vec<(usize, bool)>> {
        let mut m: BTreeMap<(u32, u32), Vec<(usize, bool)>> = BTreeMap::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                m.entry((a.min(b), a.max(b))).or_default().push((t, a < b));
            }
        }
        m
    }

    /// Flips triangles so that every shared edge is used in opposite directions; returns how
    /// many were flipped.
    fn orient(&mut self, origin: &str) -> Result<usize> {
        let uses = self.edge_uses();
        let mut neighbours: Vec<Vec<(usize, bool)>> = vec![Vec::new(); self.triangles.len()];
        for (&(a, b), u) in &uses {
            if u.len() > 2 {
                return Err(Error::Parse {
                    location: origin.to_string(),
                    message: format!("the mesh is not manifold: edge between vertices {a} and {b} is shared by {} triangles", u.len()),
                });
            }
            if u.len() == 2 {
                let same = u[0].1 == u[1].1;
                neighbours[u[0].0].push((u[1].0, same));
                neighbours[u[1].0].push((u[0].0, same));
            }
        }
        let mut flip: Vec<Option<bool>> = vec![None; self.triangles.len()];
        let mut flipped = 0;
        for start in 0..self.triangles.len() {
            if flip[start].is_some() {
                continue;
            }
            flip[start] = Some(false);
            let mut queue = VecDeque::from([start]);
            while let Some(t) = queue.pop_front() {
                let ft = flip[t].expect("visited");
                for &(n, same) in &neighbours[t] {
                    let want = ft ^ same;
                    match flip[n] {
                        None => {
                            flip[n] = Some(want);
                            queue.push_back(n);
                        }
                        Some(f) if f != want => {
                            return Err(Error::Parse { location: origin.to_string(), message: "the mesh is one-sided (like a Möbius strip) and has no inside".into() });
                        }
                        _ => {}
                    }
                }
            }
        }
        for (t, f) in flip.iter().enumerate() {
            if *f == Some(true) {
                self.triangles[t].swap(1, 2);
                flipped += 1;
            }
        }
        Ok(flipped)
    }

    /// Closes each loop of boundary edges with a fan around its centroid.
    fn fill_holes(&mut self, origin: &str) -> Result<usize> {
        let mut next: HashMap<u32, u32> = HashMap::new();
        for (&(a, b), u) in &self.edge_uses() {
            if u.len() == 1 {
                let (t, forward) = u[0];
                let _ = t;
                // The hole's loop runs against the triangle's direction.
                let (from, to) = if forward { (b, a) } else { (a, b) };
                if next.insert(from, to).is_some() {
                    return Err(Error::Parse { location: origin.to_string(), message: format!("the mesh's boundary touches itself at vertex {from}; cannot close it") });
                }
            }
        }
        let mut starts: Vec<u32> = next.keys().copied().collect();
        starts.sort_unstable();
        let mut holes = 0;
        for s in starts {
            if !next.contains_key(&s) {
                continue;
            }
            let mut ring = vec![s];
            let mut v = next.remove(&s).expect("present");
            while v != s {
                ring.push(v);
                v = next.remove(&v).ok_or_else(|| Error::Parse { location: origin.to_string(), message: "the mesh's boundary does not form closed loops".into() })?;
            }
            let centre = ring.iter().map(|&i| self.vertices[i as usize]).sum::<DVec3>() / ring.len() as f64;
            let c = self.vertices.len() as u32;
            self.vertices.push(centre);
            for k in 0..ring.len() {
                self.triangles.push([ring[k], ring[(k + 1) % ring.len()], c]);
            }
            holes += 1;
        }
        Ok(holes)
    }

    /// Flips each closed shell whose volume is negative; says whether any was flipped.
    fn outward(&mut self) -> bool {
        let mut parent: Vec<u32> = (0..self.vertices.len() as u32).collect();
        fn find(p: &mut [u32], mut x: u32) -> u32 {
            while p[x as usize] != x {
                p[x as usize] = p[p[x as usize] as usize];
                x = p[x as usize];
            }
            x
        }
        for t in &self.triangles {
            for k in 1..3 {
                let (a, b) = (find(&mut parent, t[0]), find(&mut parent, t[k]));
                parent[a.max(b) as usize] = a.min(b);
            }
        }
        let mut volume: BTreeMap<u32, f64> = BTreeMap::new();
        let shell: Vec<u32> = self.triangles.iter().map(|t| find(&mut parent, t[0])).collect();
        for (t, s) in shell.iter().enumerate() {
            let [a, b, c] = self.corners(t);
            *volume.entry(*s).or_default() += a.dot(b.cross(c));
        }
        let mut any = false;
        for (t, s) in shell.iter().enumerate() {
            if volume[s] < 0.0 {
                self.triangles[t].swap(1, 2);
                any = true;
            }
        }
        any
    }
}

/// Merges vertices closer than `eps`; returns the kept vertices and old → new indices.
fn weld(vertices: &[DVec3], eps: f64) -> (Vec<DVec3>, Vec<u32>) {
    let cell = |v: DVec3| ((v.x / eps).floor() as i64, (v.y / eps).floor() as i64, (v.z / eps).floor() as i64);
    let mut grid: HashMap<(i64, i64, i64), Vec<u32>> = HashMap::new();
    let mut kept: Vec<DVec3> = Vec::new();
    let mut remap = Vec::with_capacity(vertices.len());
    for v in vertices {
        let (x, y, z) = cell(*v);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = grid.get(&(x.saturating_add(dx), y.saturating_add(dy), z.saturating_add(dz))) {
                        if let Some(&k) = list.iter().find(|&&k| kept[k as usize].distance(*v) <= eps) {
                            found = Some(k);
                            break 'search;
                        }
                    }
                }
            }
        }
        let k = found.unwrap_or_else(|| {
            kept.push(*v);
            let k = kept.len() as u32 - 1;
            grid.entry((x, y, z)).or_default().push(k);
            k
        });
        remap.push(k);
    }
    (kept, remap)
}

/// The unit cube [0, 1]³, outward (tests).
#[cfg(test)]
pub(crate) fn unit_cube() -> TriMesh {
    let v: Vec<DVec3> = (0..8).map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)).collect();
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let t = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    TriMesh::new(v, t, "cube").unwrap()
}

#[cfg(test)]
mod tests {
    use super::*;
    use unit_cube as cube;

    #[test]
    fn cube_volume_and_a_clean_mesh_needs_no_repair() {
        let c = cube();
        assert!((c.volume() - 1.0).abs() < 1e-12);
        assert!((c.area() - 6.0).abs() < 1e-12);
        let (r, notes) = c.repaired("cube").unwrap();
        assert!(notes.is_empty(), "{notes:?}");
        assert_eq!(r, c);
    }

    #[test]
    fn repair_fixes_flips_inversion_holes_and_duplicates() {
        let mut c = cube();
        c.triangles[3].swap(1, 2); // one flipped
        c.triangles.remove(0); // a hole
        let dup = c.triangles[4];
        c.triangles.push(dup);
        let (r, notes) = c.repaired("cube").unwrap();
        assert!((r.volume() - 1.0).abs() < 1e-12, "{}", r.volume());
        assert_eq!(notes.len(), 3, "{notes:?}");
        let mut inside_out = cube();
        for t in &mut inside_out.triangles {
            t.swap(1, 2);
        }
        let (r, notes) = inside_out.repaired("cube").unwrap();
        assert!((r.volume() - 1.0).abs() < 1e-12);
        assert!(notes.iter().any(|n| n.contains("inside out")));
    }

    #[test]
    fn non_manifold_edges_are_named() {
        let mut c = cube();
        c.vertices.push(DVec3::new(0.5, -1.0, 0.5));
        c.triangles.push([0, 1, 8]);
        let e = c.repaired("bad.obj").unwrap_err().to_string();
        assert!(e.starts_with("bad.obj") && e.contains("not manifold"), "{e}");
    }
}
