//! Anatomical joint coordinates (the ISB recommendations: Wu et al. 2002, J. Biomech.
//! 35:543, for the hip, knee, ankle and spine; Wu et al. 2005, J. Biomech. 38:981, for the
//! shoulder, elbow and wrist): each joint's rotation as three clinical angles —
//! flexion/extension, ab/adduction, internal/external rotation; lateral bending and axial
//! rotation for the spine and neck; pronation/supination at the elbow; dorsi/plantar flexion
//! and inversion/eversion at the ankle.
//!
//! Every segment frame of the body is aligned with the body axes at rest (x forward, y left,
//! z up: seed §4), so a joint's parent-relative rotation is the identity at rest and the
//! ISB joint coordinate system — the first axis fixed in the parent (the flexion axis), the
//! third in the child (its long axis), the second floating between them — is exactly an
//! intrinsic Euler sequence of three different body axes: R = R_a(θ₁) · R_b(θ₂) · R_c(θ₃)
//! (Grood & Suntay 1983). A joint states its sequence and, per angle, the clinical names of
//! its two directions and the sign that turns the Euler angle into the positive one (for
//! the left side; the right side's signs on the x and z axes flip, since mirroring y → −y
//! keeps rotations about y and reverses those about x and z).
//!
//! The shoulder reaches 180° of both flexion and abduction, which no sequence of three
//! different axes holds (its middle angle stops at 90°), so the ISB gives it a sequence
//! with the first axis repeated, the "globe": the plane of elevation, the elevation in that
//! plane (0 to 180°), and the axial rotation. Here a repeated sequence (a-b-a) reads its third
//! angle as the twist about the long axis measured from the plane (t₁ + t₃, so a flexion
//! in the sagittal plane reads no rotation, where raw globe angles read −90°), and names
//! such as "flexion" are shorthands that fix the plane ("aliases").

use glam::{DMat3, DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// One anatomical angle of a joint as written in a model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DofSpec {
    /// The name of the positive direction ("flexion") and of the negative ("extension").
    pub positive: String,
    pub negative: String,
    /// +1 or −1: the positive direction is this sign times the Euler angle.
    pub sign: f64,
    /// How a stop violation says each direction: "flexed", "hyperextended".
    pub verbs: [String; 2],
}

/// A shorthand direction: setting it fixes some angles and puts its value into one of
/// them ("flexion" of the shoulder: the plane of elevation at 90°, the value as elevation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AliasSpec {
    pub name: String,
    /// Per angle, the value it is set to (radians), or null to leave it.
    pub fixed_rad: [Option<f64>; 3],
    /// The angle that takes the alias's value.
    pub dof: usize,
}

/// A joint's anatomical coordinates as written in a model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnglesSpec {
    /// Three body axes, the intrinsic Euler sequence: "YXZ" is flexion about the parent's y,
    /// then ab/adduction about the floating x, then rotation about the child's z; "ZXZ" the
    /// globe (module docs).
    pub sequence: String,
    pub dofs: [DofSpec; 3],
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub aliases: Vec<AliasSpec>,
}

/// A joint's anatomical coordinates, built.
#[derive(Debug, Clone, PartialEq)]
pub struct JointAngles {
    pub axes: [usize; 3],
    pub dofs: [DofSpec; 3],
    pub aliases: Vec<AliasSpec>,
}

fn axis(k: usize) -> DVec3 {
    [DVec3::X, DVec3::Y, DVec3::Z][k]
}

