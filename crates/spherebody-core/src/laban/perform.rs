//! The monitor (seed §6: it "schedules the processors, keeps the body's state and
//! supervises it"): a score performed by the body, frame by frame.
//!
//! 1. The score's symbols become primitive movement concepts (`concepts`), in the order
//!    they end.
//! 2. Each concept goes to its part's processor (`processors`): the left and right arm,
//!    the left and right leg, the head; the whole-body turns to the monitor itself. A
//!    processor solves the symbols of its limb that end together as one: a whole-limb
//!    symbol sets both segments; an upper segment's symbol alone carries the lower one with
//!    it; a lower segment's symbol alone leaves the upper one where it is. At each
//!    symbol's end the processor gives its joints' rotations there (a *key*); the starting
//!    position's symbols give the keys at time 0. A key that would put the limb inside
//!    another part (a right arm notated to the left low) is turned towards the front until
//!    it is free (`go_round`): across the body an arm passes in front of it.
//! 3. Between keys each joint turns along the shortest arc (slerp) with a smooth start and
//!    stop (3s² − 2s³), from where the part was when the symbol began; a part holds its
//!    key until its next symbol. Turns of the whole body turn the root about the vertical
//!    the same way, and the limbs keep their directions relative to the body's front.
//! 4. Supervision: every frame is clamped into the joints' anatomical ranges (`stops`),
//!    then untangled (`untangle`: the smallest turns of the limb joints that take the
//!    body's parts out of each other, so an arm crossing the chest goes round it).
//! 5. The result is checked against the score: at each direction symbol's end, the angle
//!    between the part's direction and the symbol's nominal one.

use super::concepts::{concepts, Concept, Piece};
use super::observe::{Parts, Poser};
use super::score::{Score, Side};
use crate::collide::stops::clamp_batch;
use crate::error::{Error, Result};
use crate::model::BodyModel;
use crate::pose::Pose;
use crate::untangle::{limb_joints, untangle, UntangleOptions};
use glam::{DQuat, DVec3};

/// How to perform a score.
#[derive(Debug, Clone)]
pub struct PerformOptions {
    pub fps: f64,
    /// Untangle the frames (keep the parts out of each other).
    pub untangle: bool,
    /// The sphere level collisions are checked at.
    pub level: usize,
}

/// The direction a symbol asked for and the one the body reached at its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymbolCheck {
    pub movement: usize,
    pub piece: Piece,
    pub side: Option<Side>,
    pub time_s: f64,
    pub frame: usize,
    pub nominal: DVec3,
    pub achieved: DVec3,
    pub error_deg: f64,
}

/// A performed score: parent-relative rotations and the root's translation per frame.
#[derive(Debug, Clone)]
pub struct Performance {
    pub n_frames: usize,
    pub frame_time_s: f64,
    /// n × joints.
    pub rotations: Vec<DQuat>,
    /// n × joints (only the root's is used).
    pub translations: Vec<DVec3>,
    pub checks: Vec<SymbolCheck>,
    pub clamped_frames: usize,
    pub untangled_frames: usize,
    /// Frames where parts were held back where they met.
    pub held_frames: usize,
    /// The deepest overlap untangling left in any frame, beyond its soft depth (metres).
    pub residual_m: f64,
    pub notes: Vec<String>,
}

#[derive(Clone, Copy)]
struct Key {
    t0: f64,
    t1: f64,
    q: [DQuat; 2],
}

/// A part's keys and targets.
struct Track {
    joints: [usize; 2],
    keys: Vec<Key>,
}

impl Track {
    fn new(joints: [usize; 2]) -> Track {
        Track { joints, keys: vec![Key { t0: 0.0, t1: 0.0, q: [DQuat::IDENTITY; 2] }] }
    }

    fn last(&self) -> Key {
        *self.keys.last().expect("a key at time 0")
    }

    fn push(&mut self, t0: f64, t1: f64, q: [DQuat; 2]) {
        let start = t0.max(self.last().t1);
        if t1 <= self.last().t1 {
            // the start position (or a symbol ending with the last): the same key, updated
            self.keys.last_mut().expect("a key").q = q;
        } else {
            self.keys.push(Key { t0: start, t1, q });
        }
    }

