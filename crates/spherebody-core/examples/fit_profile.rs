//! One count-mode fit, for profiling: `fit_profile SHAPE N`.
use spherebody_core::decompose::shapes::Shape;
use spherebody_core::decompose::{fit_count, FitOptions, Solid};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let solid = Solid::new(Shape::named(&a[1]).unwrap().mesh(128));
    let t = std::time::Instant::now();
    let (s, eps) = fit_count(&solid, &FitOptions::default(), a[2].parse().unwrap()).unwrap();
    println!("{} spheres eps {:.2} mm {:.0} ms", s.len(), eps * 1e3, t.elapsed().as_secs_f64() * 1e3);
}
