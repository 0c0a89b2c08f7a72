//! `humos.Motion` and `humos.load` (humos-io's `load_motion`), and the one
//! way arrays from Python become a core [`Motion`].
//!
//! What is copied: positions are copied exactly once, into the `Motion`'s own
//! buffer (core owns its `(T, V, 3)` f32 positions with one padding float,
//! for which the buffer is allocated with room, so no reallocation copies it
//! again).
//! A C-contiguous float32 array is read as a slice (a `memcpy`); any other
//! layout (F order, strided views) or float64 is converted element by element
//! in that same single pass. No intermediate array is made, except for
//! objects that are not numpy arrays (`__array__`, lists), which
//! `numpy.asarray` turns into one first (a CPU torch tensor shares its
//! memory), and for integer or other non-float dtypes, cast to float64.

use humos_core::mesh::Face;
use humos_core::{Joints, Motion, Segmentation};
use humos_io::{LoadOptions, UpAxis};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{core_error, input_error, load_error};
use crate::protocol;
use crate::result::PyResult_;

/// Positions read from a float array: a flat buffer and its shape.
pub struct Floats {
    pub values: Vec<f32>,
    pub shape: Vec<usize>,
}

fn shape_text(shape: &[usize]) -> String {
    let inner: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    if inner.len() == 1 {
        format!("({},)", inner[0])
    } else {
        format!("({})", inner.join(", "))
    }
}

fn as_ndarray<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if obj.is_instance_of::<numpy::PyUntypedArray>() {
        Ok(obj.clone())
    } else {
        obj.py().import("numpy")?.call_method1("asarray", (obj,))
    }
}

/// An empty buffer for `len` floats and the one padding float core's
/// `Motion` appends, so that appending it does not reallocate (a second copy).
fn with_room(len: usize) -> Vec<f32> {
    Vec::with_capacity(len + 1)
}

/// A float32 or float64 array of `ndim` dimensions, copied once into f32.
pub fn floats(
    obj: &Bound<'_, PyAny>,
    field: &str,
    expected: &str,
    ndim: usize,
) -> PyResult<Floats> {
    let arr = as_ndarray(obj)?;
    let (values, shape) = if let Ok(a) = arr.extract::<PyReadonlyArrayDyn<'_, f32>>() {
        let shape = a.shape().to_vec();
        // `as_slice` also accepts F-contiguous arrays (in memory order), so
        // only a C-contiguous array is read as a slice.
        let mut values = with_room(a.len());
        match a.as_slice() {
            Ok(s) if a.is_c_contiguous() => values.extend_from_slice(s),
            _ => values.extend(a.as_array().iter().copied()),
        }
        (values, shape)
    } else {
        let arr = if arr.extract::<PyReadonlyArrayDyn<'_, f64>>().is_ok() {
            arr
        } else {
            let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
            if !matches!(kind.as_str(), "f" | "i" | "u" | "b") {
                return Err(input_error(format!(
                    "{field}: expected a float array of shape {expected}, got dtype {}",
                    arr.getattr("dtype")?.str()?
                )));
            }
            arr.call_method1("astype", ("float64",))?
        };
        let a = arr.extract::<PyReadonlyArrayDyn<'_, f64>>()?;
        let shape = a.shape().to_vec();
        let mut values = with_room(a.len());
        values.extend(a.as_array().iter().map(|&v| v as f32));
        (values, shape)
    };
    if shape.len() != ndim || shape.last() != Some(&3) {
        return Err(input_error(format!(
            "{field}: expected shape {expected}, got {}",
            shape_text(&shape)
        )));
    }
    Ok(Floats { values, shape })
}

/// An integer array, as i64, of `ndim` dimensions.
pub fn integers(
    obj: &Bound<'_, PyAny>,
    field: &str,
    expected: &str,
    ndim: usize,
) -> PyResult<(Vec<i64>, Vec<usize>)> {
    let arr = as_ndarray(obj)?;
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u") {
        return Err(input_error(format!(
            "{field}: expected an integer array of shape {expected}, got dtype {}",
            arr.getattr("dtype")?.str()?
        )));
    }
    let arr = arr.call_method1("astype", ("int64",))?;
    let a = arr.extract::<PyReadonlyArrayDyn<'_, i64>>()?;
    let shape = a.shape().to_vec();
    if shape.len() != ndim || (ndim == 2 && shape[1] != 3) {
        return Err(input_error(format!(
            "{field}: expected shape {expected}, got {}",
            shape_text(&shape)
        )));
    }
    Ok((a.as_array().iter().copied().collect(), shape))
}

