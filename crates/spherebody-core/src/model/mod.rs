//! The static body model (like MuJoCo's `mjModel`): segments, joints, spheres, names,
//! direction tables, stops and twist data in structure-of-arrays form, indexed by id.
//! Built once from a [`spec::ModelSpec`] (validated, with JSON paths in errors), then
//! read-only.

pub mod anatomy;
mod build;
pub mod directions;
pub mod inertia;
pub mod spec;
pub mod stops;
pub mod summary;

pub use anatomy::JointAngles;
pub use directions::{Direction, DirectionTable};
pub use spec::{JointKind, ModelSpec};
pub use stops::JointStop;

use crate::error::{Error, Result};
use glam::DVec3;

/// A twisting segment's axis (unit, segment frame), its fixed end and its length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist {
    pub axis: DVec3,
    pub origin: DVec3,
    pub length_m: f64,
}

impl Twist {
    /// Fraction (0 at `origin`, 1 at the far end, clamped) of the full twist a point gets.
    pub fn fraction(&self, point: DVec3) -> f64 {
        ((point - self.origin).dot(self.axis) / self.length_m).clamp(0.0, 1.0)
    }
}

/// One level of detail, spheres sorted by segment (`segment_range[s]` is segment s's slice).
#[derive(Debug, Clone, PartialEq)]
pub struct SphereLevel {
    pub name: String,
    pub segment: Vec<usize>,
    pub center: Vec<DVec3>,
    pub radius: Vec<f64>,
    pub subpart: Vec<Option<String>>,
    pub subpart_direction: Vec<Option<Direction>>,
    /// Per segment, `start..end` into the sphere arrays.
    pub segment_range: Vec<(usize, usize)>,
    /// Per sphere, the fraction of its segment's twist it receives (0 for non-twisting).
    pub twist_fraction: Vec<f64>,
    /// Per sphere, how far it stands out of the surface it approximates (metres).
    pub protrusion: Vec<f64>,
    /// Per sphere, how far its surface may sink into another's in a contact before it is an
    /// overlap: its segment's soft tissue plus its protrusion (derived; see `collide`).
    pub soft: Vec<f64>,
    /// Per sphere, `[x, y, z, radius]` in the segment frame (derived).
    pub packed: Vec<[f64; 4]>,
    /// The same spheres in blocks of four per segment, structure-of-arrays (derived; the
    /// hot loop's input); `segment_blocks[s]` is segment s's `start..end` of blocks.
    pub blocks: Vec<crate::simd::Block>,
    pub segment_blocks: Vec<(usize, usize)>,
    /// Sphere pairs that are the body's own structure (derived, `collide::structure_pairs`;
    /// a K×K bit set).
    rest_bits: Vec<u64>,
    /// Per segment with spheres and no twist, a bounding capsule: the centres of two of its
    /// spheres (the farthest apart) as the axis, and a radius that holds every sphere
    /// (derived; rigid, so it holds in any pose).
    pub capsule: Vec<Option<(usize, usize, f64)>>,
}

impl SphereLevel {
    /// Whether spheres `i` and `j` (different, non-adjacent segments) are the body's own
    /// structure (touch at rest, or are the flesh round one segment's joints).
    pub fn rest_overlap(&self, i: usize, j: usize) -> bool {
        let bit = i * self.len() + j;
        self.rest_bits.get(bit / 64).is_some_and(|w| w >> (bit % 64) & 1 == 1)
    }

