//! Primitive movement concepts (seed §6: "the notation is translated into primitive
//! movement concepts"): each symbol of a score becomes what one processor can act on —
//! a body part, where its extremity is to point relative to its base, and when.
//!
//! **The direction convention.** A direction symbol gives the direction of the part's
//! extremity from its base (upper arm: shoulder to elbow; forearm: elbow to wrist; whole
//! arm: shoulder to wrist; thigh: hip to knee; lower leg: knee to ankle; whole leg: hip to
//! ankle; the head: where the face points), in the *standard cross of axes*: up is the
//! line of gravity, forward is where the front of the body faces (Hutchinson Guest,
//! *Labanotation*, ch. 5: the standard system, the one MAE and the LabanotationSuite use).
//! The eight horizontal directions are 45° apart clockwise from forward; high is 45° above
//! the horizontal, middle horizontal, low 45° below. Place high is straight up and place
//! low straight down; place middle, which for a limb means no direction at all, is read as
//! straight down, as the LabanotationSuite reads it. The body frame is the model's: x
//! forward, y left, z up.

use super::score::*;

/// The parts the processors move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Piece {
    Arm,
    UpperArm,
    LowerArm,
    Leg,
    Thigh,
    LowerLeg,
    Head,
}

impl Piece {
    pub fn name(self) -> &'static str {
        match self {
            Piece::Arm => "arm",
            Piece::UpperArm => "upper_arm",
            Piece::LowerArm => "lower_arm",
            Piece::Leg => "leg",
            Piece::Thigh => "thigh",
            Piece::LowerLeg => "lower_leg",
            Piece::Head => "head",
        }
    }
}

/// A primitive movement concept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Concept {
    /// `piece` of `side` points `towards` (a unit vector in the body frame) at `t1`,
    /// having started from where it was at `t0`.
    Point { piece: Piece, side: Option<Side>, towards: glam::DVec3, t0: f64, t1: f64, movement: usize },
    /// The whole body turns about the vertical by `degrees` (positive: clockwise seen from
    /// above, to the right), from `t0` to `t1`.
    Turn { degrees: f64, t0: f64, t1: f64, movement: usize },
}

impl Concept {
    pub fn end(&self) -> f64 {
        match *self {
            Concept::Point { t1, .. } | Concept::Turn { t1, .. } => t1,
        }
    }
}

/// The unit vector of a direction symbol in the body frame.
pub fn direction_vector(h: Horizontal, level: Level) -> glam::DVec3 {
    let Some(az) = h.azimuth_deg() else {
        return if level == Level::High { glam::DVec3::Z } else { -glam::DVec3::Z };
    };
    let e = match level {
        Level::High => 45f64,
        Level::Middle => 0.0,
        Level::Low => -45.0,
    }
    .to_radians();
    let a = az.to_radians();
    glam::DVec3::new(e.cos() * a.cos(), -e.cos() * a.sin(), e.sin())
}

pub fn piece_of(part: Part) -> Option<Piece> {
    Some(match part {
        Part::Limb(Limb::Arm) => Piece::Arm,
        Part::Limb(Limb::UpperArm) | Part::Extremity(Extremity::Elbow) => Piece::UpperArm,
        Part::Limb(Limb::LowerArm) | Part::Extremity(Extremity::Wrist) => Piece::LowerArm,
        Part::Limb(Limb::Leg) => Piece::Leg,
        Part::Limb(Limb::Thigh) | Part::Extremity(Extremity::Knee) => Piece::Thigh,
        Part::Limb(Limb::LowerLeg) | Part::Extremity(Extremity::Ankle) => Piece::LowerLeg,
        Part::Area(Area::Head) => Piece::Head,
        _ => return None,
    })
}

/// The score's symbols as concepts, and a line for each symbol no processor performs.
/// A symbol of the starting position (measure 0) acts at time 0.
pub fn concepts(score: &Score) -> (Vec<Concept>, Vec<String>) {
    let mut out = Vec::new();
    let mut skipped: Vec<String> = Vec::new();
    for (i, m) in score.movements.iter().enumerate() {
        let Some(bp) = score.column_part(m.column) else { continue };
        let (t0, t1) = if m.measure == 0 { (0.0, 0.0) } else { score.start_end_s(m) };
        match m.symbol {
            Symbol::Direction { horizontal, level } => match piece_of(bp.part) {
                Some(piece) if piece == Piece::Head || bp.side.is_some() => {
                    out.push(Concept::Point { piece, side: bp.side, towards: direction_vector(horizontal, level), t0, t1, movement: i })
                }
                _ => skipped.push(format!("movement {i}: direction symbols of the {} are not performed", bp.describe())),
            },
            Symbol::Turn { clockwise, degrees } => {
                if bp.part == Part::Support {
                    let d = degrees.unwrap_or(90.0);
                    out.push(Concept::Turn { degrees: if clockwise { d } else { -d }, t0, t1, movement: i });
                } else {
                    skipped.push(format!("movement {i}: turns of the {} are not performed", bp.describe()));
                }
            }
        }
    }
    out.sort_by(|a, b| a.end().total_cmp(&b.end()));
    (out, skipped)
}
