//! What the program prints, without `println!`'s panic on a failed write: a closed pipe
//! (`mimic … | head -1`) ends the program quietly with exit status 0 — everything a command
//! writes to files is written before it prints — and any other failure (a full device) is an
//! error naming standard output (exit status 1). Messages on standard error are best effort:
//! a standard error that cannot be written to loses them, never the run.

use crate::error::{MimicError, Result};
use std::io::Write;

/// Write `text` to standard output and flush it.
///
/// # Errors
/// A write that fails for another reason than a closed pipe (which exits with status 0).
pub fn out(text: &str) -> Result<()> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(source) => Err(MimicError::Write {
            path: "standard output".into(),
            source,
        }),
    }
}

/// Write a line to standard error, ignoring a failure.
pub fn warn(line: &str) {
    let mut stderr = std::io::stderr().lock();
    let _ = writeln!(stderr, "{line}");
}

/// [`out`] with `format!` arguments and a newline.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::console::out(&(format!($($arg)*) + "\n"))
    };
}
pub(crate) use outln;

/// How a line went to standard output ([`LineOut::write`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sent {
    /// Written.
    Written,
    /// Not written: the reader was not ready and the caller does not wait, or the stop flag
    /// was raised while waiting.
    Skipped,
    /// The reader has gone (or the output failed): nothing more is written.
    Closed,
}

/// Lines for a reading program (`mimic drive`, `mimic live`): each written whole when the
/// reader has room for it, so that a reader that stalls never blocks the writer past its stop
/// flag (a blocked `write` is restarted after Ctrl-C and would never return).
#[derive(Debug, Default)]
pub struct LineOut {
    closed: bool,
    /// The failure that closed it, unless the reader just went away (a broken pipe).
    pub failed: Option<std::io::Error>,
    /// Lines skipped because the reader had no room for them.
    pub skipped: u64,
}

/// How long [`LineOut::write`] waits for a reader that has no room.
#[derive(Debug, Clone, Copy)]
pub enum Wait<'a> {
    /// Not at all: the line is skipped.
    No,
    /// Until the flag is raised (Ctrl-C).
    Until(&'a std::sync::atomic::AtomicBool),
    /// At most this long.
    For(std::time::Duration),
}

impl LineOut {
    /// Write `line` (at most 4096 bytes, so that it goes in one piece) when the reader has
    /// room for it, waiting as `wait` says; a line there was no room for is skipped.
    pub fn write(&mut self, line: &str, wait: Wait<'_>) -> Sent {
        if self.closed {
            return Sent::Closed;
        }
        let start = std::time::Instant::now();
        let waiting = || match wait {
            Wait::No => false,
            Wait::Until(stop) => !stop.load(std::sync::atomic::Ordering::Relaxed),
            Wait::For(limit) => start.elapsed() < limit,
        };
        while !room(if matches!(wait, Wait::No) { 0 } else { 100 }) {
            if !waiting() {
                self.skipped += 1;
                return Sent::Skipped;
            }
        }
        let mut out = std::io::stdout().lock();
        match out.write_all(line.as_bytes()).and_then(|()| out.flush()) {
            Ok(()) => Sent::Written,
            Err(e) => {
                self.closed = true;
                if e.kind() != std::io::ErrorKind::BrokenPipe {
                    self.failed = Some(e);
                }
                Sent::Closed
            }
        }
    }
}

/// Whether standard output takes a short line now (waiting up to `ms`): `poll` reports a pipe
/// writable when it has room for 4096 bytes, which a write of that much fills without blocking;
/// a reader that has gone reports ready too, and the write says so (a broken pipe).
#[cfg(unix)]
fn room(ms: i32) -> bool {
    let mut fd = libc::pollfd {
        fd: libc::STDOUT_FILENO,
        events: libc::POLLOUT,
        revents: 0,
    };
    // SAFETY: one valid pollfd for the duration of the call.
    unsafe { libc::poll(&raw mut fd, 1, ms) > 0 }
}

#[cfg(not(unix))]
fn room(_: i32) -> bool {
    true
}

/// One JSON line of a live device's stream (with its newline): `"t"` first, then the
/// device's fields, written by serde_json.
pub fn json_line(t_s: f64, fields: engine::plugin::Fields) -> String {
    let mut line = engine::plugin::Fields::new();
    line.insert("t".into(), t_s.into());
    line.extend(fields);
    let mut text = serde_json::Value::Object(line).to_string();
    text.push('\n');
    text
}

/// The examples of this module's items, run as tests (the module is private, so
/// rustdoc cannot run them).
#[cfg(test)]
mod examples {
    #[test]
    fn example_out() {
        crate::console::out("ok\n").unwrap();
    }

    #[test]
    fn example_warn() {
        crate::console::warn("mimic: a message");
    }

    #[test]
    fn example_write() {
        use crate::console::{LineOut, Sent, Wait};
        let mut out = LineOut::default();
        assert_ne!(out.write("{\"t\": 0}\n", Wait::No), Sent::Closed);
    }

    #[test]
    fn example_json_line() {
        let mut f = crate::engine::plugin::Fields::new();
        f.insert("motif".into(), 3.into());
        assert_eq!(
            crate::console::json_line(0.5, f),
            "{\"t\":0.5,\"motif\":3}\n"
        );
    }
}
