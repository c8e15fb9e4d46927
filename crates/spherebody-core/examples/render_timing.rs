//! Native timing of drawing the posed default body (no Python):
//! `cargo run --release --example render_timing -- [mode] [repeats] [filter]`. Prints the median per
//! frame (and the tenth percentile, steadier on a busy machine) for 640×480 and 1920×1080,
//! orthographic and perspective, body framed to the height.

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
    let m = default_body(BodyOptions::default()).expect("default body");
    let mut p = Pose::rest(&m);
    p.rotation = sample_pose(&m, 7);
    let mut st = State::new(&m, 0).expect("state");
    st.update(&m, &p, None, true).expect("pose");
    let scene = Scene { spheres: &st.spheres, ..Scene::default() };
    let (eye, target) = (DVec3::new(4.0, -1.5, 1.2), DVec3::new(0.0, 0.0, 0.9));
    for (w, h) in [(640, 480), (1920, 1080)] {
        for perspective in [false, true] {
            let (fov, ortho) = if perspective { (Some(30f64.to_radians()), None) } else { (None, Some(2.1)) };
            let label = format!("{w}x{h} {}", if perspective { "perspective " } else { "orthographic" });
            if !label.contains(&only) {
                continue;
            }
            let cam = Camera::look_at(eye, target, DVec3::Z, w, h, fov, ortho).expect("camera");
            let mut r = Renderer::new();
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
