//! A run's output folder, whole or not at all: the run writes into a fresh staging folder
//! beside the target and swaps it in at the end, so the target always holds one whole run —
//! the previous one or the new one, never a mix, never a previous run's stale files. A lock
//! beside the target ([`OutputLock`]) makes a second run into the same folder refuse at once.
//!
//! Files a user added to a run folder (notes, an analysis) are kept: the marker file lists
//! what the run wrote, and whatever else the folder holds moves into the new run at the
//! swap. A target that is not a folder (a file, a device, a FIFO, a link), a non-empty folder
//! no mimic run wrote, and a folder holding a file the run reads are refused.

use crate::error::{MimicError, Result};
use crate::lock::OutputLock;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The file that marks a folder as a mimic run's output (so a rerun may replace it); it lists
/// the files the run wrote, one relative path per line after the version line.
pub const MARKER: &str = ".mimic-run";

/// The file that marks a staging folder as mimic's own (so a later run may clear it).
const STAGING_MARKER: &str = ".mimic-staging";

/// A run in progress into `target`.
#[derive(Debug)]
pub struct Staging {
    target: PathBuf,
    staging: PathBuf,
    _lock: OutputLock,
    /// Drop leaves the staging folder alone: committed, or kept for the user to recover.
    keep: bool,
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

impl Staging {
    /// Check `target`, take its lock, and make the staging folder (returned as the folder to
    /// write into), refusing a target that holds one of `inputs` (the config being run or
    /// rendered, a recording): the run would replace what it reads.
    ///
    /// # Errors
    /// A target that is not a folder mimic wrote; another run writing into it; a folder that
    /// cannot be made; a target holding one of `inputs`.
    pub fn begin_reading(target: &Path, inputs: &[&Path]) -> Result<(Self, PathBuf)> {
        check_target(target, inputs)?;
        let name = target
            .file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(io(&parent))?;
        let lock = OutputLock::take(target, "--out")?;
        // Holding the lock, any staging folder of ours for this target is a killed run's.
        remove_staging_folders(&parent, &name);
        let staging = fresh_folder(&parent, &format!(".{name}.staging-"))?;
        let me = Self {
            target: target.to_path_buf(),
            staging: staging.clone(),
            _lock: lock,
            keep: false,
        };
        std::fs::write(staging.join(STAGING_MARKER), "").map_err(io(&staging))?;
        Ok((me, staging))
    }

