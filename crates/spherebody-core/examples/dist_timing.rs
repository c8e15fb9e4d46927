//! Signed-distance query cost on an analytic mesh: `dist_timing SHAPE`.
use glam::DVec3;
use spherebody_core::decompose::distance::Distance;
use spherebody_core::decompose::shapes::Shape;
fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "ellipsoid".into());
    let mesh = Shape::named(&name).unwrap().mesh(128);
    let d = Distance::new(&mesh);
    let (lo, hi) = mesh.bounds();
    let n = 20_000;
    let pts: Vec<DVec3> = (0..n).map(|i| { let f = |k: u64| ((i as u64 * k) % 1000) as f64 / 1000.0; lo + (hi - lo) * DVec3::new(f(7919), f(104729), f(1299709)) * 0.5 + (hi - lo) * 0.25 }).collect();
    let t = std::time::Instant::now();
    let s: f64 = pts.iter().map(|p| d.signed(*p).0).sum();
    println!("{} triangles: {:.2} µs per query ({s:.3})", mesh.triangles.len(), t.elapsed().as_secs_f64() * 1e6 / n as f64);
}
