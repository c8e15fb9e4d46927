//! SVG for the line drawings: polygon edges, then the spheres' circles (ellipses in
//! perspective) or the outline's polylines, back to front, each stroked in its depth-cued
//! colour over the background — the same picture as the raster, as vectors.

use super::{Mode, Renderer, Scene, Style};
use super::camera::Camera;
use std::fmt::Write;

fn rgb(style: &Style, c: [f64; 3], level: f64) -> String {
    let v = |k: usize| super::to_u8(style.background[k] + (c[k] - style.background[k]) * level);
    format!("rgb({},{},{})", v(0), v(1), v(2))
}

pub(super) fn write(r: &Renderer, cam: &Camera, scene: &Scene, mode: Mode, style: &Style) -> String {
    let (w, h) = (cam.width, cam.height);
    let mut s = String::new();
    let _ = writeln!(s, r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#);
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="{}"/>"#, rgb(style, style.background, 0.0));
    // (depth, element) pairs, drawn farthest first.
    let mut elements: Vec<(f64, String)> = Vec::new();
    for (p, &rank) in r.projected.iter().zip(&r.polygon_rank) {
        let z = p.mean_depth();
        let points: Vec<String> = p.points.iter().map(|q| format!("{:.2},{:.2}", q.x, q.y)).collect();
        let color = rgb(style, r.items[rank as usize].1, r.cue(style, z));
        elements.push((z, format!(r#"<polygon class="polygon" points="{}" fill="none" stroke="{color}" stroke-width="1"/>"#, points.join(" "))));
    }
    if mode == Mode::Circles {
        for (i, img) in r.images.iter().enumerate() {
            let (c, a, b, angle) = img.axes();
            let color = rgb(style, r.items[i].1, r.cue(style, img.c.z));
            let rotate = if (a - b).abs() > 1e-9 * a { format!(r#" transform="rotate({angle:.3} {:.3} {:.3})""#, c.x, c.y) } else { String::new() };
            elements.push((img.c.z, format!(r#"<ellipse class="sphere" cx="{:.3}" cy="{:.3}" rx="{a:.3}" ry="{b:.3}"{rotate} fill="none" stroke="{color}" stroke-width="1"/>"#, c.x, c.y)));
        }
    } else {
        for run in r.outline_runs(cam, scene) {
            let z = run.depths.iter().sum::<f64>() / run.depths.len() as f64;
            let color = rgb(style, r.items[run.sphere].1, r.cue(style, z));
            let mut points: Vec<String> = run.points.iter().map(|q| format!("{:.2},{:.2}", q.x, q.y)).collect();
            if run.closed {
                points.push(points[0].clone());
            }
            elements.push((z, format!(r#"<polyline class="outline" points="{}" fill="none" stroke="{color}" stroke-width="1"/>"#, points.join(" "))));
        }
    }
    elements.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
    for (_, e) in elements {
        s.push_str(&e);
        s.push('\n');
    }
    s.push_str("</svg>\n");
    s
}
