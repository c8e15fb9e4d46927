//! Validation of a [`ModelSpec`] into a [`BodyModel`]; every error names its JSON path.

use super::anatomy::JointAngles;
use super::directions::DirectionTable;
use super::spec::*;
use super::stops::{Coupled, JointStop};
use super::{BodyModel, SphereLevel, Twist};
use crate::error::{Error, Result};
use glam::DVec3;
use std::collections::HashMap;

fn finite_vec(v: DVec3, path: &str) -> Result<DVec3> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::model(path, format!("expected three finite numbers, got {v}")))
    }
}

fn unit_vec(v: DVec3, path: &str) -> Result<DVec3> {
    let v = finite_vec(v, path)?;
    if v.length() < 1e-9 {
        return Err(Error::model(path, "expected a non-zero direction vector"));
    }
    // Unit to machine precision already: keep the bits, so files round-trip exactly.
    if (v.length_squared() - 1.0).abs() <= 4.0 * f64::EPSILON {
        return Ok(v);
    }
    // Scaled by its largest component first, so huge components (1e308) cannot overflow
    // the length to infinity and the direction to zero.
    let w = v / v.abs().max_element();
    Ok(w / w.length())
}

fn name_map(names: &[String], what: &str) -> Result<HashMap<String, usize>> {
    let mut map = HashMap::new();
    for (i, n) in names.iter().enumerate() {
        if n.trim().is_empty() {
            return Err(Error::model(format!("{what}[{i}].name"), "expected a non-empty name"));
        }
        if let Some(first) = map.insert(n.clone(), i) {
            return Err(Error::model(format!("{what}[{i}].name"), format!("duplicate name '{n}' (also {what}[{first}])")));
        }
    }
    Ok(map)
}

fn lookup(map: &HashMap<String, usize>, names: &[String], name: &str, path: &str) -> Result<usize> {
    map.get(name).copied().ok_or_else(|| {
        let valid = names.iter().map(|v| format!("'{v}'")).collect::<Vec<_>>().join(", ");
        Error::model(path, format!("unknown segment '{name}'; valid names: [{valid}]"))
    })
}

fn check_stop(s: &JointStop, path: &str) -> Result<()> {
    let angle = |a: f64, p: &str| {
        if a.is_finite() && a > 0.0 && a <= std::f64::consts::PI {
            Ok(())
        } else {
            Err(Error::model(format!("{path}.{p}"), format!("expected a half-angle in (0, π] radians, got {a}")))
        }
    };
    let twist = |t: [f64; 2]| {
        if t[0].is_finite() && t[1].is_finite() && t[0] <= t[1] {
            Ok(())
        } else {
            Err(Error::model(format!("{path}.twist_range_rad"), format!("expected finite [min, max] with min ≤ max, got {t:?}")))
        }
    };
    match s {
        JointStop::Cone { axis_in_parent, axis_in_child, half_angle_rad, twist_range_rad } => {
            unit_vec(*axis_in_parent, &format!("{path}.axis_in_parent"))?;
            unit_vec(*axis_in_child, &format!("{path}.axis_in_child"))?;
            angle(*half_angle_rad, "half_angle_rad")?;
            twist(*twist_range_rad)
        }
        JointStop::EllipticCone { axis_in_parent, axis_in_child, major_in_parent, half_angles_rad, twist_range_rad } => {
            let a = unit_vec(*axis_in_parent, &format!("{path}.axis_in_parent"))?;
            unit_vec(*axis_in_child, &format!("{path}.axis_in_child"))?;
            let m = unit_vec(*major_in_parent, &format!("{path}.major_in_parent"))?;
            if a.dot(m).abs() > 1e-6 {
                return Err(Error::model(format!("{path}.major_in_parent"), "expected a direction perpendicular to axis_in_parent"));
            }
            angle(half_angles_rad[0], "half_angles_rad[0]")?;
            angle(half_angles_rad[1], "half_angles_rad[1]")?;
            twist(*twist_range_rad)
        }
        JointStop::Ranges { min_rad, max_rad, couplings } => {
            for k in 0..3 {
                let (lo, hi) = (min_rad[k], max_rad[k]);
                if !(lo.is_finite() && hi.is_finite() && lo <= hi && lo >= -std::f64::consts::PI && hi <= std::f64::consts::PI) {
                    return Err(Error::model(format!("{path}.min_rad[{k}]"), format!("expected min ≤ max within [-π, π], got [{lo}, {hi}]")));
                }
            }
            for (c, cp) in couplings.iter().enumerate() {
                let p = format!("{path}.couplings[{c}].points_rad");
                if cp.points_rad.is_empty() || cp.points_rad.iter().any(|q| !(q[0].is_finite() && q[1].is_finite())) {
                    return Err(Error::model(p, "expected one or more [other angle, limit] pairs of finite radians"));
                }
                if cp.points_rad.windows(2).any(|w| w[1][0] <= w[0][0]) {
                    return Err(Error::model(p, "expected the other angle to increase from point to point"));
                }
            }
            Ok(())
        }
    }
}

