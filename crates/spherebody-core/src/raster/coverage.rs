//! Exact area of a disk inside an axis-aligned rectangle (anti-aliasing by coverage, as the
//! seed's Fig. 3: "the pixel area covered at each disk boundary"), in closed form from the
//! primitive of √(R² − u²) — no supersampling, no `clamp(r − d + 0.5)` shortcut.

use super::buffer::coord;
use super::lanes::Simd;

/// arcsin on [−1, 1], correct to about 1.2e-15: a polynomial on |t| ≤ ½ and the half-angle
/// identity asin t = π/2 − 2 asin √((1 − t)/2) above. Written out (not libm) so that every
/// machine draws the same bytes, and without a branch (both arguments are formed and one
/// polynomial evaluated), so that loops over many values vectorise. Its products and sums
/// are fused (`mul_add`, correctly rounded on every machine, so the AVX2 + FMA build and the
/// portable one agree bit for bit).
#[inline(always)]
pub fn asin(t: f64) -> f64 {
    let a = t.abs().min(1.0);
    // Four interleaved Horner chains in x⁸ (Estrin's split) keep the latency short.
    let small = |x: f64| {
        let y = x * x;
        let y2 = y * y;
        let y4 = y2 * y2;
        let c = &ASIN_POLY;
        // The chains start at their last coefficients (as 0 · x⁸ + c would, exactly).
        let top = ASIN_POLY.len() - 4;
        let mut acc = [c[top], c[top + 1], c[top + 2], c[top + 3]];
        for k in (0..top / 4).rev() {
            for (j, v) in acc.iter_mut().enumerate() {
                *v = v.mul_add(y4, c[4 * k + j]);
            }
        }
        x * y2.mul_add(y.mul_add(acc[3], acc[2]), y.mul_add(acc[1], acc[0]))
    };
    let high = a > 0.5;
    let p = small(select(high, ((1.0 - a) * 0.5).sqrt(), a));
    select(high, (-2.0f64).mul_add(p, std::f64::consts::FRAC_PI_2), p).copysign(t)
}

/// asin x / x as a polynomial in y = x² on x ≤ ½, 1 + y · g(y): g of degree 10 is the
/// least-squares fit to (asin √y / √y − 1) / y at 400 Chebyshev nodes of [0, ¼] (numpy
/// `chebfit`, then to powers of y). With the half-angle step, `asin` is then within 1.2e-15
/// of the library's over [−1, 1] (the test allows 4e-15); the Taylor series needs 24 terms
/// for about as much (4.4e-16), so this halves the arithmetic of the coverage tables and of
/// the ellipse's arcs.
const ASIN_POLY: [f64; 12] = [
    1.0,
    0.16666666666666033,
    0.07499999999863305,
    0.04464285750967826,
    0.030381918954508282,
    0.02237299832343572,
    0.017337140012668166,
    0.014142737322791487,
    0.010274492176471611,
    0.015508915705220488,
    -0.006959290239743624,
    0.027991634722644997,
];

/// ∫ √(R² − u²) du from −R to `a` (clamped to [−R, R]).
#[inline(always)]
pub fn half_disk(a: f64, r: f64) -> f64 {
    primitive(a, r, 1.0 / r)
}

/// `half_disk` given `ir` = 1 / r: ½ (a √(r² − a²) + r² asin(a / r)) + ¼ π r² with a / r as
/// a · ir and √(r² − a²) as r √(1 − (a / r)²), so that a loop over many values (the coverage
/// tables) divides nothing (division and square root share one unit, which bounds it).
#[inline(always)]
fn primitive(x: f64, r: f64, ir: f64) -> f64 {
    let t = (x * ir).max(-1.0).min(1.0);
    let s = r * (-t).mul_add(t, 1.0).max(0.0).sqrt();
    0.5f64.mul_add(x.max(-r).min(r).mul_add(s, r * r * asin(t)), 0.25 * std::f64::consts::PI * r * r)
}

/// ∫ √(R² − u²) du over [a, b] ∩ [−R, R].
fn strip(a: f64, b: f64, r: f64) -> f64 {
    if b <= a {
        0.0
    } else {
        half_disk(b, r) - half_disk(a, r)
    }
}

