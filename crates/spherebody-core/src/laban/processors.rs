//! The joint processors (seed §6: "one processor per joint … turns its concepts into
//! changes of that joint"): each takes the directions its part's extremity must point in
//! and gives the rotations of its joints.
//!
//! **A limb** (shoulder–elbow–wrist, hip–knee–ankle) has a ball joint at its base and a
//! hinge in the middle. Given the direction of the upper segment (base to middle joint)
//! and of the lower one (middle joint to extremity), both in the base joint's parent
//! frame, the hinge's flexion is the one whose bend equals the angle between them (found
//! by bisection over the hinge's range of motion, through the model's own anatomical
//! angles, so the bend goes the way the knee or elbow bends), and the ball joint's rotation
//! is the one that carries the limb's two rest directions onto the two targets (two
//! vectors at the same angle fix a rotation). A straight limb leaves the turn about its own
//! axis free: it is taken from the previous pose by the smallest rotation, so the limb does
//! not spin. A symbol for the upper segment alone carries the lower one with it, its bend
//! kept; a symbol for the lower segment alone leaves the upper one where it is.
//!
//! **The head**: the face's direction (the head's x axis) is reached by the smallest
//! rotation from forward, shared equally by the neck's two joints (cervical, atlanto-
//! occipital), so the head and neck turn as one curve.

use crate::error::{Error, Result};
use crate::collide::stops::{all_angles, clamp_joints, ranges_at};
use crate::model::stops::JointStop;
use crate::model::BodyModel;
use glam::{DMat3, DQuat, DVec3};

/// A two-segment limb of a model.
#[derive(Debug, Clone)]
pub struct Limb {
    pub base: usize,
    pub hinge: usize,
    pub end: usize,
    /// Base to hinge, in the upper segment's frame (unit).
    upper: DVec3,
    /// Hinge to end, in the lower segment's frame (unit).
    lower: DVec3,
    flexion_dof: usize,
    flexion_range: (f64, f64),
}

fn joint(model: &BodyModel, name: &str) -> Result<usize> {
    model.joint_names.iter().position(|n| n == name).ok_or_else(|| Error::unknown("joint", name, &model.joint_names))
}

impl Limb {
    /// The limb whose joints are named `base`, `hinge`, `end` (`l_shoulder`, `l_elbow`,
    /// `l_wrist`); the hinge must have anatomical angles with a `flexion`.
    pub fn new(model: &BodyModel, base: &str, hinge: &str, end: &str) -> Result<Limb> {
        let (b, h, e) = (joint(model, base)?, joint(model, hinge)?, joint(model, end)?);
        let upper = (model.joint_in_parent[h] - model.joint_in_child[b]).normalize_or_zero();
        let lower = (model.joint_in_parent[e] - model.joint_in_child[h]).normalize_or_zero();
        let angles = model.joint_angles[h].as_ref().ok_or_else(|| Error::value(format!("joint '{hinge}' has no anatomical angles")))?;
        let (flexion_dof, sign) = angles.find("flexion").ok_or_else(|| Error::value(format!("joint '{hinge}' has no flexion angle")))?;
        if sign < 0.0 || upper == DVec3::ZERO || lower == DVec3::ZERO {
            return Err(Error::value(format!("joint '{hinge}': flexion must be a positive angle between two segments of length")));
        }
        let flexion_range = match &model.joint_stop[h] {
            Some(JointStop::Ranges { min_rad, max_rad, .. }) => (min_rad[flexion_dof].max(0.0), max_rad[flexion_dof]),
            _ => (0.0, std::f64::consts::PI * 0.9),
        };
        Ok(Limb { base: b, hinge: h, end: e, upper, lower, flexion_dof, flexion_range })
    }

    fn hinge_rotation(&self, model: &BodyModel, around: DQuat, flexion: f64) -> DQuat {
        let a = model.joint_angles[self.hinge].as_ref().expect("checked in new");
        let mut t = a.angles(around);
        t[self.flexion_dof] = flexion;
        a.rotation(t)
    }

    /// The lower segment's direction in the upper segment's frame at this hinge rotation.
    fn lower_in_upper(&self, q2: DQuat) -> DVec3 {
        q2 * self.lower
    }

    /// The flexion of the hinge in `q2`.
    pub fn flexion(&self, model: &BodyModel, q2: DQuat) -> f64 {
        model.joint_angles[self.hinge].as_ref().expect("checked in new").angles(q2)[self.flexion_dof]
    }

