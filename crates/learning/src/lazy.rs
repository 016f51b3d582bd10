//! The timing rule and the edge regression of a quiescent edge, in closed form.
//!
//! When neither neuron of the edge `j → i = σ(j)` is integrated in full, both follow the
//! teacher's quiescent law, `x = L0 + a L1 + b L2` with `L_r = ε^{r+1} Y_r` shared by every
//! neuron and `(a, b)` the neuron's constants ([`wlc::QuiescentLaw`]). Every per-step quantity
//! of the timing rule (`∫p`, `∫G − Δx_i`, see [`crate::timing`]) is then a fixed linear
//! combination, with the edge's coefficients, of nine shared step increments:
//!
//! - `u_r = ∫_trap L_r (1 − 2Σx) − ΔL_r` (`r = 0, 1, 2`; `u0` also holds the `+ε` of G),
//! - `v_rs = ∫_trap L_r L_s` (`r ≤ s`).
//!
//! Their running sums `Z` over the interval, and trapezoid sums of `Z` and of products of `Z`,
//! are kept once for all edges (O(1) per sample); a quiescent edge is brought up to
//! date from two snapshots of them, only when it becomes active again or the interval ends.
//!
//! # What is exact and what is expanded
//! Over a quiescent run from sample m, with `P = ∫p` and `A = Σ(∫G − Δx_i)` from m, the
//! composed exponential-trapezoid steps give exactly `γ = e^{−P} (γ_m + Σ_k da_k e^{P̄_k})`
//! (`P̄_k` the mid-step value, up to a factor `1 + dp_k²/24`). P and A are exact linear
//! combinations of `ΔZ`. The run's `P` is at most ε² times its length (2e-4 over a whole
//! 1000-neuron period at ε = 1e-4), so `e^{P̄}` is expanded to first order: the cross term
//! `X = Σ da_k P̄_k` comes from shared sums `C = Σ Δu Z̄` of the leading increments (`u0, u1,
//! u2, v00, v01`, with which `da` and `p` are exact to O(ε²) relative). The regression's
//! trapezoid sums of `g = γ − shift` and `F = 1 − e^{−P}` need `γ_k` at every sample of the
//! run: `γ_m + A − γ_m P + X − AP + γ_m P²/2`, with the second-order products from the shared
//! sums of products of the leading `Z`.
//!
//! Neglected: third order in the run's `(P, A)` and the O(ε²) part of the second-order terms,
//! about `P² A`: 3e-12 in γ over a whole 1000-neuron period, against the sample-by-sample rule
//! (the unit test below); on 20–60-neuron teachers the learner fed sparse samples matches the
//! one fed full vectors to 3e-13 relative in γ (`tests/sparse.rs`).

// Loops index several per-basis arrays at once by the basis number: clearer than zips.
#![allow(clippy::needless_range_loop)]

/// The nine step increments, in this order: `u0, u1, u2, v00, v01, v02, v11, v12, v22`.
pub(crate) const BASIS: usize = 9;
/// `(r, s)` of `v_rs`, in basis order from index 3.
const V_PAIRS: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
/// The increments the second-order terms use (basis indices): `u0, u1, u2, v00, v01`, with
/// which `da` and `p` are exact to O(ε²) relative.
const LEAD: [usize; 5] = [0, 1, 2, 3, 4];
const NL: usize = LEAD.len();
/// Of those, the ones `p` has: `v00, v01` (positions in `LEAD`).
const LEAD_P: [usize; 2] = [3, 4];
/// Number of pairs `a ≤ b` of `LEAD` entries.
const NPAIRS: usize = NL * (NL + 1) / 2;

/// Index of the pair `(a, b)` (either order) of `LEAD` positions.
const fn pair(a: usize, b: usize) -> usize {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    a * NL - a * (a + 1) / 2 + b
}

/// Running sums over the interval, shared by all edges.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Sums {
    /// `Z_q`: the increments summed.
    z: [f64; BASIS],
    /// Trapezoid sums of `Z_q` over the samples.
    tz: [f64; BASIS],
    /// `C_{q,b} = Σ Δ(lead q) · Z̄_b` (mid-step `Z_b`, `b` in `LEAD_P`).
    c: [[f64; 2]; NL],
    /// Trapezoid sums of `C`.
    tc: [[f64; 2]; NL],
    /// Trapezoid sums of `Z_a Z_b` over the pairs of `LEAD`.
    tzz: [f64; NPAIRS],
    /// Time covered.
    w: f64,
}

