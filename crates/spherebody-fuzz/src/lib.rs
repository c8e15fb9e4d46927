//! One fuzz target per parser and loader of the core, each a function of raw bytes that
//! checks more than "no panic": what parses must write out and parse back to the same text
//! (where the format has a writer), and what a check accepts must satisfy what it promises.
//! A violated expectation panics, which is what the fuzzers report.
//!
//! Two drivers run the same targets. `make fuzz` builds `fuzz_targets/fuzz.rs` against
//! libFuzzer with coverage instrumentation and runs each target for a given time from the
//! seeds (the shared corpus, and files the project writes). The short run inside `make test`
//! (`tests/short_run.rs`) feeds every target its seeds and a fixed number of deterministic
//! mutations of them ([`mutate`]), on the stable compiler. Inputs that once broke a target
//! go in `../shared/repro` (see `tests/test_repro.py`), never only in a fuzzer's corpus.

pub mod mutate;
pub mod seeds;
pub mod targets;

pub use targets::{target, TARGETS};
