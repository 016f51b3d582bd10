//! The one CSV reader of mimic's tables (activity and path recordings, sweep parts, the rows
//! of a live stream): a file streamed a line at a time (memory of one row), CRLF or LF line
//! ends, every cell trimmed, quoted fields parsed by the `csv` crate, and every error naming
//! the file and the line. A table's row is one line (no line breaks inside quotes: no table
//! of numbers needs them), which keeps line numbers exact — csv's own reader numbers the
//! lines after a blank line or a CRLF short. Only regular files within a size limit are
//! opened ([`crate::input::check_file`]).

use std::io::Read;
use std::path::{Path, PathBuf};

/// A CSV file read row by row under its header.
///
/// ```
/// let f = std::env::temp_dir().join("engine-doc-table.csv");
/// std::fs::write(&f, "t,\"x, m\"\r\n0,1.5\r\n\r\n0.1,\"2\"\r\n").unwrap();
/// let mut table = engine::table::Table::open(&f, 1 << 20).unwrap();
/// assert_eq!(table.header(), ["t", "x, m"]);
/// let mut rows = Vec::new();
/// while let Some(row) = table.next_row().unwrap() {
///     rows.push((row.line, row.number(1, "x").unwrap()));
/// }
/// assert_eq!(rows, [(2, 1.5), (4, 2.0)]);
/// ```
pub struct Table {
    path: PathBuf,
    reader: std::io::BufReader<std::io::Take<std::fs::File>>,
    header: Vec<String>,
    line: String,
    cells: Vec<String>,
    line_no: u64,
    bytes: u64,
    max_bytes: u64,
}

/// One row of a [`Table`]: its line in the file (1 is the header) and its cells.
#[derive(Debug)]
pub struct Row<'a> {
    /// The row's line number in the file.
    pub line: u64,
    cells: &'a [String],
    path: &'a Path,
}

impl Row<'_> {
    /// How many cells the row has.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether the row has no cells (never, for a row [`Table::next_row`] returns).
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Cell `k` (trimmed), `""` past the end.
    pub fn cell(&self, k: usize) -> &str {
        self.cells.get(k).map_or("", String::as_str)
    }

    /// The cells, in order.
    pub fn cells(&self) -> impl Iterator<Item = &str> {
        self.cells.iter().map(String::as_str)
    }

    /// Cell `k` as a finite number; the error, in words, names the file, the line, the
    /// column `name` and the cell.
    ///
    /// # Errors
    /// A cell that is not a finite number.
    pub fn number(&self, k: usize, name: &str) -> Result<f64, String> {
        let cell = self.cell(k);
        match cell.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.error(&format!("{name} = {cell:?} is not a finite number"))),
        }
    }

    /// `what`, prefixed with the file and this row's line.
    pub fn error(&self, what: &str) -> String {
        format!("{}:{}: {what}", self.path.display(), self.line)
    }
}

impl std::fmt::Debug for Table {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Table")
            .field("path", &self.path)
            .field("header", &self.header)
            .finish_non_exhaustive()
    }
}

fn builder() -> csv::ReaderBuilder {
    let mut b = csv::ReaderBuilder::new();
    b.has_headers(false).flexible(true).trim(csv::Trim::All);
    b
}

/// The cells of `line` into `out` (cleared first): split at commas, trimmed; a line with a
/// quote goes through csv.
fn split_into(line: &str, out: &mut Vec<String>) -> Result<(), String> {
    if line.contains('"') {
        *out = cells(line)?;
        return Ok(());
    }
    // The cells' buffers are kept from row to row: no allocation per cell.
    let mut k = 0;
    for cell in line.split(',') {
        if k == out.len() {
            out.push(String::new());
        }
        out[k].clear();
        out[k].push_str(cell.trim());
        k += 1;
    }
    out.truncate(k);
    Ok(())
}

impl Table {
    /// Open `path` (a regular file of at most `max_bytes`) and read its header, the first
    /// line that is not blank.
    ///
    /// # Errors
    /// As [`crate::input::check_file`]; a file with no header line; text that is not UTF-8
    /// or a read that fails, named by line.
    pub fn open(path: &Path, max_bytes: u64) -> Result<Self, String> {
        crate::input::check_file(path, max_bytes)?;
        let file = std::fs::File::open(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut table = Self {
            path: path.to_path_buf(),
            reader: std::io::BufReader::new(file.take(max_bytes + 1)),
            header: Vec::new(),
            line: String::new(),
            cells: Vec::new(),
            line_no: 0,
            bytes: 0,
            max_bytes,
        };
        if !table.advance()? {
            return Err(format!(
                "{}: is empty: expected a header line",
                path.display()
            ));
        }
        table.header = std::mem::take(&mut table.cells);
        Ok(table)
    }

    /// The header's cells, trimmed.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// The path the table reads.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The next row that is not blank, `None` at the end of the file.
    ///
    /// # Errors
    /// Text that is not UTF-8, a read that fails, a file that grew past its limit while read;
    /// each names the file and the line.
    pub fn next_row(&mut self) -> Result<Option<Row<'_>>, String> {
        if !self.advance()? {
            return Ok(None);
        }
        Ok(Some(Row {
            line: self.line_no,
            cells: &self.cells,
            path: &self.path,
        }))
    }

