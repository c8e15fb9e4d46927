//! Labanotation scores: both formats read from the corpus and written back, and readers
//! that refuse bad input with a located message instead of a panic.

mod common;

use proptest::prelude::*;
use spherebody_core::laban::{self, mae_xml, ms_json, score::*, Format};
use std::path::PathBuf;

fn mae_scores() -> Vec<PathBuf> {
    let c = common::corpus().join("bvh");
    vec![c.join("mae_clap/clap.laban"), c.join("mae_wave/wave.laban")]
}

fn ms_scores() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(common::corpus().join("laban/microsoft"))
        .expect("the Microsoft scores")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    v
}

#[test]
fn mae_scores_read_as_written_and_write_back_byte_for_byte() {
    for path in mae_scores() {
        let text = std::fs::read_to_string(&path).expect("score");
        let (score, warnings) = laban::parse(&text, "x", Format::MaeXml).expect("reads");
        assert!(warnings.is_empty());
        assert_eq!(laban::write(&score, Format::MaeXml).expect("writes").0, text, "{}", path.display());
    }
    let (clap, _) = laban::load(&mae_scores()[0]).expect("clap");
    assert_eq!((clap.measures, clap.beats_per_measure, clap.beat_duration_s), (4, 5, 0.2));
    assert_eq!(clap.movements.len(), 6);
    let right_forearm = clap.column_part(9).expect("column 9");
    assert_eq!(right_forearm, BodyPart { part: Part::Limb(Limb::LowerArm), side: Some(Side::Right) });
    let m = clap.movements[2];
    assert_eq!((m.column, m.measure, m.beat, m.duration), (9, 1, 0.13, 2.74));
    assert_eq!(m.symbol, Symbol::Direction { horizontal: Horizontal::Forward, level: Level::Middle });
    let (t0, t1) = clap.start_end_s(&m);
    assert!((t0 - 1.026).abs() < 1e-12 && (t1 - 1.574).abs() < 1e-12);
    let (wave, _) = laban::load(&mae_scores()[1]).expect("wave");
    assert_eq!(wave.column_part(4), Some(BodyPart { part: Part::Limb(Limb::Arm), side: Some(Side::Right) }));
}

#[test]
fn every_microsoft_score_reads_and_round_trips_through_both_formats() {
    let paths = ms_scores();
    assert_eq!(paths.len(), 92);
    let mut skipped = 0;
    for path in &paths {
        let (score, warnings) = laban::load(path).unwrap_or_else(|e| panic!("{e}"));
        skipped += warnings.len();
        assert_eq!(score.title.replace(' ', "_"), path.file_stem().unwrap().to_string_lossy(), "{}", path.display());
        // each kept keyframe is a symbol for the head and the four arm segments
        let per_part = score.movements.iter().filter(|m| m.column == ms_json::HEAD_COLUMN).count();
        assert!(per_part >= 1);
        for format in [Format::MsJson, Format::MaeXml] {
            let (text, lost) = laban::write(&score, format).expect("writes");
            assert!(lost.is_empty(), "{}: {lost:?}", path.display());
            let (again, w) = laban::parse(&text, "again", format).expect("reads back");
            assert!(w.is_empty());
            assert_eq!(again, score, "{} through {format:?}", path.display());
        }
    }
    // keyframes the suite's player never reaches: wave_happily (2), open_two_arms,
    // theme_head_down_end
    assert_eq!(skipped, 4);
}

#[test]
fn microsoft_keyframes_are_symbols_ending_at_their_times() {
    let path = common::corpus().join("laban/microsoft/away.json");
    let (score, _) = laban::load(&path).expect("away");
    let text = std::fs::read_to_string(&path).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let t1: f64 = v["away"]["Position1"]["start time"][0].as_str().unwrap().parse().unwrap();
    let head = score.movements.iter().filter(|m| m.column == ms_json::HEAD_COLUMN).nth(1).expect("keyframe 1");
    let (_, end) = score.start_end_s(head);
    // the first measure starts at the gesture's first keyframe
    assert!((end - (1.0 + (t1 - 1.0) / 1000.0)).abs() < 1e-9, "{end}");
    assert_eq!(head.symbol, Symbol::Direction { horizontal: Horizontal::LeftForward, level: Level::Low });
}

#[test]
fn a_mae_score_becomes_a_gesture_with_its_arms() {
    let (clap, _) = laban::load(&mae_scores()[0]).expect("clap");
    let (json, lost) = laban::write(&clap, Format::MsJson).expect("writes");
    assert!(lost.is_empty());
    let (gesture, _) = laban::parse(&json, "clap.json", Format::MsJson).expect("reads");
    // the forearms' last symbols: both forward middle (the clap)
    let last = |col: i32| gesture.movements.iter().filter(|m| m.column == col).last().copied().expect("col");
    for col in [ms_json::LOWER_ARM_COLUMN, -ms_json::LOWER_ARM_COLUMN] {
        assert_eq!(last(col).symbol, Symbol::Direction { horizontal: Horizontal::Forward, level: Level::Middle });
    }
    let (wave, _) = laban::load(&mae_scores()[1]).expect("wave");
    let (json, _) = laban::write(&wave, Format::MsJson).expect("writes");
    let (g, _) = laban::parse(&json, "wave.json", Format::MsJson).expect("reads");
    // a whole-arm symbol is a straight arm: upper arm and forearm alike
    let last_of = |col: i32| g.movements.iter().filter(|m| m.column == col).last().unwrap().symbol;
    assert_eq!(last_of(ms_json::UPPER_ARM_COLUMN), last_of(ms_json::LOWER_ARM_COLUMN));
}

