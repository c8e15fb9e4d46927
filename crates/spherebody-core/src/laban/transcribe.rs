//! Transcription: a motion of the body read back as a score (movement → notation).
//!
//! Per part (an arm, upper arm, forearm, leg, thigh, lower leg or the head, as the staff's
//! columns name them) its direction in the standard cross (`observe`) is followed frame by
//! frame; its speed is read lightly smoothed (a 0.1 s window) against a capture's jitter,
//! its direction class unsmoothed. The part *moves*
//! while its direction turns faster than [`REST_DEG_S`]; a movement ends where it
//! settles — it comes to rest, or slows to under a third of its speed on both sides (one
//! movement flowing into the next). A movement that turns the part by at least half the
//! notation's spacing (22.5°) and ends nearer another direction than the part's last
//! symbol's is a symbol: the nearest of the 26 directions at its end, from where it began
//! to where it settled. What a part points to when the first measure begins is its
//! starting position. Turns of the whole body are read the same way from the facing, to
//! the whole degree (turns under 5° are sway), in the support column.
//!
//! Two ways of writing: symbols where each part moves (a notator's staff, MAE's), or
//! *keyframes* (the LabanotationSuite's): times where any part settles, settles within
//! half a beat of each other read as one, every part written at each.

use super::concepts::{piece_of, Piece};
use super::observe::{nearest, Parts, Posed, Poser};
use super::score::*;
use crate::error::{Error, Result};
use crate::model::BodyModel;
use glam::{DQuat, DVec3};

/// A part at rest turns slower than this (degrees a second: 45° takes three seconds).
pub const REST_DEG_S: f64 = 15.0;
/// The least turn a symbol records: half the directions' spacing.
pub const LEAST_TURN_DEG: f64 = 22.5;
/// The least turn of the whole body recorded (degrees; written to the whole degree: the
/// LabanotationSuite writes turns in degrees, not eighths).
pub const LEAST_FACING_DEG: f64 = 5.0;

/// What to write: the staff's timing, its columns (the parts to transcribe: a definition
/// per column, or a default column ±2 legs, ±4 arms), and whether as keyframes.
#[derive(Debug, Clone)]
pub struct TranscribeOptions {
    pub title: String,
    pub beats_per_measure: u32,
    pub beat_duration_s: f64,
    pub columns: Vec<ColumnDef>,
    pub keyframes: bool,
    /// Read the whole body's turns (support column).
    pub turns: bool,
}

impl TranscribeOptions {
    /// A LabanotationSuite gesture's staff: head, upper arms and forearms, keyframes,
    /// five beats of 0.2 s to a measure.
    pub fn gesture(title: &str) -> TranscribeOptions {
        TranscribeOptions { title: title.into(), beats_per_measure: 5, beat_duration_s: 0.2, columns: super::ms_json::ms_columns(), keyframes: true, turns: true }
    }

    /// The staff `score` is written on: its timing, its columns that hold direction
    /// symbols, keyframes if every one of its symbols ends with one of each of those
    /// columns, turns if it has any.
    pub fn like(score: &Score) -> TranscribeOptions {
        let mut columns: Vec<ColumnDef> = Vec::new();
        for m in &score.movements {
            if let (Symbol::Direction { .. }, Some(part)) = (m.symbol, score.column_part(m.column)) {
                if !columns.iter().any(|c| c.index == m.column) && piece_of(part.part).is_some() {
                    columns.push(ColumnDef { index: m.column, part });
                }
            }
        }
        columns.sort_by_key(|c| c.index);
        let ends = |c: i32| -> Vec<i64> {
            let mut v: Vec<i64> = score.movements.iter().filter(|m| m.column == c && m.measure > 0).map(|m| ((score.start_beat(m) + m.duration) * 1e3).round() as i64).collect();
            v.sort_unstable();
            v
        };
        let keyframes = columns.len() > 1 && columns.iter().all(|c| ends(c.index) == ends(columns[0].index));
        let turns = score.movements.iter().any(|m| matches!(m.symbol, Symbol::Turn { .. }));
        TranscribeOptions { title: score.title.clone(), beats_per_measure: score.beats_per_measure, beat_duration_s: score.beat_duration_s, columns, keyframes, turns }
    }
}

/// A settled movement of one part.
#[derive(Debug, Clone, Copy)]
struct Settle {
    start: usize,
    end: usize,
}

