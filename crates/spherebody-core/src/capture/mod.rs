//! Motion capture data as it comes from files (BVH now; ASF/AMC and C3D with issue 6): a
//! skeleton of named joints with rest offsets and per-joint channel lists, and the per-frame
//! channel values, kept in the file's own units and conventions so nothing is lost. Forward
//! kinematics of the skeleton gives joint world positions and orientations for every frame.

pub mod animation;
pub mod asf;
pub mod bvh;
pub mod skeleton_body;

use glam::{DMat3, DVec3};
use rayon::prelude::*;

/// One degree of freedom of a joint, in the order the file lists them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    Xposition,
    Yposition,
    Zposition,
    Xrotation,
    Yrotation,
    Zrotation,
}

impl Channel {
    pub fn parse(s: &str) -> Option<Channel> {
        Some(match s.to_ascii_lowercase().as_str() {
            "xposition" => Channel::Xposition,
            "yposition" => Channel::Yposition,
            "zposition" => Channel::Zposition,
            "xrotation" => Channel::Xrotation,
            "yrotation" => Channel::Yrotation,
            "zrotation" => Channel::Zrotation,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// The axis (0, 1, 2) and whether it is a translation.
    fn axis(self) -> (usize, bool) {
        match self {
            Channel::Xposition => (0, true),
            Channel::Yposition => (1, true),
            Channel::Zposition => (2, true),
            Channel::Xrotation => (0, false),
            Channel::Yrotation => (1, false),
            Channel::Zrotation => (2, false),
        }
    }
}

/// A capture skeleton as arrays, joints in file order (every parent before its children).
#[derive(Debug, Clone, PartialEq)]
pub struct Skeleton {
    pub names: Vec<String>,
    pub parent: Vec<Option<usize>>,
    /// Rest offset from the parent joint (from the origin for roots), file units.
    pub offset: Vec<DVec3>,
    pub channels: Vec<Vec<Channel>>,
    /// Index of each joint's first channel in a frame's values.
    pub channel_start: Vec<usize>,
    /// End sites: (joint, offset from it).
    pub end_sites: Vec<(usize, DVec3)>,
}

impl Skeleton {
    pub fn n_joints(&self) -> usize {
        self.names.len()
    }

    pub fn n_channels(&self) -> usize {
        self.channels.iter().map(Vec::len).sum()
    }
}

/// A skeleton and its motion: `values` holds `n_frames × n_channels` numbers (degrees for
/// rotations, file length units for positions).
#[derive(Debug, Clone, PartialEq)]
pub struct Capture {
    pub skeleton: Skeleton,
    pub frame_time_s: f64,
    pub n_frames: usize,
    pub values: Vec<f64>,
    /// Things the importer tolerated (with an option) and the user should know.
    pub warnings: Vec<String>,
}

fn axis_rotation(axis: usize, degrees: f64) -> DMat3 {
    let a = degrees.to_radians();
    match axis {
        0 => DMat3::from_rotation_x(a),
        1 => DMat3::from_rotation_y(a),
        _ => DMat3::from_rotation_z(a),
    }
}

impl Capture {
    /// One joint's transform relative to its parent in frame `f`: translation = offset plus
    /// any position channels, rotation = the rotation channels composed in listed order
    /// (`Zrotation Xrotation Yrotation` → Rz·Rx·Ry).
    pub fn local(&self, f: usize, j: usize) -> (DMat3, DVec3) {
        let sk = &self.skeleton;
        let row = &self.values[f * sk.n_channels()..(f + 1) * sk.n_channels()];
        let mut r = DMat3::IDENTITY;
        let mut t = sk.offset[j];
        for (k, c) in sk.channels[j].iter().enumerate() {
            let v = row[sk.channel_start[j] + k];
            match c.axis() {
                (a, true) => t[a] += v,
                (a, false) => r *= axis_rotation(a, v),
            }
        }
        (r, t)
    }

    /// World rotation and position of every joint in frame `f` (file units, times `scale`).
    pub fn frame_world(&self, f: usize, scale: f64, out: &mut [(DMat3, DVec3)]) {
        for j in 0..self.skeleton.n_joints() {
            let (r, t) = self.local(f, j);
            out[j] = match self.skeleton.parent[j] {
                None => (r, t * scale),
                Some(p) => {
                    let (pr, pt) = out[p];
                    (pr * r, pt + pr * (t * scale))
                }
            };
        }
    }

    /// Joint world positions for every frame, `n_frames × n_joints × 3`, on all cores.
    pub fn positions(&self, scale: f64) -> Vec<f64> {
        let nj = self.skeleton.n_joints();
        let mut out = vec![0.0; self.n_frames * nj * 3];
        out.par_chunks_mut((nj * 3).max(1)).enumerate().for_each_init(
            || vec![(DMat3::IDENTITY, DVec3::ZERO); nj],
            |world, (f, chunk)| {
                self.frame_world(f, scale, world);
                for (j, (_, p)) in world.iter().enumerate() {
                    chunk[j * 3..j * 3 + 3].copy_from_slice(&p.to_array());
                }
            },
        );
        out
    }

    /// The tallest extent of the rest skeleton (file units), for guessing units.
    pub fn rest_height(&self) -> f64 {
        let sk = &self.skeleton;
        let mut pos = vec![DVec3::ZERO; sk.n_joints()];
        for j in 0..sk.n_joints() {
            pos[j] = sk.parent[j].map_or(DVec3::ZERO, |p| pos[p]) + if sk.parent[j].is_some() { sk.offset[j] } else { DVec3::ZERO };
        }
        let tips = sk.end_sites.iter().map(|&(j, o)| pos[j] + o);
        let all: Vec<DVec3> = pos.iter().copied().chain(tips).collect();
        let lo = all.iter().fold(DVec3::INFINITY, |a, b| a.min(*b));
        let hi = all.iter().fold(DVec3::NEG_INFINITY, |a, b| a.max(*b));
        (hi - lo).max_element()
    }

    /// Metres per file unit guessed from the rest skeleton's extent (a person spans 0.9 to
    /// 2.5 m, arms included): metres, centimetres, CMU's ASF unit (1/0.45 inch, kept by the
    /// common BVH conversions of the CMU database), inches or millimetres.
    pub fn guess_units(&self) -> (f64, &'static str) {
        let h = self.rest_height();
        for (scale, name) in [(1.0, "m"), (0.01, "cm"), (0.0254 / 0.45, "cmu"), (0.0254, "in"), (0.001, "mm")] {
            if (0.9..=2.5).contains(&(h * scale)) {
                return (scale, name);
            }
        }
        (1.0, "m")
    }
}
