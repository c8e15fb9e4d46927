//! From the depth buffer to colours: each touched pixel's opaque fragment, then its partial
//! fragments in front of it composited front to back (each covers its exact area of what is
//! behind). Grey level by depth (the seed's depth cueing: closer lighter); in the shaded mode,
//! Lambert lighting from the per-pixel normal (free on a sphere, the plane's on a polygon).

use super::buffer::{key_depth, key_rank, EMPTY};
use super::camera::Camera;
use super::{Item, Mode, Renderer, Style};
use glam::DVec3;

#[inline(always)]
pub(super) fn resolve(r: &Renderer, cam: &Camera, mode: Mode, style: &Style, out: &mut [u8]) {
    let w = cam.width;
    let (zn, zf) = r.depth_range;
    let (near, far) = (style.near_far[0] as f32, style.near_far[1] as f32);
    let span = if zf > zn { (zf - zn) as f32 } else { 1.0 };
    let cue = |z: f32| near + (far - near) * ((z - zn as f32) / span).clamp(0.0, 1.0);
    let colors: Vec<[f32; 3]> = r.items.iter().map(|i| i.1.map(|c| c as f32)).collect();
    let light = DVec3::new(-0.4, -0.6, -1.0).normalize();
    let shade = |k: u64, px: usize, py: usize| -> [f32; 3] {
        let rank = key_rank(k) as usize;
        let g = cue(key_depth(k));
        let c = colors[rank];
        if mode != Mode::Shaded {
            return [c[0] * g, c[1] * g, c[2] * g];
        }
        let (u, v) = (px as f64 + 0.5, py as f64 + 0.5);
        let n = match r.items[rank].0 {
            Item::Sphere { image } => r.images[image].normal(u, v),
            Item::Polygon { index } => r.projected[index].normal,
        };
        let lit = (0.25 + 0.75 * n.dot(light).max(0.0)) as f32 * (0.6 + 0.4 * g);
        [c[0] * lit, c[1] * lit, c[2] * lit]
    };
    let bg = style.background.map(|c| c as f32);
    let f = &r.frags;
    for (py, &(lo, hi)) in f.rows.iter().enumerate() {
        if lo >= hi {
            continue;
        }
        for px in lo as usize..hi as usize {
            let i = py * w + px;
            let opaque = f.opaque[i];
            let n = f.count[i] as usize;
            if opaque == EMPTY && n == 0 {
                continue;
            }
            let mut color = if opaque == EMPTY { bg } else { shade(opaque, px, py) };
            for &(k, a) in f.partial[i][..n].iter().rev() {
                if k < opaque {
                    let c = shade(k, px, py);
                    color = [c[0] * a + color[0] * (1.0 - a), c[1] * a + color[1] * (1.0 - a), c[2] * a + color[2] * (1.0 - a)];
                }
            }
            let o = &mut out[i * 4..i * 4 + 3];
            for k in 0..3 {
                o[k] = (color[k] * 255.0 + 0.5) as u8; // `as` saturates: no clamp needed
            }
        }
    }
}