    /// The base and hinge rotations that point the upper segment along `upper` and the lower
    /// along `lower` (unit vectors in the base joint's parent frame; None: as the rule in the
    /// module docs says), from the previous rotations `q1`, `q2`.
    pub fn solve(&self, model: &BodyModel, q1: DQuat, q2: DQuat, upper: Option<DVec3>, lower: Option<DVec3>) -> (DQuat, DQuat) {
        let now_upper = q1 * self.upper;
        match (upper, lower) {
            (None, None) => (q1, q2),
            (Some(a), None) => (arc(now_upper, a) * q1, q2),
            (a, Some(b)) => {
                let a = a.unwrap_or(now_upper);
                let gamma = a.angle_between(b);
                let bend = |phi: f64| self.upper.angle_between(self.lower_in_upper(self.hinge_rotation(model, q2, phi)));
                let (lo, hi) = self.flexion_range;
                let phi = if gamma <= bend(lo) {
                    lo
                } else if gamma >= bend(hi) {
                    hi
                } else {
                    let (mut l, mut h) = (lo, hi);
                    for _ in 0..50 {
                        let m = 0.5 * (l + h);
                        if bend(m) < gamma {
                            l = m
                        } else {
                            h = m
                        }
                    }
                    0.5 * (l + h)
                };
                let q2n = self.hinge_rotation(model, q2, phi);
                let f = self.lower_in_upper(q2n);
                let q1n = match align(self.upper, f, a, b) {
                    Some(r) => r,
                    // straight: the smallest turn of the limb's axis, no spin about it
                    None => arc(now_upper, a) * q1,
                };
                (q1n, q2n)
            }
        }
    }

