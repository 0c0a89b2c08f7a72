//! Baking the default-body asset from the MakeHuman / MPFB2 source folder
//! (`../shared/data/anny/`: `base.obj`, `basemesh_vertex_groups.json`,
//! `rig.cmu_mb.json`, `weights.cmu_mb.json`, `t-pose.cmu_mb.json`,
//! `macro.json`, `targets/{universal,height,ethnic}/*.target.gz`).
//!
//! What the bake does, in order:
//! - keeps the `body` group of `base.obj` (the skin; helper and joint-cube
//!   groups are dropped), renumbers its vertices in ascending source order,
//!   and splits each quad `(a, b, c, d)` into `(a, b, c)`, `(a, c, d)`
//!   (the OBJ winding is kept: outward, checked by a positive signed volume);
//! - converts positions from decimetres, y up, to metres, z up:
//!   `(x, y, z) -> 0.1 (x, -z, y)`;
//! - turns every bone end of the rig into a *joint anchor*: the mean of its
//!   joint cube's vertices (`strategy: CUBE`, the cube's vertex range from
//!   `basemesh_vertex_groups.json`) or of its listed vertices (`MEAN`);
//! - keeps the skinning weights of body vertices (renumbered), the rig's
//!   parents and rolls, and the T-pose's per-bone Euler angles;
//! - stores each non-empty macro target sparsely, as the offsets of the body
//!   vertices and anchors it moves, axis-converted and quantised to int16 in
//!   units of 0.1 mm. The source offsets have three decimals in decimetres,
//!   so vertex offsets are exact; anchor offsets (means of 8) round by at
//!   most 0.05 mm;
//! - checks that `macro.json`'s ranges are those the blend hard-codes
//!   ([`humos_core::body::makehuman`]).
//!
//! The output is a deflate-compressed npz with fixed zip timestamps, so the
//! same source gives the same bytes.

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Cursor, Write};

use crate::npz_write::NpzOut;
use std::path::{Path, PathBuf};

use humos_core::body::makehuman::{
    GENDER_PARTS, HEIGHT_PARTS, LEVEL_PARTS, MacroPart, MacroTargetKind,
};
use serde_json::Value;

/// The quantum of the stored target offsets (metres): 0.1 mm.
pub const DELTA_UNIT_M: f64 = 1e-4;

/// Why a bake failed: the file and what is wrong with it.
#[derive(Debug, thiserror::Error)]
#[error("{}: {problem}", path.display())]
pub struct BakeError {
    /// The source file (or output file).
    pub path: PathBuf,
    /// What is wrong.
    pub problem: String,
}

fn err(path: &Path, problem: impl ToString) -> BakeError {
    BakeError {
        path: path.to_path_buf(),
        problem: problem.to_string(),
    }
}

/// MakeHuman y-up decimetres to canonical z-up metres.
fn to_z_up_m([x, y, z]: [f64; 3]) -> [f64; 3] {
    [0.1 * x, -0.1 * z, 0.1 * y]
}

struct Obj {
    /// All source vertices, decimetres, y up.
    positions: Vec<[f64; 3]>,
    /// Polygons of the `body` group (0-based source indices).
    body: Vec<Vec<usize>>,
}

fn read_obj(path: &Path) -> Result<Obj, BakeError> {
    let file = std::fs::File::open(path).map_err(|e| err(path, e))?;
    let mut positions = Vec::new();
    let mut body = Vec::new();
    let mut group = String::new();
    for (n, line) in BufReader::new(file).lines().enumerate() {
        let line = line.map_err(|e| err(path, e))?;
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let mut p = [0.0; 3];
                for slot in &mut p {
                    *slot = it
                        .next()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| err(path, format!("line {}: bad vertex", n + 1)))?;
                }
                positions.push(p);
            }
            Some("g") => group = it.next().unwrap_or_default().to_string(),
            Some("f") if group == "body" => {
                let face = it
                    .map(|t| {
                        t.split('/')
                            .next()
                            .and_then(|i| i.parse::<usize>().ok())
                            .filter(|&i| i >= 1)
                            .map(|i| i - 1)
                    })
                    .collect::<Option<Vec<_>>>()
                    .filter(|f| f.len() >= 3)
                    .ok_or_else(|| err(path, format!("line {}: bad face", n + 1)))?;
                body.push(face);
            }
            _ => {}
        }
    }
    if body.is_empty() {
        return Err(err(path, "no faces in group `body`"));
    }
    if let Some(&i) = body.iter().flatten().find(|&&i| i >= positions.len()) {
        return Err(err(
            path,
            format!("face uses vertex {} of {}", i + 1, positions.len()),
        ));
    }
    Ok(Obj { positions, body })
}

