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
    /// assert!((field.pressure(0.1) - (-3.0f64).exp()).abs() < 1e-15);
    /// ```
    #[inline(always)]
    pub fn pressure(&self, h_m: f64) -> f64 {
        let above = exp_non_positive(-self.gamma * h_m.max(0.0));
        let below = 1.0 - self.alpha * h_m;
        if h_m < 0.0 { below } else { above }
    }

    /// The height above which every pressure is below `min_pressure`: a frame
    /// whose lowest vertex is higher has no pressure CoP.
    pub fn cutoff_height_m(&self) -> f64 {
        (1.0 / self.min_pressure).ln() / self.gamma
    }
}

/// The pressure samples of one mesh, laid out for the per-frame loop: each
/// sample's three vertex indices and barycentric weights, side by side.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureSurface {
    corners: Vec<[u32; 3]>,
    weights: Vec<[f64; 3]>,
}

/// Samples handled per block: small enough for the stack, long enough to
/// vectorise the pressure arithmetic between the gathers.
const BLOCK: usize = 256;

impl PressureSurface {
    /// The samples on the mesh with `faces`. Samples must have been checked
    /// against the mesh ([`crate::sampling::validate_samples`]).
    pub fn new(samples: &[SurfaceSample], faces: &[Face]) -> Self {
        Self {
            corners: samples.iter().map(|s| faces[s.face as usize]).collect(),
            weights: samples.iter().map(|s| s.barycentric).collect(),
        }
    }

    /// Number of samples N_p.
    pub fn len(&self) -> usize {
        self.corners.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.corners.is_empty()
    }

    /// The CoP of one frame (flat `(V, 3)` positions, metres, flat ground
    /// z = 0), on the ground plane; `None` when the largest pressure is below
    /// `field.min_pressure` (the caller uses the projected CoM).
    /// `frame_zmin_m`, the frame's lowest vertex height, lets a frame high
    /// above the ground skip the samples (no sample is lower than it).
    pub fn centre_of_pressure(
        &self,
        frame: &[f32],
        field: &PressureField,
        frame_zmin_m: f64,
    ) -> Option<DVec2> {
        // 1 nm of slack for the rounding of barycentric combinations.
        if frame_zmin_m > field.cutoff_height_m() + 1e-9 {
            return None;
        }
        let mut sum = [0.0f64; 4];
        let mut sum_x = [0.0f64; 4];
        let mut sum_y = [0.0f64; 4];
        let mut max_rho = 0.0f64;
        let mut xs = [0.0f64; BLOCK];
        let mut ys = [0.0f64; BLOCK];
        let mut rho = [0.0f64; BLOCK];
        for (corners, weights) in self.corners.chunks(BLOCK).zip(self.weights.chunks(BLOCK)) {
            let n = corners.len();
            for k in 0..n {
                let [a, b, c] = corners[k].map(|v| v as usize * 3);
                let [wa, wb, wc] = weights[k];
                let coord = |axis: usize| {
                    wa * f64::from(frame[a + axis])
                        + wb * f64::from(frame[b + axis])
                        + wc * f64::from(frame[c + axis])
                };
                xs[k] = coord(0);
                ys[k] = coord(1);
                rho[k] = coord(2);
            }
            for r in &mut rho[..n] {
                *r = field.pressure(*r);
            }
            // Four interleaved accumulators: a fixed summation order (the
            // result does not depend on threads) without one long add chain.
            for k in 0..n {
                let lane = k & 3;
                sum[lane] += rho[k];
                sum_x[lane] += rho[k] * xs[k];
                sum_y[lane] += rho[k] * ys[k];
                max_rho = max_rho.max(rho[k]);
            }
        }
        if max_rho < field.min_pressure {
            return None;
        }
        let total = (sum[0] + sum[1]) + (sum[2] + sum[3]) + COP_DENOMINATOR_EPSILON;
        let x = (sum_x[0] + sum_x[1]) + (sum_x[2] + sum_x[3]);
        let y = (sum_y[0] + sum_y[1]) + (sum_y[2] + sum_y[3]);
        Some(DVec2::new(x / total, y / total))
    }
}