    /// Read the next line that is not blank into `self.cells`; `false` at the end.
    fn advance(&mut self) -> Result<bool, String> {
        use std::io::BufRead;
        loop {
            self.line.clear();
            self.line_no += 1;
            let at = |what: String| format!("{}:{}: {what}", self.path.display(), self.line_no);
            let read = match self.reader.read_line(&mut self.line) {
                Ok(read) => read,
                Err(e) if e.kind() == std::io::ErrorKind::InvalidData => {
                    return Err(at("is not UTF-8 text".into()));
                }
                Err(e) => return Err(at(format!("cannot be read: {e}"))),
            };
            self.bytes += read as u64;
            if self.bytes > self.max_bytes {
                return Err(format!(
                    "{} grew past {} bytes while being read",
                    self.path.display(),
                    self.max_bytes
                ));
            }
            if read == 0 {
                return Ok(false);
            }
            let text = self.line.trim();
            if !text.is_empty() {
                split_into(text, &mut self.cells).map_err(at)?;
                return Ok(true);
            }
        }
    }
}

/// The cells of one CSV line (quoted fields, trimmed), for rows that arrive one at a time.
///
/// ```
/// assert_eq!(engine::table::cells("0.5,\"a,b\", 3").unwrap(), ["0.5", "a,b", "3"]);
/// ```
///
/// # Errors
/// A line that is not CSV, in words (an unclosed quote runs to the line's end, as csv reads it).
pub fn cells(line: &str) -> Result<Vec<String>, String> {
    let mut reader = builder().from_reader(line.as_bytes());
    let mut record = csv::StringRecord::new();
    match reader.read_record(&mut record) {
        Ok(true) => Ok(record.iter().map(str::to_string).collect()),
        Ok(false) => Ok(Vec::new()),
        Err(e) => Err(format!("not a CSV row: {e}")),
    }
}

/// A CSV header line (no newline): names quoted where they hold a comma, a quote or a line
/// break, as every CSV reader expects.
///
/// ```
/// assert_eq!(engine::table::header_line(&["t".into(), "x, m".into()]), "t,\"x, m\"");
/// ```
pub fn header_line(names: &[String]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing to memory cannot fail.
    let _ = w.write_record(names);
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8_lossy(&bytes)
        .trim_end_matches('\n')
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(name: &str, text: &[u8]) -> PathBuf {
        let f = std::env::temp_dir().join(format!("engine-table-{}-{name}", std::process::id()));
        std::fs::write(&f, text).unwrap();
        f
    }

    #[test]
    fn crlf_quotes_and_blank_lines_are_read_as_csv() {
        let f = file("crlf", b"t , x\r\n0,\"1\"\r\n   \r\n1,2\r\n");
        let mut t = Table::open(&f, 1000).unwrap();
        assert_eq!(t.header(), ["t", "x"]);
        let r = t.next_row().unwrap().unwrap();
        assert_eq!((r.line, r.number(1, "x").unwrap()), (2, 1.0));
        let r = t.next_row().unwrap().unwrap();
        assert_eq!((r.line, r.cell(0)), (4, "1"));
        assert!(t.next_row().unwrap().is_none());
    }

    #[test]
    fn errors_name_the_file_and_line() {
        let f = file("bad", b"t,x\n0,1\n0.1,NaN\n");
        let mut t = Table::open(&f, 1000).unwrap();
        t.next_row().unwrap();
        let e = t.next_row().unwrap().unwrap().number(1, "x").unwrap_err();
        assert!(e.ends_with(":3: x = \"NaN\" is not a finite number"), "{e}");
        let f = file("utf8", b"t,x\n0,\xff\n");
        let mut t = Table::open(&f, 1000).unwrap();
        let e = t.next_row().unwrap_err();
        assert!(e.contains(":2: is not UTF-8"), "{e}");
        let f = file("empty", b"\n\n");
        assert!(Table::open(&f, 1000).unwrap_err().contains("is empty"));
    }

    #[test]
    fn a_header_line_reads_back_as_its_names() {
        let names: Vec<String> = ["t", "a \"b\"", "c,d", "e"].map(String::from).into();
        assert_eq!(cells(&header_line(&names)).unwrap(), names);
    }
}
