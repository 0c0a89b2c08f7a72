//! `exp(x)` for `x <= 0`, branch-free so that the pressure loop vectorises.
//!
//! libm's `exp` is a function call per point, and the CoP evaluates 20,000
//! points a frame; this is a Cody-Waite range reduction `x = k ln2 + r`,
//! `|r| <= ln2 / 2`, a degree-13 Taylor polynomial for `e^r` (truncation error
//! below 2e-17 relative) and `2^k` built from its bits. Relative error against
//! `f64::exp` is below 4e-16 on [-708, 0] (tested); below -708 it returns 0
//! (the true value is under 3e-308). No crate offers this as a plain scalar
//! function the auto-vectoriser can inline; SIMD crates (`wide`) would force
//! their lane types through the whole pressure loop.

const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
const INV_LN2: f64 = std::f64::consts::LOG2_E;
/// 1.5 * 2^52: adding and subtracting it rounds to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// `e^x` for `x <= 0` (positive `x` is not supported and gives garbage).
#[inline(always)]
pub(crate) fn exp_non_positive(x: f64) -> f64 {
    let clamped = x.max(-708.0);
    let k = (clamped * INV_LN2 + ROUND) - ROUND;
    let r = (clamped - k * LN2_HI) - k * LN2_LO;
    // Horner form of sum r^n / n!, n = 0..=13.
    let mut p = 1.0 / 6_227_020_800.0;
    p = p * r + 1.0 / 479_001_600.0;
    p = p * r + 1.0 / 39_916_800.0;
    p = p * r + 1.0 / 3_628_800.0;
    p = p * r + 1.0 / 362_880.0;
    p = p * r + 1.0 / 40_320.0;
    p = p * r + 1.0 / 5_040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // k is in [-1022, 0]: 2^k is a normal number built from its exponent bits.
    let scale = f64::from_bits(((k as i64 + 1023) as u64) << 52);
    let value = p * scale;
    if x < -708.0 { 0.0 } else { value }
}

#[cfg(test)]
mod tests {
    use super::exp_non_positive;

    #[test]
    fn matches_std_exp_to_a_few_ulp() {
        let mut worst = 0.0f64;
        for i in 0..=200_000 {
            let x = -708.0 * f64::from(i) / 200_000.0;
            let want = x.exp();
            let got = exp_non_positive(x);
            worst = worst.max(((got - want) / want).abs());
        }
        assert!(worst < 4e-16, "worst relative error {worst:e}");
        assert_eq!(exp_non_positive(0.0), 1.0);
        assert_eq!(exp_non_positive(-800.0), 0.0);
        assert_eq!(exp_non_positive(f64::NEG_INFINITY), 0.0);
    }
}
