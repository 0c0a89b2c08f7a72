//! glTF animation samplers evaluated at any time (glTF 2.0 spec, section
//! "Animations" and its Appendix C "Interpolation").
//!
//! - Before the first keyframe a sampler holds its first value, after the
//!   last its last one.
//! - `STEP`: the value of the last keyframe at or before t.
//! - `LINEAR`: component-wise linear interpolation; rotations (unit
//!   quaternions, x y z w) are spherically interpolated along the shorter
//!   arc (`slerp`).
//! - `CUBICSPLINE`: each keyframe holds (in-tangent a, value v, out-tangent
//!   b); between keys k and k+1, with td = t_{k+1} - t_k and
//!   s = (t - t_k) / td, the value is
//!   `(2s^3 - 3s^2 + 1) v_k + td (s^3 - 2s^2 + s) b_k + (-2s^3 + 3s^2) v_{k+1} + td (s^3 - s^2) a_{k+1}`;
//!   rotations are normalised afterwards.
//!
//! Times are seconds (f64); values are f64 components, `width` per keyframe
//! (3 translation or scale, 4 rotation, the target count for morph weights).

/// How a sampler interpolates between keyframes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Hold the previous keyframe's value.
    Step,
    /// Linear (slerp for rotations).
    Linear,
    /// Cubic Hermite spline with per-key tangents.
    CubicSpline,
}

/// One animation sampler: keyframe times and their values.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler {
    /// Keyframe times (seconds), strictly increasing in a valid file.
    pub times: Vec<f64>,
    /// Keyframe values, `width` per key (three blocks of `width` per key,
    /// in-tangent, value, out-tangent, for [`Interpolation::CubicSpline`]).
    pub values: Vec<f64>,
    /// Components per value.
    pub width: usize,
    /// The interpolation.
    pub interpolation: Interpolation,
    /// Values are unit quaternions (x, y, z, w): slerp, and renormalise.
    pub rotation: bool,
}

impl Sampler {
    /// The sampler's value at time `t` (seconds), `width` components.
    ///
    /// ```
    /// use humos_io::gltf_motion::sampling::{Interpolation, Sampler};
    /// let s = Sampler {
    ///     times: vec![0.0, 2.0],
    ///     values: vec![0.0, 0.0, 0.0, 4.0, 2.0, -2.0],
    ///     width: 3,
    ///     interpolation: Interpolation::Linear,
    ///     rotation: false,
    /// };
    /// assert_eq!(s.sample(0.5), vec![1.0, 0.5, -0.5]);
    /// ```
    pub fn sample(&self, t: f64) -> Vec<f64> {
        let w = self.width;
        let n = self.times.len();
        let per_key = if self.interpolation == Interpolation::CubicSpline {
            3 * w
        } else {
            w
        };
        // The value (not the tangents) of key k.
        let value = |k: usize| -> &[f64] {
            let start = k * per_key
                + if self.interpolation == Interpolation::CubicSpline {
                    w
                } else {
                    0
                };
            &self.values[start..start + w]
        };
        if n == 0 || self.values.len() < n * per_key {
            return vec![0.0; w];
        }
        if n == 1 || t <= self.times[0] {
            return self.finish(value(0).to_vec());
        }
        if t >= self.times[n - 1] {
            return self.finish(value(n - 1).to_vec());
        }
        // The last key at or before t.
        let k = self.times.partition_point(|&x| x <= t).saturating_sub(1);
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let td = t1 - t0;
        let s = if td > 0.0 { (t - t0) / td } else { 0.0 };
        let out = match self.interpolation {
            Interpolation::Step => value(k).to_vec(),
            Interpolation::Linear if self.rotation => slerp(value(k), value(k + 1), s).to_vec(),
            Interpolation::Linear => value(k)
                .iter()
                .zip(value(k + 1))
                .map(|(a, b)| a + (b - a) * s)
                .collect(),
            Interpolation::CubicSpline => {
                let out_tangent = &self.values[k * per_key + 2 * w..k * per_key + 3 * w];
                let in_tangent = &self.values[(k + 1) * per_key..(k + 1) * per_key + w];
                let (s2, s3) = (s * s, s * s * s);
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                (0..w)
                    .map(|i| {
                        h00 * value(k)[i]
                            + td * h10 * out_tangent[i]
                            + h01 * value(k + 1)[i]
                            + td * h11 * in_tangent[i]
                    })
                    .collect()
            }
        };
        self.finish(out)
    }

    /// Renormalises rotations; other values pass through.
    fn finish(&self, mut v: Vec<f64>) -> Vec<f64> {
        if self.rotation {
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > 0.0 && norm.is_finite() {
                v.iter_mut().for_each(|x| *x /= norm);
            } else {
                v = vec![0.0, 0.0, 0.0, 1.0];
            }
        }
        v
    }
}

