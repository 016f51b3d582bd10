//! A sweep split across a cluster's job array and joined again: four Slurm array tasks run one
//! after another, `mimic sweep merge` joins their CSVs, and the result is the unsharded sweep's
//! CSV byte for byte; an interrupted sweep resumed gives the same bytes; what cannot be joined
//! or resumed is refused with the file and the reason.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SWEEP: [&str; 8] = [
    "sweep", "--n", "3,5,6", "--count", "7", "--seed", "11", "--quiet",
];

fn mimic(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mimic"));
    cmd.args(args).current_dir(dir);
    for var in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "JOB_COMPLETION_INDEX",
    ] {
        cmd.env_remove(var);
    }
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("the mimic binary runs")
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mimic-shards-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sweep(dir: &Path, out: &str, extra: &[&str], env: &[(&str, &str)]) -> Output {
    let mut args: Vec<&str> = SWEEP.to_vec();
    args.extend(["--out", out]);
    args.extend_from_slice(extra);
    mimic(dir, &args, env)
}

#[test]
fn four_slurm_shards_merge_into_the_unsharded_csv_byte_for_byte() {
    let dir = temp_dir("slurm");
    ok(&sweep(&dir, "all.csv", &[], &[]));
    // A Slurm array --array=1-4: task ids 1..4 counted from SLURM_ARRAY_TASK_MIN = 1.
    for id in ["1", "2", "3", "4"] {
        let out = format!("part-{id}.csv");
        ok(&sweep(
            &dir,
            &out,
            &[],
            &[
                ("SLURM_ARRAY_TASK_ID", id),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
            ],
        ));
    }
    let parts: Vec<String> = (1..=4).map(|i| format!("part-{i}.csv")).collect();
    let mut args = vec!["sweep", "merge"];
    args.extend(parts.iter().map(String::as_str));
    args.extend(["--out", "merged.csv"]);
    ok(&mimic(&dir, &args, &[]));
    let all = std::fs::read(dir.join("all.csv")).unwrap();
    assert_eq!(all.split(|&b| b == b'\n').count(), 3 * 7 + 2);
    assert_eq!(std::fs::read(dir.join("merged.csv")).unwrap(), all);
    // Each part holds every fourth teacher: disjoint, of mixed sizes.
    let part1 = std::fs::read_to_string(dir.join("part-1.csv")).unwrap();
    let jobs: Vec<&str> = part1
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(8).unwrap())
        .collect();
    assert_eq!(jobs, ["0", "4", "8", "12", "16", "20"]);

    // The same split by flag and by a Kubernetes Indexed Job gives the same parts.
    ok(&sweep(&dir, "flag-2.csv", &["--shard", "2/4"], &[]));
    ok(&sweep(
        &dir,
        "k8s-2.csv",
        &["--shards", "4"],
        &[("JOB_COMPLETION_INDEX", "1")],
    ));
    let part2 = std::fs::read(dir.join("part-2.csv")).unwrap();
    assert_eq!(std::fs::read(dir.join("flag-2.csv")).unwrap(), part2);
    assert_eq!(std::fs::read(dir.join("k8s-2.csv")).unwrap(), part2);

    // Joining what is not one whole sweep is refused.
    let o = mimic(
        &dir,
        &[
            "sweep",
            "merge",
            "part-1.csv",
            "part-1.csv",
            "--out",
            "x.csv",
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr)
            .contains("teacher 0 is in both part-1.csv and part-1.csv")
    );
    let o = mimic(
        &dir,
        &[
            "sweep",
            "merge",
            "part-1.csv",
            "part-3.csv",
            "--out",
            "x.csv",
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("teacher 1 of the sweep's 21 is in no part")
    );
    assert!(!dir.join("x.csv").exists());
}

#[test]
fn an_interrupted_sweep_resumes_to_the_same_bytes() {
    let dir = temp_dir("resume");
    ok(&sweep(&dir, "all.csv", &[], &[]));
    let all = std::fs::read_to_string(dir.join("all.csv")).unwrap();
    // What a Ctrl-C leaves: the header, some finished rows in the order they finished, and a
    // last line cut short by the kill.
    let lines: Vec<&str> = all.lines().collect();
    let cut = format!(
        "{}\n{}\n{}\n{}\n{}",
        lines[0],
        lines[9],
        lines[2],
        lines[5],
        &lines[7][..10]
    );
    std::fs::write(dir.join("cut.csv"), cut).unwrap();
    let o = sweep(&dir, "cut.csv", &["--resume"], &[]);
    ok(&o);
    assert_eq!(std::fs::read_to_string(dir.join("cut.csv")).unwrap(), all);

    // Resuming with other options is refused and names the row that does not belong.
    std::fs::write(dir.join("other.csv"), &all).unwrap();
    let mut args: Vec<&str> = SWEEP.to_vec();
    args[6] = "12";
    args.extend(["--out", "other.csv", "--resume"]);
    let o = mimic(&dir, &args, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("other.csv: teacher 0") && err.contains("other options"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(dir.join("other.csv")).unwrap(), all);

    // A bad shard is named.
    let o = sweep(&dir, "x.csv", &["--shard", "5/4"], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--shard: \"5/4\" is not a part i/N"));
    let o = sweep(&dir, "x.csv", &[], &[("JOB_COMPLETION_INDEX", "1")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("pass --shards N"));
}
