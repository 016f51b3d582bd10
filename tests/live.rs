//! `mimic live` on streams made here: a WLC teacher's activity rows (with every kind of fault)
//! and a robot's poses, read as standard input would be, faster than real time.

use mimic::live::{LiveOptions, live_from};
use mimic::registry::Registry;
use std::fmt::Write;
use wlc::{Couplings, Network, Pathway, Solver, Tolerances, initial_state};

fn teacher_rows(order: &[i64], alpha: &[f64], seconds: f64, rate: f64) -> Vec<(f64, Vec<f64>)> {
    let net = Network::new(
        Pathway::from_order(order).unwrap(),
        Couplings::teacher(alpha.to_vec()).unwrap(),
        1e-4,
    )
    .unwrap();
    let n = order.len();
    let mut solver =
        Solver::new(net, 0.0, &initial_state(n, 0, 1e-4), Tolerances::default()).unwrap();
    let mut x = vec![0.0; n];
    (0..(seconds * rate) as usize)
        .map(|k| {
            let t = k as f64 / rate;
            solver.sample(t, &mut x).unwrap();
            (t, x.clone())
        })
        .collect()
}

fn config(dir: &std::path::Path, text: &str) -> std::path::PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("live.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

const ACTIVITY: &str = "[network]\nepsilon = 1e-4\n[teacher]\nlive = \"activity\"\nmotifs = 4\ngap_s = 2.0\n[learner]\nseed = 2\nsample_rate_hz = 20\n";

#[test]
fn a_learner_learns_an_activity_stream_through_its_faults() {
    let dir = std::env::temp_dir().join(format!("mimic-live-activity-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cfg = config(&dir, ACTIVITY);
    let rows = teacher_rows(&[1, 3, 4, 2], &[0.3, 0.5, 0.7, 0.4], 2500.0, 20.0);
    let mut text = String::new();
    for (k, (t, x)) in rows.iter().enumerate() {
        // Faults: a malformed line, a repeat, a step back, and a gap of 10 s.
        if k == 100 {
            text.push_str("{\"t\": oops}\n");
        }
        if (20_000..20_200).contains(&k) {
            continue;
        }
        let cells: Vec<String> = x.iter().map(|v| v.to_string()).collect();
        writeln!(text, "{{\"t\": {t}, \"x\": [{}]}}", cells.join(", ")).unwrap();
        if k == 300 {
            writeln!(text, "{{\"t\": {t}, \"x\": [{}]}}", cells.join(", ")).unwrap();
            writeln!(
                text,
                "{{\"t\": {}, \"x\": [{}]}}",
                t - 1.0,
                cells.join(", ")
            )
            .unwrap();
        }
    }
    let out = dir.join("out");
    let result = live_from(
        &cfg,
        &LiveOptions {
            clock: engine::live::LiveClock::Stream,
            out: Some(&out),
            quiet: true,
            json: false,
        },
        &Registry::default(),
        Box::new(std::io::Cursor::new(text.into_bytes())),
    );
    assert!(result.is_ok(), "{result:?}");
    let s = summary(&out);
    assert_eq!(s["learner"]["order"], serde_json::json!([1, 3, 4, 2]));
    assert_eq!(s["stopped"], "end_of_stream");
    let f = &s["live"]["faults"];
    assert_eq!(
        (f["malformed"].as_u64(), f["malformed_lines"][0].as_u64()),
        (Some(1), Some(101))
    );
    assert_eq!(
        (f["repeated"].as_u64(), f["back_in_time"].as_u64()),
        (Some(1), Some(1))
    );
    assert_eq!(f["gaps"].as_u64(), Some(1));
    assert!(
        (f["longest_gap_s"].as_f64().unwrap() - 10.05).abs() < 1e-6,
        "{f}"
    );
    let gamma: Vec<f64> = serde_json::from_value(s["learner"]["gamma"].clone()).unwrap();
    for (g, a) in gamma.iter().zip([0.3, 0.5, 0.7, 0.4]) {
        assert!((g - a).abs() < 0.02, "γ {gamma:?}");
    }
}

#[test]
fn a_stream_unusable_from_the_start_is_refused_with_exit_status_2() {
    let dir = std::env::temp_dir().join(format!("mimic-live-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cfg = config(&dir, ACTIVITY);
    let out = dir.join("out");
    let opts = LiveOptions {
        clock: engine::live::LiveClock::Stream,
        out: Some(&out),
        quiet: true,
        json: false,
    };
    let three = "{\"t\": 0, \"x\": [0.9, 0.05, 0.05]}\n".repeat(3);
    let err = live_from(
        &cfg,
        &opts,
        &Registry::default(),
        Box::new(std::io::Cursor::new(three)),
    )
    .unwrap_err();
    assert_eq!(err.exit_code(), 2, "{err}");
    assert!(
        err.to_string()
            .contains("3 activities where the network has 4 motifs"),
        "{err}"
    );
    let scaled = "{\"t\": 0, \"x\": [900, 5, 5, 5]}\n";
    let err = live_from(
        &cfg,
        &opts,
        &Registry::default(),
        Box::new(std::io::Cursor::new(scaled)),
    )
    .unwrap_err();
    assert!(err.to_string().contains("other units"), "{err}");
    assert!(!out.exists(), "nothing is written for an unusable stream");
}

/// Rows of a teacher delivered at the wall clock's pace, with a stall of `stall` seconds (no
/// bytes at all) after `stall_at` seconds, as a sensor that stops reporting would.
struct PacedRows {
    rows: Vec<(f64, Vec<f64>)>,
    next: usize,
    start: std::time::Instant,
    stall_at: f64,
    stall: f64,
    pending: Vec<u8>,
}

impl std::io::Read for PacedRows {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.pending.is_empty() {
            let Some((t, x)) = self.rows.get(self.next) else {
                return Ok(0);
            };
            let skip = *t >= self.stall_at && *t < self.stall_at + self.stall;
            let due = self.start + std::time::Duration::from_secs_f64(*t);
            if let Some(wait) = due.checked_duration_since(std::time::Instant::now()) {
                std::thread::sleep(wait);
            }
            self.next += 1;
            if !skip {
                let cells: Vec<String> = x.iter().map(|v| v.to_string()).collect();
                self.pending =
                    format!("{{\"t\": {t}, \"x\": [{}]}}\n", cells.join(", ")).into_bytes();
            }
            if self.pending.is_empty() {
                return self.read(buf);
            }
        }
        let n = buf.len().min(self.pending.len());
        buf[..n].copy_from_slice(&self.pending[..n]);
        self.pending.drain(..n);
        Ok(n)
    }
}

#[test]
fn a_sensor_that_stops_reporting_is_a_gap_on_the_wall_clock() {
    let dir = std::env::temp_dir().join(format!("mimic-live-wall-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cfg = config(
        &dir,
        "[network]\nepsilon = 1e-4\ntime_scale_s = 0.02\n[teacher]\nlive = \"activity\"\nmotifs = 3\ngap_s = 0.5\n[learner]\nseed = 2\nsample_rate_hz = 100\n",
    );
    // 0.02 s per unit: a period of about 1.2 s; 9 s of rows at 100 Hz, none from 4 s to 6.5 s.
    let rows: Vec<(f64, Vec<f64>)> = teacher_rows(&[1, 3, 2], &[0.3, 0.5, 0.4], 450.0, 2.0)
        .into_iter()
        .map(|(t, x)| (t * 0.02, x))
        .collect();
    let out = dir.join("out");
    let input = PacedRows {
        rows,
        next: 0,
        start: std::time::Instant::now(),
        stall_at: 4.0,
        stall: 2.5,
        pending: Vec::new(),
    };
    let _ = live_from(
        &cfg,
        &LiveOptions {
            clock: engine::live::LiveClock::Wall,
            out: Some(&out),
            quiet: true,
            json: false,
        },
        &Registry::default(),
        Box::new(input),
    );
    let s = summary(&out);
    let f = &s["live"]["faults"];
    assert_eq!(f["gaps"].as_u64(), Some(1), "{f}");
    let gap = f["longest_gap_s"].as_f64().unwrap();
    assert!((gap - 2.51).abs() < 0.02, "{f}");
    assert_eq!(s["live"]["clock"], "wall");
}

/// `mimic live --json`: the closing report is the summary, one JSON line on standard error,
/// while standard output keeps the command stream.
#[test]
fn live_json_reports_the_summary_on_standard_error() {
    use std::io::Write as _;
    let dir = std::env::temp_dir().join(format!("mimic-live-json-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cfg = config(
        &dir,
        "[network]\nepsilon = 1e-4\n[teacher]\nlive = \"activity\"\nmotifs = 3\n[learner]\nsample_rate_hz = 10\n",
    );
    let mut text = String::from("t,x1,x2,x3\n");
    for (t, x) in teacher_rows(&[1, 3, 2], &[0.3, 0.6, 0.8], 400.0, 10.0) {
        writeln!(text, "{t},{},{},{}", x[0], x[1], x[2]).unwrap();
    }
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args(["live", "--clock", "stream", "--json", "--out"])
        .arg(dir.join("out"))
        .arg(&cfg)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let report: serde_json::Value = serde_json::from_str(stderr.lines().next().unwrap_or(""))
        .unwrap_or_else(|e| panic!("{e}: {stderr}"));
    assert_eq!(
        report["teacher"]["observed_order"],
        serde_json::json!([1, 3, 2])
    );
    assert!(report["live"].is_object(), "{report}");
    assert_eq!(report, summary(&dir.join("out")));
    let first = String::from_utf8_lossy(&out.stdout);
    let line: serde_json::Value = serde_json::from_str(first.lines().next().unwrap()).unwrap();
    assert!(line["t"].is_number() && line["motif"].is_number(), "{line}");
}
