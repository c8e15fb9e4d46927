//! Spheres in perspective, whose images are ellipses (orthographic ones take the faster
//! `disks` path; the shared pieces live here). A pixel belongs to a solid disk when its
//! centre is inside the image ellipse (the chord of its row); with anti-aliasing, pixels whose
//! square lies wholly inside (all four corners: the image is convex) are opaque and the others
//! on the row's extent get their exact covered area. Depth is the sphere's frontmost point
//! (the seed) or the exact surface depth along the pixel's ray.
//!
//! Each sphere's row spans are found once; the image is then walked tile by tile (8 × 8),
//! skipping tiles whose opaque depths are all nearer than the sphere's front. Pass 1 draws
//! the covered pixels of every sphere, pass 2 their edge pixels, so that hidden edges fail the
//! depth test before any coverage is computed.

use super::buffer::{key, wins, Fragments, TILE};
use super::coverage::disk_polygon_area;
use super::ellipse::SphereImage;
use super::lanes::{depth_test, lane_bits, RowDepth, Simd};
use glam::DVec2;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Fill {
    Constant,
    Exact,
    Antialiased,
}

/// One row of a sphere's image: pixels [ca, cb) are touched and [fa, fb) are covered (their
/// square wholly inside with anti-aliasing, their centre inside otherwise); the rest of
/// [ca, cb) are edge pixels.
#[derive(Clone, Copy, Default)]
pub(super) struct RowSpan {
    pub ca: usize,
    pub cb: usize,
    pub fa: usize,
    pub fb: usize,
}

/// Per-sphere scratch, reused across spheres and frames.
#[derive(Default)]
pub(crate) struct SphereScratch {
    /// Every sphere's row spans, and where each sphere's start (with its first row).
    rows: Vec<RowSpan>,
    starts: Vec<(usize, usize)>,
}

impl SphereScratch {
    pub fn clear(&mut self) {
        self.rows.clear();
        self.starts.clear();
    }
}

/// Pixel index range [a, b) of centres px + ½ within [l, r], clipped to [x0, x1).
#[inline]
pub(super) fn centre_span(l: f64, r: f64, x0: usize, x1: usize) -> (usize, usize) {
    let a = (l - 0.5).ceil().max(x0 as f64);
    let b = ((r - 0.5).floor() + 1.0).min(x1 as f64);
    if a < b {
        (a as usize, b as usize)
    } else {
        (0, 0)
    }
}

#[inline(always)]
fn row_span(img: &SphereImage, py: usize, x0: usize, x1: usize, antialiased: bool) -> RowSpan {
    if !antialiased {
        let Some((l, r)) = img.chord(py as f64 + 0.5) else {
            return RowSpan::default();
        };
        let (a, b) = centre_span(l, r, x0, x1);
        return RowSpan { ca: a, cb: b, fa: a, fb: b };
    }
    let (top, bottom) = (py as f64, py as f64 + 1.0);
    let Some((lo, hi)) = img.strip_extent(top, bottom) else {
        return RowSpan::default();
    };
    let ca = (lo.floor().max(x0 as f64)) as usize;
    let cb = ((hi.floor() + 1.0).min(x1 as f64)) as usize;
    if ca >= cb {
        return RowSpan::default();
    }
    // Fully covered squares: inside both boundary chords.
    let (fa, fb) = match (img.chord(top), img.chord(bottom)) {
        (Some((l0, r0)), Some((l1, r1))) => {
            let a = l0.max(l1).ceil().max(ca as f64);
            let b = (r0.min(r1).floor()).min(cb as f64);
            if a < b {
                (a as usize, b as usize)
            } else {
                (ca, ca)
            }
        }
        _ => (ca, ca),
    };
    RowSpan { ca, cb, fa, fb }
}

/// The nearest depth the sphere can have over the pixel squares of tile (tx, ty), less a
/// margin for the rounding of the per-pixel f32 depths; None when it does not reach them.
#[inline(always)]
pub(super) fn tile_nearest(img: &SphereImage, fill: Fill, tx: usize, ty: usize) -> Option<f64> {
    let front = img.c.z - img.r;
    let margin = 1e-3 * img.r + 1e-6 * img.c.z.abs();
    if fill == Fill::Constant {
        return Some(front as f32 as f64);
    }
    if !img.is_orthographic() {
        return Some(front - margin);
    }
    let rp = 1.0 / img.l[0];
    let (x0, y0) = ((tx * TILE) as f64, (ty * TILE) as f64);
    let qx = img.center.x.clamp(x0, x0 + TILE as f64) - img.center.x;
    let qy = img.center.y.clamp(y0, y0 + TILE as f64) - img.center.y;
    let h2 = rp * rp - qx * qx - qy * qy;
    (h2 > 0.0).then(|| img.c.z - h2.sqrt() * (img.r * img.l[0]) - margin)
}

