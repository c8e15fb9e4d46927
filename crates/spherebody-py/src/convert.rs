//! numpy ↔ core conversions: shape checks with clear messages, arrays out.

use crate::errors::arg_err;
use numpy::{AllowTypeChange, PyArray, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::borrow::Cow;

/// A float64 array's values (C order) after checking its shape; `None` in `want` matches
/// any size. Non-contiguous inputs are copied once.
pub fn f64_data<'a>(a: &'a PyArrayLikeDyn<'_, f64, AllowTypeChange>, name: &str, want: &[Option<usize>]) -> PyResult<(Cow<'a, [f64]>, Vec<usize>)> {
    let shape = a.shape().to_vec();
    let ok = shape.len() == want.len() && shape.iter().zip(want).all(|(s, w)| w.is_none_or(|w| *s == w));
    if !ok {
        let w: Vec<String> = want.iter().map(|w| w.map_or("N".to_string(), |v| v.to_string())).collect();
        return Err(arg_err(format!("{name} has shape {shape:?}; expected ({})", w.join(", "))));
    }
    // `as_slice` also accepts Fortran-contiguous memory, which is not in C order: only a
    // C-contiguous array is borrowed, any other is copied in logical (C) order.
    let data = match a.as_slice() {
        Ok(s) if a.is_c_contiguous() => Cow::Borrowed(s),
        _ => Cow::Owned(a.as_array().iter().copied().collect()),
    };
    Ok((data, shape))
}

/// A flat Vec as a numpy array of the given shape.
pub fn array<'py, T: numpy::Element>(py: Python<'py>, data: Vec<T>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    let a = PyArray::from_vec(py, data);
    Ok(a.reshape(shape.to_vec())?.into_any())
}

pub fn tuple4(q: [f64; 4]) -> (f64, f64, f64, f64) {
    (q[0], q[1], q[2], q[3])
}
