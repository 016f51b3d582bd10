//! `[teacher] activity = "x.csv"`: a WLC activity x(t) recorded elsewhere (another simulator,
//! an earlier `mimic run`'s `activity.csv`), watched by the learner exactly as it watches a
//! simulated teacher's.
//!
//! The file: a header `t,x1,…,xn` (n ≥ 3), then one row per sample, t in seconds, evenly spaced
//! and increasing, every value a finite number. Which neuron is on is read from the largest x
//! with a hysteresis of four standard deviations of the sensor noise at a crossing (the noise
//! estimated from the file itself, [`learning::NoiseEstimator`]; at least 0.02) and a minimum
//! dwell of [`MIN_DWELL`] samples when the readings are noisy, so that noise at a hand-over does not flicker; the order is
//! the cycle most hand-overs follow, the durations the medians over the cycles that fit
//! ([`engine::rhythm`]: hand-overs against the cycle and cycles set aside are reported).

use engine::plugin::{Recognised, Segment};
use std::path::Path;
use wlc::ActivityTrace;

/// A neuron takes over only once it leads the current one by this much activity (at least).
const HYSTERESIS: f64 = 0.02;

/// From a noisy sensor, a winner must hold this many samples to count: shorter runs are a
/// flicker, merged into the run around them.
pub const MIN_DWELL: usize = 3;

/// The motif count of an activity file, from its header alone (the config needs n before the
/// run reads the rows).
///
/// # Errors
/// A file that cannot be read or whose header is not `t,x1,…,xn` with n ≥ 3, in words that
/// name the file.
pub fn motif_count(path: &Path) -> Result<usize, String> {
    let table = engine::table::Table::open(path, engine::input::TABLE_BYTES)?;
    header_of(path, table.header())
}

/// The largest |x| an activity CSV may hold.
pub const MAX_ACTIVITY: f64 = 10.0;

fn header_of(path: &Path, cells: &[String]) -> Result<usize, String> {
    let n = cells.len().saturating_sub(1);
    let expected = (1..=n.max(3)).map(|j| format!("x{j}"));
    let ok = cells.first().is_some_and(|c| c == "t")
        && n >= 3
        && cells[1..].iter().zip(expected).all(|(c, e)| *c == e);
    if ok && n > crate::config::MAX_MOTIFS {
        Err(format!(
            "{}:1: has {n} activity columns, past the limit of {} motifs",
            path.display(),
            crate::config::MAX_MOTIFS
        ))
    } else if ok {
        Ok(n)
    } else {
        Err(format!(
            "{}:1: the header is {:?}: expected t,x1,x2,…,xn with n ≥ 3 (t in seconds)",
            path.display(),
            cells.join(",")
        ))
    }
}

/// Read an activity file recorded at `n` neurons into what the learner watches.
///
/// ```
/// // Three neurons taking turns, 2 s each, sampled at 10 Hz for 8 periods.
/// let mut text = String::from("t,x1,x2,x3\n");
/// for k in 0..480 {
///     let t = k as f64 * 0.1;
///     let on = (k / 20) % 3;
///     let x: Vec<String> = (0..3).map(|j| if j == on { "0.99" } else { "0.005" }.into()).collect();
///     text.push_str(&format!("{t},{}\n", x.join(",")));
/// }
/// let path = std::env::temp_dir().join("mimic-doc-activity.csv");
/// std::fs::write(&path, text).unwrap();
/// let heard = mimic::activity::read(&path, 3).unwrap();
/// assert_eq!(heard.order, vec![1, 2, 3]);
/// assert!(heard.durations_s.iter().all(|d| (d - 2.0).abs() < 1e-9));
/// ```
///
/// # Errors
/// A value that is not a finite number, time that does not advance evenly (a gap, a step
/// back), a row with another number of columns, a neuron that is never on, switches that do
/// not follow one cycle, fewer than two complete periods; each names the file and the line.
pub fn read(path: &Path, n: usize) -> Result<Recognised, String> {
    let mut table = engine::table::Table::open(path, engine::input::TABLE_BYTES)?;
    let found = header_of(path, table.header())?;
    if found != n {
        return Err(format!(
            "{}:1: has {found} activity columns but the config has {n} motifs",
            path.display()
        ));
    }
    let mut trace = ActivityTrace::default();
    while let Some(row) = table.next_row()? {
        if row.len() != n + 1 {
            return Err(row.error(&format!(
                "has {} columns, expected {} (t and x1…x{n})",
                row.len(),
                n + 1
            )));
        }
        let t = row.number(0, "t")?;
        let mut x = Vec::with_capacity(n);
        for c in 1..=n {
            let v = row.number(c, &format!("x{c}"))?;
            // A WLC network's activity stays below about 1 + ε; a sensor's noise adds a
            // little. Anything past ±10 is another quantity (or another unit).
            if v.abs() > MAX_ACTIVITY {
                return Err(row.error(&format!(
                    "x{c} = {} is no WLC activity (allowed −{MAX_ACTIVITY} ≤ x ≤ {MAX_ACTIVITY}; a network's x stays below about 1 + ε): the file is in other units",
                    row.cell(c)
                )));
            }
            x.push(v);
        }
        trace.t.push(t);
        trace.x.push(x);
        check_time(&trace.t).map_err(|m| row.error(&m))?;
    }
    if trace.t.len() < 3 {
        return Err(format!(
            "{}: has {} samples: a recorded activity needs at least two periods of samples",
            path.display(),
            trace.t.len()
        ));
    }
    let h = (trace.t[trace.t.len() - 1] - trace.t[0]) / (trace.t.len() - 1) as f64;
    let mut noise = learning::NoiseEstimator::default();
    trace.x.iter().for_each(|x| noise.observe(x));
    let model = noise.model();
    let margin = HYSTERESIS.max(4.0 * (2.0 * model.variance(0.5)).sqrt());
    // Exact activities do not flicker: the dwell is for a sensor's noise.
    let dwell = if model.is_noisy() {
        MIN_DWELL as f64 * h
    } else {
        0.0
    };
    let segments = without_flicker(winners(&trace, margin), dwell);
    if let Some(j) = (0..n).find(|&j| !segments.iter().any(|s| s.motif == j)) {
        return Err(format!(
            "{}: motif {} is never on (x{} is never the largest): a recorded activity must show every motif",
            path.display(),
            j + 1,
            j + 1
        ));
    }
    let rhythm =
        engine::rhythm::rhythm(&segments, n).map_err(|m| format!("{}: {m}", path.display()))?;
    let mut heard = Recognised::new(
        path,
        rhythm.order.clone(),
        rhythm.durations_s.clone(),
        segments,
    )
    .observed(trace, 1.0 / h, 0.0)
    .why("a recorded activity x(t): the learner watches it as it watches a simulated teacher's")
    .rate_hz(1.0 / h);
    heard.rhythm = Some(rhythm);
    Ok(heard)
}

