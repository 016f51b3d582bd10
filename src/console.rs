//! What the program prints, without `println!`'s panic on a failed write: a closed pipe
//! (`mimic … | head -1`) ends the program quietly with exit status 0 — everything a command
//! writes to files is written before it prints — and any other failure (a full device) is an
//! error naming standard output (exit status 1). Messages on standard error are best effort:
//! a standard error that cannot be written to loses them, never the run.

use crate::error::{MimicError, Result};
use std::io::Write;

/// Write `text` to standard output and flush it.
///
/// ```
/// mimic::console::out("ok\n").unwrap();
/// ```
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
///
/// ```
/// mimic::console::warn("mimic: a message");
/// ```
pub fn warn(line: &str) {
    let mut stderr = std::io::stderr().lock();
    let _ = writeln!(stderr, "{line}");
}

/// [`out`] with `format!` arguments and a newline.
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::console::out(&(format!($($arg)*) + "\n"))
    };
}
