//! Scores performed by the default body: the paper's pipeline (concepts, processors, the
//! monitor) on every corpus score.

mod common;

use spherebody_core::collide::stops::check_stops;
use spherebody_core::laban::perform::{perform, PerformOptions};
use spherebody_core::laban::{self};
use std::path::PathBuf;

fn scores() -> Vec<PathBuf> {
    let c = common::corpus();
    let mut v = vec![c.join("bvh/mae_clap/clap.laban"), c.join("bvh/mae_wave/wave.laban")];
    let mut ms: Vec<PathBuf> = std::fs::read_dir(c.join("laban/microsoft")).unwrap().map(|e| e.unwrap().path()).collect();
    ms.sort();
    v.extend(ms);
    v
}

#[test]
fn every_corpus_score_is_performed_as_notated() {
    let body = common::body();
    let opts = PerformOptions { fps: 30.0, untangle: true, level: 0 };
    let mut errors = Vec::new();
    let mut worst = Vec::new();
    for path in scores() {
        let (score, _) = laban::load(&path).unwrap();
        let p = perform(&score, body, &opts).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let nj = body.n_joints();
        for f in 0..p.n_frames {
            for v in check_stops(body, &p.rotations[f * nj..(f + 1) * nj]) {
                assert!(v.excess_rad < 1e-4, "{} frame {f}: {} ({:e} rad)", path.display(), v.describe(body), v.excess_rad);
            }
        }
        assert!(p.residual_m <= 0.0, "{}: an overlap of {:.1} mm is left", path.display(), p.residual_m * 1e3);
        for c in &p.checks {
            errors.push(c.error_deg);
            if c.error_deg > 10.0 {
                worst.push(format!("{} m{} {:?} {:?} {:.0}°", path.file_name().unwrap().to_string_lossy(), c.movement, c.side, c.piece, c.error_deg));
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    let within = errors.iter().filter(|&&e| e <= 10.0).count();
    eprintln!("{} symbols, {} within 10°, median {:.1}°, max {:.1}°", errors.len(), within, errors[errors.len() / 2], errors.last().unwrap());
    for w in &worst {
        eprintln!("{w}");
    }
    // The misses are the symbols whose direction lies outside the joints' ranges or
    // through another part (forearms crossing at one point); measured: 97.4 %.
    assert!(within as f64 >= 0.97 * errors.len() as f64, "only {within} of {} symbols within 10°", errors.len());
}
