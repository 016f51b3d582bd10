//! A branch-free `exp` for the right-hand side's hot loop.
//!
//! Every stage of the integrator evaluates `x = exp(u)` for all n neurons, and libm's scalar
//! `exp` was 80 % of the right-hand side's time. This version has no branches or calls, so the
//! compiler vectorises the loop over neurons: Cody–Waite reduction `u = k ln2 + r`,
//! |r| ≤ ln2/2, then a degree-11 polynomial for e^r (Chebyshev fit, truncation error 3e-18)
//! evaluated by Estrin's scheme — four levels of multiply-adds instead of Horner's eleven, so
//! the loop is bound by throughput rather than by the latency of one long chain — and `2^k`
//! by exponent bits. Relative error below 7e-16 (3 ulp) on the range the integrator uses (tested
//! against `f64::exp`). [`exp_fused`] is the same with fused multiply-adds, for CPUs that have
//! them (the right-hand side picks it at run time).

const LOG2E: f64 = std::f64::consts::LOG2_E;
const LN2_HI: f64 = 0.693_147_180_369_123_8;
const LN2_LO: f64 = 1.908_214_929_270_588e-10;
// 1.5 · 2^52: adding and subtracting it rounds to the nearest integer in SSE2 arithmetic.
const ROUND: f64 = 6_755_399_441_055_744.0;
// e^r ≈ Σ C[j] r^j on |r| ≤ ln2/2: the degree-11 Chebyshev fit (max error 3.2e-18).
const C: [f64; 12] = [
    1.0,
    1.0,
    0.500_000_000_000_001_9,
    0.166_666_666_666_666_8,
    0.041_666_666_666_488_1,
    0.008_333_333_333_319_601,
    0.001_388_888_895_231_477_5,
    0.000_198_412_698_900_471_13,
    2.480_148_548_232_849_4e-5,
    2.755_724_091_857_897e-6,
    2.763_263_963_904_103e-7,
    2.511_003_760_596_377_7e-8,
];
/// Inputs are clamped to this range: below, exp underflows far past any activity the network
/// can reach (x ≥ ε/(2n) on the limit cycle); above, the state would already be non-finite.
pub const RANGE: (f64, f64) = (-700.0, 700.0);

/// `e^u`, for u in [`RANGE`] (clamped outside).
///
/// ```
/// let v = wlc::fastexp::exp(-3.25);
/// assert!((v / (-3.25f64).exp() - 1.0).abs() < 7e-16);
/// ```
#[inline(always)]
pub fn exp(u: f64) -> f64 {
    exp_with::<false>(u)
}

/// [`exp`] with fused multiply-adds: fast where the CPU has FMA (call it from code compiled
/// for that feature), a slow library call where it has not.
///
/// ```
/// let v = wlc::fastexp::exp_fused(2.5);
/// assert!((v / 2.5f64.exp() - 1.0).abs() < 7e-16);
/// ```
#[inline(always)]
pub fn exp_fused(u: f64) -> f64 {
    exp_with::<true>(u)
}

#[inline(always)]
fn exp_with<const FUSED: bool>(u: f64) -> f64 {
    exp_pair::<FUSED>(u).0
}

/// `(e^u, e^-u)` from one range reduction: with `p(r) = E(r²) + r·O(r²)` split into its even
/// and odd parts, `e^-r ≈ E − r·O` costs two multiply-adds more than `e^r` alone (and no
/// division, the slowest vector instruction).
#[inline(always)]
fn exp_pair<const FUSED: bool>(u: f64) -> (f64, f64) {
    let fma = crate::simd::mul_add::<FUSED>;
    let u = u.clamp(RANGE.0, RANGE.1);
    let t = u * LOG2E + ROUND;
    let k = t - ROUND;
    let r = fma(-k, LN2_LO, fma(-k, LN2_HI, u));
    // Estrin in s = r²: pairs in s, then pairs of pairs in s², s⁴.
    let s = r * r;
    let s2 = s * s;
    let s4 = s2 * s2;
    let even = fma(
        fma(C[10], s, C[8]),
        s4,
        fma(fma(C[6], s, C[4]), s2, fma(C[2], s, C[0])),
    );
    let odd = fma(
        fma(C[11], s, C[9]),
        s4,
        fma(fma(C[7], s, C[5]), s2, fma(C[3], s, C[1])),
    );
    let plus = fma(r, odd, even);
    let minus = fma(-r, odd, even);
    // 2^±k from the integer k held in t's low mantissa bits (|k| ≤ 1010 keeps both normal);
    // the integer arithmetic on bits vectorises where a float-to-int conversion would not.
    let k_int = t.to_bits().wrapping_sub(ROUND.to_bits());
    let up = f64::from_bits(k_int.wrapping_add(1023) << 52);
    let down = f64::from_bits(1023u64.wrapping_sub(k_int) << 52);
    (plus * up, minus * down)
}

