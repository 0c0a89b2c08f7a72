//! Synthetic SMPL-family model files for the tests of `tests/smpl.rs`: the
//! real kintrees (SMPL 24, SMPL-H 52, SMPL-X 55 joints), a small closed box
//! of 8 vertices around every joint (a few hundred vertices), skinned to its
//! joint and partly to its parent with dyadic weights (so weight sums are
//! exact), random but fixed shape and pose directions (a pose direction of
//! joint j is non-zero only on vertices skinned to j), and the joint
//! regressor as each box's mean vertex. Written with the keys and shapes of
//! the `smplx` package's npz files, in either posedirs layout and with a
//! dense or sparse (CSR / CSC) `J_regressor`. Also AMASS and HUMOS-layout
//! motion files.
//!
//! [`reference_forward`] is an independent, straightforward f64 forward pass
//! (4x4 matrices, explicit Rodrigues, no batching) to check humos against.

use std::io::{self, Cursor};
use std::path::Path;

use npyz::WriterBuilder;
use npyz::npz::NpzWriter;
use npyz::zip::write::FileOptions;
use npyz::zip::{CompressionMethod, DateTime};

/// SMPL's parents (the first 22 are every family's body).
pub const SMPL_PARENTS: [i64; 24] = [
    -1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21,
];

/// Rest joint locations of the 22 body joints, y up, metres (an SMPL-like
/// T-pose: pelvis at the origin, feet about 0.95 m below).
const BODY_REST: [[f64; 3]; 22] = [
    [0.0, 0.0, 0.0],
    [0.06, -0.09, 0.0],
    [-0.06, -0.09, 0.0],
    [0.0, 0.11, -0.02],
    [0.1, -0.47, 0.0],
    [-0.1, -0.47, 0.0],
    [0.0, 0.25, 0.0],
    [0.08, -0.87, -0.03],
    [-0.08, -0.87, -0.03],
    [0.0, 0.31, 0.02],
    [0.1, -0.93, 0.09],
    [-0.1, -0.93, 0.09],
    [0.0, 0.52, -0.01],
    [0.08, 0.43, 0.0],
    [-0.08, 0.43, 0.0],
    [0.0, 0.6, 0.04],
    [0.18, 0.45, -0.01],
    [-0.18, 0.45, -0.01],
    [0.43, 0.43, -0.03],
    [-0.43, 0.43, -0.03],
    [0.68, 0.44, -0.02],
    [-0.68, 0.44, -0.02],
];

/// Which model family a fixture is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// 24 joints.
    Smpl,
    /// 52 joints.
    SmplH,
    /// 55 joints.
    SmplX,
}

impl Family {
    /// Joint count.
    pub fn joints(self) -> usize {
        match self {
            Family::Smpl => 24,
            Family::SmplH => 52,
            Family::SmplX => 55,
        }
    }
}

/// Parents of the family's kintree (-1 for the root).
pub fn parents(family: Family) -> Vec<i64> {
    let mut p: Vec<i64> = SMPL_PARENTS[..22].to_vec();
    let hands = |p: &mut Vec<i64>| {
        for wrist in [20, 21] {
            for _finger in 0..5 {
                let first = p.len() as i64;
                p.extend([wrist, first, first + 1]);
            }
        }
    };
    match family {
        Family::Smpl => p.extend([20, 21]),
        Family::SmplH => hands(&mut p),
        Family::SmplX => {
            p.extend([15, 15, 15]);
            hands(&mut p);
        }
    }
    p
}

/// Rest location of every joint (fingers and face joints near their parent).
fn rest_joints(family: Family) -> Vec<[f64; 3]> {
    let parents = parents(family);
    let mut rest: Vec<[f64; 3]> = BODY_REST.to_vec();
    for j in 22..parents.len() {
        let p = rest[parents[j] as usize];
        let k = j as f64;
        let side = if p[0] >= 0.0 { 1.0 } else { -1.0 };
        rest.push([
            p[0] + side * 0.03,
            p[1] + 0.01 * ((k * 0.7).sin()),
            p[2] + 0.01 * ((k * 1.3).cos()),
        ]);
    }
    rest
}