/// Pass 1 of a sphere: its row spans (kept in the scratch under `slot` for pass 2) and the
/// pixels it covers wholly (all of them without anti-aliasing).
#[inline(always)]
pub(crate) fn draw_covered(buf: &mut Fragments, img: &SphereImage, rank: u32, fill: Fill, simd: Simd, s: &mut SphereScratch, slot: usize) {
    if s.starts.len() <= slot {
        s.starts.resize(slot + 1, (0, 0));
    }
    let Some((x0, x1, y0, y1)) = img.pixel_box(buf.width, buf.height) else {
        s.starts[slot] = (s.rows.len(), s.rows.len());
        return;
    };
    let aa = fill == Fill::Antialiased;
    let at = s.rows.len();
    s.rows.extend((y0..y1).map(|py| row_span(img, py, x0, x1, aa)));
    s.starts[slot] = (at, y0);
    let rows = &s.rows[at..];
    let constant = img.depth(0.0, 0.0, true) as f32;
    walk(buf, img, fill, rows, y0, true, |buf, tx, ty| {
        let (t0, t1) = (tx * TILE, tx * TILE + TILE);
        let mut wrote = false;
        for py in (ty * TILE).max(y0)..(ty * TILE + TILE).min(y0 + rows.len()) {
            let sp = rows[py - y0];
            let (a, b) = (sp.fa.max(t0), sp.fb.min(t1));
            if a >= b {
                continue;
            }
            wrote = true;
            let z = if fill == Fill::Constant {
                RowDepth::Constant(constant)
            } else {
                // The ray–sphere depth of the whole tile row (eight independent lanes).
                let v = py as f64 + 0.5;
                let mut zs = [0.0f32; TILE];
                for (l, z) in zs.iter_mut().enumerate() {
                    *z = img.depth((t0 + l) as f64 + 0.5, v, false) as f32;
                }
                RowDepth::Lanes(zs)
            };
            let c = buf.at(t0, py) / TILE;
            let chunk = &mut buf.chunks[c];
            depth_test(simd, &mut chunk.depth, &mut chunk.rank, z, rank, lane_bits(a - t0, b - t0), u32::MAX);
        }
        wrote
    });
}

/// Pass 2 of an anti-aliased sphere, once every sphere's covered pixels are in: its edge
/// pixels, so that most hidden edges fail the depth test before any coverage is computed.
#[inline(always)]
pub(crate) fn draw_edges(buf: &mut Fragments, img: &SphereImage, rank: u32, s: &mut SphereScratch, slot: usize) {
    let Some(bx) = img.pixel_box(buf.width, buf.height) else {
        return;
    };
    let (at, y0) = s.starts[slot];
    let rows = &s.rows[at..at + (bx.3 - bx.2)];
    walk(buf, img, Fill::Antialiased, rows, y0, false, |buf, tx, ty| {
        let (t0, t1) = (tx * TILE, tx * TILE + TILE);
        let mut wrote = false;
        for py in (ty * TILE).max(y0)..(ty * TILE + TILE).min(y0 + rows.len()) {
            let sp = rows[py - y0];
            let left = sp.ca.max(t0)..sp.fa.min(t1);
            let right = sp.fb.max(sp.ca).max(t0)..sp.cb.min(t1);
            for px in left.chain(right) {
                let z = img.depth(px as f64 + 0.5, py as f64 + 0.5, false) as f32;
                wrote |= edge(buf, img, rank, px, py, z);
            }
        }
        wrote
    });
}

/// Walks the tiles a sphere's rows reach, skipping those it is wholly behind; `tile` draws
/// one and says whether it changed an opaque fragment (the tile's bound is then renewed).
#[inline(always)]
fn walk(buf: &mut Fragments, img: &SphereImage, fill: Fill, rows: &[RowSpan], y0: usize, touch: bool, mut tile: impl FnMut(&mut Fragments, usize, usize) -> bool) {
    let y1 = y0 + rows.len();
    if y1 == y0 {
        return;
    }
    for ty in y0 / TILE..=(y1 - 1) / TILE {
        let (ra, rb) = ((ty * TILE).max(y0), (ty * TILE + TILE).min(y1));
        let (mut lo, mut hi) = (usize::MAX, 0);
        for py in ra..rb {
            let sp = rows[py - y0];
            if sp.ca < sp.cb {
                if touch {
                    buf.touch(py, sp.ca, sp.cb);
                }
                (lo, hi) = (lo.min(sp.ca), hi.max(sp.cb));
            }
        }
        if lo >= hi {
            continue;
        }
        for tx in lo / TILE..=(hi - 1) / TILE {
            match tile_nearest(img, fill, tx, ty) {
                Some(z) if z <= buf.tile_max[ty * buf.tiles_x + tx] as f64 => {}
                _ => continue,
            }
            if tile(buf, tx, ty) {
                buf.update_tile(tx, ty);
            }
        }
    }
}

/// An anti-aliased edge pixel at depth `z`: depth first (an edge behind an opaque fragment
/// costs no coverage), then its exact covered area. True when it became the opaque fragment.
#[inline(always)]
fn edge(buf: &mut Fragments, img: &SphereImage, rank: u32, px: usize, py: usize, z: f32) -> bool {
    let i = buf.at(px, py);
    if !wins(z, rank, buf.depth(i), buf.rank(i)) {
        return false;
    }
    let c = ellipse_pixel_area(img, px, py);
    if c >= 1.0 {
        buf.opaque(i, z, rank);
        return true;
    }
    if c > 0.0 {
        buf.partial(i, key(z, rank), c as f32);
    }
    false
}

/// Exact area of pixel (px, py) inside an image ellipse: the square mapped by Lᵀ to the frame
/// where the ellipse is the unit disk (a parallelogram there), its disk area, scaled back.
pub(crate) fn ellipse_pixel_area(img: &SphereImage, px: usize, py: usize) -> f64 {
    let (x, y) = (px as f64, py as f64);
    let corners: [DVec2; 4] = [img.to_unit(x, y), img.to_unit(x + 1.0, y), img.to_unit(x + 1.0, y + 1.0), img.to_unit(x, y + 1.0)];
    (disk_polygon_area(&corners) / (img.l[0] * img.l[2])).clamp(0.0, 1.0)
}
