//! Line drawings (the seed's circles, polygon edges, the outline): one-pixel anti-aliased
//! lines, intensity by depth; where lines cross, the brightest wins (ties: the lower rank), so
//! drawing order never matters.

use super::ellipse::SphereImage;
use glam::DVec2;

#[derive(Default)]
pub(crate) struct LineBuffer {
    pub width: usize,
    pub height: usize,
    /// Per pixel: intensity (0..1) and the rank of the line that set it.
    pub best: Vec<(f32, u32)>,
}

impl LineBuffer {
    pub fn reset(&mut self, width: usize, height: usize) {
        self.width = width;
        self.height = height;
        self.best.clear();
        self.best.resize(width * height, (0.0, u32::MAX));
    }

    #[inline]
    fn put(&mut self, i: usize, level: f32, rank: u32) {
        let cell = &mut self.best[i];
        if level > cell.0 || (level == cell.0 && level > 0.0 && rank < cell.1) {
            *cell = (level, rank);
        }
    }

    /// A sphere's whole outline (the circles mode).
    pub fn ring(&mut self, img: &SphereImage, level: f64, rank: u32) {
        let Some((x0, x1, y0, y1)) = img.pixel_box(self.width, self.height) else { return };
        // Grow the box by the line's half width.
        let (x0, y0) = (x0.saturating_sub(1), y0.saturating_sub(1));
        let (x1, y1) = ((x1 + 1).min(self.width), (y1 + 1).min(self.height));
        for py in y0..y1 {
            let v = py as f64 + 0.5;
            // Skip the inside of the row: pixels more than a pixel inside both neighbours' chords.
            let inner = match (img.chord(v - 1.0), img.chord(v + 1.0)) {
                (Some(a), Some(b)) => Some((a.0.max(b.0) + 1.5, a.1.min(b.1) - 1.5)),
                _ => None,
            };
            for px in x0..x1 {
                let u = px as f64 + 0.5;
                if let Some((l, r)) = inner {
                    if u > l && u < r {
                        continue;
                    }
                }
                let a = (1.0 - img.outline_distance(u, v).abs()).clamp(0.0, 1.0) * level;
                if a > 0.0 {
                    self.put(py * self.width + px, a as f32, rank);
                }
            }
        }
    }

    /// A straight segment, one pixel wide, anti-aliased by distance to the pixel centre.
    pub fn segment(&mut self, p: DVec2, q: DVec2, level: f64, rank: u32) {
        if !(p.is_finite() && q.is_finite()) {
            return;
        }
        let (w, h) = (self.width as f64, self.height as f64);
        let x0 = (p.x.min(q.x) - 1.0).floor().clamp(0.0, w) as usize;
        let x1 = (p.x.max(q.x) + 2.0).floor().clamp(0.0, w) as usize;
        let y0 = (p.y.min(q.y) - 1.0).floor().clamp(0.0, h) as usize;
        let y1 = (p.y.max(q.y) + 2.0).floor().clamp(0.0, h) as usize;
        let d = q - p;
        let len2 = d.length_squared();
        for py in y0..y1 {
            for px in x0..x1 {
                let c = DVec2::new(px as f64 + 0.5, py as f64 + 0.5);
                let t = if len2 > 0.0 { ((c - p).dot(d) / len2).clamp(0.0, 1.0) } else { 0.0 };
                let dist = (c - (p + d * t)).length();
                let a = (1.0 - dist).clamp(0.0, 1.0) * level;
                if a > 0.0 {
                    self.put(py * self.width + px, a as f32, rank);
                }
            }
        }
    }

    /// Colours the lines over the background; `color(rank)` is the line colour.
    pub fn resolve(&self, background: [f64; 3], color: impl Fn(u32) -> [f64; 3], out: &mut [u8]) {
        for (px, &(a, rank)) in out.chunks_exact_mut(4).zip(&self.best) {
            if rank == u32::MAX {
                continue;
            }
            let (c, a) = (color(rank), a as f64);
            for k in 0..3 {
                px[k] = super::to_u8(background[k] + (c[k] - background[k]) * a);
            }
        }
    }
}
