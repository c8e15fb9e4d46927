//! Untangling: the smallest turns of a body's limb joints that take its parts out of each
//! other, frame by frame — what keeps a retargeted body human where the capture asks for the
//! impossible (a performer with narrower thighs stands knees together; the default body's
//! knees would then pass through each other).
//!
//! An overlap is what the contact query calls one (`collide`: deeper than the two spheres'
//! soft tissue allows). For each, the signed distance D of its sphere pair changes with a
//! small world rotation ω of a joint between the two parts at the joint's centre c as
//! ∂D/∂ω = ±(p − c) × n for a sphere centre p on the side the joint turns (n the pair's unit
//! normal, from the other sphere to this one). A damped Gauss–Newton step takes every pair
//! to the edge of its soft depth plus a margin (so it reads as a contact) with the least
//! joint motion: (JᵀJ + λ I) Δω = −Jᵀ r, steps capped at 0.15 rad a joint, λ raised after a
//! step that makes the overlaps worse (undone) and lowered after one that helps
//! (Levenberg–Marquardt); repeated until no overlap is left, for at most `max_iterations`. Only the joints allowed to move do (by
//! default the limbs', not the trunk's or the head's, which the capture measures best), and
//! only those between the two parts of a pair; the turns themselves are held back (a
//! regularising cost per joint), so an overlap is traded only for a turn it is worth, and
//! every turned joint stays inside its anatomical stops (or no further past them than the
//! input was). Frames are solved independently (each from
//! its input pose), on all cores.

use crate::collide::{collide, rotations_of, Kind, Options, Other, Posed};
use crate::error::{Error, Result};
use crate::model::BodyModel;
use crate::pose::{JointFrame, Pose};
use crate::tree::Rooting;
use crate::State;
use glam::{DQuat, DVec3};
use rayon::prelude::*;

#[derive(Debug, Clone)]
pub struct UntangleOptions {
    pub level: usize,
    /// Per joint, whether it may turn.
    pub movable: Vec<bool>,
    pub max_iterations: usize,
    /// How far inside the contact band a pair is taken (metres).
    pub margin_m: f64,
    /// The weight of the joints' turns against the overlaps' depths (m² per rad²);
    /// [`REGULARISE`] for captures.
    pub regularise: f64,
}

/// What one frame needed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrameReport {
    /// Gauss–Newton steps taken (0: the frame had no overlap).
    pub iterations: usize,
    /// Overlaps before and after.
    pub overlaps_before: usize,
    pub overlaps_after: usize,
    /// The deepest overlap left, beyond its soft depth (metres, 0 if none).
    pub residual_m: f64,
    /// The largest joint turn applied (radians).
    pub turn_rad: f64,
}

/// The limb joints a default-style body untangles with: every ball joint but the spine's,
/// the neck's and the head's (those the retargeter takes from the capture's trunk).
pub fn limb_joints(model: &BodyModel) -> Vec<bool> {
    let trunk = ["lumbar", "thoracic", "cervical", "atlanto_occipital"];
    (0..model.n_joints()).map(|j| model.joint_kind[j] == crate::model::JointKind::Ball && !trunk.contains(&model.joint_names[j].as_str())).collect()
}

/// The weight of the joints' turns against the overlaps' depths (m² per rad²): a turn of
/// 10° costs as much as an overlap of 2.5 mm left beyond its soft depth, so a deep overlap
/// that only a big turn removes is removed, and a shallow one is not traded for a twist.
pub const REGULARISE: f64 = 0.0002;

struct Sides {
    /// Per joint, the segments it turns (the side away from the reference).
    turns: Vec<Vec<bool>>,
    /// Per joint, whether that side is its child's (else its parent's).
    forward: Vec<bool>,
}

