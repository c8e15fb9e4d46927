//! The score drawn as a notator writes it (SVG): a vertical staff read from the bottom
//! up, the centre line and the two staff lines, a bar line at each measure and the
//! double bar line after the starting position, one column per body part (the part named
//! beneath it), and each symbol as long as its duration.
//!
//! The direction symbols' shapes follow Hutchinson Guest (*Labanotation*, 4th ed., ch. 2,
//! 4): place a rectangle; forward and backward a rectangle with a tab on top or beneath
//! (on the side away from the centre line); right and left a wedge pointing that way; the
//! diagonals a rectangle with the corner of that direction cut away. Their level is their
//! shading: high hatched, middle a dot, low filled. A turn is the turn sign (a rectangle
//! with slanted ends, slanting up to the right for clockwise), its degrees beside it.
//! Pre-signs are written as the part's name at the column's foot. The SVG's `data-*`
//! attributes give the staff's geometry (`data-beat-px`, `data-origin-y`) so that a page
//! can draw a playhead over it.

use super::score::*;
use std::fmt::Write;

/// Pixels per column and per beat.
const COL: f64 = 22.0;
const BEAT: f64 = 28.0;
const MARGIN: f64 = 30.0;
const LABEL: f64 = 64.0;

/// Where each column is drawn: the staff's own (±1 support, ±2 legs, ±3) in place, the
/// others outside the staff lines one after another in the order of their numbers, as a
/// notator adds columns for the parts a score uses.
struct Slots(Vec<(i32, f64)>);

impl Slots {
    fn new(columns: &[i32]) -> Slots {
        let mut v = Vec::new();
        for sign in [-1, 1] {
            let mut next = 4.0;
            let mut side: Vec<i32> = columns.iter().copied().filter(|c| c.signum() == sign).collect();
            side.sort_by_key(|c| c.abs());
            for c in side {
                let slot = if c.abs() <= 3 { c.abs() as f64 } else { next };
                if c.abs() > 3 {
                    next += 1.0;
                }
                v.push((c, sign as f64 * slot));
            }
        }
        Slots(v)
    }

    fn reach(&self) -> f64 {
        self.0.iter().map(|s| s.1.abs()).fold(3.0, f64::max)
    }

    fn x(&self, centre: f64, column: i32) -> f64 {
        let slot = self.0.iter().find(|s| s.0 == column).map_or(column as f64, |s| s.1);
        centre + (slot - 0.5 * slot.signum()) * COL
    }
}

/// The direction symbol's outline in a box (x, y top, w, h).
fn outline(h: Horizontal, right_side: bool, x: f64, y: f64, w: f64, hh: f64) -> String {
    let (l, r, t, b) = (x, x + w, y, y + hh);
    let tab = (hh * 0.25).min(8.0);
    let pts: Vec<(f64, f64)> = match h {
        Horizontal::Place => vec![(l, t), (r, t), (r, b), (l, b)],
        // the tab on the side away from the centre line
        Horizontal::Forward if right_side => vec![(l, t + tab), (l + w / 2.0, t + tab), (l + w / 2.0, t), (r, t), (r, b), (l, b)],
        Horizontal::Forward => vec![(l, t), (l + w / 2.0, t), (l + w / 2.0, t + tab), (r, t + tab), (r, b), (l, b)],
        Horizontal::Backward if right_side => vec![(l, t), (r, t), (r, b), (l + w / 2.0, b), (l + w / 2.0, b - tab), (l, b - tab)],
        Horizontal::Backward => vec![(l, t), (r, t), (r, b - tab), (l + w / 2.0, b - tab), (l + w / 2.0, b), (l, b)],
        Horizontal::Right => vec![(l, t), (r, t + hh / 2.0), (l, b)],
        Horizontal::Left => vec![(r, t), (r, b), (l, t + hh / 2.0)],
        Horizontal::RightForward => vec![(l, t), (r - w * 0.6, t), (r, t + w * 0.6), (r, b), (l, b)],
        Horizontal::LeftForward => vec![(l + w * 0.6, t), (r, t), (r, b), (l, b), (l, t + w * 0.6)],
        Horizontal::RightBackward => vec![(l, t), (r, t), (r, b - w * 0.6), (r - w * 0.6, b), (l, b)],
        Horizontal::LeftBackward => vec![(l, t), (r, t), (r, b), (l + w * 0.6, b), (l, b - w * 0.6)],
    };
    pts.iter().map(|(a, b)| format!("{a:.1},{b:.1}")).collect::<Vec<_>>().join(" ")
}

