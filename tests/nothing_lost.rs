//! Nothing a user wrote is lost: a rerun keeps the files a user added to a run folder, a
//! render never writes over the run it reads, a user's folder that looks like a staging
//! folder is left alone, and sweep CSVs are never truncated, mixed or merged across sweeps.

use std::path::{Path, PathBuf};
use std::process::Command;

fn mimic(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mimic-lost-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const CONFIG: &str = "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n[learner]\n";

#[test]
fn a_rerun_keeps_the_files_a_user_added_to_the_run_folder() {
    let d = fresh("rerun");
    std::fs::write(d.join("c.toml"), CONFIG).unwrap();
    assert_eq!(
        mimic(&d, &["run", "c.toml", "--quiet", "--out", "x"]).0,
        Some(0)
    );
    std::fs::write(d.join("x/NOTES.txt"), "mine").unwrap();
    std::fs::create_dir(d.join("x/analysis")).unwrap();
    std::fs::write(d.join("x/analysis/fit.py"), "print(1)").unwrap();
    // A folder that only looks like a staging folder is the user's.
    std::fs::create_dir(d.join(".x.staging-4000001")).unwrap();
    std::fs::write(d.join(".x.staging-4000001/keep.txt"), "mine").unwrap();
    let before = std::fs::read_to_string(d.join("x/summary.json")).unwrap();
    let (code, err) = mimic(&d, &["run", "c.toml", "--quiet", "--out", "x"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(
        std::fs::read_to_string(d.join("x/NOTES.txt")).unwrap(),
        "mine"
    );
    assert_eq!(
        std::fs::read_to_string(d.join("x/analysis/fit.py")).unwrap(),
        "print(1)"
    );
    assert!(d.join(".x.staging-4000001/keep.txt").exists());
    assert_eq!(
        std::fs::read_to_string(d.join("x/summary.json")).unwrap(),
        before,
        "the run itself was replaced (same config, same bytes)"
    );
    // The marker lists what mimic wrote, and not the user's files.
    let marker = std::fs::read_to_string(d.join("x/.mimic-run")).unwrap();
    assert!(marker.lines().any(|l| l == "summary.json"), "{marker}");
    assert!(!marker.contains("NOTES.txt"), "{marker}");
    // Nothing else left beside the run.
    let mut beside: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    beside.sort();
    assert_eq!(beside, [".x.staging-4000001", "c.toml", "x"]);
}

#[test]
fn render_refuses_to_write_into_the_folder_it_reads_from() {
    let d = fresh("render");
    std::fs::write(d.join("c.toml"), CONFIG).unwrap();
    assert_eq!(
        mimic(&d, &["run", "c.toml", "--quiet", "--out", "x"]).0,
        Some(0)
    );
    let before = std::fs::read(d.join("x/learned.toml")).unwrap();
    let (code, err) = mimic(&d, &["render", "x/learned.toml", "--quiet", "--out", "x"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("x/learned.toml, which this run reads"),
        "{err}"
    );
    assert_eq!(std::fs::read(d.join("x/learned.toml")).unwrap(), before);
    assert!(d.join("x/summary.json").exists());
    let (code, err) = mimic(&d, &["render", "x/learned.toml", "--quiet", "--out", "y"]);
    assert_eq!(code, Some(0), "{err}");
}

fn sweep(d: &Path, extra: &[&str]) -> (Option<i32>, String) {
    let mut args = vec!["sweep", "--n", "3,4", "--count", "2", "--quiet"];
    args.extend_from_slice(extra);
    mimic(d, &args)
}

#[test]
fn a_finished_sweep_csv_is_never_truncated() {
    let d = fresh("truncate");
    assert_eq!(sweep(&d, &["--seed", "1", "--out", "s.csv"]).0, Some(0));
    let before = std::fs::read(d.join("s.csv")).unwrap();
    let (code, err) = sweep(&d, &["--seed", "2", "--out", "s.csv"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("holds 4 rows of a sweep already: --resume"),
        "{err}"
    );
    let (code, err) = sweep(&d, &["--seed", "2", "--out", "s.csv", "--resume"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("made with other options"), "{err}");
    assert_eq!(std::fs::read(d.join("s.csv")).unwrap(), before);
    // The same sweep resumed is done at once, to the same bytes.
    assert_eq!(
        sweep(&d, &["--seed", "1", "--out", "s.csv", "--resume"]).0,
        Some(0)
    );
    assert_eq!(std::fs::read(d.join("s.csv")).unwrap(), before);
}

#[test]
fn a_sweep_csv_of_the_legacy_layout_is_brought_up_to_date_by_resume() {
    let d = fresh("legacy");
    assert_eq!(sweep(&d, &["--seed", "1", "--out", "s.csv"]).0, Some(0));
    let now = std::fs::read_to_string(d.join("s.csv")).unwrap();
    let legacy: String = now
        .lines()
        .map(|l| l.rsplitn(3, ',').nth(2).unwrap().to_string() + "\n")
        .collect();
    assert!(legacy.starts_with("n,seed,iterations,"), "{legacy}");
    assert!(legacy.lines().next().unwrap().ends_with(",job"), "{legacy}");
    std::fs::write(d.join("old.csv"), &legacy).unwrap();
    let (code, err) = mimic(&d, &["sweep", "merge", "old.csv", "--out", "all.csv"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("--resume"), "{err}");
    assert_eq!(
        sweep(&d, &["--seed", "1", "--out", "old.csv", "--resume"]).0,
        Some(0)
    );
    assert_eq!(std::fs::read_to_string(d.join("old.csv")).unwrap(), now);
}

#[test]
fn merge_takes_only_the_whole_of_one_sweep() {
    let d = fresh("merge");
    for (k, seed) in [(1, "1"), (2, "1")] {
        let shard = format!("{k}/2");
        let out = format!("p{k}.csv");
        assert_eq!(
            sweep(&d, &["--seed", seed, "--shard", &shard, "--out", &out]).0,
            Some(0)
        );
    }
    assert_eq!(
        sweep(&d, &["--seed", "9", "--shard", "2/2", "--out", "q2.csv"]).0,
        Some(0)
    );
    let p2 = std::fs::read_to_string(d.join("p2.csv")).unwrap();
    let lines: Vec<&str> = p2.lines().collect();
    let without_last = lines[..lines.len() - 1].join("\n") + "\n";
    std::fs::write(d.join("short.csv"), without_last).unwrap();
    let forged = p2.replacen("\n4,", "\n999999,", 1);
    std::fs::write(d.join("forged.csv"), forged).unwrap();
    let cells: Vec<&str> = lines[1].split(',').collect();
    let mut minus = cells.clone();
    minus[6] = "-inf";
    let minus = format!("{}\n{}\n", lines[0], minus.join(","));
    std::fs::write(d.join("minus.csv"), minus).unwrap();
    std::fs::write(d.join("empty.csv"), format!("{}\n", lines[0])).unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["p1.csv", "q2.csv"], "they were made with other options"),
        (&["p1.csv", "short.csv"], "is in no part"),
        (
            &["p1.csv", "forged.csv"],
            "n = 999999 is not a size a sweep runs",
        ),
        (&["p1.csv", "minus.csv"], "max_true_residual = -inf"),
        (&["p1.csv", "empty.csv"], "has no rows"),
        (&["p1.csv", "p2.csv", "p1.csv"], "the parts overlap"),
    ];
    for (parts, want) in cases {
        let mut args = vec!["sweep", "merge"];
        args.extend_from_slice(parts);
        args.extend_from_slice(&["--out", "all.csv"]);
        let (code, err) = mimic(&d, &args);
        assert_eq!(code, Some(2), "{parts:?}: {err}");
        assert!(err.contains(want), "{parts:?}: want {want:?}, got {err}");
        assert!(!d.join("all.csv").exists(), "{parts:?}");
    }
    let (code, err) = mimic(
        &d,
        &["sweep", "merge", "p1.csv", "p2.csv", "--out", "p1.csv"],
    );
    assert_eq!(code, Some(2));
    assert!(err.contains("is also a part being merged"), "{err}");
    let (code, err) = mimic(
        &d,
        &["sweep", "merge", "p1.csv", "p2.csv", "--out", "all.csv"],
    );
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(sweep(&d, &["--seed", "1", "--out", "whole.csv"]).0, Some(0));
    assert_eq!(
        std::fs::read(d.join("all.csv")).unwrap(),
        std::fs::read(d.join("whole.csv")).unwrap()
    );
}

#[test]
fn a_sweep_csv_being_written_is_locked() {
    let d = fresh("lock");
    let mut first = Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args([
            "sweep", "--n", "30", "--count", "40", "--quiet", "--out", "s.csv",
        ])
        .current_dir(&d)
        .spawn()
        .unwrap();
    // Wait until the first sweep holds its lock.
    for _ in 0..200 {
        if d.join(".s.csv.lock").exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    let (code, err) = sweep(&d, &["--out", "s.csv", "--resume"]);
    let _ = first.kill();
    let _ = first.wait();
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("another mimic is writing it"), "{err}");
}
