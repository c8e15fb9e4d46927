//! A sphere body built directly from any imported skeleton, so a file can be seen without a
//! joint map: a segment per capture joint (its frame at the joint, axes the file's at rest),
//! a ball joint per bone (a free joint at each root), and spheres along every bone.
//!
//! The capture's own local rotations and root translations then pose it as they are: both
//! chain world = parent · offset · rotation with frames aligned at rest. Bone spheres have a
//! radius of 17 % of the bone's length, within 15 to 90 mm (a limb's girth over its length in
//! the default body's anthropometry: thigh 0.21, upper arm 0.18, forearm 0.16, shank 0.14),
//! spaced one radius apart; each joint with bones carries a sphere of its thickest bone's
//! radius, so bones join smoothly at any angle (the seed's sphere at the joint). Mass is
//! shared by sphere volume.

use crate::capture::animation::Animation;
use crate::error::{Error, Result};
use crate::model::spec::*;
use crate::model::BodyModel;
use glam::DVec3;

const RADIUS_OF_LENGTH: f64 = 0.17;
const RADIUS_RANGE: (f64, f64) = (0.015, 0.09);
use crate::limits::MAX_BONE_M;

pub fn skeleton_body(anim: &Animation, total_mass_kg: f64) -> Result<BodyModel> {
    let nj = anim.n_joints();
    if nj == 0 {
        return Err(Error::value("the skeleton has no joints"));
    }
    if !(total_mass_kg.is_finite() && total_mass_kg > 0.0) {
        return Err(Error::value(format!("mass {total_mass_kg} kg: expected a positive number")));
    }
    // Unique segment names: repeated joint names get "#2", "#3", ...
    let mut names: Vec<String> = Vec::with_capacity(nj);
    for n in &anim.names {
        let mut name = n.clone();
        let mut k = 2;
        while name == "stage" || names.contains(&name) {
            name = format!("{n}#{k}");
            k += 1;
        }
        names.push(name);
    }
    let m = anim.metres_per_unit;
    // Bones: (joint, vector to the child joint or end site, metres).
    let mut bones: Vec<Vec<DVec3>> = vec![Vec::new(); nj];
    for j in 0..nj {
        if let Some(p) = anim.parent[j] {
            bones[p].push(anim.offset[j] * m);
        }
    }
    for (j, o) in &anim.end_sites {
        bones[*j].push(*o * m);
    }
    for (j, b) in bones.iter().enumerate() {
        if let Some(long) = b.iter().find(|v| !(v.length() <= MAX_BONE_M)) {
            return Err(Error::value(format!("joint '{}': a bone {:.3e} m long; the skeleton's spheres are drawn for bones up to {MAX_BONE_M} m (check the file's units)", anim.names[j], long.length())));
        }
    }
    let radius = |l: f64| (RADIUS_OF_LENGTH * l).clamp(RADIUS_RANGE.0, RADIUS_RANGE.1);
    let mut spheres = Vec::new();
    for j in 0..nj {
        let long: Vec<&DVec3> = bones[j].iter().filter(|b| b.length() > 1e-6).collect();
        if long.is_empty() {
            continue;
        }
        let thickest = long.iter().map(|b| radius(b.length())).fold(0.0, f64::max);
        spheres.push(SphereSpec { segment: names[j].clone(), center: DVec3::ZERO, radius: thickest, subpart: None, subpart_direction: None, protrusion_m: None });
        for b in long {
            let r = radius(b.length());
            let n = (b.length() / r).ceil() as usize;
            for k in 1..=n {
                spheres.push(SphereSpec { segment: names[j].clone(), center: *b * (k as f64 / n as f64), radius: r, subpart: None, subpart_direction: None, protrusion_m: None });
            }
        }
    }
    let volume: f64 = spheres.iter().map(|s| s.radius.powi(3)).sum();
    let mut segments = vec![SegmentSpec { name: "stage".into(), mass_kg: 0.0, directions: DirectionsSpec::default(), twist: None, soft_tissue_m: None }];
    for name in &names {
        let v: f64 = spheres.iter().filter(|s| &s.segment == name).map(|s| s.radius.powi(3)).sum();
        segments.push(SegmentSpec { name: name.clone(), mass_kg: total_mass_kg * v / volume.max(f64::MIN_POSITIVE), directions: DirectionsSpec::default(), twist: None, soft_tissue_m: None });
    }
    let joints = (0..nj)
        .map(|j| match anim.parent[j] {
            None => JointSpec { name: names[j].clone(), parent: "stage".into(), child: names[j].clone(), kind: JointKind::Free, in_parent: DVec3::ZERO, in_child: DVec3::ZERO, stop: None, angles: None },
            Some(p) => JointSpec { name: names[j].clone(), parent: names[p].clone(), child: names[j].clone(), kind: JointKind::Ball, in_parent: anim.offset[j] * m, in_child: DVec3::ZERO, stop: None, angles: None },
        })
        .collect();
    let spec = ModelSpec {
        format: FORMAT.into(),
        version: VERSION,
        name: "skeleton".into(),
        source: format!("spheres along the bones of a {nj}-joint capture skeleton, {} spheres", spheres.len()),
        stage: "stage".into(),
        segments,
        joints,
        levels: vec![LevelSpec { name: "full".into(), spheres }],
    };
    BodyModel::from_spec(&spec)
}
