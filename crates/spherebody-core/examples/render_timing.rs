//! Native timing of drawing the posed default body (no Python):
//! `cargo run --release --example render_timing -- [mode] [repeats] [filter] [threads]`. Prints the median per
//! frame (and the tenth percentile, steadier on a busy machine) for 640×480 and 1920×1080,
//! orthographic (the scene and camera of `bench/render_bench.py`) and perspective.

use glam::DVec3;
use spherebody_core::anthro::{default_body, BodyOptions};
use spherebody_core::collide::stops::sample_pose;
use spherebody_core::raster::camera::Camera;
use spherebody_core::raster::{Mode, Renderer, Scene, Style};
use spherebody_core::{Pose, State};
use std::time::Instant;

fn main() {
    let mode = Mode::parse(&std::env::args().nth(1).unwrap_or_else(|| "antialiased".into())).expect("mode");
    let repeats: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(200);
    let only = std::env::args().nth(3).unwrap_or_default();
    // Threads a picture is drawn on (1 by default; 0: all of rayon's pool).
    let threads: usize = std::env::args().nth(4).and_then(|a| a.parse().ok()).unwrap_or(1);
    let m = default_body(BodyOptions::default()).expect("default body");
    let mut p = Pose::rest(&m);
    p.rotation = sample_pose(&m, 7);
    let mut st = State::new(&m, 0).expect("state");
    st.update(&m, &p, None, true).expect("pose");
    // The benchmark's scene (bench/render_bench.py): the body's segments as the parts, and a
    // camera from (6, −2, 0.5) m off the centre of its bounds, framing its height.
    let parts: Vec<u32> = m.levels[st.level()].segment.iter().map(|&s| s as u32).collect();
    let adjacent: Vec<(u32, u32)> = (0..m.n_joints()).map(|j| (m.joint_parent[j] as u32, m.joint_child[j] as u32)).collect();
    let scene = Scene { spheres: &st.spheres, parts: Some(&parts), adjacent_parts: &adjacent, ..Scene::default() };
    let (lo, hi) = st.spheres.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), s| {
        let c = DVec3::new(s[0], s[1], s[2]);
        (lo.min(c), hi.max(c))
    });
    let (lo, hi) = (lo - 0.15, hi + 0.15);
    let (target, offset) = (0.5 * (lo + hi), DVec3::new(6.0, -2.0, 0.5));
    for (w, h) in [(640, 480), (1920, 1080)] {
        let extent = (hi.z - lo.z).max((hi.y - lo.y) * h as f64 / w as f64) * 1.05;
        for perspective in [false, true] {
            // In perspective, the field of view that frames the same height at the target.
            let (fov, ortho) = if perspective { (Some(2.0 * (0.5 * extent / offset.length()).atan()), None) } else { (None, Some(extent)) };
            let label = format!("{w}x{h} {}", if perspective { "perspective " } else { "orthographic" });
            if !label.contains(&only) {
                continue;
            }
            let cam = Camera::look_at(target + offset, target, DVec3::Z, w, h, fov, ortho).expect("camera");
            let mut r = Renderer::with_threads(threads);
            let mut out = vec![0u8; w * h * 4];
            let mut times: Vec<f64> = (0..repeats)
                .map(|_| {
                    let t0 = Instant::now();
                    r.render_into(&cam, &scene, mode, &Style::default(), &mut out).expect("render");
                    t0.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            times.sort_by(f64::total_cmp);
            println!("{label}: median {:.3} ms (fastest tenth {:.3} ms)", times[times.len() / 2], times[times.len() / 10]);
        }
    }
}