/// A stop of anatomical ranges needs the joint's angles; its couplings name joints and
/// directions that must exist.
fn resolve_couplings(stop: &Option<JointStop>, j: usize, names: &[String], angles: &[Option<JointAngles>], path: &str) -> Result<Vec<Coupled>> {
    let Some(JointStop::Ranges { couplings, .. }) = stop else { return Ok(Vec::new()) };
    let Some(own) = &angles[j] else {
        return Err(Error::model(format!("{path}.stop"), "a stop of anatomical ranges needs the joint's \"angles\""));
    };
    let mut out = Vec::new();
    for (c, cp) in couplings.iter().enumerate() {
        let p = format!("{path}.stop.couplings[{c}]");
        let (dof, sign) = own.find(&cp.dof).ok_or_else(|| Error::model(format!("{p}.dof"), format!("'{}' is not a direction of this joint; valid: [{}]", cp.dof, own.names().join(", "))))?;
        let (jname, dname) = cp.by.split_once('.').ok_or_else(|| Error::model(format!("{p}.by"), format!("expected \"joint.direction\", got '{}'", cp.by)))?;
        let other = names.iter().position(|n| n == jname).ok_or_else(|| Error::model(format!("{p}.by"), format!("unknown joint '{jname}'; valid names: [{}]", names.join(", "))))?;
        let Some(oa) = &angles[other] else { return Err(Error::model(format!("{p}.by"), format!("joint '{jname}' has no anatomical angles"))) };
        let (odof, osign) = oa.find(dname).ok_or_else(|| Error::model(format!("{p}.by"), format!("'{dname}' is not a direction of '{jname}'; valid: [{}]", oa.names().join(", "))))?;
        out.push(Coupled { dof, upper: sign > 0.0, joint: other, joint_dof: odof, joint_sign: osign, points: cp.points_rad.clone(), why: cp.why.clone() });
    }
    Ok(out)
}