/// Area of {u ≤ x, v ≤ y} inside the disk of radius `r` at the origin.
fn corner(x: f64, y: f64, r: f64) -> f64 {
    if x <= -r || y <= -r {
        return 0.0;
    }
    let x = x.min(r);
    if y >= r {
        return 2.0 * strip(-r, x, r);
    }
    // The disk's vertical chord at u spans [−s(u), s(u)]; below y it contributes
    // clamp(y, −s, s) + s. |u| < w is where s(u) > |y|.
    let w = (r * r - y * y).sqrt();
    let sign = if y >= 0.0 { 1.0 } else { -1.0 };
    let mut area = strip(-r, x, r);
    area += sign * strip(-r, x.min(-w), r);
    if x > -w {
        area += y * (x.min(w) + w);
    }
    if x > w {
        area += sign * strip(w, x, r);
    }
    area
}

/// Area of the rectangle [x0, x1] × [y0, y1] covered by the disk at (cx, cy) of radius r.
pub fn disk_rect_area(cx: f64, cy: f64, r: f64, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    let (x0, x1, y0, y1) = (x0 - cx, x1 - cx, y0 - cy, y1 - cy);
    let a = corner(x1, y1, r) - corner(x0, y1, r) - corner(x1, y0, r) + corner(x0, y0, r);
    a.max(0.0)
}

/// Exact pixel coverage of one circle, with the primitive G(x) = ∫₋ᵣˣ √(r² − u²) du
/// evaluated once per pixel column boundary and once per row boundary of the circle's box
/// (in plain loops without branches, which vectorise), so that each pixel costs four corner
/// terms of plain arithmetic (the same closed form as `disk_rect_area`).
#[derive(Default)]
pub(crate) struct CircleCoverage {
    r: f64,
    half_area: f64,
    x0: usize,
    y0: usize,
    /// Where the rows' values begin in `arg` and `g` (the columns' count, padded).
    nx: usize,
    /// At column boundaries x0, x0 + 1, …: x − cx, then (from `nx`) at row boundaries y0,
    /// y0 + 1, …: w = √(r² − y²). Each part runs on past the box to whole groups of four, so
    /// that the loops over them have no scalar remainder.
    arg: Vec<f64>,
    /// G of each argument.
    g: Vec<f64>,
    /// At row boundaries: y − cy.
    row_y: Vec<f64>,
}

impl CircleCoverage {
    /// Prepares the pixel squares [x0, x1) × [y0, y1) for the circle at (cx, cy), radius r.
    ///
    /// Each value of G costs two square roots and no division (they share one unit, which
    /// bounds these loops): at a column boundary `primitive`, and at a row boundary, where
    /// the argument is w = √(r² − y²), √(r² − w²) = |y| and asin(w / r) = π/2 − asin(|y| / r).
    #[inline(always)]
    pub fn prepare(&mut self, cx: f64, cy: f64, r: f64, (x0, x1, y0, y1): (usize, usize, usize, usize)) {
        (self.r, self.x0, self.y0) = (r, x0, y0);
        self.half_area = 0.5 * std::f64::consts::PI * r * r;
        let (quarter, ir, rr) = (0.25 * std::f64::consts::PI * r * r, 1.0 / r, r * r);
        let (nx, ny) = ((x1 - x0 + 1).next_multiple_of(4), (y1 - y0 + 1).next_multiple_of(4));
        self.nx = nx;
        self.row_y.resize(ny, 0.0);
        self.arg.resize(nx + ny, 0.0);
        self.g.resize(nx + ny, 0.0);
        for (k, y) in self.row_y.iter_mut().enumerate() {
            *y = coord(y0 + k) - cy;
        }
        let (cols, rows) = self.arg.split_at_mut(nx);
        let (g_cols, g_rows) = self.g.split_at_mut(nx);
        for (k, x) in cols.iter_mut().enumerate() {
            *x = coord(x0 + k) - cx;
        }
        for (g, &x) in g_cols.iter_mut().zip(cols.iter()) {
            *g = primitive(x, r, ir);
        }
        for ((g, w), &y) in g_rows.iter_mut().zip(rows.iter_mut()).zip(&self.row_y) {
            *w = (-y).mul_add(y, rr).max(0.0).sqrt();
            let ay = y.abs().min(r);
            *g = 0.5f64.mul_add(w.mul_add(ay, rr * (std::f64::consts::FRAC_PI_2 - asin(ay * ir))), quarter);
        }
    }

