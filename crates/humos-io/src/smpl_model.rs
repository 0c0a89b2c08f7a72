//! SMPL, SMPL-H and SMPL-X model files in the npz layout the `smplx` Python
//! package ships (FORMATS.md, "Body model files"):
//!
//! | key | shape | notes |
//! |---|---|---|
//! | `v_template` | (V, 3) | metres |
//! | `shapedirs` | (V, 3, S) | SMPL-X: 300 shape then 100 expression directions |
//! | `posedirs` | (V, 3, P) or (P, V*3) | P = 9 (J - 1) |
//! | `J_regressor` | (J, V) | or sparse pieces `J_regressor_data`, `_indices`, `_indptr`, `_shape` (CSR or CSC; `_format` if present, else told apart by `_indptr`'s length) |
//! | `weights` | (V, J) | rows sum to 1 |
//! | `kintree_table` | (2, J) | first row: parents; the root's is -1 or 2^32 - 1 |
//! | `f` | (F, 3) | triangles |
//!
//! Loaded models are cached for the whole process by canonical path
//! ([`load_cached`]): an SMPL-X file is about 100 MB, and a batch of motions
//! loads each model once.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use humos_core::body::{JointRegressor, SmplModel, SmplModelData};
use humos_core::mesh::Face;

use crate::error::{LoadError, LoadErrorKind};
use crate::npy::{Array, Npz, bad_field};

/// Reads and validates a model file.
///
/// # Errors
/// An unreadable file, a missing key, an array of the wrong shape (the
/// error names the file, the key and the shape expected), or arrays that do
/// not form a valid model.
pub fn load(path: &Path) -> Result<SmplModel, LoadError> {
    read(path).map_err(|kind| LoadError::new(path, kind))
}

type Slot = Arc<Mutex<Option<Arc<SmplModel>>>>;

/// [`load`], once per canonical path for the whole process; later calls
/// share the model. Failures are not cached (a fixed file can be retried).
///
/// # Errors
/// As [`load`]; a path that does not exist is an I/O error naming it.
pub fn load_cached(path: &Path) -> Result<Arc<SmplModel>, LoadError> {
    static CACHE: OnceLock<Mutex<HashMap<PathBuf, Slot>>> = OnceLock::new();
    let canonical = std::fs::canonicalize(path).map_err(|e| LoadError::new(path, e.into()))?;
    let slot = {
        let mut cache = CACHE
            .get_or_init(Default::default)
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        cache.entry(canonical).or_default().clone()
    };
    // One lock per model: two motions that need the same model wait for a
    // single load, while other models load side by side.
    let mut model = slot.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(model) = model.as_ref() {
        return Ok(model.clone());
    }
    let loaded = Arc::new(load(path)?);
    *model = Some(loaded.clone());
    Ok(loaded)
}

fn missing(field: &str, expected: &'static str) -> LoadErrorKind {
    LoadErrorKind::MissingField {
        field: field.into(),
        expected,
    }
}

fn shape_error<T>(field: &str, array: &Array<T>, expected: String) -> LoadErrorKind {
    bad_field(
        field,
        format!("has shape {:?}, expected {expected}", array.shape),
    )
}

fn read(path: &Path) -> Result<SmplModel, LoadErrorKind> {
    let mut npz = Npz::open(path)?;
    let v_template = npz
        .floats("v_template")?
        .ok_or_else(|| missing("v_template", "float array (V, 3): the template, metres"))?;
    let [v, 3] = v_template.shape[..] else {
        return Err(shape_error("v_template", &v_template, "(V, 3)".into()));
    };

    let kintree = npz.integers("kintree_table")?.ok_or_else(|| {
        missing(
            "kintree_table",
            "int array (2, J): parents in the first row",
        )
    })?;
    let [2, joints] = kintree.shape[..] else {
        return Err(shape_error("kintree_table", &kintree, "(2, J)".into()));
    };
    let parents = kintree.values[..joints]
        .iter()
        .enumerate()
        .map(|(j, &p)| match p {
            -1 | 4_294_967_295 => Ok(None),
            p if p >= 0 && (p as usize) < joints => Ok(Some(p as usize)),
            p => Err(bad_field(
                "kintree_table",
                format!(
                    "joint {j} has parent {p}; expected a joint index below {joints}, or -1 / 2^32-1 for the root"
                ),
            )),
        })
        .collect::<Result<Vec<_>, _>>()?;

    let shapedirs = npz
        .floats32("shapedirs")?
        .ok_or_else(|| missing("shapedirs", "float array (V, 3, S): shape directions"))?;
    let shape_dirs = match shapedirs.shape[..] {
        [sv, 3, s] if sv == v => s,
        _ => {
            return Err(shape_error(
                "shapedirs",
                &shapedirs,
                format!("(V, 3, S) with V = {v}"),
            ));
        }
    };

    let features = 9 * joints.saturating_sub(1);
    let posedirs = npz.floats32("posedirs")?.ok_or_else(|| {
        missing(
            "posedirs",
            "float array (V, 3, P) or (P, V*3), P = 9 (J - 1): pose directions",
        )
    })?;
    let posedirs = match posedirs.shape[..] {
        // (P, V*3): the layout the forward pass uses.
        [p, v3] if p == features && v3 == v * 3 => posedirs.values,
        // (V, 3, P): transpose to (P, V*3).
        [pv, 3, p] if pv == v && p == features => {
            let mut out = vec![0f32; features * v * 3];
            for (k, row) in posedirs.values.chunks_exact(features).enumerate() {
                for (p, &x) in row.iter().enumerate() {
                    out[p * v * 3 + k] = x;
                }
            }
            out
        }
        _ => {
            return Err(shape_error(
                "posedirs",
                &posedirs,
                format!(
                    "(V, 3, P) = ({v}, 3, {features}) or (P, V*3) = ({features}, {}), P = 9 (J - 1) for J = {joints}",
                    v * 3
                ),
            ));
        }
    };

    let j_regressor = regressor(&mut npz, joints, v)?;

    let weights = npz
        .floats("weights")?
        .ok_or_else(|| missing("weights", "float array (V, J): skinning weights"))?;
    if weights.shape != [v, joints] {
        return Err(shape_error(
            "weights",
            &weights,
            format!("(V, J) = ({v}, {joints})"),
        ));
    }

    let f = npz
        .integers("f")?
        .ok_or_else(|| missing("f", "int array (F, 3): triangles"))?;
    let [_, 3] = f.shape[..] else {
        return Err(shape_error("f", &f, "(F, 3)".into()));
    };
    let faces = f
        .values
        .chunks_exact(3)
        .enumerate()
        .map(|(i, tri)| {
            let mut face: Face = [0; 3];
            for (slot, &x) in face.iter_mut().zip(tri) {
                *slot = u32::try_from(x)
                    .ok()
                    .filter(|&x| (x as usize) < v)
                    .ok_or_else(|| {
                        bad_field(
                            "f",
                            format!("face {i} uses vertex {x}, but there are {v} vertices"),
                        )
                    })?;
            }
            Ok(face)
        })
        .collect::<Result<Vec<_>, LoadErrorKind>>()?;

    Ok(SmplModel::new(SmplModelData {
        v_template: v_template.values,
        shapedirs: shapedirs.values,
        shape_dirs,
        posedirs,
        j_regressor,
        weights: weights.values,
        parents,
        faces,
    })?)
}