/// Write `e^u` into `x` and `scale · e^-u` into `inv`, elementwise, and return `Σ x`
/// (summed as in [`exp_and_sum`]). The right-hand side in log-coordinates needs both: `x`
/// for the inhibition, `ε/x` for the constant input.
///
/// ```
/// let u = [0.5, -2.0];
/// let (mut x, mut inv) = ([0.0; 2], [0.0; 2]);
/// let total = wlc::fastexp::exp_pair_and_sum::<false>(&u, &mut x, &mut inv, 1e-3);
/// assert!((inv[1] / (1e-3 * 2.0f64.exp()) - 1.0).abs() < 7e-16);
/// assert!((total - x[0] - x[1]).abs() < 1e-16);
/// ```
#[inline(always)]
pub fn exp_pair_and_sum<const FUSED: bool>(
    u: &[f64],
    x: &mut [f64],
    inv: &mut [f64],
    scale: f64,
) -> f64 {
    let n = x.len();
    let (u, inv) = (&u[..n], &mut inv[..n]);
    for i in 0..n {
        let (up, down) = exp_pair::<FUSED>(u[i]);
        x[i] = up;
        inv[i] = scale * down;
    }
    sum8(x)
}

/// `Σ x` over eight interleaved partial sums, added pairwise: vectorises, is not bound by the
/// latency of one chain of additions, and its order is fixed by the code, so the result does
/// not depend on the width of the vector registers.
#[inline(always)]
fn sum8(x: &[f64]) -> f64 {
    const LANES: usize = 8;
    let mut partial = [0.0f64; LANES];
    let chunks = x.chunks_exact(LANES);
    let tail: f64 = chunks.remainder().iter().sum();
    for c in chunks {
        for l in 0..LANES {
            partial[l] += c[l];
        }
    }
    let [a, b, c, d, e, f, g, h] = partial;
    (((a + b) + (c + d)) + ((e + f) + (g + h))) + tail
}

/// Write `e^u` into `x` elementwise and return `Σ x`; `FUSED` selects [`exp_fused`] over
/// [`exp`].
///
/// ```
/// let u = [0.0, -1.0, 1.0];
/// let mut x = [0.0; 3];
/// let total = wlc::fastexp::exp_and_sum::<false>(&u, &mut x);
/// assert!((total - (1.0 + (-1.0f64).exp() + 1.0f64.exp())).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn exp_and_sum<const FUSED: bool>(u: &[f64], x: &mut [f64]) -> f64 {
    for (xi, &ui) in x.iter_mut().zip(u) {
        *xi = exp_with::<FUSED>(ui);
    }
    sum8(x)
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
        assert!(worst < 7e-16, "relative error {worst:e}");
        let mut worst_fused: f64 = 0.0;
        let mut u = -700.0;
        while u < 700.0 {
            worst_fused = worst_fused.max((super::exp_fused(u) / u.exp() - 1.0).abs());
            u += 0.001_37;
        }
        assert!(worst_fused < 7e-16, "fused: relative error {worst_fused:e}");
        let mut worst_inverse: f64 = 0.0;
        let mut u = -700.0;
        while u < 700.0 {
            let (up, down) = super::exp_pair::<true>(u);
            worst_inverse = worst_inverse.max((down * u.exp() - 1.0).abs());
            assert_eq!(up, super::exp_fused(u));
            u += 0.001_37;
        }
        assert!(
            worst_inverse < 7e-16,
            "e^-u: relative error {worst_inverse:e}"
        );
        assert_eq!(super::exp(0.0), 1.0);
        assert!(super::exp(-800.0) > 0.0);
    }
}
