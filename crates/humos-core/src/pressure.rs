//! The pressure-field centre of pressure (METRICS.md 5).
//!
//! Every surface sample p gets a pressure from its height h above the ground:
//! `rho = 1 - alpha h` below it, `exp(-gamma h)` above it, and
//! `CoP = sum rho p / (sum rho + 1e-6)` with z set to 0. When no point is
//! within about 25 cm of the ground (largest rho below `min_pressure`) there
//! is no pressure to speak of and the CoP is the projected CoM, which the
//! caller substitutes when [`PressureSurface::centre_of_pressure`] says `None`.
//!
//! The 1e-6 is the authors' (it keeps the division finite); it pulls the CoP
//! toward the world origin by a relative 1e-6 / sum(rho), which is below a
//! micrometre whenever a foot is on the ground.

use glam::DVec2;

use crate::fast_exp::exp_non_positive;

use crate::mesh::Face;
use crate::sampling::SurfaceSample;

/// The epsilon of the CoP's denominator (the authors' code).
pub const COP_DENOMINATOR_EPSILON: f64 = 1e-6;

/// The pressure field's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureField {
    /// Slope below the ground, alpha (1/m).
    pub alpha: f64,
    /// Decay above the ground, gamma (1/m).
    pub gamma: f64,
    /// Largest pressure below which the CoP falls back to the projected CoM.
    pub min_pressure: f64,
}

impl PressureField {
    /// Pressure at signed height `h_m` above the ground (metres).
    ///
    /// ```
    /// let field = humos_core::pressure::PressureField { alpha: 100.0, gamma: 30.0, min_pressure: 5e-4 };
    /// assert_eq!(field.pressure(-0.01), 2.0); // 1 cm deep: 1 + 100 * 0.01
    /// assert_eq!(field.pressure(0.0), 1.0);
    /// // 10 cm up: e^-3, to f32 precision.
    /// assert!((field.pressure(0.1) / (-3.0f64).exp() - 1.0).abs() < 1e-6);
    /// ```
    ///
    /// Evaluated in f32 (see [`PressureSurface`] for why), returned as f64.
    pub fn pressure(&self, h_m: f64) -> f64 {
        f64::from(self.pressure_f32(h_m as f32))
    }

    /// [`PressureField::pressure`] in f32: the form the per-frame loop uses.
    #[inline(always)]
    fn pressure_f32(&self, h_m: f32) -> f32 {
        let above = exp_non_positive(-(self.gamma as f32) * h_m.max(0.0));
        let below = 1.0 - self.alpha as f32 * h_m;
        if h_m < 0.0 { below } else { above }
    }

    /// The height above which every pressure is below `min_pressure`: a frame
    /// whose lowest vertex is higher has no pressure CoP.
    pub fn cutoff_height_m(&self) -> f64 {
        (1.0 / self.min_pressure).ln() / self.gamma
    }
}

/// The pressure samples of one mesh, laid out for the per-frame loop: for
/// each of a sample's three corners, an array over samples of the corner's
/// offset in the flat frame buffer and of its barycentric weight, cut into
/// blocks of [`BLOCK`] consecutive samples (neighbouring faces).
///
/// The loop is the hot spot of the whole evaluation (20,000 samples a
/// frame), and most samples sit far above the ground where their pressure
/// `exp(-gamma h)` is vanishingly small. Two things make it fast:
///
/// * **Bounded skipping.** Pressure falls with height, so no sample of a
///   block has more pressure than the block's lowest vertex. Blocks whose
///   lowest vertex is more than `ln(N / 1e-9) / gamma` (about 1 m for
///   gamma = 30) above the lowest point are skipped, and their summed
///   pressure bound B is checked against the pressure W actually summed: if
///   `B > 1e-9 W` the skipped blocks are summed after all. The CoP thus
///   differs from the full sum by less than a relative weight of 1e-9
///   (nanometres), well below the inputs' float32 resolution.
/// * **f32 where the inputs are f32.** Sample positions and pressures are
///   computed in f32 — the precision of the input positions — four lanes per
///   SIMD instruction, while the sums run in f64. The CoP carries a relative
///   error of a few 1e-7 (micrometres); it is reported and enters L_dyn, but
///   no table metric.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureSurface {
    /// `3 * vertex` of corner 0, 1, 2 of each sample's face.
    offsets: [Vec<i32>; 3],
    /// Barycentric weight of corner 0, 1, 2 of each sample.
    weights: [Vec<f32>; 3],
    /// For each block, the z offsets (`3 v + 2`) of the distinct vertices its
    /// samples use, flattened; `block_vertex_ends[b]` ends block b's run.
    block_vertex_z: Vec<u32>,
    block_vertex_ends: Vec<usize>,
    /// Vertices of the mesh: frames must hold `3 * vertex_count + 1` values.
    vertex_count: usize,
}

