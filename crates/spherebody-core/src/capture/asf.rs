//! Acclaim ASF (skeleton) and AMC (motion), as the CMU database writes them (GUIDE §6):
//! `:units` (`length 0.45` → one unit is 1/0.45 inch; `angle deg|rad`), per bone `direction`
//! and `length` in the global rest frame, `axis ax ay az ORDER`, a `dof` subset in file order,
//! multi-line `limits`, `:root` order/axis/position/orientation, `:hierarchy`. AMC frames list
//! the bones with dofs, values in dof order; no frame rate is stored (CMU: 120 Hz).
//!
//! A bone's rotation relative to its parent is `C·M·C⁻¹`: C from its axis angles, M from the
//! frame's dof values (each composed in its listed order about fixed axes: `XYZ` → Rz·Ry·Rx).
//! Joints sit at bone starts; a bone's start is its parent's end, so a joint's rest offset is its
//! parent bone's vector `length · direction`, and bone ends without children are end sites.

use super::animation::Animation;
use crate::error::{Error, Result};
use glam::{DMat3, DQuat, DVec3};

#[derive(Debug, Clone, PartialEq)]
pub struct AsfBone {
    pub name: String,
    pub direction: DVec3,
    pub length: f64,
    pub axis: DMat3,
    /// Dof channels in file order: (axis 0..2, is translation).
    pub dof: Vec<(usize, bool)>,
    pub limits: Vec<(f64, f64)>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct AsfSkeleton {
    /// Bone 0 is the root (no length); the rest in file order.
    pub bones: Vec<AsfBone>,
    pub parent: Vec<Option<usize>>,
    pub root_position: DVec3,
    pub metres_per_unit: f64,
    pub degrees: bool,
}

fn axis_of(c: char) -> Option<usize> {
    match c.to_ascii_lowercase() {
        'x' => Some(0),
        'y' => Some(1),
        'z' => Some(2),
        _ => None,
    }
}

/// Rotations about fixed axes applied in the listed order (`XYZ` → Rz·Ry·Rx).
fn fixed_axes(angles: &[(usize, f64)], degrees: bool) -> DMat3 {
    angles.iter().fold(DMat3::IDENTITY, |m, &(a, v)| {
        let v = if degrees { v.to_radians() } else { v };
        let r = match a {
            0 => DMat3::from_rotation_x(v),
            1 => DMat3::from_rotation_y(v),
            _ => DMat3::from_rotation_z(v),
        };
        r * m
    })
}

struct Cursor<'a> {
    origin: &'a str,
    lines: Vec<(usize, &'a str)>,
    at: usize,
}

impl<'a> Cursor<'a> {
    fn new(text: &'a str, origin: &'a str) -> Self {
        let lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty() && !l.starts_with('#')).collect();
        Cursor { origin, lines, at: 0 }
    }
    fn peek(&self) -> Option<&'a str> {
        self.lines.get(self.at).map(|l| l.1)
    }
    fn next(&mut self) -> Option<&'a str> {
        let l = self.peek();
        self.at += 1;
        l
    }
    fn err(&self, message: impl Into<String>) -> Error {
        let line = self.lines.get(self.at.saturating_sub(1)).or(self.lines.last()).map_or(0, |l| l.0);
        Error::Parse { location: format!("{}:{}", self.origin, line), message: message.into() }
    }
}

fn num(c: &Cursor, tok: Option<&str>, what: &str) -> Result<f64> {
    let t = tok.ok_or_else(|| c.err(format!("{what}: missing number")))?;
    t.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| c.err(format!("{what}: '{t}' is not a finite number")))
}

fn vec3(c: &Cursor, rest: &str, what: &str) -> Result<DVec3> {
    let mut it = rest.split_ascii_whitespace();
    Ok(DVec3::new(num(c, it.next(), what)?, num(c, it.next(), what)?, num(c, it.next(), what)?))
}

