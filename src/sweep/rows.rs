//! A sweep's CSV: one line per teacher, written as each finishes, read back to resume, joined
//! across shards. Integers (n, seed, iterations, job) are written as integers — a 64-bit seed
//! does not survive a round trip through f64 — and the rest in the shortest form that reads
//! back to the same f64 (`engine::output::number`).

use super::{SweepOptions, SweepRow};
use crate::error::{MimicError, Result};
use engine::output::number;
use std::path::Path;

/// The header of a sweep's CSV (`job`: the teacher's place in the sweep's row order; `sweep`:
/// the sweep's [`Origin::id`]; `teachers`: how many teachers the whole sweep has).
pub const HEADER: &str = "n,seed,iterations,wiring_correct,periods_to_1e-3,kappa,max_true_residual,min_false_residual,job,sweep,teachers";

/// The header sweeps wrote before rows named their sweep: read (to `--resume` such a file,
/// which brings it up to date), never written.
pub const LEGACY_HEADER: &str = "n,seed,iterations,wiring_correct,periods_to_1e-3,kappa,max_true_residual,min_false_residual,job";

/// Which sweep a row belongs to: shards of one sweep share it, so `merge` and `--resume`
/// can tell a part of another sweep (other options, other seed, other sizes).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Origin {
    /// 16 hex digits: a hash of the options that shape the rows (α range, ε, step,
    /// integration) and of every teacher's (n, seed) in row order.
    pub id: String,
    /// Teachers in the whole sweep (all shards).
    pub teachers: usize,
}

impl Origin {
    /// The origin of the sweep of `teachers` ((n, seed) in row order) run with `opts`'s α
    /// range, ε, step and integration (its sizes, count and seed are those of `teachers`).
    ///
    /// ```
    /// use mimic::sweep::{Origin, SweepOptions, teachers};
    /// let opts = SweepOptions { sizes: vec![3, 5], count: 2, seed: 7,
    ///     alpha_range: (0.1, 0.9), epsilon: 1e-4, dt: 0.1, progress: false,
    ///     integration: wlc::Integration::Auto };
    /// let a = Origin::of(&opts, &teachers(&opts));
    /// let b = Origin::of(&SweepOptions { seed: 8, ..opts.clone() }, &teachers(&SweepOptions { seed: 8, ..opts }));
    /// assert_eq!(a.teachers, 4);
    /// assert_ne!(a.id, b.id);
    /// ```
    pub fn of(opts: &SweepOptions, teachers: &[(usize, u64)]) -> Self {
        // FNV-1a over a canonical text: stable across platforms and versions.
        let mut text = format!(
            "alpha {:e} {:e} epsilon {:e} dt {:e} integration {}",
            opts.alpha_range.0,
            opts.alpha_range.1,
            opts.epsilon,
            opts.dt,
            opts.integration.name()
        );
        for (n, seed) in teachers {
            text.push_str(&format!(" {n}:{seed}"));
        }
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        Self {
            id: format!("{h:016x}"),
            teachers: teachers.len(),
        }
    }
}

/// One CSV line (with its newline) for teacher `job` of the sweep `origin`.
///
/// ```
/// use mimic::sweep::{Origin, SweepRow, parse_row, row_line};
/// let row = SweepRow { n: 3, seed: 17, iterations: Some(2), wiring_correct: true,
///     periods_to_1e_3: None, kappa: Some(0.03), max_true_residual: 1e-10,
///     min_false_residual: 0.02 };
/// let origin = Origin { id: "00ff00ff00ff00ff".into(), teachers: 8 };
/// let line = row_line(4, &row, &origin);
/// assert_eq!(line, "3,17,2,1,NaN,0.03,1e-10,0.02,4,00ff00ff00ff00ff,8\n");
/// assert_eq!(parse_row(line.trim_end()).unwrap(), (4, row, Some(origin)));
/// ```
pub fn row_line(job: usize, r: &SweepRow, origin: &Origin) -> String {
    format!(
        "{},{},{},{},{},{},{},{},{job},{},{}\n",
        r.n,
        r.seed,
        r.iterations.map_or("NaN".to_string(), |i| i.to_string()),
        u8::from(r.wiring_correct),
        number(r.periods_to_1e_3.unwrap_or(f64::NAN)),
        number(r.kappa.unwrap_or(f64::NAN)),
        number(r.max_true_residual),
        number(r.min_false_residual),
        origin.id,
        origin.teachers,
    )
}

