//! A C3D file checked before ezc3d reads it: the header block, the parameter section's
//! records (every one inside the file, each pointing forward, each value's dimensions
//! inside its record), the point count and the frame rate. ezc3d trusts the file's counts
//! and offsets, so a bad file can crash it or make it allocate gigabytes; this walk is
//! bounded by the file's size and says what is wrong with a one-line error. The reader
//! itself then runs in a child process (`spherebody.markers`), so what this check cannot
//! foresee still ends in an error, never in a crash of the caller.
//!
//! Layout (C3D.org, "The C3D File Format User Guide", 2008): 512-byte blocks; block 1 is
//! the header (byte 0 the parameter section's first block, byte 1 the key 0x50; 16-bit
//! words 2 points, 3 analog measurements per frame, 4 and 5 the first and last frame,
//! 7–8 the scale factor, 9 the data's first block, 10 analog samples per frame, 11–12 the
//! frame rate). The parameter section starts with 4 bytes (byte 2 its block count, byte 3
//! the processor: 84 Intel, 85 DEC, 86 MIPS), then records: name length (negative: locked),
//! group id (negative: a group), the name, a 16-bit offset to the next record, and for a
//! parameter its type (−1 char, 1 byte, 2 int16, 4 float), dimension count and dimensions.

use crate::error::{Error, Result};

/// What the check found, enough to size what the reader will allocate.
#[derive(Debug, Clone, PartialEq)]
pub struct C3dSummary {
    /// "Intel", "DEC" or "MIPS".
    pub processor: &'static str,
    /// 3D points per frame (POINT:USED where given, else the header's).
    pub points: usize,
    /// Frames the file declares (POINT:FRAMES where given, else last − first + 1).
    pub frames_declared: usize,
    /// Frames the data section can hold (the reader stops at the end of the file).
    pub frames_present: usize,
    /// Points per second (POINT:RATE where given, else the header's).
    pub rate_hz: f64,
    /// Parameter records read.
    pub parameters: usize,
}

#[derive(Clone, Copy)]
enum Processor {
    Intel,
    Dec,
    Mips,
}

impl Processor {
    fn int16(self, b: [u8; 2]) -> i16 {
        match self {
            Processor::Mips => i16::from_be_bytes(b),
            _ => i16::from_le_bytes(b),
        }
    }
    fn float(self, b: [u8; 4]) -> f64 {
        match self {
            Processor::Intel => f32::from_le_bytes(b) as f64,
            Processor::Mips => f32::from_be_bytes(b) as f64,
            // VAX F-float: the 16-bit halves swapped, exponent bias 128 with the binary point
            // one place left of IEEE's, so the same bits read as IEEE are four times too big.
            Processor::Dec => f32::from_le_bytes([b[2], b[3], b[0], b[1]]) as f64 / 4.0,
        }
    }
}

fn err(origin: &str, at: usize, message: impl Into<String>) -> Error {
    Error::Parse { location: format!("{origin}: byte {at}"), message: message.into() }
}

