//! Fits each analytic shape (mesh and sections) at a tolerance or a sphere count and prints
//! the metrics and the time: `cargo run --release --example fit_timing [tolerance_m | Nspheres]`.

use spherebody_core::decompose::loft::loft_outlines;
use spherebody_core::decompose::shapes::Shape;
use spherebody_core::decompose::{evaluate, fit, fit_count, FitOptions, Solid};
use std::time::Instant;

fn main() {
    let arg = std::env::args().nth(1).unwrap_or_else(|| "0.005".into());
    for name in ["sphere", "capsule", "ellipsoid", "box", "torus"] {
        let shape = Shape::named(name).expect("known");
        let (outlines, closed) = shape.sections(12);
        for (kind, mesh) in [("mesh", shape.mesh(128)), ("sections", loft_outlines(&outlines, closed, name).expect("lofts"))] {
            let solid = Solid::new(mesh);
            let opts = FitOptions { tolerance_m: arg.parse().unwrap_or(0.005), ..FitOptions::default() };
            let t = Instant::now();
            let (spheres, eps) = if let Some(n) = arg.strip_prefix('N') {
                fit_count(&solid, &opts, n.parse().expect("count")).expect("fits")
            } else {
                (fit(&solid, &opts).expect("fits"), opts.tolerance_m)
            };
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let m = evaluate(&solid, &spheres, 40_000);
            if std::env::var("FIT_DEBUG").is_ok() {
                for (c, r) in spheres.centers.iter().zip(&spheres.radii) {
                    println!("  {c:.4?} {r:.4}");
                }
            }
            println!(
                "{name:9} {kind:8} eps {:5.1} mm  {:4} spheres  {ms:7.1} ms  protrusion {:5.2} mm  gap {:5.2} mm  p95 {:5.2} mm  coverage {:.4}  volume {:.3}",
                eps * 1e3, m.spheres, m.protrusion_max_m * 1e3, m.gap_max_m * 1e3, m.surface_gap_p95_m * 1e3, m.coverage, m.volume_ratio
            );
        }
    }
}
#[allow(dead_code)]
fn debug() {}