fn dof_token(c: &Cursor, t: &str) -> Result<(usize, bool)> {
    let t = t.to_ascii_lowercase();
    let mut chars = t.chars();
    let last = chars.next_back();
    let kind = chars.as_str();
    let a = last.and_then(axis_of).ok_or_else(|| c.err(format!("dof '{t}': expected rx, ry, rz, tx, ty, tz (or l)")))?;
    match kind {
        "r" => Ok((a, false)),
        "t" => Ok((a, true)),
        _ => Err(c.err(format!("dof '{t}': expected rx, ry, rz, tx, ty, tz"))),
    }
}

pub fn parse_asf(text: &str, origin: &str) -> Result<AsfSkeleton> {
    let mut c = Cursor::new(text, origin);
    let mut sk = AsfSkeleton {
        bones: vec![AsfBone { name: "root".into(), direction: DVec3::ZERO, length: 0.0, axis: DMat3::IDENTITY, dof: Vec::new(), limits: Vec::new() }],
        parent: vec![None],
        root_position: DVec3::ZERO,
        metres_per_unit: 0.0254,
        degrees: true,
    };
    let mut root_axis_order: Vec<usize> = vec![0, 1, 2];
    let mut root_orientation = DVec3::ZERO;
    let mut have_hierarchy = false;
    while let Some(line) = c.next() {
        let key = line.split_once(char::is_whitespace).map_or(line, |(k, _)| k);
        match key.to_ascii_lowercase().as_str() {
            ":version" | ":name" => {}
            ":units" => {
                while let Some(l) = c.peek().filter(|l| !l.starts_with(':')) {
                    c.next();
                    let mut it = l.split_ascii_whitespace();
                    match (it.next(), it.next()) {
                        (Some("length"), v) => sk.metres_per_unit = 0.0254 / num(&c, v, "units length").and_then(|v| if v > 0.0 { Ok(v) } else { Err(c.err("units length: expected > 0")) })?,
                        (Some("angle"), Some(a)) => sk.degrees = !a.eq_ignore_ascii_case("rad"),
                        _ => {}
                    }
                }
            }
            ":documentation" => {
                while c.peek().is_some_and(|l| !l.starts_with(':')) {
                    c.next();
                }
            }
            ":root" => {
                while let Some(l) = c.peek().filter(|l| !l.starts_with(':')) {
                    c.next();
                    let (k, r) = l.split_once(char::is_whitespace).map_or((l, ""), |(k, r)| (k, r.trim()));
                    match k.to_ascii_lowercase().as_str() {
                        "order" => sk.bones[0].dof = r.split_ascii_whitespace().map(|t| dof_token(&c, t)).collect::<Result<_>>()?,
                        "axis" => root_axis_order = r.chars().filter_map(axis_of).collect(),
                        "position" => sk.root_position = vec3(&c, r, "root position")?,
                        "orientation" => root_orientation = vec3(&c, r, "root orientation")?,
                        _ => return Err(c.err(format!(":root: unexpected '{k}'"))),
                    }
                }
            }
            ":bonedata" => {
                while let Some(l) = c.next() {
                    if l.eq_ignore_ascii_case("begin") {
                        if sk.bones.len() > crate::limits::MAX_JOINTS {
                            return Err(c.err(format!("more than {} bones; at most that many are accepted", crate::limits::MAX_JOINTS)));
                        }
                        sk.bones.push(bone(&mut c, sk.degrees)?);
                        sk.parent.push(None);
                    } else if l.starts_with(':') {
                        c.at -= 1;
                        break;
                    } else {
                        return Err(c.err(format!(":bonedata: expected begin, found '{l}'")));
                    }
                }
            }
            ":hierarchy" => {
                have_hierarchy = true;
                if !c.next().is_some_and(|l| l.eq_ignore_ascii_case("begin")) {
                    return Err(c.err(":hierarchy: expected begin"));
                }
                loop {
                    let l = c.next().ok_or_else(|| c.err(":hierarchy: file ends before end"))?;
                    if l.eq_ignore_ascii_case("end") {
                        break;
                    }
                    let mut names = l.split_ascii_whitespace();
                    let find = |n: &str| sk.bones.iter().position(|b| b.name == n);
                    let p = names.next().and_then(find).ok_or_else(|| c.err(format!(":hierarchy: unknown bone in '{l}'")))?;
                    for n in names {
                        let k = find(n).ok_or_else(|| c.err(format!(":hierarchy: unknown bone '{n}'")))?;
                        if k == 0 || sk.parent[k].is_some() {
                            return Err(c.err(format!(":hierarchy: bone '{n}' has two parents")));
                        }
                        sk.parent[k] = Some(p);
                    }
                }
            }
            _ => return Err(c.err(format!("unexpected '{}'", line.chars().take(40).collect::<String>()))),
        }
    }
    if !have_hierarchy {
        return Err(c.err("no :hierarchy section"));
    }
    if let Some(b) = (1..sk.bones.len()).find(|&b| sk.parent[b].is_none()) {
        return Err(c.err(format!(":hierarchy: bone '{}' has no parent", sk.bones[b].name)));
    }
    let angles: Vec<(usize, f64)> = root_axis_order.iter().map(|&a| (a, root_orientation[a])).collect();
    sk.bones[0].axis = fixed_axes(&angles, sk.degrees);
    Ok(sk)
}

