//! `humos.evaluate` and `humos.evaluate_batch`: arrays in, core's
//! [`Evaluator`] run with the GIL released, [`PyResult_`] out.

use std::sync::Arc;

use humos_core::Evaluator;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rayon::prelude::*;

use crate::error::{core_error, input_error};
use crate::motion::{self, MotionInput};
use crate::protocol;
use crate::result::PyResult_;

fn evaluator(
    py: Python<'_>,
    protocol: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<Evaluator> {
    let default = PyString::new(py, "humos");
    let protocol = protocol::build(protocol.unwrap_or(default.as_any()), overrides)?;
    Evaluator::new(protocol).map_err(core_error)
}

fn check_fps(fps: f64) -> PyResult<f64> {
    if fps.is_finite() && fps > 0.0 {
        Ok(fps)
    } else {
        Err(input_error(format!(
            "fps: {fps}, expected a positive, finite frame rate"
        )))
    }
}

/// Scores one sequence: `vertices` (T, V, 3) metres z up, `faces` (F, 3).
#[pyfunction]
#[pyo3(signature = (vertices, faces, fps = 20.0, parts = None, joints = None, joint_names = None, protocol = None, **overrides))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    py: Python<'_>,
    vertices: &Bound<'_, PyAny>,
    faces: &Bound<'_, PyAny>,
    fps: f64,
    parts: Option<&Bound<'_, PyAny>>,
    joints: Option<&Bound<'_, PyAny>>,
    joint_names: Option<Vec<String>>,
    protocol: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyResult_> {
    let evaluator = evaluator(py, protocol, overrides)?;
    let (joints, joint_names) = motion::joints(joints, joint_names)?;
    let input = MotionInput {
        vertices: motion::floats(vertices, "vertices", "(T, V, 3)", 3)?,
        faces: Arc::new(motion::faces(faces)?),
        fps: check_fps(fps)?,
        parts: motion::parts(parts)?,
        joints,
        joint_names,
    };
    let result = py
        .detach(|| input.build().and_then(|m| evaluator.evaluate(&m)))
        .map_err(core_error)?;
    Ok(PyResult_(result))
}

fn items<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Vec<Bound<'py, PyAny>>> {
    obj.try_iter()?.collect()
}

/// Scores many sequences on one mesh in parallel (rayon, GIL released).
#[pyfunction]
#[pyo3(signature = (sequences, faces, fps = 20.0, parts = None, joints = None, joint_names = None, protocol = None, **overrides))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate_batch(
    py: Python<'_>,
    sequences: &Bound<'_, PyAny>,
    faces: &Bound<'_, PyAny>,
    fps: f64,
    parts: Option<&Bound<'_, PyAny>>,
    joints: Option<&Bound<'_, PyAny>>,
    joint_names: Option<Vec<String>>,
    protocol: Option<&Bound<'_, PyAny>>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<PyResult_>> {
    let evaluator = evaluator(py, protocol, overrides)?;
    let faces = Arc::new(motion::faces(faces)?);
    let parts = motion::parts(parts)?;
    let fps = check_fps(fps)?;
    let sequences = items(sequences)?;
    let joints = match joints.filter(|j| !j.is_none()) {
        None => vec![None; sequences.len()],
        Some(j) => items(j)?.into_iter().map(Some).collect(),
    };
    if joints.len() != sequences.len() {
        return Err(input_error(format!(
            "joints: {} joint arrays for {} sequences",
            joints.len(),
            sequences.len()
        )));
    }
    let inputs = sequences
        .iter()
        .zip(&joints)
        .enumerate()
        .map(|(i, (v, j))| {
            let with_index = |e: PyErr| input_error(format!("sequence {i}: {}", e.value(py)));
            let (joints, joint_names) =
                motion::joints(j.as_ref(), joint_names.clone()).map_err(with_index)?;
            Ok(MotionInput {
                vertices: motion::floats(v, "vertices", "(T, V, 3)", 3).map_err(with_index)?,
                faces: Arc::clone(&faces),
                fps,
                parts: parts.clone(),
                joints,
                joint_names,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let results = py.detach(|| {
        inputs
            .into_par_iter()
            .map(|input| input.build().and_then(|m| evaluator.evaluate(&m)))
            .collect::<Vec<_>>()
    });
    results
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            r.map(PyResult_).map_err(|e| {
                let err = core_error(e);
                let message = format!("sequence {i}: {}", err.value(py));
                if err.is_instance_of::<crate::error::ProtocolError>(py) {
                    crate::error::ProtocolError::new_err(message)
                } else {
                    input_error(message)
                }
            })
        })
        .collect()
}
