//! Output folder: every file is written whole or not at all (temporary file, then rename).

use std::io::Write;
use std::path::{Path, PathBuf};

/// An output that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct WriteError {
    /// The file or folder.
    pub path: PathBuf,
    /// Why.
    pub source: std::io::Error,
}

impl WriteError {
    /// A file that could not be made for a reason of the backend's own (an encoder's error,
    /// not the file system's), e.g. `WriteError::other(out.root().join("teacher.mid"), e)`.
    ///
    /// ```
    /// let e = engine::WriteError::other("out/teacher.mid", "more than 65535 tracks");
    /// assert_eq!(e.to_string(), "cannot write out/teacher.mid: more than 65535 tracks");
    /// ```
    pub fn other(path: impl Into<PathBuf>, why: impl std::fmt::Display) -> Self {
        Self {
            path: path.into(),
            source: std::io::Error::other(why.to_string()),
        }
    }
}

/// Result of writing outputs.
pub type Result<T> = std::result::Result<T, WriteError>;

/// A folder that receives a run's outputs.
#[derive(Debug, Clone)]
pub struct OutputDir {
    root: PathBuf,
    written: Vec<String>,
}

impl OutputDir {
    /// Create the folder (and its parents) if needed.
    ///
    /// ```
    /// let dir = std::env::temp_dir().join("engine-doc-output");
    /// let mut out = engine::OutputDir::create(&dir).unwrap();
    /// out.write("a.csv", engine::csv(&["t".into()], [vec![0.5]].into_iter()).as_bytes()).unwrap();
    /// assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "t\n0.5\n");
    /// assert_eq!(out.written(), ["a.csv"]);
    /// ```
    ///
    /// # Errors
    /// [`WriteError`] when it cannot be created.
    pub fn create(root: &Path) -> Result<Self> {
        std::fs::create_dir_all(root).map_err(|source| WriteError {
            path: root.to_path_buf(),
            source,
        })?;
        Ok(Self {
            root: root.to_path_buf(),
            written: Vec::new(),
        })
    }

    /// The folder.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Names of the files written so far, in order.
    pub fn written(&self) -> &[String] {
        &self.written
    }

    /// Write `bytes` to `name` atomically: a reader sees the old file or the new one, never a
    /// half-written file, and a failed run leaves earlier outputs intact.
    ///
    /// # Errors
    /// [`WriteError`].
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        let path = self.root.join(name);
        let fail = |source| WriteError {
            path: path.clone(),
            source,
        };
        let (tmp, mut file) = fresh_temp(&self.root, name).map_err(fail)?;
        file.write_all(bytes).map_err(fail)?;
        file.sync_all().map_err(fail)?;
        drop(file);
        std::fs::rename(&tmp, &path).map_err(fail)?;
        self.written.push(name.to_string());
        Ok(())
    }
}

/// A number in its shortest form that reads back to the same `f64`: plain decimal or
/// exponent notation, whichever is shorter (`0.25`, `1e-4`, `1e-300`, not 300 digits).
///
/// ```
/// use engine::output::number;
/// assert_eq!((number(0.25), number(1e-4), number(1e-300), number(3.0)), ("0.25".into(), "1e-4".into(), "1e-300".into(), "3".into()));
/// assert_eq!(number(1e-300).parse::<f64>().unwrap(), 1e-300);
/// ```
pub fn number(v: f64) -> String {
    let plain = format!("{v}");
    let exp = format!("{v:e}");
    if exp.len() < plain.len() { exp } else { plain }
}