/// The score as an SVG document.
pub fn staff_svg(score: &Score) -> String {
    let bpm = score.beats_per_measure as f64;
    let total_beats = score.duration_s() / score.beat_duration_s;
    let mut columns: Vec<i32> = score.movements.iter().map(|m| m.column).chain(score.columns.iter().map(|c| c.index)).collect();
    columns.extend([-3, 3]);
    columns.sort_unstable();
    columns.dedup();
    let slots = Slots::new(&columns);
    let reach = slots.reach();
    let width = 2.0 * (reach * COL + MARGIN);
    let centre = width / 2.0;
    let height = total_beats * BEAT + LABEL + 2.0 * MARGIN;
    let origin = height - LABEL - MARGIN; // y of beat 0
    let y_of = |beat: f64| origin - beat * BEAT;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" data-beat-px="{BEAT}" data-origin-y="{origin:.1}" data-beat-s="{}" font-family="sans-serif" font-size="9">"##,
        score.beat_duration_s
    );
    let _ = writeln!(s, r##"<title>{}</title>"##, xml_escape(if score.title.is_empty() { "untitled" } else { &score.title }));
    s.push_str(r##"<defs><pattern id="high" width="4" height="4" patternUnits="userSpaceOnUse" patternTransform="rotate(45)"><line x1="0" y1="0" x2="0" y2="4" stroke="black" stroke-width="1.4"/></pattern></defs>"##);
    s.push('\n');
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="white"/>"##);
    // staff lines: the centre and the outer lines (between the leg and arm columns)
    for x in [centre - 3.0 * COL, centre, centre + 3.0 * COL] {
        let _ = writeln!(s, r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="black" stroke-width="1"/>"##, y_of(0.0), y_of(total_beats));
    }
    let (x0, x1) = (centre - 3.0 * COL, centre + 3.0 * COL);
    for m in 0..=(total_beats / bpm).ceil() as u32 {
        let y = y_of(m as f64 * bpm);
        let _ = writeln!(s, r##"<line x1="{x0:.1}" y1="{y:.1}" x2="{x1:.1}" y2="{y:.1}" stroke="black" stroke-width="{}"/>"##, if m == 0 { 2.0 } else { 0.8 });
        if m == 1 {
            let _ = writeln!(s, r##"<line x1="{x0:.1}" y1="{:.1}" x2="{x1:.1}" y2="{:.1}" stroke="black" stroke-width="2"/>"##, y - 3.0, y - 3.0);
        }
        if m >= 1 && (m as f64) * bpm < total_beats {
            // measure numbers at the staff's left edge, clear of the columns
            let _ = writeln!(s, r##"<text x="4" y="{:.1}" fill="#555">{m}</text>"##, y - 4.0);
        }
    }
    for &c in &columns {
        let name = score.column_part(c).map(|p| p.describe()).unwrap_or_default();
        if name.is_empty() {
            continue;
        }
        let x = slots.x(centre, c);
        let _ = writeln!(
            s,
            r##"<text x="{x:.1}" y="{:.1}" text-anchor="end" transform="rotate(-60 {x:.1} {:.1})">{}</text>"##,
            origin + 12.0,
            origin + 12.0,
            xml_escape(&name)
        );
    }
    for m in &score.movements {
        let (start, dur) = if m.measure == 0 { (0.5, bpm - 1.5) } else { (score.start_beat(m), m.duration.max(0.3)) };
        let (x, w) = (slots.x(centre, m.column) - COL * 0.35, COL * 0.7);
        let (y, h) = (y_of(start + dur), dur * BEAT);
        let right = m.column > 0;
        match m.symbol {
            Symbol::Direction { horizontal, level } => {
                let fill = match level {
                    Level::High => "url(#high)",
                    Level::Middle => "white",
                    Level::Low => "black",
                };
                let _ = writeln!(
                    s,
                    r##"<polygon class="symbol" data-start-s="{:.3}" points="{}" fill="{fill}" stroke="black" stroke-width="1"><title>{} {} {}</title></polygon>"##,
                    start * score.beat_duration_s,
                    outline(horizontal, right, x, y, w, h),
                    score.column_part(m.column).map(|p| p.describe()).unwrap_or_default(),
                    horizontal.name(),
                    level.name()
                );
                if level == Level::Middle {
                    let _ = writeln!(s, r##"<circle cx="{:.1}" cy="{:.1}" r="2" fill="black"/>"##, x + w / 2.0, y + h / 2.0);
                }
            }
            Symbol::Turn { clockwise, degrees } => {
                let k = w * 0.5;
                let (a, b) = if clockwise { (k, 0.0) } else { (0.0, k) };
                let _ = writeln!(
                    s,
                    r##"<polygon class="symbol" points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="white" stroke="black"/>"##,
                    x, y + b, x + w, y + a, x + w, y + h - b, x, y + h - a
                );
                if let Some(d) = degrees {
                    let _ = writeln!(s, r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{d:.0}°</text>"##, x + w / 2.0, y + h / 2.0 + 3.0);
                }
            }
        }
        if m.hold {
            let _ = writeln!(s, r##"<circle cx="{:.1}" cy="{:.1}" r="3" fill="none" stroke="black"/>"##, x + w / 2.0, y + h + 5.0);
        }
    }
    s.push_str("</svg>\n");
    s
}

fn xml_escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