/// Frames where the signal `speed` (per frame) comes to rest or slows between two peaks.
fn settles(speed: &[f64], values_turn: impl Fn(usize, usize) -> f64) -> Vec<Settle> {
    let n = speed.len();
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        if speed[i] <= REST_DEG_S {
            i += 1;
            continue;
        }
        let a = i;
        while i < n && speed[i] > REST_DEG_S {
            i += 1;
        }
        // a movement starts and ends where it is all but still (a fifth of the rest speed),
        // not where it crosses the rest speed: a slow approach to the end is part of it
        // while it keeps slowing down (a capture's drift at rest is not)
        let still = REST_DEG_S / 5.0;
        let mut a = a;
        while a > 0 && speed[a - 1] > still && speed[a - 1] <= REST_DEG_S && speed[a - 1] <= speed[a] {
            a -= 1;
        }
        let mut b = i.min(n - 1);
        let cap = b + (b - a);
        while b + 1 < n && b < cap && speed[b] > still && speed[b] <= REST_DEG_S && speed[b + 1] <= speed[b] {
            b += 1;
        }
        i = b.max(i);
        // split the run where it slows to under a third of the peaks on both sides
        let mut cuts = vec![a];
        let mut k = a + 1;
        while k + 1 < b {
            if speed[k] <= speed[k - 1] && speed[k] <= speed[k + 1] {
                let before = speed[*cuts.last().expect("a cut")..k].iter().copied().fold(0.0, f64::max);
                let after = speed[k..b].iter().copied().fold(0.0, f64::max);
                if speed[k] < before.min(after) / 3.0 {
                    cuts.push(k);
                }
            }
            k += 1;
        }
        cuts.push(b);
        for w in cuts.windows(2) {
            let (s, e) = (w[0].saturating_sub(usize::from(w[0] == a)), w[1]);
            if values_turn(s, e) >= LEAST_TURN_DEG {
                out.push(Settle { start: s, end: e });
            }
        }
    }
    out
}

fn speeds(n: usize, dt: f64, angle: impl Fn(usize, usize) -> f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if b > a { angle(a, b) / ((b - a) as f64 * dt) } else { 0.0 }
        })
        .collect()
}

fn smooth(d: &[DVec3], half: usize) -> Vec<DVec3> {
    (0..d.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(d.len()));
            d[a..b].iter().copied().sum::<DVec3>().normalize_or(d[i])
        })
        .collect()
}

/// A transcription: the score, and per symbol the angle between the part at its end and
/// the direction written (how far the movement was from the nearest class).
#[derive(Debug, Clone)]
pub struct Transcription {
    pub score: Score,
    pub class_angle_deg: Vec<f64>,
}

