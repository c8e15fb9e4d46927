//! Spheres into the depth buffer, row by row. A pixel belongs to a solid disk when its centre
//! is inside the image ellipse (the chord of its row); with anti-aliasing, pixels whose square
//! lies wholly inside (all four corners: the image is convex) are opaque and the others on
//! the row's extent get their exact covered area. Depth is the sphere's frontmost point (the
//! seed) or the exact surface depth along the pixel's ray.

use super::buffer::{key, Fragments};
use super::coverage::{disk_polygon_area, CircleCoverage};
use super::ellipse::SphereImage;
use glam::DVec2;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Fill {
    Constant,
    Exact,
    Antialiased,
}

/// Pixel index range [a, b) of centres px + ½ within [l, r], clipped to [x0, x1).
#[inline]
fn centre_span(l: f64, r: f64, x0: usize, x1: usize) -> (usize, usize) {
    let a = (l - 0.5).ceil().max(x0 as f64);
    let b = ((r - 0.5).floor() + 1.0).min(x1 as f64);
    if a < b {
        (a as usize, b as usize)
    } else {
        (0, 0)
    }
}

#[inline(always)]
pub(crate) fn draw(buf: &mut Fragments, img: &SphereImage, rank: u32, fill: Fill, cov: &mut CircleCoverage) {
    let Some(bx @ (x0, x1, y0, y1)) = img.pixel_box(buf.width, buf.height) else { return };
    let w = buf.width;
    if fill == Fill::Antialiased && img.is_orthographic() {
        cov.prepare(img.center.x, img.center.y, 1.0 / img.l[0], bx);
    }
    let constant = key(img.depth(0.0, 0.0, true) as f32, rank);
    for py in y0..y1 {
        let row = py * w;
        if fill != Fill::Antialiased {
            let Some((l, r)) = img.chord(py as f64 + 0.5) else { continue };
            let (a, b) = centre_span(l, r, x0, x1);
            if a >= b {
                continue;
            }
            buf.touch(py, a, b);
            let cells = &mut buf.opaque[row + a..row + b];
            if fill == Fill::Constant {
                cells.iter_mut().for_each(|c| *c = (*c).min(constant));
            } else if img.is_orthographic() {
                exact_ortho_span(cells, img, a, py, rank);
            } else {
                let v = py as f64 + 0.5;
                for (i, c) in cells.iter_mut().enumerate() {
                    let k = key(img.depth((a + i) as f64 + 0.5, v, false) as f32, rank);
                    *c = (*c).min(k);
                }
            }
            continue;
        }
        let (top, bottom) = (py as f64, py as f64 + 1.0);
        let Some((lo, hi)) = img.strip_extent(top, bottom) else { continue };
        let ca = (lo.floor().max(x0 as f64)) as usize;
        let cb = ((hi.floor() + 1.0).min(x1 as f64)) as usize;
        if ca >= cb {
            continue;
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
        buf.touch(py, ca, cb);
        let v = py as f64 + 0.5;
        if fa < fb {
            if img.is_orthographic() {
                exact_ortho_span(&mut buf.opaque[row + fa..row + fb], img, fa, py, rank);
            } else {
                for px in fa..fb {
                    let k = key(img.depth(px as f64 + 0.5, v, false) as f32, rank);
                    buf.opaque[row + px] = buf.opaque[row + px].min(k);
                }
            }
        }
        for px in (ca..fa).chain(fb.max(ca)..cb) {
            // Depth first: an edge behind an opaque fragment costs no coverage.
            let k = key(img.depth(px as f64 + 0.5, v, false) as f32, rank);
            if k >= buf.opaque[row + px] {
                continue;
            }
            let c = if img.is_orthographic() { cov.pixel(px, py) } else { ellipse_pixel_area(img, px, py) };
            if c > 0.0 {
                if c >= 1.0 {
                    buf.opaque[row + px] = buf.opaque[row + px].min(k);
                } else {
                    buf.partial(row + px, k, c as f32);
                }
            }
        }
    }
}

/// Exact orthographic depth over a span of pixel centres, in f32 so that it vectorises:
/// z = c_z − √(R² − Δu² − Δv²) / scale.
#[inline(always)]
fn exact_ortho_span(cells: &mut [u64], img: &SphereImage, a: usize, py: usize, rank: u32) {
    let rp = 1.0 / img.l[0];
    let scale = rp / img.r;
    let dv = (py as f64 + 0.5 - img.center.y) as f32;
    let base = (rp * rp) as f32 - dv * dv;
    let u0 = (a as f64 + 0.5 - img.center.x) as f32;
    let (cz, inv) = (img.c.z as f32, (1.0 / scale) as f32);
    for (i, c) in cells.iter_mut().enumerate() {
        let du = u0 + (i as i32) as f32;
        let h = (base - du * du).max(0.0).sqrt();
        *c = (*c).min(key(cz - h * inv, rank));
    }
}

/// Exact area of pixel (px, py) inside an image ellipse: the square mapped by Lᵀ to the frame
/// where the ellipse is the unit disk (a parallelogram there), its disk area, scaled back.
pub(crate) fn ellipse_pixel_area(img: &SphereImage, px: usize, py: usize) -> f64 {
    let (x, y) = (px as f64, py as f64);
    let corners: [DVec2; 4] = [img.to_unit(x, y), img.to_unit(x + 1.0, y), img.to_unit(x + 1.0, y + 1.0), img.to_unit(x, y + 1.0)];
    (disk_polygon_area(&corners) / (img.l[0] * img.l[2])).clamp(0.0, 1.0)
}