    /// Swap the finished run in place of the target; the files a user added to the previous
    /// run's folder move into the new one.
    ///
    /// # Errors
    /// A rename that fails (the target then still holds the previous run), or a user's file
    /// whose name the new run also wrote (the new run is then left in its staging folder).
    pub fn commit(mut self) -> Result<()> {
        let _ = std::fs::remove_file(self.staging.join(STAGING_MARKER));
        let written = files_under(&self.staging);
        let mut marker = concat!("mimic ", env!("CARGO_PKG_VERSION"), "\n").to_string();
        for f in &written {
            marker.push_str(&f.to_string_lossy());
            marker.push('\n');
        }
        std::fs::write(self.staging.join(MARKER), marker).map_err(io(&self.staging))?;
        if !self.target.exists() {
            std::fs::rename(&self.staging, &self.target).map_err(io(&self.target))?;
            self.keep = true;
            return Ok(());
        }
        let users = user_entries(&self.target);
        log::debug!(
            "swapping {} in for {} ({} files of the user's kept)",
            self.staging.display(),
            self.target.display(),
            users.len()
        );
        if let Some(clash) = users.iter().find(|u| self.staging.join(u).exists()) {
            self.keep = true;
            return Err(refused(
                &self.target,
                &format!(
                    "holds {}, which no mimic run wrote, and the new run writes a file of that name: the previous run is left as it was and the new one is in {}; move your file and rename that folder",
                    clash.display(),
                    self.staging.display()
                ),
            ));
        }
        exchange(&self.staging, &self.target).map_err(io(&self.target))?;
        self.keep = true;
        // The staging path now holds the previous run: bring the user's files across.
        for u in &users {
            let (from, to) = (self.staging.join(u), self.target.join(u));
            let moved = to
                .parent()
                .map_or(Ok(()), std::fs::create_dir_all)
                .and_then(|()| std::fs::rename(&from, &to));
            if let Err(e) = moved {
                return Err(refused(
                    &self.target,
                    &format!(
                        "the new run is in place, but your {} could not be moved back from the previous run's folder {} ({e}): it is still there",
                        u.display(),
                        self.staging.display()
                    ),
                ));
            }
        }
        let _ = std::fs::remove_dir_all(&self.staging);
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.keep {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// What [`Staging::begin_reading`] refuses, checked before any work: a target that is not a
/// folder, a non-empty folder no mimic run wrote, a folder holding one of `inputs`.
///
/// # Errors
/// The refusal, naming the target and why.
pub fn check_target(target: &Path, inputs: &[&Path]) -> Result<()> {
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
        if let Ok(root) = target.canonicalize() {
            for input in inputs {
                if input.canonicalize().is_ok_and(|i| i.starts_with(&root)) {
                    return Err(refused(
                        target,
                        &format!(
                            "holds {}, which this run reads: the run would replace it; write to another folder",
                            input.display()
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Remove the staging folders of target `name` in `parent` — only those carrying mimic's own
/// marker. The caller holds the target's lock, so their runs are gone.
pub(crate) fn remove_staging_folders(parent: &Path, name: &str) {
    let prefix = format!(".{name}.staging-");
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let ours = e.file_name().to_string_lossy().starts_with(&prefix)
            && e.path().join(STAGING_MARKER).is_file();
        if ours {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// A staging folder that did not exist: `{prefix}{pid}`, or with a counter after it when a
/// folder of that name (perhaps a user's) is there.
fn fresh_folder(parent: &Path, prefix: &str) -> Result<PathBuf> {
    let pid = std::process::id();
    for k in 0..1000 {
        let name = match k {
            0 => format!("{prefix}{pid}"),
            _ => format!("{prefix}{pid}-{k}"),
        };
        let path = parent.join(name);
        match std::fs::create_dir(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(io(&path)(e)),
        }
    }
    Err(io(parent)(std::io::Error::other(
        "no free name for a staging folder",
    )))
}

/// Walk `root` depth first: `visit(relative path, is a folder)` says whether to go into a
/// folder (and is asked about every entry); what it keeps is its own business.
fn walk(root: &Path, mut visit: impl FnMut(&Path, bool) -> bool) {
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(root.join(&rel)) else {
            continue;
        };
        for e in entries.flatten() {
            let path = rel.join(e.file_name());
            let dir = e.file_type().is_ok_and(|t| t.is_dir());
            if visit(&path, dir) {
                stack.push(path);
            }
        }
    }
}

/// Every file under `root`, as paths relative to it, sorted.
fn files_under(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    walk(root, |path, dir| {
        if !dir {
            out.push(path.to_path_buf());
        }
        dir
    });
    out.sort();
    out
}

/// What in a previous run's folder its marker does not list: the user's files, and folders
/// holding nothing the run wrote (moved whole). A marker without a list (written before the
/// list existed) claims the whole folder.
fn user_entries(run: &Path) -> Vec<PathBuf> {
    let Ok(marker) = std::fs::read_to_string(run.join(MARKER)) else {
        return Vec::new();
    };
    let written: BTreeSet<PathBuf> = marker.lines().skip(1).map(PathBuf::from).collect();
    if written.is_empty() {
        return Vec::new();
    }
    let folders: BTreeSet<PathBuf> = written
        .iter()
        .flat_map(|f| f.ancestors().skip(1).map(Path::to_path_buf))
        .collect();
    let mut out = Vec::new();
    walk(run, |path, dir| {
        if path == Path::new(MARKER) || written.contains(path) {
            return false;
        }
        if dir && folders.contains(path) {
            return true;
        }
        out.push(path.to_path_buf());
        false
    });
    out.sort();
    out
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

/// The examples of this module's items, run as tests (the module is private, so
/// rustdoc cannot run them).
#[cfg(test)]
mod examples {
    #[test]
    fn example_begin_reading() {
        let dir = std::env::temp_dir().join("mimic-doc-staging").join("run");
        let _ = std::fs::remove_dir_all(&dir);
        let (staging, root) = crate::staging::Staging::begin_reading(&dir, &[]).unwrap();
        std::fs::write(root.join("a.txt"), "new").unwrap();
        assert!(!dir.exists(), "nothing appears before the commit");
        staging.commit().unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("a.txt")).unwrap(), "new");
    }

    #[test]
    fn example_begin_reading_2() {
        let dir = std::env::temp_dir().join("mimic-doc-staging-reading");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(crate::staging::MARKER), "mimic\n").unwrap();
        std::fs::write(dir.join("learned.toml"), "").unwrap();
        let input = dir.join("learned.toml");
        let err = crate::staging::Staging::begin_reading(&dir, &[input.as_path()]).unwrap_err();
        assert!(err.to_string().contains("reads"), "{err}");
    }

    #[test]
    fn example_check_target() {
        let file = std::env::temp_dir().join("mimic-doc-check-target.txt");
        std::fs::write(&file, "precious").unwrap();
        assert!(crate::staging::check_target(&file, &[]).is_err());
    }
}