/// CSV text: a header row and rows of numbers ([`number`]: shortest round-trip form, so the
/// same run gives the same bytes).
pub fn csv(header: &[String], rows: impl Iterator<Item = Vec<f64>>) -> String {
    let mut out = crate::table::header_line(header);
    out.push('\n');
    for row in rows {
        let cells: Vec<String> = row.iter().map(|&v| number(v)).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// A CSV file written row by row as a run goes (constant memory), into a temporary file that
/// [`CsvWriter::finish`] renames into place: a reader never sees half a file, and a run that
/// fails leaves no temporary file behind (it is removed on drop).
///
/// ```
/// let dir = std::env::temp_dir().join("engine-doc-csv-writer");
/// let mut out = engine::OutputDir::create(&dir).unwrap();
/// let mut w = engine::CsvWriter::create(&out, "x.csv", &["t".into(), "x".into()]).unwrap();
/// w.row(&[0.0, 0.25]);
/// w.row(&[0.5, 1e-300]);
/// w.finish(&mut out).unwrap();
/// assert_eq!(std::fs::read_to_string(dir.join("x.csv")).unwrap(), "t,x\n0,0.25\n0.5,1e-300\n");
/// ```
#[derive(Debug)]
pub struct CsvWriter {
    name: String,
    path: PathBuf,
    tmp: PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
    error: Option<std::io::Error>,
    line: String,
}

/// A temporary file beside `name` that did not exist before (`.{name}.tmp-{pid}`, with a
/// counter when that is taken): two writers, or a user's file of that name, never collide.
fn fresh_temp(root: &Path, name: &str) -> std::io::Result<(PathBuf, std::fs::File)> {
    let pid = std::process::id();
    for k in 0..1000u32 {
        let tmp = root.join(match k {
            0 => format!(".{name}.tmp-{pid}"),
            _ => format!(".{name}.tmp-{pid}-{k}"),
        });
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other("no free name for a temporary file"))
}

impl CsvWriter {
    /// Start `name` in `dir` with its header row.
    ///
    /// # Errors
    /// [`WriteError`] when the file cannot be created.
    pub fn create(dir: &OutputDir, name: &str, header: &[String]) -> Result<Self> {
        let path = dir.root.join(name);
        let (tmp, file) = fresh_temp(&dir.root, name).map_err(|source| WriteError {
            path: path.clone(),
            source,
        })?;
        let mut w = Self {
            name: name.to_string(),
            path,
            tmp,
            file: Some(std::io::BufWriter::new(file)),
            error: None,
            line: String::new(),
        };
        w.write_line(&crate::table::header_line(header));
        Ok(w)
    }

    fn write_line(&mut self, text: &str) {
        if self.error.is_some() {
            return;
        }
        if let Some(f) = self.file.as_mut()
            && let Err(e) = f
                .write_all(text.as_bytes())
                .and_then(|()| f.write_all(b"\n"))
        {
            self.error = Some(e);
        }
    }

    /// One row, numbers in their shortest round-trip form ([`number`], as [`csv()`]). A write
    /// error is kept and reported by [`CsvWriter::finish`].
    pub fn row(&mut self, values: &[f64]) {
        use std::fmt::Write as _;
        let mut line = std::mem::take(&mut self.line);
        line.clear();
        for (k, v) in values.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            let _ = write!(line, "{}", number(*v));
        }
        self.write_line(&line);
        self.line = line;
    }

    /// Flush, sync and rename into place; the file is then listed by [`OutputDir::written`].
    ///
    /// # Errors
    /// The first write error, or a failed flush or rename.
    pub fn finish(mut self, dir: &mut OutputDir) -> Result<()> {
        let fail = |source| WriteError {
            path: self.path.clone(),
            source,
        };
        if let Some(e) = self.error.take() {
            return Err(fail(e));
        }
        if let Some(f) = self.file.take() {
            let file = f.into_inner().map_err(|e| fail(e.into_error()))?;
            file.sync_all().map_err(fail)?;
        }
        std::fs::rename(&self.tmp, &self.path).map_err(fail)?;
        dir.written.push(std::mem::take(&mut self.name));
        Ok(())
    }
}

impl Drop for CsvWriter {
    fn drop(&mut self) {
        if self.file.is_some() || self.error.is_some() {
            self.file = None;
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}