/// Samples per block: the unit of skipping and of the SIMD loops (a multiple
/// of [`LANES`]).
const BLOCK: usize = 64;

/// Relative pressure weight that skipped blocks may carry at most.
const SKIP_TOLERANCE: f64 = 1e-7;

impl PressureSurface {
    /// The samples on the mesh with `faces` and `vertex_count` vertices.
    ///
    /// # Panics
    /// If a sample's face or a face's vertex is out of range, or the mesh has
    /// more than 2^31 / 3 vertices; check user samples first with
    /// [`crate::sampling::validate_samples`] (a [`crate::Motion`]'s faces are
    /// checked when it is built).
    pub fn new(samples: &[SurfaceSample], faces: &[Face], vertex_count: usize) -> Self {
        assert!(vertex_count < (i32::MAX / 3) as usize, "mesh too large");
        let corner = |s: &SurfaceSample, i: usize| {
            let v = faces[s.face as usize][i] as usize;
            assert!(v < vertex_count, "face vertex out of range");
            v
        };
        // Distinct vertices per block, found with a per-vertex stamp (no sort).
        let mut stamp = vec![usize::MAX; vertex_count];
        let mut block_vertex_z = Vec::new();
        let mut block_vertex_ends = Vec::new();
        for (b, block) in samples.chunks(BLOCK).enumerate() {
            for s in block {
                for i in 0..3 {
                    let v = corner(s, i);
                    if stamp[v] != b {
                        stamp[v] = b;
                        block_vertex_z.push((3 * v + 2) as u32);
                    }
                }
            }
            block_vertex_ends.push(block_vertex_z.len());
        }
        Self {
            offsets: [0, 1, 2].map(|i| samples.iter().map(|s| (3 * corner(s, i)) as i32).collect()),
            weights: [0, 1, 2].map(|i| samples.iter().map(|s| s.barycentric[i] as f32).collect()),
            block_vertex_z,
            block_vertex_ends,
            vertex_count,
        }
    }

    /// Number of samples N_p.
    pub fn len(&self) -> usize {
        self.offsets[0].len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.offsets[0].is_empty()
    }

    /// The CoP of one frame (metres, flat ground z = 0), on the ground plane;
    /// `None` when the largest pressure is below `field.min_pressure` (the
    /// caller uses the projected CoM). `frame_zmin_m`, the frame's lowest
    /// vertex height, lets a frame high above the ground skip the samples.
    ///
    /// `frame` holds the `3 V` coordinates and one more float (any finite
    /// value: the next frame's first, or padding), so that every vertex can be
    /// read as a four-float row; [`crate::Motion::padded_frame`] gives that.
    ///
    /// # Panics
    /// If `frame` does not hold `3 * vertex_count + 1` values.
    pub fn centre_of_pressure(
        &self,
        frame: &[f32],
        field: &PressureField,
        frame_zmin_m: f64,
    ) -> Option<DVec2> {
        assert_eq!(
            frame.len(),
            3 * self.vertex_count + 1,
            "frame of another mesh"
        );
        // 1 nm of slack for the rounding of barycentric combinations.
        if frame_zmin_m > field.cutoff_height_m() + 1e-9 || self.is_empty() {
            return None;
        }
        // The lowest vertex of each block bounds its samples' pressure.
        let mut start = 0;
        let block_low: Vec<f32> = self
            .block_vertex_ends
            .iter()
            .map(|&end| {
                let low = lowest_of(frame, &self.block_vertex_z[start..end]);
                start = end;
                low
            })
            .collect();
        let lowest = f64::from(block_low.iter().fold(f32::INFINITY, |m, &z| m.min(z)));
        let skip_above = lowest.max(0.0) + (self.len() as f64 / SKIP_TOLERANCE).ln() / field.gamma;
        let mut sums = PressureSums::default();
        let mut block = SampleBlock::default();
        let mut skipped = Vec::new();
        let mut skipped_bound = 0.0;
        for (b, &low) in block_low.iter().enumerate() {
            let range = b * BLOCK..((b + 1) * BLOCK).min(self.len());
            if f64::from(low) > skip_above {
                skipped_bound += range.len() as f64 * field.pressure(f64::from(low));
                skipped.push(range);
            } else {
                self.add_block(&mut sums, &mut block, frame, range, field);
            }
        }
        if skipped_bound > SKIP_TOLERANCE * sums.total(&sums.sum) {
            for range in skipped {
                self.add_block(&mut sums, &mut block, frame, range, field);
            }
        }
        let max_rho = sums.max_rho.iter().fold(0.0f32, |a, &b| a.max(b));
        if f64::from(max_rho) < field.min_pressure {
            return None;
        }
        let total = sums.total(&sums.sum) + COP_DENOMINATOR_EPSILON;
        Some(DVec2::new(
            sums.total(&sums.sum_x) / total,
            sums.total(&sums.sum_y) / total,
        ))
    }

