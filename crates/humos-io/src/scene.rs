//! Scene meshes for uneven ground (METRICS.md 8): the static triangles of an
//! OBJ or glTF file, in the canonical frame (z up, metres).
//!
//! - **OBJ** (`.obj`, read with `tobj`; materials are not read): every face,
//!   fans of polygons triangulated. OBJ records no up axis; most exporters
//!   (Blender's default among them) write y up, so humos assumes **y up**
//!   like glTF unless told otherwise (`--ground-up z`).
//! - **glTF** (`.gltf` with embedded or external buffers, `.glb`): every
//!   triangle primitive (`TRIANGLES`, `TRIANGLE_STRIP`, `TRIANGLE_FAN`) of
//!   every mesh of the default scene (else the first; else every root node),
//!   under its node's world transform; skins and animations are ignored (the
//!   scene is static). glTF is y up by definition; `--ground-up z` overrides.
//!   A node whose transform mirrors (negative determinant) has its triangles'
//!   winding flipped, so that front faces stay front faces.
//!
//! y up is rotated into z up by +90 degrees about x, (x, y, z) -> (x, -z, y),
//! a rotation, so winding (which side faces up) is kept.

use std::io::BufReader;
use std::path::Path;

use glam::{DMat4, DVec3};
use humos_core::ground::GroundError;

use crate::{LoadError, LoadErrorKind, UpAxis};

/// A scene mesh as loaded.
#[derive(Debug, Clone)]
pub struct LoadedScene {
    /// The triangles, z up, metres, each counter-clockwise seen from its
    /// front side.
    pub triangles: Vec<[DVec3; 3]>,
    /// The up axis the file was read with (y-up files were rotated).
    pub up: UpAxis,
    /// What the loader did (e.g. primitives that are not triangles, skipped).
    pub notes: Vec<String>,
}

/// The file extensions [`load_scene`] reads.
pub const SCENE_EXTENSIONS: &[&str] = &["obj", "gltf", "glb"];

/// Loads the triangles of a scene file, chosen by its extension, with `up`
/// overriding the format's up axis (y for both OBJ and glTF).
///
/// # Errors
/// An unreadable or malformed file, an unknown extension, a file with no
/// triangles ([`GroundError::Empty`]) or with a NaN or infinite vertex; the
/// error names the file.
pub fn load_scene(path: &Path, up: Option<UpAxis>) -> Result<LoadedScene, LoadError> {
    read(path, up).map_err(|kind| LoadError::new(path, kind))
}

fn read(path: &Path, up: Option<UpAxis>) -> Result<LoadedScene, LoadErrorKind> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let up = up.unwrap_or(UpAxis::Y);
    let mut notes = Vec::new();
    let triangles = match extension.as_deref() {
        Some("obj") => read_obj(path)?,
        Some("gltf" | "glb") => read_gltf(path, &mut notes)?,
        _ => {
            return Err(LoadErrorKind::BadField {
                field: "scene".into(),
                problem: format!(
                    "unknown scene file type {:?}; humos reads scenes from: {}",
                    extension.unwrap_or_default(),
                    SCENE_EXTENSIONS.join(", ")
                ),
            });
        }
    };
    if triangles.is_empty() {
        return Err(GroundError::Empty.into());
    }
    let to_z_up = |p: DVec3| match up {
        UpAxis::Z => p,
        UpAxis::Y => DVec3::new(p.x, -p.z, p.y),
    };
    let triangles: Vec<[DVec3; 3]> = triangles.into_iter().map(|t| t.map(to_z_up)).collect();
    if let Some(i) = triangles
        .iter()
        .position(|t| !t.iter().all(|c| c.is_finite()))
    {
        return Err(GroundError::NotFinite { triangle: i }.into());
    }
    if up == UpAxis::Y {
        notes.push("scene read as y up and rotated to z up, (x, y, z) -> (x, -z, y)".into());
    }
    Ok(LoadedScene {
        triangles,
        up,
        notes,
    })
}

/// Every triangle of an OBJ file (positions as written).
fn read_obj(path: &Path) -> Result<Vec<[DVec3; 3]>, LoadErrorKind> {
    let file = std::fs::File::open(path)?;
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..tobj::LoadOptions::default()
    };
    // Materials are irrelevant to the ground: never open .mtl files.
    let (models, _) = tobj::load_obj_buf(&mut BufReader::new(file), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| LoadErrorKind::Malformed {
        format: "OBJ",
        detail: e.to_string(),
    })?;
    let mut triangles = Vec::new();
    for model in &models {
        let mesh = &model.mesh;
        let vertex = |i: u32| -> Result<DVec3, LoadErrorKind> {
            let i = i as usize;
            mesh.positions
                .get(3 * i..3 * i + 3)
                .map(|p| DVec3::new(p[0], p[1], p[2]))
                .ok_or_else(|| LoadErrorKind::BadField {
                    field: format!("object {:?}", model.name),
                    problem: format!(
                        "face refers to vertex {} of {}",
                        i + 1,
                        mesh.positions.len() / 3
                    ),
                })
        };
        for face in mesh.indices.chunks_exact(3) {
            triangles.push([vertex(face[0])?, vertex(face[1])?, vertex(face[2])?]);
        }
    }
    Ok(triangles)
}

