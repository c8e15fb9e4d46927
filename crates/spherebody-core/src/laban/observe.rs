//! Where the body's parts point, in the notation's terms: each part's direction (its
//! extremity from its base, or for the head where the face points) in the body frame of
//! the *standard cross of axes* — up the vertical, forward where the pelvis faces (its
//! forward axis turned into the horizontal) — and the direction class nearest to it. The
//! monitor checks its frames with it; transcription reads takes with it.

use super::concepts::{direction_vector, Piece};
use super::processors::{Head, Limb};
use super::score::{Horizontal, Level, Side, HORIZONTALS};
use crate::error::Result;
use crate::model::BodyModel;
use crate::pose::Pose;
use crate::State;
use glam::{DQuat, DVec3};

/// The parts of a default-style body that scores move.
pub struct Parts {
    pub arms: [Limb; 2],
    pub legs: [Limb; 2],
    pub head: Head,
}

impl Parts {
    pub fn new(model: &BodyModel) -> Result<Parts> {
        Ok(Parts {
            arms: [Limb::new(model, "l_shoulder", "l_elbow", "l_wrist")?, Limb::new(model, "r_shoulder", "r_elbow", "r_wrist")?],
            legs: [Limb::new(model, "l_hip", "l_knee", "l_ankle")?, Limb::new(model, "r_hip", "r_knee", "r_ankle")?],
            head: Head::new(model)?,
        })
    }

    /// The limb of an arm or leg piece (None for the head), with its track number
    /// (0 left arm, 1 right arm, 2 left leg, 3 right leg).
    pub fn limb(&self, piece: Piece, side: Option<Side>) -> Option<(usize, &Limb)> {
        let s = usize::from(side == Some(Side::Right));
        match piece {
            Piece::Arm | Piece::UpperArm | Piece::LowerArm => Some((s, &self.arms[s])),
            Piece::Leg | Piece::Thigh | Piece::LowerLeg => Some((2 + s, &self.legs[s])),
            Piece::Head => None,
        }
    }

    /// The piece's direction in the body frame, in a posed frame (`world`: per segment its
    /// world rotation, `centre`: per joint its world centre).
    pub fn direction(&self, model: &BodyModel, world: &Posed, piece: Piece, side: Option<Side>) -> DVec3 {
        let d = match self.limb(piece, side) {
            None => world.rotation[model.joint_child[self.head.upper]] * DVec3::X,
            Some((_, limb)) => {
                let (a, b) = match piece {
                    Piece::Arm | Piece::Leg => (limb.base, limb.end),
                    Piece::UpperArm | Piece::Thigh => (limb.base, limb.hinge),
                    _ => (limb.hinge, limb.end),
                };
                world.centre[b] - world.centre[a]
            }
        };
        (world.body.inverse() * d).normalize_or_zero()
    }
}

/// One frame posed: per segment its world rotation, per joint its world centre, and the
/// body frame (a turn about the vertical: forward where the pelvis faces).
pub struct Posed {
    pub rotation: Vec<DQuat>,
    pub centre: Vec<DVec3>,
    pub body: DQuat,
}

/// Poses frames with the body's own forward kinematics (`kinematics::State`, at the
/// coarsest level: only the segments' frames are read).
pub struct Poser {
    state: State,
    pose: Pose,
}

impl Poser {
    pub fn new(model: &BodyModel) -> Result<Poser> {
        Ok(Poser { state: State::new(model, model.levels.len().saturating_sub(1))?, pose: Pose::rest(model) })
    }

    /// Poses parent-relative rotations `q` (the root's translation `root_t`).
    pub fn pose(&mut self, model: &BodyModel, q: &[DQuat], root_t: DVec3) -> Result<Posed> {
        self.pose.rotation.copy_from_slice(q);
        self.pose.translation[0] = root_t;
        self.state.update(model, &self.pose, None, false)?;
        let w = &self.state.world_from_segment;
        let rotation: Vec<DQuat> = w.iter().map(|m| DQuat::from_mat3(&m.matrix3).normalize()).collect();
        let centre = (0..model.n_joints()).map(|j| w[model.joint_child[j]].transform_point3(model.joint_in_child[j])).collect();
        let f = rotation[model.joint_child[0]] * DVec3::X;
        let yaw = if f.x.hypot(f.y) > 1e-9 { f.y.atan2(f.x) } else { 0.0 };
        Ok(Posed { rotation, centre, body: DQuat::from_rotation_z(yaw) })
    }
}

/// The 26 directions a limb symbol can name: eight horizontal directions at three levels,
/// place high and place low.
pub fn classes() -> Vec<(Horizontal, Level)> {
    let mut v = vec![(Horizontal::Place, Level::High), (Horizontal::Place, Level::Low)];
    for &h in &HORIZONTALS[1..] {
        for l in [Level::Low, Level::Middle, Level::High] {
            v.push((h, l));
        }
    }
    v
}

/// The direction class nearest to `d` (a unit vector in the body frame) and the angle to
/// it in degrees.
pub fn nearest(d: DVec3) -> ((Horizontal, Level), f64) {
    let mut best = ((Horizontal::Place, Level::Low), f64::INFINITY);
    for c in classes() {
        let a = direction_vector(c.0, c.1).angle_between(d).to_degrees();
        if a < best.1 {
            best = (c, a);
        }
    }
    best
}
