//! glTF 2.0 skinned, animated meshes (`.gltf` with embedded or external
//! buffers, `.glb`) as motions (FORMATS.md, glTF).
//!
//! 1. **The animation.** `--animation NAME|INDEX` picks one (default: the
//!    first). Every channel (translation, rotation, scale, morph weights;
//!    STEP, LINEAR with quaternion slerp, CUBICSPLINE: [`sampling`]) is
//!    sampled at `t_i = t_start + i / fps`, `i = 0..=floor(duration * fps)`
//!    ([`FRAME_TOLERANCE`] of slack for f32 key times), over the animation's time range (the earliest to
//!    the latest keyframe of all its channels): a duration of a whole number
//!    of frames gives `duration * fps + 1` frames. glTF animations are
//!    continuous, so the rate is chosen: the evaluation rate when the
//!    protocol has one (20 fps for `humos`), else `--input-fps`, else 30 fps
//!    (said in the notes).
//! 2. **The scene graph.** Each node's local transform (its matrix, or its
//!    translation, rotation and scale with the animated ones in place) is
//!    composed from the root down; every node of the default scene counts,
//!    so a `Z_UP` root that rotates its children is honoured like any node.
//! 3. **Skinning** (glTF spec): joint matrix = global(joint node) x inverse
//!    bind matrix, vertex = sum_k w_k joint_k (position + morph deltas), over
//!    every JOINTS_n/WEIGHTS_n set; the skinned mesh node's own transform is
//!    ignored, as the spec says. Weights are normalised to sum 1 (said, with
//!    the count, when a file's do not). Meshes without a skin move rigidly
//!    with their node. All triangle primitives of all mesh nodes become one
//!    vertex sequence with merged faces.
//! 4. **Axes and units.** glTF is y up and in metres: the world positions
//!    are rotated into z up, (x, y, z) -> (x, -z, y), after the scene graph.
//!    RiggedFigure and CesiumMan are authored z up under a `Z_UP` root whose
//!    matrix turns them into glTF's y up; composing it and then rotating to
//!    z up gives back the authored frame: the figures stand upright on z,
//!    feet at z = 0. The coordinates are kept as the file has them (not
//!    grounded); the notes give the lowest point.
//! 5. **Joints and parts.** The joints are the skins' joints with their node
//!    names (unnamed nodes: `node<i>`), at their world translations. The
//!    segmentation comes from the skinning weights and the bone names
//!    ([`humos_core::segmentation::part_for_joint_name`]; `--joint-map`
//!    overrides). When bones that dominate faces map to no part, they are
//!    listed in a warning and the body is weighed as the uniform solid its
//!    closed mesh encloses ([`humos_core::solid`]) rather than with invented
//!    parts; so is a mesh with no skin.
//! 6. **No animation** (or one without duration): the file's rest pose,
//!    three identical frames (the evaluator needs three), said in the notes.

pub mod sampling;

use std::collections::HashMap;
use std::path::Path;

use glam::{DMat4, DQuat, DVec3};
use gltf::animation::util::ReadOutputs;
use humos_core::mesh::Face;
use humos_core::segmentation::SegmentationError;
use humos_core::{FootPoints, Joints, Motion, Part, Segmentation};
use rayon::prelude::*;

use crate::error::{LoadError, LoadErrorKind};
use crate::{LoadOptions, LoadedMotion, UpAxis};
use sampling::{Interpolation, Sampler};

/// The sampling rate (frames per second) when neither the protocol nor
/// `--input-fps` gives one (module docs, step 1).
pub const DEFAULT_FPS: f64 = 30.0;

/// Frames of a static pose (a file with no animation).
pub const STATIC_FRAMES: usize = 3;

/// Slack (in frames) when counting the frames of an animation: keyframe
/// times are f32, so a 0.708333 s clip stored as 0.70833331 s still counts
/// as 17 whole frames at 24 fps (18 samples).
pub const FRAME_TOLERANCE: f64 = 1e-4;

const FORMAT: &str = "glTF";

fn malformed(detail: impl Into<String>) -> LoadErrorKind {
    LoadErrorKind::Malformed {
        format: FORMAT,
        detail: detail.into(),
    }
}

fn bad(field: impl Into<String>, problem: impl Into<String>) -> LoadErrorKind {
    LoadErrorKind::BadField {
        field: field.into(),
        problem: problem.into(),
    }
}

/// A glTF document with its buffers resolved (embedded data URIs, external
/// files beside it, or a GLB's BIN chunk).
pub struct GltfFile {
    /// The parsed, validated document.
    pub document: gltf::Document,
    /// One byte buffer per `buffers` entry, at least as long as declared.
    pub buffers: Vec<Vec<u8>>,
}

