//! One writer per output: an advisory lock (`flock`) on a small file beside what is being
//! written. The operating system drops the lock when its holder exits — killed or not — so
//! a stale lock never blocks a rerun and no process id is ever read or trusted (ids get
//! reused, `/proc` is Linux's alone).

use crate::error::{MimicError, Result};
use std::fs::{File, TryLockError};
use std::path::{Path, PathBuf};

/// A held lock; released (and its file removed) when dropped.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
    _file: File,
}

impl OutputLock {
    /// Take the lock `.{name}.lock` beside `target`, or say that another mimic holds it.
    /// `flag` names the option the target came from, for the message.
    ///
    /// # Errors
    /// Another process holds the lock, or the lock file cannot be made.
    pub fn take(target: &Path, flag: &'static str) -> Result<Self> {
        let path = lock_path(target);
        let io = |source| MimicError::Write {
            path: path.clone(),
            source,
        };
        // A holder that removes the file as it lets go may leave us locking a file no longer
        // at `path`; then the lock is worth nothing and is taken again on the new file.
        for _ in 0..16 {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .write(true)
                .open(&path)
                .map_err(io)?;
            match file.try_lock() {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => {
                    return Err(MimicError::Flag {
                        flag,
                        message: format!(
                            "{}: another mimic is writing it (it holds {}); wait for it to finish or give another {flag}",
                            target.display(),
                            path.display()
                        ),
                    });
                }
                Err(TryLockError::Error(e)) => return Err(io(e)),
            }
            if same_file(&file, &path) {
                return Ok(Self { path, _file: file });
            }
        }
        Err(MimicError::Flag {
            flag,
            message: format!(
                "{}: its lock {} keeps changing under us; try again",
                target.display(),
                path.display()
            ),
        })
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // Removed while still held, so that no one can lock this file after we let go.
        let _ = std::fs::remove_file(&self.path);
    }
}

/// `.{name}.lock` in the target's folder.
fn lock_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    parent.join(format!(".{name}.lock"))
}

#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lock_is_released_on_drop_and_its_file_removed() {
        let dir = std::env::temp_dir().join(format!("mimic-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("rows.csv");
        let held = OutputLock::take(&target, "--out").unwrap();
        let again = OutputLock::take(&target, "--out").unwrap_err().to_string();
        assert!(again.contains("another mimic is writing it"), "{again}");
        drop(held);
        assert!(!dir.join(".rows.csv.lock").exists());
        let _ = OutputLock::take(&target, "--out").unwrap();
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The examples of this module's items, run as tests (the module is private, so
/// rustdoc cannot run them).
#[cfg(test)]
mod examples {
    #[test]
    fn example_take() {
        let dir = std::env::temp_dir().join("mimic-doc-lock");
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("sweep.csv");
        let held = crate::lock::OutputLock::take(&target, "--out").unwrap();
        assert!(crate::lock::OutputLock::take(&target, "--out").is_err());
        drop(held);
        assert!(crate::lock::OutputLock::take(&target, "--out").is_ok());
    }
}
