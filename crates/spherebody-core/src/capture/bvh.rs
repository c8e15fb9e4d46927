//! BVH (Biovision hierarchy) in and out, robust to what real files do (GUIDE §6): per-joint
//! channel order, 0–6 channels on any joint, rotation-only roots, `End Site` / `End site`,
//! names that are the rest of the line (spaces, `:`, `#`), several ROOTs, tabs, CRLF,
//! scientific notation and `.5`-style numbers. Every error names `file:line`. A `Frames:` count
//! that disagrees with the data is an error (or, with `frames_mismatch_ok`, a warning); memory
//! follows the data actually present, never the declared count.

use super::{Capture, Channel, Skeleton};
use crate::error::{Error, Result};
use glam::DVec3;
use std::fmt::Write;

#[derive(Debug, Clone, Copy, Default)]
pub struct BvhOptions {
    /// Accept a `Frames:` count that disagrees with the data (keeping the data), with a warning.
    pub frames_mismatch_ok: bool,
}

struct Lines<'a> {
    origin: &'a str,
    iter: std::iter::Enumerate<std::str::Lines<'a>>,
    line: usize,
}

impl<'a> Lines<'a> {
    /// The next non-blank line, trimmed.
    fn next(&mut self) -> Option<&'a str> {
        for (i, l) in self.iter.by_ref() {
            let t = l.trim();
            if !t.is_empty() {
                self.line = i + 1;
                return Some(t);
            }
        }
        None
    }

    fn err(&self, message: impl Into<String>) -> Error {
        Error::Parse { location: format!("{}:{}", self.origin, self.line), message: message.into() }
    }

    fn eof(&self, what: &str) -> Error {
        Error::Parse { location: format!("{}:{}", self.origin, self.line), message: format!("file ends before {what}") }
    }
}

fn numbers<const N: usize>(lines: &Lines, text: &str, what: &str) -> Result<[f64; N]> {
    let mut out = [0.0; N];
    let mut it = text.split_ascii_whitespace();
    for v in out.iter_mut() {
        let tok = it.next().ok_or_else(|| lines.err(format!("{what}: expected {N} numbers")))?;
        *v = tok.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| lines.err(format!("{what}: '{tok}' is not a finite number")))?;
    }
    if it.next().is_some() {
        return Err(lines.err(format!("{what}: expected {N} numbers")));
    }
    Ok(out)
}

/// Splits `KEYWORD rest` (keyword case-insensitive); the rest keeps inner spaces.
fn keyword(line: &str) -> (String, &str) {
    let (k, rest) = line.split_once(|c: char| c.is_ascii_whitespace()).unwrap_or((line, ""));
    (k.to_ascii_uppercase(), rest.trim())
}

