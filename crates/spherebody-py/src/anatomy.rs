//! Anatomical joint angles and stop violations for Python: argument conversion and shaping
//! only (the angles and stops are computed in `spherebody_core::model::anatomy` and
//! `collide::stops`).

use crate::convert::{array, f64_data};
use crate::errors::{arg_err, IntoPy};
use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use spherebody_core::collide::stops::{check_stops, StopPart};
use spherebody_core::model::anatomy::{angles_batch, rotations_from_angles};
use spherebody_core::model::{BodyModel, JointStop};
use spherebody_core::rotation::quat_from_wxyz;
use glam::DQuat;

/// Stop violations as dicts (see `State.stop_violations`).
pub fn violations<'py>(py: Python<'py>, model: &BodyModel, rotations: &[DQuat]) -> PyResult<Vec<Bound<'py, PyDict>>> {
    check_stops(model, rotations)
        .into_iter()
        .map(|v| {
            let d = PyDict::new(py);
            d.set_item("joint", &model.joint_names[v.joint])?;
            d.set_item("part", v.part.name())?;
            let direction = match (v.part, &model.joint_angles[v.joint]) {
                (StopPart::Angle { dof, upper }, Some(a)) => {
                    let dof = &a.dofs[dof];
                    Some(if upper || dof.negative.is_empty() { dof.positive.clone() } else { dof.negative.clone() })
                }
                _ => None,
            };
            d.set_item("direction", direction)?;
            d.set_item("excess_rad", v.excess_rad)?;
            d.set_item("why", v.why.clone())?;
            d.set_item("text", v.describe(model))?;
            Ok(d)
        })
        .collect()
}

/// Anatomical angles as an array: (J, 3) for one pose (`single`), else (N, J, 3).
pub fn angles_array<'py>(py: Python<'py>, model: &BodyModel, rotations: &[DQuat], n: usize, single: bool) -> PyResult<Bound<'py, PyAny>> {
    let nj = model.n_joints();
    let data = py.detach(|| angles_batch(model, rotations, n));
    if single {
        array(py, data, &[nj, 3])
    } else {
        array(py, data, &[n, nj, 3])
    }
}

/// Rotations (N, J, 4) or (J, 4) `[w, x, y, z]` from an array, checked.
pub fn rotations_arg(model: &BodyModel, a: &PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<(Vec<DQuat>, usize, bool)> {
    let nj = model.n_joints();
    let single = a.shape().len() == 2;
    let want: Vec<Option<usize>> = if single { vec![Some(nj), Some(4)] } else { vec![None, Some(nj), Some(4)] };
    let (data, shape) = f64_data(a, "rotations_wxyz", &want)?;
    let n = if single { 1 } else { shape[0] };
    let q = data
        .chunks_exact(4)
        .map(|c| quat_from_wxyz([c[0], c[1], c[2], c[3]]).map_err(|e| arg_err(format!("rotations_wxyz: {e}"))))
        .collect::<PyResult<Vec<_>>>()?;
    Ok((q, n, single))
}

/// Root translations (N, J, 3) for `n` frames from an optional array, checked; empty when
/// none is given.
pub fn translations_arg(model: &BodyModel, a: Option<&PyArrayLikeDyn<'_, f64, AllowTypeChange>>, n: usize) -> PyResult<Vec<glam::DVec3>> {
    match a {
        None => Ok(Vec::new()),
        Some(a) => Ok(f64_data(a, "translations", &[Some(n), Some(model.n_joints()), Some(3)])?.0.chunks_exact(3).map(|c| glam::DVec3::new(c[0], c[1], c[2])).collect()),
    }
}

/// `Body.angles_to_rotations`: angles (N, J, 3) or (J, 3) radians to rotations.
pub fn rotations_from<'py>(py: Python<'py>, model: &BodyModel, angles: &PyArrayLikeDyn<'py, f64, AllowTypeChange>) -> PyResult<Bound<'py, PyAny>> {
    let nj = model.n_joints();
    let single = angles.shape().len() == 2;
    let want: Vec<Option<usize>> = if single { vec![Some(nj), Some(3)] } else { vec![None, Some(nj), Some(3)] };
    let (data, shape) = f64_data(angles, "angles_rad", &want)?;
    let n = if single { 1 } else { shape[0] };
    let q = rotations_from_angles(model, &data, n, None);
    let flat: Vec<f64> = q.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect();
    if single {
        array(py, flat, &[nj, 4])
    } else {
        array(py, flat, &[n, nj, 4])
    }
}

/// `Body.joint_angles(joint)`: the joint's anatomical coordinates and ranges as a dict.
pub fn describe<'py>(py: Python<'py>, model: &BodyModel, joint: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
    let j = model.joint_index(joint).py_err()?;
    let Some(a) = &model.joint_angles[j] else { return Ok(None) };
    let d = PyDict::new(py);
    d.set_item("sequence", a.to_spec().sequence)?;
    let dofs = PyList::empty(py);
    let ranges = match &model.joint_stop[j] {
        Some(JointStop::Ranges { min_rad, max_rad, .. }) => Some((min_rad, max_rad)),
        _ => None,
    };
    for (k, dof) in a.dofs.iter().enumerate() {
        let e = PyDict::new(py);
        e.set_item("positive", &dof.positive)?;
        e.set_item("negative", if dof.negative.is_empty() { None } else { Some(&dof.negative) })?;
        e.set_item("range_rad", ranges.map(|(lo, hi)| (lo[k], hi[k])))?;
        dofs.append(e)?;
    }
    d.set_item("dofs", dofs)?;
    d.set_item("aliases", a.aliases.iter().map(|x| x.name.clone()).collect::<Vec<_>>())?;
    Ok(Some(d))
}

