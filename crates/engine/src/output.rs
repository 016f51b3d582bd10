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
        let tmp = self.root.join(format!(".{name}.tmp"));
        let fail = |source| WriteError {
            path: path.clone(),
            source,
        };
        let mut file = std::fs::File::create(&tmp).map_err(fail)?;
        file.write_all(bytes).map_err(fail)?;
        file.sync_all().map_err(fail)?;
        drop(file);
        std::fs::rename(&tmp, &path).map_err(fail)?;
        self.written.push(name.to_string());
        Ok(())
    }
}

/// CSV text: a header row and rows of numbers (shortest round-trip formatting, so the same run
/// gives the same bytes).
pub fn csv(header: &[String], rows: impl Iterator<Item = Vec<f64>>) -> String {
    let mut out = header.join(",");
    out.push('\n');
    for row in rows {
        let cells: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}
