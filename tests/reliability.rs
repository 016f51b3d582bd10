//! Interrupted runs leave a true folder; runs never write where they must not.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

fn mimic() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_mimic"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mimic-rel-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::remove_file(&d);
    d
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Nothing but the target itself beside it: no staging folder, no lock.
fn no_leftovers(target: &Path) {
    let name = target.file_name().unwrap().to_string_lossy().into_owned();
    for e in std::fs::read_dir(target.parent().unwrap())
        .unwrap()
        .flatten()
    {
        let f = e.file_name().to_string_lossy().into_owned();
        assert!(!f.starts_with(&format!(".{name}.")), "left behind: {f}");
    }
}

fn signal(child: &std::process::Child, sig: &str) {
    assert!(
        Command::new("kill")
            .args([sig, &child.id().to_string()])
            .status()
            .unwrap()
            .success()
    );
}

#[test]
fn sigint_writes_what_ran_says_interrupted_and_exits_130() {
    let out = fresh("sigint");
    let mut child = mimic()
        .args([
            "run",
            "configs/robot-flower.toml",
            "--periods",
            "200",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(800));
    signal(&child, "-INT");
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let s = summary(&out);
    assert_eq!(s["stopped"], "interrupted");
    let at = s["stopped_at_s"].as_f64().unwrap();
    assert!(at > 0.0 && at < 200.0 * 42.7, "{at}");
    for f in s["files"].as_array().unwrap() {
        assert!(out.join(f.as_str().unwrap()).exists(), "{f}");
    }
    no_leftovers(&out);
}

#[test]
fn sigkill_leaves_the_previous_run_and_a_rerun_cleans_up() {
    let out = fresh("sigkill");
    let o = mimic()
        .args(["run", "configs/paper-3-neurons.toml", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    let before = std::fs::read(out.join("summary.json")).unwrap();
    let mut child = mimic()
        .args([
            "run",
            "configs/robot-flower.toml",
            "--periods",
            "200",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(800));
    signal(&child, "-KILL");
    let _ = child.wait();
    assert_eq!(
        std::fs::read(out.join("summary.json")).unwrap(),
        before,
        "the previous run"
    );
    assert!(
        !out.join("teacher_path.csv").exists(),
        "nothing of the killed run beside it"
    );
    let o = mimic()
        .args(["run", "configs/paper-3-neurons.toml", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    no_leftovers(&out);
}

#[test]
fn a_second_run_into_the_same_folder_refuses_at_once() {
    let out = fresh("twice");
    let mut first = mimic()
        .args([
            "run",
            "configs/robot-flower.toml",
            "--periods",
            "60",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let o = mimic()
        .args(["run", "configs/paper-3-neurons.toml", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another mimic is writing it"));
    assert!(first.wait().unwrap().success());
    assert_eq!(summary(&out)["config"]["path"], "configs/robot-flower.toml");
    no_leftovers(&out);
}

#[test]
fn outputs_never_replace_what_mimic_did_not_write() {
    let o = mimic()
        .args(["run", "configs/paper-3-neurons.toml", "--out", "/dev/null"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/dev/null: is not a folder"));
    let o = mimic()
        .args([
            "sweep",
            "--n",
            "3",
            "--count",
            "1",
            "--out",
            "/dev/null",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/dev/null: is not a regular file"));
    let theirs = fresh("theirs");
    std::fs::create_dir_all(&theirs).unwrap();
    std::fs::write(theirs.join("notes.txt"), "mine").unwrap();
    let o = mimic()
        .args(["run", "configs/paper-3-neurons.toml", "--out"])
        .arg(&theirs)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("holds files no mimic run wrote"));
    assert_eq!(
        std::fs::read_to_string(theirs.join("notes.txt")).unwrap(),
        "mine"
    );
}

/// What `run` would reject because of the config's own values, `check` rejects with the same
/// message and exit status 2.
#[test]
fn check_and_run_reject_the_same_configs_with_the_same_message() {
    let dir = fresh("same");
    std::fs::create_dir_all(&dir).unwrap();
    let big: Vec<String> = (1..=1002).map(|j| j.to_string()).collect();
    let huge: Vec<String> = (1..=2001).map(|j| j.to_string()).collect();
    let cases = [
        (
            format!(
                "[network]\nepsilon = 1e-3\n[teacher]\norder = [{}]\nalpha = [{}]\n",
                big.join(","),
                vec!["0.5"; 1002].join(",")
            ),
            "network.epsilon: 0.001 allows at most n = 1000 motifs",
        ),
        (
            format!(
                "[teacher]\norder = [{}]\nalpha = [{}]\n",
                huge.join(","),
                vec!["0.5"; 2001].join(",")
            ),
            "teacher.order: 2001 motifs is past the limit of 2000",
        ),
        (
            "[network]\ntime_scale_s = 1e-10\n[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.5, 0.3]\n[learner]\n".into(),
            "learner.sample_rate_hz: the teacher's period 3.908e-9 s is shorter than two sample intervals",
        ),
        (
            "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n[learner]\n[run]\nperiods = 100000\n".into(),
            "run.sample_rate_hz: the run would write",
        ),
        (
            "[teacher]\norder = [1, 3, 2]\ndurations_s = [1.0, 1.0, 1e9]\n".into(),
            "teacher.durations_s:",
        ),
    ];
    for (text, want) in &cases {
        std::fs::write(dir.join("c.toml"), text).unwrap();
        let mut messages = Vec::new();
        for verb in ["check", "run"] {
            let args: &[&str] = if verb == "run" {
                &["run", "c.toml", "--quiet"]
            } else {
                &["check", "c.toml"]
            };
            let o = mimic().args(args).current_dir(&dir).output().unwrap();
            let err = String::from_utf8_lossy(&o.stderr).into_owned();
            assert_eq!(o.status.code(), Some(2), "{verb}: {err}");
            assert!(err.contains(want), "{verb}: want {want}, got {err}");
            messages.push(err);
        }
        assert_eq!(messages[0], messages[1]);
    }
}
