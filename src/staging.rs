//! A run's output folder, whole or not at all: the run writes into a fresh staging folder
//! beside the target and swaps it in at the end, so the target always holds one whole run —
//! the previous one or the new one, never a mix, never a previous run's stale files. A lock
//! beside the target makes a second run into the same folder refuse at once; a target that is
//! not a folder mimic wrote (a file, a device, a FIFO, a folder of other files) is refused.

use crate::error::{MimicError, Result};
use std::path::{Path, PathBuf};

/// The file that marks a folder as a mimic run's output (so a rerun may replace it).
pub const MARKER: &str = ".mimic-run";

/// A run in progress into `target`.
#[derive(Debug)]
pub struct Staging {
    target: PathBuf,
    staging: PathBuf,
    lock: PathBuf,
    committed: bool,
}

fn refused(target: &Path, why: &str) -> MimicError {
    MimicError::Flag {
        flag: "--out",
        message: format!("{}: {why}", target.display()),
    }
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> MimicError + '_ {
    move |source| MimicError::Write {
        path: path.to_path_buf(),
        source,
    }
}

fn alive(pid: u32) -> bool {
    Path::new(&format!("/proc/{pid}")).exists()
}

impl Staging {
    /// Check `target`, take its lock, and make the staging folder (returned as the folder to
    /// write into).
    ///
    /// ```
    /// let dir = std::env::temp_dir().join("mimic-doc-staging").join("run");
    /// let _ = std::fs::remove_dir_all(&dir);
    /// let (staging, root) = mimic::staging::Staging::begin(&dir).unwrap();
    /// std::fs::write(root.join("a.txt"), "new").unwrap();
    /// assert!(!dir.exists(), "nothing appears before the commit");
    /// staging.commit().unwrap();
    /// assert_eq!(std::fs::read_to_string(dir.join("a.txt")).unwrap(), "new");
    /// ```
    ///
    /// # Errors
    /// A target that is not a folder mimic wrote; another run writing into it; a folder that
    /// cannot be made.
    pub fn begin(target: &Path) -> Result<(Self, PathBuf)> {
        if let Ok(meta) = std::fs::symlink_metadata(target) {
            if !meta.is_dir() {
                return Err(refused(
                    target,
                    "is not a folder (a file, a device, a FIFO or a link): refusing to write there; give a new or empty folder",
                ));
            }
            let empty = std::fs::read_dir(target)
                .map_err(io(target))?
                .next()
                .is_none();
            if !empty && !target.join(MARKER).exists() {
                return Err(refused(
                    target,
                    "holds files no mimic run wrote: refusing to replace them; give a new or empty folder",
                ));
            }
        }
        let name = target
            .file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(io(&parent))?;
        let lock = parent.join(format!(".{name}.lock"));
        take_lock(&lock, target)?;
        let pid = std::process::id();
        // Staging folders left by killed runs: remove them (their process is gone).
        if let Ok(entries) = std::fs::read_dir(&parent) {
            let prefix = format!(".{name}.staging-");
            for e in entries.flatten() {
                let file = e.file_name().to_string_lossy().into_owned();
                if let Some(p) = file
                    .strip_prefix(&prefix)
                    .and_then(|p| p.parse::<u32>().ok())
                    && (p == pid || !alive(p))
                {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        let staging = parent.join(format!(".{name}.staging-{pid}"));
        let me = Self {
            target: target.to_path_buf(),
            staging: staging.clone(),
            lock,
            committed: false,
        };
        std::fs::create_dir(&staging).map_err(io(&staging))?;
        std::fs::write(
            staging.join(MARKER),
            concat!("mimic ", env!("CARGO_PKG_VERSION"), "\n"),
        )
        .map_err(io(&staging))?;
        Ok((me, staging))
    }

    /// Swap the finished run in place of the target.
    ///
    /// # Errors
    /// A rename that fails (the target then still holds the previous run).
    pub fn commit(mut self) -> Result<()> {
        if !self.target.exists() {
            std::fs::rename(&self.staging, &self.target).map_err(io(&self.target))?;
        } else {
            exchange(&self.staging, &self.target).map_err(io(&self.target))?;
            // The staging path now holds the previous run.
            let _ = std::fs::remove_dir_all(&self.staging);
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
        let _ = std::fs::remove_file(&self.lock);
    }
}

/// Create the lock file, or say who holds it; a lock whose process is gone is taken over.
fn take_lock(lock: &Path, target: &Path) -> Result<()> {
    for _ in 0..2 {
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(lock)
        {
            Ok(mut f) => {
                use std::io::Write;
                let _ = writeln!(f, "{}", std::process::id());
                return Ok(());
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let holder = std::fs::read_to_string(lock)
                    .ok()
                    .and_then(|s| s.trim().parse::<u32>().ok());
                match holder {
                    Some(pid) if alive(pid) => {
                        return Err(refused(
                            target,
                            &format!(
                                "another mimic run (pid {pid}) is writing into it; wait for it or give another folder"
                            ),
                        ));
                    }
                    _ => {
                        let _ = std::fs::remove_file(lock);
                    }
                }
            }
            Err(e) => return Err(io(lock)(e)),
        }
    }
    Err(refused(target, "its lock could not be taken"))
}

/// Swap two paths at once (Linux `renameat2(RENAME_EXCHANGE)`); elsewhere, two renames.
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use std::ffi::CString;
        use std::os::unix::ffi::OsStrExt;
        let ca = CString::new(a.as_os_str().as_bytes())?;
        let cb = CString::new(b.as_os_str().as_bytes())?;
        // SAFETY: two valid NUL-terminated paths; the call only renames.
        let r = unsafe {
            libc::renameat2(
                libc::AT_FDCWD,
                ca.as_ptr(),
                libc::AT_FDCWD,
                cb.as_ptr(),
                libc::RENAME_EXCHANGE,
            )
        };
        if r == 0 {
            return Ok(());
        }
    }
    let old = a.with_extension("old");
    std::fs::rename(b, &old)?;
    std::fs::rename(a, b)?;
    std::fs::rename(&old, a)
}
