//! `mimic sweep`: Theorem 3 and Theorem 1 over many random teachers, in parallel, on one
//! machine or split into shards across a cluster's job array; rows are written as they finish.

mod rows;
mod shard;

pub use rows::{
    HEADER, LEGACY_HEADER, Origin, SweepFile, merge, parse_row, plausible, read_rows, row_line,
};
pub use shard::Shard;

use crate::error::{MimicError, Result};
use engine::{TeacherSource, WatchOptions, watch, watch_source};
use indicatif::{ProgressBar, ProgressStyle};
use learning::LearnerConfig;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use wlc::{
    Couplings, Integration, MeasureOptions, Network, NetworkSolver, Pathway, PeriodicSolver,
    Tolerances, initial_state, measure_durations,
};

/// The largest network a sweep may have ([`crate::config::MAX_MOTIFS`]).
pub const MAX_SIZE: usize = crate::config::MAX_MOTIFS;

/// Settings of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Network sizes.
    pub sizes: Vec<usize>,
    /// Teachers per size.
    pub count: usize,
    /// Base seed: teacher k of size n uses [`derive_seed`]`(seed, n, k)`.
    pub seed: u64,
    /// α drawn uniformly from this range.
    pub alpha_range: (f64, f64),
    /// ε.
    pub epsilon: f64,
    /// Observation step, model units.
    pub dt: f64,
    /// Show a progress bar.
    pub progress: bool,
    /// How each teacher is integrated (`Auto`: the active set where its law holds).
    pub integration: Integration,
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
    one_teacher_with(n, seed, opts, false)
}

/// [`one_teacher`], with the teacher integrated on a second thread when `pipeline` (and on
/// its active set): the same row, sooner when the sweep has fewer teachers left than cores.
///
/// ```
/// use mimic::sweep::{SweepOptions, one_teacher, one_teacher_with};
/// let opts = SweepOptions { sizes: vec![20], count: 1, seed: 0, alpha_range: (0.1, 0.9),
///     epsilon: 1e-4, dt: 0.1, progress: false, integration: wlc::Integration::ActiveSet };
/// assert_eq!(one_teacher(20, 3, &opts).unwrap(), one_teacher_with(20, 3, &opts, true).unwrap());
/// ```
///
/// # Errors
/// As [`one_teacher`].
pub fn one_teacher_with(
    n: usize,
    seed: u64,
    opts: &SweepOptions,
    pipeline: bool,
) -> Result<SweepRow> {
    one_teacher_stopping(n, seed, opts, pipeline, engine::watch::StopFlag::default())
}

/// [`one_teacher_with`] that stops at its next sample once `stop` is raised (the row is then
/// cut short: the caller discards it).
///
/// # Errors
/// As [`one_teacher`].
pub fn one_teacher_stopping(
    n: usize,
    seed: u64,
    opts: &SweepOptions,
    pipeline: bool,
    stop: engine::watch::StopFlag,
) -> Result<SweepRow> {
    let drawn = draw_teacher(n, seed, opts)?;
    let (teacher, first) = (drawn.network, drawn.first);
    let x0 = initial_state(n, first, opts.epsilon);
    let cfg = LearnerConfig::new(opts.epsilon, drawn.gamma0);
    let watch_opts = WatchOptions {
        dt: opts.dt,
        integration: opts.integration,
        pipeline,
        stop,
        ..Default::default()
    };
    // The fast path measures the period on the teacher it then plays back (one integration
    // of about two periods in all); `--integration full` is the reference: a period measured
    // apart, and every period integrated.
    let out = match opts.integration {
        Integration::Full => {
            let period = teacher_period(&teacher, &x0, opts.integration)?;
            watch(&teacher, &x0, cfg, period, &watch_opts)?
        }
        integration => match TeacherSource::closed_cycle(teacher.clone(), &x0, integration)? {
            Some((source, period)) => watch_source(source, &teacher, cfg, period, &watch_opts)?,
            // No period closed: measured the long way (which reports a network that settles),
            // and integrated live.
            None => {
                let period = measured_period(&teacher, &x0, integration)?;
                watch(&teacher, &x0, cfg, period, &watch_opts)?
            }
        },
    };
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

/// The period of `teacher`'s limit cycle, from the start the learner watches it from: the
/// first period that closes on itself ([`wlc::PeriodicSolver::close`]), about 1.5 periods of
/// integration; [`measure_durations`] for a network that does not close one.
fn teacher_period(teacher: &Network, x0: &[f64], integration: Integration) -> Result<f64> {
    let live = NetworkSolver::new(teacher.clone(), 0.0, x0, Tolerances::default(), integration)?;
    match PeriodicSolver::new(live).close()? {
        Some(period) => Ok(period),
        None => measured_period(teacher, x0, integration),
    }
}

/// The period by [`measure_durations`] from `x0`.
fn measured_period(teacher: &Network, x0: &[f64], integration: Integration) -> Result<f64> {
    let measure = MeasureOptions {
        integration,
        x0: Some(x0.to_vec()),
        ..MeasureOptions::default()
    };
    Ok(measure_durations(teacher, &measure)?.period)
}

/// A sweep's random teacher and the learner's start, drawn from its seed.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawnTeacher {
    /// The teacher: a random cycle, α uniform in the sweep's range.
    pub network: Network,
    /// The learner's γ0, uniform in the configs' γ0 range.
    pub gamma0: Vec<f64>,
    /// The neuron the teacher starts on (0-based).
    pub first: usize,
}