impl JointAngles {
    pub fn from_spec(s: &AnglesSpec) -> Result<JointAngles, String> {
        let letters: Vec<char> = s.sequence.chars().collect();
        let mut axes = [0usize; 3];
        if letters.len() != 3 {
            return Err(format!("sequence '{}': expected three of X, Y, Z", s.sequence));
        }
        for (k, c) in letters.iter().enumerate() {
            axes[k] = match c {
                'X' => 0,
                'Y' => 1,
                'Z' => 2,
                _ => return Err(format!("sequence '{}': expected three of X, Y, Z (upper case: intrinsic)", s.sequence)),
            };
        }
        if axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(format!("sequence '{}': consecutive axes must differ (three different axes, or the first repeated last)", s.sequence));
        }
        for (k, d) in s.dofs.iter().enumerate() {
            if d.sign != 1.0 && d.sign != -1.0 {
                return Err(format!("dofs[{k}].sign: expected 1 or -1, got {}", d.sign));
            }
            if d.positive.trim().is_empty() || d.positive == d.negative {
                return Err(format!("dofs[{k}]: expected a non-empty positive direction name, different from the negative one"));
            }
        }
        for (k, a) in s.aliases.iter().enumerate() {
            if a.dof > 2 || a.fixed_rad.iter().any(|v| v.is_some_and(|v| !v.is_finite())) {
                return Err(format!("aliases[{k}]: expected an angle index 0 to 2 and finite fixed angles"));
            }
        }
        let mut names: Vec<&str> = s.dofs.iter().flat_map(|d| [d.positive.as_str(), d.negative.as_str()]).filter(|n| !n.is_empty()).collect();
        names.extend(s.aliases.iter().map(|a| a.name.as_str()));
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(format!("direction name '{n}' is used twice"));
            }
        }
        Ok(JointAngles { axes, dofs: s.dofs.clone(), aliases: s.aliases.clone() })
    }

    pub fn to_spec(&self) -> AnglesSpec {
        AnglesSpec { sequence: self.axes.iter().map(|&k| ['X', 'Y', 'Z'][k]).collect(), dofs: self.dofs.clone(), aliases: self.aliases.clone() }
    }

    /// Whether the sequence repeats its first axis (the shoulder's globe).
    pub fn globe(&self) -> bool {
        self.axes[0] == self.axes[2]
    }

    /// The right side's twin of a left joint's coordinates: signs flip on x and z.
    pub fn mirrored(&self) -> JointAngles {
        let mut m = self.clone();
        for (k, d) in m.dofs.iter_mut().enumerate() {
            if self.axes[k] != 1 {
                d.sign = -d.sign;
            }
        }
        m
    }

    /// The three anatomical angles (radians, positive directions) of a parent-relative
    /// rotation. Where the middle angle is ±90° (the first and third axes line up) the first
    /// takes the whole turn and the third is 0.
    pub fn angles(&self, q: DQuat) -> [f64; 3] {
        let m = DMat3::from_quat(q);
        let e = if self.globe() {
            let mut e = euler_globe(self.axes[0], self.axes[1], m);
            // The branch whose middle angle reads positive in its named direction (the
            // mirrored side's sign is −1: its elevation is the raw angle's negative).
            if self.dofs[1].sign < 0.0 {
                e = if e[1].sin() > 1e-9 {
                    [wrap(e[0] + std::f64::consts::PI), -e[1], wrap(e[2] + std::f64::consts::PI)]
                } else {
                    // At a pole (the arm straight down or up) R_b(t₂) = R_b(−t₂): the plane
                    // stays 0 rather than turning to the plane behind the body.
                    [e[0], -e[1], e[2]]
                };
            }
            [e[0], e[1], wrap(e[0] + e[2])]
        } else {
            euler_intrinsic(self.axes, m)
        };
        [self.dofs[0].sign * e[0], self.dofs[1].sign * e[1], self.dofs[2].sign * e[2]]
    }

    /// The rotation with these anatomical angles (radians, positive directions).
    pub fn rotation(&self, angles: [f64; 3]) -> DQuat {
        let t = [self.dofs[0].sign * angles[0], self.dofs[1].sign * angles[1], self.dofs[2].sign * angles[2]];
        let q = |k: usize, a: f64| DQuat::from_axis_angle(axis(self.axes[k]), a);
        let third = if self.globe() { t[2] - t[0] } else { t[2] };
        (q(0, t[0]) * q(1, t[1]) * q(2, third)).normalize()
    }

    /// The angle index and sign of a direction name ("extension" → (0, −1)).
    pub fn find(&self, name: &str) -> Option<(usize, f64)> {
        if name.is_empty() {
            return None;
        }
        self.dofs.iter().enumerate().find_map(|(k, d)| {
            if d.positive == name {
                Some((k, 1.0))
            } else if d.negative == name {
                Some((k, -1.0))
            } else {
                None
            }
        })
    }

    /// The direction names (positive and negative) and the aliases.
    pub fn names(&self) -> Vec<String> {
        let mut n: Vec<String> = self.dofs.iter().flat_map(|d| [d.positive.clone(), d.negative.clone()]).filter(|n| !n.is_empty()).collect();
        n.extend(self.aliases.iter().map(|a| a.name.clone()));
        n
    }

    /// Angles with some directions set by name (radians each, in that direction), starting
    /// from `start`; an alias fixes its angles first. Unknown names are an error listing the
    /// valid ones.
    pub fn set(&self, start: [f64; 3], named: &[(String, f64)]) -> Result<[f64; 3], String> {
        let mut out = start;
        let mut set = [false; 3];
        // Aliases first, so that a named angle given with them wins.
        for (name, v) in named {
            if let Some(a) = self.aliases.iter().find(|a| &a.name == name) {
                for k in 0..3 {
                    if let Some(f) = a.fixed_rad[k] {
                        out[k] = f;
                    }
                }
                out[a.dof] = *v;
                set[a.dof] = true;
            }
        }
        for (name, v) in named {
            if self.aliases.iter().any(|a| &a.name == name) {
                continue;
            }
            let (k, sign) = self.find(name).ok_or_else(|| format!("'{name}' is not a direction of this joint; valid: [{}]", self.names().join(", ")))?;
            if set[k] {
                return Err(format!("'{name}' sets the same angle as another name given ({})", self.dofs[k].positive));
            }
            out[k] = sign * v;
            set[k] = true;
        }
        Ok(out)
    }
}