/// A splitmix64 stream of floats in [-1, 1), rounded to f32 so every value
/// is exact in either precision.
pub struct Rng(u64);

impl Rng {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next value in [-1, 1), exactly representable in f32.
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        let unit = (z >> 11) as f64 / (1u64 << 53) as f64;
        f64::from((2.0 * unit - 1.0) as f32)
    }
}

/// A synthetic model, its arrays in the `smplx` file layouts.
#[derive(Debug, Clone)]
pub struct Model {
    /// The family.
    pub family: Family,
    /// (V, 3).
    pub v_template: Vec<f64>,
    /// (V, 3, S).
    pub shapedirs: Vec<f64>,
    /// S.
    pub shape_dirs: usize,
    /// (V, 3, P), P = 9 (J - 1).
    pub posedirs: Vec<f64>,
    /// Dense (J, V).
    pub j_regressor: Vec<f64>,
    /// (V, J).
    pub weights: Vec<f64>,
    /// Kintree parents, -1 for the root.
    pub parents: Vec<i64>,
    /// (F, 3).
    pub faces: Vec<[u32; 3]>,
}

impl Model {
    /// Vertices V.
    pub fn vertex_count(&self) -> usize {
        self.v_template.len() / 3
    }

    /// Joints J.
    pub fn joint_count(&self) -> usize {
        self.parents.len()
    }

    /// Pose features P.
    pub fn features(&self) -> usize {
        9 * (self.joint_count() - 1)
    }
}

/// The triangles of a box with corners `base + 0..8` (corner k has x from
/// bit 0, y from bit 1, z from bit 2), wound outward.
fn box_faces(base: u32) -> Vec<[u32; 3]> {
    const QUADS: [[u32; 4]; 6] = [
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
    ];
    QUADS
        .iter()
        .flat_map(|q| {
            [
                [base + q[0], base + q[1], base + q[2]],
                [base + q[0], base + q[2], base + q[3]],
            ]
        })
        .collect()
}

/// The synthetic model of `family` with `shape_dirs` shape directions.
pub fn model(family: Family, shape_dirs: usize, seed: u64) -> Model {
    let parents = parents(family);
    let rest = rest_joints(family);
    let j = parents.len();
    let v = 8 * j;
    let mut rng = Rng::new(seed);
    let mut v_template = Vec::with_capacity(v * 3);
    let mut weights = vec![0.0; v * j];
    let mut faces = Vec::new();
    for (joint, c) in rest.iter().enumerate() {
        let half = if joint < 22 { 0.05 } else { 0.01 };
        for corner in 0..8 {
            for (axis, &centre) in c.iter().enumerate() {
                let sign = if corner >> axis & 1 == 1 { 1.0 } else { -1.0 };
                v_template.push(f64::from((centre + sign * half) as f32));
            }
            let vertex = joint * 8 + corner;
            // Dyadic blends with the parent: 1, 3/4 + 1/4 or 1/2 + 1/2.
            let share = match (parents[joint], corner % 3) {
                (-1, _) | (_, 0) => 0.0,
                (_, 1) => 0.25,
                _ => 0.5,
            };
            weights[vertex * j + joint] = 1.0 - share;
            if share > 0.0 {
                weights[vertex * j + parents[joint] as usize] = share;
            }
        }
        faces.extend(box_faces(8 * joint as u32));
    }
    let shapedirs: Vec<f64> = (0..v * 3 * shape_dirs)
        .map(|_| f64::from((0.01 * rng.uniform()) as f32))
        .collect();
    let p = 9 * (j - 1);
    let mut posedirs = vec![0.0; v * 3 * p];
    for vertex in 0..v {
        for k in 0..3 {
            for feature in 0..p {
                let joint = feature / 9 + 1;
                let value = f64::from((0.003 * rng.uniform()) as f32);
                if weights[vertex * j + joint] != 0.0 {
                    posedirs[(vertex * 3 + k) * p + feature] = value;
                }
            }
        }
    }
    let mut j_regressor = vec![0.0; j * v];
    for joint in 0..j {
        for corner in 0..8 {
            j_regressor[joint * v + joint * 8 + corner] = 0.125;
        }
    }
    Model {
        family,
        v_template,
        shapedirs,
        shape_dirs,
        posedirs,
        j_regressor,
        weights,
        parents,
        faces,
    }
}

