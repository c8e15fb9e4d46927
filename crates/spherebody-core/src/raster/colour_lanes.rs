//! The colour of eight pixels of a tile row at a time, from the depth buffer: plain pixels
//! (one opaque fragment, no partial one; depth-cued, or shaded by Lambert's law from the
//! normal at the pixel) and edge pixels with one partial fragment composited over the opaque
//! one. Each has a portable form and an AVX2 form doing the same IEEE operations in the same
//! order (no fused multiply–add), so both draw the same bytes (`lanes::Simd` picks the form).

use super::buffer::{coord_f32, Partials, NO_RANK, PARTIALS, TILE};
use super::lanes::Simd;

/// What colours pixels: per rank the colour's channels and the part (segment) of its item,
/// and the depth cue g(z) = near + (far − near) · clamp((z − z_near) / span, 0, 1), the
/// division a product by 1 / span (one per frame, not one per pixel).
pub(crate) struct Palette<'a> {
    pub red: Vec<f32>,
    pub green: Vec<f32>,
    pub blue: Vec<f32>,
    pub part: &'a [u32],
    /// Every rank has one colour (a body without colours or highlights): the lanes broadcast
    /// it instead of gathering it.
    pub one_colour: bool,
    /// Every rank's colour is a grey (red, green and blue the same bits): the lanes compute
    /// one channel and copy it to the others (the same bytes as computing each).
    pub grey: bool,
    pub z_near: f32,
    pub inv_span: f32,
    pub near: f32,
    pub far: f32,
}

impl Palette<'_> {
    /// Channel `c` of every rank's colour: 0 red, 1 green, 2 blue.
    #[inline(always)]
    pub fn channel(&self, c: usize) -> &[f32] {
        [&self.red, &self.green, &self.blue][c]
    }

    #[inline(always)]
    pub fn cue(&self, z: f32) -> f32 {
        self.near + (self.far - self.near) * ((z - self.z_near) * self.inv_span).clamp(0.0, 1.0)
    }
}

/// What the shaded mode adds: per rank the Lambert term's inputs. Orthographic spheres have
/// their image's centre and 1 / radius (pixels), the normal at a pixel being
/// (Δu/r, Δv/r, −√(1 − …)); spheres in perspective their camera-frame centre and 1 / radius,
/// the normal being that of the surface point at the pixel's depth along its ray; polygons a
/// constant term in `flat`.
pub(crate) struct Shading {
    pub cx: Vec<f32>,
    pub cy: Vec<f32>,
    pub inv_r: Vec<f32>,
    pub centre: [Vec<f32>; 3],
    pub inv_radius: Vec<f32>,
    /// Polygons' term; −1 for spheres.
    pub flat: Vec<f32>,
    /// Unit vector toward the light, camera frame.
    pub light: [f32; 3],
    /// Perspective camera: fx, fy, cx, cy (pixels).
    pub camera: [f32; 4],
}

impl Shading {
    /// Whether every table has (at least) `n` ranks.
    pub fn covers(&self, n: usize) -> bool {
        [&self.cx, &self.cy, &self.inv_r, &self.centre[0], &self.centre[1], &self.centre[2], &self.inv_radius, &self.flat].iter().all(|t| t.len() >= n)
    }

    /// 0.25 + 0.75 max(n · light, 0) at pixel (u, v) (centres, f32) and depth z for rank `k`.
    #[inline(always)]
    pub fn lambert(&self, k: usize, u: f32, v: f32, z: f32) -> f32 {
        let [lx, ly, lz] = self.light;
        let (nx, ny, nz) = if self.inv_r[k] > 0.0 {
            let (nx, ny) = ((u - self.cx[k]) * self.inv_r[k], (v - self.cy[k]) * self.inv_r[k]);
            let s = nx * nx + ny * ny;
            // Past the rim (an edge pixel wholly covered): the rim's normal.
            let t = s.max(1.0).sqrt();
            (nx / t, ny / t, -(1.0 - s.min(1.0)).sqrt())
        } else if self.inv_radius[k] > 0.0 {
            let [fx, fy, ccx, ccy] = self.camera;
            let ir = self.inv_radius[k];
            let nx = (z * ((u - ccx) / fx) - self.centre[0][k]) * ir;
            let ny = (z * ((v - ccy) / fy) - self.centre[1][k]) * ir;
            let nz = (z - self.centre[2][k]) * ir;
            let t = (nx * nx + ny * ny + nz * nz).sqrt().max(1e-6);
            (nx / t, ny / t, nz / t)
        } else {
            return self.flat[k];
        };
        0.25 + 0.75 * (nx * lx + ny * ly + nz * lz).max(0.0)
    }
}