/// Per joint its three positive direction names (None for joints without angles).
pub fn names(model: &BodyModel) -> Vec<Option<[String; 3]>> {
    model
        .joint_angles
        .iter()
        .map(|a| a.as_ref().map(|a| [a.dofs[0].positive.clone(), a.dofs[1].positive.clone(), a.dofs[2].positive.clone()]))
        .collect()
}

/// `Body.clamp_to_stops`: rotations with the chosen joints' anatomical angles clamped into
/// their ranges, and per joint the number of frames moved.
pub fn clamp<'py>(py: Python<'py>, model: &BodyModel, rotations: &PyArrayLikeDyn<'py, f64, AllowTypeChange>, joints: Option<Vec<String>>) -> PyResult<(Bound<'py, PyAny>, Vec<usize>)> {
    let (q, n, single) = rotations_arg(model, rotations)?;
    let mask = match joints {
        None => None,
        Some(names) => {
            let mut m = vec![false; model.n_joints()];
            for name in names {
                m[model.joint_index(&name).py_err()?] = true;
            }
            Some(m)
        }
    };
    let (out, moved) = py.detach(|| spherebody_core::collide::stops::clamp_batch(model, &q, n, mask.as_deref()));
    let flat: Vec<f64> = out.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect();
    let nj = model.n_joints();
    let arr = if single { array(py, flat, &[nj, 4])? } else { array(py, flat, &[n, nj, 4])? };
    Ok((arr, moved))
}

/// `Body.untangle`: the frames' rotations with the body's parts taken out of each other by
/// the smallest turns of the movable joints (`spherebody_core::untangle`), and per frame what
/// it took.
#[allow(clippy::too_many_arguments)]
pub fn untangle<'py>(
    py: Python<'py>,
    model: &BodyModel,
    level: usize,
    rotations: &PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    translations: Option<&PyArrayLikeDyn<'py, f64, AllowTypeChange>>,
    joints: Option<Vec<String>>,
    max_iterations: usize,
    margin_m: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    use spherebody_core::untangle::{limb_joints, untangle, UntangleOptions};
    let nj = model.n_joints();
    let (q, n, single) = rotations_arg(model, rotations)?;
    if single {
        return Err(arg_err("rotations_wxyz: expected (N, J, 4) frames"));
    }
    let t = translations_arg(model, translations, n)?;
    if !(margin_m.is_finite() && (0.0..0.05).contains(&margin_m)) {
        return Err(arg_err(format!("margin_m {margin_m}: expected 0 to 0.05 m")));
    }
    let movable = match joints {
        None => limb_joints(model),
        Some(names) => {
            let mut m = vec![false; nj];
            for name in names {
                m[model.joint_index(&name).py_err()?] = true;
            }
            m
        }
    };
    let opts = UntangleOptions { level, movable, max_iterations, margin_m, regularise: spherebody_core::untangle::REGULARISE };
    let mut q = q;
    let template = spherebody_core::Pose::rest(model);
    let reports = py.detach(|| untangle(model, &template, &mut q, &t, n, &opts)).py_err()?;
    let flat: Vec<f64> = q.iter().flat_map(|q| [q.w, q.x, q.y, q.z]).collect();
    let d = PyDict::new(py);
    d.set_item("iterations", array(py, reports.iter().map(|r| r.iterations as i64).collect(), &[n])?)?;
    d.set_item("overlaps_before", array(py, reports.iter().map(|r| r.overlaps_before as i64).collect(), &[n])?)?;
    d.set_item("overlaps_after", array(py, reports.iter().map(|r| r.overlaps_after as i64).collect(), &[n])?)?;
    d.set_item("residual_m", array(py, reports.iter().map(|r| r.residual_m).collect(), &[n])?)?;
    d.set_item("turn_rad", array(py, reports.iter().map(|r| r.turn_rad).collect(), &[n])?)?;
    Ok((array(py, flat, &[n, nj, 4])?, d))
}
