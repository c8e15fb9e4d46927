//! Rebuilds the reference adults' models and writes them to `data/default-{sex}.json` (the
//! committed models `default_body` loads): `cargo run --release --example write_default_models`.

use spherebody_core::anthro::{build_default_body, BodyOptions, Sex};
use spherebody_core::io::model_json::save_model;
use std::path::Path;

fn main() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    for sex in [Sex::Male, Sex::Female] {
        let body = build_default_body(BodyOptions { sex, ..BodyOptions::default() }).expect("the default body builds");
        let path = data.join(format!("default-{}.json", sex.name()));
        save_model(&body, &path).expect("writes");
        println!("wrote {}", path.display());
    }
}
