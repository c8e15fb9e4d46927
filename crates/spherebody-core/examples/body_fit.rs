//! Rebuilds the default body (both sexes) and prints the sphere counts, the tolerance of
//! each level and the time: `cargo run --release --example body_fit`.

use spherebody_core::anthro::{build_default_body, BodyOptions, Sex};
use std::time::Instant;

fn main() {
    for sex in [Sex::Male, Sex::Female] {
        let t = Instant::now();
        let body = build_default_body(BodyOptions { sex, ..BodyOptions::default() }).expect("builds");
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let counts: Vec<String> = body.levels.iter().map(|l| format!("{} {}", l.name, l.radius.len())).collect();
        println!("{:6} {:7.1} ms  {}", sex.name(), ms, counts.join(", "));
    }
}
