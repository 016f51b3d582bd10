//! The one way mimic opens a file it reads: regular files only (a FIFO would block for ever,
//! a device such as `/dev/zero` would stream without end), never more than the limit the
//! caller sizes to the memory it will need — checked before reading and while reading, so a
//! file that grows cannot pass it either.

use std::io::Read;
use std::path::Path;

/// A config file's limit, bytes.
pub const CONFIG_BYTES: u64 = 16 << 20;
/// A table's limit (an activity or path CSV, a sweep part, a summary), bytes: parsed, about
/// three times this in memory.
pub const TABLE_BYTES: u64 = 512 << 20;

/// A recording's limit (a WAV take, a path, a MIDI file), bytes: the engine checks a config's
/// `teacher.recording` against it (and that it is a regular file) before any backend's
/// [`crate::plugin::Backend::read_recording`] opens it.
pub const RECORDING_BYTES: u64 = 2 << 30;

/// Check that `path` is a regular file of at most `max_bytes` (links are followed).
///
/// ```
/// assert!(engine::input::check_file("/dev/zero".as_ref(), 10).unwrap_err().contains("not a regular file"));
/// ```
///
/// # Errors
/// Not found, a folder, a device or a FIFO, or larger than the limit; in words that name it.
pub fn check_file(path: &Path, max_bytes: u64) -> Result<(), String> {
    let name = path.display();
    match std::fs::metadata(path) {
        Err(e) => Err(format!("cannot read {name}: {e}")),
        Ok(m) if m.is_dir() => Err(format!("{name} is a folder, not a file")),
        Ok(m) if !m.is_file() => Err(format!(
            "{name} is not a regular file (a device, a FIFO or a socket): allowed a file"
        )),
        Ok(m) if m.len() > max_bytes => Err(format!(
            "{name} is {} bytes: allowed at most {max_bytes}",
            m.len()
        )),
        Ok(_) => Ok(()),
    }
}

/// The text of `path`, a regular file of at most `max_bytes`.
///
/// ```
/// let f = std::env::temp_dir().join("mimic-doc-input.txt");
/// std::fs::write(&f, "t,x,y\n").unwrap();
/// assert_eq!(engine::input::read_text(&f, 100).unwrap(), "t,x,y\n");
/// assert!(engine::input::read_text(&f, 3).unwrap_err().contains("allowed at most 3"));
/// ```
///
/// # Errors
/// As [`check_file`]; a read that fails, text that is not UTF-8, a file that grew past the
/// limit while read.
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, String> {
    check_file(path, max_bytes)?;
    let name = path.display();
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(max_bytes + 1).read_to_string(&mut text))
        .map_err(|e| format!("cannot read {name}: {e}"))?;
    if text.len() as u64 > max_bytes {
        return Err(format!(
            "{name} grew past {max_bytes} bytes while being read"
        ));
    }
    Ok(text)
}

/// The first line of `path` (a regular file), at most 1 MiB of it.
///
/// # Errors
/// As [`check_file`], or a read that fails.
pub fn first_line(path: &Path) -> Result<String, String> {
    check_file(path, u64::MAX)?;
    let mut line = Vec::new();
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    std::io::BufRead::read_until(
        &mut std::io::BufReader::new(file.take(1 << 20)),
        b'\n',
        &mut line,
    )
    .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    Ok(String::from_utf8_lossy(&line).into_owned())
}