impl GltfFile {
    /// The buffer lookup the `gltf` crate's readers take.
    pub fn buffer(&self, buffer: gltf::Buffer<'_>) -> Option<&[u8]> {
        self.buffers.get(buffer.index()).map(Vec::as_slice)
    }
}

/// Reads and validates a `.gltf` or `.glb` file and resolves its buffers.
///
/// # Errors
/// An unreadable file, malformed JSON or GLB container, a truncated or
/// missing buffer; the error names the file.
pub fn open(path: &Path) -> Result<GltfFile, LoadError> {
    open_kind(path).map_err(|kind| LoadError::new(path, kind))
}

/// [`open`] without the file name in the error (for callers that add it).
pub(crate) fn open_kind(path: &Path) -> Result<GltfFile, LoadErrorKind> {
    let bytes = std::fs::read(path)?;
    let gltf = gltf::Gltf::from_slice(&bytes).map_err(|e| match e {
        gltf::Error::Binary(e) => malformed(format!("GLB container: {e} (truncated file?)")),
        gltf::Error::Deserialize(e) => malformed(format!("JSON: {e}")),
        gltf::Error::Validation(errors) => malformed(format!(
            "invalid document: {}",
            errors
                .iter()
                .take(5)
                .map(|(p, e)| format!("{p}: {e}"))
                .collect::<Vec<_>>()
                .join("; ")
        )),
        other => malformed(other.to_string()),
    })?;
    let mut blob = gltf.blob;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut buffers = Vec::new();
    for buffer in gltf.document.buffers() {
        let field = format!("buffers[{}]", buffer.index());
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| bad(&field, "refers to the GLB BIN chunk, which is missing"))?,
            gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let (_, payload) = rest.split_once(";base64,").ok_or_else(|| {
                        bad(
                            &field,
                            "data URI is not base64 (expected data:...;base64,...)",
                        )
                    })?;
                    decode_base64(payload)
                        .ok_or_else(|| bad(&field, "data URI holds invalid base64"))?
                } else {
                    let file = base.join(uri.replace("%20", " "));
                    std::fs::read(&file).map_err(|e| {
                        bad(
                            &field,
                            format!("cannot read its file {}: {e}", file.display()),
                        )
                    })?
                }
            }
        };
        if data.len() < buffer.length() {
            return Err(bad(
                &field,
                format!(
                    "holds {} bytes, the document declares {} (truncated?)",
                    data.len(),
                    buffer.length()
                ),
            ));
        }
        buffers.push(data);
    }
    Ok(GltfFile {
        document: gltf.document,
        buffers,
    })
}

/// Standard base64 (RFC 4648, padding optional, whitespace ignored).
fn decode_base64(text: &str) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0u32);
    for c in text.bytes() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' | b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => return None,
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

/// A node's local transform as the file gives it.
#[derive(Debug, Clone, Copy)]
enum Local {
    Matrix(DMat4),
    Trs {
        translation: DVec3,
        rotation: DQuat,
        scale: DVec3,
    },
}

impl Local {
    fn matrix(self) -> DMat4 {
        match self {
            Local::Matrix(m) => m,
            Local::Trs {
                translation,
                rotation,
                scale,
            } => DMat4::from_scale_rotation_translation(scale, rotation.normalize(), translation),
        }
    }
}

/// The node hierarchy: local transforms and the order to compose them in.
struct Graph {
    rest: Vec<Local>,
    parent: Vec<Option<usize>>,
    /// Parents before children.
    order: Vec<usize>,
    /// Rest morph weights per node (node, else its mesh's), if any.
    rest_weights: Vec<Vec<f64>>,
}