/// The last sample's time against the ones before: increasing, at the spacing of the first
/// step (to 1e-6 of it, what a CSV's decimal times keep).
fn check_time(t: &[f64]) -> Result<(), String> {
    let k = t.len();
    if k < 2 {
        return Ok(());
    }
    let (prev, now) = (t[k - 2], t[k - 1]);
    if now <= prev {
        return Err(format!(
            "t = {now} does not come after the previous t = {prev}: time must increase"
        ));
    }
    let h = t[1] - t[0];
    if ((now - prev) - h).abs() > 1e-6 * h.max(1e-9) + 1e-9 * now.abs() {
        return Err(format!(
            "t jumps from {prev} to {now}: samples must be evenly spaced ({h} s apart, as the first two); a gap or an uneven step"
        ));
    }
    Ok(())
}

/// The runs of the neuron that is on. A switch is detected with the hysteresis and dated where
/// the two activities cross, by linear interpolation between the samples around the crossing
/// (so the on-times do not depend on the sampling grid to first order).
fn winners(trace: &ActivityTrace, margin: f64) -> Vec<Segment> {
    let mut segments = Vec::new();
    let Some(first) = trace.x.first() else {
        return segments;
    };
    let mut on = argmax(first);
    let mut start = trace.t[0];
    for (k, x) in trace.x.iter().enumerate() {
        let lead = argmax(x);
        if lead != on && x[lead] > x[on] + margin {
            let gap = |m: usize| trace.x[m][lead] - trace.x[m][on];
            let mut m = k;
            while m > 0 && gap(m) > 0.0 {
                m -= 1;
            }
            let at = if gap(m) > 0.0 {
                trace.t[m]
            } else {
                let (a, b) = (gap(m), gap(m + 1));
                trace.t[m] + (trace.t[m + 1] - trace.t[m]) * (-a / (b - a))
            };
            let at = at.max(start);
            segments.push(Segment {
                motif: on,
                start_s: start,
                end_s: at,
            });
            (on, start) = (lead, at);
        }
    }
    segments.push(Segment {
        motif: on,
        start_s: start,
        end_s: *trace.t.last().unwrap_or(&start),
    });
    segments
}

fn argmax(x: &[f64]) -> usize {
    (0..x.len())
        .max_by(|&a, &b| x[a].total_cmp(&x[b]))
        .unwrap_or(0)
}

/// The runs with every run shorter than `min_s` merged away: a flicker between two runs of
/// one motif joins them; one between two motifs gives its time to the run before.
fn without_flicker(segments: Vec<Segment>, min_s: f64) -> Vec<Segment> {
    let last = segments.len().saturating_sub(1);
    let mut out: Vec<Segment> = Vec::with_capacity(segments.len());
    for (k, s) in segments.into_iter().enumerate() {
        let short = s.end_s - s.start_s < min_s && k > 0 && k < last;
        match out.last_mut() {
            Some(prev) if short || prev.motif == s.motif => prev.end_s = s.end_s,
            _ => out.push(s),
        }
    }
    out
}