    /// Adds the samples `range` (one block) of `frame` to `sums`.
    fn add_block(
        &self,
        sums: &mut PressureSums,
        block: &mut SampleBlock,
        frame: &[f32],
        range: std::ops::Range<usize>,
        field: &PressureField,
    ) {
        let n = range.len();
        let offsets = self.offsets.each_ref().map(|o| &o[range.clone()]);
        let weights = self.weights.each_ref().map(|w| &w[range.clone()]);
        block.gather(frame, offsets, weights);
        accumulate_lanes(sums, block, n, field);
    }
}

/// The smallest `frame[i]` over `indices`, with four independent running
/// minima (one chain would wait on each comparison).
fn lowest_of(frame: &[f32], indices: &[u32]) -> f32 {
    let mut low = [f32::INFINITY; 4];
    let groups = indices.chunks_exact(4);
    let rest = groups.remainder();
    for group in groups {
        for lane in 0..4 {
            low[lane] = low[lane].min(frame[group[lane] as usize]);
        }
    }
    for &i in rest {
        low[0] = low[0].min(frame[i as usize]);
    }
    low[0].min(low[1]).min(low[2].min(low[3]))
}

/// Positions (x, y, and height z) of up to [`BLOCK`] samples in one frame.
struct SampleBlock {
    xs: [f32; BLOCK],
    ys: [f32; BLOCK],
    hs: [f32; BLOCK],
}

impl Default for SampleBlock {
    fn default() -> Self {
        Self {
            xs: [0.0; BLOCK],
            ys: [0.0; BLOCK],
            hs: [0.0; BLOCK],
        }
    }
}

impl SampleBlock {
    /// Fills the block with the samples `(offsets, weights)` of `frame`:
    /// `p = (w0 x0 + w1 x1) + w2 x2` per axis, in f32.
    ///
    /// Each corner is read as one four-float SIMD row (x, y, z and the next
    /// vertex's x, which is ignored), so a sample is three loads and one
    /// four-lane expression. `frame` carries one float of padding after its
    /// last vertex (see [`PressureSurface::centre_of_pressure`]).
    fn gather(&mut self, frame: &[f32], offsets: [&[i32]; 3], weights: [&[f32]; 3]) {
        debug_assert!(
            offsets
                .iter()
                .flat_map(|o| o.iter())
                .all(|&o| o as usize + 4 <= frame.len())
        );
        let row = |o: i32| {
            let o = o as usize;
            // SAFETY: every offset is 3 v for a vertex v < V (checked in
            // `PressureSurface::new`), and `frame` holds 3 V + 1 floats
            // (asserted in `centre_of_pressure`), so o + 4 <= frame.len().
            // This is the innermost loop of the evaluation: three checked
            // slices per sample cost a third of its time.
            let four = unsafe { frame.get_unchecked(o..o + 4) };
            glam::Vec4::from_array([four[0], four[1], four[2], four[3]])
        };
        for k in 0..offsets[0].len() {
            let p = (row(offsets[0][k]) * weights[0][k] + row(offsets[1][k]) * weights[1][k])
                + row(offsets[2][k]) * weights[2][k];
            self.xs[k] = p.x;
            self.ys[k] = p.y;
            self.hs[k] = p.z;
        }
    }
}

/// Lanes of the pressure sums: sample k of a block goes to lane k % LANES.
const LANES: usize = 8;

/// Per-lane sums of the pressure loop (f64).
#[derive(Default)]
struct PressureSums {
    sum: [f64; LANES],
    sum_x: [f64; LANES],
    sum_y: [f64; LANES],
    max_rho: [f32; LANES],
}

impl PressureSums {
    /// The lanes of one sum added pairwise, in a fixed order.
    fn total(&self, lanes: &[f64; LANES]) -> f64 {
        let l = lanes;
        ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]))
    }
}