fn sides(model: &BodyModel, rooting: &Rooting) -> Sides {
    let (ns, nj) = (model.n_segments(), model.n_joints());
    let mut turns = vec![vec![false; ns]; nj];
    let mut forward = vec![true; nj];
    for s in 0..ns {
        if let Some(j) = rooting.via_joint[s] {
            forward[j] = rooting.forward[s];
        }
    }
    for &s in &rooting.order {
        // Every joint on the path from the reference to s turns s.
        let mut cur = s;
        while cur != rooting.reference {
            if let Some(j) = rooting.via_joint[cur] {
                turns[j][s] = true;
            }
            cur = rooting.from[cur];
        }
    }
    Sides { turns, forward }
}

/// One overlap as the solver sees it.
struct Pair {
    seg: [usize; 2],
    p: [DVec3; 2],
    n: DVec3,
    residual: f64,
}

fn overlaps(model: &BodyModel, state: &State, opts: &Options, margin: f64) -> (Vec<Pair>, f64) {
    let rot = rotations_of(state);
    let posed = Posed::from_state(model, state, &rot);
    let l = &model.levels[state.level()];
    let mut out = Vec::new();
    let mut worst = 0.0f64;
    let mut any = false;
    for c in collide(&[posed], &[], opts) {
        let Other::Sphere(b) = c.b else { continue };
        let soft = l.soft[c.a.sphere] + l.soft[b.sphere] + opts.tolerance_m;
        // Overlaps, and the contacts within the margin of becoming one (they stay in the
        // problem once taken to its edge, so the next step does not push them back in).
        let residual = -c.distance_m - soft + margin;
        if residual <= 0.0 {
            continue;
        }
        any |= c.kind == Kind::Overlap;
        let (sa, sb) = (&state.spheres[c.a.sphere], &state.spheres[b.sphere]);
        let pa = DVec3::new(sa[0], sa[1], sa[2]);
        let pb = DVec3::new(sb[0], sb[1], sb[2]);
        worst = worst.max(-c.distance_m - soft);
        out.push(Pair { seg: [c.a.segment, b.segment], p: [pa, pb], n: (pa - pb).normalize_or(DVec3::Z), residual });
    }
    if !any {
        out.clear();
    }
    (out, worst)
}

/// The segment pairs of `pose` overlapping deeper than their soft tissue allows.
pub fn overlapping_pairs(model: &BodyModel, pose: &Pose, level: usize) -> Result<Vec<[usize; 2]>> {
    let mut state = State::new(model, level)?;
    state.update(model, pose, None, false)?;
    let (pairs, _) = overlaps(model, &state, &Options::default(), 0.0);
    Ok(pairs.iter().map(|p| p.seg).collect())
}

/// Solves a small symmetric positive definite system in place (Cholesky); false if singular.
fn solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for i in 0..n {
        for k in 0..i {
            let s: f64 = (0..k).map(|m| a[i * n + m] * a[k * n + m]).sum();
            a[i * n + k] = (a[i * n + k] - s) / a[k * n + k];
        }
        let d = a[i * n + i] - (0..i).map(|m| a[i * n + m] * a[i * n + m]).sum::<f64>();
        if d <= 0.0 {
            return false;
        }
        a[i * n + i] = d.sqrt();
    }
    for i in 0..n {
        b[i] = (b[i] - (0..i).map(|m| a[i * n + m] * b[m]).sum::<f64>()) / a[i * n + i];
    }
    for i in (0..n).rev() {
        b[i] = (b[i] - (i + 1..n).map(|m| a[m * n + i] * b[m]).sum::<f64>()) / a[i * n + i];
    }
    true
}

