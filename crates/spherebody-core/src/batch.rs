//! Batched forward kinematics: N frames of joint rotations in, `(N, S', 4, 4)` transforms and
//! `(N, K', 4)` world spheres out (S', K': the segments and spheres retained by the logical
//! window, all of them without one), in one call, split over threads. Each thread reuses one
//! scratch; nothing is allocated per frame. The per-segment arithmetic is the one
//! [`crate::State`] uses, so a batch frame equals a full single-frame update exactly.

use crate::error::{Error, Result};
use crate::kinematics::{cross_joint, segment_spheres};
use crate::model::{BodyModel, JointKind};
use crate::pose::Pose;
use crate::rotation::{quat_is_valid, unit_quat, UNIT_TOLERANCE};
use crate::simd::{best, Affine4, Best, Kernels};
use crate::tree::Rooting;
use glam::{DAffine3, DMat3, DQuat, DVec3};
use rayon::prelude::*;

/// Per-frame arrays, flat and row-major. Missing arrays take the template pose's values.
#[derive(Debug, Clone, Copy)]
pub struct BatchInput<'a> {
    /// `N × J × 4`, `[w, x, y, z]` per joint (normalised here; zero or non-finite is an error).
    pub rotations_wxyz: &'a [f64],
    /// `N × J × 3`, free-joint translations (zero on ball joints).
    pub translations: Option<&'a [f64]>,
    /// `N × 16`, world_from_reference as row-major 4×4 rigid transforms.
    pub placements: Option<&'a [f64]>,
    /// `N × S`, twist angles (radians) of twisting segments.
    pub twist_rad: Option<&'a [f64]>,
}

/// One step of the chain: `seg` is reached from `from` through `joint`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Step {
    seg: usize,
    from: usize,
    joint: usize,
    forward: bool,
}

/// What stays the same over the batch.
#[derive(Debug, Clone)]
pub struct BatchPlan {
    pub level: usize,
    /// Reference segment, joint frames and the defaults for arrays not given per frame.
    pub template: Pose,
    pub rooting: Rooting,
    /// Retained segment ids (model order) and sphere ids (level order): the output layout.
    pub segment_ids: Vec<usize>,
    pub sphere_ids: Vec<usize>,
    /// Per retained segment, the offset of its first sphere in the compacted sphere output.
    sphere_offset: Vec<usize>,
    /// The chain in traversal order, retained segments only.
    steps: Vec<Step>,
    reference_retained: bool,
}

impl BatchPlan {
    pub fn new(model: &BodyModel, level: usize, template: Pose, window: Option<&[bool]>) -> Result<BatchPlan> {
        template.validate(model)?;
        let lvl = model.level(level)?;
        if let Some(w) = window {
            if w.len() != model.n_segments() {
                return Err(Error::value(format!("window mask has {} entries; the model has {} segments", w.len(), model.n_segments())));
            }
        }
        let rooting = Rooting::new(model, template.reference)?;
        let retained = rooting.retained(window);
        let segment_ids: Vec<usize> = (0..model.n_segments()).filter(|&s| retained[s]).collect();
        let mut sphere_ids = Vec::new();
        let mut sphere_offset = Vec::new();
        for &s in &segment_ids {
            sphere_offset.push(sphere_ids.len());
            let (a, b) = lvl.segment_range[s];
            sphere_ids.extend(a..b);
        }
        let steps = rooting.order[1..]
            .iter()
            .filter(|&&s| retained[s])
            .map(|&s| Step { seg: s, from: rooting.from[s], joint: rooting.via_joint[s].expect("reached through a joint"), forward: rooting.forward[s] })
            .collect();
        let reference_retained = retained[rooting.reference];
        Ok(BatchPlan { level, template, rooting, segment_ids, sphere_ids, sphere_offset, steps, reference_retained })
    }
}

struct Scratch {
    pose: Pose,
    resolved: Vec<DQuat>,
    world: Vec<Affine4>,
}

fn rigid_from_rows(m: &[f64]) -> Option<DAffine3> {
    let r = DMat3::from_cols_array(&[m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10]]);
    let t = DVec3::new(m[3], m[7], m[11]);
    let e = r.transpose() * r - DMat3::IDENTITY;
    let ok = m.iter().all(|v| v.is_finite())
        && e.to_cols_array().iter().all(|v| v.abs() <= UNIT_TOLERANCE)
        && r.determinant() > 0.0
        && m[12] == 0.0
        && m[13] == 0.0
        && m[14] == 0.0
        && m[15] == 1.0;
    ok.then_some(DAffine3 { matrix3: r, translation: t })
}

