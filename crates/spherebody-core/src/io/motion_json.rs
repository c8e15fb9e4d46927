//! The motion JSON format (`spherebody.motion`, version 1): per-frame joint rotations by
//! joint name, optional per-frame free-joint translations and twists, a frame time, and the
//! reference placement (constant). Joints a file does not list stay at rest. Importers of
//! capture formats produce this; it is read and written losslessly.

use crate::error::{Error, Result};
use crate::io::files::{read_text, write_atomic};
use crate::io::model_json::parse_json;
use crate::io::pose_json::Placement;
use crate::model::BodyModel;
use crate::pose::Pose;
use crate::rotation::{quat_from_wxyz, quat_to_wxyz};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

pub const FORMAT: &str = "spherebody.motion";
pub const VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotionFile {
    format: String,
    version: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    model: Option<String>,
    frame_time_s: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    reference: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    placement: Option<Placement>,
    joints: Vec<String>,
    /// frames × joints × [w, x, y, z]
    rotations_wxyz: Vec<Vec<[f64; 4]>>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    translations: BTreeMap<String, Vec<[f64; 3]>>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    twist_rad: BTreeMap<String, Vec<f64>>,
}

/// A motion in the model's joint order, as flat arrays (the batch API's input).
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub frame_time_s: f64,
    pub n_frames: usize,
    /// N × J × 4, every joint of the model.
    pub rotations_wxyz: Vec<f64>,
    /// N × J × 3 when any translation is given.
    pub translations: Option<Vec<f64>>,
    /// N × S when any twist is given.
    pub twist_rad: Option<Vec<f64>>,
    /// Reference segment and placement (joint rotations at rest).
    pub template: Pose,
}

fn at(origin: &str, path: String, e: impl std::fmt::Display) -> Error {
    Error::Parse { location: format!("{origin}: {path}"), message: e.to_string() }
}

pub fn motion_from_json(text: &str, origin: &str, model: &BodyModel) -> Result<Motion> {
    let f: MotionFile = parse_json(text, origin)?;
    if f.format != FORMAT || f.version != VERSION {
        return Err(at(origin, "format".into(), format!("expected format \"{FORMAT}\" version {VERSION}")));
    }
    if !(f.frame_time_s.is_finite() && f.frame_time_s > 0.0) {
        return Err(at(origin, "frame_time_s".into(), format!("expected a positive frame time, got {}", f.frame_time_s)));
    }
    let (nj, ns, n) = (model.n_joints(), model.n_segments(), f.rotations_wxyz.len());
    if n > crate::limits::MAX_FRAMES {
        return Err(at(origin, "rotations_wxyz".into(), format!("{n} frames; at most {} are accepted", crate::limits::MAX_FRAMES)));
    }
    let cols: Vec<usize> = f.joints.iter().enumerate().map(|(i, j)| model.joint_index(j).map_err(|e| at(origin, format!("joints[{i}]"), e))).collect::<Result<_>>()?;
    let mut rot = Vec::with_capacity(n * nj * 4);
    for (i, frame) in f.rotations_wxyz.iter().enumerate() {
        if frame.len() != cols.len() {
            return Err(at(origin, format!("rotations_wxyz[{i}]"), format!("expected {} quaternions (one per listed joint), got {}", cols.len(), frame.len())));
        }
        let mut row = vec![[1.0, 0.0, 0.0, 0.0]; nj];
        for (k, q) in frame.iter().enumerate() {
            quat_from_wxyz(*q).map_err(|e| at(origin, format!("rotations_wxyz[{i}][{k}]"), e))?;
            row[cols[k]] = *q;
        }
        rot.extend(row.iter().flatten());
    }
    let translations = if f.translations.is_empty() {
        None
    } else {
        let mut t = vec![0.0; n * nj * 3];
        for (name, values) in &f.translations {
            let j = model.joint_index(name).map_err(|e| at(origin, format!("translations.{name}"), e))?;
            if values.len() != n {
                return Err(at(origin, format!("translations.{name}"), format!("expected {n} frames, got {}", values.len())));
            }
            for (i, v) in values.iter().enumerate() {
                t[(i * nj + j) * 3..(i * nj + j) * 3 + 3].copy_from_slice(v);
            }
        }
        Some(t)
    };
    let twist_rad = if f.twist_rad.is_empty() {
        None
    } else {
        let mut t = vec![0.0; n * ns];
        for (name, values) in &f.twist_rad {
            let s = model.segment_index(name).map_err(|e| at(origin, format!("twist_rad.{name}"), e))?;
            if values.len() != n {
                return Err(at(origin, format!("twist_rad.{name}"), format!("expected {n} frames, got {}", values.len())));
            }
            for (i, v) in values.iter().enumerate() {
                t[i * ns + s] = *v;
            }
        }
        Some(t)
    };
    let mut template = Pose::rest(model);
    if let Some(r) = &f.reference {
        template.reference = model.segment_index(r).map_err(|e| at(origin, "reference".into(), e))?;
    }
    if let Some(p) = &f.placement {
        template.placement_translation = glam::DVec3::from_array(p.position);
        if let Some(r) = &p.rotation {
            template.placement_rotation = r.to_quat(&format!("{origin}: placement.rotation"))?;
        }
    }
    Ok(Motion { frame_time_s: f.frame_time_s, n_frames: n, rotations_wxyz: rot, translations, twist_rad, template })
}

pub fn motion_to_json(m: &Motion, model: &BodyModel) -> String {
    let (nj, ns, n) = (model.n_joints(), model.n_segments(), m.n_frames);
    let mut translations = BTreeMap::new();
    if let Some(t) = &m.translations {
        for j in 0..nj {
            let v: Vec<[f64; 3]> = (0..n).map(|i| [t[(i * nj + j) * 3], t[(i * nj + j) * 3 + 1], t[(i * nj + j) * 3 + 2]]).collect();
            if v.iter().any(|x| *x != [0.0; 3]) {
                translations.insert(model.joint_names[j].clone(), v);
            }
        }
    }
    let mut twist = BTreeMap::new();
    if let Some(t) = &m.twist_rad {
        for s in 0..ns {
            let v: Vec<f64> = (0..n).map(|i| t[i * ns + s]).collect();
            if v.iter().any(|x| *x != 0.0) {
                twist.insert(model.segment_names[s].clone(), v);
            }
        }
    }
    let q = |r: glam::DQuat| crate::io::pose_json::RotationSpec { quat_wxyz: Some(quat_to_wxyz(r)), ..Default::default() };
    let file = MotionFile {
        format: FORMAT.into(),
        version: VERSION,
        model: Some(model.name.clone()),
        frame_time_s: m.frame_time_s,
        reference: Some(model.segment_names[m.template.reference].clone()),
        placement: Some(Placement { position: m.template.placement_translation.to_array(), rotation: Some(q(m.template.placement_rotation)) }),
        joints: model.joint_names.clone(),
        rotations_wxyz: (0..n).map(|i| (0..nj).map(|j| { let b = (i * nj + j) * 4; [m.rotations_wxyz[b], m.rotations_wxyz[b + 1], m.rotations_wxyz[b + 2], m.rotations_wxyz[b + 3]] }).collect()).collect(),
        translations,
        twist_rad: twist,
    };
    serde_json::to_string(&file).expect("motions serialise") + "\n"
}

pub fn load_motion(path: &Path, model: &BodyModel) -> Result<Motion> {
    motion_from_json(&read_text(path)?, &path.display().to_string(), model)
}

pub fn save_motion(m: &Motion, model: &BodyModel, path: &Path) -> Result<()> {
    write_atomic(path, &motion_to_json(m, model))
}