/// How a fixture file stores its arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Layout {
    /// `posedirs` as (P, V*3) instead of (V, 3, P).
    pub posedirs_flat: bool,
    /// `J_regressor` as sparse pieces: `None` dense.
    pub sparse: Option<Sparse>,
}

/// A scipy sparse layout of `J_regressor`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sparse {
    /// CSR with `J_regressor_format` = "csr".
    CsrWithFormat,
    /// CSC without a format key (told apart by `indptr`'s length).
    CscInferred,
}

fn options() -> FileOptions {
    FileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .last_modified_time(DateTime::default())
}

type Writer = NpzWriter<Cursor<Vec<u8>>>;

/// Writes an f64 array.
pub fn put_f64(npz: &mut Writer, name: &str, shape: &[u64], values: &[f64]) -> io::Result<()> {
    let mut w = npz
        .array::<f64>(name, options())?
        .default_dtype()
        .shape(shape)
        .begin_nd()?;
    w.extend(values.iter().copied())?;
    w.finish()
}

/// Writes an i64 array.
pub fn put_i64(npz: &mut Writer, name: &str, shape: &[u64], values: &[i64]) -> io::Result<()> {
    let mut w = npz
        .array::<i64>(name, options())?
        .default_dtype()
        .shape(shape)
        .begin_nd()?;
    w.extend(values.iter().copied())?;
    w.finish()
}

/// Writes a u32 array.
pub fn put_u32(npz: &mut Writer, name: &str, shape: &[u64], values: &[u32]) -> io::Result<()> {
    let mut w = npz
        .array::<u32>(name, options())?
        .default_dtype()
        .shape(shape)
        .begin_nd()?;
    w.extend(values.iter().copied())?;
    w.finish()
}

/// Writes a 0-d string: numpy bytes (`|S`) or unicode (`<U`).
pub fn put_string(npz: &mut Writer, name: &str, text: &str, bytes: bool) -> io::Result<()> {
    let bad = |e| io::Error::new(io::ErrorKind::InvalidInput, format!("{e:?}"));
    let width = text.len().max(1);
    if bytes {
        let dtype = npyz::DType::Plain(format!("|S{width}").parse().map_err(bad)?);
        let mut w = npz
            .array::<[u8]>(name, options())?
            .dtype(dtype)
            .shape(&[])
            .begin_nd()?;
        w.push(text.as_bytes())?;
        w.finish()
    } else {
        let dtype = npyz::DType::Plain(format!("<U{width}").parse().map_err(bad)?);
        let mut w = npz
            .array::<str>(name, options())?
            .dtype(dtype)
            .shape(&[])
            .begin_nd()?;
        w.push(text)?;
        w.finish()
    }
}

/// Finishes an archive and writes it to `path` (parents created).
pub fn finish(mut npz: Writer, path: &Path) -> io::Result<()> {
    let cursor = npz.zip_writer().finish().map_err(io::Error::from)?;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, cursor.into_inner())
}

/// A new in-memory archive.
pub fn archive() -> Writer {
    NpzWriter::new(Cursor::new(Vec::new()))
}