/// The pressure arithmetic, compiled for AVX2 too and picked at run time: the
/// same IEEE operations in the same order on every target (Rust never fuses a
/// multiply and an add on its own), so the result does not depend on the CPU.
#[multiversion::multiversion(targets("x86_64+avx2"))]
fn accumulate_lanes(sums: &mut PressureSums, block: &SampleBlock, n: usize, field: &PressureField) {
    let whole = n / LANES * LANES;
    let groups = block.xs[..whole]
        .chunks_exact(LANES)
        .zip(block.ys[..whole].chunks_exact(LANES))
        .zip(block.hs[..whole].chunks_exact(LANES));
    for ((x, y), h) in groups {
        for lane in 0..LANES {
            let rho = field.pressure_f32(h[lane]);
            let wide = f64::from(rho);
            sums.sum[lane] += wide;
            sums.sum_x[lane] += wide * f64::from(x[lane]);
            sums.sum_y[lane] += wide * f64::from(y[lane]);
            sums.max_rho[lane] = sums.max_rho[lane].max(rho);
        }
    }
    for k in whole..n {
        let (lane, rho) = (k % LANES, field.pressure_f32(block.hs[k]));
        let wide = f64::from(rho);
        sums.sum[lane] += wide;
        sums.sum_x[lane] += wide * f64::from(block.xs[k]);
        sums.sum_y[lane] += wide * f64::from(block.ys[k]);
        sums.max_rho[lane] = sums.max_rho[lane].max(rho);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{icosphere, vertex};
    use crate::sampling::sample_surface;

    /// The CoP by the definition: every sample, f64, libm's exp.
    fn reference_cop(
        frame: &[f32],
        faces: &[Face],
        samples: &[SurfaceSample],
        field: &PressureField,
    ) -> DVec2 {
        let (mut w, mut x, mut y) = (0.0, 0.0, 0.0);
        for s in samples {
            let f = faces[s.face as usize];
            let p: glam::DVec3 = (0..3).map(|i| s.barycentric[i] * vertex(frame, f[i])).sum();
            let rho = if p.z < 0.0 {
                1.0 - field.alpha * p.z
            } else {
                (-field.gamma * p.z).exp()
            };
            w += rho;
            x += rho * p.x;
            y += rho * p.y;
        }
        DVec2::new(x, y) / (w + COP_DENOMINATOR_EPSILON)
    }

    #[test]
    fn skipping_and_f32_stay_within_a_micrometre_of_the_full_f64_sum() {
        let field = PressureField {
            alpha: 100.0,
            gamma: 30.0,
            min_pressure: 5e-4,
        };
        // A 2 m tall ellipsoid, tilted, resting 1 cm into the ground and far
        // from the origin: most of its samples are skipped.
        let (sphere, faces) = icosphere([0.0, 0.0, 0.0], 1.0, 4);
        for (sink, shift) in [(0.01f32, 0.0f32), (-0.05, 0.0), (0.01, 40.0)] {
            let frame: Vec<f32> = sphere
                .chunks_exact(3)
                .flat_map(|p| {
                    let (x, y, z) = (0.3 * p[0], 0.2 * p[1], p[2] + 0.2 * p[0]);
                    [x + shift, y - shift, z + 1.0 - sink]
                })
                .chain([0.0])
                .collect();
            let samples =
                sample_surface(&frame[..frame.len() - 1], &faces, 20_000, 3).expect("area");
            let surface = PressureSurface::new(&samples, &faces, sphere.len() / 3);
            let zmin = frame
                .chunks_exact(3)
                .map(|p| f64::from(p[2]))
                .fold(f64::INFINITY, f64::min);
            let got = surface
                .centre_of_pressure(&frame, &field, zmin)
                .expect("pressure");
            let want = reference_cop(&frame[..frame.len() - 1], &faces, &samples, &field);
            assert!(
                got.distance(want) < 1e-6 * (1.0 + f64::from(shift)),
                "{got} vs {want}"
            );
        }
    }

    #[test]
    fn a_body_high_above_the_ground_has_no_pressure_cop() {
        let field = PressureField {
            alpha: 100.0,
            gamma: 30.0,
            min_pressure: 5e-4,
        };
        let (sphere, faces) = icosphere([0.0, 0.0, 1.3], 1.0, 2);
        let frame: Vec<f32> = sphere.iter().copied().chain([0.0]).collect();
        let samples = sample_surface(&sphere, &faces, 2_000, 3).expect("area");
        let surface = PressureSurface::new(&samples, &faces, sphere.len() / 3);
        // Lowest point 0.3 m up: largest pressure e^-9 < 5e-4.
        assert_eq!(surface.centre_of_pressure(&frame, &field, 0.3), None);
        // 0.2 m up: e^-6 = 2.5e-3 >= 5e-4, a CoP by the definition.
        let (low, faces) = icosphere([0.0, 0.0, 1.2], 1.0, 2);
        let frame: Vec<f32> = low.iter().copied().chain([0.0]).collect();
        let zmin = low
            .chunks_exact(3)
            .map(|p| f64::from(p[2]))
            .fold(f64::INFINITY, f64::min);
        let cop = PressureSurface::new(&samples, &faces, low.len() / 3)
            .centre_of_pressure(&frame, &field, zmin)
            .expect("pressure");
        let want = reference_cop(&low, &faces, &samples, &field);
        assert!(cop.distance(want) < 1e-6, "{cop} vs {want}");
    }
}