/// The turned joints' anatomical angles kept inside their stops' ranges — or, where the
/// input was already past a bound, no further past it: untangling never makes a joint less
/// human than the capture had it.
fn keep_in_stops(model: &BodyModel, original: &[DQuat], joints: &[usize], rotations: &mut [DQuat]) {
    use crate::collide::stops::{all_angles, ranges_at};
    let angles = all_angles(model, rotations);
    let before = all_angles(model, original);
    for &j in joints {
        let (Some(a), Some((b, _))) = (&model.joint_angles[j], ranges_at(model, j, &angles)) else { continue };
        let mut t = angles[j];
        let mut changed = false;
        for k in 0..3 {
            let (lo, hi) = (b[k][0].min(before[j][k]), b[k][1].max(before[j][k]));
            let v = t[k].clamp(lo, hi);
            changed |= v != t[k];
            t[k] = v;
        }
        if changed {
            rotations[j] = a.rotation(t);
        }
    }
}

/// Untangles one pose in place.
fn frame(model: &BodyModel, sides: &Sides, state: &mut State, pose: &mut Pose, opts: &UntangleOptions) -> Result<FrameReport> {
    let copts = Options::default();
    let mut rep = FrameReport::default();
    let original = pose.rotation.clone();
    state.update(model, pose, None, false)?;
    let (mut pairs, mut worst) = overlaps(model, state, &copts, opts.margin_m);
    rep.overlaps_before = pairs.len();
    // Each joint's turn so far, as a world rotation vector (what the regulariser holds back).
    let turned = |state: &State, pose: &Pose, j: usize| -> DVec3 {
        let wp = DQuat::from_mat3(&state.world_from_segment[model.joint_parent[j]].matrix3).normalize();
        let local = pose.rotation[j] * original[j].inverse();
        let world = wp * local * wp.inverse();
        let (axis, angle) = world.to_axis_angle();
        let angle = if angle > std::f64::consts::PI { angle - std::f64::consts::TAU } else { angle };
        axis * angle
    };
    let cost = |pairs: &[Pair], state: &State, pose: &Pose| {
        pairs.iter().map(|p| p.residual * p.residual).sum::<f64>() + opts.regularise * (0..model.n_joints()).filter(|&j| opts.movable[j]).map(|j| turned(state, pose, j).length_squared()).sum::<f64>()
    };
    let mut current = cost(&pairs, state, pose);
    let mut damping = 1e-3;
    let mut since_better = 0;
    while !pairs.is_empty() && rep.iterations < opts.max_iterations && since_better < 6 {
        rep.iterations += 1;
        // The joints that can separate some pair: movable, turning one side of it only.
        let joints: Vec<usize> = (0..model.n_joints())
            .filter(|&j| opts.movable[j] && pairs.iter().any(|p| sides.turns[j][p.seg[0]] != sides.turns[j][p.seg[1]]))
            .collect();
        if joints.is_empty() {
            break;
        }
        let m = joints.len() * 3;
        let centre: Vec<DVec3> = joints
            .iter()
            .map(|&j| state.world_from_segment[model.joint_child[j]].transform_point3(model.joint_in_child[j]))
            .collect();
        let mut jtj = vec![0.0; m * m];
        let mut jtr = vec![0.0; m];
        let mut row = vec![0.0; m];
        for p in &pairs {
            for (k, &j) in joints.iter().enumerate() {
                // dr/dω = −dD/dω; dD/dω = (p_a − c) × n on a's side, −(p_b − c) × n on b's.
                let mut g = DVec3::ZERO;
                if sides.turns[j][p.seg[0]] {
                    g += (p.p[0] - centre[k]).cross(p.n);
                }
                if sides.turns[j][p.seg[1]] {
                    g -= (p.p[1] - centre[k]).cross(p.n);
                }
                row[3 * k..3 * k + 3].copy_from_slice(&(-g).to_array());
            }
            for a in 0..m {
                if row[a] == 0.0 {
                    continue;
                }
                jtr[a] += row[a] * p.residual;
                for b in 0..m {
                    jtj[a * m + b] += row[a] * row[b];
                }
            }
        }
        // Levenberg–Marquardt: damping relative to the system's scale, raised on a step
        // that makes things worse (which is then undone), lowered on one that helps.
        let trace: f64 = (0..m).map(|a| jtj[a * m + a]).sum::<f64>() / m as f64;
        for a in 0..m {
            jtj[a * m + a] += damping * trace.max(1e-12) + opts.regularise;
        }
        for (k, &j) in joints.iter().enumerate() {
            let t = turned(state, pose, j);
            for (a, v) in t.to_array().iter().enumerate() {
                jtr[3 * k + a] += opts.regularise * v;
            }
        }
        let mut step: Vec<f64> = jtr.iter().map(|v| -v).collect();
        if !solve(&mut jtj, &mut step, m) {
            break;
        }
        let biggest = step.chunks(3).map(|w| DVec3::new(w[0], w[1], w[2]).length()).fold(0.0, f64::max);
        let scale = if biggest > 0.15 { 0.15 / biggest } else { 1.0 };
        let before = pose.rotation.clone();
        for (k, &j) in joints.iter().enumerate() {
            let w = DVec3::new(step[3 * k], step[3 * k + 1], step[3 * k + 2]) * scale;
            let angle = w.length();
            if angle < 1e-12 {
                continue;
            }
            let delta = DQuat::from_axis_angle(w / angle, angle);
            let wp = DQuat::from_mat3(&state.world_from_segment[model.joint_parent[j]].matrix3).normalize();
            let d = if sides.forward[j] { delta } else { delta.inverse() };
            pose.rotation[j] = (wp.inverse() * d * wp * pose.rotation[j]).normalize();
        }
        keep_in_stops(model, &original, &joints, &mut pose.rotation);
        state.update(model, pose, None, false)?;
        let (next, w) = overlaps(model, state, &copts, opts.margin_m);
        let next_cost = cost(&next, state, pose);
        if next_cost < current {
            pairs = next;
            worst = w;
            current = next_cost;
            damping = (damping * 0.3).max(1e-6);
            since_better = 0;
        } else {
            pose.rotation.copy_from_slice(&before);
            state.update(model, pose, None, false)?;
            damping *= 10.0;
            since_better += 1;
        }
    }
    rep.overlaps_after = pairs.len();
    rep.residual_m = worst.max(0.0);
    rep.turn_rad = pose.rotation.iter().zip(&original).map(|(a, b)| a.angle_between(*b)).fold(0.0, f64::max);
    Ok(rep)
}