/// Shaded RGBA8 of eight plain pixels of row `py` from column `px0`: each channel (colour · Lambert · (0.6 + 0.4 cue) · 255 + ½).
#[inline(always)]
pub(crate) fn shaded_pixels(simd: Simd, p: &Palette, shading: &Shading, depth: &[f32; TILE], ranks: &[u32; TILE], px0: usize, py: usize, out: &mut [u8]) {
    #[cfg(target_arch = "x86_64")]
    let n = p.red.len();
    if simd.avx2() && n > 0 && p.green.len() == n && p.blue.len() == n && shading.covers(n) {
        // SAFETY: AVX2 is present; every table has the palette's length (checked just
        // above), to which the ranks are clamped there; `out` holds 32 bytes (the slice index
        // below panics otherwise).
        unsafe { avx2::shaded_pixels(p, shading, depth, ranks, px0, py, &mut out[..4 * TILE]) };
        return;
    }
    let _ = simd;
    let v = coord_f32(py) + 0.5;
    for l in 0..TILE {
        let k = ranks[l] as usize;
        let lit = shading.lambert(k, coord_f32(px0) + (l as f32 + 0.5), v, depth[l]) * (0.6 + 0.4 * p.cue(depth[l]));
        let px = [(p.red[k] * lit * 255.0 + 0.5) as u8, (p.green[k] * lit * 255.0 + 0.5) as u8, (p.blue[k] * lit * 255.0 + 0.5) as u8, 255];
        out[4 * l..4 * l + 4].copy_from_slice(&px);
    }
}

/// RGBA8 of eight plain pixels: each channel (colour · cue · 255 + ½) truncated, saturating.
#[inline(always)]
pub(crate) fn plain_pixels(simd: Simd, p: &Palette, depth: &[f32; TILE], ranks: &[u32; TILE], out: &mut [u8]) {
    #[cfg(target_arch = "x86_64")]
    if simd.avx2() && !p.red.is_empty() && p.green.len() == p.red.len() && p.blue.len() == p.red.len() {
        // SAFETY: AVX2 is present; the channels have one length (checked just above), to
        // which the ranks are clamped there; `out` holds 32 bytes (the slice index below
        // panics otherwise).
        unsafe { avx2::plain_pixels(p, depth, ranks, &mut out[..4 * TILE]) };
        return;
    }
    let _ = simd;
    for l in 0..TILE {
        let g = p.cue(depth[l]);
        let k = ranks[l] as usize;
        let px = [(p.red[k] * g * 255.0 + 0.5) as u8, (p.green[k] * g * 255.0 + 0.5) as u8, (p.blue[k] * g * 255.0 + 0.5) as u8, 255];
        out[4 * l..4 * l + 4].copy_from_slice(&px);
    }
}

/// Which lanes of a tile row are plain (an opaque fragment, no partial one) and which have
/// anything (either), as bits.
#[inline(always)]
pub(crate) fn row_lanes(simd: Simd, ranks: &[u32; TILE], slots: &[u32; TILE]) -> (u32, u32) {
    #[cfg(target_arch = "x86_64")]
    if simd.avx2() {
        // SAFETY: AVX2 is present; the arrays are eight lanes.
        return unsafe { avx2::row_lanes(ranks, slots) };
    }
    let _ = simd;
    let (mut plain, mut busy) = (0u32, 0u32);
    for l in 0..TILE {
        let (partial, opaque) = (slots[l] != 0, ranks[l] != NO_RANK);
        plain |= ((opaque & !partial) as u32) << l;
        busy |= ((partial | opaque) as u32) << l;
    }
    (plain, busy)
}