/// A CSV line back into `(job, row, origin)` (no origin on a line of the legacy layout);
/// `Err` says which field is wrong or implausible.
///
/// # Errors
/// A line with another number of fields, a field that does not parse, or a row no sweep can
/// have made ([`plausible`]).
pub fn parse_row(line: &str) -> std::result::Result<(usize, SweepRow, Option<Origin>), String> {
    let cells = engine::table::cells(line)?;
    parse_cells(&cells.iter().map(String::as_str).collect::<Vec<_>>())
}

/// A row's cells back into `(job, row, origin)`, as [`parse_row`].
fn parse_cells(cells: &[&str]) -> std::result::Result<(usize, SweepRow, Option<Origin>), String> {
    if cells.len() != 11 && cells.len() != 9 {
        return Err(format!(
            "has {} fields, expected 11 ({HEADER})",
            cells.len()
        ));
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
    let job = whole(8, "job")? as usize;
    let origin = match cells.len() {
        11 => {
            let id = cells[9];
            if id.len() != 16 || !id.bytes().all(|b| b.is_ascii_hexdigit()) {
                return Err(format!("sweep {id:?} is not 16 hex digits"));
            }
            let teachers = whole(10, "teachers")? as usize;
            if job >= teachers {
                return Err(format!(
                    "job {job} is past the sweep's last teacher (it has {teachers})"
                ));
            }
            Some(Origin {
                id: id.to_string(),
                teachers,
            })
        }
        _ => None,
    };
    plausible(&row)?;
    Ok((job, row, origin))
}

/// Whether a row is one a sweep can make: a size `mimic sweep` allows, no more rewiring
/// iterations than teachers have neurons, residuals ≥ 0 (the smallest rejected one is +inf
/// when nothing was rejected), a finite period count and κ.
///
/// # Errors
/// The first field that no sweep can have written, and why.
pub fn plausible(r: &SweepRow) -> std::result::Result<(), String> {
    if !(3..=super::MAX_SIZE).contains(&r.n) {
        return Err(format!(
            "n = {} is not a size a sweep runs (3..={})",
            r.n,
            super::MAX_SIZE
        ));
    }
    if let Some(i) = r.iterations
        && i > r.n
    {
        return Err(format!(
            "iterations = {i} is more than n = {}: the learner stops long before",
            r.n
        ));
    }
    let checks = [
        ("max_true_residual", Some(r.max_true_residual), false),
        ("min_false_residual", Some(r.min_false_residual), true),
        ("periods_to_1e-3", r.periods_to_1e_3, false),
    ];
    for (name, v, may_be_infinite) in checks {
        if let Some(v) = v
            && !(v >= 0.0 && (v.is_finite() || may_be_infinite))
        {
            return Err(format!("{name} = {v} is not a number ≥ 0"));
        }
    }
    if let Some(k) = r.kappa
        && !k.is_finite()
    {
        return Err(format!("kappa = {k} is not finite"));
    }
    Ok(())
}

/// A sweep CSV as read back.
#[derive(Debug, Clone, Default)]
pub struct SweepFile {
    /// `(job, row)` in file order.
    pub rows: Vec<(usize, SweepRow)>,
    /// The sweep its rows belong to (`None`: no rows, or the legacy layout).
    pub origin: Option<Origin>,
    /// The last line was cut short (no newline: the process was killed while writing it)
    /// and is left out.
    pub cut: bool,
}

/// Read a sweep CSV: its header, rows that parse and are [`plausible`], all of one sweep.
/// `flag` names the option the file came from, for messages.
///
/// # Errors
/// A file that cannot be read, another header, a line that does not parse (named by line),
/// or rows of two sweeps.
pub fn read_rows(path: &Path, flag: &'static str) -> Result<SweepFile> {
    let flagged = |message: String| MimicError::Flag { flag, message };
    engine::input::check_file(path, engine::input::TABLE_BYTES).map_err(flagged)?;
    if std::fs::metadata(path).is_ok_and(|m| m.len() == 0) {
        return Ok(SweepFile::default());
    }
    let mut table =
        engine::table::Table::open(path, engine::input::TABLE_BYTES).map_err(flagged)?;
    let legacy = match table.header().join(",").as_str() {
        HEADER => false,
        LEGACY_HEADER => true,
        h => {
            return Err(flagged(format!(
                "{}:1: the header {h:?} is not a sweep's: expected {HEADER:?}",
                path.display()
            )));
        }
    };
    // A shard stopped mid-write leaves its last line without a newline: that line is set
    // aside (and `cut` reported), so rows are taken one behind the reader.
    let cut = !ends_with_newline(path).map_err(flagged)?;
    let mut file = SweepFile::default();
    let bad = |line: u64, e: String| flagged(format!("{}:{line}: {e}", path.display()));
    let mut previous: Option<(u64, Vec<String>)> = None;
    while let Some(row) = table.next_row().map_err(flagged)? {
        let current = (row.line, row.cells().map(str::to_string).collect());
        if let Some((line, cells)) = previous.replace(current) {
            take_row(&mut file, legacy, &cells).map_err(|e| bad(line, e))?;
        }
    }
    match previous {
        Some(_) if cut => file.cut = true,
        Some((line, cells)) => take_row(&mut file, legacy, &cells).map_err(|e| bad(line, e))?,
        None => {}
    }
    Ok(file)
}

/// Whether the file's last byte is a newline.
fn ends_with_newline(path: &Path) -> std::result::Result<bool, String> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f =
        std::fs::File::open(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut last = [0u8];
    f.seek(SeekFrom::End(-1))
        .and_then(|_| f.read_exact(&mut last))
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    Ok(last[0] == b'\n')
}

/// One data line into `file`: parsed, of the header's layout, of the sweep of the rows above.
fn take_row(
    file: &mut SweepFile,
    legacy: bool,
    cells: &[String],
) -> std::result::Result<(), String> {
    let cells: Vec<&str> = cells.iter().map(String::as_str).collect();
    let (job, row, origin) = parse_cells(&cells)?;
    if legacy != origin.is_none() {
        return Err(format!(
            "has {} fields where the header has {}",
            if legacy { 11 } else { 9 },
            if legacy { 9 } else { 11 }
        ));
    }
    match (&file.origin, origin) {
        (Some(first), Some(o)) if *first != o => {
            return Err(format!(
                "belongs to sweep {} of {} teachers, the rows above to sweep {} of {}: two sweeps in one file",
                o.id, o.teachers, first.id, first.teachers
            ));
        }
        (None, Some(o)) => file.origin = Some(o),
        _ => {}
    }
    file.rows.push((job, row));
    Ok(())
}

/// `mimic sweep merge`: the parts' rows in the sweep's row order, checked to be one sweep
/// (one origin), with no teacher twice and none missing.
///
/// # Errors
/// A part that cannot be read, is empty, cut short or of the legacy layout; parts of two
/// sweeps; a teacher in two parts; a teacher in none.
pub fn merge(parts: &[&Path]) -> Result<String> {
    let part_err = |path: &Path, why: &str| MimicError::Flag {
        flag: "PART",
        message: format!("{}: {why}", path.display()),
    };
    let mut all: Vec<(usize, SweepRow, usize)> = Vec::new();
    let mut sweep: Option<(Origin, usize)> = None;
    for (p, path) in parts.iter().enumerate() {
        let file = read_rows(path, "PART")?;
        if file.cut {
            return Err(part_err(
                path,
                "its last line is cut short (an interrupted shard): finish it with --resume first",
            ));
        }
        let Some(origin) = file.origin else {
            return Err(part_err(
                path,
                if file.rows.is_empty() {
                    "has no rows: a shard that never ran; run it (with --resume) first"
                } else {
                    "was written before rows named their sweep, so it cannot be checked to be a part of this one: bring it up to date with the command that made it plus --resume"
                },
            ));
        };
        match &sweep {
            Some((first, q)) if *first != origin => {
                return Err(part_err(
                    path,
                    &format!(
                        "is a part of sweep {} of {} teachers, {} of sweep {} of {}: they were made with other options (--n, --count, --seed, --alpha-*, --epsilon, --dt or --integration)",
                        origin.id,
                        origin.teachers,
                        parts[*q].display(),
                        first.id,
                        first.teachers
                    ),
                ));
            }
            None => sweep = Some((origin, p)),
            _ => {}
        }
        all.extend(file.rows.into_iter().map(|(j, r)| (j, r, p)));
    }
    let Some((origin, _)) = sweep else {
        return Err(MimicError::Flag {
            flag: "PART",
            message: "no parts given".into(),
        });
    };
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
    let missing = all
        .iter()
        .enumerate()
        .find(|(k, r)| r.0 != *k)
        .map(|(k, _)| k)
        .or((all.len() < origin.teachers).then_some(all.len()));
    if let Some(gap) = missing {
        return Err(MimicError::Flag {
            flag: "PART",
            message: format!(
                "teacher {gap} of the sweep's {} is in no part: a shard is missing or unfinished",
                origin.teachers
            ),
        });
    }
    let mut out = format!("{HEADER}\n");
    for (job, row, _) in &all {
        out.push_str(&row_line(*job, row, &origin));
    }
    Ok(out)
}