pub fn parse_bvh(text: &str, origin: &str, options: BvhOptions) -> Result<Capture> {
    let mut lines = Lines { origin, iter: text.lines().enumerate(), line: 0 };
    let first = lines.next().ok_or_else(|| lines.eof("HIERARCHY"))?;
    if !first.eq_ignore_ascii_case("HIERARCHY") {
        return Err(lines.err(format!("expected HIERARCHY, found '{}'", first.chars().take(40).collect::<String>())));
    }
    let mut sk = Skeleton { names: Vec::new(), parent: Vec::new(), offset: Vec::new(), channels: Vec::new(), channel_start: Vec::new(), end_sites: Vec::new() };
    // Open blocks: Some(joint) or None for an end site.
    let mut stack: Vec<Option<usize>> = Vec::new();
    let mut pending_open = false;
    let mut n_channels = 0usize;
    loop {
        let line = lines.next().ok_or_else(|| lines.eof("MOTION"))?;
        let (k, rest) = keyword(line);
        match k.as_str() {
            "ROOT" | "JOINT" => {
                if pending_open {
                    return Err(lines.err("expected '{' before the next joint"));
                }
                if k == "ROOT" && !stack.is_empty() {
                    return Err(lines.err("ROOT inside another joint's block"));
                }
                if k == "JOINT" && !matches!(stack.last(), Some(Some(_))) {
                    return Err(lines.err("JOINT outside a joint's block"));
                }
                let (name, opens) = match rest.strip_suffix('{') {
                    Some(n) => (n.trim(), true),
                    None => (rest, false),
                };
                if name.is_empty() {
                    return Err(lines.err(format!("{k} without a name")));
                }
                if sk.names.len() == crate::limits::MAX_JOINTS {
                    return Err(lines.err(format!("more than {} joints; at most that many are accepted", crate::limits::MAX_JOINTS)));
                }
                sk.names.push(name.to_string());
                sk.parent.push(stack.last().copied().flatten());
                sk.offset.push(DVec3::ZERO);
                sk.channels.push(Vec::new());
                sk.channel_start.push(n_channels);
                stack.push(Some(sk.names.len() - 1));
                pending_open = !opens;
            }
            "END" => {
                if !rest.to_ascii_lowercase().starts_with("site") {
                    return Err(lines.err(format!("expected 'End Site', found '{line}'")));
                }
                let Some(Some(j)) = stack.last().copied() else { return Err(lines.err("End Site outside a joint's block")) };
                sk.end_sites.push((j, DVec3::ZERO));
                stack.push(None);
                pending_open = !rest.ends_with('{');
            }
            "{" if pending_open => pending_open = false,
            "{" => return Err(lines.err("unexpected '{'")),
            "}" => {
                if pending_open || stack.pop().is_none() {
                    return Err(lines.err("unbalanced '}'"));
                }
            }
            "OFFSET" => {
                let o = DVec3::from_array(numbers::<3>(&lines, rest, "OFFSET")?);
                match stack.last() {
                    Some(Some(j)) => sk.offset[*j] = o,
                    Some(None) => sk.end_sites.last_mut().expect("end site open").1 = o,
                    None => return Err(lines.err("OFFSET outside a joint's block")),
                }
            }
            "CHANNELS" => {
                let Some(Some(j)) = stack.last().copied() else { return Err(lines.err("CHANNELS outside a joint's block")) };
                let mut it = rest.split_ascii_whitespace();
                let n: usize = it.next().and_then(|t| t.parse().ok()).filter(|n| *n <= 6).ok_or_else(|| lines.err("CHANNELS: expected a count from 0 to 6"))?;
                let list: Vec<Channel> = it.map(|t| Channel::parse(t).ok_or_else(|| lines.err(format!("CHANNELS: unknown channel '{t}'")))).collect::<Result<_>>()?;
                if list.len() != n {
                    return Err(lines.err(format!("CHANNELS: declares {n} channels, lists {}", list.len())));
                }
                if !sk.channels[j].is_empty() {
                    return Err(lines.err(format!("CHANNELS given twice for '{}'", sk.names[j])));
                }
                // Frame columns follow the order CHANNELS lines appear in the file.
                sk.channel_start[j] = n_channels;
                n_channels += list.len();
                sk.channels[j] = list;
            }
            "MOTION" => {
                if !stack.is_empty() || pending_open {
                    return Err(lines.err("MOTION before every joint's block is closed"));
                }
                break;
            }
            _ => return Err(lines.err(format!("unexpected '{}' in HIERARCHY", line.chars().take(40).collect::<String>()))),
        }
    }
    if sk.names.is_empty() {
        return Err(lines.err("no ROOT in HIERARCHY"));
    }
    let frames_line = lines.next().ok_or_else(|| lines.eof("Frames:"))?;
    let declared_at = lines.line;
    let declared: u64 = frames_line
        .strip_prefix("Frames:")
        .or_else(|| frames_line.strip_prefix("FRAMES:"))
        .and_then(|r| r.trim().parse().ok())
        .ok_or_else(|| lines.err(format!("expected 'Frames: N', found '{frames_line}'")))?;
    let time_line = lines.next().ok_or_else(|| lines.eof("Frame Time:"))?;
    let frame_time_s = time_line
        .split_once(':')
        .filter(|(k, _)| k.trim().eq_ignore_ascii_case("frame time"))
        .and_then(|(_, v)| v.trim().parse::<f64>().ok())
        .filter(|t| t.is_finite() && *t > 0.0)
        .ok_or_else(|| lines.err(format!("expected 'Frame Time: SECONDS' (> 0), found '{time_line}'")))?;
    let mut values: Vec<f64> = Vec::with_capacity(n_channels * (declared.min(1 << 16) as usize));
    let mut n_frames = 0usize;
    while let Some(line) = lines.next() {
        if n_frames == crate::limits::MAX_FRAMES && !line.trim().is_empty() {
            return Err(lines.err(format!("more than {} frames; at most that many are accepted", crate::limits::MAX_FRAMES)));
        }
        let before = values.len();
        for tok in line.split_ascii_whitespace() {
            match tok.parse::<f64>() {
                Ok(v) if v.is_finite() => values.push(v),
                _ => return Err(lines.err(format!("frame {n_frames}: '{}' is not a finite number", tok.chars().take(24).collect::<String>()))),
            }
        }
        if values.len() - before != n_channels {
            return Err(lines.err(format!("frame {n_frames}: {} values, the hierarchy has {n_channels} channels", values.len() - before)));
        }
        n_frames += 1;
    }
    let mut warnings = Vec::new();
    if declared != n_frames as u64 {
        let message = format!("Frames: declares {declared} frames, the data has {n_frames}");
        if !options.frames_mismatch_ok {
            return Err(Error::Parse { location: format!("{origin}:{declared_at}"), message });
        }
        warnings.push(format!("{origin}:{declared_at}: {message}; kept the {n_frames} frames present"));
    }
    Ok(Capture { skeleton: sk, frame_time_s, n_frames, values, warnings })
}

