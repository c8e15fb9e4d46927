//! From the depth buffer to colours: each touched pixel's opaque fragment, then its partial
//! fragments in front of it composited front to back (each covers its exact area of what is
//! behind). Grey level by depth (the seed's depth cueing: closer lighter); in the shaded mode,
//! Lambert lighting from the per-pixel normal (free on a sphere, the plane's on a polygon).

use super::buffer::{key_depth, key_rank, EMPTY, PARTIALS};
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
    let mut overflow = f.overflow.clone();
    overflow.sort_unstable_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)));
    let mut next = 0;
    let mut many: Vec<(u64, f32)> = Vec::new();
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
            let color = if opaque == EMPTY { bg } else { shade(opaque, px, py) };
            let mut fragments = &f.partial[i][..n.min(PARTIALS)];
            if n > PARTIALS {
                // All of this pixel's partial fragments, in key order.
                many.clear();
                many.extend_from_slice(fragments);
                while next < overflow.len() && (overflow[next].0 as usize) < i {
                    next += 1;
                }
                while next < overflow.len() && overflow[next].0 as usize == i {
                    many.push((overflow[next].1, overflow[next].2));
                    next += 1;
                }
                many.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
                fragments = &many;
            }
            // Front to back. Consecutive partial fragments of one part (a segment's
            // overlapping spheres along a silhouette) are one surface: their edges nest, so
            // their union covers the largest of their areas; different parts cover each
            // other ("over"). Accumulated with premultiplied colour and transmittance.
            let (mut acc, mut trans) = ([0.0f32; 3], 1.0f32);
            let mut group: Option<(u32, f32, [f32; 3])> = None; // part, coverage, colour
            for &(k, a) in fragments.iter().filter(|f| f.0 < opaque) {
                let part = r.part_of_rank[key_rank(k) as usize];
                match &mut group {
                    Some(g) if g.0 == part => g.1 = g.1.max(a),
                    _ => {
                        if let Some((_, ga, gc)) = group.take() {
                            (0..3).for_each(|c| acc[c] += trans * ga * gc[c]);
                            trans *= 1.0 - ga;
                        }
                        group = Some((part, a, shade(k, px, py)));
                    }
                }
            }
            if let Some((_, ga, gc)) = group {
                (0..3).for_each(|c| acc[c] += trans * ga * gc[c]);
                trans *= 1.0 - ga;
            }
            let color = [acc[0] + trans * color[0], acc[1] + trans * color[1], acc[2] + trans * color[2]];
            // `as` saturates: no clamp needed.
            let px = [(color[0] * 255.0 + 0.5) as u8, (color[1] * 255.0 + 0.5) as u8, (color[2] * 255.0 + 0.5) as u8, 255];
            out[i * 4..i * 4 + 4].copy_from_slice(&px);
        }
    }
}