/// Faces `(F, 3)` with indices checked to be non-negative (core checks `< V`).
pub fn faces(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Face>> {
    let (values, _) = integers(obj, "faces", "(F, 3)", 2)?;
    if let Some((i, &v)) = values
        .iter()
        .enumerate()
        .find(|(_, v)| !(0..=i64::from(u32::MAX)).contains(*v))
    {
        return Err(input_error(format!(
            "faces: face {} has vertex index {v}, out of range",
            i / 3
        )));
    }
    Ok(values
        .chunks_exact(3)
        .map(|c| [c[0] as u32, c[1] as u32, c[2] as u32])
        .collect())
}

/// Everything one sequence needs, extracted from Python (the GIL can then
/// be released to build and score it).
pub struct MotionInput {
    pub vertices: Floats,
    pub faces: std::sync::Arc<Vec<Face>>,
    pub fps: f64,
    pub parts: Option<std::sync::Arc<Vec<i64>>>,
    pub joints: Option<Floats>,
    pub joint_names: Option<Vec<String>>,
}

impl MotionInput {
    /// The core motion (validation of indices, NaN, label counts is core's).
    pub fn build(self) -> Result<Motion, humos_core::Error> {
        let frames = self.vertices.shape[0];
        let mut motion = Motion::new(self.vertices.values, frames, self.faces.to_vec(), self.fps)?;
        if let Some(joints) = self.joints {
            let joint_frames = joints.shape[0];
            motion =
                motion.with_joints(Joints::new(joints.values, joint_frames, self.joint_names)?)?;
        }
        if let Some(parts) = self.parts {
            let segmentation = segmentation_for(&self.faces, &parts, motion.vertex_count())?;
            motion = motion.with_segmentation(segmentation)?;
        }
        Ok(motion)
    }
}

/// The segmentation of the most recent (faces, parts, vertex count).
///
/// A training loop scores many sequences of one mesh, and building the
/// segmentation's topology (every part's boundary loops) costs milliseconds
/// per call: a fifth of a 200-frame evaluation. The segmentation is a pure
/// function of its inputs, so reusing it changes no number; the inputs are
/// compared in full (no hash), so a different mesh is never mistaken for it.
struct CachedSegmentation {
    faces: std::sync::Arc<Vec<Face>>,
    parts: std::sync::Arc<Vec<i64>>,
    vertex_count: usize,
    segmentation: std::sync::Arc<Segmentation>,
}

static LAST_SEGMENTATION: std::sync::Mutex<Option<CachedSegmentation>> =
    std::sync::Mutex::new(None);

fn segmentation_for(
    faces: &std::sync::Arc<Vec<Face>>,
    parts: &std::sync::Arc<Vec<i64>>,
    vertex_count: usize,
) -> Result<std::sync::Arc<Segmentation>, humos_core::segmentation::SegmentationError> {
    if let Ok(last) = LAST_SEGMENTATION.lock()
        && let Some(cached) = last.as_ref()
        && cached.vertex_count == vertex_count
        && cached.faces == *faces
        && cached.parts == *parts
    {
        return Ok(cached.segmentation.clone());
    }
    let segmentation = std::sync::Arc::new(Segmentation::from_labels(parts, faces, vertex_count)?);
    if let Ok(mut last) = LAST_SEGMENTATION.lock() {
        *last = Some(CachedSegmentation {
            faces: faces.clone(),
            parts: parts.clone(),
            vertex_count,
            segmentation: segmentation.clone(),
        });
    }
    Ok(segmentation)
}

/// Reads `joints` `(T, J, 3)` and `joint_names` (J strings).
pub fn joints(
    joints: Option<&Bound<'_, PyAny>>,
    names: Option<Vec<String>>,
) -> PyResult<(Option<Floats>, Option<Vec<String>>)> {
    let Some(joints) = joints.filter(|j| !j.is_none()) else {
        if names.is_some() {
            return Err(input_error("joint_names given without joints"));
        }
        return Ok((None, None));
    };
    let j = floats(joints, "joints", "(T, J, 3)", 3)?;
    if let Some(names) = &names
        && names.len() != j.shape[1]
    {
        return Err(input_error(format!(
            "joint_names: {} names for {} joints",
            names.len(),
            j.shape[1]
        )));
    }
    Ok((Some(j), names))
}

/// Reads `parts`: one label 0..=9 per face (or per vertex), METRICS.md order.
pub fn parts(parts: Option<&Bound<'_, PyAny>>) -> PyResult<Option<std::sync::Arc<Vec<i64>>>> {
    match parts.filter(|p| !p.is_none()) {
        None => Ok(None),
        Some(p) => Ok(Some(std::sync::Arc::new(
            integers(p, "parts", "(F,) or (V,)", 1)?.0,
        ))),
    }
}

/// A motion as `humos.load` returns it (z up, metres).
#[pyclass(name = "Motion", module = "humos", frozen)]
pub struct PyMotion {
    pub motion: Motion,
    source_fps: f64,
    up: UpAxis,
    notes: Vec<String>,
    warnings: Vec<String>,
}

fn array3<'py>(
    py: Python<'py>,
    values: &[f32],
    shape: [usize; 3],
) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
    PyArray1::from_slice(py, values).reshape(shape.to_vec())
}

