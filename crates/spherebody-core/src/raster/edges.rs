//! Pass 2 of the anti-aliased modes. Pass 1 leaves, per sphere, its edge pixels that were in
//! front of the opaque fragment when it was drawn (with their depth); once every sphere's
//! covered pixels and every polygon are in, each of those still in front gets its exact
//! covered area (a circle's from the primitive's tables over its box, an ellipse's from the
//! unit-disk frame). So a hidden edge costs one comparison, never an area.

use super::buffer::{key, wins, Fragments};
use super::coverage::CircleCoverage;
use super::ellipse::SphereImage;
use super::spheres::ellipse_pixel_area;

/// Edge pixels in front at pass 1: (x, y, depth), and each sphere's range of them by its
/// place in the drawing order.
#[derive(Default)]
pub(crate) struct Candidates {
    list: Vec<(u32, u32, f32)>,
    ranges: Vec<(u32, u32)>,
    cov: CircleCoverage,
}

impl Candidates {
    pub fn clear(&mut self) {
        self.list.clear();
        self.ranges.clear();
    }

    /// Starts the candidates of the sphere drawn `slot`-th.
    #[inline(always)]
    pub fn begin(&mut self, slot: usize) {
        let at = self.list.len() as u32;
        if self.ranges.len() <= slot {
            self.ranges.resize(slot + 1, (at, at));
        }
        self.ranges[slot] = (at, at);
    }

    /// One candidate of the sphere begun last (`slot`).
    #[inline(always)]
    pub fn push(&mut self, slot: usize, x: usize, y: usize, z: f32) {
        self.list.push((x as u32, y as u32, z));
        self.ranges[slot].1 = self.list.len() as u32;
    }
}

/// The exact coverage of sphere `slot`'s candidates still in front.
#[inline(always)]
pub(crate) fn draw(buf: &mut Fragments, img: &SphereImage, rank: u32, c: &mut Candidates, slot: usize) {
    let Some(&(a, b)) = c.ranges.get(slot) else { return };
    let Some(bx) = img.pixel_box(buf.width, buf.height) else { return };
    let mut prepared = false;
    for k in a as usize..b as usize {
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
            c.cov.pixel(px, py)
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