    #[inline(always)]
    fn corner(&self, i: usize, j: usize) -> f64 {
        let (x, gx, y, w, gw) = (self.arg[i], self.g[i], self.row_y[j], self.arg[self.nx + j], self.g[self.nx + j]);
        // No special cases: beyond the disk w = 0 and G is clamped, which gives the same
        // values; every choice is a select (no data-dependent branch).
        let gmw = self.half_area - gw; // G(−w)
        let inner = select(x > -w, y * (x.min(w) + w) + select(x < w, gx, gw) - gmw, 0.0);
        let above = 2.0 * select(x < -w, gx, gmw) + inner + select(x > w, 2.0 * (gx - gw), 0.0);
        select(y >= 0.0, above, inner)
    }

    /// Covered area of pixel (px, py), which must lie in the prepared box.
    #[inline(always)]
    pub(crate) fn pixel(&self, simd: Simd, px: usize, py: usize) -> f64 {
        let (i, j) = (px - self.x0, py - self.y0);
        #[cfg(target_arch = "x86_64")]
        if simd.avx2() {
            let (x, gx) = (&self.arg[i..i + 2], &self.g[i..i + 2]);
            let (w, gw) = (&self.arg[self.nx + j..self.nx + j + 2], &self.g[self.nx + j..self.nx + j + 2]);
            let y = &self.row_y[j..j + 2];
            // SAFETY: the CPU has AVX2 (`Simd::detect`); each slice holds two values.
            return unsafe { avx2::pixel(x, gx, y, w, gw, self.half_area) };
        }
        let _ = simd;
        (self.corner(i + 1, j + 1) - self.corner(i, j + 1) - self.corner(i + 1, j) + self.corner(i, j)).clamp(0.0, 1.0)
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    /// `CircleCoverage::pixel` with its four corners side by side, operation for operation:
    /// lanes (i + 1, j + 1), (i, j + 1), (i + 1, j), (i, j) of the columns' [x, gx] and the
    /// rows' [y, w, gw] at i, i + 1 and j, j + 1.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn pixel(x: &[f64], gx: &[f64], y: &[f64], w: &[f64], gw: &[f64], half_area: f64) -> f64 {
        let cols = |v: &[f64]| _mm256_permute4x64_pd::<0b0001_0001>(_mm256_castpd128_pd256(_mm_loadu_pd(v.as_ptr())));
        let rows = |v: &[f64]| _mm256_permute4x64_pd::<0b0000_0101>(_mm256_castpd128_pd256(_mm_loadu_pd(v.as_ptr())));
        let (x, gx, y, w, gw) = (cols(x), cols(gx), rows(y), rows(w), rows(gw));
        let select = |c: __m256d, a: __m256d, b: __m256d| _mm256_blendv_pd(b, a, c);
        let (zero, two) = (_mm256_setzero_pd(), _mm256_set1_pd(2.0));
        let minus_w = _mm256_sub_pd(zero, w);
        let gmw = _mm256_sub_pd(_mm256_set1_pd(half_area), gw);
        let span = _mm256_mul_pd(y, _mm256_add_pd(_mm256_min_pd(x, w), w));
        let inner = _mm256_sub_pd(_mm256_add_pd(span, select(_mm256_cmp_pd::<_CMP_LT_OQ>(x, w), gx, gw)), gmw);
        let inner = select(_mm256_cmp_pd::<_CMP_GT_OQ>(x, minus_w), inner, zero);
        let left = _mm256_mul_pd(two, select(_mm256_cmp_pd::<_CMP_LT_OQ>(x, minus_w), gx, gmw));
        let right = select(_mm256_cmp_pd::<_CMP_GT_OQ>(x, w), _mm256_mul_pd(two, _mm256_sub_pd(gx, gw)), zero);
        let c = select(_mm256_cmp_pd::<_CMP_GE_OQ>(y, zero), _mm256_add_pd(_mm256_add_pd(left, inner), right), inner);
        // ((c₀ − c₁) − c₂) + c₃ in registers, in the portable form's order.
        let (lo, hi) = (_mm256_castpd256_pd128(c), _mm256_extractf128_pd::<1>(c));
        let d = _mm_sub_sd(_mm_sub_sd(lo, _mm_unpackhi_pd(lo, lo)), hi);
        _mm_cvtsd_f64(_mm_add_sd(d, _mm_unpackhi_pd(hi, hi))).clamp(0.0, 1.0)
    }
}