/// Transcribes `n` frames of parent-relative rotations (`rotations[f * J + j]`, the
/// root's translation in `translations[f * J]`, or none), `frame_time_s` apart.
pub fn transcribe(model: &BodyModel, rotations: &[DQuat], translations: &[DVec3], n: usize, frame_time_s: f64, opts: &TranscribeOptions) -> Result<Transcription> {
    let nj = model.n_joints();
    if n == 0 || rotations.len() != n * nj || !(translations.is_empty() || translations.len() == n * nj) {
        return Err(Error::value(format!("transcribe: expected {n} × {nj} rotations (and translations), at least one frame")));
    }
    if !(frame_time_s.is_finite() && frame_time_s > 0.0) || !(opts.beat_duration_s.is_finite() && opts.beat_duration_s > 0.0) || opts.beats_per_measure == 0 {
        return Err(Error::value("transcribe: the frame time and the beat must be positive, a measure at least one beat"));
    }
    let parts = Parts::new(model)?;
    let mut pieces: Vec<(i32, Piece, Option<Side>)> = Vec::new();
    for c in &opts.columns {
        match piece_of(c.part.part) {
            Some(p) if p == Piece::Head || c.part.side.is_some() => pieces.push((c.index, p, c.part.side)),
            _ => return Err(Error::value(format!("transcribe: column {}: the {} is not a part transcription reads", c.index, c.part.describe()))),
        }
    }
    let mut poser = Poser::new(model)?;
    let posed: Vec<Posed> = (0..n)
        .map(|f| poser.pose(model, &rotations[f * nj..(f + 1) * nj], if translations.is_empty() { DVec3::ZERO } else { translations[f * nj] }))
        .collect::<Result<_>>()?;
    let half = ((0.05 / frame_time_s).round() as usize).max(0);
    let dt = frame_time_s;
    let beat = opts.beat_duration_s;
    let first = opts.beats_per_measure as f64 * beat; // the first measure's time
    let first_frame = ((first / dt).round() as usize).min(n - 1);
    let to_beats = |t: f64| (t / beat * 1e3).round() / 1e3;
    let place = |t0: f64, t1: f64| -> (u32, f64, f64) {
        let (b0, b1) = (to_beats(t0.max(first)), to_beats(t1.max(first)));
        let measure = (b0 / opts.beats_per_measure as f64).floor().max(1.0) as u32;
        (measure, ((b0 - (measure * opts.beats_per_measure) as f64) * 1e3).round() / 1e3, ((b1 - b0) * 1e3).round() / 1e3)
    };
    let mut movements = Vec::new();
    let mut class_angle = Vec::new();
    // per part: directions, settles (as symbols: end frame, class)
    let mut symbols: Vec<Vec<(usize, usize, (Horizontal, Level))>> = Vec::new();
    let mut dirs_all = Vec::new();
    for &(_, piece, side) in &pieces {
        let raw: Vec<DVec3> = posed.iter().map(|p| parts.direction(model, p, piece, side)).collect();
        let d = smooth(&raw, half);
        let sp = speeds(n, dt, |a, b| d[a].angle_between(d[b]).to_degrees());
        let mut current = nearest(raw[first_frame]).0;
        let mut mine = Vec::new();
        for s in settles(&sp, |a, b| d[a].angle_between(d[b]).to_degrees()) {
            if s.end <= first_frame {
                continue;
            }
            let c = nearest(raw[s.end]).0;
            if c != current {
                mine.push((s.start, s.end, c));
                current = c;
            }
        }
        symbols.push(mine);
        // the class is the part's own direction at the frame, unsmoothed
        dirs_all.push(raw);
    }
    let push = |movements: &mut Vec<Movement>, class_angle: &mut Vec<f64>, column: i32, m: (u32, f64, f64), c: (Horizontal, Level), d: DVec3| {
        movements.push(Movement { column, measure: m.0, beat: m.1, duration: m.2, hold: false, symbol: Symbol::Direction { horizontal: c.0, level: c.1 } });
        class_angle.push(super::concepts::direction_vector(c.0, c.1).angle_between(d).to_degrees());
    };
    // the starting position
    for (k, &(column, _, _)) in pieces.iter().enumerate() {
        let d = dirs_all[k][first_frame.min(symbols[k].first().map_or(first_frame, |s| s.0))];
        push(&mut movements, &mut class_angle, column, (0, 0.0, opts.beats_per_measure as f64), nearest(d).0, d);
    }
    if opts.keyframes {
        let mut ends: Vec<usize> = symbols.iter().flatten().map(|s| s.1).collect();
        ends.sort_unstable();
        let mut keys: Vec<usize> = Vec::new();
        for e in ends {
            match keys.last_mut() {
                Some(k) if (e - *k) as f64 * dt < beat / 2.0 => *k = e,
                _ => keys.push(e),
            }
        }
        let mut prev = first;
        for &key in &keys {
            let t = key as f64 * dt;
            for (k, &(column, _, _)) in pieces.iter().enumerate() {
                let d = dirs_all[k][key];
                push(&mut movements, &mut class_angle, column, place(prev, t), nearest(d).0, d);
            }
            prev = t;
        }
    } else {
        for (k, &(column, _, _)) in pieces.iter().enumerate() {
            for &(s, e, c) in &symbols[k] {
                push(&mut movements, &mut class_angle, column, place(s as f64 * dt, e as f64 * dt), c, dirs_all[k][e]);
            }
        }
    }
    if opts.turns {
        let mut yaw: Vec<f64> = posed.iter().map(|p| p.body.to_euler(glam::EulerRot::ZYX).0.to_degrees()).collect();
        for i in 1..n {
            while yaw[i] - yaw[i - 1] > 180.0 {
                yaw[i] -= 360.0;
            }
            while yaw[i] - yaw[i - 1] < -180.0 {
                yaw[i] += 360.0;
            }
        }
        let y = yaw.clone();
        let sp = speeds(n, dt, |a, b| (y[b] - y[a]).abs());
        for s in settles(&sp, |a, b| (y[b] - y[a]).abs() * LEAST_TURN_DEG / LEAST_FACING_DEG) {
            if s.end <= first_frame {
                continue;
            }
            // to the right is clockwise seen from above: the facing's yaw decreasing
            let turn = (yaw[s.start] - yaw[s.end]).round();
            if turn.abs() >= LEAST_FACING_DEG {
                let m = place(s.start as f64 * dt, s.end as f64 * dt);
                movements.push(Movement { column: 1, measure: m.0, beat: m.1, duration: m.2, hold: false, symbol: Symbol::Turn { clockwise: turn > 0.0, degrees: Some(turn.abs()) } });
                class_angle.push(((yaw[s.start] - yaw[s.end]).abs() - turn.abs()).abs());
            }
        }
    }
    let bar = opts.beats_per_measure as f64 * beat;
    let last_end = movements.iter().map(|m| (m.measure as f64 * opts.beats_per_measure as f64 + m.beat + m.duration) * beat).fold(0.0, f64::max);
    let measures = ((last_end.max((n - 1) as f64 * dt) / bar).ceil() as u32).saturating_sub(1).max(1);
    let columns = opts.columns.iter().copied().filter(|c| !matches!((c.index.abs(), c.part.part), (2, Part::Limb(Limb::Leg)) | (4, Part::Limb(Limb::Arm)))).collect();
    let score = Score {
        title: opts.title.clone(),
        authors: vec!["spherebody transcribe".into()],
        description: String::new(),
        measures,
        beat_duration_s: beat,
        beats_per_measure: opts.beats_per_measure,
        columns,
        movements,
    };
    score.validate("transcription")?;
    Ok(Transcription { score, class_angle_deg: class_angle })
}