/// Draw teacher `seed` of size n as [`one_teacher`] does.
///
/// ```
/// use mimic::sweep::{SweepOptions, draw_teacher};
/// let opts = SweepOptions { sizes: vec![5], count: 1, seed: 0, alpha_range: (0.1, 0.9),
///     epsilon: 1e-4, dt: 0.1, progress: false, integration: wlc::Integration::Auto };
/// let t = draw_teacher(5, 42, &opts).unwrap();
/// assert_eq!(t, draw_teacher(5, 42, &opts).unwrap());
/// assert!(t.network.couplings().iter().all(|a| *a > 0.1 && *a < 0.9));
/// ```
///
/// # Errors
/// A size below 3.
pub fn draw_teacher(n: usize, seed: u64, opts: &SweepOptions) -> Result<DrawnTeacher> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pathway = Pathway::random_cycle(n, seed)?;
    let (lo, hi) = opts.alpha_range;
    let alpha: Vec<f64> = (0..n).map(|_| rng.random_range(lo..hi)).collect();
    let gamma0: Vec<f64> = (0..n)
        .map(|_| rng.random_range(crate::config::GAMMA0_RANGE.0..crate::config::GAMMA0_RANGE.1))
        .collect();
    let network = Network::new(pathway, Couplings::teacher(alpha)?, opts.epsilon)?;
    let first = rng.random_range(0..n);
    Ok(DrawnTeacher {
        network,
        gamma0,
        first,
    })
}

