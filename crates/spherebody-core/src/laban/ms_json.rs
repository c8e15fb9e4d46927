//! The Microsoft LabanotationSuite gesture JSON (`MSRAbotChatSimulation/data/
//! LabanotationLibrary`): read into a [`Score`] and written from one.
//!
//! A file holds one gesture, `{"name": {"Position0": {...}, "Position1": {...}, ...}}`. Each
//! keyframe has a `start time` in milliseconds (when its pose is reached), a `duration`, a
//! `[direction, level]` pair for `head`, `right elbow`, `right wrist`, `left elbow` and
//! `left wrist`, and `rotation` (`["ToRight", degrees]`). As the suite computes them, the
//! elbow's direction is the upper arm's (shoulder to elbow) and the wrist's the forearm's
//! (elbow to wrist); levels are Low, Normal, High.
//!
//! On the staff: keyframe 0 is the starting position (measure 0); keyframe k ≥ 1 is a
//! symbol per part from keyframe k − 1's time to its own, measured from the first measure
//! (so the gesture's time 1 ms + t is the staff's first measure + t), in beats of 200 ms,
//! five to a measure, as MAE's staves; columns ±8 upper arms, ±9 forearms, 10 the head.
//! `rotation` is read as the body's facing, degrees to the right of where it started: a
//! change between keyframes is a turn in the support column. A keyframe whose start time
//! is missing or not after its predecessor's is skipped with a warning: the suite's own
//! player never reaches it. The keyframes' `duration` field, which that player does not
//! read, is not kept (written as 0, and −1 on the last keyframe, as the suite writes it).

use super::score::*;
use crate::error::{Error, Result};
use serde_json::Value;

pub const UPPER_ARM_COLUMN: i32 = 8;
pub const LOWER_ARM_COLUMN: i32 = 9;
pub const HEAD_COLUMN: i32 = 10;
const BEAT_MS: f64 = 200.0;
const BEATS: u32 = 5;
const START_MS: f64 = 1.0;

/// The gesture's parts in the file's order: key, column.
const PARTS: [(&str, i32); 5] = [
    ("head", HEAD_COLUMN),
    ("right elbow", UPPER_ARM_COLUMN),
    ("right wrist", LOWER_ARM_COLUMN),
    ("left elbow", -UPPER_ARM_COLUMN),
    ("left wrist", -LOWER_ARM_COLUMN),
];

pub fn ms_columns() -> Vec<ColumnDef> {
    let limb = |index: i32, l: Limb| ColumnDef {
        index,
        part: BodyPart { part: Part::Limb(l), side: Some(if index > 0 { Side::Right } else { Side::Left }) },
    };
    vec![
        limb(UPPER_ARM_COLUMN, Limb::UpperArm),
        limb(-UPPER_ARM_COLUMN, Limb::UpperArm),
        limb(LOWER_ARM_COLUMN, Limb::LowerArm),
        limb(-LOWER_ARM_COLUMN, Limb::LowerArm),
        ColumnDef { index: HEAD_COLUMN, part: BodyPart { part: Part::Area(Area::Head), side: None } },
    ]
}

fn perr(origin: &str, path: &str, message: impl Into<String>) -> Error {
    Error::Parse { location: format!("{origin}: {path}"), message: message.into() }
}

/// A field's one value, as the suite writes them: `["500"]` (a string in a list), or a
/// bare string or number.
fn scalar(v: &Value) -> Option<String> {
    match v {
        Value::Array(a) if a.len() == 1 => scalar(&a[0]),
        Value::String(s) => Some(s.trim().to_string()),
        Value::Number(n) => Some(n.to_string()),
        _ => None,
    }
}

/// The largest facing (a hundred turns) and keyframe time (about 11 days) read: beyond them
/// differences of two values lose all their digits, and nothing real comes near.
const MAX_FACING_DEG: f64 = 36_000.0;
const MAX_TIME_MS: f64 = 1e9;

