//! Which vector extensions the CPU has, for the hot loops that are compiled twice: once for
//! the baseline target and once for AVX2 + FMA, chosen at run time (the answer is cached by
//! the standard library, so asking costs a load).

/// AVX2 and FMA are both present (x86-64-v3: every x86-64 CPU since 2013–2015).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn has_avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}
