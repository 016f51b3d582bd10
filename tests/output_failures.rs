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
        closed_pipe_ends_quietly(mimic().args(args));
    }
}

/// Run `cmd` with its standard output's reading end closed at once, so that every write of
/// the command meets a closed pipe: exit 0 and no panic.
fn closed_pipe_ends_quietly(cmd: &mut Command) {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let args: Vec<_> = cmd.get_args().collect();
    assert_eq!(status.code(), Some(0), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
}

/// Every verb that prints, its reader gone at once: exit 0, no panic, its files written.
#[test]
fn every_verb_ends_quietly_on_a_closed_pipe() {
    let dir = std::env::temp_dir().join(format!("mimic-pipes-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let robot = format!("{root}/configs/paper-3-robots.toml");
    let cfg = config();
    for k in 1..=2 {
        let shard = format!("{k}/2");
        let out = format!("p{k}.csv");
        let status = mimic()
            .args([
                "sweep", "--n", "3", "--count", "2", "--quiet", "--shard", &shard, "--out", &out,
            ])
            .current_dir(&dir)
            .status()
            .unwrap();
        assert!(status.success());
    }
    let cases: Vec<Vec<&str>> = vec![
        vec!["run", &cfg, "--out", "r1"],
        vec!["run", &cfg, "--json", "--out", "r2"],
        vec!["render", &cfg, "--out", "r3"],
        vec!["check", &cfg, "--json"],
        vec!["sweep", "--n", "3", "--count", "2", "--out", "s.csv"],
        vec![
            "sweep", "--n", "3", "--count", "2", "--json", "--out", "sj.csv",
        ],
        vec!["sweep", "merge", "p1.csv", "p2.csv", "--out", "m.csv"],
        vec!["drive", &robot, "--seconds", "1"],
        vec!["completions", "bash"],
        vec!["manpage"],
    ];
    for args in cases {
        closed_pipe_ends_quietly(mimic().args(&args).current_dir(&dir));
    }
    // What the verbs write to files is there whatever happened to their standard output.
    for file in [
        "r1/summary.json",
        "r2/summary.json",
        "r3/summary.json",
        "s.csv",
        "m.csv",
    ] {
        assert!(dir.join(file).exists(), "{file}");
    }
    let _ = std::fs::remove_dir_all(&dir);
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
