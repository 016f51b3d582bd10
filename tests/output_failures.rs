//! Output that cannot be written: a closed pipe ends a command quietly with exit status 0; a
//! full device is an error of one line with exit status 1; never a panic (exit status 101).

use std::io::Read;
use std::process::{Command, Stdio};

fn mimic() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mimic"))
}

fn config() -> String {
    format!(
        "{}/configs/paper-3-neurons.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let cases: [&[&str]; 3] = [
        &["durations", "--order", "1,3,2", "--alpha", "0.2,0.6,0.8"],
        &["calibrate", "--order", "1,3,2", "--durations", "3,5,4"],
        &["check", &config()],
    ];
    for args in cases {
        let mut child = mimic()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the reading end at once: every write of the command meets a closed pipe.
        drop(child.stdout.take());
        let status = child.wait().unwrap();
        let mut err = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        assert_eq!(status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn a_full_device_is_an_error_of_one_line() {
    if !std::path::Path::new("/dev/full").exists() {
        return;
    }
    for args in [
        vec!["check".to_string(), config()],
        vec![
            "durations".into(),
            "--order".into(),
            "1,3,2".into(),
            "--alpha".into(),
            "0.2,0.6,0.8".into(),
        ],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = mimic().args(&args).stdout(full).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(
            err.trim(),
            "error: cannot write standard output: No space left on device (os error 28)",
            "{args:?}"
        );
    }
    // An error whose message cannot be written still exits with its own status.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = mimic()
        .args(["check", "/no/such/config.toml"])
        .stderr(full)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