/// Reads a BVH file (bytes that are not UTF-8 are replaced, so binary junk fails at the
/// first line with a clear message instead of an encoding error).
pub fn load_bvh(path: &std::path::Path, options: BvhOptions) -> Result<Capture> {
    parse_bvh(&crate::io::files::read_text_lossy(path)?, &path.display().to_string(), options)
}

fn write_number(s: &mut String, v: f64) {
    // Shortest text that reads back to the same f64.
    let _ = write!(s, "{v}");
}

/// BVH text of a capture: the same hierarchy, channels and values (exact round trip).
pub fn write_bvh(c: &Capture) -> String {
    let sk = &c.skeleton;
    let mut s = String::from("HIERARCHY\n");
    let children = |j: Option<usize>| (0..sk.n_joints()).filter(move |&k| sk.parent[k] == j);
    fn joint(s: &mut String, sk: &Skeleton, j: usize, depth: usize) {
        let pad = "\t".repeat(depth);
        let _ = writeln!(s, "{pad}{} {}", if sk.parent[j].is_none() { "ROOT" } else { "JOINT" }, sk.names[j]);
        let _ = writeln!(s, "{pad}{{");
        let o = sk.offset[j];
        let _ = write!(s, "{pad}\tOFFSET ");
        for (i, v) in o.to_array().iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            write_number(s, *v);
        }
        s.push('\n');
        let names: Vec<&str> = sk.channels[j].iter().map(|c| c.name()).collect();
        let _ = writeln!(s, "{pad}\tCHANNELS {}{}{}", names.len(), if names.is_empty() { "" } else { " " }, names.join(" "));
        for k in (0..sk.n_joints()).filter(|&k| sk.parent[k] == Some(j)) {
            joint(s, sk, k, depth + 1);
        }
        for (_, o) in sk.end_sites.iter().filter(|e| e.0 == j) {
            let _ = writeln!(s, "{pad}\tEnd Site\n{pad}\t{{\n{pad}\t\tOFFSET {} {} {}\n{pad}\t}}", o.x, o.y, o.z);
        }
        let _ = writeln!(s, "{pad}}}");
    }
    for r in children(None) {
        joint(&mut s, sk, r, 0);
    }
    let _ = write!(s, "MOTION\nFrames: {}\nFrame Time: {}\n", c.n_frames, c.frame_time_s);
    let nc = sk.n_channels();
    for f in 0..c.n_frames {
        for (i, v) in c.values[f * nc..(f + 1) * nc].iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            write_number(&mut s, *v);
        }
        s.push('\n');
    }
    s
}
