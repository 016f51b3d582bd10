//! `mimic drive`: wall-clock pacing, its lines, and how it stops (closed pipe, Ctrl-C).

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::Instant;

fn drive(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_mimic"))
        .arg("drive")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("mimic drive starts")
}

fn field(line: &str, key: &str) -> f64 {
    let v: serde_json::Value = serde_json::from_str(line).unwrap();
    v[key].as_f64().unwrap_or(f64::NAN)
}

/// Ten seconds at the control rate (50 Hz): 500 lines whose arrival follows their `t` to 1 %,
/// then the stopping line. (A test of the pacing, which is what the mode is for.)
#[test]
fn ten_seconds_are_paced_to_one_percent() {
    let mut child = drive(&["configs/robot-flower.toml", "--seconds", "10"]);
    let out = BufReader::new(child.stdout.take().unwrap());
    let mut arrivals = Vec::new();
    let mut lines = Vec::new();
    for line in out.lines() {
        arrivals.push(Instant::now());
        lines.push(line.unwrap());
    }
    assert!(child.wait().unwrap().success());
    assert_eq!(lines.len(), 501, "{:?}", lines.last());
    for (k, l) in lines[..500].iter().enumerate() {
        assert!((field(l, "t") - k as f64 / 50.0).abs() < 1e-9, "{l}");
    }
    let last = &lines[500];
    assert_eq!(
        (field(last, "linear_x"), field(last, "angular_z")),
        (0.0, 0.0)
    );
    let stop: serde_json::Value = serde_json::from_str(last).unwrap();
    assert!(stop["motif"].is_null(), "{last}");
    let span = (arrivals[499] - arrivals[0]).as_secs_f64();
    assert!(
        (span - 9.98).abs() < 0.0998,
        "499 ticks took {span} s, want 9.98 s ± 1 %"
    );
}

#[test]
fn a_closed_pipe_ends_it_with_exit_zero() {
    let mut child = drive(&["configs/robot-flower.toml"]);
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    for _ in 0..5 {
        line.clear();
        out.read_line(&mut line).unwrap();
    }
    drop(out);
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
}

#[test]
fn ctrl_c_stops_it_with_a_zero_velocity_line() {
    let mut child = drive(&["configs/robot-flower.toml"]);
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    out.read_line(&mut line).unwrap();
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let rest: Vec<String> = out.lines().map(Result::unwrap).collect();
    assert!(child.wait().unwrap().success());
    let last = rest.last().unwrap();
    assert_eq!(
        (field(last, "linear_x"), field(last, "angular_z")),
        (0.0, 0.0),
        "{last}"
    );
}

#[test]
fn drive_refuses_what_it_cannot_drive() {
    let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args(["drive", "configs/paper-3-neurons.toml", "--seconds", "1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("has no live mode"));
    let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args(["drive", "configs/robot-flower.toml", "--rate-hz", "0"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--rate-hz: 0 is out of range"));
}