    /// [`Limb::solve`], kept inside the joints' normal ranges: the solution is clamped into
    /// them, and where that moves a segment off its target, the base joint's three angles
    /// and the hinge's flexion are refined (Levenberg–Marquardt, each step projected back
    /// into the ranges, couplings included) to the pose nearest both targets in the least-
    /// squares sense — the reachable compromise. `frame` holds the whole body's rotations
    /// (for the couplings); the upper segment's target is its present direction when only
    /// the lower one has a symbol.
    pub fn solve_in_range(&self, model: &BodyModel, frame: &[DQuat], upper: Option<DVec3>, lower: Option<DVec3>) -> (DQuat, DQuat) {
        let (q1, q2) = self.solve(model, frame[self.base], frame[self.hinge], upper, lower);
        let mut f = frame.to_vec();
        f[self.base] = q1;
        f[self.hinge] = q2;
        let mut f = clamp_joints(model, &f, None);
        let (a, b) = match (upper, lower) {
            (None, None) => return (f[self.base], f[self.hinge]),
            (Some(a), None) => (a, self.directions(q1, q2).1),
            (None, Some(b)) => (frame[self.base] * self.upper, b),
            (Some(a), Some(b)) => (a, b),
        };
        let (Some(sa), Some(ha)) = (model.joint_angles[self.base].as_ref(), model.joint_angles[self.hinge].as_ref()) else {
            return (f[self.base], f[self.hinge]);
        };
        let residual = |f: &[DQuat]| -> [f64; 6] {
            let (u, l) = self.directions(f[self.base], f[self.hinge]);
            let (du, dl) = (u - a, l - b);
            [du.x, du.y, du.z, dl.x, dl.y, dl.z]
        };
        let cost = |r: &[f64; 6]| r.iter().map(|v| v * v).sum::<f64>();
        let mut r = residual(&f);
        if cost(&r) < 1e-4 {
            return (f[self.base], f[self.hinge]);
        }
        let mut x = {
            let (s3, h3) = (sa.angles(f[self.base]), ha.angles(f[self.hinge]));
            [s3[0], s3[1], s3[2], h3[self.flexion_dof]]
        };
        let set = |f: &mut Vec<DQuat>, x: &[f64; 4]| {
            f[self.base] = sa.rotation([x[0], x[1], x[2]]);
            let mut h3 = ha.angles(f[self.hinge]);
            h3[self.flexion_dof] = x[3];
            f[self.hinge] = ha.rotation(h3);
        };
        let project = |f: &[DQuat], x: &mut [f64; 4]| {
            let angles = all_angles(model, f);
            if let Some((bs, _)) = ranges_at(model, self.base, &angles) {
                for k in 0..3 {
                    x[k] = x[k].clamp(bs[k][0], bs[k][1]);
                }
            }
            if let Some((bh, _)) = ranges_at(model, self.hinge, &angles) {
                x[3] = x[3].clamp(bh[self.flexion_dof][0], bh[self.flexion_dof][1]);
            }
        };
        let mut lambda = 1e-3;
        for _ in 0..40 {
            // numeric Jacobian of the residual in the four angles
            let mut jac = [[0.0f64; 4]; 6];
            for k in 0..4 {
                let mut xe = x;
                xe[k] += 1e-6;
                let mut fe = f.clone();
                set(&mut fe, &xe);
                let re = residual(&fe);
                for i in 0..6 {
                    jac[i][k] = (re[i] - r[i]) / 1e-6;
                }
            }
            let mut jtj = [[0.0f64; 4]; 4];
            let mut jtr = [0.0f64; 4];
            for i in 0..6 {
                for k in 0..4 {
                    jtr[k] += jac[i][k] * r[i];
                    for l in 0..4 {
                        jtj[k][l] += jac[i][k] * jac[i][l];
                    }
                }
            }
            let mut improved = false;
            for _ in 0..8 {
                let mut m = jtj;
                for (k, row) in m.iter_mut().enumerate() {
                    row[k] += lambda * (1.0 + row[k]);
                }
                let Some(step) = crate::linalg::solve(m, jtr.map(|v| -v)) else { break };
                let mut xn = [x[0] + step[0], x[1] + step[1], x[2] + step[2], x[3] + step[3]];
                let mut fnew = f.clone();
                set(&mut fnew, &xn);
                project(&fnew, &mut xn);
                set(&mut fnew, &xn);
                let rn = residual(&fnew);
                if cost(&rn) < cost(&r) {
                    (x, f, r) = (xn, fnew, rn);
                    lambda = (lambda * 0.3).max(1e-9);
                    improved = true;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved || cost(&r) < 1e-8 {
                break;
            }
        }
        (f[self.base], f[self.hinge])
    }

    /// The directions the limb's segments point in for these rotations (parent frame).
    pub fn directions(&self, q1: DQuat, q2: DQuat) -> (DVec3, DVec3) {
        (q1 * self.upper, q1 * self.lower_in_upper(q2))
    }
}

/// The smallest rotation taking unit `a` to unit `b`; from a direction to its opposite, the
/// half turn that passes forward (the body's x), as a limb swings up in front of the body.
fn arc(a: DVec3, b: DVec3) -> DQuat {
    if a.dot(b) > -0.9999 {
        return DQuat::from_rotation_arc(a, b);
    }
    let axis = a.cross(DVec3::X);
    let axis = if axis.length() > 1e-6 { axis.normalize() } else { a.cross(DVec3::Y).normalize() };
    DQuat::from_axis_angle(axis, a.angle_between(b))
}

/// The rotation taking `u` to `a` and `f` to `b` (the angles between each pair must match:
/// `b` is then taken in the plane of `a` and `b` at `f`'s angle). None when either pair is
/// (almost) parallel.
fn align(u: DVec3, f: DVec3, a: DVec3, b: DVec3) -> Option<DQuat> {
    let frame = |x: DVec3, y: DVec3| -> Option<DMat3> {
        let e1 = x.normalize();
        let y = y - e1 * y.dot(e1);
        if y.length() < 1e-4 {
            return None;
        }
        let e2 = y.normalize();
        Some(DMat3::from_cols(e1, e2, e1.cross(e2)))
    };
    let (s, t) = (frame(u, f)?, frame(a, b)?);
    Some(DQuat::from_mat3(&(t * s.transpose())).normalize())
}

/// The head on the neck's two joints.
#[derive(Debug, Clone)]
pub struct Head {
    pub lower: usize,
    pub upper: usize,
}

impl Head {
    pub fn new(model: &BodyModel) -> Result<Head> {
        Ok(Head { lower: joint(model, "cervical")?, upper: joint(model, "atlanto_occipital")? })
    }

    /// The two joints' rotations that turn the face (x) towards `face` (parent frame of
    /// the lower joint).
    pub fn solve(&self, face: DVec3) -> (DQuat, DQuat) {
        let half = DQuat::IDENTITY.slerp(arc(DVec3::X, face.normalize()), 0.5);
        (half, half)
    }
}