impl Graph {
    fn new(document: &gltf::Document) -> Result<Self, LoadErrorKind> {
        let count = document.nodes().len();
        let mut parent = vec![None; count];
        let mut rest = Vec::with_capacity(count);
        let mut rest_weights = Vec::with_capacity(count);
        for node in document.nodes() {
            for child in node.children() {
                if parent[child.index()].replace(node.index()).is_some() {
                    return Err(bad(
                        format!("nodes[{}]", child.index()),
                        "has two parents (the node hierarchy must be a forest)",
                    ));
                }
            }
            rest.push(match node.transform() {
                gltf::scene::Transform::Matrix { matrix } => {
                    Local::Matrix(DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from))))
                }
                gltf::scene::Transform::Decomposed {
                    translation,
                    rotation,
                    scale,
                } => Local::Trs {
                    translation: DVec3::from_array(translation.map(f64::from)),
                    rotation: DQuat::from_array(rotation.map(f64::from)),
                    scale: DVec3::from_array(scale.map(f64::from)),
                },
            });
            let weights = node
                .weights()
                .or_else(|| node.mesh().and_then(|m| m.weights()))
                .unwrap_or(&[]);
            rest_weights.push(weights.iter().map(|&w| f64::from(w)).collect());
        }
        let mut order = Vec::with_capacity(count);
        let mut stack: Vec<usize> = (0..count).filter(|&n| parent[n].is_none()).rev().collect();
        while let Some(n) = stack.pop() {
            order.push(n);
            if let Some(node) = document.nodes().nth(n) {
                stack.extend(node.children().map(|c| c.index()));
            }
        }
        if order.len() != count {
            return Err(bad("nodes", "the node hierarchy has a cycle"));
        }
        Ok(Self {
            rest,
            parent,
            order,
            rest_weights,
        })
    }

    /// Global transforms of every node (glTF world, y up) for one set of
    /// local transforms.
    fn globals(&self, local: &[Local]) -> Vec<DMat4> {
        let mut global = vec![DMat4::IDENTITY; local.len()];
        for &n in &self.order {
            let m = local[n].matrix();
            global[n] = match self.parent[n] {
                Some(p) => global[p] * m,
                None => m,
            };
        }
        global
    }
}

/// One animation channel, ready to sample.
struct Channel {
    node: usize,
    property: gltf::animation::Property,
    sampler: Sampler,
}

/// The chosen animation's channels and time range (seconds).
struct Clip {
    name: String,
    channels: Vec<Channel>,
    start_s: f64,
    end_s: f64,
}

fn pick_animation<'a>(
    document: &'a gltf::Document,
    wanted: Option<&str>,
) -> Result<Option<gltf::Animation<'a>>, LoadErrorKind> {
    let Some(wanted) = wanted else {
        return Ok(document.animations().next());
    };
    let by_name = document.animations().find(|a| a.name() == Some(wanted));
    let by_index = wanted
        .parse::<usize>()
        .ok()
        .and_then(|i| document.animations().nth(i));
    by_name.or(by_index).map(Some).ok_or_else(|| {
        let names: Vec<String> = document
            .animations()
            .map(|a| match a.name() {
                Some(n) => format!("{} ({n:?})", a.index()),
                None => a.index().to_string(),
            })
            .collect();
        bad(
            "--animation",
            format!(
                "no animation {wanted:?}; the file has {}",
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ),
        )
    })
}

fn read_clip(file: &GltfFile, animation: gltf::Animation<'_>) -> Result<Clip, LoadErrorKind> {
    let mut channels = Vec::new();
    let (mut start_s, mut end_s) = (f64::INFINITY, f64::NEG_INFINITY);
    for channel in animation.channels() {
        let field = format!(
            "animations[{}].channels[{}]",
            animation.index(),
            channel.index()
        );
        let reader = channel.reader(|b| file.buffer(b));
        let times: Vec<f64> = reader
            .read_inputs()
            .ok_or_else(|| bad(&field, "its sampler input cannot be read"))?
            .map(f64::from)
            .collect();
        if times.is_empty() || times.iter().any(|t| !t.is_finite()) {
            return Err(bad(&field, "sampler input is empty or not finite"));
        }
        if times.windows(2).any(|w| w[1] < w[0]) {
            return Err(bad(&field, "sampler input times decrease"));
        }
        let outputs = reader
            .read_outputs()
            .ok_or_else(|| bad(&field, "its sampler output cannot be read"))?;
        let property = channel.target().property();
        let (values, width, rotation): (Vec<f64>, usize, bool) = match outputs {
            ReadOutputs::Translations(it) => (it.flatten().map(f64::from).collect(), 3, false),
            ReadOutputs::Scales(it) => (it.flatten().map(f64::from).collect(), 3, false),
            ReadOutputs::Rotations(r) => (r.into_f32().flatten().map(f64::from).collect(), 4, true),
            ReadOutputs::MorphTargetWeights(w) => {
                let v: Vec<f64> = w.into_f32().map(f64::from).collect();
                (v, 0, false)
            }
        };
        let interpolation = match channel.sampler().interpolation() {
            gltf::animation::Interpolation::Linear => Interpolation::Linear,
            gltf::animation::Interpolation::Step => Interpolation::Step,
            gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
        };
        let per_key = if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        } * times.len();
        let width = if width == 0 {
            values.len() / per_key
        } else {
            width
        };
        if width == 0 || values.len() != per_key * width {
            return Err(bad(
                &field,
                format!(
                    "sampler output has {} values for {} keyframes ({interpolation:?})",
                    values.len(),
                    times.len()
                ),
            ));
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(bad(&field, "sampler output is not finite"));
        }
        start_s = start_s.min(times[0]);
        end_s = end_s.max(times[times.len() - 1]);
        channels.push(Channel {
            node: channel.target().node().index(),
            property,
            sampler: Sampler {
                times,
                values,
                width,
                interpolation,
                rotation,
            },
        });
    }
    Ok(Clip {
        name: animation
            .name()
            .map_or_else(|| format!("#{}", animation.index()), |n| format!("{n:?}")),
        channels,
        start_s,
        end_s,
    })
}

