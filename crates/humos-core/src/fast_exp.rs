//! `exp(x)` for `x <= 0` in f32, branch-free so that the pressure loop
//! vectorises eight samples at a time.
//!
//! libm's `exp` is a function call per point, and the CoP evaluates 20,000
//! points a frame. This is a Cody-Waite range reduction `x = k ln2 + r`,
//! `|r| <= ln2 / 2`, a degree-7 Taylor polynomial for `e^r` (truncation error
//! below 1.1e-8 relative) and `2^k` built from exponent bits. Relative error
//! against `f64::exp` is below 4e-7 on [-87, 0] (a few f32 ulp; tested below);
//! below -87 it returns 0 (the true value is under 2e-38).
//!
//! No crate offers this as a plain scalar function that the auto-vectoriser
//! can inline into our loop; SIMD crates (`wide`, `sleef`) would force their
//! lane types through the whole pressure loop or need nightly Rust.

/// ln(2) split so that `k * LN2_HI` is exact for |k| < 2^8.
const LN2_HI: f32 = 0.693_145_75;
const LN2_LO: f32 = 1.428_606_8e-6;
const INV_LN2: f32 = std::f32::consts::LOG2_E;
/// 1.5 * 2^23: adding and subtracting it rounds to the nearest integer.
const ROUND: f32 = 12_582_912.0;
/// 2^23.
const TWO_POW_23: f32 = 8_388_608.0;
/// Below this, e^x is under f32's smallest normal number: the result is 0.
const MIN_ARG: f32 = -87.0;

/// `e^x` for `x <= 0` (positive `x` is not supported and gives garbage).
#[inline(always)]
pub(crate) fn exp_non_positive(x: f32) -> f32 {
    let clamped = x.max(MIN_ARG);
    let k = (clamped * INV_LN2 + ROUND) - ROUND;
    let r = (clamped - k * LN2_HI) - k * LN2_LO;
    // Horner form of sum r^n / n!, n = 0..=7.
    let mut p = 1.0 / 5_040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // k is in [-126, 0]: 2^k is a normal number built from its exponent bits.
    // Adding 2^23 puts the biased exponent k + 127 in the low mantissa bits
    // and a shift moves it into place: no float-to-int conversion.
    let biased = (k + 127.0) + TWO_POW_23;
    let scale = f32::from_bits(biased.to_bits() << 23);
    let value = p * scale;
    if x < MIN_ARG { 0.0 } else { value }
}

#[cfg(test)]
mod tests {
    use super::exp_non_positive;

    #[test]
    fn matches_std_exp_to_a_few_ulp() {
        let mut worst = 0.0f64;
        for i in 0..=400_000 {
            let x = -87.0 * i as f32 / 400_000.0;
            let want = f64::from(x).exp();
            let got = f64::from(exp_non_positive(x));
            worst = worst.max(((got - want) / want).abs());
        }
        assert!(worst < 4e-7, "worst relative error {worst:e}");
        assert_eq!(exp_non_positive(0.0), 1.0);
        assert_eq!(exp_non_positive(-100.0), 0.0);
        assert_eq!(exp_non_positive(f32::NEG_INFINITY), 0.0);
    }
}
