//! Orthographic spheres, whose images are circles: the fast path of the solid modes.
//!
//! Pass 1, per sphere (nearest first): the half-width of the circle at every row boundary
//! (one square root each) gives each row's touched range and its wholly covered pixels; the
//! rows are then walked tile by tile (`spheres::walk`), skipping the tiles the sphere is wholly
//! behind. One eight-lane call tests the sphere over a tile's rows: covered pixels in front
//! take the sphere, edge pixels in front become candidates for pass 2 (`edges`).

use super::buffer::{Fragments, TILE};
use super::edges::Candidates;
use super::ellipse::SphereImage;
use super::lanes::{tile_test, Simd, TileDepth, TileSpans};
use super::spheres::{centre_span, walk, Fill, RowSpan};

/// Scratch of the orthographic path, reused across spheres and frames.
#[derive(Default)]
pub(crate) struct DiskScratch {
    /// Half-widths at the row boundaries of the current sphere (negative: none).
    bounds: Vec<f64>,
    rows: Vec<RowSpan>,
}

/// Half-width of a circle of squared radius `rp2` at height `dv` from its centre (−1: none).
#[inline(always)]
fn half_width(rp2: f64, dv: f64) -> f64 {
    let h2 = rp2 - dv * dv;
    if h2 >= 0.0 {
        h2.sqrt()
    } else {
        -1.0
    }
}

/// The rows of a circle of centre (cx, cy), pixel radius rp, over the box.
#[inline(always)]
fn circle_rows(s: &mut DiskScratch, img: &SphereImage, (x0, x1, y0, y1): (usize, usize, usize, usize), aa: bool) {
    let (cx, cy, rp) = (img.center.x, img.center.y, 1.0 / img.l[0]);
    let rp2 = rp * rp;
    // Plain loops, no closures: a closure would not inherit the caller's target features.
    s.rows.clear();
    if !aa {
        for py in y0..y1 {
            let h = half_width(rp2, py as f64 + 0.5 - cy);
            if h < 0.0 {
                s.rows.push(RowSpan::default());
                continue;
            }
            let (a, b) = centre_span(cx - h, cx + h, x0, x1);
            s.rows.push(RowSpan { ca: a, cb: b, fa: a, fb: b });
        }
        return;
    }
    s.bounds.clear();
    for y in y0..=y1 {
        s.bounds.push(half_width(rp2, y as f64 - cy));
    }
    for (k, py) in (y0..y1).enumerate() {
        let (top, bottom) = (s.bounds[k], s.bounds[k + 1]);
        let centre_row = (py as f64..=py as f64 + 1.0).contains(&cy);
        let ext = if centre_row { rp } else { top.max(bottom) };
        if ext < 0.0 {
            s.rows.push(RowSpan::default());
            continue;
        }
        let ca = ((cx - ext).floor().max(x0 as f64)) as usize;
        let cb = (((cx + ext).floor() + 1.0).min(x1 as f64)) as usize;
        if ca >= cb {
            s.rows.push(RowSpan::default());
            continue;
        }
        let inner = top.min(bottom);
        let (fa, fb) = if inner >= 0.0 {
            let a = (cx - inner).ceil().max(ca as f64);
            let b = (cx + inner).floor().min(cb as f64);
            if a < b {
                (a as usize, b as usize)
            } else {
                (ca, ca)
            }
        } else {
            (ca, ca)
        };
        s.rows.push(RowSpan { ca, cb, fa, fb });
    }
}

/// Pass 1 of an orthographic sphere; `slot` is its place in the drawing order.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn draw_covered(buf: &mut Fragments, img: &SphereImage, rank: u32, fill: Fill, simd: Simd, s: &mut DiskScratch, edges: &mut Candidates, slot: usize) {
    edges.begin(slot);
    let Some(bx @ (_, _, y0, _)) = img.pixel_box(buf.width, buf.height) else {
        return;
    };
    let aa = fill == Fill::Antialiased;
    circle_rows(s, img, bx, aa);
    let (cx, cy, rp) = (img.center.x, img.center.y, 1.0 / img.l[0]);
    let (rp2, cz, inv) = (rp * rp, img.c.z as f32, (img.r * img.l[0]) as f32);
    let constant = img.depth(0.0, 0.0, true) as f32;
    let rows = &s.rows;
    walk(buf, img, fill, rows, y0, |buf, tx, ty| {
        let t0 = tx * TILE;
        let rel = |x: usize| (x as i64 - t0 as i64).clamp(-1, TILE as i64 + 1) as i32;
        let (mut spans, mut zs) = (TileSpans::default(), [[0.0f32; TILE]; TILE]);
        for r in 0..TILE {
            let py = ty * TILE + r;
            let Some(&sp) = py.checked_sub(y0).and_then(|k| rows.get(k)) else { continue };
            (spans.ca[r], spans.cb[r], spans.fa[r], spans.fb[r]) = (rel(sp.ca), rel(sp.cb), rel(sp.fa), rel(sp.fb.max(sp.fa)));
            // The orthographic depth's R² − Δv² on this row.
            let dv = (py as f64 + 0.5 - cy) as f32;
            spans.base[r] = rp2 as f32 - dv * dv;
        }
        let z = if fill == Fill::Constant { TileDepth::Constant(constant) } else { TileDepth::Ortho { u0: (t0 as f64 + 0.5 - cx) as f32, cz, inv } };
        let first = buf.at(t0, ty * TILE) / TILE;
        let (took, front) = tile_test(simd, &mut buf.chunks[first..first + TILE], &spans, z, rank, aa, &mut zs);
        for (r, &bits) in front.iter().enumerate() {
            let mut bits = bits as u32;
            while bits != 0 {
                let l = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                edges.push(slot, t0 + l, ty * TILE + r, zs[r][l]);
            }
        }
        took
    });
}
