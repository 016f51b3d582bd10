//! Which vector extensions the CPU has, for the hot loops that are compiled more than once —
//! for the baseline target, for AVX2 + FMA, and for AVX-512 — and chosen at run time (the
//! standard library caches the answer, so asking costs a load).
//!
//! The AVX2 and AVX-512 builds run the same operations in the same order (fused
//! multiply-adds in both), so they give the same numbers bit for bit; the baseline build
//! rounds each product separately and differs from them in the last bits.

/// The build of a hot loop to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Level {
    /// The baseline target (SSE2 on x86-64), no fused multiply-adds.
    Baseline,
    /// AVX2 + FMA (x86-64-v3: every x86-64 CPU since 2013–2015).
    #[cfg(target_arch = "x86_64")]
    Avx2Fma,
    /// AVX-512F + FMA, for long vectors only: below [`AVX512_MIN_LEN`] neurons the wider
    /// registers mostly hold remainders, and the AVX2 build was faster (measured, n = 13).
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

/// Shortest state for which the AVX-512 build is chosen.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) const AVX512_MIN_LEN: usize = 64;

/// The fastest build this CPU runs for a state of `n` neurons.
#[inline(always)]
pub(crate) fn level(n: usize) -> Level {
    #[cfg(target_arch = "x86_64")]
    {
        use std::is_x86_feature_detected as has;
        if has!("avx2") && has!("fma") {
            if n >= AVX512_MIN_LEN && has!("avx512f") {
                return Level::Avx512;
            }
            return Level::Avx2Fma;
        }
    }
    let _ = n;
    Level::Baseline
}

/// `a · b + c`: one rounding when `FUSED` (the AVX2 and AVX-512 builds, compiled with FMA),
/// two otherwise (the baseline build, where a fused multiply-add would be a library call).
#[inline(always)]
pub(crate) fn mul_add<const FUSED: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FUSED { a.mul_add(b, c) } else { a * b + c }
}
