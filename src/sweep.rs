//! `mimic sweep`: Theorem 3 and Theorem 1 over many random teachers, in parallel.

use crate::error::{MimicError, Result};
use engine::csv;
use engine::{WatchOptions, watch};
use indicatif::{ProgressBar, ProgressStyle};
use learning::LearnerConfig;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use wlc::{Couplings, MeasureOptions, Network, Pathway, initial_state, measure_durations};

/// Settings of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Network sizes.
    pub sizes: Vec<usize>,
    /// Teachers per size.
    pub count: usize,
    /// Base seed: teacher k of size n uses seed `seed + 1000·n + k`.
    pub seed: u64,
    /// α drawn uniformly from this range.
    pub alpha_range: (f64, f64),
    /// ε.
    pub epsilon: f64,
    /// Observation step, model units.
    pub dt: f64,
    /// Show a progress bar.
    pub progress: bool,
}

/// One teacher's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// Size.
    pub n: usize,
    /// Seed.
    pub seed: u64,
    /// S1 iterations (`None`: never complete).
    pub iterations: Option<usize>,
    /// Final W_y = W_x.
    pub wiring_correct: bool,
    /// Teacher periods until max |γ − α| < 1e-3.
    pub periods_to_1e_3: Option<f64>,
    /// κ estimate.
    pub kappa: Option<f64>,
    /// Largest accepted residual.
    pub max_true_residual: f64,
    /// Smallest rejected residual.
    pub min_false_residual: f64,
}

/// Draw teacher `seed` of size n and let a fresh learner watch it.
///
/// # Errors
/// A teacher that does not cycle (reported, not skipped), or an integration failure.
pub fn one_teacher(n: usize, seed: u64, opts: &SweepOptions) -> Result<SweepRow> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pathway = Pathway::random_cycle(n, seed)?;
    let (lo, hi) = opts.alpha_range;
    let alpha: Vec<f64> = (0..n).map(|_| rng.random_range(lo..hi)).collect();
    let gamma0: Vec<f64> = (0..n)
        .map(|_| rng.random_range(crate::config::GAMMA0_RANGE.0..crate::config::GAMMA0_RANGE.1))
        .collect();
    let teacher = Network::new(pathway, Couplings::teacher(alpha)?, opts.epsilon)?;
    let period = measure_durations(&teacher, &MeasureOptions::default())?.period;
    let first = rng.random_range(0..n);
    let cfg = LearnerConfig::new(opts.epsilon, gamma0);
    let watch_opts = WatchOptions {
        dt: opts.dt,
        ..Default::default()
    };
    let out = watch(
        &teacher,
        &initial_state(n, first, opts.epsilon),
        cfg,
        period,
        &watch_opts,
    )?;
    Ok(SweepRow {
        n,
        seed,
        iterations: out.iterations,
        wiring_correct: out.wiring_correct,
        periods_to_1e_3: out.periods_to_tol,
        kappa: out.kappa,
        max_true_residual: out.max_true_residual,
        min_false_residual: out.min_false_residual,
    })
}

/// The sweep's teachers, in row order: (n, seed) with seed `seed + 1000·n + k` for the k-th
/// teacher of size n.
///
/// ```
/// let opts = mimic::sweep::SweepOptions { sizes: vec![3, 5], count: 2, seed: 7,
///     alpha_range: (0.1, 0.9), epsilon: 1e-4, dt: 0.1, progress: false };
/// assert_eq!(mimic::sweep::teachers(&opts), vec![(3, 3007), (3, 3008), (5, 5007), (5, 5008)]);
/// ```
pub fn teachers(opts: &SweepOptions) -> Vec<(usize, u64)> {
    opts.sizes
        .iter()
        .flat_map(|&n| (0..opts.count as u64).map(move |k| (n, k)))
        .map(|(n, k)| (n, opts.seed + 1000 * n as u64 + k))
        .collect()
}

/// Run every teacher of the sweep on all cores.
///
/// # Errors
/// Bad options or a failed teacher.
pub fn sweep(opts: &SweepOptions) -> Result<Vec<SweepRow>> {
    check(opts)?;
    let jobs = teachers(opts);
    run_all(opts, jobs)
}