fn check_input(model: &BodyModel, input: &BatchInput, n: usize) -> Result<()> {
    let (nj, ns) = (model.n_joints(), model.n_segments());
    let want = |name: &str, got: usize, per: usize, shape: &str| {
        if got == n * per {
            Ok(())
        } else {
            Err(Error::value(format!("{name} has {got} values; expected {n} frames × {shape} = {}", n * per)))
        }
    };
    want("rotations", input.rotations_wxyz.len(), nj * 4, &format!("{nj} joints × 4"))?;
    for (i, q) in input.rotations_wxyz.chunks_exact(4).enumerate() {
        if !quat_is_valid([q[0], q[1], q[2], q[3]]) {
            return Err(Error::value(format!(
                "frame {}: joint '{}': quaternion {q:?} is not a rotation (expected a finite, non-zero [w, x, y, z])",
                i / nj,
                model.joint_names[i % nj]
            )));
        }
    }
    if let Some(t) = input.translations {
        want("translations", t.len(), nj * 3, &format!("{nj} joints × 3"))?;
        for (i, v) in t.chunks_exact(3).enumerate() {
            let j = i % nj;
            if v.iter().any(|x| !x.is_finite()) || (model.joint_kind[j] == JointKind::Ball && v.iter().any(|x| *x != 0.0)) {
                return Err(Error::value(format!(
                    "frame {}: joint '{}': translation {v:?} is not allowed (finite, and zero on ball joints: only free joints slide)",
                    i / nj,
                    model.joint_names[j]
                )));
            }
        }
    }
    if let Some(p) = input.placements {
        want("placements", p.len(), 16, "4 × 4")?;
        for (i, m) in p.chunks_exact(16).enumerate() {
            if rigid_from_rows(m).is_none() {
                return Err(Error::value(format!(
                    "frame {i}: placement is not a rigid 4×4 transform (orthonormal rotation, last row 0 0 0 1)"
                )));
            }
        }
    }
    if let Some(tw) = input.twist_rad {
        want("twist", tw.len(), ns, &format!("{ns} segments"))?;
        for (i, v) in tw.iter().enumerate() {
            let s = i % ns;
            if !v.is_finite() || (*v != 0.0 && model.twist[s].is_none()) {
                return Err(Error::value(format!(
                    "frame {}: segment '{}': twist {v} is not allowed (finite, and zero on segments that do not twist)",
                    i / ns,
                    model.segment_names[s]
                )));
            }
        }
    }
    Ok(())
}