/// `if c { a } else { b }` with both sides computed (so that it compiles to a blend).
#[inline(always)]
pub(crate) fn select(c: bool, a: f64, b: f64) -> f64 {
    f64::from_bits((a.to_bits() & (c as u64).wrapping_neg()) | (b.to_bits() & (!c as u64).wrapping_neg()))
}

/// Area of the unit disk inside a convex quadrilateral given counter-clockwise (x right, y
/// up; a pixel square mapped by an orientation-preserving affine map). The boundary of the
/// intersection alternates pieces of the quadrilateral's edges (inside the disk) and arcs of
/// the circle (each from where the boundary leaves the disk to where it comes back), so the
/// area is the shoelace area of the clipped polygon, with each exit–entry pair joined by its
/// chord, plus the circular segment between each chord and its arc, ½(θ − sin θ). One
/// arcsine per arc, no angle function otherwise.
#[inline(always)]
pub fn disk_quad_area(q: &[glam::DVec2; 4]) -> f64 {
    use glam::DVec2;
    let inside = q.map(|p| p.length_squared() <= 1.0);
    // The clipped boundary, and its crossings in order: (point, leaving the disk).
    let (mut pts, mut n) = ([DVec2::ZERO; 12], 0);
    let (mut events, mut m) = ([(DVec2::ZERO, false); 8], 0);
    for k in 0..4 {
        let (p, nxt) = (q[k], q[(k + 1) % 4]);
        if inside[k] {
            pts[n] = p;
            n += 1;
        }
        let d = nxt - p;
        let (a, b, c) = (d.length_squared(), p.dot(d), p.length_squared() - 1.0);
        let disc = b * b - a * c;
        if a <= 0.0 || disc <= 0.0 {
            continue;
        }
        let root = disc.sqrt();
        let (t_in, t_out) = ((-b - root) / a, (-b + root) / a);
        let mut cross = |t: f64, leaving: bool| {
            let x = p + d * t.clamp(0.0, 1.0);
            pts[n] = x;
            n += 1;
            events[m] = (x, leaving);
            m += 1;
        };
        match (inside[k], inside[(k + 1) % 4]) {
            (true, false) => cross(t_out, true),
            (false, true) => cross(t_in, false),
            (false, false) if t_in > 0.0 && t_out < 1.0 => {
                cross(t_in, false);
                cross(t_out, true);
            }
            _ => {}
        }
    }
    if m == 0 {
        if inside[0] {
            return shoelace(&q[..]);
        }
        // Wholly outside, or the disk wholly inside the quadrilateral.
        let around = (0..4).all(|k| (q[(k + 1) % 4] - q[k]).perp_dot(-q[k]) >= 0.0);
        return if around { std::f64::consts::PI } else { 0.0 };
    }
    let mut area = shoelace(&pts[..n]);
    for i in 0..m {
        let (e, leaving) = events[i];
        let (f, entering) = (events[(i + 1) % m].0, !events[(i + 1) % m].1);
        if leaving && entering {
            let sin = e.perp_dot(f);
            let minor = 2.0 * asin((0.5 * (f - e).length()).min(1.0));
            let theta = if sin >= 0.0 { minor } else { 2.0 * std::f64::consts::PI - minor };
            area += 0.5 * (theta - sin);
        }
    }
    area.max(0.0)
}

/// Signed area of a polygon (positive counter-clockwise), about its first vertex.
fn shoelace(p: &[glam::DVec2]) -> f64 {
    let Some(&o) = p.first() else { return 0.0 };
    0.5 * p.windows(2).skip(1).map(|w| (w[0] - o).perp_dot(w[1] - o)).sum::<f64>()
}