/// Spherical linear interpolation of unit quaternions `a` and `b` (x, y,
/// z, w) at `s` in [0, 1], along the shorter arc; nearly parallel
/// quaternions are interpolated linearly and renormalised.
///
/// ```
/// use humos_io::gltf_motion::sampling::slerp;
/// // Halfway between identity and 90 deg about z is 45 deg about z.
/// let h = std::f64::consts::FRAC_1_SQRT_2;
/// let q = slerp(&[0.0, 0.0, 0.0, 1.0], &[0.0, 0.0, h, h], 0.5);
/// let half = (std::f64::consts::PI / 8.0).sin_cos();
/// assert!((q[2] - half.0).abs() < 1e-12 && (q[3] - half.1).abs() < 1e-12);
/// ```
pub fn slerp(a: &[f64], b: &[f64], s: f64) -> [f64; 4] {
    let mut dot: f64 = (0..4).map(|i| a[i] * b[i]).sum();
    let mut b = [b[0], b[1], b[2], b[3]];
    if dot < 0.0 {
        dot = -dot;
        b = b.map(|x| -x);
    }
    let (wa, wb) = if dot > 0.9995 {
        (1.0 - s, s)
    } else {
        let theta = dot.clamp(-1.0, 1.0).acos();
        let sin = theta.sin();
        (((1.0 - s) * theta).sin() / sin, (s * theta).sin() / sin)
    };
    let mut q = [0.0; 4];
    for i in 0..4 {
        q[i] = wa * a[i] + wb * b[i];
    }
    let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm > 0.0 {
        q.iter_mut().for_each(|x| *x /= norm);
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    fn sampler(times: &[f64], values: &[f64], width: usize, i: Interpolation) -> Sampler {
        Sampler {
            times: times.to_vec(),
            values: values.to_vec(),
            width,
            interpolation: i,
            rotation: false,
        }
    }

    #[test]
    fn linear_interpolates_and_clamps() {
        let s = sampler(
            &[1.0, 2.0, 4.0],
            &[0.0, 10.0, 30.0],
            1,
            Interpolation::Linear,
        );
        assert!(close(&s.sample(0.0), &[0.0])); // before the first key
        assert!(close(&s.sample(1.25), &[2.5]));
        assert!(close(&s.sample(3.0), &[20.0])); // halfway through [2, 4]
        assert!(close(&s.sample(9.0), &[30.0])); // after the last key
    }

    #[test]
    fn step_holds_the_previous_key() {
        let s = sampler(&[0.0, 1.0, 2.0], &[5.0, 7.0, 9.0], 1, Interpolation::Step);
        assert!(close(&s.sample(0.99), &[5.0]));
        assert!(close(&s.sample(1.0), &[7.0]));
        assert!(close(&s.sample(1.5), &[7.0]));
        assert!(close(&s.sample(2.5), &[9.0]));
    }

    #[test]
    fn cubic_spline_is_hermite_with_scaled_tangents() {
        // Keys at t = 0 and t = 2: v0 = 1, out-tangent b0 = 3; v1 = 5,
        // in-tangent a1 = -1 (per-key layout: a, v, b).
        let s = sampler(
            &[0.0, 2.0],
            &[9.0, 1.0, 3.0, -1.0, 5.0, 9.0],
            1,
            Interpolation::CubicSpline,
        );
        // s = 0.5: h00 = 0.5, h10 = 0.125, h01 = 0.5, h11 = -0.125, td = 2:
        // 0.5*1 + 2*0.125*3 + 0.5*5 + 2*(-0.125)*(-1) = 0.5 + 0.75 + 2.5 + 0.25 = 4.
        assert!(close(&s.sample(1.0), &[4.0]));
        // s = 0.25: h00 = 0.84375, h10 = 0.140625, h01 = 0.15625, h11 = -0.046875:
        // 0.84375 + 2*0.140625*3 + 0.15625*5 + 2*(-0.046875)*(-1) = 2.5625.
        assert!(close(&s.sample(0.5), &[2.5625]));
        // Ends hold the values, not the tangents.
        assert!(close(&s.sample(-1.0), &[1.0]));
        assert!(close(&s.sample(3.0), &[5.0]));
    }

    #[test]
    fn rotations_slerp_along_the_shorter_arc() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // Identity to 90 deg about x, but the second key stored negated:
        // the shorter arc still gives 30 deg about x at one third.
        let s = Sampler {
            times: vec![0.0, 3.0],
            values: vec![0.0, 0.0, 0.0, 1.0, -h, 0.0, 0.0, -h],
            width: 4,
            interpolation: Interpolation::Linear,
            rotation: true,
        };
        let (sin, cos) = (std::f64::consts::PI / 12.0).sin_cos(); // half of 30 deg
        assert!(close(&s.sample(1.0), &[sin, 0.0, 0.0, cos]));
    }

    #[test]
    fn cubic_rotations_are_normalised() {
        let s = Sampler {
            times: vec![0.0, 1.0],
            values: vec![
                0.0, 0.0, 0.0, 0.0, /**/ 0.0, 0.0, 0.0, 1.0, /**/ 0.0, 0.0, 0.0,
                0.0, //
                0.0, 0.0, 0.0, 0.0, /**/ 0.0, 1.0, 0.0, 0.0, /**/ 0.0, 0.0, 0.0, 0.0,
            ],
            width: 4,
            interpolation: Interpolation::CubicSpline,
            rotation: true,
        };
        // Zero tangents, s = 0.5: 0.5 * (0,0,0,1) + 0.5 * (0,1,0,0), normalised.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!(close(&s.sample(0.5), &[0.0, h, 0.0, h]));
    }
}