/// Writes `model` to `path` in `layout`, leaving out the keys in `omit`.
pub fn write_model(model: &Model, layout: Layout, omit: &[&str], path: &Path) -> io::Result<()> {
    write_model_with(model, layout, omit, &[], path)
}

/// An extra f64 array of a model file: key, shape, values.
pub type Extra<'a> = (&'a str, &'a [u64], &'a [f64]);

/// [`write_model`], then the `extra` arrays (e.g. a left-out key with a
/// wrong shape).
pub fn write_model_with(
    model: &Model,
    layout: Layout,
    omit: &[&str],
    extra: &[Extra<'_>],
    path: &Path,
) -> io::Result<()> {
    let v = model.vertex_count() as u64;
    let j = model.joint_count() as u64;
    let p = model.features() as u64;
    let s = model.shape_dirs as u64;
    let mut npz = archive();
    let keep = |key: &str| !omit.contains(&key);
    if keep("v_template") {
        put_f64(&mut npz, "v_template", &[v, 3], &model.v_template)?;
    }
    if keep("shapedirs") {
        put_f64(&mut npz, "shapedirs", &[v, 3, s], &model.shapedirs)?;
    }
    if keep("posedirs") {
        if layout.posedirs_flat {
            let (v3, pu) = (3 * v as usize, p as usize);
            let mut flat = vec![0.0; v3 * pu];
            for k in 0..v3 {
                for f in 0..pu {
                    flat[f * v3 + k] = model.posedirs[k * pu + f];
                }
            }
            put_f64(&mut npz, "posedirs", &[p, 3 * v], &flat)?;
        } else {
            put_f64(&mut npz, "posedirs", &[v, 3, p], &model.posedirs)?;
        }
    }
    if keep("J_regressor") {
        let (vu, ju) = (v as usize, j as usize);
        match layout.sparse {
            None => put_f64(&mut npz, "J_regressor", &[j, v], &model.j_regressor)?,
            Some(sparse) => {
                // CSR walks rows (joints) then columns; CSC columns then rows.
                let (outer, inner) = match sparse {
                    Sparse::CsrWithFormat => (ju, vu),
                    Sparse::CscInferred => (vu, ju),
                };
                let at = |o: usize, i: usize| match sparse {
                    Sparse::CsrWithFormat => model.j_regressor[o * vu + i],
                    Sparse::CscInferred => model.j_regressor[i * vu + o],
                };
                let (mut data, mut indices, mut indptr) = (Vec::new(), Vec::new(), vec![0i64]);
                for o in 0..outer {
                    for i in 0..inner {
                        let x = at(o, i);
                        if x != 0.0 {
                            data.push(x);
                            indices.push(i as i64);
                        }
                    }
                    indptr.push(data.len() as i64);
                }
                put_f64(&mut npz, "J_regressor_data", &[data.len() as u64], &data)?;
                put_i64(
                    &mut npz,
                    "J_regressor_indices",
                    &[indices.len() as u64],
                    &indices,
                )?;
                put_i64(
                    &mut npz,
                    "J_regressor_indptr",
                    &[indptr.len() as u64],
                    &indptr,
                )?;
                put_i64(&mut npz, "J_regressor_shape", &[2], &[j as i64, v as i64])?;
                if matches!(sparse, Sparse::CsrWithFormat) {
                    put_string(&mut npz, "J_regressor_format", "csr", true)?;
                }
            }
        }
    }
    if keep("weights") {
        put_f64(&mut npz, "weights", &[v, j], &model.weights)?;
    }
    if keep("kintree_table") {
        // As the smplx files store it: uint32, the root's parent 2^32 - 1.
        let mut kintree: Vec<u32> = model
            .parents
            .iter()
            .map(|&p| if p < 0 { u32::MAX } else { p as u32 })
            .collect();
        kintree.extend(0..j as u32);
        put_u32(&mut npz, "kintree_table", &[2, j], &kintree)?;
    }
    if keep("f") {
        let f: Vec<u32> = model.faces.iter().flatten().copied().collect();
        put_u32(&mut npz, "f", &[model.faces.len() as u64, 3], &f)?;
    }
    for (key, shape, values) in extra {
        put_f64(&mut npz, key, shape, values)?;
    }
    finish(npz, path)
}

/// An independent forward pass in f64: `(vertices (T, V, 3), joints (T, J, 3))`.
/// `betas` are zero-padded or truncated to the model's shape directions.
pub fn reference_forward(
    model: &Model,
    betas: &[f64],
    poses: &[f64],
    trans: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let v = model.vertex_count();
    let j = model.joint_count();
    let s = model.shape_dirs;
    let p_count = model.features();
    let frames = trans.len() / 3;
    // Shape blend.
    let mut shaped = model.v_template.clone();
    for (k, x) in shaped.iter_mut().enumerate() {
        for (b, beta) in betas.iter().enumerate().take(s) {
            *x += beta * model.shapedirs[k * s + b];
        }
    }
    // Joint regression (dense).
    let rest: Vec<[f64; 3]> = (0..j)
        .map(|joint| {
            let mut c = [0.0; 3];
            for vertex in 0..v {
                let w = model.j_regressor[joint * v + vertex];
                for a in 0..3 {
                    c[a] += w * shaped[3 * vertex + a];
                }
            }
            c
        })
        .collect();
    let mut out_v = Vec::with_capacity(frames * v * 3);
    let mut out_j = Vec::with_capacity(frames * j * 3);
    for t in 0..frames {
        let pose = &poses[t * 3 * j..(t + 1) * 3 * j];
        let rot: Vec<[[f64; 3]; 3]> = pose.chunks_exact(3).map(rodrigues).collect();
        // Pose blend.
        let mut feature = Vec::with_capacity(p_count);
        for r in &rot[1..] {
            for (row, line) in r.iter().enumerate() {
                for (col, &x) in line.iter().enumerate() {
                    feature.push(x - if row == col { 1.0 } else { 0.0 });
                }
            }
        }
        let mut posed = shaped.clone();
        for (k, x) in posed.iter_mut().enumerate() {
            for (f, &value) in feature.iter().enumerate() {
                *x += value * model.posedirs[k * p_count + f];
            }
        }
        // Forward kinematics with 4x4 matrices.
        let mut world: Vec<[[f64; 4]; 4]> = Vec::with_capacity(j);
        for joint in 0..j {
            let parent = model.parents[joint];
            let offset: [f64; 3] = if parent < 0 {
                rest[joint]
            } else {
                let pr = rest[parent as usize];
                [
                    rest[joint][0] - pr[0],
                    rest[joint][1] - pr[1],
                    rest[joint][2] - pr[2],
                ]
            };
            let local = affine(rot[joint], offset);
            world.push(if parent < 0 {
                local
            } else {
                mul4(&world[parent as usize], &local)
            });
        }
        for (joint, g) in world.iter().enumerate() {
            for a in 0..3 {
                out_j.push(g[a][3] + trans[3 * t + a]);
            }
            let _ = joint;
        }
        // A_j = G_j translate(-J_j).
        let skinning: Vec<[[f64; 4]; 4]> = world
            .iter()
            .zip(&rest)
            .map(|(g, r)| {
                let back = affine(
                    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                    [-r[0], -r[1], -r[2]],
                );
                mul4(g, &back)
            })
            .collect();
        for vertex in 0..v {
            let mut m = [[0.0; 4]; 4];
            for (joint, a) in skinning.iter().enumerate() {
                let w = model.weights[vertex * j + joint];
                for r in 0..4 {
                    for c in 0..4 {
                        m[r][c] += w * a[r][c];
                    }
                }
            }
            let x = &posed[3 * vertex..3 * vertex + 3];
            for a in 0..3 {
                out_v.push(
                    m[a][0] * x[0] + m[a][1] * x[1] + m[a][2] * x[2] + m[a][3] + trans[3 * t + a],
                );
            }
        }
    }
    (out_v, out_j)
}

/// Rodrigues' formula: `I + sin(th) K + (1 - cos(th)) K^2`.
pub fn rodrigues(axis_angle: &[f64]) -> [[f64; 3]; 3] {
    let th = (axis_angle[0].powi(2) + axis_angle[1].powi(2) + axis_angle[2].powi(2)).sqrt();
    let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    if th == 0.0 {
        return r;
    }
    let [x, y, z] = [axis_angle[0] / th, axis_angle[1] / th, axis_angle[2] / th];
    let k = [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]];
    let (s, c) = th.sin_cos();
    for i in 0..3 {
        for jj in 0..3 {
            let k2: f64 = (0..3).map(|m| k[i][m] * k[m][jj]).sum();
            r[i][jj] += s * k[i][jj] + (1.0 - c) * k2;
        }
    }
    r
}

