//! The learner's per-edge loops, compiled a second time for AVX2 and chosen at run time.
//!
//! The loops use plain multiplies and adds (Rust never fuses them on its own), so the AVX2
//! build computes the same operations in the same order as the baseline build: the same bits,
//! four edges per instruction instead of two.

/// Below this many edges the per-edge loops run in one pass with their branch: two passes
/// (branch-free, then the few edges whose step is not small) pay off only for longer loops
/// (measured: n = 13 sweeps 5 % slower in two passes, n = 200 20 % faster).
pub(crate) const MIN_EDGES: usize = 32;

/// Run `f` in a function compiled for AVX2 when the CPU has it, else as it is. `f` is meant to
/// be a closure holding a loop: it is inlined into the AVX2 function and vectorised there.
#[inline(always)]
pub(crate) fn widest<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above (the standard library caches it).
        return unsafe { avx2(f) };
    }
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}