fn read_json(path: &Path) -> Result<Value, BakeError> {
    let text = std::fs::read_to_string(path).map_err(|e| err(path, e))?;
    serde_json::from_str(&text).map_err(|e| err(path, e))
}

fn number(v: &Value, path: &Path, what: &str) -> Result<f64, BakeError> {
    v.as_f64()
        .ok_or_else(|| err(path, format!("{what}: expected a number")))
}

/// Vertex ids of a named group of `basemesh_vertex_groups.json`
/// (inclusive `[first, last]` ranges).
fn group_vertices(groups: &Value, name: &str, path: &Path) -> Result<Vec<usize>, BakeError> {
    let ranges = groups
        .get(name)
        .and_then(Value::as_array)
        .ok_or_else(|| err(path, format!("no vertex group {name:?}")))?;
    let mut out = Vec::new();
    for r in ranges {
        let pair = r.as_array().filter(|a| a.len() == 2);
        let (Some(a), Some(b)) = (
            pair.and_then(|a| a[0].as_u64()),
            pair.and_then(|a| a[1].as_u64()),
        ) else {
            return Err(err(
                path,
                format!("group {name:?}: expected [first, last] ranges"),
            ));
        };
        out.extend(a as usize..=b as usize);
    }
    Ok(out)
}

/// Checks one macro variable of `macro.json` against the blend's constants.
fn check_macro<C: Copy + PartialEq>(
    macros: &Value,
    variable: &str,
    expected: &[MacroPart<C>],
    class_name: impl Fn(Option<C>) -> &'static str,
    path: &Path,
) -> Result<(), BakeError> {
    let parts = macros
        .pointer(&format!("/macrotargets/{variable}/parts"))
        .and_then(Value::as_array)
        .ok_or_else(|| err(path, format!("no macrotargets.{variable}.parts")))?;
    let matches = parts.len() == expected.len()
        && parts.iter().zip(expected).all(|(p, e)| {
            p["lowest"].as_f64() == Some(e.lowest)
                && p["highest"].as_f64() == Some(e.highest)
                && p["low"].as_str() == Some(class_name(e.low))
                && p["high"].as_str() == Some(class_name(e.high))
        });
    if matches {
        Ok(())
    } else {
        Err(err(
            path,
            format!(
                "macrotargets.{variable} differs from the ranges humos_core::body::makehuman \
                 implements; update the blend"
            ),
        ))
    }
}

/// One target file: `index dx dy dz` lines (decimetres, y up).
fn read_target(path: &Path) -> Result<Vec<(usize, [f64; 3])>, BakeError> {
    let file = std::fs::File::open(path).map_err(|e| err(path, e))?;
    let reader = BufReader::new(flate2::read::GzDecoder::new(file));
    let mut out = Vec::new();
    for (n, line) in reader.lines().enumerate() {
        let line = line.map_err(|e| err(path, e))?;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        let parsed = (f.len() == 4)
            .then(|| {
                Some((
                    f[0].parse::<usize>().ok()?,
                    [f[1].parse().ok()?, f[2].parse().ok()?, f[3].parse().ok()?],
                ))
            })
            .flatten();
        out.push(
            parsed.ok_or_else(|| err(path, format!("line {}: expected `i dx dy dz`", n + 1)))?,
        );
    }
    Ok(out)
}

/// Quantises a metre value to the stored unit, refusing values that do not
/// fit int16.
fn quantise(x_m: f64, path: &Path) -> Result<i16, BakeError> {
    let q = (x_m / DELTA_UNIT_M).round();
    if q.abs() > f64::from(i16::MAX) {
        return Err(err(
            path,
            format!("offset {x_m} m does not fit the int16 store"),
        ));
    }
    Ok(q as i16)
}

