//! Sphere decomposition: `Solid` (a closed mesh from a file, arrays, outlines, an analytic
//! shape or a default-body segment), its fit and the metrics of any sphere set against it.

use crate::convert::{array, f64_data};
use crate::errors::{arg_err, IntoPy};
use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spherebody_core::anthro::{segment_shapes, BodyOptions, Sex};
use spherebody_core::decompose::loft::loft_outlines;
use spherebody_core::decompose::shapes::Shape;
use spherebody_core::decompose::{evaluate, fit, fit_count, FitOptions, Metrics, Solid, Spheres, TriMesh};
use spherebody_core::io::mesh_files::load_mesh;

/// A closed, outward triangle mesh ready for fitting: `Solid.load(path)`,
/// `Solid.from_mesh(vertices, triangles)`, `Solid.from_sections(outlines)`,
/// `Solid.analytic(name)`, `Solid.body_segment(name)`.
#[pyclass(name = "Solid", module = "spherebody._core")]
pub struct PySolid {
    solid: Solid,
    repairs: Vec<String>,
}

fn repaired(mesh: TriMesh, origin: &str) -> PyResult<PySolid> {
    let (mesh, repairs) = mesh.repaired(origin).py_err()?;
    Ok(PySolid { solid: Solid::new(mesh), repairs })
}

fn dvec3s(data: &[f64]) -> Vec<glam::DVec3> {
    data.chunks_exact(3).map(|c| glam::DVec3::new(c[0], c[1], c[2])).collect()
}

fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("spheres", m.spheres)?;
    let values = [
        ("protrusion_max_m", m.protrusion_max_m),
        ("gap_max_m", m.gap_max_m),
        ("surface_gap_p95_m", m.surface_gap_p95_m),
        ("surface_gap_mean_m", m.surface_gap_mean_m),
        ("coverage", m.coverage),
        ("volume_ratio", m.volume_ratio),
        ("solid_volume_m3", m.solid_volume_m3),
        ("union_volume_m3", m.union_volume_m3),
        ("radius_min_m", m.radius_min_m),
        ("radius_max_m", m.radius_max_m),
        ("resolution_m", m.resolution_m),
    ];
    for (k, v) in values {
        d.set_item(k, v)?;
    }
    Ok(d)
}