impl Default for Sums {
    fn default() -> Self {
        Self {
            z: [0.0; BASIS],
            tz: [0.0; BASIS],
            c: [[0.0; 2]; NL],
            tc: [[0.0; 2]; NL],
            tzz: [0.0; NPAIRS],
            w: 0.0,
        }
    }
}

/// `[L0, L1, L2]` of a law: `L_r = ε^{r+1} Y_r`.
pub(crate) fn law_terms(law: &wlc::QuiescentLaw) -> [f64; 3] {
    let e = law.epsilon;
    let [y0, y1, y2] = law.y;
    [e * y0, e * e * y1, e * e * e * y2]
}

impl Sums {
    /// Add the step of length `h` from a sample with law terms `la` and `Σx = sa` to one with
    /// `lb`, `sb`.
    pub(crate) fn step(
        &mut self,
        h: f64,
        epsilon: f64,
        la: [f64; 3],
        sa: f64,
        lb: [f64; 3],
        sb: f64,
    ) {
        let half = 0.5 * h;
        let (ga, gb) = (1.0 - 2.0 * sa, 1.0 - 2.0 * sb);
        let mut d = [0.0; BASIS];
        for r in 0..3 {
            d[r] = half * (la[r] * ga + lb[r] * gb) - (lb[r] - la[r]);
        }
        d[0] += h * epsilon;
        for (k, &(r, s)) in V_PAIRS.iter().enumerate() {
            d[3 + k] = half * (la[r] * la[s] + lb[r] * lb[s]);
        }
        let (z_old, c_old) = (self.z, self.c);
        for q in 0..BASIS {
            self.z[q] += d[q];
            self.tz[q] += half * (z_old[q] + self.z[q]);
        }
        let mid = LEAD_P.map(|b| 0.5 * (z_old[LEAD[b]] + self.z[LEAD[b]]));
        for q in 0..NL {
            for b in 0..2 {
                self.c[q][b] += d[LEAD[q]] * mid[b];
                self.tc[q][b] += half * (c_old[q][b] + self.c[q][b]);
            }
        }
        for a in 0..NL {
            for b in a..NL {
                let (qa, qb) = (LEAD[a], LEAD[b]);
                self.tzz[pair(a, b)] += half * (z_old[qa] * z_old[qb] + self.z[qa] * self.z[qb]);
            }
        }
        self.w += h;
    }

    /// True when no time passed between the two.
    pub(crate) fn same_time(&self, other: &Sums) -> bool {
        self.w == other.w
    }
}

/// One edge's coefficients on the basis: `π` of `p = x_i x_j` on the `v`s, `κ` of
/// `G − x_i'` on all nine.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Coefficients {
    pi: [f64; 6],
    kappa: [f64; BASIS],
}

impl Coefficients {
    /// The edge from neuron j (constants `aj, bj`) to i (constants `ai, bi`).
    pub(crate) fn new(ai: f64, bi: f64, aj: f64, bj: f64) -> Self {
        let (ci, cj) = ([1.0, ai, bi], [1.0, aj, bj]);
        let mut out = Self::default();
        out.kappa[..3].copy_from_slice(&ci);
        for (k, &(r, s)) in V_PAIRS.iter().enumerate() {
            // x_i x_j and x_i² on L_r L_s.
            let (p, sq) = if r == s {
                (ci[r] * cj[r], ci[r] * ci[r])
            } else {
                (ci[r] * cj[s] + ci[s] * cj[r], 2.0 * ci[r] * ci[s])
            };
            out.pi[k] = p;
            // G − x_i' = x_i(1 − 2Σx) + ε − x_i' + x_i² + 2 x_i x_j.
            out.kappa[3 + k] = sq + 2.0 * p;
        }
        out
    }

    /// `κ` on `LEAD`.
    fn lead(&self) -> [f64; NL] {
        LEAD.map(|q| self.kappa[q])
    }

    /// `π` on `LEAD_P`.
    fn lead_p(&self) -> [f64; 2] {
        LEAD_P.map(|b| self.pi[LEAD[b] - 3])
    }
}

/// What a quiescent run did to one edge.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Run {
    /// γ at the run's end.
    pub gamma: f64,
    /// `∫p` over the run.
    pub delta_p: f64,
}