/// Every triangle of a glTF file's scene, under its node's world transform
/// (positions as the file's frame has them, y up).
fn read_gltf(path: &Path, notes: &mut Vec<String>) -> Result<Vec<[DVec3; 3]>, LoadErrorKind> {
    // The same document and buffer reading as glTF motions (embedded,
    // external and GLB buffers, with the same errors).
    let crate::gltf_motion::GltfFile { document, buffers } = crate::gltf_motion::open_kind(path)?;
    let document = &document;
    let roots: Vec<gltf::Node<'_>> = match document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut is_child = vec![false; document.nodes().len()];
            for node in document.nodes() {
                for child in node.children() {
                    is_child[child.index()] = true;
                }
            }
            document.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    };
    let mut triangles = Vec::new();
    let mut skipped = 0usize;
    // Depth-first with each node's world transform; a node reached twice
    // (a malformed graph with a cycle) is not walked again.
    let mut seen = vec![false; document.nodes().len()];
    let mut stack: Vec<(gltf::Node<'_>, DMat4)> =
        roots.into_iter().map(|n| (n, DMat4::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut seen[node.index()], true) {
            continue;
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let world = parent * local;
        if let Some(mesh) = node.mesh() {
            let mirror = world.determinant() < 0.0;
            for primitive in mesh.primitives() {
                let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
                let Some(positions) = reader.read_positions() else {
                    skipped += 1;
                    continue;
                };
                let positions: Vec<DVec3> = positions
                    .map(|p| world.transform_point3(DVec3::from_array(p.map(f64::from))))
                    .collect();
                let indices: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..positions.len() as u32).collect(),
                };
                let corner = |i: u32| -> Result<DVec3, LoadErrorKind> {
                    positions
                        .get(i as usize)
                        .copied()
                        .ok_or_else(|| LoadErrorKind::BadField {
                            field: format!(
                                "meshes[{}].primitives[{}]",
                                mesh.index(),
                                primitive.index()
                            ),
                            problem: format!("index {i} past its {} positions", positions.len()),
                        })
                };
                let mut push = |a: u32, b: u32, c: u32| -> Result<(), LoadErrorKind> {
                    let (a, b, c) = (corner(a)?, corner(b)?, corner(c)?);
                    triangles.push(if mirror { [a, c, b] } else { [a, b, c] });
                    Ok(())
                };
                use gltf::mesh::Mode;
                match primitive.mode() {
                    Mode::Triangles => {
                        for t in indices.chunks_exact(3) {
                            push(t[0], t[1], t[2])?;
                        }
                    }
                    Mode::TriangleStrip => {
                        for k in 2..indices.len() {
                            let (a, b, c) = (indices[k - 2], indices[k - 1], indices[k]);
                            if k % 2 == 0 {
                                push(a, b, c)?
                            } else {
                                push(b, a, c)?
                            }
                        }
                    }
                    Mode::TriangleFan => {
                        for k in 2..indices.len() {
                            push(indices[0], indices[k - 1], indices[k])?;
                        }
                    }
                    _ => skipped += 1,
                }
            }
        }
        stack.extend(node.children().map(|c| (c, world)));
    }
    if skipped > 0 {
        notes.push(format!(
            "{skipped} scene primitive(s) without triangles (points, lines, or no positions) skipped"
        ));
    }
    Ok(triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_obj_quad_is_two_triangles_rotated_to_z_up() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("floor.obj");
        // A 2 m square at y = 0.5 (y up), facing +y.
        std::fs::write(
            &path,
            "v -1 0.5 1\nv 1 0.5 1\nv 1 0.5 -1\nv -1 0.5 -1\nf 1 2 3 4\n",
        )
        .expect("write");
        let scene = load_scene(&path, None).expect("loads");
        assert_eq!(scene.triangles.len(), 2);
        for t in &scene.triangles {
            assert!(t.iter().all(|c| c.z == 0.5));
            // Facing up after the rotation: counter-clockwise from above.
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            assert!(n.z > 0.0);
        }
        let z_up = load_scene(&path, Some(UpAxis::Z)).expect("loads");
        assert!(z_up.triangles[0].iter().all(|c| c.y == 0.5));
    }

    #[test]
    fn a_scene_without_triangles_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("points.obj");
        std::fs::write(&path, "v 0 0 0\nv 1 0 0\n").expect("write");
        let err = load_scene(&path, None).expect_err("no triangles");
        let text = err.to_string();
        assert!(
            text.contains("points.obj") && text.contains("no triangles"),
            "{text}"
        );
    }
}
