//! Files that cannot be what mimic reads — devices, FIFOs, a path sampled 1e-20 s apart, a
//! WAV at 0 Hz — are refused at once with a message that names them (exit status 2), never
//! read until memory runs out, never waited on, never a panic.

use std::process::Command;

fn mimic(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("mimic-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const TABLE: &str = "[backend]\nkind = \"robot\"\n[[backend.motifs]]\nkind = \"straight\"\nspeed_mps = 0.1\n[[backend.motifs]]\nkind = \"left\"\nspeed_mps = 0.1\nradius_m = 0.2\n[[backend.motifs]]\nkind = \"right\"\nspeed_mps = 0.1\nradius_m = 0.2\n";

#[test]
fn devices_and_fifos_are_refused_before_reading() {
    if !std::path::Path::new("/dev/zero").exists() {
        return;
    }
    let d = dir();
    let activity = d.join("activity.toml");
    std::fs::write(&activity, "[teacher]\nactivity = \"/dev/zero\"\n").unwrap();
    let path = d.join("path.toml");
    std::fs::write(&path, format!("[teacher]\npath = \"/dev/zero\"\n{TABLE}")).unwrap();
    let fifo = d.join("fifo.toml");
    let _ = std::fs::remove_file(&fifo);
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    let mut cases: Vec<Vec<String>> = vec![
        vec!["check".into(), "/dev/zero".into()],
        vec!["check".into(), activity.display().to_string()],
        vec!["check".into(), path.display().to_string()],
        vec![
            "sweep".into(),
            "merge".into(),
            "/dev/zero".into(),
            "--out".into(),
            d.join("m.csv").display().to_string(),
        ],
    ];
    if made {
        cases.push(vec!["check".into(), fifo.display().to_string()]);
    }
    for args in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, err) = mimic(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains("is not a regular file"), "{args:?}: {err}");
    }
}