/// γ at `to` of an edge that was quiescent since `from`, where it had `gamma`.
pub(crate) fn advance(coef: &Coefficients, from: &Sums, to: &Sums, gamma: f64) -> Run {
    let dz: [f64; BASIS] = std::array::from_fn(|q| to.z[q] - from.z[q]);
    let delta_p: f64 = (0..6).map(|k| coef.pi[k] * dz[3 + k]).sum();
    let drive: f64 = (0..BASIS).map(|q| coef.kappa[q] * dz[q]).sum();
    let (lead, lead_p) = (coef.lead(), coef.lead_p());
    let mut cross = 0.0;
    for q in 0..NL {
        for b in 0..2 {
            let zb = from.z[LEAD[LEAD_P[b]]];
            cross += lead[q] * lead_p[b] * ((to.c[q][b] - from.c[q][b]) - zb * dz[LEAD[q]]);
        }
    }
    Run {
        gamma: (-delta_p).exp() * (gamma + drive + cross),
        delta_p,
    }
}

/// The trapezoid sums `Σw g, Σw F, Σw g², Σw F², Σw gF` over a quiescent run from `from` to
/// `to` of an edge that had `gamma` (shifted value `g`, regressor `f`) at its start.
pub(crate) fn regression_sums(
    coef: &Coefficients,
    from: &Sums,
    to: &Sums,
    gamma: f64,
    g: f64,
    f: f64,
) -> [f64; 5] {
    let w = to.w - from.w;
    // Trapezoid sums over the run of Z_q − Z_q(m).
    let tdz: [f64; BASIS] = std::array::from_fn(|q| (to.tz[q] - from.tz[q]) - from.z[q] * w);
    let t_p: f64 = (0..6).map(|k| coef.pi[k] * tdz[3 + k]).sum();
    let t_a: f64 = (0..BASIS).map(|q| coef.kappa[q] * tdz[q]).sum();
    // Trapezoid sums of ζ_a ζ_b, ζ = Z − Z(m), over the pairs of LEAD.
    let mut t_zz = [0.0; NPAIRS];
    for a in 0..NL {
        for b in a..NL {
            let (qa, qb) = (LEAD[a], LEAD[b]);
            t_zz[pair(a, b)] = (to.tzz[pair(a, b)] - from.tzz[pair(a, b)])
                - from.z[qb] * (to.tz[qa] - from.tz[qa])
                - from.z[qa] * (to.tz[qb] - from.tz[qb])
                + from.z[qa] * from.z[qb] * w;
        }
    }
    let (lead, lead_p) = (coef.lead(), coef.lead_p());
    // δ = γ − γ_m to second order; its leading part A − γ_m P has coefficients k on LEAD.
    let mut k = lead;
    for b in 0..2 {
        k[LEAD_P[b]] -= gamma * lead_p[b];
    }
    // T[ζ_q P] for every q of LEAD.
    let t_zp: [f64; NL] =
        std::array::from_fn(|q| (0..2).map(|b| lead_p[b] * t_zz[pair(q, LEAD_P[b])]).sum());
    let t_pp: f64 = (0..2).map(|b| lead_p[b] * t_zp[LEAD_P[b]]).sum();
    let t_ap: f64 = (0..NL).map(|q| lead[q] * t_zp[q]).sum();
    let mut t_x = 0.0;
    for q in 0..NL {
        for b in 0..2 {
            let zb = from.z[LEAD[LEAD_P[b]]];
            t_x += lead[q]
                * lead_p[b]
                * ((to.tc[q][b] - from.tc[q][b]) - from.c[q][b] * w - zb * tdz[LEAD[q]]);
        }
    }
    let t_delta = t_a - gamma * t_p + t_x - t_ap + 0.5 * gamma * t_pp;
    let mut t_dd = 0.0;
    for a in 0..NL {
        for b in 0..NL {
            t_dd += k[a] * k[b] * t_zz[pair(a, b)];
        }
    }
    let t_dphi: f64 = (0..NL).map(|q| k[q] * t_zp[q]).sum();
    // F = f + (1 − f) φ, φ = 1 − e^{−P} = P − P²/2 + …
    let t_phi = t_p - 0.5 * t_pp;
    let t_phi2 = t_pp;
    let rest = 1.0 - f;
    [
        g * w + t_delta,
        f * w + rest * t_phi,
        g * g * w + 2.0 * g * t_delta + t_dd,
        f * f * w + 2.0 * f * rest * t_phi + rest * rest * t_phi2,
        g * f * w + g * rest * t_phi + f * t_delta + rest * t_dphi,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A law integrated from its own equations under a made-up Σx(t) (so that, as in a
    /// network, `u0` is only the trapezoid's error), stepped sample by sample with the
    /// per-step rule of the timing rule and the trapezoid sums of the regression, against the
    /// closed forms, over 20 000 time units (a 1000-neuron period).
    #[test]
    fn the_closed_forms_match_the_sample_by_sample_rule() {
        let epsilon = 1e-4;
        let (ai, bi, aj, bj) = (2.3, 17.0, 2.7, 19.5);
        let coef = Coefficients::new(ai, bi, aj, bj);
        let sum = |t: f64| 1.0 + 0.05 * (0.02 * t).sin() + 0.2 * (-(t - 9000.0).powi(2)).exp();
        let rhs = |t: f64, y: [f64; 3]| {
            let g = 1.0 - 2.0 * sum(t);
            [
                g * y[0] + 1.0,
                g * y[1] + y[0] * y[0],
                g * y[2] + y[0] * y[1],
            ]
        };
        let (h, steps) = (0.05, 400_000);
        let mut y = [1.0, 1.0, 1.0];
        let (gamma0, shift, f0, pt0) = (0.45, 0.4, 0.3, 0.356_674_943_938_732_4);
        let mut sums = Sums::default();
        let start = sums;
        let (mut gamma, mut p_total, mut last_g, mut last_f) = (gamma0, pt0, gamma0 - shift, f0);
        let mut exact = [0.0; 5];
        let mut max_gap: f64 = 0.0;
        let mut p_run = 0.0;
        for k in 0..steps {
            let (ta, tb) = (k as f64 * h, (k + 1) as f64 * h);
            let la = wlc::QuiescentLaw { y, epsilon };
            // RK4 in 10 substeps: far finer than the law's own scale.
            let sub = h / 10.0;
            for s in 0..10 {
                let t = ta + s as f64 * sub;
                let add =
                    |y: [f64; 3], d: [f64; 3], c: f64| std::array::from_fn(|r| y[r] + c * d[r]);
                let k1 = rhs(t, y);
                let k2 = rhs(t + 0.5 * sub, add(y, k1, 0.5 * sub));
                let k3 = rhs(t + 0.5 * sub, add(y, k2, 0.5 * sub));
                let k4 = rhs(t + sub, add(y, k3, sub));
                y = std::array::from_fn(|r| {
                    y[r] + sub / 6.0 * (k1[r] + 2.0 * k2[r] + 2.0 * k3[r] + k4[r])
                });
            }
            let lb = wlc::QuiescentLaw { y, epsilon };
            let (sa, sb) = (sum(ta), sum(tb));
            sums.step(h, epsilon, law_terms(&la), sa, law_terms(&lb), sb);
            let (xia, xja, xib, xjb) = (la.x(ai, bi), la.x(aj, bj), lb.x(ai, bi), lb.x(aj, bj));
            let dp = 0.5 * h * (xia * xja + xib * xjb);
            let g = |xi: f64, xj: f64, s: f64| xi * (1.0 - 2.0 * s + xi + 2.0 * xj) + epsilon;
            let da = 0.5 * h * (g(xia, xja, sa) + g(xib, xjb, sb)) - (xib - xia);
            let (decay, weight) = crate::timing::decay_and_phi(dp);
            gamma = gamma * decay + da * weight;
            p_total += dp;
            p_run += dp;
            let (gn, fnew) = (gamma - shift, -(-p_total).exp_m1());
            let w = 0.5 * h;
            exact[0] += w * (last_g + gn);
            exact[1] += w * (last_f + fnew);
            exact[2] += w * (last_g * last_g + gn * gn);
            exact[3] += w * (last_f * last_f + fnew * fnew);
            exact[4] += w * (last_g * last_f + gn * fnew);
            (last_g, last_f) = (gn, fnew);
            max_gap = max_gap.max((advance(&coef, &start, &sums, gamma0).gamma - gamma).abs());
        }
        let run = advance(&coef, &start, &sums, gamma0);
        let gap = (run.gamma - gamma).abs();
        assert!(gap < 1e-11, "γ {} vs {} ({gap:e})", run.gamma, gamma);
        assert!(((run.delta_p - p_run) / p_run).abs() < 1e-12);
        let closed = regression_sums(&coef, &start, &sums, gamma0, gamma0 - shift, f0);
        let span = steps as f64 * h;
        for (k, (c, e)) in closed.iter().zip(&exact).enumerate() {
            assert!((c - e).abs() / span < 1e-11, "sum {k}: {c} vs {e}");
        }
        // The run's γ moved by far more than the error: the closed form is not trivially right.
        assert!((gamma - gamma0).abs() > 1e-5, "{gamma}");
        assert!(max_gap < 1e-11, "{max_gap:e}");
    }
}