/// Where a vertex's skinning matrix comes from: a node and the matrix that
/// takes the mesh into that node's bind frame.
#[derive(Debug, Clone)]
struct Slot {
    node: usize,
    inverse_bind: DMat4,
    name: String,
    /// A skin joint (false: the node of an unskinned mesh, moved rigidly).
    joint: bool,
}

/// One primitive's share of the merged mesh.
struct Piece {
    /// The mesh node (its morph weights).
    node: usize,
    /// First vertex in the merged mesh.
    first: usize,
    /// Per-target position deltas, flat (V_piece, 3).
    targets: Vec<Vec<f32>>,
}

/// Every triangle primitive of every mesh node, merged.
struct Body {
    /// Mesh-space positions, flat (V, 3).
    positions: Vec<f32>,
    faces: Vec<Face>,
    /// Influences of vertex v: `influences[offsets[v]..offsets[v + 1]]`.
    influences: Vec<(u32, f32)>,
    offsets: Vec<usize>,
    slots: Vec<Slot>,
    pieces: Vec<Piece>,
    skinned: bool,
}

fn node_name(node: &gltf::Node<'_>) -> String {
    node.name()
        .filter(|n| !n.is_empty())
        .map_or_else(|| format!("node{}", node.index()), str::to_string)
}

fn scene_nodes(document: &gltf::Document) -> Vec<usize> {
    let roots: Vec<gltf::Node<'_>> = match document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        Some(scene) => scene.nodes().collect(),
        None => return (0..document.nodes().len()).collect(),
    };
    let mut out = Vec::new();
    let mut stack = roots;
    let mut seen = vec![false; document.nodes().len()];
    while let Some(n) = stack.pop() {
        if std::mem::replace(&mut seen[n.index()], true) {
            continue;
        }
        out.push(n.index());
        stack.extend(n.children());
    }
    out.sort_unstable();
    out
}

