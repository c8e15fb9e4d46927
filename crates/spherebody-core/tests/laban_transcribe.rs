//! Score → movement → score: every corpus score performed by the default body and
//! transcribed back on its own staff.

mod common;

use spherebody_core::laban::perform::{perform, PerformOptions};
use spherebody_core::laban::transcribe::{agreement, transcribe, TranscribeOptions};
use spherebody_core::laban::{self};

#[test]
fn performed_scores_transcribe_back_to_themselves() {
    let body = common::body();
    let c = common::corpus();
    let mut paths = vec![c.join("bvh/mae_clap/clap.laban"), c.join("bvh/mae_wave/wave.laban")];
    let mut ms: Vec<_> = std::fs::read_dir(c.join("laban/microsoft")).unwrap().map(|e| e.unwrap().path()).collect();
    ms.sort();
    paths.extend(ms);
    let (mut symbols, mut matched, mut identical) = (0, 0, 0);
    for path in &paths {
        let (score, _) = laban::load(path).unwrap();
        let p = perform(&score, body, &PerformOptions { fps: 30.0, untangle: true, level: 0 }).unwrap();
        let opts = TranscribeOptions::like(&score);
        let t = transcribe(body, &p.rotations, &p.translations, p.n_frames, p.frame_time_s, &opts).unwrap();
        let a = agreement(&score, &t.score, 1.0);
        symbols += a.symbols;
        matched += a.matched;
        if path.extension().unwrap() == "laban" {
            assert!(a.missing.is_empty() && a.extra.is_empty(), "{}: {a:?}", path.display());
        }
        if a.missing.is_empty() && a.extra.is_empty() {
            identical += 1;
        } else {
            eprintln!("{}: {}/{}; missing {:?}; extra {:?}", path.file_name().unwrap().to_string_lossy(), a.matched, a.symbols, a.missing, a.extra);
        }
        // what transcription writes, both formats read back as written
        for format in [laban::Format::MaeXml, laban::Format::MsJson] {
            let (text, _) = laban::write(&t.score, format).unwrap();
            laban::parse(&text, "transcription", format).unwrap();
        }
    }
    eprintln!("{identical} of {} scores identical; {matched} of {symbols} symbols", paths.len());
    // measured: 82 of 94, 1224 of 1265; the rest are symbols the body cannot reach (a
    // direction outside the ranges or through the body), limbs notated "place middle"
    // (read as hanging, as "place low") and turns under 5°
    assert!(identical >= 78 && matched as f64 >= 0.95 * symbols as f64, "{identical} scores identical, {matched} of {symbols} symbols");
}
