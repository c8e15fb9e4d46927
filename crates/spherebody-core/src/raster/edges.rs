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

/// Edge pixels in front at pass 1: their columns, rows and depths, sphere after sphere in the
/// drawing order, and where each sphere's candidates begin (they end where the next
/// sphere's begin).
#[derive(Default)]
pub(crate) struct Candidates {
    xs: Vec<u32>,
    ys: Vec<u32>,
    zs: Vec<f32>,
    starts: Vec<u32>,
    cov: CircleCoverage,
}

impl Candidates {
    pub fn clear(&mut self) {
        self.xs.clear();
        self.ys.clear();
        self.zs.clear();
        self.starts.clear();
    }

    /// Starts the candidates of the sphere drawn `slot`-th (every sphere, in order).
    #[inline(always)]
    pub fn begin(&mut self, slot: usize) {
        debug_assert_eq!(slot, self.starts.len());
        self.starts.push(self.xs.len() as u32);
    }

    /// One candidate of the sphere begun last.
    #[inline(always)]
    fn push(&mut self, x: usize, y: usize, z: f32) {
        self.xs.push(x as u32);
        self.ys.push(y as u32);
        self.zs.push(z);
    }

    /// The candidates of one tile row of the sphere begun last: the lanes of `bits` from
    /// column `x0` in row `y`, at depths `zs` (packed as `push_tile` packs a row).
    #[inline(always)]
    pub fn push_row(&mut self, simd: Simd, x0: usize, y: usize, bits: u8, zs: &[f32; 8]) {
        #[cfg(target_arch = "x86_64")]
        if simd.avx2() {
            self.xs.reserve(8);
            self.ys.reserve(8);
            self.zs.reserve(8);
            // SAFETY: AVX2 is present (`Simd::detect`); each vector has room for eight more
            // (reserved just above), of which the first `bits.count_ones()` are written.
            unsafe { avx2::push_row(&mut self.xs, &mut self.ys, &mut self.zs, x0 as u32, y as u32, bits, zs) };
            return;
        }
        let _ = simd;
        let mut bits = bits as u32;
        while bits != 0 {
            let l = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.push(x0 + l, y, zs[l]);
        }
    }

    /// The candidates of one tile of the sphere begun last: in row r (from row `y0`) the
    /// lanes of byte r of `bits` from column `x0`, at depths `zs[r]`. Room for the whole
    /// tile is made once; a row's lanes are then packed, in the AVX2 form, with one
    /// permutation (no loop over the lanes, whose count the branch predictor cannot know),
    /// and only the rows with candidates are visited (one loop turn each, not a branch per row).
    #[inline(always)]
    pub fn push_tile(&mut self, simd: Simd, x0: usize, y0: usize, bits: u64, zs: &[[f32; 8]; 8]) {
        #[cfg(target_arch = "x86_64")]
        if simd.avx2() {
            self.xs.reserve(64);
            self.ys.reserve(64);
            self.zs.reserve(64);
            let mut rows = bits;
            while rows != 0 {
                let r = rows.trailing_zeros() as usize / 8;
                // SAFETY: AVX2 is present (`Simd::detect`); each vector has room for eight
                // more (reserved above for the tile's 64 lanes), of which the first
                // `count_ones` of the row's byte are written.
                unsafe { avx2::push_row(&mut self.xs, &mut self.ys, &mut self.zs, x0 as u32, (y0 + r) as u32, (bits >> (8 * r)) as u8, &zs[r]) };
                rows &= !(0xff << (8 * r));
            }
            return;
        }
        let _ = simd;
        let mut bits = bits;
        while bits != 0 {
            let b = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.push(x0 + b % 8, y0 + b / 8, zs[b / 8][b % 8]);
        }
    }

    /// Sphere `slot`'s candidates.
    fn range(&self, slot: usize) -> Option<std::ops::Range<usize>> {
        let a = *self.starts.get(slot)? as usize;
        Some(a..self.starts.get(slot + 1).map_or(self.xs.len(), |&b| b as usize))
    }
}

/// For each set of lanes (bits), their indices in order, then zeros.
const PACK: [[u8; 8]; 256] = {
    let mut t = [[0u8; 8]; 256];
    let mut m = 0;
    while m < 256 {
        let (mut l, mut n) = (0, 0);
        while l < 8 {
            if m & (1 << l) != 0 {
                t[m][n] = l as u8;
                n += 1;
            }
            l += 1;
        }
        m += 1;
    }
    t
};

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::PACK;
    use std::arch::x86_64::*;

    /// The lanes of `bits` (column x0 + lane, row y, depth zs[lane]) appended in lane order.
    /// The caller has made room for eight more in each vector.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn push_row(xs: &mut Vec<u32>, ys: &mut Vec<u32>, zs: &mut Vec<f32>, x0: u32, y: u32, bits: u8, z: &[f32; 8]) {
        let order = _mm256_cvtepu8_epi32(_mm_loadl_epi64(PACK[bits as usize].as_ptr() as *const __m128i));
        let n = xs.len();
        let columns = _mm256_add_epi32(_mm256_set1_epi32(x0 as i32), order);
        _mm256_storeu_si256(xs.as_mut_ptr().add(n) as *mut __m256i, columns);
        _mm256_storeu_si256(ys.as_mut_ptr().add(n) as *mut __m256i, _mm256_set1_epi32(y as i32));
        _mm256_storeu_ps(zs.as_mut_ptr().add(n), _mm256_permutevar8x32_ps(_mm256_loadu_ps(z.as_ptr()), order));
        let k = n + bits.count_ones() as usize;
        xs.set_len(k);
        ys.set_len(k);
        zs.set_len(k);
    }
}

/// The exact coverage of sphere `slot`'s candidates still in front.
#[inline(always)]
pub(crate) fn draw(buf: &mut Fragments, img: &SphereImage, rank: u32, simd: Simd, c: &mut Candidates, slot: usize) {
    let Some(range) = c.range(slot).filter(|r| !r.is_empty()) else { return };
    let Some(bx) = buf.pixel_box(img) else { return };
    let mut prepared = false;
    for k in range {
        let (px, py, z) = (c.xs[k] as usize, c.ys[k] as usize, c.zs[k]);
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
            // In front (just tested; nothing else has been drawn there since).
            buf.partial_in_front(i, key(z, rank), area as f32);
        }
    }
}