/// The seed of teacher `k` of size `n` in a sweep with base seed `base`:
/// `mix(mix(base) ⊕ (n·2⁴⁰ + k))` with SplitMix64's finaliser `mix`. `mix` is a bijection of
/// the 64-bit integers and `n·2⁴⁰ + k` is one-to-one for n < 2²⁴ and k < 2⁴⁰ (the sweep
/// allows n ≤ 2000 and k < 10⁷), so within a sweep no two teachers share a seed, whatever
/// `--count` (the earlier `base + 1000·n + k` repeated past 1000 teachers a size).
///
/// ```
/// use mimic::sweep::derive_seed;
/// let seeds: std::collections::HashSet<u64> =
///     (3..60).flat_map(|n| (0..2000).map(move |k| derive_seed(0, n, k))).collect();
/// assert_eq!(seeds.len(), 57 * 2000);
/// ```
pub fn derive_seed(base: u64, n: usize, k: u64) -> u64 {
    fn mix(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    mix(mix(base) ^ (((n as u64) << 40) | k))
}

/// The sweep's teachers, in row order: (n, seed) with seed [`derive_seed`]`(seed, n, k)` for
/// the k-th teacher of size n, sizes in the order given.
///
/// ```
/// use mimic::sweep::{SweepOptions, derive_seed, teachers};
/// let opts = SweepOptions { sizes: vec![3, 5], count: 2, seed: 7,
///     alpha_range: (0.1, 0.9), epsilon: 1e-4, dt: 0.1, progress: false,
///     integration: wlc::Integration::Auto };
/// assert_eq!(teachers(&opts)[3], (5, derive_seed(7, 5, 1)));
/// ```
pub fn teachers(opts: &SweepOptions) -> Vec<(usize, u64)> {
    opts.sizes
        .iter()
        .flat_map(|&n| (0..opts.count as u64).map(move |k| (n, derive_seed(opts.seed, n, k))))
        .collect()
}

/// Run every teacher of the sweep on all cores.
///
/// # Errors
/// Bad options or a failed teacher.
pub fn sweep(opts: &SweepOptions) -> Result<Vec<SweepRow>> {
    let never = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    sweep_stopping(opts, &never).map(|(rows, _)| rows)
}

/// [`sweep`] that stops once `stop` is raised: a teacher under way stops at its next sample
/// and its row is dropped, no other starts. Returns the rows finished, in row order, and
/// whether the sweep stopped before every teacher was done.
///
/// ```
/// use std::sync::{Arc, atomic::AtomicBool};
/// let opts = mimic::sweep::SweepOptions { sizes: vec![3], count: 2, seed: 1,
///     alpha_range: (0.1, 0.9), epsilon: 1e-4, dt: 0.1, progress: false,
///     integration: wlc::Integration::Auto };
/// let (rows, stopped) = mimic::sweep::sweep_stopping(&opts, &Arc::new(AtomicBool::new(true))).unwrap();
/// assert!(rows.is_empty() && stopped);
/// ```
///
/// # Errors
/// As [`sweep`].
pub fn sweep_stopping(
    opts: &SweepOptions,
    stop: &std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> Result<(Vec<SweepRow>, bool)> {
    use std::sync::atomic::Ordering;
    check(opts)?;
    let jobs = teachers(opts);
    let bar = progress_bar(opts.progress, jobs.len());
    let pipeline = pipelined(jobs.len());
    let rows: Result<Vec<Option<SweepRow>>> = jobs
        .par_iter()
        .map(|&(n, seed)| {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let flag = engine::watch::StopFlag(Some(stop.clone()));
            let row = one_teacher_stopping(n, seed, opts, pipeline, flag);
            bar.inc(1);
            // A row cut short by the flag is no row.
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            row.map(Some)
        })
        .collect();
    bar.finish_and_clear();
    let rows: Vec<SweepRow> = rows?.into_iter().flatten().collect();
    let stopped = rows.len() < jobs.len();
    Ok((rows, stopped))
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
            message: format!(
                "({lo}, {hi}) is out of range: allowed 0 < --alpha-min < --alpha-max < 1"
            ),
        });
    }
    if let Some(&n) = opts.sizes.iter().find(|&&n| n < 3) {
        return Err(MimicError::Flag {
            flag: "--n",
            message: format!("{n} is out of range: allowed sizes 3..={MAX_SIZE}"),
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
    // x0 = (1 − (n − 1)ε, ε, …, ε) must be a positive state, as in a config.
    if let Some(&n) = opts
        .sizes
        .iter()
        .find(|&&n| (n - 1) as f64 * opts.epsilon >= 1.0)
    {
        let n_max = ((1.0 / opts.epsilon) - 1e-12).floor() as usize + 1;
        return Err(MimicError::Flag {
            flag: "--epsilon",
            message: format!(
                "{} allows networks of at most n = {n_max} (the first neuron starts at 1 − (n − 1)ε, which must stay > 0), but --n has {n}: a smaller --epsilon (the paper's is 1e-4) or smaller sizes",
                opts.epsilon
            ),
        });
    }
    if let Some(&n) = opts.sizes.iter().find(|&&n| n > MAX_SIZE) {
        return Err(MimicError::Flag {
            flag: "--n",
            message: format!("{n} is out of range: allowed sizes 3..={MAX_SIZE}"),
        });
    }
    Ok(())
}

/// The CSV of a whole sweep, one row per teacher in row order (the bytes `mimic sweep` writes
/// for a sweep of these teachers with `opts`'s α range, ε, step and integration).
pub fn rows_csv(opts: &SweepOptions, rows: &[SweepRow]) -> String {
    let teachers: Vec<(usize, u64)> = rows.iter().map(|r| (r.n, r.seed)).collect();
    let origin = Origin::of(opts, &teachers);
    let mut out = format!("{HEADER}\n");
    for (job, r) in rows.iter().enumerate() {
        out.push_str(&row_line(job, r, &origin));
    }
    out
}

/// A row as JSON, with the CSV's column names (`null` where the CSV has NaN).
///
/// ```
/// let row = mimic::sweep::SweepRow { n: 3, seed: 17, iterations: Some(2), wiring_correct: true,
///     periods_to_1e_3: None, kappa: Some(0.03), max_true_residual: 1e-10,
///     min_false_residual: f64::INFINITY };
/// let v = mimic::sweep::row_json(&row);
/// assert_eq!(v["periods_to_1e-3"], serde_json::Value::Null);
/// assert_eq!(v["min_false_residual"], "inf");
/// ```
pub fn row_json(r: &SweepRow) -> serde_json::Value {
    // JSON has no infinity: written as the CSV writes it.
    let real = |v: f64| {
        if v.is_finite() {
            serde_json::json!(v)
        } else if v.is_nan() {
            serde_json::Value::Null
        } else {
            serde_json::json!(engine::output::number(v))
        }
    };
    serde_json::json!({
        "n": r.n,
        "seed": r.seed,
        "iterations": r.iterations,
        "wiring_correct": r.wiring_correct,
        "periods_to_1e-3": r.periods_to_1e_3,
        "kappa": r.kappa,
        "max_true_residual": real(r.max_true_residual),
        "min_false_residual": real(r.min_false_residual),
    })
}

/// How a sweep written to a file ended.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    /// Every row in the file, `(job, row)` in row order.
    pub rows: Vec<(usize, SweepRow)>,
    /// Rows kept from an earlier, interrupted run (`--resume`).
    pub resumed: usize,
    /// Teachers of this sweep (or shard).
    pub total: usize,
    /// Stopped by the flag before every teacher was done.
    pub interrupted: bool,
}

/// Run this shard's teachers on all cores, appending each row to `out` as it finishes (a
/// Ctrl-C keeps every finished row); with `resume`, the rows already in `out` are kept and
/// their teachers skipped. When every teacher is done, `out` is rewritten in row order — the
/// same bytes whatever the shard split and the thread count.
///
/// # Errors
/// Bad options, a row in `out` that is not one of this sweep's teachers (other options),
/// a failed teacher, or a file that cannot be written.
pub fn run_to_file(
    opts: &SweepOptions,
    shard: Shard,
    out: &std::path::Path,
    resume: bool,
    interrupt: &std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> Result<SweepOutcome> {
    use std::io::Write;
    use std::sync::atomic::Ordering;
    check(opts)?;
    let all = teachers(opts);
    let origin = Origin::of(opts, &all);
    let jobs: Vec<(usize, usize, u64)> = all
        .into_iter()
        .enumerate()
        .filter(|(j, _)| shard.owns(*j))
        .map(|(j, (n, seed))| (j, n, seed))
        .collect();
    let _lock = crate::lock::OutputLock::take(out, "--out")?;
    let mut done = std::collections::BTreeMap::new();
    if out.exists() {
        let file = read_rows(out, "--out")?;
        if !resume && !file.rows.is_empty() {
            return Err(MimicError::Flag {
                flag: "--out",
                message: format!(
                    "{}: holds {} rows of a sweep already: --resume continues it (with the options that made it), or give another --out",
                    out.display(),
                    file.rows.len()
                ),
            });
        }
        let other = |job: usize, row: &SweepRow| MimicError::Flag {
            flag: "--resume",
            message: format!(
                "{}: teacher {job} (n = {}, seed {}) is not one of this sweep's{}: it was made with other options; resume with the same --n, --count, --seed, --alpha-*, --epsilon, --dt, --integration and --shard",
                out.display(),
                row.n,
                row.seed,
                if shard.count > 1 {
                    format!(" shard {}", shard.label())
                } else {
                    String::new()
                }
            ),
        };
        for (job, row) in file.rows {
            let ours = file.origin.as_ref().is_none_or(|o| *o == origin)
                && jobs
                    .binary_search_by_key(&job, |j| j.0)
                    .is_ok_and(|k| jobs[k].1 == row.n && jobs[k].2 == row.seed);
            if !ours {
                return Err(other(job, &row));
            }
            done.insert(job, row);
        }
    }
    let resumed = done.len();
    let write_err = |e: std::io::Error| MimicError::Write {
        path: out.to_path_buf(),
        source: e,
    };
    // The file as it stands: the header and the rows kept (a line cut short is dropped).
    let mut text = format!("{HEADER}\n");
    for (job, row) in &done {
        text.push_str(&row_line(*job, row, &origin));
    }
    replace_file(out, &text)?;
    let file = std::sync::Mutex::new(
        std::fs::OpenOptions::new()
            .append(true)
            .open(out)
            .map_err(write_err)?,
    );
    let pending: Vec<&(usize, usize, u64)> =
        jobs.iter().filter(|j| !done.contains_key(&j.0)).collect();
    let bar = progress_bar(opts.progress, pending.len());
    let pipeline = pipelined(pending.len());
    let failed = std::sync::atomic::AtomicBool::new(false);
    let results: Vec<Result<Option<(usize, SweepRow)>>> = pending
        .par_iter()
        .map(|&&(job, n, seed)| {
            if interrupt.load(Ordering::Relaxed) || failed.load(Ordering::Relaxed) {
                return Ok(None);
            }
            // A big teacher is stopped mid-watch by the flag; its cut-short row is dropped.
            let stop = engine::watch::StopFlag(Some(interrupt.clone()));
            let row = one_teacher_stopping(n, seed, opts, pipeline, stop);
            if interrupt.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let row = row.inspect_err(|_| {
                failed.store(true, Ordering::Relaxed);
            })?;
            log::debug!(
                "sweep teacher {job} (n = {n}, seed {seed}): {} iterations",
                row.iterations.map_or("no".into(), |i| i.to_string())
            );
            let line = row_line(job, &row, &origin);
            let mut f = file.lock().unwrap_or_else(|e| e.into_inner());
            f.write_all(line.as_bytes()).map_err(write_err)?;
            bar.inc(1);
            Ok(Some((job, row)))
        })
        .collect();
    bar.finish_and_clear();
    for r in results {
        if let Some((job, row)) = r? {
            done.insert(job, row);
        }
    }
    let rows: Vec<(usize, SweepRow)> = done.into_iter().collect();
    let interrupted = rows.len() < jobs.len();
    if !interrupted {
        let mut text = format!("{HEADER}\n");
        for (job, row) in &rows {
            text.push_str(&row_line(*job, row, &origin));
        }
        replace_file(out, &text)?;
    }
    Ok(SweepOutcome {
        rows,
        resumed,
        total: jobs.len(),
        interrupted,
    })
}

/// Write `text` to `path` whole: a temporary file beside it, then a rename.
pub(crate) fn replace_file(path: &std::path::Path, text: &str) -> Result<()> {
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path.file_name().map_or_else(
        || "sweep.csv".to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    engine::OutputDir::create(parent)?.write(&name, text.as_bytes())?;
    Ok(())
}

/// Teacher and learner on two threads when there are fewer teachers than threads to run
/// them (a single large teacher); otherwise the teachers themselves fill the cores.
fn pipelined(teachers: usize) -> bool {
    teachers < rayon::current_num_threads()
}

fn progress_bar(show: bool, len: usize) -> ProgressBar {
    let bar = if show {
        ProgressBar::new(len as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} teachers  {elapsed_precise} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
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