#[pymethods]
impl PyMotion {
    /// Vertex positions `(T, V, 3)`, float32, metres, z up (a copy).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let m = &self.motion;
        array3(py, m.positions(), [m.frame_count(), m.vertex_count(), 3])
    }

    /// Faces `(F, 3)`, int64 vertex indices.
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<i64>>> {
        let flat: Vec<i64> = self
            .motion
            .faces()
            .iter()
            .flatten()
            .map(|&v| i64::from(v))
            .collect();
        PyArray1::from_vec(py, flat).reshape(vec![self.motion.faces().len(), 3])
    }

    /// One part label (0..=9, METRICS.md order) per face, int64; `None`
    /// without a segmentation or when some face belongs to no part.
    #[getter]
    fn parts<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i64>>> {
        let s = self.motion.segmentation()?;
        let labels: Option<Vec<i64>> = (0..s.face_count())
            .map(|f| s.face_part(f).map(|p| p.index() as i64))
            .collect();
        labels.map(|l| PyArray1::from_vec(py, l))
    }

    /// Joint positions `(T, J, 3)`, float32, metres; `None` without joints.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArrayDyn<f32>>>> {
        self.motion
            .joints()
            .map(|j| array3(py, j.positions(), [j.frames(), j.count(), 3]))
            .transpose()
    }

    /// Joint names (J strings), or `None`.
    #[getter]
    fn joint_names(&self) -> Option<Vec<String>> {
        self.motion
            .joints()
            .and_then(|j| j.names())
            .map(<[String]>::to_vec)
    }

    /// Frame rate of the motion (frames per second).
    #[getter]
    fn fps(&self) -> f64 {
        self.motion.fps()
    }

    /// The file's own frame rate (a loader may keep only the frames the
    /// evaluation needs).
    #[getter]
    fn source_fps(&self) -> f64 {
        self.source_fps
    }

    /// Number of frames T.
    #[getter]
    fn frames(&self) -> usize {
        self.motion.frame_count()
    }

    /// The source's up axis, `"z"` or `"y"` (rotated to z up at load).
    #[getter]
    fn up(&self) -> &'static str {
        match self.up {
            UpAxis::Z => "z",
            UpAxis::Y => "y",
        }
    }

    /// What the loader did (e.g. a y-up rotation).
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }

    /// What may be wrong with the input but did not stop the load.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Scores this motion, as `humos eval` scores the file.
    #[pyo3(signature = (protocol = None, **overrides))]
    fn evaluate(
        &self,
        py: Python<'_>,
        protocol: Option<&Bound<'_, PyAny>>,
        overrides: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyResult_> {
        let default = pyo3::types::PyString::new(py, "humos");
        let protocol = protocol::build(protocol.unwrap_or(default.as_any()), overrides)?;
        let result = py
            .detach(|| humos_core::evaluate(&self.motion, &protocol))
            .map_err(core_error)?;
        Ok(PyResult_(result))
    }

    fn __repr__(&self) -> String {
        format!(
            "Motion(frames={}, vertices={}, faces={}, fps={})",
            self.motion.frame_count(),
            self.motion.vertex_count(),
            self.motion.faces().len(),
            self.motion.fps()
        )
    }
}

/// `humos.load(path, **options)`: any file `humos eval` reads.
#[pyfunction]
#[pyo3(signature = (path, *, input_fps = None, up = None, body_models = None, body_model = None, segmentation = None, eval_fps = None, skip_tpose = None, animation = None, joint_map = None))]
#[allow(clippy::too_many_arguments)]
pub fn load(
    py: Python<'_>,
    path: std::path::PathBuf,
    input_fps: Option<f64>,
    up: Option<String>,
    body_models: Option<std::path::PathBuf>,
    body_model: Option<std::path::PathBuf>,
    segmentation: Option<std::path::PathBuf>,
    eval_fps: Option<f64>,
    skip_tpose: Option<bool>,
    animation: Option<&Bound<'_, PyAny>>,
    joint_map: Option<std::path::PathBuf>,
) -> PyResult<PyMotion> {
    let up = match up.as_deref().map(str::to_ascii_lowercase).as_deref() {
        None => None,
        Some("z") => Some(UpAxis::Z),
        Some("y") => Some(UpAxis::Y),
        Some(other) => {
            return Err(input_error(format!(
                "up: {other:?}, expected \"y\" or \"z\""
            )));
        }
    };
    let animation = animation
        .map(|a| a.str().map(|s| s.to_string()))
        .transpose()?;
    let options = LoadOptions {
        input_fps,
        up,
        body_models,
        body_model,
        segmentation,
        eval_fps,
        skip_tpose,
        animation,
        joint_map,
        ..LoadOptions::default()
    };
    let loaded = py
        .detach(|| humos_io::load_motion(&path, &options))
        .map_err(load_error)?;
    Ok(PyMotion {
        motion: loaded.motion,
        source_fps: loaded.source_fps,
        up: loaded.up,
        notes: loaded.notes,
        warnings: loaded.warnings,
    })
}