fn affine(r: [[f64; 3]; 3], t: [f64; 3]) -> [[f64; 4]; 4] {
    [
        [r[0][0], r[0][1], r[0][2], t[0]],
        [r[1][0], r[1][1], r[1][2], t[1]],
        [r[2][0], r[2][1], r[2][2], t[2]],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn mul4(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut out = [[0.0; 4]; 4];
    for i in 0..4 {
        for jj in 0..4 {
            out[i][jj] = (0..4).map(|k| a[i][k] * b[k][jj]).sum();
        }
    }
    out
}

/// An AMASS-style motion: `poses` (T, width), `trans`, `betas`, `gender`
/// (bytes or unicode), `mocap_framerate`.
pub struct Amass<'a> {
    /// (T, width).
    pub poses: &'a [f64],
    /// Values a frame.
    pub width: usize,
    /// (T, 3).
    pub trans: &'a [f64],
    /// (n,) betas.
    pub betas: &'a [f64],
    /// Gender text, `None` to leave it out.
    pub gender: Option<&'a str>,
    /// Store the gender as bytes (`|S`) rather than unicode.
    pub gender_bytes: bool,
    /// Frame rate.
    pub fps: f64,
}

/// Writes an AMASS-layout motion.
pub fn write_amass(m: &Amass<'_>, path: &Path) -> io::Result<()> {
    let frames = (m.trans.len() / 3) as u64;
    let mut npz = archive();
    put_f64(&mut npz, "poses", &[frames, m.width as u64], m.poses)?;
    put_f64(&mut npz, "trans", &[frames, 3], m.trans)?;
    put_f64(&mut npz, "betas", &[m.betas.len() as u64], m.betas)?;
    if let Some(g) = m.gender {
        put_string(&mut npz, "gender", g, m.gender_bytes)?;
    }
    put_f64(&mut npz, "mocap_framerate", &[], &[m.fps])?;
    put_f64(
        &mut npz,
        "dmpls",
        &[frames, 8],
        &vec![0.0; frames as usize * 8],
    )?;
    finish(npz, path)
}

/// A walking-in-place pose sequence for `joints` joints: the root rotated
/// +90 degrees about x (the y-up template stands up in z-up AMASS), hips
/// and knees swinging, everything else still.
pub fn walk_poses(joints: usize, frames: usize, fps: f64) -> Vec<f64> {
    let mut poses = vec![0.0; frames * joints * 3];
    for t in 0..frames {
        let phase = 2.0 * std::f64::consts::PI * t as f64 / fps;
        let row = &mut poses[t * joints * 3..(t + 1) * joints * 3];
        row[0] = std::f64::consts::FRAC_PI_2;
        row[3] = 0.3 * phase.sin(); // left hip
        row[6] = -0.3 * phase.sin(); // right hip
        row[12] = 0.2 * (1.0 + phase.cos()); // left knee
        row[15] = 0.2 * (1.0 - phase.cos()); // right knee
    }
    poses
}
