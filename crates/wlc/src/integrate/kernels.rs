//! The loops over neurons that a Runge–Kutta step is made of, written so that each is one
//! straight, vectorisable pass: the number of terms is a const generic, so the inner sum is
//! unrolled, and `FUSED` selects fused multiply-adds for builds on CPUs that have them.

use crate::simd::mul_add;

/// The stage slices `ks[idx[m]]`, each cut to length `n` (which lets the compiler drop the
/// bounds checks inside the loops).
#[inline(always)]
pub(super) fn views<'a, const M: usize>(
    ks: &'a [Vec<f64>],
    idx: &[usize; M],
    n: usize,
) -> [&'a [f64]; M] {
    std::array::from_fn(|m| &ks[idx[m]][..n])
}

/// `Σ_m a_m k_m[i]`.
#[inline(always)]
fn dot<const FUSED: bool, const M: usize>(a: &[f64; M], ks: &[&[f64]; M], i: usize) -> f64 {
    let mut acc = a[0] * ks[0][i];
    for m in 1..M {
        acc = mul_add::<FUSED>(a[m], ks[m][i], acc);
    }
    acc
}

/// `out = base + h Σ_m a_m k_m`.
#[inline(always)]
pub(super) fn combine<const FUSED: bool, const M: usize>(
    out: &mut [f64],
    base: &[f64],
    h: f64,
    a: &[f64; M],
    ks: [&[f64]; M],
) {
    let n = out.len();
    let base = &base[..n];
    for i in 0..n {
        out[i] = mul_add::<FUSED>(h, dot::<FUSED, M>(a, &ks, i), base[i]);
    }
}

/// `out = h Σ_m a_m k_m`.
#[inline(always)]
pub(super) fn weighted<const FUSED: bool, const M: usize>(
    out: &mut [f64],
    h: f64,
    a: &[f64; M],
    ks: [&[f64]; M],
) {
    for (i, o) in out.iter_mut().enumerate() {
        *o = h * dot::<FUSED, M>(a, &ks, i);
    }
}

/// The reciprocal error scale of each neuron, `1 / (atol + rtol · max(|u|, |u_new|))`.
#[inline(always)]
pub(super) fn inverse_error_scale(out: &mut [f64], u: &[f64], u_new: &[f64], atol: f64, rtol: f64) {
    let n = out.len();
    let (u, u_new) = (&u[..n], &u_new[..n]);
    for i in 0..n {
        out[i] = 1.0 / (atol + rtol * u[i].abs().max(u_new[i].abs()));
    }
}

/// `Σ_i (Σ_m e_m k_m[i] · inv_scale[i])²`, the combination first written to `scratch`;
/// over four interleaved partial sums, so both passes vectorise.
#[inline(always)]
pub(super) fn scaled_square_sum<const FUSED: bool, const M: usize>(
    scratch: &mut [f64],
    inv_scale: &[f64],
    e: &[f64; M],
    ks: [&[f64]; M],
) -> f64 {
    let n = inv_scale.len();
    let scratch = &mut scratch[..n];
    for (i, s) in scratch.iter_mut().enumerate() {
        *s = dot::<FUSED, M>(e, &ks, i) * inv_scale[i];
    }
    let mut partial = [0.0f64; 4];
    let chunks = scratch.chunks_exact(4);
    let tail: f64 = chunks.remainder().iter().map(|r| r * r).sum();
    for c in chunks {
        for l in 0..4 {
            partial[l] = mul_add::<FUSED>(c[l], c[l], partial[l]);
        }
    }
    ((partial[0] + partial[1]) + (partial[2] + partial[3])) + tail
}