fn bone(c: &mut Cursor, degrees: bool) -> Result<AsfBone> {
    let mut b = AsfBone { name: String::new(), direction: DVec3::X, length: 0.0, axis: DMat3::IDENTITY, dof: Vec::new(), limits: Vec::new() };
    loop {
        let l = c.next().ok_or_else(|| c.err("bone: file ends before end"))?;
        if l.eq_ignore_ascii_case("end") {
            break;
        }
        let (k, r) = l.split_once(char::is_whitespace).map_or((l, ""), |(k, r)| (k, r.trim()));
        match k.to_ascii_lowercase().as_str() {
            "id" | "bodymass" | "cofmass" => {}
            "name" => b.name = r.to_string(),
            "direction" => b.direction = vec3(c, r, "direction")?,
            "length" => b.length = num(c, r.split_ascii_whitespace().next(), "length")?,
            "axis" => {
                let mut it = r.split_ascii_whitespace();
                let v = [num(c, it.next(), "axis")?, num(c, it.next(), "axis")?, num(c, it.next(), "axis")?];
                let order: Vec<usize> = it.next().unwrap_or("XYZ").chars().filter_map(axis_of).collect();
                if order.len() != 3 {
                    return Err(c.err("axis: expected an order such as XYZ"));
                }
                let angles: Vec<(usize, f64)> = order.iter().map(|&a| (a, v[a])).collect();
                b.axis = fixed_axes(&angles, degrees);
            }
            "dof" => b.dof = r.split_ascii_whitespace().filter(|t| !t.eq_ignore_ascii_case("l")).map(|t| dof_token(c, t)).collect::<Result<_>>()?,
            "limits" => {
                // One "(lo hi)" per dof, possibly over several lines.
                let mut text = r.to_string();
                while text.matches('(').count() < b.dof.len() && c.peek().is_some_and(|l| l.starts_with('(')) {
                    text.push(' ');
                    text.push_str(c.next().unwrap_or(""));
                }
                for pair in text.split('(').skip(1) {
                    let inner = pair.split(')').next().unwrap_or("");
                    let mut it = inner.split_ascii_whitespace();
                    let parse = |t: Option<&str>| t.map(|t| t.parse::<f64>().ok().filter(|v| !v.is_nan()).or(if t.contains("inf") { Some(if t.starts_with('-') { f64::NEG_INFINITY } else { f64::INFINITY }) } else { None }));
                    match (parse(it.next()), parse(it.next())) {
                        (Some(Some(a)), Some(Some(z))) => b.limits.push((a, z)),
                        _ => return Err(c.err(format!("limits: expected (low high), found '({inner})'"))),
                    }
                }
            }
            _ => return Err(c.err(format!("bone: unexpected '{k}'"))),
        }
    }
    if b.name.is_empty() {
        return Err(c.err("bone without a name"));
    }
    if !(b.direction.length() > 0.0) {
        return Err(c.err(format!("bone '{}': direction must not be zero", b.name)));
    }
    b.direction = b.direction.normalize();
    Ok(b)
}