fn read_body(file: &GltfFile, warnings: &mut Vec<String>) -> Result<Body, LoadErrorKind> {
    let document = &file.document;
    let mut body = Body {
        positions: Vec::new(),
        faces: Vec::new(),
        influences: Vec::new(),
        offsets: vec![0],
        slots: Vec::new(),
        pieces: Vec::new(),
        skinned: false,
    };
    let mut slot_of: HashMap<(Option<usize>, usize), u32> = HashMap::new();
    let (mut renormalised, mut unweighted) = (0usize, 0usize);
    for n in scene_nodes(document) {
        let Some(node) = document.nodes().nth(n) else {
            continue;
        };
        let Some(mesh) = node.mesh() else { continue };
        let skin = node.skin();
        // Skin joints: one slot per (skin, joint), with its inverse bind matrix.
        let mut joint_slots: Vec<u32> = Vec::new();
        if let Some(skin) = &skin {
            body.skinned = true;
            let field = format!("skins[{}]", skin.index());
            let inverse: Vec<DMat4> =
                match skin.reader(|b| file.buffer(b)).read_inverse_bind_matrices() {
                    Some(it) => it
                        .map(|m| DMat4::from_cols_array_2d(&m.map(|c| c.map(f64::from))))
                        .collect(),
                    None if skin.inverse_bind_matrices().is_some() => {
                        return Err(bad(&field, "inverseBindMatrices cannot be read"));
                    }
                    None => vec![DMat4::IDENTITY; skin.joints().len()],
                };
            if inverse.len() < skin.joints().len() {
                return Err(bad(
                    &field,
                    format!(
                        "{} inverse bind matrices for {} joints",
                        inverse.len(),
                        skin.joints().len()
                    ),
                ));
            }
            for (j, joint) in skin.joints().enumerate() {
                let next = body.slots.len() as u32;
                let slot = *slot_of.entry((Some(skin.index()), j)).or_insert(next);
                if slot == next {
                    body.slots.push(Slot {
                        node: joint.index(),
                        inverse_bind: inverse[j],
                        name: node_name(&joint),
                        joint: true,
                    });
                }
                joint_slots.push(slot);
            }
        }
        // The mesh node itself, for unskinned meshes and unweighted vertices.
        let rigid_slot = {
            let next = body.slots.len() as u32;
            let slot = *slot_of.entry((None, n)).or_insert(next);
            if slot == next {
                body.slots.push(Slot {
                    node: n,
                    inverse_bind: DMat4::IDENTITY,
                    name: node_name(&node),
                    joint: false,
                });
            }
            slot
        };
        for primitive in mesh.primitives() {
            let field = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
            if primitive.mode() != gltf::mesh::Mode::Triangles {
                warnings.push(format!(
                    "{field}: mode {:?} skipped (only triangle lists are read)",
                    primitive.mode()
                ));
                continue;
            }
            let reader = primitive.reader(|b| file.buffer(b));
            let positions: Vec<[f32; 3]> = reader
                .read_positions()
                .ok_or_else(|| bad(&field, "has no readable POSITION attribute"))?
                .collect();
            let count = positions.len();
            let first = body.positions.len() / 3;
            let indices: Vec<u32> = match reader.read_indices() {
                Some(i) => i.into_u32().collect(),
                None => (0..count as u32).collect(),
            };
            for (i, tri) in indices.chunks_exact(3).enumerate() {
                let mut face = [0u32; 3];
                for (slot, &v) in face.iter_mut().zip(tri) {
                    if v as usize >= count {
                        return Err(bad(
                            &field,
                            format!("triangle {i} uses vertex {v}, but there are {count}"),
                        ));
                    }
                    *slot = (first + v as usize) as u32;
                }
                body.faces.push(face);
            }
            // Influences over every JOINTS_n / WEIGHTS_n set.
            let mut per_vertex: Vec<Vec<(u32, f32)>> = vec![Vec::new(); count];
            if skin.is_some() {
                let mut set = 0;
                while let (Some(joints), Some(weights)) =
                    (reader.read_joints(set), reader.read_weights(set))
                {
                    for (v, (j, w)) in joints
                        .into_u16()
                        .zip(weights.into_f32())
                        .take(count)
                        .enumerate()
                    {
                        for (&j, &w) in j.iter().zip(&w) {
                            if w == 0.0 {
                                continue;
                            }
                            let slot = joint_slots.get(usize::from(j)).ok_or_else(|| {
                                bad(
                                    &field,
                                    format!(
                                        "JOINTS_{set} of vertex {v} names joint {j}, but the skin has {}",
                                        joint_slots.len()
                                    ),
                                )
                            })?;
                            if !(w.is_finite() && w > 0.0) {
                                return Err(bad(
                                    &field,
                                    format!("WEIGHTS_{set} of vertex {v} is {w}"),
                                ));
                            }
                            per_vertex[v].push((*slot, w));
                        }
                    }
                    set += 1;
                }
            }
            for influences in &mut per_vertex {
                let sum: f32 = influences.iter().map(|i| i.1).sum();
                if influences.is_empty() || sum <= 0.0 {
                    if skin.is_some() {
                        unweighted += 1;
                    }
                    influences.clear();
                    influences.push((rigid_slot, 1.0));
                } else if (sum - 1.0).abs() > 1e-3 {
                    renormalised += 1;
                    influences.iter_mut().for_each(|i| i.1 /= sum);
                }
            }
            for influences in per_vertex {
                body.influences.extend(influences);
                body.offsets.push(body.influences.len());
            }
            let mut targets = Vec::new();
            for (k, (deltas, _, _)) in reader.read_morph_targets().enumerate() {
                let deltas: Vec<f32> = match deltas {
                    Some(d) => d.flatten().collect(),
                    None => vec![0.0; count * 3],
                };
                if deltas.len() != count * 3 {
                    return Err(bad(
                        &field,
                        format!(
                            "morph target {k} has {} positions, expected {count}",
                            deltas.len() / 3
                        ),
                    ));
                }
                targets.push(deltas);
            }
            body.positions.extend(positions.iter().flatten());
            body.pieces.push(Piece {
                node: n,
                first,
                targets,
            });
        }
    }
    if body.faces.is_empty() {
        return Err(bad(
            "meshes",
            "the scene has no triangle mesh (humos scores a body's surface)",
        ));
    }
    if body.positions.iter().any(|p| !p.is_finite()) {
        return Err(bad("POSITION", "holds values that are not finite"));
    }
    if renormalised > 0 {
        warnings.push(format!(
            "the skinning weights of {renormalised} vertices do not sum to 1; normalised, as viewers do"
        ));
    }
    if unweighted > 0 {
        warnings.push(format!(
            "{unweighted} skinned vertices have no weights; they follow their mesh node rigidly"
        ));
    }
    Ok(body)
}

