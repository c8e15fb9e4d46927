//! Inputs the fuzz targets (crates/spherebody-fuzz) found breaking a parser, each made a
//! regression test: the smallest change of a real file that broke it, now an error naming
//! the place or a value that writes out and reads back unchanged.

mod common;

use spherebody_core::capture::asf::parse_asf;
use spherebody_core::laban::mae_xml::{parse_mae_xml, write_mae_xml};
use spherebody_core::laban::ms_json::{parse_ms_json, write_ms_json};

fn corpus_text(path: &str) -> String {
    std::fs::read_to_string(common::corpus().join(path)).expect("corpus file")
}

#[test]
fn a_labanotation_suite_facing_of_1e308_degrees_is_an_error() {
    // Was accepted, and the turns computed from it wrote "NaN", which does not read back.
    let text = corpus_text("laban/microsoft/theme_still_end.json");
    let huge = text.replacen("\"ToRight\", \n                \"0\"", "\"ToRight\", \n                \"-1e308\"", 1);
    assert_ne!(huge, text, "the corpus file changed: find another rotation to alter");
    let e = parse_ms_json(&huge, "t.json").unwrap_err().to_string();
    assert!(e.contains("rotation[1]") && e.contains("within ±36000"), "{e}");
    let far = text.replacen("\"1\"\n            ]", "\"1e300\"\n            ]", 1);
    assert!(parse_ms_json(&far, "t.json").unwrap_err().to_string().contains("start time"));
    let (score, _) = parse_ms_json(&text, "t.json").unwrap();
    let (written, _) = write_ms_json(&score);
    assert_eq!(write_ms_json(&parse_ms_json(&written, "w.json").unwrap().0).0, written);
}

#[test]
fn a_mae_beat_of_1e308_minutes_is_an_error() {
    // Was accepted; the beat in seconds overflowed and wrote "inf", which does not read back.
    let text = corpus_text("bvh/mae_clap/clap.laban");
    let huge = text.replace("<laban:timeUnit>millisecond</laban:timeUnit>", "<laban:timeUnit>minute</laban:timeUnit>").replace(
        "<laban:beatDuration>200</laban:beatDuration>",
        "<laban:beatDuration>1e308</laban:beatDuration>",
    );
    let e = parse_mae_xml(&huge, "t.laban").unwrap_err().to_string();
    assert!(e.contains("beat duration") && e.contains("at most 3600 s"), "{e}");
    let written = write_mae_xml(&parse_mae_xml(&text, "t.laban").unwrap());
    assert_eq!(write_mae_xml(&parse_mae_xml(&written, "w.laban").unwrap()), written);
}

#[test]
fn asf_limits_of_nan_are_an_error() {
    // "nan" parsed as a float: a limit that compares false with everything, and a skeleton
    // unequal to itself.
    let text = corpus_text("asfamc/pirouette.asf");
    let at = text.find("limits (").expect("a limits line") + "limits (".len();
    let end = at + text[at..].find(' ').unwrap();
    let nan = format!("{}nan{}", &text[..at], &text[end..]);
    let e = parse_asf(&nan, "t.asf").unwrap_err().to_string();
    assert!(e.contains("limits: expected (low high)"), "{e}");
    assert!(parse_asf(&text, "t.asf").is_ok());
}