/// Intrinsic Euler angles of `m` for three different axes `a, b, c`: m = R_a(t₁)·R_b(t₂)·R_c(t₃).
///
/// With ε = +1 for a cyclic sequence (XYZ, YZX, ZXY) and −1 otherwise, the entries of the
/// rotation matrix give sin t₂ = ε·m\[a\]\[c\], tan t₁ = −ε·m\[b\]\[c\] / m\[c\]\[c\] and
/// tan t₃ = −ε·m\[a\]\[b\] / m\[a\]\[a\] (row, column).
pub fn euler_intrinsic(axes: [usize; 3], m: DMat3) -> [f64; 3] {
    let [a, b, c] = axes;
    let eps = if (b + 3 - a) % 3 == 1 { 1.0 } else { -1.0 };
    let r = |i: usize, j: usize| m.col(j)[i];
    let s2 = (eps * r(a, c)).clamp(-1.0, 1.0);
    let t2 = s2.asin();
    if s2.abs() < 1.0 - 1e-12 {
        let t1 = (-eps * r(b, c)).atan2(r(c, c));
        let t3 = (-eps * r(a, b)).atan2(r(a, a));
        [t1, t2, t3]
    } else {
        // Gimbal lock: the first and third axes coincide; put the turn on the first.
        let t1 = (eps * r(c, b)).atan2(r(b, b));
        [t1, t2, 0.0]
    }
}

fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let w = (a + std::f64::consts::PI).rem_euclid(t) - std::f64::consts::PI;
    if w <= -std::f64::consts::PI {
        w + t
    } else {
        w
    }
}