fn number(v: &Value) -> Option<f64> {
    scalar(v)?.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// Reads a LabanotationSuite gesture. Returns the score and the warnings (keyframes
/// skipped); `origin` names the text in messages.
pub fn parse_ms_json(text: &str, origin: &str) -> Result<(Score, Vec<String>)> {
    let root: Value = serde_json::from_str(text)
        .map_err(|e| Error::Parse { location: format!("{origin}:{}:{}", e.line(), e.column()), message: format!("not JSON: {e}") })?;
    let Value::Object(top) = &root else {
        return Err(perr(origin, "$", "expected an object {\"gesture name\": {\"Position0\": …}}"));
    };
    if top.len() != 1 {
        return Err(perr(origin, "$", format!("expected one gesture, found {} entries", top.len())));
    }
    let (name, gesture) = top.iter().next().expect("one entry");
    let gpath = format!("$.{}", serde_json::to_string(name).unwrap_or_default());
    let Value::Object(frames) = gesture else {
        return Err(perr(origin, &gpath, "expected an object of keyframes Position0, Position1, …"));
    };
    let mut keyed = Vec::with_capacity(frames.len());
    for (k, v) in frames {
        let n = k.strip_prefix("Position").and_then(|s| s.parse::<u32>().ok());
        let Some(n) = n else {
            return Err(perr(origin, &format!("{gpath}.{k}"), "expected keyframes named Position0, Position1, …"));
        };
        keyed.push((n, k.as_str(), v));
    }
    keyed.sort_by_key(|e| e.0);
    let mut warnings = Vec::new();
    // (time ms, directions per part, facing)
    let mut poses: Vec<(f64, [(Horizontal, Level); 5], f64)> = Vec::new();
    for (_, key, frame) in keyed {
        let path = format!("{gpath}.{key}");
        let Value::Object(f) = frame else {
            return Err(perr(origin, &path, "expected an object with start time, duration, head, elbows, wrists and rotation"));
        };
        let mut dirs = [(Horizontal::Place, Level::Low); 5];
        for (i, (part, _)) in PARTS.iter().enumerate() {
            let p = format!("{path}.{}", serde_json::to_string(part).unwrap_or_default());
            let pair = f.get(*part).ok_or_else(|| perr(origin, &path, format!("missing \"{part}\"")))?;
            let arr = pair.as_array().filter(|a| a.len() == 2).ok_or_else(|| perr(origin, &p, "expected [direction, level]"))?;
            let (d, l) = (scalar(&arr[0]).unwrap_or_default(), scalar(&arr[1]).unwrap_or_default());
            let h = Horizontal::parse(&d).ok_or_else(|| {
                perr(origin, &format!("{p}[0]"), format!("unknown direction '{d}'; expected Place, Forward, Right Forward, Right, Right Backward, Backward, Left Backward, Left or Left Forward"))
            })?;
            let lv = Level::parse(&l).ok_or_else(|| perr(origin, &format!("{p}[1]"), format!("unknown level '{l}'; expected Low, Normal or High")))?;
            dirs[i] = (h, lv);
        }
        let facing = match f.get("rotation") {
            None => 0.0,
            Some(r) => {
                let arr = r.as_array().filter(|a| a.len() == 2).ok_or_else(|| perr(origin, &format!("{path}.rotation"), "expected [\"ToRight\" or \"ToLeft\", degrees]"))?;
                let way = scalar(&arr[0]).unwrap_or_default();
                let deg = number(&arr[1]).filter(|d| d.abs() <= MAX_FACING_DEG).ok_or_else(|| perr(origin, &format!("{path}.rotation[1]"), format!("expected a number of degrees within ±{MAX_FACING_DEG}")))?;
                match way.to_ascii_lowercase().as_str() {
                    "toright" => deg,
                    "toleft" => -deg,
                    _ => return Err(perr(origin, &format!("{path}.rotation[0]"), format!("expected ToRight or ToLeft, got '{way}'"))),
                }
            }
        };
        let time = match f.get("start time") {
            None => {
                warnings.push(format!("{origin}: {path}: no start time; keyframe skipped (the suite's player never reaches it)"));
                continue;
            }
            Some(t) => number(t).filter(|t| t.abs() <= MAX_TIME_MS).ok_or_else(|| perr(origin, &format!("{path}.\"start time\""), format!("expected a time in milliseconds within ±{MAX_TIME_MS}")))?,
        };
        if let Some(&(prev, _, _)) = poses.last() {
            if time <= prev {
                warnings.push(format!(
                    "{origin}: {path}: start time {time} ms is not after the previous keyframe's {prev} ms; keyframe skipped (the suite's player never reaches it)"
                ));
                continue;
            }
        }
        poses.push((time, dirs, facing));
    }
    if poses.is_empty() {
        return Err(perr(origin, &gpath, "no keyframe with a start time"));
    }
    let t0 = poses[0].0;
    let to_beats = |ms: f64| round_beats((ms - t0) / BEAT_MS + BEATS as f64);
    let mut movements = Vec::new();
    for (k, (time, dirs, facing)) in poses.iter().enumerate() {
        let (start, end) = if k == 0 { (0.0, 1.0) } else { (to_beats(poses[k - 1].0), to_beats(*time)) };
        let measure = if k == 0 { 0 } else { (start / BEATS as f64).floor() as u32 };
        let beat = round_beats(start - (measure * BEATS) as f64);
        let duration = round_beats(end - start);
        for (i, (_, column)) in PARTS.iter().enumerate() {
            let (horizontal, level) = dirs[i];
            movements.push(Movement { column: *column, measure, beat, duration, hold: false, symbol: Symbol::Direction { horizontal, level } });
        }
        // turns in microdegrees, so that a facing written back reads as the same turns
        let turn = ((if k == 0 { *facing } else { facing - poses[k - 1].2 }) * 1e6).round() / 1e6;
        if turn != 0.0 {
            movements.push(Movement { column: 1, measure, beat, duration, hold: false, symbol: Symbol::Turn { clockwise: turn > 0.0, degrees: Some(turn.abs()) } });
        }
    }
    let last = poses.last().expect("a keyframe").0;
    let measures = (((last - t0) / BEAT_MS) / BEATS as f64).ceil().max(1.0) as u32;
    let score = Score {
        title: name.clone(),
        authors: Vec::new(),
        description: String::new(),
        measures,
        beat_duration_s: BEAT_MS / 1e3,
        beats_per_measure: BEATS,
        columns: ms_columns(),
        movements,
    };
    Ok((score, warnings))
}

fn round_beats(b: f64) -> f64 {
    (b * 1e6).round() / 1e6
}

fn ms_names(h: Horizontal, l: Level) -> (&'static str, &'static str) {
    let d = match h {
        Horizontal::Place => "Place",
        Horizontal::Forward => "Forward",
        Horizontal::RightForward => "Right Forward",
        Horizontal::Right => "Right",
        Horizontal::RightBackward => "Right Backward",
        Horizontal::Backward => "Backward",
        Horizontal::LeftBackward => "Left Backward",
        Horizontal::Left => "Left",
        Horizontal::LeftForward => "Left Forward",
    };
    let l = match l {
        Level::Low => "Low",
        Level::Middle => "Normal",
        Level::High => "High",
    };
    (d, l)
}

/// Which of the gesture's five parts a score column drives: upper arm and forearm columns
/// their part, whole-arm columns both (a straight arm), the head its own.
fn gesture_parts(score: &Score, column: i32) -> Vec<usize> {
    let Some(bp) = score.column_part(column) else { return Vec::new() };
    let right = bp.side == Some(Side::Right);
    let (upper, lower) = if right { (1, 2) } else { (3, 4) };
    match bp.part {
        Part::Area(Area::Head) => vec![0],
        Part::Limb(Limb::UpperArm) | Part::Extremity(Extremity::Elbow) if bp.side.is_some() => vec![upper],
        Part::Limb(Limb::LowerArm) | Part::Extremity(Extremity::Wrist) if bp.side.is_some() => vec![lower],
        Part::Limb(Limb::Arm) | Part::Extremity(Extremity::Hand) | Part::Extremity(Extremity::Fingers) if bp.side.is_some() => vec![upper, lower],
        _ => Vec::new(),
    }
}

/// Writes a score as a LabanotationSuite gesture: a keyframe at the starting position and
/// at every time a head or arm symbol ends, each part holding its last direction (the
/// arms hanging, the head forward, until their first symbol). Returns the text and what
/// the format could not hold (symbols of other parts).
pub fn write_ms_json(score: &Score) -> (String, Vec<String>) {
    let mut warnings = Vec::new();
    let mut events: Vec<(f64, Vec<usize>, Symbol)> = Vec::new(); // (end beat, parts, symbol)
    let mut dropped = 0usize;
    for m in &score.movements {
        let end = if m.measure == 0 { 0.0 } else { score.start_beat(m) + m.duration };
        match m.symbol {
            Symbol::Direction { .. } => {
                let parts = gesture_parts(score, m.column);
                if parts.is_empty() {
                    dropped += 1;
                } else {
                    events.push((end, parts, m.symbol));
                }
            }
            Symbol::Turn { .. } => {
                if score.column_part(m.column).map(|p| p.part) == Some(Part::Support) {
                    events.push((end, Vec::new(), m.symbol));
                } else {
                    dropped += 1;
                }
            }
        }
    }
    if dropped > 0 {
        warnings.push(format!("{dropped} symbols of parts other than the head and arms (or turns of a single part) have no place in the LabanotationSuite format and were not written"));
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut times: Vec<f64> = vec![0.0];
    for e in &events {
        if e.0 > *times.last().expect("one") + 1e-9 {
            times.push(e.0);
        }
    }
    let mut state = [(Horizontal::Forward, Level::Middle), (Horizontal::Place, Level::Low), (Horizontal::Place, Level::Low), (Horizontal::Place, Level::Low), (Horizontal::Place, Level::Low)];
    let mut facing = 0.0;
    let mut next = 0;
    let mut out = String::from("{\n");
    out.push_str(&format!("    {}: {{\n", serde_json::to_string(if score.title.is_empty() { "untitled" } else { &score.title }).unwrap_or_default()));
    let first_beats = score.beats_per_measure as f64;
    for (k, &t) in times.iter().enumerate() {
        while next < events.len() && events[next].0 <= t + 1e-9 {
            let (_, parts, symbol) = &events[next];
            match *symbol {
                Symbol::Direction { horizontal, level } => parts.iter().for_each(|&p| state[p] = (horizontal, level)),
                Symbol::Turn { clockwise, degrees } => {
                    facing += degrees.unwrap_or(90.0) * if clockwise { 1.0 } else { -1.0 };
                    facing = (facing * 1e6).round() / 1e6;
                }
            }
            next += 1;
        }
        let ms = if k == 0 { START_MS } else { START_MS + (t - first_beats) * score.beat_duration_s * 1e3 };
        let ms = ms.max(START_MS + k as f64); // strictly increasing, whatever the staff
        out.push_str(&format!("        \"Position{k}\": {{\n"));
        out.push_str(&format!("            \"start time\": [\n                \"{}\"\n            ], \n", fmt_ms(ms)));
        let dur = if k + 1 == times.len() { "-1" } else { "0" };
        out.push_str(&format!("            \"duration\": [\n                \"{dur}\"\n            ], \n"));
        for (i, (key, _)) in PARTS.iter().enumerate() {
            let (d, l) = ms_names(state[i].0, state[i].1);
            out.push_str(&format!("            \"{key}\": [\n                \"{d}\", \n                \"{l}\"\n            ], \n"));
        }
        out.push_str(&format!("            \"rotation\": [\n                \"ToRight\", \n                \"{}\"\n            ]\n", fmt_ms(facing)));
        out.push_str(if k + 1 == times.len() { "        }\n" } else { "        }, \n" });
    }
    out.push_str("    }\n}\n");
    (out, warnings)
}

fn fmt_ms(v: f64) -> String {
    let r = (v * 1e6).round() / 1e6;
    if r == r.round() {
        format!("{}", r as i64)
    } else {
        format!("{r}")
    }
}
