//! The libFuzzer driver of `make fuzz`: one binary for every target, chosen by the
//! `SPHEREBODY_FUZZ_TARGET` environment variable (libFuzzer owns the command line).

#![no_main]

use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn chosen() -> fn(&[u8]) {
    static CHOSEN: OnceLock<fn(&[u8])> = OnceLock::new();
    *CHOSEN.get_or_init(|| {
        let name = std::env::var("SPHEREBODY_FUZZ_TARGET").unwrap_or_default();
        spherebody_fuzz::target(&name).unwrap_or_else(|| {
            let names: Vec<&str> = spherebody_fuzz::TARGETS.iter().map(|(n, _)| *n).collect();
            eprintln!("SPHEREBODY_FUZZ_TARGET='{name}': expected one of {}", names.join(", "));
            std::process::exit(2)
        })
    })
}

fuzz_target!(|data: &[u8]| {
    chosen()(data);
});