#[test]
fn a_path_sampled_1e_20_s_apart_is_refused() {
    let d = dir();
    let csv = d.join("tiny.csv");
    let rows: String = (0..20)
        .map(|k| format!("{},{},0\n", k as f64 * 1e-20, k as f64 * 1e-3))
        .collect();
    std::fs::write(&csv, format!("t,x,y\n{rows}")).unwrap();
    let cfg = d.join("tiny.toml");
    std::fs::write(&cfg, format!("[teacher]\npath = \"tiny.csv\"\n{TABLE}")).unwrap();
    let (code, err) = mimic(&["check", cfg.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("1e-20 s apart: allowed 0.0001 s"), "{err}");
}

#[test]
fn a_wav_at_0_hz_is_refused() {
    let d = dir();
    // A 24-bit mono WAV header (read by the general decoder) whose sample rate is 0.
    let mut wav =
        b"RIFF\x2c\0\0\0WAVEfmt \x10\0\0\0\x01\0\x01\0\0\0\0\0\0\0\0\0\x03\0\x18\0data\x06\0\0\0"
            .to_vec();
    wav.extend_from_slice(&[0; 6]);
    std::fs::write(d.join("r0.wav"), &wav).unwrap();
    let cfg = d.join("r0.toml");
    std::fs::write(
        &cfg,
        "[teacher]\nrecording = \"r0.wav\"\n[backend]\nkind = \"audio\"\n[[backend.motifs]]\nkind = \"tone\"\nhz = 440\n[[backend.motifs]]\nkind = \"tone\"\nhz = 550\n[[backend.motifs]]\nkind = \"tone\"\nhz = 660\n",
    )
    .unwrap();
    let (code, err) = mimic(&["check", cfg.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("0 Hz") && !err.contains("panicked"), "{err}");
}

#[test]
fn a_sweep_never_replaces_a_file_it_did_not_write() {
    let d = dir();
    let precious = d.join("precious.txt");
    std::fs::write(&precious, "my notes\n").unwrap();
    let out = precious.to_str().unwrap();
    let part = d.join("part.csv");
    let _ = std::fs::remove_file(&part);
    let part = part.to_str().unwrap();
    assert_eq!(
        mimic(&[
            "sweep", "--n", "3", "--count", "1", "--quiet", "--out", part
        ])
        .0,
        Some(0)
    );
    for args in [
        vec!["sweep", "--n", "3", "--count", "1", "--quiet", "--out", out],
        vec!["sweep", "merge", part, "--out", out],
    ] {
        let (code, err) = mimic(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(
            err.contains("is not a sweep CSV mimic wrote"),
            "{args:?}: {err}"
        );
        assert_eq!(std::fs::read_to_string(&precious).unwrap(), "my notes\n");
    }
}

#[test]
fn drive_refuses_a_learned_time_scale_no_sample_resolves() {
    let d = dir();
    let run = d.join("run");
    let _ = std::fs::remove_dir_all(&run);
    let cfg = d.join("robot.toml");
    std::fs::write(
        &cfg,
        format!("[teacher]\norder = [1, 3, 2]\ndurations_s = [4.0, 5.0, 6.0]\n[learner]\nseed = 1\n[run]\nperiods = 6\n{TABLE}"),
    )
    .unwrap();
    let (code, err) = mimic(&[
        "run",
        cfg.to_str().unwrap(),
        "--quiet",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(code == Some(0) || code == Some(1), "{err}");
    let file = run.join("summary.json");
    let mut s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    s["network"]["time_scale_s"] = serde_json::json!(5e-324);
    std::fs::write(&file, s.to_string()).unwrap();
    let (code, err) = mimic(&[
        "drive",
        "--learned",
        run.to_str().unwrap(),
        "--seconds",
        "1",
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("shorter than two sample intervals"), "{err}");
}

#[test]
fn an_activity_in_other_units_is_refused() {
    let d = dir();
    let rows: String = (0..400)
        .map(|k| format!("{},{:e},{:e},{:e}\n", k as f64 * 0.1, 1e300, 5e299, 2e299))
        .collect();
    std::fs::write(d.join("huge.csv"), format!("t,x1,x2,x3\n{rows}")).unwrap();
    let cfg = d.join("huge.toml");
    std::fs::write(
        &cfg,
        "[teacher]\nactivity = \"huge.csv\"\n[learner]\nseed = 1\n",
    )
    .unwrap();
    let (code, err) = mimic(&["check", cfg.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("huge.csv:2: x1 = 1e300 is no WLC activity"),
        "{err}"
    );
}

#[test]
fn flags_and_keys_that_cannot_be_right_are_refused_by_name() {
    let d = dir();
    let cfg = d.join("empty-out.toml");
    std::fs::write(
        &cfg,
        "[teacher]\norder = [1, 2, 3]\nalpha = [0.3, 0.4, 0.5]\n[run]\nout = \"\"\n",
    )
    .unwrap();
    let (code, err) = mimic(&["check", cfg.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("run.out: empty"), "{err}");
    let (code, err) = mimic(&[
        "sweep",
        "--n",
        "3,3",
        "--count",
        "1",
        "--quiet",
        "--out",
        d.join("dup.csv").to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--n: lists 3 twice"), "{err}");
    let (code, err) = mimic(&["run", cfg.to_str().unwrap(), "--seed", "-1"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("invalid value '-1' for '--seed"), "{err}");
}

#[test]
fn ctrl_c_stops_a_sweep_inside_its_one_big_teacher() {
    let d = dir();
    let out = d.join("big.csv");
    let _ = std::fs::remove_file(&out);
    let mut child = Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args([
            "sweep",
            "--n",
            "1000",
            "--count",
            "1",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_secs(2));
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    // Before, the flag was read between teachers only: this teacher ran on for minutes.
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        text.lines().count(),
        1,
        "only the header: the cut-short row is dropped"
    );
}
