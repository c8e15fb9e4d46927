//! One count-mode fit, for profiling: `fit_profile SHAPE_OR_SEGMENT N`.
use spherebody_core::anthro::{segment_shapes, BodyOptions};
use spherebody_core::decompose::shapes::Shape;
use spherebody_core::decompose::{fit_count, FitOptions, Solid};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let solid = match Shape::named(&a[1]) {
        Ok(s) => Solid::new(s.mesh(128)),
        Err(_) => segment_shapes(BodyOptions::default()).unwrap().into_iter().find(|(n, _)| *n == a[1]).expect("a shape or segment").1.solid().unwrap(),
    };
    let t = std::time::Instant::now();
    let (s, eps) = fit_count(&solid, &FitOptions::default(), a[2].parse().unwrap()).unwrap();
    println!("{} spheres eps {:.2} mm {:.0} ms", s.len(), eps * 1e3, t.elapsed().as_secs_f64() * 1e3);
}