/// Intrinsic proper Euler angles of `m` for the sequence a-b-a: m = R_a(t₁)·R_b(t₂)·R_a(t₃),
/// t₂ in \[0, π\]. With c the third axis and ε = +1 when (a, b, c) is cyclic:
/// cos t₂ = m\[a\]\[a\], tan t₁ = m\[b\]\[a\] / (−ε·m\[c\]\[a\]), tan t₃ = m\[a\]\[b\] / (ε·m\[a\]\[c\]).
/// At t₂ = 0 or π the whole turn is put on the third angle (the axial rotation).
pub fn euler_globe(a: usize, b: usize, m: DMat3) -> [f64; 3] {
    let c = 3 - a - b;
    let eps = if (b + 3 - a) % 3 == 1 { 1.0 } else { -1.0 };
    let r = |i: usize, j: usize| m.col(j)[i];
    let t2 = r(a, a).clamp(-1.0, 1.0).acos();
    if t2.sin() > 1e-9 {
        let t1 = r(b, a).atan2(-eps * r(c, a));
        let t3 = r(a, b).atan2(eps * r(a, c));
        [t1, t2, t3]
    } else {
        // m is a turn about a (t₂ = 0) or a half turn about b followed by one: all on t₃.
        let t3 = if t2 < 1.0 { (eps * r(c, b)).atan2(r(b, b)) } else { (-eps * r(c, b)).atan2(r(b, b)) };
        [0.0, t2, t3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dofs() -> [DofSpec; 3] {
        let d = |p: &str, n: &str, s: f64| DofSpec { positive: p.into(), negative: n.into(), sign: s, verbs: [format!("{p}ed"), format!("{n}ed")] };
        [d("flexion", "extension", -1.0), d("abduction", "adduction", 1.0), d("internal_rotation", "external_rotation", -1.0)]
    }

    #[test]
    fn euler_round_trips_for_every_sequence() {
        for seq in ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"] {
            let j = JointAngles::from_spec(&AnglesSpec { sequence: seq.into(), dofs: dofs(), aliases: vec![] }).unwrap();
            for angles in [[0.3, -0.5, 1.1], [-2.0, 1.2, 0.4], [0.0, 0.0, 0.0], [3.0, -1.5, -3.0]] {
                let got = j.angles(j.rotation(angles));
                for k in 0..3 {
                    assert!((got[k] - angles[k]).abs() < 1e-9, "{seq} {angles:?} -> {got:?}");
                }
            }
        }
    }

    #[test]
    fn the_globe_round_trips_and_reads_flexion_without_rotation() {
        let mut d = dofs();
        d[0] = DofSpec { positive: "plane_of_elevation".into(), negative: "".into(), sign: -1.0, verbs: ["".into(), "".into()] };
        d[1] = DofSpec { positive: "elevation".into(), negative: "".into(), sign: 1.0, verbs: ["elevated".into(), "".into()] };
        let j = JointAngles::from_spec(&AnglesSpec { sequence: "ZXZ".into(), dofs: d, aliases: vec![] }).unwrap();
        for angles in [[0.3, 0.5, 1.1], [-2.0, 2.9, 0.4], [1.5, 1.0, -3.0], [0.0, 0.2, 0.0]] {
            let got = j.angles(j.rotation(angles));
            for k in 0..3 {
                assert!((got[k] - angles[k]).abs() < 1e-9, "{angles:?} -> {got:?}");
            }
        }
        // Arm hanging, turned about its axis: all of it is axial rotation.
        let q = DQuat::from_rotation_z(0.7);
        let a = j.angles(q);
        assert!(a[0].abs() < 1e-12 && a[1].abs() < 1e-9 && (a[2] + 0.7).abs() < 1e-9, "{a:?}");
        // Pure flexion (arm forward about y): plane 90°, no axial rotation.
        let a = j.angles(DQuat::from_rotation_y(-0.4));
        assert!((a[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-9 && (a[1] - 0.4).abs() < 1e-9 && a[2].abs() < 1e-9, "{a:?}");
    }

    #[test]
    fn the_mirrored_globe_reads_the_same_angles() {
        let mut d = dofs();
        d[0] = DofSpec { positive: "plane_of_elevation".into(), negative: "".into(), sign: -1.0, verbs: ["".into(), "".into()] };
        d[1] = DofSpec { positive: "elevation".into(), negative: "".into(), sign: 1.0, verbs: ["elevated".into(), "".into()] };
        let left = JointAngles::from_spec(&AnglesSpec { sequence: "ZXZ".into(), dofs: d, aliases: vec![] }).unwrap();
        let right = left.mirrored();
        let m = DMat3::from_diagonal(DVec3::new(1.0, -1.0, 1.0));
        for angles in [[0.3, 0.5, 1.1], [1.5707, 1.5707, 0.0], [-2.0, 2.9, 0.4]] {
            let q = left.rotation(angles);
            let qm = DQuat::from_mat3(&(m * DMat3::from_quat(q) * m));
            let (a, b) = (left.angles(q), right.angles(qm));
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-9, "{a:?} {b:?}");
            }
            assert!(right.rotation(b).dot(qm).abs() > 1.0 - 1e-12);
        }
    }

    #[test]
    fn gimbal_lock_keeps_the_rotation() {
        let j = JointAngles::from_spec(&AnglesSpec { sequence: "YXZ".into(), dofs: dofs(), aliases: vec![] }).unwrap();
        let q = j.rotation([0.4, std::f64::consts::FRAC_PI_2, 0.3]);
        let back = j.rotation(j.angles(q));
        assert!(q.dot(back).abs() > 1.0 - 1e-9);
    }

    #[test]
    fn mirroring_flips_x_and_z_angles_only() {
        let left = JointAngles::from_spec(&AnglesSpec { sequence: "YXZ".into(), dofs: dofs(), aliases: vec![] }).unwrap();
        let right = left.mirrored();
        assert_eq!([right.dofs[0].sign, right.dofs[1].sign, right.dofs[2].sign], [-1.0, -1.0, 1.0]);
        // Mirroring a rotation (M R M, M = diag(1, -1, 1)) gives the same anatomical angles.
        let q = left.rotation([0.5, 0.2, -0.3]);
        let m = DMat3::from_diagonal(DVec3::new(1.0, -1.0, 1.0));
        let qm = DQuat::from_mat3(&(m * DMat3::from_quat(q) * m));
        let (a, b) = (left.angles(q), right.angles(qm));
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-9, "{a:?} {b:?}");
        }
    }

    #[test]
    fn bad_specs_say_what_is_wrong() {
        let bad = |seq: &str| JointAngles::from_spec(&AnglesSpec { sequence: seq.into(), dofs: dofs(), aliases: vec![] }).unwrap_err();
        assert!(bad("YYZ").contains("must differ"));
        assert!(bad("XYY").contains("must differ"));
        assert!(bad("yxz").contains("upper case"));
        let mut d = dofs();
        d[1].positive = "flexion".into();
        assert!(JointAngles::from_spec(&AnglesSpec { sequence: "YXZ".into(), dofs: d, aliases: vec![] }).unwrap_err().contains("twice"));
    }
}