/// Bakes the asset from `source` (the anny folder) and returns the npz bytes.
///
/// # Errors
/// A missing or malformed source file, names the bake does not know, or
/// `macro.json` ranges that differ from the implemented blend.
pub fn bake(source: &Path) -> Result<Vec<u8>, BakeError> {
    let obj_path = source.join("base.obj");
    let obj = read_obj(&obj_path)?;

    // Body vertices in ascending source order.
    let mut used: Vec<usize> = obj.body.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    let mut new_index = vec![u32::MAX; obj.positions.len()];
    for (n, &old) in used.iter().enumerate() {
        new_index[old] = n as u32;
    }
    let vertices_m: Vec<[f64; 3]> = used.iter().map(|&i| to_z_up_m(obj.positions[i])).collect();
    let mut faces: Vec<[u32; 3]> = Vec::with_capacity(obj.body.len() * 2);
    for poly in &obj.body {
        for k in 1..poly.len() - 1 {
            faces.push([poly[0], poly[k], poly[k + 1]].map(|i| new_index[i]));
        }
    }
    let signed_volume: f64 = faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| glam::DVec3::from(vertices_m[i as usize]));
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    if signed_volume <= 0.0 {
        return Err(err(
            &obj_path,
            format!("the body's faces wind inward (signed volume {signed_volume} m^3)"),
        ));
    }

    // The rig: bones sorted so that parents come first (ties by name).
    let rig_path = source.join("rig.cmu_mb.json");
    let rig = read_json(&rig_path)?;
    let rig = rig
        .as_object()
        .ok_or_else(|| err(&rig_path, "expected an object of bones"))?;
    let by_name: BTreeMap<&str, &Value> = rig.iter().map(|(k, v)| (k.as_str(), v)).collect();
    let parent_of = |name: &str| -> Result<Option<&str>, BakeError> {
        let p = by_name[name]["parent"]
            .as_str()
            .ok_or_else(|| err(&rig_path, format!("{name}: no parent string")))?;
        if p.is_empty() {
            Ok(None)
        } else if by_name.contains_key(p) {
            Ok(Some(by_name.get_key_value(p).map_or(p, |(k, _)| *k)))
        } else {
            Err(err(&rig_path, format!("{name}: unknown parent {p:?}")))
        }
    };
    let mut order: Vec<&str> = Vec::new();
    for &name in by_name.keys() {
        let mut chain = vec![name];
        while let Some(p) = parent_of(chain[chain.len() - 1])? {
            if chain.contains(&p) {
                return Err(err(&rig_path, format!("{name}: parent cycle")));
            }
            chain.push(p);
        }
        for &b in chain.iter().rev() {
            if !order.contains(&b) {
                order.push(b);
            }
        }
    }
    let bone_index = |name: &str| order.iter().position(|b| *b == name);

    let groups_path = source.join("basemesh_vertex_groups.json");
    let groups = read_json(&groups_path)?;
    let mut anchor_names: Vec<String> = Vec::new();
    let mut anchor_sources: Vec<Vec<usize>> = Vec::new();
    let mut bone_head = Vec::new();
    let mut bone_tail = Vec::new();
    let mut bone_parent = Vec::new();
    let mut bone_roll = Vec::new();
    for &name in &order {
        let bone = by_name[name];
        for (end, out) in [("head", &mut bone_head), ("tail", &mut bone_tail)] {
            let spec = &bone[end];
            let (key, ids) = match spec["strategy"].as_str() {
                Some("CUBE") => {
                    let cube = spec["cube_name"]
                        .as_str()
                        .ok_or_else(|| err(&rig_path, format!("{name}.{end}: no cube_name")))?;
                    (
                        cube.to_string(),
                        group_vertices(&groups, cube, &groups_path)?,
                    )
                }
                Some("MEAN") => {
                    let ids = spec["vertex_indices"]
                        .as_array()
                        .map(|a| a.iter().map(|v| v.as_u64().map(|v| v as usize)).collect())
                        .unwrap_or(None)
                        .filter(|v: &Vec<usize>| !v.is_empty())
                        .ok_or_else(|| {
                            err(&rig_path, format!("{name}.{end}: no vertex_indices"))
                        })?;
                    let key = ids
                        .iter()
                        .map(|i| i.to_string())
                        .collect::<Vec<_>>()
                        .join(",");
                    (format!("mean:{key}"), ids)
                }
                other => {
                    return Err(err(
                        &rig_path,
                        format!("{name}.{end}: unknown strategy {other:?}"),
                    ));
                }
            };
            if let Some(&i) = ids.iter().find(|&&i| i >= obj.positions.len()) {
                return Err(err(
                    &rig_path,
                    format!("{name}.{end}: vertex {i} out of range"),
                ));
            }
            let a = match anchor_names.iter().position(|n| *n == key) {
                Some(a) => a,
                None => {
                    anchor_names.push(key);
                    anchor_sources.push(ids);
                    anchor_names.len() - 1
                }
            };
            out.push(a as u32);
        }
        bone_parent.push(match parent_of(name)? {
            Some(p) => bone_index(p).map_or(-1, |i| i as i32),
            None => -1,
        });
        bone_roll.push(number(&bone["roll"], &rig_path, &format!("{name}.roll"))? as f32);
    }
    let anchors_m: Vec<[f64; 3]> = anchor_sources
        .iter()
        .map(|ids| {
            let mut s = [0.0; 3];
            for &i in ids {
                let p = to_z_up_m(obj.positions[i]);
                (0..3).for_each(|k| s[k] += p[k]);
            }
            s.map(|x| x / ids.len() as f64)
        })
        .collect();

    // T-pose: Euler angles per bone (zero for bones it does not list).
    let tpose_path = source.join("t-pose.cmu_mb.json");
    let tpose = read_json(&tpose_path)?;
    let mut tpose_euler = vec![0f32; order.len() * 3];
    if let Some(rot) = tpose["bone_rotations"].as_object() {
        for (name, e) in rot {
            let j = bone_index(name)
                .ok_or_else(|| err(&tpose_path, format!("unknown bone {name:?}")))?;
            let e = e
                .as_array()
                .filter(|a| a.len() == 3)
                .ok_or_else(|| err(&tpose_path, format!("{name}: expected 3 angles")))?;
            for k in 0..3 {
                tpose_euler[j * 3 + k] = number(&e[k], &tpose_path, name)? as f32;
            }
        }
    }

    // Skinning weights of body vertices.
    let weights_path = source.join("weights.cmu_mb.json");
    let weights = read_json(&weights_path)?;
    let weights = weights["weights"]
        .as_object()
        .ok_or_else(|| err(&weights_path, "no `weights` object"))?;
    let mut per_vertex: Vec<Vec<(u8, f32)>> = vec![Vec::new(); used.len()];
    for (bone, list) in weights {
        let j = bone_index(bone)
            .ok_or_else(|| err(&weights_path, format!("bone {bone:?} is not in the rig")))?;
        for pair in list.as_array().into_iter().flatten() {
            let (Some(v), Some(w)) = (pair[0].as_u64(), pair[1].as_f64()) else {
                return Err(err(
                    &weights_path,
                    format!("{bone}: expected [vertex, weight] pairs"),
                ));
            };
            if let Some(&n) = new_index.get(v as usize).filter(|&&n| n != u32::MAX)
                && w != 0.0
            {
                per_vertex[n as usize].push((j as u8, w as f32));
            }
        }
    }
    let mut weight_starts = vec![0u32];
    let mut weight_bones = Vec::new();
    let mut weight_values = Vec::new();
    for list in &mut per_vertex {
        list.sort_by_key(|&(j, _)| j);
        for &(j, w) in list.iter() {
            weight_bones.push(j);
            weight_values.push(w);
        }
        weight_starts.push(weight_bones.len() as u32);
    }

    let macro_path = source.join("macro.json");
    let macros = read_json(&macro_path)?;
    use humos_core::body::makehuman::{Gender, HeightClass, Level};
    check_macro(
        &macros,
        "gender",
        &GENDER_PARTS,
        |c| match c {
            Some(Gender::Female) => "female",
            Some(Gender::Male) => "male",
            None => "",
        },
        &macro_path,
    )?;
    for (variable, what) in [("muscle", "muscle"), ("weight", "weight")] {
        let names: [&'static str; 3] = if what == "muscle" {
            ["minmuscle", "averagemuscle", "maxmuscle"]
        } else {
            ["minweight", "averageweight", "maxweight"]
        };
        check_macro(
            &macros,
            variable,
            &LEVEL_PARTS,
            |c| match c {
                Some(Level::Min) => names[0],
                Some(Level::Average) => names[1],
                Some(Level::Max) => names[2],
                None => "",
            },
            &macro_path,
        )?;
    }
    check_macro(
        &macros,
        "height",
        &HEIGHT_PARTS,
        |c| match c {
            Some(HeightClass::Min) => "minheight",
            Some(HeightClass::Max) => "maxheight",
            None => "",
        },
        &macro_path,
    )?;

    // Macro targets, sparse over body vertices then anchors.
    let mut anchors_of_vertex: Vec<Vec<usize>> = vec![Vec::new(); obj.positions.len()];
    for (a, ids) in anchor_sources.iter().enumerate() {
        for &i in ids {
            anchors_of_vertex[i].push(a);
        }
    }
    let mut target_names = Vec::new();
    let mut target_starts = vec![0u32];
    let mut target_points: Vec<u32> = Vec::new();
    let mut target_deltas: Vec<i16> = Vec::new();
    for folder in ["universal", "height", "ethnic"] {
        let dir = source.join("targets").join(folder);
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map_err(|e| err(&dir, e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.to_string_lossy().ends_with(".target.gz"))
            .collect();
        files.sort();
        for path in files {
            let file_name = path
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            let name = file_name.trim_end_matches(".target.gz").to_string();
            if MacroTargetKind::parse(&name).is_none() {
                return Err(err(
                    &path,
                    "not a young-adult universal, height or ethnic target name",
                ));
            }
            let offsets = read_target(&path)?;
            let mut body_delta: BTreeMap<u32, [f64; 3]> = BTreeMap::new();
            let mut anchor_sum = vec![[0.0f64; 3]; anchor_names.len()];
            for (i, d) in offsets {
                if i >= obj.positions.len() {
                    return Err(err(&path, format!("vertex {i} out of range")));
                }
                let d = to_z_up_m(d);
                if new_index[i] != u32::MAX {
                    body_delta.insert(new_index[i], d);
                }
                for &a in &anchors_of_vertex[i] {
                    (0..3).for_each(|k| anchor_sum[a][k] += d[k]);
                }
            }
            let before = target_points.len();
            for (v, d) in body_delta {
                let mut q = [0i16; 3];
                for k in 0..3 {
                    q[k] = quantise(d[k], &path)?;
                }
                if q != [0, 0, 0] {
                    target_points.push(v);
                    target_deltas.extend(q);
                }
            }
            for (a, s) in anchor_sum.iter().enumerate() {
                let n = anchor_sources[a].len() as f64;
                let mut q = [0i16; 3];
                for k in 0..3 {
                    q[k] = quantise(s[k] / n, &path)?;
                }
                if q != [0, 0, 0] {
                    target_points.push((used.len() + a) as u32);
                    target_deltas.extend(q);
                }
            }
            if target_points.len() == before {
                // MakeHuman's average-average universal targets are empty.
                continue;
            }
            target_names.push(name);
            target_starts.push(target_points.len() as u32);
        }
    }

    let out_err = |e: std::io::Error| err(Path::new("<npz>"), e);
    let mut out = NpzOut::new(Cursor::new(Vec::new()));
    let v = vertices_m.len();
    let flat32 = |p: &[[f64; 3]]| -> Vec<f32> { p.iter().flatten().map(|&x| x as f32).collect() };
    out.array("vertices", &[v, 3], &flat32(&vertices_m))
        .map_err(out_err)?;
    let flat_faces: Vec<u32> = faces.iter().flatten().copied().collect();
    out.array("faces", &[faces.len(), 3], &flat_faces)
        .map_err(out_err)?;
    out.strings("anchor_names", &anchor_names)
        .map_err(out_err)?;
    out.array("anchors", &[anchors_m.len(), 3], &flat32(&anchors_m))
        .map_err(out_err)?;
    let bone_names: Vec<String> = order.iter().map(|s| s.to_string()).collect();
    out.strings("bone_names", &bone_names).map_err(out_err)?;
    out.array("bone_parents", &[order.len()], &bone_parent)
        .map_err(out_err)?;
    out.array("bone_head_anchor", &[order.len()], &bone_head)
        .map_err(out_err)?;
    out.array("bone_tail_anchor", &[order.len()], &bone_tail)
        .map_err(out_err)?;
    out.array("bone_roll_rad", &[order.len()], &bone_roll)
        .map_err(out_err)?;
    out.array("tpose_euler_xyz_rad", &[order.len(), 3], &tpose_euler)
        .map_err(out_err)?;
    out.array("weight_starts", &[weight_starts.len()], &weight_starts)
        .map_err(out_err)?;
    out.array("weight_bones", &[weight_bones.len()], &weight_bones)
        .map_err(out_err)?;
    out.array("weight_values", &[weight_values.len()], &weight_values)
        .map_err(out_err)?;
    out.strings("target_names", &target_names)
        .map_err(out_err)?;
    out.array("target_starts", &[target_starts.len()], &target_starts)
        .map_err(out_err)?;
    out.array("target_points", &[target_points.len()], &target_points)
        .map_err(out_err)?;
    out.array("target_deltas", &[target_points.len(), 3], &target_deltas)
        .map_err(out_err)?;
    out.array("delta_unit_m", &[], &[DELTA_UNIT_M])
        .map_err(out_err)?;
    Ok(out.finish().map_err(out_err)?.into_inner())
}

/// Bakes `source` into the file `output` (parent folders created).
///
/// # Errors
/// As [`bake`], or the output cannot be written.
pub fn bake_to_file(source: &Path, output: &Path) -> Result<usize, BakeError> {
    let bytes = bake(source)?;
    if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| err(dir, e))?;
    }
    let mut file = std::fs::File::create(output).map_err(|e| err(output, e))?;
    file.write_all(&bytes).map_err(|e| err(output, e))?;
    Ok(bytes.len())
}