pub(super) fn build(spec: &ModelSpec) -> Result<BodyModel> {
    if spec.format != FORMAT {
        return Err(Error::model("format", format!("expected \"{FORMAT}\", got \"{}\"", spec.format)));
    }
    if spec.version != VERSION {
        return Err(Error::model("version", format!("expected {VERSION} (the only version this build reads), got {}", spec.version)));
    }
    let segment_names: Vec<String> = spec.segments.iter().map(|s| s.name.clone()).collect();
    let seg_map = name_map(&segment_names, "segments")?;
    let stage = lookup(&seg_map, &segment_names, &spec.stage, "stage")?;

    let mut masses = Vec::new();
    let mut soft = Vec::new();
    let mut directions = Vec::new();
    let mut twists = Vec::new();
    for (i, s) in spec.segments.iter().enumerate() {
        if !(s.mass_kg.is_finite() && s.mass_kg >= 0.0) {
            return Err(Error::model(format!("segments[{i}].mass_kg"), format!("expected a finite mass ≥ 0, got {}", s.mass_kg)));
        }
        masses.push(s.mass_kg);
        let t = s.soft_tissue_m.unwrap_or(0.0);
        if !(t.is_finite() && (0.0..1.0).contains(&t)) {
            return Err(Error::model(format!("segments[{i}].soft_tissue_m"), format!("expected a depth in metres from 0 to 1, got {t}")));
        }
        soft.push(t);
        let mut table = DirectionTable::STANDARD;
        for (d, v) in s.directions.entries() {
            if let Some(v) = v {
                table.0[d.index()] = unit_vec(v, &format!("segments[{i}].directions.{}", d.name()))?;
            }
        }
        directions.push(table);
        twists.push(match &s.twist {
            None => None,
            Some(t) => {
                let p = format!("segments[{i}].twist");
                let axis = unit_vec(t.axis, &format!("{p}.axis"))?;
                let origin = finite_vec(t.origin, &format!("{p}.origin"))?;
                if !(t.length_m.is_finite() && t.length_m > 0.0) {
                    return Err(Error::model(format!("{p}.length_m"), format!("expected a positive length, got {}", t.length_m)));
                }
                Some(Twist { axis, origin, length_m: t.length_m })
            }
        });
    }

    let joint_names: Vec<String> = spec.joints.iter().map(|j| j.name.clone()).collect();
    name_map(&joint_names, "joints")?;
    let n = segment_names.len();
    let mut parent_joint: Vec<Option<usize>> = vec![None; n];
    let mut segment_joints: Vec<Vec<usize>> = vec![Vec::new(); n];
    let (mut jp, mut jc, mut jk, mut ja, mut jb, mut js) = (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut jangles = Vec::new();
    for (j, spec_j) in spec.joints.iter().enumerate() {
        let p = lookup(&seg_map, &segment_names, &spec_j.parent, &format!("joints[{j}].parent"))?;
        let c = lookup(&seg_map, &segment_names, &spec_j.child, &format!("joints[{j}].child"))?;
        if p == c {
            return Err(Error::model(format!("joints[{j}].child"), format!("a joint joins two different segments; both are '{}'", spec_j.child)));
        }
        if c == stage {
            return Err(Error::model(format!("joints[{j}].child"), format!("the stage '{}' is the root of the tree and cannot be a joint's child", spec.stage)));
        }
        if let Some(other) = parent_joint[c] {
            return Err(Error::model(
                format!("joints[{j}].child"),
                format!("segment '{}' is already the child of joints[{other}] '{}'; each segment has one parent joint (a second one would close a cycle)", spec_j.child, joint_names[other]),
            ));
        }
        parent_joint[c] = Some(j);
        segment_joints[p].push(j);
        segment_joints[c].push(j);
        jp.push(p);
        jc.push(c);
        jk.push(spec_j.kind);
        ja.push(finite_vec(spec_j.in_parent, &format!("joints[{j}].in_parent"))?);
        jb.push(finite_vec(spec_j.in_child, &format!("joints[{j}].in_child"))?);
        js.push(match &spec_j.stop {
            None => None,
            Some(s) => {
                check_stop(s, &format!("joints[{j}].stop"))?;
                Some(s.clone())
            }
        });
        jangles.push(match &spec_j.angles {
            None => None,
            Some(a) => {
                Some(JointAngles::from_spec(a).map_err(|e| Error::model(format!("joints[{j}].angles"), e))?)
            }
        });
    }
    let mut couplings = Vec::new();
    for j in 0..js.len() {
        couplings.push(resolve_couplings(&js[j], j, &joint_names, &jangles, &format!("joints[{j}]"))?);
    }

    // Every segment must hang from the stage: walk parents; a walk that never reaches the
    // stage is either unattached (no parent joint) or a cycle.
    let mut canonical_order = vec![stage];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (j, &c) in jc.iter().enumerate() {
        children[jp[j]].push(c);
    }
    let mut k = 0;
    while k < canonical_order.len() {
        let s = canonical_order[k];
        canonical_order.extend(children[s].iter().copied());
        k += 1;
    }
    if canonical_order.len() != n {
        let reached: Vec<bool> = (0..n).map(|s| canonical_order.contains(&s)).collect();
        let s = (0..n).find(|&s| !reached[s]).unwrap_or(0);
        return Err(match parent_joint[s] {
            None => Error::model(
                format!("segments[{s}]"),
                format!("segment '{}' is not connected to the stage '{}': no joint has it as child (missing parent)", segment_names[s], spec.stage),
            ),
            Some(_) => {
                let mut cycle = vec![segment_names[s].clone()];
                let mut cur = s;
                loop {
                    cur = jp[parent_joint[cur].expect("unreached segments all have parents here")];
                    cycle.push(segment_names[cur].clone());
                    if cur == s || cycle.len() > n {
                        break;
                    }
                }
                Error::model(format!("segments[{s}]"), format!("joints form a cycle not attached to the stage: {}", cycle.join(" ← ")))
            }
        });
    }

    if spec.levels.is_empty() {
        return Err(Error::model("levels", "expected at least one level of detail"));
    }
    let level_names: Vec<String> = spec.levels.iter().map(|l| l.name.clone()).collect();
    name_map(&level_names, "levels")?;
    let mut levels = Vec::new();
    for (li, l) in spec.levels.iter().enumerate() {
        levels.push(build_level(l, li, &seg_map, &segment_names, &twists)?);
    }

    for l in &mut levels {
        l.soft = (0..l.len()).map(|k| soft[l.segment[k]] + l.protrusion[k]).collect();
    }
    Ok(BodyModel {
        name: spec.name.clone(),
        source: spec.source.clone(),
        stage,
        segment_names,
        segment_mass_kg: masses,
        segment_soft_tissue_m: soft,
        directions,
        twist: twists,
        joint_names,
        joint_parent: jp,
        joint_child: jc,
        joint_kind: jk,
        joint_in_parent: ja,
        joint_in_child: jb,
        joint_stop: js,
        joint_angles: jangles,
        joint_couplings: couplings,
        parent_joint,
        segment_joints,
        canonical_order,
        levels,
    })
}

fn build_level(
    l: &LevelSpec,
    li: usize,
    seg_map: &HashMap<String, usize>,
    names: &[String],
    twists: &[Option<Twist>],
) -> Result<SphereLevel> {
    let mut rows = Vec::with_capacity(l.spheres.len());
    for (k, s) in l.spheres.iter().enumerate() {
        let p = format!("levels[{li}].spheres[{k}]");
        let seg = lookup(seg_map, names, &s.segment, &format!("{p}.segment"))?;
        let center = finite_vec(s.center, &format!("{p}.center"))?;
        if !(s.radius.is_finite() && s.radius > 0.0) {
            return Err(Error::model(format!("{p}.radius"), format!("expected a positive finite radius, got {}", s.radius)));
        }
        if s.subpart_direction.is_some() && s.subpart.is_none() {
            return Err(Error::model(format!("{p}.subpart_direction"), "a subpart direction needs a subpart name"));
        }
        let protrusion = s.protrusion_m.unwrap_or(0.0);
        if !(protrusion.is_finite() && protrusion >= 0.0 && protrusion <= s.radius) {
            return Err(Error::model(format!("{p}.protrusion_m"), format!("expected a depth from 0 to the radius, got {protrusion}")));
        }
        rows.push((seg, center, s.radius, s.subpart.clone(), s.subpart_direction, protrusion));
    }
    // Stable sort by segment: spheres of a segment are contiguous, file order kept inside.
    rows.sort_by_key(|r| r.0);
    let n = names.len();
    let mut level = SphereLevel {
        name: l.name.clone(),
        segment: Vec::new(),
        center: Vec::new(),
        radius: Vec::new(),
        subpart: Vec::new(),
        subpart_direction: Vec::new(),
        segment_range: vec![(0, 0); n],
        twist_fraction: Vec::new(),
        protrusion: Vec::new(),
        soft: Vec::new(),
        packed: Vec::new(),
        blocks: Vec::new(),
        segment_blocks: vec![(0, 0); n],
        rest_bits: Vec::new(),
        capsule: Vec::new(),
    };
    for (i, (seg, c, r, sp, sd, pr)) in rows.into_iter().enumerate() {
        level.protrusion.push(pr);
        if level.segment_range[seg] == (0, 0) {
            level.segment_range[seg] = (i, i);
        }
        level.segment_range[seg].1 = i + 1;
        level.twist_fraction.push(twists[seg].map_or(0.0, |t| t.fraction(c)));
        level.packed.push([c.x, c.y, c.z, r]);
        level.segment.push(seg);
        level.center.push(c);
        level.radius.push(r);
        level.subpart.push(sp);
        level.subpart_direction.push(sd);
    }
    for s in 0..n {
        let (a, b) = level.segment_range[s];
        let start = level.blocks.len();
        level.blocks.extend(crate::simd::pack_blocks(&level.packed[a..b]));
        level.segment_blocks[s] = (start, level.blocks.len());
    }
    Ok(level)
}

pub(super) fn to_spec(m: &BodyModel) -> ModelSpec {
    let segments = (0..m.n_segments())
        .map(|s| SegmentSpec {
            name: m.segment_names[s].clone(),
            mass_kg: m.segment_mass_kg[s],
            directions: DirectionsSpec::from_table(&m.directions[s]),
            twist: m.twist[s].map(|t| TwistSpec { axis: t.axis, origin: t.origin, length_m: t.length_m }),
            soft_tissue_m: (m.segment_soft_tissue_m[s] != 0.0).then_some(m.segment_soft_tissue_m[s]),
        })
        .collect();
    let joints = (0..m.n_joints())
        .map(|j| JointSpec {
            name: m.joint_names[j].clone(),
            parent: m.segment_names[m.joint_parent[j]].clone(),
            child: m.segment_names[m.joint_child[j]].clone(),
            kind: m.joint_kind[j],
            in_parent: m.joint_in_parent[j],
            in_child: m.joint_in_child[j],
            stop: m.joint_stop[j].clone(),
            angles: m.joint_angles[j].as_ref().map(|a| a.to_spec()),
        })
        .collect();
    let levels = m
        .levels
        .iter()
        .map(|l| LevelSpec {
            name: l.name.clone(),
            spheres: (0..l.len())
                .map(|k| SphereSpec {
                    segment: m.segment_names[l.segment[k]].clone(),
                    center: l.center[k],
                    radius: l.radius[k],
                    subpart: l.subpart[k].clone(),
                    subpart_direction: l.subpart_direction[k],
                    protrusion_m: (l.protrusion[k] > 0.0).then_some(l.protrusion[k]),
                })
                .collect(),
        })
        .collect();
    ModelSpec {
        format: FORMAT.to_string(),
        version: VERSION,
        name: m.name.clone(),
        source: m.source.clone(),
        stage: m.segment_names[m.stage].clone(),
        segments,
        joints,
        levels,
    }
}

