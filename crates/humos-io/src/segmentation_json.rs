//! The HUMOS authors' segmentation file: JSON `{part name: [vertex ids]}`
//! with the ten part names of METRICS.md 1 (`head`, `rightBicep`, ...).

use std::path::Path;

use humos_core::mesh::Face;
use humos_core::{Part, Segmentation};

use crate::error::{LoadError, LoadErrorKind};

/// Reads a part vertex-id JSON file and builds the segmentation of the mesh
/// with `faces` and `vertex_count` vertices.
///
/// # Errors
/// Unreadable or invalid JSON, an unknown part name, a non-integer id, or an
/// id out of range; the error names the file.
pub fn load(path: &Path, faces: &[Face], vertex_count: usize) -> Result<Segmentation, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|e| LoadError::new(path, e.into()))?;
    parse(&text, faces, vertex_count).map_err(|kind| LoadError::new(path, kind))
}

/// Parses the JSON text (see [`load`]).
///
/// # Errors
/// As [`load`], without the file name.
pub fn parse(
    text: &str,
    faces: &[Face],
    vertex_count: usize,
) -> Result<Segmentation, LoadErrorKind> {
    let malformed = |detail: String| LoadErrorKind::Malformed {
        format: "segmentation JSON",
        detail,
    };
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| malformed(e.to_string()))?;
    let object = value
        .as_object()
        .ok_or_else(|| malformed("expected an object {part name: [vertex ids]}".into()))?;
    let mut lists = Vec::new();
    for (name, ids) in object {
        let part = Part::from_name(name).ok_or_else(|| {
            let known: Vec<&str> = Part::ALL.iter().map(|p| p.name()).collect();
            malformed(format!(
                "unknown part {name:?}; parts are {}",
                known.join(", ")
            ))
        })?;
        let ids = ids
            .as_array()
            .ok_or_else(|| malformed(format!("part {name:?}: expected a list of vertex ids")))?
            .iter()
            .map(|id| {
                id.as_u64()
                    .and_then(|v| u32::try_from(v).ok())
                    .ok_or_else(|| malformed(format!("part {name:?}: {id} is not a vertex id")))
            })
            .collect::<Result<Vec<u32>, _>>()?;
        lists.push((part, ids));
    }
    Ok(Segmentation::from_part_vertices(
        &lists,
        faces,
        vertex_count,
    )?)
}
