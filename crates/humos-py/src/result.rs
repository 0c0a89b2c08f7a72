//! `humos.Result`: one sequence's table metrics and per-frame series, and
//! `humos.aggregate` (core's [`DatasetAggregate`]).

use humos_core::{DatasetAggregate, SequenceResult, TableMetrics};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The metric keys, as in the CLI's JSON `metrics` object.
pub const METRIC_KEYS: [&str; 7] = [
    "penetrate_cm",
    "float_cm",
    "skate_pct",
    "skate_speed_cms",
    "dyn_stability_pct",
    "bos_dist_cm",
    "l_dyn",
];

/// Undefined values are `None`, never NaN (as `null` in the CLI's JSON).
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn metric_values(m: &TableMetrics) -> [Option<f64>; 7] {
    [
        finite(m.penetrate_cm),
        finite(m.float_cm),
        m.skate_pct.and_then(finite),
        m.skate_speed_cms.and_then(finite),
        finite(m.dyn_stability_pct),
        m.bos_dist_cm.and_then(finite),
        m.l_dyn.and_then(finite),
    ]
}

fn metrics_dict<'py>(py: Python<'py>, m: &TableMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (key, value) in METRIC_KEYS.iter().zip(metric_values(m)) {
        d.set_item(key, value)?;
    }
    Ok(d)
}

fn matrix<'py>(
    py: Python<'py>,
    flat: Vec<f64>,
    cols: usize,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let rows = flat.len() / cols;
    PyArray1::from_vec(py, flat).reshape(vec![rows, cols])
}

/// The evaluation of one sequence.
#[pyclass(name = "Result", module = "humos", frozen)]
pub struct PyResult_(pub SequenceResult);

#[pymethods]
impl PyResult_ {
    /// Mean penetration depth of frames below -5 mm (cm).
    #[getter]
    fn penetrate_cm(&self) -> Option<f64> {
        metric_values(&self.0.metrics)[0]
    }
    /// Mean float height of frames above +5 mm (cm).
    #[getter]
    fn float_cm(&self) -> Option<f64> {
        metric_values(&self.0.metrics)[1]
    }
    /// Share of (frame pair, foot point) contact entries that slide (%);
    /// `None` without foot joints.
    #[getter]
    fn skate_pct(&self) -> Option<f64> {
        metric_values(&self.0.metrics)[2]
    }
    /// Mean sliding speed in contact (cm/s); `None` without foot joints.
    #[getter]
    fn skate_speed_cms(&self) -> Option<f64> {
        metric_values(&self.0.metrics)[3]
    }
    /// Share of frames with the ZMP strictly inside the base of support (%).
    #[getter]
    fn dyn_stability_pct(&self) -> Option<f64> {
        metric_values(&self.0.metrics)[4]
    }
    /// Mean ZMP distance outside the base of support (cm); `None` when no
    /// frame is outside.
    #[getter]
    fn bos_dist_cm(&self) -> Option<f64> {
        metric_values(&self.0.metrics)[5]
    }
    /// Mean Geman-McClure penalty of |CoP - ZMP| (m^2); `None` without
    /// centre frames.
    #[getter]
    fn l_dyn(&self) -> Option<f64> {
        metric_values(&self.0.metrics)[6]
    }
    /// Evaluated frames T (after resampling to the protocol's rate).
    #[getter]
    fn frames(&self) -> usize {
        self.0.frames
    }
    /// Evaluation rate (frames per second).
    #[getter]
    fn fps(&self) -> f64 {
        self.0.fps
    }
    /// The source's rate (frames per second).
    #[getter]
    fn source_fps(&self) -> f64 {
        self.0.source_fps
    }
    /// Warnings, worded as the CLI prints them.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.0.warnings.iter().map(ToString::to_string).collect()
    }
    /// Volume of each part on frame 0 (m^3), METRICS.md order, shape (10,).
    #[getter]
    fn part_volumes_m3<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.part_volumes_m3)
    }
    /// Centre of mass per frame, (T, 3), metres, z up.
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let flat = self
            .0
            .series
            .com_m
            .iter()
            .flat_map(|p| p.to_array())
            .collect();
        matrix(py, flat, 3)
    }
    /// Zero moment point on the ground per frame, (T, 2), metres.
    #[getter]
    fn zmp<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let flat = self
            .0
            .series
            .zmp_m
            .iter()
            .flat_map(|p| p.to_array())
            .collect();
        matrix(py, flat, 2)
    }
    /// Centre of pressure per frame, (T, 2), metres.
    #[getter]
    fn cop<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let flat = self
            .0
            .series
            .cop_m
            .iter()
            .flat_map(|p| p.to_array())
            .collect();
        matrix(py, flat, 2)
    }
    /// Signed distance of the ZMP to the base of support per frame, (T,),
    /// metres: negative inside, positive outside, 0 without a hull.
    #[getter]
    fn signed_distance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .0
            .series
            .hull_distance
            .iter()
            .map(|d| d.signed_m)
            .collect();
        PyArray1::from_vec(py, v)
    }
    /// Lowest vertex height per frame, (T,), metres.
    #[getter]
    fn z_min<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.series.zmin_m)
    }
    /// Number of contact vertices per frame, (T,).
    #[getter]
    fn contact_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        PyArray1::from_slice(py, &self.0.series.contact_vertices)
    }
    /// Base-of-support hull per frame: a (k, 2) array (metres, counter-
    /// clockwise), or `None` with fewer than three non-collinear contacts.
    #[getter]
    fn hulls<'py>(&self, py: Python<'py>) -> PyResult<Vec<Option<Bound<'py, PyArrayDyn<f64>>>>> {
        self.0
            .series
            .hulls
            .iter()
            .map(|h| {
                h.as_ref()
                    .map(|h| {
                        matrix(
                            py,
                            h.vertices().iter().flat_map(|p| p.to_array()).collect(),
                            2,
                        )
                    })
                    .transpose()
            })
            .collect()
    }
    /// The table metrics keyed as in the CLI's JSON `metrics` (None = null).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &self.0.metrics)
    }

    fn __repr__(&self) -> String {
        let parts: Vec<String> = METRIC_KEYS
            .iter()
            .zip(metric_values(&self.0.metrics))
            .map(|(k, v)| match v {
                Some(v) => format!("{k}={v:.4}"),
                None => format!("{k}=None"),
            })
            .collect();
        format!("Result(frames={}, {})", self.0.frames, parts.join(", "))
    }
}

/// `humos.aggregate(results)`: the dataset metrics pooled over sequences
/// (frames and entries add up, as the CLI's `aggregate`): a dict with
/// `sequences`, `frames` and the metric keys.
#[pyfunction]
pub fn aggregate<'py>(
    py: Python<'py>,
    results: Vec<PyRef<'py, PyResult_>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut a = DatasetAggregate::default();
    for r in &results {
        a.add(&r.0);
    }
    let d = metrics_dict(py, &a.metrics())?;
    d.set_item("sequences", a.sequences)?;
    d.set_item("frames", a.frames)?;
    Ok(d)
}
