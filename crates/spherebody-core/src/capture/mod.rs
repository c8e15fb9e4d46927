//! Motion capture data as it comes from files (BVH now; ASF/AMC and C3D with issue 6): a
//! skeleton of named joints with rest offsets and per-joint channel lists, and the per-frame
//! channel values, kept in the file's own units and conventions so nothing is lost. Forward
//! kinematics of the skeleton gives joint world positions and orientations for every frame.

pub mod animation;
pub mod asf;
pub mod bvh;
pub mod c3d_check;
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
    /// One joint's transform relative to its parent in frame `f`. Rotation: the rotation
    /// channels composed in listed order (`Zrotation Xrotation Yrotation` → Rz·Rx·Ry).
    /// Translation: a root's OFFSET plus its position channels; a joint below the root reads
    /// its position channels as its local position, replacing OFFSET on each axis a channel
    /// gives (as Blender reads them: files that put 6 channels on every joint restate the
    /// OFFSET there, and adding the two would double every bone).
    pub fn local(&self, f: usize, j: usize) -> (DMat3, DVec3) {
        let sk = &self.skeleton;
        let row = &self.values[f * sk.n_channels()..(f + 1) * sk.n_channels()];
        let mut r = DMat3::IDENTITY;
        let mut t = sk.offset[j];
        let replaces = sk.parent[j].is_some();
        for (k, c) in sk.channels[j].iter().enumerate() {
            let v = row[sk.channel_start[j] + k];
            match c.axis() {
                (a, true) if replaces => t[a] = v,
                (a, true) => t[a] += v,
                (a, false) => r *= axis_rotation(a, v),
            }
        }
        (r, t)
    }

    /// Each joint's rest offset as the motion reads it: OFFSET, or for a joint below the root
    /// with position channels, its local position in the first frame (see [`Capture::local`]).
    pub fn effective_offsets(&self) -> Vec<DVec3> {
        (0..self.skeleton.n_joints())
            .map(|j| if self.skeleton.parent[j].is_some() && self.n_frames > 0 { self.local(0, j).1 } else { self.skeleton.offset[j] })
            .collect()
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

    /// The skeleton's span in file units: the longest path between two of its ends along the
    /// bones (fingertip to toe, say), whatever the rest pose — files whose rest puts every
    /// bone along one axis have no meaningful rest extent, but their bone lengths are right.
    pub fn span(&self) -> f64 {
        let sk = &self.skeleton;
        let offsets = self.effective_offsets();
        let n = sk.n_joints();
        // Children lists with edge lengths (joints, then end sites as extra leaves).
        let mut kids: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        let mut tips = vec![0.0f64; n];
        for j in 0..n {
            if let Some(p) = sk.parent[j] {
                kids[p].push((j, offsets[j].length()));
            }
        }
        for &(j, o) in &sk.end_sites {
            tips[j] = tips[j].max(o.length());
        }
        // Longest downward path from each joint, children before parents (file order puts
        // every parent first), and the best sum of two branches through it.
        let mut down = tips.clone();
        let mut best = 0.0f64;
        for j in (0..n).rev() {
            let mut top = [tips[j], 0.0];
            for &(c, l) in &kids[j] {
                let d = down[c] + l;
                if d > top[0] {
                    top = [d, top[0]];
                } else if d > top[1] {
                    top[1] = d;
                }
            }
            down[j] = top[0];
            best = best.max(top[0] + top[1]);
        }
        best
    }

    /// Metres per file unit guessed from the skeleton's [`span`](Capture::span): the unit
    /// (metres, centimetres, CMU's ASF unit of 1/0.45 inch that the common BVH conversions
    /// of the CMU database keep, inches, millimetres) that makes an adult's span nearest
    /// 1.9 m (fingertip to toe is 1.5 to 2.6 m; the units are at least 2.2 times apart, so
    /// the nearest is the right one for any adult), and how far that is from the next best
    /// as a ratio (> 1; near 1 means unsure).
    pub fn guess_units_with_margin(&self) -> (f64, &'static str, f64) {
        let span = self.span();
        let mut scored: Vec<(f64, f64, &'static str)> = [(1.0, "m"), (0.01, "cm"), (0.0254 / 0.45, "cmu"), (0.0254, "in"), (0.001, "mm")]
            .into_iter()
            .map(|(scale, name)| (((span * scale).max(1e-300) / 1.9).ln().abs(), scale, name))
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        if !(span.is_finite() && span > 0.0) {
            return (1.0, "m", 1.0);
        }
        (scored[0].1, scored[0].2, (scored[1].0 - scored[0].0).exp())
    }

    /// [`guess_units_with_margin`](Capture::guess_units_with_margin) without the margin.
    pub fn guess_units(&self) -> (f64, &'static str) {
        let (scale, name, _) = self.guess_units_with_margin();
        (scale, name)
    }
}