/// The y-up to z-up rotation, (x, y, z) -> (x, -z, y).
fn z_up() -> DMat4 {
    DMat4::from_cols_array(&[
        1.0, 0.0, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        0.0, -1.0, 0.0, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    ])
}

/// One posed frame: the node-local transforms and morph weights.
struct Pose {
    local: Vec<Local>,
    weights: Vec<Vec<f64>>,
}

impl Pose {
    fn rest(graph: &Graph) -> Self {
        Self {
            local: graph.rest.clone(),
            weights: graph.rest_weights.clone(),
        }
    }

    fn at(graph: &Graph, clip: &Clip, t: f64) -> Self {
        let mut pose = Self::rest(graph);
        for channel in &clip.channels {
            let v = channel.sampler.sample(t);
            let Some(local) = pose.local.get_mut(channel.node) else {
                continue;
            };
            use gltf::animation::Property;
            if let Local::Matrix(_) = local {
                // The spec forbids animating a node with a matrix; start from identity.
                *local = Local::Trs {
                    translation: DVec3::ZERO,
                    rotation: DQuat::IDENTITY,
                    scale: DVec3::ONE,
                };
            }
            if let Local::Trs {
                translation,
                rotation,
                scale,
            } = local
            {
                match channel.property {
                    Property::Translation => *translation = DVec3::new(v[0], v[1], v[2]),
                    Property::Rotation => *rotation = DQuat::from_xyzw(v[0], v[1], v[2], v[3]),
                    Property::Scale => *scale = DVec3::new(v[0], v[1], v[2]),
                    Property::MorphTargetWeights => pose.weights[channel.node] = v,
                }
            }
        }
        pose
    }
}

/// Skins one pose into z-up world positions (flat (V, 3)) and the joints'
/// world translations (z up).
fn skin(body: &Body, graph: &Graph, pose: &Pose) -> (Vec<f32>, Vec<f32>) {
    let global = graph.globals(&pose.local);
    let to_z = z_up();
    let matrices: Vec<DMat4> = body
        .slots
        .iter()
        .map(|s| to_z * global[s.node] * s.inverse_bind)
        .collect();
    let vertex_count = body.positions.len() / 3;
    let mut rest: Vec<DVec3> = body
        .positions
        .chunks_exact(3)
        .map(|p| DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])))
        .collect();
    for piece in &body.pieces {
        let weights = &pose.weights[piece.node];
        for (deltas, &w) in piece.targets.iter().zip(weights) {
            if w == 0.0 {
                continue;
            }
            for (i, d) in deltas.chunks_exact(3).enumerate() {
                rest[piece.first + i] +=
                    w * DVec3::new(f64::from(d[0]), f64::from(d[1]), f64::from(d[2]));
            }
        }
    }
    let mut out = Vec::with_capacity(vertex_count * 3);
    for (v, p) in rest.iter().enumerate() {
        let mut q = DVec3::ZERO;
        for &(slot, w) in &body.influences[body.offsets[v]..body.offsets[v + 1]] {
            q += f64::from(w) * matrices[slot as usize].transform_point3(*p);
        }
        out.extend([q.x as f32, q.y as f32, q.z as f32]);
    }
    let joints = body
        .slots
        .iter()
        .filter(|s| s.joint)
        .flat_map(|s| {
            let p = (to_z * global[s.node]).w_axis;
            [p.x as f32, p.y as f32, p.z as f32]
        })
        .collect();
    (out, joints)
}

/// The rest pose of a file, twice: skinned with the joints at their rest
/// node transforms, and each vertex carried rigidly by its mesh node's
/// global transform (both z up, flat (V, 3), metres). For a file whose rest
/// pose is its bind pose, the two agree: the check that the inverse bind
/// matrices and the skinning are read right.
///
/// # Errors
/// As [`load`].
pub fn rest_pose_check(path: &Path) -> Result<(Vec<f32>, Vec<f32>), LoadError> {
    let at = |kind| LoadError::new(path, kind);
    let file = open(path)?;
    let graph = Graph::new(&file.document).map_err(at)?;
    let mut warnings = Vec::new();
    let body = read_body(&file, &mut warnings).map_err(at)?;
    let pose = Pose::rest(&graph);
    let (skinned, _) = skin(&body, &graph, &pose);
    let global = graph.globals(&pose.local);
    let to_z = z_up();
    let mut rigid = vec![0f32; body.positions.len()];
    for (k, piece) in body.pieces.iter().enumerate() {
        let end = body
            .pieces
            .get(k + 1)
            .map_or(body.positions.len() / 3, |p| p.first);
        let m = to_z * global[piece.node];
        for v in piece.first..end {
            let p = &body.positions[v * 3..v * 3 + 3];
            let q = m.transform_point3(DVec3::new(
                f64::from(p[0]),
                f64::from(p[1]),
                f64::from(p[2]),
            ));
            rigid[v * 3..v * 3 + 3].copy_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
        }
    }
    Ok((skinned, rigid))
}