/// Checks a whole C3D file held in memory.
pub fn check_c3d(bytes: &[u8], origin: &str) -> Result<C3dSummary> {
    if bytes.len() < 512 || bytes[1] != 0x50 {
        return Err(err(origin, 1, "not a C3D file: expected a 512-byte header whose second byte is 0x50"));
    }
    let block = |b: usize| b.saturating_sub(1) * 512;
    let start = block(bytes[0] as usize);
    if bytes[0] == 0 || start + 4 > bytes.len() {
        return Err(err(origin, 0, format!("the parameter section starts at block {}, outside the file ({} bytes)", bytes[0], bytes.len())));
    }
    let processor = match bytes[start + 3] {
        84 => Processor::Intel,
        85 => Processor::Dec,
        86 => Processor::Mips,
        p => return Err(err(origin, start + 3, format!("processor type {p}: expected 84 (Intel), 85 (DEC) or 86 (MIPS)"))),
    };
    let word = |at: usize| processor.int16([bytes[at], bytes[at + 1]]);
    let float = |at: usize| processor.float([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let header_points = word(2).max(0) as usize;
    let (first, last) = (word(6) as u16 as usize, word(8) as u16 as usize);
    let header_rate = float(20);
    let scale = float(12);
    let analog_per_frame = word(4).max(0) as usize;
    let data_block = word(16) as u16 as usize;
    let section_end = (start + bytes[start + 2] as usize * 512).min(bytes.len());

    let mut groups: Vec<(u8, String)> = Vec::new();
    let mut wanted = Wanted::default();
    let mut parameters = 0;
    let mut at = start + 4;
    while at + 2 <= section_end {
        let name_len = (bytes[at] as i8).unsigned_abs() as usize;
        let id = bytes[at + 1] as i8;
        if name_len == 0 {
            break;
        }
        let offset_at = at + 2 + name_len;
        if offset_at + 2 > section_end {
            return Err(err(origin, at, "a parameter record runs past the end of the parameter section"));
        }
        let name = String::from_utf8_lossy(&bytes[at + 2..offset_at]).trim().to_ascii_uppercase();
        let next = word(offset_at) as u16 as usize;
        let body = offset_at + 2;
        let record_end = if next == 0 { section_end } else { offset_at + next };
        if record_end > section_end || record_end < body {
            return Err(err(origin, offset_at, format!("record '{name}' points to byte {record_end}, outside the parameter section (bytes {start}..{section_end})")));
        }
        if id < 0 {
            groups.push((id.unsigned_abs(), name));
        } else if id > 0 {
            parameters += 1;
            let value = parameter_value(bytes, body, record_end, &name, origin)?;
            wanted.take(id.unsigned_abs(), &name, value, processor);
        }
        if next == 0 {
            break;
        }
        at = record_end;
    }
    let point_group = groups.iter().find(|(_, n)| n == "POINT").map(|(i, _)| *i);
    let from_point = |v: Option<(u8, f64)>| v.filter(|(g, _)| Some(*g) == point_group).map(|(_, x)| x);
    let points = from_point(wanted.used).map_or(header_points, |u| u.max(0.0) as usize);
    let rate_hz = from_point(wanted.rate).unwrap_or(header_rate);
    let frames_declared = from_point(wanted.frames).map_or(last.saturating_sub(first) + 1, |f| f.max(0.0) as usize);
    if points == 0 {
        return Err(err(origin, 2, "the file has no 3D points (POINT:USED is 0): nothing to import as markers"));
    }
    if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 1e6) {
        return Err(err(origin, 20, format!("point rate {rate_hz}: expected a positive number of frames per second")));
    }
    let data_start = block(data_block);
    if data_block == 0 || data_start > bytes.len() {
        return Err(err(origin, 16, format!("the data starts at block {data_block}, outside the file ({} bytes)", bytes.len())));
    }
    let word_size = if scale < 0.0 { 4 } else { 2 };
    let frame_bytes = (4 * points + analog_per_frame) * word_size;
    let frames_present = frames_declared.min((bytes.len() - data_start) / frame_bytes.max(1));
    Ok(C3dSummary { processor: ["Intel", "DEC", "MIPS"][processor as usize], points, frames_declared, frames_present, rate_hz, parameters })
}

/// A parameter's dimensions and data, checked to lie inside its record: `(type, data)`.
fn parameter_value<'a>(bytes: &'a [u8], body: usize, end: usize, name: &str, origin: &str) -> Result<(i8, &'a [u8])> {
    if body + 2 > end {
        return Err(err(origin, body, format!("parameter '{name}': the record ends before its type and dimensions")));
    }
    let kind = bytes[body] as i8;
    if ![-1, 1, 2, 4].contains(&kind) {
        return Err(err(origin, body, format!("parameter '{name}': type {kind}, expected -1 (char), 1 (byte), 2 (int16) or 4 (float)")));
    }
    let dims = bytes[body + 1] as usize;
    let data = body + 2 + dims;
    if data > end {
        return Err(err(origin, body + 1, format!("parameter '{name}': {dims} dimensions run past its record")));
    }
    let count = bytes[body + 2..data].iter().fold(1usize, |n, &d| n.saturating_mul(d as usize));
    let size = count.saturating_mul(kind.unsigned_abs() as usize);
    if size > end - data {
        return Err(err(origin, data, format!("parameter '{name}': {size} bytes of data run past its record (which ends at byte {end})")));
    }
    Ok((kind, &bytes[data..data + size]))
}