/// Runs the batch. `out_transforms` holds `N × S' × 16`, `out_spheres` `N × K' × 4`.
/// `threads`: 0 = all cores, 1 = this thread only.
pub fn forward_batch(
    model: &BodyModel,
    plan: &BatchPlan,
    input: &BatchInput,
    out_transforms: &mut [f64],
    out_spheres: &mut [f64],
    threads: usize,
) -> Result<()> {
    let nj = model.n_joints();
    let n = input.rotations_wxyz.len() / (4 * nj.max(1));
    check_input(model, input, n)?;
    let (sr, kr) = (plan.segment_ids.len(), plan.sphere_ids.len());
    if out_transforms.len() != n * sr * 16 || out_spheres.len() != n * kr * 4 {
        return Err(Error::value(format!(
            "output buffers hold {} and {} values; expected {n}×{sr}×16 and {n}×{kr}×4",
            out_transforms.len(),
            out_spheres.len()
        )));
    }
    if n == 0 || sr == 0 {
        return Ok(());
    }
    let kernels = best();
    let chunk = (n / (8 * rayon::current_num_threads().max(1))).clamp(16, 1024);
    let run_chunk = |(c, (tr, sp)): (usize, (&mut [f64], &mut [f64]))| -> Result<()> {
        let mut scratch = Scratch {
            pose: plan.template.clone(),
            resolved: vec![DQuat::IDENTITY; nj],
            world: vec![Affine4::IDENTITY; model.n_segments()],
        };
        let frames = tr.len() / (sr * 16);
        let (spheres, _) = sp.as_chunks_mut::<4>();
        match kernels {
            Best::Portable(k) => run_frames(k, model, plan, input, c * chunk, frames, &mut scratch, tr, spheres),
            #[cfg(target_arch = "x86_64")]
            Best::Avx2(k) => run_frames(k, model, plan, input, c * chunk, frames, &mut scratch, tr, spheres),
        }
    };
    let (tr_len, sp_len) = ((chunk * sr * 16).max(1), (chunk * kr * 4).max(1));
    // A window may retain segments without spheres (the stage alone): then every chunk of
    // transforms gets an empty sphere slice, rather than zipping with no sphere chunks at all.
    if threads == 1 {
        return if kr == 0 {
            out_transforms.chunks_mut(tr_len).map(with_no_spheres).enumerate().try_for_each(run_chunk)
        } else {
            out_transforms.chunks_mut(tr_len).zip(out_spheres.chunks_mut(sp_len)).enumerate().try_for_each(run_chunk)
        };
    }
    let mut work = || {
        if kr == 0 {
            out_transforms.par_chunks_mut(tr_len).map(with_no_spheres).enumerate().try_for_each(run_chunk)
        } else {
            out_transforms.par_chunks_mut(tr_len).zip(out_spheres.par_chunks_mut(sp_len)).enumerate().try_for_each(run_chunk)
        }
    };
    if threads == 0 {
        return work();
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(crate::limits::capped_threads(threads))
        .build()
        .map_err(|e| Error::value(format!("cannot start {threads} threads: {e}")))?
        .install(work)
}

fn with_no_spheres(t: &mut [f64]) -> (&mut [f64], &mut [f64]) {
    (t, &mut [])
}

/// Frames `first..first + count` into `out_t` / `out_s` (which hold exactly those frames).
/// The input was checked by [`check_input`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn run_frames<K: Kernels>(
    k: K,
    model: &BodyModel,
    plan: &BatchPlan,
    input: &BatchInput,
    first: usize,
    count: usize,
    scratch: &mut Scratch,
    out_t: &mut [f64],
    out_s: &mut [[f64; 4]],
) -> Result<()> {
    let (nj, ns) = (model.n_joints(), model.n_segments());
    let (sr, kr) = (plan.segment_ids.len(), plan.sphere_ids.len());
    let level = &model.levels[plan.level];
    let fast = plan.template.all_parent_relative();
    let reference = plan.rooting.reference;
    for f in 0..count {
        let i = first + f;
        let q_in = &input.rotations_wxyz[i * nj * 4..(i + 1) * nj * 4];
        for (j, q) in q_in.chunks_exact(4).enumerate() {
            scratch.pose.rotation[j] = unit_quat([q[0], q[1], q[2], q[3]]);
        }
        if let Some(t) = input.translations {
            for (j, v) in t[i * nj * 3..(i + 1) * nj * 3].chunks_exact(3).enumerate() {
                scratch.pose.translation[j] = DVec3::new(v[0], v[1], v[2]);
            }
        }
        if let Some(tw) = input.twist_rad {
            scratch.pose.twist_rad.copy_from_slice(&tw[i * ns..(i + 1) * ns]);
        }
        let placement = match input.placements {
            Some(p) => rigid_from_rows(&p[i * 16..(i + 1) * 16]).expect("checked"),
            None => plan.template.placement(),
        };
        let q: &[DQuat] = if fast {
            &scratch.pose.rotation
        } else {
            scratch.pose.placement_rotation = DQuat::from_mat3(&placement.matrix3).normalize();
            scratch.pose.resolve_into(model, &mut scratch.resolved).map_err(|e| Error::value(format!("frame {i}: {e}")))?;
            &scratch.resolved
        };
        let world = &mut scratch.world;
        if plan.reference_retained {
            world[reference] = Affine4::from_affine(&placement);
        }
        for st in &plan.steps {
            world[st.seg] = cross_joint(k, model, &world[st.from], st.joint, q[st.joint], scratch.pose.translation[st.joint], st.forward);
        }
        let out_t = &mut out_t[f * sr * 16..(f + 1) * sr * 16];
        let out_s = &mut out_s[f * kr..(f + 1) * kr];
        for (n, &s) in plan.segment_ids.iter().enumerate() {
            let rows: &mut [f64; 16] = (&mut out_t[n * 16..n * 16 + 16]).try_into().expect("16 values");
            k.rows(&world[s], rows);
            segment_spheres(k, model, level, s, &world[s], scratch.pose.twist_rad[s], &mut out_s[plan.sphere_offset[n]..]);
        }
    }
    Ok(())
}