    fn set_capsules(&mut self, twisting: &[bool]) {
        let dist_to_axis = |p: DVec3, a: DVec3, b: DVec3| {
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 { ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
            (p - (a + ab * t)).length()
        };
        self.capsule = (0..self.segment_range.len())
            .map(|s| {
                let (a, b) = self.segment_range[s];
                if a == b || twisting[s] {
                    return None;
                }
                let mut ends = (a, a, -1.0);
                for i in a..b {
                    for j in i..b {
                        let d = (self.center[i] - self.center[j]).length();
                        if d > ends.2 {
                            ends = (i, j, d);
                        }
                    }
                }
                let (i, j) = (ends.0, ends.1);
                let r = (a..b).map(|k| dist_to_axis(self.center[k], self.center[i], self.center[j]) + self.radius[k]).fold(0.0, f64::max);
                // A hair of slack for the rounding of posed centres.
                Some((i, j, r * (1.0 + 1e-9) + 1e-12))
            })
            .collect();
    }

    fn set_rest_overlaps(&mut self, pairs: &[(usize, usize)]) {
        let k = self.len();
        self.rest_bits = vec![0; (k * k).div_ceil(64)];
        for &(i, j) in pairs {
            for bit in [i * k + j, j * k + i] {
                self.rest_bits[bit / 64] |= 1 << (bit % 64);
            }
        }
    }

    pub fn len(&self) -> usize {
        self.radius.len()
    }
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct BodyModel {
    pub name: String,
    pub source: String,
    pub stage: usize,
    pub segment_names: Vec<String>,
    pub segment_mass_kg: Vec<f64>,
    /// Per segment, how far its surface gives way in a contact (metres; see `collide`).
    pub segment_soft_tissue_m: Vec<f64>,
    pub directions: Vec<DirectionTable>,
    pub twist: Vec<Option<Twist>>,
    pub joint_names: Vec<String>,
    pub joint_parent: Vec<usize>,
    pub joint_child: Vec<usize>,
    pub joint_kind: Vec<JointKind>,
    pub joint_in_parent: Vec<DVec3>,
    pub joint_in_child: Vec<DVec3>,
    pub joint_stop: Vec<Option<JointStop>>,
    /// Per joint, its anatomical coordinates (clinical angles), if any.
    pub joint_angles: Vec<Option<JointAngles>>,
    /// Per joint with a stop of anatomical ranges, its couplings resolved to joint indices.
    pub joint_couplings: Vec<Vec<stops::Coupled>>,
    /// Per segment, the joint of which it is the child (None for the stage).
    pub parent_joint: Vec<Option<usize>>,
    /// Per segment, every joint touching it.
    pub segment_joints: Vec<Vec<usize>>,
    /// Segments ordered so that each comes after its canonical parent (stage first).
    pub canonical_order: Vec<usize>,
    pub levels: Vec<SphereLevel>,
}

impl BodyModel {
    /// Validates a spec and builds the indexed model.
    pub fn from_spec(spec: &ModelSpec) -> Result<BodyModel> {
        if spec.joints.len() > crate::limits::MAX_JOINTS || spec.segments.len() > crate::limits::MAX_JOINTS + 1 {
            return Err(Error::model("joints", format!("{} joints and {} segments; at most {} joints are accepted", spec.joints.len(), spec.segments.len(), crate::limits::MAX_JOINTS)));
        }
        let mut m = build::build(spec)?;
        let twisting: Vec<bool> = m.twist.iter().map(Option::is_some).collect();
        for level in &mut m.levels {
            level.set_capsules(&twisting);
        }
        for li in 0..m.levels.len() {
            let pairs = crate::collide::structure_pairs(&m, li);
            m.levels[li].set_rest_overlaps(&pairs);
        }
        Ok(m)
    }

    /// The spec that rebuilds this model exactly (used for saving).
    pub fn to_spec(&self) -> ModelSpec {
        build::to_spec(self)
    }

    pub fn n_segments(&self) -> usize {
        self.segment_names.len()
    }
    pub fn n_joints(&self) -> usize {
        self.joint_names.len()
    }

    pub fn segment_index(&self, name: &str) -> Result<usize> {
        self.segment_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| Error::unknown("segment", name, &self.segment_names))
    }

    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joint_names.iter().position(|n| n == name).ok_or_else(|| Error::unknown("joint", name, &self.joint_names))
    }

    pub fn level_index(&self, name: &str) -> Result<usize> {
        self.levels.iter().position(|l| l.name == name).ok_or_else(|| {
            let names: Vec<String> = self.levels.iter().map(|l| l.name.clone()).collect();
            Error::unknown("level", name, &names)
        })
    }

    pub fn level(&self, index: usize) -> Result<&SphereLevel> {
        self.levels.get(index).ok_or_else(|| Error::value(format!("level index {index} out of range 0..{}", self.levels.len())))
    }

    /// Total mass of the body segments (the stage included, usually 0).
    pub fn total_mass_kg(&self) -> f64 {
        self.segment_mass_kg.iter().sum()
    }

    /// Whether segments `a` and `b` share a joint.
    pub fn adjacent(&self, a: usize, b: usize) -> bool {
        self.segment_joints[a].iter().any(|&j| self.joint_parent[j] == b || self.joint_child[j] == b)
    }
}
