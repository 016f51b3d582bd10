//! Inputs that cannot be right are refused by name, with the key, its place in the file and
//! what is allowed (exit status 2) — never a success that means nothing, never exit 1 after
//! work: a path far faster than its motifs, a control rate of 1e-300 Hz, an inaudible tone, a
//! silent clip, a learned order of 1.9, a body too big for its arena, ε at 1/(n − 1), a
//! date-time for a number, `[[teacher]]`, a period too long for any run.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mimic-refuse-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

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

/// `mimic check` of `text` must exit 2 with every piece of `want` in its message.
fn refused(name: &str, text: &str, want: &[&str]) {
    let d = fresh(name);
    std::fs::write(d.join("c.toml"), text).unwrap();
    let (code, err) = mimic(&d, &["check", "c.toml"]);
    assert_eq!(code, Some(2), "{name}: {err}");
    for w in want {
        assert!(err.contains(w), "{name}: want {w:?} in {err}");
    }
}

const ROBOT: &str = "[backend]\nkind = \"robot\"\n# backend keys\n[[backend.motifs]]\nkind = \"straight\"\nspeed_mps = 0.1\n[[backend.motifs]]\nkind = \"left\"\nspeed_mps = 0.1\nradius_m = 0.2\n[[backend.motifs]]\nkind = \"right\"\nspeed_mps = 0.1\nradius_m = 0.2\n";
const PAIR: &str = "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n";

#[test]
fn a_path_far_faster_than_its_motifs_is_refused() {
    let d = fresh("fast-path");
    // 100 m/s along x, for motifs of 0.1 m/s: a path in mm, or in ms.
    let mut csv = String::from("t,x,y\n");
    for k in 0..600 {
        let t = k as f64 * 0.1;
        csv.push_str(&format!("{t},{},{}\n", 100.0 * t, (t * 0.3).sin()));
    }
    std::fs::write(d.join("fast.csv"), csv).unwrap();
    std::fs::write(
        d.join("c.toml"),
        format!("[teacher]\npath = \"fast.csv\"\n{ROBOT}"),
    )
    .unwrap();
    let (code, err) = mimic(&d, &["check", "c.toml"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("fast.csv"), "{err}");
    assert!(
        err.contains("median") && err.contains("cannot be these motifs"),
        "{err}"
    );
}

#[test]
fn rates_and_sounds_that_mean_nothing_are_refused() {
    refused(
        "control-rate",
        &format!(
            "{PAIR}{}",
            ROBOT.replace("# backend keys", "control_rate_hz = 1e-300")
        ),
        &["c.toml:", "backend.control_rate_hz", "1 ≤ rate ≤ 10000 Hz"],
    );
    let tone = |hz: &str| {
        format!(
            "{PAIR}[backend]\nkind = \"audio\"\n[[backend.motifs]]\nkind = \"tone\"\nhz = {hz}\n[[backend.motifs]]\nkind = \"tone\"\nhz = 440\n[[backend.motifs]]\nkind = \"tone\"\nhz = 660\n"
        )
    };
    refused(
        "inaudible",
        &tone("5e-324"),
        &["backend.motifs[0].hz", "20 ≤ Hz"],
    );
    let d = fresh("silent");
    let wav = motifs_audio::wav::encode(
        &motifs_audio::wav::Audio::mono(8000, vec![0.0; 8000]),
        motifs_audio::wav::SampleFormat::Pcm16,
    )
    .unwrap();
    std::fs::write(d.join("quiet.wav"), wav).unwrap();
    let text = format!(
        "{PAIR}[backend]\nkind = \"audio\"\n[[backend.motifs]]\nkind = \"clip\"\npath = \"quiet.wav\"\n[[backend.motifs]]\nkind = \"tone\"\nhz = 440\n[[backend.motifs]]\nkind = \"tone\"\nhz = 660\n"
    );
    std::fs::write(d.join("c.toml"), text).unwrap();
    let (code, err) = mimic(&d, &["check", "c.toml"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("quiet.wav: is silent"), "{err}");
}

#[test]
fn a_learned_order_that_is_not_whole_numbers_is_refused() {
    let d = fresh("learned");
    std::fs::write(d.join("c.toml"), format!("{PAIR}[learner]\n")).unwrap();
    assert_eq!(
        mimic(&d, &["run", "c.toml", "--quiet", "--out", "r"]).0,
        Some(0)
    );
    let s = std::fs::read_to_string(d.join("r/summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&s).unwrap();
    v["learner"]["order"] = serde_json::json!([1.9, 3, 2]);
    std::fs::write(d.join("r/summary.json"), v.to_string()).unwrap();
    let (code, err) = mimic(&d, &["drive", "--learned", "r", "--seconds", "1"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("learner.order holds 1.9"), "{err}");
}

#[test]
fn values_that_cannot_work_together_are_named_with_their_place() {
    refused(
        "body",
        &format!(
            "{PAIR}{}[backend.platform]\nbody_radius_m = 9.99\n",
            ROBOT.replace("# backend keys", "arena_m = [4, 4]")
        ),
        &[
            "backend.platform.body_radius_m",
            "does not fit the 4 × 4 m arena",
            "< 2 m",
        ],
    );
    refused(
        "epsilon",
        &format!("[network]\nepsilon = 0.49999999999999994\n{PAIR}"),
        &["c.toml:2:11: network.epsilon", "cannot be integrated"],
    );
    refused(
        "datetime",
        &format!("[network]\nepsilon = 1979-05-27T07:32:00Z\n{PAIR}"),
        &[
            "network.epsilon: expected a number",
            "got the date-time 1979-05-27T07:32:00Z",
        ],
    );
    refused(
        "array-of-tables",
        "[[teacher]]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n",
        &[
            "c.toml:1:1: teacher: [[teacher]] is an array of tables",
            "write [teacher]",
        ],
    );
    refused(
        "long-period",
        "[teacher]\norder = [1, 3, 2]\ndurations_s = [1e300, 1e300, 1e300]\n",
        &[
            "c.toml:3:15: teacher.durations_s",
            "the teacher's period is",
        ],
    );
    refused(
        "long-scale",
        "[network]\ntime_scale_s = 1e300\n[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n",
        &[
            "c.toml:2:16: network.time_scale_s",
            "the teacher's period is",
        ],
    );
    let d = fresh("sweep-eps");
    let (code, err) = mimic(
        &d,
        &[
            "sweep",
            "--epsilon",
            "0.4",
            "--n",
            "13",
            "--count",
            "1",
            "--quiet",
        ],
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("--epsilon: 0.4 allows networks of at most n = 3"),
        "{err}"
    );
}

#[test]
fn a_behaviour_pre_render_is_sized_before_it_starts() {
    let d = fresh("seen");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("configs/robot-flower-seen.toml"))
        .unwrap()
        .replace("[run]", "[run]\nsample_rate_hz = 1e6");
    std::fs::write(d.join("c.toml"), text).unwrap();
    let tmp = d.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args(["check", "c.toml"])
        .current_dir(&d)
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("run.sample_rate_hz"), "{err}");
    // Refused before a sample was rendered: nothing left in the temp directory.
    let left: Vec<_> = std::fs::read_dir(&tmp)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert!(left.is_empty(), "{left:?}");
}
