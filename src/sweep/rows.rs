//! A sweep's CSV: one line per teacher, written as each finishes, read back to resume, joined
//! across shards. Integers (n, seed, iterations, job) are written as integers — a 64-bit seed
//! does not survive a round trip through f64 — and the rest in the shortest form that reads
//! back to the same f64 (`engine::output::number`).

use super::SweepRow;
use crate::error::{MimicError, Result};
use engine::output::number;
use std::path::Path;

/// The header of a sweep's CSV (`job`: the teacher's place in the sweep's row order).
pub const HEADER: &str = "n,seed,iterations,wiring_correct,periods_to_1e-3,kappa,max_true_residual,min_false_residual,job";

/// One CSV line (with its newline) for teacher `job`.
///
/// ```
/// let row = mimic::sweep::SweepRow { n: 3, seed: 17, iterations: Some(2), wiring_correct: true,
///     periods_to_1e_3: None, kappa: Some(0.03), max_true_residual: 1e-10,
///     min_false_residual: 0.02 };
/// let line = mimic::sweep::row_line(4, &row);
/// assert_eq!(line, "3,17,2,1,NaN,0.03,1e-10,0.02,4\n");
/// assert_eq!(mimic::sweep::parse_row(line.trim_end()).unwrap(), (4, row));
/// ```
pub fn row_line(job: usize, r: &SweepRow) -> String {
    format!(
        "{},{},{},{},{},{},{},{},{job}\n",
        r.n,
        r.seed,
        r.iterations.map_or("NaN".to_string(), |i| i.to_string()),
        u8::from(r.wiring_correct),
        number(r.periods_to_1e_3.unwrap_or(f64::NAN)),
        number(r.kappa.unwrap_or(f64::NAN)),
        number(r.max_true_residual),
        number(r.min_false_residual),
    )
}

/// A CSV line back into `(job, row)`; `Err` says which field is wrong.
///
/// # Errors
/// A line with another number of fields or a field that does not parse.
pub fn parse_row(line: &str) -> std::result::Result<(usize, SweepRow), String> {
    let cells: Vec<&str> = line.split(',').collect();
    if cells.len() != 9 {
        return Err(format!("has {} fields, expected 9 ({HEADER})", cells.len()));
    }
    let whole = |k: usize, name: &str| -> std::result::Result<u64, String> {
        cells[k]
            .parse::<u64>()
            .map_err(|_| format!("{name} {:?} is not a whole number", cells[k]))
    };
    let real = |k: usize, name: &str| -> std::result::Result<f64, String> {
        cells[k]
            .parse::<f64>()
            .map_err(|_| format!("{name} {:?} is not a number", cells[k]))
    };
    let some = |v: f64| (!v.is_nan()).then_some(v);
    let row = SweepRow {
        n: whole(0, "n")? as usize,
        seed: whole(1, "seed")?,
        iterations: match cells[2] {
            "NaN" => None,
            _ => Some(whole(2, "iterations")? as usize),
        },
        wiring_correct: match cells[3] {
            "1" => true,
            "0" => false,
            other => return Err(format!("wiring_correct {other:?} is not 0 or 1")),
        },
        periods_to_1e_3: some(real(4, "periods_to_1e-3")?),
        kappa: some(real(5, "kappa")?),
        max_true_residual: real(6, "max_true_residual")?,
        min_false_residual: real(7, "min_false_residual")?,
    };
    Ok((whole(8, "job")? as usize, row))
}

/// The rows of a sweep CSV, `(job, row)` in file order. A last line cut short (no newline: the
/// process was killed while writing it) is left out and reported in the second value.
///
/// # Errors
/// A file that cannot be read, another header, or a line that does not parse (named by line).
pub fn read_rows(path: &Path) -> Result<(Vec<(usize, SweepRow)>, bool)> {
    let text = engine::input::read_text(path, engine::input::TABLE_BYTES).map_err(|e| {
        MimicError::Flag {
            flag: "--out",
            message: e,
        }
    })?;
    let bad = |line: usize, what: String| MimicError::Flag {
        flag: "--out",
        message: format!("{}:{line}: {what}", path.display()),
    };
    let mut lines = text.split_inclusive('\n');
    match lines.next() {
        Some(h) if h.trim_end() == HEADER => {}
        Some(h) => {
            return Err(bad(
                1,
                format!(
                    "the header {:?} is not a sweep's: expected {HEADER:?}",
                    h.trim_end()
                ),
            ));
        }
        None => return Ok((Vec::new(), false)),
    }
    let mut rows = Vec::new();
    let mut cut = false;
    for (k, line) in lines.enumerate() {
        if !line.ends_with('\n') {
            cut = true;
            break;
        }
        rows.push(parse_row(line.trim_end()).map_err(|e| bad(k + 2, e))?);
    }
    Ok((rows, cut))
}

/// `mimic sweep merge`: the parts' rows in the sweep's row order, checked to be one sweep with
/// no teacher twice and none missing in between.
///
/// # Errors
/// A part that cannot be read, a teacher in two parts, a gap in the jobs.
pub fn merge(parts: &[&Path]) -> Result<String> {
    let mut all: Vec<(usize, SweepRow, usize)> = Vec::new();
    for (p, path) in parts.iter().enumerate() {
        let (rows, cut) = read_rows(path)?;
        if cut {
            return Err(MimicError::Flag {
                flag: "PART",
                message: format!(
                    "{}: its last line is cut short (an interrupted shard): finish it with --resume first",
                    path.display()
                ),
            });
        }
        all.extend(rows.into_iter().map(|(j, r)| (j, r, p)));
    }
    all.sort_by_key(|r| r.0);
    for w in all.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(MimicError::Flag {
                flag: "PART",
                message: format!(
                    "teacher {} is in both {} and {}: the parts overlap",
                    w[0].0,
                    parts[w[0].2].display(),
                    parts[w[1].2].display()
                ),
            });
        }
    }
    if let Some(gap) = all.iter().enumerate().find(|(k, r)| r.0 != *k) {
        return Err(MimicError::Flag {
            flag: "PART",
            message: format!(
                "teacher {} is in no part (the next is {}): a shard is missing or unfinished",
                gap.0, gap.1.0
            ),
        });
    }
    let mut out = format!("{HEADER}\n");
    for (job, row, _) in &all {
        out.push_str(&row_line(*job, row));
    }
    Ok(out)
}
