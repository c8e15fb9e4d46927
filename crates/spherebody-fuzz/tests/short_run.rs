//! The short run of every fuzz target inside `make test`: its seeds as they are, then
//! `SPHEREBODY_FUZZ_RUNS` (default 2,000) deterministic mutations of them. A panic is a
//! finding; the failing input is written to `target/fuzz-findings/` to become a repro.

use spherebody_fuzz::mutate::{mutate, Rng};
use spherebody_fuzz::seeds::seeds;
use spherebody_fuzz::TARGETS;
use std::panic::{catch_unwind, AssertUnwindSafe};

fn runs() -> usize {
    std::env::var("SPHEREBODY_FUZZ_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(2_000)
}

/// Inputs the fuzzers found (`findings/TARGET/*`, made from the project's own seeds), replayed
/// here and, with overflow checks on, by `fuzz.sh` before it fuzzes.
#[test]
fn every_finding_is_fixed() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("findings");
    let mut replayed = 0;
    for (name, target) in TARGETS {
        let Ok(entries) = std::fs::read_dir(root.join(name)) else { continue };
        for e in entries.flatten() {
            let data = std::fs::read(e.path()).expect("a finding");
            assert!(catch_unwind(AssertUnwindSafe(|| target(&data))).is_ok(), "{} still breaks {name}", e.path().display());
            replayed += 1;
        }
    }
    assert!(replayed >= 2);
}

#[test]
fn every_target_has_seeds() {
    for (name, _) in TARGETS {
        assert!(!seeds(name).is_empty(), "target {name} has no seeds (is the corpus at ../shared/corpus?)");
    }
}

#[test]
fn every_target_survives_its_seeds_and_their_mutations() {
    let mut findings = Vec::new();
    for (k, (name, target)) in TARGETS.iter().enumerate() {
        let seeds = seeds(name);
        let mut rng = Rng::new(k as u64 + 1);
        let inputs = seeds.iter().cloned().chain((0..runs()).map(|i| {
            let a = &seeds[i % seeds.len()];
            let b = &seeds[rng.below(seeds.len())];
            // Big seeds (a whole take) are cut to their first 64 kB for the mutations.
            let cut = |s: &Vec<u8>| s[..s.len().min(64 << 10)].to_vec();
            mutate(&cut(a), &cut(b), &mut rng)
        }));
        for input in inputs {
            if catch_unwind(AssertUnwindSafe(|| target(&input))).is_err() {
                let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fuzz-findings");
                let _ = std::fs::create_dir_all(&dir);
                let path = dir.join(format!("{name}-{}.bin", findings.len()));
                let _ = std::fs::write(&path, &input);
                findings.push(format!("{name}: {}", path.display()));
                break;
            }
        }
    }
    assert!(findings.is_empty(), "targets that panicked (inputs written): {findings:#?}");
}
