//! Pass 2 of the anti-aliased modes. Pass 1 leaves, per sphere, its edge pixels that were in
//! front of the opaque fragment when it was drawn (with their depth); once every sphere's
//! covered pixels and every polygon are in, each of those still in front gets its exact
//! covered area (a circle's from the primitive's tables over its box, an ellipse's from the
//! unit-disk frame). So a hidden edge costs one comparison, never an area.

use super::buffer::{key, wins, Fragments};
use super::coverage::CircleCoverage;
use super::ellipse::SphereImage;
use super::lanes::Simd;
use super::spheres::ellipse_pixel_area;

/// Edge pixels in front at pass 1: (x, y, depth), sphere after sphere in the drawing order,
/// and where each sphere's candidates begin (they end where the next sphere's begin).
#[derive(Default)]
pub(crate) struct Candidates {
    list: Vec<(u32, u32, f32)>,
    starts: Vec<u32>,
    cov: CircleCoverage,
}

impl Candidates {
    pub fn clear(&mut self) {
        self.list.clear();
        self.starts.clear();
    }

    /// Starts the candidates of the sphere drawn `slot`-th (every sphere, in order).
    #[inline(always)]
    pub fn begin(&mut self, slot: usize) {
        debug_assert_eq!(slot, self.starts.len());
        self.starts.push(self.list.len() as u32);
    }

    /// One candidate of the sphere begun last.
    #[inline(always)]
    pub fn push(&mut self, x: usize, y: usize, z: f32) {
        self.list.push((x as u32, y as u32, z));
    }

    /// Sphere `slot`'s candidates.
    fn range(&self, slot: usize) -> Option<std::ops::Range<usize>> {
        let a = *self.starts.get(slot)? as usize;
        Some(a..self.starts.get(slot + 1).map_or(self.list.len(), |&b| b as usize))
    }
}

/// The exact coverage of sphere `slot`'s candidates still in front.
#[inline(always)]
pub(crate) fn draw(buf: &mut Fragments, img: &SphereImage, rank: u32, simd: Simd, c: &mut Candidates, slot: usize) {
    let Some(range) = c.range(slot) else { return };
    let Some(bx) = img.pixel_box(buf.width, buf.height) else { return };
    let mut prepared = false;
    for k in range {
        let (px, py, z) = c.list[k];
        let (px, py) = (px as usize, py as usize);
        let i = buf.at(px, py);
        if !wins(z, rank, buf.depth(i), buf.rank(i)) {
            continue;
        }
        let area = if img.is_orthographic() {
            if !prepared {
                c.cov.prepare(img.center.x, img.center.y, 1.0 / img.l[0], bx);
                prepared = true;
            }
            c.cov.pixel(simd, px, py)
        } else {
            ellipse_pixel_area(img, px, py)
        };
        if area >= 1.0 {
            buf.opaque(i, z, rank);
        } else if area > 0.0 {
            buf.partial(i, key(z, rank), area as f32);
        }
    }
}