/// Anatomical angles of every joint for `n` frames of parent-relative rotations
/// (`rotations[f * J + j]`): `n × J × 3` radians, NaN for joints without angles. On all
/// cores.
pub fn angles_batch(model: &super::BodyModel, rotations: &[DQuat], n: usize) -> Vec<f64> {
    use rayon::prelude::*;
    let nj = model.n_joints();
    let mut out = vec![f64::NAN; n * nj * 3];
    out.par_chunks_mut((nj * 3).max(1)).enumerate().for_each(|(f, chunk)| {
        for j in 0..nj {
            if let Some(a) = &model.joint_angles[j] {
                chunk[j * 3..j * 3 + 3].copy_from_slice(&a.angles(rotations[f * nj + j]));
            }
        }
    });
    out
}

/// Parent-relative rotations from anatomical angles (`n × J × 3` radians; joints without
/// angles, or with a NaN angle, keep `keep`'s rotation, else the identity).
pub fn rotations_from_angles(model: &super::BodyModel, angles: &[f64], n: usize, keep: Option<&[DQuat]>) -> Vec<DQuat> {
    let nj = model.n_joints();
    (0..n * nj)
        .map(|i| {
            let j = i % nj;
            let t = [angles[i * 3], angles[i * 3 + 1], angles[i * 3 + 2]];
            match &model.joint_angles[j] {
                Some(a) if t.iter().all(|v| v.is_finite()) => a.rotation(t),
                _ => keep.map_or(DQuat::IDENTITY, |k| k[i]),
            }
        })
        .collect()
}