/// RGBA8 of the eight pixels of row `py` from column `px0` when they are not all plain,
/// where the lanes can do it: empty pixels (the background), plain ones (as `plain_pixels`,
/// or `shaded_pixels` with `shading`) and those with one partial fragment (composited over
/// the opaque fragment or the background, as the general rule in `resolve` does) or two
/// (grouped by part as that rule does). Returns the lanes left for that rule (three or
/// more partial fragments; every lane with one in the portable form).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn edge_pixels(
    simd: Simd,
    p: &Palette,
    shading: Option<&Shading>,
    depth: &[f32; TILE],
    ranks: &[u32; TILE],
    slots: &[u32; TILE],
    pool: &[Partials],
    bg: [f32; 3],
    bg_px: [u8; 4],
    (px0, py): (usize, usize),
    out: &mut [u8],
) -> u32 {
    let n = p.red.len();
    #[cfg(target_arch = "x86_64")]
    if simd.avx2() && n > 0 && p.green.len() == n && p.blue.len() == n && p.part.len() == n && shading.is_none_or(|s| s.covers(n)) && pool.len() < i32::MAX as usize / std::mem::size_of::<Partials>() {
        // SAFETY: AVX2 is present; every table has the palette's length and the pool's byte
        // offsets fit an i32 (checked just above); there the ranks are clamped to the palette
        // and the slots to the pool; `out` holds 32 bytes (the slice index below panics
        // otherwise).
        return unsafe { avx2::edge_pixels(p, shading, depth, ranks, slots, pool, bg, bg_px, (px0, py), &mut out[..4 * TILE]) };
    }
    let _ = bg;
    let plain = ranks.map(|k| if k == NO_RANK || k as usize >= n { 0 } else { k });
    match shading {
        None => plain_pixels(simd, p, depth, &plain, out),
        Some(sh) => shaded_pixels(simd, p, sh, depth, &plain, px0, py, out),
    }
    let mut rest = 0;
    for l in 0..TILE {
        if slots[l] != 0 {
            rest |= 1 << l;
        } else if ranks[l] == NO_RANK {
            out[4 * l..4 * l + 4].copy_from_slice(&bg_px);
        }
    }
    rest
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{coord_f32, Palette, Partials, Shading, PARTIALS};
    use std::arch::x86_64::*;

    #[inline]
    #[target_feature(enable = "avx2")]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn shaded_pixels(p: &Palette, sh: &Shading, depth: &[f32; 8], ranks: &[u32; 8], px0: usize, py: usize, out: &mut [u8]) {
        // Ranks in the palette (they all are; the clamp keeps the gathers in bounds whatever).
        let k = _mm256_min_epu32(_mm256_loadu_si256(ranks.as_ptr() as *const __m256i), _mm256_set1_epi32(p.red.len() as i32 - 1));
        let first = _mm256_cvtsi256_si32(k);
        let uniform = (_mm256_movemask_epi8(_mm256_cmpeq_epi32(k, _mm256_set1_epi32(first))) == -1).then_some(first as u32 as usize);
        let lit = lit(p, sh, k, uniform, _mm256_loadu_ps(depth.as_ptr()), px0, py);
        store_rgba(out, k, p, lit);
    }

    /// The shaded mode's factor per lane, as the scalar rule: Lambert (`Shading::lambert`) ·
    /// (0.6 + 0.4 cue) for ranks `k` (in the tables) at depths `z`, pixels px0 + lane of row py.
    /// With `uniform` (one rank over the lanes) its terms are broadcast and only its kind of
    /// normal computed; otherwise gathered, every kind computed and chosen per lane.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn lit(p: &Palette, sh: &Shading, k: __m256i, uniform: Option<usize>, z: __m256, px0: usize, py: usize) -> __m256 {
        let gather = |table: &[f32]| match uniform {
            Some(r) => _mm256_set1_ps(table[r]),
            None => _mm256_i32gather_ps::<4>(table.as_ptr(), k),
        };
        let (zero, one) = (_mm256_setzero_ps(), _mm256_set1_ps(1.0));
        let (need_ortho, need_persp) = match uniform {
            Some(r) => (sh.inv_r[r] > 0.0, sh.inv_r[r] <= 0.0 && sh.inv_radius[r] > 0.0),
            None => (true, true),
        };
        let u = _mm256_add_ps(_mm256_set1_ps(coord_f32(px0)), _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)), _mm256_set1_ps(0.5)));
        let v = _mm256_set1_ps(coord_f32(py) + 0.5);
        let inv_r = gather(&sh.inv_r);
        let ortho = if need_ortho {
            let nx = _mm256_mul_ps(_mm256_sub_ps(u, gather(&sh.cx)), inv_r);
            let ny = _mm256_mul_ps(_mm256_sub_ps(v, gather(&sh.cy)), inv_r);
            let s = _mm256_add_ps(_mm256_mul_ps(nx, nx), _mm256_mul_ps(ny, ny));
            let t = _mm256_sqrt_ps(_mm256_max_ps(s, one));
            [_mm256_div_ps(nx, t), _mm256_div_ps(ny, t), _mm256_xor_ps(_mm256_set1_ps(-0.0), _mm256_sqrt_ps(_mm256_sub_ps(one, _mm256_min_ps(s, one))))]
        } else {
            [zero; 3]
        };
        let ir = gather(&sh.inv_radius);
        let persp = if need_persp {
            let [fx, fy, ccx, ccy] = sh.camera;
            let px = _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(z, _mm256_div_ps(_mm256_sub_ps(u, _mm256_set1_ps(ccx)), _mm256_set1_ps(fx))), gather(&sh.centre[0])), ir);
            let py_ = _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(z, _mm256_div_ps(_mm256_sub_ps(v, _mm256_set1_ps(ccy)), _mm256_set1_ps(fy))), gather(&sh.centre[1])), ir);
            let pz = _mm256_mul_ps(_mm256_sub_ps(z, gather(&sh.centre[2])), ir);
            let len = _mm256_max_ps(_mm256_sqrt_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(px, px), _mm256_mul_ps(py_, py_)), _mm256_mul_ps(pz, pz))), _mm256_set1_ps(1e-6));
            [_mm256_div_ps(px, len), _mm256_div_ps(py_, len), _mm256_div_ps(pz, len)]
        } else {
            [zero; 3]
        };
        let is_ortho = _mm256_cmp_ps::<_CMP_GT_OQ>(inv_r, zero);
        let n: [__m256; 3] = std::array::from_fn(|a| _mm256_blendv_ps(persp[a], ortho[a], is_ortho));
        let [lx, ly, lz] = sh.light;
        let dot = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(n[0], _mm256_set1_ps(lx)), _mm256_mul_ps(n[1], _mm256_set1_ps(ly))), _mm256_mul_ps(n[2], _mm256_set1_ps(lz)));
        let round = _mm256_add_ps(_mm256_set1_ps(0.25), _mm256_mul_ps(_mm256_set1_ps(0.75), _mm256_max_ps(dot, zero)));
        let sphere = _mm256_or_ps(is_ortho, _mm256_cmp_ps::<_CMP_GT_OQ>(ir, zero));
        let lambert = _mm256_blendv_ps(gather(&sh.flat), round, sphere);
        let g = cue(p, z);
        _mm256_mul_ps(lambert, _mm256_add_ps(_mm256_set1_ps(0.6), _mm256_mul_ps(_mm256_set1_ps(0.4), g)))
    }

    /// Colour · factor per lane to RGBA8, as `as u8` does: clamp to [0, 255], truncate.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn store_rgba(out: &mut [u8], k: __m256i, p: &Palette, factor: __m256) {
        // One rank over the eight lanes (inside a sphere's image): its colour broadcast, not
        // gathered.
        let first = _mm256_cvtsi256_si32(k);
        let one = p.one_colour || _mm256_movemask_epi8(_mm256_cmpeq_epi32(k, _mm256_set1_epi32(first))) == -1;
        let channel = |table: &[f32]| {
            let c = if one { _mm256_set1_ps(table[first as u32 as usize]) } else { _mm256_i32gather_ps::<4>(table.as_ptr(), k) };
            let v = _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(c, factor), _mm256_set1_ps(255.0)), _mm256_set1_ps(0.5));
            _mm256_cvttps_epi32(_mm256_min_ps(_mm256_max_ps(v, _mm256_setzero_ps()), _mm256_set1_ps(255.0)))
        };
        let (r, g, b) = channels(
            p.grey,
            #[inline(always)]
            |c| channel(p.channel(c)),
        );
        _mm256_storeu_si256(out.as_mut_ptr() as *mut __m256i, rgba(r, g, b));
    }

    /// The red, green and blue lanes from `channel(0, 1, 2)`; where every colour is a grey
    /// (`grey`), the first computed once and copied (the same bytes).
    #[inline(always)]
    fn channels(grey: bool, mut channel: impl FnMut(usize) -> __m256i) -> (__m256i, __m256i, __m256i) {
        if grey {
            let v = channel(0);
            (v, v, v)
        } else {
            (channel(0), channel(1), channel(2))
        }
    }

    /// Eight RGBA8 pixels from their channels (each 0..255 in a lane), alpha 255.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn rgba(r: __m256i, g: __m256i, b: __m256i) -> __m256i {
        _mm256_or_si256(_mm256_or_si256(r, _mm256_slli_epi32::<8>(g)), _mm256_or_si256(_mm256_slli_epi32::<16>(b), _mm256_set1_epi32(0xff00_0000u32 as i32)))
    }

    /// The depth cue of `Palette::cue`, eight lanes.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn cue(p: &Palette, z: __m256) -> __m256 {
        let t = _mm256_mul_ps(_mm256_sub_ps(z, _mm256_set1_ps(p.z_near)), _mm256_set1_ps(p.inv_span));
        let t = _mm256_min_ps(_mm256_max_ps(t, _mm256_setzero_ps()), _mm256_set1_ps(1.0));
        _mm256_add_ps(_mm256_set1_ps(p.near), _mm256_mul_ps(_mm256_set1_ps(p.far - p.near), t))
    }

    /// A colour in 0..1 to its RGBA8 channel, as `as u8` does: clamp to [0, 255], truncate.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn channel_u8(v: __m256) -> __m256i {
        let v = _mm256_add_ps(_mm256_mul_ps(v, _mm256_set1_ps(255.0)), _mm256_set1_ps(0.5));
        _mm256_cvttps_epi32(_mm256_min_ps(_mm256_max_ps(v, _mm256_setzero_ps()), _mm256_set1_ps(255.0)))
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn edge_pixels(
        p: &Palette,
        sh: Option<&Shading>,
        depth: &[f32; 8],
        ranks: &[u32; 8],
        slots: &[u32; 8],
        pool: &[Partials],
        bg: [f32; 3],
        bg_px: [u8; 4],
        (px0, py): (usize, usize),
        out: &mut [u8],
    ) -> u32 {
        let (zero, ones, flip) = (_mm256_setzero_si256(), _mm256_set1_epi32(-1), _mm256_set1_epi32(i32::MIN));
        let k = _mm256_loadu_si256(ranks.as_ptr() as *const __m256i);
        let z = _mm256_loadu_ps(depth.as_ptr());
        // Slots in the pool (they all are; the clamp keeps the gathers in bounds whatever).
        let s = _mm256_min_epu32(_mm256_loadu_si256(slots.as_ptr() as *const __m256i), _mm256_set1_epi32(pool.len() as i32));
        let none = _mm256_cmpeq_epi32(k, ones);
        let has = _mm256_xor_si256(_mm256_cmpeq_epi32(s, zero), ones);
        // Each lane's entry, its first eight fields (the count, the covers, the first two
        // keys: `Partials`' layout) loaded whole and transposed into one vector per field (a
        // gather per field cost more); a lane without one reads zeros, as a masked gather.
        let f = entries(slots, pool);
        let (count, rank_p, ordered_p) = (f[0], f[4], f[5]);
        let mut a = _mm256_castsi256_ps(f[1]);
        let mut single = _mm256_and_si256(has, _mm256_cmpeq_epi32(count, _mm256_set1_epi32(1)));
        // In front of the opaque fragment: its key below the opaque one's (depth bits ordered
        // as `buffer::key`, then the rank; an empty pixel's +∞ and NO_RANK lose to any).
        let bz = _mm256_castps_si256(z);
        let ordered_o = _mm256_xor_si256(bz, _mm256_or_si256(_mm256_srai_epi32::<31>(bz), flip));
        let below = |x: __m256i, y: __m256i| _mm256_cmpgt_epi32(_mm256_xor_si256(y, flip), _mm256_xor_si256(x, flip));
        let in_front = |ordered: __m256i, rank: __m256i| _mm256_or_si256(below(ordered, ordered_o), _mm256_and_si256(_mm256_cmpeq_epi32(ordered, ordered_o), below(rank, k)));
        let last = _mm256_set1_epi32(p.red.len() as i32 - 1);
        // The partial fragments' depths back from their ordered bits (`buffer::key_depth`).
        let depth_of = |o: __m256i| _mm256_castsi256_ps(_mm256_blendv_epi8(_mm256_xor_si256(o, ones), _mm256_andnot_si256(flip, o), _mm256_cmpgt_epi32(zero, o)));
        // Two partial fragments (the second, keys[1], behind the first): as one when the
        // second is behind the opaque fragment, or of the first's part (a group: the larger
        // coverage, the first's colour); else each over what is behind it (`two`).
        let pair = _mm256_and_si256(has, _mm256_cmpeq_epi32(count, _mm256_set1_epi32(2)));
        let mut second = None;
        if _mm256_movemask_epi8(pair) != 0 {
            let (rank_q, ordered_q) = (_mm256_and_si256(pair, f[6]), _mm256_and_si256(pair, f[7]));
            let a_q = _mm256_castsi256_ps(_mm256_and_si256(pair, f[2]));
            let part = |rank: __m256i| _mm256_i32gather_epi32::<4>(p.part.as_ptr() as *const i32, _mm256_min_epu32(rank, last));
            let q_in_front = _mm256_and_si256(pair, in_front(ordered_q, rank_q));
            let same = _mm256_cmpeq_epi32(part(rank_p), part(rank_q));
            a = _mm256_blendv_ps(a, _mm256_max_ps(a, a_q), _mm256_castsi256_ps(_mm256_and_si256(q_in_front, same)));
            single = _mm256_or_si256(single, pair);
            let two = _mm256_andnot_si256(same, q_in_front);
            if _mm256_movemask_epi8(two) != 0 {
                let kq = _mm256_min_epu32(_mm256_and_si256(two, rank_q), last);
                second = Some((two, kq, a_q, _mm256_blendv_ps(z, depth_of(ordered_q), _mm256_castsi256_ps(two))));
            }
        }
        let front = _mm256_and_si256(single, in_front(ordered_p, rank_p));
        let z_p = depth_of(ordered_p);

        // Ranks in the palette (they all are; the clamp keeps the gathers in bounds whatever).
        let (k0, kp) = (_mm256_min_epu32(_mm256_andnot_si256(none, k), last), _mm256_min_epu32(_mm256_and_si256(front, rank_p), last));
        // The colour factors under and over: the cue, or the shaded mode's.
        let factor = |k: __m256i, z: __m256| match sh {
            None => cue(p, z),
            Some(sh) => lit(p, sh, k, None, z, px0, py),
        };
        let (g, g_p) = (factor(k0, z), factor(kp, z_p));
        let g_q = second.map(|(two, kq, a_q, z_q)| (two, kq, a_q, factor(kq, z_q)));
        let t = _mm256_sub_ps(_mm256_set1_ps(1.0), a);
        let front_ps = _mm256_castsi256_ps(front);
        let colour = |table: &[f32], k: __m256i| if p.one_colour { _mm256_set1_ps(table[0]) } else { _mm256_i32gather_ps::<4>(table.as_ptr(), k) };
        let channel = |table: &[f32], bg: f32| {
            let under = _mm256_blendv_ps(_mm256_mul_ps(colour(table, k0), g), _mm256_set1_ps(bg), _mm256_castsi256_ps(none));
            let over = _mm256_mul_ps(colour(table, kp), g_p);
            let mut c = _mm256_add_ps(_mm256_mul_ps(a, over), _mm256_mul_ps(t, under));
            if let Some((two, kq, a_q, g_q)) = g_q {
                // The general rule's order: acc = a·over + (t·a_q)·over_q, then + t(1 − a_q)·under.
                let over_q = _mm256_mul_ps(colour(table, kq), g_q);
                let acc = _mm256_add_ps(_mm256_mul_ps(a, over), _mm256_mul_ps(_mm256_mul_ps(t, a_q), over_q));
                let both = _mm256_add_ps(acc, _mm256_mul_ps(_mm256_mul_ps(t, _mm256_sub_ps(_mm256_set1_ps(1.0), a_q)), under));
                c = _mm256_blendv_ps(c, both, _mm256_castsi256_ps(two));
            }
            channel_u8(_mm256_blendv_ps(under, c, front_ps))
        };
        let grey = p.grey && bg[0].to_bits() == bg[1].to_bits() && bg[1].to_bits() == bg[2].to_bits();
        let (r, g, b) = channels(
            grey,
            #[inline(always)]
            |c| channel(p.channel(c), bg[c]),
        );
        let px = rgba(r, g, b);
        let empty = _mm256_andnot_si256(has, none);
        let px = _mm256_blendv_epi8(px, _mm256_set1_epi32(i32::from_ne_bytes(bg_px)), empty);
        _mm256_storeu_si256(out.as_mut_ptr() as *mut __m256i, px);
        _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_andnot_si256(single, has))) as u32
    }

    /// Zeros where a lane has no entry (as many bytes as `entries` loads).
    static NO_ENTRY: Partials = Partials { count: 0, cover: [0.0; PARTIALS], keys: [0; PARTIALS] };

    /// The first eight 32-bit fields of the entries of slots `slots` (1-based, 0 for none:
    /// zeros; clamped to the pool, as `edge_pixels` clamps them for its lanes' `has`), field
    /// j of lane l in lane l of vector j.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn entries(slots: &[u32; 8], pool: &[Partials]) -> [__m256i; 8] {
        const {
            use std::mem::{offset_of, size_of};
            assert!(offset_of!(Partials, count) == 0 && offset_of!(Partials, cover) == 4 && offset_of!(Partials, keys) == 16);
            assert!(PARTIALS >= 2 && size_of::<Partials>() >= 32);
        };
        let row = |l: usize| {
            let e = pool.get((slots[l] as usize).min(pool.len()).wrapping_sub(1)).unwrap_or(&NO_ENTRY);
            _mm256_loadu_si256(e as *const Partials as *const __m256i)
        };
        let (r0, r1, r2, r3, r4, r5, r6, r7) = (row(0), row(1), row(2), row(3), row(4), row(5), row(6), row(7));
        // The 8 × 8 transpose: pairs of lanes, then fours, then the halves.
        let (t0, t1) = (_mm256_unpacklo_epi32(r0, r1), _mm256_unpackhi_epi32(r0, r1));
        let (t2, t3) = (_mm256_unpacklo_epi32(r2, r3), _mm256_unpackhi_epi32(r2, r3));
        let (t4, t5) = (_mm256_unpacklo_epi32(r4, r5), _mm256_unpackhi_epi32(r4, r5));
        let (t6, t7) = (_mm256_unpacklo_epi32(r6, r7), _mm256_unpackhi_epi32(r6, r7));
        let (u0, u1) = (_mm256_unpacklo_epi64(t0, t2), _mm256_unpackhi_epi64(t0, t2));
        let (u2, u3) = (_mm256_unpacklo_epi64(t1, t3), _mm256_unpackhi_epi64(t1, t3));
        let (u4, u5) = (_mm256_unpacklo_epi64(t4, t6), _mm256_unpackhi_epi64(t4, t6));
        let (u6, u7) = (_mm256_unpacklo_epi64(t5, t7), _mm256_unpackhi_epi64(t5, t7));
        let lo = |a, b| _mm256_permute2x128_si256::<0x20>(a, b);
        let hi = |a, b| _mm256_permute2x128_si256::<0x31>(a, b);
        [lo(u0, u4), lo(u1, u5), lo(u2, u6), lo(u3, u7), hi(u0, u4), hi(u1, u5), hi(u2, u6), hi(u3, u7)]
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn plain_pixels(p: &Palette, depth: &[f32; 8], ranks: &[u32; 8], out: &mut [u8]) {
        let g = cue(p, _mm256_loadu_ps(depth.as_ptr()));
        // Ranks in the palette (they all are; the clamp keeps the gathers in bounds whatever).
        let k = _mm256_min_epu32(_mm256_loadu_si256(ranks.as_ptr() as *const __m256i), _mm256_set1_epi32(p.red.len() as i32 - 1));
        store_rgba(out, k, p, g);
    }

    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn row_lanes(ranks: &[u32; 8], slots: &[u32; 8]) -> (u32, u32) {
        let zero = _mm256_setzero_si256();
        let none = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_loadu_si256(ranks.as_ptr() as *const __m256i), _mm256_set1_epi32(-1)))) as u32;
        let free = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_loadu_si256(slots.as_ptr() as *const __m256i), zero))) as u32;
        (!none & free & 0xff, !(none & free) & 0xff)
    }
}