/// Untangles `n` frames of parent-relative rotations in place (`rotations[f * J + j]`), with
/// the template's reference, placement and twists and each frame's translations
/// (`translations[f * J + j]`, empty for the template's).
pub fn untangle(model: &BodyModel, template: &Pose, rotations: &mut [DQuat], translations: &[DVec3], n: usize, opts: &UntangleOptions) -> Result<Vec<FrameReport>> {
    let nj = model.n_joints();
    if rotations.len() != n * nj || !(translations.is_empty() || translations.len() == n * nj) || opts.movable.len() != nj {
        return Err(Error::value(format!("untangle: expected {n} × {nj} rotations (and translations), {nj} movable flags")));
    }
    if template.frame.iter().any(|f| *f != JointFrame::Parent) {
        return Err(Error::value("untangle: every joint's rotation must be relative to its parent"));
    }
    model.level(opts.level)?;
    let rooting = Rooting::new(model, template.reference)?;
    let sides = sides(model, &rooting);
    let results: Vec<Result<FrameReport>> = rotations
        .par_chunks_mut(nj.max(1))
        .enumerate()
        .map_init(
            || (State::new(model, opts.level).ok(), template.clone()),
            |(state, pose), (f, rot)| {
                let state = state.as_mut().ok_or_else(|| Error::value("untangle: no such level"))?;
                pose.rotation.copy_from_slice(rot);
                if !translations.is_empty() {
                    pose.translation.copy_from_slice(&translations[f * nj..(f + 1) * nj]);
                }
                let r = frame(model, &sides, state, pose, opts)?;
                rot.copy_from_slice(&pose.rotation);
                Ok(r)
            },
        )
        .collect();
    results.into_iter().collect()
}