/// AMC frames on an ASF skeleton, as an [`Animation`] (joints = bones, root first).
pub fn parse_amc(sk: &AsfSkeleton, text: &str, origin: &str, frame_time_s: f64) -> Result<Animation> {
    let mut c = Cursor::new(text, origin);
    let nb = sk.bones.len();
    let mut degrees = sk.degrees;
    while let Some(l) = c.peek().filter(|l| l.starts_with(':')) {
        c.next();
        if l.eq_ignore_ascii_case(":radians") {
            degrees = false;
        } else if l.eq_ignore_ascii_case(":degrees") {
            degrees = true;
        }
    }
    let index: std::collections::HashMap<&str, usize> = sk.bones.iter().enumerate().map(|(i, b)| (b.name.as_str(), i)).collect();
    let inv_axis: Vec<DMat3> = sk.bones.iter().map(|b| b.axis.transpose()).collect();
    let mut anim = Animation {
        names: sk.bones.iter().map(|b| b.name.clone()).collect(),
        parent: sk.parent.clone(),
        offset: (0..nb).map(|b| sk.parent[b].map_or(sk.root_position, |p| sk.bones[p].direction * sk.bones[p].length)).collect(),
        end_sites: (1..nb).filter(|&b| !sk.parent.contains(&Some(b))).map(|b| (b, sk.bones[b].direction * sk.bones[b].length)).collect(),
        metres_per_unit: sk.metres_per_unit,
        frame_time_s,
        n_frames: 0,
        rotations: Vec::new(),
        translations: Vec::new(),
        notes: Vec::new(),
    };
    let mut seen = vec![false; nb];
    let mut values: Vec<f64> = Vec::with_capacity(6);
    let finish = |anim: &mut Animation, seen: &mut Vec<bool>, c: &Cursor| -> Result<()> {
        if let Some(b) = (0..nb).find(|&b| !seen[b] && !sk.bones[b].dof.is_empty()) {
            return Err(c.err(format!("frame {}: no values for bone '{}'", anim.n_frames, sk.bones[b].name)));
        }
        seen.iter_mut().for_each(|s| *s = false);
        anim.n_frames += 1;
        Ok(())
    };
    let mut in_frame = false;
    while let Some(l) = c.next() {
        if l.bytes().all(|b| b.is_ascii_digit()) {
            if in_frame {
                finish(&mut anim, &mut seen, &c)?;
            }
            if anim.n_frames >= crate::limits::MAX_FRAMES {
                return Err(c.err(format!("more than {} frames; at most that many are accepted", crate::limits::MAX_FRAMES)));
            }
            in_frame = true;
            let identity = (0..nb).map(|b| (DQuat::IDENTITY, anim.offset[b]));
            for (r, t) in identity {
                anim.rotations.push(r);
                anim.translations.push(t);
            }
            continue;
        }
        if !in_frame {
            return Err(c.err(format!("expected a frame number, found '{}'", l.chars().take(40).collect::<String>())));
        }
        let mut it = l.split_ascii_whitespace();
        let name = it.next().unwrap_or("");
        let b = *index.get(name).ok_or_else(|| c.err(format!("unknown bone '{name}'")))?;
        values.clear();
        for t in it {
            values.push(t.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| c.err(format!("bone '{name}': '{t}' is not a finite number")))?);
        }
        let bone = &sk.bones[b];
        if values.len() != bone.dof.len() {
            return Err(c.err(format!("bone '{name}': {} values for {} dofs", values.len(), bone.dof.len())));
        }
        seen[b] = true;
        let rot: Vec<(usize, f64)> = bone.dof.iter().zip(&values).filter(|(d, _)| !d.1).map(|(d, v)| (d.0, *v)).collect();
        let m = fixed_axes(&rot, degrees);
        let mut t = anim.offset[b];
        for (d, v) in bone.dof.iter().zip(&values).filter(|(d, _)| d.1) {
            t[d.0] += v;
        }
        let at = (anim.n_frames) * nb + b;
        anim.rotations[at] = DQuat::from_mat3(&(bone.axis * m * inv_axis[b])).normalize();
        anim.translations[at] = t;
    }
    if in_frame {
        finish(&mut anim, &mut seen, &c)?;
    }
    if anim.n_frames == 0 {
        return Err(c.err("no frames"));
    }
    Ok(anim)
}