/// The joint regressor: dense `J_regressor` (J, V), or scipy sparse pieces.
fn regressor(npz: &mut Npz, joints: usize, v: usize) -> Result<JointRegressor, LoadErrorKind> {
    if npz.has("J_regressor") {
        let dense = npz
            .floats("J_regressor")?
            .ok_or_else(|| missing("J_regressor", "float array (J, V)"))?;
        if dense.shape != [joints, v] {
            return Err(shape_error(
                "J_regressor",
                &dense,
                format!("(J, V) = ({joints}, {v})"),
            ));
        }
        return Ok(JointRegressor::from_dense(&dense.values, v));
    }
    if !npz.has("J_regressor_data") {
        return Err(missing(
            "J_regressor",
            "float array (J, V), or the sparse pieces J_regressor_data, J_regressor_indices, \
             J_regressor_indptr, J_regressor_shape",
        ));
    }
    let piece = |npz: &mut Npz, key: &'static str| -> Result<Array<f64>, LoadErrorKind> {
        let array = npz.floats(key)?.ok_or_else(|| {
            missing(
                key,
                "a piece of the sparse J_regressor (data, indices, indptr, shape)",
            )
        })?;
        if array.shape.len() != 1 {
            return Err(shape_error(key, &array, "a 1-d array".into()));
        }
        Ok(array)
    };
    let data = piece(npz, "J_regressor_data")?;
    let indices = piece(npz, "J_regressor_indices")?;
    let indptr = piece(npz, "J_regressor_indptr")?;
    let shape = piece(npz, "J_regressor_shape")?;
    if shape.values != [joints as f64, v as f64] {
        return Err(bad_field(
            "J_regressor_shape",
            format!("is {:?}, expected [J, V] = [{joints}, {v}]", shape.values),
        ));
    }
    if indices.values.len() != data.values.len() {
        return Err(bad_field(
            "J_regressor_indices",
            format!(
                "has {} entries, J_regressor_data has {}",
                indices.values.len(),
                data.values.len()
            ),
        ));
    }
    let format = match npz.strings("J_regressor_format")? {
        Some(s) => s.first().map(|s| s.trim().to_ascii_lowercase()),
        None if indptr.values.len() == joints + 1 => Some("csr".into()),
        None if indptr.values.len() == v + 1 => Some("csc".into()),
        None => None,
    };
    let (outer, inner) = match format.as_deref() {
        Some("csr") => (joints, v),
        Some("csc") => (v, joints),
        other => {
            return Err(bad_field(
                "J_regressor_format",
                format!(
                    "is {other:?} (or J_regressor_indptr's length {} fits neither J + 1 nor V + 1); expected \"csr\" or \"csc\"",
                    indptr.values.len()
                ),
            ));
        }
    };
    if indptr.values.len() != outer + 1 {
        return Err(bad_field(
            "J_regressor_indptr",
            format!(
                "has {} entries, expected {} for {:?}",
                indptr.values.len(),
                outer + 1,
                format.unwrap_or_default()
            ),
        ));
    }
    let index = |x: f64, below: usize, key: &str| -> Result<usize, LoadErrorKind> {
        (x >= 0.0 && x.fract() == 0.0 && (x as usize) < below)
            .then_some(x as usize)
            .ok_or_else(|| {
                bad_field(
                    key,
                    format!("holds {x}, expected a whole number below {below}"),
                )
            })
    };
    let nnz = data.values.len();
    let mut triplets = Vec::with_capacity(nnz);
    for o in 0..outer {
        let start = index(indptr.values[o], nnz + 1, "J_regressor_indptr")?;
        let end = index(indptr.values[o + 1], nnz + 1, "J_regressor_indptr")?;
        if end < start {
            return Err(bad_field(
                "J_regressor_indptr",
                "decreases; expected non-decreasing offsets",
            ));
        }
        for k in start..end {
            let i = index(indices.values[k], inner, "J_regressor_indices")?;
            let (j, vertex) = if outer == joints { (o, i) } else { (i, o) };
            triplets.push((j, vertex, data.values[k]));
        }
    }
    Ok(JointRegressor::from_triplets(joints, &triplets))
}