/// Area of a polygon (any simple polygon, concave too) inside the square [x, x+1] × [y, y+1]:
/// the polygon clipped by each side of the square in turn (Sutherland–Hodgman; a convex clip
/// window works for any subject), then the shoelace formula. `scratch` holds two buffers.
pub fn polygon_pixel_area(poly: &[glam::DVec2], x: f64, y: f64, scratch: &mut (Vec<glam::DVec2>, Vec<glam::DVec2>)) -> f64 {
    let (a, b) = scratch;
    a.clear();
    a.extend_from_slice(poly);
    let sides: [(usize, f64, bool); 4] = [(0, x, true), (0, x + 1.0, false), (1, y, true), (1, y + 1.0, false)];
    for (axis, bound, keep_above) in sides {
        b.clear();
        let inside = |p: &glam::DVec2| if keep_above { p[axis] >= bound } else { p[axis] <= bound };
        for i in 0..a.len() {
            let (p, q) = (a[i], a[(i + 1) % a.len()]);
            let (ip, iq) = (inside(&p), inside(&q));
            if ip {
                b.push(p);
            }
            if ip != iq {
                let t = (bound - p[axis]) / (q[axis] - p[axis]);
                b.push(p + (q - p) * t);
            }
        }
        std::mem::swap(a, b);
        if a.is_empty() {
            return 0.0;
        }
    }
    let n = a.len();
    (0.5 * (0..n).map(|i| a[i].perp_dot(a[(i + 1) % n])).sum::<f64>()).abs().min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed area of the unit disk ∩ triangle (0, p, q): with `disk_polygon_area`, the
    /// independent reference that `disk_quad_area` is tested against.
    fn disk_triangle(p: glam::DVec2, q: glam::DVec2) -> f64 {
        let d = q - p;
        let (a, b, c) = (d.length_squared(), p.dot(d), p.length_squared() - 1.0);
        let mut ts = [0.0, 1.0, 1.0, 1.0];
        let mut n = 1;
        let disc = b * b - a * c;
        if a > 0.0 && disc > 0.0 {
            let root = disc.sqrt();
            for t in [(-b - root) / a, (-b + root) / a] {
                if t > 0.0 && t < 1.0 {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
        ts[n] = 1.0;
        let mut area = 0.0;
        for k in 0..n {
            let (s, e) = (p + d * ts[k], p + d * ts[k + 1]);
            let mid = p + d * (0.5 * (ts[k] + ts[k + 1]));
            let cross = s.perp_dot(e);
            area += if mid.length_squared() <= 1.0 { 0.5 * cross } else { 0.5 * cross.atan2(s.dot(e)) };
        }
        area
    }

    /// Area of the unit disk inside a convex polygon (either orientation).
    fn disk_polygon_area(poly: &[glam::DVec2]) -> f64 {
        let n = poly.len();
        (0..n).map(|i| disk_triangle(poly[i], poly[(i + 1) % n])).sum::<f64>().abs()
    }

    fn numeric(cx: f64, cy: f64, r: f64, x0: f64, y0: f64, n: usize) -> f64 {
        let mut hits = 0usize;
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (x0 + (i as f64 + 0.5) / n as f64, y0 + (j as f64 + 0.5) / n as f64);
                if (x - cx).powi(2) + (y - cy).powi(2) <= r * r {
                    hits += 1;
                }
            }
        }
        hits as f64 / (n * n) as f64
    }

    #[test]
    fn matches_numerical_integration_pixel_by_pixel() {
        for (cx, cy, r) in [(3.3, 2.7, 2.1), (0.5, 0.5, 0.3), (10.2, -4.9, 7.77), (1.0, 1.0, 0.05)] {
            for px in -12..14 {
                for py in -14..12 {
                    let (x0, y0) = (px as f64, py as f64);
                    let exact = disk_rect_area(cx, cy, r, x0, x0 + 1.0, y0, y0 + 1.0);
                    let approx = numeric(cx, cy, r, x0, y0, 400);
                    assert!((exact - approx).abs() < 2e-3, "disk ({cx}, {cy}, {r}) pixel ({px}, {py}): {exact} vs {approx}");
                }
            }
        }
    }

    #[test]
    fn pixels_sum_to_the_disk_area() {
        for (cx, cy, r) in [(3.3, 2.7, 2.1), (0.51, 0.49, 0.3), (20.25, 20.75, 11.3)] {
            let mut total = 0.0;
            for px in -40..60 {
                for py in -40..60 {
                    total += disk_rect_area(cx, cy, r, px as f64, px as f64 + 1.0, py as f64, py as f64 + 1.0);
                }
            }
            assert!((total - std::f64::consts::PI * r * r).abs() < 1e-9, "{total}");
        }
    }

    #[test]
    fn asin_matches_the_library() {
        for i in -1000..=1000 {
            let t = i as f64 / 1000.0;
            assert!((asin(t) - t.asin()).abs() < 4e-15, "{t}");
        }
    }

    #[test]
    fn circle_coverage_equals_the_direct_form() {
        let mut cov = CircleCoverage::default();
        for (cx, cy, r) in [(3.3f64, 2.7f64, 2.1f64), (10.5, 10.5, 0.4), (20.25, 20.75, 11.3), (7.0, 7.0, 3.0)] {
            let bx = ((cx - r).floor() as usize, (cx + r).floor() as usize + 1, (cy - r).floor() as usize, (cy + r).floor() as usize + 1);
            cov.prepare(cx, cy, r, bx);
            for px in bx.0..bx.1 {
                for py in bx.2..bx.3 {
                    let direct = disk_rect_area(cx, cy, r, px as f64, px as f64 + 1.0, py as f64, py as f64 + 1.0).min(1.0);
                    let plain = cov.pixel(Simd::portable(), px, py);
                    assert!((plain - direct).abs() < 1e-9, "({cx}, {cy}, {r}) at ({px}, {py})");
                    assert_eq!(cov.pixel(Simd::detect(), px, py).to_bits(), plain.to_bits(), "both forms, ({cx}, {cy}, {r}) at ({px}, {py})");
                }
            }
        }
    }

    #[test]
    fn disk_in_polygons() {
        use glam::DVec2;
        let square = |s: f64| [DVec2::new(-s, -s), DVec2::new(s, -s), DVec2::new(s, s), DVec2::new(-s, s)];
        assert!((disk_polygon_area(&square(2.0)) - std::f64::consts::PI).abs() < 1e-12);
        assert!((disk_polygon_area(&square(0.5)) - 1.0).abs() < 1e-12);
        // Unit square with a corner at the centre: a quarter disk.
        let q = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(0.0, 1.0)];
        assert!((disk_polygon_area(&q) - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        for (cx, cy, r) in [(3.3, 2.7, 2.1), (0.5, 0.5, 0.3)] {
            for px in -3..7 {
                for py in -3..7 {
                    let (x, y) = (px as f64, py as f64);
                    let poly: Vec<DVec2> = [(x, y), (x + 1.0, y), (x + 1.0, y + 1.0), (x, y + 1.0)].iter().map(|&(u, v)| DVec2::new((u - cx) / r, (v - cy) / r)).collect();
                    let a = disk_polygon_area(&poly) * r * r;
                    assert!((a - disk_rect_area(cx, cy, r, x, x + 1.0, y, y + 1.0)).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn disk_in_quadrilaterals_as_in_triangles() {
        use glam::DVec2;
        // Pixel squares in the unit-disk frame of ellipses large, small and tiny, at every
        // position around the rim, against the sum over triangles.
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..20000 {
            let scale = [0.002, 0.05, 0.7, 3.0, 12.0][case % 5];
            let (l11, l21, l22) = (scale * (0.3 + rnd()), scale * (rnd() - 0.5), scale * (0.3 + rnd()));
            let (x, y) = ((rnd() - 0.5) * 2.6 / scale, (rnd() - 0.5) * 2.6 / scale);
            let q: [DVec2; 4] = [(x, y), (x + 1.0, y), (x + 1.0, y + 1.0), (x, y + 1.0)].map(|(u, v)| DVec2::new(l11 * u + l21 * v, l22 * v));
            let (fast, slow) = (disk_quad_area(&q), disk_polygon_area(&q));
            // Both within rounding of the pixel's own area (the triangles' sum cancels more).
            assert!((fast - slow).abs() <= 1e-9 * l11 * l22 + 1e-14, "case {case}: {fast} vs {slow} for {q:?}");
        }
    }

    #[test]
    fn polygon_clipped_by_pixels() {
        use glam::DVec2;
        // An L-shaped (concave) polygon of area 3, swept over the pixels it touches.
        let l: Vec<DVec2> = [(0.3, 0.3), (2.3, 0.3), (2.3, 1.3), (1.3, 1.3), (1.3, 2.3), (0.3, 2.3)].iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        let mut scratch = Default::default();
        let total: f64 = (0..3).flat_map(|x| (0..3).map(move |y| (x, y))).map(|(x, y)| polygon_pixel_area(&l, x as f64, y as f64, &mut scratch)).sum();
        assert!((total - 3.0).abs() < 1e-12, "{total}");
        assert!((polygon_pixel_area(&l, 1.0, 1.0, &mut scratch) - (0.3 * 0.3 + 2.0 * 0.3 * 0.7)).abs() < 1e-12);
    }
}