/// The POINT parameters the summary needs, with the group each came from.
#[derive(Default)]
struct Wanted {
    used: Option<(u8, f64)>,
    frames: Option<(u8, f64)>,
    rate: Option<(u8, f64)>,
}

impl Wanted {
    fn take(&mut self, group: u8, name: &str, (kind, data): (i8, &[u8]), p: Processor) {
        let number = match (kind, data.len()) {
            (2, n) if n >= 2 => Some(p.int16([data[0], data[1]]) as u16 as f64),
            (4, n) if n >= 4 => Some(p.float([data[0], data[1], data[2], data[3]])),
            _ => None,
        };
        let slot = match name {
            "USED" => &mut self.used,
            "FRAMES" => &mut self.frames,
            "RATE" => &mut self.rate,
            _ => return,
        };
        if let Some(x) = number {
            slot.get_or_insert((group, x));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-point Intel file: header, one parameter block (POINT: USED, RATE), data.
    fn file(rate: f32, used: i16) -> Vec<u8> {
        let mut b = vec![0u8; 512 * 3];
        b[0] = 2;
        b[1] = 0x50;
        b[2..4].copy_from_slice(&1i16.to_le_bytes());
        b[6..8].copy_from_slice(&1i16.to_le_bytes());
        b[8..10].copy_from_slice(&2i16.to_le_bytes());
        b[12..16].copy_from_slice(&(-1.0f32).to_le_bytes());
        b[16..18].copy_from_slice(&3i16.to_le_bytes());
        b[20..24].copy_from_slice(&rate.to_le_bytes());
        let p = 512;
        b[p + 2] = 1;
        b[p + 3] = 84;
        let mut r = vec![5u8, (-1i8) as u8];
        r.extend(b"POINT");
        r.extend(3u16.to_le_bytes());
        r.push(0);
        r.extend([4u8, 1]);
        r.extend(b"USED");
        r.extend(7u16.to_le_bytes());
        r.extend([2u8, 0]);
        r.extend(used.to_le_bytes());
        r.push(0);
        r.extend([4u8, 1]);
        r.extend(b"RATE");
        r.extend(0u16.to_le_bytes());
        r.extend([4u8, 0]);
        r.extend(rate.to_le_bytes());
        b[p + 4..p + 4 + r.len()].copy_from_slice(&r);
        b
    }

    #[test]
    fn a_good_file_is_summarised() {
        let s = check_c3d(&file(50.0, 1), "t.c3d").unwrap();
        assert_eq!((s.points, s.frames_declared, s.frames_present, s.rate_hz, s.parameters), (1, 2, 2, 50.0, 2));
    }

    #[test]
    fn bad_files_are_named() {
        let e = check_c3d(&file(0.0, 1), "t.c3d").unwrap_err().to_string();
        assert!(e.contains("point rate 0"), "{e}");
        let e = check_c3d(&file(50.0, 0), "t.c3d").unwrap_err().to_string();
        assert!(e.contains("no 3D points"), "{e}");
        let mut b = file(50.0, 1);
        b[512 + 4 + 7..512 + 4 + 9].copy_from_slice(&4000u16.to_le_bytes());
        let e = check_c3d(&b, "t.c3d").unwrap_err().to_string();
        assert!(e.contains("outside the parameter section"), "{e}");
        assert!(check_c3d(b"short", "t.c3d").unwrap_err().to_string().contains("not a C3D"));
    }

    #[test]
    fn group_id_minus_128_is_a_group() {
        // A fuzz finding: negating the id -128 overflowed.
        let mut b = file(50.0, 1);
        b[512 + 5] = 0x80;
        assert_eq!(check_c3d(&b, "t.c3d").unwrap().points, 1);
    }
}
