//! Native BVH parse speed: `cargo run --release --example bvh_timing -- FILE.bvh [repeats]`.

use spherebody_core::capture::bvh::{parse_bvh, BvhOptions};
use std::time::Instant;

fn main() {
    let path = std::env::args().nth(1).expect("a BVH file");
    let repeats: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(20);
    let text = std::fs::read_to_string(&path).expect("readable");
    let mut times = Vec::new();
    let mut frames = 0;
    for _ in 0..repeats {
        let t0 = Instant::now();
        let c = parse_bvh(&text, &path, BvhOptions::default()).expect("parses");
        times.push(t0.elapsed().as_secs_f64());
        frames = c.n_frames;
    }
    times.sort_by(f64::total_cmp);
    let t = times[times.len() / 2];
    println!("{path}: {frames} frames, {:.2} ms, {:.0} MB/s", t * 1e3, text.len() as f64 / t / 1e6);
}
