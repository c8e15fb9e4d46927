//! The depth buffer shared by every solid mode. Each pixel keeps the key of its nearest fully
//! covering fragment (the z-buffer) and up to `PARTIALS` nearest partially covering ones
//! (anti-aliased edges), kept sorted. A key packs the depth (as order-preserving bits of an
//! f32) above the item's geometric rank, so one integer comparison orders by depth and breaks
//! ties the same way whatever order the items were drawn in. Only rows' touched ranges are
//! cleared between frames. A pixel with more partial fragments than slots (many small
//! spheres: toes, fingers far away) keeps the extra ones in an overflow list, so none is lost
//! and the result still does not depend on drawing order.

pub(crate) const PARTIALS: usize = 3;
pub(crate) const EMPTY: u64 = u64::MAX;

#[inline]
pub(crate) fn key(depth: f32, rank: u32) -> u64 {
    // Negative floats: all bits flipped; positive: the sign bit set (branch-free).
    let b = depth.to_bits();
    let ordered = b ^ (((b as i32) >> 31) as u32 | 0x8000_0000);
    ((ordered as u64) << 32) | rank as u64
}

#[inline]
pub(crate) fn key_depth(key: u64) -> f32 {
    let o = (key >> 32) as u32;
    f32::from_bits(if o & 0x8000_0000 != 0 { o & 0x7fff_ffff } else { !o })
}

#[inline]
pub(crate) fn key_rank(key: u64) -> u32 {
    key as u32
}

#[derive(Default)]
pub(crate) struct Fragments {
    pub width: usize,
    pub height: usize,
    pub opaque: Vec<u64>,
    pub count: Vec<u8>,
    pub partial: Vec<[(u64, f32); PARTIALS]>,
    /// Partial fragments beyond the slots: (pixel, key, coverage).
    pub overflow: Vec<(u32, u64, f32)>,
    /// Per row, the touched column range [lo, hi).
    pub rows: Vec<(u32, u32)>,
}

impl Fragments {
    pub fn reset(&mut self, width: usize, height: usize) {
        if self.width != width || self.height != height {
            *self = Fragments {
                width,
                height,
                opaque: vec![EMPTY; width * height],
                count: vec![0; width * height],
                partial: vec![[(EMPTY, 0.0); PARTIALS]; width * height],
                overflow: Vec::new(),
                rows: vec![(u32::MAX, 0); height],
            };
            return;
        }
        self.overflow.clear();
        for (y, r) in self.rows.iter_mut().enumerate() {
            if r.0 < r.1 {
                let (a, b) = (y * width + r.0 as usize, y * width + r.1 as usize);
                self.opaque[a..b].fill(EMPTY);
                self.count[a..b].fill(0);
            }
            *r = (u32::MAX, 0);
        }
    }

    #[inline]
    pub fn touch(&mut self, y: usize, x0: usize, x1: usize) {
        let r = &mut self.rows[y];
        r.0 = r.0.min(x0 as u32);
        r.1 = r.1.max(x1 as u32);
    }

    /// A partially covering fragment at pixel index `i`. `count` > PARTIALS marks a pixel
    /// with overflow entries.
    #[inline]
    pub fn partial(&mut self, i: usize, key: u64, coverage: f32) {
        if key >= self.opaque[i] {
            return;
        }
        let n = self.count[i] as usize;
        let slots = &mut self.partial[i];
        let kept = n.min(PARTIALS);
        let at = slots[..kept].iter().position(|s| key < s.0).unwrap_or(kept);
        let evicted = if at == PARTIALS {
            Some((key, coverage))
        } else {
            let last = (kept == PARTIALS).then(|| slots[PARTIALS - 1]);
            slots.copy_within(at..kept.min(PARTIALS - 1), at + 1);
            slots[at] = (key, coverage);
            last
        };
        if let Some((k, c)) = evicted {
            self.overflow.push((i as u32, k, c));
        }
        self.count[i] = (n + 1).min(255) as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_order_by_depth_then_rank() {
        let depths = [-3.5f32, -0.0, 0.0, 1e-30, 0.25, 2.0, 1e30];
        for w in depths.windows(2) {
            assert!(key(w[0], 7) <= key(w[1], 0) || w[0] == w[1]);
            assert_eq!(key_depth(key(w[0], 3)), w[0]);
        }
        assert!(key(1.0, 2) < key(1.0, 3));
        assert_eq!(key_rank(key(1.0, 9)), 9);
    }

    #[test]
    fn partials_keep_the_nearest_in_order() {
        let mut f = Fragments::default();
        f.reset(1, 1);
        for (d, c) in [(5.0, 0.1), (1.0, 0.2), (3.0, 0.3), (0.5, 0.4), (9.0, 0.5)] {
            f.partial(0, key(d, 0), c);
        }
        let got: Vec<f32> = f.partial[0].iter().map(|s| key_depth(s.0)).collect();
        assert_eq!(got, vec![0.5, 1.0, 3.0]);
        let mut rest: Vec<f32> = f.overflow.iter().map(|o| key_depth(o.1)).collect();
        rest.sort_by(f32::total_cmp);
        assert_eq!(rest, vec![5.0, 9.0]);
        assert_eq!(f.count[0], 5);
        f.opaque[0] = key(0.7, 0);
        f.partial(0, key(0.8, 0), 1.0);
        assert_eq!(f.count[0], 5, "behind the opaque fragment: dropped");
    }
}