#[pymethods]
impl PySolid {
    /// Reads `.obj`, `.stl` or `.ply` and repairs it (see `repairs`).
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let mesh = py.detach(|| load_mesh(&path)).py_err()?;
        repaired(mesh, &path.display().to_string())
    }

    /// From vertices (n, 3) and triangles (m, 3) of vertex indices.
    #[staticmethod]
    fn from_mesh(vertices: PyArrayLikeDyn<'_, f64, AllowTypeChange>, triangles: PyArrayLikeDyn<'_, i64, AllowTypeChange>) -> PyResult<Self> {
        let (v, _) = f64_data(&vertices, "vertices", &[None, Some(3)])?;
        let shape = triangles.shape().to_vec();
        if shape.len() != 2 || shape[1] != 3 {
            return Err(arg_err(format!("triangles has shape {shape:?}; expected (M, 3)")));
        }
        let t: Vec<i64> = triangles.as_array().iter().copied().collect();
        if t.iter().any(|&i| i < 0 || i > u32::MAX as i64) {
            return Err(arg_err("triangles: vertex indices must be non-negative"));
        }
        let tris = t.chunks_exact(3).map(|c| [c[0] as u32, c[1] as u32, c[2] as u32]).collect();
        repaired(TriMesh::new(dvec3s(&v), tris, "mesh").py_err()?, "mesh")
    }

    /// From closed outlines (each (k, 3), or a single point at either end) in order along
    /// the object; `closed` joins the last back to the first (a ring, as round a torus).
    #[staticmethod]
    #[pyo3(signature = (outlines, *, closed=false))]
    fn from_sections(outlines: Vec<PyArrayLikeDyn<'_, f64, AllowTypeChange>>, closed: bool) -> PyResult<Self> {
        let mut o = Vec::with_capacity(outlines.len());
        for (i, a) in outlines.iter().enumerate() {
            let (v, _) = f64_data(a, &format!("outlines[{i}]"), &[None, Some(3)])?;
            o.push(dvec3s(&v));
        }
        repaired(loft_outlines(&o, closed, "sections").py_err()?, "sections")
    }

    /// "sphere", "capsule", "ellipsoid", "box" or "torus" (sizes of a body segment), as a
    /// fine mesh, or lofted from `sections` cross-sections when given.
    #[staticmethod]
    #[pyo3(signature = (name, *, sections=None))]
    fn analytic(name: &str, sections: Option<usize>) -> PyResult<Self> {
        let shape = Shape::named(name).py_err()?;
        match sections {
            None => repaired(shape.mesh(128), name),
            Some(n) => {
                let (outlines, closed) = shape.sections(n);
                repaired(loft_outlines(&outlines, closed, name).py_err()?, name)
            }
        }
    }

    /// A default-body segment's solid (lofted sections with end domes), stage frame at rest.
    #[staticmethod]
    #[pyo3(signature = (name, *, sex="male"))]
    fn body_segment(name: &str, sex: &str) -> PyResult<Self> {
        let shapes = segment_shapes(BodyOptions { sex: Sex::parse(sex).py_err()?, ..BodyOptions::default() }).py_err()?;
        let valid: Vec<String> = shapes.iter().map(|(n, _)| n.clone()).collect();
        let (_, shape) = shapes.into_iter().find(|(n, _)| n == name).ok_or_else(|| crate::errors::to_py(spherebody_core::Error::unknown("segment", name, &valid)))?;
        Ok(PySolid { solid: shape.solid().py_err()?, repairs: Vec::new() })
    }

    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = &self.solid.mesh.vertices;
        array(py, v.iter().flat_map(|p| p.to_array()).collect(), &[v.len(), 3])
    }

    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t = &self.solid.mesh.triangles;
        array(py, t.iter().flat_map(|t| t.map(|i| i as i64)).collect(), &[t.len(), 3])
    }

    #[getter]
    fn volume_m3(&self) -> f64 {
        self.solid.volume
    }

    #[getter]
    fn area_m2(&self) -> f64 {
        self.solid.area
    }

    /// What the repair changed (empty for a clean closed mesh).
    #[getter]
    fn repairs(&self) -> Vec<String> {
        self.repairs.clone()
    }

    /// Signed distance of points (n, 3) to the surface, negative inside.
    fn signed_distance<'py>(&self, py: Python<'py>, points: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<Bound<'py, PyAny>> {
        let (p, shape) = f64_data(&points, "points", &[None, Some(3)])?;
        let d: Vec<f64> = py.detach(|| dvec3s(&p).iter().map(|q| self.solid.dist.signed(*q).0).collect());
        array(py, d, &[shape[0]])
    }

    /// Fits spheres within `tolerance` (metres), or exactly `spheres` of them at the
    /// smallest tolerance that allows it (fewer when fewer already fit at the samples'
    /// resolution). Returns (centers (n, 3), radii (n,), tolerance_m).
    #[pyo3(signature = (*, tolerance=None, spheres=None, min_radius=0.0, max_radius=None, seeds=None))]
    fn fit<'py>(
        &self,
        py: Python<'py>,
        tolerance: Option<f64>,
        spheres: Option<usize>,
        min_radius: f64,
        max_radius: Option<f64>,
        seeds: Option<PyArrayLikeDyn<'_, f64, AllowTypeChange>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, f64)> {
        let seeds = match seeds {
            Some(s) => dvec3s(&f64_data(&s, "seeds", &[None, Some(3)])?.0),
            None => Vec::new(),
        };
        let mut opts = FitOptions { min_radius_m: min_radius, max_radius_m: max_radius.unwrap_or(f64::INFINITY), seeds, ..FitOptions::default() };
        let (s, eps) = match (tolerance, spheres) {
            (Some(t), None) => {
                opts.tolerance_m = t;
                (py.detach(|| fit(&self.solid, &opts)).py_err()?, t)
            }
            (None, Some(n)) => py.detach(|| fit_count(&self.solid, &opts, n)).py_err()?,
            _ => return Err(arg_err("give exactly one of tolerance= or spheres=")),
        };
        let n = s.len();
        Ok((array(py, s.centers.iter().flat_map(|c| c.to_array()).collect(), &[n, 3])?, array(py, s.radii, &[n])?, eps))
    }

    /// Quality of spheres (centers (n, 3), radii (n,)) against this solid: protrusion,
    /// gaps, coverage, volume ratio (a dict, metres).
    #[pyo3(signature = (centers, radii, *, samples=40_000))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        centers: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
        radii: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
        samples: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (c, shape) = f64_data(&centers, "centers", &[None, Some(3)])?;
        let (r, _) = f64_data(&radii, "radii", &[Some(shape[0])])?;
        if r.iter().any(|r| !(*r > 0.0 && r.is_finite())) || c.iter().any(|v| !v.is_finite()) {
            return Err(arg_err("centers must be finite and radii positive"));
        }
        let spheres = Spheres { centers: dvec3s(&c), radii: r.to_vec() };
        let m = py.detach(|| evaluate(&self.solid, &spheres, samples));
        metrics_dict(py, &m)
    }
}