/// How far one score agrees with another: per body part, its symbols in order (a symbol
/// repeating the part's last one is a hold, not counted), matched when the same symbol
/// ends within `beat_tolerance` beats.
#[derive(Debug, Clone, Default)]
pub struct Agreement {
    pub symbols: usize,
    pub matched: usize,
    /// The reference's symbols with no match, and the other's with none.
    pub missing: Vec<String>,
    pub extra: Vec<String>,
}

fn sequences(score: &Score) -> Vec<(String, Vec<(f64, Symbol)>)> {
    let mut order: Vec<&Movement> = score.movements.iter().collect();
    order.sort_by(|a, b| (score.start_beat(a) + a.duration).total_cmp(&(score.start_beat(b) + b.duration)));
    let mut out: Vec<(String, Vec<(f64, Symbol)>)> = Vec::new();
    for m in order {
        let Some(part) = score.column_part(m.column) else { continue };
        let name = part.describe();
        let end = if m.measure == 0 { 0.0 } else { score.start_beat(m) + m.duration };
        let k = match out.iter().position(|(n, _)| *n == name) {
            Some(k) => k,
            None => {
                out.push((name, Vec::new()));
                out.len() - 1
            }
        };
        let seq = &mut out[k].1;
        let repeat = matches!(m.symbol, Symbol::Direction { .. }) && seq.iter().rev().find(|s| matches!(s.1, Symbol::Direction { .. })).is_some_and(|s| s.1 == m.symbol);
        if !repeat {
            seq.push((end, m.symbol));
        }
    }
    out
}

fn describe(part: &str, end: f64, s: Symbol) -> String {
    let what = match s {
        Symbol::Direction { horizontal, level } => format!("{} {}", horizontal.name(), level.name()),
        Symbol::Turn { clockwise, degrees } => format!("turn {} {}°", if clockwise { "right" } else { "left" }, degrees.unwrap_or(90.0)),
    };
    format!("{part} {what} ending at beat {end:.2}")
}

/// The same symbol: a direction exactly, a turn the same way to within 2.5°.
fn same(a: Symbol, b: Symbol) -> bool {
    match (a, b) {
        (Symbol::Turn { clockwise: ca, degrees: da }, Symbol::Turn { clockwise: cb, degrees: db }) => ca == cb && (da.unwrap_or(90.0) - db.unwrap_or(90.0)).abs() <= 2.5,
        _ => a == b,
    }
}

/// The agreement of `other` with `reference`.
pub fn agreement(reference: &Score, other: &Score, beat_tolerance: f64) -> Agreement {
    let (a, b) = (sequences(reference), sequences(other));
    let mut out = Agreement::default();
    for (part, seq) in &a {
        let theirs: &[(f64, Symbol)] = b.iter().find(|(n, _)| n == part).map_or(&[], |(_, s)| s);
        let mut used = vec![false; theirs.len()];
        let mut from = 0;
        for &(end, sym) in seq {
            out.symbols += 1;
            let hit = (from..theirs.len()).find(|&i| !used[i] && same(theirs[i].1, sym) && (theirs[i].0 - end).abs() <= beat_tolerance);
            match hit {
                Some(i) => {
                    used[i] = true;
                    from = i + 1;
                    out.matched += 1;
                }
                None => out.missing.push(describe(part, end, sym)),
            }
        }
        out.extra.extend(theirs.iter().zip(&used).filter(|(_, u)| !**u).map(|((e, s), _)| describe(part, *e, *s)));
    }
    for (part, seq) in &b {
        if !a.iter().any(|(n, _)| n == part) {
            out.extra.extend(seq.iter().map(|(e, s)| describe(part, *e, *s)));
        }
    }
    out
}