#[test]
fn bad_scores_name_the_place() {
    let clap = std::fs::read_to_string(&mae_scores()[0]).unwrap();
    let cases = [
        (clap.replace("<laban:vertical>low</laban:vertical>", "<laban:vertical>lowish</laban:vertical>"), "x.laban:79:16:", "lowish"),
        (clap.replace("<laban:column>9</laban:column>", "<laban:column>7</laban:column>"), "x.laban:", "column 7"),
        (clap.replace("<laban:beat>0.13</laban:beat>", "<laban:beat>soon</laban:beat>"), "x.laban:97:", "expected a number"),
        (clap.replace("</laban:staff>", ""), "x.laban:", "not well-formed"),
        (clap.replace("<laban:hold>false</laban:hold>", "<laban:path/>"), "x.laban:", "<path>"),
    ];
    for (text, place, what) in cases {
        let e = laban::parse(&text, "x.laban", Format::MaeXml).expect_err(what).to_string();
        assert!(e.starts_with(place) && e.contains(what), "{e}");
        assert_eq!(e.lines().count(), 1);
    }
    let away = std::fs::read_to_string(common::corpus().join("laban/microsoft/away.json")).unwrap();
    let cases = [
        (away.replacen("\"Left Forward\"", "\"Upward\"", 1), "$.\"away\".Position1.\"head\"[0]", "Upward"),
        (away.replacen("\"Low\"", "\"Lowest\"", 1), "$.\"away\".Position0.\"right elbow\"[1]", "Lowest"),
        (away.replacen("Position1", "Pose1", 1), "$.\"away\".Pose1", "Position0"),
        (away.replacen("\"ToRight\"", "\"Spin\"", 1), "rotation[0]", "ToRight or ToLeft"),
        (away.replacen("{", "[", 1), "g.json:", "not JSON"),
    ];
    for (text, place, what) in cases {
        let e = laban::parse(&text, "g.json", Format::MsJson).expect_err(what).to_string();
        assert!(e.contains(place) && e.contains(what), "{e}");
        assert_eq!(e.lines().count(), 1);
    }
}

#[test]
fn names_read_in_every_spelling_the_formats_use() {
    for (s, h) in [("right-forward", Horizontal::RightForward), ("Right Forward", Horizontal::RightForward), ("leftBack", Horizontal::LeftBackward),
        ("Backward", Horizontal::Backward), ("back", Horizontal::Backward), ("place", Horizontal::Place)] {
        assert_eq!(Horizontal::parse(s), Some(h), "{s}");
    }
    assert_eq!(Horizontal::parse("up"), None);
    assert_eq!(Horizontal::Right.azimuth_deg(), Some(90.0));
    assert_eq!(Horizontal::LeftForward.azimuth_deg(), Some(315.0));
    assert_eq!(Level::parse("Normal"), Some(Level::Middle));
}

use spherebody_core::laban::perform::{perform, PerformOptions};
use spherebody_core::laban::transcribe::{transcribe, TranscribeOptions};

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Mutated corpus scores: every reader returns a score or a one-line located error,
    /// never a panic; what it reads it writes and reads back unchanged.
    #[test]
    fn mutated_scores_never_panic(which in 0usize..3, at in 0usize..100_000, len in 0usize..40, junk in "[<>/a-z0-9\".:\\[\\]{}, -]{0,12}") {
        let text = match which {
            0 => std::fs::read_to_string(&mae_scores()[0]).unwrap(),
            1 => std::fs::read_to_string(&mae_scores()[1]).unwrap(),
            _ => std::fs::read_to_string(common::corpus().join("laban/microsoft/wave_happily.json")).unwrap(),
        };
        let at = at % text.len();
        let at = (0..=at).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        let end = (at + len).min(text.len());
        let end = (end..=text.len()).find(|&i| text.is_char_boundary(i)).unwrap_or(text.len());
        let mutated = format!("{}{}{}", &text[..at], junk, &text[end..]);
        let format = if which < 2 { Format::MaeXml } else { Format::MsJson };
        match laban::parse(&mutated, "m", format) {
            Ok((score, _)) => {
                let (out, _) = laban::write(&score, format).expect("a valid score writes");
                let (again, _) = laban::parse(&out, "again", format).expect("reads back");
                prop_assert_eq!(&again, &score);
                // and is performed, or refused on one line, never a panic
                match perform(&score, common::body(), &PerformOptions { fps: 10.0, untangle: false, level: 0 }) {
                    Ok(p) => {
                        let opts = TranscribeOptions::like(&score);
                        if let Err(e) = transcribe(common::body(), &p.rotations, &p.translations, p.n_frames, p.frame_time_s, &opts) {
                            prop_assert_eq!(e.to_string().lines().count(), 1);
                        }
                    }
                    Err(e) => prop_assert_eq!(e.to_string().lines().count(), 1),
                }
            }
            Err(e) => prop_assert_eq!(e.to_string().lines().count(), 1),
        }
        let _ = mae_xml::parse_mae_xml(&mutated, "m");
        let _ = ms_json::parse_ms_json(&mutated, "m");
    }
}