/// Reads `--joint-map FILE`: JSON `{bone name: part name}`.
fn read_joint_map(file: &Path) -> Result<Vec<(String, Part)>, LoadErrorKind> {
    let other = |kind: LoadErrorKind| LoadErrorKind::OtherFile {
        role: "joint map",
        file: file.to_path_buf(),
        kind: Box::new(kind),
    };
    let text = std::fs::read_to_string(file).map_err(|e| other(e.into()))?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        other(LoadErrorKind::Malformed {
            format: "joint map JSON",
            detail: e.to_string(),
        })
    })?;
    let object = value.as_object().ok_or_else(|| {
        other(LoadErrorKind::Malformed {
            format: "joint map JSON",
            detail: "expected an object {bone name: part name}".into(),
        })
    })?;
    object
        .iter()
        .map(|(bone, part)| {
            let part = part.as_str().and_then(Part::from_name).ok_or_else(|| {
                other(bad(
                    bone.clone(),
                    format!(
                        "is {part}, expected a part name ({})",
                        Part::ALL.map(Part::name).join(", ")
                    ),
                ))
            })?;
            Ok((bone.clone(), part))
        })
        .collect()
}

/// Loads a glTF file's animation as a motion (module docs).
///
/// # Errors
/// An unreadable, malformed or truncated file, a scene without a triangle
/// mesh, an unknown `--animation`, an unreadable `--joint-map`, or data that
/// do not form a valid motion; the error names the file.
pub fn load(path: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadError> {
    read(path, options).map_err(|kind| LoadError::new(path, kind))
}

fn read(path: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadErrorKind> {
    let file = open_kind(path)?;
    let document = &file.document;
    let graph = Graph::new(document)?;
    let mut notes = Vec::new();
    let mut warnings = Vec::new();
    let body = read_body(&file, &mut warnings)?;

    let (fps, fps_source) = match (options.eval_fps, options.input_fps) {
        (Some(f), _) => (f, "the evaluation rate"),
        (None, Some(f)) => (f, "--input-fps"),
        (None, None) => (DEFAULT_FPS, "the default for continuous glTF animations"),
    };
    if !(fps.is_finite() && fps > 0.0) {
        return Err(bad("fps", format!("{fps} is not a positive frame rate")));
    }
    let animation = pick_animation(document, options.animation.as_deref())?;
    let clip = animation.map(|a| read_clip(&file, a)).transpose()?;
    let poses: Vec<Pose> = match &clip {
        Some(clip) if clip.end_s > clip.start_s => {
            let duration = clip.end_s - clip.start_s;
            let count = (duration * fps + FRAME_TOLERANCE).floor() as usize + 1;
            notes.push(format!(
                "glTF animation {} of {} ({} channels, {:.4} s from t = {:.4} s) sampled at {fps} fps \
                 ({fps_source}): {count} frames",
                clip.name,
                document.animations().len(),
                clip.channels.len(),
                duration,
                clip.start_s
            ));
            (0..count)
                .into_par_iter()
                .map(|i| Pose::at(&graph, clip, clip.start_s + i as f64 / fps))
                .collect()
        }
        _ => {
            let why = match &clip {
                Some(c) => format!("its animation {} has no duration", c.name),
                None => "it has no animation".to_string(),
            };
            notes.push(format!(
                "glTF scored as a static pose: {why}; the rest pose repeated for {STATIC_FRAMES} frames at {fps} fps"
            ));
            (0..STATIC_FRAMES).map(|_| Pose::rest(&graph)).collect()
        }
    };
    let frames: Vec<(Vec<f32>, Vec<f32>)> =
        poses.par_iter().map(|p| skin(&body, &graph, p)).collect();
    let count = frames.len();
    let vertex_count = body.positions.len() / 3;
    let mut vertices = Vec::with_capacity(count * vertex_count * 3);
    let mut joint_values = Vec::new();
    for (v, j) in &frames {
        vertices.extend_from_slice(v);
        joint_values.extend_from_slice(j);
    }
    notes.push("glTF y-up world rotated to z-up: (x, y, z) -> (x, -z, y)".into());

    // Size and lowest point (frame 0 and the clip), for the notes.
    let (lo, hi) = bounds(&frames[0].0);
    let height_m = hi.z - lo.z;
    let lowest_per_frame: Vec<f64> = frames.iter().map(|(v, _)| bounds(v).0.z).collect();
    let lowest = lowest_per_frame
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let highest_low = lowest_per_frame
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    notes.push(format!(
        "{vertex_count} vertices, {} faces; frame 0 spans {:.3} x {:.3} x {:.3} m (x, y, z); \
         lowest point z = {lowest:+.4} m over the clip (per-frame lowest {lowest:+.4} .. {highest_low:+.4} m); \
         kept in the file's coordinates, not grounded",
        body.faces.len(),
        hi.x - lo.x,
        hi.y - lo.y,
        height_m
    ));
    if !(0.2..=3.0).contains(&height_m) {
        warnings.push(format!(
            "the body is {height_m:.3} m tall on frame 0: glTF is metres by spec, so this file may be \
             authored in other units (no rescaling is applied)"
        ));
    }

    // Segmentation (module docs, step 5).
    let joint_slots: Vec<&Slot> = body.slots.iter().filter(|s| s.joint).collect();
    let names: Vec<String> = joint_slots.iter().map(|s| s.name.clone()).collect();
    let segmentation = if let Some(file) = &options.segmentation {
        notes.push(format!("segmentation from {}", file.display()));
        crate::segmentation_json::load(file, &body.faces, vertex_count).map_err(|e| {
            LoadErrorKind::OtherFile {
                role: "segmentation",
                file: file.clone(),
                kind: Box::new(e.kind),
            }
        })?
    } else if body.skinned {
        let overrides = match &options.joint_map {
            Some(map) => {
                notes.push(format!("bone names mapped to parts by {}", map.display()));
                read_joint_map(map)?
            }
            None => Vec::new(),
        };
        let slot_names: Vec<String> = body.slots.iter().map(|s| s.name.clone()).collect();
        let mut weights = vec![0f32; vertex_count * slot_names.len()];
        for v in 0..vertex_count {
            for &(slot, w) in &body.influences[body.offsets[v]..body.offsets[v + 1]] {
                weights[v * slot_names.len() + slot as usize] += w;
            }
        }
        match Segmentation::from_skinning_weights(&weights, &slot_names, &body.faces, &overrides) {
            Ok(s) => {
                notes.push(
                    "segmentation derived from the skinning weights and bone names (METRICS.md 1)"
                        .into(),
                );
                s
            }
            Err(SegmentationError::UnmappedJoints { names }) => {
                warnings.push(format!(
                    "bones that map to no body part: {}; weighed as a uniform solid (exact centre of \
                     mass of the closed mesh) instead of by parts; give --joint-map FILE \
                     ({{bone: part}}) to name their parts",
                    names.join(", ")
                ));
                Segmentation::single_solid(&body.faces, vertex_count)?
            }
            Err(e) => return Err(e.into()),
        }
    } else {
        notes.push(
            "no skin: no bones to name parts by; weighed as a uniform solid (exact centre of mass \
             of the closed mesh)"
                .into(),
        );
        Segmentation::single_solid(&body.faces, vertex_count)?
    };

    let mut motion = Motion::new(vertices, count, body.faces.clone(), fps)?;
    if !names.is_empty() {
        let feet = FootPoints::find(Some(&names), names.len());
        motion = motion.with_joints(Joints::new(joint_values, count, Some(names))?)?;
        if let Some(feet) = feet {
            motion = motion.with_foot_points(feet)?;
        }
    }
    motion = motion.with_segmentation(segmentation)?;
    Ok(LoadedMotion {
        motion,
        up: UpAxis::Y,
        source_fps: fps,
        notes,
        warnings,
    })
}

/// Lowest and highest corner of a flat (V, 3) buffer.
fn bounds(flat: &[f32]) -> (DVec3, DVec3) {
    flat.chunks_exact(3).fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| {
            let p = DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
            (lo.min(p), hi.max(p))
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trip() {
        assert_eq!(decode_base64("aGVsbG8=").as_deref(), Some(&b"hello"[..]));
        assert_eq!(decode_base64("aGVsbG8").as_deref(), Some(&b"hello"[..]));
        assert_eq!(
            decode_base64("AAEC/w==").as_deref(),
            Some(&[0u8, 1, 2, 255][..])
        );
        assert!(decode_base64("a*b").is_none());
    }

    #[test]
    fn z_up_matches_the_up_axis_rule() {
        let p = z_up().transform_point3(DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(
            p.to_array(),
            UpAxis::Y.to_z_up([1.0, 2.0, 3.0]).map(f64::from)
        );
    }
}
