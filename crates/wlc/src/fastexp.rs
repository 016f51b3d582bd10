//! A branch-free `exp` for the right-hand side's hot loop.
//!
//! Every stage of the integrator evaluates `x = exp(u)` for all n neurons, and libm's scalar
//! `exp` was 80 % of the right-hand side's time. This version (Cody–Waite reduction
//! `u = k ln2 + r`, |r| ≤ ln2/2, a degree-13 Taylor polynomial, `2^k` by exponent bits) has no
//! branches or calls, so the compiler vectorises the loop over neurons; its relative error is
//! below 5e-16 on the range the integrator uses (tested against `f64::exp`).

const LOG2E: f64 = std::f64::consts::LOG2_E;
const LN2_HI: f64 = 0.693_147_180_369_123_8;
const LN2_LO: f64 = 1.908_214_929_270_588e-10;
// 1.5 · 2^52: adding and subtracting it rounds to the nearest integer in SSE2 arithmetic.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// Inputs are clamped to this range: below, exp underflows far past any activity the network
/// can reach (x ≥ ε/(2n) on the limit cycle); above, the state would already be non-finite.
pub const RANGE: (f64, f64) = (-700.0, 700.0);

/// `e^u`, for u in [`RANGE`] (clamped outside).
///
/// ```
/// let v = wlc::fastexp::exp(-3.25);
/// assert!((v / (-3.25f64).exp() - 1.0).abs() < 5e-16);
/// ```
#[inline(always)]
pub fn exp(u: f64) -> f64 {
    let u = u.clamp(RANGE.0, RANGE.1);
    let t = u * LOG2E + ROUND;
    let k = t - ROUND;
    let r = (u - k * LN2_HI) - k * LN2_LO;
    // Taylor series of e^r to r^13/13!, Horner form.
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
    // 2^k from the integer k held in t's low mantissa bits (|k| ≤ 1010 keeps it normal); the
    // integer arithmetic on bits vectorises where a float-to-int conversion would not.
    let k_int = t.to_bits().wrapping_sub(ROUND.to_bits());
    p * f64::from_bits(k_int.wrapping_add(1023) << 52)
}

#[cfg(test)]
mod tests {
    #[test]
    fn matches_libm_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let mut u = -700.0;
        while u < 700.0 {
            let rel = (super::exp(u) / u.exp() - 1.0).abs();
            worst = worst.max(rel);
            u += 0.001_37;
        }
        assert!(worst < 5e-16, "relative error {worst:e}");
        assert_eq!(super::exp(0.0), 1.0);
        assert!(super::exp(-800.0) > 0.0);
    }
}