    fn at(&self, t: f64) -> [DQuat; 2] {
        let mut q = self.keys[0].q;
        for k in &self.keys[1..] {
            if t >= k.t1 {
                q = k.q;
            } else if t > k.t0 {
                let s = ((t - k.t0) / (k.t1 - k.t0)).clamp(0.0, 1.0);
                let e = s * s * (3.0 - 2.0 * s);
                return [q[0].slerp(k.q[0], e), q[1].slerp(k.q[1], e)];
            } else {
                break;
            }
        }
        q
    }
}

fn smooth(t: f64, t0: f64, t1: f64) -> f64 {
    if t1 <= t0 {
        return if t >= t1 { 1.0 } else { 0.0 };
    }
    let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// The longest score performed (an hour).
pub const MAX_DURATION_S: f64 = crate::limits::MAX_SCORE_S;

/// Tolerated overlap beyond the soft depth after untangling (metres).
const TOLERANCE_M: f64 = 0.0;

/// Keeps the parts out of each other, frame after frame: each frame starts from the last
/// one's correction (fading by a third a frame), so that parts that meet stay on the side
/// they met on and slide along each other, rather than each frame choosing anew from a
/// pose where they have already passed through each other. Where untangling cannot part
/// them (parts meeting head on, a pose the score asks for through another part), the
/// limbs move only part of the way from the last frame towards this one (the largest
/// fraction that untangles: halves, down to staying put): a hand stops where it meets
/// the other. Every frame ends clamped into the stops. Returns the frames untangled, the
/// frames held back and the deepest overlap left.
fn supervise(model: &BodyModel, rotations: &mut [DQuat], translations: &[DVec3], n: usize, level: usize) -> Result<(usize, usize, f64)> {
    use crate::collide::stops::clamp_joints;
    let nj = model.n_joints();
    let template = Pose::rest(model);
    // the limbs' joints (the wrists too: hands meeting turn at the wrist)
    let uopts = UntangleOptions { level, movable: limb_joints(model), max_iterations: 60, margin_m: 0.002, regularise: crate::untangle::REGULARISE };
    let (mut untangled, mut held, mut residual) = (0, 0, 0.0f64);
    let mut correction = vec![DQuat::IDENTITY; nj];
    let mut last: Option<Vec<DQuat>> = None;
    for i in 0..n {
        let input: Vec<DQuat> = rotations[i * nj..(i + 1) * nj].to_vec();
        let tr = &translations[i * nj..(i + 1) * nj];
        let attempt = |fraction: f64| -> Result<(Vec<DQuat>, f64, usize)> {
            let mut frame = input.clone();
            for j in 0..nj {
                if uopts.movable[j] {
                    let goal = (correction[j] * input[j]).normalize();
                    frame[j] = match (&last, fraction < 1.0) {
                        (Some(prev), true) => prev[j].slerp(goal, fraction),
                        _ => goal,
                    };
                }
            }
            let mut frame = clamp_joints(model, &frame, Some(&uopts.movable));
            let report = untangle(model, &template, &mut frame, tr, 1, &uopts)?;
            // untangling keeps to the stops as it goes; a last clamp makes it exact
            Ok((clamp_joints(model, &frame, Some(&uopts.movable)), report[0].residual_m, report[0].iterations))
        };
        let (mut frame, mut left, iterations) = attempt(1.0)?;
        if left > TOLERANCE_M && last.is_some() {
            for fraction in [0.5, 0.25, 0.125, 0.0] {
                let (f, r, _) = attempt(fraction)?;
                if r < left {
                    (frame, left) = (f, r);
                }
                if left <= TOLERANCE_M {
                    break;
                }
            }
            held += 1;
        }
        untangled += usize::from(iterations > 0);
        residual = residual.max(left);
        for j in 0..nj {
            if uopts.movable[j] {
                correction[j] = DQuat::IDENTITY.slerp((frame[j] * input[j].inverse()).normalize(), 2.0 / 3.0);
            }
        }
        rotations[i * nj..(i + 1) * nj].copy_from_slice(&frame);
        last = Some(frame);
    }
    Ok((untangled, held, residual))
}

/// The limb's key for its targets, or where the targets lie in the body (a right arm
/// notated to the left low, through the hips) the nearest free one in front: the targets
/// turned towards the front 2° at a time, up to 90°, until the limb at its key overlaps
/// no other part. Across the body an arm passes in front of it, as a dancer's does.
fn go_round(model: &BodyModel, frame: &[DQuat], limb: &super::processors::Limb, upper: Option<DVec3>, lower: Option<DVec3>, level: usize) -> Result<(DQuat, DQuat)> {
    let mine = [model.joint_child[limb.base], model.joint_child[limb.hinge], model.joint_child[limb.end]];
    let mut pose = Pose::rest(model);
    let mut free = |q: (DQuat, DQuat)| -> Result<bool> {
        pose.rotation.copy_from_slice(frame);
        pose.rotation[limb.base] = q.0;
        pose.rotation[limb.hinge] = q.1;
        Ok(!crate::untangle::overlapping_pairs(model, &pose, level)?.iter().any(|p| mine.contains(&p[0]) != mine.contains(&p[1])))
    };
    let first = limb.solve_in_range(model, frame, upper, lower);
    let Some(main) = upper.or(lower) else { return Ok(first) };
    let axis = main.cross(DVec3::X);
    if free(first)? || axis.length() < 1e-6 {
        return Ok(first);
    }
    let axis = axis.normalize();
    let room = main.angle_between(DVec3::X);
    for step in 1..=45 {
        let turn = DQuat::from_axis_angle(axis, (2.0 * step as f64).to_radians().min(room));
        let q = limb.solve_in_range(model, frame, upper.map(|v| turn * v), lower.map(|v| turn * v));
        if free(q)? {
            return Ok(q);
        }
    }
    Ok(first)
}

/// Performs `score` on `model`.
pub fn perform(score: &Score, model: &BodyModel, opts: &PerformOptions) -> Result<Performance> {
    if !(opts.fps.is_finite() && opts.fps > 0.0 && opts.fps <= 1000.0) {
        return Err(Error::value(format!("fps must be between 0 and 1000, got {}", opts.fps)));
    }
    score.validate(&score.title)?;
    let nj = model.n_joints();
    if model.joint_names.first().map(String::as_str) != Some("root") {
        return Err(Error::value("the body's first joint must be its root"));
    }
    let (cs, mut notes) = concepts(score);
    let parts = Parts::new(model)?;
    let (arms, legs, head) = (&parts.arms, &parts.legs, &parts.head);
    // tracks: 0 l arm, 1 r arm, 2 l leg, 3 r leg, 4 head
    let mut tracks: Vec<Track> = arms.iter().chain(legs.iter()).map(|l| Track::new([l.base, l.hinge])).collect();
    tracks.push(Track::new([head.lower, head.upper]));
    let mut turns: Vec<(f64, f64, f64)> = Vec::new();
    // Concepts of one limb ending together (an upper arm's and a forearm's symbol on one
    // keyframe) are solved together.
    let mut groups: Vec<(usize, f64, f64, Vec<(Piece, DVec3)>)> = Vec::new();
    for c in &cs {
        match *c {
            Concept::Turn { degrees, t0, t1, .. } => turns.push((t0, t1, degrees)),
            Concept::Point { piece: Piece::Head, towards, t0, t1, .. } => {
                let (a, b) = head.solve(towards);
                tracks[4].push(t0, t1, [a, b]);
            }
            Concept::Point { piece, side, towards, t0, t1, .. } => {
                let (k, _) = parts.limb(piece, side).expect("a limb");
                match groups.iter_mut().rev().find(|g| g.0 == k) {
                    Some(g) if (g.2 - t1).abs() < 1e-9 => {
                        g.1 = g.1.min(t0);
                        g.3.push((piece, towards));
                    }
                    _ => groups.push((k, t0, t1, vec![(piece, towards)])),
                }
            }
        }
    }
    for (k, t0, t1, targets) in groups {
        let limb = if k < 2 { &arms[k] } else { &legs[k - 2] };
        let tr = &mut tracks[k];
        let (mut upper, mut lower) = (None, None);
        for (piece, towards) in targets {
            match piece {
                Piece::Arm | Piece::Leg => {
                    upper = Some(towards);
                    lower = Some(towards);
                }
                Piece::UpperArm | Piece::Thigh => upper = Some(towards),
                _ => lower = Some(towards),
            }
        }
        // an upper segment's symbol alone carries the lower segment with it
        let prev = tr.last().q;
        let mut frame = vec![DQuat::IDENTITY; nj];
        frame[limb.base] = prev[0];
        frame[limb.hinge] = prev[1];
        let (q1, q2) = if opts.untangle { go_round(model, &frame, limb, upper, lower, opts.level)? } else { limb.solve_in_range(model, &frame, upper, lower) };
        tr.push(t0, t1, [q1, q2]);
    }
    let duration = score.duration_s();
    if !(duration.is_finite() && duration <= MAX_DURATION_S) {
        return Err(Error::value(format!("the score lasts {duration} s; a performance is at most {MAX_DURATION_S} s")));
    }
    let n = ((duration * opts.fps).round() as usize + 1).max(1);
    let dt = 1.0 / opts.fps;
    let mut rotations = vec![DQuat::IDENTITY; n * nj];
    for i in 0..n {
        let t = i as f64 * dt;
        let frame = &mut rotations[i * nj..(i + 1) * nj];
        for tr in &tracks {
            let q = tr.at(t);
            frame[tr.joints[0]] = q[0];
            frame[tr.joints[1]] = q[1];
        }
        let yaw: f64 = turns.iter().map(|&(t0, t1, d)| d * smooth(t, t0, t1)).sum();
        frame[0] = DQuat::from_rotation_z(-yaw.to_radians());
    }
    let translations = vec![DVec3::ZERO; n * nj];
    let movable: Vec<bool> = {
        let mut m = vec![false; nj];
        for tr in &tracks {
            m[tr.joints[0]] = true;
            m[tr.joints[1]] = true;
        }
        m
    };
    let (clamped, _) = clamp_batch(model, &rotations, n, Some(&movable));
    let clamped_frames = (0..n)
        .filter(|&f| (0..nj).any(|j| clamped[f * nj + j].dot(rotations[f * nj + j]).abs() < 1.0 - 1e-12))
        .count();
    rotations = clamped;
    let (mut untangled_frames, mut held_frames, mut residual_m) = (0, 0, 0.0);
    if opts.untangle {
        (untangled_frames, held_frames, residual_m) = supervise(model, &mut rotations, &translations, n, opts.level)?;
    }
    if held_frames > 0 {
        notes.push(format!("{held_frames} frames held parts back where they met (the score asks them through each other)"));
    }
    if clamped_frames > 0 {
        notes.push(format!("{clamped_frames} frames had a joint past its normal range and were clamped into it"));
    }
    let mut checks = Vec::new();
    let mut poser = Poser::new(model)?;
    for c in &cs {
        let Concept::Point { piece, side, towards, t1, movement, .. } = *c else { continue };
        let i = ((t1 * opts.fps).round() as usize).min(n - 1);
        let posed = poser.pose(model, &rotations[i * nj..(i + 1) * nj], DVec3::ZERO)?;
        let achieved = parts.direction(model, &posed, piece, side);
        checks.push(SymbolCheck {
            movement,
            piece,
            side,
            time_s: t1,
            frame: i,
            nominal: towards,
            achieved,
            error_deg: achieved.angle_between(towards).to_degrees(),
        });
    }
    Ok(Performance { n_frames: n, frame_time_s: dt, rotations, translations, checks, clamped_frames, untangled_frames, held_frames, residual_m, notes })
}
