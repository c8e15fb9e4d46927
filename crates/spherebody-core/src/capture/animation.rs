//! The common form every importer gives: a joint tree with rest offsets and, per frame and
//! joint, the local (parent-relative) rotation and translation. BVH channels, and ASF/AMC's
//! `C·M·C⁻¹` bone rotations, both become this, so the rest of the project (forward
//! kinematics, retargeting, video) handles one thing.

use super::Capture;
use glam::{DMat3, DQuat, DVec3};
use rayon::prelude::*;

#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    pub names: Vec<String>,
    pub parent: Vec<Option<usize>>,
    /// Rest translation from the parent joint (file units).
    pub offset: Vec<DVec3>,
    /// Points beyond the last joints (toes, finger tips, head top): (joint, offset).
    pub end_sites: Vec<(usize, DVec3)>,
    /// Metres per file unit (as the file declares, or as guessed).
    pub metres_per_unit: f64,
    pub frame_time_s: f64,
    pub n_frames: usize,
    /// `n_frames × n_joints` local rotations and translations (file units).
    pub rotations: Vec<DQuat>,
    pub translations: Vec<DVec3>,
}

impl Animation {
    pub fn n_joints(&self) -> usize {
        self.names.len()
    }

    /// World rotation and position (metres) of every joint in frame `f`.
    pub fn frame_world(&self, f: usize, out: &mut [(DQuat, DVec3)]) {
        let nj = self.n_joints();
        for j in 0..nj {
            let (r, t) = (self.rotations[f * nj + j], self.translations[f * nj + j] * self.metres_per_unit);
            out[j] = match self.parent[j] {
                None => (r, t),
                Some(p) => (out[p].0 * r, out[p].1 + out[p].0 * t),
            };
        }
    }

    /// World positions (metres) of the joints, then the end sites, for every frame:
    /// `n_frames × (n_joints + n_end_sites) × 3`.
    pub fn positions(&self) -> Vec<f64> {
        let (nj, ne) = (self.n_joints(), self.end_sites.len());
        let per = (nj + ne) * 3;
        let mut out = vec![0.0; self.n_frames * per];
        out.par_chunks_mut(per.max(1)).enumerate().for_each_init(
            || vec![(DQuat::IDENTITY, DVec3::ZERO); nj],
            |world, (f, chunk)| {
                self.frame_world(f, world);
                for (j, (_, p)) in world.iter().enumerate() {
                    chunk[j * 3..j * 3 + 3].copy_from_slice(&p.to_array());
                }
                for (e, &(j, o)) in self.end_sites.iter().enumerate() {
                    let p = world[j].1 + world[j].0 * (o * self.metres_per_unit);
                    chunk[(nj + e) * 3..(nj + e) * 3 + 3].copy_from_slice(&p.to_array());
                }
            },
        );
        out
    }

    /// World rotations of every joint for every frame, `n_frames × n_joints`.
    pub fn world_rotations(&self) -> Vec<DQuat> {
        let nj = self.n_joints();
        let mut out = vec![DQuat::IDENTITY; self.n_frames * nj];
        out.par_chunks_mut(nj.max(1)).enumerate().for_each_init(
            || vec![(DQuat::IDENTITY, DVec3::ZERO); nj],
            |world, (f, chunk)| {
                self.frame_world(f, world);
                for (q, w) in chunk.iter_mut().zip(world.iter()) {
                    *q = w.0;
                }
            },
        );
        out
    }

    /// A BVH capture in this form, with a metres-per-unit scale.
    pub fn from_capture(c: &Capture, metres_per_unit: f64) -> Animation {
        let sk = &c.skeleton;
        let nj = sk.n_joints();
        let mut rotations = Vec::with_capacity(c.n_frames * nj);
        let mut translations = Vec::with_capacity(c.n_frames * nj);
        for f in 0..c.n_frames {
            for j in 0..nj {
                let (r, t): (DMat3, DVec3) = c.local(f, j);
                rotations.push(DQuat::from_mat3(&r).normalize());
                translations.push(t);
            }
        }
        Animation {
            names: sk.names.clone(),
            parent: sk.parent.clone(),
            offset: sk.offset.clone(),
            end_sites: sk.end_sites.clone(),
            metres_per_unit,
            frame_time_s: c.frame_time_s,
            n_frames: c.n_frames,
            rotations,
            translations,
        }
    }
}