/// Check a sweep's options: the ranges `mimic sweep`'s flags allow.
///
/// # Errors
/// An α range outside (0, 1), a size below 3, a step outside (0, 1].
pub fn check(opts: &SweepOptions) -> Result<()> {
    let (lo, hi) = opts.alpha_range;
    if !(lo > 0.0 && hi < 1.0 && lo < hi) {
        return Err(MimicError::Flag {
            flag: "--alpha-min/--alpha-max",
            message: format!("({lo}, {hi}) is out of range: allowed 0 < alpha-min < alpha-max < 1"),
        });
    }
    if let Some(&n) = opts.sizes.iter().find(|&&n| n < 3) {
        return Err(MimicError::Flag {
            flag: "--n",
            message: format!("{n} is out of range: allowed sizes 3..=2000"),
        });
    }
    if !(opts.dt >= 1e-3 && opts.dt <= 1.0) {
        return Err(MimicError::Flag {
            flag: "--dt",
            message: format!(
                "{} is out of range: allowed 1e-3 ≤ dt ≤ 1 model time units (a smaller step multiplies the work without changing what is learned)",
                engine::output::number(opts.dt)
            ),
        });
    }
    let teachers = opts.sizes.len() as f64 * opts.count as f64;
    if !(1..=10_000_000).contains(&opts.count) || teachers > 1e7 {
        return Err(MimicError::Flag {
            flag: "--count",
            message: format!(
                "{} teachers per size ({teachers:e} in all) is out of range: allowed 1..=10000000 in all",
                opts.count
            ),
        });
    }
    if let Some(&n) = opts.sizes.iter().find(|&&n| n > 2000) {
        return Err(MimicError::Flag {
            flag: "--n",
            message: format!("{n} is out of range: allowed sizes 3..=2000"),
        });
    }
    Ok(())
}

fn run_all(opts: &SweepOptions, jobs: Vec<(usize, u64)>) -> Result<Vec<SweepRow>> {
    let bar = if opts.progress {
        ProgressBar::new(jobs.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} teachers  {elapsed_precise} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let rows: Result<Vec<SweepRow>> = jobs
        .par_iter()
        .map(|&(n, seed)| {
            let r = one_teacher(n, seed, opts);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    rows
}

/// The CSV of a sweep, one row per teacher.
pub fn rows_csv(rows: &[SweepRow]) -> String {
    let header: Vec<String> = [
        "n",
        "seed",
        "iterations",
        "wiring_correct",
        "periods_to_1e-3",
        "kappa",
        "max_true_residual",
        "min_false_residual",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let nan = f64::NAN;
    csv(
        &header,
        rows.iter().map(|r| {
            vec![
                r.n as f64,
                r.seed as f64,
                r.iterations.map_or(nan, |i| i as f64),
                if r.wiring_correct { 1.0 } else { 0.0 },
                r.periods_to_1e_3.unwrap_or(nan),
                r.kappa.unwrap_or(nan),
                r.max_true_residual,
                r.min_false_residual,
            ]
        }),
    )
}

fn stats(mut v: Vec<f64>) -> (f64, f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2], v[v.len() - 1])
}

/// The per-size table printed by `mimic sweep`.
pub fn table(rows: &[SweepRow], sizes: &[usize]) -> String {
    let mut out = String::from(
        "| n | teachers | iterations min / median / max | > n−1 iterations | W_y ≠ W_x | periods to 1e-3 min / median / max | max e(true) | min e(false) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for &n in sizes {
        let rs: Vec<&SweepRow> = rows.iter().filter(|r| r.n == n).collect();
        let it = stats(
            rs.iter()
                .filter_map(|r| r.iterations.map(|i| i as f64))
                .collect(),
        );
        let over = rs
            .iter()
            .filter(|r| r.iterations.is_none_or(|i| i > n - 1))
            .count();
        let wrong = rs.iter().filter(|r| !r.wiring_correct).count();
        let p = stats(rs.iter().filter_map(|r| r.periods_to_1e_3).collect());
        let t = rs.iter().map(|r| r.max_true_residual).fold(0.0, f64::max);
        let f = rs
            .iter()
            .map(|r| r.min_false_residual)
            .fold(f64::INFINITY, f64::min);
        out.push_str(&format!(
            "| {n} | {} | {} / {} / {} | {over} | {wrong} | {:.2} / {:.2} / {:.2} | {t:.1e} | {f:.1e} |\n",
            rs.len(), it.0, it.1, it.2, p.0, p.1, p.2
        ));
    }
    out
}
